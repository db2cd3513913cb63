//! `cabledamp identify tension` end to end: the shipped measured cable, and refusals.

use super::cli::{cabledamp, json_of, rejects};

fn measured_case() -> String {
    format!(
        "{}/cases/measured/lab-cable.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn the_laboratory_cable_s_tension_from_its_measured_frequency() {
    // Chapter 2: 8.93 Hz measured at 16.06 kN on the load cell. The taut string's
    // 4mL²f² = 4·0.775·7.16²·8.93² = 12.67 kN; the sag (λ² ≈ 0.013) raises mode 1 a little,
    // so the sagging model needs a little less.
    let case = measured_case();
    let doc = json_of(&[
        "identify",
        "tension",
        &case,
        "--frequencies-hz",
        "8.93",
        "--json",
    ]);
    let t = doc["tension_n"].as_f64().unwrap();
    let taut = 4.0 * 0.775 * 7.16f64.powi(2) * 8.93f64.powi(2);
    let reported = doc["taut_string_tension_n"][0].as_f64().unwrap();
    assert!(
        (reported / taut - 1.0).abs() < 1e-12,
        "{reported} vs {taut}"
    );
    assert!(t < taut && t > 0.99 * taut, "T = {t}, taut string {taut}");
    assert_eq!(doc["mode_numbers"], serde_json::json!([1]));
    assert!(doc["tension_std_n"].is_null());
    assert!(doc["residuals_hz"][0].as_f64().unwrap().abs() < 1e-9);
    let warnings = doc["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap().contains("one frequency"))
    );
    // Three modes with a stated scatter: an uncertainty.
    let doc = json_of(&[
        "identify",
        "tension",
        &case,
        "--frequencies-hz",
        "8.93,17.86,26.80",
        "--frequency-std-hz",
        "0.05",
        "--json",
    ]);
    let std = doc["tension_std_n"].as_f64().unwrap();
    assert!(std > 0.0 && std < 0.01 * doc["tension_n"].as_f64().unwrap());
    assert_eq!(doc["mode_numbers"], serde_json::json!([1, 2, 3]));
}

#[test]
fn identify_tension_refuses_bad_input_by_name() {
    let case = measured_case();
    rejects(
        &["identify", "tension", &case, "--frequencies-hz", "nan"],
        "--frequencies-hz",
        "NaN",
    );
    rejects(
        &["identify", "tension", &case, "--frequencies-hz", "8.93,-1"],
        "--frequencies-hz",
        "-1",
    );
    rejects(
        &[
            "identify",
            "tension",
            &case,
            "--frequencies-hz",
            "8.93,17.9",
            "--mode-numbers",
            "1",
        ],
        "--mode-numbers",
        "1 numbers for 2 frequencies",
    );
    rejects(
        &[
            "identify",
            "tension",
            &case,
            "--frequencies-hz",
            "8.93",
            "--estimate",
            "tension,bending",
        ],
        "--estimate bending",
        "[bending]",
    );
    // A case to optimise is not a measured cable: its ranges are refused by name.
    let run_case = format!("{}/cases/lab-cable.toml", env!("CARGO_MANIFEST_DIR"));
    rejects(
        &["identify", "tension", &run_case, "--frequencies-hz", "8.93"],
        "design.freq_ratio",
        "range",
    );
    // Without frequencies clap refuses (exit 2).
    let out = cabledamp(&["identify", "tension", &case]);
    assert_eq!(out.status.code(), Some(2));
}

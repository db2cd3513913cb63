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

/// A fresh scratch directory under the target dir.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `run` on viscous-2pct into DIR/design, then `simulate` of its result with `simulate` (its
/// flags besides the result, --out and --quiet) into DIR/sim: the result.json and sim's path.
fn design_and_simulate(
    dir: &std::path::Path,
    simulate: &[&str],
) -> (std::path::PathBuf, std::path::PathBuf) {
    let (result, sim) = (dir.join("design"), dir.join("sim"));
    let case = super::cli::case_path("viscous-2pct");
    let out = cabledamp(&[
        "run",
        &case,
        "--out",
        result.to_str().unwrap(),
        "--quiet",
        "--backend",
        "cpu",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let result_json = result.join("result.json");
    let mut args = vec!["simulate", result_json.to_str().unwrap()];
    args.extend_from_slice(simulate);
    args.extend_from_slice(&["--out", sim.to_str().unwrap(), "--quiet"]);
    let out = cabledamp(&args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (result_json, sim)
}

#[test]
fn a_simulated_free_decay_is_identified_and_accepted_against_its_design() {
    // The loop of an installed damper: `run` designs it, `simulate` releases the cable from
    // mode 1 (the Galerkin model in the time domain, with the cable's own ζ of 0.1 %), and
    // `identify modes` reads the mid-span history back. Its ζ is simulate's decay, and the
    // acceptance check matches mode 1 against the design.
    let dir = scratch("identify-loop");
    let (result_json, sim) = design_and_simulate(&dir, &["--duration-s", "60"]);
    let simulated = super::cli::read_json(&sim.join("simulate.json"));
    let decay = simulated["runs"][0]["decay"][0]["zeta"].as_f64().unwrap();
    let history = sim.join("history-1.csv");
    let plots = dir.join("decay");
    let doc = json_of(&[
        "identify",
        "modes",
        history.to_str().unwrap(),
        "--channel",
        "midspan_m",
        "--against",
        result_json.to_str().unwrap(),
        "--out",
        plots.to_str().unwrap(),
        "--json",
    ]);
    for name in ["identify.json", "spectrum.svg", "decay.svg"] {
        assert!(plots.join(name).is_file(), "{name}");
    }
    // No --method: the record decays, and is read as a free decay (said).
    assert_eq!(doc["method"], "free-decay");
    assert!(
        doc["warnings"].to_string().contains("read as a free decay"),
        "{}",
        doc["warnings"]
    );
    let mode = &doc["modes"][0];
    let zeta = mode["zeta"].as_f64().unwrap();
    assert!(
        (zeta / decay - 1.0).abs() < 0.01,
        "identified {zeta}, simulated {decay}"
    );
    let row = &doc["acceptance"][0];
    assert_eq!(row["mode"], 1);
    assert_eq!(row["verdict"], "meets");
    let design_hz = row["predicted_hz"].as_f64().unwrap();
    assert!((mode["frequency_hz"].as_f64().unwrap() / design_hz - 1.0).abs() < 1e-3);
    // A requirement of 5 % is missed: exit 1. The requirement is the case file's, which the
    // result carries (as `spec` reads it).
    let strict = dir.join("strict.json");
    let mut r = super::cli::read_json(&result_json);
    let case_file = r["case_file"].as_str().unwrap().to_string();
    assert!(case_file.contains("scruton = 10"));
    r["case_file"] = case_file
        .replace("scruton = 10", "damping_ratio = 0.05")
        .into();
    std::fs::write(&strict, serde_json::to_vec(&r).unwrap()).unwrap();
    let out = cabledamp(&[
        "identify",
        "modes",
        history.to_str().unwrap(),
        "--channel",
        "midspan_m",
        "--against",
        strict.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("misses"));
    // The same design as a fixed case file is read as the result is: the same design
    // frequency and ζ.
    let c = r["design"]["damping_n_s_per_m"].as_f64().unwrap();
    let fixed = dir.join("fixed.toml");
    std::fs::write(
        &fixed,
        case_file.replace(
            "damping_n_s_per_m = [1.0e4, 2.0e6]",
            &format!("damping_n_s_per_m = {c:?}"),
        ),
    )
    .unwrap();
    let again = json_of(&[
        "identify",
        "modes",
        history.to_str().unwrap(),
        "--channel",
        "midspan_m",
        "--against",
        fixed.to_str().unwrap(),
        "--json",
    ]);
    let (a, b) = (&doc["acceptance"][0], &again["acceptance"][0]);
    for key in ["predicted_hz", "predicted_zeta", "required_zeta"] {
        let (x, y) = (a[key].as_f64().unwrap(), b[key].as_f64().unwrap());
        assert!((x - y).abs() <= 1e-9 * x.abs(), "{key}: {x} / {y}");
    }
    assert_eq!(a["verdict"], b["verdict"]);
}

#[test]
fn identify_modes_refuses_bad_records_by_row_and_column() {
    let dir = scratch("identify-bad");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "time_s,a\n0,1\n0.01,oops\n").unwrap();
    let path = bad.to_str().unwrap();
    rejects(&["identify", "modes", path], "row 3, column 2", "oops");
    std::fs::write(&bad, "time_s,a\n0,1\n0.01,2\n0.05,3\n").unwrap();
    rejects(&["identify", "modes", path], "column 1 (time_s)", "uniform");
    std::fs::write(&bad, "time_s,a\n0,1\n0.01,2\n0.02,3\n").unwrap();
    rejects(
        &["identify", "modes", path, "--channel", "b"],
        "--channel",
        "`b`",
    );
    rejects(
        &["identify", "modes", path, "--method", "ssi"],
        "bad.csv",
        "too few for model order",
    );
    rejects(&["identify", "modes", path], "bad.csv", "too few");
}

#[test]
fn ambient_vibration_is_identified_by_ssi() {
    // `simulate` drives the viscous-2pct design with white noise for one hour; SSI on the
    // load point (0.3 L) and mid-span histories finds mode 1 at the design's frequency (within
    // 0.2 %) and ζ near the design's plus the cable's own 0.1 % (within 25 %; the record's
    // statistical error is about 1/√(πζfT) = 8 % here), with the shape sin(0.3π) : 1, and
    // writes its stabilisation diagram.
    let dir = scratch("identify-ssi");
    let out_dir = dir.join("ssi");
    let (result_json, sim) = design_and_simulate(
        &dir,
        &[
            "--excitation",
            "white-noise",
            "--force-n",
            "2000",
            "--duration-s",
            "3600",
        ],
    );
    let doc = json_of(&[
        "identify",
        "modes",
        sim.join("history-1.csv").to_str().unwrap(),
        "--method",
        "ssi",
        "--channel",
        "load_point_m,midspan_m",
        "--band",
        "0.5:8",
        "--against",
        result_json.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--json",
    ]);
    let design = super::cli::read_json(&result_json);
    let design_mode = &design["modes"][1];
    assert_eq!(design_mode["number"], 1);
    let (f1, z1) = (
        design_mode["freq_hz"].as_f64().unwrap(),
        design_mode["zeta"].as_f64().unwrap() + 0.001,
    );
    let mode = &doc["modes"][0];
    let (f, z) = (
        mode["frequency_hz"].as_f64().unwrap(),
        mode["zeta"].as_f64().unwrap(),
    );
    assert!((f / f1 - 1.0).abs() < 2e-3, "f = {f} against {f1}");
    assert!((z / z1 - 1.0).abs() < 0.25, "ζ = {z} against {z1}");
    let shape = mode["shape"].as_array().unwrap();
    let ratio = shape[0].as_f64().unwrap() / shape[1].as_f64().unwrap();
    assert!(
        (ratio - (0.3 * std::f64::consts::PI).sin()).abs() < 0.05,
        "{ratio}"
    );
    assert_eq!(doc["acceptance"][0]["verdict"], "meets");
    for name in ["identify.json", "spectrum.svg", "stabilisation.svg"] {
        assert!(out_dir.join(name).is_file(), "{name}");
    }
    // Channels named with their positions (the 93 m cable's 0.3 L and mid-span): the
    // acceptance check adds the MAC of the measured shape with sin(πx/L), near 1 for mode 1.
    let history = std::fs::read_to_string(sim.join("history-1.csv")).unwrap();
    let placed = dir.join("placed.csv");
    std::fs::write(
        &placed,
        history.replacen("load_point_m,midspan_m", "a_27.9m,a_46.5m", 1),
    )
    .unwrap();
    let doc = json_of(&[
        "identify",
        "modes",
        placed.to_str().unwrap(),
        "--method",
        "ssi",
        "--channel",
        "a_27.9m,a_46.5m",
        "--band",
        "0.5:8",
        "--against",
        result_json.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(doc["positions_m"], serde_json::json!([27.9, 46.5]));
    let mac = doc["acceptance"][0]["taut_shape_mac"].as_f64().unwrap();
    assert!(mac > 0.99, "MAC {mac}");
    // No --method: an hour of white noise does not decay, and is read by SSI (said).
    let doc = json_of(&[
        "identify",
        "modes",
        sim.join("history-1.csv").to_str().unwrap(),
        "--channel",
        "midspan_m",
        "--band",
        "0.5:8",
        "--json",
    ]);
    assert_eq!(doc["method"], "ssi");
    assert!(
        doc["warnings"]
            .to_string()
            .contains("ambient vibration by SSI"),
        "{}",
        doc["warnings"]
    );
    let f = doc["modes"][0]["frequency_hz"].as_f64().unwrap();
    assert!((f / f1 - 1.0).abs() < 2e-3, "f = {f} against {f1}");
    // An odd model order is refused.
    let out = cabledamp(&[
        "identify",
        "modes",
        sim.join("history-1.csv").to_str().unwrap(),
        "--method",
        "ssi",
        "--max-order",
        "7",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("odd"));
}

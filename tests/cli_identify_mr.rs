//! `cabledamp identify mr` end to end: the shipped laboratory damper's records (made here from
//! their model, and checked to be what it makes), the fit, its `[mr]` section in `simulate`,
//! and refusals.

use super::cli::{cabledamp, case_path, json_of};
use cabledamp::identify::mr::synthetic::{
    LAB_NOISE, csv, lab_damper, lab_fit_tests, lab_holdout_tests,
};

fn shipped(name: &str) -> String {
    format!("{}/cases/measured/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_shipped_records_are_what_the_lab_damper_model_makes() {
    // The records are synthesised (the dissertation prints loops, not numbers): regenerate
    // them with CABLEDAMP_REGENERATE=1 after a change to the model or the test matrix (this
    // test alone: `cargo test --release the_shipped_records`, the fit test reads them).
    let model = lab_damper();
    for (name, tests, seed) in [
        ("lab-mr-damper.csv", lab_fit_tests(), 2006),
        ("lab-mr-damper-holdout.csv", lab_holdout_tests(), 1997),
    ] {
        let made = csv(&model, &tests, LAB_NOISE, seed, false);
        let path = shipped(name);
        if std::env::var_os("CABLEDAMP_REGENERATE").is_some() {
            std::fs::write(&path, &made).unwrap();
        }
        let on_disk = std::fs::read_to_string(&path).unwrap();
        assert!(
            on_disk == made,
            "{name} is not what its model makes: regenerate with CABLEDAMP_REGENERATE=1"
        );
    }
}

/// `identify mr` of the shipped records (Bouc–Wen, the hold-out records beside) into `out`.
fn fit_lab(out: &std::path::Path) -> serde_json::Value {
    json_of(&[
        "identify",
        "mr",
        &shipped("lab-mr-damper.csv"),
        "--model",
        "bouc-wen",
        "--holdout",
        &shipped("lab-mr-damper-holdout.csv"),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ])
}

#[test]
fn the_lab_damper_is_fitted_and_predicts_its_damping() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fit");
    let doc = fit_lab(&out);
    assert_eq!(doc["model"], "bouc-wen");
    let currents = doc["currents"].as_array().unwrap();
    assert_eq!(currents.len(), 5);
    for c in currents {
        // 1 % noise on the force: the fit's residual is about that.
        assert!(c["nrmse"].as_f64().unwrap() < 0.02, "{c}");
        assert!(
            (c["energy_ratio"].as_f64().unwrap() - 1.0).abs() < 0.02,
            "{c}"
        );
        assert!(c["parameters"]["alpha_n_per_m"].as_f64().unwrap() > 0.0);
    }
    let holdout = doc["holdout"].as_array().unwrap();
    assert_eq!(holdout.len(), 8);
    for h in holdout {
        assert!(h["nrmse"].as_f64().unwrap() < 0.05, "{h}");
        assert!(
            (h["energy_ratio"].as_f64().unwrap() - 1.0).abs() < 0.05,
            "{h}"
        );
    }
    assert_eq!(doc["law"]["form"], "table");
    // The affine law reads back too (the command checks its section through the case reader).
    let affine = json_of(&[
        "identify",
        "mr",
        &shipped("lab-mr-damper.csv"),
        "--model",
        "bouc-wen",
        "--law",
        "affine",
        "--json",
    ]);
    assert_eq!(affine["law"]["form"], "affine");
    assert!(
        affine["law"]["worst_relative_deviation"].as_f64().unwrap() < 0.1,
        "{}",
        affine["law"]
    );
    for f in [
        "mr-fit.json",
        "mr.toml",
        "fit-01-force-displacement.svg",
        "fit-10-force-velocity.svg",
        "holdout-08-force-displacement.svg",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // Its damping against the model that made the records, over the amplitude study's strokes
    // and the loops' frequencies, through the element's own steady cycle, where the peak
    // velocity lies within the records' (0.31 m/s; beyond, the fit extrapolates and says so).
    let text = std::fs::read_to_string(out.join("mr.toml")).unwrap();
    let fitted = cabledamp::case::read_mr_file(&text, "mr.toml")
        .unwrap()
        .model
        .unwrap();
    let truth = lab_damper();
    let mut worst: f64 = 0.0;
    for i in [0.0, 0.1, 0.2, 0.3, 0.5] {
        for x in [0.001, 0.003, 0.01, 0.02] {
            for f_hz in [0.5, 1.0, 2.5, 5.0] {
                let w = std::f64::consts::TAU * f_hz;
                if x * w > doc["range"]["max_velocity_m_s"].as_f64().unwrap() {
                    continue;
                }
                let want = truth.at(i).equivalent(x, w).coef_n_s_per_m;
                let got = fitted.at(i).equivalent(x, w).coef_n_s_per_m;
                worst = worst.max((got / want - 1.0).abs());
            }
        }
    }
    eprintln!("lab damper: worst C_eq deviation {worst:.3}");
    assert!(worst < 0.05, "{worst}");
}

#[test]
fn the_fitted_section_is_simulated_and_specified() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fit");
    fit_lab(&out);
    // The section runs the laboratory cable's simulation in place of the case's Bingham one.
    let run = dir.path().join("lab");
    let o = cabledamp(&[
        "run",
        &case_path("lab-semiactive"),
        "--out",
        run.to_str().unwrap(),
        "--quiet",
        "--backend",
        "cpu",
    ]);
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let sim = json_of(&[
        "simulate",
        run.join("result.json").to_str().unwrap(),
        "--mr",
        out.join("mr.toml").to_str().unwrap(),
        "--control",
        "passive-off,passive-on",
        "--excitation",
        "free-decay",
        "--amplitude-m",
        "0.005",
        "--duration-s",
        "2",
        "--json",
        "--quiet",
    ]);
    let text = sim.to_string();
    assert!(text.contains("bouc-wen") || text.contains("Bouc"), "{text}");
    // Pasted into the case, the section is the specification's element: its amplitude study
    // at the fitted currents.
    let lab = std::fs::read_to_string(case_path("lab-semiactive")).unwrap();
    let head = &lab[..lab.find("[mr]").unwrap()];
    let case = dir.path().join("lab-fitted.toml");
    std::fs::write(
        &case,
        format!(
            "{head}{}",
            std::fs::read_to_string(out.join("mr.toml")).unwrap()
        ),
    )
    .unwrap();
    let spec_dir = dir.path().join("lab-fitted");
    let o = cabledamp(&[
        "run",
        case.to_str().unwrap(),
        "--out",
        spec_dir.to_str().unwrap(),
        "--quiet",
        "--backend",
        "cpu",
    ]);
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let spec: serde_json::Value =
        serde_json::from_slice(&std::fs::read(spec_dir.join("spec.json")).unwrap()).unwrap();
    let study = &spec["amplitude"];
    assert_eq!(study["model"], "bouc-wen");
    let per_current = study["per_current"].as_array().unwrap();
    assert_eq!(per_current.len(), 5);
    assert!(
        per_current[1]["element"]
            .as_str()
            .unwrap()
            .ends_with("0.100 A"),
        "{}",
        per_current[1]
    );
    assert!(per_current.iter().all(|c| {
        c["weakest_zeta_at_design"]
            .as_f64()
            .is_some_and(|z| z > 0.0)
    }));
    // The records reach 0.31 m/s; the lab cable's mode 1 (9.4 Hz) moves the damper faster
    // above a few millimetres: the study says where it extrapolates the law.
    let from = study["extrapolates_from_m"].as_f64().unwrap();
    assert!(
        from > 0.001 && from < study["design_amplitude_m"].as_f64().unwrap(),
        "{from}"
    );
    assert!(
        spec["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("extrapolation")),
        "{}",
        spec["warnings"]
    );
}

#[test]
fn bad_records_exit_2_naming_the_row_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let mut rows = String::from("time_s,displacement_m,force_n\n");
    for k in 0..400 {
        let t = k as f64 * 0.01;
        rows.push_str(&format!(
            "{t},{},{}\n",
            0.01 * (std::f64::consts::TAU * t).sin(),
            50.0 * (std::f64::consts::TAU * t).cos()
        ));
    }
    let nan = write(
        "nan.csv",
        &rows
            .replacen("\n0.05,", "\n0.05,NaN,", 1)
            .replacen("NaN,0.", "NaN,", 1),
    );
    let out = dir.path().join("out");
    for (file, want) in [
        (nan.clone(), "row 7"),
        (
            write(
                "half.csv",
                &rows.lines().take(80).collect::<Vec<_>>().join("\n"),
            ),
            "no full cycle",
        ),
        (
            write("text.csv", &rows.replacen("\n0.1,", "\n0.1,abc,", 1)),
            "row 12",
        ),
    ] {
        let o = cabledamp(&["identify", "mr", &file, "--out", out.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{file}: {stderr}");
        assert!(stderr.contains(want), "{want}: {stderr}");
        assert!(!out.exists(), "partial output for {file}");
    }
    let good = write("good.csv", &rows);
    let o = cabledamp(&["identify", "mr", &good, "--current-a", "0.1,0.2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--current-a"));
    // A held-out file without its current, beside files of two currents, is ambiguous.
    let o = cabledamp(&[
        "identify",
        "mr",
        &good,
        &good,
        "--current-a",
        "0,0.5",
        "--holdout",
        &good,
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no current_a column"));
    // A Bingham fit of a viscous loop: F_y near 0, C0 = 50/(0.01·2π) ≈ 796 N·s/m.
    let doc = json_of(&["identify", "mr", &good, "--json"]);
    let c0 = doc["currents"][0]["parameters"]["c0_n_s_per_m"]
        .as_f64()
        .unwrap();
    assert!(
        (c0 / (50.0 / (0.01 * std::f64::consts::TAU)) - 1.0).abs() < 0.01,
        "{c0}"
    );
}

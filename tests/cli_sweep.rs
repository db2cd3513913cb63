//! `sweep` and `bench` end to end.

use crate::cli::{f, json_of, rejects, succeeds};
use std::process::Command;

#[test]
fn sweep_json_follows_the_contract() {
    let doc = json_of(&[
        "sweep",
        "--position",
        "0.1:0.5:5",
        "--mass-ratio",
        "0.02",
        "--freq-ratio",
        "0.9:1.1:5",
        "--damping-ratio",
        "log:0.05:0.5:6",
        "--lambda2",
        "0",
        "--modes",
        "3",
        "--target-modes",
        "0,1",
        "--backend",
        "cpu",
        "--top",
        "4",
        "--json",
        "--quiet",
    ]);
    assert_eq!(doc["backend"], "cpu");
    assert_eq!(doc["adapter"], serde_json::Value::Null);
    assert_eq!(doc["precision"], "f64");
    assert_eq!(doc["points"], 150);
    assert_eq!(doc["failed_points"], 0);
    assert!(f(&doc["points_per_s"]) > 0.0 && f(&doc["seconds"]) > 0.0);
    let top = doc["top"].as_array().unwrap();
    assert_eq!(top.len(), 4);
    for key in [
        "position",
        "mass_ratio",
        "freq_ratio",
        "damping_ratio",
        "lambda2",
        "objective",
    ] {
        assert!(top[0][key].is_number(), "{key}");
    }
    assert_eq!(top[0]["zeta"].as_array().unwrap().len(), 4);
    assert_eq!(top[0]["freq"].as_array().unwrap().len(), 4);
    // Best first, and the objective is min(ζ0, ζ1).
    assert!(f(&top[0]["objective"]) >= f(&top[3]["objective"]));
    let z = &top[0]["zeta"];
    assert!((f(&top[0]["objective"]) - f(&z[0]).min(f(&z[1]))).abs() < 1e-12);
    let axis = &doc["axis_max"];
    assert_eq!(axis["position"].as_array().unwrap().len(), 5);
    assert_eq!(axis["damping_ratio"].as_array().unwrap().len(), 6);
    // The best design's objective is the maximum along every axis.
    let best = f(&top[0]["objective"]);
    for name in ["position", "freq_ratio", "damping_ratio"] {
        let m = axis[name]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| f(&p[1]))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!((m - best).abs() < 1e-9, "{name}: {m} vs {best}");
    }
}

#[test]
fn sweep_writes_the_field_csv() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("field.csv");
    succeeds(&[
        "sweep",
        "--position",
        "0.2:0.5:3",
        "--mass-ratio",
        "0.02",
        "--freq-ratio",
        "1",
        "--damping-ratio",
        "0.1:0.2:2",
        "--lambda2",
        "0:1:2",
        "--modes",
        "2",
        "--backend",
        "cpu",
        "--field",
        path.to_str().unwrap(),
        "--quiet",
    ]);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "position,mass_ratio,freq_ratio,damping_ratio,lambda2,objective,status,zeta_0,freq_0,zeta_1,freq_1,zeta_2,freq_2"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 12);
    assert!(
        rows.iter()
            .all(|r| r.split(',').count() == 13 && r.contains(",ok,"))
    );
    // No temporary file is left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn viscous_sweep_leaves_the_damper_columns_empty() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("v.csv");
    succeeds(&[
        "sweep",
        "--device",
        "viscous",
        "--position",
        "0.02",
        "--viscous-coef",
        "1:3:3",
        "--modes",
        "1",
        "--backend",
        "cpu",
        "--field",
        path.to_str().unwrap(),
        "--quiet",
    ]);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with(
        "position,viscous_coef,lambda2,objective,status,zeta_0,freq_0,zeta_1,freq_1\n"
    ));
    assert!(text.lines().skip(1).all(|l| l.contains(",ok,,,")), "{text}");
}

#[test]
fn sweep_rejects_bad_input_naming_the_flag() {
    rejects(&["sweep", "--position", "0:1:0"], "--position", "0:1:0");
    rejects(&["sweep", "--position", "0.5:1.5:3"], "--position", "1.5");
    rejects(
        &["sweep", "--mass-ratio", "-0.01:0.1:3"],
        "--mass-ratio",
        "-0.01",
    );
    rejects(&["sweep", "--modes", "17"], "--modes", "17");
    rejects(&["sweep", "--objective", "best"], "--objective", "best");
    rejects(
        &["sweep", "--target-modes", "6", "--backend", "cpu"],
        "--target-modes",
        "6",
    );
    rejects(
        &[
            "sweep",
            "--device",
            "viscous",
            "--target-modes",
            "0",
            "--backend",
            "cpu",
        ],
        "--target-modes",
        "0",
    );
    rejects(
        &[
            "sweep",
            "--objective",
            "weighted",
            "--target-modes",
            "0,1",
            "--weights",
            "1",
            "--backend",
            "cpu",
        ],
        "--weights",
        "1",
    );
    rejects(&["sweep", "--lambda2", "nan"], "--lambda2", "nan");
}

#[test]
fn sweep_refuses_a_field_above_the_limit_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.csv");
    let p = path.to_str().unwrap().to_string();
    rejects(
        &[
            "sweep",
            "--backend",
            "cpu",
            "--field",
            &p,
            "--field-max-points",
            "100",
        ],
        "--field",
        "100",
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// A GPU is made unusable by pointing the Vulkan loader at nothing and excluding GL.
fn without_gpu(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cabledamp"))
        .args(args)
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .output()
        .unwrap()
}

#[test]
fn explicit_gpu_fails_with_a_reason_and_auto_falls_back_saying_why() {
    let args = [
        "sweep",
        "--position",
        "0.3",
        "--mass-ratio",
        "0.02",
        "--freq-ratio",
        "1",
        "--damping-ratio",
        "0.1",
        "--quiet",
    ];
    let mut gpu = args.to_vec();
    gpu.extend(["--backend", "gpu"]);
    let out = without_gpu(&gpu);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--backend gpu") && stderr.contains("no GPU adapter"),
        "{stderr}"
    );
    let mut auto = args.to_vec();
    auto.extend(["--backend", "auto", "--json"]);
    let out = without_gpu(&auto);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("using the CPU backend"), "{stderr}");
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["backend"], "cpu");
}

#[test]
fn bench_reports_each_backend() {
    let doc = json_of(&[
        "bench",
        "--points",
        "20000",
        "--modes",
        "3",
        "--model",
        "sag",
        "--backend",
        "cpu",
        "--rounds",
        "4",
        "--json",
    ]);
    assert_eq!(doc["points"], 20000);
    assert_eq!(doc["modes"], 3);
    assert_eq!(doc["model"], "sag");
    assert_eq!(doc["rounds"], 4);
    let results = doc["results"].as_array().unwrap();
    assert_eq!(results.len(), 1);
    assert_eq!(results[0]["backend"], "cpu");
    assert!(f(&results[0]["points_per_s"]) > 0.0);
    // The reported time is the median of the rounds (4: the mean of the middle two).
    let mut each: Vec<f64> = results[0]["seconds_by_round"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .collect();
    assert_eq!(each.len(), 4);
    each.sort_by(f64::total_cmp);
    let median = 0.5 * (each[1] + each[2]);
    assert!((f(&results[0]["seconds"]) - median).abs() <= 1e-12 * median);
    assert_eq!(doc["gpu_over_cpu"], serde_json::Value::Null);
    rejects(&["bench", "--points", "0"], "--points", "0");
    rejects(&["bench", "--backend", "tpu"], "--backend", "tpu");
    rejects(&["bench", "--rounds", "0"], "--rounds", "0");
    rejects(&["bench", "--devices", "3"], "--devices", "3");
}

#[test]
fn bench_times_two_devices_beside_one() {
    // The same random TMDs alone and beside a dashpot near the anchorage, on the string and
    // on the sagging cable; the ratio is per backend, the median of the rounds' (one round:
    // that round's).
    for model in ["taut", "sag"] {
        let doc = json_of(&[
            "bench",
            "--devices",
            "2",
            "--model",
            model,
            "--points",
            "3000",
            "--modes",
            "3",
            "--backend",
            "cpu",
            "--rounds",
            "1",
            "--json",
        ]);
        assert_eq!(doc["devices"], 2);
        let r = &doc["results"][0];
        assert_eq!(r["backend"], "cpu");
        assert_eq!(r["failed_points"], 0, "{model}: {doc}");
        let ratio = f(&r["over_one_device"]);
        assert!(ratio.is_finite() && ratio > 0.0, "{model}: {doc}");
        assert!(r.get("over_taut").is_none());
    }
    let out = crate::cli::cabledamp(&[
        "bench",
        "--devices",
        "2",
        "--model",
        "beam",
        "--points",
        "100",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--devices 2"));
}

#[test]
fn sweep_beside_a_dashpot_and_on_a_support_runs_on_both_backends() {
    // docs/model.md §9's pair: a TMD swept beside an anchorage dashpot, taut and sagging.
    let pair = |backend: &str| {
        json_of(&[
            "sweep",
            "--dashpot",
            "0.02,1.0",
            "--lambda2",
            "0:2:2",
            "--position",
            "0.1:0.5:9",
            "--mass-ratio",
            "0.02",
            "--freq-ratio",
            "0.9:1.1:11",
            "--damping-ratio",
            "log:0.02:0.5:10",
            "--target-modes",
            "1,2",
            "--backend",
            backend,
            "--json",
            "--quiet",
        ])
    };
    let (cpu, gpu) = (pair("cpu"), pair("gpu"));
    assert_eq!(gpu["backend"], "gpu");
    for doc in [&cpu, &gpu] {
        assert_eq!(f(&doc["dashpot"]["position"]), 0.02);
        assert_eq!(f(&doc["dashpot"]["viscous_coef"]), 1.0);
        assert_eq!(doc["failed_points"], 0);
        assert_eq!(doc["top"][0]["verified"], true);
    }
    assert_eq!(cpu["top"][0]["index"], gpu["top"][0]["index"]);
    let (a, b) = (
        f(&cpu["top"][0]["objective"]),
        f(&gpu["top"][0]["objective"]),
    );
    assert!((a - b).abs() < 2e-5, "{a} vs {b}");
    // A dashpot on a support k·L/T = 50 at r1 = 0.02 (α = 1): the series law's optimum
    // ζ/r1 = α/(2(1 + α)) = 0.25, the exact one about r1 above it.
    for backend in ["cpu", "gpu"] {
        let doc = json_of(&[
            "sweep",
            "--device",
            "viscous",
            "--support-stiffness",
            "50",
            "--position",
            "0.02",
            "--viscous-coef",
            "log:0.2:5:81",
            "--target-modes",
            "1",
            "--backend",
            backend,
            "--json",
            "--quiet",
        ]);
        assert_eq!(f(&doc["support_stiffness"]), 50.0);
        let peak = f(&doc["top"][0]["objective"]) / 0.02;
        assert!(peak > 0.25 && peak < 0.25 * 1.04, "{backend}: {peak}");
    }
    rejects(&["sweep", "--dashpot", "0.02"], "--dashpot", "0.02");
    rejects(&["sweep", "--dashpot", "1.5,1"], "--dashpot", "1.5");
    rejects(&["sweep", "--dashpot", "0.02,nan"], "--dashpot", "nan");
    rejects(
        &["sweep", "--support-stiffness", "5"],
        "--support-stiffness",
        "5",
    );
    rejects(
        &["sweep", "--device", "viscous", "--support-stiffness", "0"],
        "--support-stiffness",
        "0",
    );
    rejects(
        &[
            "sweep",
            "--dashpot",
            "0.02,1",
            "--bending-xi",
            "100",
            "--ends",
            "clamped",
        ],
        "--dashpot",
        "--bending-xi",
    );
}

#[test]
fn a_sweep_solves_every_point_of_a_heavily_damped_tmd() {
    // η ≥ 550 put the damper's slow real root −ν/(η + √(η² − 1)) within 10⁻³ of the origin,
    // where the point solver took it for the trivial root S = 0: every point failed, though
    // `modes` and `run` solved the same design. The documented range of η runs to 10⁴.
    for backend in ["cpu", "gpu"] {
        let doc = json_of(&[
            "sweep",
            "--position",
            "0.3:0.5:3",
            "--mass-ratio",
            "0.005:0.1:3",
            "--freq-ratio",
            "1",
            "--damping-ratio",
            "log:300:10000:6",
            "--backend",
            backend,
            "--json",
            "--quiet",
        ]);
        assert_eq!(doc["failed_points"], 0, "{backend}");
        assert_eq!(doc["points"], 54, "{backend}");
        let top = &doc["top"][0];
        assert_eq!(top["verified"], true, "{backend}");
        assert!((f(&top["zeta"][0]) - 1.0).abs() < 1e-12, "{backend}: {top}");
    }
}

#[test]
fn a_long_sweep_says_how_far_it_is_where_stderr_is_no_terminal() {
    // A sweep in a batch job (stderr to a file) printed nothing for an hour: it now writes a
    // plain line at intervals (30 s; 0.2 s here), and --quiet keeps it quiet.
    let sweep = |quiet: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_cabledamp"));
        c.args([
            "sweep",
            "--position",
            "0.02:0.5:60",
            "--mass-ratio",
            "0.005:0.1:10",
            "--freq-ratio",
            "0.8:1.2:40",
            "--damping-ratio",
            "log:0.01:1:40",
            "--backend",
            "cpu",
        ]);
        if quiet {
            c.arg("--quiet");
        }
        let out = c.env("CABLEDAMP_PROGRESS_EVERY_S", "0.2").output().unwrap();
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let err = sweep(false);
    assert!(
        err.lines()
            .any(|l| l.starts_with("sweep: ") && l.contains(" of 960000 (")),
        "{err}"
    );
    assert!(!sweep(true).contains(" of 960000 ("));
}

#[test]
fn json_documents_carry_their_warnings() {
    // Round 2, item 19: --quiet hid a result-quality warning and the JSON had no `warnings`.
    let sweep = json_of(&[
        "sweep",
        "--position",
        "0.5",
        "--mass-ratio",
        "0.02",
        "--freq-ratio",
        "1",
        "--damping-ratio",
        "0.1",
        "--backend",
        "cpu",
        "--json",
        "--quiet",
    ]);
    assert!(
        sweep["warnings"].as_array().unwrap().is_empty(),
        "{}",
        sweep["warnings"]
    );
    let run = json_of(&["run", "--backend", "cpu", "--json", "--quiet"]);
    assert!(run["warnings"].is_array(), "{run}");
    for args in [
        vec!["modes", "--json"],
        vec!["frf", "--json"],
        vec![
            "bench",
            "--json",
            "--points",
            "2000",
            "--backend",
            "cpu",
            "--rounds",
            "1",
        ],
    ] {
        let doc = json_of(&args);
        assert!(
            doc["warnings"].as_array().is_some_and(|w| w.is_empty()),
            "{args:?}: {doc}"
        );
    }
}

#[test]
fn numbers_are_written_in_one_short_format() {
    // Round 2, item 22: a mode at a node (ζ ≈ 5e-35) was written as 50 characters of zeros in
    // the field CSV; every number is now exact and short (scientific below 1e-4).
    let out = Command::new(env!("CARGO_BIN_EXE_cabledamp"))
        .args([
            "sweep",
            "--position",
            "0.5",
            "--mass-ratio",
            "0.02",
            "--freq-ratio",
            "1",
            "--damping-ratio",
            "0.1",
            "--backend",
            "cpu",
            "--quiet",
            "--field",
            "-",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let csv = String::from_utf8_lossy(&out.stdout);
    let row = csv.lines().nth(1).unwrap();
    assert!(row.split(',').all(|v| v.len() <= 24), "{row}");
    assert!(row.contains("e-"), "{row}");
    // Item 23: simulate's help and its unknown-law message list `active`, which runs.
    let help = Command::new(env!("CARGO_BIN_EXE_cabledamp"))
        .args(["simulate", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains("active (the ideal actuator"), "{help}");
    assert!(!help.contains("refused for now"), "{help}");
}

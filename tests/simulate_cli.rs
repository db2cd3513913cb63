//! `cabledamp simulate` end to end: the laboratory cable's laws compared, batches, white
//! noise's energy balance, a free decay beside its prediction, and bad input.

use crate::cli::{cabledamp, case_path};

/// `simulate RESULT` under 10 N RMS of white noise at the lab's shaker for `seconds`.
fn lab_white_noise<'a>(result: &'a str, seconds: &'a str) -> Vec<&'a str> {
    vec![
        "simulate",
        result,
        "--excitation",
        "white-noise",
        "--load-position-m",
        "0.79",
        "--force-n",
        "10",
        "--duration-s",
        seconds,
    ]
}

fn lab_result(dir: &std::path::Path) -> String {
    let out = dir.join("lab");
    let o = cabledamp(&[
        "run",
        &case_path("lab-semiactive"),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--backend",
        "cpu",
    ]);
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    out.join("result.json").display().to_string()
}

#[test]
fn on_the_lab_cable_active_beats_semi_active_beats_passive() {
    // The dissertation's Table 3-1 comparison on the same white noise at the shaker
    // (four seeds of 10 s, σ_disp averaged per law): the ideal actuator below the
    // clipped-LQG semi-active damper, below the MR damper at 0 A, below the optimal
    // viscous damper; the semi-active force the largest of the four.
    let dir = tempfile::tempdir().unwrap();
    let result = lab_result(dir.path());
    let sim = |extra: &[&str]| -> serde_json::Value {
        let base = [
            &lab_white_noise(&result, "10")[..],
            &["--batch", "--seeds", "1,2,3,4", "--json", "--quiet"][..],
        ]
        .concat();
        let o = cabledamp(&[&base[..], extra].concat());
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let doc = sim(&["--control", "active,clipped-lqg,passive-off,lyapunov"]);
    let viscous = sim(&["--mr-model", "viscous"]);
    let mean = |d: &serde_json::Value, control: &str, key: &str| -> f64 {
        let runs: Vec<f64> = d["runs"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| r["control"].as_str().unwrap().starts_with(control))
            .map(|r| r[key].as_f64().unwrap())
            .collect();
        assert_eq!(runs.len(), 4, "{control}: one run per seed");
        runs.iter().sum::<f64>() / 4.0
    };
    let [active, clipped, mr0, optimal_viscous] = [
        mean(&doc, "active", "sigma_disp_m"),
        mean(&doc, "clipped-lqg", "sigma_disp_m"),
        mean(&doc, "passive", "sigma_disp_m"),
        mean(&viscous, "passive", "sigma_disp_m"),
    ];
    eprintln!(
        "lab mean sigma_disp (mm): active {:.4}, clipped {:.4}, MR 0 A {:.4}, viscous {:.4}",
        1e3 * active,
        1e3 * clipped,
        1e3 * mr0,
        1e3 * optimal_viscous
    );
    assert!(active < clipped, "active {active} vs clipped {clipped}");
    assert!(clipped < mr0, "clipped {clipped} vs MR 0 A {mr0}");
    assert!(
        mr0 < optimal_viscous,
        "MR 0 A {mr0} vs viscous {optimal_viscous}"
    );
    let clipped_force = mean(&doc, "clipped-lqg", "rms_force_n");
    for other in [
        mean(&doc, "active", "rms_force_n"),
        mean(&doc, "passive", "rms_force_n"),
        mean(&viscous, "passive", "rms_force_n"),
    ] {
        assert!(clipped_force > other, "{clipped_force} vs {other}");
    }
    for r in doc["runs"].as_array().unwrap() {
        assert!(r["energy_balance"].as_f64().unwrap().abs() < 0.01, "{r}");
    }
}

#[test]
fn a_batch_runs_every_combination_and_matches_single_runs() {
    let dir = tempfile::tempdir().unwrap();
    let result = lab_result(dir.path());
    let out = dir.path().join("batch");
    let common = [
        "simulate",
        &result,
        "--mr-model",
        "bingham",
        "--yield-force-n",
        "60",
        "--duration-s",
        "2",
        "--json",
        "--quiet",
    ];
    let batch = [
        "--batch",
        "--amplitudes-m",
        "0.005,0.02",
        "--currents-a",
        "0,1",
        "--control",
        "passive,passive-off",
        "--out",
        out.to_str().unwrap(),
    ];
    let o = cabledamp(&[&common[..], &batch[..]].concat());
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let runs = doc["runs"].as_array().unwrap();
    // 2 amplitudes × (passive at 0 and 1 A, passive-off once: it takes no current).
    assert_eq!(runs.len(), 6, "{doc}");
    let csv = std::fs::read_to_string(out.join("batch.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7, "{csv}");
    assert!(!out.join("history-1.csv").exists());
    // Each run is the run a single command gives with the same values.
    let r = runs
        .iter()
        .find(|r| r["batch"]["amplitude_m"] == 0.02 && r["batch"]["current_a"] == 1.0)
        .unwrap();
    assert_eq!(r["control"], "passive 1 A");
    let one = cabledamp(
        &[
            &common[..],
            &[
                "--amplitude-m",
                "0.02",
                "--current-a",
                "1",
                "--control",
                "passive",
            ][..],
        ]
        .concat(),
    );
    assert_eq!(
        one.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&one.stderr)
    );
    let single: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
    let s = &single["runs"][0];
    assert!(s.get("batch").is_none());
    for key in [
        "sigma_disp_m",
        "peak_force_n",
        "max_stroke_m",
        "energy_dissipated_j",
    ] {
        assert_eq!(r[key], s[key], "{key}");
    }
    // Lists need --batch, and each list its excitation.
    for bad in [
        &["--amplitudes-m", "0.01,0.02"][..],
        &["--batch", "--seeds", "1,2"][..],
        &["--batch", "--forces-n", "1,2"][..],
        &["--batch", "--amplitudes-m", "0.01,-1"][..],
        &["--batch", "--amplitudes-m", "0.01,nan"][..],
    ] {
        let o = cabledamp(&[&common[..], bad].concat());
        assert_eq!(
            o.status.code(),
            Some(2),
            "{bad:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

#[test]
fn a_comparison_of_laws_on_white_noise_balances_its_energy() {
    let dir = tempfile::tempdir().unwrap();
    let result = lab_result(dir.path());
    let out = dir.path().join("sim");
    let noise = lab_white_noise(&result, "4");
    let o = cabledamp(
        &[
            &noise[..],
            &[
                "--control",
                "passive-off,passive-on,clipped-lqg,lyapunov",
                "--json",
                "--quiet",
                "--out",
                out.to_str().unwrap(),
            ][..],
        ]
        .concat(),
    );
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for r in runs {
        for key in [
            "sigma_disp_m",
            "peak_disp_m",
            "rms_force_n",
            "peak_force_n",
            "max_stroke_m",
            "energy_dissipated_j",
        ] {
            assert!(r[key].as_f64().unwrap().is_finite(), "{key}: {r}");
        }
        assert!(r["energy_balance"].as_f64().unwrap().abs() < 0.01, "{r}");
        // The element only dissipates, and the clipped law never asks it for a force
        // that is not dissipative.
        assert!(r["energy_dissipated_j"].as_f64().unwrap() > 0.0);
        assert_eq!(r["non_dissipative_commands"], 0, "{r}");
    }
    // The same excitation: the off and on coils differ, and more friction moves less.
    assert!(runs[1]["max_stroke_m"].as_f64() < runs[0]["max_stroke_m"].as_f64());
    for f in ["simulate.json", "history-1.csv", "time-history.svg"] {
        assert!(out.join(f).exists(), "{f}");
    }
}

#[test]
fn free_decay_reports_decay_and_prediction() {
    let dir = tempfile::tempdir().unwrap();
    let result = lab_result(dir.path());
    let doc = crate::cli::json_of(&[
        "simulate",
        &result,
        "--mr-model",
        "bingham",
        "--yield-force-n",
        "20",
        "--amplitude-m",
        "0.02",
        "--duration-s",
        "3",
        "--json",
        "--quiet",
    ]);
    let run = &doc["runs"][0];
    assert!(run["decay"].as_array().unwrap().len() > 5);
    assert!(!run["predicted"].as_array().unwrap().is_empty());
    assert!(run["decay"][0]["zeta"].as_f64().unwrap() > 0.0);
}

#[test]
fn bad_simulate_input_exits_2_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let result = lab_result(dir.path());
    let out = dir.path().join("never");
    for (args, flag) in [
        (vec!["--control", "magic"], "lyapunov, active)"),
        (
            vec![
                "--excitation",
                "stepped-sine",
                "--from-hz",
                "12",
                "--to-hz",
                "8",
            ],
            "--from-hz",
        ),
        (
            vec!["--excitation", "stepped-sine", "--steps", "1"],
            "--steps",
        ),
        (vec!["--steps", "5"], "--steps"),
        (vec!["--duration-s", "nan"], "--duration-s"),
        (vec!["--duration-s", "-1"], "--duration-s"),
        (
            vec!["--load-position-m", "7.16", "--excitation", "harmonic"],
            "--load-position-m",
        ),
        (vec!["--force-n", "5"], "--force-n"),
        (
            vec!["--mr-model", "viscous", "--yield-force-n", "3"],
            "--yield-force-n",
        ),
        (vec!["--shapes", "100000"], "--shapes"),
        (vec!["--duration-s", "3000"], "--duration-s"),
        // A law named twice; more histories than --out keeps.
        (vec!["--control", "passive-off,passive-off"], "--control"),
        (
            vec![
                "--control",
                "passive,passive-off,passive-on,lyapunov,clipped-lqg,active",
                "--duration-s",
                "2000",
            ],
            "--control",
        ),
        // A current above the [mr] element's levels (its table was held, labelled 50 A);
        // a law that switches a coil on an element without one.
        (vec!["--current-a", "50"], "--current-a"),
        (vec!["--batch", "--currents-a", "0.1,7"], "--currents-a"),
        (
            vec!["--mr-model", "viscous", "--control", "passive,lyapunov"],
            "--control lyapunov",
        ),
        // Shorter than one output sample.
        (vec!["--duration-s", "0.001"], "--duration-s"),
        // A mode the Galerkin basis has no shape for.
        (vec!["--mode", "25"], "--mode"),
        // A release far outside the small-displacement model.
        (vec!["--amplitude-m", "100"], "--amplitude-m"),
        // A dashpot too stiff for the explicit integrator, refused before it runs.
        (
            vec!["--mr-model", "viscous", "--mr-c0-n-s-per-m", "1e9"],
            "viscous coefficient",
        ),
    ] {
        let mut all = vec![
            "simulate",
            result.as_str(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ];
        all.extend(args.iter().copied());
        let o = cabledamp(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?}: no partial output");
    }
    // A free decay too short for two cycles writes its output without the decay plot.
    let short = dir.path().join("short");
    let o = cabledamp(&[
        "simulate",
        result.as_str(),
        "--duration-s",
        "0.05",
        "--out",
        short.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("zeta-amplitude.svg left out"), "{err}");
    assert!(short.join("simulate.json").exists() && !short.join("zeta-amplitude.svg").exists());
    // The refusals say it once (the integrator's error was printed twice).
    let o = cabledamp(&[
        "simulate",
        result.as_str(),
        "--mr-model",
        "viscous",
        "--mr-c0-n-s-per-m",
        "1e9",
        "--quiet",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.matches("viscous coefficient").count(), 1, "{err}");
    // A load 1e-7 to 1e-10 m from the device (2.01 m) is applied at the device (a panic
    // in the Galerkin model's Cholesky factor before).
    for load in ["2.0100001", "2.01000001", "2.0100000001"] {
        let o = cabledamp(&[
            "simulate",
            result.as_str(),
            "--excitation",
            "harmonic",
            "--load-position-m",
            load,
            "--duration-s",
            "0.5",
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{load}: {err}");
        assert!(err.contains("applied at the device"), "{load}: {err}");
    }
    // A case with a free design is refused.
    let o = cabledamp(&["simulate", &case_path("example-mid-span"), "--quiet"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("free"));
}

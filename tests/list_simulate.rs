//! A device list in the time domain against its amplitude study: a decay released from the
//! element's damped nonlinear mode beside other devices (the orbit's state at t = 0, the
//! other devices' internal states included) follows the study's prediction, which the time
//! domain integrates independently (the Galerkin cable with every device, the slider
//! stepped by the integrator; the prediction is harmonic balance on the condensed model).

use crate::cli::{cabledamp, case_path};

/// `simulate INPUT --json` of a passive free decay of mode 1 at `amplitude_m` with a Bingham
/// element (`yield_n`, `c0`, 1 A) released `from` a mode: the first run's document.
fn decay(
    input: &str,
    (yield_n, c0): (f64, f64),
    amplitude_m: f64,
    from: &str,
) -> serde_json::Value {
    let o = cabledamp(&[
        "simulate",
        input,
        "--mr-model",
        "bingham",
        "--yield-force-n",
        &yield_n.to_string(),
        "--mr-c0-n-s-per-m",
        &c0.to_string(),
        "--current-a",
        "1",
        "--excitation",
        "free-decay",
        "--mode",
        "1",
        "--amplitude-m",
        &amplitude_m.to_string(),
        "--duration-s",
        "30",
        "--release",
        from,
        "--json",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let run = doc["runs"][0].clone();
    assert!(
        run["energy_balance"].as_f64().unwrap().abs() < 1e-6,
        "{}",
        run["energy_balance"]
    );
    run
}

/// (amplitude m, the decay's ζ over the prediction's) per cycle, where both are given.
fn ratios(run: &serde_json::Value) -> Vec<(f64, f64)> {
    let predicted: Vec<(f64, f64)> = run["predicted"]
        .as_array()
        .expect("a prediction")
        .iter()
        .map(|p| {
            (
                p["amplitude_m"].as_f64().unwrap(),
                p["zeta"].as_f64().unwrap(),
            )
        })
        .collect();
    run["decay"]
        .as_array()
        .expect("a decay")
        .iter()
        .filter_map(|p| {
            let a = p["amplitude_m"].as_f64().unwrap();
            let want = predicted.iter().find(|q| q.0 == a)?.1;
            Some((a, p["zeta"].as_f64().unwrap() / want))
        })
        .collect()
}

/// A friction TMD (2 %, 0.3 L, tuned to mode 1) with a 1 % TMD beside it at mid-span tuned
/// between modes 1 and 2 (ν 1.3, η 0.1), which mode 1 swings 2.4 times the cable's motion.
const TWO_TMDS: &str = "name = \"two-tmds\"\n[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ndiameter_m = 0.225\n\n[[devices]]\nkind = \"tmd\"\nposition = 0.3\nmass_ratio = 0.02\nfreq_ratio = 0.95\ndamping_ratio = 0.08\n\n[[devices]]\nkind = \"tmd\"\nposition = 0.5\nmass_ratio = 0.01\nfreq_ratio = 1.3\ndamping_ratio = 0.1\n";

#[test]
fn a_release_beside_a_tuned_mass_starts_the_mass_on_the_orbit() {
    // Released from the nonlinear mode at 0.4 m (pure friction, 500 N): the decay follows the
    // prediction from its first cycle. The other TMD's mass starts where the orbit has it
    // (y = H(s)·v per harmonic); started at rest with the cable instead, the first cycle
    // read 0.916 of the prediction and the next ones beat (measured). Measured here: the
    // first three cycles 0.994–0.999, every cycle above 0.07 m (1.2 times the lock-up)
    // 0.976–0.999.
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("two-tmds.toml");
    std::fs::write(&input, TWO_TMDS).unwrap();
    let run = decay(input.to_str().unwrap(), (500.0, 0.0), 0.4, "nonlinear-mode");
    let r = ratios(&run);
    eprintln!("decay/predicted: {r:?}");
    assert!(r.len() >= 10, "{r:?}");
    assert!(r[..3].iter().all(|(_, q)| (q - 1.0).abs() < 0.02), "{r:?}");
    assert!(
        r.iter()
            .filter(|(a, _)| *a > 0.08)
            .all(|(_, q)| (q - 1.0).abs() < 0.04),
        "{r:?}"
    );
}

#[test]
fn a_release_on_another_mode_s_orbit_is_said() {
    // Two TMDs both tuned to mode 1 (the friction TMD of TWO_TMDS and a 1 % one at 0.6 L, ν 1,
    // η 0.05) split it into three close modes: released from the nonlinear mode at 0.4 m the
    // orbit found is another's than the predicted mode's (measured: 0.75 times its energy at
    // the release amplitude, the decay 4.4 times the prediction), and the run says so. On
    // the predicted mode's orbit (TWO_TMDS itself) it does not.
    let dir = tempfile::tempdir().unwrap();
    let warned = |text: &str, name: &str| {
        let input = dir.path().join(name);
        std::fs::write(&input, text).unwrap();
        let run = decay(input.to_str().unwrap(), (500.0, 0.0), 0.4, "nonlinear-mode");
        run["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("another mode's orbit"))
    };
    let same_mode = TWO_TMDS
        .replace("position = 0.5", "position = 0.6")
        .replace("freq_ratio = 1.3", "freq_ratio = 1.0")
        .replace("damping_ratio = 0.1\n", "damping_ratio = 0.05\n");
    assert!(same_mode.contains("freq_ratio = 1.0\ndamping_ratio = 0.05"));
    assert!(warned(&same_mode, "same-mode.toml"));
    assert!(!warned(TWO_TMDS, "two-tmds.toml"));
}

#[test]
fn beside_the_anchorage_damper_a_decay_from_the_nonlinear_mode_follows_the_study() {
    // The fixed TMD-MR beside the anchorage damper (cases/systems), 500 N and C0 100 N·s/m at
    // 1 A, released from its nonlinear mode at 0.45 m: above the end of the orbit followed
    // from above (0.15 m) the decay keeps 1.054–1.055 of the prediction (safe side); without
    // the lag correction beside other devices the prediction read the steady orbit's ζ
    // instead, 25–48 % below a decay from the shipped case's design. From the linear mode
    // the first cycles swing about it.
    let input = case_path("systems/tmd-plus-anchorage-viscous");
    let run = decay(&input, (500.0, 100.0), 0.45, "nonlinear-mode");
    let r = ratios(&run);
    eprintln!("decay/predicted: {r:?}");
    let above: Vec<f64> = r.iter().filter(|(a, _)| *a > 0.2).map(|p| p.1).collect();
    assert!(above.len() >= 3, "{r:?}");
    assert!(above.iter().all(|q| (q - 1.0).abs() < 0.08), "{r:?}");
}

#[test]
fn the_adaptive_law_runs_a_device_list_on_its_own_schedule() {
    // The shipped TMD-MR beside the anchorage damper: `--control adaptive` takes the current
    // schedule of the list's own amplitude study (spec.json's `amplitude.schedule`, the
    // element among the others) and switches down it as the decay falls through its bands.
    // Measured: 2 A from the release at 0.45 m, 1 A below about 0.38 m, 0.5 A below 0.19 m
    // (2 A again once stuck below 0.063 m); the decay keeps sliding to 0.07 m where 1 A
    // alone sticks at 0.146 m.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    crate::cli::succeeds(&[
        "run",
        &case_path("tmd-plus-anchorage-viscous"),
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    let spec = crate::cli::read_json(&out.join("spec.json"));
    let bands: Vec<(f64, f64)> = spec["amplitude"]["schedule"]
        .as_array()
        .expect("a schedule")
        .iter()
        .map(|b| {
            (
                b["to_m"].as_f64().unwrap(),
                b["current_a"].as_f64().unwrap(),
            )
        })
        .collect();
    let fy = spec["devices"][0]["mr"]["yield_force_n"].as_f64().unwrap();
    let sim = dir.path().join("sim");
    let result = out.join("result.json");
    crate::cli::succeeds(&[
        "simulate",
        result.to_str().unwrap(),
        "--mr-model",
        "bingham",
        "--yield-force-n",
        &fy.to_string(),
        "--mr-c0-n-s-per-m",
        "100",
        "--current-a",
        "1",
        "--control",
        "passive,adaptive",
        "--excitation",
        "free-decay",
        "--amplitude-m",
        "0.45",
        "--duration-s",
        "20",
        "--quiet",
        "--out",
        sim.to_str().unwrap(),
    ]);
    let doc = crate::cli::read_json(&sim.join("simulate.json"));
    let runs = doc["runs"].as_array().unwrap();
    for r in runs {
        assert!(r["energy_balance"].as_f64().unwrap().abs() < 1e-6, "{r}");
        assert!(r["min_element_work_j"].as_f64().unwrap() >= 0.0, "{r}");
    }
    // The currents in the order the law switched to them, from the history.
    let history = std::fs::read_to_string(sim.join("history-2.csv")).unwrap();
    let mut lines = history.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "current_a").unwrap();
    let mut used: Vec<f64> = Vec::new();
    for line in lines {
        let c: f64 = line.split(',').nth(col).unwrap().parse().unwrap();
        if used.last() != Some(&c) {
            used.push(c);
        }
    }
    // Down the schedule from the band of 0.45 m: each switch to the next band's current.
    let band = |a: f64| {
        bands
            .iter()
            .position(|b| a <= b.0)
            .unwrap_or(bands.len() - 1)
    };
    let from = band(0.45);
    let expected: Vec<f64> = (0..=from).rev().map(|i| bands[i].1).collect();
    let mut dedup = expected.clone();
    dedup.dedup();
    assert!(used.len() >= 3, "the law switched {used:?}");
    assert_eq!(used, dedup[..used.len()].to_vec(), "schedule {bands:?}");
    // Switching down keeps the element sliding below the passive law's lock-up.
    let last = |r: &serde_json::Value| {
        r["decay"].as_array().unwrap().last().unwrap()["amplitude_m"]
            .as_f64()
            .unwrap()
    };
    assert!(
        last(&runs[1]) < 0.8 * last(&runs[0]),
        "adaptive {} against passive {}",
        last(&runs[1]),
        last(&runs[0])
    );
}

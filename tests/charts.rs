//! `cabledamp charts`: the charts read at random points against direct runs, their files,
//! the viscous universal curve against Krenk and docs/model.md §8, and bad input.

use crate::cli::{cabledamp, json_of};
use serde_json::Value;
use std::f64::consts::PI;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Bilinear interpolation in (log μ, r1) of the chart entries of (mode, λ²).
fn interpolate(tmd: &[Value], mode: u64, lambda2: f64, mu: f64, r1: f64) -> f64 {
    let chart: Vec<&Value> = tmd
        .iter()
        .filter(|e| e["mode"] == mode && f(&e["lambda2"]) == lambda2)
        .collect();
    let axis = |key: &str| {
        let mut v: Vec<f64> = chart.iter().map(|e| f(&e[key])).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (mus, rs) = (axis("mass_ratio"), axis("position"));
    let find = |v: &[f64], x: f64, g: &dyn Fn(f64) -> f64| {
        let i = v.windows(2).position(|w| x >= w[0] && x <= w[1]).unwrap();
        (i, (g(x) - g(v[i])) / (g(v[i + 1]) - g(v[i])))
    };
    let (i, t) = find(&mus, mu, &|x| x.ln());
    let (j, s) = find(&rs, r1, &|x| x);
    let at = |a: usize, b: usize| {
        f(&chart
            .iter()
            .find(|e| f(&e["mass_ratio"]) == mus[a] && f(&e["position"]) == rs[b])
            .unwrap()["zeta"])
    };
    (1.0 - t) * (1.0 - s) * at(i, j)
        + t * (1.0 - s) * at(i + 1, j)
        + (1.0 - t) * s * at(i, j + 1)
        + t * s * at(i + 1, j + 1)
}

/// Bare frequency of mode 1 at λ² (Irvine: tan(Ω/2) = Ω/2 − (4/λ²)(Ω/2)³, S = jΩ/π), by
/// bisection; 1 for the taut string.
fn bare_mode1(lambda2: f64) -> f64 {
    if lambda2 == 0.0 {
        return 1.0;
    }
    let g = |w: f64| (w / 2.0).tan() - w / 2.0 + 4.0 / lambda2 * (w / 2.0).powi(3);
    let (mut a, mut b) = (PI + 1e-9, 3.0 * PI - 1e-9);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if g(a).signum() == g(m).signum() {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b) / PI
}

#[test]
fn the_tmd_chart_read_at_random_points_agrees_with_run_within_two_percent() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("charts");
    let doc = json_of(&[
        "charts",
        "--device",
        "tmd",
        "--modes",
        "1",
        "--lambda2",
        "0,1",
        "--backend",
        "cpu",
        "--quiet",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let tmd = doc["tmd"].as_array().unwrap();
    assert_eq!(tmd.len(), 2 * 10 * 13);
    assert!(f(&doc["points"]) > 0.0 && f(&doc["seconds"]) > 0.0);
    for e in tmd {
        for key in [
            "zeta",
            "freq_ratio",
            "damping_ratio",
            "mass_ratio",
            "position",
        ] {
            assert!(f(&e[key]).is_finite(), "{e}");
        }
    }
    // Random points (a fixed LCG: the same every run) off the grid.
    let mut state: u64 = 0x2026_1217;
    let mut draw = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for k in 0..4 {
        let lambda2 = if k % 2 == 0 { 0.0 } else { 1.0 };
        let mu = 0.003 * (0.08f64 / 0.003).powf(draw());
        let r1 = 0.06 + 0.4 * draw();
        let chart = interpolate(tmd, 1, lambda2, mu, r1);
        let w = bare_mode1(lambda2);
        let case = format!(
            "name = \"point\"\n[cable]\nlambda2 = {lambda2}\n[device]\nkind = \"tmd\"\n[design]\n\
             position = {r1}\nmass_ratio = {mu}\nfreq_ratio = [{}, {}]\ndamping_ratio = [0.0005, 0.8]\n\
             [objective]\nkind = \"max-min-damping\"\nmodes = [0, 1]\n",
            0.55 * w,
            1.15 * w
        );
        let path = dir.path().join(format!("point-{k}.toml"));
        std::fs::write(&path, case).unwrap();
        let run = json_of(&["run", path.to_str().unwrap(), "--backend", "cpu", "--json"]);
        let zeta = f(&run["objective"]["value"]);
        assert!(
            (chart - zeta).abs() <= 0.02 * zeta,
            "λ² = {lambda2}, μ = {mu}, r1 = {r1}: chart {chart} vs run {zeta}"
        );
    }
    // The files: both CSVs' rows, the SVGs, charts.md with the worked example.
    let csv = std::fs::read_to_string(out.join("tmd.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 260);
    let md = std::fs::read_to_string(out.join("charts.md")).unwrap();
    assert!(md.contains("Worked example") && md.contains("tmd-zeta-mode1-lambda2-1.svg"));
    let svg = std::fs::read_to_string(out.join("tmd-zeta-mode1-lambda2-0.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("r1 = 0.500"));
    // The worked example's run meets the requirement it was read for.
    let e = &doc["example"];
    assert!(e["requirement_met"].as_bool().unwrap(), "{e}");
    assert!(f(&e["run_zeta"]) >= f(&e["zeta_required"]), "{e}");
    assert!(
        (f(&e["chart_zeta"]) / f(&e["run_zeta"]) - 1.0).abs() < 0.02,
        "{e}"
    );
}

#[test]
fn the_viscous_universal_curve_follows_krenk_and_sag_removes_it_at_four_pi_squared() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("charts");
    let doc = json_of(&[
        "charts",
        "--device",
        "viscous",
        "--modes",
        "1,2",
        "--lambda2",
        "0,10",
        "--backend",
        "cpu",
        "--quiet",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(doc["tmd"].as_array().unwrap().is_empty());
    let optima = doc["viscous_optima"].as_array().unwrap();
    let optimum = |mode: u64, r1: f64, lambda2: f64| {
        optima
            .iter()
            .find(|o| o["mode"] == mode && f(&o["position"]) == r1 && f(&o["lambda2"]) == lambda2)
            .unwrap_or_else(|| panic!("no optimum for mode {mode}, r1 {r1}, λ² {lambda2}"))
    };
    // docs/model.md §8: max ζ1/r1 = 0.5051 (r1 = 0.01) and 0.5106 (r1 = 0.02) at κ ≈ 1.
    for (r1, peak) in [(0.01, 0.5051), (0.02, 0.5106)] {
        let o = optimum(1, r1, 0.0);
        assert!((f(&o["zeta"]) / r1 - peak).abs() < 5e-4, "{o}");
        assert!((f(&o["kappa"]) - 1.0).abs() < 0.06, "{o}");
        // The antisymmetric mode 2 does not feel sag; the same universal curve.
        let o2 = optimum(2, r1, 10.0);
        assert!((f(&o2["zeta"]) / r1 - peak).abs() < 0.01, "{o2}");
    }
    // Sag lowers mode 1's optimum, to zero at λ² = 4π².
    let taut = f(&optimum(1, 0.02, 0.0)["zeta"]);
    let sag = f(&optimum(1, 0.02, 10.0)["zeta"]);
    assert!(sag < 0.9 * taut, "{sag} vs {taut}");
    let crossover = optima
        .iter()
        .find(|o| {
            o["mode"] == 1
                && f(&o["position"]) == 0.02
                && (f(&o["lambda2"]) - 4.0 * PI * PI).abs() < 1e-9
        })
        .unwrap();
    assert!(f(&crossover["zeta"]) < 1e-4, "{crossover}");
    // The curve points: small r1 follows Krenk's κ/(1 + κ²) within a few per cent.
    for p in doc["viscous"].as_array().unwrap() {
        if p["mode"] == 1 && f(&p["position"]) == 0.01 && f(&p["lambda2"]) == 0.0 {
            let k = f(&p["kappa"]);
            let krenk = k / (1.0 + k * k);
            assert!(
                (f(&p["zeta"]) / 0.01 - krenk).abs() < 0.03 * krenk + 1e-3,
                "{p}"
            );
        }
    }
    assert!(out.join("viscous-universal-mode1-lambda2-0.svg").is_file());
    assert!(out.join("viscous-optimum-mode1.svg").is_file());
}

#[test]
fn bad_chart_input_exits_2_naming_the_flag_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("charts");
    let o = out.to_str().unwrap();
    for (args, needle) in [
        (vec!["--modes", "0"], "--modes"),
        (vec!["--modes", "1,1"], "--modes"),
        (vec!["--lambda2", "-1"], "--lambda2"),
        (vec!["--lambda2", "NaN"], "--lambda2"),
        (vec!["--resolution", "0"], "--resolution"),
        (vec!["--resolution", "inf"], "--resolution"),
        // 3 modes × 6 λ² at resolution 4: 37 440 cells, beyond what one run refines.
        (vec!["--resolution", "4"], "--resolution"),
        (vec!["--device", "beam"], "--device"),
    ] {
        let mut all = vec!["charts", "--out", o];
        all.extend(args.iter());
        let r = cabledamp(&all);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} left {o}");
    }
}

#[test]
fn bending_charts_are_the_tensioned_beams_and_refuse_sag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("charts");
    let doc = json_of(&[
        "charts",
        "--device",
        "viscous",
        "--modes",
        "1",
        "--bending-xi",
        "100",
        "--ends",
        "clamped",
        "--backend",
        "cpu",
        "--quiet",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    // Bending stiffens the cable near the anchorage: a dashpot at ξ·r1 = 1 gives clearly less
    // than the string's 0.5051·r1 and needs a larger κ; far out (ξ·r1 = 10) the loss is small.
    let optima = doc["viscous_optima"].as_array().unwrap();
    let at = |r1: f64| {
        optima
            .iter()
            .find(|o| f(&o["position"]) == r1 && f(&o["lambda2"]) == 0.0)
            .unwrap()
    };
    let near = at(0.01);
    assert!(f(&near["zeta"]) / 0.01 < 0.9 * 0.5051, "{near}");
    assert!(f(&near["kappa"]) > 1.5, "{near}");
    let far = at(0.1);
    assert!(f(&far["zeta"]) / 0.1 > 0.9 * 0.5, "{far}");
    let md = std::fs::read_to_string(out.join("charts.md")).unwrap();
    assert!(md.contains("tensioned beam"), "{md}");
    let r = cabledamp(&[
        "charts",
        "--bending-xi",
        "100",
        "--ends",
        "clamped",
        "--lambda2",
        "0,1",
        "--out",
        dir.path().join("other").to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("--lambda2"));
}

#[test]
fn charts_on_the_gpu_agree_with_the_cpu() {
    let dir = tempfile::tempdir().unwrap();
    let run = |backend: &str| {
        json_of(&[
            "charts",
            "--modes",
            "1,2",
            "--lambda2",
            "0,2",
            "--resolution",
            "0.5",
            "--backend",
            backend,
            "--quiet",
            "--json",
            "--out",
            dir.path().join(backend).to_str().unwrap(),
        ])
    };
    let (cpu, gpu) = (run("cpu"), run("gpu"));
    assert!(
        gpu["backend"].as_str().unwrap().starts_with("gpu"),
        "{}",
        gpu["backend"]
    );
    // The refinement is the same f64 stage from the f32 or f64 grid's best point and the
    // two-mode estimate: every chart value within 2 %, nearly all to 1e-4.
    let (c, g) = (
        cpu["tmd"].as_array().unwrap(),
        gpu["tmd"].as_array().unwrap(),
    );
    assert_eq!(c.len(), g.len());
    let mut close = 0;
    for (a, b) in c.iter().zip(g) {
        assert_eq!((&a["mode"], &a["position"]), (&b["mode"], &b["position"]));
        let (za, zb) = (f(&a["zeta"]), f(&b["zeta"]));
        assert!((za - zb).abs() <= 0.02 * za.max(1e-4), "{a} vs {b}");
        if (za - zb).abs() <= 1e-4 * za.max(1e-4) {
            close += 1;
        }
    }
    assert!(close * 100 >= 95 * c.len(), "{close} of {}", c.len());
    for (a, b) in cpu["viscous"]
        .as_array()
        .unwrap()
        .iter()
        .zip(gpu["viscous"].as_array().unwrap())
    {
        let (za, zb) = (f(&a["zeta"]), f(&b["zeta"]));
        assert!((za - zb).abs() <= 1e-4 * za.max(1e-3), "{a} vs {b}");
    }
}

#[test]
fn a_viscous_damper_on_a_flexible_support_follows_the_series_law() {
    // docs/model.md §9: a dashpot on a support k in series, α = k·a/T: ζ_max ≈ (a/L)·α/(2(1 + α))
    // at κ ≈ α/(1 + α); the exact optimum lies about a/L above. k·L/T = 50 gives α = 0.5
    // at r1 = 0.01 and α = 1 at r1 = 0.02.
    let dir = tempfile::tempdir().unwrap();
    let run_on = |support: &str, name: &str, backend: &str| {
        json_of(&[
            "charts",
            "--device",
            "viscous",
            "--modes",
            "1",
            "--lambda2",
            "0",
            "--support-stiffness",
            support,
            "--backend",
            backend,
            "--quiet",
            "--json",
            "--out",
            dir.path().join(name).to_str().unwrap(),
        ])
    };
    let run = |support: &str, name: &str| run_on(support, name, "cpu");
    let optimum = |doc: &Value, r1: f64| -> (f64, f64) {
        let o = doc["viscous_optima"]
            .as_array()
            .unwrap()
            .iter()
            .find(|o| o["lambda2"] == 0.0 && f(&o["position"]) == r1)
            .unwrap();
        assert_eq!(o["verified"], true, "{o}");
        (f(&o["kappa"]), f(&o["zeta"]) / r1)
    };
    let soft = run("50", "soft");
    for r1 in [0.01, 0.02] {
        let alpha = 50.0 * r1;
        let (kappa, peak) = optimum(&soft, r1);
        let law = alpha / (2.0 * (1.0 + alpha));
        assert!(
            peak > law && peak < law * (1.0 + 2.0 * r1),
            "r1 = {r1}: {peak} vs {law}"
        );
        let at = alpha / (1.0 + alpha);
        assert!(
            (kappa / at - 1.0).abs() < 0.03,
            "r1 = {r1}: κ {kappa} vs {at}"
        );
    }
    // The GPU kernels model the support too (f32): the same curves within 1e-4 of ζ, the
    // same optima (refined on the verified f64 solver).
    let gpu = run_on("50", "soft-gpu", "gpu");
    assert!(
        gpu["backend"].as_str().unwrap().starts_with("gpu"),
        "{}",
        gpu["backend"]
    );
    let (c, g) = (
        soft["viscous"].as_array().unwrap(),
        gpu["viscous"].as_array().unwrap(),
    );
    assert_eq!(c.len(), g.len());
    for (a, b) in c.iter().zip(g) {
        let (za, zb) = (f(&a["zeta"]), f(&b["zeta"]));
        assert!((za - zb).abs() <= 1e-4 * za.max(1e-3), "{a} vs {b}");
    }
    for r1 in [0.01, 0.02] {
        let (x, y) = (optimum(&soft, r1), optimum(&gpu, r1));
        assert!(
            (x.1 - y.1).abs() < 1e-6 && (x.0 / y.0 - 1.0).abs() < 1e-3,
            "{x:?} vs {y:?}"
        );
    }
    // A stiff support is the rigid one: docs/model.md §8's 0.5051 and 0.5106.
    let stiff = run("1e9", "stiff");
    assert!((optimum(&stiff, 0.01).1 - 0.5051).abs() < 1e-4);
    assert!((optimum(&stiff, 0.02).1 - 0.5106).abs() < 1e-4);
}

#[test]
fn a_support_stiffness_the_charts_cannot_use_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("charts");
    let o = out.to_str().unwrap();
    for args in [
        vec!["--support-stiffness", "0"],
        vec!["--support-stiffness", "-5"],
        vec!["--support-stiffness", "NaN"],
        vec!["--support-stiffness", "inf"],
        vec!["--support-stiffness", "1e308"],
        vec!["--support-stiffness", "50", "--device", "tmd"],
        vec![
            "--support-stiffness",
            "50",
            "--bending-xi",
            "100",
            "--ends",
            "clamped",
        ],
    ] {
        let mut all = vec!["charts", "--out", o, "--modes", "1", "--lambda2", "0"];
        all.extend(args.iter());
        let r = cabledamp(&all);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("--support-stiffness"), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} left {o}");
    }
}

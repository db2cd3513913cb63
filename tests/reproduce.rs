//! `cabledamp reproduce`: the dissertation's printed numbers that reproduce do so within the
//! printed precision, the curves are the verified solver's, the GPU draws the same curves,
//! and bad output paths are refused.

use crate::cli::{cabledamp, json_of};
use crate::common::tmd;
use cabledamp::model::{CableModel, Closed, Device};
use cabledamp::roots::solve_modes;
use serde_json::Value;
use std::path::Path;

/// Every published number that reproduces (item id, quantity, printed value): tables first,
/// then numbers the text quotes. Each must agree within half a unit of its last printed digit.
const REPRODUCED: &[(&str, &str, f64)] = &[
    (
        "Table 5-2 strategy one, mode 1",
        "ζ1 at the printed optimum K/K0 = 1.23 (%)",
        6.94,
    ),
    (
        "Table 5-2 strategy one, mode 7",
        "ζ7 at the printed optimum K/K0 = 11.1 (%)",
        0.22,
    ),
    (
        "Table 5-3 second mode tuning, mode 2",
        "ζ2 at the printed optimum K/K0 = 4 (%)",
        5.52,
    ),
    ("Table 5-3 first mode tuning, mode 2", "ζ2 (%)", 0.0),
    (
        "Table 5-4 mode 1, μ = 5 %, first mode tuning",
        "ζ1 (%)",
        6.39,
    ),
    (
        "Table 5-4 mode 2, μ = 5 %, first mode tuning",
        "ζ2 (%)",
        0.0,
    ),
    (
        "Table 5-4 mode 2, μ = 20 %, first mode tuning",
        "ζ2 (%)",
        0.0,
    ),
    (
        "Table 5-4 mode 3, μ = 5 %, second mode tuning",
        "ζ3 (%)",
        1.05,
    ),
    (
        "Table 5-4 mode 1, μ = 20 %, second mode tuning",
        "ζ1 (%)",
        0.26,
    ),
    (
        "Table 5-5 first mode tuning, mode 3",
        "ζ3 at the printed optimum ξ = 1 (%)",
        2.75,
    ),
    (
        "Table 5-5 second mode tuning, mode 2",
        "ζ2 at the printed optimum ξ = 0.3 (%)",
        6.86,
    ),
    ("Table 5-6", "ω0 = (π/L)√(T/m) (rad/s)", 7.08),
    ("Table 8-2", "ω0 (rad/s)", 7.08),
    (
        "§5.3",
        "η above which the roots are over-damped (real)",
        0.963,
    ),
    ("§5.6 (5-30)", "mass parameter m/(ρD²)", 1747.0),
    ("§5.6 (5-30)", "required ζ for Sc = 10 (%)", 0.57),
    ("§5.6 (5-31)", "TMD mass M = 0.02·mL (kg)", 212.2),
    (
        "§5.6 (5-32)",
        "stiffness as printed: M = 212.2 kg, π = 3.14159, T = 3.017e6 N (N/m)",
        6403.3,
    ),
    (
        "§6.5 (Fig. 6-3)",
        "peak |v| with the TMD over the bare peak (%)",
        9.12,
    ),
    (
        "§6.5 (Fig. 6-3)",
        "split peak 1 (rad/s, with ω_c1 = 64.01 rad/s)",
        58.38,
    ),
    (
        "§6.5 (Fig. 6-3)",
        "split peak 2 (rad/s, with ω_c1 = 64.01 rad/s)",
        69.30,
    ),
    ("§6.5", "tuning ρ of the lowest peak ratio", 0.96),
    (
        "§6.5",
        "third-mode peak with the TMD over the bare one (%)",
        49.0,
    ),
    ("Fig. 7-5(a)", "peak ζ1 over r_m", 0.044),
    ("Fig. 7-5(a)", "ζ1 at r_m = 0.2", 0.031),
    (
        "Fig. 7-6(a)",
        "ω_c1/ω0 of the basic cable (λ² = 0.012)",
        1.00049,
    ),
    ("Fig. 7-7(a)", "maximum ζ2", 0.013),
    ("Fig. 7-7(a)", "η of the maximum ζ2", 0.7),
    ("Fig. 7-8(a)", "peaks of the ζ2 curve", 2.0),
    ("Fig. 7-8(b)", "peaks of the ζ2 curve", 2.0),
    ("§8.5 (8-13)", "required ζ for Sc = 10 (%)", 0.57),
    (
        "§8.5.1 (Fig. 8-2(a))",
        "lower end of the r1·ξ range, read as ξ = C_v/(mLω0)",
        0.032,
    ),
    (
        "§8.5.1 (Fig. 8-2(a))",
        "upper end of the r1·ξ range, read as ξ = C_v/(mLω0)",
        0.32,
    ),
    ("§8.5.2 (8-15)", "TMD mass (kg)", 212.2),
    (
        "§8.5.2 (8-16)",
        "TMD stiffness as printed: M = 212.2 kg, π = 3.14159 (N/m)",
        10648.2,
    ),
];

/// Numbers the text gives as "about", "close to" or "almost", with the tolerance the item
/// states, and one printed optimum whose single printed digit makes half a unit 0.5.
const ROUGH: &[(&str, &str)] = &[
    (
        "Fig. 7-4(a)",
        "damper-mode ζ0 near the end (r1 = 0.02), \"close to the damper damping ratio 0.1\"",
    ),
    (
        "Fig. 8-5(a)",
        "peak ζ1 of the TMD over the viscous damper's peak, \"almost 5 times\"",
    ),
    ("§8.5.2", "TMD damping coefficient at η = 0.14 (N·s/m)"),
    ("Table 5-5 first mode tuning, mode 3", "ξ of the maximum ζ3"),
];

/// Known errors of the dissertation (docs/model.md §8): reported, and not called agreement.
const REPORTED_WRONG: &[(&str, &str)] = &[
    ("Fig. 5-4", "ζ1 at mid-span (%)"),
    (
        "§5.6 (5-32)",
        "stiffness K = M(π/L)²T/m at ν = 1, T = 5.017e6 N (N/m)",
    ),
    (
        "§8.5.1 (Fig. 8-2(a))",
        "lower end of the r1·ξ range giving ζ1 ≥ 0.57 %, ξ = C_v/(2mLω0)",
    ),
    (
        "Table 8-1 λ² = 0.012, TMD at mid-span",
        "reduction ratio r_red at η = 0.15, ω_d/ω_c1 = 0.96",
    ),
];

fn find<'a>(items: &'a [Value], id: &str, quantity: &str) -> &'a Value {
    items
        .iter()
        .find(|i| i["id"] == id && i["quantity"] == quantity)
        .unwrap_or_else(|| panic!("no item {id} / {quantity}"))
}

fn decimals(x: f64) -> i32 {
    (0..6)
        .find(|&d| ((x * 10f64.powi(d)).round() - x * 10f64.powi(d)).abs() < 1e-9)
        .unwrap_or(6)
}

fn run(dir: &Path, backend: &str) -> Value {
    json_of(&[
        "reproduce",
        "--backend",
        backend,
        "--quiet",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ])
}

/// One column of a figure's CSV: (x, y) where y is given.
fn column(dir: &Path, file: &str, name: &str) -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(dir.join(format!("{file}.csv"))).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("{file}: no {name} in {header:?}"));
    lines
        .filter_map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            (!v[k].is_empty()).then(|| (v[0].parse().unwrap(), v[k].parse().unwrap()))
        })
        .collect()
}

#[test]
fn every_reproduced_number_agrees_within_the_printed_precision() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("reproduce");
    let doc = run(&out, "cpu");
    let items = doc["items"].as_array().unwrap();
    assert!(items.len() >= 130, "{}", items.len());
    for &(id, quantity, printed) in REPRODUCED {
        let item = find(items, id, quantity);
        assert_eq!(item["published"].as_f64().unwrap(), printed, "{id}");
        let computed = item["computed"].as_f64().unwrap();
        let half_unit = 0.5 * 10f64.powi(-decimals(printed));
        assert!(
            (computed - printed).abs() <= half_unit * (1.0 + 1e-9),
            "{id} / {quantity}: {computed} against the printed {printed}"
        );
        assert_eq!(item["agrees"], true, "{item}");
    }
    for &(id, quantity) in ROUGH {
        let item = find(items, id, quantity);
        let (c, p, t) = (
            item["computed"].as_f64().unwrap(),
            item["published"].as_f64().unwrap(),
            item["tolerance"].as_f64().unwrap(),
        );
        assert!((c - p).abs() <= t && item["agrees"] == true, "{item}");
    }
    // Nothing else agrees: a new agreement is added to the lists above, a lost one fails.
    let listed = REPRODUCED.len() + ROUGH.len();
    let agreeing = items.iter().filter(|i| i["agrees"] == true).count();
    assert_eq!(agreeing, listed);
    for &(id, quantity) in REPORTED_WRONG {
        let item = find(items, id, quantity);
        assert_eq!(item["agrees"], false, "{item}");
        assert!(!item["note"].as_str().unwrap().is_empty(), "{item}");
    }
    // Every item says what it is, and a value it could not compute is a disagreement.
    for i in items {
        for key in ["id", "quantity", "source"] {
            assert!(!i[key].as_str().unwrap().is_empty(), "{i}");
        }
        if i["computed"].is_null() {
            assert_eq!(i["agrees"], false, "{i}");
        }
    }
    // Every figure panel has its SVG and CSV, and the report lists every item.
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert_eq!(
        doc["figures"].as_u64(),
        Some(cabledamp::study::reproduce::PLOTS as u64)
    );
    for file in [
        "fig-5-04",
        "fig-5-14",
        "fig-6-03",
        "fig-7-01b",
        "fig-7-08b",
        "fig-8-03d",
        "fig-8-06b",
    ] {
        assert!(out.join(format!("{file}.svg")).is_file(), "{file}");
        assert!(out.join(format!("{file}.csv")).is_file(), "{file}");
        assert!(report.contains(&format!("({file}.svg)")), "{file}");
    }
    let table = report
        .split("## Compared numbers")
        .nth(1)
        .and_then(|t| t.split("## Figures").next())
        .unwrap();
    assert_eq!(table.matches("\n| ").count(), items.len() + 1);
    // The index lists every panel, with its numbers or why it has none.
    let index = report.split("## Index of figures").nth(1).unwrap();
    let index = index.split("\n## ").next().unwrap();
    assert_eq!(
        index.matches("\n| Fig. ").count(),
        cabledamp::study::reproduce::PLOTS
    );
    assert!(index.contains("| Fig. 5-5 |") && index.contains("qualitatively"));
    assert!(doc["seconds"].as_f64().unwrap() > 0.0);
}

#[test]
fn the_figures_are_the_verified_solvers_curves() {
    // Independent of the sweep: the verified root finder at a few points of curves that move
    // one slot (Fig. 7-7(a), η), two slots at once (Fig. 5-5, ν and η), the position (Fig.
    // 5-4, with the damper mode) and a viscous damper on a sagging cable (Fig. 8-2(c)).
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    run(&out, "cpu");
    let check = |file: &str, series: &str, k: usize, system: &dyn Fn(f64) -> Closed<f64>| {
        let points = column(&out, file, series);
        assert!(points.len() > 100, "{file}: {}", points.len());
        for &(x, y) in points.iter().step_by(17) {
            let sp = solve_modes(&system(x), k.max(1));
            assert!(sp.verified, "{file} at {x}");
            let mode = if k == 0 { sp.damper() } else { sp.cable(k) };
            let z = mode.unwrap().zeta().unwrap();
            assert!((y - z).abs() < 1e-9, "{file} {series} at {x}: {y} vs {z}");
        }
    };
    let sag = |l2: f64| CableModel::Sag { lambda2: l2 };
    check("fig-7-07a", "Mode 1", 1, &|eta| {
        Closed::new(sag(0.012), tmd(0.02, 1.0, eta), 0.25)
    });
    check("fig-5-05", "Mode 3", 3, &|k| {
        Closed::new(CableModel::Taut, tmd(0.05, k.sqrt(), 0.1 / k.sqrt()), 0.5)
    });
    check("fig-5-04", "Mode 1;2 (damper)", 0, &|r1| {
        Closed::new(CableModel::Taut, tmd(0.05, 1.0, 0.1), r1)
    });
    check("fig-8-02c", "Mode 1", 1, &|x| {
        Closed::new(sag(39.88), Device::Viscous { coef: x / 0.02 }, 0.02)
    });
}

#[test]
fn reproduce_on_the_gpu_draws_the_cpus_curves() {
    let dir = tempfile::tempdir().unwrap();
    let (c, g) = (dir.path().join("cpu"), dir.path().join("gpu"));
    let cpu = run(&c, "cpu");
    let gpu = run(&g, "gpu");
    assert!(
        gpu["backend"].as_str().unwrap().starts_with("gpu"),
        "{}",
        gpu["backend"]
    );
    // The items come from the verified f64 solver on either backend.
    assert_eq!(cpu["items"], gpu["items"]);
    let (mut cells, mut gaps, mut worst) = (0, 0, 0.0f64);
    for entry in std::fs::read_dir(&c).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if !(name.starts_with("fig-") && name.ends_with(".csv")) {
            continue;
        }
        let a = std::fs::read_to_string(c.join(&name)).unwrap();
        let b = std::fs::read_to_string(g.join(&name)).unwrap();
        for (la, lb) in a.lines().zip(b.lines()).skip(1) {
            for (x, y) in la.split(',').zip(lb.split(',')).skip(1) {
                cells += 1;
                match (x.parse::<f64>(), y.parse::<f64>()) {
                    (Ok(x), Ok(y)) => worst = worst.max((x - y).abs()),
                    _ if x.is_empty() != y.is_empty() => gaps += 1,
                    _ => {}
                }
            }
        }
    }
    // f32 on the device against f64: ζ and |S| within 1e-5; a point one backend fails and
    // the other solves is rare.
    assert!(worst < 1e-5, "worst |Δ| = {worst}");
    assert!(gaps * 1000 <= cells, "{gaps} gaps of {cells} cells");
}

#[test]
fn an_output_path_that_is_a_file_exits_2_and_leaves_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("taken");
    std::fs::write(&file, "keep").unwrap();
    let r = cabledamp(&[
        "reproduce",
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        file.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(err.contains("--out"), "{err}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep");
    let r = cabledamp(&[
        "reproduce",
        "--backend",
        "abacus",
        "--out",
        dir.path().join("x").to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(!dir.path().join("x").exists());
}

//! `cabledamp frf` end to end.

use crate::cli::{json_of, rejects, succeeds};

#[test]
fn frf_reproduces_section_6_5() {
    // TMD at mid-span, μ = 0.02, η = 0.1, ν = 1, c̄ = 0.01: 9.1 %, peaks at 0.912 and 1.082.
    let doc = json_of(&[
        "frf",
        "--mass-ratio",
        "0.02",
        "--damping-ratio",
        "0.1",
        "--freq-ratio",
        "1",
        "--cable-damping",
        "0.01",
        "--json",
    ]);
    let ratio = doc["peak_ratio"].as_f64().unwrap();
    assert!((ratio - 0.091).abs() < 0.002, "{ratio}");
    let peaks: Vec<f64> = doc["peaks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_f64().unwrap())
        .collect();
    assert_eq!(peaks.len(), 2, "{peaks:?}");
    assert!(
        (peaks[0] - 0.912).abs() < 0.003 && (peaks[1] - 1.082).abs() < 0.003,
        "{peaks:?}"
    );
    assert!((doc["bare_peak"].as_f64().unwrap() - 1.0).abs() < 1e-3);
}

#[test]
fn frf_of_a_sagging_cable_and_a_viscous_damper() {
    // λ² = 20 puts the first symmetric mode at 1.6 ω0 (Irvine); the device still cuts the peak.
    let sag = json_of(&[
        "frf",
        "--lambda2",
        "20",
        "--position",
        "0.3",
        "--mass-ratio",
        "0.03",
        "--freq-ratio",
        "1.6",
        "--json",
    ]);
    let bare = sag["bare_peak"].as_f64().unwrap();
    assert!(bare > 1.4 && bare < 1.8, "{bare}");
    assert!(sag["peak_ratio"].as_f64().unwrap() < 0.5);
    let viscous = json_of(&[
        "frf",
        "--device",
        "viscous",
        "--position",
        "0.05",
        "--viscous-coef",
        "1.0",
        "--json",
    ]);
    let ratio = viscous["peak_ratio"].as_f64().unwrap();
    // Near Krenk's optimum ξ_v = 1/(2π² r1): ζ ≈ r1/2 = 2.5 % plus the cable's 0.5 %, against
    // 0.5 % alone: the peak falls to about 0.5/3 of the bare one.
    assert!(ratio > 0.12 && ratio < 0.22, "{ratio}");
    assert_eq!(viscous["peaks"].as_array().unwrap().len(), 1);
}

#[test]
fn frf_writes_the_curve_and_the_plot() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("curve.csv");
    let svg = dir.path().join("frf.svg");
    let out = succeeds(&[
        "frf",
        "--mass-ratio",
        "0.02",
        "--curve",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(table.contains("peak response ratio: 9.1"), "{table}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 500);
    let bare_max = rows.iter().map(|r| r[2]).fold(0.0, f64::max);
    let with_max = rows.iter().map(|r| r[1]).fold(0.0, f64::max);
    assert!((with_max / bare_max - 0.0912).abs() < 0.003);
    let doc = std::fs::read_to_string(&svg).unwrap();
    let xml = roxmltree::Document::parse(&doc).unwrap();
    let texts: Vec<&str> = xml
        .descendants()
        .filter_map(|n| n.text())
        .map(str::trim)
        .collect();
    assert!(texts.contains(&"bare cable") && texts.contains(&"with the device"));
    assert!(
        xml.descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .count()
            >= 2
    );
}

#[test]
fn frf_rejects_bad_input_naming_the_flag() {
    rejects(&["frf", "--cable-damping", "0"], "--cable-damping", "0");
    rejects(&["frf", "--cable-damping", "nan"], "--cable-damping", "nan");
    rejects(&["frf", "--position", "1.5"], "--position", "1.5");
    rejects(&["frf", "--lambda2", "inf"], "--lambda2", "inf");
    rejects(&["frf", "--device", "viscous"], "--viscous-coef", "viscous");
    rejects(&["frf", "--mass-ratio", "-0.1"], "--mass-ratio", "-0.1");
}

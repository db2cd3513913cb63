//! `run --out` and `spec` end to end: the specification files, their keys, the plots, and
//! bad input.

use crate::cli::{cabledamp, case_path, read_json, succeeds};
use serde_json::Value;
use std::path::Path;

fn run_out(case: Option<&str>, out: &Path) {
    let mut args = vec!["run".to_string()];
    args.extend(case.map(case_path));
    args.extend(["--backend", "cpu", "--quiet", "--out"].map(String::from));
    args.push(out.to_str().unwrap().to_string());
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    succeeds(&refs);
}

/// Legend texts and the number of drawn polylines/circles of an SVG.
fn svg_contents(path: &Path) -> (Vec<String>, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let doc =
        roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let texts = doc
        .descendants()
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_string())
        .collect();
    let marks = doc
        .descendants()
        .filter(|n| {
            n.has_tag_name("polyline") || n.has_tag_name("circle") || n.has_tag_name("line")
        })
        .count();
    (texts, marks)
}

#[test]
fn run_out_writes_the_specification_and_its_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    run_out(None, &out);
    let spec = read_json(&out.join("spec.json"));
    for key in [
        "length_m",
        "mass_per_m",
        "tension_n",
        "diameter_m",
        "lambda2",
        "omega0_rad_s",
    ] {
        assert!(spec["cable"][key].is_number(), "cable.{key}");
    }
    assert_eq!(spec["device"]["kind"], "tmd");
    for key in [
        "position_m",
        "position",
        "mass_kg",
        "stiffness_n_per_m",
        "damping_n_s_per_m",
        "frequency_hz",
        "damping_ratio",
    ] {
        assert!(spec["device"][key].is_number(), "device.{key}");
    }
    let modes = spec["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6, "damper mode and cable modes 1-5");
    assert_eq!(modes[0]["number"], 0);
    for m in modes {
        for key in ["number", "scenario", "freq_hz", "zeta", "scruton"] {
            assert!(m[key].is_number(), "modes[].{key}: {m}");
        }
        assert!(m.get("required_zeta").is_some() && m.get("pass").is_some());
    }
    assert_eq!(modes[1]["pass"], true);
    for key in ["sensitivity", "loads", "mr"] {
        assert!(spec[key].is_object(), "{key}");
    }
    assert!(spec["sensitivity"]["detuning_stiffness_n_per_m"]["lo"].is_number());
    assert!(spec["sensitivity"]["half_value_bandwidth"][0]["bandwidth_n_s_per_m"].is_number());
    assert!(spec["loads"]["stroke_m"].as_f64().unwrap() > 0.0);
    assert!(
        spec["mr"]["per_scenario"][0]["yield_force_n"]
            .as_f64()
            .unwrap()
            > 0.0
    );

    let csv = std::fs::read_to_string(out.join("spec.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 2, "header and one device");
    let header: Vec<&str> = lines[0].split(',').collect();
    let row: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(header.len(), row.len());
    let col = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
    assert!(
        (col("mass_kg").parse::<f64>().unwrap() - spec["device"]["mass_kg"].as_f64().unwrap())
            .abs()
            < 1e-9
    );
    assert_eq!(col("pass"), "true");

    let md = std::fs::read_to_string(out.join("spec.md")).unwrap();
    for section in [
        "## Cable",
        "## Requirement",
        "## Device",
        "## Performance",
        "## Sensitivity",
        "## Loads",
        "## MR element",
        "## Forced response",
    ] {
        assert!(md.contains(section), "spec.md lacks {section}");
    }
    assert!(
        md.contains("cabledamp run --backend cpu --quiet --out"),
        "the command"
    );

    for (file, series) in [
        (
            "design-damping.svg",
            &["damper mode", "mode 1", "design"][..],
        ),
        (
            "design-frequency.svg",
            &["damper mode", "mode 1", "design"][..],
        ),
        (
            "design-position.svg",
            &["damper mode", "mode 1", "design"][..],
        ),
        ("root-locus.svg", &["mode 1", "bare cable", "design"][..]),
        (
            "forced-response.svg",
            &["bare cable", "with the device"][..],
        ),
    ] {
        let (texts, marks) = svg_contents(&out.join(file));
        for s in series {
            assert!(texts.iter().any(|t| t == s), "{file} lacks the series {s}");
        }
        assert!(marks >= series.len(), "{file}: {marks} drawn marks");
    }
    assert!(texts_contain(
        &out.join("design-damping.svg"),
        "requirement ζ = 0.57 %"
    ));
}

fn texts_contain(path: &Path, text: &str) -> bool {
    svg_contents(path).0.iter().any(|t| t == text)
}

#[test]
fn spec_rebuilds_the_same_specification_from_a_result() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("first");
    run_out(Some("min-mass-robust"), &first);
    let again = dir.path().join("again");
    succeeds(&[
        "spec",
        first.join("result.json").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    let mut a = read_json(&first.join("spec.json"));
    let mut b = read_json(&again.join("spec.json"));
    a["command"] = Value::Null;
    b["command"] = Value::Null;
    assert_eq!(a, b);
    // Adaptive damping: three scenarios, each with its own MR yield force.
    assert_eq!(a["scenarios"].as_array().unwrap().len(), 3);
    assert_eq!(a["mr"]["per_scenario"].as_array().unwrap().len(), 3);
    assert_eq!(a["modes"].as_array().unwrap().len(), 3 * 6);
}

#[test]
fn a_viscous_damper_specification_has_no_tmd_fields() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    run_out(Some("viscous-2pct"), &out);
    let spec = read_json(&out.join("spec.json"));
    assert_eq!(spec["device"]["kind"], "viscous");
    assert!(spec["device"]["damping_n_s_per_m"].as_f64().unwrap() > 1e5);
    assert!(spec["device"].get("mass_kg").is_none());
    assert!(
        spec["modes"]
            .as_array()
            .unwrap()
            .iter()
            .all(|m| m["number"] != 0)
    );
    assert!(!out.join("design-frequency.svg").exists());
}

#[test]
fn spec_rejects_bad_input_without_writing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let missing = dir.path().join("missing.json");
    let r = cabledamp(&["spec", missing.to_str().unwrap(), "--out", o]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("missing.json"));

    let garbage = dir.path().join("garbage.json");
    std::fs::write(&garbage, "{ not json").unwrap();
    let r = cabledamp(&["spec", garbage.to_str().unwrap(), "--out", o]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("not a JSON document"));

    let first = dir.path().join("first");
    run_out(None, &first);
    let mut doc = read_json(&first.join("result.json"));
    doc["design"]["position"] = serde_json::json!(1.5);
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, serde_json::to_vec(&doc).unwrap()).unwrap();
    let r = cabledamp(&["spec", bad.to_str().unwrap(), "--out", o]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("design.position") && stderr.contains("1.5"),
        "{stderr}"
    );
    doc["design"]["position"] = serde_json::json!(0.5);
    doc["design"]["mass_ratio"] = serde_json::json!("heavy");
    std::fs::write(&bad, serde_json::to_vec(&doc).unwrap()).unwrap();
    let r = cabledamp(&["spec", bad.to_str().unwrap(), "--out", o]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("design.mass_ratio"));
    assert!(!out.exists(), "no output directory after bad input");
}

#[test]
fn a_nondimensional_case_writes_the_result_but_no_specification() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("nd.toml");
    std::fs::write(
        &case,
        "[cable]\nlambda2 = 0.5\n[device]\nkind = \"tmd\"\n[design]\nposition = 0.5\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n[objective]\nkind = \"max-min-damping\"\nmodes = [0, 1]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let r = cabledamp(&[
        "run",
        case.to_str().unwrap(),
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        r.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert!(String::from_utf8_lossy(&r.stderr).contains("no specification written"));
    assert!(out.join("result.json").exists());
    assert!(!out.join("spec.json").exists());
}

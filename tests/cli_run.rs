//! `run` end to end: the contract of its JSON, exit codes, --out, and case-file errors.

use crate::cli::{cabledamp, case_path, json_of};

#[test]
fn run_without_a_case_runs_the_built_in_default() {
    let doc = json_of(&["run", "--backend", "cpu", "--json", "--quiet"]);
    assert_eq!(doc["case"], "example-mid-span");
    assert_eq!(doc["objective"]["kind"], "max-min-damping");
    let value = doc["objective"]["value"].as_f64().unwrap();
    assert!(value > 0.09 && value < 0.11, "{value}");
    for key in [
        "position",
        "mass_ratio",
        "freq_ratio",
        "damping_ratio",
        "position_m",
        "mass_kg",
        "stiffness_n_per_m",
        "damping_n_s_per_m",
    ] {
        assert!(doc["design"][key].is_number(), "design.{key}");
    }
    assert!((doc["design"]["mass_kg"].as_f64().unwrap() - 212.2074).abs() < 1e-3);
    assert!((doc["design"]["position_m"].as_f64().unwrap() - 46.5).abs() < 1e-9);
    let modes = doc["modes"].as_array().unwrap();
    assert_eq!(modes[0]["number"], 0);
    assert_eq!(modes.len(), 6);
    assert!(
        modes
            .iter()
            .all(|m| m["zeta"].is_number() && m["freq_hz"].is_number())
    );
    assert_eq!(doc["scenarios"].as_array().unwrap().len(), 1);
    assert_eq!(doc["requirement_met"], true);
    assert_eq!(doc["sweep"]["backend"], "cpu");
    assert!(doc["sweep"]["points"].as_u64().unwrap() > 1000);
    assert!(doc["sweep"]["seconds"].is_number());
    assert!(doc["refine"]["iterations"].as_u64().unwrap() >= 1);
    assert!(doc["refine"]["status"].is_object());
    assert!(doc["case_file"].as_str().unwrap().contains("[cable]"));
}

#[test]
fn run_writes_result_json_atomically() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let r = cabledamp(&[
        "run",
        &case_path("viscous-2pct"),
        "--backend",
        "cpu",
        "--out",
        o,
        "--quiet",
    ]);
    assert_eq!(
        r.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("result.json")).unwrap()).unwrap();
    assert_eq!(doc["case"], "viscous-2pct");
    assert_eq!(doc["design"]["mass_kg"], serde_json::Value::Null);
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.contains(".tmp")), "{names:?}");
}

#[test]
fn run_exits_1_when_no_design_meets_the_requirement() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("strict.toml");
    let text = std::fs::read_to_string(case_path("viscous-2pct"))
        .unwrap()
        .replace("scruton = 10", "scruton = 40");
    std::fs::write(&path, text).unwrap();
    let r = cabledamp(&[
        "run",
        path.to_str().unwrap(),
        "--backend",
        "cpu",
        "--json",
        "--quiet",
    ]);
    assert_eq!(
        r.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    assert_eq!(doc["requirement_met"], false);
    assert!(doc["requirement"]["margin"].as_f64().unwrap() < 0.0);
}

#[test]
fn a_bad_case_file_lists_every_problem_and_exits_2_without_output() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(
        &path,
        "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ndiameter_m = 0.225\n\
         [device]\nkind = \"tmd\"\n[design]\nposition = 1.5\nmass_ratio = 0.02\nmass_kg = 212.0\nfreq_ratio = [1.2, 0.8]\n\
         damping_ratio = [0.01, 0.5]\nspeed = 3\n[objective]\nkind = \"max-min-damping\"\nmodes = [0, 1]\n",
    )
    .unwrap();
    let out_dir = dir.path().join("out");
    let r = cabledamp(&[
        "run",
        path.to_str().unwrap(),
        "--backend",
        "cpu",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{stderr}");
    for needle in [
        "design.position",
        "1.5",
        "design.mass_kg",
        "design.freq_ratio",
        "design.speed",
    ] {
        assert!(stderr.contains(needle), "{needle} missing from: {stderr}");
    }
    assert!(r.stdout.is_empty());
    assert!(!out_dir.exists() || std::fs::read_dir(&out_dir).unwrap().count() == 0);
    let missing = cabledamp(&["run", "/nonexistent/case.toml"]);
    assert_eq!(missing.status.code(), Some(2));
}

//! Whole-bridge cases: the shipped fan, one shared sweep split back per cable (checked against
//! each cable run on its own), the schedule files, the GPU doing the shared sweep, bad CSVs.

use crate::cli::{cabledamp, json_of, read_json, succeeds};
use cabledamp::case::parse_cables;
use cabledamp::model::GRAVITY_M_S2;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases")
}

#[test]
fn the_shipped_fan_bridge_is_a_realistic_fan() {
    let path = cases_dir().join("fan-bridge.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let cables = parse_cables(&text, "fan-bridge.toml", &cases_dir()).unwrap();
    assert!(cables.len() >= 20, "{} cables", cables.len());
    let mut lengths = Vec::new();
    for c in &cables {
        let p = c.case.file.cable.physical().expect("physical cables");
        lengths.push(p.length_m);
        // Parallel-strand stays: 20-150 kg/m, 1-12 MN, first mode 0.5-5 Hz, and a dead-load
        // stress T/A of 40-50 % of 1860 MPa (A from EA at E = 195 GPa).
        assert!((20.0..150.0).contains(&p.mass_per_m), "{}", p.mass_per_m);
        assert!((1e6..12e6).contains(&p.tension_n), "{}", p.tension_n);
        let f1 = p.bare_frequencies_hz(1)[0];
        assert!((0.5..5.0).contains(&f1), "{f1}");
        let stress = p.tension_n / (p.axial_stiffness_n / 195e9) / 1860e6;
        assert!((0.35..0.5).contains(&stress), "{stress}");
        // The sag is small against the length (a stay, not a catenary).
        let sag = p.mass_per_m * GRAVITY_M_S2 * p.length_m.powi(2) / (8.0 * p.tension_n);
        assert!(sag < 0.01 * p.length_m, "{sag}");
    }
    let (lo, hi) = lengths
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &l| (a.min(l), b.max(l)));
    assert!(
        lo >= 40.0 - 1e-9 && hi <= 200.0 + 1e-9 && hi - lo > 150.0,
        "{lo}..{hi}"
    );
}

/// A small bridge in a temporary directory: the first `count` cables of the shipped fan, a
/// coarse grid so that the test runs in seconds.
fn small_bridge(dir: &Path, count: usize) -> PathBuf {
    let csv = std::fs::read_to_string(cases_dir().join("fan-bridge-cables.csv")).unwrap();
    let mut lines: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
    lines.truncate(count + 1);
    std::fs::write(dir.join("cables.csv"), lines.join("\n") + "\n").unwrap();
    let case = std::fs::read_to_string(cases_dir().join("fan-bridge.toml"))
        .unwrap()
        .replace("fan-bridge-cables.csv", "cables.csv")
        + "\n[sweep]\nresolution = 14\nmodes = 3\n";
    let path = dir.join("bridge.toml");
    std::fs::write(&path, case).unwrap();
    path
}

#[test]
fn one_shared_sweep_gives_each_cable_what_its_own_run_gives() {
    let dir = tempfile::tempdir().unwrap();
    let case = small_bridge(dir.path(), 4);
    let out = dir.path().join("out");
    let doc = json_of(&[
        "run",
        case.to_str().unwrap(),
        "--backend",
        "cpu",
        "--quiet",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(doc["shared_sweep"], true);
    let cables = doc["cables"].as_array().unwrap();
    assert_eq!(cables.len(), 4);
    for (i, c) in cables.iter().enumerate() {
        assert_eq!(c["cable_id"], format!("C{:02}", i + 1));
        assert_eq!(c["sweep"]["shared_by"], 4);
        // The same cable alone, from the standalone case the result carries.
        let single = dir.path().join(format!("single-{i}.toml"));
        std::fs::write(&single, c["case_file"].as_str().unwrap()).unwrap();
        let alone = json_of(&[
            "run",
            single.to_str().unwrap(),
            "--backend",
            "cpu",
            "--quiet",
            "--json",
        ]);
        assert_eq!(alone["sweep"]["shared_by"], 1);
        assert_eq!(
            c["sweep"]["best"], alone["sweep"]["best"],
            "cable {i}: the sweep's best point"
        );
        let (a, b) = (
            c["objective"]["value"].as_f64().unwrap(),
            alone["objective"]["value"].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 1e-12, "cable {i}: {a} vs {b}");
    }

    // The schedule: one CSV row and one table row per cable, plots prefixed by the id.
    let csv = std::fs::read_to_string(out.join("spec.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 4);
    for (i, row) in rows.iter().enumerate() {
        assert!(
            row.starts_with(&format!("fan-bridge,C{:02},", i + 1)),
            "{row}"
        );
    }
    let md = std::fs::read_to_string(out.join("spec.md")).unwrap();
    assert!(md.starts_with("# Damper schedule: fan-bridge"));
    for i in 1..=4 {
        assert!(md.contains(&format!("| C{i:02} |")), "table row of C{i:02}");
        assert!(out.join(format!("C{i:02}-forced-response.svg")).exists());
    }
    let spec: Value = read_json(&out.join("spec.json"));
    assert_eq!(spec["schedule"].as_array().unwrap().len(), 4);
    assert_eq!(spec["schedule"][2]["cable"]["id"], "C03");

    // `spec` rebuilds the schedule from the result alone (the CSV is not needed).
    std::fs::remove_file(dir.path().join("cables.csv")).unwrap();
    let again = dir.path().join("again");
    succeeds(&[
        "spec",
        out.join("result.json").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    let mut b: Value = read_json(&again.join("spec.json"));
    let mut a = spec;
    a["command"] = Value::Null;
    b["command"] = Value::Null;
    for s in a["schedule"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .chain(b["schedule"].as_array_mut().unwrap())
    {
        s["command"] = Value::Null;
    }
    assert_eq!(a, b);
}

#[test]
fn the_gpu_does_the_shared_sweep_like_the_cpu() {
    if crate::gpu::gpu(cabledamp::sweep::Precision::F32).is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let case = small_bridge(dir.path(), 3);
    let cpu = json_of(&[
        "run",
        case.to_str().unwrap(),
        "--backend",
        "cpu",
        "--quiet",
        "--json",
    ]);
    let gpu = json_of(&[
        "run",
        case.to_str().unwrap(),
        "--backend",
        "gpu",
        "--quiet",
        "--json",
    ]);
    for (c, g) in cpu["cables"]
        .as_array()
        .unwrap()
        .iter()
        .zip(gpu["cables"].as_array().unwrap())
    {
        assert_eq!(g["sweep"]["backend"], "gpu");
        assert_eq!(g["sweep"]["shared_by"], 3);
        let (a, b) = (
            c["objective"]["value"].as_f64().unwrap(),
            g["objective"]["value"].as_f64().unwrap(),
        );
        // f32 on the GPU can pick a neighbouring grid point; the refined optimum is the same.
        assert!((a - b).abs() < 1e-5, "{}: {a} vs {b}", c["cable_id"]);
    }
}

#[test]
fn a_bad_cable_table_is_rejected_naming_the_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let case = small_bridge(dir.path(), 3);
    let csv = std::fs::read_to_string(dir.path().join("cables.csv")).unwrap();
    let broken = csv.replacen("C02,47.62,", "C02,-47.62,", 1).replacen(
        "C03,55.24,29.94",
        "C03,55.24,heavy",
        1,
    );
    std::fs::write(dir.path().join("cables.csv"), broken).unwrap();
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
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("line 3 (C02).length_m") && stderr.contains("-47.62"),
        "{stderr}"
    );
    assert!(
        stderr.contains("line 4.mass_per_m") && stderr.contains("heavy"),
        "{stderr}"
    );
    assert!(!out.exists(), "no output after bad input");
}

#[test]
fn one_schedule_table_serves_one_device_and_device_list_bridges() {
    // Both kinds of bridge print the same schedule, read from each cable's result document:
    // a row per device, the cable's figures on its first.
    let dir = tempfile::tempdir().unwrap();
    let summary = |case: &Path| -> Vec<String> {
        let o = cabledamp(&["run", case.to_str().unwrap(), "--backend", "cpu", "--quiet"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout)
            .unwrap()
            .lines()
            .map(str::to_string)
            .collect()
    };
    let one = summary(&small_bridge(dir.path(), 2));
    let list_case = dir.path().join("lists.toml");
    std::fs::write(
        &list_case,
        "name = \"b\"\n[[cables]]\nid = \"A1\"\nlength_m = 80.0\nmass_per_m = 60.0\ntension_n = 3e6\naxial_stiffness_n = 1.5e9\ndiameter_m = 0.16\n\
         [[cables]]\nid = \"A2\"\nlength_m = 120.0\nmass_per_m = 80.0\ntension_n = 4e6\naxial_stiffness_n = 2e9\ndiameter_m = 0.18\n\
         [[devices]]\nkind = \"tmd\"\nposition = 0.4\nmass_ratio = 0.01\nfreq_ratio = [0.8, 1.3]\ndamping_ratio = [0.02, 0.5]\n\
         [[devices]]\nkind = \"viscous\"\nposition_m = 1.6\nviscous_coef = [0.1, 20.0]\n\
         [objective]\nkind = \"max-min-damping\"\nmodes = [1, 2]\n",
    )
    .unwrap();
    let lists = summary(&list_case);
    let columns = |l: &str| l.split_whitespace().map(str::to_string).collect::<Vec<_>>();
    assert_eq!(columns(&one[1]), columns(&lists[1]), "the same columns");
    assert!(
        one[1].contains("device") && one[1].contains("verified"),
        "{}",
        one[1]
    );
    // One device: a row per cable; a list: its devices below the cable's row.
    assert!(
        one[2].starts_with("C01") && one[2].contains(" tmd "),
        "{one:?}"
    );
    assert!(one[3].starts_with("C02"), "{one:?}");
    assert!(
        lists[2].starts_with("A1") && lists[2].contains(" tmd "),
        "{lists:?}"
    );
    assert!(
        lists[3].trim_start().starts_with("viscous") && lists[3].contains(" 1.60 "),
        "{lists:?}"
    );
    assert!(lists[4].starts_with("A2"), "{lists:?}");
    assert!(
        lists.iter().any(|l| l.contains("2 of 2 cables meet")),
        "{lists:?}"
    );
}

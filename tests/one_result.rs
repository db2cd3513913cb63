//! One result document that every command reads: `spec` (and `simulate`) on the result of
//! every shipped case, one device or a device list, and on every fixed configuration; the
//! result's format and its `devices` list.

use crate::cli::{cabledamp, case_path, read_json, succeeds};
use std::path::Path;

/// Every shipped case file, by name.
fn shipped_cases() -> Vec<String> {
    let dir = format!("{}/cases", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Every shipped fixed configuration (`cases/systems/`), as paths.
fn shipped_systems() -> Vec<String> {
    let dir = format!("{}/cases/systems", env!("CARGO_MANIFEST_DIR"));
    let mut paths: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path().display().to_string())
        .filter(|p| p.ends_with(".toml"))
        .collect();
    paths.sort();
    paths
}

/// `cabledamp spec INPUT --out OUT`.
fn spec_out(input: &Path, out: &Path) -> std::process::Output {
    cabledamp(&[
        "spec",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

/// spec.json of `spec INPUT --out OUT` (exit 0 or 1: the design may miss its requirement).
fn spec_json(input: &Path, out: &Path) -> serde_json::Value {
    let s = spec_out(input, out);
    assert!(
        matches!(s.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&s.stderr)
    );
    read_json(&out.join("spec.json"))
}

fn run_out(case: &str, out: &Path) {
    let run = cabledamp(&[
        "run",
        case,
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        matches!(run.status.code(), Some(0 | 1)),
        "{case}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
}

/// The files of a directory (without the writer's marker), sorted.
fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    names
}

/// A text without its lines that record the command.
fn without_command(text: &str) -> String {
    text.lines()
        .filter(|l| !l.contains("cabledamp run") && !l.contains("cabledamp spec"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn spec_reads_the_result_of_every_shipped_case() {
    let dir = tempfile::tempdir().unwrap();
    let cases = shipped_cases();
    assert!(cases.len() >= 12, "{cases:?}");
    let mut lists = 0;
    for name in &cases {
        let first = dir.path().join(format!("{name}-run"));
        run_out(&case_path(name), &first);
        let result = read_json(&first.join("result.json"));
        assert_eq!(result["format"], 3, "{name}");
        // Every result lists its devices, one entry per device of each cable.
        let cables = match result["cables"].as_array() {
            Some(c) => c.clone(),
            None => vec![result.clone()],
        };
        for c in &cables {
            let devices = c["devices"].as_array().unwrap_or_else(|| panic!("{name}"));
            assert!(!devices.is_empty(), "{name}");
            for (i, d) in devices.iter().enumerate() {
                assert_eq!(d["index"], i, "{name}");
                assert!(d["parameters"]["position"].as_f64().is_some(), "{name}");
                assert!(d["kind"].as_str().is_some(), "{name}");
            }
        }
        let several = result["kind"] == "several-devices";
        lists += several as usize;
        let again = dir.path().join(format!("{name}-spec"));
        let spec = spec_out(&first.join("result.json"), &again);
        assert!(
            matches!(spec.status.code(), Some(0 | 1)),
            "{name}: {}",
            String::from_utf8_lossy(&spec.stderr)
        );
        // The specification `run` wrote, rebuilt from the result alone.
        let md = |d: &Path| without_command(&std::fs::read_to_string(d.join("spec.md")).unwrap());
        assert_eq!(md(&first), md(&again), "{name}: spec.md");
        for f in files(&first).iter().filter(|f| f.ends_with(".svg")) {
            assert_eq!(
                std::fs::read(first.join(f)).unwrap(),
                std::fs::read(again.join(f)).unwrap(),
                "{name}: {f}"
            );
        }
        // `spec` writes what `run` wrote beside its result, one device or a list.
        let mut expected = files(&first);
        expected.retain(|f| f != "result.json");
        assert_eq!(files(&again), expected, "{name}");
        let doc = read_json(&again.join("spec.json"));
        assert_eq!(doc["format"], 3, "{name}");
        assert_eq!(
            std::fs::read(first.join("spec.csv")).unwrap(),
            std::fs::read(again.join("spec.csv")).unwrap(),
            "{name}: spec.csv"
        );
        if several {
            // The result's devices, the specification adding what the sized MR element does
            // at the design amplitude (its amplitude study's).
            let mut devices = doc["devices"].clone();
            for d in devices.as_array_mut().unwrap() {
                if let Some(mr) = d.get_mut("mr").and_then(|m| m.as_object_mut()) {
                    mr.remove("at_design");
                }
            }
            assert_eq!(devices, result["devices"], "{name}: devices");
            assert_eq!(doc["objective"], result["objective"], "{name}: objective");
            assert_eq!(doc["sweep"], result["sweep"], "{name}: the run's sweep");
        }
        // One specification document: the sections every spec.json has.
        for c in doc["schedule"]
            .as_array()
            .cloned()
            .unwrap_or(vec![doc.clone()])
        {
            for key in [
                "cable",
                "requirement",
                "modes",
                "requirement_met",
                "margin",
                "sensitivity",
                "forced_response",
                "warnings",
            ] {
                assert!(c.get(key).is_some(), "{name}: spec.json has no {key}");
            }
        }
    }
    assert_eq!(lists, 3, "the shipped device-list cases");
}

#[test]
fn spec_reads_every_fixed_configuration() {
    let dir = tempfile::tempdir().unwrap();
    for path in shipped_systems() {
        let out = dir.path().join(Path::new(&path).file_stem().unwrap());
        succeeds(&["spec", &path, "--out", out.to_str().unwrap()]);
        let md = std::fs::read_to_string(out.join("spec.md")).unwrap();
        assert!(
            md.contains("Design fixed by the case: no sweep, no refinement."),
            "{path}: {md}"
        );
        assert!(md.contains("over cable modes [1, 2, 3]"), "{path}");
        let doc = read_json(&out.join("spec.json"));
        assert_eq!(doc["verified"], true, "{path}");
        assert_eq!(doc["sweep"]["points"], 0, "{path}");
        assert!(doc["devices"][0]["free"].as_array().unwrap().is_empty());
    }
    // A free parameter is refused by name, and nothing is written.
    let out = dir.path().join("free");
    let s = cabledamp(&[
        "spec",
        &case_path("tmd-plus-anchorage-viscous"),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(s.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&s.stderr);
    assert!(stderr.contains("devices[0].position is free"), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn a_device_list_result_that_does_not_fit_its_case_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("run");
    run_out(&case_path("tmd-plus-anchorage-viscous"), &first);
    let result = read_json(&first.join("result.json"));
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit, &str); 5] = [
        (
            "position",
            |d| d["devices"][0]["parameters"]["position"] = 1.5.into(),
            "position 1.5 is not inside (0, 1)",
        ),
        (
            "missing",
            |d| {
                d["devices"][0]["parameters"]
                    .as_object_mut()
                    .unwrap()
                    .remove("freq_ratio");
            },
            "devices[0].parameters.freq_ratio is missing",
        ),
        (
            "kind",
            |d| d["devices"][0]["kind"] = "viscous".into(),
            "devices[0].kind is `viscous`",
        ),
        (
            "count",
            |d| {
                d["devices"].as_array_mut().unwrap().pop();
            },
            "devices: 1 entries for the case file's 2 devices",
        ),
        (
            "format",
            |d| d["format"] = 4.into(),
            "result format 4 was written by a newer cabledamp",
        ),
    ];
    for (name, edit, message) in edits {
        let mut doc = result.clone();
        edit(&mut doc);
        let path = dir.path().join(format!("{name}.json"));
        std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
        let out = dir.path().join(format!("{name}-out"));
        let s = spec_out(&path, &out);
        assert_eq!(s.status.code(), Some(2), "{name}");
        let stderr = String::from_utf8_lossy(&s.stderr);
        assert!(stderr.contains(message), "{name}: {stderr}");
        assert!(!out.exists(), "{name}");
    }
    // A value the case would not have chosen is read, with a warning.
    let mut doc = result.clone();
    doc["devices"][0]["parameters"]["freq_ratio"] = 1.4.into();
    let path = dir.path().join("outside.json");
    std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
    let out = dir.path().join("outside-out");
    let s = spec_out(&path, &out);
    let stderr = String::from_utf8_lossy(&s.stderr);
    assert!(
        stderr.contains(
            "devices[0].parameters.freq_ratio = 1.4 is outside the case's range [0.8, 1.3]"
        ),
        "{stderr}"
    );
    assert!(out.join("spec.md").is_file());
}

#[test]
fn simulate_reads_the_result_of_every_shipped_case() {
    let dir = tempfile::tempdir().unwrap();
    for name in shipped_cases() {
        let first = dir.path().join(&name);
        run_out(&case_path(&name), &first);
        let result = read_json(&first.join("result.json"));
        let path = first.join("result.json");
        let mut args = vec![
            "simulate".to_string(),
            path.display().to_string(),
            "--duration-s".into(),
            "1".into(),
            "--quiet".into(),
            "--json".into(),
        ];
        // The cable bends where its scenarios say so (a bridge's table may give EI).
        let bends = std::fs::read_to_string(&path)
            .unwrap()
            .contains("\"bending\": {");
        if let Some(cables) = result["cables"].as_array() {
            args.push("--cable".into());
            args.push(cables[0]["cable_id"].as_str().unwrap().into());
        }
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let s = cabledamp(&refs);
        let stderr = String::from_utf8_lossy(&s.stderr);
        if bends {
            // The time domain has no bending stiffness: refused with the reason.
            assert_eq!(s.status.code(), Some(2), "{name}");
            assert!(
                stderr.contains("without bending stiffness"),
                "{name}: {stderr}"
            );
            continue;
        }
        assert_eq!(s.status.code(), Some(0), "{name}: {stderr}");
        let doc: serde_json::Value = serde_json::from_slice(&s.stdout).unwrap();
        let run = &doc["runs"][0];
        assert!(
            run["energy_balance"].as_f64().unwrap().abs() < 1e-6,
            "{name}: {}",
            run["energy_balance"]
        );
        assert_eq!(
            doc["beside"].as_array().map_or(0, Vec::len) + 1,
            result["devices"].as_array().unwrap().len(),
            "{name}: every device of the list is simulated"
        );
    }
}

#[test]
fn a_device_list_decays_at_its_verified_damping() {
    // The time domain (Galerkin cable, the devices as masses, dashpots and springs, ζ from
    // the energy lost per cycle) against the transfer-matrix roots of the same list, with the
    // same cable damping on both sides.
    let dir = tempfile::tempdir().unwrap();
    let mut inputs: Vec<(String, bool)> = Vec::new();
    for name in [
        "tmd-plus-anchorage-viscous",
        "two-end-viscous",
        "inerter-anchorage",
    ] {
        let first = dir.path().join(name);
        run_out(&case_path(name), &first);
        inputs.push((first.join("result.json").display().to_string(), false));
    }
    inputs.extend(shipped_systems().into_iter().map(|p| (p, true)));
    for (input, fixed) in inputs {
        let spec_out = dir.path().join(format!("spec-{}", inputs_key(&input)));
        let s = cabledamp(&["spec", &input, "--out", spec_out.to_str().unwrap()]);
        assert!(matches!(s.status.code(), Some(0 | 1)), "{input}");
        let spec = read_json(&spec_out.join("spec.json"));
        let mode = spec["objective"]["modes"][0].as_u64().unwrap();
        let expected = spec["modes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["number"] == mode && m["scenario"] == 0)
            .unwrap()["zeta"]
            .as_f64()
            .unwrap();
        let text = if fixed {
            std::fs::read_to_string(&input).unwrap()
        } else {
            read_json(Path::new(&input))["case_file"]
                .as_str()
                .unwrap()
                .to_string()
        };
        let mut args = vec!["simulate", &input, "--duration-s", "8", "--quiet", "--json"];
        if !text.contains("intrinsic_damping_ratio") {
            args.extend(["--cable-damping-ratio", "0"]);
        }
        let s = cabledamp(&args);
        assert_eq!(
            s.status.code(),
            Some(0),
            "{input}: {}",
            String::from_utf8_lossy(&s.stderr)
        );
        let doc: serde_json::Value = serde_json::from_slice(&s.stdout).unwrap();
        let run = &doc["runs"][0];
        let zeta = run["decay"][0]["zeta"].as_f64().unwrap();
        assert!(
            (zeta - expected).abs() < 3e-3 * expected,
            "{input}: mode {mode}: simulated ζ {zeta} against the verified {expected}"
        );
        assert!(run["energy_balance"].as_f64().unwrap().abs() < 1e-6);
        let beside = doc["beside"].as_array().unwrap().len();
        if beside > 0 {
            assert!(
                run["beside_dissipated_j"].as_f64().unwrap() > 0.0,
                "{input}"
            );
        }
    }
}

fn inputs_key(path: &str) -> String {
    path.replace(['/', '.'], "_")
}

#[test]
fn spec_and_simulate_tell_a_case_from_a_result_alike() {
    // By the extension, else by the text: a result is a JSON object, a case file is not.
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("case.txt");
    std::fs::copy(
        format!(
            "{}/cases/systems/two-end-viscous.toml",
            env!("CARGO_MANIFEST_DIR")
        ),
        &case,
    )
    .unwrap();
    let first = dir.path().join("run");
    run_out(&case_path("viscous-2pct"), &first);
    let result = dir.path().join("result.txt");
    std::fs::copy(first.join("result.json"), &result).unwrap();
    for input in [&case, &result] {
        let path = input.to_str().unwrap();
        let out = dir.path().join(format!(
            "spec-{}",
            input.file_stem().unwrap().to_string_lossy()
        ));
        succeeds(&["spec", path, "--out", out.to_str().unwrap()]);
        assert!(out.join("spec.md").is_file(), "{path}");
        succeeds(&["simulate", path, "--duration-s", "1", "--quiet"]);
    }
}

#[test]
fn modes_and_frf_read_the_result_of_every_single_cable_case() {
    // `--system RESULT.json`: the design's configuration at the nominal tension, whose
    // verified modes are the result's.
    let dir = tempfile::tempdir().unwrap();
    for name in shipped_cases() {
        let first = dir.path().join(&name);
        run_out(&case_path(&name), &first);
        let path = first.join("result.json");
        let result = read_json(&path);
        let path = path.to_str().unwrap();
        if result["cables"].is_array() {
            let m = cabledamp(&["modes", "--system", path]);
            assert_eq!(m.status.code(), Some(2), "{name}");
            assert!(String::from_utf8_lossy(&m.stderr).contains("whole-bridge"));
            continue;
        }
        let doc: serde_json::Value =
            serde_json::from_slice(&succeeds(&["modes", "--system", path, "--json"]).stdout)
                .unwrap();
        assert_eq!(doc["verified"], true, "{name}");
        // The nominal scenario's first listed cable mode.
        let scenarios = result["scenarios"].as_array().unwrap();
        let nominal = scenarios
            .iter()
            .min_by(|a, b| {
                let d = |s: &serde_json::Value| (s["tension_factor"].as_f64().unwrap() - 1.0).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        // One device or a list, the same document.
        let (mode, expected) = {
            let m = nominal["target_modes"]
                .as_array()
                .unwrap()
                .iter()
                .find(|m| m["number"].as_u64().unwrap() > 0)
                .unwrap();
            (m["number"].as_u64().unwrap(), m["zeta"].as_f64().unwrap())
        };
        let got = doc["modes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["label"] == "cable" && m["number"] == mode)
            .unwrap()["zeta"]
            .as_f64()
            .unwrap();
        assert!(
            (got - expected).abs() < 1e-6 * expected.abs().max(1e-3),
            "{name}: mode {mode}: {got} against the result's {expected}"
        );
        succeeds(&["frf", "--system", path]);
    }
}

#[test]
fn a_fixed_configuration_is_checked_as_a_case_is() {
    // The one reader: a --system file's sections are checked as for `run` (a wrong objective
    // is named), two devices at one position are refused when the file is read, and a file
    // without [objective] reports cable modes 1-3.
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(format!(
        "{}/cases/systems/tmd-plus-anchorage-viscous.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let refused = |path: &str, says: &str| {
        for command in ["modes", "frf"] {
            let r = cabledamp(&[command, "--system", path, "--json"]);
            let e = String::from_utf8_lossy(&r.stderr).into_owned();
            assert_eq!(r.status.code(), Some(2), "{command}: {e}");
            assert!(e.contains(says), "{command}: {e}");
            assert!(r.stdout.is_empty(), "{command}");
        }
    };
    let objective = write(
        "objective.toml",
        &format!("{base}\n[objective]\nkind = \"max-damping\"\nmodes = [1]\n"),
    );
    refused(
        &objective,
        "objective.kind: `max-damping` is not an objective",
    );
    let together = write(
        "together.toml",
        &base.replace("position = 0.45", "position_m = 1.86"),
    );
    assert_ne!(base, std::fs::read_to_string(&together).unwrap());
    refused(
        &together,
        "devices[1].position: devices[0] and devices[1] are both at r = 0.02",
    );
    let plain = write("plain.toml", &base);
    let out = succeeds(&["modes", "--system", &plain, "--json"]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(doc.is_object(), "{doc}");
}

#[test]
fn a_json_text_that_is_not_a_result_is_named_so() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text, says) in [
        (
            "list.json",
            "[1, 2]",
            "not a result.json of `cabledamp run` (a result is a JSON object",
        ),
        (
            "text.json",
            "\"x\"",
            "not a result.json of `cabledamp run` (a result is a JSON object",
        ),
        ("broken.json", "{\"format\": 2", "not a JSON document"),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let out = dir.path().join(format!("{name}-out"));
        for args in [
            vec!["spec", p.to_str().unwrap(), "--out", out.to_str().unwrap()],
            vec!["simulate", p.to_str().unwrap()],
        ] {
            let r = cabledamp(&args);
            let e = String::from_utf8_lossy(&r.stderr).into_owned();
            assert_eq!(r.status.code(), Some(2), "{args:?}: {e}");
            assert!(e.contains(says), "{args:?}: {e}");
            assert!(!e.contains("ResultHead"), "{args:?}: {e}");
        }
        assert!(!out.exists(), "{name}: nothing is written");
    }
}

/// A fixed TMD-MR on the 93 m example cable with intrinsic damping, as a one-device case
/// (`[device]` + `[design]`) or as a one-entry `[[devices]]` list.
fn fixed_tmd(list: bool) -> String {
    let cable = "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\n\
                 axial_stiffness_n = 3.2e9\ndiameter_m = 0.225\nintrinsic_damping_ratio = 0.001\n";
    let params = "position = 0.3\nmass_ratio = 0.02\nfreq_ratio = 0.97\ndamping_ratio = 0.08\n";
    let device = if list {
        format!("[[devices]]\nkind = \"tmd\"\n{params}")
    } else {
        format!("[device]\nkind = \"tmd\"\n\n[design]\n{params}")
    };
    format!(
        "name = \"fixed-tmd\"\n\n{cable}\n{device}\n[objective]\nkind = \"max-min-damping\"\nmodes = [1, 2]\n\n[requirement]\nscruton = 10\n\n[robust]\ntension_factors = [0.9, 1.0]\n\n[sweep]\nmodes = 4\n"
    )
}

/// spec.json of [`fixed_tmd`] as one device and as a one-entry list, each case text passed
/// through `edit` (exit 0 or 1: the design may miss its requirement).
fn fixed_tmd_specs(edit: impl Fn(String) -> String) -> Vec<serde_json::Value> {
    let dir = tempfile::tempdir().unwrap();
    [false, true]
        .iter()
        .map(|&list| {
            let case = dir.path().join(format!("tmd-{list}.toml"));
            std::fs::write(&case, edit(fixed_tmd(list))).unwrap();
            let out = dir.path().join(format!("spec-{list}"));
            spec_json(&case, &out)
        })
        .collect()
}

#[test]
fn a_device_list_s_specification_is_the_one_device_s_on_one_entry() {
    // The one-device specification solves the closed form; the list's, the transfer-matrix
    // function of the cable with its devices: two formulations of the same system.
    let docs = fixed_tmd_specs(|text| text);
    let (one, list) = (&docs[0], &docs[1]);
    assert_eq!(list["kind"], "several-devices");
    assert_eq!(one["format"], list["format"]);
    assert_eq!(one["cable"], list["cable"], "the cable section");
    assert_eq!(one["requirement"], list["requirement"]);
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let (a, b) = (
        one["modes"].as_array().unwrap(),
        list["modes"].as_array().unwrap(),
    );
    assert_eq!(a.len(), b.len(), "every mode 0..4 in both scenarios");
    assert_eq!(a.len(), 2 * 5);
    for (x, y) in a.iter().zip(b) {
        for key in ["number", "scenario", "targeted", "pass"] {
            assert_eq!(x[key], y[key], "{key}: {x} / {y}");
        }
        for key in [
            "freq_hz",
            "zeta",
            "scruton",
            "intrinsic_zeta",
            "device_zeta",
        ] {
            assert_eq!(x[key].is_null(), y[key].is_null(), "{key}: {x} / {y}");
            if x[key].is_null() {
                continue;
            }
            let (p, q) = (f(&x[key]), f(&y[key]));
            assert!(
                (p - q).abs() <= 1e-7 * p.abs().max(1e-3),
                "{key}: {x} / {y}"
            );
        }
    }
    assert_eq!(b[0]["device"], 0, "the damper mode names its device");
    assert!((f(&one["margin"]) - f(&list["margin"])).abs() < 1e-9);
    assert_eq!(one["requirement_met"], list["requirement_met"]);
    // The device's physical values and its stroke at the design amplitude.
    let phys = &list["devices"][0]["physical"];
    for (key, spec_key) in [
        ("mass_kg", "mass_kg"),
        ("stiffness_n_per_m", "stiffness_n_per_m"),
        ("damping_n_s_per_m", "damping_n_s_per_m"),
        ("position_m", "position_m"),
    ] {
        let (p, q) = (f(&one["device"][spec_key]), f(&phys[key]));
        assert!((p - q).abs() <= 1e-9 * p.abs(), "{key}: {p} / {q}");
    }
    let stroke = |d: &serde_json::Value| f(&d["loads"]["per_mode"][0]["stroke_m"]);
    let list_stroke = list["devices"][0]["loads"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["scenario"] == 1 && l["mode"] == 1)
        .map(|l| f(&l["stroke_m"]))
        .unwrap();
    assert!(
        (stroke(one) - list_stroke).abs() <= 1e-6 * stroke(one),
        "{} / {list_stroke}",
        stroke(one)
    );
    // The forced response: the closed form's mid-span receptance against the list's
    // Green's-function form with the devices' displacements as unknowns.
    let (f1, f2) = (&one["forced_response"], &list["forced_response"]);
    for key in ["cable_damping", "peak_ratio", "bare_peak_hz"] {
        let (p, q) = (f(&f1[key]), f(&f2[key]));
        assert!((p - q).abs() <= 1e-6 * p.abs(), "{key}: {p} / {q}");
    }
    let (p1, p2) = (
        f1["peaks_hz"].as_array().unwrap(),
        f2["peaks_hz"].as_array().unwrap(),
    );
    assert_eq!(p1.len(), 2, "a tuned TMD splits the first-mode peak in two");
    assert_eq!(p1.len(), p2.len());
    for (p, q) in p1.iter().zip(p2) {
        assert!((f(p) - f(q)).abs() <= 1e-6 * f(p), "{p} / {q}");
    }
}

#[test]
fn a_device_list_s_tolerances_are_the_one_device_s_on_one_entry() {
    // The one device's spring rate and damping ranges on the closed form, the list's on the
    // transfer-matrix function (5 % outward steps against 1 %, both ending in a bisection on
    // the same boundary), and the half-value bandwidths of the dashpot. Without the
    // requirement (which the design misses in mode 2) the criterion is 90 % of the design's
    // weakest mode.
    let docs = fixed_tmd_specs(|text| {
        let without = text.replace("[requirement]\nscruton = 10\n\n", "");
        assert_ne!(text, without);
        without
    });
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let (t1, t2) = (&docs[0]["sensitivity"], &docs[1]["sensitivity"]);
    assert_eq!(t1["criterion"], "90% of design");
    assert_eq!(t1["criterion"], t2["criterion"]);
    assert!((f(&t1["criterion_zeta"]) - f(&t2["criterion_zeta"])).abs() < 1e-12);
    let dev = &t2["devices"][0];
    assert_eq!(dev["device"], 0);
    for (one_key, list_key) in [
        ("detuning_stiffness_n_per_m", "stiffness_n_per_m"),
        ("detuning_freq_ratio", "freq_ratio"),
        ("damping_n_s_per_m", "damping_n_s_per_m"),
    ] {
        let (a, b) = (&t1[one_key], &dev["ranges"][list_key]);
        assert!(a.is_object() && b.is_object(), "{one_key}: {a} / {b}");
        for field in ["lo_at_search_bound", "hi_at_search_bound"] {
            assert_eq!(a[field], b[field], "{one_key}.{field}");
        }
        // An end at the search bound is the last outward step (the range is wider).
        for (field, bound) in [
            ("design", None),
            ("lo", Some("lo_at_search_bound")),
            ("hi", Some("hi_at_search_bound")),
        ] {
            if bound.is_some_and(|b| a[b] == true) {
                continue;
            }
            let (p, q) = (f(&a[field]), f(&b[field]));
            assert!(
                (p - q).abs() <= 1e-5 * p.abs(),
                "{one_key}.{field}: {p} / {q}"
            );
        }
        assert!(
            [&a, &b].iter().all(|t| t["lo_at_search_bound"] == false),
            "a lower end found on both: {a} / {b}"
        );
    }
    let damping = &dev["ranges"]["damping_ratio"];
    assert!((f(&damping["design"]) - 0.08).abs() < 1e-12, "{damping}");
    assert!((f(&damping["lo_pct"]) - f(&t1["damping_n_s_per_m"]["lo_pct"])).abs() < 1e-3);
    let (h1, h2) = (
        t1["half_value_bandwidth"].as_array().unwrap(),
        dev["half_value_bandwidth"].as_array().unwrap(),
    );
    assert_eq!(h1.len(), 2, "target modes 1 and 2");
    assert_eq!(h1.len(), h2.len());
    for (a, b) in h1.iter().zip(h2) {
        assert_eq!(a["mode"], b["mode"]);
        for (field, tol) in [
            ("peak_zeta", 1e-6),
            ("peak_damping_n_s_per_m", 1e-3),
            ("lo_n_s_per_m", 1e-4),
            ("hi_n_s_per_m", 1e-4),
        ] {
            assert_eq!(a[field].is_null(), b[field].is_null(), "{field}: {a} / {b}");
            if !a[field].is_null() {
                let (p, q) = (f(&a[field]), f(&b[field]));
                assert!((p - q).abs() <= tol * p.abs(), "{field}: {p} / {q}");
            }
        }
    }
}

#[test]
fn a_device_list_result_of_format_2_is_still_read() {
    // Before format 3 a device list's result had a document of its own; the file here was
    // written by that version (4854ed7) for cases/two-end-viscous.toml. `spec` rebuilds
    // the same specification from it as from today's result of the same case (the run is
    // deterministic), apart from the stages' wall times and the command; `simulate` reads it.
    let dir = tempfile::tempdir().unwrap();
    let legacy = format!(
        "{}/tests/format-2/two-end-viscous-result.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let old = read_json(Path::new(&legacy));
    assert_eq!(old["format"], 2);
    assert_eq!(old["kind"], "several-devices");
    assert!(
        old.get("required_zeta").is_some(),
        "format 2's own document"
    );
    let fresh = dir.path().join("fresh");
    run_out(&case_path("two-end-viscous"), &fresh);
    let from_legacy = dir.path().join("legacy");
    let s = cabledamp(&["spec", &legacy, "--out", from_legacy.to_str().unwrap()]);
    assert_eq!(
        s.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&s.stderr)
    );
    let md = |d: &Path| {
        std::fs::read_to_string(d.join("spec.md"))
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with("Sweep:") && !l.starts_with("Command:"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(md(&fresh), md(&from_legacy));
    let spec = read_json(&from_legacy.join("spec.json"));
    assert_eq!(spec["format"], 3);
    for (d, o) in spec["devices"]
        .as_array()
        .unwrap()
        .iter()
        .zip(old["devices"].as_array().unwrap())
    {
        assert_eq!(d["parameters"], o["parameters"]);
    }
    // The stages it recorded, in today's terms.
    assert_eq!(spec["sweep"]["points"], old["sweep"]["points"]);
    assert_eq!(spec["sweep"]["axes"], old["sweep"]["axes"]);
    succeeds(&["simulate", &legacy, "--duration-s", "1", "--quiet"]);
}

#[test]
fn a_bridge_result_mixing_one_device_and_list_cables_is_refused_by_cable() {
    // The writer never mixes them (a bridge's cables are all one kind); a hand-made document
    // that does is refused naming the odd cable, with either kind at the top.
    let dir = tempfile::tempdir().unwrap();
    let (one, list) = (dir.path().join("one"), dir.path().join("list"));
    run_out(&case_path("example-mid-span"), &one);
    run_out(&case_path("two-end-viscous"), &list);
    let (mut a, mut b) = (
        read_json(&one.join("result.json")),
        read_json(&list.join("result.json")),
    );
    a["cable_id"] = "A".into();
    b["cable_id"] = "B".into();
    for (kind, cables, message) in [
        (
            None,
            [a.clone(), b.clone()],
            "a device list's result among one-device cables",
        ),
        (
            Some("several-devices"),
            [b.clone(), a.clone()],
            "a one-device result among device lists",
        ),
    ] {
        let mut doc = serde_json::json!({
            "format": 3, "case": "mixed", "description": null, "command": "cabledamp run",
            "requirement_met": true, "cables": cables,
        });
        if let Some(k) = kind {
            doc["kind"] = k.into();
        }
        let path = dir.path().join("mixed.json");
        std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
        let out = dir.path().join("out");
        let s = spec_out(&path, &out);
        let stderr = String::from_utf8_lossy(&s.stderr);
        assert_eq!(s.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains("cables[1]") && stderr.contains(message),
            "{stderr}"
        );
        assert!(!out.exists(), "nothing written");
    }
}

#[test]
fn a_device_list_s_amplitude_study_is_the_one_device_s_on_one_entry() {
    // The one-device study's first harmonic solves the closed form, the one-entry list's the
    // transfer-matrix function of the cable with its device; the nonlinear mode is the same
    // modal cable with nothing beside. Each point of every curve must agree.
    let docs = fixed_tmd_specs(|text| text);
    let (one, list) = (&docs[0]["amplitude"], &docs[1]["amplitude"]);
    assert_eq!(docs[1]["amplitude"]["device"], 0);
    assert_eq!(docs[1]["amplitude"]["beside"], serde_json::json!([]));
    let (a, b) = (
        one["curves"].as_array().unwrap(),
        list["curves"].as_array().unwrap(),
    );
    assert_eq!(a.len(), b.len());
    assert!(!a.is_empty());
    let close = |x: &serde_json::Value, y: &serde_json::Value, tol: f64, what: &str| match (
        x.as_f64(),
        y.as_f64(),
    ) {
        (Some(x), Some(y)) => assert!(
            (x - y).abs() <= tol * x.abs().max(1e-3),
            "{what}: one device {x}, the list {y}"
        ),
        _ => assert_eq!(x, y, "{what}"),
    };
    let mut total = 0;
    for (ca, cb) in a.iter().zip(b) {
        for key in ["scenario", "mode", "current_a"] {
            assert_eq!(ca[key], cb[key]);
        }
        close(&ca["lock_up_m"], &cb["lock_up_m"], 1e-5, "lock-up");
        let (pa, pb) = (
            ca["points"].as_array().unwrap(),
            cb["points"].as_array().unwrap(),
        );
        assert_eq!(pa.len(), pb.len());
        for (p, q) in pa.iter().zip(pb) {
            let at = format!(
                "mode {} at {} A, {} m",
                ca["mode"], ca["current_a"], p["amplitude_m"]
            );
            assert_eq!(p["method"], q["method"], "{at}");
            for key in ["zeta", "stroke_m", "first_harmonic_zeta"] {
                close(&p[key], &q[key], 1e-6, &at);
            }
            total += 1;
        }
    }
    assert!(total > 400, "{total} points compared");
    // The sized element at the design amplitude in the nonlinear model: one device's at the
    // nominal tension, the list's on its element device.
    let nominal = docs[0]["mr"]["per_scenario"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["tension_factor"] == 1.0)
        .expect("the nominal scenario's MR element");
    // With tension scenarios (0.9, 1.0) the list's element is sized in each, as one
    // device's (the closed form's mode and stroke against the transfer-matrix function's).
    let per = |doc: &serde_json::Value| doc.as_array().expect("per scenario").clone();
    let (a, b) = (
        per(&docs[0]["mr"]["per_scenario"]),
        per(&docs[1]["devices"][0]["mr"]["per_scenario"]),
    );
    assert_eq!(a.len(), 2);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x["tension_factor"], y["tension_factor"]);
        for key in ["freq_hz", "stroke_m", "yield_force_n", "peak_force_n"] {
            close(&x[key], &y[key], 1e-6, key);
        }
    }
    let (p, q) = (
        &nominal["at_design"],
        &docs[1]["devices"][0]["mr"]["at_design"],
    );
    assert_eq!(p["method"], q["method"]);
    for key in ["zeta", "stroke_m", "peak_force_n"] {
        close(&p[key], &q[key], 1e-6, key);
    }
}

#[test]
fn a_device_list_s_stuck_element_keeps_the_damping_of_the_devices_beside_it() {
    // The TMD-MR beside the anchorage damper (the shipped case): below its lock-up the
    // element is stuck and mode 1 keeps the anchorage damper's damping. The time domain
    // (the Galerkin cable with both devices, the slider integrated) decays from above, slides,
    // and ends stuck: its late decay per cycle must be the study's stuck ζ, and it must stop
    // sliding near the study's lock-up amplitude.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    succeeds(&[
        "run",
        &case_path("tmd-plus-anchorage-viscous"),
        "--backend",
        "cpu",
        "--out",
        out.to_str().unwrap(),
    ]);
    let spec = read_json(&out.join("spec.json"));
    let amp = &spec["amplitude"];
    assert_eq!(amp["device"], 0);
    assert_eq!(amp["beside"], serde_json::json!([1]));
    let curve = amp["curves"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["mode"] == 1 && c["current_a"] == 1.0 && c["tension_factor"] == 1.0)
        .expect("mode 1 at 1 A");
    let lock = curve["lock_up_m"].as_f64().expect("the element locks");
    let stuck: Vec<f64> = curve["points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["method"] == "locked")
        .map(|p| p["zeta"].as_f64().unwrap())
        .collect();
    assert!(!stuck.is_empty());
    let stuck_zeta = stuck[0];
    assert!(
        stuck_zeta > 0.005 && stuck.iter().all(|z| (z / stuck_zeta - 1.0).abs() < 1e-9),
        "the stuck mode keeps the anchorage damper's ζ: {stuck:?}"
    );
    let fy = spec["devices"][0]["mr"]["yield_force_n"].as_f64().unwrap();
    // The element is sized so that its first harmonic at the design amplitude is the
    // design's dashpot: the nonlinear mode there keeps the list's ζ (measured 1.2682 %
    // against 1.2653 %).
    let at_design = spec["devices"][0]["mr"]["at_design"]["zeta"]
        .as_f64()
        .unwrap();
    let linear = spec["objective"]["value"].as_f64().unwrap();
    assert!(
        (at_design / linear - 1.0).abs() < 0.01,
        "the sized element at the design amplitude {at_design}, the design {linear}"
    );
    assert_eq!(
        spec["devices"][0]["mr"]["at_design"]["method"],
        "harmonic-balance"
    );
    let sim = cabledamp(&[
        "simulate",
        out.join("result.json").to_str().unwrap(),
        "--mr-model",
        "bingham",
        "--yield-force-n",
        &fy.to_string(),
        "--mr-c0-n-s-per-m",
        "100",
        "--current-a",
        "1",
        "--excitation",
        "free-decay",
        "--mode",
        "1",
        "--amplitude-m",
        "0.45",
        "--duration-s",
        "30",
        "--cable-damping-ratio",
        "0",
        "--json",
        "--quiet",
    ]);
    assert!(
        sim.status.success(),
        "{}",
        String::from_utf8_lossy(&sim.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&sim.stdout).unwrap();
    let decay: Vec<(f64, f64)> = doc["runs"][0]["decay"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                p["amplitude_m"].as_f64().unwrap(),
                p["zeta"].as_f64().unwrap(),
            )
        })
        .collect();
    let late = decay.last().expect("a decay").1;
    assert!(
        (late / stuck_zeta - 1.0).abs() < 0.01,
        "stuck: the time domain's {late}, the study's {stuck_zeta}"
    );
    // simulate's own prediction of the run's decay (the same condensed model on the run's
    // modal cable): stuck at the end as the decay is.
    let predicted = doc["runs"][0]["predicted"]
        .as_array()
        .expect("a device list's decay is predicted");
    let last = predicted.last().expect("predicted points");
    assert_eq!(last["amplitude_m"].as_f64(), decay.last().map(|d| d.0));
    let want = last["zeta"].as_f64().unwrap();
    assert!(
        (want / late - 1.0).abs() < 0.01,
        "stuck: predicted {want}, the time domain's {late}"
    );
    // Where the decay stops sliding: the largest amplitude from which on its ζ stays within
    // 2 % of the stuck one.
    let stops = decay
        .iter()
        .rev()
        .take_while(|(_, z)| *z <= 1.02 * late)
        .last()
        .expect("the decay ends stuck")
        .0;
    assert!(
        (stops / lock - 1.0).abs() < 0.1,
        "the decay stops sliding at {stops} m, the study's lock-up {lock} m"
    );
}

#[test]
fn a_device_list_without_a_study_says_why() {
    // A TMD-MR beside a free-form network: the network has no physical model the study can
    // condense, so the specification has no amplitude section, and says so.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(case_path("systems/tmd-plus-anchorage-viscous"))
        .unwrap()
        .replace(
            "kind = \"viscous\"\nposition_m = 1.86\ndamping_n_s_per_m = 3.76e5",
            "kind = \"network\"\nposition = 0.02\nnetwork = \"parallel(dashpot(1.0), spring(0.5))\"",
        );
    assert!(text.contains("kind = \"network\""));
    let case = dir.path().join("net.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.path().join("spec");
    let spec = spec_json(&case, &out);
    assert!(spec.get("amplitude").is_none());
    let warned = spec["warnings"].as_array().unwrap().iter().any(|w| {
        w.as_str()
            .unwrap()
            .starts_with("no amplitude study of the MR element: ")
    });
    assert!(warned, "{}", spec["warnings"]);
}

#[test]
fn a_sized_element_that_sticks_at_the_design_amplitude_is_said() {
    // A tuned inerter's element at the anchorage (cases/systems): sized so that its first
    // harmonic is the design's dashpot at 0.225 m, but stuck it carries only the inertance's
    // force b·ω²·v(a), less than its yield force up to about twice that amplitude, so a
    // vibration growing from rest finds it stuck there. The study's exact lock-up against
    // that estimate with the bare mode's sin(πa) and ω: measured 0.4685 m against 0.50 m.
    // A TMD's element (the fixed TMD beside the anchorage damper) is not said to stick.
    let dir = tempfile::tempdir().unwrap();
    let spec = spec_json(
        Path::new(&case_path("systems/inerter-anchorage")),
        &dir.path().join("inerter"),
    );
    let mr = &spec["devices"][0]["mr"];
    assert_eq!(mr["at_design"]["method"], "locked", "{mr}");
    assert_eq!(mr["at_design"]["zeta"], 0.0);
    let warning = spec["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|w| w.as_str())
        .find(|w| w.contains("can stick at the design amplitude"))
        .expect("the warning");
    let lock = spec["amplitude"]["curves"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["mode"] == 1 && c["current_a"] == 1.0)
        .and_then(|c| c["lock_up_m"].as_f64())
        .expect("the lock-up at 1 A");
    assert!(warning.contains(&format!("{lock:.4} m")), "{warning}");
    let design = spec["amplitude"]["design_amplitude_m"].as_f64().unwrap();
    assert!(lock > design, "{lock} against {design}");
    let b = spec["devices"][0]["physical"]["inertance_kg"]
        .as_f64()
        .unwrap();
    let a = spec["devices"][0]["parameters"]["position"]
        .as_f64()
        .unwrap();
    let omega = std::f64::consts::TAU * mr["freq_hz"].as_f64().unwrap();
    let fy = mr["yield_force_n"].as_f64().unwrap();
    let estimate = fy / (b * omega * omega * (std::f64::consts::PI * a).sin());
    assert!(
        (lock / estimate - 1.0).abs() < 0.15,
        "lock-up {lock} m, the inertance's estimate {estimate} m"
    );
    let tmd = spec_json(
        Path::new(&case_path("systems/tmd-plus-anchorage-viscous")),
        &dir.path().join("tmd"),
    );
    assert!(
        !tmd["warnings"].to_string().contains("can stick"),
        "{}",
        tmd["warnings"]
    );
}

//! `run` with a device list: several devices optimised together, checked against the
//! one-device pipeline (independent code: the (T)/(S) sweep and analytic gradients), an
//! independent Galerkin discretisation, and the local optimum it claims.

use crate::cli::{cabledamp, f, json_of, read_json as read_json_file};
use crate::devices::{Element, galerkin};
use cabledamp::case::devices::parse_list_case;
use cabledamp::refine::list::ListProblem;

const CABLE: &str = "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ndiameter_m = 0.225\n";

fn case_path(name: &str) -> String {
    format!("{}/cases/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// The largest stroke of any device in any listed mode and scenario of a result's limits.
fn largest_stroke(doc: &serde_json::Value) -> f64 {
    doc["limits"]["motion"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| f(&m["stroke_m"]))
        .fold(0.0, f64::max)
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> String {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn a_one_device_list_finds_the_one_device_optimum() {
    let dir = tempfile::tempdir().unwrap();
    let design = "position = [0.05, 0.5]\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.3]\ndamping_ratio = [0.01, 0.5]\n";
    let objective = "[objective]\nkind = \"max-min-damping\"\nmodes = [1, 2, 3]\n";
    let one = write(
        &dir,
        "one.toml",
        &format!("{CABLE}[device]\nkind = \"tmd\"\n[design]\n{design}{objective}"),
    );
    let list = write(
        &dir,
        "list.toml",
        &format!("{CABLE}[[devices]]\nkind = \"tmd\"\n{design}{objective}"),
    );
    let a = json_of(&["run", &one, "--json", "--quiet", "--backend", "cpu"]);
    let b = json_of(&["run", &list, "--json", "--quiet", "--backend", "cpu"]);
    let (za, zb) = (f(&a["objective"]["value"]), f(&b["objective"]["value"]));
    // The same max-min optimum by two pipelines (0.7006 % here).
    assert!((za - zb).abs() < 2e-3 * za, "{za} vs {zb}");
    assert_eq!(b["verified"], true);
    let position = f(&b["devices"][0]["parameters"]["position"]);
    assert!((position - f(&a["design"]["position"])).abs() < 0.01, "{b}");
    // Tension scenarios: the physical device stays as built (ν, ξ ∝ 1/√f) in both pipelines.
    let robust = "[robust]\ntension_factors = [0.85, 1.0, 1.15]\n";
    let design = "position = 0.45\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.3]\ndamping_ratio = [0.01, 0.5]\n";
    let viscous = "[[devices]]\nkind = \"viscous\"\nposition = 0.03\nviscous_coef = [0.2, 10.0]\n";
    let one = write(
        &dir,
        "one-robust.toml",
        &format!(
            "{CABLE}[device]\nkind = \"viscous\"\n[design]\nposition = 0.03\nviscous_coef = [0.2, 10.0]\n{objective}{robust}"
        ),
    );
    let list = write(
        &dir,
        "list-robust.toml",
        &format!("{CABLE}{viscous}{objective}{robust}"),
    );
    let a = json_of(&["run", &one, "--json", "--quiet", "--backend", "cpu"]);
    let b = json_of(&["run", &list, "--json", "--quiet", "--backend", "cpu"]);
    let (za, zb) = (f(&a["objective"]["value"]), f(&b["objective"]["value"]));
    assert!((za - zb).abs() < 2e-3 * za, "viscous, robust: {za} vs {zb}");
    let one = write(
        &dir,
        "one-robust-tmd.toml",
        &format!("{CABLE}[device]\nkind = \"tmd\"\n[design]\n{design}{objective}{robust}"),
    );
    let list = write(
        &dir,
        "list-robust-tmd.toml",
        &format!("{CABLE}[[devices]]\nkind = \"tmd\"\n{design}{objective}{robust}"),
    );
    let a = json_of(&["run", &one, "--json", "--quiet", "--backend", "cpu"]);
    let b = json_of(&["run", &list, "--json", "--quiet", "--backend", "cpu"]);
    let (za, zb) = (f(&a["objective"]["value"]), f(&b["objective"]["value"]));
    assert!((za - zb).abs() < 2e-3 * za, "TMD, robust: {za} vs {zb}");
    assert_eq!(b["scenarios"].as_array().unwrap().len(), 3);
}

#[test]
fn the_tmd_plus_anchorage_viscous_case_is_verified_and_locally_optimal() {
    let path = case_path("tmd-plus-anchorage-viscous");
    let doc = json_of(&["run", &path, "--json", "--quiet"]);
    assert_eq!(doc["verified"], true);
    assert_eq!(doc["requirement_met"], true);
    let objective = f(&doc["objective"]["value"]);
    // The weakest of modes 1-3 is the objective.
    let zetas: Vec<f64> = doc["scenarios"][0]["target_modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| f(&m["zeta"]))
        .collect();
    assert_eq!(zetas.len(), 3);
    assert!((zetas.iter().copied().fold(1.0, f64::min) - objective).abs() < 1e-12);
    // Both devices are reported with physical values, loads and an MR element.
    for d in doc["devices"].as_array().unwrap() {
        assert!(d["physical"]["position_m"].is_number(), "{d}");
        assert_eq!(d["loads"].as_array().unwrap().len(), 3, "{d}");
        assert!(f(&d["mr"]["peak_force_n"]) > 0.0, "{d}");
    }
    // The design against the independent Galerkin discretisation: modes 1-3.
    let p = |d: usize, k: &str| f(&doc["devices"][d]["parameters"][k]);
    let lambda2 = f(&doc["scenarios"][0]["lambda2"]);
    let elements = [
        Element::Tmd {
            at: p(0, "position"),
            mu: p(0, "mass_ratio"),
            nu: p(0, "freq_ratio"),
            eta: p(0, "damping_ratio"),
        },
        Element::Dashpot {
            at: p(1, "position"),
            xi: p(1, "viscous_coef"),
        },
    ];
    let roots = galerkin(lambda2, 0.0, &elements, 160);
    // Every mode reported, the damper mode and cable modes 1-5, from its |S| and ζ.
    let modes = doc["scenarios"][0]["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6, "{modes:?}");
    for m in modes {
        let (freq, zeta) = (f(&m["freq"]), f(&m["zeta"]));
        let s = cabledamp::model::Complex::new(-zeta * freq, freq * (1.0 - zeta * zeta).sqrt());
        let near = roots
            .iter()
            .min_by(|a, b| (**a - s).abs().total_cmp(&(**b - s).abs()))
            .unwrap();
        assert!((*near - s).abs() < 1e-6 * s.abs(), "{s:?} vs {near:?}");
    }
    // No small move of any free parameter does better (the refinement converged): each
    // coordinate ±0.01 of its range, with the verified solver.
    let text = std::fs::read_to_string(&path).unwrap();
    let case = parse_list_case(&text, &path).unwrap();
    let problem = ListProblem::new(&case);
    let values: Vec<Vec<f64>> = doc["devices"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&case.devices)
        .map(|(d, t)| {
            t.params
                .iter()
                .map(|(n, _)| f(&d["parameters"][n.key()]))
                .collect()
        })
        .collect();
    let u = problem.unit(&values);
    let here = problem.evaluate(&u, true).unwrap().worst();
    assert!((here - objective).abs() < 1e-9, "{here} vs {objective}");
    for j in 0..u.len() {
        for h in [-0.01, 0.01] {
            let mut v = u.clone();
            v[j] = (v[j] + h).clamp(0.0, 1.0);
            let there = problem.evaluate(&v, true).unwrap().worst();
            assert!(there <= here + 1e-5, "axis {j} {h}: {there} > {here}");
        }
    }
}

#[test]
fn the_shipped_device_list_cases_run_and_meet_their_requirement() {
    for name in ["two-end-viscous", "inerter-anchorage"] {
        let doc = json_of(&["run", &case_path(name), "--json", "--quiet"]);
        assert_eq!(doc["verified"], true, "{name}");
        assert_eq!(doc["requirement_met"], true, "{name}");
    }
    // --out: the documents and one design curve per free parameter, nothing else.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tid");
    let run = cabledamp(&[
        "run",
        &case_path("inerter-anchorage"),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(run.status.code(), Some(0));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "amplitude-damping.svg",
            "device-0-damping_ratio.svg",
            "device-0-freq_ratio.svg",
            "result.json",
            "spec.csv",
            "spec.json",
            "spec.md"
        ]
    );
    let spec = std::fs::read_to_string(out.join("spec.md")).unwrap();
    assert!(
        spec.contains("## Device 0: inerter") && spec.contains("MR element"),
        "{spec}"
    );
    // Symmetric dampers at both ends come out alike.
    let doc = json_of(&["run", &case_path("two-end-viscous"), "--json", "--quiet"]);
    let xi = |d: usize| f(&doc["devices"][d]["parameters"]["viscous_coef"]);
    assert!(
        (xi(0) - xi(1)).abs() < 0.02 * xi(0),
        "{} vs {}",
        xi(0),
        xi(1)
    );
    // The tuned inerter beats the plain viscous damper at the same place on mode 1.
    let tid = json_of(&["run", &case_path("inerter-anchorage"), "--json", "--quiet"]);
    let viscous = json_of(&["run", &case_path("viscous-2pct"), "--json", "--quiet"]);
    assert!(
        f(&tid["objective"]["value"]) > 2.0 * f(&viscous["objective"]["value"]),
        "{} vs {}",
        tid["objective"]["value"],
        viscous["objective"]["value"]
    );
}

#[test]
fn min_mass_and_robust_scenarios_with_a_device_list() {
    let dir = tempfile::tempdir().unwrap();
    let devices = "[[devices]]\nkind = \"tmd\"\nposition = 0.45\nmass_ratio = [0.001, 0.05]\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.02, 0.4]\n\
                   [[devices]]\nkind = \"viscous\"\nposition = 0.02\nviscous_coef = 2.5\n";
    let min_mass = write(
        &dir,
        "mm.toml",
        &format!(
            "{CABLE}{devices}[objective]\nkind = \"min-mass\"\nmodes = [1]\n[requirement]\ndamping_ratio = 0.04\n"
        ),
    );
    let doc = json_of(&["run", &min_mass, "--json", "--quiet", "--backend", "cpu"]);
    assert_eq!(doc["requirement_met"], true, "{doc}");
    // The least mass meets the requirement with (almost) nothing to spare.
    assert!(f(&doc["requirement"]["margin"]) < 2e-4, "{doc}");
    let mass = f(&doc["objective"]["value"]);
    assert!(mass > 0.001 && mass < 0.05, "{mass}");
    // Tension ±10 %: the physical devices stay; each scenario is reported and verified.
    let robust = write(
        &dir,
        "robust.toml",
        &format!(
            "{CABLE}{}[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n[robust]\ntension_factors = [0.9, 1.0, 1.1]\n",
            devices.replace("[0.001, 0.05]", "0.01")
        ),
    );
    let doc = json_of(&["run", &robust, "--json", "--quiet", "--backend", "cpu"]);
    let scenarios = doc["scenarios"].as_array().unwrap();
    assert_eq!(scenarios.len(), 3);
    let worst = scenarios
        .iter()
        .map(|s| f(&s["target_modes"][0]["zeta"]))
        .fold(1.0, f64::min);
    assert!((worst - f(&doc["objective"]["value"])).abs() < 1e-12);
    assert!(scenarios.iter().all(|s| s["verified"] == true));
}

#[test]
fn bad_device_list_cases_exit_2_naming_the_field_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let tmd = "[[devices]]\nkind = \"tmd\"\nposition = [0.1, 0.5]\nmass_ratio = 0.01\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.02, 0.4]\n";
    let objective = "[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n";
    let cases = [
        (
            format!(
                "{CABLE}{}{objective}",
                tmd.replace("[0.1, 0.5]", "[0.5, 0.1]")
            ),
            "devices[0].position",
        ),
        (
            format!(
                "{CABLE}{}{objective}",
                tmd.replace("[0.1, 0.5]", "[0.1, 1.5]")
            ),
            "devices[0].position",
        ),
        (
            format!(
                "{CABLE}{}{objective}",
                tmd.replace("mass_ratio = 0.01", "mass_ratio = [-0.01, 0.02]")
            ),
            "devices[0].mass_ratio",
        ),
        (
            format!(
                "{CABLE}{}{objective}",
                tmd.replace("mass_ratio = 0.01", "mass_kg = [50.0, 200.0]")
                    .replace("freq_ratio = [0.8, 1.2]", "stiffness_n_per_m = 5000.0")
            ),
            "devices[0].stiffness_n_per_m",
        ),
        (
            format!("{CABLE}{tmd}[objective]\nkind = \"max-min-damping\"\nmodes = [0, 1]\n"),
            "objective.modes",
        ),
        (
            format!(
                "{CABLE}[[devices]]\nkind = \"viscous\"\nposition = 0.02\nviscous_coef = 1.0\n{objective}"
            ),
            "devices",
        ),
        (
            format!(
                "{CABLE}{}{objective}",
                tmd.replace("kind = \"tmd\"", "kind = \"magic\"")
            ),
            "devices[0].kind",
        ),
        (format!("{CABLE}{tmd}"), "objective"),
    ];
    for (text, field) in cases {
        let path = write(&dir, "bad.toml", &text);
        let out_dir = dir.path().join("out");
        let out = cabledamp(&["run", &path, "--out", out_dir.to_str().unwrap(), "--quiet"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text}\n{stderr}");
        assert!(stderr.contains(field), "{field}: {stderr}");
        assert!(!out_dir.exists(), "{field}: partial output");
    }
    // The GPU does not run device lists: exit 2 with the reason.
    let path = write(&dir, "ok.toml", &format!("{CABLE}{tmd}{objective}"));
    let out = cabledamp(&["run", &path, "--backend", "gpu", "--quiet"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("device list"));
}

#[test]
fn a_bridge_takes_a_device_list_per_cable() {
    let dir = tempfile::tempdir().unwrap();
    let cables = "[[cables]]\nid = \"A1\"\nlength_m = 80.0\nmass_per_m = 60.0\ntension_n = 3e6\naxial_stiffness_n = 1.5e9\ndiameter_m = 0.16\n\
                  [[cables]]\nid = \"A2\"\nlength_m = 120.0\nmass_per_m = 80.0\ntension_n = 4e6\naxial_stiffness_n = 2e9\ninclination_deg = 30.0\ndiameter_m = 0.18\n";
    let devices = "[[devices]]\nkind = \"tmd\"\nposition = 0.4\nmass_ratio = 0.01\nfreq_ratio = [0.8, 1.3]\ndamping_ratio = [0.02, 0.5]\n\
                   [[devices]]\nkind = \"viscous\"\nposition_m = 1.6\nviscous_coef = [0.1, 20.0]\n\
                   [objective]\nkind = \"max-min-damping\"\nmodes = [1, 2]\n";
    let path = write(
        &dir,
        "bridge.toml",
        &format!("name = \"b\"\n{cables}{devices}"),
    );
    let out_dir = dir.path().join("out");
    let doc = json_of(&["run", &path, "--json", "--quiet", "--backend", "cpu"]);
    let docs = doc["cables"].as_array().unwrap();
    assert_eq!(docs.len(), 2);
    assert_eq!(docs[0]["cable_id"], "A1");
    assert_eq!(docs[1]["cable_id"], "A2");
    // The dashpot is 1.6 m from each cable's anchorage: 2 % of 80 m, 1.33 % of 120 m.
    for (d, l) in docs.iter().zip([80.0, 120.0]) {
        assert_eq!(d["verified"], true);
        let r = f(&d["devices"][1]["parameters"]["position"]);
        assert!((r - 1.6 / l).abs() < 1e-12, "{r}");
    }
    let run = cabledamp(&[
        "run",
        &path,
        "--out",
        out_dir.to_str().unwrap(),
        "--quiet",
        "--backend",
        "cpu",
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(out_dir.join("A2-device-1-viscous_coef.svg").is_file());
    let spec = std::fs::read_to_string(out_dir.join("spec.md")).unwrap();
    assert!(
        spec.contains("cable A1") && spec.contains("cable A2"),
        "{spec}"
    );
    // `spec` rebuilds the bridge's specification from its result alone.
    let again = dir.path().join("again");
    let s = cabledamp(&[
        "spec",
        out_dir.join("result.json").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(
        s.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&s.stderr)
    );
    let rebuilt = std::fs::read_to_string(again.join("spec.md")).unwrap();
    let body = |t: &str| {
        t.lines()
            .filter(|l| !l.starts_with("Command:"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body(&spec), body(&rebuilt));
    assert_eq!(
        std::fs::read(out_dir.join("A2-device-1-viscous_coef.svg")).unwrap(),
        std::fs::read(again.join("A2-device-1-viscous_coef.svg")).unwrap()
    );
    // Its spec.json is the one-device bridge's schedule: every cable's specification.
    let schedule = read_json_file(&again.join("spec.json"));
    assert_eq!(schedule["cables"], 2);
    assert_eq!(schedule["all_requirements_met"], true);
    assert_eq!(schedule["schedule"][1]["cable"]["id"], "A2");
    assert_eq!(schedule["schedule"][1]["kind"], "several-devices");
    // `run` wrote the same document, apart from the command lines.
    fn without_commands(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.remove("command");
                m.values_mut().for_each(without_commands);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(without_commands),
            _ => {}
        }
    }
    let mut first = read_json_file(&out_dir.join("spec.json"));
    let mut rebuilt = schedule.clone();
    without_commands(&mut first);
    without_commands(&mut rebuilt);
    assert_eq!(first, rebuilt);
    let csv = std::fs::read_to_string(again.join("spec.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 4,
        "a row per device of each cable: {csv}"
    );
    // A device position beyond one cable's length names that cable.
    let bad = write(
        &dir,
        "bad.toml",
        &format!(
            "name = \"b\"\n{cables}{}",
            devices.replace("position_m = 1.6", "position_m = 100.0")
        ),
    );
    let out = cabledamp(&["run", &bad, "--quiet"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("cables[0] (A1): devices[1].position_m"),
        "{stderr}"
    );
    assert!(!stderr.contains("A2"), "{stderr}");
}

#[test]
fn stroke_and_force_limits_hold_for_every_device_of_a_list() {
    let dir = tempfile::tempdir().unwrap();
    // One TMD as a one-entry list against the one-device pipeline (its closed-form mode
    // shapes and analytic gradients) under the same stroke limit: the same constrained
    // optimum, on the limit.
    let design =
        "position = 0.5\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n";
    let rest = "[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n[requirement]\nscruton = 10\nmax_stroke_m = 0.3\n";
    let one = write(
        &dir,
        "one.toml",
        &format!("{CABLE}[device]\nkind = \"tmd\"\n[design]\n{design}{rest}"),
    );
    let list = write(
        &dir,
        "list.toml",
        &format!("{CABLE}[[devices]]\nkind = \"tmd\"\n{design}{rest}"),
    );
    let a = json_of(&["run", &one, "--json", "--quiet", "--backend", "cpu"]);
    let b = json_of(&["run", &list, "--json", "--quiet", "--backend", "cpu"]);
    let (za, zb) = (f(&a["objective"]["value"]), f(&b["objective"]["value"]));
    assert!((za - zb).abs() < 2e-3 * za, "{za} vs {zb}");
    assert_eq!(b["limits"]["met"], true, "{}", b["limits"]);
    let stroke = largest_stroke(&b);
    assert!(
        (stroke - 0.3).abs() < 1e-3 * 0.3,
        "stroke {stroke}: the limit binds"
    );
    // The shipped TMD + anchorage dashpot: unconstrained, the TMD strokes 0.270 m and the
    // dashpot pushes 91 kN in mode 3; a 0.25 m stroke limit binds, and a 50 kN force limit
    // holds for the dashpot force C·ω·stroke recomputed here from the reported physical
    // values, modes and strokes.
    let text = std::fs::read_to_string(case_path("tmd-plus-anchorage-viscous")).unwrap();
    let free = json_of(&[
        "run",
        &case_path("tmd-plus-anchorage-viscous"),
        "--json",
        "--quiet",
    ]);
    let unconstrained = f(&free["objective"]["value"]);
    let limited = |name: &str, line: &str| {
        let path = write(
            &dir,
            name,
            &text.replace("scruton = 10", &format!("scruton = 10\n{line}")),
        );
        json_of(&["run", &path, "--json", "--quiet"])
    };
    let stroke_limited = limited("stroke.toml", "max_stroke_m = 0.25");
    assert_eq!(stroke_limited["limits"]["met"], true);
    assert!((largest_stroke(&stroke_limited) - 0.25).abs() < 1e-3 * 0.25);
    let z = f(&stroke_limited["objective"]["value"]);
    assert!(
        z < unconstrained && z > 0.95 * unconstrained,
        "{z} vs {unconstrained}"
    );
    let force_limited = limited("force.toml", "max_force_n = 50000");
    assert_eq!(force_limited["limits"]["met"], true);
    let omega0 = std::f64::consts::PI / 93.0 * (5.017e6f64 / 114.09).sqrt();
    let mut largest: f64 = 0.0;
    for d in force_limited["devices"].as_array().unwrap() {
        let c = f(&d["physical"]["damping_n_s_per_m"]);
        for l in d["loads"].as_array().unwrap() {
            let m = force_limited["scenarios"][0]["modes"]
                .as_array()
                .unwrap()
                .iter()
                .find(|m| m["number"] == l["mode"] && m["device"].is_null())
                .unwrap();
            let omega = f(&m["freq"]) * omega0;
            largest = largest.max(c * omega * f(&l["stroke_m"]));
        }
    }
    assert!(
        largest <= 50000.0 * (1.0 + 1e-5) && largest > 0.99 * 50000.0,
        "largest dashpot force {largest} N"
    );
    // A limit no design meets is reported, exit 1.
    let path = write(
        &dir,
        "tight.toml",
        &text.replace("scruton = 10", "scruton = 10\nmax_stroke_m = 0.02"),
    );
    let out = cabledamp(&["run", &path, "--quiet"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("NOT met"));
}

#[test]
fn a_tmd_beside_a_dashpot_is_swept_on_the_gpu_to_the_cpus_optimum() {
    if crate::gpu::gpu(cabledamp::sweep::Precision::F32).is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(case_path("tmd-plus-anchorage-viscous")).unwrap();
    // Three tension scenarios: each its own job, ν and ξ of the devices as built.
    let robust = write(
        &dir,
        "robust.toml",
        &format!("{text}\n[robust]\ntension_factors = [0.9, 1.0, 1.1]\n"),
    );
    for path in [
        case_path("tmd-plus-anchorage-viscous"),
        case_path("two-end-viscous"),
        robust,
    ] {
        let run =
            |backend: &str| json_of(&["run", &path, "--json", "--quiet", "--backend", backend]);
        let (cpu, gpu) = (run("cpu"), run("gpu"));
        assert_eq!(cpu["sweep"]["backend"], "cpu");
        assert_eq!(gpu["sweep"]["backend"], "gpu", "{path}");
        assert_eq!(gpu["verified"], true);
        let (a, b) = (f(&cpu["objective"]["value"]), f(&gpu["objective"]["value"]));
        assert!((a - b).abs() < 1e-4 * a, "{path}: {a} vs {b}");
    }
    // What the kernels cannot do is refused with the reason.
    let limited = write(
        &dir,
        "limited.toml",
        &text.replace("scruton = 10", "scruton = 10\nmax_stroke_m = 0.25"),
    );
    let out = cabledamp(&["run", &limited, "--backend", "gpu", "--quiet"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("limits"));
    let out = cabledamp(&[
        "run",
        &case_path("inerter-anchorage"),
        "--backend",
        "gpu",
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("plain dashpot"));
}

/// A tensioned beam (ξ = 1000, clamped ends), given by its nondimensional data.
const BEAM: &str = "[cable]\nlambda2 = 0\nbending_xi = 1000\nends = \"clamped\"\n";
/// Mode 1's damping.
const MODE_1: &str = "[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n";
/// A dashpot at 2 % of the span, its coefficient free.
const NEAR: &str = "position = 0.02\nviscous_coef = [0.2, 20.0]\n";
/// A dashpot at 98 % of the span.
const FAR: &str = "[[devices]]\nkind = \"viscous\"\nposition = 0.98\nviscous_coef = [0.2, 20.0]\n";

#[test]
fn device_lists_on_a_bending_cable() {
    // The tensioned beam with a device list: the compound-matrix function (model/system/
    // beam.rs), against the one-device pipeline's closed form (model/beam.rs) and docs/model.md
    // §10's near-end law ζ ≈ ζ_string·(1 − 1/(2ξa/L)) for clamped ends at ξa/L = 20.
    let dir = tempfile::tempdir().unwrap();
    let (beam, objective, near) = (BEAM, MODE_1, NEAR);
    let one = write(
        &dir,
        "one.toml",
        &format!("{beam}[device]\nkind = \"viscous\"\n[design]\n{near}{objective}"),
    );
    let list = write(
        &dir,
        "list.toml",
        &format!("{beam}[[devices]]\nkind = \"viscous\"\n{near}{objective}"),
    );
    let far = FAR;
    let two = write(
        &dir,
        "two.toml",
        &format!("{beam}[[devices]]\nkind = \"viscous\"\n{near}{far}{objective}"),
    );
    let a = json_of(&["run", &one, "--json", "--quiet", "--backend", "cpu"]);
    let b = json_of(&["run", &list, "--json", "--quiet", "--backend", "cpu"]);
    let (za, zb) = (f(&a["objective"]["value"]), f(&b["objective"]["value"]));
    assert!((za - zb).abs() < 1e-4 * za, "{za} vs {zb}");
    let law = 0.5106 * 0.02 * (1.0 - 1.0 / 40.0);
    assert!((zb - law).abs() < 0.01 * law, "{zb} vs the law's {law}");
    assert_eq!(b["verified"], true);
    let bending = &b["scenarios"][0]["bending"];
    assert_eq!(bending["ends"], "clamped");
    assert!(
        (f(&bending["xi_at_device"]) - 20.0).abs() < 1e-9,
        "{bending}"
    );
    // Dampers at both ends: slightly more than the sum (docs/model.md §9), on the beam too.
    let c = json_of(&["run", &two, "--json", "--quiet", "--backend", "cpu"]);
    let zc = f(&c["objective"]["value"]);
    assert!(zc > 2.0 * zb && zc < 2.1 * zb, "{zc} vs 2 × {zb}");
    // The GPU does not sweep device lists on a beam: refused with the reason.
    let out = cabledamp(&["run", &two, "--quiet", "--backend", "gpu"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("not with bending stiffness"), "{stderr}");

    // Intrinsic damping on the beam (the bare beam's mode-1 ζ = 0.1 %): the one-device
    // pipeline (Closed's terms through the beam's function with c̄) and the list agree, and
    // the damping required is checked on the total, about the device's part plus the bare
    // cable's (the dashpot hardly changes mode 1's shape where the cable moves).
    let damped = beam.replace(
        "ends = \"clamped\"\n",
        "ends = \"clamped\"\nintrinsic_damping_ratio = 0.001\n",
    );
    let one = write(
        &dir,
        "one-damped.toml",
        &format!("{damped}[device]\nkind = \"viscous\"\n[design]\n{near}{objective}"),
    );
    let list = write(
        &dir,
        "list-damped.toml",
        &format!("{damped}[[devices]]\nkind = \"viscous\"\n{near}{objective}"),
    );
    let a = json_of(&["run", &one, "--json", "--quiet", "--backend", "cpu"]);
    let b = json_of(&["run", &list, "--json", "--quiet", "--backend", "cpu"]);
    let (za_d, zb_d) = (f(&a["objective"]["value"]), f(&b["objective"]["value"]));
    assert!((za_d - zb_d).abs() < 1e-4 * za_d, "{za_d} vs {zb_d}");
    assert!(
        (zb_d - (zb + 0.001)).abs() < 2e-4 * zb,
        "{zb_d} vs {zb} + 0.001"
    );
}

#[test]
fn a_fixed_list_on_a_bending_cable_in_modes_and_frf() {
    // The one-entry list on the beam against the one-device flags.
    let dir = tempfile::tempdir().unwrap();
    let beam = BEAM;
    // A fixed configuration: modes --system and frf --system on the beam, the one-entry
    // list against the one-device flags.
    let fixed = write(
        &dir,
        "fixed.toml",
        &format!("{beam}[[devices]]\nkind = \"viscous\"\nposition = 0.02\nviscous_coef = 2.7\n"),
    );
    let sys = json_of(&["modes", "--system", &fixed, "--json", "--modes", "3"]);
    let flags = json_of(&[
        "modes",
        "--bending-xi",
        "1000",
        "--ends",
        "clamped",
        "--device",
        "viscous",
        "--position",
        "0.02",
        "--viscous-coef",
        "2.7",
        "--json",
        "--modes",
        "3",
    ]);
    assert_eq!(sys["bending"]["xi"], 1000.0);
    for n in 1..=3u64 {
        let pick = |doc: &serde_json::Value| {
            doc["modes"]
                .as_array()
                .unwrap()
                .iter()
                .find(|m| m["label"] == "cable" && m["number"] == n)
                .map(|m| (f(&m["s_re"]), f(&m["s_im"])))
                .unwrap()
        };
        let (x, y) = (pick(&sys), pick(&flags));
        assert!(
            (x.0 - y.0).abs() < 1e-9 && (x.1 - y.1).abs() < 1e-9,
            "mode {n}: {x:?} vs {y:?}"
        );
    }
    let out = cabledamp(&["frf", "--system", &fixed]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("bending stiffness"));
}

#[test]
fn bad_bending_data_of_a_list_exits_2_naming_the_field() {
    // Bad bending data in a run and in a fixed configuration, and ξ ∝ √T out of range.
    let dir = tempfile::tempdir().unwrap();
    let objective = MODE_1;
    let near = NEAR;
    // Bad input names the field and exits 2.
    for (cable, field) in [
        (
            "[cable]\nlambda2 = 0\nbending_xi = 2\nends = \"clamped\"\n",
            "cable.bending_xi",
        ),
        (
            "[cable]\nlambda2 = 0.5\nbending_xi = 100\nends = \"clamped\"\n",
            "cable.lambda2",
        ),
        ("[cable]\nlambda2 = 0\nbending_xi = 100\n", "cable.ends"),
        (
            "[cable]\nlambda2 = 0\nflexural_rigidity_n_m2 = 1e6\nends = \"clamped\"\n",
            "cable.flexural_rigidity_n_m2",
        ),
    ] {
        for (name, rest, command) in [
            (
                "bad-run.toml",
                format!("[[devices]]\nkind = \"viscous\"\n{near}{objective}"),
                "run",
            ),
            (
                "bad-fixed.toml",
                "[[devices]]\nkind = \"viscous\"\nposition = 0.02\nviscous_coef = 2.7\n"
                    .to_string(),
                "modes",
            ),
        ] {
            let path = write(&dir, name, &format!("{cable}{rest}"));
            let out = match command {
                "run" => cabledamp(&[
                    "run",
                    &path,
                    "--out",
                    &dir.path().join("bad-out").display().to_string(),
                ]),
                _ => cabledamp(&["modes", "--system", &path]),
            };
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{command} {field}: {stderr}");
            assert!(stderr.contains(field), "{command} {field}: {stderr}");
            assert!(!dir.path().join("bad-out").exists());
        }
    }
    // ξ ∝ √T: a tension factor that takes ξ below its range is refused, naming the factor.
    let robust = write(
        &dir,
        "robust.toml",
        &format!(
            "[cable]\nlambda2 = 0\nbending_xi = 5.2\nends = \"hinged\"\n[[devices]]\nkind = \"viscous\"\n{near}{objective}[robust]\ntension_factors = [0.8, 1.0]\n"
        ),
    );
    let out = cabledamp(&["run", &robust, "--quiet"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("cable.bending_xi") && stderr.contains("0.8"),
        "{stderr}"
    );
}

#[test]
fn a_bridge_of_device_lists_takes_each_cable_s_bending() {
    // Each cable's bending stiffness from its own row.
    let dir = tempfile::tempdir().unwrap();
    let objective = MODE_1;
    let near = NEAR;
    let far = FAR;
    // A bridge: each cable's bending comes from its own row. Two like cables, one with the
    // upper-bound EI of a 37-strand stay (clamped): bending lowers its dashpots' optimum.
    let row = "length_m = 60.0\nmass_per_m = 45.0\ntension_n = 3.0e6\naxial_stiffness_n = 1.1e9\ninclination_deg = 60.0\ndiameter_m = 0.16\n";
    let bridge = write(
        &dir,
        "bridge.toml",
        &format!(
            "name = \"b\"\n[[cables]]\nid = \"B1\"\n{row}flexural_rigidity_n_m2 = 4.8e5\nends = \"clamped\"\n[[cables]]\nid = \"B2\"\n{row}[[devices]]\nkind = \"viscous\"\n{near}{far}{objective}"
        ),
    );
    let doc = json_of(&["run", &bridge, "--json", "--quiet", "--backend", "cpu"]);
    let (b1, b2) = (&doc["cables"][0], &doc["cables"][1]);
    assert_eq!(b1["scenarios"][0]["bending"]["ends"], "clamped", "{b1}");
    assert!(b2["scenarios"][0].get("bending").is_none(), "{b2}");
    let (z1, z2) = (f(&b1["objective"]["value"]), f(&b2["objective"]["value"]));
    assert!(z1 < 0.97 * z2 && z1 > 0.8 * z2, "{z1} vs {z2}");
}

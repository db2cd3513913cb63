//! Regression tests of the hostile-input campaign (issue 9), one or more per defect, through
//! the command line: sizes beyond the documented limits, degenerate and extreme physics,
//! hand-edited results, output paths of every kind, messages, and the backend choice.

use crate::cli::{cabledamp, case_path, read_json, rejects, succeeds};
use std::fs;
use std::path::Path;

pub(crate) const SMALL_SWEEP: [&str; 12] = [
    "sweep",
    "--backend",
    "cpu",
    "--quiet",
    "--position",
    "0.1:0.5:3",
    "--mass-ratio",
    "0.02",
    "--freq-ratio",
    "0.9:1.1:3",
    "--damping-ratio",
    "0.1",
];

pub(crate) fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

pub(crate) fn with(base: &[&str], extra: &[&str]) -> Vec<String> {
    base.iter().chain(extra).map(|s| s.to_string()).collect()
}

pub(crate) fn run_args(args: &[String]) -> std::process::Output {
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    cabledamp(&refs)
}

/// A shell command line run in `dir`, the binary in `$B` (for redirects and pipes).
pub(crate) fn shell(dir: &Path, script: &str) -> std::process::Output {
    std::process::Command::new("sh")
        .arg("-c")
        .arg(script)
        .current_dir(dir)
        .env("B", env!("CARGO_BIN_EXE_cabledamp"))
        .output()
        .unwrap()
}

/// `run CASE --backend cpu --quiet --out OUT`.
pub(crate) fn run_into(case: &str, out: &Path) -> std::process::Output {
    cabledamp(&[
        "run",
        case,
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ])
}

/// The example case with its `[design]` lines replaced.
fn case_with(dir: &Path, name: &str, replace: &[(&str, &str)]) -> String {
    let mut text = fs::read_to_string(case_path("example-mid-span")).unwrap();
    for (a, b) in replace {
        assert!(text.contains(a), "{a}");
        text = text.replace(a, b);
    }
    let path = dir.join(name);
    fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn sizes_beyond_the_limits_exit_2_before_any_allocation() {
    // 1: a huge axis count.
    for n in ["18446744073709551615", "4294967296", "100001"] {
        rejects(
            &[
                "sweep",
                "--backend",
                "cpu",
                "--quiet",
                "--damping-ratio",
                &format!("0.1:0.2:{n}"),
            ],
            "--damping-ratio",
            n,
        );
    }
    // 3: the grid's point count overflows 64 bits.
    let out = cabledamp(&[
        "sweep",
        "--backend",
        "cpu",
        "--quiet",
        "--position",
        "0.02:0.5:65536",
        "--mass-ratio",
        "0.005:0.1:65536",
        "--freq-ratio",
        "0.8:1.2:65536",
        "--damping-ratio",
        "log:0.01:1:65536",
        "--lambda2",
        "0:1:65536",
        "--modes",
        "2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("more than the 4294967295"),
        "{}",
        stderr_of(&out)
    );
    // 2: a huge scenario count in a case file.
    let dir = tempfile::tempdir().unwrap();
    for count in ["9223372036854775807", "1000000000000", "100000000"] {
        let text = fs::read_to_string(case_path("min-mass-robust")).unwrap();
        let text = text.replace(
            "tension_factors = [0.95, 1.0, 1.05]",
            &format!("tension_factors = {{ from = 0.95, to = 1.05, count = {count} }}"),
        );
        assert!(text.contains(count));
        let path = dir.path().join("robust.toml");
        fs::write(&path, text).unwrap();
        rejects(
            &["run", path.to_str().unwrap(), "--backend", "cpu", "--quiet"],
            "robust.tension_factors.count",
            count,
        );
    }
}

#[test]
fn absurd_physics_is_refused_with_the_range() {
    // 5, 7: massless and extreme devices, absurd cables.
    for (args, flag, value) in [
        (
            vec!["modes", "--mass-ratio", "0"],
            "--mass-ratio",
            "[1e-6, 100]",
        ),
        (
            vec!["modes", "--mass-ratio", "1e-19"],
            "--mass-ratio",
            "1e-19",
        ),
        (
            vec!["modes", "--mass-ratio", "1e308"],
            "--mass-ratio",
            "1e308",
        ),
        (
            vec!["modes", "--damping-ratio", "1e308"],
            "--damping-ratio",
            "1e308",
        ),
        (
            vec!["modes", "--mass-ratio", "-inf"],
            "--mass-ratio",
            "-inf",
        ),
        (
            vec!["frf", "--device", "spring", "--spring-stiffness", "1e12"],
            "--spring-stiffness",
            "1e12",
        ),
        (
            vec![
                "cable",
                "--length-m",
                "1e308",
                "--mass-per-m",
                "100",
                "--tension-n",
                "5e6",
                "--axial-stiffness-n",
                "3e9",
                "--diameter-m",
                "0.2",
            ],
            "--length-m",
            "1e308",
        ),
        (
            vec![
                "cable",
                "--length-m",
                "93",
                "--mass-per-m",
                "100",
                "--tension-n",
                "1e-300",
                "--axial-stiffness-n",
                "3e9",
                "--diameter-m",
                "0.2",
            ],
            "--tension-n",
            "1e-300",
        ),
    ] {
        rejects(&args, flag, value);
    }
    // A tension within its range but far too low for the theory: the sag is named.
    let out = cabledamp(&[
        "cable",
        "--length-m",
        "93",
        "--mass-per-m",
        "100",
        "--tension-n",
        "10",
        "--axial-stiffness-n",
        "3e9",
        "--diameter-m",
        "0.2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("d/L"), "{}", stderr_of(&out));
    // A case with a massless TMD is refused, not certified.
    let dir = tempfile::tempdir().unwrap();
    let path = case_with(
        dir.path(),
        "m.toml",
        &[("mass_ratio = 0.02", "mass_ratio = 1.0e-300")],
    );
    rejects(
        &["run", &path, "--backend", "cpu", "--quiet"],
        "design.mass_ratio",
        "1e-300",
    );
}

#[test]
fn every_result_printed_is_finite() {
    // 7: the extreme ends of every range compute to finite numbers or are absent ("—").
    for args in [
        vec!["modes", "--damping-ratio", "10000", "--json"],
        vec![
            "modes",
            "--mass-ratio",
            "100",
            "--freq-ratio",
            "100",
            "--json",
        ],
        vec![
            "modes",
            "--device",
            "viscous",
            "--viscous-coef",
            "10000",
            "--position",
            "0.0001",
            "--json",
        ],
        vec!["modes", "--lambda2", "1000000", "--json"],
        vec![
            "frf",
            "--device",
            "spring",
            "--spring-stiffness",
            "1000000",
            "--json",
        ],
    ] {
        let out = succeeds(&args);
        let text = String::from_utf8_lossy(&out.stdout);
        for bad in ["NaN", "inf", "Infinity"] {
            assert!(!text.contains(bad), "{args:?} printed {bad}: {text}");
        }
    }
}

#[test]
fn a_heavy_tmd_is_verified_only_with_its_lowest_mode() {
    // 6: μ = 10 at mid-span has a root near 0.1944j (Galerkin: tests/galerkin.rs).
    let doc = crate::cli::json_of(&["modes", "--mass-ratio", "10", "--modes", "3", "--json"]);
    assert_eq!(doc["verified"], true);
    let lowest = doc["modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m["s_im"].as_f64())
        .filter(|&im| im > 0.0)
        .fold(f64::INFINITY, f64::min);
    assert!((lowest - 0.1944).abs() < 1e-3, "{lowest}");
}

#[test]
fn spec_checks_a_hand_edited_design_and_exits_1_when_it_fails() {
    // 8.
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("first");
    succeeds(&[
        "run",
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        first.to_str().unwrap(),
    ]);
    let mut doc = read_json(&first.join("result.json"));
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    doc["design"]["mass_ratio"] = serde_json::json!(-0.02);
    let bad = dir.path().join("bad.json");
    fs::write(&bad, serde_json::to_vec(&doc).unwrap()).unwrap();
    rejects(
        &["spec", bad.to_str().unwrap(), "--out", o],
        "design.mass_ratio",
        "-0.02",
    );
    assert!(!out.exists());
    // Valid, outside the case's bounds, and too weak: a warning and exit 1.
    doc["design"]["mass_ratio"] = serde_json::json!(0.02);
    doc["design"]["damping_ratio"] = serde_json::json!(5.0);
    fs::write(&bad, serde_json::to_vec(&doc).unwrap()).unwrap();
    let r = cabledamp(&["spec", bad.to_str().unwrap(), "--out", o]);
    assert_eq!(r.status.code(), Some(1), "{}", stderr_of(&r));
    assert!(
        stderr_of(&r).contains("outside the case's range"),
        "{}",
        stderr_of(&r)
    );
    let spec = read_json(&out.join("spec.json"));
    let warnings = spec["warnings"].to_string();
    assert!(warnings.contains("design.damping_ratio"), "{warnings}");
}

#[test]
fn valid_designs_get_their_result_whatever_the_sweep_did() {
    // 9: a rigid TMD (η = 1000) defeated the fast point solver everywhere (its slow real root
    // within 10⁻³ of the origin was taken for S = 0), and the verified solver designed it from
    // the centre of the box; now the sweep solves every point. η = 0 cannot be plotted on a
    // log damping axis: the plot is left out and the spec says why. 10: the failed
    // evaluations are counted.
    let dir = tempfile::tempdir().unwrap();
    let rigid = case_with(
        dir.path(),
        "rigid.toml",
        &[("damping_ratio = [0.01, 0.5]", "damping_ratio = 1.0e3")],
    );
    let out = dir.path().join("rigid-out");
    let r = run_into(&rigid, &out);
    assert!(matches!(r.status.code(), Some(0 | 1)), "{}", stderr_of(&r));
    let stdout = String::from_utf8_lossy(&r.stdout);
    let result = read_json(&out.join("result.json"));
    let (failed, evaluations) = (&result["sweep"]["failed"], &result["sweep"]["evaluations"]);
    assert!(evaluations.as_u64().unwrap() > 0);
    assert_eq!(failed, 0, "the point solver solves every grid point");
    assert!(stdout.contains(" 0 failed"), "{stdout}");
    assert_eq!(
        &read_json(&out.join("spec.json"))["sweep"]["failed"],
        failed
    );

    let undamped = case_with(
        dir.path(),
        "zero.toml",
        &[("damping_ratio = [0.01, 0.5]", "damping_ratio = 0.0")],
    );
    let out = dir.path().join("zero-out");
    let r = run_into(&undamped, &out);
    assert!(matches!(r.status.code(), Some(0 | 1)), "{}", stderr_of(&r));
    assert!(out.join("spec.json").exists() && !out.join("design-damping.svg").exists());
    let warnings = read_json(&out.join("spec.json"))["warnings"].to_string();
    assert!(
        warnings.contains("design-damping.svg was not drawn"),
        "{warnings}"
    );
}

#[test]
fn every_problem_of_a_file_is_reported_once_with_its_location() {
    // 14, 15, 16.
    let dir = tempfile::tempdir().unwrap();
    let both_ends = case_with(
        dir.path(),
        "p.toml",
        &[("position = 0.5", "position = [0.0, 1.5]")],
    );
    let r = cabledamp(&["run", &both_ends, "--quiet"]);
    let e = stderr_of(&r);
    assert!(
        e.contains("design.position: 0 is outside")
            && e.contains("design.position: 1.5 is outside"),
        "{e}"
    );

    let syntax = dir.path().join("s.toml");
    fs::write(&syntax, "[cable]\nlength_m = 93.0\nlength_m = 94.0\n").unwrap();
    let e = stderr_of(&cabledamp(&["run", syntax.to_str().unwrap()]));
    assert!(e.contains("line 3") && e.contains("length_m = 94.0"), "{e}");

    let metres = case_with(
        dir.path(),
        "m.toml",
        &[("position = 0.5", "position_m = 100")],
    );
    let e = stderr_of(&cabledamp(&["run", &metres, "--quiet"]));
    assert!(
        e.contains("design.position_m: 100 m gives position = 1.075"),
        "{e}"
    );

    let typed = case_with(
        dir.path(),
        "t.toml",
        &[("mass_ratio = 0.02", "mass_ratio = \"heavy\"")],
    );
    let e = stderr_of(&cabledamp(&["run", &typed, "--quiet"]));
    assert_eq!(e.matches("design.mass_ratio").count(), 1, "{e}");
    assert!(!e.contains("is missing"), "{e}");

    let huge = case_with(
        dir.path(),
        "h.toml",
        &[("mass_ratio = 0.02", "mass_ratio = 1e308")],
    );
    let e = stderr_of(&cabledamp(&["run", &huge, "--quiet"]));
    assert!(e.contains("1e308") && !e.contains("00000000000"), "{e}");

    // A duplicate id hides none of its row's other problems.
    let csv_dir = tempfile::tempdir().unwrap();
    fs::write(
        csv_dir.path().join("c.csv"),
        "\u{feff}id,length_m,mass_per_m,tension_n,axial_stiffness_n,inclination_deg,diameter_m\nS1,50,40,2e6,1e9,60,0.14\nS1,-60,40,2e6,1e9,55,0.14\n",
    )
    .unwrap();
    let shared = fs::read_to_string(case_path("fan-bridge")).unwrap();
    let case = csv_dir.path().join("b.toml");
    let shared = shared.replace("fan-bridge-cables.csv", "c.csv");
    fs::write(&case, shared).unwrap();
    let e = stderr_of(&cabledamp(&["run", case.to_str().unwrap(), "--quiet"]));
    assert!(
        e.contains("`S1` is used twice") && e.contains("line 3 (S1).length_m: -60"),
        "{e}"
    );
    assert!(
        !e.contains("unknown column"),
        "a BOM is not part of the first column: {e}"
    );
}

#[test]
fn flags_that_do_not_apply_are_refused() {
    // 18.
    for (args, flag) in [
        (
            vec![
                "modes",
                "--device",
                "viscous",
                "--viscous-coef",
                "1",
                "--mass-ratio",
                "0.05",
            ],
            "--mass-ratio",
        ),
        (
            vec!["modes", "--device", "tmd", "--viscous-coef", "1"],
            "--viscous-coef",
        ),
        (
            vec!["sweep", "--device", "viscous", "--mass-ratio", "0.01:0.1:3"],
            "--mass-ratio",
        ),
        (vec!["sweep", "--viscous-coef", "1"], "--viscous-coef"),
    ] {
        rejects(&args, flag, "leave it out");
    }
    rejects(
        &[
            "sweep",
            "--objective",
            "weighted",
            "--target-modes",
            "0,1",
            "--weights",
            "-1,-1",
        ],
        "--weights",
        "-1",
    );
}

#[test]
fn auto_runs_small_sweeps_on_the_cpu() {
    // 20: the default case's 10 201 points never wait for a shader compiler.
    let r = succeeds(&["run", "--quiet"]);
    let e = stderr_of(&r);
    assert!(
        e.contains("--backend auto: the CPU backend") || e.contains("no usable GPU"),
        "{e}"
    );
}

#[test]
fn a_fixed_design_is_input_everywhere_but_run() {
    // Round 2, item 18: a case whose design is fully fixed was refused by simulate ("nothing
    // to optimise") and could not be given to spec; "every variable is fixed" is run's rule.
    let dir = tempfile::tempdir().unwrap();
    let fixed = case_with(
        dir.path(),
        "fixed.toml",
        &[
            ("freq_ratio = [0.8, 1.2]", "freq_ratio = 0.976"),
            ("damping_ratio = [0.01, 0.5]", "damping_ratio = 0.199"),
        ],
    );
    let out = dir.path().join("spec");
    succeeds(&["spec", &fixed, "--out", out.to_str().unwrap()]);
    assert!(out.join("spec.json").is_file());
    succeeds(&["simulate", &fixed, "--duration-s", "0.5", "--quiet"]);
    succeeds(&["modes", "--system", &fixed]);
    succeeds(&["frf", "--system", &fixed]);
    let r = run_into(&fixed, &dir.path().join("run"));
    assert_eq!(r.status.code(), Some(2));
    assert!(
        stderr_of(&r).contains("every variable is fixed"),
        "{}",
        stderr_of(&r)
    );
    // A free case is still refused by the commands that need a fixed design, by name.
    rejects(
        &[
            "spec",
            &case_path("example-mid-span"),
            "--out",
            out.to_str().unwrap(),
        ],
        "design.freq_ratio",
        "free",
    );
}

#[test]
fn spec_says_what_it_does_not_read() {
    // Round 2, item 24: a hand-edited mass_kg was ignored without a word, and a result.json
    // with no "format" was read.
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("first");
    assert!(
        run_into(&case_path("example-mid-span"), &first)
            .status
            .success()
    );
    let mut doc = read_json(&first.join("result.json"));
    doc["design"]["mass_kg"] = serde_json::json!(999.0);
    let edited = dir.path().join("edited.json");
    fs::write(&edited, serde_json::to_vec(&doc).unwrap()).unwrap();
    let out = dir.path().join("out");
    let r = cabledamp(&[
        "spec",
        edited.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr_of(&r));
    assert!(
        stderr_of(&r).contains("design.mass_kg = 999.0"),
        "{}",
        stderr_of(&r)
    );
    let warnings = read_json(&out.join("spec.json"))["warnings"].to_string();
    assert!(warnings.contains("mass_kg"), "{warnings}");
    // The untouched result: no such warning.
    let r = cabledamp(&[
        "spec",
        first.join("result.json").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!stderr_of(&r).contains("is not what"), "{}", stderr_of(&r));
    doc["design"]["mass_kg"] = serde_json::json!(212.2074);
    doc.as_object_mut().unwrap().remove("format");
    fs::write(&edited, serde_json::to_vec(&doc).unwrap()).unwrap();
    rejects(
        &[
            "spec",
            edited.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        "format",
        "edited.json",
    );
}

#[test]
fn control_characters_of_a_case_never_reach_the_terminal() {
    // Round 2, item 25: an escape sequence in `name` or `description` was printed raw.
    let dir = tempfile::tempdir().unwrap();
    let text = fs::read_to_string(case_path("example-mid-span")).unwrap();
    let text = text
        .replace(
            "name = \"example-mid-span\"",
            "name = \"evil\\u001b[31mRED\\u0007\"",
        )
        .replace("description = \"", "description = \"a\\rb ");
    let path = dir.path().join("evil.toml");
    fs::write(&path, text).unwrap();
    let r = cabledamp(&["run", path.to_str().unwrap(), "--backend", "cpu", "--quiet"]);
    let all = format!("{}{}", String::from_utf8_lossy(&r.stdout), stderr_of(&r));
    assert!(
        !all.contains('\u{1b}') && !all.contains('\u{7}') && !all.contains('\r'),
        "{all:?}"
    );
    assert!(all.contains("evil\\u{1b}[31mRED"), "{all}");
}

#[test]
fn every_problem_is_said_once_and_follow_ons_are_not() {
    // Round 2, item 26: a table shared by C0 and F_y said "must increase strictly" twice; a
    // [[devices]] file given to a one-device command got seven "is missing" lines after the
    // real reason.
    let dir = tempfile::tempdir().unwrap();
    let text = fs::read_to_string(case_path("lab-semiactive"))
        .unwrap()
        .replace(
            "c0_n_s_per_m = 100.0\nyield_force_n = 3.7\nyield_force_n_per_a = 112.6\n",
            "table_current_a = [0.0, 0.5, 0.3]\ntable_c0_n_s_per_m = [100.0, 120.0, 130.0]\ntable_yield_force_n = [3.7, 60.0, 40.0]\n",
        );
    assert!(text.contains("table_current_a"));
    let path = dir.path().join("table.toml");
    fs::write(&path, text).unwrap();
    let r = cabledamp(&["run", path.to_str().unwrap(), "--backend", "cpu"]);
    assert_eq!(r.status.code(), Some(2));
    assert_eq!(
        stderr_of(&r).matches("must increase strictly").count(),
        1,
        "{}",
        stderr_of(&r)
    );
    // simulate reads a device list now; one with free parameters is refused for the first.
    let r = cabledamp(&["simulate", &case_path("tmd-plus-anchorage-viscous")]);
    assert_eq!(r.status.code(), Some(2));
    let err = stderr_of(&r);
    assert!(
        err.contains("devices[0].position is free") && !err.contains("is missing"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn flags_that_would_clobber_each_other_are_refused() {
    // Round 2, item 27.
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("c.svg");
    let same = dir.path().join(".").join("c.svg");
    rejects(
        &[
            "frf",
            "--svg",
            svg.to_str().unwrap(),
            "--curve",
            same.to_str().unwrap(),
        ],
        "--curve",
        "same file",
    );
    assert!(!svg.exists());
    let mut args = SMALL_SWEEP.to_vec();
    args.extend(["--field-max-points", "10"]);
    rejects(&args, "--field-max-points", "--field");
    let sh = shell(
        dir.path(),
        &format!(
            "\"$B\" {} --field same.csv --json > same.csv",
            SMALL_SWEEP.join(" ")
        ),
    );
    assert_eq!(sh.status.code(), Some(2), "{}", stderr_of(&sh));
    assert!(
        stderr_of(&sh).contains("standard output"),
        "{}",
        stderr_of(&sh)
    );
}

#[test]
fn the_limits_a_case_and_a_flag_share_are_one() {
    // Round 2, item 28: λ² = inf in a [cable] table said only "not a finite number"; a zero
    // viscous coefficient in a device list (its range starts at 0) was "no path to ground";
    // simulate's --cable-damping-ratio took 0.5 where a case's intrinsic ratio stops at 0.2.
    let dir = tempfile::tempdir().unwrap();
    let system = |name: &str, text: &str| {
        let p = dir.path().join(name);
        fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let list = "[[devices]]\nkind = \"viscous\"\nposition = 0.02\nviscous_coef = 0.0\n";
    let inf = system("inf.toml", &format!("[cable]\nlambda2 = inf\n{list}"));
    rejects(
        &["modes", "--system", &inf],
        "cable.lambda2",
        "modes --lambda2 inf",
    );
    let idle = system("idle.toml", &format!("[cable]\nlambda2 = 1.0\n{list}"));
    let doc = crate::cli::json_of(&["modes", "--system", &idle, "--json"]);
    let modes = doc["modes"].as_array().unwrap();
    assert!(!modes.is_empty(), "{doc}");
    // With an idle dashpot the antisymmetric mode 2 is the bare cable's, undamped.
    assert!(
        modes
            .iter()
            .any(|m| (crate::cli::f(&m["s_im"]) - 2.0).abs() < 1e-9),
        "{doc}"
    );
    let r = cabledamp(&["simulate", "--help"]);
    assert!(r.status.success());
    let tmp = dir.path().join("r");
    assert!(run_into(&case_path("viscous-2pct"), &tmp).status.success());
    rejects(
        &[
            "simulate",
            tmp.join("result.json").to_str().unwrap(),
            "--cable-damping-ratio",
            "0.4",
        ],
        "--cable-damping-ratio",
        "0.4",
    );
}

#[test]
fn an_element_that_meets_the_requirement_nowhere_is_said() {
    // Round 2, item 29: a Bouc–Wen element locked at every current and amplitude reported
    // "requirement met" (the linear design's) without a word.
    let dir = tempfile::tempdir().unwrap();
    let mut text = fs::read_to_string(case_path("example-mid-span")).unwrap();
    text.push_str(
        "\n[mr]\nmodel = \"bouc-wen\"\nforce_scale = 1000.0\ncurrent_a = [0.0, 0.5, 1.0]\n",
    );
    let case = dir.path().join("locked.toml");
    fs::write(&case, text).unwrap();
    let out = dir.path().join("o");
    let r = run_into(case.to_str().unwrap(), &out);
    let summary = String::from_utf8_lossy(&r.stdout);
    assert!(
        summary.contains("warning: the amplitude study finds the requirement met at no amplitude"),
        "{summary}"
    );
    let warnings = read_json(&out.join("spec.json"))["warnings"].to_string();
    assert!(warnings.contains("met at no amplitude"), "{warnings}");
    // The default case's element meets it somewhere: no such warning.
    let out = dir.path().join("d");
    let r = run_into(&case_path("example-mid-span"), &out);
    assert!(!String::from_utf8_lossy(&r.stdout).contains("met at no amplitude"));
}

//! The command line end to end: contracts other tools rely on, and exit codes.

use serde_json::Value;
use std::process::{Command, Output};

pub fn cabledamp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cabledamp"))
        .args(args)
        .output()
        .expect("run cabledamp")
}

pub fn json_of(args: &[&str]) -> Value {
    let out = cabledamp(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON document")
}

/// Runs cabledamp and insists on exit code 0.
pub fn succeeds(args: &[&str]) -> Output {
    let out = cabledamp(args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A shipped case file.
pub fn case_path(name: &str) -> String {
    format!("{}/cases/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// A JSON file.
pub fn read_json(path: &std::path::Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// Asserts exit code 2 and a message naming the flag and the value.
pub fn rejects(args: &[&str], flag: &str, value: &str) {
    let out = cabledamp(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(
        stderr.contains(flag),
        "{args:?}: message does not name {flag}: {stderr}"
    );
    assert!(
        stderr.contains(value),
        "{args:?}: message does not show {value}: {stderr}"
    );
    assert!(out.stdout.is_empty(), "{args:?}: partial output on stdout");
}

/// A JSON number.
pub fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

#[test]
fn modes_default_is_the_mid_span_example() {
    let doc = json_of(&["modes", "--json"]);
    assert_eq!(doc["verified"], true);
    let modes = doc["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6);
    assert_eq!(modes[0]["label"], "damper");
    assert_eq!(modes[0]["number"], 0);
    for (n, m) in modes[1..].iter().enumerate() {
        assert_eq!(m["label"], "cable");
        assert_eq!(m["number"], n + 1);
        assert_eq!(m["status"], "ok");
    }
    assert!((f(&modes[1]["s_re"]) + 0.073797).abs() < 1e-6);
    assert!((f(&modes[1]["s_im"]) - 1.151713).abs() < 1e-6);
    assert!((f(&modes[1]["zeta"]) - 0.06394).abs() < 1e-5);
    assert!((f(&modes[0]["s_im"]) - 0.855759).abs() < 1e-6);
    assert!(f(&modes[0]["amplitude_ratio"]) > f(&modes[1]["amplitude_ratio"]));
    let freq = f(&modes[1]["freq"]);
    assert!((freq - (0.073797f64.hypot(1.151713))).abs() < 1e-5);
}

#[test]
fn modes_of_a_sagging_cable() {
    let doc = json_of(&[
        "modes",
        "--lambda2",
        "1",
        "--position",
        "0.25",
        "--mass-ratio",
        "0.02",
        "--freq-ratio",
        "1",
        "--damping-ratio",
        "0.1",
        "--json",
    ]);
    assert_eq!(doc["verified"], true);
    let modes = doc["modes"].as_array().unwrap();
    assert_eq!(modes[0]["label"], "damper");
    // Mode 4 (antisymmetric) has a node at the quarter point: untouched.
    assert!(f(&modes[4]["zeta"]).abs() < 1e-12 && (f(&modes[4]["s_im"]) - 4.0).abs() < 1e-12);
}

#[test]
fn over_damped_roots_appear_with_real_s() {
    let doc = json_of(&["modes", "--damping-ratio", "2", "--json"]);
    let modes = doc["modes"].as_array().unwrap();
    let real: Vec<&Value> = modes.iter().filter(|m| m["s_im"] == 0.0).collect();
    assert_eq!(real.len(), 2);
    for m in real {
        assert_eq!(m["label"], "damper");
        assert!(f(&m["zeta"]) >= 1.0 - 1e-12 && f(&m["s_re"]) < 0.0);
    }
    assert_eq!(modes.iter().filter(|m| m["label"] == "cable").count(), 5);
}

#[test]
fn modes_with_a_viscous_damper_and_a_table() {
    let doc = json_of(&[
        "modes",
        "--device",
        "viscous",
        "--viscous-coef",
        "2.5",
        "--position",
        "0.02",
        "--json",
    ]);
    assert_eq!(doc["modes"][1]["amplitude_ratio"], Value::Null);
    let out = cabledamp(&["modes", "--device", "none", "--modes", "3"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        out.status.success() && text.contains("verified: yes") && text.lines().count() == 6,
        "{text}"
    );
}

#[test]
fn modes_rejects_bad_input_naming_the_flag() {
    rejects(&["modes", "--position", "1.5"], "--position", "1.5");
    rejects(&["modes", "--position", "0"], "--position", "0");
    rejects(&["modes", "--mass-ratio", "-0.1"], "--mass-ratio", "-0.1");
    rejects(
        &["modes", "--damping-ratio", "nan"],
        "--damping-ratio",
        "nan",
    );
    rejects(&["modes", "--lambda2", "-1"], "--lambda2", "-1");
    rejects(&["modes", "--device", "magic"], "--device", "magic");
    rejects(&["modes", "--modes", "0"], "--modes", "0");
    rejects(
        &["modes", "--device", "viscous"],
        "--viscous-coef",
        "viscous",
    );
}

const EXAMPLE: [&str; 11] = [
    "cable",
    "--length-m",
    "93",
    "--mass-per-m",
    "114.09",
    "--tension-n",
    "5.017e6",
    "--diameter-m",
    "0.225",
    "--air-density",
    "1.29",
];

#[test]
fn cable_reproduces_the_example_cable() {
    let mut args = EXAMPLE.to_vec();
    args.extend(["--axial-stiffness-n", "3.2e9", "--json"]);
    let doc = json_of(&args);
    assert!((f(&doc["omega0_rad_s"]) - 7.08).abs() < 0.005);
    assert!((f(&doc["required_damping_ratio"]) * 100.0 - 0.57).abs() < 0.005);
    let lambda2 = f(&doc["lambda2"]);
    let by_hand = (114.09f64 * 9.80665 * 93.0 / 5.017e6).powi(2) * 3.2e9 / 5.017e6;
    assert!(
        (lambda2 - by_hand).abs() / by_hand < 1e-4,
        "{lambda2} vs {by_hand}"
    );
    let freq = doc["freq_hz"].as_array().unwrap();
    assert_eq!(freq.len(), 5);
    assert!((f(&freq[1]) - 2.0 * 7.08378 / (2.0 * std::f64::consts::PI)).abs() < 1e-4);
    assert!(f(&doc["sag_m"]) > 0.2 && f(&doc["sag_m"]) < 0.3);
    // E·A gives the same cable as EA.
    let mut split = EXAMPLE.to_vec();
    split.extend([
        "--youngs-modulus-pa",
        "2e11",
        "--area-m2",
        "0.016",
        "--json",
    ]);
    assert!((f(&json_of(&split)["lambda2"]) - lambda2).abs() < 1e-12);
}

#[test]
fn cable_rejects_bad_input_naming_the_flag() {
    let mut args = EXAMPLE.to_vec();
    args.extend(["--axial-stiffness-n", "-3"]);
    rejects(&args, "--axial-stiffness-n", "-3");
    let mut both = EXAMPLE.to_vec();
    both.extend([
        "--axial-stiffness-n",
        "3e9",
        "--youngs-modulus-pa",
        "2e11",
        "--area-m2",
        "0.016",
    ]);
    rejects(&both, "--axial-stiffness-n", "--youngs-modulus-pa");
    let mut tilt = EXAMPLE.to_vec();
    tilt.extend(["--axial-stiffness-n", "3e9", "--inclination-deg", "95"]);
    rejects(&tilt, "--inclination-deg", "95");
}

//! Fuzzing the case parser and the cables CSV reader (proptest): the shipped case files and
//! the fan bridge's CSV mutated line by line and value by value (extreme numbers, NaN, wrong
//! types, duplicated and deleted lines, stray bytes), and arbitrary text. Whatever the input,
//! parsing must not panic; a refusal names at least one field with a message; an accepted
//! case holds only values inside the documented limits, and the pipeline's set-up accepts it.
//!
//! CI runs a few hundred inputs per target with a fixed seed;
//! `CABLEDAMP_FUZZ_CASES=300000 CABLEDAMP_FUZZ_SEED=N cargo test --release fuzz` runs a long
//! session (docs/testing.md).

use cabledamp::case::{CableCase, CaseCable, VarSpec, parse_cables};
use cabledamp::model::limits;
use cabledamp::refine::{scenarios, sweep_evaluations};
use proptest::prelude::*;
use std::path::Path;

const CASES: [(&str, &str); 8] = [
    (
        "example-mid-span",
        include_str!("../cases/example-mid-span.toml"),
    ),
    (
        "example-quarter-span",
        include_str!("../cases/example-quarter-span.toml"),
    ),
    (
        "example-modes-1-3",
        include_str!("../cases/example-modes-1-3.toml"),
    ),
    ("lab-cable", include_str!("../cases/lab-cable.toml")),
    (
        "long-sagging-cable",
        include_str!("../cases/long-sagging-cable.toml"),
    ),
    (
        "min-mass-robust",
        include_str!("../cases/min-mass-robust.toml"),
    ),
    ("viscous-2pct", include_str!("../cases/viscous-2pct.toml")),
    ("fan-bridge", include_str!("../cases/fan-bridge.toml")),
];
const CSV: &str = include_str!("../cases/fan-bridge-cables.csv");

fn cases_per_target() -> u32 {
    std::env::var("CABLEDAMP_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

fn config() -> ProptestConfig {
    let seed = std::env::var("CABLEDAMP_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(7);
    ProptestConfig {
        cases: cases_per_target(),
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A value a hostile or careless user might put where a number was.
fn nasty_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("1e-320".to_string()),
        Just("0".to_string()),
        Just("-0.0".to_string()),
        Just("18446744073709551615".to_string()),
        Just("9223372036854775807".to_string()),
        Just("-9223372036854775808".to_string()),
        Just("[]".to_string()),
        Just("[1.0, 0.0]".to_string()),
        Just("[0.0, 1.5, 2.0]".to_string()),
        Just("\"x\"".to_string()),
        Just("true".to_string()),
        Just("{ from = 0.9, to = 1.1, count = 1000000000000 }".to_string()),
        Just("{}".to_string()),
        (-1e6f64..1e6).prop_map(|v| format!("{v}")),
        (0u64..u64::MAX).prop_map(|v| format!("{v}")),
    ]
}

/// One edit of a text, line-wise.
#[derive(Clone, Debug)]
enum Edit {
    /// Replace the value after `=` on line i (or the cell j of a CSV line).
    Value(usize, usize, String),
    /// Delete line i.
    Delete(usize),
    /// Duplicate line i.
    Duplicate(usize),
    /// Insert raw bytes at line i.
    Insert(usize, String),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => (0usize..64, 0usize..10, nasty_value()).prop_map(|(i, j, v)| Edit::Value(i, j, v)),
        1 => (0usize..64).prop_map(Edit::Delete),
        1 => (0usize..64).prop_map(Edit::Duplicate),
        1 => (0usize..64, "[\\PC\\n=\\[\\],\"#]{0,24}").prop_map(|(i, s)| Edit::Insert(i, s)),
    ]
}

fn apply(text: &str, edits: &[Edit], csv: bool) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    for e in edits {
        if lines.is_empty() {
            break;
        }
        let n = lines.len();
        match e {
            Edit::Value(i, j, v) => {
                let line = &mut lines[i % n];
                if csv {
                    let mut cells: Vec<String> = line.split(',').map(String::from).collect();
                    let k = j % cells.len();
                    cells[k] = v.clone();
                    *line = cells.join(",");
                } else if let Some(eq) = line.find('=') {
                    *line = format!("{} {v}", &line[..=eq]);
                }
            }
            Edit::Delete(i) => {
                lines.remove(i % n);
            }
            Edit::Duplicate(i) => {
                let l = lines[i % n].clone();
                lines.insert(i % n, l);
            }
            Edit::Insert(i, s) => lines.insert(i % n, s.clone()),
        }
    }
    lines.join("\n")
}

/// What an accepted case must satisfy.
fn check_accepted(cables: &[CableCase]) -> Result<(), TestCaseError> {
    prop_assert!(!cables.is_empty());
    prop_assert!(cables.len() <= limits::MAX_CABLES);
    for c in cables {
        let case = &c.case;
        for v in &case.vars {
            let values = match v.spec {
                VarSpec::Fixed(x) => vec![x],
                VarSpec::Free { lo, hi } => {
                    prop_assert!(lo < hi, "{v:?}");
                    vec![lo, hi]
                }
            };
            for x in values {
                prop_assert!(x.is_finite(), "{v:?}");
            }
        }
        prop_assert!(!case.file.tension_factors.is_empty());
        prop_assert!(case.file.tension_factors.len() <= limits::MAX_SCENARIOS);
        prop_assert!((1..=limits::MAX_SWEEP_MODES).contains(&case.file.modes));
        if let CaseCable::Physical(p) = case.file.cable {
            prop_assert!(p.lambda2().is_finite() && p.omega0_rad_s().is_finite());
        }
        if let Some(r) = case.file.requirement {
            prop_assert!(r.zeta > 0.0 && r.zeta < 1.0);
        }
        // The pipeline's set-up takes it.
        let sc = scenarios(case);
        prop_assert!(sc.iter().all(|s| s.lambda2.is_finite() && s.lambda2 >= 0.0));
    }
    let cases: Vec<_> = cables.iter().map(|c| &c.case).collect();
    let _ = sweep_evaluations(&cases);
    Ok(())
}

fn check(text: &str, dir: &Path) -> Result<(), TestCaseError> {
    match parse_cables(text, "fuzz.toml", dir) {
        Ok(cables) => check_accepted(&cables),
        Err(e) => {
            prop_assert!(!e.problems.is_empty());
            for p in &e.problems {
                prop_assert!(!p.path.is_empty() && !p.message.is_empty(), "{p:?}");
                // Numbers print short (never 309 digits).
                prop_assert!(!p.message.contains("0000000000000000000000000"), "{p:?}");
            }
            Ok(())
        }
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_case_files_parse_or_are_refused_cleanly(
        which in 0usize..CASES.len(),
        edits in prop::collection::vec(edit(), 1..5),
    ) {
        let (name, text) = CASES[which];
        let mutated = apply(text, &edits, false);
        let dir = tempfile::tempdir().unwrap();
        if name == "fan-bridge" {
            std::fs::write(dir.path().join("fan-bridge-cables.csv"), CSV).unwrap();
        }
        check(&mutated, dir.path())?;
    }

    #[test]
    fn mutated_cable_csvs_parse_or_are_refused_cleanly(
        edits in prop::collection::vec(edit(), 1..5),
        bom in any::<bool>(),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let csv = apply(CSV, &edits, true);
        let csv = if bom { format!("\u{feff}{csv}") } else { csv };
        std::fs::write(dir.path().join("fan-bridge-cables.csv"), csv).unwrap();
        check(CASES[7].1, dir.path())?;
    }

    #[test]
    fn arbitrary_text_parses_or_is_refused_cleanly(text in "\\PC{0,400}") {
        let dir = tempfile::tempdir().unwrap();
        check(&text, dir.path())?;
    }
}

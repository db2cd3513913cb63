//! Case files: the TOML format ([`schema`]), its checking ([`validate`], by the input rules
//! flags share, [`rules`]) into a typed [`Case`] ([`types`]), and whole-bridge cases
//! ([`bridge`]). [`parse`] reports every problem of a file at once (unknown fields, wrong
//! types, values out of range, unit mix-ups), each with its dotted path.

pub use crate::model::limits::MAX_INPUT_BYTES;

pub mod bridge;
pub mod devices;
mod mr;
pub mod rules;
pub mod schema;
pub mod system;
pub mod types;
pub mod validate;

pub use bridge::{CableCase, parse_cables};

pub use types::{
    BackendPreference, Case, CaseBending, CaseCable, CaseError, DesignVar, MotionLimits,
    MrSettings, Problem, Requirement, Rigidity, SolverSettings, SpecSettings, VarName, VarSpec,
};

use schema::CaseFile;
use serde::Deserialize;
use std::collections::BTreeSet;

/// The type a field must have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Number,
    Integer,
    Text,
    Bool,
    /// A number or [lo, hi].
    Var,
    IntList,
    NumberList,
    /// A list of numbers, or { from, to, count }.
    Factors,
}

/// Every section and field a case file may have (mirrors [`schema`]; a test keeps them in
/// step).
const SCHEMA: &[(&str, &[(&str, Kind)])] = &[
    (
        "cable",
        &[
            ("length_m", Kind::Number),
            ("mass_per_m", Kind::Number),
            ("tension_n", Kind::Number),
            ("horizontal_tension_n", Kind::Number),
            ("axial_stiffness_n", Kind::Number),
            ("youngs_modulus_pa", Kind::Number),
            ("area_m2", Kind::Number),
            ("inclination_deg", Kind::Number),
            ("diameter_m", Kind::Number),
            ("lambda2", Kind::Number),
            ("omega0_rad_s", Kind::Number),
            ("flexural_rigidity_n_m2", Kind::Number),
            ("bending_xi", Kind::Number),
            ("ends", Kind::Text),
            ("intrinsic_damping_ratio", Kind::Number),
        ],
    ),
    ("environment", &[("air_density", Kind::Number)]),
    ("device", &[("kind", Kind::Text)]),
    (
        "design",
        &[
            ("position", Kind::Var),
            ("position_m", Kind::Var),
            ("mass_ratio", Kind::Var),
            ("mass_kg", Kind::Var),
            ("freq_ratio", Kind::Var),
            ("stiffness_n_per_m", Kind::Var),
            ("damping_ratio", Kind::Var),
            ("viscous_coef", Kind::Var),
            ("damping_n_s_per_m", Kind::Var),
        ],
    ),
    (
        "objective",
        &[
            ("kind", Kind::Text),
            ("modes", Kind::IntList),
            ("weights", Kind::NumberList),
        ],
    ),
    (
        "robust",
        &[
            ("tension_factors", Kind::Factors),
            ("adaptive_damping", Kind::Bool),
        ],
    ),
    (
        "requirement",
        &[
            ("scruton", Kind::Number),
            ("damping_ratio", Kind::Number),
            ("max_stroke_m", Kind::Number),
            ("max_force_n", Kind::Number),
        ],
    ),
    (
        "sweep",
        &[
            ("modes", Kind::Integer),
            ("resolution", Kind::Integer),
            ("candidates", Kind::Integer),
            ("backend", Kind::Text),
        ],
    ),
    (
        "solver",
        &[
            ("max_iterations", Kind::Integer),
            ("tolerance", Kind::Number),
            ("trust_radius", Kind::Number),
        ],
    ),
    (
        "spec",
        &[
            ("design_amplitude_m", Kind::Number),
            ("mr_passive_n_s_per_m", Kind::Number),
            ("cable_damping", Kind::Number),
        ],
    ),
    (
        "mr",
        &[
            ("model", Kind::Text),
            ("coef_n_s_per_m", Kind::Number),
            ("c0_n_s_per_m", Kind::Number),
            ("c0_n_s_per_m_per_a", Kind::Number),
            ("yield_force_n", Kind::Number),
            ("yield_force_n_per_a", Kind::Number),
            ("table_current_a", Kind::NumberList),
            ("table_c0_n_s_per_m", Kind::NumberList),
            ("table_yield_force_n", Kind::NumberList),
            ("parameters", Kind::Text),
            ("force_scale", Kind::Number),
            ("volts_per_a", Kind::Number),
            ("current_a", Kind::Var),
        ],
    ),
];

/// Top-level scalar fields.
const TOP: &[(&str, Kind)] = &[("name", Kind::Text), ("description", Kind::Text)];

fn is_number(v: &toml::Value) -> bool {
    matches!(v, toml::Value::Float(_) | toml::Value::Integer(_))
}

fn type_ok(kind: Kind, v: &toml::Value) -> bool {
    use toml::Value as V;
    match kind {
        Kind::Number => is_number(v),
        Kind::Integer => matches!(v, V::Integer(_)),
        Kind::Text => matches!(v, V::String(_)),
        Kind::Bool => matches!(v, V::Boolean(_)),
        Kind::Var => is_number(v) || matches!(v, V::Array(a) if a.iter().all(is_number)),
        Kind::IntList => matches!(v, V::Array(a) if a.iter().all(|x| matches!(x, V::Integer(_)))),
        Kind::NumberList => matches!(v, V::Array(a) if a.iter().all(is_number)),
        Kind::Factors => {
            matches!(v, V::Array(a) if a.iter().all(is_number))
                || matches!(v, V::Table(t) if t.len() == 3
                    && t.get("from").is_some_and(is_number)
                    && t.get("to").is_some_and(is_number)
                    && matches!(t.get("count"), Some(V::Integer(_))))
        }
    }
}

fn expected(kind: Kind) -> &'static str {
    match kind {
        Kind::Number => "a number",
        Kind::Integer => "a whole number",
        Kind::Text => "a string",
        Kind::Bool => "true or false",
        Kind::Var => "a number or [lo, hi]",
        Kind::IntList => "a list of whole numbers",
        Kind::NumberList => "a list of numbers",
        Kind::Factors => "a list of numbers or { from = .., to = .., count = .. }",
    }
}

/// Checks keys and types against [`SCHEMA`], removing what is wrong so that the rest can
/// still be deserialised and validated.
fn check_shape(table: &mut toml::Table, problems: &mut Vec<Problem>) -> BTreeSet<String> {
    let mut bad_top = Vec::new();
    for (key, value) in table.iter_mut() {
        if let Some((_, kind)) = TOP.iter().find(|(k, _)| k == key) {
            if !type_ok(*kind, value) {
                problems.push(Problem {
                    path: key.clone(),
                    message: format!("{} is not {}", shown(value), expected(*kind)),
                });
                bad_top.push(key.clone());
            }
            continue;
        }
        let Some((_, fields)) = SCHEMA.iter().find(|(s, _)| s == key) else {
            let message = if key == "devices" {
                "several devices ([[devices]]) are read by `run` and by `modes --system` / `frf --system`; this command takes a one-device case".to_string()
            } else {
                format!("unknown section or field (known: {})", known_top())
            };
            problems.push(Problem {
                path: key.clone(),
                message,
            });
            bad_top.push(key.clone());
            continue;
        };
        let Some(section) = value.as_table_mut() else {
            problems.push(Problem {
                path: key.clone(),
                message: format!("[{key}] must be a table"),
            });
            bad_top.push(key.clone());
            continue;
        };
        let mut bad = Vec::new();
        for (field, v) in section.iter() {
            let path = format!("{key}.{field}");
            match fields.iter().find(|(f, _)| f == field) {
                None => {
                    let names: Vec<&str> = fields.iter().map(|(f, _)| *f).collect();
                    problems.push(Problem {
                        path,
                        message: format!("unknown field (known: {})", names.join(", ")),
                    });
                    bad.push(field.clone());
                }
                Some((_, kind)) if !type_ok(*kind, v) => {
                    problems.push(Problem {
                        path,
                        message: format!("{} is not {}", shown(v), expected(*kind)),
                    });
                    bad.push(field.clone());
                }
                Some(_) => {}
            }
        }
        for f in bad {
            section.remove(&f);
        }
    }
    for k in bad_top {
        table.remove(&k);
    }
    problems.iter().map(|p| p.path.clone()).collect()
}

/// Whether a `[cable]` field is text (a cables CSV keeps such cells as they are).
pub fn is_text_cable_field(name: &str) -> bool {
    SCHEMA
        .iter()
        .find(|(section, _)| *section == "cable")
        .is_some_and(|(_, fields)| fields.iter().any(|&(f, k)| f == name && k == Kind::Text))
}

/// The fields of `[cable]` a whole-bridge cable row may give: the physical ones (a
/// nondimensional λ² or ω0 is per case, not per cable).
pub fn physical_cable_fields() -> Vec<&'static str> {
    SCHEMA
        .iter()
        .find(|(section, _)| *section == "cable")
        .map(|(_, fields)| {
            fields
                .iter()
                .map(|(f, _)| *f)
                .filter(|f| !matches!(*f, "lambda2" | "omega0_rad_s"))
                .collect()
        })
        .unwrap_or_default()
}

/// A TOML syntax error with its line, column and the offending line.
fn syntax_error(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim();
    let Some(span) = e.span() else {
        return format!("not valid TOML: {message}");
    };
    let start = span.start.min(text.len());
    let line = text[..start].matches('\n').count() + 1;
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..start].chars().count() + 1;
    let line_text = text[line_start..].lines().next().unwrap_or("");
    format!("not valid TOML at line {line}, column {column}: {message}\n    {line_text}")
}

/// A TOML value as messages print it (numbers as [`rules::show`] does, long text cut).
pub fn shown(value: &toml::Value) -> String {
    match value {
        toml::Value::Float(x) => rules::show(*x),
        toml::Value::Array(items) => {
            let parts: Vec<String> = items.iter().take(8).map(shown).collect();
            let more = if items.len() > 8 { ", …" } else { "" };
            format!("[{}{more}]", parts.join(", "))
        }
        toml::Value::String(s) if s.chars().count() > 40 => {
            format!("\"{}…\"", s.chars().take(40).collect::<String>())
        }
        toml::Value::Table(_) => "a table".to_string(),
        other => other.to_string(),
    }
}

fn known_top() -> String {
    let mut names: Vec<&str> = TOP.iter().map(|(k, _)| *k).collect();
    names.extend(SCHEMA.iter().map(|(s, _)| *s));
    names.join(", ")
}

/// The built-in example case: the dissertation's 93 m cable with a mid-span TMD-MR (the
/// default of `run`, and the charts' worked example).
pub const EXAMPLE_CASE: &str = include_str!("../../cases/example-mid-span.toml");

/// Parses and validates a case file's text. `source` names it in messages.
pub fn parse(text: &str, source: &str) -> Result<Case, CaseError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut table: toml::Table = toml::from_str(text).map_err(|e| CaseError {
        file: source.into(),
        problems: vec![Problem {
            path: "file".into(),
            message: syntax_error(text, &e),
        }],
    })?;
    let mut problems = Vec::new();
    let reported = check_shape(&mut table, &mut problems);
    if reported.contains("devices") {
        // A device list: the one-device sections it lacks are no news after that reason.
        return Err(CaseError {
            file: source.into(),
            problems,
        });
    }
    let file = CaseFile::deserialize(toml::Value::Table(table)).map_err(|e| CaseError {
        file: source.into(),
        problems: vec![Problem {
            path: "file".into(),
            message: e.to_string(),
        }],
    })?;
    match validate::validate(&file, source, &reported) {
        Ok(case) if problems.is_empty() => Ok(case),
        Ok(_) => Err(CaseError {
            file: source.into(),
            problems,
        }),
        Err(mut e) => {
            problems.append(&mut e.problems);
            Err(CaseError {
                file: source.into(),
                problems,
            })
        }
    }
}

/// Reads a text input file, at most [`MAX_INPUT_BYTES`]; the error is a message without the
/// path (callers name it).
pub fn read_input(path: &std::path::Path) -> Result<String, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err("is a directory".into());
    }
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(format!(
            "is larger than {} MiB: not an input file",
            MAX_INPUT_BYTES >> 20
        ));
    }
    String::from_utf8(bytes).map_err(|_| "is not UTF-8 text".into())
}

/// A case file's text and its name for messages.
fn read_case_file(path: &std::path::Path) -> Result<(String, String), CaseError> {
    let source = path.display().to_string();
    match read_input(path) {
        Ok(text) => Ok((text, source)),
        Err(e) => Err(CaseError {
            file: source,
            problems: vec![Problem {
                path: "file".into(),
                message: format!("cannot be read: {e}"),
            }],
        }),
    }
}

/// Reads and parses a case file.
pub fn load(path: &std::path::Path) -> Result<Case, CaseError> {
    let (text, source) = read_case_file(path)?;
    parse(&text, &source)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
        [cable]
        length_m = 93.0
        mass_per_m = 114.09
        tension_n = 5.017e6
        axial_stiffness_n = 3.2e9
        inclination_deg = 0.0
        diameter_m = 0.225
        [environment]
        air_density = 1.29
        [device]
        kind = "tmd"
        [design]
        position = 0.5
        mass_ratio = 0.02
        freq_ratio = [0.8, 1.2]
        damping_ratio = [0.01, 0.5]
        [objective]
        kind = "max-min-damping"
        modes = [0, 1]
    "#;

    #[test]
    fn the_issues_minimal_case_parses() {
        let case = parse(MINIMAL, "minimal.toml").unwrap();
        assert_eq!(case.name, "minimal");
        assert_eq!(case.vars.len(), 4);
        assert_eq!(case.free().count(), 2);
        assert_eq!(case.objective.modes, vec![0, 1]);
        assert_eq!(case.tension_factors, vec![1.0]);
        assert!(case.requirement.is_none());
        assert_eq!(case.modes, 5);
    }

    #[test]
    fn bending_is_read_and_checked() {
        // The example cable's λ² = 0.27 is too large to neglect: a short stay instead.
        let short = MINIMAL
            .replace("93.0", "50.0")
            .replace("114.09", "50.0")
            .replace("5.017e6", "3.0e6")
            .replace("3.2e9", "1.2e9");
        let with = |extra: &str| {
            short.replace(
                "diameter_m = 0.225",
                &format!("diameter_m = 0.225\n{extra}"),
            )
        };
        let case = parse(
            &with("flexural_rigidity_n_m2 = 9e5\nends = \"clamped\""),
            "s.toml",
        )
        .unwrap();
        let (xi, ends) = case.bending_at(1.0).unwrap();
        assert!((xi - 50.0 * (3.0e6f64 / 9e5).sqrt()).abs() < 1e-12);
        assert_eq!(ends, crate::model::Ends::Clamped);
        assert!((case.bending_at(1.21).unwrap().0 / xi - 1.1).abs() < 1e-12);
        let refused = |extra: &str, path: &str, says: &str| {
            let e = parse(&with(extra), "s.toml").unwrap_err();
            assert!(
                e.problems
                    .iter()
                    .any(|p| p.path == path && p.message.contains(says)),
                "{extra}: {e}"
            );
        };
        refused("bending_xi = 40", "cable.ends", "is missing");
        refused("ends = \"hinged\"", "cable.ends", "without");
        refused(
            "bending_xi = 40\nends = \"pinned\"",
            "cable.ends",
            "not an end condition",
        );
        refused(
            "bending_xi = 40\nflexural_rigidity_n_m2 = 9e5\nends = \"hinged\"",
            "cable.bending_xi",
            "not both",
        );
        refused(
            "bending_xi = 4\nends = \"hinged\"",
            "cable.bending_xi",
            "= 4 is outside",
        );
        refused(
            "flexural_rigidity_n_m2 = -1\nends = \"hinged\"",
            "cable.flexural_rigidity_n_m2",
            "-1",
        );
        refused(
            "flexural_rigidity_n_m2 = 1e-3\nends = \"hinged\"",
            "cable.flexural_rigidity_n_m2",
            "EI = 0.001 N·m² gives ξ",
        );
        let sagging = MINIMAL.replace(
            "diameter_m = 0.225",
            "diameter_m = 0.225\nbending_xi = 40\nends = \"clamped\"",
        );
        let e = parse(&sagging, "s.toml").unwrap_err();
        assert!(e.to_string().contains("too large to neglect"), "{e}");
        let nondim = "[cable]\nlambda2 = 0.5\nbending_xi = 40\nends = \"clamped\"\n[device]\nkind = \"viscous\"\n\
                      [design]\nposition = 0.03\nviscous_coef = [0.1, 20]\n[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n";
        let e = parse(nondim, "n.toml").unwrap_err();
        assert_eq!(e.problems[0].path, "cable.lambda2", "{e}");
        let e = parse(
            &nondim
                .replace("lambda2 = 0.5", "lambda2 = 0")
                .replace("bending_xi = 40", "bending_xi = 5.2")
                .replace(
                    "[objective]",
                    "[robust]\ntension_factors = [0.8, 1.0]\n[objective]",
                ),
            "n.toml",
        )
        .unwrap_err();
        assert!(e.to_string().contains("at tension factor 0.8"), "{e}");
    }

    #[test]
    fn every_schema_field_deserialises() {
        // Keeps SCHEMA and the serde structs in step: a table with every field, each given a
        // value of its kind, must deserialise.
        let mut doc = toml::Table::new();
        doc.insert("name".into(), toml::Value::String("n".into()));
        doc.insert("description".into(), toml::Value::String("d".into()));
        for (section, fields) in SCHEMA {
            let mut t = toml::Table::new();
            for (field, kind) in *fields {
                let v = match kind {
                    Kind::Number | Kind::Var => toml::Value::Float(1.0),
                    Kind::Integer => toml::Value::Integer(1),
                    Kind::Text => toml::Value::String("x".into()),
                    Kind::Bool => toml::Value::Boolean(true),
                    Kind::IntList => toml::Value::Array(vec![toml::Value::Integer(1)]),
                    Kind::NumberList | Kind::Factors => {
                        toml::Value::Array(vec![toml::Value::Float(1.0)])
                    }
                };
                t.insert((*field).into(), v);
            }
            doc.insert((*section).into(), toml::Value::Table(t));
        }
        CaseFile::deserialize(toml::Value::Table(doc))
            .expect("every SCHEMA field exists in the structs");
    }

    /// A deserializer that only records the field names a serde struct asks for.
    struct FieldNames(std::cell::RefCell<Vec<&'static str>>);

    impl<'de> serde::Deserializer<'de> for &FieldNames {
        type Error = serde::de::value::Error;
        fn deserialize_any<V: serde::de::Visitor<'de>>(
            self,
            _: V,
        ) -> Result<V::Value, Self::Error> {
            Err(serde::de::Error::custom("not a struct"))
        }
        fn deserialize_struct<V: serde::de::Visitor<'de>>(
            self,
            _name: &'static str,
            fields: &'static [&'static str],
            _visitor: V,
        ) -> Result<V::Value, Self::Error> {
            self.0.borrow_mut().extend_from_slice(fields);
            Err(serde::de::Error::custom("recorded"))
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
            byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
            identifier ignored_any
        }
    }

    fn field_names<T: for<'de> Deserialize<'de>>() -> Vec<&'static str> {
        let recorder = FieldNames(Default::default());
        let _ = T::deserialize(&recorder);
        recorder.0.into_inner()
    }

    #[test]
    fn the_schema_table_and_the_serde_structs_list_the_same_fields() {
        // The other direction of `every_schema_field_deserialises`: every struct field is in
        // SCHEMA (so the shape check knows its type), section by section.
        use schema::*;
        let sections: Vec<(&str, Vec<&str>)> = vec![
            ("cable", field_names::<CableSection>()),
            ("environment", field_names::<EnvironmentSection>()),
            ("device", field_names::<DeviceSection>()),
            ("design", field_names::<DesignSection>()),
            ("objective", field_names::<ObjectiveSection>()),
            ("robust", field_names::<RobustSection>()),
            ("requirement", field_names::<RequirementSection>()),
            ("sweep", field_names::<SweepSection>()),
            ("solver", field_names::<SolverSection>()),
            ("spec", field_names::<SpecSection>()),
            ("mr", field_names::<MrSection>()),
        ];
        let mut top = field_names::<CaseFile>();
        top.sort();
        let mut known: Vec<&str> = TOP.iter().map(|(k, _)| *k).collect();
        known.extend(SCHEMA.iter().map(|(s, _)| *s));
        known.sort();
        assert_eq!(top, known, "top-level sections and fields");
        for (section, mut fields) in sections {
            let mut table: Vec<&str> = SCHEMA
                .iter()
                .find(|(s, _)| *s == section)
                .unwrap_or_else(|| panic!("[{section}] missing from SCHEMA"))
                .1
                .iter()
                .map(|(f, _)| *f)
                .collect();
            fields.sort();
            table.sort();
            assert_eq!(fields, table, "[{section}]");
        }
    }

    #[test]
    fn all_problems_are_reported_at_once_with_their_paths() {
        let bad = r#"
            [cable]
            length_m = 93.0
            mass_per_m = 114.09
            tension_n = -5.0
            axial_stiffness_n = 3.2e9
            diameter_m = 0.225
            colour = "red"
            [device]
            kind = "tmd"
            [design]
            position = 1.5
            mass_ratio = 0.02
            mass_kg = 200
            freq_ratio = [1.2, 0.8]
            damping_ratio = "high"
            [objective]
            kind = "max-min-damping"
            modes = [0, 1]
            [extras]
            x = 1
        "#;
        let e = parse(bad, "bad.toml").unwrap_err();
        let paths: Vec<&str> = e.problems.iter().map(|p| p.path.as_str()).collect();
        for expected in [
            "cable.colour",
            "design.damping_ratio",
            "extras",
            "cable.tension_n",
            "design.position",
            "design.mass_kg",
            "design.freq_ratio",
        ] {
            assert!(
                paths.contains(&expected),
                "{expected} missing from {paths:?}\n{e}"
            );
        }
        let text = e.to_string();
        assert!(
            text.contains("1.5") && text.contains("-5") && text.contains("[1.2, 0.8]"),
            "{text}"
        );
    }

    #[test]
    fn physical_design_variables_convert() {
        let text = MINIMAL
            .replace("position = 0.5", "position_m = 46.5")
            .replace("mass_ratio = 0.02", "mass_kg = 212.2074")
            .replace(
                "freq_ratio = [0.8, 1.2]",
                "stiffness_n_per_m = [6000.0, 15000.0]",
            );
        let case = parse(&text, "p.toml").unwrap();
        assert!((case.var(VarName::Position).unwrap().spec.nominal() - 0.5).abs() < 1e-12);
        assert!((case.var(VarName::MassRatio).unwrap().spec.nominal() - 0.02).abs() < 1e-9);
        // K = 10 648.4 N/m is ν = 1 for this cable (docs/model.md §8).
        let VarSpec::Free { lo, hi } = case.var(VarName::FreqRatio).unwrap().spec else {
            panic!()
        };
        assert!(lo < 1.0 && hi > 1.0 && (lo - (6000.0f64 / 10648.4).sqrt()).abs() < 1e-4);
    }

    #[test]
    fn a_spring_rate_range_with_a_free_mass_is_refused() {
        let text = MINIMAL
            .replace("mass_ratio = 0.02", "mass_ratio = [0.01, 0.05]")
            .replace(
                "freq_ratio = [0.8, 1.2]",
                "stiffness_n_per_m = [6000.0, 15000.0]",
            );
        let e = parse(&text, "k.toml").unwrap_err();
        assert!(
            e.problems
                .iter()
                .any(|p| p.path == "design.stiffness_n_per_m" && p.message.contains("fixed mass"))
        );
    }

    #[test]
    fn a_cable_field_of_the_wrong_type_is_one_problem_not_a_panic() {
        // Found by the fuzzer (tests/fuzz.rs): `length_m = []`.
        let text = MINIMAL.replace("length_m = 93.0", "length_m = []");
        let e = parse(&text, "f.toml").unwrap_err();
        let paths: Vec<&str> = e.problems.iter().map(|p| p.path.as_str()).collect();
        assert_eq!(paths, vec!["cable.length_m"], "{e}");
    }

    #[test]
    fn syntax_errors_and_missing_sections() {
        assert_eq!(
            parse("[cable", "s.toml").unwrap_err().problems[0].path,
            "file"
        );
        let e = parse("name = \"x\"", "empty.toml").unwrap_err();
        let paths: Vec<&str> = e.problems.iter().map(|p| p.path.as_str()).collect();
        assert!(
            paths.contains(&"cable") && paths.contains(&"design") && paths.contains(&"device.kind")
        );
    }

    #[test]
    fn robust_and_requirement_sections() {
        let text = format!(
            "{MINIMAL}\n[robust]\ntension_factors = {{ from = 0.95, to = 1.05, count = 3 }}\nadaptive_damping = true\n[requirement]\nscruton = 10\n"
        );
        let case = parse(&text, "r.toml").unwrap();
        assert_eq!(case.tension_factors.len(), 3);
        assert!((case.tension_factors[2] - 1.05).abs() < 1e-12);
        assert!(case.adaptive_damping);
        let req = case.requirement.unwrap();
        assert!((req.zeta * 100.0 - 0.572).abs() < 0.001);
    }
}

//! Case files: the TOML format ([`schema`]), its checking ([`validate`], by the input rules
//! flags share, [`rules`]) into a typed [`Case`] ([`types`]), and whole-bridge cases
//! ([`bridge`]). [`parse`] reports every problem of a file at once (unknown fields, wrong
//! types, values out of range, unit mix-ups), each with its dotted path.

pub use crate::model::limits::MAX_INPUT_BYTES;

pub mod bridge;
pub mod device;
pub mod devices;
mod mr;
pub mod rules;
pub mod schema;
pub mod system;
pub mod types;
pub mod validate;

pub use bridge::{CableCase, parse_cables};

pub use types::{
    BackendPreference, Case, CaseBending, CaseCable, CaseError, DesignVar, FittedMotion,
    MotionLimits, MrSettings, Problem, Requirement, Rigidity, SolverSettings, SpecSettings,
    VarName, VarSpec,
};

use device::DeviceTemplate;
pub use mr::{EXPLICIT_AFFINE_FIELDS, read_mr_file};
use schema::CaseFile;
use serde::Deserialize;
use std::collections::BTreeSet;
pub use validate::CheckedFile;

use schema::Kind;

/// Every section and field a case file may have, from the one declaration in [`schema`].
const SCHEMA: &[(&str, &[(&str, Kind)])] = CaseFile::SECTIONS;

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
        if CaseFile::TOP.contains(&key.as_str()) {
            if !type_ok(Kind::Text, value) {
                problems.push(Problem {
                    path: key.clone(),
                    message: format!("{} is not {}", shown(value), expected(Kind::Text)),
                });
                bad_top.push(key.clone());
            }
            continue;
        }
        if key == "devices" {
            // The entries are checked by their kind ([`device`]).
            if !matches!(value, toml::Value::Array(_)) {
                problems.push(Problem {
                    path: key.clone(),
                    message: "write each device as a [[devices]] table".into(),
                });
                bad_top.push(key.clone());
            }
            continue;
        }
        let Some((_, fields)) = SCHEMA.iter().find(|(s, _)| s == key) else {
            let message = if matches!(key.as_str(), "cables" | "cables_csv") {
                "a whole-bridge batch ([[cables]], cables_csv) is for `run` and `spec`; this command takes one cable".to_string()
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
        problems.extend(check_fields(section, fields, key, "unknown field", &[]));
    }
    for k in bad_top {
        table.remove(&k);
    }
    problems.iter().map(|p| p.path.clone()).collect()
}

/// Checks a table's fields against `fields` (each with its type), removing what is wrong so
/// that the rest can still be deserialised: one problem per unknown field (worded
/// `unknown`, with the known ones) or field of a wrong type, at `prefix.field`. The fields
/// in `skip` are the caller's.
fn check_fields(
    table: &mut toml::Table,
    fields: &[(&str, Kind)],
    prefix: &str,
    unknown: &str,
    skip: &[&str],
) -> Vec<Problem> {
    let mut problems = Vec::new();
    table.retain(|field, v| {
        let path = format!("{prefix}.{field}");
        let message = match fields.iter().find(|(f, _)| *f == field) {
            _ if skip.contains(&field) => return true,
            None => {
                let names: Vec<&str> = fields.iter().map(|(f, _)| *f).collect();
                format!("{unknown} (known: {})", names.join(", "))
            }
            Some((_, kind)) if !type_ok(*kind, v) => {
                format!("{} is not {}", shown(v), expected(*kind))
            }
            Some(_) => return true,
        };
        problems.push(Problem { path, message });
        false
    });
    problems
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
    let mut names: Vec<&str> = CaseFile::TOP.to_vec();
    names.extend(SCHEMA.iter().map(|(s, _)| *s));
    names.push("devices");
    names.join(", ")
}

/// The built-in example case: the dissertation's 93 m cable with a mid-span TMD-MR (the
/// default of `run`, and the charts' worked example).
pub const EXAMPLE_CASE: &str = include_str!("../../cases/example-mid-span.toml");

/// Reads and checks a case file's text in any of its forms (one device, a device list, a
/// fixed configuration). With `ranges`, a device parameter may be free (`[lo, hi]`).
/// `source` names the file in messages.
pub fn read(text: &str, source: &str, ranges: bool) -> Result<CheckedFile, CaseError> {
    read_with(text, source, ranges, false)
}

/// [`read`] of a fixed cable that may carry no device at all (the measured cable of
/// `identify tension`, bare or with its installed dampers).
pub fn read_cable(text: &str, source: &str) -> Result<CheckedFile, CaseError> {
    read_with(text, source, false, true)
}

fn read_with(text: &str, source: &str, ranges: bool, bare: bool) -> Result<CheckedFile, CaseError> {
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
    let file = CaseFile::deserialize(toml::Value::Table(table)).map_err(|e| CaseError {
        file: source.into(),
        problems: vec![Problem {
            path: "file".into(),
            message: e.to_string(),
        }],
    })?;
    match validate::validate(&file, source, reported, ranges, bare) {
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

/// A case file in the form it is written in, read once ([`parse_form`]): the commands that
/// take either form (`run`, `spec`, `simulate`) dispatch on it.
#[derive(Clone, Debug)]
pub enum Form {
    /// `[device]` + `[design]`: the one-device case.
    One(Case),
    /// `[[devices]]`: the checked list (of one entry or several).
    List(CheckedFile),
}

impl Form {
    /// The form of a case `run` optimises: a list needs a free parameter
    /// ([`devices::require_free`]); a one-device case's fixed design is `run`'s to word.
    pub fn to_optimise(self, source: &str) -> Result<Form, CaseError> {
        match self {
            Form::List(file) => devices::require_free(file, source).map(Form::List),
            one => Ok(one),
        }
    }
}

/// Parses and validates a case file's text in either form. `source` names it in messages.
pub fn parse_form(text: &str, source: &str) -> Result<Form, CaseError> {
    let file = read(text, source, true)?;
    let Some(device) = file.one_device else {
        return Ok(Form::List(file));
    };
    let vars = match file.devices.as_slice() {
        [template] => template
            .params
            .iter()
            .map(|&(name, spec)| DesignVar { name, spec })
            .collect(),
        _ => unreachable!("the one-device form reads as one template"),
    };
    Ok(Form::One(file.into_one_device(device, vars)))
}

/// Parses and validates a one-device case file's text (`[device]` + `[design]`). `source`
/// names it in messages.
pub fn parse(text: &str, source: &str) -> Result<Case, CaseError> {
    match parse_form(text, source)? {
        Form::One(case) => Ok(case),
        Form::List(_) => Err(CaseError {
            file: source.into(),
            problems: vec![Problem {
                path: "devices".into(),
                message: "several devices ([[devices]]) are read by `run`, `spec`, `simulate` and by `modes --system` / `frf --system`; this command takes a one-device case".into(),
            }],
        }),
    }
}

impl CheckedFile {
    /// This file's cable and sections with one device of `kind` whose variables are `vars`:
    /// the one-device [`Case`] of its one-device form, or of one device of a list taken on
    /// its own (`simulate`'s element device).
    pub fn into_one_device(mut self, kind: crate::model::ClosedKind, vars: Vec<DesignVar>) -> Case {
        if self.one_device.is_none() {
            // One device of a list taken on its own: its template is the one-device view's.
            self.devices = vec![DeviceTemplate {
                kind: kind.into(),
                path: "devices".into(),
                params: vars.iter().map(|v| (v.name, v.spec)).collect(),
                free_form: None,
            }];
        }
        self.one_device = Some(kind);
        Case {
            file: self,
            device: kind,
            vars,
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
mod tests;

//! `cabledamp spec RESULT.json --out DIR`: the specification of an earlier result, rebuilt
//! from the case file it carries and its design (nothing is re-optimised). A one-device
//! result gives spec.json, spec.md, spec.csv and the figures; a several-device result (or a
//! fixed `[[devices]]` case) the files `run --out` writes beside its result.json.
//!
//! It also holds the one reader of a design given back to cabledamp, [`read_cables`]: a
//! result document of any kind and format, or a fixed case file, each cable as a [`Cable`].
//! `spec`, `simulate` and `identify --against` call it; `modes --system` and `frf --system`
//! read a result through its [`result_cables`] (a case file they read as a configuration).

use super::args::SpecArgs;
use super::error::CliError;
use super::output::command_line;
use crate::case::devices::{ListCase, parse_list_design};
use crate::case::{Case, Form, parse, parse_form};
use crate::export::list::{LegacyListDoc, list_doc, recorded_values};
use crate::export::result::{RefineDoc, ResultKind, SweepDoc};
use crate::export::write::OutputDir;
use crate::export::{
    BridgeResultDoc, Device, RESULT_FORMAT, ResultDoc, SweepSummary, specification,
};
use crate::refine::Design;
use crate::refine::list::{ListProblem, ListResult};
use std::io::Write;
use std::process::ExitCode;

/// What every result document says at its top: its format, its kind and whether it lists
/// cables (a whole bridge). Read first, typed, to choose the document's type.
#[derive(serde::Deserialize)]
pub(super) struct ResultHead {
    /// The result format (none: a one-device result before format 2 had one, a device list's
    /// none).
    format: Option<serde_json::Value>,
    /// `"several-devices"` for a device list.
    kind: Option<serde_json::Value>,
    /// A whole bridge's cables (only whether they are there).
    cables: Option<serde::de::IgnoredAny>,
}

impl ResultHead {
    /// The head of a result document's text.
    pub(super) fn of(text: &str, file: &str) -> Result<ResultHead, CliError> {
        serde_json::from_str(text).map_err(|e| {
            if serde_json::from_str::<serde::de::IgnoredAny>(text).is_ok() {
                CliError::Input(format!(
                    "{file}: not a result.json of `cabledamp run` (a result is a JSON object with its \"format\")"
                ))
            } else {
                CliError::Input(format!("{file}: not a JSON document: {e}"))
            }
        })
    }

    /// Whether it is a several-device run's (`"kind": "several-devices"`).
    pub(super) fn is_list(&self) -> bool {
        self.kind.clone().is_some_and(|k| {
            serde_json::from_value::<ResultKind>(k).ok() == Some(ResultKind::SeveralDevices)
        })
    }

    /// The document's format; refuses a document without one (a one-device result; a
    /// several-device result before format 2 had none and reads as format 1) or with a newer
    /// one.
    fn check_format(&self, file: &str) -> Result<u64, CliError> {
        let format = match &self.format {
            None if self.is_list() => 1,
            f => f.as_ref().and_then(serde_json::Value::as_u64).ok_or_else(|| {
                CliError::Input(format!(
                    "{file}: no \"format\": not a result.json of `cabledamp run` (every result says its format)"
                ))
            })?,
        };
        if format > RESULT_FORMAT as u64 {
            return Err(CliError::Input(format!(
                "{file}: result format {format} was written by a newer cabledamp (this one reads formats up to {RESULT_FORMAT})"
            )));
        }
        Ok(format)
    }
}

/// The cables of a one-device result document (its `head` read; one for a single cable),
/// each with a label for messages.
fn read_result(
    text: &str,
    file: &str,
    head: &ResultHead,
) -> Result<Vec<(ResultDoc, String)>, CliError> {
    head.check_format(file)?;
    let docs = documents(text, file, head)?;
    if let Some((_, label)) = docs.iter().find(|(d, _)| d.is_list()) {
        return Err(CliError::Input(format!(
            "{label}: a device list's result among one-device cables (a bridge's cables are all one-device results or all device lists)"
        )));
    }
    Ok(docs)
}

/// The cables of a result document of the current format (one for a single cable), each
/// with a label for messages.
fn documents(
    text: &str,
    file: &str,
    head: &ResultHead,
) -> Result<Vec<(ResultDoc, String)>, CliError> {
    if head.cables.is_some() {
        let bridge: BridgeResultDoc = typed(text, file)?;
        Ok(bridge
            .cables
            .into_iter()
            .enumerate()
            .map(|(i, c)| (c, format!("{file}: cables[{i}]")))
            .collect())
    } else {
        let single: ResultDoc = typed(text, file)?;
        Ok(vec![(single, file.to_string())])
    }
}

/// A several-device design read back: its case, the design evaluated with the verified
/// solver, the stages the run recorded (None for a fixed case file) and the warnings.
pub(super) struct ListEntry {
    pub(super) case: ListCase,
    /// The case file's text.
    case_text: String,
    pub(super) result: ListResult,
    pub(super) id: Option<String>,
    recorded: Option<(SweepDoc, RefineDoc)>,
    pub(super) warnings: Vec<String>,
}

impl ListEntry {
    /// The case file's text.
    pub(super) fn case_text(&self) -> &str {
        &self.case_text
    }
}

/// What a several-device result records of one cable: its case file, its devices, its
/// stages and its id.
struct ListRecord {
    case_file: String,
    devices: Vec<crate::export::result::DeviceDoc>,
    stages: (SweepDoc, RefineDoc),
    cable_id: Option<String>,
}

/// The cables of a several-device result (its `head` read; one for a single cable), each
/// read back: the one document of format 3, or format 2's document of its own
/// ([`LegacyListDoc`]).
fn read_list_result(text: &str, file: &str, head: &ResultHead) -> Result<Vec<ListEntry>, CliError> {
    let records: Vec<(ListRecord, String)> = if head.check_format(file)? < 3 {
        let legacy: Vec<(LegacyListDoc, String)> = if head.cables.is_some() {
            #[derive(serde::Deserialize)]
            struct Bridge {
                cables: Vec<LegacyListDoc>,
            }
            let bridge: Bridge = typed(text, file)?;
            bridge
                .cables
                .into_iter()
                .enumerate()
                .map(|(i, c)| (c, format!("{file}: cables[{i}]")))
                .collect()
        } else {
            vec![(typed(text, file)?, file.to_string())]
        };
        legacy
            .into_iter()
            .map(|(d, label)| {
                let stages = d.stages();
                let record = ListRecord {
                    case_file: d.case_file,
                    devices: d.devices,
                    stages,
                    cable_id: d.cable_id,
                };
                (record, label)
            })
            .collect()
    } else {
        let docs = documents(text, file, head)?;
        if let Some((_, label)) = docs.iter().find(|(d, _)| !d.is_list()) {
            return Err(CliError::Input(format!(
                "{label}: a one-device result among device lists (a bridge's cables are all one-device results or all device lists)"
            )));
        }
        docs.into_iter()
            .map(|(d, label)| {
                let record = ListRecord {
                    case_file: d.case_file,
                    devices: d.devices,
                    stages: (d.sweep, d.refine),
                    cable_id: d.cable_id,
                };
                (record, label)
            })
            .collect()
    };
    records
        .into_iter()
        .map(|(r, label)| {
            let case = parse_list_design(&r.case_file, &format!("{label} (case_file)"))
                .map_err(|e| CliError::Input(e.to_string()))?;
            let (values, warnings) = recorded_values(&case, &r.devices)
                .map_err(|e| CliError::Input(format!("{label}: {e}")))?;
            let result = list_design(&case, values, &label)?;
            Ok(ListEntry {
                case,
                case_text: r.case_file,
                result,
                id: r.cable_id,
                recorded: Some(r.stages),
                warnings,
            })
        })
        .collect()
}

/// One cable's design read back, from a result of `run` or a fixed case file: one device's,
/// or a device list's. `spec`, `simulate`, `modes --system` and `identify --against` take
/// it, each from [`read_cables`].
#[allow(clippy::large_enum_variant)] // a few per command, moved out at once
pub(super) enum Cable {
    /// `[device]` + `[design]`.
    One(Entry),
    /// `[[devices]]`.
    List(ListEntry),
}

impl Cable {
    /// The cable's id in a whole bridge.
    pub(super) fn id(&self) -> Option<&str> {
        match self {
            Cable::One(e) => e.id.as_deref(),
            Cable::List(e) => e.id.as_deref(),
        }
    }

    /// What a reader should know about the design read back.
    pub(super) fn warnings(&self) -> &[String] {
        match self {
            Cable::One(e) => &e.warnings,
            Cable::List(e) => &e.warnings,
        }
    }
}

/// Every cable of an input file (`path`, its `text`, `file` for messages): a case file whose
/// every parameter is fixed (one cable; a free parameter is refused by name, for `command`),
/// or a result document of `run`, one device or a device list, one cable or a whole
/// bridge's ([`result_cables`]).
pub(super) fn read_cables(
    path: &std::path::Path,
    text: &str,
    file: &str,
    command: &str,
) -> Result<Vec<Cable>, CliError> {
    if !is_case_file(path, text) {
        return result_cables(text, file);
    }
    let free = |path: &str, name: &dyn std::fmt::Display| {
        CliError::Input(format!(
            "{file}: {path}.{name} is free: {command} needs a fixed design (give a value, or run the case and give its result.json)"
        ))
    };
    let cable = match parse_form(text, file).map_err(|e| CliError::Input(e.to_string()))? {
        Form::One(case) => {
            if let Some(v) = case.free().next() {
                return Err(free("design", &v.name.key()));
            }
            let coords =
                crate::refine::Coordinates::new(&case, crate::refine::scenarios(&case).len());
            let design = coords.design(&[]);
            Cable::One(Entry {
                id: None,
                case,
                case_text: text.to_string(),
                design,
                sweep: None,
                warnings: Vec::new(),
            })
        }
        Form::List(case) => {
            for t in &case.devices {
                if let Some((name, _)) = t.params.iter().find(|(_, v)| v.is_free()) {
                    return Err(free(&t.path, name));
                }
            }
            let values = case.devices.iter().map(|t| t.nominal()).collect();
            let result = list_design(&case, values, file)?;
            Cable::List(ListEntry {
                case,
                case_text: text.to_string(),
                result,
                id: None,
                recorded: None,
                warnings: Vec::new(),
            })
        }
    };
    Ok(vec![cable])
}

/// Every cable of a result document of `run`, each read back: a device list's
/// ([`read_list_result`]) or one device's ([`read_result`], [`entry`]).
pub(super) fn result_cables(text: &str, file: &str) -> Result<Vec<Cable>, CliError> {
    let head = ResultHead::of(text, file)?;
    if head.is_list() {
        return Ok(read_list_result(text, file, &head)?
            .into_iter()
            .map(Cable::List)
            .collect());
    }
    read_result(text, file, &head)?
        .iter()
        .map(|(doc, label)| entry(doc, label).map(Cable::One))
        .collect()
}

/// The design of `values` on `case`, evaluated with the verified solver.
fn list_design(
    case: &ListCase,
    values: Vec<Vec<f64>>,
    label: &str,
) -> Result<ListResult, CliError> {
    let evaluation = ListProblem::new(case)
        .evaluate_values(values, true)
        .map_err(|e| CliError::Input(format!("{label}: the design cannot be evaluated: {e}")))?;
    Ok(ListResult::of_design(case, evaluation))
}

/// `spec` of a several-device design: spec.json, spec.csv, spec.md and each free
/// parameter's design curve, as `run --out` writes them.
fn list_spec(
    entries: Vec<ListEntry>,
    a: &SpecArgs,
    staged: OutputDir,
    out: &mut dyn Write,
) -> Result<ExitCode, CliError> {
    let command = command_line();
    for e in &entries {
        for w in &e.warnings {
            let cable =
                e.id.as_ref()
                    .map_or(String::new(), |id| format!("cable {id}: "));
            eprintln!("cabledamp: warning: {cable}{w}");
        }
    }
    let docs: Vec<ResultDoc> = entries
        .iter()
        .map(|e| {
            let mut doc = list_doc(&e.case, &e.case_text, &e.result, &command);
            doc.cable_id = e.id.clone();
            if let Some((sweep, refine)) = &e.recorded {
                doc.sweep = sweep.clone();
                doc.refine = refine.clone();
            }
            doc
        })
        .collect();
    let bridge = entries.len() > 1 || entries[0].id.is_some();
    let met = entries
        .iter()
        .all(|e| e.result.requirement_met && e.result.limits_met && e.result.verified);
    let designs: Vec<(&ListCase, &ListResult, &[String])> = entries
        .iter()
        .map(|e| (&e.case, &e.result, &e.warnings[..]))
        .collect();
    let files = super::run::list_spec_files(&designs, &docs, bridge)?;
    staged
        .write(&files, &command)
        .map_err(CliError::output("--out"))?;
    for (name, _) in &files {
        writeln!(out, "{}", a.out.join(name).display())?;
    }
    Ok(if met {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// A result document as its serde type; a field that does not fit is named by its path.
fn typed<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T, CliError> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        CliError::Input(format!(
            "{file}: not a result.json of `cabledamp run`: {}: {}",
            e.path(),
            e.inner()
        ))
    })
}

/// One cable's entry of a result: its case (from the embedded case file), its design
/// (checked), what the sweep evaluated, and the warnings about it.
pub(super) struct Entry {
    id: Option<String>,
    pub(super) case: Case,
    /// The case file's text.
    pub(super) case_text: String,
    pub(super) design: Design,
    /// What the sweep evaluated (None for a fixed case file, which had no sweep).
    sweep: Option<SweepSummary>,
    warnings: Vec<String>,
}

fn entry(doc: &ResultDoc, label: &str) -> Result<Entry, CliError> {
    let case = parse(&doc.case_file, &format!("{label} (case_file)"))
        .map_err(|e| CliError::Input(e.to_string()))?;
    let (design, warnings) = doc
        .design(&case)
        .map_err(|e| CliError::Input(format!("{label}: {e}")))?;
    Ok(Entry {
        id: doc.cable_id.clone(),
        case,
        case_text: doc.case_file.clone(),
        design,
        sweep: Some(SweepSummary {
            points: doc.sweep.points,
            evaluations: doc.sweep.evaluations,
            failed: doc.sweep.failed,
        }),
        warnings,
    })
}

/// Whether an input file is a case file (TOML) rather than a result document (JSON): by its
/// extension, else by its text. `spec` and `simulate` share the rule.
pub(super) fn is_case_file(path: &std::path::Path, text: &str) -> bool {
    match path.extension().and_then(|e| e.to_str()) {
        Some("toml") => true,
        Some("json") => false,
        // Neither: a result document is a JSON object, a case file never starts with `{`.
        _ => !text
            .trim_start_matches('\u{feff}')
            .trim_start()
            .starts_with('{'),
    }
}

/// Runs `spec`.
pub fn run(a: &SpecArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let staged = OutputDir::prepare(&a.out).map_err(CliError::output("--out"))?;
    let file = a.result.display().to_string();
    let text = crate::case::read_input(&a.result)
        .map_err(|e| CliError::Input(format!("{file}: cannot be read: {e}")))?;
    let mut parsed = Vec::new();
    let mut lists = Vec::new();
    for cable in read_cables(&a.result, &text, &file, "spec")? {
        match cable {
            Cable::One(e) => parsed.push(e),
            Cable::List(e) => lists.push(e),
        }
    }
    match (parsed.is_empty(), lists.is_empty()) {
        (true, false) => return list_spec(lists, a, staged, out),
        (false, true) => {}
        (true, true) => {
            return Err(CliError::Input(format!("{file}: a result without cables")));
        }
        (false, false) => {
            return Err(CliError::Input(format!(
                "{file}: cables with one device and with device lists in one result"
            )));
        }
    }
    for e in &parsed {
        for w in &e.warnings {
            let cable =
                e.id.as_ref()
                    .map_or(String::new(), |id| format!("cable {id}: "));
            eprintln!("cabledamp: warning: {cable}{w}");
        }
    }
    let devices: Vec<Device> = parsed
        .iter()
        .map(|e| Device {
            id: e.id.clone(),
            case: &e.case,
            design: &e.design,
            sweep: e.sweep,
            warnings: e.warnings.clone(),
        })
        .collect();
    let spec =
        specification(&devices, &command_line()).map_err(|e| CliError::Input(e.to_string()))?;
    staged
        .write(&spec.files, &command_line())
        .map_err(CliError::output("--out"))?;
    for (name, _) in &spec.files {
        writeln!(out, "{}", a.out.join(name).display())?;
    }
    // As `run`: exit 1 when the design misses its requirement or its limits, or a scenario
    // is not verified.
    Ok(
        if spec.specs.iter().all(|s| {
            s.requirement_met
                && s.limits.as_ref().is_none_or(|l| l.met)
                && s.scenarios.iter().all(|sc| sc.verified)
        }) {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}

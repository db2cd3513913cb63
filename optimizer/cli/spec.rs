//! `cabledamp spec RESULT.json --out DIR`: the specification of an earlier result, rebuilt
//! from the case file it carries and its design (nothing is re-optimised).

use super::args::SpecArgs;
use super::error::CliError;
use super::output::command_line;
use crate::case::{Case, parse};
use crate::export::write::OutputDir;
use crate::export::{
    BridgeResultDoc, Device, RESULT_FORMAT, ResultDoc, SweepSummary, specification,
};
use crate::refine::Design;
use std::io::Write;
use std::process::ExitCode;

/// The cables of a result document (one for a single cable), each with a label for messages.
pub(super) fn read_result(text: &str, file: &str) -> Result<Vec<(ResultDoc, String)>, CliError> {
    let not_json =
        |e: serde_json::Error| CliError::Input(format!("{file}: not a JSON document: {e}"));
    let doc: serde_json::Value = serde_json::from_str(text).map_err(not_json)?;
    if doc.get("kind").and_then(serde_json::Value::as_str)
        == Some(crate::export::layout::LAYOUT_RESULT_KIND)
    {
        return Err(CliError::Input(format!(
            "{file}: a several-device result: `run --out` wrote its spec.md; this command reads one-device results so far"
        )));
    }
    let format = doc
        .get("format")
        .and_then(serde_json::Value::as_u64)
        .ok_or_else(|| {
            CliError::Input(format!(
                "{file}: no \"format\": not a result.json of `cabledamp run` (every result says its format)"
            ))
        })?;
    if format > RESULT_FORMAT as u64 {
        return Err(CliError::Input(format!(
            "{file}: result format {format} was written by a newer cabledamp (this one reads format {RESULT_FORMAT})"
        )));
    }
    if doc.get("cables").is_some() {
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
    pub(super) design: Design,
    /// What the sweep evaluated (None for a fixed case file, which had no sweep).
    sweep: Option<SweepSummary>,
    warnings: Vec<String>,
}

pub(super) fn entry(doc: &ResultDoc, label: &str) -> Result<Entry, CliError> {
    let case = parse(&doc.case_file, &format!("{label} (case_file)"))
        .map_err(|e| CliError::Input(e.to_string()))?;
    let (design, warnings) = doc
        .design(&case)
        .map_err(|e| CliError::Input(format!("{label}: {e}")))?;
    Ok(Entry {
        id: doc.cable_id.clone(),
        case,
        design,
        sweep: Some(SweepSummary {
            points: doc.sweep.points,
            evaluations: doc.sweep.evaluations,
            failed: doc.sweep.failed,
        }),
        warnings,
    })
}

/// The case and design of a case file whose design is fully fixed (the input `spec`,
/// `simulate`, `modes --system` and `frf --system` take beside a result); a free variable is
/// refused by name.
pub(super) fn fixed_case(
    text: &str,
    file: &str,
    command: &str,
) -> Result<(Case, Design), CliError> {
    let case = parse(text, file).map_err(|e| CliError::Input(e.to_string()))?;
    if let Some(v) = case.free().next() {
        return Err(CliError::Input(format!(
            "{file}: design.{} is free: {command} needs a fixed design (give a value, or run the case and give its result.json)",
            v.name.key()
        )));
    }
    let coords = crate::refine::Coordinates::new(&case, crate::refine::scenarios(&case).len());
    let design = coords.design(&[]);
    Ok((case, design))
}

/// Whether an input file is a case file (TOML) rather than a result document.
pub(super) fn is_case_file(path: &std::path::Path) -> bool {
    path.extension().is_some_and(|e| e == "toml")
}

/// Runs `spec`.
pub fn run(a: &SpecArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let staged = OutputDir::prepare(&a.out).map_err(CliError::output("--out"))?;
    let file = a.result.display().to_string();
    let text = crate::case::read_input(&a.result)
        .map_err(|e| CliError::Input(format!("{file}: cannot be read: {e}")))?;
    let parsed = if is_case_file(&a.result) {
        let (case, design) = fixed_case(&text, &file, "spec")?;
        vec![Entry {
            id: None,
            case,
            design,
            sweep: None,
            warnings: Vec::new(),
        }]
    } else {
        read_result(&text, &file)?
            .iter()
            .map(|(doc, label)| entry(doc, label))
            .collect::<Result<Vec<_>, _>>()?
    };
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
    // As `run`: exit 1 when the design misses its requirement.
    Ok(
        if spec
            .specs
            .iter()
            .all(|s| s.requirement_met && s.limits.as_ref().is_none_or(|l| l.met))
        {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}

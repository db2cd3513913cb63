//! `cabledamp spec RESULT.json --out DIR`: the specification of an earlier result, rebuilt
//! from the case file it carries and its design (nothing is re-optimised).

use super::args::SpecArgs;
use super::error::CliError;
use super::output::command_line;
use crate::case::{Case, parse};
use crate::export::{Device, specification, write_all_atomic};
use crate::model::DeviceKind;
use crate::refine::{Design, DeviceDesign};
use serde_json::Value;
use std::io::Write;
use std::process::ExitCode;

fn number(doc: &Value, path: &[&str], file: &str) -> Result<f64, CliError> {
    let mut v = doc;
    for key in path {
        v = v.get(key).unwrap_or(&Value::Null);
    }
    v.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
        CliError::Input(format!(
            "{file}: {} is missing or not a finite number (found {v})",
            path.join(".")
        ))
    })
}

/// The design recorded in a result document.
pub fn design_from_result(doc: &Value, case: &Case, file: &str) -> Result<Design, CliError> {
    let position = number(doc, &["design", "position"], file)?;
    if !(position > 0.0 && position < 1.0) {
        return Err(CliError::Input(format!(
            "{file}: design.position {position} is outside (0, 1)"
        )));
    }
    Ok(match case.device {
        DeviceKind::Tmd => {
            let damping_ratio = if case.adaptive_damping {
                let scenarios = doc.get("scenarios").and_then(Value::as_array).ok_or_else(|| {
                    CliError::Input(format!("{file}: scenarios is missing (an adaptive-damping result lists η per scenario)"))
                })?;
                scenarios
                    .iter()
                    .enumerate()
                    .map(|(i, sc)| {
                        sc.get("damping_ratio")
                            .and_then(Value::as_f64)
                            .ok_or_else(|| {
                                CliError::Input(format!(
                                    "{file}: scenarios[{i}].damping_ratio is missing"
                                ))
                            })
                    })
                    .collect::<Result<Vec<_>, _>>()?
            } else {
                vec![number(doc, &["design", "damping_ratio"], file)?]
            };
            Design {
                position,
                device: DeviceDesign::Tmd {
                    mass_ratio: number(doc, &["design", "mass_ratio"], file)?,
                    freq_ratio: number(doc, &["design", "freq_ratio"], file)?,
                    damping_ratio,
                },
            }
        }
        DeviceKind::Viscous => Design {
            position,
            device: DeviceDesign::Viscous {
                viscous_coef: number(doc, &["design", "viscous_coef"], file)?,
            },
        },
    })
}

/// One cable's entry of a result: its case (from the embedded case file) and design.
fn entry(doc: &Value, file: &str, what: &str) -> Result<(Option<String>, Case), CliError> {
    let case_text = doc
        .get("case_file")
        .and_then(Value::as_str)
        .ok_or_else(|| {
            CliError::Input(format!(
                "{file}: {what}case_file is missing: is this a result.json of `cabledamp run`?"
            ))
        })?;
    let case = parse(case_text, &format!("{file} ({what}case_file)"))
        .map_err(|e| CliError::Input(e.to_string()))?;
    let id = doc
        .get("cable_id")
        .and_then(Value::as_str)
        .map(String::from);
    Ok((id, case))
}

/// Runs `spec`.
pub fn run(a: &SpecArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let file = a.result.display().to_string();
    let text = std::fs::read_to_string(&a.result)
        .map_err(|e| CliError::io(format!("reading {file}"), e))?;
    let doc: Value = serde_json::from_str(&text)
        .map_err(|e| CliError::Input(format!("{file}: not a JSON document: {e}")))?;
    // A whole-bridge result lists its cables; a single result is its own entry.
    let entries: Vec<(&Value, String)> = match doc.get("cables").and_then(Value::as_array) {
        Some(list) => list
            .iter()
            .enumerate()
            .map(|(i, e)| (e, format!("cables[{i}].")))
            .collect(),
        None => vec![(&doc, String::new())],
    };
    let mut parsed = Vec::with_capacity(entries.len());
    for (e, what) in &entries {
        let (id, case) = entry(e, &file, what)?;
        let label = if what.is_empty() {
            file.clone()
        } else {
            format!("{file}: {}", what.trim_end_matches('.'))
        };
        let design = design_from_result(e, &case, &label)?;
        parsed.push((id, case, design));
    }
    let devices: Vec<Device> = parsed
        .iter()
        .map(|(id, case, design)| Device {
            id: id.clone(),
            case,
            design,
        })
        .collect();
    let spec =
        specification(&devices, &command_line()).map_err(|e| CliError::Input(e.to_string()))?;
    std::fs::create_dir_all(&a.out)
        .map_err(|e| CliError::io(format!("--out {}", a.out.display()), e))?;
    write_all_atomic(&a.out, &spec.files)
        .map_err(|e| CliError::io(format!("writing into {}", a.out.display()), e))?;
    for (name, _) in &spec.files {
        writeln!(out, "{}", a.out.join(name).display())?;
    }
    Ok(ExitCode::SUCCESS)
}

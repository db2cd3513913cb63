//! `cabledamp identify mr`: an MR damper's model from its test loops
//! ([`crate::identify::mr`]).

use super::args::{IdentifyMrArgs, MrFitModel, MrLaw};
use super::error::CliError;
use super::output::{Table, write_json};
use crate::identify::loops::{TestRecord, read_test_records};
use crate::identify::mr::{FitModel, FitRequest, LawForm, MrFit, RecordQuality, fit, mr_section};
use std::io::Write;
use std::process::ExitCode;

/// Runs `identify mr`.
pub fn run(a: &IdentifyMrArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let staged = super::output::staged_out(a.out.as_deref())?;
    if !a.current_a.is_empty() && a.current_a.len() != a.records.len() {
        return Err(CliError::Input(format!(
            "--current-a: {} currents for {} record files (one per file)",
            a.current_a.len(),
            a.records.len()
        )));
    }
    let mut records = Vec::new();
    for (k, path) in a.records.iter().enumerate() {
        records.extend(read(
            path,
            a.current_a.get(k).copied(),
            a.velocity_cutoff_hz,
            false,
        )?);
    }
    let single = (a.current_a.len() == 1).then(|| a.current_a[0]);
    // A held-out file without its current, beside files of several, is ambiguous.
    let ambiguous = single.is_none() && a.current_a.len() > 1;
    let mut holdout = Vec::new();
    for path in &a.holdout {
        holdout.extend(read(path, single, a.velocity_cutoff_hz, ambiguous).map_err(
            |e| match e {
                CliError::Input(m) => CliError::Input(format!("--holdout: {m}")),
                other => other,
            },
        )?);
    }
    let request = FitRequest {
        model: match a.model {
            MrFitModel::Bingham => FitModel::Bingham,
            MrFitModel::BoucWen => FitModel::BoucWen,
        },
        law: match a.law {
            MrLaw::Table => LawForm::Table,
            MrLaw::Affine => LawForm::Affine,
        },
        sliding_above: a.sliding_above,
    };
    let fitted = fit(&records, &holdout, &request).map_err(CliError::Input)?;
    let sources: Vec<String> = a.records.iter().map(|p| p.display().to_string()).collect();
    let section = mr_section(&fitted, &sources.join(", "));
    // The section must read back as the element it says (the case reader is the judge).
    crate::case::read_mr_file(&section, "the fitted mr.toml").map_err(|e| {
        CliError::Other(anyhow::anyhow!(
            "the fitted [mr] section does not read back: {e}\n{section}"
        ))
    })?;
    if let Some(staged) = staged {
        write_files(staged, &fitted, &section, &records, &holdout)?;
    }
    if a.json {
        write_json(out, &fitted)?;
    } else {
        write_fit(out, &fitted, &section)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// One file's records, bad input naming the file; `needs_column`: a file without a
/// current_a column is refused (its current would be a guess).
fn read(
    path: &std::path::Path,
    current_a: Option<f64>,
    cutoff: Option<f64>,
    needs_column: bool,
) -> Result<Vec<TestRecord>, CliError> {
    let file = path.display().to_string();
    let text = crate::case::read_input(path)
        .map_err(|e| CliError::Input(format!("{file}: cannot be read: {e}")))?;
    let labelled = || {
        text.lines()
            .next()
            .unwrap_or("")
            .split(',')
            .any(|c| c.trim() == "current_a")
    };
    if needs_column && !labelled() {
        return Err(CliError::Input(format!(
            "{file}: no current_a column, and several --current-a values: give the file its column"
        )));
    }
    let name = path
        .file_name()
        .map_or(file.clone(), |n| n.to_string_lossy().into_owned());
    read_test_records(&text, &name, current_a, cutoff)
        .map_err(|e| CliError::Input(format!("{file}: {e}")))
}

fn write_fit(out: &mut dyn Write, f: &MrFit, section: &str) -> Result<(), CliError> {
    let model = match f.model {
        FitModel::Bingham => "Bingham",
        FitModel::BoucWen => "Bouc–Wen (Spencer et al. 1997)",
    };
    writeln!(out, "MR element fitted: {model}")?;
    let keys: Vec<String> = f.currents[0].parameters.keys().cloned().collect();
    let mut t = Table::new(
        ["current (A)".to_string()]
            .into_iter()
            .chain(keys.iter().cloned())
            .chain(["nrmse".into(), "energy ratio".into()]),
    );
    for c in &f.currents {
        let mut row = vec![format!("{:.3}", c.current_a)];
        for k in &keys {
            let v = c.parameters[k].as_f64().unwrap_or(f64::NAN);
            let s = c.parameter_std.get(k).and_then(serde_json::Value::as_f64);
            row.push(match s {
                Some(s) => format!("{v:.4e} ± {s:.1e}"),
                None => format!("{v:.4e}"),
            });
        }
        row.push(format!("{:.4}", c.nrmse));
        row.push(format!("{:.4}", c.energy_ratio));
        t.push(row);
    }
    t.write(out)?;
    writeln!(
        out,
        "\nRecords (nrmse = RMS(model − measured)/RMS(measured); energy = measured/model per cycle):"
    )?;
    records_table(out, f.currents.iter().flat_map(|c| c.records.iter()))?;
    if !f.holdout.is_empty() {
        writeln!(out, "\nHeld out, predicted by the law:")?;
        records_table(out, f.holdout.iter())?;
    }
    writeln!(
        out,
        "\nThe case's [mr] section (mr.toml with --out):\n{section}"
    )?;
    for w in &f.warnings {
        writeln!(out, "warning: {w}")?;
    }
    Ok(())
}

fn records_table<'a>(
    out: &mut dyn Write,
    records: impl Iterator<Item = &'a RecordQuality>,
) -> Result<(), CliError> {
    let mut t = Table::new([
        "record",
        "current (A)",
        "f (Hz)",
        "amplitude (mm)",
        "cycles",
        "nrmse",
        "energy ratio",
    ]);
    for q in records {
        t.push([
            crate::case::rules::printable(&q.record),
            format!("{:.3}", q.current_a),
            format!("{:.3}", q.frequency_hz),
            format!("{:.2}", 1e3 * q.amplitude_m),
            q.cycles.to_string(),
            format!("{:.4}", q.nrmse),
            format!("{:.4}", q.energy_ratio),
        ]);
    }
    t.write(out)?;
    Ok(())
}

/// `--out`: mr-fit.json, mr.toml, and each record's loops against the model.
fn write_files(
    staged: crate::export::write::OutputDir,
    f: &MrFit,
    section: &str,
    records: &[TestRecord],
    holdout: &[TestRecord],
) -> Result<(), CliError> {
    let mut files = vec![
        (
            "mr-fit.json".to_string(),
            format!(
                "{}\n",
                serde_json::to_string_pretty(f).expect("the fit serialises")
            )
            .into_bytes(),
        ),
        ("mr.toml".to_string(), section.as_bytes().to_vec()),
    ];
    let fitted: Vec<&RecordQuality> = f.currents.iter().flat_map(|c| c.records.iter()).collect();
    // The fit's records are grouped by current in its document; match them by label.
    let by_label = |label: &str| fitted.iter().find(|q| q.record == label).copied();
    for (prefix, set, qualities) in [
        (
            "fit",
            records,
            records
                .iter()
                .map(|r| by_label(&r.label))
                .collect::<Vec<_>>(),
        ),
        ("holdout", holdout, f.holdout.iter().map(Some).collect()),
    ] {
        for (k, (r, q)) in set.iter().zip(qualities).enumerate() {
            let Some(q) = q else { continue };
            for (axis, name) in [
                (Axis::Displacement, "displacement"),
                (Axis::Velocity, "velocity"),
            ] {
                files.push((
                    format!("{prefix}-{:02}-force-{name}.svg", k + 1),
                    loop_svg(r, q, axis)
                        .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?
                        .into_bytes(),
                ));
            }
        }
    }
    staged
        .write(&files, &super::output::command_line())
        .map_err(CliError::output("--out"))?;
    Ok(())
}

#[derive(Clone, Copy, PartialEq)]
enum Axis {
    Displacement,
    Velocity,
}

/// A record's loop: force against stroke or velocity, measured and modelled.
fn loop_svg(r: &TestRecord, q: &RecordQuality, axis: Axis) -> Result<String, String> {
    use crate::export::plots::{Figure, Series, Style, render_svg};
    let (x, label) = match axis {
        Axis::Displacement => (&r.displacement_m, "stroke (mm)"),
        Axis::Velocity => (&r.velocity_m_s, "velocity (mm/s)"),
    };
    let mut fig = Figure::new(
        format!(
            "{}: {:.3} A, {:.3} Hz, {:.2} mm (nrmse {:.3})",
            crate::case::rules::printable(&q.record),
            q.current_a,
            q.frequency_hz,
            1e3 * q.amplitude_m,
            q.nrmse
        ),
        label,
        "force (N)",
    );
    // The whole cycles only, thinned to at most 4000 points.
    let span = r.whole_cycles.clone();
    let every = (span.len() / 4000).max(1);
    let points = |f: &[f64]| -> Vec<(f64, f64)> {
        span.clone()
            .step_by(every)
            .map(|k| (1e3 * x[k], f[k]))
            .collect()
    };
    fig.series
        .push(Series::new("measured", points(&r.force_n), Style::Line));
    fig.series.push(Series::new(
        "model",
        points(&q.model_force_n),
        Style::Dashed,
    ));
    render_svg(&fig)
}

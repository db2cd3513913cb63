//! `cabledamp sweep`: a damper design space on the GPU or the CPU.

use super::Given;
use super::args::SweepArgs;
use super::backend::select;
use super::error::CliError;
use super::output::{Table, clean, fixed, write_json};
use super::progress::Progress;
use crate::export::write::Staged;
use crate::model::limits::MAX_SWEEP_POINTS;
use crate::model::{ClosedKind, Objective, ObjectiveKind};
use crate::sweep::field::{header, write_rows};
use crate::sweep::{
    AxisSpec, FieldPoint, Grid, Sampling, SweepJob, SweepReport, axis_names, run_sweep, used_slots,
};
use serde::Serialize;
use serde_json::Value;
use std::io::Write;
use std::process::ExitCode;

/// The objective the flags describe, checked against the device and N.
pub fn objective_from(
    kind: ObjectiveKind,
    targets: &[usize],
    weights: &[f64],
    modes: usize,
    has_damper: bool,
) -> Result<Objective, CliError> {
    if targets.is_empty() {
        return Err(CliError::Input(
            "--target-modes: at least one mode is needed".into(),
        ));
    }
    for (i, &m) in targets.iter().enumerate() {
        if targets[..i].contains(&m) {
            return Err(CliError::Input(format!(
                "--target-modes: mode {m} is listed twice"
            )));
        }
        if m > modes {
            return Err(CliError::Input(format!(
                "--target-modes: mode {m} is above --modes {modes}"
            )));
        }
        if m == 0 && !has_damper {
            return Err(CliError::Input(
                "--target-modes: mode 0 (the damper mode) does not exist for a viscous damper"
                    .into(),
            ));
        }
    }
    match kind {
        ObjectiveKind::MaxMinDamping | ObjectiveKind::MinMass => {
            if !weights.is_empty() {
                return Err(CliError::Input(
                    "--weights: only with --objective weighted".into(),
                ));
            }
            Ok(Objective::max_min(targets.to_vec()))
        }
        ObjectiveKind::WeightedDamping => {
            if weights.len() != targets.len() {
                return Err(CliError::Input(format!(
                    "--weights: {} weights for {} target modes",
                    weights.len(),
                    targets.len()
                )));
            }
            let terms: Vec<(usize, f64)> = targets
                .iter()
                .copied()
                .zip(weights.iter().copied())
                .collect();
            Ok(Objective::weighted(&terms))
        }
    }
}

fn grid_from(a: &SweepArgs) -> Grid {
    match a.device {
        ClosedKind::Tmd => Grid::new(
            ClosedKind::Tmd,
            [
                a.lambda2,
                a.position,
                a.mass_ratio,
                a.freq_ratio,
                a.damping_ratio,
            ],
        ),
        ClosedKind::Viscous => Grid::new(
            ClosedKind::Viscous,
            [
                a.lambda2,
                a.position,
                AxisSpec::Single(0.0),
                AxisSpec::Single(0.0),
                a.viscous_coef,
            ],
        ),
    }
}

/// A number, or null where it is missing or not finite.
fn number_or_null(x: Option<f64>) -> Option<f64> {
    x.filter(|v| v.is_finite())
}

/// `sweep --json`.
#[derive(Serialize)]
pub struct SweepDoc {
    backend: &'static str,
    adapter: Option<String>,
    precision: &'static str,
    device: ClosedKind,
    dashpot: Option<DashpotDoc>,
    support_stiffness: Option<f64>,
    modes: usize,
    points: u64,
    seconds: f64,
    points_per_s: f64,
    failed_points: u64,
    top: Vec<TopDoc>,
    /// Per free axis, by its name: (value, best objective there) along it.
    axis_max: serde_json::Map<String, Value>,
    warnings: Vec<String>,
}

/// The dashpot beside the device.
#[derive(Serialize)]
struct DashpotDoc {
    position: f64,
    viscous_coef: f64,
}

/// One of the best designs.
#[derive(Serialize)]
struct TopDoc {
    /// The design's value on each axis the device has, by the axis's name.
    #[serde(flatten)]
    values: serde_json::Map<String, Value>,
    objective: f64,
    zeta: Vec<Option<f64>>,
    freq: Vec<Option<f64>>,
    verified: bool,
    index: u64,
}

/// The document of `sweep --json`.
pub fn report_doc(job: &SweepJob, report: &SweepReport) -> SweepDoc {
    let names = axis_names(job.grid.device);
    let slots = used_slots(job.grid.device);
    let top = report
        .top
        .iter()
        .map(|t| TopDoc {
            values: [1, 2, 3, 4, 0]
                .iter()
                .filter(|s| slots.contains(s))
                .map(|&s| (names[s].to_string(), Value::from(t.values[s])))
                .collect(),
            objective: t.objective,
            zeta: t.zeta.iter().map(|&z| number_or_null(z)).collect(),
            freq: t.freq.iter().map(|&f| number_or_null(f)).collect(),
            verified: t.verified,
            index: t.index,
        })
        .collect();
    let axis_max = slots
        .iter()
        .map(|&s| {
            let pairs: Vec<Value> = report.axis_max[s]
                .iter()
                .map(|&(v, m)| {
                    Value::from(vec![Value::from(v), Value::from(number_or_null(Some(m)))])
                })
                .collect();
            (names[s].to_string(), Value::Array(pairs))
        })
        .collect();
    SweepDoc {
        backend: report.info.backend,
        adapter: report.info.adapter.clone(),
        precision: report.info.precision.name(),
        device: job.grid.device,
        dashpot: job.grid.dashpot(0).map(|d| DashpotDoc {
            position: d.position,
            viscous_coef: d.coef,
        }),
        support_stiffness: job.grid.support(0),
        modes: job.modes,
        points: report.points,
        seconds: report.seconds,
        points_per_s: report.points as f64 / report.seconds.max(1e-12),
        failed_points: report.failed,
        top,
        axis_max,
        warnings: warnings(report),
    }
}

/// What the reader of a sweep should know: many failed points (the rule of `run`'s summary),
/// a best design the f64 root finder did not verify.
fn warnings(report: &SweepReport) -> Vec<String> {
    let mut out: Vec<String> = crate::export::spec::SweepSummary {
        points: report.points,
        evaluations: report.points,
        failed: report.failed,
    }
    .warning()
    .into_iter()
    .collect();
    let unverified = report.top.iter().filter(|t| !t.verified).count();
    if unverified > 0 {
        out.push(format!(
            "{unverified} of the {} best designs were not verified by the f64 root finder: their values are the point solver's",
            report.top.len()
        ));
    }
    out
}

fn write_table(out: &mut dyn Write, job: &SweepJob, report: &SweepReport) -> std::io::Result<()> {
    writeln!(
        out,
        "sweep: {} points, {} cable modes, on {} ({}{}): {:.3} s, {:.3e} points/s, {} failed",
        report.points,
        job.modes,
        report.info.backend,
        report.info.precision.name(),
        report
            .info
            .adapter
            .as_ref()
            .map(|a| format!(", {a}"))
            .unwrap_or_default(),
        report.seconds,
        report.points as f64 / report.seconds.max(1e-12),
        report.failed
    )?;
    if let Some(d) = job.grid.dashpot(0) {
        writeln!(
            out,
            "beside a viscous damper at r = {} (ξ_v = {}) on every cable",
            d.position, d.coef
        )?;
    }
    if let Some(k) = job.grid.support(0) {
        writeln!(out, "the damper on a support k̄_s = k·L/T = {k} in series")?;
    }
    writeln!(
        out,
        "best designs (re-solved and verified with the f64 root finder):"
    )?;
    let names = axis_names(job.grid.device);
    let slots: Vec<usize> = [1, 2, 3, 4, 0]
        .into_iter()
        .filter(|s| used_slots(job.grid.device).contains(s))
        .collect();
    let mut headers: Vec<String> = vec!["rank".into()];
    headers.extend(slots.iter().map(|&s| names[s].to_string()));
    headers.push("objective".into());
    headers.extend((0..=job.modes).map(|k| format!("zeta_{k} %")));
    headers.push("verified".into());
    let mut table = Table::new(headers);
    for (rank, t) in report.top.iter().enumerate() {
        let mut row = vec![(rank + 1).to_string()];
        row.extend(slots.iter().map(|&s| format!("{:.5}", t.values[s])));
        row.push(format!("{:.6}", t.objective));
        row.extend(
            t.zeta
                .iter()
                .map(|z| fixed(z.map(|v| clean(v, 1.0) * 100.0), 3)),
        );
        row.push(if t.verified { "yes" } else { "NO" }.into());
        table.push(row);
    }
    table.write(out)?;
    writeln!(
        out,
        "best objective along each axis (the design curves; all values with --json):"
    )?;
    for &s in &slots {
        if job.grid.values(s).len() < 2 {
            continue;
        }
        let (v, m) =
            report.axis_max[s]
                .iter()
                .copied()
                .fold(
                    (f64::NAN, f64::NEG_INFINITY),
                    |a, b| if b.1 > a.1 { b } else { a },
                );
        writeln!(out, "  {:<14} best {:.6} at {}", names[s], m, v)?;
    }
    for w in warnings(report) {
        writeln!(out, "warning: {w}")?;
    }
    Ok(())
}

/// Runs `sweep`.
pub fn run(a: &SweepArgs, given: &Given, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    match a.device {
        ClosedKind::Tmd => given.refuse(
            &["viscous_coef"],
            "a TMD sweep has no ξ_v axis (it belongs to --device viscous)",
        )?,
        ClosedKind::Viscous => given.refuse(
            &["mass_ratio", "freq_ratio", "damping_ratio"],
            "a viscous sweep has no TMD axes (its axis is --viscous-coef)",
        )?,
    }
    let mut grid = grid_from(a);
    if let Some(bending) = a.bending.bending() {
        if a.lambda2 != AxisSpec::Single(0.0) {
            return Err(CliError::Input(
                "--bending-xi: the beam is modelled on the taut cable: give --lambda2 0 (the default) with it".into(),
            ));
        }
        grid = grid.with_bending(vec![Some(bending)]);
    }
    let cables = grid.values(crate::sweep::grid::SLOT_LAMBDA2).len();
    if let Some(d) = a.dashpot {
        if a.bending.bending().is_some() {
            return Err(CliError::Input(
                "--dashpot: a damper beside the device is modelled on the string and the sagging cable, not with --bending-xi".into(),
            ));
        }
        grid = grid.with_dashpots(vec![Some(d); cables]);
    }
    if let Some(k) = a.support_stiffness {
        if a.device != ClosedKind::Viscous {
            return Err(CliError::Input(format!(
                "--support-stiffness {k}: a support carries the viscous damper (--device viscous)"
            )));
        }
        if a.bending.bending().is_some() {
            return Err(CliError::Input(
                "--support-stiffness: a damper on a flexible support is swept on the string and the sagging cable, not with --bending-xi".into(),
            ));
        }
        grid = grid.with_supports(vec![Some(k); cables]);
    }
    let cells: u128 = (0..crate::sweep::AXES)
        .map(|s| grid.values(s).len() as u128)
        .product();
    if cells > MAX_SWEEP_POINTS as u128 {
        return Err(CliError::Input(format!(
            "the grid has {cells} points, more than the {MAX_SWEEP_POINTS} one sweep may have; use fewer values per axis, or sweep the design space in parts"
        )));
    }
    let has_damper = a.device == ClosedKind::Tmd;
    let objective = objective_from(
        a.objective,
        &a.target_modes,
        &a.weights,
        a.modes,
        has_damper,
    )?;
    let points = grid.points();
    if a.field.is_none() {
        given.refuse(
            &["field_max_points"],
            "it bounds the --field file, which is not asked for",
        )?;
    }
    if let Some(path) = &a.field
        && points > a.field_max_points
    {
        return Err(CliError::Input(format!(
            "--field {}: the grid has {points} points, more than --field-max-points {}",
            path.display(),
            a.field_max_points
        )));
    }
    // The field file is checked and staged before the sweep; it is made final only when the
    // sweep succeeded.
    let mut field = a
        .field
        .as_deref()
        .map(Staged::create)
        .transpose()
        .map_err(CliError::output("--field"))?;
    let job = SweepJob::new(grid, Sampling::Grid, points, a.modes, objective, a.top);
    let mut backend = select(a.backend, a.precision, Some(points))?;
    let progress = Progress::new(points, "sweep", a.quiet);
    let report = match field.as_mut() {
        None => run_sweep(&job, backend.as_mut(), None, &progress),
        Some(file) => {
            let writer = file.writer();
            writeln!(writer, "{}", header(job.grid.device, job.modes))
                .map_err(|e| CliError::io("--field: writing", e))?;
            let mut sink = |start: u64, rows: &[FieldPoint]| write_rows(writer, &job, start, rows);
            run_sweep(&job, backend.as_mut(), Some(&mut sink), &progress)
        }
    }
    .map_err(|e| CliError::Other(anyhow::anyhow!("{e}")))?;
    progress.finish();
    if report.points > 0 && report.failed >= report.points {
        return Err(CliError::Input(format!(
            "every one of the {} points failed: the point solver found no mode of any design on this grid (narrow the axes, or try fewer --modes)",
            report.points
        )));
    }
    // With the field on standard output, the report goes to standard error.
    let field_on_stdout = field.as_ref().is_some_and(Staged::is_stdout);
    if let Some(file) = field {
        file.commit().map_err(CliError::output("--field"))?;
    }
    let mut stderr = std::io::stderr();
    let out: &mut dyn Write = if field_on_stdout { &mut stderr } else { out };
    if a.json {
        write_json(out, &report_doc(&job, &report))?;
    } else {
        write_table(out, &job, &report)?;
    }
    Ok(ExitCode::SUCCESS)
}

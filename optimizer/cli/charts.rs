//! `cabledamp charts`: universal design charts on the sweep → refine pipeline.

use super::args::ChartsArgs;
use super::backend::select;
use super::error::CliError;
use super::output::{command_line, write_json};
use super::progress::Progress;
use crate::export::charts::{RunFacts, chart_files};
use crate::model::ClosedKind;
use crate::model::limits::MAX_SWEEP_MODES;
pub use crate::model::limits::{
    MAX_CHART_CELLS, MAX_CHART_LAMBDA2, MAX_CHART_LAMBDA2_VALUE, MAX_CHART_POINTS,
    MAX_SUPPORT_STIFFNESS,
};
use crate::study::chart::{
    ChartObserver, ChartSettings, TmdCell, ViscousOptimum, ViscousPoint, WorkedExample,
    compute_charts, worked_example,
};
use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

/// The range of `--resolution`.
pub const RESOLUTION_RANGE: (f64, f64) = (0.25, 4.0);

struct Bar(Progress);

impl ChartObserver for Bar {
    fn stage(&self, name: &str, total: u64) {
        self.0.restart(total, name);
    }
    fn advance(&self, n: u64) {
        self.0.advance(n);
    }
}

fn check(a: &ChartsArgs, lambda2: &[f64]) -> Result<(), CliError> {
    let bad = |m: String| Err(CliError::Input(m));
    if a.modes.is_empty() {
        return bad("--modes: at least one mode".into());
    }
    for (i, &m) in a.modes.iter().enumerate() {
        if m == 0 || m > MAX_SWEEP_MODES {
            return bad(format!(
                "--modes: mode {m} is not a cable mode from 1 to {MAX_SWEEP_MODES}"
            ));
        }
        if a.modes[..i].contains(&m) {
            return bad(format!("--modes: mode {m} is listed twice"));
        }
    }
    if lambda2.is_empty() || lambda2.len() > MAX_CHART_LAMBDA2 {
        return bad(format!(
            "--lambda2: {} values; give 1 to {MAX_CHART_LAMBDA2}",
            lambda2.len()
        ));
    }
    for (i, &l) in lambda2.iter().enumerate() {
        if !(0.0..=MAX_CHART_LAMBDA2_VALUE).contains(&l) {
            return bad(format!(
                "--lambda2: {l} is not a λ² from 0 to {MAX_CHART_LAMBDA2_VALUE}"
            ));
        }
        if lambda2[..i].contains(&l) {
            return bad(format!("--lambda2: {l} is listed twice"));
        }
    }
    if a.bending.bending().is_some() && lambda2.iter().any(|&l| l != 0.0) {
        return bad(format!(
            "--lambda2: a tensioned beam (--bending-xi) is charted at λ² = 0 only (not {lambda2:?})"
        ));
    }
    if let Some(k) = a.support_stiffness {
        if !(k.is_finite() && k > 0.0) {
            return bad(format!(
                "--support-stiffness: {k} is not a stiffness k·L/T above 0"
            ));
        }
        if k > MAX_SUPPORT_STIFFNESS {
            return bad(format!(
                "--support-stiffness: {k:e} is above {MAX_SUPPORT_STIFFNESS:e}, a rigid support to the charts' precision (leave the flag out)"
            ));
        }
        if !a.device.contains(&ClosedKind::Viscous) {
            return bad(
                "--support-stiffness: it applies to the viscous curves; chart them (--device viscous)"
                    .into(),
            );
        }
        if a.bending.bending().is_some() {
            return bad(
                "--support-stiffness: a damper on a flexible support is charted on a string, not with --bending-xi"
                    .into(),
            );
        }
    }
    let (lo, hi) = RESOLUTION_RANGE;
    if !(lo..=hi).contains(&a.resolution) {
        return bad(format!(
            "--resolution: {} is outside {lo} to {hi}",
            a.resolution
        ));
    }
    Ok(())
}

/// Runs `charts`.
pub fn run(
    a: &ChartsArgs,
    given: &super::Given,
    out: &mut dyn Write,
) -> Result<ExitCode, CliError> {
    // A tensioned beam is charted at λ² = 0 alone, unless --lambda2 says otherwise (refused).
    let lambda2 = if a.bending.bending().is_some() && !given.has("lambda2") {
        vec![0.0]
    } else {
        a.lambda2.clone()
    };
    check(a, &lambda2)?;
    let mut lambda2 = lambda2;
    lambda2.sort_by(f64::total_cmp);
    let mut settings = ChartSettings::new(a.modes.clone(), lambda2, a.resolution);
    if let Some(b) = a.bending.bending() {
        // A beam is taut: no λ² to chart the viscous optimum against.
        settings.bending = Some(b);
        settings.optimum_lambda2.clear();
    }
    let devices: Vec<ClosedKind> = ClosedKind::ALL
        .into_iter()
        .filter(|k| a.device.contains(k))
        .collect();
    if devices.contains(&ClosedKind::Tmd)
        && (settings.tmd_cells() > MAX_CHART_CELLS || settings.tmd_points() > MAX_CHART_POINTS)
    {
        return Err(CliError::Input(format!(
            "--resolution: {} makes {} TMD cells and {} sweep points, more than one run charts ({MAX_CHART_CELLS} cells, {MAX_CHART_POINTS} points); lower --resolution or chart fewer modes or λ²",
            a.resolution,
            settings.tmd_cells(),
            settings.tmd_points()
        )));
    }
    let staged = super::output::staged_out(Some(&a.out))?.expect("--out is required");
    settings.support = a.support_stiffness;
    let mut backend = select(a.backend, None, Some(settings.tmd_points()))?;
    let info = backend.info();
    let started = Instant::now();
    let bar = Bar(Progress::new(1, "charts", a.quiet));
    let charts = compute_charts(&settings, &devices, backend.as_mut(), &bar)
        .map_err(|e| CliError::Other(anyhow::anyhow!("charts: {e}")))?;
    bar.0.restart(1, "worked example");
    let example = if devices.contains(&ClosedKind::Tmd) && settings.bending.is_none() {
        worked_example(&charts.tmd, backend.as_mut())
            .map_err(|e| CliError::Other(anyhow::anyhow!("worked example: {e}")))?
    } else {
        None
    };
    bar.0.finish();
    let seconds = started.elapsed().as_secs_f64();
    let facts = RunFacts {
        backend: super::backend::describe(&info),
        seconds,
    };
    let files = chart_files(&charts, &settings, example.as_ref(), &facts)
        .map_err(|e| CliError::Other(anyhow::anyhow!("charts: {e}")))?;
    staged
        .write(&files, &command_line())
        .map_err(CliError::output("--out"))?;
    if a.json {
        write_json(
            out,
            &ChartsReport {
                tmd: &charts.tmd,
                viscous: &charts.viscous,
                viscous_optima: &charts.viscous_optima,
                example: example.as_ref(),
                seconds,
                points: charts.points,
                refined: charts.refined,
                sweep_seconds: charts.sweep_seconds,
                refine_seconds: charts.refine_seconds,
                backend: &facts.backend,
            },
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    writeln!(
        out,
        "charts: {} TMD cells ({} modes × {} λ² × {} μ × {} r1), {} viscous curve points, {} optima",
        charts.tmd.len(),
        settings.modes.len(),
        settings.lambda2.len(),
        settings.mass_ratios.len(),
        settings.positions.len(),
        charts.viscous.len(),
        charts.viscous_optima.len()
    )?;
    writeln!(
        out,
        "sweep: {} points on {} in {:.2} s; refine: {} designs in {:.2} s; {:.2} s in all",
        charts.points,
        facts.backend,
        charts.sweep_seconds,
        charts.refined,
        charts.refine_seconds,
        seconds
    )?;
    let unverified = charts.tmd.iter().filter(|c| !c.verified).count()
        + charts.viscous_optima.iter().filter(|o| !o.verified).count();
    writeln!(
        out,
        "verified: {} of {} optima",
        charts.refined as usize - unverified,
        charts.refined
    )?;
    if let Some(e) = &example {
        writeln!(
            out,
            "worked example (93 m cable, λ² = {:.4}, r1 = {}): chart μ = {} for ζ ≥ {:.1} × {:.4} %; run gives ζ = {:.4} % (chart {:.4} %)",
            e.lambda2,
            e.position,
            e.mass_ratio,
            e.margin_factor,
            100.0 * e.zeta_required,
            100.0 * e.run_zeta,
            100.0 * e.chart_zeta
        )?;
    }
    writeln!(
        out,
        "wrote {} files into {}",
        files.len() + 1,
        a.out.display()
    )?;
    Ok(ExitCode::SUCCESS)
}

/// `charts --json`: the charts' cells and curves, the worked example and the run's figures.
#[derive(serde::Serialize)]
struct ChartsReport<'a> {
    /// The TMD chart cells.
    tmd: &'a [TmdCell],
    /// The viscous damper's curve points.
    viscous: &'a [ViscousPoint],
    /// The viscous damper's optima.
    viscous_optima: &'a [ViscousOptimum],
    /// The worked example, where it was computed.
    example: Option<&'a WorkedExample>,
    /// Wall-clock seconds in all.
    seconds: f64,
    /// Points swept.
    points: u64,
    /// Cells refined.
    refined: u64,
    /// Seconds of the sweep.
    sweep_seconds: f64,
    /// Seconds of the refinement.
    refine_seconds: f64,
    /// The backend, in words.
    backend: &'a str,
}

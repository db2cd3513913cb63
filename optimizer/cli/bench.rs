//! `cabledamp bench`: points per second of each backend on the same seeded random designs.

use super::args::{BenchArgs, BenchBackend, BenchModel};
use super::error::CliError;
use super::output::{Table, write_json};
use crate::sweep::gpu::GpuBackend;
use crate::sweep::{
    AxisSpec, CpuBackend, Grid, Objective, Precision, Sampling, Silent, SweepBackend, SweepDevice,
    SweepJob, SweepReport, run_sweep,
};
use serde_json::json;
use std::io::Write;
use std::process::ExitCode;

/// Values per slot of the tables random designs are drawn from.
const TABLE: usize = 1024;

/// The benchmark's design space: the practical TMD range (position 0.02–0.5, μ 0.005–0.1,
/// ν 0.8–1.2, η 0.01–1 logarithmic), taut or with λ² drawn from 0.1–10.
pub fn bench_job(model: BenchModel, points: u64, modes: usize, seed: u32) -> SweepJob {
    let lambda2 = match model {
        BenchModel::Taut => AxisSpec::Single(0.0),
        BenchModel::Sag => AxisSpec::Log {
            from: 0.1,
            to: 10.0,
            count: 64,
        },
    };
    let grid = Grid::new(
        SweepDevice::Tmd,
        [
            lambda2,
            AxisSpec::Linear {
                from: 0.02,
                to: 0.5,
                count: TABLE,
            },
            AxisSpec::Linear {
                from: 0.005,
                to: 0.1,
                count: TABLE,
            },
            AxisSpec::Linear {
                from: 0.8,
                to: 1.2,
                count: TABLE,
            },
            AxisSpec::Log {
                from: 0.01,
                to: 1.0,
                count: TABLE,
            },
        ],
    );
    SweepJob::new(
        grid,
        Sampling::Random { seed },
        points,
        modes,
        Objective::MinDamping { modes: vec![0, 1] },
        16,
    )
}

/// Runs the job once small (warm-up: compilation, lazy driver work) and once timed.
fn timed(job: &SweepJob, backend: &mut dyn SweepBackend) -> Result<SweepReport, CliError> {
    let warm = SweepJob {
        points: job.points.min(1 << 16),
        ..job.clone()
    };
    let fail = |e: crate::sweep::SweepRunError| CliError::Other(anyhow::anyhow!("{e}"));
    run_sweep(&warm, backend, None, &Silent).map_err(fail)?;
    run_sweep(job, backend, None, &Silent).map_err(fail)
}

/// Runs `bench`.
pub fn run(a: &BenchArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let job = bench_job(a.model, a.points, a.modes, a.seed);
    let mut reports: Vec<SweepReport> = Vec::new();
    for &choice in &a.backend {
        let mut backend: Box<dyn SweepBackend> = match choice {
            BenchBackend::Cpu => Box::new(CpuBackend::new(Precision::F64)),
            BenchBackend::Gpu => Box::new(
                GpuBackend::new(a.precision)
                    .map_err(|e| CliError::Input(format!("--backend gpu: {e}")))?,
            ),
        };
        reports.push(timed(&job, backend.as_mut())?);
    }
    let pps = |r: &SweepReport| r.points as f64 / r.seconds.max(1e-12);
    let find = |name: &str| reports.iter().find(|r| r.info.backend == name);
    let ratio = match (find("gpu"), find("cpu")) {
        (Some(g), Some(c)) => Some(pps(g) / pps(c)),
        _ => None,
    };
    // The backends must have found the same best designs (up to f32 ties).
    let agree = match (find("gpu"), find("cpu")) {
        (Some(g), Some(c)) => {
            let kth = c.top.last().map_or(f64::NEG_INFINITY, |t| t.objective);
            Some(g.top.iter().all(|t| {
                c.top.iter().any(|u| u.index == t.index) || (t.objective - kth).abs() < 2e-5
            }))
        }
        _ => None,
    };
    let model = match a.model {
        BenchModel::Taut => "taut",
        BenchModel::Sag => "sag",
    };
    if a.json {
        let results: Vec<_> = reports
            .iter()
            .map(|r| {
                json!({
                    "backend": r.info.backend,
                    "adapter": r.info.adapter,
                    "precision": r.info.precision.name(),
                    "seconds": r.seconds,
                    "points_per_s": pps(r),
                    "failed_points": r.failed,
                })
            })
            .collect();
        write_json(
            out,
            &json!({
                "points": a.points,
                "modes": a.modes,
                "model": model,
                "results": results,
                "gpu_over_cpu": ratio,
                "top_agree": agree,
            }),
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    writeln!(
        out,
        "bench: {} random designs ({model} cable, {} modes + damper mode, seed {}), after a warm-up",
        a.points, a.modes, a.seed
    )?;
    let mut table = Table::new([
        "backend",
        "adapter",
        "precision",
        "seconds",
        "points/s",
        "failed",
    ])
    .left_aligned(3);
    for r in &reports {
        table.push([
            r.info.backend.to_string(),
            r.info
                .adapter
                .clone()
                .unwrap_or_else(|| format!("{} threads", rayon::current_num_threads())),
            r.info.precision.name().to_string(),
            format!("{:.3}", r.seconds),
            format!("{:.3e}", pps(r)),
            r.failed.to_string(),
        ]);
    }
    table.write(out)?;
    if let Some(x) = ratio {
        writeln!(out, "gpu/cpu: {x:.2}")?;
    }
    if let Some(same) = agree {
        writeln!(
            out,
            "best designs agree: {}",
            if same { "yes" } else { "NO" }
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

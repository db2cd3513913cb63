//! `cabledamp bench`: points per second of each backend on the same seeded random designs.

use super::args::{BenchArgs, BenchBackend, BenchModel};
use super::error::CliError;
use super::output::{Table, write_json};
use crate::model::{ClosedKind, Dashpot, Ends, Objective};
use crate::sweep::gpu::GpuBackend;
use crate::sweep::grid::SLOT_LAMBDA2;
use crate::sweep::{
    AxisSpec, CpuBackend, Grid, Precision, Sampling, Silent, SweepBackend, SweepJob, SweepReport,
    run_sweep,
};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::process::ExitCode;

/// Values per slot of the tables random designs are drawn from.
const TABLE: usize = 1024;

/// The beam of `--model beam` without --bending-xi: a short stay's ξ, clamped.
pub const DEFAULT_BEAM: (f64, Ends) = (100.0, Ends::Clamped);

/// Cables of the first slot that carry the dashpots of `--devices 2` (each its own).
pub const DASHPOT_CABLES: usize = 64;

/// The benchmark's design space: the practical TMD range (position 0.02–0.5, μ 0.005–0.1,
/// ν 0.8–1.2, η 0.01–1 logarithmic), taut or with λ² drawn from 0.1–10. With `dashpots`
/// (`--devices 2`), a dashpot near the anchorage beside the TMD: each of
/// [`DASHPOT_CABLES`] cables of the first slot has its own (0.01–0.04 L, ξ 0.1–10
/// logarithmic, drawn from the seed), and the TMDs are the same draws as without.
pub fn bench_job(
    model: BenchModel,
    bending: Option<(f64, Ends)>,
    points: u64,
    modes: usize,
    seed: u32,
    dashpots: bool,
) -> SweepJob {
    let lambda2 = match model {
        BenchModel::Taut | BenchModel::Beam => AxisSpec::Single(0.0),
        BenchModel::Sag => AxisSpec::Log {
            from: 0.1,
            to: 10.0,
            count: 64,
        },
    };
    let grid = Grid::new(
        ClosedKind::Tmd,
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
    let grid = match model {
        BenchModel::Beam => grid.with_bending(vec![Some(bending.unwrap_or(DEFAULT_BEAM))]),
        _ => grid,
    };
    let grid = if dashpots {
        let cables = match model {
            BenchModel::Sag => grid.values(SLOT_LAMBDA2).to_vec(),
            _ => vec![0.0; DASHPOT_CABLES],
        };
        let log = |u: f64, lo: f64, hi: f64| lo * (hi / lo).powf(u);
        let dashpots = (0..cables.len() as u64)
            .map(|i| {
                Some(Dashpot {
                    position: 0.01 + 0.03 * draw(seed, i, 0),
                    coef: log(draw(seed, i, 1), 0.1, 10.0),
                })
            })
            .collect();
        grid.with_slot_values(SLOT_LAMBDA2, cables)
            .with_dashpots(dashpots)
    } else {
        grid
    };
    SweepJob::new(
        grid,
        Sampling::Random { seed },
        points,
        modes,
        Objective::max_min(vec![0, 1]),
        16,
    )
}

/// A seeded uniform draw in [0, 1) for point `i`, coordinate `k` (splitmix64).
fn draw(seed: u32, i: u64, k: u64) -> f64 {
    let mut z = (u64::from(seed) << 32 ^ i.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ k)
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) as f64 / 2f64.powi(64)
}

/// The warm-up: the job once small (compilation, lazy driver work).
fn warm_up(job: &SweepJob, backend: &mut dyn SweepBackend) -> Result<(), CliError> {
    let warm = SweepJob {
        points: job.points.min(1 << 16),
        ..job.clone()
    };
    run_sweep(&warm, backend, None, &Silent).map_err(fail)?;
    Ok(())
}

fn fail(e: crate::sweep::SweepRunError) -> CliError {
    CliError::Other(anyhow::anyhow!("{e}"))
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// What `bench` measured (`--json` prints it as it is).
#[derive(Serialize)]
struct BenchReport {
    points: u64,
    modes: usize,
    model: &'static str,
    devices: u32,
    bending: Option<BendingReport>,
    rounds: u32,
    results: Vec<BackendReport>,
    gpu_over_cpu: Option<f64>,
    top_agree: Option<bool>,
    warnings: Vec<String>,
}

/// The tensioned beam's ξ and ends.
#[derive(Serialize)]
struct BendingReport {
    xi: f64,
    ends: &'static str,
}

/// One backend's figures: its median round.
#[derive(Serialize)]
struct BackendReport {
    backend: &'static str,
    adapter: Option<String>,
    precision: &'static str,
    seconds: f64,
    points_per_s: f64,
    seconds_by_round: Vec<f64>,
    failed_points: u64,
    /// `over_taut` (a beam over the taut string) or `over_one_device` (a pair over the TMD
    /// alone): the median of the rounds' points/s ratios, null without the comparison.
    #[serde(flatten)]
    over: BTreeMap<&'static str, Option<f64>>,
}

/// Runs `bench`: times the backends, then renders the figures as JSON or as a table.
pub fn run(a: &BenchArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let report = measure(a)?;
    if a.json {
        write_json(out, &report)?;
    } else {
        write_text(out, a, &report)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The figures of `bench`: the same random designs on every backend, alternating rounds, each
/// backend's median and the rounds' median ratios.
fn measure(a: &BenchArgs) -> Result<BenchReport, CliError> {
    if a.bending.bending().is_some() && a.model != BenchModel::Beam {
        return Err(CliError::Input(format!(
            "--bending-xi: only with --model beam (not {})",
            a.model.name()
        )));
    }
    let two = a.devices == 2;
    if two && a.model == BenchModel::Beam {
        return Err(CliError::Input(
            "--devices 2: the string or the sagging cable (not --model beam: the pair's closed form has no bending)".into(),
        ));
    }
    let job = bench_job(a.model, a.bending.bending(), a.points, a.modes, a.seed, two);
    // A beam is timed beside the taut string, two devices beside one, on the same designs.
    let taut = if two {
        Some(bench_job(a.model, None, a.points, a.modes, a.seed, false))
    } else {
        (a.model == BenchModel::Beam)
            .then(|| bench_job(BenchModel::Taut, None, a.points, a.modes, a.seed, false))
    };
    let over_key = if two { "over_one_device" } else { "over_taut" };
    let mut backends: Vec<Box<dyn SweepBackend>> = Vec::new();
    for &choice in &a.backend {
        let mut backend: Box<dyn SweepBackend> = match choice {
            BenchBackend::Cpu => Box::new(CpuBackend::new(Precision::F64)),
            BenchBackend::Gpu => Box::new(
                GpuBackend::new(a.precision)
                    .map_err(|e| CliError::Input(format!("--backend gpu: {e}")))?,
            ),
        };
        warm_up(&job, backend.as_mut())?;
        if let Some(taut) = &taut {
            warm_up(taut, backend.as_mut())?;
        }
        backends.push(backend);
    }
    // Rounds alternate the backends, so that a machine whose speed drifts (a shared host)
    // slows both alike; each backend's figure is its median round.
    let mut rounds: Vec<Vec<SweepReport>> = Vec::new();
    let mut taut_rounds: Vec<Vec<SweepReport>> = Vec::new();
    for _ in 0..a.rounds {
        let mut round = Vec::new();
        let mut taut_round = Vec::new();
        for backend in backends.iter_mut() {
            round.push(run_sweep(&job, backend.as_mut(), None, &Silent).map_err(fail)?);
            if let Some(taut) = &taut {
                taut_round.push(run_sweep(taut, backend.as_mut(), None, &Silent).map_err(fail)?);
            }
        }
        rounds.push(round);
        taut_rounds.push(taut_round);
    }
    let per_s = |points: u64, seconds: f64| points as f64 / seconds.max(1e-12);
    let pps = |r: &SweepReport| per_s(r.points, r.seconds);
    let seconds_of = |b: usize| -> Vec<f64> { rounds.iter().map(|r| r[b].seconds).collect() };
    let reports = rounds.last().expect("at least one round");
    let slot = |name: &str| reports.iter().position(|r| r.info.backend == name);
    // The ratio of each round, then their median: a drift between rounds cancels.
    let ratio = match (slot("gpu"), slot("cpu")) {
        (Some(g), Some(c)) => Some(median(
            rounds.iter().map(|r| pps(&r[g]) / pps(&r[c])).collect(),
        )),
        _ => None,
    };
    // The backends must have found the same best designs (up to f32 ties).
    let agree = match (slot("gpu"), slot("cpu")) {
        (Some(g), Some(c)) => {
            let (g, c) = (&reports[g], &reports[c]);
            let kth = c.top.last().map_or(f64::NEG_INFINITY, |t| t.objective);
            Some(g.top.iter().all(|t| {
                c.top.iter().any(|u| u.index == t.index) || (t.objective - kth).abs() < 2e-5
            }))
        }
        _ => None,
    };
    let results = reports
        .iter()
        .enumerate()
        .map(|(b, r)| {
            let seconds = median(seconds_of(b));
            // The beam's (the pair's) points/s over the taut string's (the TMD alone's).
            let over = taut.as_ref().map(|_| {
                median(
                    rounds
                        .iter()
                        .zip(&taut_rounds)
                        .map(|(r, t)| pps(&r[b]) / pps(&t[b]))
                        .collect(),
                )
            });
            BackendReport {
                backend: r.info.backend,
                adapter: r.info.adapter.clone(),
                precision: r.info.precision.name(),
                seconds,
                points_per_s: per_s(r.points, seconds),
                seconds_by_round: seconds_of(b),
                failed_points: r.failed,
                over: BTreeMap::from([(over_key, over)]),
            }
        })
        .collect();
    Ok(BenchReport {
        points: a.points,
        modes: a.modes,
        model: a.model.name(),
        devices: a.devices,
        bending: job.grid.bending(0).map(|(xi, ends)| BendingReport {
            xi,
            ends: ends.name(),
        }),
        rounds: a.rounds,
        results,
        gpu_over_cpu: ratio,
        top_agree: agree,
        warnings: bench_warnings(agree),
    })
}

/// The figures as a table.
fn write_text(out: &mut dyn Write, a: &BenchArgs, r: &BenchReport) -> std::io::Result<()> {
    let beam = r.bending.as_ref().map_or(String::new(), |b| {
        format!(
            " ξ = {}, {} ends, timed beside the taut string",
            b.xi, b.ends
        )
    });
    let two = a.devices == 2;
    let pair = if two {
        format!(
            ", a TMD beside a dashpot near the anchorage ({DASHPOT_CABLES} dashpots at 0.01–0.04 L, ξ 0.1–10), timed beside the TMD alone"
        )
    } else {
        String::new()
    };
    writeln!(
        out,
        "bench: {} random designs ({} cable{beam}{pair}, {} modes + damper mode, seed {}), \
         after a warm-up; median of {} alternating rounds",
        a.points, r.model, a.modes, a.seed, a.rounds
    )?;
    let over_column = if two { "over one device" } else { "over taut" };
    let mut table = Table::new([
        "backend",
        "adapter",
        "precision",
        "seconds",
        "points/s",
        "failed",
        over_column,
    ])
    .left_aligned(3);
    for b in &r.results {
        let over = b.over.values().next().copied().flatten();
        table.push([
            b.backend.to_string(),
            b.adapter
                .clone()
                .unwrap_or_else(|| format!("{} threads", rayon::current_num_threads())),
            b.precision.to_string(),
            format!("{:.3}", b.seconds),
            format!("{:.3e}", b.points_per_s),
            b.failed_points.to_string(),
            over.map_or("—".into(), |x| format!("{:.0} %", 100.0 * x)),
        ]);
    }
    table.write(out)?;
    if let Some(x) = r.gpu_over_cpu {
        writeln!(out, "gpu/cpu: {x:.2} (median of the rounds' ratios)")?;
    }
    if let Some(same) = r.top_agree {
        writeln!(
            out,
            "best designs agree: {}",
            if same { "yes" } else { "NO" }
        )?;
    }
    Ok(())
}

/// What the reader of a benchmark should know: backends whose best designs disagree (their
/// speed compares different work).
fn bench_warnings(agree: Option<bool>) -> Vec<String> {
    match agree {
        Some(false) => vec![
            "the backends' best designs disagree: their points per second compare different results".to_string(),
        ],
        _ => Vec::new(),
    }
}

//! `cabledamp bench`: points per second of each backend on the same seeded random designs.

use super::args::{BenchArgs, BenchBackend, BenchModel};
use super::error::CliError;
use super::output::{Table, write_json};
use crate::model::{DeviceKind, Ends, Objective};
use crate::sweep::gpu::GpuBackend;
use crate::sweep::{
    AxisSpec, CpuBackend, Grid, Precision, Sampling, Silent, SweepBackend, SweepJob, SweepReport,
    run_sweep,
};
use serde_json::json;
use std::io::Write;
use std::process::ExitCode;

/// Values per slot of the tables random designs are drawn from.
const TABLE: usize = 1024;

/// The beam of `--model beam` without --bending-xi: a short stay's ξ, clamped.
pub const DEFAULT_BEAM: (f64, Ends) = (100.0, Ends::Clamped);

/// The benchmark's design space: the practical TMD range (position 0.02–0.5, μ 0.005–0.1,
/// ν 0.8–1.2, η 0.01–1 logarithmic), taut or with λ² drawn from 0.1–10.
pub fn bench_job(
    model: BenchModel,
    bending: Option<(f64, Ends)>,
    points: u64,
    modes: usize,
    seed: u32,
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
        DeviceKind::Tmd,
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
    SweepJob::new(
        grid,
        Sampling::Random { seed },
        points,
        modes,
        Objective::max_min(vec![0, 1]),
        16,
    )
}

/// Points of `--devices 2` (each a screened solve of the layout's characteristic function).
pub const TWO_DEVICE_POINTS: u64 = 20_000;

/// A seeded uniform draw in [0, 1) for point `i`, coordinate `k` (splitmix64).
fn draw(seed: u32, i: u64, k: u64) -> f64 {
    let mut z = (u64::from(seed) << 32 ^ i.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ k)
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) as f64 / 2f64.powi(64)
}

/// `--devices 2`: seeded random pairs — a TMD at 0.05–0.5 (μ 0.005–0.1, ν 0.8–1.2, η 0.01–1
/// logarithmic) and a dashpot at 0.01–0.04 (ξ 0.1–10 logarithmic) on the taut cable — each
/// solved by the several-device sweep's screen on the CPU. (seconds, failed points).
fn two_devices(points: u64, modes: usize, seed: u32) -> (f64, u64) {
    use crate::model::layout::Layout;
    use crate::model::network::Network;
    use rayon::prelude::*;
    let log = |u: f64, lo: f64, hi: f64| lo * (hi / lo).powf(u);
    let start = std::time::Instant::now();
    let failed = (0..points)
        .into_par_iter()
        .filter(|&i| {
            let d = |k| draw(seed, i, k);
            let tmd = Network::tmd(0.005 + 0.095 * d(1), 0.8 + 0.4 * d(2), log(d(3), 0.01, 1.0));
            let dashpot = Network::Dashpot(log(d(5), 0.1, 10.0));
            let layout = Layout::new(
                0.0,
                0.0,
                vec![(0.05 + 0.45 * d(0), tmd), (0.01 + 0.03 * d(4), dashpot)],
            );
            layout.map_or(true, |l| {
                let spectrum = crate::roots::screen_modes(&l, modes);
                (1..=modes).any(|n| spectrum.cable(n).and_then(|m| m.s).is_none())
            })
        })
        .count() as u64;
    (start.elapsed().as_secs_f64(), failed)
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

/// Runs `bench`.
pub fn run(a: &BenchArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    if a.bending.bending().is_some() && a.model != BenchModel::Beam {
        return Err(CliError::Input(format!(
            "--bending-xi: only with --model beam (not {})",
            a.model.name()
        )));
    }
    if a.devices == 2 {
        return run_two_devices(a, out);
    }
    let job = bench_job(a.model, a.bending.bending(), a.points, a.modes, a.seed);
    // A beam is timed beside the taut string, on the same designs.
    let taut = (a.model == BenchModel::Beam)
        .then(|| bench_job(BenchModel::Taut, None, a.points, a.modes, a.seed));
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
    // Each backend's figure: its median round.
    let seconds: Vec<f64> = (0..reports.len()).map(|b| median(seconds_of(b))).collect();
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
    let model = a.model.name();
    // Per backend, the beam's points/s over the taut string's: the median of the rounds'.
    let over_taut: Vec<Option<f64>> = (0..reports.len())
        .map(|b| {
            taut.as_ref().map(|_| {
                median(
                    rounds
                        .iter()
                        .zip(&taut_rounds)
                        .map(|(r, t)| pps(&r[b]) / pps(&t[b]))
                        .collect(),
                )
            })
        })
        .collect();
    let bending = job.grid.bending(0);
    if a.json {
        let results: Vec<_> = reports
            .iter()
            .enumerate()
            .map(|(b, r)| {
                json!({
                    "backend": r.info.backend,
                    "adapter": r.info.adapter,
                    "precision": r.info.precision.name(),
                    "seconds": seconds[b],
                    "points_per_s": per_s(r.points, seconds[b]),
                    "seconds_by_round": seconds_of(b),
                    "failed_points": r.failed,
                    "over_taut": over_taut[b],
                })
            })
            .collect();
        write_json(
            out,
            &json!({
                "points": a.points,
                "modes": a.modes,
                "model": model,
                "bending": bending.map(|(xi, ends)| json!({ "xi": xi, "ends": ends.name() })),
                "rounds": a.rounds,
                "results": results,
                "gpu_over_cpu": ratio,
                "top_agree": agree,
            }),
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    let beam = bending.map_or(String::new(), |(xi, ends)| {
        format!(
            " ξ = {xi}, {} ends, timed beside the taut string",
            ends.name()
        )
    });
    writeln!(
        out,
        "bench: {} random designs ({model} cable{beam}, {} modes + damper mode, seed {}), after a \
         warm-up; median of {} alternating rounds",
        a.points, a.modes, a.seed, a.rounds
    )?;
    let mut table = Table::new([
        "backend",
        "adapter",
        "precision",
        "seconds",
        "points/s",
        "failed",
        "over taut",
    ])
    .left_aligned(3);
    for (b, r) in reports.iter().enumerate() {
        table.push([
            r.info.backend.to_string(),
            r.info
                .adapter
                .clone()
                .unwrap_or_else(|| format!("{} threads", rayon::current_num_threads())),
            r.info.precision.name().to_string(),
            format!("{:.3}", seconds[b]),
            format!("{:.3e}", per_s(r.points, seconds[b])),
            r.failed.to_string(),
            over_taut[b].map_or("—".into(), |x| format!("{:.0} %", 100.0 * x)),
        ]);
    }
    table.write(out)?;
    if let Some(x) = ratio {
        writeln!(out, "gpu/cpu: {x:.2} (median of the rounds' ratios)")?;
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

/// `bench --devices 2`: the two-device screen against the one-device CPU sweep, alternating
/// rounds, medians (the GPU kernels evaluate one device).
fn run_two_devices(a: &BenchArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    if a.model != BenchModel::Taut {
        return Err(CliError::Input(format!(
            "--devices 2: the taut cable only (not --model {})",
            a.model.name()
        )));
    }
    if a.backend.contains(&BenchBackend::Gpu) {
        eprintln!(
            "cabledamp: bench --devices 2: the CPU only ({})",
            super::run::NO_GPU_LAYOUT
        );
    }
    let job = bench_job(BenchModel::Taut, None, a.points, a.modes, a.seed);
    let mut cpu = CpuBackend::new(Precision::F64);
    warm_up(&job, &mut cpu)?;
    let pairs = a.points.min(TWO_DEVICE_POINTS);
    two_devices(pairs.min(64), a.modes, a.seed);
    let (mut one, mut two, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    let mut failed = 0;
    for _ in 0..a.rounds {
        let r = run_sweep(&job, &mut cpu, None, &Silent).map_err(fail)?;
        let one_rate = r.points as f64 / r.seconds.max(1e-12);
        let (seconds, f) = two_devices(pairs, a.modes, a.seed);
        let two_rate = pairs as f64 / seconds.max(1e-12);
        failed = f;
        one.push(one_rate);
        two.push(two_rate);
        ratios.push(two_rate / one_rate);
    }
    let (one, two, ratio) = (median(one), median(two), median(ratios));
    if a.json {
        write_json(
            out,
            &json!({
                "devices": 2,
                "modes": a.modes,
                "rounds": a.rounds,
                "one_device": { "backend": "cpu", "points": a.points, "points_per_s": one },
                "two_devices": { "backend": "cpu", "points": pairs, "points_per_s": two, "failed_points": failed },
                "two_over_one": ratio,
            }),
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    writeln!(
        out,
        "bench --devices 2: {} random one-device designs (the sweep kernel) against {pairs} random TMD + anchorage-dashpot pairs (the several-device screen), taut, {} modes, seed {}; median of {} alternating rounds, CPU ({} threads)",
        a.points,
        a.modes,
        a.seed,
        a.rounds,
        rayon::current_num_threads()
    )?;
    let mut table = Table::new(["devices", "points", "points/s", "failed"]);
    table.push([
        "1".into(),
        a.points.to_string(),
        format!("{one:.3e}"),
        "—".into(),
    ]);
    table.push([
        "2".into(),
        pairs.to_string(),
        format!("{two:.3e}"),
        failed.to_string(),
    ]);
    table.write(out)?;
    writeln!(
        out,
        "two devices / one device: {:.3} % (median of the rounds' ratios)",
        100.0 * ratio
    )?;
    Ok(ExitCode::SUCCESS)
}

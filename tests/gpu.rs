//! The GPU backend against the CPU reference. Runs on lavapipe in CI, where a missing adapter
//! is a failure (`CI` or `CABLEDAMP_REQUIRE_GPU` set); elsewhere such tests say SKIPPED.

use cabledamp::model::{ClosedKind, Objective};
use cabledamp::sweep::gpu::{GpuBackend, Schedule};
use cabledamp::sweep::{
    AxisSpec, CpuBackend, FieldPoint, Grid, Precision, Sampling, Silent, SweepBackend, SweepJob,
    SweepReport, run_sweep,
};

/// A GPU backend, or `None` (with a note) where no adapter exists and a GPU is not required.
pub fn gpu(precision: Precision) -> Option<GpuBackend> {
    crate::common::gpu_or_skip(GpuBackend::new(precision))
}

fn field_of(job: &SweepJob, backend: &mut dyn SweepBackend) -> (Vec<FieldPoint>, SweepReport) {
    let mut rows = Vec::new();
    let mut sink = |_: u64, part: &[FieldPoint]| {
        rows.extend_from_slice(part);
        Ok(())
    };
    let report = run_sweep(job, backend, Some(&mut sink), &Silent).unwrap();
    (rows, report)
}

/// Per-point agreement of two fields on every mode both report.
struct Agreement {
    /// Share of points whose ζ agree within 2e-5 on every mode.
    zeta: f64,
    /// Share of points whose modes are the same roots (|S| within 1e-3 relative) and status.
    labels: f64,
    /// 99.9th percentile of the worst per-point |Δζ|.
    p999: f64,
}

fn agreement(a: &[FieldPoint], b: &[FieldPoint], modes: usize) -> Agreement {
    assert_eq!(a.len(), b.len());
    let (mut zeta_ok, mut label_ok) = (0usize, 0usize);
    let mut worst: Vec<f64> = Vec::with_capacity(a.len());
    for (x, y) in a.iter().zip(b) {
        let mut dz: f64 = 0.0;
        let mut same = x.status == y.status;
        for k in 0..=modes {
            let (zx, zy) = (x.zeta[k], y.zeta[k]);
            if zx.is_nan() != zy.is_nan() {
                same = false;
                dz = f64::INFINITY;
                continue;
            }
            if zx.is_nan() {
                continue;
            }
            dz = dz.max((zx - zy).abs());
            if (x.freq[k] - y.freq[k]).abs() > 1e-3 * y.freq[k].abs().max(1.0) {
                same = false;
            }
        }
        zeta_ok += usize::from(dz <= 2e-5);
        label_ok += usize::from(same);
        worst.push(dz);
    }
    worst.sort_by(f64::total_cmp);
    let n = a.len() as f64;
    Agreement {
        zeta: zeta_ok as f64 / n,
        labels: label_ok as f64 / n,
        p999: worst[((a.len() as f64 * 0.999) as usize).min(a.len() - 1)],
    }
}

/// The top-k of two reports agree up to ties: an index only one of them keeps must have an
/// objective within `tol` of the k-th best.
fn assert_same_top(a: &SweepReport, b: &SweepReport, tol: f64) {
    let kth = b.top.last().map_or(f64::NEG_INFINITY, |t| t.objective);
    for t in &a.top {
        if !b.top.iter().any(|u| u.index == t.index) {
            assert!(
                (t.objective - kth).abs() <= tol,
                "top point {} ({}) missing from the reference",
                t.index,
                t.objective
            );
        }
    }
    assert_eq!(a.top.len(), b.top.len());
}

fn assert_same_axis_max(a: &SweepReport, b: &SweepReport, tol: f64) {
    for slot in 0..a.axis_max.len() {
        for (x, y) in a.axis_max[slot].iter().zip(&b.axis_max[slot]) {
            assert_eq!(x.0, y.0);
            assert!(
                (x.1 - y.1).abs() <= tol || (x.1.is_infinite() && y.1.is_infinite()),
                "slot {slot}: {x:?} vs {y:?}"
            );
        }
    }
}

/// ≥ 10⁵ points over taut and sagging cables.
fn parity_grid() -> Grid {
    Grid::new(
        ClosedKind::Tmd,
        [
            AxisSpec::parse("0:5:4").unwrap(),
            AxisSpec::parse("0.02:0.5:15").unwrap(),
            AxisSpec::parse("0.01:0.1:8").unwrap(),
            AxisSpec::parse("0.85:1.15:15").unwrap(),
            AxisSpec::parse("log:0.02:0.8:14").unwrap(),
        ],
    )
}

/// Runs `job` on the CPU in f64 (the reference) and f32 (the calibration) and on `gpu`, and
/// asserts the GPU's f32 field agrees with the reference as closely as f32 allows: ζ within
/// 2e-5 and the same labels on 99.9 % of points, a p99.9 error within 4× the CPU's own f32
/// path, the same top list, design curves and failures. Returns the GPU's field and report.
fn assert_f32_parity(
    name: &str,
    job: &SweepJob,
    gpu: &mut GpuBackend,
) -> (Vec<FieldPoint>, SweepReport) {
    let modes = job.modes;
    let (reference, ref_report) = field_of(job, &mut CpuBackend::new(Precision::F64));
    let (cpu32, _) = field_of(job, &mut CpuBackend::new(Precision::F32));
    let (got, report) = field_of(job, gpu);
    let calibration = agreement(&cpu32, &reference, modes);
    let parity = agreement(&got, &reference, modes);
    eprintln!(
        "{name}: CPU f32 vs f64: ζ {:.5} labels {:.5} p99.9 {:.2e}; GPU f32 vs CPU f64: ζ {:.5} labels {:.5} p99.9 {:.2e}",
        calibration.zeta,
        calibration.labels,
        calibration.p999,
        parity.zeta,
        parity.labels,
        parity.p999
    );
    assert!(
        parity.zeta >= 0.999,
        "{name}: ζ within 2e-5 on {:.4} of points",
        parity.zeta
    );
    assert!(
        parity.labels >= 0.999,
        "{name}: labels agree on {:.4} of points",
        parity.labels
    );
    // The GPU's f32 error is f32's error: no worse than the CPU's own f32 path, within 4×.
    assert!(
        parity.p999 <= 4.0 * calibration.p999 + 1e-6,
        "{name}: {} vs {}",
        parity.p999,
        calibration.p999
    );
    assert_same_top(&report, &ref_report, 2e-5);
    assert_same_axis_max(&report, &ref_report, 2e-5);
    assert_eq!(report.failed, ref_report.failed);
    (got, report)
}

#[test]
fn gpu_f32_matches_cpu_f64_on_taut_and_sagging_cables() {
    let Some(mut gpu32) = gpu(Precision::F32) else {
        return;
    };
    let grid = parity_grid();
    let modes = 5;
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        grid.points(),
        modes,
        Objective::max_min(vec![0, 1]),
        16,
    );
    assert!(job.points >= 100_000);
    let (_, report) = assert_f32_parity("taut and sagging", &job, &mut gpu32);
    assert_eq!(report.info.backend, "gpu");
}

#[test]
fn gpu_tmd_beside_an_anchorage_dashpot_matches_the_cpu() {
    // docs/model.md §9's pair "TMD anywhere + viscous near the anchorage" (and dashpots at both
    // ends): each cable of the first slot carries its own dashpot, taut and sagging; the last
    // none (the one-device kernel in the same job).
    let Some(mut gpu32) = gpu(Precision::F32) else {
        return;
    };
    use cabledamp::model::Dashpot;
    let dashpots = vec![
        Some(Dashpot {
            position: 0.02,
            coef: 1.0,
        }),
        Some(Dashpot {
            position: 0.03,
            coef: 0.4,
        }),
        Some(Dashpot {
            position: 0.05,
            coef: 2.5,
        }),
        None,
    ];
    let grid = Grid::new(
        ClosedKind::Tmd,
        [
            AxisSpec::parse("0:5:4").unwrap(),
            AxisSpec::parse("0.05:0.5:12").unwrap(),
            AxisSpec::parse("0.01:0.1:6").unwrap(),
            AxisSpec::parse("0.85:1.15:12").unwrap(),
            AxisSpec::parse("log:0.02:0.8:10").unwrap(),
        ],
    )
    .with_dashpots(dashpots.clone());
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        grid.points(),
        5,
        Objective::max_min(vec![0, 1, 2, 3]),
        16,
    );
    let (_, report) = assert_f32_parity("TMD + dashpot", &job, &mut gpu32);
    assert_eq!(report.failed, 0);
    let viscous = Grid::new(
        ClosedKind::Viscous,
        [
            AxisSpec::parse("0:5:4").unwrap(),
            AxisSpec::parse("0.9:0.99:40").unwrap(),
            AxisSpec::Single(0.0),
            AxisSpec::Single(0.0),
            AxisSpec::parse("log:0.05:5:60").unwrap(),
        ],
    )
    .with_dashpots(dashpots);
    let job = SweepJob::new(
        viscous.clone(),
        Sampling::Grid,
        viscous.points(),
        4,
        Objective::max_min(vec![1, 2, 3, 4]),
        16,
    );
    assert_f32_parity("two dashpots", &job, &mut gpu32);
}

#[test]
fn gpu_viscous_damper_on_a_flexible_support_matches_the_cpu() {
    // docs/model.md §9's series(c, k_s), each cable of the first slot on its own support (the last
    // rigid), taut and sagging, near the anchorage.
    let Some(mut gpu32) = gpu(Precision::F32) else {
        return;
    };
    let grid = Grid::new(
        ClosedKind::Viscous,
        [
            AxisSpec::parse("0:5:4").unwrap(),
            AxisSpec::parse("0.005:0.1:40").unwrap(),
            AxisSpec::Single(0.0),
            AxisSpec::Single(0.0),
            AxisSpec::parse("log:0.05:20:80").unwrap(),
        ],
    )
    .with_supports(vec![Some(5.0), Some(50.0), Some(1e4), None]);
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        grid.points(),
        5,
        Objective::max_min(vec![1, 2, 3]),
        16,
    );
    let (_, report) = assert_f32_parity("supported viscous", &job, &mut gpu32);
    assert_eq!(report.failed, 0);
}

#[test]
fn gpu_random_points_across_chunks_match_the_cpu() {
    // More points than one GPU chunk on a software adapter (2^20): the chunked reductions.
    let Some(mut gpu32) = gpu(Precision::F32) else {
        return;
    };
    let grid = Grid::new(
        ClosedKind::Tmd,
        [
            AxisSpec::parse("log:0.01:20:16").unwrap(),
            AxisSpec::parse("0.02:0.5:256").unwrap(),
            AxisSpec::parse("0.005:0.1:256").unwrap(),
            AxisSpec::parse("0.8:1.2:256").unwrap(),
            AxisSpec::parse("log:0.01:1:256").unwrap(),
        ],
    );
    let objective = Objective::weighted(&[(0, 0.5), (1, 1.0), (2, 0.25)]);
    let job = SweepJob::new(
        grid,
        Sampling::Random { seed: 11 },
        1_300_000,
        5,
        objective,
        8,
    );
    let gpu = assert_random_parity(&job, &mut gpu32);
    assert_eq!(gpu.points, 1_300_000);
}

#[test]
fn gpu_viscous_sweep_matches_the_cpu() {
    let Some(mut gpu32) = gpu(Precision::F32) else {
        return;
    };
    let grid = Grid::new(
        ClosedKind::Viscous,
        [
            AxisSpec::parse("0:2:3").unwrap(),
            AxisSpec::parse("0.005:0.05:40").unwrap(),
            AxisSpec::Single(0.0),
            AxisSpec::Single(0.0),
            AxisSpec::parse("log:0.1:30:200").unwrap(),
        ],
    );
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        grid.points(),
        3,
        Objective::max_min(vec![1, 2]),
        10,
    );
    let (reference, ref_report) = field_of(&job, &mut CpuBackend::new(Precision::F64));
    let (got, report) = field_of(&job, &mut gpu32);
    let parity = agreement(&got, &reference, 3);
    assert!(
        parity.zeta >= 0.999 && parity.labels >= 0.999,
        "ζ {} labels {}",
        parity.zeta,
        parity.labels
    );
    assert!(
        got.iter().all(|p| p.zeta[0].is_nan()),
        "a viscous damper has no damper mode"
    );
    assert_same_top(&report, &ref_report, 2e-5);
}

/// A random-points job on the GPU (f32) against the CPU (f64): the same best points and
/// axis maxima within 2e-5, and failed points within 1 + 1 %. Returns the GPU's report.
fn assert_random_parity(job: &SweepJob, gpu32: &mut GpuBackend) -> SweepReport {
    let cpu = run_sweep(job, &mut CpuBackend::new(Precision::F64), None, &Silent).unwrap();
    let gpu = run_sweep(job, gpu32, None, &Silent).unwrap();
    assert_same_top(&gpu, &cpu, 2e-5);
    assert_same_axis_max(&gpu, &cpu, 2e-5);
    assert!(
        gpu.failed.abs_diff(cpu.failed) <= 1 + cpu.failed / 100,
        "{} vs {}",
        gpu.failed,
        cpu.failed
    );
    gpu
}

/// Which beams [`beam_grid`] puts on the first slot.
#[derive(Clone, Copy)]
enum Beams {
    /// Two clamped beams (ξ = 20, 60): the kernel specialised for clamped ends.
    Clamped,
    /// One hinged beam (ξ = 300): specialised for hinged ends.
    Hinged,
    /// A clamped beam (ξ = 20), a hinged one (ξ = 300), a taut string and a sagging cable:
    /// the ends and the model read per point.
    Mixed,
}

/// Cables on the first slot (see [`Beams`]) over a TMD or viscous design grid.
fn beam_grid(device: ClosedKind, beams: Beams) -> Grid {
    use cabledamp::model::Ends;
    let axes = match device {
        ClosedKind::Tmd => [
            AxisSpec::parse("0.02:0.3:12").unwrap(),
            AxisSpec::parse("0.01:0.1:5").unwrap(),
            AxisSpec::parse("0.85:1.15:10").unwrap(),
            AxisSpec::parse("log:0.02:0.8:8").unwrap(),
        ],
        ClosedKind::Viscous => [
            AxisSpec::parse("0.005:0.1:30").unwrap(),
            AxisSpec::Single(0.0),
            AxisSpec::Single(0.0),
            AxisSpec::parse("log:0.1:30:60").unwrap(),
        ],
    };
    let cables = match beams {
        Beams::Clamped => vec![
            (0.0, Some((20.0, Ends::Clamped))),
            (0.0, Some((60.0, Ends::Clamped))),
        ],
        Beams::Hinged => vec![(0.0, Some((300.0, Ends::Hinged)))],
        Beams::Mixed => vec![
            (0.0, Some((20.0, Ends::Clamped))),
            (0.0, Some((300.0, Ends::Hinged))),
            (0.0, None),
            (1.0, None),
        ],
    };
    let (lambda2, bending) = cables.into_iter().unzip();
    Grid::new(
        device,
        [AxisSpec::Single(0.0), axes[0], axes[1], axes[2], axes[3]],
    )
    .with_slot_values(0, lambda2)
    .with_bending(bending)
}

#[test]
fn gpu_f32_matches_cpu_f64_on_bending_cables() {
    // docs/model.md §10's tensioned beam on the GPU (f32) against the CPU (f64): a TMD grid over
    // clamped beams (the beam kernel specialised for clamped ends), viscous dampers at random
    // points over beams, a string and a sagging cable (the per-point kernel, ends read per
    // point), and over a hinged beam (specialised for hinged ends). Few kernels: on lavapipe
    // each takes about 12 s to compile.
    let Some(mut gpu32) = gpu(Precision::F32) else {
        return;
    };
    let modes = 4;
    let grid = beam_grid(ClosedKind::Tmd, Beams::Clamped);
    let objective = Objective::max_min(vec![0, 1]);
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        grid.points(),
        modes,
        objective,
        10,
    );
    let (got, _) = assert_f32_parity("beams", &job, &mut gpu32);
    // The reference is not the string's: agreeing with it, the GPU saw the bending.
    let string = SweepJob::new(
        grid.with_slot_values(0, vec![0.0, 0.0]),
        Sampling::Grid,
        job.points,
        modes,
        Objective::max_min(vec![0, 1]),
        10,
    );
    let (taut, _) = field_of(&string, &mut CpuBackend::new(Precision::F64));
    let differs = (0..got.len())
        .filter(|&i| (got[i].zeta[1] - taut[i].zeta[1]).abs() > 1e-4)
        .count();
    assert!(
        differs > got.len() / 2,
        "{differs} of {} points differ from the string",
        got.len()
    );

    for (beams, points) in [(Beams::Mixed, 20_000), (Beams::Hinged, 4_000)] {
        let grid = beam_grid(ClosedKind::Viscous, beams);
        let objective = Objective::max_min(vec![1, 2]);
        let random = SweepJob::new(
            grid,
            Sampling::Random { seed: 5 },
            points,
            modes,
            objective,
            8,
        );
        assert_random_parity(&random, &mut gpu32);
    }
}

#[test]
fn gpu_f64_matches_cpu_f64_to_f64_precision() {
    let Some(mut gpu64) = gpu(Precision::F64) else {
        return;
    };
    let grid = Grid::new(
        ClosedKind::Tmd,
        [
            AxisSpec::parse("0:3:3").unwrap(),
            AxisSpec::parse("0.05:0.5:8").unwrap(),
            AxisSpec::parse("0.02:0.08:4").unwrap(),
            AxisSpec::parse("0.9:1.1:9").unwrap(),
            AxisSpec::parse("log:0.02:0.9:16").unwrap(),
        ],
    );
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        grid.points(),
        4,
        Objective::max_min(vec![0, 1]),
        5,
    );
    let (reference, ref_report) = field_of(&job, &mut CpuBackend::new(Precision::F64));
    let (got, report) = field_of(&job, &mut gpu64);
    let mut worst: f64 = 0.0;
    for (x, y) in got.iter().zip(&reference) {
        assert_eq!(x.status, y.status);
        for k in 0..=4 {
            worst = worst.max((x.zeta[k] - y.zeta[k]).abs());
        }
    }
    assert!(worst < 1e-9, "worst |Δζ| {worst:e}");
    assert_eq!(report.info.precision, Precision::F64);
    assert_eq!(
        report.top.iter().map(|t| t.index).collect::<Vec<_>>(),
        ref_report.top.iter().map(|t| t.index).collect::<Vec<_>>()
    );
}

/// TMD designs up to heavy damping (η = 1), where many points go to the deferred pass.
fn heavy_grid() -> Grid {
    Grid::new(
        ClosedKind::Tmd,
        [
            AxisSpec::Single(0.0),
            AxisSpec::parse("0.02:0.5:20").unwrap(),
            AxisSpec::parse("0.005:0.1:10").unwrap(),
            AxisSpec::parse("0.8:1.2:10").unwrap(),
            AxisSpec::parse("log:0.01:1:20").unwrap(),
        ],
    )
}

fn assert_parity(got: &[FieldPoint], reference: &[FieldPoint], modes: usize) {
    let parity = agreement(got, reference, modes);
    assert!(
        parity.zeta >= 0.999 && parity.labels >= 0.999,
        "ζ within 2e-5 on {:.5}, labels on {:.5} of points",
        parity.zeta,
        parity.labels
    );
}

#[test]
fn gpu_sixteen_modes_with_heavy_damping_match_the_cpu() {
    // 16 modes make every point run many loops: llvmpipe's cap on an invocation's loop
    // iterations cut the deferred pass short here (2 % of points wrong) before the schedule
    // bounded each invocation's work.
    let Some(mut gpu32) = gpu(Precision::F32) else {
        return;
    };
    let grid = heavy_grid();
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        grid.points(),
        16,
        Objective::max_min(vec![1, 2, 3]),
        16,
    );
    let (reference, ref_report) = field_of(&job, &mut CpuBackend::new(Precision::F64));
    let (got, report) = field_of(&job, &mut gpu32);
    assert_parity(&got, &reference, 16);
    assert_same_top(&report, &ref_report, 2e-5);
    // Not the axis maxima: r1 = 0.27263 lies 1e-4 from mode 11's node (3/11), where f32 cannot
    // separate the node's undamped root, and that point is its position's best.
}

#[test]
fn gpu_reruns_chunks_whose_loops_the_driver_cut_short() {
    let Some(mut gpu32) = gpu(Precision::F32) else {
        return;
    };
    // Thousands of points per invocation: far past llvmpipe's 65 535 loop iterations.
    gpu32.set_schedule(Schedule {
        first: 4096,
        deferred: 4096,
    });
    let grid = heavy_grid();
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        grid.points(),
        5,
        Objective::max_min(vec![0, 1]),
        16,
    );
    let (reference, ref_report) = field_of(&job, &mut CpuBackend::new(Precision::F64));
    let (got, report) = field_of(&job, &mut gpu32);
    let llvmpipe = gpu32
        .info()
        .adapter
        .is_some_and(|name| name.contains("llvmpipe"));
    if llvmpipe {
        let s = gpu32.schedule();
        eprintln!("{} reruns; schedule now {s:?}", gpu32.reruns());
        assert!(
            gpu32.reruns() > 0,
            "llvmpipe must have cut a 4096-point invocation"
        );
        assert!(s.first < 4096 && s.deferred < 4096, "{s:?}");
    }
    assert_parity(&got, &reference, 5);
    assert_same_top(&report, &ref_report, 2e-5);
    assert_same_axis_max(&report, &ref_report, 2e-5);
    assert_eq!(report.failed, ref_report.failed);
}

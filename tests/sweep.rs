//! Sweeps: the fast per-point solver against the verified solver, and the CPU backend's
//! reductions against a direct evaluation.

use cabledamp::model::Closed;
use cabledamp::model::{ClosedKind, Objective};
use cabledamp::roots::solve_modes;
use cabledamp::sweep::point::{STATUS_OK, label_point, point_options, solve_point};
use cabledamp::sweep::{
    AxisSpec, CpuBackend, Grid, Precision, Sampling, Silent, SweepJob, modal_values, run_sweep,
};

pub fn design_space(lambda2: &str) -> Grid {
    Grid::new(
        ClosedKind::Tmd,
        [
            AxisSpec::parse(lambda2).unwrap(),
            AxisSpec::parse("0.02:0.5:97").unwrap(),
            AxisSpec::parse("0.005:0.2:64").unwrap(),
            AxisSpec::parse("0.5:2.2:128").unwrap(),
            AxisSpec::parse("log:0.005:1.2:128").unwrap(),
        ],
    )
}

/// The design range engineers use (the example sweep).
pub fn practical_space(lambda2: &str) -> Grid {
    Grid::new(
        ClosedKind::Tmd,
        [
            AxisSpec::parse(lambda2).unwrap(),
            AxisSpec::parse("0.02:0.5:49").unwrap(),
            AxisSpec::parse("0.005:0.1:20").unwrap(),
            AxisSpec::parse("0.8:1.2:41").unwrap(),
            AxisSpec::parse("log:0.01:1:30").unwrap(),
        ],
    )
}

/// Random points: the point solver against the verified solver. Returns the points where
/// they disagree (status, or any mode's ζ off by more than 1e-8), with the worst ζ of the
/// modes involved.
fn disagreements(grid: Grid, points: u64) -> Vec<(Closed<f64>, u32, f64)> {
    let modes = 5;
    let job = SweepJob::new(
        grid,
        Sampling::Random { seed: 7 },
        points,
        modes,
        Objective::max_min(vec![0, 1]),
        1,
    );
    let options = point_options::<f64>();
    let mut out = Vec::new();
    for index in 0..points {
        let digits = job.digits(index);
        let system: Closed<f64> = job.system(&digits);
        let fast = label_point(
            &system,
            &solve_point(&system, &job.bare[digits[0]], modes, None, &options),
            modes,
        );
        let (zeta, _) = modal_values(
            &solve_modes(&system, modes),
            modes,
            system.device.has_damper_mode(),
        );
        let same = fast.status == STATUS_OK
            && (0..=modes).all(|k| zeta[k].is_some_and(|z| (z - fast.zeta[k]).abs() < 1e-8));
        if !same {
            let heaviest = zeta.iter().flatten().copied().fold(0.0, f64::max);
            out.push((system, fast.status, heaviest));
        }
    }
    out
}

#[test]
fn point_solver_matches_the_verified_solver_over_the_practical_range() {
    for lambda2 in ["0", "log:0.01:30:32"] {
        let bad = disagreements(practical_space(lambda2), 12_000);
        assert!(
            bad.is_empty(),
            "λ² {lambda2}: {} disagree, e.g. {:?}",
            bad.len(),
            bad.first()
        );
    }
}

#[test]
fn point_solver_on_heavy_tmds_flags_or_only_misses_strongly_damped_roots() {
    // μ up to 0.2, η up to 1.2, ν up to 2.2: heavy TMDs move roots far from every seed. The
    // fast path may then miss a strongly damped root (ζ ≥ 0.15) or flag the point; it must
    // never silently mislabel a lightly damped spectrum, and such points stay rare.
    for lambda2 in ["0", "log:0.01:30:32"] {
        let bad = disagreements(design_space(lambda2), 6000);
        eprintln!("heavy λ² {lambda2}: {} of 6000 disagree", bad.len());
        assert!(
            bad.len() <= 30,
            "λ² {lambda2}: {} of 6000 disagree",
            bad.len()
        );
        for (system, status, heaviest) in &bad {
            assert!(
                *status != STATUS_OK || *heaviest >= 0.15,
                "silent disagreement at {system:?}"
            );
        }
    }
}

#[test]
fn cpu_sweep_reductions_match_a_direct_evaluation() {
    let grid = Grid::new(
        ClosedKind::Tmd,
        [
            AxisSpec::parse("0").unwrap(),
            AxisSpec::parse("0.1:0.5:5").unwrap(),
            AxisSpec::parse("0.02").unwrap(),
            AxisSpec::parse("0.9:1.1:9").unwrap(),
            AxisSpec::parse("log:0.02:0.5:12").unwrap(),
        ],
    );
    let objective = Objective::max_min(vec![0, 1]);
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        grid.points(),
        3,
        objective.clone(),
        5,
    );
    let report = run_sweep(&job, &mut CpuBackend::new(Precision::F64), None, &Silent).unwrap();
    assert_eq!(report.points, 540);
    assert_eq!(report.failed, 0);
    // Direct: every point with the verified solver.
    let mut all: Vec<(f64, u64)> = (0..grid.points())
        .map(|i| {
            let sys: Closed<f64> = job.system(&job.digits(i));
            let (zeta, _) = modal_values(&solve_modes(&sys, 3), 3, sys.device.has_damper_mode());
            (objective.term_by_mode(|m| zeta[m]), i)
        })
        .collect();
    all.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let top: Vec<u64> = report.top.iter().map(|t| t.index).collect();
    let direct: Vec<u64> = all[..5].iter().map(|a| a.1).collect();
    assert_eq!(top, direct);
    for (t, d) in report.top.iter().zip(&all) {
        assert!((t.objective - d.0).abs() < 1e-12 && t.verified);
    }
    // The axis maxima: the best over each position value.
    for (p, &(value, max)) in report.axis_max[1].iter().enumerate() {
        let best = all
            .iter()
            .filter(|a| job.digits(a.1)[1] == p)
            .map(|a| a.0)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!((value - grid.values(1)[p]).abs() < 1e-15);
        assert!(
            (max - best).abs() < 1e-9,
            "position {value}: {max} vs {best}"
        );
    }
}

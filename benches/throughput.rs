//! Throughput of the sweep backends (points/s) on identical workloads: the example
//! grid (1.2 M points: position × μ × ν × η) on a taut and a sagging cable, and the `bench`
//! command's seeded random designs on a string, a sagging cable and tensioned beams. Device
//! setup and kernel compilation stay outside the timed part (a warm-up run precedes each
//! measurement). Run with `cargo bench`.

use cabledamp::model::{ClosedKind, Ends, Objective};
use cabledamp::sweep::gpu::GpuBackend;
use cabledamp::sweep::{
    AxisSpec, CpuBackend, Grid, Precision, Sampling, Silent, SweepBackend, SweepJob, run_sweep,
};

fn example_grid(lambda2: f64) -> SweepJob {
    let grid = Grid::new(
        ClosedKind::Tmd,
        [
            AxisSpec::Single(lambda2),
            AxisSpec::parse("0.02:0.5:49").unwrap(),
            AxisSpec::parse("0.005:0.1:20").unwrap(),
            AxisSpec::parse("0.8:1.2:41").unwrap(),
            AxisSpec::parse("log:0.01:1:30").unwrap(),
        ],
    );
    let points = grid.points();
    SweepJob::new(
        grid,
        Sampling::Grid,
        points,
        5,
        Objective::max_min(vec![0, 1]),
        16,
    )
}

fn random_designs(lambda2: Option<f64>) -> SweepJob {
    random_designs_on(lambda2, None)
}

/// The random designs on a tensioned beam (docs/model.md §10), taut.
fn random_beam_designs(xi: f64, ends: Ends) -> SweepJob {
    random_designs_on(None, Some((xi, ends)))
}

fn random_designs_on(lambda2: Option<f64>, bending: Option<(f64, Ends)>) -> SweepJob {
    let table = |from: f64, to: f64| AxisSpec::Linear {
        from,
        to,
        count: 1024,
    };
    let grid = Grid::new(
        ClosedKind::Tmd,
        [
            match lambda2 {
                None => AxisSpec::Single(0.0),
                Some(_) => AxisSpec::Log {
                    from: 0.1,
                    to: 10.0,
                    count: 64,
                },
            },
            table(0.02, 0.5),
            table(0.005, 0.1),
            table(0.8, 1.2),
            AxisSpec::Log {
                from: 0.01,
                to: 1.0,
                count: 1024,
            },
        ],
    );
    let grid = match bending {
        Some(b) => grid.with_bending(vec![Some(b)]),
        None => grid,
    };
    SweepJob::new(
        grid,
        Sampling::Random { seed: 2026 },
        1 << 20,
        5,
        Objective::max_min(vec![0, 1]),
        16,
    )
}

/// Best of three timed runs after a warm-up, in points per second.
fn measure(job: &SweepJob, backend: &mut dyn SweepBackend) -> f64 {
    run_sweep(job, backend, None, &Silent).expect("warm-up");
    (0..3)
        .map(|_| {
            let r = run_sweep(job, backend, None, &Silent).expect("sweep");
            r.points as f64 / r.seconds
        })
        .fold(0.0, f64::max)
}

fn main() {
    let mut gpu = match GpuBackend::new(Precision::F32) {
        Ok(g) => Some(g),
        Err(e) => {
            eprintln!("no GPU backend ({e}); CPU only");
            None
        }
    };
    if let Some(g) = &gpu {
        println!("gpu adapter: {}", g.info().adapter.unwrap_or_default());
    }
    println!(
        "{:<28} {:>14} {:>14} {:>9}",
        "workload", "cpu f64 pts/s", "gpu f32 pts/s", "gpu/cpu"
    );
    let workloads = [
        ("example grid, taut", example_grid(0.0)),
        ("example grid, λ²=1", example_grid(1.0)),
        ("random designs, taut", random_designs(None)),
        ("random designs, sagging", random_designs(Some(1.0))),
        (
            "random, beam ξ=100 clamped",
            random_beam_designs(100.0, Ends::Clamped),
        ),
        (
            "random, beam ξ=100 hinged",
            random_beam_designs(100.0, Ends::Hinged),
        ),
        (
            "random, beam ξ=10 clamped",
            random_beam_designs(10.0, Ends::Clamped),
        ),
    ];
    for (name, job) in &workloads {
        let cpu = measure(job, &mut CpuBackend::new(Precision::F64));
        let g = gpu.as_mut().map(|g| measure(job, g));
        match g {
            Some(g) => println!("{name:<28} {cpu:>14.3e} {g:>14.3e} {:>9.2}", g / cpu),
            None => println!("{name:<28} {cpu:>14.3e} {:>14} {:>9}", "-", "-"),
        }
    }
}

//! The CPU backend: rayon over runs of consecutive points, the per-point solver of
//! [`super::point`] in f64 (or f32, to calibrate the GPU parity tolerances).

use super::backend::{BackendInfo, FieldPoint, Precision, SweepBackend, SweepError};
use super::grid::AXES;
use super::job::SweepJob;
use super::point::{
    MAX_MODES, MAX_ROOTS, STATUS_OK, Warm, kernel_weights, label_point, objective_value,
    point_options, solve_point,
};
use super::reduce::Reduction;
use crate::model::{Complex, Real};
use rayon::prelude::*;

/// Points one task solves in sequence, warm-starting along the fastest axis.
pub const RUN_POINTS: u64 = 64;

/// The rayon backend.
#[derive(Clone, Copy, Debug)]
pub struct CpuBackend {
    precision: Precision,
}

impl CpuBackend {
    /// A CPU backend in the given precision (f64 is the reference).
    pub fn new(precision: Precision) -> Self {
        Self { precision }
    }
}

/// The parts of a job converted once to the backend's float type.
struct Typed<F> {
    bare: Vec<Vec<F>>,
    weights: [F; MAX_MODES + 1],
    is_min: bool,
}

impl<F: Real> Typed<F> {
    fn new(job: &SweepJob) -> Self {
        Self {
            bare: job
                .bare
                .iter()
                .map(|b| b.iter().map(|&x| F::from_f64(x)).collect())
                .collect(),
            weights: kernel_weights(&job.objective).map(F::from_f64),
            is_min: job.objective.is_min(),
        }
    }
}

/// Solves points `start..end` in order, reducing into `acc` and optionally writing `field`.
fn run_points<F: Real>(
    job: &SweepJob,
    typed: &Typed<F>,
    (start, end): (u64, u64),
    acc: &mut Reduction,
    mut field: Option<&mut Vec<FieldPoint>>,
) {
    let options = point_options::<F>();
    let (bare, weights, is_min) = (&typed.bare, &typed.weights, typed.is_min);
    let mut prev = [Complex::<F>::zero(); MAX_ROOTS];
    let mut prev2 = prev;
    // How many consecutive warm-startable predecessors the current point has (0, 1, 2+).
    let mut history = 0;
    for index in start..end {
        let digits = job.digits(index);
        let system = job.system::<F>(&digits);
        if !(index > start && job.follows_previous(&digits)) {
            history = 0;
        }
        let warm = (history > 0).then_some(Warm {
            prev: &prev,
            prev2: (history > 1).then_some(&prev2),
        });
        let roots = solve_point(&system, &bare[digits[0]], job.modes, warm, &options);
        let modes = label_point(&system, &roots, job.modes);
        let objective = objective_value(&modes, is_min, weights).to_f64();
        acc.record(index, &digits, objective, modes.status);
        prev2 = prev;
        prev = roots.roots;
        history = if roots.status == STATUS_OK {
            history + 1
        } else {
            0
        };
        if let Some(rows) = field.as_deref_mut() {
            rows.push(FieldPoint {
                objective,
                status: modes.status,
                zeta: modes.zeta.map(|z| z.to_f64()),
                freq: modes.freq.map(|z| z.to_f64()),
            });
        }
    }
}

fn run_chunk_typed<F: Real>(
    job: &SweepJob,
    start: u64,
    count: u64,
    field: Option<&mut Vec<FieldPoint>>,
) -> Reduction {
    let counts: [usize; AXES] = job.grid.counts();
    let typed = Typed::<F>::new(job);
    let typed = &typed;
    let runs = count.div_ceil(RUN_POINTS);
    let bounds = move |r: u64| {
        (
            start + r * RUN_POINTS,
            (start + (r + 1) * RUN_POINTS).min(start + count),
        )
    };
    match field {
        None => (0..runs)
            .into_par_iter()
            .fold(
                || Reduction::new(job.top_k, &counts),
                |mut acc, r| {
                    run_points::<F>(job, typed, bounds(r), &mut acc, None);
                    acc
                },
            )
            .reduce(
                || Reduction::new(job.top_k, &counts),
                |mut a, b| {
                    a.merge(&b);
                    a
                },
            ),
        Some(rows) => {
            let parts: Vec<(Reduction, Vec<FieldPoint>)> = (0..runs)
                .into_par_iter()
                .map(|r| {
                    let (a, b) = bounds(r);
                    let mut acc = Reduction::new(job.top_k, &counts);
                    let mut part = Vec::with_capacity((b - a) as usize);
                    run_points::<F>(job, typed, (a, b), &mut acc, Some(&mut part));
                    (acc, part)
                })
                .collect();
            let mut total = Reduction::new(job.top_k, &counts);
            for (acc, part) in parts {
                total.merge(&acc);
                rows.extend(part);
            }
            total
        }
    }
}

impl SweepBackend for CpuBackend {
    fn info(&self) -> BackendInfo {
        BackendInfo {
            backend: "cpu",
            adapter: None,
            precision: self.precision,
        }
    }

    fn chunk_points(&self, _job: &SweepJob, field: bool) -> u64 {
        if field { 1 << 16 } else { 1 << 22 }
    }

    fn run_chunk(
        &mut self,
        job: &SweepJob,
        start: u64,
        count: u64,
        field: Option<&mut Vec<FieldPoint>>,
    ) -> Result<Reduction, SweepError> {
        Ok(match self.precision {
            Precision::F64 => run_chunk_typed::<f64>(job, start, count, field),
            Precision::F32 => run_chunk_typed::<f32>(job, start, count, field),
        })
    }
}

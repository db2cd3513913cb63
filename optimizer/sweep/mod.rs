//! Design-space sweeps: the grid, the per-point solver both backends run, the backend trait
//! with its CPU (rayon) and GPU (wgpu) implementations, and the reductions.

pub mod backend;
pub mod cpu;
pub mod field;
pub mod gpu;
pub mod grid;
pub mod job;
pub mod point;
pub mod reduce;

pub use backend::{BackendInfo, FieldPoint, Precision, SweepBackend, SweepError};
pub use cpu::CpuBackend;
pub use grid::{AXES, AxisSpec, Grid, axis_names, used_slots};
pub use job::{Sampling, SweepJob};
pub use point::MAX_MODES;
pub use reduce::Reduction;

use crate::model::Closed;
use crate::roots::{Spectrum, solve_modes};
use rayon::prelude::*;
use std::time::Instant;

/// Receives progress as chunks complete.
pub trait SweepObserver {
    /// `done` of `total` points evaluated.
    fn progress(&self, _done: u64, _total: u64) {}
}

/// An observer that ignores progress.
pub struct Silent;
impl SweepObserver for Silent {}

/// One of the best points, re-solved with the verified f64 solver.
#[derive(Clone, Debug, PartialEq)]
pub struct TopPoint {
    /// Flat index.
    pub index: u64,
    /// Slot values (see [`axis_names`]).
    pub values: [f64; AXES],
    /// The objective from the verified re-solve.
    pub objective: f64,
    /// The objective the backend computed (in its precision).
    pub backend_objective: f64,
    /// ζ per mode index 0..=N (index 0 the damper mode; `None` where there is none).
    pub zeta: Vec<Option<f64>>,
    /// |S| per mode index.
    pub freq: Vec<Option<f64>>,
    /// Whether the verified solver proved the root count.
    pub verified: bool,
}

/// The outcome of a sweep.
#[derive(Clone, Debug)]
pub struct SweepReport {
    /// The backend that ran it.
    pub info: BackendInfo,
    /// Points evaluated.
    pub points: u64,
    /// Wall time of the evaluation (all chunks, transfers included; compilation excluded), s.
    pub seconds: f64,
    /// Points whose solve failed.
    pub failed: u64,
    /// Failures by status code (index = status − 1).
    pub failed_by_status: Vec<u64>,
    /// The best points, best first.
    pub top: Vec<TopPoint>,
    /// Per slot: (value, max objective) along the axis.
    pub axis_max: [Vec<(f64, f64)>; AXES],
}

/// ζ and |S| per mode index 0..=N from a verified spectrum. Mode 0 is the damper mode of a
/// device that has one (`damper_mode`: a TMD); a viscous device's own over-damped root (a
/// supported damper's relaxation) is left out, as the kernels' field leaves it out.
pub fn modal_values(
    spectrum: &Spectrum,
    modes: usize,
    damper_mode: bool,
) -> (Vec<Option<f64>>, Vec<Option<f64>>) {
    let mut zeta = Vec::with_capacity(modes + 1);
    let mut freq = Vec::with_capacity(modes + 1);
    let damper = spectrum.damper().filter(|_| damper_mode);
    zeta.push(damper.and_then(|m| m.zeta()));
    freq.push(damper.and_then(|m| m.freq()));
    for n in 1..=modes {
        let m = spectrum.cable(n);
        zeta.push(m.and_then(|m| m.zeta()));
        freq.push(m.and_then(|m| m.freq()));
    }
    (zeta, freq)
}

/// Re-solves the best points with the verified solver, best first by the verified objective.
fn verify_top(job: &SweepJob, entries: &[(f64, u64)]) -> Vec<TopPoint> {
    let mut top: Vec<TopPoint> = entries
        .par_iter()
        .map(|&(backend_objective, index)| {
            let digits = job.digits(index);
            let system: Closed<f64> = job.system(&digits);
            let spectrum = solve_modes(&system, job.modes);
            let (zeta, freq) = modal_values(&spectrum, job.modes, system.device.has_damper_mode());
            TopPoint {
                index,
                values: job.values(&digits),
                objective: job
                    .objective
                    .term_by_mode(|m| zeta.get(m).copied().flatten()),
                backend_objective,
                zeta,
                freq,
                verified: spectrum.verified,
            }
        })
        .collect();
    top.sort_by(|a, b| {
        b.objective
            .total_cmp(&a.objective)
            .then(a.index.cmp(&b.index))
    });
    top
}

/// Receives each chunk's per-point values: (start index, rows in index order).
pub type FieldSink<'a> = dyn FnMut(u64, &[FieldPoint]) -> std::io::Result<()> + 'a;

/// Runs a sweep in chunks. `field`, when given, receives every point's values in index
/// order as each chunk completes.
pub fn run_sweep(
    job: &SweepJob,
    backend: &mut dyn SweepBackend,
    mut field: Option<&mut FieldSink<'_>>,
    observer: &dyn SweepObserver,
) -> Result<SweepReport, SweepRunError> {
    let chunk = backend.chunk_points(job, field.is_some()).max(1);
    backend.prepare(job, field.is_some())?;
    let mut total = Reduction::new(job.top_k, &job.grid.counts());
    let mut rows = Vec::new();
    let started = Instant::now();
    let mut start = 0;
    while start < job.points {
        let count = chunk.min(job.points - start);
        rows.clear();
        let part = backend.run_chunk(job, start, count, field.is_some().then_some(&mut rows))?;
        total.merge(&part);
        if let Some(sink) = field.as_deref_mut() {
            sink(start, &rows).map_err(SweepRunError::Field)?;
        }
        start += count;
        observer.progress(start, job.points);
    }
    let seconds = started.elapsed().as_secs_f64();
    let axis_max = std::array::from_fn(|s| {
        job.grid
            .values(s)
            .iter()
            .copied()
            .zip(total.axis_max[s].iter().copied())
            .collect()
    });
    Ok(SweepReport {
        info: backend.info(),
        points: total.points,
        seconds,
        failed: total.failed,
        failed_by_status: total.failed_by_status.clone(),
        top: verify_top(job, total.top.entries()),
        axis_max,
    })
}

/// Why a sweep stopped.
#[derive(Debug, thiserror::Error)]
pub enum SweepRunError {
    /// The backend failed.
    #[error(transparent)]
    Backend(#[from] SweepError),
    /// Writing the field failed.
    #[error("writing the field: {0}")]
    Field(std::io::Error),
}

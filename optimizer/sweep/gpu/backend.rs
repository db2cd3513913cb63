//! The GPU backend as a [`SweepBackend`]: opening it, the schedule it learns, the chunk size it
//! prefers, and the retries when a driver cuts an invocation's loops short.

use super::super::backend::{BackendInfo, FieldPoint, Precision, SweepBackend, SweepError};
use super::super::job::SweepJob;
use super::super::reduce::Reduction;
use super::GpuBackend;
use super::context::GpuContext;
use super::prelude::KernelConfig;
use super::schedule::{ChunkPlan, Schedule, segments};

impl GpuBackend {
    /// Opens a device; fails with a typed reason (no adapter, no SHADER_F64).
    pub fn new(precision: Precision) -> Result<Self, SweepError> {
        let ctx = GpuContext::new(precision)?;
        let initial = Schedule::initial(ctx.software);
        Ok(Self {
            ctx,
            precision,
            kernels: None,
            buffers: None,
            initial,
            schedule: initial,
            reruns: 0,
        })
    }

    /// Sets the schedule kernels start from (and the current one): a tuning knob, and how
    /// tests drive the rerun path.
    pub fn set_schedule(&mut self, schedule: Schedule) {
        let clamp = |n: u32| n.max(1);
        self.initial = Schedule {
            first: clamp(schedule.first),
            deferred: clamp(schedule.deferred),
        };
        self.schedule = self.initial;
    }

    /// The schedule in use (after what the driver's limits taught it).
    pub fn schedule(&self) -> Schedule {
        self.schedule
    }

    /// Chunks rerun so far because the driver cut an invocation's loops short.
    pub fn reruns(&self) -> u64 {
        self.reruns
    }

    /// Whether the adapter is a software rasteriser.
    pub fn is_software(&self) -> bool {
        self.ctx.software
    }
}

/// Why the kernels cannot run work with intrinsic cable damping (they model the string, the
/// sagging cable and the tensioned beam without it).
pub const NO_INTRINSIC: &str =
    "the GPU kernels do not model intrinsic cable damping (the CPU backend does)";

/// Why the kernels cannot run a job, if they cannot.
pub fn gpu_unsupported(job: &SweepJob) -> Option<&'static str> {
    job.grid.has_intrinsic().then_some(NO_INTRINSIC)
}

impl SweepBackend for GpuBackend {
    fn info(&self) -> BackendInfo {
        BackendInfo {
            backend: "gpu",
            adapter: Some(self.ctx.adapter.clone()),
            precision: self.precision,
        }
    }

    fn chunk_points(&self, job: &SweepJob, field: bool) -> u64 {
        let config = KernelConfig {
            precision: self.precision,
            modes: job.modes,
            top_k: job.top_k.max(1),
            beams: job.grid.has_bending(),
        };
        let binding = self.ctx.max_binding();
        // Two lists per first-pass invocation.
        let by_top = binding / (config.top_k as u64 * 8 * 2) * self.schedule.first as u64;
        let preferred: u64 = if self.ctx.software { 1 << 20 } else { 1 << 24 };
        let mut chunk = preferred.min(by_top);
        if field {
            let by_field = binding / (config.field_stride() * config.real_bytes()) as u64;
            chunk = chunk.min(by_field).min(1 << 18);
        }
        // Indices are u32 on the device.
        chunk.min(u32::MAX as u64)
    }

    fn prepare(&mut self, job: &SweepJob, field: bool) -> Result<(), SweepError> {
        if let Some(why) = gpu_unsupported(job) {
            return Err(SweepError::Limit(why.into()));
        }
        let (config, special) = self.specialisation(job);
        self.ensure_kernels(config, special)?;
        let mut models: Vec<u32> = segments(job, 0, job.points)
            .iter()
            .map(|s| s.model)
            .collect();
        models.dedup();
        for model in models {
            self.ensure_pipeline(model, field)?;
        }
        Ok(())
    }

    fn run_chunk(
        &mut self,
        job: &SweepJob,
        start: u64,
        count: u64,
        field: Option<&mut Vec<FieldPoint>>,
    ) -> Result<Reduction, SweepError> {
        if start + count > u32::MAX as u64 {
            return Err(SweepError::Limit(format!(
                "the GPU indexes points with 32 bits; point {} is beyond {}",
                start + count - 1,
                u32::MAX
            )));
        }
        // Rows go to `field` only once a try has succeeded.
        let want = field.is_some();
        let mut rows = Vec::new();
        loop {
            let schedule = self.schedule;
            let (config, _) = self.specialisation(job);
            let lists = ChunkPlan::new(job, start, count, schedule).lists;
            if lists * config.top_k as u64 * 8 > self.ctx.max_binding() && count > 1 {
                // Fewer points per invocation need more lists than one binding holds.
                let half = count / 2;
                let mut out = self.run_chunk(job, start, half, want.then_some(&mut rows))?;
                let rest =
                    self.run_chunk(job, start + half, count - half, want.then_some(&mut rows))?;
                out.merge(&rest);
                out.points = count;
                if let Some(f) = field {
                    f.append(&mut rows);
                }
                return Ok(out);
            }
            rows.clear();
            let (out, cut) =
                self.run_once(job, start, count, schedule, want.then_some(&mut rows))?;
            if !cut.any() {
                if let Some(f) = field {
                    f.append(&mut rows);
                }
                return Ok(out);
            }
            if (cut.first && schedule.first == 1) || (cut.deferred && schedule.deferred == 1) {
                return Err(SweepError::Limit(format!(
                    "the driver of `{}` stops a shader's loops short even at one point per \
                     invocation ({} modes); use fewer modes or the CPU backend",
                    self.ctx.adapter, job.modes
                )));
            }
            let halve = |n: u32, cut: bool| if cut { n / 2 } else { n };
            self.schedule = Schedule {
                first: halve(schedule.first, cut.first),
                deferred: halve(schedule.deferred, cut.deferred),
            };
            self.reruns += 1;
        }
    }
}

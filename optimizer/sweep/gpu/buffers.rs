//! The device buffers of a job, sized for its largest chunk and reused chunk after chunk.

use super::super::backend::{Precision, SweepError};
use super::super::grid::AXES;
use super::super::job::SweepJob;
use super::GpuBackend;
use super::prelude::{DEFER_BASE, KernelConfig, MERGE_GROUP, MergeParams, Params};
use super::schedule::MAX_MERGE_PASSES;
use crate::model::Ends;
use crate::model::characteristic::sag_weights;
use wgpu::util::DeviceExt;

/// Buffers sized for one job's largest chunk.
pub(super) struct Buffers {
    pub(super) config: KernelConfig,
    pub(super) tables: (Vec<f64>, Vec<f64>),
    pub(super) max_threads: u64,
    pub(super) max_field_points: u64,
    pub(super) params: Vec<wgpu::Buffer>,
    pub(super) axis_values: wgpu::Buffer,
    pub(super) bare: wgpu::Buffer,
    pub(super) top: [wgpu::Buffer; 2],
    pub(super) axis_max: wgpu::Buffer,
    pub(super) counters: wgpu::Buffer,
    pub(super) counters_len: usize,
    pub(super) field: wgpu::Buffer,
    pub(super) deferred: wgpu::Buffer,
    pub(super) max_points: u64,
    pub(super) merge_params: Vec<wgpu::Buffer>,
    pub(super) staging_top: wgpu::Buffer,
    pub(super) staging_axis: wgpu::Buffer,
    pub(super) staging_counters: wgpu::Buffer,
    pub(super) staging_field: wgpu::Buffer,
    pub(super) axis_len: usize,
    pub(super) offsets: [u32; AXES],
}

/// Flattened slot tables and per-cable bare roots with sag weights, bending and the dashpot
/// beside the device (present flag, position, ξ) and the viscous damper's support stiffness
/// (0: rigid), in f64.
fn tables(job: &SweepJob) -> (Vec<f64>, Vec<f64>) {
    let mut axis = Vec::new();
    for slot in 0..AXES {
        axis.extend_from_slice(job.grid.values(slot));
    }
    let mut bare = Vec::new();
    for (i, &lambda2) in job.grid.values(0).iter().enumerate() {
        bare.extend_from_slice(&job.bare[i]);
        let (c1, c2) = sag_weights(lambda2);
        bare.push(c1);
        bare.push(c2);
        let bending = job.grid.bending(i);
        bare.push(bending.map_or(0.0, |(xi, _)| xi));
        bare.push(f64::from(
            bending.is_some_and(|(_, ends)| ends == Ends::Clamped),
        ));
        let dashpot = job.grid.dashpot(i);
        bare.push(f64::from(dashpot.is_some()));
        bare.push(dashpot.map_or(0.5, |d| d.position));
        bare.push(dashpot.map_or(0.0, |d| d.coef));
        bare.push(job.grid.support(i).unwrap_or(0.0));
    }
    (axis, bare)
}

impl GpuBackend {
    fn real_bytes(&self, values: &[f64]) -> Vec<u8> {
        match self.precision {
            Precision::F32 => values
                .iter()
                .flat_map(|&x| (x as f32).to_le_bytes())
                .collect(),
            Precision::F64 => values.iter().flat_map(|&x| x.to_le_bytes()).collect(),
        }
    }

    pub(super) fn ensure_buffers(
        &mut self,
        job: &SweepJob,
        config: KernelConfig,
        threads: u64,
        points: u64,
        field_points: u64,
        blocks: usize,
    ) -> Result<(), SweepError> {
        let t = tables(job);
        if let Some(b) = &self.buffers
            && b.config == config
            && b.tables == t
            && b.max_threads >= threads
            && b.max_points >= points
            && b.max_field_points >= field_points
            && b.params.len() >= blocks
        {
            return Ok(());
        }
        let max_points = points.max(self.buffers.as_ref().map_or(0, |b| b.max_points));
        let max_threads = threads.max(self.buffers.as_ref().map_or(0, |b| b.max_threads));
        let max_field_points =
            field_points.max(self.buffers.as_ref().map_or(0, |b| b.max_field_points));
        let max_blocks = blocks.max(self.buffers.as_ref().map_or(0, |b| b.params.len()));
        let device = &self.ctx.device;
        let top_bytes = max_threads * config.top_k as u64 * 8;
        let field_bytes =
            (max_field_points * (config.field_stride() * config.real_bytes()) as u64).max(16);
        if top_bytes > self.ctx.max_binding() || field_bytes > self.ctx.max_binding() {
            return Err(SweepError::Limit(format!(
                "a chunk needs {} bytes in one binding; the adapter allows {}",
                top_bytes.max(field_bytes),
                self.ctx.max_binding()
            )));
        }
        let storage = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_DST
            | wgpu::BufferUsages::COPY_SRC;
        let make = |label: &str, size: u64, usage: wgpu::BufferUsages| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size.max(16).next_multiple_of(16),
                usage,
                mapped_at_creation: false,
            })
        };
        let staging = wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST;
        let counts = job.grid.counts();
        let mut offsets = [0u32; AXES];
        for s in 1..AXES {
            offsets[s] = offsets[s - 1] + counts[s - 1] as u32;
        }
        let axis_len = counts.iter().sum::<usize>();
        let merged_lists_max = MERGE_GROUP as u64;
        let buffers = self
            .ctx
            .checked("allocating the sweep buffers", || Buffers {
                config,
                max_threads,
                max_field_points,
                params: (0..max_blocks)
                    .map(|_| make("params", std::mem::size_of::<Params>() as u64, storage))
                    .collect(),
                axis_values: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("axis_values"),
                    contents: &self.real_bytes(&t.0),
                    usage: wgpu::BufferUsages::STORAGE,
                }),
                bare: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("bare"),
                    contents: &self.real_bytes(&t.1),
                    usage: wgpu::BufferUsages::STORAGE,
                }),
                top: [
                    make("top_a", top_bytes, storage),
                    make("top_b", top_bytes, storage),
                ],
                axis_max: make("axis_max", axis_len as u64 * 4, storage),
                counters: make("counters", (DEFER_BASE + max_blocks) as u64 * 4, storage),
                counters_len: DEFER_BASE + max_blocks,
                deferred: make("deferred", max_points * 4, storage),
                max_points,
                field: make("field", field_bytes, storage),
                merge_params: (0..MAX_MERGE_PASSES)
                    .map(|_| {
                        make(
                            "merge_params",
                            std::mem::size_of::<MergeParams>() as u64,
                            storage,
                        )
                    })
                    .collect(),
                staging_top: make(
                    "staging_top",
                    merged_lists_max * config.top_k as u64 * 8,
                    staging,
                ),
                staging_axis: make("staging_axis", axis_len as u64 * 4, staging),
                staging_counters: make(
                    "staging_counters",
                    (DEFER_BASE + max_blocks) as u64 * 4,
                    staging,
                ),
                staging_field: make("staging_field", field_bytes, staging),
                axis_len,
                offsets,
                tables: t.clone(),
            })?;
        self.buffers = Some(buffers);
        Ok(())
    }
}

//! One try at a chunk: the parameter blocks of both passes, the command buffer (first pass,
//! deferred windows, top-k merges, copies to the staging buffers), and the reduction read
//! back from it.

use super::super::backend::{FieldPoint, SweepError};
use super::super::grid::AXES;
use super::super::job::{Sampling, SweepJob};
use super::super::point::kernel_weights;
use super::super::reduce::Reduction;
use super::GpuBackend;
use super::buffers::Buffers;
use super::pipelines::Kernels;
use super::prelude::{
    BINDING_AXIS_MAX, BINDING_AXIS_VALUES, BINDING_BARE, BINDING_COUNTERS, BINDING_DEFERRED,
    BINDING_FIELD, BINDING_MERGE_IN, BINDING_MERGE_OUT, BINDING_MERGE_PARAMS, BINDING_PARAMS,
    BINDING_TOP, COUNTER_BY_STATUS, COUNTER_FAILED, CUT_BASE, KernelConfig, MergeParams, NO_INDEX,
    Params, TopEntry,
};
use super::readback::{decode_field, decode_ordered};
use super::schedule::{ChunkPlan, Cut, PROBE_ITERATIONS, Schedule, dispatch_shape, merge_passes};

/// One dispatch of a sweep pass: (cable model, parameter block, workgroups x, y).
type Dispatch = (u32, usize, u32, u32);

/// Byte sizes of what a try reads back.
struct Sizes {
    top_bytes: u64,
    top_read: u64,
    field_bytes: u64,
}

fn entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}

impl GpuBackend {
    /// One try at a chunk with a given schedule: its reduction, and which passes the driver
    /// cut short (the reduction is then not to be used).
    pub(super) fn run_once(
        &mut self,
        job: &SweepJob,
        start: u64,
        count: u64,
        schedule: Schedule,
        field: Option<&mut Vec<FieldPoint>>,
    ) -> Result<(Reduction, Cut), SweepError> {
        let (config, special) = self.specialisation(job);
        let want_field = field.is_some();
        let plan = ChunkPlan::new(job, start, count, schedule);
        self.ensure_kernels(config, special)?;
        for seg in &plan.segments {
            self.ensure_pipeline(seg.model, want_field)?;
        }
        let field_points = if want_field { count } else { 0 };
        self.ensure_buffers(job, config, plan.lists, count, field_points, plan.blocks)?;
        let (first_pass, deferred_pass) = self.write_params(job, start, &plan, schedule);
        let merges = self.write_merge_params(plan.lists);
        let lists_left = merges.last().map_or(plan.lists, |m| m.1);
        let sizes = Sizes {
            top_bytes: plan.lists * config.top_k as u64 * 8,
            top_read: lists_left * config.top_k as u64 * 8,
            field_bytes: count * (config.field_stride() * config.real_bytes()) as u64,
        };
        let passes: Vec<(bool, Dispatch)> = first_pass
            .into_iter()
            .map(|d| (false, d))
            .chain(deferred_pass.into_iter().map(|d| (true, d)))
            .collect();
        self.encode(&passes, &merges, &sizes, want_field)?;
        self.collect(job, count, config, &sizes, field)
    }

    /// Writes the parameter blocks: the first pass of segment i uses its first block, its
    /// deferred windows one block each. Returns the dispatches of both passes.
    fn write_params(
        &self,
        job: &SweepJob,
        start: u64,
        plan: &ChunkPlan,
        schedule: Schedule,
    ) -> (Vec<Dispatch>, Vec<Dispatch>) {
        let b = self.buffers.as_ref().expect("buffers built");
        let max_dim = self.ctx.limits.max_compute_workgroups_per_dimension;
        let counts = job.grid.counts();
        let weights = kernel_weights(&job.objective);
        let mut top_base = 0u64;
        let mut first_pass = Vec::with_capacity(plan.segments.len());
        let mut deferred_pass = Vec::with_capacity(plan.blocks);
        let mut block = 0usize;
        for (i, seg) in plan.segments.iter().enumerate() {
            let threads = seg.count.div_ceil(schedule.first as u64);
            let (wx, wy, per_row) = dispatch_shape(threads, max_dim);
            let mut params = Params {
                chunk_start: seg.start as u32,
                chunk_count: seg.count as u32,
                points_per_thread: schedule.first,
                deferred_per_thread: schedule.deferred,
                probe: PROBE_ITERATIONS,
                threads: threads as u32,
                threads_per_row: per_row,
                seed: match job.sampling {
                    Sampling::Random { seed } => seed,
                    Sampling::Grid => 0,
                },
                top_base: top_base as u32,
                field_base: (seg.start - start) as u32,
                segment: i as u32,
                offsets: b.offsets,
                ..Default::default()
            };
            params.counts = counts.map(|c| c as u32);
            params.weights = weights.map(|w| w as f32);
            first_pass.push((seg.model, block, wx, wy));
            for w in 0..plan.windows[i] {
                params.deferred_start = (w * threads * schedule.deferred as u64) as u32;
                self.ctx
                    .queue
                    .write_buffer(&b.params[block], 0, bytemuck::bytes_of(&params));
                deferred_pass.push((seg.model, block, wx, wy));
                block += 1;
            }
            top_base += 2 * threads;
        }
        (first_pass, deferred_pass)
    }

    /// Writes the parameters of the merge passes over `lists` top-k lists; returns them.
    fn write_merge_params(&self, lists: u64) -> Vec<(u64, u64)> {
        let b = self.buffers.as_ref().expect("buffers built");
        let max_dim = self.ctx.limits.max_compute_workgroups_per_dimension;
        let passes = merge_passes(lists);
        for (i, &(lists_in, lists_out)) in passes.iter().enumerate() {
            let (_, _, row) = dispatch_shape(lists_out, max_dim);
            let mp = MergeParams {
                lists: lists_in as u32,
                threads_per_row: row,
                pad0: [0; 2],
            };
            self.ctx
                .queue
                .write_buffer(&b.merge_params[i], 0, bytemuck::bytes_of(&mp));
        }
        passes
    }

    /// Records and submits the sweep passes, the merges and the copies to staging.
    fn encode(
        &self,
        passes: &[(bool, Dispatch)],
        merges: &[(u64, u64)],
        sizes: &Sizes,
        want_field: bool,
    ) -> Result<(), SweepError> {
        let kernels = self.kernels.as_ref().expect("kernels built");
        let b = self.buffers.as_ref().expect("buffers built");
        let device = &self.ctx.device;
        self.ctx.checked("running the sweep kernel", || {
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("sweep"),
            });
            encoder.clear_buffer(&b.axis_max, 0, None);
            encoder.clear_buffer(&b.counters, 0, None);
            // The first pass over every segment, then the deferred windows of every segment.
            for &(deferred, dispatch) in passes {
                sweep_pass(
                    &mut encoder,
                    device,
                    kernels,
                    b,
                    dispatch,
                    deferred,
                    want_field,
                    sizes,
                );
            }
            let max_dim = self.ctx.limits.max_compute_workgroups_per_dimension;
            for (i, &(_, lists_out)) in merges.iter().enumerate() {
                let (src, dst) = (&b.top[i % 2], &b.top[(i + 1) % 2]);
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("merge"),
                    layout: &kernels.merge.get_bind_group_layout(0),
                    entries: &[
                        entry(BINDING_MERGE_IN, src),
                        entry(BINDING_MERGE_OUT, dst),
                        entry(BINDING_MERGE_PARAMS, &b.merge_params[i]),
                    ],
                });
                let (mx, my, _) = dispatch_shape(lists_out, max_dim);
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("merge"),
                    timestamp_writes: None,
                });
                pass.set_pipeline(&kernels.merge);
                pass.set_bind_group(0, &group, &[]);
                pass.dispatch_workgroups(mx, my, 1);
            }
            let final_top = merges.len() % 2;
            encoder.copy_buffer_to_buffer(&b.top[final_top], 0, &b.staging_top, 0, sizes.top_read);
            encoder.copy_buffer_to_buffer(
                &b.axis_max,
                0,
                &b.staging_axis,
                0,
                b.axis_len as u64 * 4,
            );
            encoder.copy_buffer_to_buffer(
                &b.counters,
                0,
                &b.staging_counters,
                0,
                b.counters_len as u64 * 4,
            );
            if want_field {
                encoder.copy_buffer_to_buffer(&b.field, 0, &b.staging_field, 0, sizes.field_bytes);
            }
            self.ctx.queue.submit([encoder.finish()]);
        })
    }

    /// Reads a submitted try back into a reduction (and the field rows, when it was not cut).
    fn collect(
        &self,
        job: &SweepJob,
        count: u64,
        config: KernelConfig,
        sizes: &Sizes,
        field: Option<&mut Vec<FieldPoint>>,
    ) -> Result<(Reduction, Cut), SweepError> {
        let b = self.buffers.as_ref().expect("buffers built");
        let top_raw = self.ctx.read(&b.staging_top, sizes.top_read)?;
        let axis_raw = self.ctx.read(&b.staging_axis, b.axis_len as u64 * 4)?;
        let counters_raw = self
            .ctx
            .read(&b.staging_counters, b.counters_len as u64 * 4)?;
        let field_raw = match field {
            Some(_) => Some(self.ctx.read(&b.staging_field, sizes.field_bytes)?),
            None => None,
        };
        self.ctx.take_errors("running the sweep kernel")?;

        let counts = job.grid.counts();
        let mut out = Reduction::new(job.top_k, &counts);
        out.points = count;
        for e in bytemuck::cast_slice::<u8, TopEntry>(&top_raw) {
            if e.index != NO_INDEX {
                out.top.offer(e.objective as f64, e.index as u64);
            }
        }
        let axis: &[u32] = bytemuck::cast_slice(&axis_raw);
        for s in 0..AXES {
            let off = b.offsets[s] as usize;
            for (i, m) in out.axis_max[s].iter_mut().enumerate() {
                *m = decode_ordered(axis[off + i]);
            }
        }
        let c: &[u32] = bytemuck::cast_slice(&counters_raw);
        let cut = Cut {
            first: c[CUT_BASE] > 0,
            deferred: c[CUT_BASE + 1] > 0,
        };
        if cut.any() {
            return Ok((out, cut));
        }
        out.failed = c[COUNTER_FAILED] as u64;
        for (slot, v) in out.failed_by_status.iter_mut().enumerate() {
            *v = c[COUNTER_BY_STATUS + slot] as u64;
        }
        if let (Some(rows), Some(raw)) = (field, field_raw) {
            decode_field(&raw, config, job.modes, rows);
        }
        Ok((out, cut))
    }
}

/// Records one dispatch of the first (`deferred` false) or the deferred pass.
#[allow(clippy::too_many_arguments)]
fn sweep_pass(
    encoder: &mut wgpu::CommandEncoder,
    device: &wgpu::Device,
    kernels: &Kernels,
    b: &Buffers,
    (model, block, wx, wy): Dispatch,
    deferred: bool,
    want_field: bool,
    sizes: &Sizes,
) {
    let pair = &kernels.sweep[&(model, want_field)];
    let pipeline = if deferred { &pair.1 } else { &pair.0 };
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("sweep"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            entry(BINDING_PARAMS, &b.params[block]),
            entry(BINDING_AXIS_VALUES, &b.axis_values),
            entry(BINDING_BARE, &b.bare),
            wgpu::BindGroupEntry {
                binding: BINDING_TOP,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &b.top[0],
                    offset: 0,
                    size: wgpu::BufferSize::new(sizes.top_bytes),
                }),
            },
            entry(BINDING_AXIS_MAX, &b.axis_max),
            entry(BINDING_COUNTERS, &b.counters),
            entry(BINDING_FIELD, &b.field),
            entry(BINDING_DEFERRED, &b.deferred),
        ],
    });
    let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
        label: Some("sweep"),
        timestamp_writes: None,
    });
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, &group, &[]);
    pass.dispatch_workgroups(wx, wy, 1);
}

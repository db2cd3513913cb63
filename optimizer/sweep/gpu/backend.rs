//! The GPU sweep backend: pipelines and buffers built once per configuration, one dispatch of
//! the sweep kernel per chunk, top-k merge passes on the device, a small readback.

use super::super::backend::{BackendInfo, FieldPoint, Precision, SweepBackend, SweepError};
use super::super::grid::AXES;
use super::super::job::{Sampling, SweepJob};
use super::super::point::{MAX_MODES, kernel_weights};
use super::super::reduce::Reduction;
use super::context::GpuContext;
use super::prelude::{
    CUT_BASE, DEFER_BASE, DEVICE_TMD, DEVICE_VISCOUS, KernelConfig, MERGE_GROUP, MergeParams,
    NO_INDEX, Params, SAMPLING_GRID, SAMPLING_RANDOM, TopEntry, WORKGROUP_SIZE, merge_source,
    sweep_source,
};
use crate::model::DeviceKind;
use crate::model::characteristic::sag_weights;
use wgpu::util::DeviceExt;

/// Points per invocation of the two passes: consecutive points of the first pass (warm
/// starts run along them) and deferred points of the second.
///
/// A driver may cap the loop iterations of one invocation: llvmpipe (lavapipe) stops every loop
/// of an invocation after 65 535 iterations in all, silently. The kernels detect a cut (a probe
/// loop at the end of each invocation) and the chunk is rerun with half as many points per
/// invocation in the pass that was cut, down to one; what was learnt holds for later chunks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Schedule {
    /// Consecutive points per invocation of the first pass.
    pub first: u32,
    /// Deferred points per invocation of the deferred pass.
    pub deferred: u32,
}

impl Schedule {
    /// Where a run starts. On a software adapter (lavapipe) longer first-pass runs measured
    /// ~9 % faster (128 vs 64 points); a deferred point (heavy damping, a retry) runs many
    /// times the loops of a first-pass point, hence few of them per invocation there. Sixteen
    /// modes take one rerun at 256 points, none at 128.
    pub fn initial(software: bool) -> Self {
        Schedule {
            first: if software { 128 } else { 64 },
            deferred: if software { 8 } else { 64 },
        }
    }
}
/// Most merge passes (16⁸ lists is beyond any chunk).
const MAX_MERGE_PASSES: usize = 8;

/// What the sweep pipelines are specialised for beyond the source: override constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Specialisation {
    device: u32,
    sampling: u32,
    objective_min: bool,
}

/// `MODEL` override: every point taut, every point sagging, or per point.
const MODEL_TAUT: u32 = 0;
const MODEL_SAG: u32 = 1;
const MODEL_MIXED: u32 = 2;

struct Kernels {
    config: KernelConfig,
    special: Specialisation,
    module: wgpu::ShaderModule,
    /// Sweep pipelines by (MODEL, WRITE_FIELD): (first pass, deferred pass), built on first use.
    sweep: std::collections::HashMap<(u32, bool), (wgpu::ComputePipeline, wgpu::ComputePipeline)>,
    merge: wgpu::ComputePipeline,
}

/// Buffers sized for one job's largest chunk.
struct Buffers {
    config: KernelConfig,
    tables: (Vec<f64>, Vec<f64>),
    max_threads: u64,
    max_field_points: u64,
    params: Vec<wgpu::Buffer>,
    axis_values: wgpu::Buffer,
    bare: wgpu::Buffer,
    top: [wgpu::Buffer; 2],
    axis_max: wgpu::Buffer,
    counters: wgpu::Buffer,
    counters_len: usize,
    field: wgpu::Buffer,
    deferred: wgpu::Buffer,
    max_points: u64,
    merge_params: Vec<wgpu::Buffer>,
    staging_top: wgpu::Buffer,
    staging_axis: wgpu::Buffer,
    staging_counters: wgpu::Buffer,
    staging_field: wgpu::Buffer,
    axis_len: usize,
    offsets: [u32; AXES],
}

/// The wgpu backend.
pub struct GpuBackend {
    ctx: GpuContext,
    precision: Precision,
    kernels: Option<Kernels>,
    buffers: Option<Buffers>,
    /// The schedule new kernels start from, and the one in use.
    initial: Schedule,
    schedule: Schedule,
    /// Chunks rerun because the driver cut an invocation's loops short.
    reruns: u64,
}

/// Which pass of a chunk had an invocation's loops cut short by the driver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Cut {
    first: bool,
    deferred: bool,
}

impl Cut {
    fn any(self) -> bool {
        self.first || self.deferred
    }
}

/// Flattened slot tables and per-λ² bare roots with sag weights, in f64.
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
    }
    (axis, bare)
}

/// (workgroups x, workgroups y, invocations per row) for a number of invocations.
fn dispatch_shape(threads: u64, max_per_dim: u32) -> (u32, u32, u32) {
    let groups = threads.div_ceil(WORKGROUP_SIZE as u64).max(1);
    let x = groups.min(max_per_dim as u64) as u32;
    let y = groups.div_ceil(x as u64) as u32;
    (x, y, x * WORKGROUP_SIZE)
}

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

    /// The kernel configuration and pipeline specialisation a job needs.
    fn specialisation(&self, job: &SweepJob) -> (KernelConfig, Specialisation) {
        let config = KernelConfig {
            precision: self.precision,
            modes: job.modes,
            top_k: job.top_k.max(1),
        };
        let special = Specialisation {
            device: match job.grid.device {
                DeviceKind::Tmd => DEVICE_TMD,
                DeviceKind::Viscous => DEVICE_VISCOUS,
            },
            sampling: match job.sampling {
                Sampling::Grid => SAMPLING_GRID,
                Sampling::Random { .. } => SAMPLING_RANDOM,
            },
            objective_min: job.objective.is_min(),
        };
        (config, special)
    }

    /// Whether the adapter is a software rasteriser.
    pub fn is_software(&self) -> bool {
        self.ctx.software
    }

    fn real_bytes(&self, values: &[f64]) -> Vec<u8> {
        match self.precision {
            Precision::F32 => values
                .iter()
                .flat_map(|&x| (x as f32).to_le_bytes())
                .collect(),
            Precision::F64 => values.iter().flat_map(|&x| x.to_le_bytes()).collect(),
        }
    }

    fn ensure_kernels(
        &mut self,
        config: KernelConfig,
        special: Specialisation,
    ) -> Result<(), SweepError> {
        if self
            .kernels
            .as_ref()
            .is_some_and(|k| k.config == config && k.special == special)
        {
            return Ok(());
        }
        let device = &self.ctx.device;
        let kernels = self.ctx.checked("compiling the sweep kernels", || {
            let desc = wgpu::ShaderModuleDescriptor {
                label: Some("sweep"),
                source: wgpu::ShaderSource::Wgsl(sweep_source(&config).into()),
            };
            // Bounds checks stay; naga's loop bounding (a counter added to every loop against
            // infinite loops in untrusted shaders) goes: every loop in these kernels ends by
            // construction (a fixed or bounded count, at most NEWTON_MAX_ITER Newton steps,
            // a bit mask cleared bit by bit), and on a software
            // renderer the counter costs in every masked iteration (bench: up to ~10 %).
            let checks = wgpu::ShaderRuntimeChecks {
                bounds_checks: true,
                force_loop_bounding: false,
                ..wgpu::ShaderRuntimeChecks::checked()
            };
            // SAFETY: the source is ours and validated by naga; the only check given up is the
            // loop bound, and no loop of the sweep kernels can run forever (see above).
            let module = unsafe { device.create_shader_module_trusted(desc, checks) };
            let merge_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("topk_merge"),
                source: wgpu::ShaderSource::Wgsl(merge_source(&config).into()),
            });
            let merge = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("topk_merge"),
                layout: None,
                module: &merge_module,
                entry_point: Some("topk_merge"),
                compilation_options: Default::default(),
                cache: None,
            });
            Kernels {
                config,
                special,
                module,
                sweep: Default::default(),
                merge,
            }
        })?;
        self.kernels = Some(kernels);
        self.buffers = None;
        self.schedule = self.initial;
        Ok(())
    }

    /// The sweep pipeline for a cable model variant, compiled on first use.
    fn ensure_pipeline(&mut self, model: u32, field: bool) -> Result<(), SweepError> {
        let kernels = self.kernels.as_mut().expect("kernels built");
        if kernels.sweep.contains_key(&(model, field)) {
            return Ok(());
        }
        let sp = kernels.special;
        let constants = [
            ("MODEL", model as f64),
            ("DEVICE_KIND", sp.device as f64),
            ("SAMPLING", sp.sampling as f64),
            ("OBJECTIVE_MIN", if sp.objective_min { 1.0 } else { 0.0 }),
            ("WRITE_FIELD", if field { 1.0 } else { 0.0 }),
        ];
        let device = &self.ctx.device;
        let module = &kernels.module;
        let pipeline = self.ctx.checked("compiling the sweep pipeline", || {
            let make = |entry: &str| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: None,
                    module,
                    entry_point: Some(entry),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        zero_initialize_workgroup_memory: false,
                    },
                    cache: None,
                })
            };
            (make("sweep_main"), make("sweep_deferred"))
        })?;
        kernels.sweep.insert((model, field), pipeline);
        Ok(())
    }

    fn ensure_buffers(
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

    /// One try at a chunk with a given schedule: its reduction, and which passes the driver
    /// cut short (the reduction is then not to be used).
    fn run_once(
        &mut self,
        job: &SweepJob,
        start: u64,
        count: u64,
        schedule: Schedule,
        field: Option<&mut Vec<FieldPoint>>,
    ) -> Result<(Reduction, Cut), SweepError> {
        let (config, special) = self.specialisation(job);
        let want_field = field.is_some();
        let segments = segments(job, start, count);
        self.ensure_kernels(config, special)?;
        for seg in &segments {
            self.ensure_pipeline(seg.model, want_field)?;
        }
        // Two lists per invocation slot: the first pass's and the deferred pass's.
        let threads_total = lists_needed(&segments, schedule);
        // Deferred windows per segment; one parameter block per (segment, window).
        let windows: Vec<u64> = segments
            .iter()
            .map(|g| deferred_windows(g.count, schedule))
            .collect();
        let blocks = windows.iter().sum::<u64>() as usize;
        self.ensure_buffers(
            job,
            config,
            threads_total,
            count,
            if want_field { count } else { 0 },
            blocks,
        )?;
        let kernels = self.kernels.as_ref().expect("kernels built");
        let b = self.buffers.as_ref().expect("buffers built");
        let device = &self.ctx.device;
        let max_dim = self.ctx.limits.max_compute_workgroups_per_dimension;
        let counts = job.grid.counts();

        // The first pass of segment i uses its first block; its deferred windows one each.
        let weights = kernel_weights(&job.objective);
        let mut top_base = 0u64;
        let mut first_pass = Vec::with_capacity(segments.len());
        let mut deferred_pass = Vec::with_capacity(blocks);
        let mut block = 0usize;
        for (i, seg) in segments.iter().enumerate() {
            let threads = seg.count.div_ceil(schedule.first as u64);
            let (wx, wy, per_row) = dispatch_shape(threads, max_dim);
            let mut params = Params {
                chunk_start: seg.start as u32,
                chunk_count: seg.count as u32,
                points_per_thread: schedule.first,
                deferred_per_thread: schedule.deferred,
                probe: 2,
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
            for w in 0..windows[i] {
                params.deferred_start = (w * threads * schedule.deferred as u64) as u32;
                self.ctx
                    .queue
                    .write_buffer(&b.params[block], 0, bytemuck::bytes_of(&params));
                deferred_pass.push((seg.model, block, wx, wy));
                block += 1;
            }
            top_base += 2 * threads;
        }

        // Merge passes: lists → ⌈lists/16⌉ → … until at most MERGE_GROUP lists remain.
        let mut passes = Vec::new();
        let mut lists = threads_total;
        while lists > MERGE_GROUP as u64 && passes.len() < MAX_MERGE_PASSES {
            let out = lists.div_ceil(MERGE_GROUP as u64);
            passes.push((lists, out));
            lists = out;
        }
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

        fn entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
            wgpu::BindGroupEntry {
                binding,
                resource: buffer.as_entire_binding(),
            }
        }
        let top_bytes = threads_total * config.top_k as u64 * 8;
        let field_bytes = count * (config.field_stride() * config.real_bytes()) as u64;
        let final_top = passes.len() % 2;
        let top_read = lists * config.top_k as u64 * 8;
        self.ctx.checked("running the sweep kernel", || {
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("sweep"),
            });
            encoder.clear_buffer(&b.axis_max, 0, None);
            encoder.clear_buffer(&b.counters, 0, None);
            // The first pass over every segment, then the deferred windows of every segment.
            let all = first_pass.iter().map(|d| (0, d));
            for (pass_number, &(model, i, wx, wy)) in
                all.chain(deferred_pass.iter().map(|d| (1, d)))
            {
                let pair = &kernels.sweep[&(model, want_field)];
                let pipeline = if pass_number == 0 { &pair.0 } else { &pair.1 };
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("sweep"),
                    layout: &pipeline.get_bind_group_layout(0),
                    entries: &[
                        entry(0, &b.params[i]),
                        entry(1, &b.axis_values),
                        entry(2, &b.bare),
                        wgpu::BindGroupEntry {
                            binding: 3,
                            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                                buffer: &b.top[0],
                                offset: 0,
                                size: wgpu::BufferSize::new(top_bytes),
                            }),
                        },
                        entry(4, &b.axis_max),
                        entry(5, &b.counters),
                        entry(6, &b.field),
                        entry(7, &b.deferred),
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
            for (i, &(_, lists_out)) in passes.iter().enumerate() {
                let (src, dst) = (&b.top[i % 2], &b.top[(i + 1) % 2]);
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("merge"),
                    layout: &kernels.merge.get_bind_group_layout(0),
                    entries: &[entry(0, src), entry(1, dst), entry(2, &b.merge_params[i])],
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
            encoder.copy_buffer_to_buffer(&b.top[final_top], 0, &b.staging_top, 0, top_read);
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
                encoder.copy_buffer_to_buffer(&b.field, 0, &b.staging_field, 0, field_bytes);
            }
            self.ctx.queue.submit([encoder.finish()]);
        })?;

        let top_raw = self.read(&b.staging_top, top_read)?;
        let axis_raw = self.read(&b.staging_axis, b.axis_len as u64 * 4)?;
        let counters_raw = self.read(&b.staging_counters, b.counters_len as u64 * 4)?;
        let field_raw = if want_field {
            Some(self.read(&b.staging_field, field_bytes)?)
        } else {
            None
        };
        self.ctx.take_errors("running the sweep kernel")?;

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
        out.failed = c[0] as u64;
        for (slot, v) in out.failed_by_status.iter_mut().enumerate() {
            *v = c[1 + slot] as u64;
        }
        if let (Some(rows), Some(raw)) = (field, field_raw) {
            decode_field(&raw, config, job.modes, rows);
        }
        Ok((out, cut))
    }

    fn read(&self, buffer: &wgpu::Buffer, bytes: u64) -> Result<Vec<u8>, SweepError> {
        let slice = buffer.slice(..bytes);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.ctx
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| SweepError::Device(format!("waiting for the GPU: {e}")))?;
        rx.recv()
            .map_err(|e| SweepError::Device(e.to_string()))?
            .map_err(|e| SweepError::Device(format!("mapping a readback buffer: {e}")))?;
        let data = {
            let view = slice
                .get_mapped_range()
                .map_err(|e| SweepError::Device(format!("reading a readback buffer: {e}")))?;
            view.to_vec()
        };
        buffer.unmap();
        Ok(data)
    }
}

fn decode_ordered(bits: u32) -> f64 {
    if bits == 0 {
        return f64::NEG_INFINITY;
    }
    let raw = if bits & 0x8000_0000 != 0 {
        bits & 0x7fff_ffff
    } else {
        !bits
    };
    f32::from_bits(raw) as f64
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
            let lists = lists_needed(&segments(job, start, count), schedule);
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

/// Top-k lists a chunk needs: two per first-pass invocation (its own and the deferred pass's).
fn lists_needed(segments: &[Segment], schedule: Schedule) -> u64 {
    2 * segments
        .iter()
        .map(|g| g.count.div_ceil(schedule.first as u64))
        .sum::<u64>()
}

/// Deferred-pass windows a segment needs to reach every point it may defer (all of them).
fn deferred_windows(points: u64, schedule: Schedule) -> u64 {
    let threads = points.div_ceil(schedule.first as u64).max(1);
    points.div_ceil(threads * schedule.deferred as u64).max(1)
}

/// A contiguous run of points sharing one cable model (the sweep pipeline's `MODEL`).
struct Segment {
    start: u64,
    count: u64,
    model: u32,
}

/// Splits a chunk where the cable model changes between taut (λ² = 0) and sagging, so each
/// dispatch runs a pipeline specialised to one of them. Random sampling draws λ² per point:
/// one segment, per-point model unless the λ² table is uniform.
fn segments(job: &SweepJob, start: u64, count: u64) -> Vec<Segment> {
    let lambda2 = job.grid.values(0);
    let model_of = |l: f64| if l == 0.0 { MODEL_TAUT } else { MODEL_SAG };
    match job.sampling {
        Sampling::Random { .. } => {
            let taut = lambda2.iter().all(|&l| l == 0.0);
            let sag = lambda2.iter().all(|&l| l != 0.0);
            let model = if taut {
                MODEL_TAUT
            } else if sag {
                MODEL_SAG
            } else {
                MODEL_MIXED
            };
            vec![Segment {
                start,
                count,
                model,
            }]
        }
        Sampling::Grid => {
            // λ² is the slowest slot: it is constant over blocks of `block` points.
            let block = job.grid.points() / lambda2.len() as u64;
            let mut out: Vec<Segment> = Vec::new();
            let mut a = start;
            while a < start + count {
                let b = ((a / block + 1) * block).min(start + count);
                let model = model_of(lambda2[(a / block) as usize]);
                match out.last_mut() {
                    Some(last) if last.model == model => last.count += b - a,
                    _ => out.push(Segment {
                        start: a,
                        count: b - a,
                        model,
                    }),
                }
                a = b;
            }
            out
        }
    }
}

fn decode_field(raw: &[u8], config: KernelConfig, modes: usize, rows: &mut Vec<FieldPoint>) {
    let values: Vec<f64> = match config.precision {
        Precision::F32 => bytemuck::cast_slice::<u8, f32>(raw)
            .iter()
            .map(|&x| x as f64)
            .collect(),
        Precision::F64 => bytemuck::cast_slice::<u8, f64>(raw).to_vec(),
    };
    for p in values.chunks_exact(config.field_stride()) {
        let valid = p[2] as u32;
        let mut point = FieldPoint {
            objective: p[0],
            status: p[1] as u32,
            zeta: [f64::NAN; MAX_MODES + 1],
            freq: [f64::NAN; MAX_MODES + 1],
        };
        for k in 0..=modes {
            if valid >> k & 1 == 1 {
                point.zeta[k] = p[3 + 2 * k];
                point.freq[k] = p[4 + 2 * k];
            }
        }
        rows.push(point);
    }
}

//! The GPU sweep backend: pipelines and buffers built once per configuration, one dispatch of
//! the sweep kernel per chunk, top-k merge passes on the device, a small readback.

use super::super::backend::{BackendInfo, FieldPoint, Precision, SweepBackend, SweepError};
use super::super::grid::{AXES, SweepDevice};
use super::super::job::{Sampling, SweepJob};
use super::super::point::{MAX_MODES, STATUS_FAILED};
use super::super::reduce::Reduction;
use super::context::GpuContext;
use super::layout::{
    COUNTERS, DEVICE_TMD, DEVICE_VISCOUS, KernelConfig, MERGE_GROUP, MergeParams, NO_INDEX, Params,
    SAMPLING_GRID, SAMPLING_RANDOM, TopEntry, WORKGROUP_SIZE, merge_source, sweep_source,
};
use crate::model::characteristic::sag_weights;
use wgpu::util::DeviceExt;

/// Consecutive points each invocation solves (warm starts run along them).
pub const POINTS_PER_THREAD: u32 = 32;
/// Most merge passes (16⁸ lists is beyond any chunk).
const MAX_MERGE_PASSES: usize = 8;

struct Kernels {
    config: KernelConfig,
    sweep: wgpu::ComputePipeline,
    sweep_field: wgpu::ComputePipeline,
    merge: wgpu::ComputePipeline,
}

/// Buffers sized for one job's largest chunk.
struct Buffers {
    config: KernelConfig,
    tables: (Vec<f64>, Vec<f64>),
    max_threads: u64,
    max_field_points: u64,
    params: wgpu::Buffer,
    axis_values: wgpu::Buffer,
    bare: wgpu::Buffer,
    top: [wgpu::Buffer; 2],
    axis_max: wgpu::Buffer,
    counters: wgpu::Buffer,
    field: wgpu::Buffer,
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
        Ok(Self {
            ctx: GpuContext::new(precision)?,
            precision,
            kernels: None,
            buffers: None,
        })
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

    fn ensure_kernels(&mut self, config: KernelConfig) -> Result<(), SweepError> {
        if self.kernels.as_ref().is_some_and(|k| k.config == config) {
            return Ok(());
        }
        let device = &self.ctx.device;
        let kernels = self.ctx.checked("compiling the sweep kernels", || {
            let sweep_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("sweep"),
                source: wgpu::ShaderSource::Wgsl(sweep_source(&config).into()),
            });
            let merge_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("topk_merge"),
                source: wgpu::ShaderSource::Wgsl(merge_source(&config).into()),
            });
            let pipeline = |module: &wgpu::ShaderModule, entry: &str, constants: &[(&str, f64)]| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: None,
                    module,
                    entry_point: Some(entry),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants,
                        zero_initialize_workgroup_memory: false,
                    },
                    cache: None,
                })
            };
            Kernels {
                config,
                sweep: pipeline(&sweep_module, "sweep_main", &[("WRITE_FIELD", 0.0)]),
                sweep_field: pipeline(&sweep_module, "sweep_main", &[("WRITE_FIELD", 1.0)]),
                merge: pipeline(&merge_module, "topk_merge", &[]),
            }
        })?;
        self.kernels = Some(kernels);
        self.buffers = None;
        Ok(())
    }

    fn ensure_buffers(
        &mut self,
        job: &SweepJob,
        config: KernelConfig,
        threads: u64,
        field_points: u64,
    ) -> Result<(), SweepError> {
        let t = tables(job);
        if let Some(b) = &self.buffers {
            if b.config == config
                && b.tables == t
                && b.max_threads >= threads
                && b.max_field_points >= field_points
            {
                return Ok(());
            }
        }
        let max_threads = threads.max(self.buffers.as_ref().map_or(0, |b| b.max_threads));
        let max_field_points =
            field_points.max(self.buffers.as_ref().map_or(0, |b| b.max_field_points));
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
                params: make("params", std::mem::size_of::<Params>() as u64, storage),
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
                counters: make("counters", COUNTERS as u64 * 4, storage),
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
                staging_counters: make("staging_counters", COUNTERS as u64 * 4, staging),
                staging_field: make("staging_field", field_bytes, staging),
                axis_len,
                offsets,
                tables: t.clone(),
            })?;
        self.buffers = Some(buffers);
        Ok(())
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
        let by_top = binding / (config.top_k as u64 * 8) * POINTS_PER_THREAD as u64;
        let preferred: u64 = if self.ctx.software { 1 << 20 } else { 1 << 24 };
        let mut chunk = preferred.min(by_top);
        if field {
            let by_field = binding / (config.field_stride() * config.real_bytes()) as u64;
            chunk = chunk.min(by_field).min(1 << 18);
        }
        // Indices are u32 on the device.
        chunk.min(u32::MAX as u64)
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
        let config = KernelConfig {
            precision: self.precision,
            modes: job.modes,
            top_k: job.top_k.max(1),
        };
        let threads = count.div_ceil(POINTS_PER_THREAD as u64);
        self.ensure_kernels(config)?;
        self.ensure_buffers(
            job,
            config,
            threads,
            if field.is_some() { count } else { 0 },
        )?;
        let kernels = self.kernels.as_ref().expect("kernels built");
        let b = self.buffers.as_ref().expect("buffers built");
        let device = &self.ctx.device;
        let max_dim = self.ctx.limits.max_compute_workgroups_per_dimension;

        let (wx, wy, per_row) = dispatch_shape(threads, max_dim);
        let weights = job.objective.weights();
        let mut params = Params {
            chunk_start: start as u32,
            chunk_count: count as u32,
            points_per_thread: POINTS_PER_THREAD,
            threads: threads as u32,
            threads_per_row: per_row,
            device: match job.grid.device {
                SweepDevice::Tmd => DEVICE_TMD,
                SweepDevice::Viscous => DEVICE_VISCOUS,
            },
            is_min: job.objective.is_min() as u32,
            offsets: b.offsets,
            ..Default::default()
        };
        let counts = job.grid.counts();
        for s in 0..AXES {
            params.counts[s] = counts[s] as u32;
        }
        for k in 0..=MAX_MODES {
            params.weights[k] = weights[k] as f32;
        }
        match job.sampling {
            Sampling::Grid => params.sampling = SAMPLING_GRID,
            Sampling::Random { seed } => {
                params.sampling = SAMPLING_RANDOM;
                params.seed = seed;
            }
        }
        self.ctx
            .queue
            .write_buffer(&b.params, 0, bytemuck::bytes_of(&params));

        // Merge passes: lists → ⌈lists/16⌉ → … until at most MERGE_GROUP lists remain.
        let mut passes = Vec::new();
        let mut lists = threads;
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

        let pipeline = if field.is_some() {
            &kernels.sweep_field
        } else {
            &kernels.sweep
        };
        fn entries(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
            wgpu::BindGroupEntry {
                binding,
                resource: buffer.as_entire_binding(),
            }
        }
        let top_bytes = threads * config.top_k as u64 * 8;
        let field_bytes = count * (config.field_stride() * config.real_bytes()) as u64;
        let final_top = passes.len() % 2;
        let final_lists = lists;
        let submitted = self.ctx.checked("running the sweep kernel", || {
            let sweep_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("sweep"),
                layout: &pipeline.get_bind_group_layout(0),
                entries: &[
                    entries(0, &b.params),
                    entries(1, &b.axis_values),
                    entries(2, &b.bare),
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                            buffer: &b.top[0],
                            offset: 0,
                            size: wgpu::BufferSize::new(top_bytes),
                        }),
                    },
                    entries(4, &b.axis_max),
                    entries(5, &b.counters),
                    entries(6, &b.field),
                ],
            });
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("sweep"),
            });
            encoder.clear_buffer(&b.axis_max, 0, None);
            encoder.clear_buffer(&b.counters, 0, None);
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("sweep"),
                    timestamp_writes: None,
                });
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &sweep_group, &[]);
                pass.dispatch_workgroups(wx, wy, 1);
            }
            for (i, &(_, lists_out)) in passes.iter().enumerate() {
                let (src, dst) = (&b.top[i % 2], &b.top[(i + 1) % 2]);
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("merge"),
                    layout: &kernels.merge.get_bind_group_layout(0),
                    entries: &[
                        entries(0, src),
                        entries(1, dst),
                        entries(2, &b.merge_params[i]),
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
            let top_read = final_lists * config.top_k as u64 * 8;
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
                COUNTERS as u64 * 4,
            );
            if field.is_some() {
                encoder.copy_buffer_to_buffer(&b.field, 0, &b.staging_field, 0, field_bytes);
            }
            self.ctx.queue.submit([encoder.finish()]);
            top_read
        })?;

        let top_raw = self.read(&b.staging_top, submitted)?;
        let axis_raw = self.read(&b.staging_axis, (b.axis_len as u64 * 4).max(4))?;
        let counters_raw = self.read(&b.staging_counters, COUNTERS as u64 * 4)?;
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
        out.failed = c[0] as u64;
        for (slot, v) in out.failed_by_status.iter_mut().enumerate() {
            *v = c.get(1 + slot).copied().unwrap_or(0) as u64;
        }
        debug_assert_eq!(STATUS_FAILED, 1);

        if let Some(rows) = field {
            let raw = self.read(&b.staging_field, field_bytes)?;
            let values: Vec<f64> = match self.precision {
                Precision::F32 => bytemuck::cast_slice::<u8, f32>(&raw)
                    .iter()
                    .map(|&x| x as f64)
                    .collect(),
                Precision::F64 => bytemuck::cast_slice::<u8, f64>(&raw).to_vec(),
            };
            let stride = config.field_stride();
            for p in values.chunks_exact(stride) {
                let valid = p[2] as u32;
                let mut point = FieldPoint {
                    objective: p[0],
                    status: p[1] as u32,
                    zeta: [f64::NAN; MAX_MODES + 1],
                    freq: [f64::NAN; MAX_MODES + 1],
                };
                for k in 0..=job.modes {
                    if valid >> k & 1 == 1 {
                        point.zeta[k] = p[3 + 2 * k];
                        point.freq[k] = p[4 + 2 * k];
                    }
                }
                rows.push(point);
            }
        }
        Ok(out)
    }
}

//! The kernels' functions one at a time on the GPU (`shaders/parity.wgsl`), for tests that
//! compare them one-to-one with the Rust functions they mirror: the polynomial
//! transcendentals, `characteristic`, `newton_deflated`, `label_point` and the integer helpers
//! of `sweep.wgsl`. A sweep's end-to-end parity allows rare points to differ; these pin each
//! function down on inputs chosen to reach its rare branches.

use super::super::backend::{Precision, SweepError};
use super::context::GpuContext;
use super::prelude::{KernelConfig, WORKGROUP_SIZE, sweep_source};
use super::schedule::MODEL_MIXED;
use crate::model::ClosedKind;
use std::fmt::Write;
use wgpu::util::DeviceExt;

/// Values describing a system in a parity input: sag flag, c1, c2, r1, μ, ν, η, ξ_v, the
/// beam's ξ (0: no beam), its clamped flag, the dashpot beside the device (present flag,
/// position, ξ) and the viscous damper's support stiffness (0: rigid).
pub const PARITY_SYS: usize = 14;
/// Bits of each half of a u32 passed as two reals.
pub const PARITY_HALF_BITS: u32 = 16;
/// Binding of the parity inputs.
pub const BINDING_PARITY_IN: u32 = 8;
/// Binding of the parity outputs.
pub const BINDING_PARITY_OUT: u32 = 9;

/// A parity entry point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParityKernel {
    /// x → e^x, e^x − 1, sin x, cos x.
    Math,
    /// (system, S) → (F, dF/dS).
    Characteristic,
    /// (system, seed, zero multiplicity, iteration cap, n found, found roots) → (root,
    /// converged, iterations).
    Newton,
    /// (system, count, valid mask, status, roots per slot) → (ζ, |S| per mode index, valid
    /// mask, status).
    Label,
    /// (thread, threads, x high, x low, n, f) → (run_of, ordered_bits(f) high/low,
    /// hash32(x) high/low, scale_to(hash32(x), n)).
    Integers,
}

impl ParityKernel {
    fn entry(self) -> &'static str {
        match self {
            ParityKernel::Math => "parity_math",
            ParityKernel::Characteristic => "parity_characteristic",
            ParityKernel::Newton => "parity_newton",
            ParityKernel::Label => "parity_label",
            ParityKernel::Integers => "parity_integers",
        }
    }

    /// (inputs, outputs) per case for kernels of `modes` cable modes.
    pub fn strides(self, modes: usize) -> (usize, usize) {
        let slots = KernelConfig::slots_for(modes);
        match self {
            ParityKernel::Math => (1, 4),
            ParityKernel::Characteristic => (PARITY_SYS + 2, 4),
            ParityKernel::Newton => (PARITY_SYS + 5 + 2 * slots, 4),
            ParityKernel::Label => (PARITY_SYS + 3 + 2 * slots, 2 * (modes + 1) + 2),
            ParityKernel::Integers => (6, 6),
        }
    }

    const ALL: [ParityKernel; 5] = [
        ParityKernel::Math,
        ParityKernel::Characteristic,
        ParityKernel::Newton,
        ParityKernel::Label,
        ParityKernel::Integers,
    ];

    fn constant_name(self) -> &'static str {
        match self {
            ParityKernel::Math => "MATH",
            ParityKernel::Characteristic => "CHAR",
            ParityKernel::Newton => "NEWTON",
            ParityKernel::Label => "LABEL",
            ParityKernel::Integers => "INT",
        }
    }
}

/// The parity kernels compiled for one precision and mode count.
pub struct ParityKernels {
    ctx: GpuContext,
    config: KernelConfig,
    module: wgpu::ShaderModule,
}

/// The parity module's source: the sweep kernel's, its own constants, and `parity.wgsl`.
pub fn parity_source(config: &KernelConfig) -> String {
    let mut constants = String::new();
    let _ = writeln!(constants, "const PARITY_SYS: u32 = {PARITY_SYS}u;");
    let _ = writeln!(
        constants,
        "const PARITY_HALF_BITS: u32 = {PARITY_HALF_BITS}u;"
    );
    let _ = writeln!(
        constants,
        "const PARITY_HALF_MASK: u32 = {}u;",
        (1u32 << PARITY_HALF_BITS) - 1
    );
    let _ = writeln!(
        constants,
        "const BINDING_PARITY_IN: u32 = {BINDING_PARITY_IN}u;"
    );
    let _ = writeln!(
        constants,
        "const BINDING_PARITY_OUT: u32 = {BINDING_PARITY_OUT}u;"
    );
    for kernel in ParityKernel::ALL {
        let (input, output) = kernel.strides(config.modes);
        let name = kernel.constant_name();
        let _ = writeln!(constants, "const PARITY_{name}_IN: u32 = {input}u;");
        let _ = writeln!(constants, "const PARITY_{name}_OUT: u32 = {output}u;");
    }
    [
        sweep_source(config),
        constants,
        include_str!("../../../shaders/parity.wgsl").to_string(),
    ]
    .join("\n")
}

impl ParityKernels {
    /// Opens a device and compiles the parity module.
    pub fn new(precision: Precision, modes: usize) -> Result<Self, SweepError> {
        let ctx = GpuContext::new(precision)?;
        let config = KernelConfig {
            precision,
            modes,
            top_k: 1,
            beams: true,
        };
        let module = ctx.checked("compiling the parity kernels", || {
            ctx.device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some("parity"),
                    source: wgpu::ShaderSource::Wgsl(parity_source(&config).into()),
                })
        })?;
        Ok(Self {
            ctx,
            config,
            module,
        })
    }

    /// The adapter's name.
    pub fn adapter(&self) -> &str {
        &self.ctx.adapter
    }

    /// Runs `kernel` for a device kind on `inputs` (cases × the input stride); returns cases ×
    /// the output stride values.
    pub fn run(
        &self,
        kernel: ParityKernel,
        device: ClosedKind,
        inputs: &[f64],
    ) -> Result<Vec<f64>, SweepError> {
        let (in_stride, out_stride) = kernel.strides(self.config.modes);
        assert!(inputs.len().is_multiple_of(in_stride) && !inputs.is_empty());
        let cases = inputs.len() / in_stride;
        let real_bytes = self.config.real_bytes();
        let to_bytes = |values: &[f64]| -> Vec<u8> {
            match self.config.precision {
                Precision::F32 => values
                    .iter()
                    .flat_map(|&x| (x as f32).to_le_bytes())
                    .collect(),
                Precision::F64 => values.iter().flat_map(|&x| x.to_le_bytes()).collect(),
            }
        };
        let device_kind = match device {
            ClosedKind::Tmd => super::prelude::DEVICE_TMD,
            ClosedKind::Viscous => super::prelude::DEVICE_VISCOUS,
        };
        let out_bytes = (cases * out_stride * real_bytes) as u64;
        let ctx = &self.ctx;
        let staging = ctx.checked("running a parity kernel", || {
            let constants = [
                ("MODEL", MODEL_MIXED as f64),
                ("DEVICE_KIND", device_kind as f64),
                ("DASHPOTS", 1.0),
                ("SUPPORTS", 1.0),
            ];
            let pipeline = ctx
                .device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(kernel.entry()),
                    layout: None,
                    module: &self.module,
                    entry_point: Some(kernel.entry()),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        zero_initialize_workgroup_memory: false,
                    },
                    cache: None,
                });
            let input = ctx
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("parity_in"),
                    contents: &to_bytes(inputs),
                    usage: wgpu::BufferUsages::STORAGE,
                });
            let make = |label: &str, usage: wgpu::BufferUsages| {
                ctx.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: out_bytes,
                    usage,
                    mapped_at_creation: false,
                })
            };
            let output = make(
                "parity_out",
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            );
            let staging = make(
                "parity_staging",
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            );
            let group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("parity"),
                layout: &pipeline.get_bind_group_layout(0),
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: BINDING_PARITY_IN,
                        resource: input.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: BINDING_PARITY_OUT,
                        resource: output.as_entire_binding(),
                    },
                ],
            });
            let mut encoder = ctx
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("parity"),
                });
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("parity"),
                    timestamp_writes: None,
                });
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &group, &[]);
                pass.dispatch_workgroups((cases as u32).div_ceil(WORKGROUP_SIZE), 1, 1);
            }
            encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, out_bytes);
            ctx.queue.submit([encoder.finish()]);
            staging
        })?;
        let raw = ctx.read(&staging, out_bytes)?;
        ctx.take_errors("running a parity kernel")?;
        Ok(match self.config.precision {
            Precision::F32 => bytemuck::cast_slice::<u8, f32>(&raw)
                .iter()
                .map(|&x| x as f64)
                .collect(),
            Precision::F64 => bytemuck::cast_slice::<u8, f64>(&raw).to_vec(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parity_module_parses_and_validates() {
        for precision in [Precision::F32, Precision::F64] {
            let config = KernelConfig {
                precision,
                modes: 5,
                top_k: 1,
                beams: true,
            };
            let source = parity_source(&config);
            let module = naga::front::wgsl::parse_str(&source)
                .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
            let mut caps = naga::valid::Capabilities::default();
            if precision == Precision::F64 {
                caps |= naga::valid::Capabilities::FLOAT64;
            }
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps)
                .validate(&module)
                .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
        }
    }
}

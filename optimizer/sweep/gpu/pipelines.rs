//! The compiled kernels: one shader module per configuration, and the sweep pipelines
//! specialised by override constants (cable model, device, sampling, objective, field).

use super::super::backend::SweepError;
use super::super::job::{Sampling, SweepJob};
use super::GpuBackend;
use super::prelude::{
    DEVICE_TMD, DEVICE_VISCOUS, ENDS_CLAMPED, ENDS_HINGED, ENDS_MIXED, KernelConfig, SAMPLING_GRID,
    SAMPLING_RANDOM, merge_source, sweep_source,
};
use crate::model::ClosedKind;
use crate::model::Ends;

/// What the sweep pipelines are specialised for beyond the source: override constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct Specialisation {
    device: u32,
    /// The bending cables' ends, where all are alike (lavapipe runs both forms otherwise).
    ends: u32,
    sampling: u32,
    objective_min: bool,
    /// Whether any cable carries a dashpot beside the device (its code is compiled out
    /// otherwise: lavapipe runs both sides of a uniform branch).
    dashpot: bool,
    /// Whether any viscous damper sits on a flexible support (likewise).
    support: bool,
}

/// The compiled kernels of one configuration.
pub(super) struct Kernels {
    pub config: KernelConfig,
    pub special: Specialisation,
    pub module: wgpu::ShaderModule,
    /// Sweep pipelines by (MODEL, WRITE_FIELD): (first pass, deferred pass), built on first use.
    pub sweep:
        std::collections::HashMap<(u32, bool), (wgpu::ComputePipeline, wgpu::ComputePipeline)>,
    pub merge: wgpu::ComputePipeline,
}

impl GpuBackend {
    /// The kernel configuration and pipeline specialisation a job needs.
    pub(super) fn specialisation(&self, job: &SweepJob) -> (KernelConfig, Specialisation) {
        let config = KernelConfig {
            precision: self.precision,
            modes: job.modes,
            top_k: job.top_k.max(1),
            beams: job.grid.has_bending(),
        };
        let special = Specialisation {
            device: match job.grid.device {
                ClosedKind::Tmd => DEVICE_TMD,
                ClosedKind::Viscous => DEVICE_VISCOUS,
            },
            ends: match job.grid.common_ends() {
                Some(Ends::Clamped) => ENDS_CLAMPED,
                Some(Ends::Hinged) => ENDS_HINGED,
                None => ENDS_MIXED,
            },
            sampling: match job.sampling {
                Sampling::Grid => SAMPLING_GRID,
                Sampling::Random { .. } => SAMPLING_RANDOM,
            },
            objective_min: job.objective.is_min(),
            dashpot: job.grid.has_dashpots(),
            support: job.grid.has_supports(),
        };
        (config, special)
    }

    pub(super) fn ensure_kernels(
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
            // a bit mask cleared bit by bit), and on a software renderer the counter costs in
            // every masked iteration (docs/tuning-notes.md).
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
    pub(super) fn ensure_pipeline(&mut self, model: u32, field: bool) -> Result<(), SweepError> {
        let kernels = self.kernels.as_mut().expect("kernels built");
        if kernels.sweep.contains_key(&(model, field)) {
            return Ok(());
        }
        let sp = kernels.special;
        let constants = [
            ("MODEL", model as f64),
            ("DEVICE_KIND", sp.device as f64),
            ("ENDS", sp.ends as f64),
            ("SAMPLING", sp.sampling as f64),
            ("OBJECTIVE_MIN", if sp.objective_min { 1.0 } else { 0.0 }),
            ("WRITE_FIELD", if field { 1.0 } else { 0.0 }),
            ("DASHPOTS", if sp.dashpot { 1.0 } else { 0.0 }),
            ("SUPPORTS", if sp.support { 1.0 } else { 0.0 }),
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
}

//! Choosing the sweep backend. `auto` picks by the adapter and the work, and says on stderr
//! what it picked and why:
//! - a hardware GPU for sweeps of at least [`AUTO_GPU_MIN_POINTS`] points (below that the CPU
//!   is done before a pipeline is compiled);
//! - a software renderer (lavapipe, llvmpipe: the CPU itself, about twice the CPU backend's
//!   speed at best, after seconds of shader compilation) only for sweeps of at least
//!   [`AUTO_SOFTWARE_MIN_POINTS`] points;
//! - the CPU otherwise, and whenever no GPU is usable.

use super::args::BackendChoice;
use super::error::CliError;
use crate::sweep::gpu::GpuBackend;
use crate::sweep::{BackendInfo, CpuBackend, Precision, SweepBackend};

/// The smallest sweep `auto` gives a hardware GPU.
pub const AUTO_GPU_MIN_POINTS: u64 = 1 << 16;
/// The smallest sweep `auto` gives a software renderer.
pub const AUTO_SOFTWARE_MIN_POINTS: u64 = 1 << 25;

/// The backend a `--backend` choice gives for a sweep of `points` evaluations (unknown:
/// `auto` takes any usable GPU).
pub fn select(
    choice: BackendChoice,
    precision: Option<Precision>,
    points: Option<u64>,
) -> Result<Box<dyn SweepBackend>, CliError> {
    select_for(choice, precision, points, None)
}

/// [`select`] for work the GPU kernels may not run: `unsupported` says why not (`auto` then
/// takes the CPU and says so; `gpu` fails with the reason).
pub fn select_for(
    choice: BackendChoice,
    precision: Option<Precision>,
    points: Option<u64>,
    unsupported: Option<&str>,
) -> Result<Box<dyn SweepBackend>, CliError> {
    let cpu = || -> Box<dyn SweepBackend> {
        Box::new(CpuBackend::new(precision.unwrap_or(Precision::F64)))
    };
    if let Some(why) = unsupported {
        return match choice {
            BackendChoice::Gpu => Err(CliError::Input(format!("--backend gpu: {why}"))),
            BackendChoice::Auto => {
                eprintln!("cabledamp: --backend auto: the CPU backend ({why})");
                Ok(cpu())
            }
            BackendChoice::Cpu => Ok(cpu()),
        };
    }
    match choice {
        BackendChoice::Cpu => Ok(cpu()),
        BackendChoice::Gpu => {
            let gpu = GpuBackend::new(precision.unwrap_or(Precision::F32))
                .map_err(|e| CliError::Input(format!("--backend gpu: {e}")))?;
            Ok(Box::new(gpu))
        }
        BackendChoice::Auto => match GpuBackend::new(precision.unwrap_or(Precision::F32)) {
            Ok(gpu) => {
                let adapter = gpu.info().adapter.unwrap_or_default();
                let (kind, min) = if gpu.is_software() {
                    ("a software renderer", AUTO_SOFTWARE_MIN_POINTS)
                } else {
                    ("a GPU", AUTO_GPU_MIN_POINTS)
                };
                match points {
                    Some(n) if n < min => {
                        eprintln!(
                            "cabledamp: --backend auto: the CPU backend ({n} points; {adapter} is {kind}, worth its shader compilation from {min} points)"
                        );
                        Ok(cpu())
                    }
                    _ => {
                        eprintln!("cabledamp: --backend auto: GPU adapter {adapter} ({kind})");
                        Ok(Box::new(gpu))
                    }
                }
            }
            Err(e) => {
                eprintln!("cabledamp: --backend auto: no usable GPU ({e}); using the CPU backend");
                Ok(cpu())
            }
        },
    }
}

/// A backend in words for a summary or a report: `cpu (f64)`, `gpu (f32, ADAPTER)`.
pub fn describe(info: &BackendInfo) -> String {
    format!(
        "{} ({}{})",
        info.backend,
        info.precision.name(),
        info.adapter
            .as_ref()
            .map(|a| format!(", {a}"))
            .unwrap_or_default()
    )
}

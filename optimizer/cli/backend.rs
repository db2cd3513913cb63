//! Choosing the sweep backend: `auto` says on stderr what it picked and why.

use super::args::BackendChoice;
use super::error::CliError;
use crate::sweep::gpu::GpuBackend;
use crate::sweep::{CpuBackend, Precision, SweepBackend};

/// The backend a `--backend` choice gives.
pub fn select(
    choice: BackendChoice,
    precision: Option<Precision>,
) -> Result<Box<dyn SweepBackend>, CliError> {
    match choice {
        BackendChoice::Cpu => Ok(Box::new(CpuBackend::new(
            precision.unwrap_or(Precision::F64),
        ))),
        BackendChoice::Gpu => {
            let gpu = GpuBackend::new(precision.unwrap_or(Precision::F32))
                .map_err(|e| CliError::Input(format!("--backend gpu: {e}")))?;
            Ok(Box::new(gpu))
        }
        BackendChoice::Auto => match GpuBackend::new(precision.unwrap_or(Precision::F32)) {
            Ok(gpu) => {
                let info = gpu.info();
                eprintln!(
                    "cabledamp: --backend auto: GPU adapter {}{}",
                    info.adapter.as_deref().unwrap_or("?"),
                    if gpu.is_software() {
                        " (a software renderer)"
                    } else {
                        ""
                    }
                );
                Ok(Box::new(gpu))
            }
            Err(e) => {
                eprintln!("cabledamp: --backend auto: no usable GPU ({e}); using the CPU backend");
                Ok(Box::new(CpuBackend::new(
                    precision.unwrap_or(Precision::F64),
                )))
            }
        },
    }
}

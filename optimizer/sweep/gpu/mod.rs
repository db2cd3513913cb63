//! The GPU backend: the WGSL kernels under `shaders/` through wgpu. Every wgpu call lives in
//! this module (its API moves between releases).

mod backend;
mod context;
pub mod prelude;

pub use backend::{GpuBackend, Schedule};

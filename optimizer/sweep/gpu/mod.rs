//! The GPU backend: the WGSL kernels under `shaders/` through wgpu. Every wgpu call lives in
//! this module (its API moves between releases). What the host and the kernels share is
//! generated from Rust ([`prelude`]); the host side is split by what it does: opening the
//! device (`context`), compiling the pipelines (`pipelines`), the buffers (`buffers`), the
//! chunk arithmetic (`schedule`, pure and unit-tested), recording a chunk (`dispatch`),
//! reading it back (`readback`), and the [`crate::sweep::SweepBackend`] impl (`backend`).

mod backend;
mod buffers;
mod context;
mod dispatch;
pub mod parity;
mod pipelines;
pub mod prelude;
mod readback;
mod schedule;

pub use backend::NO_INTRINSIC;
pub use schedule::Schedule;

use super::backend::Precision;

/// The wgpu backend (its methods live in the submodules, which share its fields).
pub struct GpuBackend {
    ctx: context::GpuContext,
    precision: Precision,
    kernels: Option<pipelines::Kernels>,
    buffers: Option<buffers::Buffers>,
    /// The schedule new kernels start from, and the one in use.
    initial: Schedule,
    schedule: Schedule,
    /// Chunks rerun because the driver cut an invocation's loops short.
    reruns: u64,
}

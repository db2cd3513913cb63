//! The narrow trait both backends implement, and what they report about themselves.

use super::job::SweepJob;
use super::point::MAX_MODES;
use super::reduce::Reduction;

/// Float precision of a backend.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// 32-bit.
    F32,
    /// 64-bit.
    F64,
}

impl Precision {
    /// Both precisions.
    pub const ALL: [Precision; 2] = [Precision::F32, Precision::F64];

    /// The precision a name ("f32", "f64") stands for.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// "f32" or "f64".
    pub fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }
}

/// What a backend is.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BackendInfo {
    /// "cpu" or "gpu".
    pub backend: &'static str,
    /// The GPU adapter's name; `None` on the CPU.
    pub adapter: Option<String>,
    /// Float precision.
    pub precision: Precision,
}

/// Why a backend cannot run a sweep.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// No GPU adapter was found.
    #[error("no GPU adapter: {0}")]
    NoAdapter(String),
    /// The adapter lacks a feature the sweep needs.
    #[error("the GPU adapter `{adapter}` lacks {feature}")]
    MissingFeature {
        /// Adapter name.
        adapter: String,
        /// The feature.
        feature: &'static str,
    },
    /// A device limit would be exceeded.
    #[error("GPU limit exceeded: {0}")]
    Limit(String),
    /// The device reported an error.
    #[error("GPU error: {0}")]
    Device(String),
}

/// The per-point values a field export writes (f64 whatever the backend's precision).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldPoint {
    /// Objective (−∞ for a failed point).
    pub objective: f64,
    /// Status code.
    pub status: u32,
    /// ζ per mode index (0 = damper mode).
    pub zeta: [f64; MAX_MODES + 1],
    /// |S| per mode index.
    pub freq: [f64; MAX_MODES + 1],
}

/// A sweep backend: evaluates contiguous chunks of a job's points.
pub trait SweepBackend {
    /// What this backend is.
    fn info(&self) -> BackendInfo;
    /// How many points it prefers per chunk (with or without per-point output).
    fn chunk_points(&self, job: &SweepJob, field: bool) -> u64;
    /// One-time setup for a job (kernel compilation, buffers), kept out of the timed part.
    fn prepare(&mut self, _job: &SweepJob, _field: bool) -> Result<(), SweepError> {
        Ok(())
    }
    /// Evaluates points `start .. start + count`; appends per-point values to `field` in index
    /// order when given.
    fn run_chunk(
        &mut self,
        job: &SweepJob,
        start: u64,
        count: u64,
        field: Option<&mut Vec<FieldPoint>>,
    ) -> Result<Reduction, SweepError>;
}

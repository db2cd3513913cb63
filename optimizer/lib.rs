//! cabledamp: design of tuned-mass (TMD-MR) and viscous dampers for the stay cables of
//! cable-stayed bridges.
//!
//! The modules, in the order data flows through `run` ([`numerics`], the scalar methods every
//! stage shares, below them all):
//! - [`model`]: the physics, the one reference implementation every backend mirrors: devices
//!   as impedances, the characteristic functions (T) and (S) (`model/characteristic.rs`),
//!   bare-cable roots, physical cable data, the objective a design is scored by, the forced
//!   response and mode shapes, and an independent Galerkin model for cross-checks;
//! - [`roots`]: the verified complex root finder, labelling and continuation (CPU, f64);
//! - [`amplitude`]: damping against amplitude of a nonlinear (MR, friction) element by
//!   equivalent linearisation, on the root finder;
//! - [`case`]: case files (TOML) checked into a typed case, whole bridges, and the input
//!   rules flags and case files share;
//! - [`design`]: the design a case describes, its tension scenarios, nondimensional and
//!   physical;
//! - [`sweep`]: design grids evaluated point by point on the CPU (rayon) or the GPU (wgpu,
//!   `shaders/`; the grid is decoded on the device from point indices, `sweep/job.rs`);
//! - [`refine`]: the clarabel-based trust-region refinement and the `run` pipeline;
//! - [`study`]: the design charts and the dissertation's study regenerated, on the sweep and
//!   the refinement;
//! - [`simulate`]: the time-domain model of a cable with its damper and MR element, and the
//!   semi-active control laws;
//! - [`export`]: the result document, the fabrication specification and its plots;
//! - [`identify`]: from measurement to model: the tension (and bending stiffness) from
//!   measured frequencies on the exact models, modal identification of a free decay and
//!   the acceptance check of an installed damper;
//! - [`cli`]: the command-line front end.
//!
//! The equations and conventions are those of `docs/model.md` (Wu 2006, with the classic
//! literature).

pub mod amplitude;
pub mod case;
pub mod cli;
pub mod design;
pub mod export;
pub mod identify;
pub mod model;
pub mod numerics;
pub mod refine;
pub mod roots;
pub mod simulate;
pub mod study;
pub mod sweep;

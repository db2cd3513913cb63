//! cabledamp: design of tuned-mass (TMD-MR) and viscous dampers for the stay cables of
//! cable-stayed bridges.
//!
//! The data flow, one module each:
//! - [`model`]: the physics (devices as impedances, the characteristic functions (T) and (S),
//!   bare-cable roots, physical cable data, and an independent Galerkin model);
//! - [`roots`]: the verified complex root finder, labelling and continuation;
//! - [`cli`]: the command-line front end.
//!
//! The equations and conventions are those of `MODEL.md` (Wu 2006, with the classic
//! literature).

pub mod case;
pub mod cli;
pub mod export;
pub mod model;
pub mod refine;
pub mod roots;
pub mod sweep;

//! From measurement to model (docs/model.md §13): the cable's tension, and its bending
//! stiffness, from measured natural frequencies on the exact models ([`tension`]).

pub mod tension;

pub use tension::{TensionError, TensionFit, TensionRequest, identify_tension};

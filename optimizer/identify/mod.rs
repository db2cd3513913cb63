//! From measurement to model (docs/model.md §13): the cable's tension, and its bending
//! stiffness, from measured natural frequencies on the exact models ([`tension`]); modal
//! frequencies and damping from a free-decay record ([`decay`], on [`record`] and
//! [`signal`]) or an ambient one ([`ssi`]), and the acceptance check of an installed damper
//! against its design ([`acceptance`]) (§13); an MR damper's model fitted to its test loops
//! ([`loops`], [`mr`]) (§14).

pub mod acceptance;
pub mod decay;
pub mod loops;
pub mod mr;
pub mod record;
pub mod signal;
pub mod ssi;
pub mod tension;

pub use decay::{DecayRequest, IdentifiedMode, free_decay};
pub use record::{Record, read_csv};
pub use tension::{TensionError, TensionFit, TensionRequest, identify_tension};

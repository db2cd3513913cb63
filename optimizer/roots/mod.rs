//! Complex root finding on the characteristic functions: Newton with deflation, the
//! argument-principle count that proves no root was missed, the labelling rule, and
//! continuation of a root along a parameter path. Pure CPU, f64.

pub mod argument;
pub mod continuation;
pub mod label;
pub mod newton;
pub mod solve;

pub use argument::{CountError, Rect, count_in_bands, count_in_circle};
pub use continuation::{Branch, ContinuationError, ContinuationOptions, follow_param, follow_path};
pub use label::{
    Label, Labelled, damping_ratio, label_beside_dashpot, label_closed, label_roots, label_system,
};
pub use newton::{Deflation, NewtonOptions, NewtonOutcome, newton};
pub use solve::{BandCheck, Modal, Mode, ModeStatus, Spectrum, screen_modes, solve_modes};

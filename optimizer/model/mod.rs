//! Physics: devices as impedances, the characteristic functions, cable data.

pub mod bare;
pub mod beam;
pub mod beam_field;
pub mod characteristic;
pub mod complex;
pub mod device;
pub mod forced;
pub mod galerkin;
pub mod limits;
pub mod math;
pub mod modal_cable;
pub mod mr;
pub mod network;
pub mod objective;
pub mod physical;
pub mod real;
pub mod string_basis;
pub mod system;
pub mod var;

pub use bare::{
    BareMode, Symmetry, bare_modes, beam_frequency, irvine_symmetric_root, main_krenk_zeta,
    pinned_frequency,
};
pub use beam::Ends;
pub use characteristic::{
    CableModel, CharValue, Characteristic, Closed, Dashpot, Param, Terms, sag_terms, sag_weights,
    taut_terms,
};
pub use complex::{Complex, scaled_sinh_cosh};
pub use device::{ClosedKind, Device, DeviceKind, Impedance};
pub use objective::{Objective, ObjectiveKind, Piece};
pub use physical::{
    CableProperties, GRAVITY_M_S2, PhysicalTmd, viscous_coef_from_physical,
    viscous_coefficient_n_s_per_m,
};
pub use real::Real;
pub use system::{Attached, System, SystemError};
pub use var::VarName;

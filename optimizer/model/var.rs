//! The one name of a design variable: a device's nondimensional parameter in the case file,
//! the sweep grid, the refinement, the result and the closed forms' derivatives
//! ([`super::Device::impedance_partial`], [`super::Param`]).

use std::fmt;

/// A nondimensional design variable: the one name of a device's parameter in the case, the
/// sweep grid, the refinement, the result and the closed forms (its key is the case file's
/// field).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VarName {
    /// r = x/L.
    Position,
    /// μ = M/(mL) of a TMD.
    MassRatio,
    /// b/(mL) of a tuned inerter.
    InertanceRatio,
    /// ν = ω_d/ω0 of a TMD or tuned inerter.
    FreqRatio,
    /// η of a TMD or tuned inerter.
    DampingRatio,
    /// ξ_v = C_v/(2mLω0) of a viscous damper.
    ViscousCoef,
    /// A viscous damper's support stiffness k_s·L/T.
    SupportStiffness,
    /// A viscous damper's parallel stiffness k_p·L/T.
    ParallelStiffness,
    /// A spring's k·L/T.
    Stiffness,
}

impl VarName {
    /// The case-file (and JSON) name.
    pub fn key(self) -> &'static str {
        match self {
            VarName::Position => "position",
            VarName::MassRatio => "mass_ratio",
            VarName::InertanceRatio => "inertance_ratio",
            VarName::FreqRatio => "freq_ratio",
            VarName::DampingRatio => "damping_ratio",
            VarName::ViscousCoef => "viscous_coef",
            VarName::SupportStiffness => "support_stiffness",
            VarName::ParallelStiffness => "parallel_stiffness",
            VarName::Stiffness => "stiffness",
        }
    }
}

impl fmt::Display for VarName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

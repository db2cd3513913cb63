//! The typed, checked case: what [`super::validate`] turns a case file into, and what the
//! rest of the program reads (nothing downstream sees the raw TOML).

use crate::model::mr::MrModel;
use crate::model::{CableProperties, ClosedKind, Ends};
use std::fmt;

/// One problem in a case file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Dotted path of the field (`design.position`), or `file` for the whole file.
    pub path: String,
    /// What is wrong, with the value.
    pub message: String,
}

/// Everything wrong with a case file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct CaseError {
    /// The file (or "<built-in>").
    pub file: String,
    /// The problems, in file order.
    pub problems: Vec<Problem>,
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.problems.len();
        write!(
            f,
            "{}: {} problem{}",
            self.file,
            n,
            if n == 1 { "" } else { "s" }
        )?;
        for p in &self.problems {
            write!(f, "\n  {}: {}", p.path, p.message)?;
        }
        Ok(())
    }
}

/// The cable of a case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CaseCable {
    /// Physical data.
    Physical(CableProperties),
    /// λ² (and ω0 for Hz) only.
    Nondimensional {
        /// Irvine's λ².
        lambda2: f64,
        /// ω0, rad/s.
        omega0_rad_s: Option<f64>,
    },
}

impl CaseCable {
    /// λ² at a tension factor (the nondimensional cable scales as λ² ∝ T⁻³).
    pub fn lambda2_at(&self, factor: f64) -> f64 {
        match self {
            CaseCable::Physical(c) => c.with_tension(c.tension_n * factor).lambda2(),
            CaseCable::Nondimensional { lambda2, .. } => lambda2 / factor.powi(3),
        }
    }
    /// ω0 at a tension factor (ω0 ∝ √T).
    pub fn omega0_at(&self, factor: f64) -> Option<f64> {
        match self {
            CaseCable::Physical(c) => Some(c.omega0_rad_s() * factor.sqrt()),
            CaseCable::Nondimensional { omega0_rad_s, .. } => {
                omega0_rad_s.map(|w| w * factor.sqrt())
            }
        }
    }
    /// The physical data, if given.
    pub fn physical(&self) -> Option<&CableProperties> {
        match self {
            CaseCable::Physical(c) => Some(c),
            CaseCable::Nondimensional { .. } => None,
        }
    }
}

/// How a case gives the cable's bending stiffness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rigidity {
    /// EI, N·m² (a physical cable).
    Flexural(f64),
    /// ξ = L√(T/EI) at the nominal tension.
    Xi(f64),
}

/// The cable's bending stiffness: a tensioned beam (docs/model.md §10), modelled taut.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaseBending {
    /// EI or ξ.
    pub rigidity: Rigidity,
    /// The end conditions.
    pub ends: Ends,
}

impl CaseBending {
    /// ξ at a tension factor: L√(f·T/EI), or the given ξ times √f.
    pub fn xi_at(&self, cable: &CaseCable, factor: f64) -> f64 {
        match (self.rigidity, cable) {
            (Rigidity::Flexural(ei), CaseCable::Physical(c)) => {
                c.length_m * (c.tension_n * factor / ei).sqrt()
            }
            (Rigidity::Xi(xi), _) => xi * factor.sqrt(),
            (Rigidity::Flexural(_), CaseCable::Nondimensional { .. }) => {
                unreachable!("validation gives EI only with physical data")
            }
        }
    }
    /// EI, N·m², of a physical cable.
    pub fn flexural_rigidity_n_m2(&self, cable: &CaseCable) -> Option<f64> {
        match (self.rigidity, cable) {
            (Rigidity::Flexural(ei), _) => Some(ei),
            (Rigidity::Xi(xi), CaseCable::Physical(c)) => {
                Some(c.length_m.powi(2) * c.tension_n / (xi * xi))
            }
            (Rigidity::Xi(_), CaseCable::Nondimensional { .. }) => None,
        }
    }
}

pub use crate::model::VarName;

/// Fixed or free between bounds (nondimensional).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VarSpec {
    /// Fixed.
    Fixed(f64),
    /// Free in [lo, hi].
    Free {
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
}

impl VarSpec {
    /// Whether the optimiser moves it.
    pub fn is_free(&self) -> bool {
        matches!(self, VarSpec::Free { .. })
    }
    /// The value (fixed) or the middle of the range.
    pub fn nominal(&self) -> f64 {
        match *self {
            VarSpec::Fixed(v) => v,
            VarSpec::Free { lo, hi } => 0.5 * (lo + hi),
        }
    }
}

/// One design variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignVar {
    /// Which.
    pub name: VarName,
    /// Fixed or free.
    pub spec: VarSpec,
}

/// The damping criterion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Requirement {
    /// The Scruton number it came from, if any.
    pub scruton: Option<f64>,
    /// ζ every listed mode must reach.
    pub zeta: f64,
}

/// Limits on the device's motion at the design amplitude (`[requirement] max_stroke_m`,
/// `max_force_n`): constraints of the sweep ranking and of the refinement, taken in every
/// target cable mode (the objective's) and every tension scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionLimits {
    /// The cable's amplitude at each mode's antinode the limits hold at, m
    /// (`spec.design_amplitude_m`, else the cable's diameter).
    pub amplitude_m: f64,
    /// Largest stroke amplitude of the damper (the TMD mass against the cable, or the
    /// dashpot's), m.
    pub max_stroke_m: Option<f64>,
    /// Largest force amplitude of the dashpot (the MR element), C·ω·stroke, N.
    pub max_force_n: Option<f64>,
}

/// Which backend the sweep stage uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BackendPreference {
    /// A GPU if usable.
    Auto,
    /// The GPU.
    Gpu,
    /// The CPU.
    Cpu,
}

/// Refinement settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
    /// Iterations per candidate.
    pub max_iterations: usize,
    /// Predicted-improvement tolerance.
    pub tolerance: f64,
    /// Initial trust radius (fraction of each range).
    pub trust_radius: f64,
}

/// Inputs of the specification.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecSettings {
    /// Design cable amplitude at the antinode of the first target mode, m.
    pub design_amplitude_m: Option<f64>,
    /// Passive part C0 of the MR element, N·s/m.
    pub mr_passive_n_s_per_m: f64,
    /// The cable's own damping c̄ = c/(mω0) in the forced response.
    pub cable_damping: f64,
}

/// The MR element of a case (`[mr]`).
#[derive(Clone, Debug, PartialEq)]
pub struct MrSettings {
    /// The force law; None: a viscous element with the design's coefficient.
    pub model: Option<MrModel>,
    /// The current levels the amplitude study and `simulate` use, A (at least one).
    pub currents_a: Vec<f64>,
    /// The motion the law was fitted to (`identify mr` writes it): beyond, it extrapolates.
    pub fitted: Option<FittedMotion>,
}

/// The largest motion of the test records an element was fitted to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FittedMotion {
    /// Peak stroke velocity, m/s.
    pub max_velocity_m_s: f64,
    /// Stroke amplitude, m.
    pub max_stroke_m: f64,
}

/// A checked one-device case: the checked file ([`super::CheckedFile`]: the cable and every
/// section, read once by the one reader) with its one device as the closed forms take it. The
/// file's `devices` is that device's one template.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The file: cable, sections and the device's template.
    pub file: super::CheckedFile,
    /// The device.
    pub device: ClosedKind,
    /// Design variables in sweep-slot order (TMD: r1, μ, ν, η; viscous: r1, ξ_v).
    pub vars: Vec<DesignVar>,
}

impl Case {
    /// ξ and the ends at a tension factor, if the cable bends.
    pub fn bending_at(&self, factor: f64) -> Option<(f64, Ends)> {
        let f = &self.file;
        f.bending.map(|b| (b.xi_at(&f.cable, factor), b.ends))
    }
    /// A variable by name.
    pub fn var(&self, name: VarName) -> Option<&DesignVar> {
        self.vars.iter().find(|v| v.name == name)
    }
    /// The free variables, in order.
    pub fn free(&self) -> impl Iterator<Item = &DesignVar> {
        self.vars.iter().filter(|v| v.spec.is_free())
    }
}

//! The case-file format (TOML) as written by users and tools. Field names are a contract:
//! units in the names, `deny_unknown_fields` everywhere. [`super::validate`] turns a
//! [`CaseFile`] into a checked [`super::Case`].

use serde::Deserialize;

/// A whole case file.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// A short name for reports (default: the file name).
    pub name: Option<String>,
    /// Free text.
    pub description: Option<String>,
    /// The cable.
    pub cable: Option<CableSection>,
    /// Air.
    pub environment: Option<EnvironmentSection>,
    /// The device kind.
    pub device: Option<DeviceSection>,
    /// Design variables: fixed values or `[lo, hi]` bounds.
    pub design: Option<DesignSection>,
    /// What to optimise.
    pub objective: Option<ObjectiveSection>,
    /// Tension scenarios.
    pub robust: Option<RobustSection>,
    /// The damping criterion.
    pub requirement: Option<RequirementSection>,
    /// Sweep stage settings.
    pub sweep: Option<SweepSection>,
    /// Refinement settings.
    pub solver: Option<SolverSection>,
    /// Hardware sizing inputs for the specification.
    pub spec: Option<SpecSection>,
    /// The MR element's force law (amplitude-dependent damping, `simulate`).
    pub mr: Option<MrSection>,
}

/// `[cable]`: physical data, or `lambda2` (and optionally `omega0_rad_s`) alone.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableSection {
    /// Chord length L, m.
    pub length_m: Option<f64>,
    /// Mass per unit length, kg/m.
    pub mass_per_m: Option<f64>,
    /// Chord tension T, N.
    pub tension_n: Option<f64>,
    /// Horizontal tension H, N (instead of `tension_n`).
    pub horizontal_tension_n: Option<f64>,
    /// Axial stiffness EA, N.
    pub axial_stiffness_n: Option<f64>,
    /// Young's modulus E, Pa (with `area_m2`).
    pub youngs_modulus_pa: Option<f64>,
    /// Steel area A, m².
    pub area_m2: Option<f64>,
    /// Chord inclination, degrees.
    pub inclination_deg: Option<f64>,
    /// Outer diameter D, m.
    pub diameter_m: Option<f64>,
    /// Irvine's λ² of a nondimensional cable.
    pub lambda2: Option<f64>,
    /// ω0 of a nondimensional cable, rad/s (for frequencies in Hz).
    pub omega0_rad_s: Option<f64>,
    /// Flexural rigidity EI, N·m²: the cable is a tensioned beam (physical cables; with `ends`).
    pub flexural_rigidity_n_m2: Option<f64>,
    /// The bending parameter ξ = L√(T/EI) instead of `flexural_rigidity_n_m2` (with `ends`).
    pub bending_xi: Option<f64>,
    /// The beam's ends, "clamped" or "hinged" (required with bending).
    pub ends: Option<String>,
    /// Intrinsic (mass-proportional) cable damping, as the bare cable's mode-1 ζ at the
    /// nominal tension (default 0).
    pub intrinsic_damping_ratio: Option<f64>,
}

/// `[environment]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSection {
    /// Air density, kg/m³ (default [`DEFAULT_AIR_DENSITY`](super::rules::DEFAULT_AIR_DENSITY)).
    pub air_density: Option<f64>,
}

/// `[device]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeviceSection {
    /// `"tmd"` or `"viscous"`.
    pub kind: Option<String>,
}

/// A design variable: a fixed number or `[lo, hi]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum VarValue {
    /// Fixed.
    Fixed(f64),
    /// Free between bounds.
    Range(Vec<f64>),
}

/// `[design]`: each variable in nondimensional or physical form, not both.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSection {
    /// r1 = x/L.
    pub position: Option<VarValue>,
    /// Distance from the lower anchorage, m.
    pub position_m: Option<VarValue>,
    /// μ = M/(mL).
    pub mass_ratio: Option<VarValue>,
    /// TMD mass M, kg.
    pub mass_kg: Option<VarValue>,
    /// ν = ω_d/ω0.
    pub freq_ratio: Option<VarValue>,
    /// TMD spring rate K, N/m.
    pub stiffness_n_per_m: Option<VarValue>,
    /// η = C/(2Mω_d).
    pub damping_ratio: Option<VarValue>,
    /// ξ_v = C_v/(2mLω0).
    pub viscous_coef: Option<VarValue>,
    /// Dashpot coefficient C (TMD) or C_v (viscous), N·s/m.
    pub damping_n_s_per_m: Option<VarValue>,
}

/// `[objective]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectiveSection {
    /// `"max-min-damping"`, `"weighted-damping"` or `"min-mass"`.
    pub kind: Option<String>,
    /// Mode numbers (0 = the damper mode).
    pub modes: Option<Vec<i64>>,
    /// Weights, one per listed mode.
    pub weights: Option<Vec<f64>>,
}

/// Tension factors: a list, or `{ from, to, count }`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Factors {
    /// Explicit list.
    List(Vec<f64>),
    /// Evenly spaced.
    Range {
        /// First factor.
        from: f64,
        /// Last factor.
        to: f64,
        /// How many.
        count: i64,
    },
}

/// `[robust]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustSection {
    /// Cable tension factors of the scenarios.
    pub tension_factors: Option<Factors>,
    /// Re-choose the MR damping ratio per scenario (TMD only).
    pub adaptive_damping: Option<bool>,
}

/// `[requirement]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RequirementSection {
    /// Scruton number Sc = mζ/(ρ_air D²) every listed mode must reach (default [`DEFAULT_SCRUTON`](super::rules::DEFAULT_SCRUTON)).
    pub scruton: Option<f64>,
    /// Or the damping ratio directly (nondimensional cables).
    pub damping_ratio: Option<f64>,
    /// Largest damper stroke amplitude at the design amplitude, m.
    pub max_stroke_m: Option<f64>,
    /// Largest damper (MR element) force amplitude at the design amplitude, N.
    pub max_force_n: Option<f64>,
}

/// `[sweep]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSection {
    /// Cable modes computed per design (default [`DEFAULT_MODES`](super::rules::DEFAULT_MODES), at least the highest listed).
    pub modes: Option<i64>,
    /// Grid values per free variable (default: about [`TARGET_EVALUATIONS`](crate::refine::pipeline::TARGET_EVALUATIONS)
    /// evaluations in all).
    pub resolution: Option<i64>,
    /// Candidates handed to the refinement (default [`DEFAULT_CANDIDATES`](super::rules::DEFAULT_CANDIDATES)).
    pub candidates: Option<i64>,
    /// `"auto"`, `"gpu"` or `"cpu"` (the command line overrides).
    pub backend: Option<String>,
}

/// `[solver]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSection {
    /// Trust-region iterations per candidate (default [`DEFAULT_MAX_ITERATIONS`](super::rules::DEFAULT_MAX_ITERATIONS)).
    pub max_iterations: Option<i64>,
    /// Stop when the predicted improvement falls below this (default [`DEFAULT_TOLERANCE`](super::rules::DEFAULT_TOLERANCE)).
    pub tolerance: Option<f64>,
    /// Initial trust radius, as a fraction of each variable's range (default [`DEFAULT_TRUST_RADIUS`](super::rules::DEFAULT_TRUST_RADIUS)).
    pub trust_radius: Option<f64>,
}

/// `[spec]`: inputs of the fabrication specification.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecSection {
    /// Design cable amplitude at the antinode of the first target mode, m (default: D).
    pub design_amplitude_m: Option<f64>,
    /// Passive viscous part C0 of the MR element, N·s/m (default [`DEFAULT_MR_PASSIVE_N_S_PER_M`](super::rules::DEFAULT_MR_PASSIVE_N_S_PER_M)).
    pub mr_passive_n_s_per_m: Option<f64>,
    /// The cable's own damping c̄ = c/(mω0) for the forced-response plot (default [`DEFAULT_CABLE_DAMPING`](super::rules::DEFAULT_CABLE_DAMPING)).
    pub cable_damping: Option<f64>,
}

/// `[mr]`: the MR element that takes the place of the design's dashpot (docs/model.md §11).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MrSection {
    /// `"viscous"`, `"bingham"` or `"bouc-wen"`.
    pub model: Option<String>,
    /// Viscous: C, N·s/m (default: the design's coefficient).
    pub coef_n_s_per_m: Option<f64>,
    /// Bingham: C0 at 0 A (or at every current), N·s/m.
    pub c0_n_s_per_m: Option<f64>,
    /// Bingham: C0's rise per ampere, N·s/(m·A).
    pub c0_n_s_per_m_per_a: Option<f64>,
    /// Bingham: F_y at 0 A (or at every current), N.
    pub yield_force_n: Option<f64>,
    /// Bingham: F_y's rise per ampere, N/A.
    pub yield_force_n_per_a: Option<f64>,
    /// Bingham: a table's currents, A, increasing (with `table_yield_force_n` and
    /// `table_c0_n_s_per_m` of the same length).
    pub table_current_a: Option<Vec<f64>>,
    /// Bingham: C0 per table current, N·s/m.
    pub table_c0_n_s_per_m: Option<Vec<f64>>,
    /// Bingham: F_y per table current, N.
    pub table_yield_force_n: Option<Vec<f64>>,
    /// Bouc–Wen: the parameter set (`"spencer-1997"`, the default).
    pub parameters: Option<String>,
    /// Bouc–Wen: forces and coefficients scaled by this (default 1).
    pub force_scale: Option<f64>,
    /// Bouc–Wen: command volts per ampere (default 1).
    pub volts_per_a: Option<f64>,
    /// The coil current, A, or a list of current levels.
    pub current_a: Option<VarValue>,
}

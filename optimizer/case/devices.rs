//! A case that optimises several devices on one cable: `[cable]`, up to four `[[devices]]`
//! whose parameters may be ranges (`position = [0.05, 0.5]`: free) and a case's optimisation
//! sections (`[objective]`, `[requirement]`, `[robust]`, `[sweep]`, `[solver]`, `[spec]`).
//!
//! The devices are read by [`super::system`] (the same fields as `modes --system`, ranges
//! allowed); the optimisation sections by the one-device validator, so that every objective,
//! requirement and setting means what it means for one device.

use super::system::DeviceTemplate;
use super::types::{
    BackendPreference, CaseBending, CaseCable, CaseError, MotionLimits, Problem, Requirement,
    SolverSettings, SpecSettings,
};
use crate::model::Objective;

/// A checked several-device case.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutCase {
    /// Name for reports.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// The cable.
    pub cable: CaseCable,
    /// The bare cable's mode-1 ζ of intrinsic damping (0: none).
    pub intrinsic_damping_ratio: f64,
    /// The cable's bending stiffness, if modelled (checked at every tension factor).
    pub bending: Option<CaseBending>,
    /// The devices, in file order, with their fixed and free parameters.
    pub devices: Vec<DeviceTemplate>,
    /// The objective (cable modes only).
    pub objective: Objective,
    /// The damping criterion, if any.
    pub requirement: Option<Requirement>,
    /// Tension factors of the scenarios.
    pub tension_factors: Vec<f64>,
    /// Cable modes computed per design.
    pub modes: usize,
    /// Grid values per free parameter (None: automatic).
    pub resolution: Option<usize>,
    /// Candidates refined.
    pub candidates: usize,
    /// Sweep backend preference.
    pub backend: BackendPreference,
    /// Refinement settings.
    pub solver: SolverSettings,
    /// Specification inputs.
    pub spec: SpecSettings,
    /// Stroke and force limits every device keeps in the objective's cable modes, in every
    /// scenario, at the design amplitude (`[requirement] max_stroke_m`, `max_force_n`).
    pub limits: Option<MotionLimits>,
}

/// Whether a case file's text lists `[[devices]]` (and so is a several-device case).
pub fn lists_devices(text: &str) -> bool {
    text.strip_prefix('\u{feff}')
        .unwrap_or(text)
        .parse::<toml::Table>()
        .is_ok_and(|t| t.contains_key("devices"))
}

/// Parses and checks a several-device case to optimise (at least one free parameter).
/// `source` names it in messages.
pub fn parse_layout_case(text: &str, source: &str) -> Result<LayoutCase, CaseError> {
    let case = parse_layout_design(text, source)?;
    if !case.devices.iter().any(DeviceTemplate::has_free) {
        return Err(CaseError {
            file: source.into(),
            problems: vec![Problem {
                path: "devices".into(),
                message: "every parameter is fixed: give at least one [lo, hi] range to optimise (a fixed configuration is for `spec`, `simulate`, `modes --system` and `frf --system`)".into(),
            }],
        });
    }
    Ok(case)
}

/// The cable modes a fixed configuration without an `[objective]` reports: 1 to this.
pub const DEFAULT_MODES: usize = super::validate::FIXED_OBJECTIVE_MODES;

/// Parses and checks a several-device case whose parameters may all be fixed: a fixed
/// configuration for `spec` and `simulate`, or a result's case read back. A fixed one
/// without an `[objective]` reports the weakest of cable modes 1 to [`DEFAULT_MODES`].
/// The one-device form (`[device]` + `[design]`) is read as a one-entry list.
pub fn parse_layout_design(text: &str, source: &str) -> Result<LayoutCase, CaseError> {
    let file = super::read(text, source, true)?;
    Ok(LayoutCase {
        name: file.name,
        description: file.description,
        cable: file.cable,
        intrinsic_damping_ratio: file.intrinsic_damping_ratio,
        bending: file.bending,
        devices: file.devices,
        objective: file.objective,
        requirement: file.requirement,
        tension_factors: file.tension_factors,
        modes: file.modes,
        resolution: file.resolution,
        candidates: file.candidates,
        backend: file.backend,
        solver: file.solver,
        spec: file.spec,
        limits: file.limits,
    })
}

/// Reads and checks a several-device case file to optimise.
pub fn load_layout_case(path: &std::path::Path) -> Result<LayoutCase, CaseError> {
    let (text, source) = super::read_case_file(path)?;
    parse_layout_case(&text, &source)
}

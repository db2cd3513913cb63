//! A case that optimises several devices on one cable: `[cable]`, up to four `[[devices]]`
//! whose parameters may be ranges (`position = [0.05, 0.5]`: free) and a case's optimisation
//! sections (`[objective]`, `[requirement]`, `[robust]`, `[sweep]`, `[solver]`, `[spec]`).
//!
//! The devices are read by [`super::system`] (the same fields as `modes --system`, ranges
//! allowed); the optimisation sections by the one-device validator, so that every objective,
//! requirement and setting means what it means for one device.

use super::system::{DeviceTemplate, read_devices};
use super::types::{
    BackendPreference, CaseBending, CaseCable, CaseError, MotionLimits, Problem, Requirement,
    SolverSettings, SpecSettings,
};
use crate::model::{Objective, ObjectiveKind};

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
pub const DEFAULT_MODES: usize = 3;

/// Parses and checks a several-device case whose parameters may all be fixed: a fixed
/// configuration for `spec` and `simulate`, or a result's case read back. A fixed one
/// without an `[objective]` reports the weakest of cable modes 1 to [`DEFAULT_MODES`].
pub fn parse_layout_design(text: &str, source: &str) -> Result<LayoutCase, CaseError> {
    let file = read_devices(text, source, true)?;
    let mut table = file.table.clone();
    table.remove("devices");
    let fixed = !file.templates.iter().any(DeviceTemplate::has_free);
    if fixed && !table.contains_key("objective") {
        // A fixed configuration reports the weakest of the first cable modes (a case to
        // optimise must say what for).
        let mut objective = toml::Table::new();
        objective.insert("kind".into(), toml::Value::String("max-min-damping".into()));
        objective.insert(
            "modes".into(),
            toml::Value::Array(
                (1..=DEFAULT_MODES)
                    .map(|n| toml::Value::Integer(n as i64))
                    .collect(),
            ),
        );
        table.insert("objective".into(), toml::Value::Table(objective));
    }
    // A stand-in one-device design lets the one-device validator read the optimisation
    // sections (a TMD with a free mass allows every objective kind); nothing of it is kept.
    let mut device = toml::Table::new();
    device.insert("kind".into(), toml::Value::String("tmd".into()));
    table.insert("device".into(), toml::Value::Table(device));
    let mut design = toml::Table::new();
    design.insert("position".into(), toml::Value::Float(0.5));
    design.insert(
        "mass_ratio".into(),
        toml::Value::Array(vec![toml::Value::Float(0.01), toml::Value::Float(0.02)]),
    );
    design.insert("freq_ratio".into(), toml::Value::Float(1.0));
    design.insert("damping_ratio".into(), toml::Value::Float(0.1));
    table.insert("design".into(), toml::Value::Table(design));
    let text = toml::to_string(&table).expect("a TOML table serialises");
    let base = super::parse(&text, source)?;
    let mut problems = Vec::new();
    let mut fail = |path: &str, message: String| {
        problems.push(Problem {
            path: path.into(),
            message,
        })
    };
    if base.objective.modes.contains(&0) {
        fail(
            "objective.modes",
            "mode 0 (one TMD's damper mode) has no meaning with a device list: list cable modes 1, 2, …".into(),
        );
    }
    if base.adaptive_damping {
        fail(
            "robust.adaptive_damping",
            "re-choosing η per tension is for one TMD; with a device list the devices stay as built".into(),
        );
    }
    let free_mass = file
        .templates
        .iter()
        .any(|t| (0..t.params.len()).any(|p| t.is_tmd_mass(p) && t.params[p].1.is_free()));
    if base.objective.kind == ObjectiveKind::MinMass && !free_mass {
        fail(
            "objective.kind",
            "min-mass minimises the TMDs' total mass: give a TMD's mass_ratio as a range".into(),
        );
    }
    if !problems.is_empty() {
        return Err(CaseError {
            file: source.into(),
            problems,
        });
    }
    Ok(LayoutCase {
        name: file.name,
        description: base.description,
        cable: file.cable,
        intrinsic_damping_ratio: file.intrinsic,
        bending: base.bending,
        devices: file.templates,
        objective: base.objective,
        requirement: base.requirement,
        tension_factors: base.tension_factors,
        modes: base.modes,
        resolution: base.resolution,
        candidates: base.candidates,
        backend: base.backend,
        solver: base.solver,
        spec: base.spec,
        limits: base.limits,
    })
}

/// Reads and checks a several-device case file to optimise.
pub fn load_layout_case(path: &std::path::Path) -> Result<LayoutCase, CaseError> {
    let (text, source) = super::read_case_file(path)?;
    parse_layout_case(&text, &source)
}

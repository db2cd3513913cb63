//! A case file checked and turned into a [`CheckedFile`]: every problem is collected and
//! reported at once, each with the path of the field the user wrote and the offending value
//! in its units. The ranges and defaults are those of [`super::rules`], which the command-line
//! flags use too. One function per section: cable, design, objective, robust scenarios,
//! requirement, settings.
//!
//! The devices are read by [`super::device`], in either form of the file; this module reads
//! everything around them, and the objective's rules that depend on the devices (a damper
//! mode, a free mass to minimise, an η to re-choose).

use super::device::{DeviceTemplate, device_fields, template};
use super::rules::{self, show};
use super::schema::{
    CaseFile, Factors, ObjectiveSection, RequirementSection, RobustSection, SolverSection,
    SpecSection, SweepSection,
};
use super::types::{
    BackendPreference, CaseBending, CaseCable, CaseError, MotionLimits, MrSettings, Problem,
    Requirement, SolverSettings, SpecSettings, VarName, VarSpec,
};
use crate::model::limits::{self, Range};
use crate::model::{ClosedKind, DeviceKind, Objective, ObjectiveKind};
use std::collections::BTreeSet;

mod cable;
use cable::{bending, cable, intrinsic_damping};

/// Collects problems; paths already reported by the shape check are not reported again.
pub(super) struct Checker {
    problems: Vec<Problem>,
    reported: BTreeSet<String>,
}

impl Checker {
    /// A checker; `reported` holds paths already found wrong.
    pub(super) fn new(reported: BTreeSet<String>) -> Self {
        Checker {
            problems: Vec::new(),
            reported,
        }
    }

    /// The problems so far.
    pub(super) fn problems(&self) -> &[Problem] {
        &self.problems
    }

    /// The problems found.
    pub(super) fn into_problems(self) -> Vec<Problem> {
        self.problems
    }

    /// Notes that `path` was found wrong (of a wrong type): not to be reported missing.
    pub(super) fn report(&mut self, path: &str) {
        self.reported.insert(path.into());
    }

    /// Records a problem, once (a table shared by several laws would repeat it).
    pub(super) fn fail(&mut self, path: &str, message: impl Into<String>) {
        let problem = Problem {
            path: path.into(),
            message: message.into(),
        };
        if !self.problems.contains(&problem) {
            self.problems.push(problem);
        }
    }

    /// "is missing", unless the field was there with a wrong type (already reported).
    pub(super) fn missing(&mut self, path: &str, message: impl Into<String>) {
        if !self.reported.contains(path) {
            self.fail(path, message);
        }
    }

    /// An optional number, checked against `range`.
    pub(super) fn number(&mut self, path: &str, value: Option<f64>, range: &Range) -> Option<f64> {
        let v = value?;
        match rules::in_range(v, range) {
            Ok(v) => Some(v),
            Err(e) => {
                self.fail(path, e);
                None
            }
        }
    }

    /// A required number, checked against `range`.
    pub(super) fn required(
        &mut self,
        path: &str,
        value: Option<f64>,
        range: &Range,
    ) -> Option<f64> {
        if value.is_none() {
            self.missing(path, "is missing");
        }
        self.number(path, value, range)
    }

    /// A whole number in `min..=max`, or `default` when absent.
    pub(super) fn count(
        &mut self,
        path: &str,
        value: Option<i64>,
        (min, max): (usize, usize),
        default: usize,
    ) -> usize {
        match value {
            None => default,
            Some(n) if n >= min as i64 && n <= max as i64 => n as usize,
            Some(n) => {
                self.fail(path, format!("{n} is outside {min}..={max}"));
                default
            }
        }
    }
}

/// A case file checked, whatever its form: the cable, the devices (a `[[devices]]` list or
/// the one-device `[device]` + `[design]`) and the optimisation sections. [`super::parse`]
/// makes a one-device [`Case`] of it, [`super::devices`] a device-list case and
/// [`super::system`] a fixed configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedFile {
    /// Name for reports.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// The cable.
    pub cable: CaseCable,
    /// Its bending stiffness, if modelled.
    pub bending: Option<CaseBending>,
    /// The bare cable's mode-1 ζ of intrinsic damping.
    pub intrinsic_damping_ratio: f64,
    /// Air density, kg/m³.
    pub air_density: f64,
    /// The devices, in file order.
    pub devices: Vec<DeviceTemplate>,
    /// The one-device form's kind (`[device]` + `[design]`); None for a `[[devices]]` list.
    pub one_device: Option<ClosedKind>,
    /// The objective.
    pub objective: Objective,
    /// Tension factors of the scenarios.
    pub tension_factors: Vec<f64>,
    /// Re-choose the TMD's η per scenario.
    pub adaptive_damping: bool,
    /// The damping criterion.
    pub requirement: Option<Requirement>,
    /// Stroke and force limits.
    pub limits: Option<MotionLimits>,
    /// Cable modes computed per design.
    pub modes: usize,
    /// Grid values per free variable (None: automatic).
    pub resolution: Option<usize>,
    /// Candidates refined.
    pub candidates: usize,
    /// Sweep backend preference.
    pub backend: BackendPreference,
    /// Refinement settings.
    pub solver: SolverSettings,
    /// Specification inputs.
    pub spec: SpecSettings,
    /// The MR element.
    pub mr: Option<MrSettings>,
}

/// The cable modes a fixed configuration without an `[objective]` reports: 1 to this.
pub const FIXED_OBJECTIVE_MODES: usize = 3;

/// Validates a parsed case file. `reported` holds the paths the shape check already found
/// wrong (of a wrong type), so that they are not reported missing as well. With `ranges`, a
/// device parameter may be free (`[lo, hi]`); without, every value must be fixed.
pub fn validate(
    file: &CaseFile,
    source: &str,
    reported: BTreeSet<String>,
    ranges: bool,
    bare: bool,
) -> Result<CheckedFile, CaseError> {
    let mut c = Checker::new(reported);
    let cable = cable(&mut c, file.cable.as_ref());
    let air_density = c
        .number(
            "environment.air_density",
            file.environment.as_ref().and_then(|e| e.air_density),
            &limits::AIR_DENSITY,
        )
        .unwrap_or(rules::DEFAULT_AIR_DENSITY);
    let (entries, one_device) = device_fields(
        &mut c,
        file.devices.as_deref(),
        (
            file.device.as_ref().and_then(|d| d.kind.as_deref()),
            file.design.as_ref(),
        ),
        bare,
    );
    let devices: Vec<DeviceTemplate> = entries
        .iter()
        .filter_map(|e| template(&mut c, e, cable.as_ref(), ranges))
        .collect();
    fixed_overlaps(&mut c, &devices);
    // A fixed configuration needs no objective; a case to optimise (a free parameter) does.
    let all_fixed = !devices.iter().any(|d| d.has_free());
    let fixed_default = ObjectiveSection {
        kind: Some(ObjectiveKind::MaxMinDamping.key().into()),
        modes: Some((1..=FIXED_OBJECTIVE_MODES as i64).collect()),
        weights: None,
    };
    let objective_file = match &file.objective {
        Some(o) => o,
        // A fixed configuration reports the weakest of the first cable modes (a case to
        // optimise must say what for).
        None if all_fixed => &fixed_default,
        None => {
            c.missing("objective", "the [objective] section is missing");
            &fixed_default
        }
    };
    let kind = objective_kind(&mut c, objective_file.kind.as_deref());
    let requirement = requirement(
        &mut c,
        file.requirement.as_ref(),
        kind,
        cable.as_ref(),
        air_density,
    );
    let devices_of = DevicesOf {
        one_device,
        devices: &devices,
        to_optimise: ranges,
    };
    let objective = objective(&mut c, objective_file, kind, &devices_of, requirement);
    let default_robust = RobustSection::default();
    let robust = file.robust.as_ref().unwrap_or(&default_robust);
    let tension_factors = tension_factors(&mut c, robust.tension_factors.as_ref());
    let bending = bending(
        &mut c,
        file.cable.as_ref(),
        cable.as_ref(),
        &tension_factors,
    );
    let intrinsic_damping_ratio = intrinsic_damping(&mut c, file.cable.as_ref());
    let adaptive_damping = adaptive_damping(&mut c, robust, &devices_of);
    let sweep = sweep_settings(&mut c, file.sweep.as_ref(), &objective);
    let solver = solver_settings(&mut c, file.solver.as_ref());
    let spec = spec_settings(&mut c, file.spec.as_ref());
    let mr = super::mr::mr_settings(&mut c, file.mr.as_ref());
    let limits = motion_limits(
        &mut c,
        file.requirement.as_ref(),
        &objective,
        cable.as_ref(),
        &spec,
    );
    // No cable and no problem here: the shape check reported why (a field of a wrong type).
    let (true, Some(cable)) = (c.problems.is_empty(), cable) else {
        return Err(CaseError {
            file: source.into(),
            problems: c.problems,
        });
    };
    let (modes, resolution, candidates, backend) = sweep;
    Ok(CheckedFile {
        name: super::rules::printable(&file.name.clone().unwrap_or_else(|| {
            std::path::Path::new(source)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| source.into())
        })),
        description: file.description.as_deref().map(super::rules::printable),
        cable,
        bending,
        intrinsic_damping_ratio,
        air_density,
        devices,
        one_device,
        objective,
        tension_factors,
        adaptive_damping,
        requirement,
        limits,
        modes,
        resolution,
        candidates,
        backend,
        solver,
        spec,
        mr,
    })
}

/// Two devices whose fixed positions coincide (closer than
/// [`limits::MIN_DEVICE_SPACING`]): no design of the case can be built.
fn fixed_overlaps(c: &mut Checker, devices: &[DeviceTemplate]) {
    let fixed = |d: &DeviceTemplate| match d.spec(VarName::Position) {
        Some(VarSpec::Fixed(r)) => Some(r),
        _ => None,
    };
    for (j, b) in devices.iter().enumerate() {
        let Some(rb) = fixed(b) else { continue };
        let first = devices[..j]
            .iter()
            .position(|a| fixed(a).is_some_and(|ra| (ra - rb).abs() < limits::MIN_DEVICE_SPACING));
        if let Some(i) = first {
            c.fail(
                &format!("{}.position", b.path),
                format!(
                    "{} and {} are both at r = {} (devices need distinct positions)",
                    devices[i].path,
                    b.path,
                    show(rb)
                ),
            );
        }
    }
}

/// What the optimisation sections need to know of the devices.
struct DevicesOf<'a> {
    /// The one-device form's kind.
    one_device: Option<ClosedKind>,
    /// The devices read.
    devices: &'a [DeviceTemplate],
    /// Whether the case is read to be optimised: the objective's and the adaptive law's
    /// free parameters are then required (a fixed configuration keeps a case's sections as
    /// they are, its parameters chosen).
    to_optimise: bool,
}

impl DevicesOf<'_> {
    /// The one-device form's TMD: it alone has a damper mode (mode 0) and an η to re-choose.
    fn one_tmd(&self) -> bool {
        self.one_device == Some(ClosedKind::Tmd)
    }
}

/// `spec` through a monotonic conversion (bounds reordered if it decreases).
pub(super) fn map_spec(spec: VarSpec, f: impl Fn(f64) -> f64) -> VarSpec {
    match spec {
        VarSpec::Fixed(v) => VarSpec::Fixed(f(v)),
        VarSpec::Free { lo, hi } => {
            let (a, b) = (f(lo), f(hi));
            VarSpec::Free {
                lo: a.min(b),
                hi: a.max(b),
            }
        }
    }
}

fn objective_kind(c: &mut Checker, kind: Option<&str>) -> ObjectiveKind {
    match kind.map(|k| (k, ObjectiveKind::from_key(k))) {
        None => ObjectiveKind::MaxMinDamping,
        Some((_, Some(kind))) => kind,
        Some((other, None)) => {
            let names = ObjectiveKind::ALL
                .map(|k| format!("\"{}\"", k.key()))
                .join(", ");
            c.fail(
                "objective.kind",
                format!("`{other}` is not an objective; use one of {names}"),
            );
            ObjectiveKind::MaxMinDamping
        }
    }
}

fn objective(
    c: &mut Checker,
    obj: &ObjectiveSection,
    kind: ObjectiveKind,
    devices: &DevicesOf,
    requirement: Option<Requirement>,
) -> Objective {
    let modes_raw = obj.modes.clone().unwrap_or_else(|| vec![1]);
    let mut modes = Vec::new();
    for &m in &modes_raw {
        if m < 0 || m as usize > limits::MAX_SWEEP_MODES {
            c.fail(
                "objective.modes",
                format!(
                    "{m} is not a mode number in 0..={}",
                    limits::MAX_SWEEP_MODES
                ),
            );
        } else if modes.contains(&(m as usize)) {
            c.fail("objective.modes", format!("{m} is listed twice"));
        } else if m == 0 && !devices.one_tmd() {
            let why = match devices.one_device {
                Some(_) => "0 (the damper mode) does not exist for a viscous damper",
                None => {
                    "mode 0 (one TMD's damper mode) has no meaning with a device list: list cable modes 1, 2, …"
                }
            };
            c.fail("objective.modes", why);
        } else {
            modes.push(m as usize);
        }
    }
    if modes_raw.is_empty() {
        c.fail("objective.modes", "is empty: list at least one mode");
    }
    let weights = match &obj.weights {
        None => vec![1.0; modes.len()],
        Some(_) if kind == ObjectiveKind::MinMass => {
            c.fail(
                "objective.weights",
                "min-mass takes no weights: every listed mode must reach the requirement",
            );
            vec![1.0; modes.len()]
        }
        Some(w) => {
            if w.len() != modes_raw.len() {
                c.fail(
                    "objective.weights",
                    format!("{} weights for {} modes", w.len(), modes_raw.len()),
                );
            }
            for &x in w {
                if let Err(e) = rules::in_range(x, &limits::WEIGHT) {
                    c.fail("objective.weights", e);
                }
            }
            w.clone()
        }
    };
    if kind == ObjectiveKind::MinMass && devices.to_optimise {
        let tmds: Vec<&DeviceTemplate> = devices
            .devices
            .iter()
            .filter(|d| d.kind == DeviceKind::Tmd)
            .collect();
        let free = |d: &&DeviceTemplate| d.spec(VarName::MassRatio).is_some_and(|v| v.is_free());
        match tmds.first() {
            _ if tmds.iter().any(free) => {}
            Some(d) => c.fail(
                &format!("{}.mass_ratio", d.path),
                "min-mass needs the mass free: give [lo, hi]",
            ),
            None if devices.devices.is_empty() => {}
            None => c.fail(
                "objective.kind",
                "min-mass needs a TMD (it minimises the TMDs' total mass)",
            ),
        }
    }
    Objective {
        kind,
        modes,
        weights,
        required_zeta: match kind {
            ObjectiveKind::MinMass => requirement.map_or(0.0, |r| r.zeta),
            _ => 0.0,
        },
    }
}

fn tension_factors(c: &mut Checker, factors: Option<&Factors>) -> Vec<f64> {
    let path = "robust.tension_factors";
    let factors = match factors {
        None => vec![1.0],
        Some(Factors::List(v)) => {
            if v.len() > limits::MAX_SCENARIOS {
                c.fail(
                    path,
                    format!(
                        "{} scenarios: at most {} (list fewer tension factors)",
                        v.len(),
                        limits::MAX_SCENARIOS
                    ),
                );
                return vec![1.0];
            }
            v.clone()
        }
        Some(Factors::Range { from, to, count }) => {
            // The count is checked before anything is allocated for it.
            let max = limits::MAX_SCENARIOS as i64;
            if !(1..=max).contains(count) {
                c.fail(
                    "robust.tension_factors.count",
                    format!("{count} is outside 1..={max} (the number of tension scenarios)"),
                );
                return vec![1.0];
            }
            if *count == 1 {
                vec![*from]
            } else {
                (0..*count)
                    .map(|i| from + (to - from) * i as f64 / (*count - 1) as f64)
                    .collect()
            }
        }
    };
    if factors.is_empty() {
        c.fail(path, "is empty");
    }
    for &f in &factors {
        if let Err(e) = rules::in_range(f, &limits::TENSION_FACTOR) {
            c.fail(path, e);
        }
    }
    factors
}

fn adaptive_damping(c: &mut Checker, robust: &RobustSection, devices: &DevicesOf) -> bool {
    let adaptive = robust.adaptive_damping.unwrap_or(false);
    let free_eta = devices
        .devices
        .first()
        .and_then(|d| d.spec(VarName::DampingRatio))
        .is_some_and(|v| v.is_free());
    if !adaptive {
        return false;
    }
    if devices.one_device.is_none() {
        c.fail(
            "robust.adaptive_damping",
            "re-choosing η per tension is for one TMD; with a device list the devices stay as built",
        );
    } else if !devices.one_tmd() {
        c.fail(
            "robust.adaptive_damping",
            "an MR element's damping can be re-chosen only on a TMD",
        );
    } else if !free_eta && devices.to_optimise {
        c.fail(
            "robust.adaptive_damping",
            "needs design.damping_ratio free ([lo, hi]) to re-choose it",
        );
    }
    adaptive
}

fn requirement(
    c: &mut Checker,
    section: Option<&RequirementSection>,
    kind: ObjectiveKind,
    cable: Option<&CaseCable>,
    air_density: f64,
) -> Option<Requirement> {
    if section.is_none() && kind != ObjectiveKind::MinMass {
        return None;
    }
    let default = RequirementSection::default();
    let r = section.unwrap_or(&default);
    match (r.scruton, r.damping_ratio) {
        (Some(_), Some(_)) => {
            c.fail(
                "requirement.damping_ratio",
                "give scruton or damping_ratio, not both",
            );
            None
        }
        (_, Some(z)) => {
            if !(z.is_finite() && z > 0.0 && z < 1.0) {
                c.fail(
                    "requirement.damping_ratio",
                    format!("{} is outside (0, 1)", show(z)),
                );
                return None;
            }
            Some(Requirement {
                scruton: None,
                zeta: z,
            })
        }
        (sc, None) => {
            let sc = c.number(
                "requirement.scruton",
                Some(sc.unwrap_or(rules::DEFAULT_SCRUTON)),
                &limits::SCRUTON,
            )?;
            let Some(p) = cable.and_then(|c| c.physical()) else {
                if cable.is_some() {
                    c.fail(
                        "requirement.scruton",
                        "a Scruton number needs the cable's mass and diameter; for a nondimensional cable give requirement.damping_ratio",
                    );
                }
                return None;
            };
            let zeta = p.required_damping_ratio(sc, air_density);
            if zeta >= 1.0 {
                c.fail(
                    "requirement.scruton",
                    format!(
                        "Sc = {} needs ζ = {} on this cable: no damper gives a damping ratio of 1 or more",
                        show(sc),
                        show(zeta)
                    ),
                );
                return None;
            }
            Some(Requirement {
                scruton: Some(sc),
                zeta,
            })
        }
    }
}

/// `[requirement] max_stroke_m`, `max_force_n`.
fn motion_limits(
    c: &mut Checker,
    section: Option<&RequirementSection>,
    objective: &Objective,
    cable: Option<&CaseCable>,
    spec: &SpecSettings,
) -> Option<MotionLimits> {
    let r = section?;
    let max_stroke_m = c.number(
        "requirement.max_stroke_m",
        r.max_stroke_m,
        &limits::MAX_STROKE_M,
    );
    let max_force_n = c.number(
        "requirement.max_force_n",
        r.max_force_n,
        &limits::MAX_FORCE_N,
    );
    let field = match (r.max_stroke_m, r.max_force_n) {
        (None, None) => return None,
        (Some(_), _) => "requirement.max_stroke_m",
        (None, Some(_)) => "requirement.max_force_n",
    };
    let physical = cable.and_then(|c| c.physical());
    if r.max_force_n.is_some() && physical.is_none() && cable.is_some() {
        c.fail(
            "requirement.max_force_n",
            "a force needs the cable's length, mass per metre and tension: give them in [cable]",
        );
    }
    if !objective.modes.iter().any(|&m| m > 0) {
        c.fail(
            field,
            "the limits hold in the objective's cable modes, and objective.modes lists only the damper mode 0",
        );
    }
    let amplitude_m = spec.design_amplitude_m.or(physical.map(|p| p.diameter_m));
    if amplitude_m.is_none() && cable.is_some() {
        c.fail(
            field,
            "the limits hold at the design amplitude: give spec.design_amplitude_m (a nondimensional cable has no diameter to default to)",
        );
    }
    if (r.max_stroke_m.is_some() && max_stroke_m.is_none())
        || (r.max_force_n.is_some() && max_force_n.is_none())
    {
        return None;
    }
    Some(MotionLimits {
        amplitude_m: amplitude_m?,
        max_stroke_m,
        max_force_n,
    })
}

/// `[sweep]`: (modes, resolution, candidates, backend).
fn sweep_settings(
    c: &mut Checker,
    section: Option<&SweepSection>,
    objective: &Objective,
) -> (usize, Option<usize>, usize, BackendPreference) {
    let default = SweepSection::default();
    let sweep = section.unwrap_or(&default);
    let max_listed = objective.max_mode().max(1);
    let modes = match sweep.modes {
        None => max_listed.clamp(rules::DEFAULT_MODES, limits::MAX_SWEEP_MODES),
        Some(n) if n >= max_listed as i64 && n <= limits::MAX_SWEEP_MODES as i64 => n as usize,
        Some(n) => {
            c.fail(
                "sweep.modes",
                format!(
                    "{n} must be in {max_listed}..={} (at least the highest listed mode)",
                    limits::MAX_SWEEP_MODES
                ),
            );
            max_listed
        }
    };
    let resolution = match sweep.resolution {
        None => None,
        Some(r) => {
            Some(c.count("sweep.resolution", Some(r), rules::RESOLUTION, 0)).filter(|&r| r > 0)
        }
    };
    let candidates = c.count(
        "sweep.candidates",
        sweep.candidates,
        (1, rules::MAX_CANDIDATES),
        rules::DEFAULT_CANDIDATES,
    );
    let backend = match sweep.backend.as_deref() {
        None | Some("auto") => BackendPreference::Auto,
        Some("gpu") => BackendPreference::Gpu,
        Some("cpu") => BackendPreference::Cpu,
        Some(other) => {
            c.fail(
                "sweep.backend",
                format!("`{other}` is not a backend; use \"auto\", \"gpu\" or \"cpu\""),
            );
            BackendPreference::Auto
        }
    };
    (modes, resolution, candidates, backend)
}

fn solver_settings(c: &mut Checker, section: Option<&SolverSection>) -> SolverSettings {
    let default = SolverSection::default();
    let s = section.unwrap_or(&default);
    let max_iterations = c.count(
        "solver.max_iterations",
        s.max_iterations,
        (1, rules::MAX_ITERATIONS),
        rules::DEFAULT_MAX_ITERATIONS,
    );
    let tolerance = s.tolerance.unwrap_or(rules::DEFAULT_TOLERANCE);
    if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
        c.fail(
            "solver.tolerance",
            format!("{} is outside (0, 1)", show(tolerance)),
        );
    }
    let trust_radius = s.trust_radius.unwrap_or(rules::DEFAULT_TRUST_RADIUS);
    if !(trust_radius.is_finite() && trust_radius > 0.0 && trust_radius <= 1.0) {
        c.fail(
            "solver.trust_radius",
            format!("{} is outside (0, 1]", show(trust_radius)),
        );
    }
    SolverSettings {
        max_iterations,
        tolerance,
        trust_radius,
    }
}

fn spec_settings(c: &mut Checker, section: Option<&SpecSection>) -> SpecSettings {
    let default = SpecSection::default();
    let s = section.unwrap_or(&default);
    SpecSettings {
        design_amplitude_m: c.number(
            "spec.design_amplitude_m",
            s.design_amplitude_m,
            &limits::DESIGN_AMPLITUDE_M,
        ),
        mr_passive_n_s_per_m: c
            .number(
                "spec.mr_passive_n_s_per_m",
                s.mr_passive_n_s_per_m,
                &limits::MR_PASSIVE_N_S_PER_M,
            )
            .unwrap_or(rules::DEFAULT_MR_PASSIVE_N_S_PER_M),
        cable_damping: c
            .number(
                "spec.cable_damping",
                s.cable_damping,
                &limits::CABLE_DAMPING,
            )
            .unwrap_or(rules::DEFAULT_CABLE_DAMPING),
    }
}

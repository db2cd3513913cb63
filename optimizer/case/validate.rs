//! A case file checked and turned into a typed [`Case`]: every problem is collected and
//! reported at once, each with the path of the field and the offending value.

use super::schema::{CableSection, CaseFile, DesignSection, Factors, VarValue};
use crate::model::{CableProperties, viscous_coef_from_physical};
use crate::model::{DeviceKind, Objective, ObjectiveKind};
use crate::sweep::MAX_MODES;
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

/// A nondimensional design variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarName {
    /// r1.
    Position,
    /// μ.
    MassRatio,
    /// ν.
    FreqRatio,
    /// η.
    DampingRatio,
    /// ξ_v.
    ViscousCoef,
}

impl VarName {
    /// The case-file (and JSON) name.
    pub fn key(self) -> &'static str {
        match self {
            VarName::Position => "position",
            VarName::MassRatio => "mass_ratio",
            VarName::FreqRatio => "freq_ratio",
            VarName::DampingRatio => "damping_ratio",
            VarName::ViscousCoef => "viscous_coef",
        }
    }
}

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

/// A checked case.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Name for reports.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// The cable.
    pub cable: CaseCable,
    /// Air density, kg/m³.
    pub air_density: f64,
    /// The device.
    pub device: DeviceKind,
    /// Design variables in sweep-slot order (TMD: r1, μ, ν, η; viscous: r1, ξ_v).
    pub vars: Vec<DesignVar>,
    /// The objective.
    pub objective: Objective,
    /// Tension factors of the scenarios (1.0 alone without `[robust]`).
    pub tension_factors: Vec<f64>,
    /// Re-choose η per scenario.
    pub adaptive_damping: bool,
    /// The damping criterion, if any.
    pub requirement: Option<Requirement>,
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
}

impl Case {
    /// A variable by name.
    pub fn var(&self, name: VarName) -> Option<&DesignVar> {
        self.vars.iter().find(|v| v.name == name)
    }
    /// The free variables, in order.
    pub fn free(&self) -> impl Iterator<Item = &DesignVar> {
        self.vars.iter().filter(|v| v.spec.is_free())
    }
}

struct Checker {
    problems: Vec<Problem>,
}

impl Checker {
    fn fail(&mut self, path: &str, message: impl Into<String>) {
        self.problems.push(Problem {
            path: path.into(),
            message: message.into(),
        });
    }

    fn positive(&mut self, path: &str, value: Option<f64>) -> Option<f64> {
        let v = value?;
        if !v.is_finite() || v <= 0.0 {
            self.fail(path, format!("{v} must be a finite number > 0"));
            return None;
        }
        Some(v)
    }

    fn required(&mut self, path: &str, value: Option<f64>) -> Option<f64> {
        if value.is_none() {
            self.fail(path, "is missing");
        }
        self.positive(path, value)
    }
}

fn cable(c: &mut Checker, s: Option<&CableSection>) -> Option<CaseCable> {
    let Some(s) = s else {
        c.fail("cable", "the [cable] section is missing");
        return None;
    };
    let physical = s.length_m.is_some() || s.mass_per_m.is_some() || s.tension_n.is_some();
    if !physical {
        let Some(lambda2) = s.lambda2 else {
            c.fail(
                "cable",
                "give the physical data (length_m, mass_per_m, tension_n, …) or lambda2",
            );
            return None;
        };
        if !lambda2.is_finite() || lambda2 < 0.0 {
            c.fail(
                "cable.lambda2",
                format!("{lambda2} must be a finite number ≥ 0"),
            );
        }
        c.positive("cable.omega0_rad_s", s.omega0_rad_s);
        return Some(CaseCable::Nondimensional {
            lambda2,
            omega0_rad_s: s.omega0_rad_s,
        });
    }
    if s.lambda2.is_some() {
        c.fail(
            "cable.lambda2",
            "give λ² or the physical data, not both (λ² follows from the data)",
        );
    }
    let inclination = s.inclination_deg.unwrap_or(0.0);
    if !(0.0..90.0).contains(&inclination) {
        c.fail(
            "cable.inclination_deg",
            format!("{inclination} is outside [0, 90)"),
        );
    }
    let length = c.required("cable.length_m", s.length_m);
    let mass = c.required("cable.mass_per_m", s.mass_per_m);
    let diameter = c.required("cable.diameter_m", s.diameter_m);
    let tension = match (s.tension_n, s.horizontal_tension_n) {
        (Some(_), Some(_)) => {
            c.fail(
                "cable.horizontal_tension_n",
                "give tension_n or horizontal_tension_n, not both",
            );
            None
        }
        (Some(t), None) => c.positive("cable.tension_n", Some(t)),
        (None, Some(h)) => c
            .positive("cable.horizontal_tension_n", Some(h))
            .map(|h| h / inclination.to_radians().cos()),
        (None, None) => {
            c.fail("cable.tension_n", "is missing");
            None
        }
    };
    let ea = match (s.axial_stiffness_n, s.youngs_modulus_pa, s.area_m2) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            c.fail(
                "cable.axial_stiffness_n",
                "give axial_stiffness_n or youngs_modulus_pa with area_m2, not both",
            );
            None
        }
        (Some(ea), None, None) => c.positive("cable.axial_stiffness_n", Some(ea)),
        (None, Some(e), Some(a)) => {
            let e = c.positive("cable.youngs_modulus_pa", Some(e));
            let a = c.positive("cable.area_m2", Some(a));
            e.zip(a).map(|(e, a)| e * a)
        }
        (None, Some(_), None) => {
            c.fail(
                "cable.area_m2",
                "is missing (youngs_modulus_pa needs area_m2)",
            );
            None
        }
        (None, None, Some(_)) => {
            c.fail(
                "cable.youngs_modulus_pa",
                "is missing (area_m2 needs youngs_modulus_pa)",
            );
            None
        }
        (None, None, None) => {
            c.fail(
                "cable.axial_stiffness_n",
                "is missing (or give youngs_modulus_pa and area_m2)",
            );
            None
        }
    };
    Some(CaseCable::Physical(CableProperties {
        length_m: length?,
        mass_per_m: mass?,
        tension_n: tension?,
        axial_stiffness_n: ea?,
        inclination_deg: inclination,
        diameter_m: diameter?,
    }))
}

/// A raw variable value, checked for shape (number or [lo, hi] with lo ≤ hi, finite).
fn raw_var(c: &mut Checker, path: &str, v: &VarValue) -> Option<VarSpec> {
    match v {
        VarValue::Fixed(x) if x.is_finite() => Some(VarSpec::Fixed(*x)),
        VarValue::Fixed(x) => {
            c.fail(path, format!("{x} is not finite"));
            None
        }
        VarValue::Range(r) if r.len() == 2 && r.iter().all(|x| x.is_finite()) => {
            if r[0] > r[1] {
                c.fail(
                    path,
                    format!("[{}, {}]: the lower bound exceeds the upper", r[0], r[1]),
                );
                return None;
            }
            if r[0] == r[1] {
                return Some(VarSpec::Fixed(r[0]));
            }
            Some(VarSpec::Free { lo: r[0], hi: r[1] })
        }
        VarValue::Range(r) => {
            c.fail(
                path,
                format!("{r:?}: expected a number or [lo, hi] of finite numbers"),
            );
            None
        }
    }
}

fn map_spec(spec: VarSpec, f: impl Fn(f64) -> f64) -> VarSpec {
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

/// Picks the nondimensional or physical form of one variable, converting the physical one.
fn either(
    c: &mut Checker,
    (nd_key, nd): (&str, Option<&VarValue>),
    (ph_key, ph): (&str, Option<&VarValue>),
    convert: Option<&dyn Fn(f64) -> f64>,
    why_not: &str,
) -> Option<VarSpec> {
    match (nd, ph) {
        (Some(_), Some(_)) => {
            c.fail(
                &format!("design.{ph_key}"),
                format!("give {nd_key} or {ph_key}, not both"),
            );
            None
        }
        (Some(v), None) => raw_var(c, &format!("design.{nd_key}"), v),
        (None, Some(v)) => {
            let spec = raw_var(c, &format!("design.{ph_key}"), v)?;
            match convert {
                Some(f) => Some(map_spec(spec, f)),
                None => {
                    c.fail(&format!("design.{ph_key}"), why_not.to_string());
                    None
                }
            }
        }
        (None, None) => {
            c.fail(
                &format!("design.{nd_key}"),
                format!("is missing (or give {ph_key})"),
            );
            None
        }
    }
}

fn check_range(
    c: &mut Checker,
    path: &str,
    spec: Option<VarSpec>,
    ok: impl Fn(f64) -> bool,
    what: &str,
) -> Option<VarSpec> {
    let spec = spec?;
    let values = match spec {
        VarSpec::Fixed(v) => vec![v],
        VarSpec::Free { lo, hi } => vec![lo, hi],
    };
    for v in values {
        if !ok(v) {
            c.fail(path, format!("{v} {what}"));
            return None;
        }
    }
    Some(spec)
}

fn design(
    c: &mut Checker,
    s: Option<&DesignSection>,
    device: DeviceKind,
    cable: Option<&CaseCable>,
) -> Vec<DesignVar> {
    let empty = DesignSection::default();
    let s = s.unwrap_or_else(|| {
        c.fail("design", "the [design] section is missing");
        &empty
    });
    let physical = cable.and_then(|c| c.physical()).copied();
    let no_physical = "needs a physical [cable] (length_m, mass_per_m, tension_n)";
    let length = physical.map(|p| p.length_m);
    let to_position = length.map(|l| move |x: f64| x / l);
    let position = either(
        c,
        ("position", s.position.as_ref()),
        ("position_m", s.position_m.as_ref()),
        to_position.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
        no_physical,
    );
    let position = check_range(
        c,
        if s.position.is_some() {
            "design.position"
        } else {
            "design.position_m"
        },
        position,
        |r| r > 0.0 && r < 1.0,
        "is outside (0, 1) of the chord (0 < x/L < 1)",
    );
    let mut vars = Vec::new();
    if let Some(p) = position {
        vars.push(DesignVar {
            name: VarName::Position,
            spec: p,
        });
    }
    match device {
        DeviceKind::Tmd => {
            if s.viscous_coef.is_some() {
                c.fail(
                    "design.viscous_coef",
                    "belongs to a viscous damper, not a TMD",
                );
            }
            let cable_mass = physical.map(|p| p.cable_mass_kg());
            let to_mu = cable_mass.map(|m| move |x: f64| x / m);
            let mu = either(
                c,
                ("mass_ratio", s.mass_ratio.as_ref()),
                ("mass_kg", s.mass_kg.as_ref()),
                to_mu.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
                no_physical,
            );
            let mu = check_range(c, "design.mass_ratio", mu, |v| v > 0.0, "must be > 0");
            // K → ν needs the mass fixed; C → η needs mass and frequency fixed.
            let fixed_mass = match (mu, physical) {
                (Some(VarSpec::Fixed(m)), Some(p)) => Some(m * p.cable_mass_kg()),
                _ => None,
            };
            let omega0 = physical.map(|p| p.omega0_rad_s());
            let to_nu = fixed_mass
                .zip(omega0)
                .map(|(m, w0)| move |k: f64| (k / m).sqrt() / w0);
            let why_k = if physical.is_none() {
                no_physical
            } else {
                "needs a fixed mass (mass_ratio or mass_kg) to give ν"
            };
            let nu = either(
                c,
                ("freq_ratio", s.freq_ratio.as_ref()),
                ("stiffness_n_per_m", s.stiffness_n_per_m.as_ref()),
                to_nu.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
                why_k,
            );
            let nu = check_range(c, "design.freq_ratio", nu, |v| v > 0.0, "must be > 0");
            let fixed_omega_d = match (nu, omega0) {
                (Some(VarSpec::Fixed(n)), Some(w0)) => Some(n * w0),
                _ => None,
            };
            let to_eta = fixed_mass
                .zip(fixed_omega_d)
                .map(|(m, wd)| move |cd: f64| cd / (2.0 * m * wd));
            let why_c = if physical.is_none() {
                no_physical
            } else {
                "needs a fixed mass and a fixed frequency (or spring rate) to give η"
            };
            let eta = either(
                c,
                ("damping_ratio", s.damping_ratio.as_ref()),
                ("damping_n_s_per_m", s.damping_n_s_per_m.as_ref()),
                to_eta.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
                why_c,
            );
            let eta = check_range(c, "design.damping_ratio", eta, |v| v >= 0.0, "must be ≥ 0");
            for (name, spec) in [
                (VarName::MassRatio, mu),
                (VarName::FreqRatio, nu),
                (VarName::DampingRatio, eta),
            ] {
                if let Some(spec) = spec {
                    vars.push(DesignVar { name, spec });
                }
            }
        }
        DeviceKind::Viscous => {
            for (key, present) in [
                ("mass_ratio", s.mass_ratio.is_some()),
                ("mass_kg", s.mass_kg.is_some()),
                ("freq_ratio", s.freq_ratio.is_some()),
                ("stiffness_n_per_m", s.stiffness_n_per_m.is_some()),
                ("damping_ratio", s.damping_ratio.is_some()),
            ] {
                if present {
                    c.fail(
                        &format!("design.{key}"),
                        "belongs to a TMD, not a viscous damper",
                    );
                }
            }
            let to_xi = physical.map(|p| move |cv: f64| viscous_coef_from_physical(&p, cv));
            let xi = either(
                c,
                ("viscous_coef", s.viscous_coef.as_ref()),
                ("damping_n_s_per_m", s.damping_n_s_per_m.as_ref()),
                to_xi.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
                no_physical,
            );
            let xi = check_range(c, "design.viscous_coef", xi, |v| v >= 0.0, "must be ≥ 0");
            if let Some(spec) = xi {
                vars.push(DesignVar {
                    name: VarName::ViscousCoef,
                    spec,
                });
            }
        }
    }
    vars
}

/// Validates a parsed case file.
pub fn validate(file: &CaseFile, source: &str) -> Result<Case, CaseError> {
    let mut c = Checker {
        problems: Vec::new(),
    };
    let cable = cable(&mut c, file.cable.as_ref());
    let air_density = file
        .environment
        .as_ref()
        .and_then(|e| e.air_density)
        .unwrap_or(1.225);
    if !air_density.is_finite() || air_density <= 0.0 {
        c.fail(
            "environment.air_density",
            format!("{air_density} must be > 0"),
        );
    }
    let device = match file.device.as_ref().and_then(|d| d.kind.as_deref()) {
        Some("tmd") => DeviceKind::Tmd,
        Some("viscous") => DeviceKind::Viscous,
        Some(other) => {
            c.fail(
                "device.kind",
                format!("`{other}` is not a device; use \"tmd\" or \"viscous\""),
            );
            DeviceKind::Tmd
        }
        None => {
            c.fail("device.kind", "is missing (\"tmd\" or \"viscous\")");
            DeviceKind::Tmd
        }
    };
    let vars = design(&mut c, file.design.as_ref(), device, cable.as_ref());
    if vars.iter().all(|v| !v.spec.is_free()) && !vars.is_empty() {
        c.fail(
            "design",
            "every variable is fixed: give at least one [lo, hi] range to optimise",
        );
    }

    // Objective.
    let obj = file.objective.clone().unwrap_or_default();
    if file.objective.is_none() {
        c.fail("objective", "the [objective] section is missing");
    }
    let kind = match obj.kind.as_deref().map(|k| (k, ObjectiveKind::from_key(k))) {
        None => ObjectiveKind::MaxMinDamping,
        Some((_, Some(kind))) => kind,
        Some((other, None)) => {
            c.fail(
                "objective.kind",
                format!("`{other}` is not an objective; use \"max-min-damping\", \"weighted-damping\" or \"min-mass\""),
            );
            ObjectiveKind::MaxMinDamping
        }
    };
    let modes_raw = obj.modes.clone().unwrap_or_else(|| vec![1]);
    let mut modes = Vec::new();
    for &m in &modes_raw {
        if m < 0 || m as usize > MAX_MODES {
            c.fail(
                "objective.modes",
                format!("{m} is not a mode number in 0..={MAX_MODES}"),
            );
        } else if modes.contains(&(m as usize)) {
            c.fail("objective.modes", format!("{m} is listed twice"));
        } else if m == 0 && device == DeviceKind::Viscous {
            c.fail(
                "objective.modes",
                "0 (the damper mode) does not exist for a viscous damper",
            );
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
                if !x.is_finite() || x <= 0.0 {
                    c.fail("objective.weights", format!("{x} must be > 0"));
                }
            }
            w.clone()
        }
    };
    if kind == ObjectiveKind::MinMass {
        match vars.iter().find(|v| v.name == VarName::MassRatio) {
            Some(v) if v.spec.is_free() => {}
            Some(_) => c.fail(
                "design.mass_ratio",
                "min-mass needs the mass free: give [lo, hi]",
            ),
            None if device == DeviceKind::Viscous => {
                c.fail("objective.kind", "min-mass needs a TMD")
            }
            None => {}
        }
    }

    // Robustness.
    let robust = file.robust.clone().unwrap_or_default();
    let tension_factors = match &robust.tension_factors {
        None => vec![1.0],
        Some(Factors::List(v)) => v.clone(),
        Some(Factors::Range { from, to, count }) => {
            if *count < 1 {
                c.fail(
                    "robust.tension_factors.count",
                    format!("{count} must be at least 1"),
                );
                vec![1.0]
            } else if *count == 1 {
                vec![*from]
            } else {
                (0..*count)
                    .map(|i| from + (to - from) * i as f64 / (*count - 1) as f64)
                    .collect()
            }
        }
    };
    if tension_factors.is_empty() {
        c.fail("robust.tension_factors", "is empty");
    }
    for &f in &tension_factors {
        if !f.is_finite() || f <= 0.0 {
            c.fail("robust.tension_factors", format!("{f} must be > 0"));
        }
    }
    let adaptive_damping = robust.adaptive_damping.unwrap_or(false);
    if adaptive_damping && device == DeviceKind::Viscous {
        c.fail(
            "robust.adaptive_damping",
            "an MR element's damping can be re-chosen only on a TMD",
        );
    }
    if adaptive_damping
        && !vars
            .iter()
            .any(|v| v.name == VarName::DampingRatio && v.spec.is_free())
    {
        c.fail(
            "robust.adaptive_damping",
            "needs design.damping_ratio free ([lo, hi]) to re-choose it",
        );
    }

    // Requirement.
    let requirement = match (&file.requirement, kind) {
        (None, ObjectiveKind::MinMass) | (Some(_), _) => {
            let r = file.requirement.clone().unwrap_or_default();
            match (r.scruton, r.damping_ratio) {
                (Some(_), Some(_)) => {
                    c.fail(
                        "requirement.damping_ratio",
                        "give scruton or damping_ratio, not both",
                    );
                    None
                }
                (_, Some(z)) => {
                    if !z.is_finite() || z <= 0.0 || z >= 1.0 {
                        c.fail(
                            "requirement.damping_ratio",
                            format!("{z} is outside (0, 1)"),
                        );
                    }
                    Some(Requirement {
                        scruton: None,
                        zeta: z,
                    })
                }
                (sc, None) => {
                    let sc = sc.unwrap_or(10.0);
                    if !sc.is_finite() || sc <= 0.0 {
                        c.fail("requirement.scruton", format!("{sc} must be > 0"));
                        None
                    } else {
                        match cable.as_ref().and_then(|c| c.physical()) {
                            Some(p) => Some(Requirement {
                                scruton: Some(sc),
                                zeta: p.required_damping_ratio(sc, air_density),
                            }),
                            None if cable.is_some() => {
                                c.fail(
                                    "requirement.scruton",
                                    "a Scruton number needs the cable's mass and diameter; for a nondimensional cable give requirement.damping_ratio",
                                );
                                None
                            }
                            None => None,
                        }
                    }
                }
            }
        }
        (None, _) => None,
    };

    // Settings.
    let sweep = file.sweep.clone().unwrap_or_default();
    let max_listed = modes.iter().copied().max().unwrap_or(1).max(1);
    let n_modes = match sweep.modes {
        None => max_listed.clamp(5, MAX_MODES),
        Some(n) if n >= 1 && n as usize <= MAX_MODES && n as usize >= max_listed => n as usize,
        Some(n) => {
            c.fail(
                "sweep.modes",
                format!(
                    "{n} must be in {max_listed}..={MAX_MODES} (at least the highest listed mode)"
                ),
            );
            max_listed
        }
    };
    let resolution = match sweep.resolution {
        None => None,
        Some(r) if (2..=1001).contains(&r) => Some(r as usize),
        Some(r) => {
            c.fail("sweep.resolution", format!("{r} is outside 2..=1001"));
            None
        }
    };
    let candidates = match sweep.candidates {
        None => 6,
        Some(k) if (1..=64).contains(&k) => k as usize,
        Some(k) => {
            c.fail("sweep.candidates", format!("{k} is outside 1..=64"));
            6
        }
    };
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
    let solver_raw = file.solver.clone().unwrap_or_default();
    let max_iterations = match solver_raw.max_iterations {
        None => 60,
        Some(n) if (1..=10_000).contains(&n) => n as usize,
        Some(n) => {
            c.fail("solver.max_iterations", format!("{n} is outside 1..=10000"));
            60
        }
    };
    let tolerance = solver_raw.tolerance.unwrap_or(1e-8);
    if !tolerance.is_finite() || tolerance <= 0.0 {
        c.fail("solver.tolerance", format!("{tolerance} must be > 0"));
    }
    let trust_radius = solver_raw.trust_radius.unwrap_or(0.1);
    if !trust_radius.is_finite() || trust_radius <= 0.0 || trust_radius > 1.0 {
        c.fail(
            "solver.trust_radius",
            format!("{trust_radius} is outside (0, 1]"),
        );
    }
    let spec_raw = file.spec.clone().unwrap_or_default();
    let design_amplitude_m = c.positive("spec.design_amplitude_m", spec_raw.design_amplitude_m);
    let mr_passive = spec_raw.mr_passive_n_s_per_m.unwrap_or(100.0);
    if !mr_passive.is_finite() || mr_passive < 0.0 {
        c.fail(
            "spec.mr_passive_n_s_per_m",
            format!("{mr_passive} must be ≥ 0"),
        );
    }

    let cable_damping = c
        .positive("spec.cable_damping", spec_raw.cable_damping)
        .unwrap_or(0.01);

    if !c.problems.is_empty() {
        return Err(CaseError {
            file: source.into(),
            problems: c.problems,
        });
    }
    Ok(Case {
        name: file.name.clone().unwrap_or_else(|| {
            std::path::Path::new(source)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| source.into())
        }),
        description: file.description.clone(),
        cable: cable.expect("no problems means a cable"),
        air_density,
        device,
        vars,
        objective: Objective {
            kind,
            modes,
            weights,
            required_zeta: match kind {
                ObjectiveKind::MinMass => requirement.map_or(0.0, |r| r.zeta),
                _ => 0.0,
            },
        },
        tension_factors,
        adaptive_damping,
        requirement,
        modes: n_modes,
        resolution,
        candidates,
        backend,
        solver: SolverSettings {
            max_iterations,
            tolerance,
            trust_radius,
        },
        spec: SpecSettings {
            design_amplitude_m,
            mr_passive_n_s_per_m: mr_passive,
            cable_damping,
        },
    })
}

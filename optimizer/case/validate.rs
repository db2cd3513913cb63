//! A case file checked and turned into a typed [`Case`]: every problem is collected and
//! reported at once, each with the path of the field the user wrote and the offending value
//! in its units. The ranges and defaults are those of [`super::rules`], which the command-line
//! flags use too. One function per section: cable, design, objective, robust scenarios,
//! requirement, settings.
//!
//! Over 1 000 lines because every section of the case format is checked here, in the order
//! of the format, so that a reader finds each rule beside its neighbours; the device list's
//! reader ([`super::system`]) is to become one schema with it (issue 28), which will shorten
//! both.

use super::rules::{self, show};
use super::schema::{
    CableSection, CaseFile, DesignSection, Factors, ObjectiveSection, RequirementSection,
    RobustSection, SolverSection, SpecSection, SweepSection, VarValue,
};
use super::types::{
    BackendPreference, Case, CaseBending, CaseCable, CaseError, DesignVar, MotionLimits, Problem,
    Requirement, Rigidity, SolverSettings, SpecSettings, VarName, VarSpec,
};
use crate::model::limits::{self, Range};
use crate::model::{
    CableProperties, DeviceKind, Ends, Objective, ObjectiveKind, viscous_coef_from_physical,
};
use serde::Deserialize;
use std::collections::BTreeSet;

/// Collects problems; paths already reported by the shape check are not reported again.
pub(super) struct Checker<'a> {
    problems: Vec<Problem>,
    reported: &'a BTreeSet<String>,
}

impl<'a> Checker<'a> {
    /// A checker; `reported` holds paths already found wrong.
    pub(super) fn new(reported: &'a BTreeSet<String>) -> Self {
        Checker {
            problems: Vec::new(),
            reported,
        }
    }

    /// The problems collected.
    pub(super) fn into_problems(self) -> Vec<Problem> {
        self.problems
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

/// Validates a parsed case file. `reported` holds the paths the shape check already found
/// wrong (of a wrong type), so that they are not reported missing as well.
pub fn validate(
    file: &CaseFile,
    source: &str,
    reported: &BTreeSet<String>,
) -> Result<Case, CaseError> {
    let mut c = Checker {
        problems: Vec::new(),
        reported,
    };
    let cable = cable(&mut c, file.cable.as_ref());
    let air_density = c
        .number(
            "environment.air_density",
            file.environment.as_ref().and_then(|e| e.air_density),
            &limits::AIR_DENSITY,
        )
        .unwrap_or(rules::DEFAULT_AIR_DENSITY);
    let device = device_kind(&mut c, file.device.as_ref().and_then(|d| d.kind.as_deref()));
    let vars = design(&mut c, file.design.as_ref(), device, cable.as_ref());
    let default_objective = ObjectiveSection::default();
    if file.objective.is_none() {
        c.missing("objective", "the [objective] section is missing");
    }
    let objective_file = file.objective.as_ref().unwrap_or(&default_objective);
    let kind = objective_kind(&mut c, objective_file.kind.as_deref());
    let requirement = requirement(
        &mut c,
        file.requirement.as_ref(),
        kind,
        cable.as_ref(),
        air_density,
    );
    let objective = objective(&mut c, objective_file, kind, device, &vars, requirement);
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
    let adaptive_damping = adaptive_damping(&mut c, robust, device, &vars);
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
    Ok(Case {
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
        device,
        vars,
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

/// `cable.intrinsic_damping_ratio`: the bare mode-1 ζ of mass-proportional cable damping (0
/// without it); with bending, the beam's mode 1.
fn intrinsic_damping(c: &mut Checker, s: Option<&CableSection>) -> f64 {
    let path = "cable.intrinsic_damping_ratio";
    let Some(v) = s.and_then(|s| s.intrinsic_damping_ratio) else {
        return 0.0;
    };
    c.number(path, Some(v), &limits::INTRINSIC_DAMPING_RATIO)
        .unwrap_or(0.0)
}

/// A `[cable]` table (already free of fields the caller handles) read and checked: its shape,
/// then [`cable`] and the bending stiffness, checked at the nominal tension (a case's other
/// tension factors are checked where it reads them).
pub(super) fn cable_and_bending(
    c: &mut Checker,
    table: &toml::Table,
) -> (Option<CaseCable>, Option<CaseBending>) {
    let mut whole = toml::Table::new();
    whole.insert("cable".into(), toml::Value::Table(table.clone()));
    let mut problems = Vec::new();
    super::check_shape(&mut whole, &mut problems);
    let bad = !problems.is_empty();
    for p in problems {
        c.fail(&p.path, p.message);
    }
    let section = whole
        .remove("cable")
        .and_then(|v| CableSection::deserialize(v).ok())
        .unwrap_or_default();
    let out = cable(c, Some(&section));
    let out = if bad { None } else { out };
    let bending = bending(c, Some(&section), out.as_ref(), &[1.0]);
    (out, bending)
}

fn cable(c: &mut Checker, s: Option<&CableSection>) -> Option<CaseCable> {
    let Some(s) = s else {
        c.missing("cable", "the [cable] section is missing");
        return None;
    };
    let physical = s.length_m.is_some() || s.mass_per_m.is_some() || s.tension_n.is_some();
    if !physical {
        return nondimensional_cable(c, s);
    }
    if s.lambda2.is_some() {
        c.fail(
            "cable.lambda2",
            "give λ² or the physical data, not both (λ² follows from the data)",
        );
    }
    if s.omega0_rad_s.is_some() {
        c.fail(
            "cable.omega0_rad_s",
            "give ω0 only for a nondimensional cable (it follows from the data)",
        );
    }
    let inclination = c
        .number(
            "cable.inclination_deg",
            s.inclination_deg,
            &limits::INCLINATION_DEG,
        )
        .unwrap_or(0.0);
    let length = c.required("cable.length_m", s.length_m, &limits::LENGTH_M);
    let mass = c.required("cable.mass_per_m", s.mass_per_m, &limits::MASS_PER_M);
    let diameter = c.required("cable.diameter_m", s.diameter_m, &limits::DIAMETER_M);
    let tension = tension(c, s, inclination);
    let ea = axial_stiffness(c, s);
    let cable = CableProperties {
        length_m: length?,
        mass_per_m: mass?,
        tension_n: tension?,
        axial_stiffness_n: ea?,
        inclination_deg: inclination,
        diameter_m: diameter?,
    };
    if let Err(e) = rules::sag_ratio(cable.sag_m(), cable.length_m) {
        c.fail("cable.tension_n", e);
        return None;
    }
    if let Err(e) = rules::lambda2(cable.lambda2(), false) {
        c.fail(
            "cable.axial_stiffness_n",
            format!("the data give λ² = {e}; check EA and the tension"),
        );
        return None;
    }
    Some(CaseCable::Physical(cable))
}

/// The cable's bending stiffness: EI (physical cables) or ξ, with the ends. The beam is
/// modelled taut, so λ² must be 0 (nondimensional) or small enough to neglect (physical) at
/// every tension factor, and ξ must stay in range at every factor (ξ ∝ √T).
fn bending(
    c: &mut Checker,
    s: Option<&CableSection>,
    cable: Option<&CaseCable>,
    factors: &[f64],
) -> Option<CaseBending> {
    let s = s?;
    let ends = s.ends.as_deref();
    let rigidity = match (s.flexural_rigidity_n_m2, s.bending_xi) {
        (None, None) => {
            if let Some(e) = ends {
                c.fail(
                    "cable.ends",
                    format!("\"{e}\" is given without flexural_rigidity_n_m2 or bending_xi"),
                );
            }
            return None;
        }
        (Some(_), Some(_)) => {
            c.fail(
                "cable.bending_xi",
                "give flexural_rigidity_n_m2 or bending_xi, not both (ξ = L√(T/EI))",
            );
            return None;
        }
        (Some(ei), None) => {
            let ei = c.number(
                "cable.flexural_rigidity_n_m2",
                Some(ei),
                &limits::FLEXURAL_RIGIDITY_N_M2,
            )?;
            if matches!(cable, Some(CaseCable::Nondimensional { .. })) {
                c.fail(
                    "cable.flexural_rigidity_n_m2",
                    "needs a physical cable (length_m, mass_per_m, tension_n); a nondimensional one takes bending_xi",
                );
                return None;
            }
            Rigidity::Flexural(ei)
        }
        (None, Some(xi)) => match rules::bending_xi(xi) {
            Ok(xi) => Rigidity::Xi(xi),
            Err(e) => {
                c.fail("cable.bending_xi", e);
                return None;
            }
        },
    };
    let path = match rigidity {
        Rigidity::Flexural(_) => "cable.flexural_rigidity_n_m2",
        Rigidity::Xi(_) => "cable.bending_xi",
    };
    let names = Ends::ALL.map(|e| format!("\"{}\"", e.name())).join(" or ");
    let ends = match ends.map(|e| (e, Ends::from_name(e))) {
        Some((_, Some(ends))) => ends,
        Some((other, None)) => {
            c.fail(
                "cable.ends",
                format!("`{other}` is not an end condition; use {names}"),
            );
            return None;
        }
        None => {
            c.missing(
                "cable.ends",
                format!("is missing: bending needs the end conditions ({names})"),
            );
            return None;
        }
    };
    let bending = CaseBending { rigidity, ends };
    let cable = cable?;
    for &f in factors.iter().filter(|f| f.is_finite() && **f > 0.0) {
        let at = if factors.len() > 1 {
            format!(" at tension factor {}", show(f))
        } else {
            String::new()
        };
        if let Err(e) = rules::bending_xi(bending.xi_at(cable, f)) {
            let given = match rigidity {
                Rigidity::Flexural(ei) => format!("EI = {} N·m² gives ", show(ei)),
                Rigidity::Xi(_) => String::new(),
            };
            c.fail(path, format!("{given}{e}{at}"));
            return None;
        }
        let physical = matches!(cable, CaseCable::Physical(_));
        if let Err(e) = rules::lambda2_with_bending(cable.lambda2_at(f), physical) {
            let path = if physical { path } else { "cable.lambda2" };
            c.fail(path, format!("{e}{at}"));
            return None;
        }
    }
    Some(bending)
}

fn nondimensional_cable(c: &mut Checker, s: &CableSection) -> Option<CaseCable> {
    let Some(lambda2) = s.lambda2 else {
        c.missing(
            "cable",
            "give the physical data (length_m, mass_per_m, tension_n, …) or lambda2",
        );
        return None;
    };
    for (key, present) in [
        ("horizontal_tension_n", s.horizontal_tension_n.is_some()),
        ("axial_stiffness_n", s.axial_stiffness_n.is_some()),
        ("youngs_modulus_pa", s.youngs_modulus_pa.is_some()),
        ("area_m2", s.area_m2.is_some()),
        ("inclination_deg", s.inclination_deg.is_some()),
        ("diameter_m", s.diameter_m.is_some()),
    ] {
        if present {
            c.fail(
                &format!("cable.{key}"),
                "belongs to a physical cable: give length_m, mass_per_m and tension_n too, or leave it out",
            );
        }
    }
    if lambda2 == f64::INFINITY {
        // The flag takes inf (modes --lambda2 inf); a case's cable is swept, forced and
        // simulated, which an inextensible cable is not.
        c.fail(
            "cable.lambda2",
            "inf (an inextensible cable) is taken by `modes --lambda2 inf` for one device; a case or system file takes a finite λ² up to 1e6, which is the inextensible limit to any accuracy a design needs",
        );
        return None;
    }
    let lambda2 = c.number("cable.lambda2", Some(lambda2), &limits::LAMBDA2)?;
    let omega0 = c.number("cable.omega0_rad_s", s.omega0_rad_s, &limits::OMEGA0_RAD_S);
    if s.omega0_rad_s.is_some() && omega0.is_none() {
        return None;
    }
    Some(CaseCable::Nondimensional {
        lambda2,
        omega0_rad_s: omega0,
    })
}

fn tension(c: &mut Checker, s: &CableSection, inclination: f64) -> Option<f64> {
    match (s.tension_n, s.horizontal_tension_n) {
        (Some(_), Some(_)) => {
            c.fail(
                "cable.horizontal_tension_n",
                "give tension_n or horizontal_tension_n, not both",
            );
            None
        }
        (Some(t), None) => c.number("cable.tension_n", Some(t), &limits::TENSION_N),
        (None, Some(h)) => c
            .number("cable.horizontal_tension_n", Some(h), &limits::TENSION_N)
            .map(|h| h / inclination.to_radians().cos()),
        (None, None) => {
            c.missing("cable.tension_n", "is missing");
            None
        }
    }
}

fn axial_stiffness(c: &mut Checker, s: &CableSection) -> Option<f64> {
    match (s.axial_stiffness_n, s.youngs_modulus_pa, s.area_m2) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            c.fail(
                "cable.axial_stiffness_n",
                "give axial_stiffness_n or youngs_modulus_pa with area_m2, not both",
            );
            None
        }
        (Some(ea), None, None) => c.number(
            "cable.axial_stiffness_n",
            Some(ea),
            &limits::AXIAL_STIFFNESS_N,
        ),
        (None, Some(e), Some(a)) => {
            let e = c.number(
                "cable.youngs_modulus_pa",
                Some(e),
                &limits::YOUNGS_MODULUS_PA,
            );
            let a = c.number("cable.area_m2", Some(a), &limits::AREA_M2);
            e.zip(a).map(|(e, a)| e * a)
        }
        (None, Some(_), None) => {
            c.missing(
                "cable.area_m2",
                "is missing (youngs_modulus_pa needs area_m2)",
            );
            None
        }
        (None, None, Some(_)) => {
            c.missing(
                "cable.youngs_modulus_pa",
                "is missing (area_m2 needs youngs_modulus_pa)",
            );
            None
        }
        (None, None, None) => {
            c.missing(
                "cable.axial_stiffness_n",
                "is missing (or give youngs_modulus_pa and area_m2)",
            );
            None
        }
    }
}

fn device_kind(c: &mut Checker, kind: Option<&str>) -> DeviceKind {
    let names = DeviceKind::ALL
        .map(|k| format!("\"{}\"", k.key()))
        .join(" or ");
    match kind.map(|k| (k, DeviceKind::from_key(k))) {
        Some((_, Some(kind))) => kind,
        Some((other, None)) => {
            c.fail(
                "device.kind",
                format!("`{other}` is not a device; use {names}"),
            );
            DeviceKind::Tmd
        }
        None => {
            c.missing("device.kind", format!("is missing ({names})"));
            DeviceKind::Tmd
        }
    }
}

/// A raw variable value: a finite number, or [lo, hi] with lo ≤ hi (equal bounds fix it).
fn raw_var(c: &mut Checker, path: &str, v: &VarValue) -> Option<VarSpec> {
    match v {
        VarValue::Fixed(x) if x.is_finite() => Some(VarSpec::Fixed(*x)),
        VarValue::Fixed(x) => {
            c.fail(path, format!("{} is not a finite number", show(*x)));
            None
        }
        VarValue::Range(r) if r.len() == 2 && r.iter().all(|x| x.is_finite()) => {
            if r[0] > r[1] {
                c.fail(
                    path,
                    format!(
                        "[{}, {}]: the lower bound exceeds the upper",
                        show(r[0]),
                        show(r[1])
                    ),
                );
                return None;
            }
            if r[0] == r[1] {
                return Some(VarSpec::Fixed(r[0]));
            }
            Some(VarSpec::Free { lo: r[0], hi: r[1] })
        }
        VarValue::Range(r) => {
            let shown: Vec<String> = r.iter().map(|&x| show(x)).collect();
            c.fail(
                path,
                format!(
                    "[{}]: expected a number or [lo, hi] of finite numbers",
                    shown.join(", ")
                ),
            );
            None
        }
    }
}

/// How a physical design field becomes its nondimensional variable.
struct Physical<'a> {
    /// The field name (`position_m`).
    key: &'a str,
    /// Its unit.
    unit: &'a str,
    /// Its own range.
    range: Range,
    /// The conversion, or why there is none.
    convert: Result<&'a dyn Fn(f64) -> f64, &'a str>,
}

/// One design variable from its nondimensional field `nd_key` or its physical form, checked
/// against `range` (in nondimensional terms) with messages about the field the user wrote.
fn design_var(
    c: &mut Checker,
    (nd_key, nd): (&str, Option<&VarValue>),
    range: &Range,
    (physical, ph): (Physical, Option<&VarValue>),
) -> Option<VarSpec> {
    let bounds = |spec: VarSpec| match spec {
        VarSpec::Fixed(v) => vec![v],
        VarSpec::Free { lo, hi } => vec![lo, hi],
    };
    match (nd, ph) {
        (Some(_), Some(_)) => {
            c.fail(
                &format!("design.{}", physical.key),
                format!("give {nd_key} or {}, not both", physical.key),
            );
            None
        }
        (Some(v), None) => {
            let path = format!("design.{nd_key}");
            let spec = raw_var(c, &path, v)?;
            let mut ok = true;
            for x in bounds(spec) {
                if let Err(e) = rules::in_range(x, range) {
                    c.fail(&path, e);
                    ok = false;
                }
            }
            ok.then_some(spec)
        }
        (None, Some(v)) => {
            let path = format!("design.{}", physical.key);
            let spec = raw_var(c, &path, v)?;
            let convert = match physical.convert {
                Ok(f) => f,
                Err(why) => {
                    c.fail(&path, why.to_string());
                    return None;
                }
            };
            let mut ok = true;
            for x in bounds(spec) {
                if let Err(e) = rules::in_range(x, &physical.range) {
                    c.fail(&path, e);
                    ok = false;
                    continue;
                }
                let nd_value = convert(x);
                if rules::in_range(nd_value, range).is_err() {
                    c.fail(
                        &path,
                        format!(
                            "{} {} gives {nd_key} = {}, outside {}",
                            show(x),
                            physical.unit,
                            rules::approx(nd_value),
                            rules::describe(range)
                        ),
                    );
                    ok = false;
                }
            }
            ok.then(|| map_spec(spec, convert))
        }
        (None, None) => {
            let path = format!("design.{nd_key}");
            c.missing(&path, format!("is missing (or give {})", physical.key));
            None
        }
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

const NO_PHYSICAL: &str = "needs a physical [cable] (length_m, mass_per_m, tension_n)";

fn design(
    c: &mut Checker,
    s: Option<&DesignSection>,
    device: DeviceKind,
    cable: Option<&CaseCable>,
) -> Vec<DesignVar> {
    let empty = DesignSection::default();
    let s = s.unwrap_or_else(|| {
        c.missing("design", "the [design] section is missing");
        &empty
    });
    let physical = cable.and_then(|c| c.physical()).copied();
    let to_position = physical.map(|p| move |x: f64| x / p.length_m);
    let position = design_var(
        c,
        ("position", s.position.as_ref()),
        &limits::POSITION,
        (
            Physical {
                key: "position_m",
                unit: "m",
                range: limits::POSITION_M,
                convert: to_position
                    .as_ref()
                    .map(|f| f as &dyn Fn(f64) -> f64)
                    .ok_or(NO_PHYSICAL),
            },
            s.position_m.as_ref(),
        ),
    );
    let mut vars = Vec::new();
    if let Some(spec) = position {
        vars.push(DesignVar {
            name: VarName::Position,
            spec,
        });
    }
    match device {
        DeviceKind::Tmd => tmd_design(c, s, physical, &mut vars),
        DeviceKind::Viscous => viscous_design(c, s, physical, &mut vars),
    }
    vars
}

fn tmd_design(
    c: &mut Checker,
    s: &DesignSection,
    physical: Option<CableProperties>,
    vars: &mut Vec<DesignVar>,
) {
    if s.viscous_coef.is_some() {
        c.fail(
            "design.viscous_coef",
            "belongs to a viscous damper, not a TMD",
        );
    }
    let to_mu = physical.map(|p| move |m: f64| m / p.cable_mass_kg());
    let mu = design_var(
        c,
        ("mass_ratio", s.mass_ratio.as_ref()),
        &limits::MASS_RATIO,
        (
            Physical {
                key: "mass_kg",
                unit: "kg",
                range: limits::MASS_KG,
                convert: to_mu
                    .as_ref()
                    .map(|f| f as &dyn Fn(f64) -> f64)
                    .ok_or(NO_PHYSICAL),
            },
            s.mass_kg.as_ref(),
        ),
    );
    // K → ν needs the mass fixed; C → η needs mass and frequency fixed.
    let fixed_mass = match (mu, physical) {
        (Some(VarSpec::Fixed(m)), Some(p)) => Some(m * p.cable_mass_kg()),
        _ => None,
    };
    let omega0 = physical.map(|p| p.omega0_rad_s());
    let to_nu = fixed_mass
        .zip(omega0)
        .map(|(m, w0)| move |k: f64| (k / m).sqrt() / w0);
    let nu = design_var(
        c,
        ("freq_ratio", s.freq_ratio.as_ref()),
        &limits::FREQ_RATIO,
        (
            Physical {
                key: "stiffness_n_per_m",
                unit: "N/m",
                range: limits::STIFFNESS_N_PER_M,
                convert: to_nu.as_ref().map(|f| f as &dyn Fn(f64) -> f64).ok_or(
                    if physical.is_none() {
                        NO_PHYSICAL
                    } else {
                        "needs a fixed mass (mass_ratio or mass_kg) to give ν"
                    },
                ),
            },
            s.stiffness_n_per_m.as_ref(),
        ),
    );
    let fixed_omega_d = match (nu, omega0) {
        (Some(VarSpec::Fixed(n)), Some(w0)) => Some(n * w0),
        _ => None,
    };
    let to_eta = fixed_mass
        .zip(fixed_omega_d)
        .map(|(m, wd)| move |cd: f64| cd / (2.0 * m * wd));
    let eta = design_var(
        c,
        ("damping_ratio", s.damping_ratio.as_ref()),
        &limits::DAMPING_RATIO,
        (
            Physical {
                key: "damping_n_s_per_m",
                unit: "N·s/m",
                range: limits::DAMPING_N_S_PER_M,
                convert: to_eta.as_ref().map(|f| f as &dyn Fn(f64) -> f64).ok_or(
                    if physical.is_none() {
                        NO_PHYSICAL
                    } else {
                        "needs a fixed mass and a fixed frequency (or spring rate) to give η"
                    },
                ),
            },
            s.damping_n_s_per_m.as_ref(),
        ),
    );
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

fn viscous_design(
    c: &mut Checker,
    s: &DesignSection,
    physical: Option<CableProperties>,
    vars: &mut Vec<DesignVar>,
) {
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
    let xi = design_var(
        c,
        ("viscous_coef", s.viscous_coef.as_ref()),
        &limits::VISCOUS_COEF,
        (
            Physical {
                key: "damping_n_s_per_m",
                unit: "N·s/m",
                range: limits::DAMPING_N_S_PER_M,
                convert: to_xi
                    .as_ref()
                    .map(|f| f as &dyn Fn(f64) -> f64)
                    .ok_or(NO_PHYSICAL),
            },
            s.damping_n_s_per_m.as_ref(),
        ),
    );
    if let Some(spec) = xi {
        vars.push(DesignVar {
            name: VarName::ViscousCoef,
            spec,
        });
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
    device: DeviceKind,
    vars: &[DesignVar],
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
        } else if m == 0 && !device.has_damper_mode() {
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
                if let Err(e) = rules::in_range(x, &limits::WEIGHT) {
                    c.fail("objective.weights", e);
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
            None if !device.has_damper_mode() => c.fail("objective.kind", "min-mass needs a TMD"),
            None => {}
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

fn adaptive_damping(
    c: &mut Checker,
    robust: &RobustSection,
    device: DeviceKind,
    vars: &[DesignVar],
) -> bool {
    let adaptive = robust.adaptive_damping.unwrap_or(false);
    if adaptive && !device.has_damper_mode() {
        c.fail(
            "robust.adaptive_damping",
            "an MR element's damping can be re-chosen only on a TMD",
        );
    } else if adaptive
        && !vars
            .iter()
            .any(|v| v.name == VarName::DampingRatio && v.spec.is_free())
    {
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

//! The specification of a device list (`spec.json`, `spec.csv`), in the one-device
//! specification's sections where they apply: the cable, the criterion, every mode of every
//! scenario with its Scruton number and margin, the limits and the warnings; each device as
//! its result document lists it (its parameters, physical values, network, loads and MR
//! element, [`DeviceDoc`]). `run --out` and `spec RESULT.json` write the same.

use super::amplitude::{self, AmplitudeSpec, ListPart};
use super::modes::{DamperModes, Solved, every_mode};
use super::sensitivity::list_sensitivity;
use super::{
    CableSpec, Context, ForcedSpec, ListSensitivity, ModeSpec, RequirementSpec, amplitude_warnings,
    loads,
};
use crate::case::VarName;
use crate::case::devices::ListCase;
use crate::export::result::{
    BendingDoc, DeviceDoc, LimitsDoc, ObjectiveDoc, ResultDoc, ResultKind, SweepDoc,
};
use crate::export::sheet::csv_text;
use crate::refine::list::{ListEvaluation, ListProblem, ListResult};
use serde::Serialize;

/// The specification of one cable's device list.
#[derive(Clone, Debug, Serialize)]
pub struct ListSpec {
    /// [`crate::export::RESULT_FORMAT`].
    pub format: u32,
    /// `several-devices`.
    pub kind: ResultKind,
    /// Case name.
    pub case: String,
    /// Case description.
    pub description: Option<String>,
    /// The command that produced it.
    pub command: String,
    /// The cable, where it is physical (its `id` in a whole bridge); null for a case given
    /// by λ² alone.
    pub cable: Option<CableSpec>,
    /// The criterion, if the case has one.
    pub requirement: Option<RequirementSpec>,
    /// The objective and its value.
    pub objective: ObjectiveDoc,
    /// The devices, in file order.
    pub devices: Vec<DeviceDoc>,
    /// The tension scenarios.
    pub scenarios: Vec<ListScenarioSpec>,
    /// Every damper mode (0, with its device) and cable mode 1..N in every scenario.
    pub modes: Vec<ModeSpec>,
    /// Every listed mode meets the requirement in every scenario.
    pub requirement_met: bool,
    /// Smallest ζ − ζ_req over the listed modes and scenarios.
    pub margin: Option<f64>,
    /// Each device's tolerances.
    pub sensitivity: ListSensitivity,
    /// Damping against amplitude with the MR element as it behaves, in the device that
    /// carries it, the others linear as designed (none where no device can carry it or the
    /// cable is given by λ² alone).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<ListAmplitude>,
    /// The forced response at nominal tension (physical cable; not for a case without a
    /// finite λ²).
    pub forced_response: Option<ForcedSpec>,
    /// The stroke and force limits against the design.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsDoc>,
    /// Whether every scenario's modes were verified by the argument principle.
    pub verified: bool,
    /// What the design search evaluated (the run's record; 0 points for a fixed case).
    pub sweep: SweepDoc,
    /// What a reviewer should look at.
    pub warnings: Vec<String>,
}

/// The amplitude study of a device list: one device carries the MR element (the first TMD
/// or tuned inerter, else the first plain viscous damper: the device `simulate` puts it in,
/// [`crate::design::list_element`]); the others are linear as designed, their forces
/// condensed onto its point in the nonlinear mode (docs/model.md §11.4) and in the system
/// the first harmonic solves (the transfer-matrix function, §9).
#[derive(Clone, Debug, Serialize)]
pub struct ListAmplitude {
    /// The device that carries the element (index in file order).
    pub device: usize,
    /// The other devices, linear as designed (indices).
    pub beside: Vec<usize>,
    /// The study, as one device's.
    #[serde(flatten)]
    pub study: AmplitudeSpec,
}

/// The amplitude study of the list's design `r` (`doc` its result document, whose device
/// carries the sized Bingham element), with its warnings; None where no device can carry
/// the element or the cable is not physical.
fn list_amplitude(
    case: &ListCase,
    r: &ListResult,
    doc: &ResultDoc,
    nominal: usize,
    warnings: &mut Vec<String>,
) -> Option<ListAmplitude> {
    // A list whose devices have no MR element to size (springs, or a cable given by λ²
    // alone) has no study; one that has, and none, is told why.
    let sized_any = doc.devices.iter().any(|d| d.mr.is_some());
    let at = &r.evaluation.scenarios[nominal];
    let element = crate::design::list_element(
        case,
        &r.evaluation.values,
        (&at.spectrum, &at.system),
        &case.name,
    );
    let (one, design, list) = match element {
        Ok(e) => e,
        Err(why) => {
            if sized_any {
                warnings.push(format!("no amplitude study of the MR element: {why}"));
            }
            return None;
        }
    };
    let ctx = Context::new(&one, &design).ok()?;
    let sized = doc
        .devices
        .get(list.element)
        .and_then(|d| d.mr.as_ref())
        .and_then(|m| m.yield_force_n);
    let part = ListPart {
        systems: r
            .evaluation
            .scenarios
            .iter()
            .map(|s| s.system.clone())
            .collect(),
        element: list.element,
        beside: list.beside,
    };
    let (_, target_modes) = loads::load_modes(&ctx);
    let study = amplitude::amplitude(
        &ctx,
        loads::design_amplitude(&ctx),
        &target_modes,
        sized,
        (true, Some(&part)),
    );
    amplitude_warnings(&ctx, &study, warnings);
    Some(ListAmplitude {
        device: list.element,
        beside: (0..case.devices.len())
            .filter(|&i| i != list.element)
            .collect(),
        study,
    })
}

/// One tension scenario of a device list's specification.
#[derive(Clone, Debug, Serialize)]
pub struct ListScenarioSpec {
    /// Index (the `scenario` of the modes and loads).
    pub index: usize,
    /// Tension over the nominal.
    pub tension_factor: f64,
    /// Tension, N (physical cable).
    pub tension_n: Option<f64>,
    /// λ² of the model (0 for a tensioned beam, modelled taut).
    pub lambda2: f64,
    /// ω0, rad/s, if known.
    pub omega0_rad_s: Option<f64>,
    /// c̄ = c/(mω0) of intrinsic damping.
    pub intrinsic: f64,
    /// The bending stiffness, if the cable is a tensioned beam.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bending: Option<BendingDoc>,
    /// Whether the root finder verified every mode.
    pub verified: bool,
}

/// The specification of the design `r` of `case` from its result document `doc`, with the
/// `warnings` about the design itself (a recorded value outside its range).
pub fn list_spec(
    case: &ListCase,
    r: &ListResult,
    doc: ResultDoc,
    mut warnings: Vec<String>,
) -> ListSpec {
    let problem = ListProblem::new(case);
    let physical = case.cable.physical();
    let solved: Vec<Solved> = r
        .evaluation
        .scenarios
        .iter()
        .zip(&problem.scenarios)
        .map(|(sc, p)| Solved {
            spectrum: &sc.spectrum,
            factor: p.cable.factor,
            intrinsic: p.cable.intrinsic,
            model: p.cable.model(),
            omega0_rad_s: p.omega0_rad_s,
        })
        .collect();
    let nominal =
        crate::refine::problem::nearest_nominal(problem.scenarios.iter().map(|s| s.cable.factor));
    let mut mode_warnings = Vec::new();
    let modes = every_mode(
        case,
        physical,
        &solved,
        (nominal, DamperModes::PerDevice),
        &mut mode_warnings,
    );
    mode_warnings.append(&mut warnings);
    if doc.limits.as_ref().is_some_and(|l| !l.met) {
        mode_warnings.push("the design exceeds a stroke or force limit (see limits)".into());
    }
    let positions: Vec<f64> = case
        .devices
        .iter()
        .zip(&r.evaluation.values)
        .filter_map(|(t, v)| t.value(v, VarName::Position))
        .collect();
    let bending_at = |factor: f64| {
        case.bending
            .as_ref()
            .and_then(|b| BendingDoc::of(b, &case.cable, factor, &positions))
    };
    let scenarios = problem
        .scenarios
        .iter()
        .zip(&r.evaluation.scenarios)
        .enumerate()
        .map(|(index, (p, sc))| ListScenarioSpec {
            index,
            tension_factor: p.cable.factor,
            tension_n: physical.map(|c| c.tension_n * p.cable.factor),
            lambda2: p.cable.lambda2,
            omega0_rad_s: p.omega0_rad_s,
            intrinsic: p.cable.intrinsic,
            bending: bending_at(p.cable.factor),
            verified: sc.spectrum.verified,
        })
        .collect();
    let margin = doc.margin();
    let weakest = r
        .evaluation
        .scenarios
        .iter()
        .flat_map(|s| s.zeta.iter().flatten())
        .fold(f64::INFINITY, |a, &z| a.min(z));
    let physical_values: Vec<_> = doc.devices.iter().map(|d| d.physical.as_ref()).collect();
    let sensitivity = list_sensitivity(
        &problem,
        &r.evaluation.values,
        &physical_values,
        (weakest, margin, nominal),
        &mut mode_warnings,
    );
    let forced_response = forced_response(case, &problem, &r.evaluation, nominal);
    let amplitude = list_amplitude(case, r, &doc, nominal, &mut mode_warnings);
    // The element's device's sized element in the nonlinear model at the design amplitude,
    // as one device's specification gives it (not with an `[mr]` section's element).
    let mut devices = doc.devices;
    if case.mr.is_none()
        && let Some(a) = &amplitude
        && let Some(mr) = devices.get_mut(a.device).and_then(|d| d.mr.as_mut())
    {
        mr.at_design = a.study.sized_at_design(nominal, mr.reference_mode);
        mode_warnings.extend(a.study.sized_locked_warning(nominal, mr.reference_mode));
    }
    ListSpec {
        format: doc.format,
        kind: ResultKind::SeveralDevices,
        cable: physical.map(|c| CableSpec::of(case, c, doc.cable_id.clone(), bending_at(1.0))),
        requirement: RequirementSpec::of(case),
        case: doc.case,
        description: doc.description,
        command: doc.command,
        objective: doc.objective,
        devices,
        scenarios,
        modes,
        requirement_met: doc.requirement_met,
        margin,
        sensitivity,
        amplitude,
        forced_response,
        limits: doc.limits,
        verified: doc.verified == Some(true),
        sweep: doc.sweep,
        warnings: mode_warnings,
    }
}

/// The first-mode forced response of the design at nominal tension `nominal` with the case's
/// `spec.cable_damping`, as the one-device specification's ([`ForcedSpec::of`]); none for a
/// cable given by λ² alone or without a finite λ².
fn forced_response(
    case: &ListCase,
    problem: &ListProblem,
    e: &ListEvaluation,
    nominal: usize,
) -> Option<ForcedSpec> {
    let omega0 = problem.scenarios[nominal].omega0_rad_s?;
    let system = &e.scenarios[nominal].system;
    system
        .lambda2
        .is_finite()
        .then(|| ForcedSpec::of(system, case.spec.cable_damping, omega0))
}

/// Columns of a device list's `spec.csv`: one row per device (per cable of a bridge), the
/// one-device sheet's names where they mean the same.
pub const LIST_CSV_COLUMNS: [&str; 28] = [
    "case",
    "cable",
    "device",
    "length_m",
    "mass_per_m",
    "tension_n",
    "diameter_m",
    "lambda2",
    "kind",
    "position_m",
    "position",
    "mass_kg",
    "inertance_kg",
    "stiffness_n_per_m",
    "damping_n_s_per_m",
    "support_stiffness_n_per_m",
    "parallel_stiffness_n_per_m",
    "weakest_mode",
    "weakest_zeta",
    "required_zeta",
    "margin",
    "pass",
    "stroke_m",
    "damper_force_n",
    "stiffness_tol_lo_pct",
    "stiffness_tol_hi_pct",
    "damping_tol_lo_pct",
    "damping_tol_hi_pct",
];

/// A device list's `spec.csv` (every cable of `specs`).
pub fn list_csv(specs: &[ListSpec]) -> String {
    let cell = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    let mut out = LIST_CSV_COLUMNS.join(",");
    out.push('\n');
    for s in specs {
        let weak = s
            .modes
            .iter()
            .filter(|m| m.targeted)
            .filter_map(|m| m.zeta.map(|z| (m.number, z)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let cable = s.cable.as_ref();
        for (d, tol) in s.devices.iter().zip(&s.sensitivity.devices) {
            let range = |keys: &[&str]| keys.iter().find_map(|k| tol.ranges.get(*k));
            let stiffness = range(&["stiffness_n_per_m", "stiffness"]);
            let damping = range(&["damping_n_s_per_m", "damping_ratio", "viscous_coef"]);
            let phys = |key: &str| d.physical.as_ref().and_then(|p| p.get(key).copied());
            let largest = |f: fn(&crate::export::result::LoadDoc) -> Option<f64>| {
                d.loads.iter().flatten().filter_map(f).reduce(f64::max)
            };
            let row = [
                csv_text(&s.case),
                csv_text(cable.and_then(|c| c.id.as_deref()).unwrap_or("")),
                d.index.to_string(),
                cell(cable.map(|c| c.length_m)),
                cell(cable.map(|c| c.mass_per_m)),
                cell(cable.map(|c| c.tension_n)),
                cell(cable.map(|c| c.diameter_m)),
                cell(
                    s.scenarios
                        .first()
                        .map(|sc| cable.map_or(sc.lambda2, |c| c.lambda2)),
                ),
                d.kind.to_string(),
                cell(phys("position_m")),
                cell(d.parameters.get("position").copied()),
                cell(phys("mass_kg")),
                cell(phys("inertance_kg")),
                cell(phys("stiffness_n_per_m")),
                cell(phys("damping_n_s_per_m")),
                cell(phys("support_stiffness_n_per_m")),
                cell(phys("parallel_stiffness_n_per_m")),
                weak.map_or(String::new(), |w| w.0.to_string()),
                cell(weak.map(|w| w.1)),
                cell(s.requirement.as_ref().map(|q| q.zeta)),
                cell(s.margin),
                s.requirement
                    .as_ref()
                    .map_or(String::new(), |_| s.requirement_met.to_string()),
                cell(largest(|l| l.stroke_m)),
                cell(largest(|l| l.force_n)),
                cell(stiffness.map(|t| t.lo_pct)),
                cell(stiffness.map(|t| t.hi_pct)),
                cell(damping.map(|t| t.lo_pct)),
                cell(damping.map(|t| t.hi_pct)),
            ];
            out.push_str(&row.join(","));
            out.push('\n');
        }
    }
    out
}

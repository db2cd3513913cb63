//! The fabrication specification of a design: the device in physical units, what it does for
//! every mode in every tension scenario ([`modes`]), the sensitivity a reviewer asks for
//! ([`sensitivity`]), the loads for sizing the hardware and the MR element ([`loads`];
//! docs/model.md §6–7). Built from the case and the design alone, so `run --out` and
//! `spec RESULT.json` give the same document.

pub mod amplitude;
pub mod list;
mod loads;
mod modes;
mod sensitivity;

pub use modes::{listed_zetas, target_zetas};

use super::result::{BendingDoc, physical};
use crate::case::{Case, CheckedFile, VarName};
use crate::model::{CableModel, CableProperties, Closed, bare_modes};
use crate::refine::{Design, Scenario, motion, nominal_scenario, scenarios};
use crate::roots::{Spectrum, solve_modes};
use serde::Serialize;
use std::collections::BTreeMap;

/// Why no specification can be written.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpecError {
    /// The case describes its cable by λ² only.
    #[error(
        "case `{0}` gives no physical cable (length_m, mass_per_m, tension_n, diameter_m in [cable]): a fabrication specification needs physical units"
    )]
    NotPhysical(String),
    /// A plot could not be drawn.
    #[error("plotting {0}: {1}")]
    Plot(String, String),
}

/// The cable.
#[derive(Clone, Debug, Serialize)]
pub struct CableSpec {
    /// Identifier in a whole-bridge schedule.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// Chord length, m.
    pub length_m: f64,
    /// Mass per length, kg/m.
    pub mass_per_m: f64,
    /// Chord tension, N.
    pub tension_n: f64,
    /// Outer diameter, m.
    pub diameter_m: f64,
    /// Irvine's λ².
    pub lambda2: f64,
    /// ω0 = (π/L)√(T/m), rad/s.
    pub omega0_rad_s: f64,
    /// Axial stiffness EA, N.
    pub axial_stiffness_n: f64,
    /// Inclination, degrees.
    pub inclination_deg: f64,
    /// Mid-span sag, m.
    pub sag_m: f64,
    /// Bare-cable frequencies of modes 1..N, Hz.
    pub bare_freq_hz: Vec<f64>,
    /// m/(ρ_air·D²).
    pub mass_parameter: f64,
    /// The bending stiffness at the nominal tension, if the cable is a tensioned beam (the
    /// bare frequencies are then the beam's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bending: Option<BendingDoc>,
}

/// The damping criterion.
#[derive(Clone, Debug, Serialize)]
pub struct RequirementSpec {
    /// Scruton number it came from.
    pub scruton: Option<f64>,
    /// Required ζ of every target mode.
    pub zeta: f64,
    /// Air density, kg/m³.
    pub air_density: f64,
}

/// The device in physical units (nominal tension).
#[derive(Clone, Debug, Serialize)]
pub struct DeviceSpec {
    /// `tmd` or `viscous`.
    pub kind: crate::model::ClosedKind,
    /// Distance from the lower anchorage along the chord, m.
    pub position_m: f64,
    /// x/L.
    pub position: f64,
    /// TMD mass, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// TMD spring rate, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stiffness_n_per_m: Option<f64>,
    /// Damping coefficient at the nominal tension, N·s/m.
    pub damping_n_s_per_m: f64,
    /// TMD natural frequency √(K/M)/2π, Hz.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    /// TMD damping ratio η = C/(2M·ω_d) at the nominal tension.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
    /// μ = M/(mL).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_ratio: Option<f64>,
    /// ν = ω_d/ω0 at the nominal tension.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub freq_ratio: Option<f64>,
    /// ξ_v = C/(2mLω0) at the nominal tension.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub viscous_coef: Option<f64>,
}

/// One tension scenario.
#[derive(Clone, Debug, Serialize)]
pub struct ScenarioSpec {
    /// Index (the `scenario` of the modes).
    pub index: usize,
    /// Tension over the nominal.
    pub tension_factor: f64,
    /// Tension, N.
    pub tension_n: f64,
    /// λ².
    pub lambda2: f64,
    /// ω0, rad/s.
    pub omega0_rad_s: f64,
    /// The damping coefficient in this scenario (differs with adaptive damping), N·s/m.
    pub damping_n_s_per_m: f64,
    /// Whether the root finder verified every mode.
    pub verified: bool,
}

/// One mode in one scenario.
#[derive(Clone, Debug, Serialize)]
pub struct ModeSpec {
    /// 0 for the damper mode, n for cable mode n.
    pub number: usize,
    /// The device that owns a damper mode (a device list's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub device: Option<usize>,
    /// Scenario index.
    pub scenario: usize,
    /// The scenario's tension factor.
    pub tension_factor: f64,
    /// Whether the case's objective lists this mode.
    pub targeted: bool,
    /// |S|·ω0/2π, Hz.
    pub freq_hz: Option<f64>,
    /// Damping ratio (the total: the device's and the cable's own).
    pub zeta: Option<f64>,
    /// The cable's intrinsic part, c̄/(2ω_n) of its bare mode n (cases with intrinsic
    /// damping; cable modes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub intrinsic_zeta: Option<f64>,
    /// ζ less the intrinsic part: what the device adds (cases with intrinsic damping).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub device_zeta: Option<f64>,
    /// m·ζ/(ρ_air·D²).
    pub scruton: Option<f64>,
    /// Required ζ (target modes with a requirement).
    pub required_zeta: Option<f64>,
    /// ζ − ζ_req.
    pub margin: Option<f64>,
    /// ζ ≥ ζ_req.
    pub pass: Option<bool>,
    /// Root-finder status.
    pub status: &'static str,
}

/// An interval of one device property over which the criterion holds.
#[derive(Clone, Debug, Serialize)]
pub struct Tolerance {
    /// The design value (physical unit of the property).
    pub design: f64,
    /// Lowest value meeting the criterion.
    pub lo: f64,
    /// Highest value meeting the criterion.
    pub hi: f64,
    /// (lo/design − 1) in %.
    pub lo_pct: f64,
    /// (hi/design − 1) in %.
    pub hi_pct: f64,
    /// The search stopped at its bound, not at a failure: the range is wider.
    pub lo_at_search_bound: bool,
    /// As `lo_at_search_bound`, upwards.
    pub hi_at_search_bound: bool,
}

/// The half-value bandwidth of the damping coefficient for one mode (dissertation §8).
#[derive(Clone, Debug, Serialize)]
pub struct HalfValueBandwidth {
    /// Mode.
    pub mode: usize,
    /// The peak ζ over the damping coefficient, other parameters fixed.
    pub peak_zeta: f64,
    /// The coefficient at the peak, N·s/m.
    pub peak_damping_n_s_per_m: f64,
    /// The coefficient below the peak where ζ is half the peak, N·s/m.
    pub lo_n_s_per_m: Option<f64>,
    /// The coefficient above the peak where ζ is half the peak, N·s/m.
    pub hi_n_s_per_m: Option<f64>,
    /// hi − lo, N·s/m.
    pub bandwidth_n_s_per_m: Option<f64>,
}

/// The sensitivity of the design.
#[derive(Clone, Debug, Serialize)]
pub struct Sensitivity {
    /// What "still works" means: "requirement" (ζ_req) or "90% of design" (no requirement).
    pub criterion: &'static str,
    /// The ζ every target mode must keep in every scenario.
    pub criterion_zeta: f64,
    /// Spring rate range (N/m) with M and C fixed (TMD).
    pub detuning_stiffness_n_per_m: Option<Tolerance>,
    /// The same range as ν at nominal tension (TMD).
    pub detuning_freq_ratio: Option<Tolerance>,
    /// Damping coefficient range (N·s/m), every scenario's coefficient scaled together.
    pub damping_n_s_per_m: Option<Tolerance>,
    /// Half-value bandwidths of the damping coefficient, nominal tension, target cable modes.
    pub half_value_bandwidth: Vec<HalfValueBandwidth>,
}

/// The sensitivity of a device list's design: each device's tolerances, the other devices
/// at their design.
#[derive(Clone, Debug, Serialize)]
pub struct ListSensitivity {
    /// What "still works" means: "requirement" (ζ_req) or "90% of design" (no requirement).
    pub criterion: &'static str,
    /// The ζ every listed mode must keep in every scenario.
    pub criterion_zeta: f64,
    /// Per device, in file order.
    pub devices: Vec<DeviceSensitivity>,
}

/// One device's tolerances in a device list.
#[derive(Clone, Debug, Serialize)]
pub struct DeviceSensitivity {
    /// Index in file order.
    pub device: usize,
    /// Its kind.
    pub kind: crate::model::DeviceKind,
    /// The ranges over which the criterion holds, keyed as the device's parameters and
    /// physical values: its spring rate's (`freq_ratio` and `stiffness_n_per_m` of a TMD or
    /// tuned inerter, its mass or inertance and its dashpot fixed; a spring's `stiffness`)
    /// and its damping coefficient's (`damping_ratio` or `viscous_coef`, and
    /// `damping_n_s_per_m`). None where a range cannot be given (a free-form network, a
    /// parameter at 0, a design that misses the criterion).
    pub ranges: BTreeMap<String, Tolerance>,
    /// Half-value bandwidths of its damping coefficient, nominal tension, listed cable
    /// modes (physical cable).
    pub half_value_bandwidth: Vec<HalfValueBandwidth>,
}

/// Loads of one mode at the design amplitude.
#[derive(Clone, Debug, Serialize)]
pub struct ModeLoad {
    /// Mode.
    pub number: usize,
    /// Frequency, Hz (Im S·ω0/2π).
    pub freq_hz: f64,
    /// |v(x_d)| over the antinode amplitude.
    pub participation: f64,
    /// Cable amplitude at the device, m.
    pub amplitude_at_device_m: f64,
    /// Damper stroke amplitude |1 − β|·amplitude (TMD) or the amplitude (viscous), m.
    pub stroke_m: f64,
    /// TMD mass amplitude |β|·amplitude, m.
    pub mass_amplitude_m: Option<f64>,
    /// Peak stroke velocity, m/s.
    pub stroke_velocity_m_s: f64,
    /// Peak damper force C·ω·stroke, N.
    pub damper_force_n: f64,
    /// Peak spring force K·stroke, N (TMD).
    pub spring_force_n: Option<f64>,
}

/// Loads for sizing the hardware (nominal tension).
#[derive(Clone, Debug, Serialize)]
pub struct Loads {
    /// Cable amplitude at the antinode, m (each mode taken alone).
    pub design_amplitude_m: f64,
    /// The mode the MR element is sized on (the first target cable mode).
    pub reference_mode: usize,
    /// Per target cable mode.
    pub per_mode: Vec<ModeLoad>,
    /// Largest stroke, m.
    pub stroke_m: f64,
    /// Largest damper force, N.
    pub damper_force_n: f64,
    /// Largest spring force, N (TMD).
    pub spring_force_n: Option<f64>,
    /// Largest TMD mass amplitude, m (clearance).
    pub mass_amplitude_m: Option<f64>,
}

pub use crate::export::result::{MrAtDesign, MrScenario};

/// The MR element (Bingham model, docs/model.md §7).
#[derive(Clone, Debug, Serialize)]
pub struct MrSpec {
    /// Passive viscous part C0, N·s/m.
    pub passive_n_s_per_m: f64,
    /// The mode it is sized on.
    pub reference_mode: usize,
    /// Per scenario: the current schedule in terms of force.
    pub per_scenario: Vec<MrScenario>,
}

/// The forced response at nominal tension (docs/model.md §6).
#[derive(Clone, Debug, Serialize)]
pub struct ForcedSpec {
    /// c̄ = c/(mω0) used.
    pub cable_damping: f64,
    /// Peak |v(L/2)| with the device over the bare peak, first-mode band.
    pub peak_ratio: f64,
    /// Peak frequencies with the device, Hz.
    pub peaks_hz: Vec<f64>,
    /// The bare cable's peak, Hz.
    pub bare_peak_hz: f64,
}

/// The specification of one device.
#[derive(Clone, Debug, Serialize)]
pub struct Spec {
    /// [`crate::export::RESULT_FORMAT`]: the documents' format (a device list's
    /// specification, [`list::ListSpec`], has the same).
    pub format: u32,
    /// Case name.
    pub case: String,
    /// Case description.
    pub description: Option<String>,
    /// The command that produced it.
    pub command: String,
    /// The cable.
    pub cable: CableSpec,
    /// The criterion, if the case has one.
    pub requirement: Option<RequirementSpec>,
    /// The device.
    pub device: DeviceSpec,
    /// The tension scenarios.
    pub scenarios: Vec<ScenarioSpec>,
    /// Every mode 0..N in every scenario.
    pub modes: Vec<ModeSpec>,
    /// Every target mode meets the requirement in every scenario.
    pub requirement_met: bool,
    /// Smallest ζ − ζ_req over target modes and scenarios.
    pub margin: Option<f64>,
    /// Sensitivity.
    pub sensitivity: Sensitivity,
    /// Loads.
    pub loads: Loads,
    /// The MR element.
    pub mr: MrSpec,
    /// The forced response.
    pub forced_response: ForcedSpec,
    /// Damping against cable amplitude with the MR element as it behaves.
    pub amplitude: amplitude::AmplitudeSpec,
    /// The stroke and force limits (`[requirement] max_stroke_m`, `max_force_n`) against the
    /// design, every scenario and target cable mode.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<crate::export::result::LimitsDoc>,
    /// What the design search evaluated (with `run`, or from a result's record).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSummary>,
    /// What a reviewer should look at.
    pub warnings: Vec<String>,
}

/// What the design search behind a specification evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SweepSummary {
    /// Design points of the grid.
    pub points: u64,
    /// Points × tension scenarios evaluated.
    pub evaluations: u64,
    /// Evaluations the point solver could not complete.
    pub failed: u64,
}

impl SweepSummary {
    /// Failures above this share of the evaluations are worth a warning.
    pub const WARN_SHARE: f64 = 0.01;

    /// The warning for many failed evaluations, if they are many.
    pub fn warning(&self) -> Option<String> {
        let share = self.failed as f64 / self.evaluations.max(1) as f64;
        (share > Self::WARN_SHARE).then(|| {
            format!(
                "{} of {} sweep evaluations ({:.1} %) failed: the design space has regions the point solver could not solve, and the optimum could lie there; narrow the design ranges",
                self.failed,
                self.evaluations,
                100.0 * share
            )
        })
    }
}

/// The warning for an amplitude study that finds the requirement met at no amplitude and no
/// current (a Bouc–Wen element locked at every current): the linear design may meet it while
/// its MR element, as it behaves, does not. `run` prints it in its summary too.
pub fn met_nowhere(amplitude: &amplitude::AmplitudeSpec) -> Option<String> {
    let nowhere = amplitude.required_zeta.is_some()
        && !amplitude.per_current.is_empty()
        && amplitude.schedule_meets_requirement_m.is_empty()
        && amplitude
            .per_current
            .iter()
            .all(|c| c.meets_requirement_m.is_empty());
    nowhere.then(|| {
        format!(
            "the amplitude study finds the requirement met at no amplitude and no current: the MR element ({}) as it behaves does not give the linear design's damping anywhere on the study's grid, although the linear design meets it",
            amplitude.source
        )
    })
}

/// What every part of a specification reads: the case, the design, and the design solved in
/// every scenario.
struct Context<'a> {
    case: &'a Case,
    design: &'a Design,
    cable: CableProperties,
    scens: Vec<Scenario>,
    nominal: usize,
    systems: Vec<Closed<f64>>,
    spectra: Vec<Spectrum>,
}

impl<'a> Context<'a> {
    fn new(case: &'a Case, design: &'a Design) -> Result<Self, SpecError> {
        let cable = *case
            .file
            .cable
            .physical()
            .ok_or_else(|| SpecError::NotPhysical(case.file.name.clone()))?;
        let scens = scenarios(case);
        let nominal = nominal_scenario(&scens);
        let systems: Vec<Closed<f64>> = scens
            .iter()
            .enumerate()
            .map(|(i, sc)| design.system(sc, i))
            .collect();
        let spectra = systems
            .iter()
            .map(|sys| solve_modes(sys, case.file.modes))
            .collect();
        Ok(Self {
            case,
            design,
            cable,
            scens,
            nominal,
            systems,
            spectra,
        })
    }

    /// ω0 in scenario `s`, rad/s.
    fn omega0(&self, s: usize) -> f64 {
        self.scens[s]
            .omega0_rad_s
            .unwrap_or_else(|| self.cable.omega0_rad_s())
    }

    /// The physical values of the design in scenario `s`.
    fn built(&self, s: usize) -> super::PhysicalDesign {
        physical(self.case, self.design, s).expect("a physical cable has physical values")
    }
}

/// The sized Bingham element's yield force at the nominal tension (None without one).
fn sized_yield(ctx: &Context, mr: &MrSpec) -> Option<f64> {
    mr.per_scenario
        .iter()
        .find(|m| m.scenario == ctx.nominal)
        .and_then(|m| m.yield_force_n)
}

/// What a reviewer should know of an amplitude study: failed points, a requirement met
/// nowhere, an element used beyond the motion it was fitted to.
fn amplitude_warnings(
    ctx: &Context,
    amplitude: &amplitude::AmplitudeSpec,
    warnings: &mut Vec<String>,
) {
    if amplitude.failures > 0 {
        warnings.push(format!(
            "the amplitude study's fixed point failed at {} points (status not-converged or not-verified in spec.json): those amplitudes have no damping figure",
            amplitude.failures
        ));
    }
    warnings.extend(met_nowhere(amplitude));
    if let (Some(from), Some(f)) = (
        amplitude.extrapolates_from_m,
        ctx.case.file.mr.as_ref().and_then(|m| m.fitted),
    ) {
        warnings.push(format!(
            "the MR element was fitted to test records up to {:.3} m/s and {:.1} mm of stroke ([mr] fitted_*); the amplitude study uses it beyond from A = {:.4} m: its damping there is an extrapolation",
            f.max_velocity_m_s,
            1e3 * f.max_stroke_m,
            from
        ));
    }
}

/// The amplitude study of `design` for `case` alone, as the specification builds it; with
/// `nonlinear` false, the first harmonic only (the benchmark's reference).
pub fn amplitude_study(
    case: &Case,
    design: &Design,
    nonlinear: bool,
) -> Result<amplitude::AmplitudeSpec, SpecError> {
    let ctx = Context::new(case, design)?;
    let mr = loads::mr_element(&ctx, &mut Vec::new());
    let (_, target_modes) = loads::load_modes(&ctx);
    Ok(amplitude::amplitude(
        &ctx,
        loads::design_amplitude(&ctx),
        &target_modes,
        sized_yield(&ctx, &mr),
        (nonlinear, None),
    ))
}

/// The specification of `design` for `case` (a cable id for whole-bridge schedules).
pub fn build_spec(
    case: &Case,
    design: &Design,
    command: &str,
    id: Option<String>,
) -> Result<Spec, SpecError> {
    let ctx = Context::new(case, design)?;
    let mut warnings = Vec::new();
    let modes = modes::mode_specs(&ctx, &mut warnings);
    let targeted: Vec<&ModeSpec> = modes.iter().filter(|m| m.targeted).collect();
    // A target mode the root finder did not find has no margin: the requirement is not met,
    // and the margin is that of the modes found (never −∞).
    let missing: Vec<String> = targeted
        .iter()
        .filter(|m| m.zeta.is_none())
        .map(|m| format!("mode {} (tension × {})", m.number, m.tension_factor))
        .collect();
    if !missing.is_empty() {
        warnings.push(format!(
            "target {} not found by the root finder: the requirement cannot be shown to hold",
            missing.join(", ")
        ));
    }
    let margin = case
        .file
        .requirement
        .and_then(|_| targeted.iter().filter_map(|m| m.margin).reduce(f64::min));
    let weakest = targeted
        .iter()
        .map(|m| m.zeta.unwrap_or(0.0))
        .fold(f64::INFINITY, f64::min);
    let sensitivity = sensitivity::sensitivity(&ctx, weakest, margin, &mut warnings);
    let loads = loads::loads(&ctx);
    let mut mr = loads::mr_element(&ctx, &mut warnings);
    let (_, target_modes) = loads::load_modes(&ctx);
    let amplitude = amplitude::amplitude(
        &ctx,
        loads::design_amplitude(&ctx),
        &target_modes,
        sized_yield(&ctx, &mr),
        (true, None),
    );
    if ctx.case.file.mr.is_none() {
        for m in &mut mr.per_scenario {
            m.at_design = amplitude.sized_at_design(m.scenario, mr.reference_mode);
            warnings.extend(amplitude.sized_locked_warning(m.scenario, mr.reference_mode));
        }
    }
    amplitude_warnings(&ctx, &amplitude, &mut warnings);
    let limits = limits_spec(&ctx, &mut warnings);
    Ok(Spec {
        format: crate::export::RESULT_FORMAT,
        limits,
        case: case.file.name.clone(),
        description: case.file.description.clone(),
        command: command.to_string(),
        cable: cable_spec(&ctx, id),
        requirement: RequirementSpec::of(&case.file),
        device: device_spec(&ctx),
        scenarios: scenario_specs(&ctx),
        requirement_met: margin.is_none_or(|m| m >= 0.0) && missing.is_empty(),
        modes,
        margin,
        sensitivity,
        loads,
        mr,
        forced_response: loads::forced_response(&ctx),
        amplitude,
        sweep: None,
        warnings,
    })
}

/// The limits against the design's motion in every scenario and limited mode.
fn limits_spec(
    ctx: &Context,
    warnings: &mut Vec<String>,
) -> Option<crate::export::result::LimitsDoc> {
    let limits = ctx.case.file.limits.as_ref()?;
    let mut motions = Vec::new();
    for (i, (sys, spectrum)) in ctx.systems.iter().zip(&ctx.spectra).enumerate() {
        for (_, mode) in motion::limited_modes(ctx.case) {
            match spectrum.cable(mode).and_then(|m| m.s) {
                Some(s) => motions.push(motion::motion(
                    ctx.case,
                    limits,
                    &motion::ModeAt {
                        design: ctx.design,
                        scenario: &ctx.scens[i],
                        index: i,
                        system: sys,
                        mode,
                        root: s,
                    },
                    crate::model::forced::Antinode::Exact,
                )),
                None => warnings.push(format!(
                    "mode {mode} (scenario {i}) was not found: its stroke and force cannot be checked against the limits"
                )),
            }
        }
    }
    let factors: Vec<f64> = ctx.scens.iter().map(|s| s.factor).collect();
    let mut doc = crate::export::result::limits_of(ctx.case, &motions, &factors)?;
    if motions.len() < ctx.systems.len() * motion::limited_modes(ctx.case).len() {
        doc.met = false;
    }
    if !doc.met {
        warnings.push("the design exceeds its stroke or force limit (see limits)".to_string());
    }
    Some(doc)
}

fn cable_spec(ctx: &Context, id: Option<String>) -> CableSpec {
    CableSpec::of(
        &ctx.case.file,
        &ctx.cable,
        id,
        BendingDoc::new(ctx.case, 1.0, ctx.design.position),
    )
}

impl CableSpec {
    /// The physical cable `cable` of case `file` at the nominal tension, with its bending as
    /// the devices see it.
    pub fn of(
        file: &CheckedFile,
        cable: &CableProperties,
        id: Option<String>,
        bending: Option<BendingDoc>,
    ) -> Self {
        let model = match file.bending {
            Some(b) => CableModel::Beam {
                xi: b.xi_at(&file.cable, 1.0),
                ends: b.ends,
            },
            None => cable.model(),
        };
        CableSpec {
            id,
            length_m: cable.length_m,
            mass_per_m: cable.mass_per_m,
            tension_n: cable.tension_n,
            diameter_m: cable.diameter_m,
            lambda2: cable.lambda2(),
            omega0_rad_s: cable.omega0_rad_s(),
            axial_stiffness_n: cable.axial_stiffness_n,
            inclination_deg: cable.inclination_deg,
            sag_m: cable.sag_m(),
            bare_freq_hz: bare_modes(&model, file.modes)
                .into_iter()
                .map(|m| m.freq * cable.omega0_rad_s() / std::f64::consts::TAU)
                .collect(),
            mass_parameter: cable.mass_parameter(file.air_density),
            bending,
        }
    }
}

impl RequirementSpec {
    /// The criterion of case `file`, if it has one.
    pub fn of(file: &CheckedFile) -> Option<Self> {
        file.requirement.map(|r| RequirementSpec {
            scruton: r.scruton,
            zeta: r.zeta,
            air_density: file.air_density,
        })
    }
}

fn device_spec(ctx: &Context) -> DeviceSpec {
    let (design, nominal) = (ctx.design, ctx.nominal);
    let built = ctx.built(nominal);
    DeviceSpec {
        kind: design.kind(),
        position_m: design.position * ctx.cable.length_m,
        position: design.position,
        mass_kg: built.mass_kg,
        stiffness_n_per_m: built.stiffness_n_per_m,
        damping_n_s_per_m: built.damping_n_s_per_m,
        frequency_hz: built.frequency_hz,
        damping_ratio: design.eta(nominal),
        mass_ratio: design.mass_ratio(),
        freq_ratio: design.freq_ratio(),
        viscous_coef: design.var(VarName::ViscousCoef, None),
    }
}

fn scenario_specs(ctx: &Context) -> Vec<ScenarioSpec> {
    ctx.scens
        .iter()
        .enumerate()
        .map(|(i, sc)| ScenarioSpec {
            index: i,
            tension_factor: sc.factor,
            tension_n: ctx.cable.tension_n * sc.factor,
            lambda2: sc.lambda2,
            omega0_rad_s: ctx.omega0(i),
            damping_n_s_per_m: ctx.built(i).damping_n_s_per_m,
            verified: ctx.spectra[i].verified,
        })
        .collect()
}

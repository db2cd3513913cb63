//! The result document of `run` (`--json`, `DIR/result.json`): the design in nondimensional
//! and physical units, the modes in every scenario, the requirement, and what the sweep and
//! refinement stages did. It also carries the case file, so `spec` can rebuild everything.
//!
//! One serde type, [`ResultDoc`] (a whole bridge: [`BridgeResultDoc`]), is written by every
//! `run`, one device or a device list, and read back by `spec`, `simulate`, `modes` and
//! `identify`. Its `format` number says which version of the document it is; a later
//! version that changes a field's meaning raises it. Format 2 lists the design's devices as
//! every result lists them ([`DeviceDoc`]), beside the one device's `device` and `design` of
//! format 1. Format 3 writes a device list's result in the same document (its `kind` is
//! `several-devices`; the one device's `device`, `design`, `modes` and `adaptive_damping`
//! are left out, each device carries its network, loads and MR element); a one-device
//! result is format 2's. A device list's result of format 2 had a document of its own,
//! still read ([`LegacyListDoc`]).

use crate::case::{Case, CaseBending, CaseCable, VarName, VarSpec, rules};
use crate::model::limits::{self, Range};
use crate::model::{ClosedKind, ObjectiveKind};
use crate::refine::Outcome;
use crate::refine::motion::{ACTIVE_TOL, Motion, Quantity};
use crate::refine::{CaseResult, Design, DeviceDesign, Scenario};
use crate::roots::{Label, ModeStatus, Spectrum};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub use crate::design::physical;

/// The version of the result document this build writes (it reads every version up to it).
pub const RESULT_FORMAT: u32 = 3;

/// What a result's design is: one device (`[device]` + `[design]`, no `kind` written), or a
/// device list (`[[devices]]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResultKind {
    /// A `[[devices]]` list.
    SeveralDevices,
}

/// One device of a design as every result lists it (format 2): a one-device result's only
/// entry, each entry of a device list's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeviceDoc {
    /// Index in file order (0 for a one-device case).
    pub index: usize,
    /// `tmd`, `viscous`, `inerter`, `spring`, `network`.
    pub kind: crate::model::DeviceKind,
    /// Nondimensional parameters at the nominal tension (position = x/L).
    pub parameters: BTreeMap<String, f64>,
    /// The parameters the optimisation chose.
    pub free: Vec<String>,
    /// Physical values, where the cable is physical: positions in m, masses and inertances
    /// in kg, stiffnesses in N/m, dashpots in N·s/m.
    pub physical: Option<BTreeMap<String, f64>>,
    /// The network as built (a device list's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub network: Option<String>,
    /// Its motion per scenario and listed mode at the design amplitude (a device list's; a
    /// one-device result's is in its specification).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loads: Option<Vec<LoadDoc>>,
    /// Its MR element, for a device with a dashpot on a physical cable (a device list's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mr: Option<MrElementDoc>,
}

/// One device's motion in one mode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoadDoc {
    /// Scenario index.
    pub scenario: usize,
    /// Cable mode.
    pub mode: usize,
    /// |v(x_j)| over the antinode amplitude.
    pub participation: f64,
    /// The stroke over the antinode amplitude (a TMD's mass against the cable; the whole
    /// device for one to ground).
    pub stroke_ratio: f64,
    /// Stroke amplitude at the design amplitude, m (physical cable).
    pub stroke_m: Option<f64>,
    /// Force amplitude on the cable at the design amplitude, N (physical cable).
    pub force_n: Option<f64>,
}

/// A Bingham MR element sized on the first listed mode at the nominal tension.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MrElementDoc {
    /// The equivalent viscous coefficient the element provides, N·s/m.
    pub equivalent_n_s_per_m: f64,
    /// Passive part C0, N·s/m.
    pub passive_n_s_per_m: f64,
    /// The reference mode.
    pub reference_mode: usize,
    /// Its frequency, Hz.
    pub freq_hz: f64,
    /// Stroke amplitude, m.
    pub stroke_m: f64,
    /// Yield force (C_eq − C0)·π·ω·X/4, N (None where C0 alone exceeds C_eq).
    pub yield_force_n: Option<f64>,
    /// Peak force C0·ω·X + F_y, N.
    pub peak_force_n: Option<f64>,
    /// The sized element in the nonlinear model at the design amplitude (the
    /// specification's, from its amplitude study; None in a result and with an `[mr]`
    /// section, whose element is not the sized one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_design: Option<MrAtDesign>,
    /// With tension scenarios, the same sizing in each (the dashpot the same, the mode's
    /// frequency and stroke each scenario's): the yield force per tension, as one device's
    /// `mr.per_scenario` gives it. Empty with one scenario.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub per_scenario: Vec<MrScenario>,
}

/// The MR element sized in one tension scenario: one device's `mr.per_scenario`, and a
/// device list's dashpot devices' ([`MrElementDoc::per_scenario`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MrScenario {
    /// Scenario index.
    pub scenario: usize,
    /// Tension factor.
    pub tension_factor: f64,
    /// The equivalent viscous coefficient the element must provide, N·s/m.
    pub equivalent_n_s_per_m: f64,
    /// Frequency of the reference mode, Hz.
    pub freq_hz: f64,
    /// Stroke amplitude X, m.
    pub stroke_m: f64,
    /// Yield force F_y = (C_eq − C0)·π·ω·X/4, N (None where C0 alone exceeds C_eq).
    pub yield_force_n: Option<f64>,
    /// Peak force C0·ω·X + F_y, N.
    pub peak_force_n: Option<f64>,
    /// The sized element in the nonlinear model at the design amplitude (None with an `[mr]`
    /// section, whose element is not the sized one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_design: Option<MrAtDesign>,
}

/// The sized element at its sized current in the cable's damped nonlinear mode at the design
/// amplitude (docs/model.md §11.4): the amplitude study's point of the reference mode. The
/// sizing is the first harmonic's; this is what the element does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MrAtDesign {
    /// ζ of the mode (None: no figure).
    pub zeta: Option<f64>,
    /// The largest stroke over the cycle, m.
    pub stroke_m: f64,
    /// The largest element force over the cycle, N (harmonic-balance points).
    pub peak_force_n: Option<f64>,
    /// How the point was found.
    pub method: crate::amplitude::periodic::Method,
}

/// The result of one cable's `run`, one device or a device list.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResultDoc {
    /// [`RESULT_FORMAT`] of the writer.
    #[serde(default = "format_one")]
    pub format: u32,
    /// `several-devices` for a device list; none for one device.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<ResultKind>,
    /// Case name.
    pub case: String,
    /// Case description.
    pub description: Option<String>,
    /// The command line that produced it.
    pub command: String,
    /// The objective and its value.
    pub objective: ObjectiveDoc,
    /// The device kind (one device).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub device: Option<ClosedKind>,
    /// The design at the nominal tension (one device).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design: Option<DesignDoc>,
    /// The design's devices in file order (format 2): the list every result carries.
    #[serde(default)]
    pub devices: Vec<DeviceDoc>,
    /// The modes at the nominal tension, damper mode first (one device; a device list's are
    /// in its scenarios).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<Vec<ModeDoc>>,
    /// Every tension scenario.
    pub scenarios: Vec<ScenarioDoc>,
    /// Whether the MR damping was re-chosen per scenario (one device).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adaptive_damping: Option<bool>,
    /// Whether every listed mode meets the requirement in every scenario.
    pub requirement_met: bool,
    /// The requirement, if the case has one.
    pub requirement: Option<RequirementDoc>,
    /// The stroke and force limits, if the case has them, and the design against them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsDoc>,
    /// Whether every scenario's modes were verified by the argument principle (a device
    /// list's; one device's are per scenario).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verified: Option<bool>,
    /// What the sweep stage did.
    pub sweep: SweepDoc,
    /// What the refinement stage did.
    pub refine: RefineDoc,
    /// The case file (for a bridge: this cable's standalone case).
    pub case_file: String,
    /// The cable's id in a whole-bridge schedule.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cable_id: Option<String>,
    /// What the reader of the result should know about its quality (many failed sweep
    /// evaluations), as the summary says it; every JSON document carries its warnings.
    #[serde(default)]
    pub warnings: Vec<String>,
}

fn format_one() -> u32 {
    1
}

/// The result of a whole-bridge `run`: one [`ResultDoc`] per cable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BridgeResultDoc {
    /// [`RESULT_FORMAT`] of the writer.
    #[serde(default = "format_one")]
    pub format: u32,
    /// Case name.
    pub case: String,
    /// Case description.
    pub description: Option<String>,
    /// `several-devices` for cables with device lists; none for one device each.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<ResultKind>,
    /// The command line.
    pub command: String,
    /// Whether all cables were evaluated in one sweep per scenario (one device each).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shared_sweep: Option<bool>,
    /// Whether every cable meets its requirement.
    pub requirement_met: bool,
    /// The cables.
    pub cables: Vec<ResultDoc>,
}

/// The objective of a result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectiveDoc {
    /// The kind (its case-file name).
    pub kind: crate::model::ObjectiveKind,
    /// The objective value (ζ, or μ for min-mass).
    pub value: f64,
    /// What `value` is: "zeta" or "mass_ratio".
    pub value_is: String,
    /// Listed modes.
    pub modes: Vec<usize>,
    /// Their weights.
    pub weights: Vec<f64>,
}

/// A design, nondimensional and (for a physical cable) in physical units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignDoc {
    /// r1 = x/L.
    pub position: f64,
    /// μ (TMD).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_ratio: Option<f64>,
    /// ν at the nominal tension (TMD).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub freq_ratio: Option<f64>,
    /// η at the nominal tension (TMD).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
    /// ξ_v at the nominal tension (viscous).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscous_coef: Option<f64>,
    /// Distance from the lower anchorage, m.
    pub position_m: Option<f64>,
    /// TMD mass, kg.
    pub mass_kg: Option<f64>,
    /// TMD spring rate, N/m.
    pub stiffness_n_per_m: Option<f64>,
    /// Damping coefficient, N·s/m.
    pub damping_n_s_per_m: Option<f64>,
}

/// One mode of a spectrum.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeDoc {
    /// 0 for the damper mode, n for cable mode n.
    pub number: usize,
    /// ζ.
    pub zeta: Option<f64>,
    /// |S| = ω/ω0.
    pub freq: Option<f64>,
    /// Frequency, Hz.
    pub freq_hz: Option<f64>,
    /// Root-finder status.
    pub status: ModeStatus,
    /// The device a damper mode belongs to (a device list's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub device: Option<usize>,
}

/// One listed mode's ζ in a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TargetModeDoc {
    /// Mode number.
    pub number: usize,
    /// ζ.
    pub zeta: f64,
}

/// One tension scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScenarioDoc {
    /// Tension over the nominal.
    pub tension_factor: f64,
    /// Tension, N (physical cable).
    pub tension_n: Option<f64>,
    /// λ².
    pub lambda2: f64,
    /// ν in this scenario (0 for a viscous damper; one device).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub freq_ratio: Option<f64>,
    /// η in this scenario (0 for a viscous damper; one device).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
    /// c̄ = c/(mω0) of the cable's intrinsic damping (a device list's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub intrinsic: Option<f64>,
    /// Damping coefficient, N·s/m (physical cable).
    pub damping_n_s_per_m: Option<f64>,
    /// The listed modes' ζ.
    pub target_modes: Vec<TargetModeDoc>,
    /// Every mode.
    pub modes: Vec<ModeDoc>,
    /// Whether the root finder verified every mode.
    pub verified: bool,
    /// The bending stiffness, if the cable was modelled as a tensioned beam.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bending: Option<BendingDoc>,
}

impl ScenarioDoc {
    /// The cable model in words: λ², or the tensioned beam's ξ and ends.
    pub fn model(&self) -> String {
        match &self.bending {
            Some(b) => b.describe(),
            None => format!("λ² = {:.4}", self.lambda2),
        }
    }

    /// Mode `n` as an objective lists it: cable mode n, or for one device its damper mode
    /// (0); a device list's damper modes, which name their device, are not numbered so.
    pub fn mode(&self, n: usize) -> Option<&ModeDoc> {
        self.modes
            .iter()
            .find(|m| m.number == n && m.device.is_none())
    }

    /// A device list's damper modes, each with its device.
    pub fn damper_modes(&self) -> impl Iterator<Item = &ModeDoc> {
        self.modes.iter().filter(|m| m.device.is_some())
    }
}

/// The cable's bending stiffness in a scenario: the tensioned beam the design was made on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BendingDoc {
    /// "clamped" or "hinged".
    pub ends: String,
    /// ξ = L√(T/EI) at this tension.
    pub xi: f64,
    /// ξ·a/L at the device (a its distance from the nearer end; with several devices, the
    /// one nearest an end): below about 10 bending changes a near-end damper's damping by
    /// more than 5 %.
    pub xi_at_device: f64,
    /// EI, N·m² (a physical cable).
    pub flexural_rigidity_n_m2: Option<f64>,
    /// The cable's own λ², neglected: the beam is modelled taut.
    pub neglected_lambda2: f64,
}

impl BendingDoc {
    /// The bending of `case` at tension factor `factor` with a device at `position`, if any.
    pub fn new(case: &Case, factor: f64, position: f64) -> Option<Self> {
        Self::of(
            case.file.bending.as_ref()?,
            &case.file.cable,
            factor,
            &[position],
        )
    }
    /// The bending `bending` of `cable` at tension factor `factor` with devices at
    /// `positions`.
    pub fn of(
        bending: &CaseBending,
        cable: &CaseCable,
        factor: f64,
        positions: &[f64],
    ) -> Option<Self> {
        let xi = bending.xi_at(cable, factor);
        Some(Self {
            ends: bending.ends.name().into(),
            xi,
            xi_at_device: positions
                .iter()
                .map(|r| xi * r.min(1.0 - r))
                .fold(f64::INFINITY, f64::min),
            flexural_rigidity_n_m2: bending.flexural_rigidity_n_m2(cable),
            neglected_lambda2: cable.lambda2_at(factor),
        })
    }
    /// One line for a report: "tensioned beam ξ = …, clamped ends, ξ·a/L = … (λ² = … neglected)".
    pub fn describe(&self) -> String {
        let neglected = if self.neglected_lambda2 > 0.0 {
            format!(", λ² = {:.4} neglected", self.neglected_lambda2)
        } else {
            String::new()
        };
        format!(
            "tensioned beam ξ = {:.2}, {} ends, ξ·a/L = {:.3} at the device{neglected}",
            self.xi, self.ends, self.xi_at_device
        )
    }
}

/// The requirement and the margin against it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RequirementDoc {
    /// The Scruton number it came from.
    pub scruton: Option<f64>,
    /// Required ζ.
    pub zeta: f64,
    /// Smallest ζ − ζ_req.
    pub margin: Option<f64>,
}

/// The stroke and force limits at the design amplitude and the design against them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LimitsDoc {
    /// The cable's antinode amplitude the limits hold at, m.
    pub amplitude_m: f64,
    /// Largest stroke amplitude, m.
    pub max_stroke_m: Option<f64>,
    /// Largest dashpot (MR element) force amplitude, N.
    pub max_force_n: Option<f64>,
    /// Whether every limit holds in every limited mode and scenario (to a relative
    /// [`crate::refine::motion::ACTIVE_TOL`]).
    pub met: bool,
    /// The limit nearest to binding: the smallest 1 − value/limit.
    pub binding: Option<BindingDoc>,
    /// Stroke and force per scenario and limited mode (per device of a device list).
    pub motion: Vec<MotionDoc>,
}

/// The limit nearest to binding.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BindingDoc {
    /// "stroke" or "force".
    pub quantity: Quantity,
    /// Scenario index.
    pub scenario: usize,
    /// Cable mode.
    pub mode: usize,
    /// 1 − value/limit (≥ 0 within the limit).
    pub margin: f64,
    /// Whether the limit is active (the design sits on it) or exceeded.
    pub active: bool,
    /// The device (a device list's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub device: Option<usize>,
}

impl BindingDoc {
    /// "exceeded" (beyond the limit), "active" (on it) or "nearest" (within it).
    pub fn state(&self) -> &'static str {
        if self.margin < -ACTIVE_TOL {
            "exceeded"
        } else if self.active {
            "active"
        } else {
            "nearest"
        }
    }
}

/// The damper's motion in one mode of one scenario at the design amplitude.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MotionDoc {
    /// Scenario index.
    pub scenario: usize,
    /// Its tension factor.
    pub tension_factor: f64,
    /// Cable mode.
    pub mode: usize,
    /// Stroke amplitude, m.
    pub stroke_m: f64,
    /// Dashpot force amplitude, N (physical cable).
    pub force_n: Option<f64>,
    /// The device (a device list's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub device: Option<usize>,
}

/// The limits part of a result document.
pub fn limits_doc(case: &Case, result: &CaseResult) -> Option<LimitsDoc> {
    let factors: Vec<f64> = result.scenarios.iter().map(|s| s.factor).collect();
    limits_of(case, &result.motion, &factors)
}

/// The limits of `case` against the motions of a design (scenarios with tension factors
/// `factors`).
pub fn limits_of(case: &Case, motion: &[Motion], factors: &[f64]) -> Option<LimitsDoc> {
    let limits = case.file.limits?;
    Some(limits_against(
        &limits,
        motion.iter().map(|m| (None, *m)),
        factors,
    ))
}

/// The limits `limits` against the motions of a design, each of the device it names (none for
/// one device), in scenarios with tension factors `factors`.
pub fn limits_against(
    limits: &crate::case::MotionLimits,
    motion: impl Iterator<Item = (Option<usize>, Motion)>,
    factors: &[f64],
) -> LimitsDoc {
    let motion: Vec<(Option<usize>, Motion)> = motion.collect();
    let binding = motion
        .iter()
        .flat_map(|(device, m)| {
            m.constraints(limits)
                .into_iter()
                .map(move |(quantity, g)| (quantity, *device, m.scenario, m.mode, g))
        })
        .min_by(|a, b| a.4.total_cmp(&b.4))
        .map(|(quantity, device, scenario, mode, margin)| BindingDoc {
            quantity,
            scenario,
            mode,
            margin,
            active: margin <= ACTIVE_TOL,
            device,
        });
    LimitsDoc {
        amplitude_m: limits.amplitude_m,
        max_stroke_m: limits.max_stroke_m,
        max_force_n: limits.max_force_n,
        met: binding.as_ref().is_none_or(|b| b.margin >= -ACTIVE_TOL),
        binding,
        motion: motion
            .iter()
            .map(|(device, m)| MotionDoc {
                scenario: m.scenario,
                tension_factor: factors[m.scenario],
                mode: m.mode,
                stroke_m: m.stroke_m,
                force_n: m.force_n,
                device: *device,
            })
            .collect(),
    }
}

/// What the sweep stage did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepDoc {
    /// "cpu" or "gpu".
    pub backend: String,
    /// GPU adapter.
    pub adapter: Option<String>,
    /// "f32" or "f64" (one device's kernels).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub precision: Option<String>,
    /// Design points.
    pub points: u64,
    /// Evaluations: points × scenarios (one device's kernels evaluate each scenario apart;
    /// a device list's evaluate a point in all its scenarios at once: one per point).
    pub evaluations: u64,
    /// Values per free variable.
    pub resolution: usize,
    /// The free parameters, each with its bounds (a device list's; one device's are the
    /// case's design ranges).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axes: Option<Vec<AxisDoc>>,
    /// Failed evaluations (of `evaluations`).
    pub failed: u64,
    /// Wall time, s.
    pub seconds: f64,
    /// Cables sharing the sweep.
    pub shared_by: usize,
    /// The best grid point, verified.
    pub best: Option<SweepBestDoc>,
}

/// The sweep's best grid point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepBestDoc {
    /// Its objective value (a device list's: none where the point misses a limit, or
    /// min-mass's requirement).
    pub objective: Option<f64>,
    /// Its design (one device; a device list's is in its unit coordinates, not written).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design: Option<DesignDoc>,
}

/// One free parameter of a device list's sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AxisDoc {
    /// `devices[0].position`.
    pub name: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Logarithmic grid.
    pub log: bool,
}

/// What the refinement stage did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefineDoc {
    /// Iterations of the chosen candidate.
    pub iterations: usize,
    /// How the chosen candidate ended (or that the sweep point was kept).
    pub status: Outcome,
    /// Wall time, s.
    pub seconds: f64,
    /// Every candidate.
    pub candidates: Vec<CandidateDoc>,
}

/// One refined candidate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CandidateDoc {
    /// Its grid score (none when it started off the grid).
    pub start_score: Option<f64>,
    /// Its final objective.
    pub objective: Option<f64>,
    /// Iterations.
    pub iterations: usize,
    /// How it ended.
    pub status: Outcome,
}

/// Hz of a nondimensional frequency in a scenario.
pub fn hz(scenario: &Scenario, freq: f64) -> Option<f64> {
    scenario
        .omega0_rad_s
        .map(|w| freq * w / (2.0 * std::f64::consts::PI))
}

/// The modes of a spectrum: damper mode (0) first, then cable modes.
pub fn modes_doc(spectrum: &Spectrum, scenario: &Scenario) -> Vec<ModeDoc> {
    let mut out = Vec::new();
    let mut damper_done = false;
    for m in &spectrum.modes {
        if m.label == Label::Damper {
            if damper_done {
                continue; // the second over-damped root adds nothing to a report
            }
            damper_done = true;
        }
        out.push(ModeDoc {
            number: m.number,
            zeta: m.zeta(),
            freq: m.freq(),
            freq_hz: m.freq().and_then(|f| hz(scenario, f)),
            status: m.status,
            device: None,
        });
    }
    out
}

fn design_doc(case: &Case, design: &Design, nominal: usize) -> DesignDoc {
    let p = physical(case, design, nominal);
    let (tmd, viscous) = match &design.device {
        DeviceDesign::Tmd {
            mass_ratio,
            freq_ratio,
            ..
        } => (
            Some((*mass_ratio, *freq_ratio, design.damping_ratio(nominal))),
            None,
        ),
        DeviceDesign::Viscous { viscous_coef } => (None, Some(*viscous_coef)),
    };
    DesignDoc {
        position: design.position,
        mass_ratio: tmd.map(|t| t.0),
        freq_ratio: tmd.map(|t| t.1),
        damping_ratio: tmd.map(|t| t.2),
        viscous_coef: viscous,
        position_m: p.map(|p| p.position_m),
        mass_kg: p.and_then(|p| p.mass_kg),
        stiffness_n_per_m: p.and_then(|p| p.stiffness_n_per_m),
        damping_n_s_per_m: p.map(|p| p.damping_n_s_per_m),
    }
}

/// The one device of `design` as the list entry every result carries.
fn device_doc(case: &Case, design: &DesignDoc) -> DeviceDoc {
    let nondimensional = [
        ("position", Some(design.position)),
        ("mass_ratio", design.mass_ratio),
        ("freq_ratio", design.freq_ratio),
        ("damping_ratio", design.damping_ratio),
        ("viscous_coef", design.viscous_coef),
    ];
    let physical = [
        ("position_m", design.position_m),
        ("mass_kg", design.mass_kg),
        ("stiffness_n_per_m", design.stiffness_n_per_m),
        ("damping_n_s_per_m", design.damping_n_s_per_m),
    ];
    let present = |pairs: &[(&str, Option<f64>)]| -> BTreeMap<String, f64> {
        pairs
            .iter()
            .filter_map(|(k, v)| v.map(|v| (k.to_string(), v)))
            .collect()
    };
    DeviceDoc {
        index: 0,
        kind: case.device.into(),
        parameters: present(&nondimensional),
        free: case.free().map(|v| v.name.key().to_string()).collect(),
        physical: case.file.cable.physical().map(|_| present(&physical)),
        network: None,
        loads: None,
        mr: None,
    }
}

/// The result document of one case.
pub fn result_doc(case: &Case, case_text: &str, result: &CaseResult, command: &str) -> ResultDoc {
    let nominal = crate::refine::nominal_scenario(&result.scenarios);
    let design = &result.evaluation.design;
    let scenarios = result
        .scenarios
        .iter()
        .enumerate()
        .map(|(i, sc)| ScenarioDoc {
            tension_factor: sc.factor,
            tension_n: case.file.cable.physical().map(|c| c.tension_n * sc.factor),
            lambda2: sc.lambda2,
            freq_ratio: Some(design.freq_ratio().unwrap_or(0.0) * sc.nu_scale),
            damping_ratio: Some(design.eta(i).unwrap_or(0.0)),
            intrinsic: None,
            damping_n_s_per_m: physical(case, design, i).map(|p| p.damping_n_s_per_m),
            target_modes: case
                .file
                .objective
                .modes
                .iter()
                .zip(&result.evaluation.scenarios[i].zeta)
                .map(|(&number, &zeta)| TargetModeDoc { number, zeta })
                .collect(),
            modes: modes_doc(&result.spectra[i], sc),
            verified: result.spectra[i].verified,
            bending: BendingDoc::new(case, sc.factor, design.position),
        })
        .collect();
    let candidates = result
        .refine
        .candidates
        .iter()
        .map(|c| CandidateDoc {
            start_score: Some(c.start.score).filter(|s| s.is_finite()),
            objective: c.objective,
            iterations: c.iterations,
            status: c.outcome.clone(),
        })
        .collect();
    let chosen = result.refine.chosen.map(|i| &result.refine.candidates[i]);
    let value_is = match case.file.objective.kind {
        ObjectiveKind::MinMass => "mass_ratio",
        _ => "zeta",
    };
    ResultDoc {
        format: RESULT_FORMAT,
        kind: None,
        case: case.file.name.clone(),
        description: case.file.description.clone(),
        command: command.to_string(),
        objective: ObjectiveDoc {
            kind: case.file.objective.kind,
            value: result.objective,
            value_is: value_is.to_string(),
            modes: case.file.objective.modes.clone(),
            weights: case.file.objective.weights.clone(),
        },
        device: Some(case.device),
        design: Some(design_doc(case, design, nominal)),
        devices: vec![device_doc(case, &design_doc(case, design, nominal))],
        modes: Some(modes_doc(
            &result.spectra[nominal],
            &result.scenarios[nominal],
        )),
        scenarios,
        adaptive_damping: Some(case.file.adaptive_damping),
        requirement_met: result.requirement_met,
        requirement: case.file.requirement.map(|r| RequirementDoc {
            scruton: r.scruton,
            zeta: r.zeta,
            margin: result.margin,
        }),
        limits: limits_doc(case, result),
        verified: None,
        sweep: SweepDoc {
            backend: result.sweep.info.backend.to_string(),
            adapter: result.sweep.info.adapter.clone(),
            precision: Some(result.sweep.info.precision.name().to_string()),
            points: result.sweep.points,
            evaluations: result.sweep.evaluations,
            resolution: result.sweep.resolution,
            axes: None,
            failed: result.sweep.failed,
            seconds: result.sweep.seconds,
            shared_by: result.sweep.shared_by,
            best: result.sweep.best.as_ref().map(|b| SweepBestDoc {
                objective: result.sweep.best_objective,
                design: Some(design_doc(case, &b.design, nominal)),
            }),
        },
        refine: RefineDoc {
            iterations: chosen.map_or(0, |c| c.iterations),
            status: chosen.map_or(Outcome::KeptSweepPoint, |c| c.outcome.clone()),
            seconds: result.refine.seconds,
            candidates,
        },
        case_file: case_text.to_string(),
        cable_id: None,
        warnings: crate::export::spec::SweepSummary {
            points: result.sweep.points,
            evaluations: result.sweep.evaluations,
            failed: result.sweep.failed,
        }
        .warning()
        .into_iter()
        .collect(),
    }
}

impl ResultDoc {
    /// The design the document records, for `case` (the case it carries, parsed), checked by
    /// the input rules a case's design obeys (as a hand-edited file may not): an error names
    /// the field and the value. The second part lists the variables outside the case's own
    /// bounds (a warning: the design is valid, but not one `run` could have chosen).
    pub fn design(&self, case: &Case) -> Result<(Design, Vec<String>), String> {
        let d = self
            .design
            .as_ref()
            .ok_or_else(|| "design is missing".to_string())?;
        let kind = self.device.ok_or_else(|| "device is missing".to_string())?;
        if case.device != kind {
            return Err(format!(
                "device is `{}` but the case file's device.kind is `{}`",
                kind.key(),
                case.device.key()
            ));
        }
        let checked = |v: Option<f64>, name: &str, range: &Range| -> Result<f64, String> {
            let v = v.ok_or_else(|| format!("design.{name} is missing"))?;
            rules::in_range(v, range).map_err(|e| format!("design.{name}: {e}"))
        };
        let position = rules::position(d.position).map_err(|e| format!("design.position: {e}"))?;
        let device = match case.device {
            ClosedKind::Tmd => {
                let damping_ratio = if case.file.adaptive_damping {
                    self.scenarios
                        .iter()
                        .enumerate()
                        .map(|(i, sc)| {
                            let eta = sc.damping_ratio.ok_or_else(|| {
                                format!("scenarios[{i}].damping_ratio is missing")
                            })?;
                            rules::in_range(eta, &limits::DAMPING_RATIO)
                                .map_err(|e| format!("scenarios[{i}].damping_ratio: {e}"))
                        })
                        .collect::<Result<Vec<f64>, String>>()?
                } else {
                    vec![checked(
                        d.damping_ratio,
                        "damping_ratio",
                        &limits::DAMPING_RATIO,
                    )?]
                };
                if damping_ratio.len() != case.file.tension_factors.len()
                    && case.file.adaptive_damping
                {
                    return Err(format!(
                        "scenarios: {} for the case's {} tension factors",
                        damping_ratio.len(),
                        case.file.tension_factors.len()
                    ));
                }
                DeviceDesign::Tmd {
                    mass_ratio: checked(d.mass_ratio, "mass_ratio", &limits::MASS_RATIO)?,
                    freq_ratio: checked(d.freq_ratio, "freq_ratio", &limits::FREQ_RATIO)?,
                    damping_ratio,
                }
            }
            ClosedKind::Viscous => DeviceDesign::Viscous {
                viscous_coef: checked(d.viscous_coef, "viscous_coef", &limits::VISCOUS_COEF)?,
            },
        };
        let design = Design { position, device };
        let mut warnings = outside_case_bounds(case, &design);
        warnings.extend(physical_edits(
            d,
            &design_doc(case, &design, nominal_of(case)),
        ));
        Ok((design, warnings))
    }
}

/// The nominal tension scenario of `case`.
fn nominal_of(case: &Case) -> usize {
    crate::refine::nominal_scenario(&crate::refine::scenarios(case))
}

/// The physical values of a result's design that differ from what its nondimensional design
/// gives (a hand edit of mass_kg is not read: the spec is built from mass_ratio), beyond the
/// rounding of a written number.
fn physical_edits(given: &DesignDoc, derived: &DesignDoc) -> Vec<String> {
    let fields = [
        (
            "position_m",
            given.position_m,
            derived.position_m,
            "position",
        ),
        ("mass_kg", given.mass_kg, derived.mass_kg, "mass_ratio"),
        (
            "stiffness_n_per_m",
            given.stiffness_n_per_m,
            derived.stiffness_n_per_m,
            "freq_ratio",
        ),
        (
            "damping_n_s_per_m",
            given.damping_n_s_per_m,
            derived.damping_n_s_per_m,
            "damping_ratio or viscous_coef",
        ),
    ];
    fields
        .into_iter()
        .filter_map(|(name, given, derived, from)| {
            let (g, d) = (given?, derived?);
            ((g - d).abs() > 1e-6 * d.abs().max(1e-300)).then(|| {
                format!(
                    "design.{name} = {g:?} is not what the design's nondimensional values give ({d:?}): the specification is built from {from}; edit that to change the design"
                )
            })
        })
        .collect()
}

/// The design variables that lie outside the case's bounds (or differ from its fixed values),
/// beyond rounding.
pub fn outside_case_bounds(case: &Case, design: &Design) -> Vec<String> {
    let mut out = Vec::new();
    for var in &case.vars {
        let scenarios: Vec<Option<usize>> = match (var.name, &design.device) {
            (VarName::DampingRatio, DeviceDesign::Tmd { damping_ratio, .. })
                if damping_ratio.len() > 1 =>
            {
                (0..damping_ratio.len()).map(Some).collect()
            }
            _ => vec![None],
        };
        for sc in scenarios {
            let Some(v) = design.var(var.name, sc) else {
                continue;
            };
            let (lo, hi) = match var.spec {
                VarSpec::Fixed(x) => (x, x),
                VarSpec::Free { lo, hi } => (lo, hi),
            };
            let slack = 1e-9 * hi.abs().max(lo.abs()).max(1e-12);
            if v < lo - slack || v > hi + slack {
                out.push(format!(
                    "design.{} = {} lies outside the case's {}",
                    var.name.key(),
                    rules::show(v),
                    if lo == hi {
                        format!("fixed value {}", rules::show(lo))
                    } else {
                        format!("range [{}, {}]", rules::show(lo), rules::show(hi))
                    }
                ));
            }
        }
    }
    out
}

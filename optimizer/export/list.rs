//! The documents of a several-device run: `result.json` ([`ListResultDoc`]) and the
//! fabrication specification `spec.md`, each device with its physical values, its loads in
//! every listed mode and scenario at the design amplitude, and its MR element (Bingham,
//! docs/model.md §7) sized on the first listed mode.

use crate::case::VarName;
use crate::case::VarSpec;
use crate::case::devices::ListCase;
use crate::case::rules::show;
use crate::case::system::DeviceTemplate;
use crate::export::plots::{Figure, Series, Style};
use crate::export::result::{BendingDoc, DeviceDoc, RESULT_FORMAT};
use crate::model::forced::device_motions;
use crate::model::network::Network;
use crate::model::{CableProperties, PhysicalTmd};
use crate::refine::list::{ListEvaluation, ListProblem, ListResult};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write;

/// The kind of a several-device result (its `devices` list has several entries, each with
/// its own parameters; a one-device result's one entry rests on its `design`).
pub const LIST_RESULT_KIND: &str = "several-devices";

/// A whole bridge of device lists: `run`'s result.json (each cable's document with its case
/// file) and `spec`'s spec.json (the same, without).
#[derive(Clone, Debug, serde::Serialize)]
pub struct ListBridgeDoc<C> {
    /// [`crate::export::RESULT_FORMAT`].
    pub format: u32,
    /// [`LIST_RESULT_KIND`].
    pub kind: &'static str,
    /// The case's name.
    pub case: String,
    /// The case's description.
    pub description: Option<String>,
    /// The command line.
    pub command: String,
    /// Whether every cable meets the requirement, its limits and its verification.
    pub requirement_met: bool,
    /// Each cable's document.
    pub cables: Vec<C>,
}

/// A several-device `result.json`.
#[derive(Clone, Debug, Serialize)]
pub struct ListResultDoc {
    /// [`RESULT_FORMAT`] of the writer.
    pub format: u32,
    /// [`LIST_RESULT_KIND`].
    pub kind: &'static str,
    /// The cable's id in a whole-bridge case.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cable_id: Option<String>,
    /// The case's name.
    pub case: String,
    /// Its description.
    pub description: Option<String>,
    /// The command line.
    pub command: String,
    /// The objective.
    pub objective: ListObjectiveDoc,
    /// The devices, in file order.
    pub devices: Vec<ListDeviceDoc>,
    /// Per tension scenario.
    pub scenarios: Vec<ListScenarioDoc>,
    /// ζ every listed mode must reach, if a requirement is given.
    pub required_zeta: Option<f64>,
    /// Smallest ζ − ζ_req.
    pub margin: Option<f64>,
    /// Whether the requirement holds.
    pub requirement_met: bool,
    /// The stroke and force limits every device keeps, if any are given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limits: Option<ListLimitsDoc>,
    /// Whether every scenario's modes were verified by the argument principle.
    pub verified: bool,
    /// The sweep.
    pub sweep: ListSweepDoc,
    /// The refinement.
    pub refine: ListRefineDoc,
}

/// The stroke and force limits of a several-device result against the design.
#[derive(Clone, Debug, Serialize)]
pub struct ListLimitsDoc {
    /// The cable's antinode amplitude they hold at, m.
    pub amplitude_m: f64,
    /// Largest stroke amplitude of any device, m.
    pub max_stroke_m: Option<f64>,
    /// Largest dashpot force amplitude of any device, N.
    pub max_force_n: Option<f64>,
    /// The largest stroke of the design over the devices, listed modes and scenarios, m.
    pub stroke_m: f64,
    /// The largest dashpot force, N (physical cable).
    pub force_n: Option<f64>,
    /// Whether every device keeps within them (to [`crate::refine::list::LIMIT_TOL`]).
    pub met: bool,
}

impl ListLimitsDoc {
    /// "stroke ≤ … m (design … m), force ≤ … N (design … N): met".
    pub fn text(&self) -> String {
        let mut parts = Vec::new();
        if let Some(max) = self.max_stroke_m {
            parts.push(format!(
                "stroke ≤ {} m (largest {:.4} m)",
                crate::case::rules::show(max),
                self.stroke_m
            ));
        }
        if let Some(max) = self.max_force_n {
            parts.push(format!(
                "force ≤ {} N (largest {})",
                crate::case::rules::show(max),
                self.force_n.map_or("—".into(), |f| format!("{f:.1} N"))
            ));
        }
        format!(
            "{} for every device in every listed mode and scenario at {:.4} m: {}",
            parts.join(", "),
            self.amplitude_m,
            if self.met { "met" } else { "NOT met" }
        )
    }
}

impl ListResultDoc {
    /// The requirement against the design: "ζ ≥ … % in every listed mode and scenario: met
    /// (margin …)", or "none given".
    pub fn requirement_text(&self) -> String {
        match (self.required_zeta, self.margin) {
            (Some(q), Some(m)) => format!(
                "ζ ≥ {:.4} % in every listed mode and scenario: {} (margin {:+.4} %)",
                q * 100.0,
                if self.requirement_met {
                    "met"
                } else {
                    "NOT met"
                },
                m * 100.0
            ),
            _ => "none given".into(),
        }
    }
}

/// The objective of a several-device result.
#[derive(Clone, Debug, Serialize)]
pub struct ListObjectiveDoc {
    /// `max-min-damping`, `weighted-damping` or `min-mass`.
    pub kind: crate::model::ObjectiveKind,
    /// Listed cable modes.
    pub modes: Vec<usize>,
    /// Its value: the worst scenario's ζ term, or the TMDs' total mass ratio.
    pub value: f64,
}

/// One device of the design: the entry every result lists ([`DeviceDoc`]) with the network,
/// the loads and the MR element.
#[derive(Clone, Debug, Serialize)]
pub struct ListDeviceDoc {
    /// Index, kind, parameters (which free) and physical values.
    #[serde(flatten)]
    pub device: DeviceDoc,
    /// The network as built.
    pub network: String,
    /// Loads per scenario and listed mode at the design amplitude.
    pub loads: Vec<LoadDoc>,
    /// The MR element, for a device with a dashpot, where the cable is physical.
    pub mr: Option<MrElementDoc>,
}

/// One device's motion in one mode.
#[derive(Clone, Debug, Serialize)]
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
#[derive(Clone, Debug, Serialize)]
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
}

impl ListScenarioDoc {
    /// The cable model in words: λ², or the tensioned beam's ξ and ends.
    pub fn model(&self) -> String {
        match &self.bending {
            Some(b) => b.describe(),
            None => format!("λ² = {:.4}", self.lambda2),
        }
    }
}

/// One scenario of a several-device result.
#[derive(Clone, Debug, Serialize)]
pub struct ListScenarioDoc {
    /// Tension factor.
    pub tension_factor: f64,
    /// λ².
    pub lambda2: f64,
    /// c̄ of intrinsic damping.
    pub intrinsic: f64,
    /// The bending stiffness, if the cable was modelled as a tensioned beam.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bending: Option<BendingDoc>,
    /// The listed cable modes.
    pub modes: Vec<ListModeDoc>,
    /// The damper modes, one per device with a mass.
    pub damper_modes: Vec<ListModeDoc>,
    /// Verified by the argument principle.
    pub verified: bool,
}

/// A mode of a several-device result.
#[derive(Clone, Debug, Serialize)]
pub struct ListModeDoc {
    /// Cable mode number (0 for a damper mode).
    pub mode: usize,
    /// The device that owns a damper mode.
    pub device: Option<usize>,
    /// Re S.
    pub re: f64,
    /// Im S.
    pub im: f64,
    /// ζ.
    pub zeta: f64,
    /// Frequency, Hz (ω0 known).
    pub freq_hz: Option<f64>,
}

/// The sweep of a several-device run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ListSweepDoc {
    /// Backend: `cpu`, `gpu`, or `none` for a fixed design (0 points).
    pub backend: String,
    /// The free parameters, each with its bounds.
    pub axes: Vec<AxisDoc>,
    /// Values per axis.
    pub resolution: usize,
    /// Grid points.
    pub points: u64,
    /// Points that could not be evaluated.
    pub failed: u64,
    /// Seconds.
    pub seconds: f64,
    /// The best grid point's ranking value.
    pub best: f64,
}

/// One free parameter.
#[derive(Clone, Debug, Serialize, Deserialize)]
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

/// The refinement of a several-device run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ListRefineDoc {
    /// Candidates refined.
    pub candidates: usize,
    /// Seconds.
    pub seconds: f64,
    /// Each candidate's iterations and outcome.
    pub outcomes: Vec<(usize, crate::refine::Outcome)>,
}

/// The design amplitude at the antinode, m: the case's, else the cable's diameter.
fn amplitude(case: &ListCase, p: &CableProperties) -> f64 {
    case.spec.design_amplitude_m.unwrap_or(p.diameter_m)
}

/// Physical values of a device: positions in m, masses and inertances in kg, stiffnesses
/// in N/m, dashpots in N·s/m.
fn physical_values(
    t: &DeviceTemplate,
    values: &[f64],
    p: &CableProperties,
) -> BTreeMap<String, f64> {
    let get = |name: VarName| t.value(values, name);
    let t_over_l = p.tension_n / p.length_m;
    let mut out = BTreeMap::new();
    out.insert(
        "position_m".into(),
        get(VarName::Position).unwrap_or(0.0) * p.length_m,
    );
    let ratio = get(VarName::MassRatio).or(get(VarName::InertanceRatio));
    if let (Some(r), Some(nu), Some(eta)) =
        (ratio, get(VarName::FreqRatio), get(VarName::DampingRatio))
    {
        // A tuned inerter's inertance takes the TMD mass's place in the same algebra.
        let tuned = PhysicalTmd::from_ratios(p, r, nu, eta);
        let mass = if t.kind == crate::model::DeviceKind::Tmd {
            "mass_kg"
        } else {
            "inertance_kg"
        };
        out.insert(mass.into(), tuned.mass_kg);
        out.insert("stiffness_n_per_m".into(), tuned.stiffness_n_per_m);
        out.insert("damping_n_s_per_m".into(), tuned.damping_n_s_per_m);
    }
    if let Some(xi) = get(VarName::ViscousCoef) {
        out.insert(
            "damping_n_s_per_m".into(),
            crate::model::viscous_coefficient_n_s_per_m(p, xi),
        );
    }
    for (nd, phys) in [
        (VarName::SupportStiffness, "support_stiffness_n_per_m"),
        (VarName::ParallelStiffness, "parallel_stiffness_n_per_m"),
        (VarName::Stiffness, "stiffness_n_per_m"),
    ] {
        if let Some(k) = get(nd) {
            out.insert(phys.into(), k * t_over_l);
        }
    }
    out
}

/// The dashpot coefficient of a network in N·s/m (one dashpot), for the MR element.
fn dashpot_n_s_per_m(network: &Network, p: &CableProperties) -> Option<f64> {
    fn find(n: &Network) -> Option<f64> {
        match n {
            Network::Dashpot(xi) => Some(*xi),
            Network::Series(v) | Network::Parallel(v) => v.iter().find_map(find),
            _ => None,
        }
    }
    // A dashpot ξ = c/(2mLω0) in the network's own terms (the TMD's μην included).
    find(network).map(|xi| crate::model::viscous_coefficient_n_s_per_m(p, xi))
}

/// The result document of a several-device run.
pub fn list_doc(case: &ListCase, r: &ListResult, command: &str) -> ListResultDoc {
    let problem = ListProblem::new(case);
    let mut loads = device_loads(case, &problem, &r.evaluation);
    let devices = case
        .devices
        .iter()
        .enumerate()
        .map(|(i, t)| {
            device_doc(
                case,
                &problem,
                &r.evaluation,
                i,
                t,
                std::mem::take(&mut loads[i]),
            )
        })
        .collect();
    ListResultDoc {
        format: RESULT_FORMAT,
        kind: LIST_RESULT_KIND,
        cable_id: None,
        case: case.name.clone(),
        description: case.description.clone(),
        command: command.to_string(),
        objective: ListObjectiveDoc {
            kind: case.objective.kind,
            modes: case.objective.modes.clone(),
            value: r.objective,
        },
        devices,
        scenarios: scenario_docs(case, &problem, &r.evaluation),
        required_zeta: case.requirement.map(|q| q.zeta),
        margin: r.margin,
        requirement_met: r.requirement_met,
        limits: case.limits.map(|l| {
            let motions = problem
                .motions(&r.evaluation, l.amplitude_m)
                .unwrap_or_default();
            ListLimitsDoc {
                amplitude_m: l.amplitude_m,
                max_stroke_m: l.max_stroke_m,
                max_force_n: l.max_force_n,
                stroke_m: motions.iter().map(|m| m.stroke_m).fold(0.0, f64::max),
                force_n: motions.iter().filter_map(|m| m.force_n).reduce(f64::max),
                met: r.limits_met,
            }
        }),
        verified: r.verified,
        sweep: sweep_doc(&problem, r),
        refine: ListRefineDoc {
            candidates: r.candidates.len(),
            seconds: r.refine_seconds,
            outcomes: r
                .candidates
                .iter()
                .map(|c| (c.iterations, c.outcome.clone()))
                .collect(),
        },
    }
}

/// Every scenario's listed cable modes and damper modes.
fn scenario_docs(
    case: &ListCase,
    problem: &ListProblem,
    e: &ListEvaluation,
) -> Vec<ListScenarioDoc> {
    let positions: Vec<f64> = case
        .devices
        .iter()
        .zip(&e.values)
        .filter_map(|(t, v)| t.value(v, VarName::Position))
        .collect();
    let mode_doc = |s: usize, m: &crate::roots::Mode, mode: usize| {
        let root = m.s.unwrap_or_default();
        ListModeDoc {
            mode,
            device: m.device,
            re: root.re,
            im: root.im,
            zeta: m.zeta().unwrap_or(f64::NAN),
            freq_hz: problem.scenarios[s]
                .omega0_rad_s
                .map(|w| root.im * w / (2.0 * std::f64::consts::PI)),
        }
    };
    e.scenarios
        .iter()
        .enumerate()
        .map(|(s, sc)| ListScenarioDoc {
            tension_factor: problem.scenarios[s].cable.factor,
            lambda2: problem.scenarios[s].cable.lambda2,
            intrinsic: problem.scenarios[s].cable.intrinsic,
            bending: case.bending.as_ref().and_then(|b| {
                BendingDoc::of(
                    b,
                    &case.cable,
                    problem.scenarios[s].cable.factor,
                    &positions,
                )
            }),
            modes: case
                .objective
                .modes
                .iter()
                .filter_map(|&n| sc.spectrum.cable(n).map(|m| mode_doc(s, m, n)))
                .collect(),
            damper_modes: sc
                .spectrum
                .modes
                .iter()
                .filter(|m| m.device.is_some())
                .map(|m| mode_doc(s, m, 0))
                .collect(),
            verified: sc.spectrum.verified,
        })
        .collect()
}

/// Each device's motion in every listed mode and scenario, at the design amplitude where the
/// cable is physical.
fn device_loads(case: &ListCase, problem: &ListProblem, e: &ListEvaluation) -> Vec<Vec<LoadDoc>> {
    let physical = case.cable.physical().copied();
    let mut loads: Vec<Vec<LoadDoc>> = vec![Vec::new(); case.devices.len()];
    for (s, sc) in e.scenarios.iter().enumerate() {
        for &n in &case.objective.modes {
            let Some(root) = sc.spectrum.cable(n).and_then(|m| m.s) else {
                continue;
            };
            for m in device_motions(&sc.system, root) {
                let scale = physical.map(|p| {
                    let a = amplitude(case, &p);
                    let t_over_l = p.tension_n * problem.scenarios[s].cable.factor / p.length_m;
                    (a, a * t_over_l)
                });
                loads[m.index].push(LoadDoc {
                    scenario: s,
                    mode: n,
                    participation: m.participation,
                    stroke_ratio: m.stroke,
                    stroke_m: scale.map(|(a, _)| m.stroke * a),
                    force_n: scale.map(|(_, f)| m.force * f),
                });
            }
        }
    }
    loads
}

/// Device `i` (template `t`) of the design `e` with its `loads`: its parameters, network,
/// physical values and MR element (a Bingham element sized on the first listed mode at the
/// nominal tension, for a device with a dashpot on a physical cable).
fn device_doc(
    case: &ListCase,
    problem: &ListProblem,
    e: &ListEvaluation,
    i: usize,
    t: &DeviceTemplate,
    loads: Vec<LoadDoc>,
) -> ListDeviceDoc {
    let physical = case.cable.physical().copied();
    let nominal =
        crate::refine::problem::nearest_nominal(problem.scenarios.iter().map(|s| s.cable.factor));
    let values = &e.values[i];
    let (_, network) = t.build(values, 1.0);
    let mr = physical.and_then(|p| {
        let c_eq = dashpot_n_s_per_m(&network, &p)?;
        let reference = case.objective.modes.first().copied()?;
        let load = loads
            .iter()
            .find(|l| l.scenario == nominal && l.mode == reference)?;
        let im = e.scenarios[nominal].spectrum.cable(reference)?.s?.im;
        let omega = im * problem.scenarios[nominal].omega0_rad_s?;
        let x = load.stroke_m?;
        let c0 = case.spec.mr_passive_n_s_per_m;
        let sized = crate::model::mr::bingham_sizing(c_eq, c0, omega, x);
        Some(MrElementDoc {
            equivalent_n_s_per_m: c_eq,
            passive_n_s_per_m: c0,
            reference_mode: reference,
            freq_hz: omega / (2.0 * std::f64::consts::PI),
            stroke_m: x,
            yield_force_n: sized.map(|(f, _)| f),
            peak_force_n: sized.map(|(_, peak)| peak),
        })
    });
    ListDeviceDoc {
        device: DeviceDoc {
            index: i,
            kind: t.kind,
            parameters: t
                .params
                .iter()
                .map(|(n, _)| n.to_string())
                .zip(values.iter().copied())
                .collect(),
            free: t
                .params
                .iter()
                .filter(|(_, v)| v.is_free())
                .map(|(n, _)| n.to_string())
                .collect(),
            physical: physical.map(|p| physical_values(t, values, &p)),
        },
        network: network.describe(),
        loads,
        mr,
    }
}

/// The sweep as the document records it: its axes, grid and what it found.
fn sweep_doc(problem: &ListProblem, r: &ListResult) -> ListSweepDoc {
    ListSweepDoc {
        backend: r.sweep.backend.to_string(),
        axes: problem
            .axes
            .iter()
            .map(|a| AxisDoc {
                name: a.name.clone(),
                lo: a.scale.lo,
                hi: a.scale.hi,
                log: a.scale.log,
            })
            .collect(),
        resolution: problem.resolution(),
        points: r.sweep.points,
        failed: r.sweep.failed,
        seconds: r.sweep.seconds,
        best: r.sweep.best.first().map_or(f64::NAN, |b| b.1),
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.digits$}"))
}

/// The fabrication specification of a several-device design, as Markdown.
pub fn list_spec_md(doc: &ListResultDoc) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Damper specification: {}{} ({} device{})\n",
        doc.case,
        doc.cable_id
            .as_ref()
            .map_or(String::new(), |id| format!(", cable {id}")),
        doc.devices.len(),
        if doc.devices.len() == 1 { "" } else { "s" }
    );
    if let Some(d) = &doc.description {
        let _ = writeln!(s, "{d}\n");
    }
    let value = if doc.objective.kind == crate::model::ObjectiveKind::MinMass {
        format!("total TMD mass ratio {:.5}", doc.objective.value)
    } else {
        format!("{:.4} %", doc.objective.value * 100.0)
    };
    let _ = writeln!(
        s,
        "Objective: {} over cable modes {:?}: {value}. Modes verified by the argument principle: {}. Requirement: {}.\n",
        doc.objective.kind,
        doc.objective.modes,
        if doc.verified { "yes" } else { "NO" },
        doc.requirement_text()
    );
    if let Some(l) = &doc.limits {
        let _ = writeln!(
            s,
            "Limits: {} (a device's stroke: a TMD's mass against the cable, a grounded device's whole displacement; its force: the dashpot's C·ω·stroke, the force on the cable for other networks).\n",
            l.text()
        );
    }
    for d in &doc.devices {
        let _ = writeln!(s, "## Device {}: {}\n", d.device.index, d.device.kind);
        let _ = writeln!(s, "Network: `{}`\n", d.network);
        let _ = writeln!(
            s,
            "| quantity | value | chosen by the optimiser |\n|---|---|---|"
        );
        for (k, v) in &d.device.parameters {
            let _ = writeln!(
                s,
                "| {k} | {v:.6} | {} |",
                if d.device.free.contains(k) {
                    "yes"
                } else {
                    "fixed"
                }
            );
        }
        if let Some(p) = &d.device.physical {
            for (k, v) in p {
                let _ = writeln!(s, "| {k} | {v:.6e} | |");
            }
        }
        let _ = writeln!(
            s,
            "\n| scenario | mode | cable at device / antinode | stroke / antinode | stroke (m) | force (N) |\n|---|---|---|---|---|---|"
        );
        for l in &d.loads {
            let _ = writeln!(
                s,
                "| {} | {} | {:.5} | {:.5} | {} | {} |",
                l.scenario,
                l.mode,
                l.participation,
                l.stroke_ratio,
                opt(l.stroke_m, 5),
                opt(l.force_n, 1)
            );
        }
        if let Some(mr) = &d.mr {
            let _ = writeln!(
                s,
                "\nMR element (Bingham, sized on mode {} at {:.4} Hz, nominal tension): C_eq = {:.4e} N·s/m, C0 = {:.4e} N·s/m, stroke {:.5} m, yield force {} N, peak force {} N.",
                mr.reference_mode,
                mr.freq_hz,
                mr.equivalent_n_s_per_m,
                mr.passive_n_s_per_m,
                mr.stroke_m,
                opt(mr.yield_force_n, 1),
                opt(mr.peak_force_n, 1)
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Modes\n");
    for (i, sc) in doc.scenarios.iter().enumerate() {
        let _ = writeln!(
            s,
            "Scenario {i}: tension × {:.3}, {}, c̄ = {:.3e}{}\n",
            sc.tension_factor,
            sc.model(),
            sc.intrinsic,
            if sc.verified { "" } else { " (NOT verified)" }
        );
        let _ = writeln!(
            s,
            "| mode | device | f (Hz) | ζ (%) | required (%) | margin (%) |\n|---|---|---|---|---|---|"
        );
        for m in sc.modes.iter().chain(&sc.damper_modes) {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.4} | {} | {} |",
                if m.device.is_some() {
                    "damper".to_string()
                } else {
                    m.mode.to_string()
                },
                m.device.map_or("—".into(), |d| d.to_string()),
                opt(m.freq_hz, 4),
                m.zeta * 100.0,
                if m.device.is_some() {
                    "—".into()
                } else {
                    opt(doc.required_zeta.map(|q| q * 100.0), 4)
                },
                if m.device.is_some() {
                    "—".into()
                } else {
                    opt(doc.required_zeta.map(|q| (m.zeta - q) * 100.0), 4)
                },
            );
        }
        let _ = writeln!(s);
    }
    let stages = if doc.sweep.points == 0 {
        "Design fixed by the case: no sweep, no refinement.".to_string()
    } else {
        format!(
            "Sweep: {} points over {} free parameters on the {} in {:.2} s ({} failed); refinement: {} candidates in {:.2} s.",
            doc.sweep.points,
            doc.sweep.axes.len(),
            doc.sweep.backend.to_uppercase(),
            doc.sweep.seconds,
            doc.sweep.failed,
            doc.refine.candidates,
            doc.refine.seconds,
        )
    };
    let _ = writeln!(
        s,
        "Loads are amplitudes at the design amplitude of the cable's antinode in each mode; the stroke of a device to ground is its whole displacement (its dashpot's, with a support spring in series, is smaller).\n\n{stages}\n\nCommand: `{}`",
        doc.command
    );
    s
}

/// Points per design curve.
const CURVE_POINTS: usize = 41;

/// The design curves of a several-device design: for each free parameter of each device, ζ
/// of the listed modes (nominal tension) as that parameter runs over its range with every
/// other at the design, from the sweep's screened solver, the design value and the
/// requirement dashed. `(file name, figure)` pairs, `device-I-PARAM.svg`.
pub fn list_design_curves(case: &ListCase, r: &ListResult) -> Vec<(String, Figure)> {
    let problem = ListProblem::new(case);
    let nominal =
        crate::refine::problem::nearest_nominal(problem.scenarios.iter().map(|s| s.cable.factor));
    let modes = &case.objective.modes;
    let u0 = &r.evaluation.u;
    let mut out = Vec::new();
    for (j, axis) in problem.axes.iter().enumerate() {
        let xs: Vec<f64> = (0..CURVE_POINTS)
            .map(|i| axis.scale.value(i as f64 / (CURVE_POINTS - 1) as f64))
            .collect();
        let mut curves: Vec<Vec<(f64, f64)>> = vec![Vec::new(); modes.len()];
        for &x in &xs {
            let mut u = u0.clone();
            u[j] = axis.scale.unit(x);
            let Ok(e) = problem.evaluate(&u, false) else {
                continue;
            };
            for (k, z) in e.scenarios[nominal].zeta.iter().enumerate() {
                if let Some(z) = z {
                    curves[k].push((x, 100.0 * z));
                }
            }
        }
        let (name, param) = (&axis.name, case.devices[axis.device].params[axis.param].0);
        let mut fig = Figure::new(
            format!("Modal damping against {name} (every other parameter at the design)"),
            name.clone(),
            "ζ (%)",
        );
        fig.log_x = axis.scale.log;
        fig.series = curves
            .into_iter()
            .zip(modes)
            .map(|(pts, n)| Series::new(format!("mode {n}"), pts, Style::Line))
            .collect();
        let top = fig
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .fold(0.0, f64::max);
        if let Some(q) = case.requirement {
            fig.series.push(Series::new(
                format!("requirement ζ = {:.2} %", 100.0 * q.zeta),
                vec![
                    (axis.scale.lo, 100.0 * q.zeta),
                    (axis.scale.hi, 100.0 * q.zeta),
                ],
                Style::Dashed,
            ));
        }
        let design = r.evaluation.values[axis.device][axis.param];
        fig.series.push(Series::new(
            format!("design {design:.4}"),
            vec![(design, 0.0), (design, top.max(1e-3))],
            Style::Dashed,
        ));
        out.push((format!("device-{}-{param}.svg", axis.device), fig));
    }
    out
}

/// The parameter values a result records for `case`'s devices (its `devices` list), per
/// device aligned with [`DeviceTemplate::params`]; an entry that does not fit the case (a
/// count, a kind, a parameter missing) is an error naming it. The second part warns of
/// values the case would not have chosen: a free one outside its range, a fixed one changed.
pub fn recorded_values(
    case: &ListCase,
    devices: &[DeviceDoc],
) -> Result<(Vec<Vec<f64>>, Vec<String>), String> {
    if devices.len() != case.devices.len() {
        return Err(format!(
            "devices: {} entries for the case file's {} devices",
            devices.len(),
            case.devices.len()
        ));
    }
    let mut values = Vec::with_capacity(devices.len());
    let mut warnings = Vec::new();
    for (i, (t, d)) in case.devices.iter().zip(devices).enumerate() {
        if d.kind != t.kind {
            return Err(format!(
                "devices[{i}].kind is `{}` but the case file's {}.kind is `{}`",
                d.kind, t.path, t.kind
            ));
        }
        let mut v = Vec::with_capacity(t.params.len());
        for (name, spec) in &t.params {
            let x = *d
                .parameters
                .get(name.key())
                .ok_or_else(|| format!("devices[{i}].parameters.{name} is missing"))?;
            match *spec {
                VarSpec::Free { lo, hi } if !(lo..=hi).contains(&x) => warnings.push(format!(
                    "devices[{i}].parameters.{name} = {} is outside the case's range [{}, {}]",
                    show(x),
                    show(lo),
                    show(hi)
                )),
                VarSpec::Fixed(f) if f != x => warnings.push(format!(
                    "devices[{i}].parameters.{name} = {} differs from the case's fixed {}",
                    show(x),
                    show(f)
                )),
                _ => {}
            }
            v.push(x);
        }
        values.push(v);
    }
    Ok((values, warnings))
}

/// What `spec` and `simulate` read back from a several-device result: the case file, the
/// devices' parameters and what the run's stages did (the rest is recomputed).
#[derive(Clone, Debug, Deserialize)]
pub struct ListRecord {
    /// The cable's id in a whole-bridge case.
    #[serde(default)]
    pub cable_id: Option<String>,
    /// The devices, in file order.
    pub devices: Vec<DeviceDoc>,
    /// The sweep.
    pub sweep: ListSweepDoc,
    /// The refinement.
    pub refine: ListRefineDoc,
    /// The case file (a bridge's: each cable's standalone case).
    pub case_file: String,
}

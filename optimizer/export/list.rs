//! A several-device run's result document (the one [`ResultDoc`], `kind` `several-devices`)
//! and its fabrication specification `spec.md`: each device with its physical values, its
//! loads in every listed mode and scenario at the design amplitude, and its MR element
//! (Bingham, docs/model.md §7) sized on the first listed mode.

use crate::case::VarName;
use crate::case::VarSpec;
use crate::case::devices::ListCase;
use crate::case::rules::show;
use crate::case::system::DeviceTemplate;
use crate::export::plots::{Figure, Series, Style};
use crate::export::result::{
    AxisDoc, BendingDoc, CandidateDoc, DeviceDoc, LimitsDoc, LoadDoc, ModeDoc, MrElementDoc,
    MrScenario, ObjectiveDoc, RESULT_FORMAT, RefineDoc, RequirementDoc, ResultDoc, ResultKind,
    ScenarioDoc, SweepBestDoc, SweepDoc, TargetModeDoc, limits_against,
};
use crate::export::spec::list::ListSpec;
use crate::model::forced::device_motions;
use crate::model::network::Network;
use crate::model::{CableProperties, ObjectiveKind, PhysicalTmd};
use crate::refine::Outcome;
use crate::refine::list::{ListEvaluation, ListProblem, ListResult};
use crate::refine::motion::Motion;
use crate::roots::Label;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt::Write;

impl LimitsDoc {
    /// A device list's limits in words: "stroke ≤ … m (largest … m), force ≤ … N (largest …
    /// N) for every device in every listed mode and scenario at … m: met".
    pub fn every_device_text(&self) -> String {
        let stroke = self.motion.iter().map(|m| m.stroke_m).fold(0.0, f64::max);
        let force = self
            .motion
            .iter()
            .filter_map(|m| m.force_n)
            .reduce(f64::max);
        let mut parts = Vec::new();
        if let Some(max) = self.max_stroke_m {
            parts.push(format!("stroke ≤ {} m (largest {stroke:.4} m)", show(max)));
        }
        if let Some(max) = self.max_force_n {
            parts.push(format!(
                "force ≤ {} N (largest {})",
                show(max),
                force.map_or("—".into(), |f| format!("{f:.1} N"))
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

impl ResultDoc {
    /// Whether the result is a device list's (`kind` `several-devices`).
    pub fn is_list(&self) -> bool {
        self.kind == Some(ResultKind::SeveralDevices)
    }

    /// ζ every listed mode must reach, if the case has a requirement.
    pub fn required_zeta(&self) -> Option<f64> {
        self.requirement.as_ref().map(|q| q.zeta)
    }

    /// Smallest ζ − ζ_req over the listed modes and scenarios.
    pub fn margin(&self) -> Option<f64> {
        self.requirement.as_ref().and_then(|q| q.margin)
    }

    /// The requirement against the design: "ζ ≥ … % in every listed mode and scenario: met
    /// (margin …)", or "none given".
    pub fn requirement_text(&self) -> String {
        match (self.required_zeta(), self.margin()) {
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

/// The result document of a several-device run of `case` (whose text is `case_text`).
pub fn list_doc(case: &ListCase, case_text: &str, r: &ListResult, command: &str) -> ResultDoc {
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
    let factors: Vec<f64> = problem.scenarios.iter().map(|s| s.cable.factor).collect();
    let limits = case.limits.map(|l| {
        let motions = problem
            .motions(&r.evaluation, l.amplitude_m)
            .unwrap_or_default();
        limits_against(
            &l,
            motions.iter().map(|m| {
                let motion = Motion {
                    scenario: m.scenario,
                    mode: m.mode,
                    stroke_m: m.stroke_m,
                    force_n: m.force_n,
                };
                (Some(m.device), motion)
            }),
            &factors,
        )
    });
    ResultDoc {
        format: RESULT_FORMAT,
        kind: Some(ResultKind::SeveralDevices),
        case: case.name.clone(),
        description: case.description.clone(),
        command: command.to_string(),
        objective: ObjectiveDoc {
            kind: case.objective.kind,
            value: r.objective,
            value_is: match case.objective.kind {
                ObjectiveKind::MinMass => "mass_ratio",
                _ => "zeta",
            }
            .to_string(),
            modes: case.objective.modes.clone(),
            weights: case.objective.weights.clone(),
        },
        device: None,
        design: None,
        devices,
        modes: None,
        scenarios: scenario_docs(case, &problem, &r.evaluation),
        adaptive_damping: None,
        requirement_met: r.requirement_met,
        requirement: case.requirement.map(|q| RequirementDoc {
            scruton: q.scruton,
            zeta: q.zeta,
            margin: r.margin,
        }),
        limits,
        verified: Some(r.verified),
        sweep: sweep_doc(&problem, r),
        refine: refine_doc(case, r),
        case_file: case_text.to_string(),
        cable_id: None,
        warnings: Vec::new(),
    }
}

/// Every scenario's modes (damper modes with their device first, then the cable modes) and
/// its listed modes' ζ.
fn scenario_docs(case: &ListCase, problem: &ListProblem, e: &ListEvaluation) -> Vec<ScenarioDoc> {
    let positions: Vec<f64> = case
        .devices
        .iter()
        .zip(&e.values)
        .filter_map(|(t, v)| t.value(v, VarName::Position))
        .collect();
    let physical = case.cable.physical();
    e.scenarios
        .iter()
        .enumerate()
        .map(|(s, sc)| {
            let omega0 = problem.scenarios[s].omega0_rad_s;
            let factor = problem.scenarios[s].cable.factor;
            // A device's second over-damped root (no device named) adds nothing to a report.
            let mut modes: Vec<&crate::roots::Mode> = sc
                .spectrum
                .modes
                .iter()
                .filter(|m| m.label != Label::Damper || m.device.is_some())
                .collect();
            modes.sort_by_key(|m| (m.label != Label::Damper, m.number));
            ScenarioDoc {
                tension_factor: factor,
                tension_n: physical.map(|c| c.tension_n * factor),
                lambda2: problem.scenarios[s].cable.lambda2,
                freq_ratio: None,
                damping_ratio: None,
                intrinsic: Some(problem.scenarios[s].cable.intrinsic),
                damping_n_s_per_m: None,
                target_modes: case
                    .objective
                    .modes
                    .iter()
                    .zip(&sc.zeta)
                    .filter_map(|(&number, z)| z.map(|zeta| TargetModeDoc { number, zeta }))
                    .collect(),
                modes: modes
                    .into_iter()
                    .map(|m| ModeDoc {
                        number: m.number,
                        zeta: m.zeta(),
                        freq: m.freq(),
                        freq_hz: m
                            .freq()
                            .zip(omega0)
                            .map(|(f, w)| f * w / (2.0 * std::f64::consts::PI)),
                        status: m.status,
                        device: m.device.filter(|_| m.label == Label::Damper),
                    })
                    .collect(),
                verified: sc.spectrum.verified,
                bending: case
                    .bending
                    .as_ref()
                    .and_then(|b| BendingDoc::of(b, &case.cable, factor, &positions)),
            }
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
) -> DeviceDoc {
    let physical = case.cable.physical().copied();
    let nominal =
        crate::refine::problem::nearest_nominal(problem.scenarios.iter().map(|s| s.cable.factor));
    let values = &e.values[i];
    let (_, network) = t.build(values, 1.0);
    let mr = physical.and_then(|p| {
        let c_eq = dashpot_n_s_per_m(&network, &p)?;
        let reference = case.objective.modes.first().copied()?;
        let c0 = case.spec.mr_passive_n_s_per_m;
        // The element sized on the reference mode's frequency and stroke in scenario `s`.
        let sized_in = |s: usize| -> Option<MrScenario> {
            let load = loads
                .iter()
                .find(|l| l.scenario == s && l.mode == reference)?;
            let im = e.scenarios[s].spectrum.cable(reference)?.s?.im;
            let omega = im * problem.scenarios[s].omega0_rad_s?;
            let x = load.stroke_m?;
            let sized = crate::model::mr::bingham_sizing(c_eq, c0, omega, x);
            Some(MrScenario {
                scenario: s,
                tension_factor: problem.scenarios[s].cable.factor,
                equivalent_n_s_per_m: c_eq,
                freq_hz: omega / (2.0 * std::f64::consts::PI),
                stroke_m: x,
                yield_force_n: sized.map(|(f, _)| f),
                peak_force_n: sized.map(|(_, peak)| peak),
                at_design: None,
            })
        };
        let at = sized_in(nominal)?;
        let per_scenario = if problem.scenarios.len() > 1 {
            (0..problem.scenarios.len()).filter_map(sized_in).collect()
        } else {
            Vec::new()
        };
        Some(MrElementDoc {
            equivalent_n_s_per_m: c_eq,
            passive_n_s_per_m: c0,
            reference_mode: reference,
            freq_hz: at.freq_hz,
            stroke_m: at.stroke_m,
            yield_force_n: at.yield_force_n,
            peak_force_n: at.peak_force_n,
            at_design: None,
            per_scenario,
        })
    });
    DeviceDoc {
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
        network: Some(network.describe()),
        loads: Some(loads),
        mr,
    }
}

/// The sweep as the document records it: its axes, grid and what it found.
fn sweep_doc(problem: &ListProblem, r: &ListResult) -> SweepDoc {
    SweepDoc {
        backend: r.sweep.backend.to_string(),
        adapter: None,
        precision: None,
        points: r.sweep.points,
        // A point is evaluated in every scenario at once, and fails or not as a whole.
        evaluations: r.sweep.points,
        resolution: problem.resolution(),
        axes: Some(
            problem
                .axes
                .iter()
                .map(|a| AxisDoc {
                    name: a.name.clone(),
                    lo: a.scale.lo,
                    hi: a.scale.hi,
                    log: a.scale.log,
                })
                .collect(),
        ),
        failed: r.sweep.failed,
        seconds: r.sweep.seconds,
        shared_by: 1,
        best: r.sweep.best.first().map(|b| SweepBestDoc {
            objective: problem.objective_of_rank(b.1),
            design: None,
        }),
    }
}

/// The refinement as the document records it: every candidate, and the chosen one's
/// iterations and outcome (the sweep point kept where none was chosen).
fn refine_doc(case: &ListCase, r: &ListResult) -> RefineDoc {
    let chosen = r.chosen.map(|i| &r.candidates[i]);
    RefineDoc {
        iterations: chosen.map_or(0, |c| c.iterations),
        status: chosen.map_or(Outcome::KeptSweepPoint, |c| c.outcome.clone()),
        seconds: r.refine_seconds,
        candidates: r
            .candidates
            .iter()
            .enumerate()
            .map(|(i, c)| CandidateDoc {
                start_score: r.sweep.best.get(i).map(|b| b.1).filter(|s| s.is_finite()),
                objective: c
                    .evaluation
                    .as_ref()
                    .map(|e| e.objective(case.objective.kind)),
                iterations: c.iterations,
                status: c.outcome.clone(),
            })
            .collect(),
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.digits$}"))
}

/// One device's section of a several-device specification: its network, parameters and
/// physical values, its motion in every listed mode and scenario, its MR element.
fn device_md(s: &mut String, d: &DeviceDoc) {
    let _ = writeln!(s, "## Device {}: {}\n", d.index, d.kind);
    if let Some(network) = &d.network {
        let _ = writeln!(s, "Network: `{network}`\n");
    }
    let _ = writeln!(
        s,
        "| quantity | value | chosen by the optimiser |\n|---|---|---|"
    );
    for (k, v) in &d.parameters {
        let _ = writeln!(
            s,
            "| {k} | {v:.6} | {} |",
            if d.free.contains(k) { "yes" } else { "fixed" }
        );
    }
    if let Some(p) = &d.physical {
        for (k, v) in p {
            let _ = writeln!(s, "| {k} | {v:.6e} | |");
        }
    }
    let _ = writeln!(
        s,
        "\n| scenario | mode | cable at device / antinode | stroke / antinode | stroke (m) | force (N) |\n|---|---|---|---|---|---|"
    );
    for l in d.loads.iter().flatten() {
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
        if !mr.per_scenario.is_empty() {
            let _ = writeln!(
                s,
                "\n| Tension | f (Hz) | Stroke (m) | Yield force (N) | Peak force (N) |\n|---|---|---|---|---|"
            );
            for m in &mr.per_scenario {
                let _ = writeln!(
                    s,
                    "| × {} | {:.4} | {:.5} | {} | {} |",
                    m.tension_factor,
                    m.freq_hz,
                    m.stroke_m,
                    opt(m.yield_force_n, 1),
                    opt(m.peak_force_n, 1)
                );
            }
        }
        if let Some(a) = &mr.at_design {
            let _ = writeln!(
                s,
                "The sizing is the first harmonic's. What the sized element does at the design amplitude, at 1 A, in the cable's damped nonlinear mode beside the other devices (mode {}, nominal tension, docs/model.md §11.4): ζ {} %, largest stroke {:.5} m, largest force {} N ({}).",
                mr.reference_mode,
                opt(a.zeta.map(|z| 100.0 * z), 4),
                a.stroke_m,
                opt(a.peak_force_n, 1),
                a.method.key()
            );
        }
    }
    let _ = writeln!(s);
}

/// The fabrication specification of a several-device design, as Markdown: from its result
/// document and its specification (the tolerances and the forced response).
pub fn list_spec_md(doc: &ResultDoc, spec: &ListSpec) -> String {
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
        if doc.verified == Some(true) {
            "yes"
        } else {
            "NO"
        },
        doc.requirement_text()
    );
    if let Some(l) = &doc.limits {
        let _ = writeln!(
            s,
            "Limits: {} (a device's stroke: a TMD's mass against the cable, a grounded device's whole displacement; its force: the dashpot's C·ω·stroke, the force on the cable for other networks).\n",
            l.every_device_text()
        );
    }
    for d in &spec.devices {
        device_md(&mut s, d);
    }
    let _ = writeln!(s, "## Modes\n");
    let required = doc.required_zeta();
    for (i, sc) in doc.scenarios.iter().enumerate() {
        let _ = writeln!(
            s,
            "Scenario {i}: tension × {:.3}, {}, c̄ = {:.3e}{}\n",
            sc.tension_factor,
            sc.model(),
            sc.intrinsic.unwrap_or(0.0),
            if sc.verified { "" } else { " (NOT verified)" }
        );
        let _ = writeln!(
            s,
            "| mode | device | f (Hz) | ζ (%) | required (%) | margin (%) |\n|---|---|---|---|---|---|"
        );
        for t in &sc.target_modes {
            let _ = writeln!(
                s,
                "| {} | — | {} | {:.4} | {} | {} |",
                t.number,
                opt(sc.mode(t.number).and_then(|m| m.freq_hz), 4),
                t.zeta * 100.0,
                opt(required.map(|q| q * 100.0), 4),
                opt(required.map(|q| (t.zeta - q) * 100.0), 4),
            );
        }
        for m in sc.damper_modes() {
            let _ = writeln!(
                s,
                "| damper | {} | {} | {} | — | — |",
                m.device.map_or("—".into(), |d| d.to_string()),
                opt(m.freq_hz, 4),
                opt(m.zeta.map(|z| z * 100.0), 4),
            );
        }
        let _ = writeln!(s);
    }
    crate::export::sheet::list_sensitivity_section(&mut s, &spec.sensitivity);
    if let Some(a) = &spec.amplitude {
        let mut section = String::new();
        crate::export::sheet::amplitude_section(&mut section, &a.study);
        let beside: Vec<String> = a.beside.iter().map(|i| i.to_string()).collect();
        let _ = writeln!(
            s,
            "{}\nThe element is in device {}; device{} {} beside it {} linear as designed, condensed onto its point in the nonlinear mode and in the system the first harmonic solves (docs/model.md §11.4). Where the element is stuck, the modes keep the damping of the devices beside it.\n",
            section.trim_start(),
            a.device,
            if beside.len() == 1 { "" } else { "s" },
            beside.join(", "),
            if beside.len() == 1 { "is" } else { "are" },
        );
    }
    if let Some(f) = &spec.forced_response {
        let mut section = String::new();
        crate::export::sheet::forced_response_section(&mut section, f, "with the devices");
        let _ = writeln!(s, "{}", section.trim_start());
    }
    let stages = if doc.sweep.points == 0 {
        "Design fixed by the case: no sweep, no refinement.".to_string()
    } else {
        format!(
            "Sweep: {} points over {} free parameters on the {} in {:.2} s ({} failed); refinement: {} candidates in {:.2} s.",
            doc.sweep.points,
            doc.sweep.axes.as_ref().map_or(0, Vec::len),
            doc.sweep.backend.to_uppercase(),
            doc.sweep.seconds,
            doc.sweep.failed,
            doc.refine.candidates.len(),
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

/// A several-device result of format 2, before it shared the one [`ResultDoc`]: what `spec`
/// and `simulate` read back from it (the case file, the devices' parameters and what the
/// run's stages did), the stages converted to the one document's.
#[derive(Clone, Debug, Deserialize)]
pub struct LegacyListDoc {
    /// The cable's id in a whole-bridge case.
    #[serde(default)]
    pub cable_id: Option<String>,
    /// The devices, in file order.
    pub devices: Vec<DeviceDoc>,
    /// The sweep.
    sweep: LegacySweep,
    /// The refinement.
    refine: LegacyRefine,
    /// The case file (a bridge's: each cable's standalone case).
    pub case_file: String,
}

/// Format 2's sweep of a several-device run.
#[derive(Clone, Debug, Deserialize)]
struct LegacySweep {
    backend: String,
    axes: Vec<AxisDoc>,
    resolution: usize,
    points: u64,
    failed: u64,
    seconds: f64,
}

/// Format 2's refinement of a several-device run.
#[derive(Clone, Debug, Deserialize)]
struct LegacyRefine {
    seconds: f64,
    outcomes: Vec<(usize, Outcome)>,
}

impl LegacyListDoc {
    /// What the run's stages did, as the one document records them (the grid's best value
    /// and which candidate was chosen were not recorded).
    pub fn stages(&self) -> (SweepDoc, RefineDoc) {
        let s = &self.sweep;
        let sweep = SweepDoc {
            backend: s.backend.clone(),
            adapter: None,
            precision: None,
            points: s.points,
            evaluations: s.points,
            resolution: s.resolution,
            axes: Some(s.axes.clone()),
            failed: s.failed,
            seconds: s.seconds,
            shared_by: 1,
            best: None,
        };
        let refine = RefineDoc {
            iterations: 0,
            status: Outcome::KeptSweepPoint,
            seconds: self.refine.seconds,
            candidates: self
                .refine
                .outcomes
                .iter()
                .map(|(iterations, status)| CandidateDoc {
                    start_score: None,
                    objective: None,
                    iterations: *iterations,
                    status: status.clone(),
                })
                .collect(),
        };
        (sweep, refine)
    }
}

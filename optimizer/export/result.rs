//! The result document of `run` (`--json`, `DIR/result.json`): the design in nondimensional
//! and physical units, the modes in every scenario, the requirement, and what the sweep and
//! refinement stages did. It also carries the case file, so `spec` can rebuild everything.

use crate::case::Case;
use crate::model::ObjectiveKind;
use crate::model::{PhysicalTmd, viscous_coefficient_n_s_per_m};
use crate::refine::{CaseResult, Design, DeviceDesign, Scenario};
use crate::roots::{Label, Spectrum};
use serde_json::{Value, json};

/// The physical values of a design in scenario `s` (None for a nondimensional cable).
pub fn physical(case: &Case, design: &Design, s: usize) -> Option<PhysicalDesign> {
    let cable = case.cable.physical()?;
    Some(match &design.device {
        DeviceDesign::Tmd {
            mass_ratio,
            freq_ratio,
            ..
        } => {
            let tmd =
                PhysicalTmd::from_ratios(cable, *mass_ratio, *freq_ratio, design.damping_ratio(s));
            PhysicalDesign {
                position_m: design.position * cable.length_m,
                mass_kg: Some(tmd.mass_kg),
                stiffness_n_per_m: Some(tmd.stiffness_n_per_m),
                damping_n_s_per_m: tmd.damping_n_s_per_m,
                frequency_hz: Some(tmd.natural_frequency_rad_s() / (2.0 * std::f64::consts::PI)),
            }
        }
        DeviceDesign::Viscous { viscous_coef } => PhysicalDesign {
            position_m: design.position * cable.length_m,
            mass_kg: None,
            stiffness_n_per_m: None,
            damping_n_s_per_m: viscous_coefficient_n_s_per_m(cable, *viscous_coef),
            frequency_hz: None,
        },
    })
}

/// A design in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhysicalDesign {
    /// Distance from the lower anchorage, m.
    pub position_m: f64,
    /// TMD mass, kg.
    pub mass_kg: Option<f64>,
    /// TMD spring rate, N/m.
    pub stiffness_n_per_m: Option<f64>,
    /// Dashpot coefficient (TMD or viscous), N·s/m.
    pub damping_n_s_per_m: f64,
    /// TMD natural frequency, Hz.
    pub frequency_hz: Option<f64>,
}

/// Hz of a nondimensional frequency in a scenario.
pub fn hz(scenario: &Scenario, freq: f64) -> Option<f64> {
    scenario
        .omega0_rad_s
        .map(|w| freq * w / (2.0 * std::f64::consts::PI))
}

/// The modes of a spectrum as JSON: damper mode (0) first, then cable modes.
pub fn modes_json(spectrum: &Spectrum, scenario: &Scenario) -> Vec<Value> {
    let mut out = Vec::new();
    let mut damper_done = false;
    for m in &spectrum.modes {
        if m.label == Label::Damper {
            if damper_done {
                continue; // the second over-damped root adds nothing to a report
            }
            damper_done = true;
        }
        out.push(json!({
            "number": m.number,
            "zeta": m.zeta(),
            "freq": m.freq(),
            "freq_hz": m.freq().and_then(|f| hz(scenario, f)),
            "status": m.status.name(),
        }));
    }
    out
}

fn design_json(case: &Case, design: &Design, nominal: usize) -> Value {
    let p = physical(case, design, nominal);
    let mut d = serde_json::Map::new();
    d.insert("position".into(), json!(design.position));
    match &design.device {
        DeviceDesign::Tmd {
            mass_ratio,
            freq_ratio,
            ..
        } => {
            d.insert("mass_ratio".into(), json!(mass_ratio));
            d.insert("freq_ratio".into(), json!(freq_ratio));
            d.insert("damping_ratio".into(), json!(design.damping_ratio(nominal)));
        }
        DeviceDesign::Viscous { viscous_coef } => {
            d.insert("viscous_coef".into(), json!(viscous_coef));
        }
    }
    d.insert("position_m".into(), json!(p.map(|p| p.position_m)));
    d.insert("mass_kg".into(), json!(p.and_then(|p| p.mass_kg)));
    d.insert(
        "stiffness_n_per_m".into(),
        json!(p.and_then(|p| p.stiffness_n_per_m)),
    );
    d.insert(
        "damping_n_s_per_m".into(),
        json!(p.map(|p| p.damping_n_s_per_m)),
    );
    Value::Object(d)
}

/// The result document.
pub fn result_json(case: &Case, case_text: &str, result: &CaseResult, command: &str) -> Value {
    let nominal = crate::refine::nominal_scenario(&result.scenarios);
    let design = &result.evaluation.design;
    let scenarios: Vec<Value> = result
        .scenarios
        .iter()
        .enumerate()
        .map(|(i, sc)| {
            let listed: Vec<Value> = case
                .objective
                .modes
                .iter()
                .zip(&result.evaluation.scenarios[i].zeta)
                .map(|(&m, &z)| json!({"number": m, "zeta": z}))
                .collect();
            json!({
                "tension_factor": sc.factor,
                "tension_n": case.cable.physical().map(|c| c.tension_n * sc.factor),
                "lambda2": sc.lambda2,
                "freq_ratio": design.freq_ratio().unwrap_or(0.0) * sc.nu_scale,
                "damping_ratio": design.eta(i).unwrap_or(0.0),
                "damping_n_s_per_m": physical(case, design, i).map(|p| p.damping_n_s_per_m),
                "target_modes": listed,
                "modes": modes_json(&result.spectra[i], sc),
                "verified": result.spectra[i].verified,
            })
        })
        .collect();
    let candidates: Vec<Value> = result
        .refine
        .candidates
        .iter()
        .map(|c| {
            json!({
                "start_score": c.start.score,
                "objective": c.objective,
                "iterations": c.iterations,
                "status": c.outcome,
            })
        })
        .collect();
    let chosen = result.refine.chosen.map(|i| &result.refine.candidates[i]);
    let value_name = match case.objective.kind {
        ObjectiveKind::MinMass => "mass_ratio",
        _ => "zeta",
    };
    json!({
        "case": case.name,
        "description": case.description,
        "command": command,
        "objective": {
            "kind": case.objective.kind.key(),
            "value": result.objective,
            "value_is": value_name,
            "modes": case.objective.modes,
            "weights": case.objective.weights,
        },
        "device": case.device,
        "design": design_json(case, design, nominal),
        "modes": modes_json(&result.spectra[nominal], &result.scenarios[nominal]),
        "scenarios": scenarios,
        "adaptive_damping": case.adaptive_damping,
        "requirement_met": result.requirement_met,
        "requirement": case.requirement.map(|r| json!({
            "scruton": r.scruton,
            "zeta": r.zeta,
            "margin": result.margin,
        })),
        "sweep": {
            "backend": result.sweep.info.backend,
            "adapter": result.sweep.info.adapter,
            "precision": result.sweep.info.precision.name(),
            "points": result.sweep.points,
            "evaluations": result.sweep.evaluations,
            "resolution": result.sweep.resolution,
            "failed": result.sweep.failed,
            "seconds": result.sweep.seconds,
            "shared_by": result.sweep.shared_by,
            "best": result.sweep.best.as_ref().map(|b| json!({
                "objective": result.sweep.best_objective,
                "design": design_json(case, &b.design, nominal),
            })),
        },
        "refine": {
            "iterations": chosen.map_or(0, |c| c.iterations),
            "status": chosen.map_or(json!({"status": "kept-sweep-point"}), |c| json!(c.outcome)),
            "seconds": result.refine.seconds,
            "candidates": candidates,
        },
        "case_file": case_text,
    })
}

//! `run`'s summaries on the terminal: one cable's design and modes, a bridge's schedule, a
//! device list's devices and modes (each from what the pipeline in `mod.rs` optimised).

use super::super::output::{Table, clean, fixed};
use crate::case::{CableCase, Case};
use crate::export::ResultDoc;
use crate::export::{SweepSummary, physical};
use crate::model::ObjectiveKind;
use crate::refine::{CaseResult, DeviceDesign, nominal_scenario};
use std::io::Write;

/// One cable's summary: its design, its modes per scenario against the requirement, its
/// limits and what the stages did.
pub(super) fn write_summary(
    out: &mut dyn Write,
    case: &Case,
    r: &CaseResult,
) -> std::io::Result<()> {
    writeln!(
        out,
        "case {}{}",
        case.file.name,
        case.file
            .description
            .as_ref()
            .map(|t| format!(": {t}"))
            .unwrap_or_default()
    )?;
    let modes: Vec<String> = case
        .file
        .objective
        .modes
        .iter()
        .map(|m| m.to_string())
        .collect();
    match case.file.objective.kind {
        ObjectiveKind::MinMass => writeln!(
            out,
            "objective: min-mass, every one of modes {} at the requirement: mass ratio {:.5}",
            modes.join(", "),
            r.objective
        )?,
        k => writeln!(
            out,
            "objective: {} over modes {}: {:.4} %",
            k.key(),
            modes.join(", "),
            r.objective * 100.0
        )?,
    }
    write_design(out, case, r)?;
    write_scenarios(out, case, r)?;
    match case.file.requirement {
        Some(q) => writeln!(
            out,
            "requirement: {}ζ ≥ {:.4} % in every listed mode and scenario: {} (margin {:+.4} %)",
            q.scruton.map(|s| format!("Sc ≥ {s}, ")).unwrap_or_default(),
            q.zeta * 100.0,
            if r.requirement_met { "met" } else { "NOT met" },
            r.margin.unwrap_or(0.0) * 100.0
        )?,
        None => writeln!(out, "requirement: none given")?,
    }
    if let Some(doc) = crate::export::result::limits_doc(case, r) {
        write_limits(out, &doc)?;
    }
    writeln!(
        out,
        "sweep: {} points × {} scenario(s) on {} ({}) in {:.2} s, {} failed; best grid point {}",
        r.sweep.points,
        r.scenarios.len(),
        r.sweep.info.backend,
        r.sweep
            .info
            .adapter
            .as_deref()
            .unwrap_or(r.sweep.info.precision.name()),
        r.sweep.seconds,
        r.sweep.failed,
        fixed(r.sweep.best_objective, 6)
    )?;
    let summary = SweepSummary {
        points: r.sweep.points,
        evaluations: r.sweep.evaluations,
        failed: r.sweep.failed,
    };
    if let Some(w) = summary.warning() {
        writeln!(out, "warning: {w}")?;
    }
    let chosen = r.refine.chosen.map(|i| &r.refine.candidates[i]);
    writeln!(
        out,
        "refine: {} candidates in {:.2} s; {}",
        r.refine.candidates.len(),
        r.refine.seconds,
        match chosen {
            Some(c) => format!(
                "best after {} iterations ({:?}): {:.6}",
                c.iterations, c.outcome, r.objective
            ),
            None => "no candidate improved on the grid point".into(),
        }
    )?;
    Ok(())
}

/// The design, nondimensional with its physical values.
fn write_design(out: &mut dyn Write, case: &Case, r: &CaseResult) -> std::io::Result<()> {
    let nominal = nominal_scenario(&r.scenarios);
    let d = &r.evaluation.design;
    let p = physical(case, d, nominal);
    let m = |v: Option<f64>, unit: &str| v.map(|x| format!(" ({x:.4} {unit})")).unwrap_or_default();
    writeln!(out, "design:")?;
    writeln!(
        out,
        "  position        {:.5}{}",
        d.position,
        m(p.map(|p| p.position_m), "m from the anchorage")
    )?;
    match &d.device {
        DeviceDesign::Tmd {
            mass_ratio,
            freq_ratio,
            ..
        } => {
            writeln!(
                out,
                "  mass ratio      {:.5}{}",
                mass_ratio,
                m(p.and_then(|p| p.mass_kg), "kg")
            )?;
            writeln!(
                out,
                "  freq ratio      {:.5}{}",
                freq_ratio,
                m(p.and_then(|p| p.stiffness_n_per_m), "N/m spring")
            )?;
            for (i, sc) in r.scenarios.iter().enumerate() {
                if i == 0 || case.file.adaptive_damping {
                    let label = if case.file.adaptive_damping {
                        format!(" at T×{:.3}", sc.factor)
                    } else {
                        String::new()
                    };
                    let c = physical(case, d, i).map(|p| p.damping_n_s_per_m);
                    writeln!(
                        out,
                        "  damping ratio   {:.5}{}{label}",
                        d.damping_ratio(i),
                        m(c, "N·s/m")
                    )?;
                }
            }
        }
        DeviceDesign::Viscous { viscous_coef } => {
            writeln!(
                out,
                "  viscous coef    {:.5}{}",
                viscous_coef,
                m(p.map(|p| p.damping_n_s_per_m), "N·s/m")
            )?;
        }
    }
    Ok(())
}

/// Each scenario's listed modes against the requirement.
fn write_scenarios(out: &mut dyn Write, case: &Case, r: &CaseResult) -> std::io::Result<()> {
    let nominal = nominal_scenario(&r.scenarios);
    let d = &r.evaluation.design;
    let req = case.file.requirement.map(|r| r.zeta);
    for (i, sc) in r.scenarios.iter().enumerate() {
        let model = match crate::export::result::BendingDoc::new(case, sc.factor, d.position) {
            Some(b) => b.describe(),
            None => format!("λ² = {:.4}", sc.lambda2),
        };
        writeln!(
            out,
            "scenario: tension × {:.3} ({model}){}",
            sc.factor,
            if i == nominal { ", nominal" } else { "" }
        )?;
        let mut table = Table::new(["mode", "f (Hz)", "|S|", "zeta %", "required %", "margin %"]);
        for (k, &mode) in case.file.objective.modes.iter().enumerate() {
            let z = r.evaluation.scenarios[i].zeta[k];
            let s = r.evaluation.scenarios[i].roots[k];
            table.push([
                mode.to_string(),
                fixed(crate::export::result::hz(sc, s.abs()), 4),
                format!("{:.5}", s.abs()),
                format!("{:.4}", clean(z, 1.0) * 100.0),
                fixed(req.map(|q| q * 100.0), 4),
                fixed(req.map(|q| (z - q) * 100.0), 4),
            ]);
        }
        table.write(out)?;
    }
    Ok(())
}

/// The stroke and force limits against the design: the largest value of each, and the
/// limit nearest to binding.
fn write_limits(
    out: &mut dyn Write,
    doc: &crate::export::result::LimitsDoc,
) -> std::io::Result<()> {
    let largest = |f: &dyn Fn(&crate::export::result::MotionDoc) -> Option<f64>| {
        doc.motion.iter().filter_map(f).fold(0.0, f64::max)
    };
    let mut parts = Vec::new();
    if let Some(max) = doc.max_stroke_m {
        parts.push(format!(
            "stroke {:.4} m ≤ {} m",
            largest(&|m| Some(m.stroke_m)),
            crate::case::rules::show(max)
        ));
    }
    if let Some(max) = doc.max_force_n {
        parts.push(format!(
            "force {:.1} N ≤ {} N",
            largest(&|m| m.force_n),
            crate::case::rules::show(max)
        ));
    }
    let binding = doc.binding.as_ref().map_or(String::new(), |b| {
        let state = b.state();
        let how = if b.margin < -1.0 {
            format!(
                "{} times the limit",
                crate::case::rules::approx(1.0 - b.margin)
            )
        } else {
            format!("margin {:+.2} %", b.margin * 100.0)
        };
        format!(
            "; {state}: {} in mode {} of scenario {} ({how})",
            b.quantity.name(),
            b.mode,
            b.scenario
        )
    });
    writeln!(
        out,
        "limits at {} m antinode amplitude: {}: {}{binding}",
        crate::case::rules::show(doc.amplitude_m),
        parts.join(", "),
        if doc.met { "met" } else { "NOT met" }
    )
}

pub(super) fn write_bridge_summary(
    out: &mut dyn Write,
    cables: &[CableCase],
    results: &[CaseResult],
    shared: bool,
) -> std::io::Result<()> {
    let case = &cables[0].case;
    writeln!(
        out,
        "case {}{}: {} cables",
        case.file.name,
        case.file
            .description
            .as_ref()
            .map(|t| format!(": {t}"))
            .unwrap_or_default(),
        cables.len()
    )?;
    let mut table = Table::new([
        "cable",
        "L (m)",
        "lambda2",
        "xi",
        "x/L",
        "x (m)",
        "mu",
        "C (N·s/m)",
        "objective",
        "margin %",
        "met",
    ]);
    for (c, r) in cables.iter().zip(results) {
        let nominal = nominal_scenario(&r.scenarios);
        let d = &r.evaluation.design;
        let p = physical(&c.case, d, nominal);
        let objective = match c.case.file.objective.kind {
            ObjectiveKind::MinMass => format!("mu {:.5}", r.objective),
            _ => format!("{:.4} %", 100.0 * r.objective),
        };
        table.push([
            c.id.clone().unwrap_or_default(),
            fixed(c.case.file.cable.physical().map(|p| p.length_m), 1),
            // The cable's own λ² (neglected where it bends: the beam is modelled taut).
            format!(
                "{:.4}",
                c.case.file.cable.lambda2_at(r.scenarios[nominal].factor)
            ),
            r.scenarios[nominal]
                .bending
                .map_or("—".into(), |(xi, ends)| {
                    format!("{xi:.0} {}", &ends.name()[..1])
                }),
            format!("{:.4}", d.position),
            fixed(p.map(|p| p.position_m), 2),
            fixed(d.mass_ratio(), 4),
            fixed(p.map(|p| p.damping_n_s_per_m), 1),
            objective,
            fixed(r.margin.map(|m| 100.0 * m), 4),
            if r.requirement_met { "yes" } else { "NO" }.to_string(),
        ]);
    }
    table.write(out)?;
    let first = &results[0];
    writeln!(
        out,
        "sweep: {} points per cable × {} scenario(s) on {}, {} in {:.2} s",
        first.sweep.points,
        first.scenarios.len(),
        first.sweep.info.backend,
        if shared {
            format!("all {} cables in one sweep", cables.len())
        } else {
            "one sweep per cable (their design grids differ)".into()
        },
        if shared {
            first.sweep.seconds
        } else {
            results.iter().map(|r| r.sweep.seconds).sum()
        }
    )?;
    let refine: f64 = results.iter().map(|r| r.refine.seconds).sum();
    let met = results.iter().filter(|r| r.requirement_met).count();
    writeln!(
        out,
        "refine: {:.2} s in all; {met} of {} cables meet the requirement",
        refine,
        results.len()
    )
}

/// The schedule of a bridge with device lists: one row per cable, its objective, margin and
/// each device's position and main physical value.
pub(super) fn list_schedule_md(docs: &[ResultDoc]) -> String {
    let mut table = Table::new([
        "cable",
        "objective",
        "margin %",
        "met",
        "verified",
        "devices",
    ]);
    for d in docs {
        let devices: Vec<String> = d
            .devices
            .iter()
            .map(|dev| {
                let p = dev.physical.as_ref();
                let get = |k: &str| p.and_then(|p| p.get(k)).copied();
                let main = get("mass_kg")
                    .map(|m| format!("{m:.0} kg"))
                    .or(get("inertance_kg").map(|b| format!("b {b:.0} kg")))
                    .or(get("damping_n_s_per_m").map(|c| format!("{c:.3e} N·s/m")))
                    .or(get("stiffness_n_per_m").map(|k| format!("{k:.3e} N/m")))
                    .unwrap_or_default();
                format!(
                    "{} at {} {main}",
                    dev.kind,
                    get("position_m").map_or_else(
                        || format!("{:.4} L", dev.parameters["position"]),
                        |x| format!("{x:.2} m")
                    )
                )
            })
            .collect();
        let objective = if d.objective.kind == crate::model::ObjectiveKind::MinMass {
            format!("mu {:.5}", d.objective.value)
        } else {
            format!("{:.4} %", 100.0 * d.objective.value)
        };
        table.push([
            d.cable_id.clone().unwrap_or_default(),
            objective,
            fixed(d.margin().map(|m| 100.0 * m), 4),
            if d.requirement_met { "yes" } else { "NO" }.to_string(),
            if d.verified == Some(true) {
                "yes"
            } else {
                "NO"
            }
            .to_string(),
            devices.join("; "),
        ]);
    }
    let mut buf = Vec::new();
    table.write(&mut buf).expect("writes to memory");
    format!(
        "{} cables, each with its own device list optimised\n{}\n",
        docs.len(),
        String::from_utf8(buf).expect("UTF-8")
    )
}

pub(super) fn write_list_summary(out: &mut dyn Write, doc: &ResultDoc) -> std::io::Result<()> {
    writeln!(
        out,
        "case {}{}",
        doc.case,
        doc.description
            .as_ref()
            .map(|t| format!(": {t}"))
            .unwrap_or_default()
    )?;
    let modes: Vec<String> = doc.objective.modes.iter().map(|m| m.to_string()).collect();
    if doc.objective.kind == crate::model::ObjectiveKind::MinMass {
        writeln!(
            out,
            "objective: min-mass, every one of modes {} at the requirement: total TMD mass ratio {:.5}",
            modes.join(", "),
            doc.objective.value
        )?;
    } else {
        writeln!(
            out,
            "objective: {} over modes {}: {:.4} %",
            doc.objective.kind,
            modes.join(", "),
            doc.objective.value * 100.0
        )?;
    }
    writeln!(out, "devices:")?;
    for d in &doc.devices {
        let params: Vec<String> = d
            .parameters
            .iter()
            .map(|(k, v)| format!("{k} {v:.5}{}", if d.free.contains(k) { "*" } else { "" }))
            .collect();
        writeln!(out, "  {} {}: {}", d.index, d.kind, params.join(", "))?;
        if let Some(p) = &d.physical {
            let phys: Vec<String> = p.iter().map(|(k, v)| format!("{k} {v:.4e}")).collect();
            writeln!(out, "      {}", phys.join(", "))?;
        }
    }
    writeln!(out, "  (* chosen by the optimiser)")?;
    for (i, sc) in doc.scenarios.iter().enumerate() {
        writeln!(
            out,
            "scenario {i}: tension × {:.3} ({}){}",
            sc.tension_factor,
            sc.model(),
            if sc.verified { "" } else { ", NOT verified" }
        )?;
        let required = doc.required_zeta();
        let mut table = Table::new(["mode", "f (Hz)", "zeta %", "required %", "margin %"]);
        for t in &sc.target_modes {
            table.push([
                t.number.to_string(),
                fixed(sc.cable_mode(t.number).and_then(|m| m.freq_hz), 4),
                format!("{:.4}", t.zeta * 100.0),
                fixed(required.map(|q| q * 100.0), 4),
                fixed(required.map(|q| (t.zeta - q) * 100.0), 4),
            ]);
        }
        for m in sc.damper_modes() {
            table.push([
                format!("damper (device {})", m.device.unwrap_or(0)),
                fixed(m.freq_hz, 4),
                fixed(m.zeta.map(|z| z * 100.0), 4),
                "—".into(),
                "—".into(),
            ]);
        }
        table.write(out)?;
    }
    writeln!(
        out,
        "verified: {}",
        if doc.verified == Some(true) {
            "yes (argument principle in every scenario)"
        } else {
            "NO: a band's root count did not match"
        }
    )?;
    writeln!(out, "requirement: {}", doc.requirement_text())?;
    if let Some(l) = &doc.limits {
        writeln!(out, "limits: {}", l.every_device_text())?;
    }
    writeln!(
        out,
        "sweep: {} points ({} per axis over {} free parameters) on the {} in {:.2} s, {} failed",
        doc.sweep.points,
        doc.sweep.resolution,
        doc.sweep.axes.as_ref().map_or(0, Vec::len),
        doc.sweep.backend.to_uppercase(),
        doc.sweep.seconds,
        doc.sweep.failed
    )?;
    writeln!(
        out,
        "refine: {} candidates in {:.2} s",
        doc.refine.candidates.len(),
        doc.refine.seconds
    )
}

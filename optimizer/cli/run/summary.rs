//! `run`'s summaries on the terminal: one cable's design and modes, a bridge's schedule, a
//! device list's devices and modes (each from what the pipeline in `mod.rs` optimised).

use super::super::output::{Table, clean, fixed};
use crate::case::CheckedFile;
use crate::export::result::DesignDoc;
use crate::export::{ResultDoc, SweepSummary};
use crate::model::ObjectiveKind;
use crate::refine::Outcome;
use std::io::Write;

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

/// A bridge's schedule, one device or a device list per cable, from each cable's case file
/// and result document: one row per device (a cable's length, λ², bending, objective,
/// margin and checks on its first), then what the stages did.
pub(super) fn write_bridge_summary(
    out: &mut dyn Write,
    cables: &[(&CheckedFile, &ResultDoc)],
) -> std::io::Result<()> {
    let Some(&(file, _)) = cables.first() else {
        return Ok(());
    };
    writeln!(
        out,
        "case {}{}: {} cables",
        file.name,
        file.description
            .as_ref()
            .map(|t| format!(": {t}"))
            .unwrap_or_default(),
        cables.len()
    )?;
    write!(out, "{}", schedule_table(cables))?;
    let docs: Vec<&ResultDoc> = cables.iter().map(|c| c.1).collect();
    let first = &docs[0].sweep;
    let shared = first.shared_by > 1;
    writeln!(
        out,
        "sweep: {} points per cable × {} scenario(s) on {}, {} in {:.2} s",
        first.points,
        docs[0].scenarios.len(),
        first.backend,
        if shared {
            format!("all {} cables in one sweep", cables.len())
        } else if docs.iter().any(|d| d.is_list()) {
            "one sweep per cable (each its own device list)".into()
        } else {
            "one sweep per cable (their design grids differ)".into()
        },
        if shared {
            first.seconds
        } else {
            docs.iter().map(|d| d.sweep.seconds).sum()
        }
    )?;
    let refine: f64 = docs.iter().map(|d| d.refine.seconds).sum();
    let met = docs.iter().filter(|d| d.requirement_met).count();
    writeln!(
        out,
        "refine: {:.2} s in all; {met} of {} cables meet the requirement",
        refine,
        docs.len()
    )
}

/// The schedule's table ([`write_bridge_summary`]): a row per device of each cable.
pub(super) fn schedule_table(cables: &[(&CheckedFile, &ResultDoc)]) -> String {
    let mut table = Table::new([
        "cable",
        "L (m)",
        "lambda2",
        "xi",
        "device",
        "x/L",
        "x (m)",
        "mu",
        "C (N·s/m)",
        "objective",
        "margin %",
        "met",
        "verified",
    ]);
    for (file, doc) in cables {
        let nominal =
            crate::design::nearest_nominal(doc.scenarios.iter().map(|s| s.tension_factor));
        let sc = &doc.scenarios[nominal];
        let objective = match doc.objective.kind {
            ObjectiveKind::MinMass => format!("mu {:.5}", doc.objective.value),
            _ => format!("{:.4} %", 100.0 * doc.objective.value),
        };
        let verified = doc
            .verified
            .unwrap_or_else(|| doc.scenarios.iter().all(|s| s.verified));
        for (i, dev) in doc.devices.iter().enumerate() {
            let phys = |k: &str| dev.physical.as_ref().and_then(|p| p.get(k)).copied();
            let cable = [
                doc.cable_id.clone().unwrap_or_default(),
                fixed(file.cable.physical().map(|p| p.length_m), 1),
                // The cable's own λ² (neglected where it bends: the beam is modelled taut).
                format!("{:.4}", file.cable.lambda2_at(sc.tension_factor)),
                sc.bending.as_ref().map_or("—".into(), |b| {
                    format!("{:.0} {}", b.xi, b.ends.chars().next().unwrap_or('?'))
                }),
            ];
            let checks = [
                objective.clone(),
                fixed(doc.margin().map(|m| 100.0 * m), 4),
                if doc.requirement_met { "yes" } else { "NO" }.to_string(),
                if verified { "yes" } else { "NO" }.to_string(),
            ];
            let [c0, c1, c2, c3] = if i == 0 { cable } else { Default::default() };
            let [k0, k1, k2, k3] = if i == 0 { checks } else { Default::default() };
            table.push([
                c0,
                c1,
                c2,
                c3,
                dev.kind.to_string(),
                fixed(dev.parameters.get("position").copied(), 4),
                fixed(phys("position_m"), 2),
                fixed(
                    dev.parameters
                        .get("mass_ratio")
                        .or(dev.parameters.get("inertance_ratio"))
                        .copied(),
                    4,
                ),
                fixed(phys("damping_n_s_per_m"), 1),
                k0,
                k1,
                k2,
                k3,
            ]);
        }
    }
    let mut buf = Vec::new();
    table.write(&mut buf).expect("writes to memory");
    String::from_utf8(buf).expect("UTF-8")
}

/// One cable's summary, from its result document (one device or a device list): the
/// objective, the design (one device's nondimensional with its physical values, or each
/// device's parameters), each scenario's listed modes against the requirement (and a list's
/// damper modes), the requirement, the limits and what the stages did.
pub(super) fn write_summary(out: &mut dyn Write, doc: &ResultDoc) -> std::io::Result<()> {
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
    match doc.objective.kind {
        ObjectiveKind::MinMass => writeln!(
            out,
            "objective: min-mass, every one of modes {} at the requirement: {}mass ratio {:.5}",
            modes.join(", "),
            if doc.is_list() { "total TMD " } else { "" },
            doc.objective.value
        )?,
        k => writeln!(
            out,
            "objective: {} over modes {}: {:.4} %",
            k.key(),
            modes.join(", "),
            doc.objective.value * 100.0
        )?,
    }
    match &doc.design {
        Some(design) => write_design(out, doc, design)?,
        None => write_devices(out, doc)?,
    }
    write_scenarios(out, doc)?;
    if let Some(verified) = doc.verified {
        writeln!(
            out,
            "verified: {}",
            if verified {
                "yes (argument principle in every scenario)"
            } else {
                "NO: a band's root count did not match"
            }
        )?;
    }
    match &doc.requirement {
        Some(q) => writeln!(
            out,
            "requirement: {}ζ ≥ {:.4} % in every listed mode and scenario: {} (margin {:+.4} %)",
            q.scruton.map(|s| format!("Sc ≥ {s}, ")).unwrap_or_default(),
            q.zeta * 100.0,
            if doc.requirement_met {
                "met"
            } else {
                "NOT met"
            },
            q.margin.unwrap_or(0.0) * 100.0
        )?,
        None => writeln!(out, "requirement: none given")?,
    }
    if let Some(limits) = &doc.limits {
        write_limits(out, limits)?;
    }
    write_stages(out, doc)
}

/// What the sweep and the refinement did.
fn write_stages(out: &mut dyn Write, doc: &ResultDoc) -> std::io::Result<()> {
    let sweep = &doc.sweep;
    let on = match (&sweep.adapter, &sweep.precision, &sweep.axes) {
        (Some(adapter), _, _) => format!("{} ({adapter})", sweep.backend),
        (None, Some(precision), _) => format!("{} ({precision})", sweep.backend),
        (None, None, Some(axes)) => format!(
            "{} ({} per axis over {} free parameters)",
            sweep.backend,
            sweep.resolution,
            axes.len()
        ),
        (None, None, None) => sweep.backend.clone(),
    };
    writeln!(
        out,
        "sweep: {} points × {} scenario(s) on {on} in {:.2} s, {} failed; best grid point {}",
        sweep.points,
        doc.scenarios.len(),
        sweep.seconds,
        sweep.failed,
        fixed(sweep.best.as_ref().and_then(|b| b.objective), 6)
    )?;
    let summary = SweepSummary {
        points: sweep.points,
        evaluations: sweep.evaluations,
        failed: sweep.failed,
    };
    if let Some(w) = summary.warning() {
        writeln!(out, "warning: {w}")?;
    }
    let refine = &doc.refine;
    writeln!(
        out,
        "refine: {} candidates in {:.2} s; {}",
        refine.candidates.len(),
        refine.seconds,
        if refine.status == Outcome::KeptSweepPoint {
            "no candidate improved on the grid point".to_string()
        } else {
            format!(
                "best after {} iterations ({:?}): {:.6}",
                refine.iterations, refine.status, doc.objective.value
            )
        }
    )
}

/// One device's design, nondimensional with its physical values.
fn write_design(out: &mut dyn Write, doc: &ResultDoc, d: &DesignDoc) -> std::io::Result<()> {
    let m = |v: Option<f64>, unit: &str| v.map(|x| format!(" ({x:.4} {unit})")).unwrap_or_default();
    writeln!(out, "design:")?;
    writeln!(
        out,
        "  position        {:.5}{}",
        d.position,
        m(d.position_m, "m from the anchorage")
    )?;
    if let (Some(mass_ratio), Some(freq_ratio)) = (d.mass_ratio, d.freq_ratio) {
        writeln!(
            out,
            "  mass ratio      {:.5}{}",
            mass_ratio,
            m(d.mass_kg, "kg")
        )?;
        writeln!(
            out,
            "  freq ratio      {:.5}{}",
            freq_ratio,
            m(d.stiffness_n_per_m, "N/m spring")
        )?;
        let adaptive = doc.adaptive_damping == Some(true);
        for (i, sc) in doc.scenarios.iter().enumerate() {
            if i == 0 || adaptive {
                let label = if adaptive {
                    format!(" at T×{:.3}", sc.tension_factor)
                } else {
                    String::new()
                };
                writeln!(
                    out,
                    "  damping ratio   {:.5}{}{label}",
                    sc.damping_ratio.unwrap_or(0.0),
                    m(sc.damping_n_s_per_m, "N·s/m")
                )?;
            }
        }
    }
    if let Some(coef) = d.viscous_coef {
        writeln!(
            out,
            "  viscous coef    {:.5}{}",
            coef,
            m(d.damping_n_s_per_m, "N·s/m")
        )?;
    }
    Ok(())
}

/// A device list's devices: each one's parameters (the free ones marked) and physical values.
fn write_devices(out: &mut dyn Write, doc: &ResultDoc) -> std::io::Result<()> {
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
    writeln!(out, "  (* chosen by the optimiser)")
}

/// Each scenario's listed modes against the requirement, and a device list's damper modes.
fn write_scenarios(out: &mut dyn Write, doc: &ResultDoc) -> std::io::Result<()> {
    let nominal = crate::design::nearest_nominal(doc.scenarios.iter().map(|s| s.tension_factor));
    let req = doc.required_zeta();
    for (i, sc) in doc.scenarios.iter().enumerate() {
        writeln!(
            out,
            "scenario: tension × {:.3} ({}){}",
            sc.tension_factor,
            sc.model(),
            if i == nominal { ", nominal" } else { "" }
        )?;
        let mut table = Table::new(["mode", "f (Hz)", "|S|", "zeta %", "required %", "margin %"]);
        for t in &sc.target_modes {
            let mode = sc.mode(t.number);
            table.push([
                t.number.to_string(),
                fixed(mode.and_then(|m| m.freq_hz), 4),
                fixed(mode.and_then(|m| m.freq), 5),
                format!("{:.4}", clean(t.zeta, 1.0) * 100.0),
                fixed(req.map(|q| q * 100.0), 4),
                fixed(req.map(|q| (t.zeta - q) * 100.0), 4),
            ]);
        }
        for m in sc.damper_modes() {
            table.push([
                format!("damper (device {})", m.device.unwrap_or(0)),
                fixed(m.freq_hz, 4),
                fixed(m.freq, 5),
                fixed(m.zeta.map(|z| z * 100.0), 4),
                "—".into(),
                "—".into(),
            ]);
        }
        table.write(out)?;
    }
    Ok(())
}

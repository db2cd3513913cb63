//! The specification as files: `spec.json` (every field, for other tools), `spec.csv` (one row
//! per device) and `spec.md` (a one-page data sheet, or a schedule for a whole bridge).

use super::spec::{ForcedSpec, HalfValueBandwidth, ListSensitivity, Spec, Tolerance};
use crate::amplitude::periodic::Method;
use serde_json::Value;
use std::fmt::Write;

/// `spec.json`: the document of one device, or [`Schedule`] for a whole bridge.
pub fn spec_json(specs: &[Spec]) -> Value {
    match specs {
        [one] => serde_json::to_value(one).expect("a specification serialises"),
        many => schedule_json(
            many.first().map(|s| (s.case.clone(), s.command.clone())),
            many.iter().all(|s| s.requirement_met),
            many,
        ),
    }
}

/// A whole bridge's `spec.json`: every cable's specification (one device's or a device
/// list's), with the case's name and the command line of the first.
pub fn schedule_json<S: serde::Serialize>(
    head: Option<(String, String)>,
    all_requirements_met: bool,
    schedule: &[S],
) -> Value {
    let (case, command) = head.unzip();
    serde_json::to_value(Schedule {
        format: crate::export::RESULT_FORMAT,
        case,
        command,
        cables: schedule.len(),
        all_requirements_met,
        schedule,
    })
    .expect("a specification serialises")
}

/// A whole bridge's `spec.json`: every cable's specification.
#[derive(serde::Serialize)]
struct Schedule<'a, S> {
    /// [`crate::export::RESULT_FORMAT`].
    format: u32,
    /// The case's name.
    case: Option<String>,
    /// The command line.
    command: Option<String>,
    /// How many cables.
    cables: usize,
    /// Whether every cable meets its requirement.
    all_requirements_met: bool,
    /// Each cable's specification.
    schedule: &'a [S],
}

/// Columns of `spec.csv`.
pub const CSV_COLUMNS: [&str; 30] = [
    "case",
    "cable",
    "length_m",
    "mass_per_m",
    "tension_n",
    "diameter_m",
    "lambda2",
    "kind",
    "position_m",
    "position",
    "mass_kg",
    "stiffness_n_per_m",
    "damping_n_s_per_m",
    "frequency_hz",
    "damping_ratio",
    "weakest_mode",
    "weakest_zeta",
    "required_zeta",
    "margin",
    "pass",
    "stroke_m",
    "damper_force_n",
    "spring_force_n",
    "mr_yield_force_n",
    "stiffness_tol_lo_pct",
    "stiffness_tol_hi_pct",
    "forced_peak_ratio",
    "ends",
    "bending_xi",
    "flexural_rigidity_n_m2",
];

fn cell(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v}"))
}

pub(crate) fn csv_text(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The weakest target mode over every scenario: (mode, ζ).
fn weakest(spec: &Spec) -> Option<(usize, f64)> {
    spec.modes
        .iter()
        .filter(|m| m.targeted)
        .filter_map(|m| m.zeta.map(|z| (m.number, z)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// `spec.csv`.
pub fn spec_csv(specs: &[Spec]) -> String {
    let mut out = CSV_COLUMNS.join(",");
    out.push('\n');
    for s in specs {
        let weak = weakest(s);
        let nominal_mr = s.mr.per_scenario.iter().min_by(|a, b| {
            (a.tension_factor - 1.0)
                .abs()
                .total_cmp(&(b.tension_factor - 1.0).abs())
        });
        let bending = s.cable.bending.as_ref();
        let row = [
            csv_text(&s.case),
            csv_text(s.cable.id.as_deref().unwrap_or("")),
            cell(Some(s.cable.length_m)),
            cell(Some(s.cable.mass_per_m)),
            cell(Some(s.cable.tension_n)),
            cell(Some(s.cable.diameter_m)),
            cell(Some(s.cable.lambda2)),
            s.device.kind.to_string(),
            cell(Some(s.device.position_m)),
            cell(Some(s.device.position)),
            cell(s.device.mass_kg),
            cell(s.device.stiffness_n_per_m),
            cell(Some(s.device.damping_n_s_per_m)),
            cell(s.device.frequency_hz),
            cell(s.device.damping_ratio),
            weak.map_or(String::new(), |w| w.0.to_string()),
            cell(weak.map(|w| w.1)),
            cell(s.requirement.as_ref().map(|r| r.zeta)),
            cell(s.margin),
            s.requirement
                .as_ref()
                .map_or(String::new(), |_| s.requirement_met.to_string()),
            cell(Some(s.loads.stroke_m)),
            cell(Some(s.loads.damper_force_n)),
            cell(s.loads.spring_force_n),
            cell(nominal_mr.and_then(|m| m.yield_force_n)),
            cell(
                s.sensitivity
                    .detuning_stiffness_n_per_m
                    .as_ref()
                    .map(|t| t.lo_pct),
            ),
            cell(
                s.sensitivity
                    .detuning_stiffness_n_per_m
                    .as_ref()
                    .map(|t| t.hi_pct),
            ),
            cell(Some(s.forced_response.peak_ratio)),
            bending.map_or(String::new(), |b| b.ends.clone()),
            cell(bending.map(|b| b.xi)),
            cell(bending.and_then(|b| b.flexural_rigidity_n_m2)),
        ];
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

pub use crate::case::rules::sig;

fn pct(x: Option<f64>) -> String {
    x.map_or("—".into(), |z| format!("{:.3}", 100.0 * z))
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("—".into(), |v| sig(v, digits))
}

fn range_line(name: &str, unit: &str, t: &Tolerance) -> String {
    let bound = |at: bool| if at { " (search bound)" } else { "" };
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    format!(
        "- {name}: {} .. {}{unit} ({:+.1} %{} / {:+.1} %{}) around {}{unit}",
        sig(t.lo, 4),
        sig(t.hi, 4),
        t.lo_pct,
        bound(t.lo_at_search_bound),
        t.hi_pct,
        bound(t.hi_at_search_bound),
        sig(t.design, 4)
    )
}

/// `spec.md` of one device: a one-page data sheet, one section after the other.
pub fn data_sheet(s: &Spec, plots: &[String]) -> String {
    let mut md = String::new();
    let w = &mut md;
    let _ = writeln!(w, "# Damper specification: {}", s.case);
    if let Some(d) = &s.description {
        let _ = writeln!(w, "\n{d}");
    }
    let _ = writeln!(w, "\nProduced by `{}`.", s.command);
    cable_section(w, s);
    requirement_section(w, s);
    device_section(w, s);
    performance_section(w, s);
    sensitivity_section(w, s);
    loads_section(w, s);
    mr_element_section(w, s);
    amplitude_section(w, &s.amplitude);
    forced_response_section(w, &s.forced_response, "with the device");
    plots_section(w, plots);
    warnings_section(w, s);
    md
}

/// The cable table and the bare-cable frequencies.
fn cable_section(w: &mut String, s: &Spec) {
    let c = &s.cable;
    let _ = writeln!(
        w,
        "\n## Cable{}\n",
        c.id.as_ref().map_or(String::new(), |id| format!(" {id}"))
    );
    let _ = writeln!(
        w,
        "| Length L | Mass m | Tension T | EA | Inclination | Diameter D | Sag | λ² | ω0 |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|---|---|");
    let _ = writeln!(
        w,
        "| {} m | {} kg/m | {} kN | {} MN | {}° | {} m | {} m | {} | {} rad/s |",
        sig(c.length_m, 4),
        sig(c.mass_per_m, 4),
        sig(c.tension_n / 1e3, 5),
        sig(c.axial_stiffness_n / 1e6, 4),
        sig(c.inclination_deg, 3),
        sig(c.diameter_m, 3),
        sig(c.sag_m, 3),
        sig(c.lambda2, 3),
        sig(c.omega0_rad_s, 4)
    );
    if let Some(b) = &c.bending {
        let _ = writeln!(
            w,
            "\nBending: {}{} (docs/model.md §10).",
            b.describe(),
            b.flexural_rigidity_n_m2.map_or(String::new(), |ei| format!(
                ", EI = {} kN·m²",
                sig(ei / 1e3, 4)
            ))
        );
    }
    let freqs: Vec<String> = c.bare_freq_hz.iter().map(|f| sig(*f, 4)).collect();
    let _ = writeln!(w, "\nBare-cable frequencies: {} Hz.", freqs.join(", "));
}

/// The damping criterion.
fn requirement_section(w: &mut String, s: &Spec) {
    let c = &s.cable;
    let _ = writeln!(w, "\n## Requirement\n");
    match &s.requirement {
        Some(r) => {
            let _ = writeln!(
                w,
                "ζ ≥ {:.3} % in every target mode and tension scenario{} (m/(ρ_air·D²) = {}, ρ_air = {} kg/m³).",
                100.0 * r.zeta,
                r.scruton.map_or(String::new(), |sc| format!(
                    ", from Scruton number Sc ≥ {sc}"
                )),
                sig(c.mass_parameter, 4),
                r.air_density
            );
        }
        None => {
            let _ = writeln!(
                w,
                "None given: the case maximises damping; tolerances below keep 90 % of the design's weakest target mode."
            );
        }
    }
}

/// The device in physical units.
fn device_section(w: &mut String, s: &Spec) {
    let d = &s.device;
    let _ = writeln!(
        w,
        "\n## Device: {}\n",
        if d.kind == crate::model::ClosedKind::Tmd {
            "TMD-MR (tuned mass, spring, MR damper)"
        } else {
            "viscous (MR) damper to the deck"
        }
    );
    let _ = writeln!(w, "| Property | Value |\n|---|---|");
    let _ = writeln!(
        w,
        "| Position | {} m from the lower anchorage along the chord (x/L = {:.4}) |",
        sig(d.position_m, 4),
        d.position
    );
    if let (Some(m), Some(k), Some(f), Some(eta)) = (
        d.mass_kg,
        d.stiffness_n_per_m,
        d.frequency_hz,
        d.damping_ratio,
    ) {
        let _ = writeln!(
            w,
            "| Mass M | {} kg (μ = {}) |",
            sig(m, 4),
            opt(d.mass_ratio, 3)
        );
        let _ = writeln!(w, "| Spring rate K | {} N/m |", sig(k, 5));
        let _ = writeln!(
            w,
            "| Natural frequency | {} Hz (ν = {}) |",
            sig(f, 4),
            opt(d.freq_ratio, 4)
        );
        let _ = writeln!(
            w,
            "| Damping coefficient C | {} N·s/m (η = {}) |",
            sig(d.damping_n_s_per_m, 4),
            sig(eta, 3)
        );
    } else {
        let _ = writeln!(
            w,
            "| Damping coefficient C | {} N·s/m (ξ_v = {}) |",
            sig(d.damping_n_s_per_m, 4),
            opt(d.viscous_coef, 4)
        );
    }
    if s.scenarios.len() > 1 {
        let list: Vec<String> = s
            .scenarios
            .iter()
            .map(|sc| {
                format!(
                    "T × {}: {} N·s/m",
                    sc.tension_factor,
                    sig(sc.damping_n_s_per_m, 4)
                )
            })
            .collect();
        let _ = writeln!(w, "| C per tension scenario | {} |", list.join("; "));
    }
}

/// Every mode in every scenario against the requirement.
fn performance_section(w: &mut String, s: &Spec) {
    let _ = writeln!(w, "\n## Performance\n");
    let _ = writeln!(
        w,
        "f = |S|·ω0/2π, the undamped-equivalent frequency of each complex mode.\n"
    );
    let intrinsic = s.modes.iter().any(|m| m.intrinsic_zeta.is_some());
    if intrinsic {
        let _ = writeln!(
            w,
            "ζ is the total damping, the cable's own (intrinsic, mass-proportional: c̄/(2ω_n) of the bare mode) and the device's; the requirement is checked on the total.\n"
        );
        let _ = writeln!(
            w,
            "| Tension | Mode | f (Hz) | ζ (%) | intrinsic (%) | device (%) | Sc | ζ_req (%) | Margin (pp) | Result |"
        );
        let _ = writeln!(w, "|---|---|---|---|---|---|---|---|---|---|");
    } else {
        let _ = writeln!(
            w,
            "| Tension | Mode | f (Hz) | ζ (%) | Sc | ζ_req (%) | Margin (pp) | Result |"
        );
        let _ = writeln!(w, "|---|---|---|---|---|---|---|---|");
    }
    for m in &s.modes {
        let result = match m.pass {
            Some(true) => "pass",
            Some(false) => "**FAIL**",
            None if m.targeted => "target",
            None => "",
        };
        let split = if intrinsic {
            format!(" {} | {} |", pct(m.intrinsic_zeta), pct(m.device_zeta))
        } else {
            String::new()
        };
        let _ = writeln!(
            w,
            "| × {} | {} | {} | {} |{split} {} | {} | {} | {} |",
            m.tension_factor,
            if m.number == 0 {
                "damper".to_string()
            } else {
                m.number.to_string()
            },
            opt(m.freq_hz, 4),
            pct(m.zeta),
            opt(m.scruton, 3),
            pct(m.required_zeta),
            m.margin
                .map_or("—".into(), |x| format!("{:+.3}", 100.0 * x)),
            result
        );
    }
    let _ = writeln!(
        w,
        "\n{}",
        match (s.requirement.is_some(), s.requirement_met) {
            (true, true) => format!(
                "Every target mode meets the requirement in every scenario (smallest margin {:+.3} pp).",
                100.0 * s.margin.unwrap_or(0.0)
            ),
            (true, false) => format!(
                "**The requirement is not met** ({}).",
                s.margin
                    .map_or("a target mode was not found".into(), |m| format!(
                        "smallest margin {:+.3} pp",
                        100.0 * m
                    ))
            ),
            _ => "No requirement to check.".to_string(),
        }
    );
}

/// The tolerance ranges and half-value bandwidths.
fn sensitivity_section(w: &mut String, s: &Spec) {
    let t = &s.sensitivity;
    let _ = writeln!(
        w,
        "\n## Sensitivity (every target mode ζ ≥ {:.3} % in every scenario)\n",
        100.0 * t.criterion_zeta
    );
    if let Some(k) = &t.detuning_stiffness_n_per_m {
        let _ = writeln!(
            w,
            "{}",
            range_line("Spring rate K (M and C fixed)", "N/m", k)
        );
    }
    if let Some(nu) = &t.detuning_freq_ratio {
        let _ = writeln!(w, "{}", range_line("Frequency ratio ν", "", nu));
    }
    if let Some(cr) = &t.damping_n_s_per_m {
        let _ = writeln!(w, "{}", range_line("Damping coefficient C", "N·s/m", cr));
    }
    if t.detuning_stiffness_n_per_m.is_none() && t.damping_n_s_per_m.is_none() {
        let _ = writeln!(
            w,
            "- The design does not meet the criterion: no tolerance range."
        );
    }
    for h in &t.half_value_bandwidth {
        let _ = writeln!(w, "{}", bandwidth_line(h));
    }
}

fn bandwidth_line(h: &HalfValueBandwidth) -> String {
    format!(
        "- Half-value bandwidth of C, mode {}: peak ζ = {:.3} % at C = {} N·s/m; ζ ≥ half the peak for C in {} .. {} N·s/m (bandwidth {} N·s/m)",
        h.mode,
        100.0 * h.peak_zeta,
        sig(h.peak_damping_n_s_per_m, 4),
        opt(h.lo_n_s_per_m, 4),
        opt(h.hi_n_s_per_m, 4),
        opt(h.bandwidth_n_s_per_m, 4)
    )
}

/// A device list's tolerance ranges and half-value bandwidths, device by device (each with
/// the others at their design).
pub(crate) fn list_sensitivity_section(w: &mut String, t: &ListSensitivity) {
    let _ = writeln!(
        w,
        "## Sensitivity (every listed mode ζ ≥ {:.3} % in every scenario, each device alone off its design)\n",
        100.0 * t.criterion_zeta
    );
    for d in &t.devices {
        let _ = writeln!(w, "Device {} ({}):\n", d.device, d.kind);
        let held = if d.kind == crate::model::DeviceKind::Inerter {
            "b and C fixed"
        } else {
            "M and C fixed"
        };
        for (key, name, unit) in [
            (
                "stiffness_n_per_m",
                format!("Spring rate K ({held})"),
                "N/m",
            ),
            ("freq_ratio", "Frequency ratio ν".to_string(), ""),
            ("stiffness", "Spring k·L/T".to_string(), ""),
            (
                "damping_n_s_per_m",
                "Damping coefficient C".to_string(),
                "N·s/m",
            ),
            ("damping_ratio", "Damping ratio η".to_string(), ""),
            ("viscous_coef", "Viscous coefficient ξ_v".to_string(), ""),
        ] {
            let name = match (key, d.kind) {
                ("stiffness_n_per_m", crate::model::DeviceKind::Spring) => "Spring rate k".into(),
                _ => name,
            };
            if let Some(r) = d.ranges.get(key) {
                let _ = writeln!(w, "{}", range_line(&name, unit, r));
            }
        }
        if d.ranges.is_empty() {
            let _ = writeln!(
                w,
                "- No tolerance range (a free-form network, or the design misses the criterion)."
            );
        }
        for h in &d.half_value_bandwidth {
            let _ = writeln!(w, "{}", bandwidth_line(h));
        }
        let _ = writeln!(w);
    }
}

/// The loads at the design amplitude.
fn loads_section(w: &mut String, s: &Spec) {
    let l = &s.loads;
    let _ = writeln!(
        w,
        "\n## Loads at {} m cable amplitude at the antinode (each mode alone)\n",
        sig(l.design_amplitude_m, 3)
    );
    let _ = writeln!(
        w,
        "Harmonic motion at the damped frequency f_d = Im S·ω0/2π; stroke = relative motion across the damper.\n"
    );
    let _ = writeln!(
        w,
        "| Mode | f_d (Hz) | Amplitude at device (m) | Stroke (m) | Mass amplitude (m) | Damper force (N) | Spring force (N) |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|");
    for m in &l.per_mode {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} | {} |",
            m.number,
            sig(m.freq_hz, 4),
            sig(m.amplitude_at_device_m, 3),
            sig(m.stroke_m, 3),
            opt(m.mass_amplitude_m, 3),
            sig(m.damper_force_n, 4),
            opt(m.spring_force_n, 4)
        );
    }
    if let Some(limits) = &s.limits {
        limits_lines(w, limits);
    }
}

/// The stroke and force limits against every scenario and target mode.
fn limits_lines(w: &mut String, l: &crate::export::result::LimitsDoc) {
    let given: Vec<String> = [
        l.max_stroke_m.map(|x| format!("stroke ≤ {} m", sig(x, 4))),
        l.max_force_n
            .map(|x| format!("damper force ≤ {} N", sig(x, 4))),
    ]
    .into_iter()
    .flatten()
    .collect();
    let _ = writeln!(
        w,
        "\nLimits at the design amplitude ({}): **{}**.",
        given.join(", "),
        if l.met { "met" } else { "NOT met" }
    );
    if let Some(b) = &l.binding {
        let _ = writeln!(
            w,
            "The {} limit in mode {} at tension × {} is {} (margin {} %).",
            b.quantity.name(),
            b.mode,
            l.motion
                .iter()
                .find(|m| m.scenario == b.scenario)
                .map_or(1.0, |m| m.tension_factor),
            match b.state() {
                "exceeded" => "exceeded",
                "active" => "the active one",
                _ => "the nearest",
            },
            sig(b.margin * 100.0, 3)
        );
    }
    let _ = writeln!(w, "\n| Tension × | Mode | Stroke (m) | Damper force (N) |");
    let _ = writeln!(w, "|---|---|---|---|");
    for m in &l.motion {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} |",
            m.tension_factor,
            m.mode,
            sig(m.stroke_m, 4),
            opt(m.force_n, 4)
        );
    }
}

/// The MR element per scenario.
fn mr_element_section(w: &mut String, s: &Spec) {
    let mr = &s.mr;
    let _ = writeln!(
        w,
        "\n## MR element (Bingham model F = C0·v + F_y·sgn v, C0 = {} N·s/m; sized on mode {})\n",
        sig(mr.passive_n_s_per_m, 4),
        mr.reference_mode
    );
    let _ = writeln!(
        w,
        "| Tension | C_eq (N·s/m) | f (Hz) | Stroke X (m) | Yield force F_y (N) | Peak force (N) |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|");
    for m in &mr.per_scenario {
        let _ = writeln!(
            w,
            "| × {} | {} | {} | {} | {} | {} |",
            m.tension_factor,
            sig(m.equivalent_n_s_per_m, 4),
            sig(m.freq_hz, 4),
            sig(m.stroke_m, 3),
            m.yield_force_n.map_or("C0 too large".into(), |f| sig(f, 4)),
            opt(m.peak_force_n, 4)
        );
    }
    if mr.per_scenario.iter().all(|m| m.at_design.is_none()) {
        return;
    }
    let _ = writeln!(
        w,
        "\nThe sizing is the first harmonic's. What the sized element does at the design amplitude, at 1 A, in the cable's damped nonlinear mode (mode {}, docs/model.md §11.4):\n",
        mr.reference_mode
    );
    let _ = writeln!(
        w,
        "| Tension | ζ (%) | Largest stroke (m) | Largest force (N) | Method |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|");
    for m in &mr.per_scenario {
        if let Some(d) = &m.at_design {
            let _ = writeln!(
                w,
                "| × {} | {} | {} | {} | {} |",
                m.tension_factor,
                pct(d.zeta),
                sig(d.stroke_m, 3),
                opt(d.peak_force_n, 4),
                d.method.key()
            );
        }
    }
}

/// Damping against amplitude (docs/model.md §11).
pub(crate) fn amplitude_section(w: &mut String, a: &crate::export::spec::amplitude::AmplitudeSpec) {
    let _ = writeln!(
        w,
        "\n## Damping against cable amplitude ({} element)\n\nElement: {}. Method: {}. Design amplitude {} m at the antinode.\n",
        a.model,
        a.source,
        a.method,
        sig(a.design_amplitude_m, 3)
    );
    let range = |r: &[[f64; 2]]| {
        if r.is_empty() {
            "nowhere on the grid".to_string()
        } else {
            r.iter()
                .map(|[lo, hi]| format!("{}–{} m", sig(*lo, 3), sig(*hi, 3)))
                .collect::<Vec<_>>()
                .join(", ")
        }
    };
    let _ = writeln!(
        w,
        "| Current (A) | Element | Weakest ζ at the design amplitude | Meets the requirement | Locks below | May lock below |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|");
    for c in &a.per_current {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} |",
            c.current_a,
            c.element,
            pct(c.weakest_zeta_at_design),
            if a.required_zeta.is_some() {
                range(&c.meets_requirement_m)
            } else {
                "no requirement".into()
            },
            c.lock_up_m
                .map_or("slides everywhere".into(), |l| format!("{} m", sig(l, 3))),
            c.may_lock_below_m
                .map_or("–".into(), |l| format!("{} m", sig(l, 3)))
        );
    }
    let _ = writeln!(
        w,
        "\nBelow \"locks\" the element sticks and adds no damping (a TMD becomes added mass). Between \"locks\" and \"may lock\" a stuck state is also a solution: a vibration decaying from above keeps sliding, one growing from rest may stay stuck."
    );
    let ends: Vec<String> = a
        .per_current
        .iter()
        .filter_map(|c| {
            c.branch_end_m
                .map(|b| format!("{} A: {} m", c.current_a, sig(b, 3)))
        })
        .collect();
    if !ends.is_empty() {
        let _ = writeln!(
            w,
            "\nThe damped nonlinear mode followed down from the top ends above the lock-up ({}, the highest over modes and scenarios; per curve branch_end_m in spec.json). Below that, down to the lock-up, the study's points are the nearly stuck element's orbits, at a fraction of the damping: a vibration decaying from above does not follow them but keeps sliding at about the damping above (docs/model.md §11.4), so the figures there are low.",
            ends.join("; ")
        );
    }
    let count = |m: Method| {
        a.curves
            .iter()
            .flat_map(|c| &c.points)
            .filter(|p| p.method == m)
            .count()
    };
    let _ = writeln!(
        w,
        "\nPoints of the study: {} by harmonic balance (the damped nonlinear mode), {} locked, {} by the first harmonic (labelled first-harmonic in spec.json, each point's first_harmonic_zeta beside, and decay_zeta, what a free decay through the point reads, where its lag behind the mode can be formed).",
        count(Method::HarmonicBalance),
        count(Method::Locked),
        count(Method::FirstHarmonic)
    );
    let _ = writeln!(
        w,
        "\nAmplitude-adaptive schedule (the current with the best weakest ζ per band):\n"
    );
    let _ = writeln!(w, "| Amplitude (m) | Current (A) | Weakest ζ |");
    let _ = writeln!(w, "|---|---|---|");
    for b in &a.schedule {
        let _ = writeln!(
            w,
            "| {}–{} | {} | {}–{} |",
            sig(b.from_m, 3),
            sig(b.to_m, 3),
            b.current_a,
            pct(Some(b.weakest_zeta[0])),
            pct(Some(b.weakest_zeta[1]))
        );
    }
    if a.required_zeta.is_some() {
        let _ = writeln!(
            w,
            "\nWith the schedule the requirement holds over {}.",
            range(&a.schedule_meets_requirement_m)
        );
    }
}

/// The forced response, `with` the device or devices.
pub(crate) fn forced_response_section(w: &mut String, f: &ForcedSpec, with: &str) {
    let peaks: Vec<String> = f.peaks_hz.iter().map(|p| sig(*p, 4)).collect();
    let with = if peaks.is_empty() {
        format!("{with}, no peak in the band: the largest response is at its edge")
    } else {
        format!("{with} at {} Hz", peaks.join(" and "))
    };
    let _ = writeln!(
        w,
        "\n## Forced response (uniform harmonic load, cable damping c̄ = {})\n\nPeak mid-span response {:.1} % of the bare cable's (bare peak at {} Hz; {with}).",
        f.cable_damping,
        100.0 * f.peak_ratio,
        sig(f.bare_peak_hz, 4),
    );
}

/// Links to the plots.
fn plots_section(w: &mut String, plots: &[String]) {
    if !plots.is_empty() {
        let _ = writeln!(
            w,
            "\nPlots: {}.",
            plots
                .iter()
                .map(|p| format!("[{p}]({p})"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
}

/// What a reviewer should look at.
fn warnings_section(w: &mut String, s: &Spec) {
    if !s.warnings.is_empty() {
        let _ = writeln!(w, "\n## Warnings\n");
        for warning in &s.warnings {
            let _ = writeln!(w, "- {warning}");
        }
    }
}

/// `spec.md` of a whole bridge: the schedule table and each cable's warnings.
pub fn schedule_sheet(specs: &[Spec]) -> String {
    let mut md = String::new();
    let w = &mut md;
    let first = &specs[0];
    let _ = writeln!(w, "# Damper schedule: {}", first.case);
    if let Some(d) = &first.description {
        let _ = writeln!(w, "\n{d}");
    }
    let _ = writeln!(
        w,
        "\nProduced by `{}`. {} cables; details of each in spec.json.",
        first.command,
        specs.len()
    );
    if let Some(r) = &first.requirement {
        let _ = writeln!(
            w,
            "\nRequirement: {}every target mode in every tension scenario.",
            r.scruton
                .map_or(format!("ζ ≥ {:.3} % in ", 100.0 * r.zeta), |sc| format!(
                    "Sc ≥ {sc} in "
                ))
        );
    }
    let tmd = first.device.kind == crate::model::ClosedKind::Tmd;
    let _ = writeln!(w);
    if tmd {
        let _ = writeln!(
            w,
            "| Cable | L (m) | m (kg/m) | T (kN) | λ² | x (m) | M (kg) | K (N/m) | C (N·s/m) | f_TMD (Hz) | weakest ζ (%) | ζ_req (%) | margin (pp) | stroke (m) | F_damper (N) | F_y (N) | K tol. (%) |"
        );
        let _ = writeln!(
            w,
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
        );
    } else {
        let _ = writeln!(
            w,
            "| Cable | L (m) | m (kg/m) | T (kN) | λ² | x (m) | C (N·s/m) | weakest ζ (%) | ζ_req (%) | margin (pp) | stroke (m) | F_damper (N) | F_y (N) |"
        );
        let _ = writeln!(w, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    }
    for s in specs {
        let weak = weakest(s);
        let fy =
            s.mr.per_scenario
                .iter()
                .min_by(|a, b| {
                    (a.tension_factor - 1.0)
                        .abs()
                        .total_cmp(&(b.tension_factor - 1.0).abs())
                })
                .and_then(|m| m.yield_force_n);
        let common = format!(
            "| {} | {} | {} | {} | {} | {} |",
            s.cable.id.as_deref().unwrap_or("—"),
            sig(s.cable.length_m, 4),
            sig(s.cable.mass_per_m, 3),
            sig(s.cable.tension_n / 1e3, 4),
            sig(s.cable.lambda2, 3),
            sig(s.device.position_m, 3)
        );
        let margin = s.margin.map_or("—".into(), |m| {
            format!(
                "{:+.3}{}",
                100.0 * m,
                if m < 0.0 { " **FAIL**" } else { "" }
            )
        });
        let perf = format!(
            " {} | {} | {} | {} | {} | {} |",
            pct(weak.map(|w| w.1)),
            pct(s.requirement.as_ref().map(|r| r.zeta)),
            margin,
            sig(s.loads.stroke_m, 3),
            sig(s.loads.damper_force_n, 4),
            opt(fy, 4)
        );
        if tmd {
            let tol = s
                .sensitivity
                .detuning_stiffness_n_per_m
                .as_ref()
                .map_or("—".into(), |t| {
                    format!("{:+.0}/{:+.0}", t.lo_pct, t.hi_pct)
                });
            let _ = writeln!(
                w,
                "{common} {} | {} | {} | {} |{perf} {tol} |",
                opt(s.device.mass_kg, 4),
                opt(s.device.stiffness_n_per_m, 5),
                sig(s.device.damping_n_s_per_m, 4),
                opt(s.device.frequency_hz, 4),
            );
        } else {
            let _ = writeln!(w, "{common} {} |{perf}", sig(s.device.damping_n_s_per_m, 4));
        }
    }
    let met = specs.iter().filter(|s| s.requirement_met).count();
    let _ = writeln!(w, "\n{met} of {} cables meet the requirement.", specs.len());
    let warned: Vec<&Spec> = specs.iter().filter(|s| !s.warnings.is_empty()).collect();
    if !warned.is_empty() {
        let _ = writeln!(w, "\n## Warnings\n");
        for s in warned {
            for warning in &s.warnings {
                let _ = writeln!(w, "- {}: {warning}", s.cable.id.as_deref().unwrap_or("—"));
            }
        }
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(10648.2, 5), "10648");
        assert_eq!(sig(0.0123456, 3), "0.0123");
        assert_eq!(sig(212.18, 4), "212.2");
        assert_eq!(sig(f64::NAN, 3), "—");
    }
}

//! `cabledamp modes`: the labelled, verified complex modes of one configuration.

use super::Given;
use super::args::{BendingArgs, ConfigArgs, ConfigDevice, ModesArgs};
use super::error::CliError;
use super::output::{Table, clean, fixed, write_json};
use crate::case::rules;
use crate::case::system::{SystemCase, load_system as load_system_file};
use crate::model::{CableModel, Device, System};
use crate::roots::{Label, Spectrum, solve_modes};
use serde_json::json;
use std::io::Write;
use std::process::ExitCode;

/// The system the flags describe; flags the device does not have are refused.
pub fn system_from_args(a: &ConfigArgs, given: &Given) -> Result<System<f64>, CliError> {
    let tmd_flags = ["mass_ratio", "freq_ratio", "damping_ratio"];
    match a.device {
        ConfigDevice::None => {
            given.refuse(&tmd_flags, "a bare cable (--device none) has no TMD")?;
            given.refuse(
                &["viscous_coef", "spring_stiffness"],
                "a bare cable (--device none) has no dashpot or spring",
            )?;
        }
        ConfigDevice::Tmd => given.refuse(
            &["viscous_coef", "spring_stiffness"],
            "a TMD has no grounded dashpot or spring (its damping is --damping-ratio)",
        )?,
        ConfigDevice::Viscous => {
            given.refuse(&tmd_flags, "a viscous damper is not a TMD")?;
            given.refuse(
                &["spring_stiffness"],
                "a viscous damper has no spring (use --device spring)",
            )?;
        }
        ConfigDevice::Spring => given.refuse(&tmd_flags, "a spring-dashpot is not a TMD")?,
    }
    let device = match a.device {
        ConfigDevice::None => Device::None,
        ConfigDevice::Tmd => Device::Tmd {
            mass_ratio: a.mass_ratio,
            freq_ratio: a.freq_ratio,
            damping_ratio: a.damping_ratio,
        },
        ConfigDevice::Viscous => Device::Viscous {
            coef: a.viscous_coef.ok_or_else(|| {
                CliError::Input("--viscous-coef <XI> is required with --device viscous".into())
            })?,
        },
        ConfigDevice::Spring => Device::SpringDashpot {
            stiffness: a.spring_stiffness,
            coef: a.viscous_coef.unwrap_or(0.0),
        },
    };
    Ok(System::new(
        cable_model(a.lambda2, &a.bending)?,
        device,
        a.position,
    ))
}

/// The cable model of --lambda2 and the bending flags (bending on the taut cable only).
pub fn cable_model(lambda2: f64, bending: &BendingArgs) -> Result<CableModel<f64>, CliError> {
    CableModel::with_bending(lambda2, bending.bending()).ok_or_else(|| {
        CliError::Input(format!(
            "--bending-xi: {}",
            rules::lambda2_with_bending(lambda2, false).unwrap_err()
        ))
    })
}

/// The bending of a model as JSON (null for a string).
pub fn bending_json(model: &CableModel<f64>) -> serde_json::Value {
    model.bending().map_or(
        serde_json::Value::Null,
        |(xi, ends)| json!({ "xi": xi, "ends": ends.name() }),
    )
}

fn label_name(label: Label) -> &'static str {
    match label {
        Label::Damper => "damper",
        Label::Cable => "cable",
    }
}

/// One JSON document for a spectrum (the contract of `modes --json`).
pub fn spectrum_json(system: &System<f64>, spectrum: &Spectrum) -> serde_json::Value {
    let modes = modes_json(spectrum);
    json!({
        "modes": modes,
        "verified": spectrum.verified,
        "rule": "amplitude-ratio",
        "lambda2": lambda2_json(system.model.lambda2()),
        "bending": bending_json(&system.model),
        "position": system.position,
        "search_re_min": spectrum.re_lo,
        "warnings": spectrum_warnings(spectrum),
    })
}

/// What the reader of a spectrum should know: the roots not verified by the argument
/// principle (the table says "verified: NO").
fn spectrum_warnings(spectrum: &Spectrum) -> Vec<String> {
    if spectrum.verified {
        Vec::new()
    } else {
        vec![
            "the roots were not verified: the argument principle's count over the bands disagrees with the roots found, so a mode may be missing".to_string(),
        ]
    }
}

/// λ² as JSON: a number, or the string "inf".
pub fn lambda2_json(lambda2: f64) -> serde_json::Value {
    if lambda2.is_finite() {
        json!(lambda2)
    } else {
        json!("inf")
    }
}

/// The cable of a model, in words.
fn describe_cable(model: &CableModel<f64>) -> String {
    match *model {
        CableModel::Taut => "taut cable (λ² = 0)".to_string(),
        CableModel::Sag { lambda2 } if lambda2.is_finite() => {
            format!("sagging cable (λ² = {lambda2})")
        }
        CableModel::Sag { .. } => "inextensible sagging cable (λ² = ∞)".to_string(),
        CableModel::Beam { xi, ends } => {
            format!(
                "taut cable with bending stiffness (ξ = {xi}, {} ends)",
                ends.name()
            )
        }
    }
}

pub fn describe(system: &System<f64>) -> String {
    let cable = describe_cable(&system.model);
    let device = match system.device {
        Device::None => "no device".to_string(),
        Device::Tmd {
            mass_ratio,
            freq_ratio,
            damping_ratio,
        } => format!(
            "TMD at r1 = {} (μ = {mass_ratio}, ν = {freq_ratio}, η = {damping_ratio})",
            system.position
        ),
        Device::Viscous { coef } => {
            format!("viscous damper at r1 = {} (ξ_v = {coef})", system.position)
        }
        Device::SpringDashpot { stiffness, coef } => {
            format!(
                "spring + dashpot at r1 = {} (k̄ = {stiffness}, ξ_v = {coef})",
                system.position
            )
        }
        Device::SupportedViscous { coef, support } => {
            format!(
                "viscous damper on a support at r1 = {} (ξ_v = {coef}, k̄_s = {support})",
                system.position
            )
        }
    };
    format!("{cable}, {device}")
}

fn write_table(
    out: &mut dyn Write,
    system: &System<f64>,
    spectrum: &Spectrum,
) -> std::io::Result<()> {
    writeln!(out, "{}", describe(system))?;
    write_modes_table(out, spectrum, false)
}

/// The modes as a table; `devices` names the device of each damper mode.
fn write_modes_table(
    out: &mut dyn Write,
    spectrum: &Spectrum,
    devices: bool,
) -> std::io::Result<()> {
    let mut table = Table::new([
        "mode", "label", "Re S", "Im S", "zeta %", "|S|", "|beta|", "status",
    ])
    .left_aligned(2);
    for m in &spectrum.modes {
        let scale = m.freq().unwrap_or(1.0);
        let label = match (m.label, m.device) {
            (Label::Damper, Some(d)) if devices => format!("damper (device {d})"),
            (l, _) => label_name(l).to_string(),
        };
        table.push([
            m.number.to_string(),
            label,
            fixed(m.s.map(|s| clean(s.re, scale)), 6),
            fixed(m.s.map(|s| s.im), 6),
            fixed(m.zeta().map(|z| clean(z, 1.0) * 100.0), 4),
            fixed(m.freq(), 6),
            fixed(m.amplitude_ratio, 4),
            m.status.name().to_string(),
        ]);
    }
    table.write(out)?;
    writeln!(
        out,
        "verified: {} (argument principle over {} bands, Re S > {:.2}); labels by the amplitude-ratio rule",
        if spectrum.verified { "yes" } else { "NO" },
        spectrum.bands.len(),
        spectrum.re_lo
    )
}

/// The configuration flags `--system` replaces.
pub const CONFIG_FLAGS: [&str; 10] = [
    "lambda2",
    "position",
    "device",
    "mass_ratio",
    "freq_ratio",
    "damping_ratio",
    "viscous_coef",
    "spring_stiffness",
    "bending_xi",
    "ends",
];

/// The configuration of `--system FILE`, the configuration flags refused beside it.
pub fn load_system(path: &std::path::Path, given: &Given) -> Result<SystemCase, CliError> {
    given.refuse(
        &CONFIG_FLAGS,
        "--system gives the configuration (its [cable] and [[devices]])",
    )?;
    load_system_file(path).map_err(|e| CliError::Input(e.to_string()))
}

/// The cable and devices of a configuration, in words.
pub fn describe_layout(sys: &SystemCase) -> String {
    let l = &sys.layout;
    let cable = describe_cable(&l.model());
    let intrinsic = if sys.intrinsic_damping_ratio > 0.0 {
        format!(
            ", intrinsic damping ζ1 = {} (c̄ = {:.5})",
            sys.intrinsic_damping_ratio, l.intrinsic
        )
    } else {
        String::new()
    };
    let mut out = format!("{}: {cable}{intrinsic}", sys.name);
    for (i, d) in sys.devices.iter().enumerate() {
        out.push_str(&format!(
            "\n  device {i}: {} at r = {} = {}",
            d.kind,
            d.position,
            d.network.describe()
        ));
    }
    out
}

fn layout_json(sys: &SystemCase) -> serde_json::Value {
    json!(
        sys.devices
            .iter()
            .enumerate()
            .map(|(i, d)| json!({
                "index": i,
                "kind": d.kind,
                "position": d.position,
                "network": d.network.describe(),
                "mass_carrying": d.network.carries_mass(),
            }))
            .collect::<Vec<_>>()
    )
}

fn modes_json(spectrum: &Spectrum) -> Vec<serde_json::Value> {
    spectrum
        .modes
        .iter()
        .map(|m| {
            let scale = m.freq().unwrap_or(1.0);
            json!({
                "label": label_name(m.label),
                "number": m.number,
                "device": m.device,
                "s_re": m.s.map(|s| clean(s.re, scale)),
                "s_im": m.s.map(|s| s.im),
                "zeta": m.zeta().map(|z| clean(z, 1.0)),
                "freq": m.freq(),
                "amplitude_ratio": m.amplitude_ratio,
                "status": m.status.name(),
            })
        })
        .collect()
}

fn run_system(
    a: &ModesArgs,
    path: &std::path::Path,
    given: &Given,
    out: &mut dyn Write,
) -> Result<ExitCode, CliError> {
    let sys = load_system(path, given)?;
    let spectrum = solve_modes(&sys.layout, a.modes);
    // Each device's motion in each cable mode, per unit antinode amplitude.
    let motions: Vec<(usize, Vec<crate::model::forced::DeviceMotion>)> = spectrum
        .modes
        .iter()
        .filter(|m| m.label == Label::Cable)
        .filter_map(|m| {
            m.s.map(|s| {
                (
                    m.number,
                    crate::model::forced::layout_motions(&sys.layout, s),
                )
            })
        })
        .collect();
    if a.json {
        let mut modes = modes_json(&spectrum);
        for (doc, m) in modes.iter_mut().zip(&spectrum.modes) {
            if let Some((_, ms)) = motions
                .iter()
                .find(|(n, _)| m.label == Label::Cable && *n == m.number)
            {
                doc["device_motion"] = json!(
                    ms.iter()
                        .map(|d| json!({
                            "device": d.index,
                            "participation": d.participation,
                            "stroke": d.stroke,
                            "force": d.force,
                        }))
                        .collect::<Vec<_>>()
                );
            }
        }
        let doc = json!({
            "modes": modes,
            "verified": spectrum.verified,
            "rule": "amplitude-ratio",
            "lambda2": lambda2_json(sys.layout.lambda2),
            "bending": bending_json(&sys.layout.model()),
            "intrinsic_damping_ratio": sys.intrinsic_damping_ratio,
            "devices": layout_json(&sys),
            "search_re_min": spectrum.re_lo,
            "warnings": spectrum_warnings(&spectrum),
        });
        write_json(out, &doc)?;
        return Ok(ExitCode::SUCCESS);
    }
    writeln!(out, "{}", describe_layout(&sys))?;
    write_modes_table(out, &spectrum, true)?;
    writeln!(
        out,
        "device motion per unit antinode amplitude (|v| at the device, stroke, force in T/L):"
    )?;
    let mut table = Table::new(["mode", "device", "|v|", "stroke", "force"]);
    for (n, ms) in &motions {
        for d in ms {
            table.push([
                n.to_string(),
                d.index.to_string(),
                format!("{:.5}", d.participation),
                format!("{:.5}", d.stroke),
                format!("{:.5}", d.force),
            ]);
        }
    }
    table.write(out)?;
    Ok(ExitCode::SUCCESS)
}

/// Runs `modes`.
pub fn run(a: &ModesArgs, given: &Given, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    if let Some(path) = &a.system {
        return run_system(a, path, given, out);
    }
    let system = system_from_args(&a.config, given)?;
    let spectrum = solve_modes(&system, a.modes);
    if a.json {
        write_json(out, &spectrum_json(&system, &spectrum))?;
    } else {
        write_table(out, &system, &spectrum)?;
    }
    Ok(ExitCode::SUCCESS)
}

//! `cabledamp modes`: the labelled, verified complex modes of one configuration.

use super::Given;
use super::args::{BendingArgs, ConfigArgs, ModesArgs};
use super::error::CliError;
use super::output::{Table, clean, fixed, write_json};
use crate::case::rules;
use crate::case::system::{SystemCase, load_system as load_system_file, system_of};
use crate::model::{CableModel, Closed, Device, DeviceKind};
use crate::roots::{Label, Spectrum, solve_modes};
use serde::Serialize;
use std::io::Write;
use std::process::ExitCode;

/// The system the flags describe; flags the device does not have are refused.
pub fn system_from_args(a: &ConfigArgs, given: &Given) -> Result<Closed<f64>, CliError> {
    let tmd_flags = ["mass_ratio", "freq_ratio", "damping_ratio"];
    let device = match a.device.0 {
        None => {
            given.refuse(&tmd_flags, "a bare cable (--device none) has no TMD")?;
            given.refuse(
                &["viscous_coef", "spring_stiffness"],
                "a bare cable (--device none) has no dashpot or spring",
            )?;
            Device::None
        }
        Some(DeviceKind::Tmd) => {
            given.refuse(
                &["viscous_coef", "spring_stiffness"],
                "a TMD has no grounded dashpot or spring (its damping is --damping-ratio)",
            )?;
            Device::Tmd {
                mass_ratio: a.mass_ratio,
                freq_ratio: a.freq_ratio,
                damping_ratio: a.damping_ratio,
            }
        }
        Some(DeviceKind::Viscous) => {
            given.refuse(&tmd_flags, "a viscous damper is not a TMD")?;
            given.refuse(
                &["spring_stiffness"],
                "a viscous damper has no spring (use --device spring)",
            )?;
            Device::Viscous {
                coef: a.viscous_coef.ok_or_else(|| {
                    CliError::Input("--viscous-coef <XI> is required with --device viscous".into())
                })?,
            }
        }
        Some(DeviceKind::Spring) => {
            given.refuse(&tmd_flags, "a spring-dashpot is not a TMD")?;
            Device::SpringDashpot {
                stiffness: a.spring_stiffness,
                coef: a.viscous_coef.unwrap_or(0.0),
            }
        }
        Some(other) => {
            return Err(CliError::Input(format!(
                "--device {other}: give a {other} in a --system file"
            )));
        }
    };
    Ok(Closed::new(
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

/// A model's bending (None for a string): ξ and the ends.
#[derive(Clone, Debug, Serialize)]
pub struct BendingReport {
    /// ξ = L√(T/EI).
    pub xi: f64,
    /// `clamped` or `hinged`.
    pub ends: &'static str,
}

/// The bending of a model (None for a string).
pub fn bending_of(model: &CableModel<f64>) -> Option<BendingReport> {
    model.bending().map(|(xi, ends)| BendingReport {
        xi,
        ends: ends.name(),
    })
}

fn label_name(label: Label) -> &'static str {
    match label {
        Label::Damper => "damper",
        Label::Cable => "cable",
    }
}

/// `modes --json` of one device (the contract of the document).
#[derive(Serialize)]
pub struct SpectrumReport {
    modes: Vec<ModeReport>,
    verified: bool,
    rule: &'static str,
    lambda2: Lambda2,
    bending: Option<BendingReport>,
    position: f64,
    search_re_min: f64,
    warnings: Vec<String>,
}

/// `modes --system --json`: a fixed configuration of devices.
#[derive(Serialize)]
struct SystemReport {
    modes: Vec<ModeReport>,
    verified: bool,
    rule: &'static str,
    lambda2: Lambda2,
    bending: Option<BendingReport>,
    intrinsic_damping_ratio: f64,
    devices: Vec<DeviceReport>,
    search_re_min: f64,
    warnings: Vec<String>,
}

/// One device of a fixed configuration.
#[derive(Serialize)]
struct DeviceReport {
    index: usize,
    kind: &'static str,
    position: f64,
    network: String,
    mass_carrying: bool,
}

/// One mode of a spectrum.
#[derive(Serialize)]
struct ModeReport {
    label: &'static str,
    number: usize,
    device: Option<usize>,
    s_re: Option<f64>,
    s_im: Option<f64>,
    zeta: Option<f64>,
    freq: Option<f64>,
    amplitude_ratio: Option<f64>,
    status: &'static str,
    /// Each device's motion in a cable mode of a configuration, per unit antinode amplitude.
    #[serde(skip_serializing_if = "Option::is_none")]
    device_motion: Option<Vec<MotionReport>>,
}

/// A device's motion in one mode.
#[derive(Serialize)]
struct MotionReport {
    device: usize,
    participation: f64,
    stroke: f64,
    force: f64,
}

/// λ²: a number, or `"inf"` for an inextensible cable.
#[derive(Clone, Copy, Debug, Serialize)]
#[serde(untagged)]
pub enum Lambda2 {
    /// Finite.
    Finite(f64),
    /// `"inf"`.
    Infinite(&'static str),
}

impl Lambda2 {
    /// λ² as a report gives it.
    pub fn of(lambda2: f64) -> Self {
        if lambda2.is_finite() {
            Lambda2::Finite(lambda2)
        } else {
            Lambda2::Infinite("inf")
        }
    }
}

/// The report of one device's spectrum.
pub fn spectrum_report(system: &Closed<f64>, spectrum: &Spectrum) -> SpectrumReport {
    SpectrumReport {
        modes: mode_reports(spectrum),
        verified: spectrum.verified,
        rule: "amplitude-ratio",
        lambda2: Lambda2::of(system.model.lambda2()),
        bending: bending_of(&system.model),
        position: system.position,
        search_re_min: spectrum.re_lo,
        warnings: spectrum_warnings(spectrum),
    }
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

pub fn describe(system: &Closed<f64>) -> String {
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
    system: &Closed<f64>,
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
    let file = path.display().to_string();
    let text = crate::case::read_input(path)
        .map_err(|e| CliError::Input(format!("{file}: cannot be read: {e}")))?;
    if super::spec::is_case_file(path, &text) {
        return load_system_file(path).map_err(|e| CliError::Input(e.to_string()));
    }
    system_of_result(&text, &file)
}

/// The nominal configuration a result's design describes: a device list's devices at their
/// recorded parameters, or a one-device result's device as a one-entry list (its case file
/// with the design's values fixed).
fn system_of_result(text: &str, file: &str) -> Result<SystemCase, CliError> {
    let one_cable = |n: usize| {
        (n == 1).then_some(()).ok_or_else(|| {
            CliError::Input(format!(
                "{file}: a whole-bridge result of {n} cables: --system takes one cable's result"
            ))
        })
    };
    let mut cables = super::spec::result_cables(text, file)?;
    one_cable(cables.len())?;
    let e = match cables.remove(0) {
        super::spec::Cable::List(e) => {
            let c = &e.case;
            return system_of(
                c.name.clone(),
                (&c.cable, c.intrinsic_damping_ratio, c.bending.as_ref()),
                &c.devices,
                &e.result.evaluation.values,
                file,
            )
            .map_err(|e| CliError::Input(e.to_string()));
        }
        super::spec::Cable::One(e) => e,
    };
    let label = file;
    let nominal = crate::design::nominal_scenario(&crate::design::scenarios(&e.case));
    // The case file's one device with the design's values (its η at the nominal tension).
    let checked =
        crate::case::read(&e.case_text, label, true).map_err(|e| CliError::Input(e.to_string()))?;
    let values: Vec<f64> = checked.devices[0]
        .params
        .iter()
        .map(|&(name, _)| {
            e.design
                .var(name, Some(nominal))
                .expect("a one-device design has its case's variables")
        })
        .collect();
    system_of(
        checked.name,
        (
            &checked.cable,
            checked.intrinsic_damping_ratio,
            checked.bending.as_ref(),
        ),
        &checked.devices,
        &[values],
        label,
    )
    .map_err(|e| CliError::Input(e.to_string()))
}

/// The cable and devices of a configuration, in words.
pub fn describe_list(sys: &SystemCase) -> String {
    let l = &sys.system;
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

fn device_reports(sys: &SystemCase) -> Vec<DeviceReport> {
    sys.devices
        .iter()
        .enumerate()
        .map(|(i, d)| DeviceReport {
            index: i,
            kind: d.kind.key(),
            position: d.position,
            network: d.network.describe(),
            mass_carrying: d.network.carries_mass(),
        })
        .collect()
}

fn mode_reports(spectrum: &Spectrum) -> Vec<ModeReport> {
    spectrum
        .modes
        .iter()
        .map(|m| {
            let scale = m.freq().unwrap_or(1.0);
            ModeReport {
                label: label_name(m.label),
                number: m.number,
                device: m.device,
                s_re: m.s.map(|s| clean(s.re, scale)),
                s_im: m.s.map(|s| s.im),
                zeta: m.zeta().map(|z| clean(z, 1.0)),
                freq: m.freq(),
                amplitude_ratio: m.amplitude_ratio,
                status: m.status.name(),
                device_motion: None,
            }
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
    let spectrum = solve_modes(&sys.system, a.modes);
    // Each device's motion in each cable mode, per unit antinode amplitude.
    let motions: Vec<(usize, Vec<crate::model::forced::DeviceMotion>)> = spectrum
        .modes
        .iter()
        .filter(|m| m.label == Label::Cable)
        .filter_map(|m| {
            m.s.map(|s| {
                (
                    m.number,
                    crate::model::forced::device_motions(&sys.system, s),
                )
            })
        })
        .collect();
    if a.json {
        let mut modes = mode_reports(&spectrum);
        for (doc, m) in modes.iter_mut().zip(&spectrum.modes) {
            if let Some((_, ms)) = motions
                .iter()
                .find(|(n, _)| m.label == Label::Cable && *n == m.number)
            {
                doc.device_motion = Some(
                    ms.iter()
                        .map(|d| MotionReport {
                            device: d.index,
                            participation: d.participation,
                            stroke: d.stroke,
                            force: d.force,
                        })
                        .collect(),
                );
            }
        }
        let doc = serde_json::to_value(SystemReport {
            modes,
            verified: spectrum.verified,
            rule: "amplitude-ratio",
            lambda2: Lambda2::of(sys.system.lambda2),
            bending: bending_of(&sys.system.model()),
            intrinsic_damping_ratio: sys.intrinsic_damping_ratio,
            devices: device_reports(&sys),
            search_re_min: spectrum.re_lo,
            warnings: spectrum_warnings(&spectrum),
        })
        .expect("a report serialises");
        write_json(out, &doc)?;
        return Ok(ExitCode::SUCCESS);
    }
    writeln!(out, "{}", describe_list(&sys))?;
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
        write_json(out, &spectrum_report(&system, &spectrum))?;
    } else {
        write_table(out, &system, &spectrum)?;
    }
    Ok(ExitCode::SUCCESS)
}

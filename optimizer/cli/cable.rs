//! `cabledamp cable`: physical cable data to the nondimensional parameters.

use super::args::CableArgs;
use super::error::CliError;
use super::output::{Table, write_json};
use crate::case::rules;
use crate::model::limits;
use crate::model::{CableModel, CableProperties, Ends, Symmetry, bare_modes, main_krenk_zeta};
use serde::Serialize;
use std::io::Write;
use std::process::ExitCode;

/// The cable the flags describe.
pub fn cable_from_args(a: &CableArgs) -> CableProperties {
    let cos = a.inclination_deg.to_radians().cos();
    let tension_n = match (a.tension_n, a.horizontal_tension_n) {
        (Some(t), _) => t,
        (None, Some(h)) => h / cos,
        (None, None) => unreachable!("clap requires one of the tensions"),
    };
    let axial_stiffness_n = match (a.axial_stiffness_n, a.youngs_modulus_pa, a.area_m2) {
        (Some(ea), _, _) => ea,
        (None, Some(e), Some(area)) => e * area,
        _ => unreachable!("clap requires EA or E with A"),
    };
    CableProperties {
        length_m: a.length_m,
        mass_per_m: a.mass_per_m,
        tension_n,
        axial_stiffness_n,
        inclination_deg: a.inclination_deg,
        diameter_m: a.diameter_m,
    }
}

/// ξ and the ends the flags give, checked.
fn bending_of(a: &CableArgs, cable: &CableProperties) -> Result<Option<(f64, Ends)>, CliError> {
    let xi = match (a.flexural_rigidity_n_m2, a.bending_xi) {
        (Some(ei), _) => Some(
            rules::xi_from_rigidity(cable.length_m, cable.tension_n, ei)
                .map_err(|e| CliError::Input(format!("--flexural-rigidity-n-m2: {e}")))?,
        ),
        (None, xi) => xi,
    };
    match (xi, a.ends) {
        (Some(xi), Some(ends)) => Ok(Some((xi, ends))),
        (None, Some(_)) => Err(CliError::Input(
            "--ends needs --flexural-rigidity-n-m2 or --bending-xi".into(),
        )),
        _ => Ok(None),
    }
}

/// What `cable` reports (`--json` prints it as it is).
#[derive(Serialize)]
struct CableReport {
    omega0_rad_s: f64,
    lambda2: f64,
    sag_m: f64,
    freq_hz: Vec<f64>,
    required_damping_ratio: f64,
    scruton: f64,
    air_density: f64,
    mass_parameter: f64,
    tension_n: f64,
    effective_length_m: f64,
    bending: Option<BendingReport>,
    position: Option<f64>,
    modes: Vec<ModeReport>,
}

/// The bending stiffness the flags give, and how the model takes it.
#[derive(Serialize)]
struct BendingReport {
    xi: f64,
    ends: &'static str,
    flexural_rigidity_n_m2: f64,
    /// ξ·a/L at the position, a the distance from the nearer anchorage.
    xi_a: Option<f64>,
    model: Option<String>,
}

/// One bare mode.
#[derive(Serialize)]
struct ModeReport {
    number: usize,
    freq_hz: f64,
    freq_ratio: f64,
    symmetric: bool,
    main_krenk_zeta: Option<f64>,
}

/// Runs `cable`: the report of the flags' cable, as JSON or as text.
pub fn run(a: &CableArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let cable = cable_from_args(a);
    let report = report(a, &cable)?;
    if a.json {
        write_json(out, &report)?;
    } else {
        write_text(out, a, &cable, &report)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The cable's nondimensional parameters, bare modes and requirement, checked.
fn report(a: &CableArgs, cable: &CableProperties) -> Result<CableReport, CliError> {
    rules::sag_ratio(cable.sag_m(), cable.length_m).map_err(CliError::Input)?;
    rules::lambda2(cable.lambda2(), false).map_err(|e| {
        CliError::Input(format!("the data give λ² = {e}; check EA and the tension"))
    })?;
    let required = cable.required_damping_ratio(a.scruton, a.air_density);
    if required >= 1.0 {
        return Err(CliError::Input(format!(
            "--scruton {}: needs ζ = {} on this cable, and no damper gives 1 or more",
            rules::show(a.scruton),
            rules::show(required)
        )));
    }
    let omega0 = cable.omega0_rad_s();
    let lambda2 = cable.lambda2();
    let bending = bending_of(a, cable)?;
    let position =
        match (a.position, a.position_m) {
            (Some(r1), _) => Some(r1),
            (None, Some(x)) => Some(rules::position(x / cable.length_m).map_err(|e| {
                CliError::Input(format!("--position-m {}: x/L = {e}", rules::show(x)))
            })?),
            (None, None) => None,
        };
    // Bending is modelled on the taut cable: with it, a small λ² is neglected (and said so),
    // a large one keeps the sagging string's frequencies (and says so).
    let beam = bending.filter(|_| rules::lambda2_with_bending(lambda2, true).is_ok());
    let model = match beam {
        Some(b) => CableModel::Beam { xi: b.0, ends: b.1 },
        None => cable.model(),
    };
    let modes = bare_modes(&model, a.modes);
    let freq_hz: Vec<f64> = modes
        .iter()
        .map(|m| m.freq * omega0 / (2.0 * std::f64::consts::PI))
        .collect();
    let model_note = match (bending, beam) {
        (None, _) => None,
        (Some(_), Some(_)) if lambda2 > 0.0 => Some(format!(
            "taut beam: λ² = {lambda2:.4} neglected (bending is modelled without sag, up to λ² = {})",
            rules::show(limits::MAX_LAMBDA2_WITH_BENDING)
        )),
        (Some(_), Some(_)) => Some("taut beam".to_string()),
        (Some(_), None) => Some(format!(
            "sagging string: bending is not modelled with λ² = {lambda2:.4} (above {}); the frequencies leave it out",
            rules::show(limits::MAX_LAMBDA2_WITH_BENDING)
        )),
    };
    Ok(CableReport {
        omega0_rad_s: omega0,
        lambda2,
        sag_m: cable.sag_m(),
        required_damping_ratio: required,
        scruton: a.scruton,
        air_density: a.air_density,
        mass_parameter: cable.mass_parameter(a.air_density),
        tension_n: cable.tension_n,
        effective_length_m: cable.effective_length_m(),
        bending: bending.map(|(xi, ends)| BendingReport {
            xi,
            ends: ends.name(),
            flexural_rigidity_n_m2: cable.length_m.powi(2) * cable.tension_n / (xi * xi),
            xi_a: position.map(|r1| xi * r1.min(1.0 - r1)),
            model: model_note,
        }),
        position,
        modes: modes
            .iter()
            .zip(&freq_hz)
            .enumerate()
            .map(|(i, (m, &f))| ModeReport {
                number: i + 1,
                freq_hz: f,
                freq_ratio: m.freq,
                symmetric: m.symmetry == Symmetry::Symmetric,
                main_krenk_zeta: position.map(|r1| main_krenk_zeta(&model, r1, i + 1)),
            })
            .collect(),
        freq_hz,
    })
}

/// The report as text.
fn write_text(
    out: &mut dyn Write,
    a: &CableArgs,
    cable: &CableProperties,
    r: &CableReport,
) -> std::io::Result<()> {
    writeln!(
        out,
        "cable: L = {} m, m = {} kg/m, T = {:.6e} N, EA = {:.6e} N, θ = {}°, D = {} m",
        cable.length_m,
        cable.mass_per_m,
        cable.tension_n,
        cable.axial_stiffness_n,
        cable.inclination_deg,
        cable.diameter_m
    )?;
    writeln!(
        out,
        "omega0          {:.6} rad/s (taut-string fundamental, {:.6} Hz)",
        r.omega0_rad_s,
        r.omega0_rad_s / (2.0 * std::f64::consts::PI)
    )?;
    writeln!(out, "lambda2         {:.6}", r.lambda2)?;
    writeln!(
        out,
        "sag             {:.6} m (mid-span, perpendicular to the chord)",
        r.sag_m
    )?;
    writeln!(out, "m/(rho D^2)     {:.1}", r.mass_parameter)?;
    writeln!(
        out,
        "required zeta   {:.4} % (Sc >= {}, rho_air = {} kg/m^3)",
        r.required_damping_ratio * 100.0,
        a.scruton,
        a.air_density
    )?;
    if let Some(b) = &r.bending {
        writeln!(
            out,
            "bending xi      {:.2} (EI = {:.4e} N·m², {} ends)",
            b.xi, b.flexural_rigidity_n_m2, b.ends
        )?;
        if let (Some(r1), Some(xi_a)) = (r.position, b.xi_a) {
            let near = r1.min(1.0 - r1);
            writeln!(
                out,
                "xi a/L          {xi_a:.3} (a/L = {near} from the nearer anchorage; bending matters below ~10)"
            )?;
        }
        if let Some(note) = &b.model {
            writeln!(out, "model           {note}")?;
        }
    }
    let mut header = vec!["mode", "f (Hz)", "f/f0", "shape"];
    if let Some(r1) = r.position {
        writeln!(
            out,
            "zeta_max est.   Main–Krenk (ω∞ − ω0)/(2ω0) of a dashpot at r1 = {r1} (ω∞: that point pinned)"
        )?;
        header.push("zeta_max est. %");
    }
    let mut table = Table::new(header);
    for m in &r.modes {
        let shape = if m.symmetric {
            "symmetric"
        } else {
            "antisymmetric"
        };
        let mut row = vec![
            m.number.to_string(),
            format!("{:.4}", m.freq_hz),
            format!("{:.6}", m.freq_ratio),
            shape.to_string(),
        ];
        if let Some(z) = m.main_krenk_zeta {
            row.push(format!("{:.4}", 100.0 * z));
        }
        table.push(row);
    }
    table.write(out)
}

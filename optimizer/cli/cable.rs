//! `cabledamp cable`: physical cable data to the nondimensional parameters.

use super::args::CableArgs;
use super::error::CliError;
use super::output::{Table, write_json};
use crate::case::rules;
use crate::model::{CableProperties, Symmetry, bare_modes};
use serde_json::json;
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

/// Runs `cable`.
pub fn run(a: &CableArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let cable = cable_from_args(a);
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
    let modes = bare_modes(&cable.model(), a.modes);
    let freq_hz = cable.bare_frequencies_hz(a.modes);
    if a.json {
        let detail: Vec<_> = modes
            .iter()
            .zip(&freq_hz)
            .enumerate()
            .map(|(i, (m, f))| {
                json!({
                    "number": i + 1,
                    "freq_hz": f,
                    "freq_ratio": m.freq,
                    "symmetric": m.symmetry == Symmetry::Symmetric,
                })
            })
            .collect();
        write_json(
            out,
            &json!({
                "omega0_rad_s": omega0,
                "lambda2": lambda2,
                "sag_m": cable.sag_m(),
                "freq_hz": freq_hz,
                "required_damping_ratio": required,
                "scruton": a.scruton,
                "air_density": a.air_density,
                "mass_parameter": cable.mass_parameter(a.air_density),
                "tension_n": cable.tension_n,
                "effective_length_m": cable.effective_length_m(),
                "modes": detail,
            }),
        )?;
        return Ok(ExitCode::SUCCESS);
    }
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
        "omega0          {omega0:.6} rad/s (taut-string fundamental, {:.6} Hz)",
        omega0 / (2.0 * std::f64::consts::PI)
    )?;
    writeln!(out, "lambda2         {lambda2:.6}")?;
    writeln!(
        out,
        "sag             {:.6} m (mid-span, perpendicular to the chord)",
        cable.sag_m()
    )?;
    writeln!(
        out,
        "m/(rho D^2)     {:.1}",
        cable.mass_parameter(a.air_density)
    )?;
    writeln!(
        out,
        "required zeta   {:.4} % (Sc >= {}, rho_air = {} kg/m^3)",
        required * 100.0,
        a.scruton,
        a.air_density
    )?;
    let mut table = Table::new(["mode", "f (Hz)", "f/f0", "shape"]);
    for (i, (m, f)) in modes.iter().zip(&freq_hz).enumerate() {
        let shape = match m.symmetry {
            Symmetry::Symmetric => "symmetric",
            Symmetry::Antisymmetric => "antisymmetric",
        };
        table.push([
            (i + 1).to_string(),
            format!("{f:.4}"),
            format!("{:.6}", m.freq),
            shape.to_string(),
        ]);
    }
    table.write(out)?;
    Ok(ExitCode::SUCCESS)
}

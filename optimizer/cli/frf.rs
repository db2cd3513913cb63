//! `cabledamp frf`: the mid-span response to a uniform harmonic load (docs/model.md §6), with and
//! without the device, and the peak response ratio in the first-mode band.

use super::Given;
use super::args::FrfArgs;
use super::error::CliError;
use super::modes::{describe, describe_list, load_system, system_from_args};
use super::output::{Table, write_json};
use crate::export::figures::forced_response;
use crate::export::plots::render_svg;
use crate::export::write::Staged;
use crate::model::forced::Response;
use std::io::Write;
use std::process::ExitCode;

/// Runs `frf`.
pub fn run(a: &FrfArgs, given: &Given, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    if let Some(path) = &a.system {
        let sys = load_system(path, given)?;
        if sys.system.lambda2.is_infinite() {
            return Err(CliError::Input(format!(
                "{}: λ² = inf: an inextensible cable does not deflect under a uniform load to first order",
                path.display()
            )));
        }
        let cable_damping = if sys.intrinsic_damping_ratio > 0.0 {
            given.refuse(
                &["cable_damping"],
                "the file's intrinsic_damping_ratio sets the cable damping",
            )?;
            sys.system.intrinsic
        } else {
            a.cable_damping
        };
        let description = describe_list(&sys);
        return respond(a, &sys.system, cable_damping, &description, out);
    }
    if a.config.lambda2.is_infinite() {
        return Err(CliError::Input(
            "--lambda2: inf: an inextensible cable does not deflect under a uniform load to first order; give a finite λ²".into(),
        ));
    }
    let system = system_from_args(&a.config, given)?;
    respond(a, &system, a.cable_damping, &describe(&system), out)
}

/// The response of `system` with cable damping c̄, written as the flags ask.
fn respond(
    a: &FrfArgs,
    system: &impl Response,
    cable_damping: f64,
    description: &str,
    out: &mut dyn Write,
) -> Result<ExitCode, CliError> {
    // Both output paths are checked (and staged) before anything is computed or written.
    if let (Some(curve), Some(svg)) = (&a.curve, &a.svg)
        && crate::export::write::same_file(curve, svg)
    {
        return Err(CliError::Input(format!(
            "--curve {} and --svg {} name the same file: one would overwrite the other",
            curve.display(),
            svg.display()
        )));
    }
    let mut curve_file = a
        .curve
        .as_deref()
        .map(Staged::create)
        .transpose()
        .map_err(CliError::output("--curve"))?;
    let mut svg_file = a
        .svg
        .as_deref()
        .map(Staged::create)
        .transpose()
        .map_err(CliError::output("--svg"))?;
    let (figure, summary, curve) = forced_response(system, cable_damping);
    // Render and format everything before writing anything.
    let svg = match &a.svg {
        Some(_) => Some(
            render_svg(&figure)
                .map_err(|e| CliError::Other(anyhow::anyhow!("plotting the response: {e}")))?,
        ),
        None => None,
    };
    let csv = a.curve.as_ref().map(|_| {
        let mut text = String::from("freq_ratio,response_with_device,response_bare\n");
        for (w, with, bare) in &curve {
            text.push_str(&format!("{w},{with},{bare}\n"));
        }
        text
    });
    if let (Some(file), Some(text)) = (curve_file.as_mut(), &csv) {
        file.write_all(text.as_bytes())
            .map_err(CliError::output("--curve"))?;
    }
    if let (Some(file), Some(text)) = (svg_file.as_mut(), &svg) {
        file.write_all(text.as_bytes())
            .map_err(CliError::output("--svg"))?;
    }
    if let Some(file) = curve_file {
        file.commit().map_err(CliError::output("--curve"))?;
    }
    if let Some(file) = svg_file {
        file.commit().map_err(CliError::output("--svg"))?;
    }

    if a.json {
        let warnings: Vec<&str> = summary.peaks.is_empty().then_some(
            "no resonance peak with the device in the band: the device moved the first mode out of it (the ratio is the band's largest response)",
        ).into_iter().collect();
        let doc = FrfReport {
            peak_ratio: summary.peak_ratio,
            peaks: summary.peaks.iter().map(|p| p.freq).collect(),
            bare_peak: summary.bare.freq,
            peak_amplitudes: summary.peaks.iter().map(|p| p.amplitude).collect(),
            bare_amplitude: summary.bare.amplitude,
            band: [summary.band.0, summary.band.1],
            cable_damping,
            units: "frequencies ω/ω0; amplitudes |v(L/2)| in fL²/T",
            warnings,
        };
        write_json(out, &doc)?;
        return Ok(ExitCode::SUCCESS);
    }
    writeln!(out, "{description}; cable damping c̄ = {cable_damping}")?;
    writeln!(
        out,
        "first-mode band ω/ω0 {:.4} .. {:.4}; amplitudes |v(L/2)| in units of fL²/T",
        summary.band.0, summary.band.1
    )?;
    let mut table = Table::new(["", "omega/omega0", "|v(L/2)|"]).left_aligned(1);
    table.push([
        "bare cable".to_string(),
        format!("{:.4}", summary.bare.freq),
        format!("{:.4}", summary.bare.amplitude),
    ]);
    for p in &summary.peaks {
        table.push([
            "with device".to_string(),
            format!("{:.4}", p.freq),
            format!("{:.4}", p.amplitude),
        ]);
    }
    table.write(out)?;
    if summary.peaks.is_empty() {
        writeln!(
            out,
            "with the device no resonance is left in the band (its largest response is at a band edge)"
        )?;
    }
    writeln!(
        out,
        "peak response ratio: {:.2} %",
        100.0 * summary.peak_ratio
    )?;
    Ok(ExitCode::SUCCESS)
}

/// `frf --json`: the first mode's peak with the device against the bare cable's.
#[derive(serde::Serialize)]
struct FrfReport<'a> {
    /// The largest peak with the device over the bare cable's.
    peak_ratio: f64,
    /// The peaks' frequencies, ω/ω0.
    peaks: Vec<f64>,
    /// The bare cable's peak frequency.
    bare_peak: f64,
    /// The peaks' amplitudes.
    peak_amplitudes: Vec<f64>,
    /// The bare cable's peak amplitude.
    bare_amplitude: f64,
    /// The first-mode band, ω/ω0.
    band: [f64; 2],
    /// The cable damping c̄ of both responses.
    cable_damping: f64,
    /// The units.
    units: &'a str,
    /// What the numbers need said beside them.
    warnings: Vec<&'a str>,
}

//! `cabledamp identify`: from measurement to model ([`crate::identify`]).

use super::args::{Estimate, IdentifyCommand, TensionArgs};
use super::error::CliError;
use super::output::{Table, write_json};
use crate::identify::{TensionError, TensionRequest, identify_tension};
use std::io::Write;
use std::process::ExitCode;

/// Runs `identify`.
pub fn run(c: &IdentifyCommand, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    match c {
        IdentifyCommand::Tension(a) => tension(a, out),
    }
}

/// Significant digits, as the reports print them.
fn sig(x: f64) -> String {
    crate::case::rules::sig(x, 6)
}

fn tension(a: &TensionArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let file = a.case.display().to_string();
    let text = crate::case::read_input(&a.case)
        .map_err(|e| CliError::Input(format!("{file}: cannot be read: {e}")))?;
    let case = crate::case::read_cable(&text, &file).map_err(|e| CliError::Input(e.to_string()))?;
    if !a.estimate.contains(&Estimate::Tension) {
        return Err(CliError::Input(
            "--estimate: the tension is always estimated (tension, or tension,bending)".into(),
        ));
    }
    let request = TensionRequest {
        frequencies_hz: a.frequencies_hz.clone(),
        std_hz: a.frequency_std_hz.clone(),
        mode_numbers: a.mode_numbers.clone(),
        bending: a.estimate.contains(&Estimate::Bending),
    };
    let fit = identify_tension(&case, &request).map_err(|e| match e {
        TensionError::Input(m) => CliError::Input(format!("{file}: {m}")),
        TensionError::Failed(m) => CliError::Other(anyhow::anyhow!("{file}: {m}")),
    })?;
    if a.json {
        write_json(out, &fit)?;
        return Ok(ExitCode::SUCCESS);
    }
    let nominal = case.cable.physical().map_or(f64::NAN, |c| c.tension_n);
    let plus_minus = |std: Option<f64>, value: f64| {
        std.map_or(String::new(), |s| {
            format!(" ± {} ({:.2} %)", sig(s), 100.0 * s / value)
        })
    };
    writeln!(
        out,
        "{}: T = {} N{} (the case's tension_n: {} N)",
        case.name,
        sig(fit.tension_n),
        plus_minus(fit.tension_std_n, fit.tension_n),
        sig(nominal)
    )?;
    if let Some(ei) = fit.flexural_rigidity_n_m2 {
        writeln!(
            out,
            "EI = {} N·m²{}",
            sig(ei),
            plus_minus(fit.flexural_rigidity_std_n_m2, ei)
        )?;
    }
    let mut table = Table::new([
        "mode",
        "measured (Hz)",
        "model (Hz)",
        "residual (Hz)",
        "taut string T (N)",
    ]);
    for i in 0..fit.mode_numbers.len() {
        table.push([
            fit.mode_numbers[i].to_string(),
            sig(fit.measured_hz[i]),
            sig(fit.model_hz[i]),
            format!("{:+.3e}", fit.residuals_hz[i]),
            sig(fit.taut_string_tension_n[i]),
        ]);
    }
    table.write(out)?;
    for w in &fit.warnings {
        writeln!(out, "warning: {w}")?;
    }
    Ok(ExitCode::SUCCESS)
}

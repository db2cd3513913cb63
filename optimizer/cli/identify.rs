//! `cabledamp identify`: from measurement to model ([`crate::identify`]).

use super::args::{Estimate, IdentifyCommand, IdentifyMethod, IdentifyModesArgs, TensionArgs};
use super::error::CliError;
use super::output::{Table, write_json};
use crate::identify::acceptance::{AcceptanceRow, PredictedMode};
use crate::identify::{
    DecayRequest, IdentifiedMode, TensionError, TensionRequest, free_decay, identify_tension,
};
use std::io::Write;
use std::process::ExitCode;

/// Runs `identify`.
pub fn run(c: &IdentifyCommand, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    match c {
        IdentifyCommand::Tension(a) => tension(a, out),
        IdentifyCommand::Modes(a) => modes(a, out),
    }
}

/// `identify modes`'s document.
#[derive(serde::Serialize)]
struct ModesReport<'a> {
    method: &'static str,
    channel: &'a str,
    sample_hz: f64,
    modes: &'a [IdentifiedMode],
    #[serde(skip_serializing_if = "Option::is_none")]
    acceptance: Option<Vec<AcceptanceRow>>,
    warnings: Vec<String>,
}

fn modes(a: &IdentifyModesArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    if a.method == IdentifyMethod::Ssi {
        return Err(CliError::Input(
            "--method ssi: stochastic subspace identification is not built yet; a hand-pull or release record takes --method free-decay".into(),
        ));
    }
    let file = a.record.display().to_string();
    let text = crate::case::read_input(&a.record)
        .map_err(|e| CliError::Input(format!("{file}: cannot be read: {e}")))?;
    let record = crate::identify::read_csv(&text, a.sampling_hz)
        .map_err(|e| CliError::Input(format!("{file}: {e}")))?;
    let channel = match &a.channel {
        None => 0,
        Some(name) => record.names.iter().position(|n| n == name).ok_or_else(|| {
            CliError::Input(format!(
                "--channel: `{}` is not a column of {file} (its channels: {})",
                crate::case::rules::printable(name),
                record.names.join(", ")
            ))
        })?,
    };
    // The design is read before the record is analysed: a bad --against fails first.
    let design = a.against.as_deref().map(predicted_modes).transpose()?;
    let request = DecayRequest {
        band_hz: a.band,
        modes: a.modes,
        channel,
    };
    let found =
        free_decay(&record, &request).map_err(|e| CliError::Input(format!("{file}: {e}")))?;
    let mut warnings = Vec::new();
    if a.channel.is_none() && record.names.len() > 1 {
        warnings.push(format!(
            "{} channels: the first, `{}`, is analysed (give --channel for another)",
            record.names.len(),
            record.names[0]
        ));
    }
    let acceptance = design.map(|(design, targets, required)| {
        crate::identify::acceptance::check(&found, &design, &targets, required)
    });
    let report = ModesReport {
        method: "free-decay",
        channel: &record.names[channel],
        sample_hz: record.sample_hz,
        modes: &found,
        acceptance,
        warnings,
    };
    let passed = report
        .acceptance
        .as_ref()
        .is_none_or(|rows| rows.iter().all(|r| r.verdict == "meets"));
    if a.json {
        write_json(out, &report)?;
    } else {
        write_modes(out, &report)?;
    }
    Ok(if passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn write_modes(out: &mut dyn Write, r: &ModesReport) -> std::io::Result<()> {
    writeln!(
        out,
        "free decay of channel {} at {} samples/s:",
        r.channel,
        sig(r.sample_hz)
    )?;
    let mut table = Table::new(["f (Hz)", "± (Hz)", "ζ (%)", "± (%)", "cycles", "amplitude"]);
    for m in r.modes {
        table.push([
            sig(m.frequency_hz),
            format!("{:.2e}", m.frequency_std_hz),
            format!("{:.4}", 100.0 * m.zeta),
            format!("{:.4}", 100.0 * m.zeta_std),
            m.cycles.to_string(),
            format!(
                "{} … {}",
                sig(m.amplitude_range[0]),
                sig(m.amplitude_range[1])
            ),
        ]);
    }
    table.write(out)?;
    if let Some(rows) = &r.acceptance {
        writeln!(out, "acceptance against the design:")?;
        let pct = |z: Option<f64>| z.map_or("–".to_string(), |z| format!("{:.4}", 100.0 * z));
        let mut table = Table::new([
            "mode",
            "design f (Hz)",
            "measured f (Hz)",
            "measured ζ (%)",
            "design ζ (%)",
            "required ζ (%)",
            "verdict",
        ]);
        for row in rows {
            table.push([
                row.mode.to_string(),
                sig(row.predicted_hz),
                row.measured_hz.map_or("–".to_string(), sig),
                match (row.measured_zeta, row.measured_zeta_std) {
                    (Some(z), Some(s)) => format!("{:.4} ± {:.4}", 100.0 * z, 100.0 * s),
                    _ => "–".to_string(),
                },
                pct(Some(row.predicted_zeta)),
                pct(row.required_zeta),
                row.verdict.to_string(),
            ]);
        }
        table.write(out)?;
    }
    for w in &r.warnings {
        writeln!(out, "warning: {w}")?;
    }
    Ok(())
}

/// A design as the acceptance check takes it: its cable modes at the nominal tension (Hz,
/// ζ), its target modes and its required ζ.
type Design = (Vec<PredictedMode>, Vec<usize>, Option<f64>);

/// The [`Design`] of a result of `run` (one device or a list; one cable).
fn predicted_modes(path: &std::path::Path) -> Result<Design, CliError> {
    let file = path.display().to_string();
    let text = crate::case::read_input(path)
        .map_err(|e| CliError::Input(format!("--against {file}: cannot be read: {e}")))?;
    let one_cable = |n: usize| {
        (n == 1).then_some(()).ok_or_else(|| {
            CliError::Input(format!(
                "--against {file}: a whole-bridge result of {n} cables: give one cable's result"
            ))
        })
    };
    if super::spec::is_layout_text(&text) {
        let entries = super::spec::read_layout_result(&text, &file)?;
        one_cable(entries.len())?;
        let e = &entries[0];
        let case = &e.case;
        let cable = case.cable.physical().ok_or_else(|| {
            CliError::Input(format!(
                "--against {file}: the design's cable is not physical (no Hz)"
            ))
        })?;
        let nominal = crate::refine::problem::nearest_nominal(case.tension_factors.iter().copied());
        let factor = case.tension_factors[nominal];
        let omega0 = cable.omega0_rad_s() * factor.sqrt();
        let spectrum = &e.result.evaluation.scenarios[nominal].spectrum;
        let design = (1..=spectrum.modes.len())
            .filter_map(|n| {
                let m = spectrum.cable(n)?;
                Some(PredictedMode {
                    number: n,
                    frequency_hz: m.s?.im * omega0 / std::f64::consts::TAU,
                    zeta: m.zeta()?,
                })
            })
            .collect();
        let targets = case
            .objective
            .modes
            .iter()
            .copied()
            .filter(|&n| n > 0)
            .collect();
        return Ok((design, targets, case.requirement.map(|r| r.zeta)));
    }
    let entries = super::spec::read_result(&text, &file)?;
    one_cable(entries.len())?;
    let doc = &entries[0].0;
    let design = doc
        .modes
        .iter()
        .filter(|m| m.number > 0)
        .filter_map(|m| {
            Some(PredictedMode {
                number: m.number,
                frequency_hz: m.freq_hz?,
                zeta: m.zeta?,
            })
        })
        .collect::<Vec<_>>();
    if design.is_empty() {
        return Err(CliError::Input(format!(
            "--against {file}: the design's modes have no frequency in Hz (a nondimensional cable)"
        )));
    }
    let targets = doc
        .objective
        .modes
        .iter()
        .copied()
        .filter(|&n| n > 0)
        .collect();
    Ok((design, targets, doc.requirement.as_ref().map(|r| r.zeta)))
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

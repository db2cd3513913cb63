//! `cabledamp identify`: from measurement to model ([`crate::identify`]).

use super::args::{Estimate, IdentifyCommand, IdentifyMethod, IdentifyModesArgs, TensionArgs};
use super::error::CliError;
use super::output::{Table, write_json};
use crate::identify::acceptance::{AcceptanceRow, MeasuredMode, PredictedMode};
use crate::identify::ssi::{Pole, SsiRequest, ssi};
use crate::identify::{
    DecayRequest, IdentifiedMode, TensionError, TensionRequest, free_decay, identify_tension,
};
use crate::model::objective::cable_modes;
use std::io::Write;
use std::process::ExitCode;

/// Runs `identify`.
pub fn run(c: &IdentifyCommand, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    match c {
        IdentifyCommand::Tension(a) => tension(a, out),
        IdentifyCommand::Modes(a) => modes(a, out),
        IdentifyCommand::Mr(a) => super::identify_mr::run(a, out),
    }
}

/// `identify modes`'s document.
#[derive(serde::Serialize)]
struct ModesReport {
    method: &'static str,
    /// What the channels measure, and the unit of every amplitude.
    quantity: &'static str,
    amplitude_unit: &'static str,
    channels: Vec<String>,
    /// Each channel's position along the chord, m, where its name carries one (`a_2.01m`).
    positions_m: Vec<Option<f64>>,
    sample_hz: f64,
    /// Free decay: [`crate::identify::IdentifiedMode`]s; SSI:
    /// [`crate::identify::ssi::SsiMode`]s.
    modes: serde_json::Value,
    /// SSI: MAC between the modes' shapes.
    #[serde(skip_serializing_if = "Option::is_none")]
    mac: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    acceptance: Option<Vec<AcceptanceRow>>,
    warnings: Vec<String>,
    #[serde(skip)]
    measured: Vec<MeasuredMode>,
}

fn modes(a: &IdentifyModesArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let staged = super::output::staged_out(a.out.as_deref())?;
    let file = a.record.display().to_string();
    let text = crate::case::read_input(&a.record)
        .map_err(|e| CliError::Input(format!("{file}: cannot be read: {e}")))?;
    let mut record = crate::identify::read_csv(&text, a.sampling_hz)
        .map_err(|e| CliError::Input(format!("{file}: {e}")))?;
    let chosen = channels_named(&record, &a.channel, &file)?;
    let mut warnings = Vec::new();
    let method = method_for(a.method, &record, &chosen, &mut warnings);
    if method == IdentifyMethod::FreeDecay && chosen.len() > 1 {
        return Err(CliError::Input(format!(
            "--channel: {} channels: a free decay is read from one (SSI takes several)",
            chosen.len()
        )));
    }
    let channel = chosen.first().copied();
    // The design is read before the record is analysed: a bad --against fails first.
    let design = a.against.as_deref().map(predicted_modes).transpose()?;
    // A failure of a method the record chose says so (the warning is not printed then).
    let chose = if a.method.is_none() {
        match method {
            IdentifyMethod::FreeDecay => " (no --method: read as a free decay)",
            IdentifyMethod::Ssi => " (no --method: read by SSI)",
        }
    } else {
        ""
    };
    let input = |e: String| CliError::Input(format!("{file}: {e}{chose}"));
    let mut decays: Vec<IdentifiedMode> = Vec::new();
    let (mut report, poles) = match method {
        IdentifyMethod::FreeDecay => {
            if chosen.is_empty() && record.names.len() > 1 {
                warnings.push(format!(
                    "{} channels: the first, `{}`, is analysed (give --channel for another)",
                    record.names.len(),
                    record.names[0]
                ));
            }
            let channel = channel.unwrap_or(0);
            let request = DecayRequest {
                band_hz: a.band,
                modes: a.modes,
                channel,
            };
            let found = free_decay(&record, &request).map_err(input)?;
            let measured = found.iter().map(MeasuredMode::from).collect();
            let report = ModesReport {
                method: "free-decay",
                quantity: a.quantity.name(),
                amplitude_unit: a.quantity.unit(),
                channels: vec![record.names[channel].clone()],
                positions_m: Vec::new(),
                sample_hz: record.sample_hz,
                modes: serde_json::to_value(&found).expect("modes serialise"),
                mac: None,
                acceptance: None,
                warnings,
                measured,
            };
            // Kept for decay.svg (the JSON leaves the peaks out).
            decays = found;
            (report, None)
        }
        IdentifyMethod::Ssi => {
            if !chosen.is_empty() {
                record.channels = chosen.iter().map(|&c| record.channels[c].clone()).collect();
                record.names = chosen.iter().map(|&c| record.names[c].clone()).collect();
            }
            let request = SsiRequest {
                band_hz: a.band,
                max_order: a.max_order,
                modes: a.modes,
            };
            let found = ssi(&record, &request).map_err(input)?;
            for (k, name) in record.names.iter().enumerate() {
                if !found.channels.contains(&k) {
                    warnings.push(format!("channel `{name}` does not move: left out"));
                }
            }
            let measured = found.modes.iter().map(MeasuredMode::from).collect();
            warnings.push(
                "SSI's ± is the scatter of the stable poles over the model orders, not the estimate's statistical error (about 1/√(πζfT) relative for a record of T s)".into(),
            );
            let report = ModesReport {
                method: "ssi",
                quantity: a.quantity.name(),
                amplitude_unit: a.quantity.unit(),
                channels: found
                    .channels
                    .iter()
                    .map(|&k| record.names[k].clone())
                    .collect(),
                positions_m: Vec::new(),
                sample_hz: record.sample_hz,
                modes: serde_json::to_value(&found.modes).expect("modes serialise"),
                mac: Some(found.mac.clone()),
                acceptance: None,
                warnings,
                measured,
            };
            (report, Some(found.poles))
        }
    };
    report.positions_m = report
        .channels
        .iter()
        .map(|n| crate::identify::record::channel_position_m(n))
        .collect();
    let positions: Option<Vec<f64>> = report.positions_m.iter().copied().collect();
    if let (Some(p), Some((.., length_m))) = (&positions, &design)
        && let Some(x) = p.iter().find(|&&x| x > *length_m)
    {
        report.warnings.push(format!(
            "a channel's position {x} m lies beyond the design's chord ({length_m} m): check the names"
        ));
    }
    report.acceptance = design.map(|(design, targets, required, length_m)| {
        let places = positions
            .as_deref()
            .filter(|p| p.len() >= 2 && length_m.is_finite())
            .map(|positions_m| crate::identify::acceptance::ChannelPlaces {
                positions_m,
                length_m,
            });
        crate::identify::acceptance::check(&report.measured, &design, &targets, required, places)
    });
    let passed = report
        .acceptance
        .as_ref()
        .is_none_or(|rows| rows.iter().all(|r| r.verdict == "meets"));
    if let Some(staged) = staged {
        write_files(staged, &report, &record, &decays, poles.as_deref())?;
    }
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

/// The columns of `record` that `--channel` names, in its order; a name that is not one is
/// refused with the record's channels.
fn channels_named(
    record: &crate::identify::Record,
    names: &[String],
    file: &str,
) -> Result<Vec<usize>, CliError> {
    names
        .iter()
        .map(|name| {
            record.names.iter().position(|n| n == name).ok_or_else(|| {
                CliError::Input(format!(
                    "--channel: `{}` is not a column of {file} (its channels: {})",
                    crate::case::rules::printable(name),
                    record.names.join(", ")
                ))
            })
        })
        .collect()
}

/// The method of `identify modes`: the one given, else SSI for several channels, else the
/// record's choice (a free decay where it decays, [`crate::identify::decay::decays`]), said in
/// `warnings`.
fn method_for(
    given: Option<IdentifyMethod>,
    record: &crate::identify::Record,
    chosen: &[usize],
    warnings: &mut Vec<String>,
) -> IdentifyMethod {
    match given {
        Some(m) => m,
        None if chosen.len() > 1 => IdentifyMethod::Ssi,
        None => {
            let (decaying, ratio) = crate::identify::decay::decays(
                &record.channels[chosen.first().copied().unwrap_or(0)],
            );
            let (method, what) = if decaying {
                (IdentifyMethod::FreeDecay, "read as a free decay")
            } else {
                (IdentifyMethod::Ssi, "read as ambient vibration by SSI")
            };
            warnings.push(format!(
                "no --method: from its largest value on, the record's RMS falls by {} over its length: {what} (give --method to choose)",
                if ratio.is_finite() {
                    format!("{ratio:.2}×")
                } else {
                    "to zero".to_string()
                }
            ));
            method
        }
    }
}

/// `--out`'s files: identify.json, spectrum.svg, and decay.svg (a free decay) or
/// stabilisation.svg (SSI).
fn write_files(
    staged: crate::export::write::OutputDir,
    report: &ModesReport,
    record: &crate::identify::Record,
    decays: &[IdentifiedMode],
    poles: Option<&[Pole]>,
) -> Result<(), CliError> {
    let mut files = vec![(
        "identify.json".to_string(),
        format!(
            "{}\n",
            serde_json::to_string_pretty(report).expect("the report serialises")
        )
        .into_bytes(),
    )];
    files.push((
        "spectrum.svg".into(),
        spectrum_svg(record, &report.measured)
            .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?
            .into_bytes(),
    ));
    if !decays.is_empty() {
        files.push((
            "decay.svg".into(),
            decay_svg(decays)
                .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?
                .into_bytes(),
        ));
    }
    if let Some(poles) = poles {
        files.push((
            "stabilisation.svg".into(),
            stabilisation_svg(poles, &report.measured)
                .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?
                .into_bytes(),
        ));
    }
    staged
        .write(&files, &super::output::command_line())
        .map_err(CliError::output("--out"))?;
    Ok(())
}

/// Every channel's Welch PSD (log scale) with the identified modes marked.
fn spectrum_svg(
    record: &crate::identify::Record,
    modes: &[MeasuredMode],
) -> Result<String, String> {
    use crate::export::plots::{Figure, Series, Style, render_svg};
    let mut fig = Figure::new(
        "Power spectral density",
        "frequency (Hz)",
        "PSD (units²/Hz)",
    );
    fig.log_y = true;
    let mut top = 0.0f64;
    for (name, x) in record.names.iter().zip(&record.channels) {
        let segment = (x.len() / 4).next_power_of_two().clamp(64, 1 << 14);
        let (f, p) = crate::identify::signal::welch(x, record.sample_hz, segment);
        let points: Vec<(f64, f64)> = f
            .iter()
            .zip(&p)
            .skip(1)
            .filter(|(_, p)| **p > 0.0)
            .map(|(&f, &p)| (f, p))
            .collect();
        if points.is_empty() {
            continue;
        }
        top = points.iter().map(|q| q.1).fold(top, f64::max);
        fig.series
            .push(Series::new(name.clone(), points, Style::Line));
    }
    fig.series.push(Series::new(
        "identified modes",
        modes.iter().map(|m| (m.frequency_hz, top)).collect(),
        Style::Crosses,
    ));
    render_svg(&fig)
}

/// A free decay's fit: each mode's peaks against time and its fitted envelope (log scale).
fn decay_svg(modes: &[IdentifiedMode]) -> Result<String, String> {
    use crate::export::plots::{Figure, Series, Style, render_svg};
    let mut fig = Figure::new(
        "Free decay: peaks and fitted envelopes",
        "time after the release (s)",
        "peak amplitude",
    );
    fig.log_y = true;
    for m in modes {
        let label = format!("{:.4} Hz, ζ = {:.3} %", m.frequency_hz, 100.0 * m.zeta);
        fig.series.push(Series::new(
            format!("{label}: peaks"),
            m.peaks.clone(),
            Style::Circles,
        ));
        let (a0, sigma) = m.envelope;
        let (t0, t1) = (m.peaks[0].0, m.peaks[m.peaks.len() - 1].0);
        fig.series.push(Series::new(
            format!("{label}: fit"),
            [t0, t1].map(|t| (t, a0 * (-sigma * t).exp())).to_vec(),
            Style::Dashed,
        ));
    }
    render_svg(&fig)
}

/// The stabilisation diagram: every pole by frequency and model order, stable ones apart.
fn stabilisation_svg(poles: &[Pole], modes: &[MeasuredMode]) -> Result<String, String> {
    use crate::export::plots::{Figure, Series, Style, render_svg};
    let mut fig = Figure::new("Stabilisation diagram", "frequency (Hz)", "model order");
    let of = |stable: bool| -> Vec<(f64, f64)> {
        poles
            .iter()
            .filter(|p| p.stable == stable)
            .map(|p| (p.frequency_hz, p.order as f64))
            .collect()
    };
    fig.series
        .push(Series::new("unstable pole", of(false), Style::Crosses));
    fig.series
        .push(Series::new("stable pole", of(true), Style::Circles));
    let top = poles.iter().map(|p| p.order).max().unwrap_or(2) as f64;
    for m in modes {
        fig.series.push(Series::new(
            format!("mode {:.4} Hz", m.frequency_hz),
            vec![(m.frequency_hz, 0.0), (m.frequency_hz, top)],
            Style::Dashed,
        ));
    }
    render_svg(&fig)
}

fn write_modes(out: &mut dyn Write, r: &ModesReport) -> std::io::Result<()> {
    writeln!(
        out,
        "{} of {} at {} samples/s:",
        if r.method == "ssi" {
            "SSI"
        } else {
            "free decay"
        },
        r.channels.join(", "),
        sig(r.sample_hz)
    )?;
    // A free decay's amplitude range (the first and last peak its fit used), in the record's
    // unit; SSI's mode shape.
    let extra = |k: usize| -> String {
        let m = &r.modes[k];
        match (m.get("amplitude_range"), m.get("shape")) {
            (Some(range), _) => format!(
                "{} … {}",
                sig(range[0].as_f64().unwrap_or(f64::NAN)),
                sig(range[1].as_f64().unwrap_or(f64::NAN))
            ),
            (None, Some(shape)) => shape
                .as_array()
                .map(|v| {
                    v.iter()
                        .map(|x| format!("{:.3}", x.as_f64().unwrap_or(f64::NAN)))
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .unwrap_or_default(),
            _ => String::new(),
        }
    };
    let last = if r.method == "ssi" {
        "shape".to_string()
    } else {
        format!("amplitude ({})", r.amplitude_unit)
    };
    let mut table = Table::new(["f (Hz)".to_string(), "ζ (%)".into(), "± (%)".into(), last]);
    for (k, m) in r.measured.iter().enumerate() {
        table.push([
            sig(m.frequency_hz),
            format!("{:.4}", 100.0 * m.zeta),
            format!("{:.4}", 100.0 * m.zeta_std),
            extra(k),
        ]);
    }
    table.write(out)?;
    if let Some(rows) = &r.acceptance {
        writeln!(out, "acceptance against the design:")?;
        let pct = |z: Option<f64>| z.map_or("–".to_string(), |z| format!("{:.4}", 100.0 * z));
        let shapes = rows.iter().any(|r| r.taut_shape_mac.is_some());
        let mut headers = vec![
            "mode",
            "design f (Hz)",
            "measured f (Hz)",
            "measured ζ (%)",
            "design ζ (%)",
            "required ζ (%)",
            "verdict",
        ];
        if shapes {
            headers.push("MAC with sin(nπx/L)");
        }
        let mut table = Table::new(headers);
        for row in rows {
            let mut cells = vec![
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
            ];
            if shapes {
                cells.push(
                    row.taut_shape_mac
                        .map_or("–".to_string(), |m| format!("{m:.3}")),
                );
            }
            table.push(cells);
        }
        table.write(out)?;
    }
    for w in &r.warnings {
        writeln!(out, "warning: {w}")?;
    }
    Ok(())
}

/// A design as the acceptance check takes it: its cable modes at the nominal tension (Hz,
/// ζ), its target modes, its required ζ, and the chord length (m).
type Design = (Vec<PredictedMode>, Vec<usize>, Option<f64>, f64);

/// The [`Design`] of a result of `run` or a fixed case file (one device or a list; one
/// cable): its modes solved again at the nominal tension, frequencies |S|·ω0/2π as every
/// document gives them.
fn predicted_modes(path: &std::path::Path) -> Result<Design, CliError> {
    use super::spec::Cable;
    let file = path.display().to_string();
    let text = crate::case::read_input(path)
        .map_err(|e| CliError::Input(format!("--against {file}: cannot be read: {e}")))?;
    let mut cables = super::spec::read_cables(path, &text, &file, "identify --against")?;
    if cables.len() != 1 {
        return Err(CliError::Input(format!(
            "--against {file}: a whole-bridge result of {} cables: give one cable's result",
            cables.len()
        )));
    }
    // Each kind's checked case file, and its spectrum at the nominal tension.
    let (file_case, spectrum, nominal) = match cables.remove(0) {
        Cable::One(e) => {
            let scens = crate::design::scenarios(&e.case);
            let nominal = crate::design::nominal_scenario(&scens);
            let system = e.design.system(&scens[nominal], nominal);
            let spectrum = crate::roots::solve_modes(&system, e.case.file.modes);
            (e.case.file, spectrum, nominal)
        }
        Cable::List(e) => {
            let nominal = crate::design::nearest_nominal(e.case.tension_factors.iter().copied());
            let spectrum = e.result.evaluation.scenarios[nominal].spectrum.clone();
            (e.case, spectrum, nominal)
        }
    };
    let cable = file_case.cable.physical().ok_or_else(|| {
        CliError::Input(format!(
            "--against {file}: the design's cable is not physical (its modes have no frequency in Hz)"
        ))
    })?;
    let omega0 = file_case
        .cable
        .omega0_at(file_case.tension_factors[nominal])
        .unwrap_or_else(|| cable.omega0_rad_s());
    let design = (1..=spectrum.modes.len())
        .filter_map(|n| {
            let m = spectrum.cable(n)?;
            Some(PredictedMode {
                number: n,
                frequency_hz: m.freq()? * omega0 / std::f64::consts::TAU,
                zeta: m.zeta()?,
            })
        })
        .collect();
    Ok((
        design,
        cable_modes(&file_case.objective.modes).collect(),
        file_case.requirement.map(|r| r.zeta),
        cable.length_m,
    ))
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

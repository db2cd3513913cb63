//! The loads part of a specification: stroke, mass amplitude and forces at the design
//! amplitude from the mode shapes, the MR element sized on the first target mode (Bingham,
//! docs/model.md §7), and the forced response (docs/model.md §6).

use super::{Context, ForcedSpec, Loads, ModeLoad, MrScenario, MrSpec};
use crate::model::Closed;
use crate::model::forced::{Response, device_participation, first_mode_response, relative_motion};
use crate::roots::Spectrum;
use std::f64::consts::PI;

/// The first target cable mode (the MR element is sized on it), and every target cable mode
/// (at least that one).
pub(super) fn load_modes(ctx: &Context) -> (usize, Vec<usize>) {
    let cable_modes = || ctx.case.file.objective.cable_modes();
    let reference = cable_modes().min().unwrap_or(1);
    let mut modes: Vec<usize> = cable_modes().collect();
    if modes.is_empty() {
        modes.push(reference);
    }
    (reference, modes)
}

/// The design amplitude at the antinode: the case's, or one cable diameter.
pub(super) fn design_amplitude(ctx: &Context) -> f64 {
    ctx.case
        .file
        .spec
        .design_amplitude_m
        .unwrap_or(ctx.cable.diameter_m)
}

/// Loads of every target cable mode at the design amplitude, nominal tension.
pub(super) fn loads(ctx: &Context) -> Loads {
    let nominal = ctx.nominal;
    let built = ctx.built(nominal);
    let stiffness = built.stiffness_n_per_m;
    let amplitude = design_amplitude(ctx);
    let (reference_mode, modes) = load_modes(ctx);
    let per_mode: Vec<ModeLoad> = modes
        .iter()
        .filter_map(|&m| {
            mode_load(
                &ctx.systems[nominal],
                &ctx.spectra[nominal],
                m,
                amplitude,
                ctx.omega0(nominal),
                built.damping_n_s_per_m,
                stiffness,
            )
        })
        .collect();
    let max_of = |f: &dyn Fn(&ModeLoad) -> f64| per_mode.iter().map(f).fold(0.0, f64::max);
    Loads {
        design_amplitude_m: amplitude,
        reference_mode,
        stroke_m: max_of(&|l| l.stroke_m),
        damper_force_n: max_of(&|l| l.damper_force_n),
        spring_force_n: stiffness.map(|_| max_of(&|l| l.spring_force_n.unwrap_or(0.0))),
        mass_amplitude_m: stiffness.map(|_| max_of(&|l| l.mass_amplitude_m.unwrap_or(0.0))),
        per_mode,
    }
}

/// The MR element per scenario, sized on the reference mode: the yield force that gives
/// the equivalent coefficient at the design stroke.
pub(super) fn mr_element(ctx: &Context, warnings: &mut Vec<String>) -> MrSpec {
    let c0 = ctx.case.file.spec.mr_passive_n_s_per_m;
    let amplitude = design_amplitude(ctx);
    let (reference_mode, _) = load_modes(ctx);
    let stiffness = ctx.built(ctx.nominal).stiffness_n_per_m;
    let mut per_scenario = Vec::new();
    for (i, (sys, spectrum)) in ctx.systems.iter().zip(&ctx.spectra).enumerate() {
        let c_eq = ctx.built(i).damping_n_s_per_m;
        let Some(load) = mode_load(
            sys,
            spectrum,
            reference_mode,
            amplitude,
            ctx.omega0(i),
            c_eq,
            stiffness,
        ) else {
            continue;
        };
        let omega = 2.0 * PI * load.freq_hz;
        let sized = crate::model::mr::bingham_sizing(c_eq, c0, omega, load.stroke_m);
        if sized.is_none() {
            warnings.push(format!(
                "scenario {i}: the MR element's passive part C0 = {c0} N·s/m exceeds the required {c_eq:.1} N·s/m; choose a smaller element"
            ));
        }
        per_scenario.push(MrScenario {
            scenario: i,
            tension_factor: ctx.scens[i].factor,
            equivalent_n_s_per_m: c_eq,
            freq_hz: load.freq_hz,
            stroke_m: load.stroke_m,
            yield_force_n: sized.map(|(f, _)| f),
            peak_force_n: sized.map(|(_, peak)| peak),
            at_design: None,
        });
    }
    MrSpec {
        passive_n_s_per_m: c0,
        reference_mode,
        per_scenario,
    }
}

/// The forced response at the nominal tension.
pub(super) fn forced_response(ctx: &Context) -> ForcedSpec {
    let nominal = ctx.nominal;
    ForcedSpec::of(
        &ctx.systems[nominal],
        ctx.case.file.spec.cable_damping,
        ctx.omega0(nominal),
    )
}

impl ForcedSpec {
    /// The first-mode forced response of `system` with cable damping c̄ = `cable_damping`
    /// (docs/model.md §6), its frequencies in Hz through ω0 = `omega0` rad/s: one device's
    /// closed form or a device list's system.
    pub(super) fn of(system: &impl Response, cable_damping: f64, omega0: f64) -> ForcedSpec {
        let forced = first_mode_response(system, cable_damping);
        let hz = |freq: f64| freq * omega0 / (2.0 * PI);
        ForcedSpec {
            cable_damping,
            peak_ratio: forced.peak_ratio,
            peaks_hz: forced.peaks.iter().map(|p| hz(p.freq)).collect(),
            bare_peak_hz: hz(forced.bare.freq),
        }
    }
}

/// Loads of cable mode `mode` of `sys` at antinode amplitude `amplitude`.
#[allow(clippy::too_many_arguments)]
fn mode_load(
    sys: &Closed<f64>,
    spectrum: &Spectrum,
    mode: usize,
    amplitude: f64,
    omega0: f64,
    damping: f64,
    stiffness: Option<f64>,
) -> Option<ModeLoad> {
    let s = spectrum.cable(mode)?.s?;
    let participation = device_participation(sys, s);
    let at_device = amplitude * participation;
    let beta = sys.device.amplitude_ratio(s);
    let stroke = relative_motion(&sys.device, s, at_device);
    let omega = s.im * omega0;
    Some(ModeLoad {
        number: mode,
        freq_hz: omega / (2.0 * PI),
        participation,
        amplitude_at_device_m: at_device,
        stroke_m: stroke,
        mass_amplitude_m: beta.map(|b| b.abs() * at_device),
        stroke_velocity_m_s: omega * stroke,
        damper_force_n: damping * omega * stroke,
        spring_force_n: stiffness.map(|k| k * stroke),
    })
}

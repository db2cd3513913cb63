//! The modes part of a specification: every mode 0..N in every tension scenario with its
//! frequency, ζ, Scruton number and, for target modes, the margin against the requirement.

use super::{Context, ModeSpec};
use crate::case::{Case, CheckedFile};
use crate::model::{CableModel, CableProperties};
use crate::refine::{Design, Scenario, listed_root, zeta_of};
use crate::roots::{Mode, Spectrum, solve_modes};

/// The target modes' ζ (objective order) in every scenario, None where a mode is missing.
pub fn target_zetas(case: &Case, scens: &[Scenario], design: &Design) -> Vec<Vec<Option<f64>>> {
    scens
        .iter()
        .enumerate()
        .map(|(i, sc)| listed_zetas(case, sc, design, i))
        .collect()
}

/// The target modes' ζ (objective order) in scenario `s`, None where a mode is missing.
pub fn listed_zetas(case: &Case, sc: &Scenario, design: &Design, s: usize) -> Vec<Option<f64>> {
    let spectrum = solve_modes(&design.system(sc, s), case.file.modes);
    case.file
        .objective
        .modes
        .iter()
        .map(|&m| listed_root(&spectrum, m).map(zeta_of))
        .collect()
}

/// One scenario's solved spectrum as the modes part reads it.
pub(super) struct Solved<'a> {
    /// The spectrum.
    pub spectrum: &'a Spectrum,
    /// Tension over the nominal.
    pub factor: f64,
    /// c̄ of intrinsic damping.
    pub intrinsic: f64,
    /// The bare cable's model at this tension.
    pub model: CableModel<f64>,
    /// ω0 at this tension, rad/s, if known.
    pub omega0_rad_s: Option<f64>,
}

/// Every mode 0..N (0: the damper mode) in every scenario; unverified scenarios and weak
/// untargeted modes go into `warnings`.
pub(super) fn mode_specs(ctx: &Context, warnings: &mut Vec<String>) -> Vec<ModeSpec> {
    let solved: Vec<Solved> = ctx
        .spectra
        .iter()
        .enumerate()
        .map(|(i, spectrum)| Solved {
            spectrum,
            factor: ctx.scens[i].factor,
            intrinsic: ctx.scens[i].intrinsic,
            model: ctx.scens[i].model(),
            omega0_rad_s: Some(ctx.omega0(i)),
        })
        .collect();
    let damper = if ctx.design.kind().has_damper_mode() {
        DamperModes::One
    } else {
        DamperModes::None
    };
    every_mode(
        &ctx.case.file,
        Some(&ctx.cable),
        &solved,
        (ctx.nominal, damper),
        warnings,
    )
}

/// Which damper modes (number 0) a specification lists.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum DamperModes {
    /// None (a device without a mass).
    None,
    /// The one device's ([`Spectrum::damper`]).
    One,
    /// Every device's with a mass, each naming its device.
    PerDevice,
}

/// Every mode of every scenario of case `file` (`cable` where physical), the damper modes
/// first; unverified scenarios and untargeted modes below the requirement at the nominal
/// scenario (`at.0`) go into `warnings`.
pub(super) fn every_mode(
    file: &CheckedFile,
    cable: Option<&CableProperties>,
    scenarios: &[Solved],
    at: (usize, DamperModes),
    warnings: &mut Vec<String>,
) -> Vec<ModeSpec> {
    let ((nominal, damper), req) = (at, file.requirement);
    let mut modes = Vec::new();
    let mut weak_untargeted = Vec::new();
    for (i, sc) in scenarios.iter().enumerate() {
        let spectrum = sc.spectrum;
        // The intrinsic part of cable mode n: ζ = c̄/(2ω_n) of the bare cable.
        let c_bar = sc.intrinsic;
        let bare = if c_bar > 0.0 {
            crate::model::bare_modes(&sc.model, file.modes)
        } else {
            Vec::new()
        };
        if !spectrum.verified {
            warnings.push(format!(
                "scenario {i} (tension × {}): the root finder could not verify every mode",
                sc.factor
            ));
        }
        // One device's damper mode is listed missing where it was not found.
        let mut listed: Vec<(usize, Option<&Mode>)> = match damper {
            DamperModes::None => Vec::new(),
            DamperModes::One => vec![(0, spectrum.damper())],
            DamperModes::PerDevice => spectrum
                .modes
                .iter()
                .filter(|m| m.device.is_some())
                .map(|m| (0, Some(m)))
                .collect(),
        };
        listed.extend((1..=file.modes).map(|n| (n, spectrum.cable(n))));
        for (number, m) in listed {
            // Modes the device cannot reach (a node at the device) have ζ at rounding level.
            let zeta = m
                .and_then(|m| m.zeta())
                .map(|z| if z.abs() < 1e-12 { 0.0 } else { z });
            let intrinsic = (number > 0 && c_bar > 0.0)
                .then(|| bare.get(number - 1).map(|b| c_bar / (2.0 * b.freq)))
                .flatten();
            let targeted = file.objective.modes.contains(&number);
            let required = req.filter(|_| targeted).map(|r| r.zeta);
            let margin = required.zip(zeta).map(|(r, z)| z - r);
            if let (false, Some(r), Some(z), Some(cable)) = (targeted, req, zeta, cable)
                && number > 0
                && z < r.zeta
                && i == nominal
            {
                weak_untargeted.push(format!(
                    "{number} ({:.3} %, Sc {:.1})",
                    100.0 * z,
                    cable.scruton(z, file.air_density)
                ));
            }
            modes.push(ModeSpec {
                number,
                device: m
                    .and_then(|m| m.device)
                    .filter(|_| damper == DamperModes::PerDevice),
                scenario: i,
                tension_factor: sc.factor,
                targeted,
                freq_hz: m
                    .and_then(|m| m.freq())
                    .zip(sc.omega0_rad_s)
                    .map(|(f, w)| f * w / (2.0 * std::f64::consts::PI)),
                zeta,
                intrinsic_zeta: intrinsic,
                device_zeta: intrinsic.zip(zeta).map(|(c, z)| z - c),
                scruton: zeta.zip(cable).map(|(z, c)| c.scruton(z, file.air_density)),
                required_zeta: required,
                margin,
                pass: margin.map(|m| m >= 0.0).or(required.map(|_| false)),
                status: m.map_or("missing", |m| m.status.name()),
            });
        }
    }
    if let (false, Some(r)) = (weak_untargeted.is_empty(), req) {
        let many = weak_untargeted.len() > 1;
        warnings.push(format!(
            "mode{} {} below ζ_req = {:.3} %: check that {} not prone to rain-wind vibration",
            if many { "s" } else { "" },
            weak_untargeted.join(", ")
                + if many {
                    " are not targets and"
                } else {
                    " is not a target and"
                },
            100.0 * r.zeta,
            if many { "they are" } else { "it is" },
        ));
    }
    modes
}

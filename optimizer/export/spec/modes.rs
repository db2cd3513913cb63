//! The modes part of a specification: every mode 0..N in every tension scenario with its
//! frequency, ζ, Scruton number and, for target modes, the margin against the requirement.

use super::{Context, ModeSpec};
use crate::case::Case;
use crate::refine::{Design, Scenario, listed_root, zeta_of};
use crate::roots::solve_modes;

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

/// Every mode 0..N (0: the damper mode) in every scenario; unverified scenarios and weak
/// untargeted modes go into `warnings`.
pub(super) fn mode_specs(ctx: &Context, warnings: &mut Vec<String>) -> Vec<ModeSpec> {
    let (case, cable, req) = (ctx.case, &ctx.cable, ctx.case.file.requirement);
    let mut modes = Vec::new();
    let mut weak_untargeted = Vec::new();
    for (i, spectrum) in ctx.spectra.iter().enumerate() {
        // The intrinsic part of cable mode n: ζ = c̄/(2ω_n) of the bare cable.
        let c_bar = ctx.scens[i].intrinsic;
        let bare = if c_bar > 0.0 {
            crate::model::bare_modes(&ctx.scens[i].model(), case.file.modes)
        } else {
            Vec::new()
        };
        if !spectrum.verified {
            warnings.push(format!(
                "scenario {i} (tension × {}): the root finder could not verify every mode",
                ctx.scens[i].factor
            ));
        }
        let first = if ctx.design.kind().has_damper_mode() {
            0
        } else {
            1
        };
        for number in first..=case.file.modes {
            let m = if number == 0 {
                spectrum.damper()
            } else {
                spectrum.cable(number)
            };
            // Modes the device cannot reach (a node at the device) have ζ at rounding level.
            let zeta = m
                .and_then(|m| m.zeta())
                .map(|z| if z.abs() < 1e-12 { 0.0 } else { z });
            let intrinsic = (number > 0 && c_bar > 0.0)
                .then(|| bare.get(number - 1).map(|b| c_bar / (2.0 * b.freq)))
                .flatten();
            let targeted = case.file.objective.modes.contains(&number);
            let required = req.filter(|_| targeted).map(|r| r.zeta);
            let margin = required.zip(zeta).map(|(r, z)| z - r);
            if let (false, Some(r), Some(z)) = (targeted, req, zeta)
                && number > 0
                && z < r.zeta
                && i == ctx.nominal
            {
                weak_untargeted.push(format!(
                    "{number} ({:.3} %, Sc {:.1})",
                    100.0 * z,
                    cable.scruton(z, case.file.air_density)
                ));
            }
            modes.push(ModeSpec {
                number,
                scenario: i,
                tension_factor: ctx.scens[i].factor,
                targeted,
                freq_hz: m.and_then(|m| m.freq()).map(|f| ctx.hz(i, f)),
                zeta,
                intrinsic_zeta: intrinsic,
                device_zeta: intrinsic.zip(zeta).map(|(c, z)| z - c),
                scruton: zeta.map(|z| cable.scruton(z, case.file.air_density)),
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

//! The fabrication specification of a design: the device in physical units, what it does for
//! every mode in every tension scenario, the sensitivity a reviewer asks for, the loads for
//! sizing the hardware and the MR element (MODEL.md §6–7). Built from the case and the design
//! alone, so `run --out` and `spec RESULT.json` give the same document.

use super::result::physical;
use crate::case::{Case, VarName};
use crate::model::DeviceKind;
use crate::model::forced::{device_participation, first_mode_response, golden_section_max};
use crate::model::{Complex, System};
use crate::refine::{Design, Scenario, listed_root, nominal_scenario, scenarios, zeta_of};
use crate::roots::{Spectrum, solve_modes};
use serde::Serialize;
use std::f64::consts::PI;

/// Why no specification can be written.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpecError {
    /// The case describes its cable by λ² only.
    #[error(
        "case `{0}` gives no physical cable (length_m, mass_per_m, tension_n, diameter_m in [cable]): a fabrication specification needs physical units"
    )]
    NotPhysical(String),
    /// A plot could not be drawn.
    #[error("plotting {0}: {1}")]
    Plot(String, String),
}

/// The cable.
#[derive(Clone, Debug, Serialize)]
pub struct CableSpec {
    /// Identifier in a whole-bridge schedule.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// Chord length, m.
    pub length_m: f64,
    /// Mass per length, kg/m.
    pub mass_per_m: f64,
    /// Chord tension, N.
    pub tension_n: f64,
    /// Outer diameter, m.
    pub diameter_m: f64,
    /// Irvine's λ².
    pub lambda2: f64,
    /// ω0 = (π/L)√(T/m), rad/s.
    pub omega0_rad_s: f64,
    /// Axial stiffness EA, N.
    pub axial_stiffness_n: f64,
    /// Inclination, degrees.
    pub inclination_deg: f64,
    /// Mid-span sag, m.
    pub sag_m: f64,
    /// Bare-cable frequencies of modes 1..N, Hz.
    pub bare_freq_hz: Vec<f64>,
    /// m/(ρ_air·D²).
    pub mass_parameter: f64,
}

/// The damping criterion.
#[derive(Clone, Debug, Serialize)]
pub struct RequirementSpec {
    /// Scruton number it came from.
    pub scruton: Option<f64>,
    /// Required ζ of every target mode.
    pub zeta: f64,
    /// Air density, kg/m³.
    pub air_density: f64,
}

/// The device in physical units (nominal tension).
#[derive(Clone, Debug, Serialize)]
pub struct DeviceSpec {
    /// "tmd" or "viscous".
    pub kind: &'static str,
    /// Distance from the lower anchorage along the chord, m.
    pub position_m: f64,
    /// x/L.
    pub position: f64,
    /// TMD mass, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// TMD spring rate, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stiffness_n_per_m: Option<f64>,
    /// Damping coefficient at the nominal tension, N·s/m.
    pub damping_n_s_per_m: f64,
    /// TMD natural frequency √(K/M)/2π, Hz.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    /// TMD damping ratio η = C/(2M·ω_d) at the nominal tension.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
    /// μ = M/(mL).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_ratio: Option<f64>,
    /// ν = ω_d/ω0 at the nominal tension.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub freq_ratio: Option<f64>,
    /// ξ_v = C/(2mLω0) at the nominal tension.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub viscous_coef: Option<f64>,
}

/// One tension scenario.
#[derive(Clone, Debug, Serialize)]
pub struct ScenarioSpec {
    /// Index (the `scenario` of the modes).
    pub index: usize,
    /// Tension over the nominal.
    pub tension_factor: f64,
    /// Tension, N.
    pub tension_n: f64,
    /// λ².
    pub lambda2: f64,
    /// ω0, rad/s.
    pub omega0_rad_s: f64,
    /// The damping coefficient in this scenario (differs with adaptive damping), N·s/m.
    pub damping_n_s_per_m: f64,
    /// Whether the root finder verified every mode.
    pub verified: bool,
}

/// One mode in one scenario.
#[derive(Clone, Debug, Serialize)]
pub struct ModeSpec {
    /// 0 for the damper mode, n for cable mode n.
    pub number: usize,
    /// Scenario index.
    pub scenario: usize,
    /// The scenario's tension factor.
    pub tension_factor: f64,
    /// Whether the case's objective lists this mode.
    pub targeted: bool,
    /// |S|·ω0/2π, Hz.
    pub freq_hz: Option<f64>,
    /// Damping ratio.
    pub zeta: Option<f64>,
    /// m·ζ/(ρ_air·D²).
    pub scruton: Option<f64>,
    /// Required ζ (target modes with a requirement).
    pub required_zeta: Option<f64>,
    /// ζ − ζ_req.
    pub margin: Option<f64>,
    /// ζ ≥ ζ_req.
    pub pass: Option<bool>,
    /// Root-finder status.
    pub status: &'static str,
}

/// An interval of one device property over which the criterion holds.
#[derive(Clone, Debug, Serialize)]
pub struct Tolerance {
    /// The design value (physical unit of the property).
    pub design: f64,
    /// Lowest value meeting the criterion.
    pub lo: f64,
    /// Highest value meeting the criterion.
    pub hi: f64,
    /// (lo/design − 1) in %.
    pub lo_pct: f64,
    /// (hi/design − 1) in %.
    pub hi_pct: f64,
    /// The search stopped at its bound, not at a failure: the range is wider.
    pub lo_at_search_bound: bool,
    /// As `lo_at_search_bound`, upwards.
    pub hi_at_search_bound: bool,
}

/// The half-value bandwidth of the damping coefficient for one mode (dissertation §8).
#[derive(Clone, Debug, Serialize)]
pub struct HalfValueBandwidth {
    /// Mode.
    pub mode: usize,
    /// The peak ζ over the damping coefficient, other parameters fixed.
    pub peak_zeta: f64,
    /// The coefficient at the peak, N·s/m.
    pub peak_damping_n_s_per_m: f64,
    /// The coefficient below the peak where ζ is half the peak, N·s/m.
    pub lo_n_s_per_m: Option<f64>,
    /// The coefficient above the peak where ζ is half the peak, N·s/m.
    pub hi_n_s_per_m: Option<f64>,
    /// hi − lo, N·s/m.
    pub bandwidth_n_s_per_m: Option<f64>,
}

/// The sensitivity of the design.
#[derive(Clone, Debug, Serialize)]
pub struct Sensitivity {
    /// What "still works" means: "requirement" (ζ_req) or "90% of design" (no requirement).
    pub criterion: &'static str,
    /// The ζ every target mode must keep in every scenario.
    pub criterion_zeta: f64,
    /// Spring rate range (N/m) with M and C fixed (TMD).
    pub detuning_stiffness_n_per_m: Option<Tolerance>,
    /// The same range as ν at nominal tension (TMD).
    pub detuning_freq_ratio: Option<Tolerance>,
    /// Damping coefficient range (N·s/m), every scenario's coefficient scaled together.
    pub damping_n_s_per_m: Option<Tolerance>,
    /// Half-value bandwidths of the damping coefficient, nominal tension, target cable modes.
    pub half_value_bandwidth: Vec<HalfValueBandwidth>,
}

/// Loads of one mode at the design amplitude.
#[derive(Clone, Debug, Serialize)]
pub struct ModeLoad {
    /// Mode.
    pub number: usize,
    /// Frequency, Hz (Im S·ω0/2π).
    pub freq_hz: f64,
    /// |v(x_d)| over the antinode amplitude.
    pub participation: f64,
    /// Cable amplitude at the device, m.
    pub amplitude_at_device_m: f64,
    /// Damper stroke amplitude |1 − β|·amplitude (TMD) or the amplitude (viscous), m.
    pub stroke_m: f64,
    /// TMD mass amplitude |β|·amplitude, m.
    pub mass_amplitude_m: Option<f64>,
    /// Peak stroke velocity, m/s.
    pub stroke_velocity_m_s: f64,
    /// Peak damper force C·ω·stroke, N.
    pub damper_force_n: f64,
    /// Peak spring force K·stroke, N (TMD).
    pub spring_force_n: Option<f64>,
}

/// Loads for sizing the hardware (nominal tension).
#[derive(Clone, Debug, Serialize)]
pub struct Loads {
    /// Cable amplitude at the antinode, m (each mode taken alone).
    pub design_amplitude_m: f64,
    /// The mode the MR element is sized on (the first target cable mode).
    pub reference_mode: usize,
    /// Per target cable mode.
    pub per_mode: Vec<ModeLoad>,
    /// Largest stroke, m.
    pub stroke_m: f64,
    /// Largest damper force, N.
    pub damper_force_n: f64,
    /// Largest spring force, N (TMD).
    pub spring_force_n: Option<f64>,
    /// Largest TMD mass amplitude, m (clearance).
    pub mass_amplitude_m: Option<f64>,
}

/// The MR element in one scenario.
#[derive(Clone, Debug, Serialize)]
pub struct MrScenario {
    /// Scenario index.
    pub scenario: usize,
    /// Tension factor.
    pub tension_factor: f64,
    /// The equivalent viscous coefficient the element must provide, N·s/m.
    pub equivalent_n_s_per_m: f64,
    /// Frequency of the reference mode, Hz.
    pub freq_hz: f64,
    /// Stroke amplitude X, m.
    pub stroke_m: f64,
    /// Yield force F_y = (C_eq − C0)·π·ω·X/4, N (None where C0 alone exceeds C_eq).
    pub yield_force_n: Option<f64>,
    /// Peak force C0·ω·X + F_y, N.
    pub peak_force_n: Option<f64>,
}

/// The MR element (Bingham model, MODEL.md §7).
#[derive(Clone, Debug, Serialize)]
pub struct MrSpec {
    /// Passive viscous part C0, N·s/m.
    pub passive_n_s_per_m: f64,
    /// The mode it is sized on.
    pub reference_mode: usize,
    /// Per scenario: the current schedule in terms of force.
    pub per_scenario: Vec<MrScenario>,
}

/// The forced response at nominal tension (MODEL.md §6).
#[derive(Clone, Debug, Serialize)]
pub struct ForcedSpec {
    /// c̄ = c/(mω0) used.
    pub cable_damping: f64,
    /// Peak |v(L/2)| with the device over the bare peak, first-mode band.
    pub peak_ratio: f64,
    /// Peak frequencies with the device, Hz.
    pub peaks_hz: Vec<f64>,
    /// The bare cable's peak, Hz.
    pub bare_peak_hz: f64,
}

/// The specification of one device.
#[derive(Clone, Debug, Serialize)]
pub struct Spec {
    /// Case name.
    pub case: String,
    /// Case description.
    pub description: Option<String>,
    /// The command that produced it.
    pub command: String,
    /// The cable.
    pub cable: CableSpec,
    /// The criterion, if the case has one.
    pub requirement: Option<RequirementSpec>,
    /// The device.
    pub device: DeviceSpec,
    /// The tension scenarios.
    pub scenarios: Vec<ScenarioSpec>,
    /// Every mode 0..N in every scenario.
    pub modes: Vec<ModeSpec>,
    /// Every target mode meets the requirement in every scenario.
    pub requirement_met: bool,
    /// Smallest ζ − ζ_req over target modes and scenarios.
    pub margin: Option<f64>,
    /// Sensitivity.
    pub sensitivity: Sensitivity,
    /// Loads.
    pub loads: Loads,
    /// The MR element.
    pub mr: MrSpec,
    /// The forced response.
    pub forced_response: ForcedSpec,
    /// What a reviewer should look at.
    pub warnings: Vec<String>,
}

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
    let spectrum = solve_modes(&design.system(sc, s), case.modes);
    case.objective
        .modes
        .iter()
        .map(|&m| listed_root(&spectrum, m).map(zeta_of))
        .collect()
}

/// The smallest margin ζ − `zeta` over target modes and scenarios (−∞ where one is missing).
fn worst_margin(case: &Case, scens: &[Scenario], design: &Design, zeta: f64) -> f64 {
    target_zetas(case, scens, design)
        .iter()
        .flatten()
        .map(|z| z.map_or(f64::NEG_INFINITY, |z| z - zeta))
        .fold(f64::INFINITY, f64::min)
}

/// The interval of factors k ∋ 1 in [lo, hi] with `ok(k) ≥ 0`: outward in 1 % steps, then
/// bisection. None when k = 1 itself fails.
fn factor_interval(ok: impl Fn(f64) -> f64, lo: f64, hi: f64) -> Option<(f64, bool, f64, bool)> {
    if ok(1.0) < 0.0 {
        return None;
    }
    let edge = |bound: f64| -> (f64, bool) {
        let step = if bound < 1.0 { 0.99f64 } else { 1.01 };
        let (mut good, mut k) = (1.0f64, step);
        while (bound < 1.0 && k > bound) || (bound > 1.0 && k < bound) {
            if ok(k) < 0.0 {
                let mut bad = k;
                for _ in 0..30 {
                    let mid = (good * bad).sqrt();
                    if ok(mid) >= 0.0 {
                        good = mid
                    } else {
                        bad = mid
                    }
                }
                return (good, false);
            }
            good = k;
            k *= step;
        }
        (good, true)
    };
    let (a, a_bound) = edge(lo);
    let (b, b_bound) = edge(hi);
    Some((a, a_bound, b, b_bound))
}

fn tolerance(design: f64, interval: (f64, bool, f64, bool), power: i32) -> Tolerance {
    let (a, a_bound, b, b_bound) = interval;
    let (lo, hi) = (design * a.powi(power), design * b.powi(power));
    Tolerance {
        design,
        lo,
        hi,
        lo_pct: 100.0 * (lo / design - 1.0),
        hi_pct: 100.0 * (hi / design - 1.0),
        lo_at_search_bound: a_bound,
        hi_at_search_bound: b_bound,
    }
}

/// ζ of cable mode `mode` in scenario `s` as the damping coefficient scales by k.
fn mode_zeta(case: &Case, sc: &Scenario, design: &Design, s: usize, mode: usize, k: f64) -> f64 {
    let spectrum = solve_modes(&design.damping_scaled(k).system(sc, s), case.modes);
    listed_root(&spectrum, mode).map_or(f64::NAN, zeta_of)
}

fn half_value_bandwidth(
    case: &Case,
    sc: &Scenario,
    design: &Design,
    s: usize,
    mode: usize,
    c_design: f64,
) -> Option<HalfValueBandwidth> {
    let zeta = |k: f64| mode_zeta(case, sc, design, s, mode, k);
    let ks: Vec<f64> = (0..=80)
        .map(|i| 10f64.powf(-2.0 + 4.0 * i as f64 / 80.0))
        .collect();
    let zs: Vec<f64> = ks.iter().map(|&k| zeta(k)).collect();
    let (peak_i, _) = zs
        .iter()
        .enumerate()
        .filter(|(_, z)| z.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    // Golden section on log k around the best sample.
    let k_peak = golden_section_max(
        |x| zeta(x.exp()),
        ks[peak_i.saturating_sub(1)].ln(),
        ks[(peak_i + 1).min(80)].ln(),
        40,
    )
    .exp();
    let peak = zeta(k_peak);
    let half = 0.5 * peak;
    let crossing = |inside: f64, outside: f64| {
        let (mut good, mut bad) = (inside.ln(), outside.ln());
        for _ in 0..40 {
            let mid = 0.5 * (good + bad);
            if zeta(mid.exp()) >= half {
                good = mid
            } else {
                bad = mid
            }
        }
        0.5 * (good + bad)
    };
    let lo = (0..peak_i)
        .rev()
        .find(|&i| zs[i] < half)
        .map(|i| crossing(k_peak, ks[i]).exp() * c_design);
    let hi = (peak_i + 1..ks.len())
        .find(|&i| zs[i] < half)
        .map(|i| crossing(k_peak, ks[i]).exp() * c_design);
    Some(HalfValueBandwidth {
        mode,
        peak_zeta: peak,
        peak_damping_n_s_per_m: k_peak * c_design,
        lo_n_s_per_m: lo,
        hi_n_s_per_m: hi,
        bandwidth_n_s_per_m: lo.zip(hi).map(|(l, h)| h - l),
    })
}

/// Loads of cable mode `mode` of `sys` at antinode amplitude `amplitude`.
#[allow(clippy::too_many_arguments)]
fn mode_load(
    sys: &System<f64>,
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
    let stroke = beta.map_or(at_device, |b| (Complex::one() - b).abs() * at_device);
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

/// The specification of `design` for `case` (a cable id for whole-bridge schedules).
pub fn build_spec(
    case: &Case,
    design: &Design,
    command: &str,
    id: Option<String>,
) -> Result<Spec, SpecError> {
    let cable = *case
        .cable
        .physical()
        .ok_or_else(|| SpecError::NotPhysical(case.name.clone()))?;
    let scens = scenarios(case);
    let nominal = nominal_scenario(&scens);
    let omega0 = |s: usize| {
        scens[s]
            .omega0_rad_s
            .unwrap_or_else(|| cable.omega0_rad_s())
    };
    let hz = |s: usize, f: f64| f * omega0(s) / (2.0 * PI);
    let req = case.requirement;
    let mut warnings = Vec::new();

    let systems: Vec<System<f64>> = scens
        .iter()
        .enumerate()
        .map(|(i, sc)| design.system(sc, i))
        .collect();
    let spectra: Vec<Spectrum> = systems
        .iter()
        .map(|sys| solve_modes(sys, case.modes))
        .collect();

    // Modes 0..N in every scenario.
    let mut modes = Vec::new();
    let mut weak_untargeted = Vec::new();
    for (i, spectrum) in spectra.iter().enumerate() {
        if !spectrum.verified {
            warnings.push(format!(
                "scenario {i} (tension × {}): the root finder could not verify every mode",
                scens[i].factor
            ));
        }
        let has_damper = case.device == DeviceKind::Tmd;
        for number in (if has_damper { 0 } else { 1 })..=case.modes {
            let m = if number == 0 {
                spectrum.damper()
            } else {
                spectrum.cable(number)
            };
            // Modes the device cannot reach (a node at the device) have ζ at rounding level.
            let zeta = m
                .and_then(|m| m.zeta())
                .map(|z| if z.abs() < 1e-12 { 0.0 } else { z });
            let targeted = case.objective.modes.contains(&number);
            let required = req.filter(|_| targeted).map(|r| r.zeta);
            let margin = required.zip(zeta).map(|(r, z)| z - r);
            if let (false, Some(r), Some(z)) = (targeted, req, zeta)
                && number > 0
                && z < r.zeta
                && i == nominal
            {
                weak_untargeted.push(format!(
                    "{number} ({:.3} %, Sc {:.1})",
                    100.0 * z,
                    cable.scruton(z, case.air_density)
                ));
            }
            modes.push(ModeSpec {
                number,
                scenario: i,
                tension_factor: scens[i].factor,
                targeted,
                freq_hz: m.and_then(|m| m.freq()).map(|f| hz(i, f)),
                zeta,
                scruton: zeta.map(|z| cable.scruton(z, case.air_density)),
                required_zeta: required,
                margin,
                pass: margin.map(|m| m >= 0.0).or(required.map(|_| false)),
                status: m.map_or("missing", |m| m.status.name()),
            });
        }
    }
    if let (false, Some(r)) = (weak_untargeted.is_empty(), req) {
        warnings.push(format!(
            "mode{} {} below ζ_req = {:.3} %: check that {} not prone to rain-wind vibration",
            if weak_untargeted.len() > 1 { "s" } else { "" },
            weak_untargeted.join(", ")
                + if weak_untargeted.len() > 1 {
                    " are not targets and"
                } else {
                    " is not a target and"
                },
            100.0 * r.zeta,
            if weak_untargeted.len() > 1 {
                "they are"
            } else {
                "it is"
            },
        ));
    }
    let targeted: Vec<&ModeSpec> = modes.iter().filter(|m| m.targeted).collect();
    let margin = req.map(|_| {
        targeted
            .iter()
            .map(|m| m.margin.unwrap_or(f64::NEG_INFINITY))
            .fold(f64::INFINITY, f64::min)
    });
    let requirement_met = margin.is_none_or(|m| m >= 0.0);

    // Sensitivity.
    let weakest = targeted
        .iter()
        .map(|m| m.zeta.unwrap_or(0.0))
        .fold(f64::INFINITY, f64::min);
    let (criterion, criterion_zeta) = match req {
        Some(r) => ("requirement", r.zeta),
        None => ("90% of design", 0.9 * weakest),
    };
    let at = |s: usize| physical(case, design, s).expect("a physical cable has physical values");
    let built = at(nominal);
    let c_nominal = built.damping_n_s_per_m;
    let stiffness = built.stiffness_n_per_m;
    let (detuning_k, detuning_nu) = match stiffness {
        Some(k) => {
            let interval = factor_interval(
                |k| worst_margin(case, &scens, &design.detuned(k), criterion_zeta),
                0.5,
                2.0,
            );
            if interval.is_none() {
                warnings.push(
                    "the design does not meet the criterion itself: no detuning tolerance".into(),
                );
            }
            (
                interval.map(|iv| tolerance(k, iv, 2)),
                interval.map(|iv| tolerance(design.freq_ratio().expect("a TMD has ν"), iv, 1)),
            )
        }
        None => (None, None),
    };
    let damping_tol = factor_interval(
        |k| worst_margin(case, &scens, &design.damping_scaled(k), criterion_zeta),
        0.02,
        50.0,
    )
    .map(|iv| tolerance(c_nominal, iv, 1));
    if margin.is_some_and(|m| (0.0..1e-4).contains(&m)) {
        warnings.push(
            "the design sits on the requirement (margin below 0.01 pp, as a min-mass optimum does): any change of spring rate or damping breaks it; design for a margin (a higher Scruton number) before fabrication".into(),
        );
    } else if let Some(t) = &detuning_k
        && t.lo_pct.abs().min(t.hi_pct.abs()) < 5.0
    {
        warnings.push(format!(
            "the spring rate tolerance is {:+.1} % / {:+.1} %: plan for tuning the TMD on site",
            t.lo_pct, t.hi_pct
        ));
    }
    let half_value_bandwidth = case
        .objective
        .modes
        .iter()
        .filter(|&&m| m > 0)
        .filter_map(|&m| half_value_bandwidth(case, &scens[nominal], design, nominal, m, c_nominal))
        .collect();

    // Loads at the design amplitude, nominal tension.
    let amplitude = case.spec.design_amplitude_m.unwrap_or(cable.diameter_m);
    let reference_mode = case
        .objective
        .modes
        .iter()
        .copied()
        .filter(|&m| m > 0)
        .min()
        .unwrap_or(1);
    let mut load_modes: Vec<usize> = case
        .objective
        .modes
        .iter()
        .copied()
        .filter(|&m| m > 0)
        .collect();
    if load_modes.is_empty() {
        load_modes.push(reference_mode);
    }
    let per_mode: Vec<ModeLoad> = load_modes
        .iter()
        .filter_map(|&m| {
            mode_load(
                &systems[nominal],
                &spectra[nominal],
                m,
                amplitude,
                omega0(nominal),
                c_nominal,
                stiffness,
            )
        })
        .collect();
    let max_of = |f: &dyn Fn(&ModeLoad) -> f64| per_mode.iter().map(f).fold(0.0, f64::max);
    let loads = Loads {
        design_amplitude_m: amplitude,
        reference_mode,
        stroke_m: max_of(&|l| l.stroke_m),
        damper_force_n: max_of(&|l| l.damper_force_n),
        spring_force_n: stiffness.map(|_| max_of(&|l| l.spring_force_n.unwrap_or(0.0))),
        mass_amplitude_m: stiffness.map(|_| max_of(&|l| l.mass_amplitude_m.unwrap_or(0.0))),
        per_mode,
    };

    // The MR element per scenario, sized on the reference mode.
    let c0 = case.spec.mr_passive_n_s_per_m;
    let mut per_scenario = Vec::new();
    for (i, (sys, spectrum)) in systems.iter().zip(&spectra).enumerate() {
        let c_eq = at(i).damping_n_s_per_m;
        let Some(load) = mode_load(
            sys,
            spectrum,
            reference_mode,
            amplitude,
            omega0(i),
            c_eq,
            stiffness,
        ) else {
            continue;
        };
        let omega = 2.0 * PI * load.freq_hz;
        let yield_force = (c_eq >= c0).then(|| (c_eq - c0) * PI * omega * load.stroke_m / 4.0);
        if yield_force.is_none() {
            warnings.push(format!(
                "scenario {i}: the MR element's passive part C0 = {c0} N·s/m exceeds the required {c_eq:.1} N·s/m; choose a smaller element"
            ));
        }
        per_scenario.push(MrScenario {
            scenario: i,
            tension_factor: scens[i].factor,
            equivalent_n_s_per_m: c_eq,
            freq_hz: load.freq_hz,
            stroke_m: load.stroke_m,
            yield_force_n: yield_force,
            peak_force_n: yield_force.map(|f| c0 * omega * load.stroke_m + f),
        });
    }

    let forced = first_mode_response(&systems[nominal], case.spec.cable_damping);
    let forced_response = ForcedSpec {
        cable_damping: case.spec.cable_damping,
        peak_ratio: forced.peak_ratio,
        peaks_hz: forced.peaks.iter().map(|p| hz(nominal, p.freq)).collect(),
        bare_peak_hz: hz(nominal, forced.bare.freq),
    };

    let device = DeviceSpec {
        kind: match case.device {
            DeviceKind::Tmd => "tmd",
            DeviceKind::Viscous => "viscous",
        },
        position_m: design.position * cable.length_m,
        position: design.position,
        mass_kg: built.mass_kg,
        stiffness_n_per_m: stiffness,
        damping_n_s_per_m: c_nominal,
        frequency_hz: built.frequency_hz,
        damping_ratio: design.eta(nominal),
        mass_ratio: design.mass_ratio(),
        freq_ratio: design.freq_ratio(),
        viscous_coef: design.var(VarName::ViscousCoef, None),
    };
    let scenario_specs = scens
        .iter()
        .enumerate()
        .map(|(i, sc)| ScenarioSpec {
            index: i,
            tension_factor: sc.factor,
            tension_n: cable.tension_n * sc.factor,
            lambda2: sc.lambda2,
            omega0_rad_s: omega0(i),
            damping_n_s_per_m: at(i).damping_n_s_per_m,
            verified: spectra[i].verified,
        })
        .collect();
    Ok(Spec {
        case: case.name.clone(),
        description: case.description.clone(),
        command: command.to_string(),
        cable: CableSpec {
            id,
            length_m: cable.length_m,
            mass_per_m: cable.mass_per_m,
            tension_n: cable.tension_n,
            diameter_m: cable.diameter_m,
            lambda2: cable.lambda2(),
            omega0_rad_s: cable.omega0_rad_s(),
            axial_stiffness_n: cable.axial_stiffness_n,
            inclination_deg: cable.inclination_deg,
            sag_m: cable.sag_m(),
            bare_freq_hz: cable.bare_frequencies_hz(case.modes),
            mass_parameter: cable.mass_parameter(case.air_density),
        },
        requirement: req.map(|r| RequirementSpec {
            scruton: r.scruton,
            zeta: r.zeta,
            air_density: case.air_density,
        }),
        device,
        scenarios: scenario_specs,
        modes,
        requirement_met,
        margin,
        sensitivity: Sensitivity {
            criterion,
            criterion_zeta,
            detuning_stiffness_n_per_m: detuning_k,
            detuning_freq_ratio: detuning_nu,
            damping_n_s_per_m: damping_tol,
            half_value_bandwidth,
        },
        loads,
        mr: MrSpec {
            passive_n_s_per_m: c0,
            reference_mode,
            per_scenario,
        },
        forced_response,
        warnings,
    })
}

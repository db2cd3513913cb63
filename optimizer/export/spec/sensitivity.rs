//! The sensitivity part of a specification: the spring-rate and damping-coefficient ranges
//! over which the design still meets its criterion, and the half-value bandwidth of the
//! damping coefficient (dissertation §8.3); the same for every device of a device list.

use super::modes::target_zetas;
use super::{
    Context, DeviceSensitivity, HalfValueBandwidth, ListSensitivity, Sensitivity, Tolerance,
};
use crate::case::Case;
use crate::case::VarName;
use crate::numerics::golden_section_max;
use crate::refine::list::ListProblem;
use crate::refine::{Design, Scenario, listed_root, zeta_of};
use crate::roots::solve_modes;
use rayon::prelude::*;
use std::collections::BTreeMap;

/// The sensitivity of the design: its criterion (the requirement, or 90 % of the `weakest`
/// target mode), the tolerances and the bandwidths; warnings for a design on its limit.
pub(super) fn sensitivity(
    ctx: &Context,
    weakest: f64,
    margin: Option<f64>,
    warnings: &mut Vec<String>,
) -> Sensitivity {
    let (case, design, scens, nominal) = (ctx.case, ctx.design, &ctx.scens, ctx.nominal);
    let (criterion, criterion_zeta) = match case.file.requirement {
        Some(r) => ("requirement", r.zeta),
        None => ("90% of design", 0.9 * weakest),
    };
    let built = ctx.built(nominal);
    let c_nominal = built.damping_n_s_per_m;
    let (detuning_k, detuning_nu) = match built.stiffness_n_per_m {
        Some(k) => {
            let interval = factor_interval(
                |k| worst_margin(case, scens, &design.detuned(k), criterion_zeta),
                (0.5, 2.0),
                0.01,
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
        |k| worst_margin(case, scens, &design.damping_scaled(k), criterion_zeta),
        (0.02, 50.0),
        0.01,
    )
    .map(|iv| tolerance(c_nominal, iv, 1));
    let springs: Vec<(String, &Tolerance)> = detuning_k
        .iter()
        .map(|t| ("the spring rate tolerance".to_string(), t))
        .collect();
    margin_warnings(margin, &springs, warnings);
    let half_value_bandwidth = case
        .file
        .objective
        .modes
        .iter()
        .filter(|&&m| m > 0)
        .filter_map(|&m| {
            let zeta = |k: f64| mode_zeta(case, &scens[nominal], design, nominal, m, k);
            half_value_bandwidth(zeta, m, c_nominal)
        })
        .collect();
    Sensitivity {
        criterion,
        criterion_zeta,
        detuning_stiffness_n_per_m: detuning_k,
        detuning_freq_ratio: detuning_nu,
        damping_n_s_per_m: damping_tol,
        half_value_bandwidth,
    }
}

/// The warnings of a design's tolerances: one that sits on its requirement, else each
/// spring rate (`(what, range)`) tighter than 5 % either way.
fn margin_warnings(
    margin: Option<f64>,
    springs: &[(String, &Tolerance)],
    warnings: &mut Vec<String>,
) {
    if margin.is_some_and(|m| (0.0..1e-4).contains(&m)) {
        warnings.push(
            "the design sits on the requirement (margin below 0.01 pp, as a min-mass optimum does): any change of spring rate or damping breaks it; design for a margin (a higher Scruton number) before fabrication".into(),
        );
        return;
    }
    for (what, t) in springs {
        if t.lo_pct.abs().min(t.hi_pct.abs()) < 5.0 {
            warnings.push(format!(
                "{what} is {:+.1} % / {:+.1} %: plan for tuning the TMD on site",
                t.lo_pct, t.hi_pct
            ));
        }
    }
}

/// The outward step of a device list's tolerance search (5 %: each step is a verified solve
/// of every scenario of the whole system, where one device's is a closed form).
const LIST_STEP: f64 = 0.05;

/// The sensitivity of a device list's design `values` (per device, at the nominal tension):
/// for each device, the range of its spring rate (a TMD's or tuned inerter's, its mass or
/// inertance and its dashpot fixed: ν·k with η/k; a spring's own) and of its damping
/// coefficient (η or ξ_v, every scenario's together) over which every listed mode keeps the
/// criterion in every scenario, every other device at its design, by the verified solver;
/// in physical units where `physical` (each device's [`DeviceDoc::physical`]) gives them,
/// with the half-value bandwidth of each dashpot in the listed cable modes at the nominal
/// tension `nominal`. The criterion is the requirement, or 90 % of the design's `weakest`
/// listed mode.
pub(super) fn list_sensitivity(
    problem: &ListProblem,
    values: &[Vec<f64>],
    physical: &[Option<&BTreeMap<String, f64>>],
    (weakest, margin, nominal): (f64, Option<f64>, usize),
    warnings: &mut Vec<String>,
) -> ListSensitivity {
    let case = problem.case;
    let (criterion, criterion_zeta) = match case.requirement {
        Some(r) => ("requirement", r.zeta),
        None => ("90% of design", 0.9 * weakest),
    };
    let worst = |v: &[Vec<f64>]| {
        problem
            .evaluate_values(v.to_vec(), true)
            .map_or(f64::NEG_INFINITY, |e| e.margin(criterion_zeta))
    };
    // Each device alone off its design, the devices in parallel.
    let per_device: Vec<(DeviceSensitivity, bool)> = (0..case.devices.len())
        .into_par_iter()
        .map(|d| device_sensitivity(problem, values, physical[d], d, &worst, nominal))
        .collect();
    if per_device.iter().any(|(_, unmet)| *unmet) {
        warnings.push("the design does not meet the criterion itself: no tolerance range".into());
    }
    let devices: Vec<DeviceSensitivity> = per_device.into_iter().map(|(d, _)| d).collect();
    let springs: Vec<(String, &Tolerance)> = devices
        .iter()
        .filter_map(|d| {
            let k = d
                .ranges
                .get("stiffness_n_per_m")
                .or(d.ranges.get("stiffness"))?;
            Some((format!("device {}'s spring rate tolerance", d.device), k))
        })
        .collect();
    margin_warnings(margin, &springs, warnings);
    ListSensitivity {
        criterion,
        criterion_zeta,
        devices,
    }
}

/// Device `d`'s ranges and bandwidths ([`list_sensitivity`]) by the worst margin `worst` of a
/// design's values, and whether a search found the design itself short of the criterion.
fn device_sensitivity(
    problem: &ListProblem,
    values: &[Vec<f64>],
    physical: Option<&BTreeMap<String, f64>>,
    d: usize,
    worst: &(impl Fn(&[Vec<f64>]) -> f64 + Sync),
    nominal: usize,
) -> (DeviceSensitivity, bool) {
    let t = &problem.case.devices[d];
    let at = |name: VarName| {
        t.params
            .iter()
            .position(|(n, _)| *n == name)
            .filter(|&i| values[d][i] != 0.0 && values[d][i].is_finite())
    };
    let phys = |key: &str| physical.and_then(|p| p.get(key).copied());
    // Each parameter `i` of the device scaled by its power of k.
    let scaled = |k: f64, moves: &[(usize, i32)]| {
        let mut v = values.to_vec();
        for &(i, power) in moves {
            v[d][i] *= k.powi(power);
        }
        v
    };
    let mut unmet = false;
    let mut interval = |moves: &[(usize, i32)], lo: f64, hi: f64| {
        let iv = factor_interval(|k| worst(&scaled(k, moves)), (lo, hi), LIST_STEP);
        unmet |= iv.is_none();
        iv
    };
    let mut ranges = BTreeMap::new();
    let mut put = |key: &str, design: Option<f64>, iv: Option<(f64, bool, f64, bool)>, power| {
        if let (Some(x), Some(iv)) = (design, iv) {
            ranges.insert(key.to_string(), tolerance(x, iv, power));
        }
    };
    let (nu, eta) = (at(VarName::FreqRatio), at(VarName::DampingRatio));
    if let (Some(nu), Some(eta)) = (nu, eta) {
        let iv = interval(&[(nu, 1), (eta, -1)], 0.5, 2.0);
        put("freq_ratio", Some(values[d][nu]), iv, 1);
        put("stiffness_n_per_m", phys("stiffness_n_per_m"), iv, 2);
    }
    if let Some(k) = at(VarName::Stiffness) {
        let iv = interval(&[(k, 1)], 0.25, 4.0);
        put("stiffness", Some(values[d][k]), iv, 1);
        put("stiffness_n_per_m", phys("stiffness_n_per_m"), iv, 1);
    }
    let dashpot = eta.or(at(VarName::ViscousCoef));
    let mut bandwidths = Vec::new();
    if let Some(c) = dashpot {
        let iv = interval(&[(c, 1)], 0.02, 50.0);
        put(t.params[c].0.key(), Some(values[d][c]), iv, 1);
        let c_design = phys("damping_n_s_per_m");
        put("damping_n_s_per_m", c_design, iv, 1);
        if let Some(c_design) = c_design {
            let modes: Vec<usize> = problem.case.objective.cable_modes().collect();
            bandwidths = modes
                .par_iter()
                .filter_map(|&mode| {
                    let zeta = |k: f64| {
                        problem
                            .mode_zeta(&scaled(k, &[(c, 1)]), nominal, mode)
                            .unwrap_or(f64::NAN)
                    };
                    half_value_bandwidth(zeta, mode, c_design)
                })
                .collect();
        }
    }
    let sensitivity = DeviceSensitivity {
        device: d,
        kind: t.kind,
        ranges,
        half_value_bandwidth: bandwidths,
    };
    (sensitivity, unmet)
}

/// The smallest margin ζ − `zeta` over target modes and scenarios (−∞ where one is missing).
fn worst_margin(case: &Case, scens: &[Scenario], design: &Design, zeta: f64) -> f64 {
    target_zetas(case, scens, design)
        .iter()
        .flatten()
        .map(|z| z.map_or(f64::NEG_INFINITY, |z| z - zeta))
        .fold(f64::INFINITY, f64::min)
}

/// The interval of factors k ∋ 1 in [lo, hi] with `ok(k) ≥ 0`: outward in steps of
/// `step` − 1 (0.01: 1 %), then bisection. None when k = 1 itself fails.
pub(super) fn factor_interval(
    ok: impl Fn(f64) -> f64,
    (lo, hi): (f64, f64),
    step: f64,
) -> Option<(f64, bool, f64, bool)> {
    if ok(1.0) < 0.0 {
        return None;
    }
    let edge = |bound: f64| -> (f64, bool) {
        let step = if bound < 1.0 { 1.0 - step } else { 1.0 + step };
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

pub(super) fn tolerance(design: f64, interval: (f64, bool, f64, bool), power: i32) -> Tolerance {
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
    let spectrum = solve_modes(&design.damping_scaled(k).system(sc, s), case.file.modes);
    listed_root(&spectrum, mode).map_or(f64::NAN, zeta_of)
}

/// The half-value bandwidth of mode `mode` from its ζ as the damping coefficient `c_design`
/// (N·s/m) scales by k, the other parameters fixed: the peak over k in 0.01..100 (81 samples,
/// then golden section on ln k), the crossings of half the peak by bisection.
pub(super) fn half_value_bandwidth(
    zeta: impl Fn(f64) -> f64,
    mode: usize,
    c_design: f64,
) -> Option<HalfValueBandwidth> {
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

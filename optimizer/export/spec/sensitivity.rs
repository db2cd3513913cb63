//! The sensitivity part of a specification: the spring-rate and damping-coefficient ranges
//! over which the design still meets its criterion, and the half-value bandwidth of the
//! damping coefficient (dissertation §8.3).

use super::modes::target_zetas;
use super::{Context, HalfValueBandwidth, Sensitivity, Tolerance};
use crate::case::Case;
use crate::numerics::golden_section_max;
use crate::refine::{Design, Scenario, listed_root, zeta_of};
use crate::roots::solve_modes;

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
        |k| worst_margin(case, scens, &design.damping_scaled(k), criterion_zeta),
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
        .file
        .objective
        .modes
        .iter()
        .filter(|&&m| m > 0)
        .filter_map(|&m| half_value_bandwidth(case, &scens[nominal], design, nominal, m, c_nominal))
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
    let spectrum = solve_modes(&design.damping_scaled(k).system(sc, s), case.file.modes);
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

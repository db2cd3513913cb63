//! The figures of a design, as data for `plots`: the forced response (Fig. 6-3 style), the root
//! locus (Fig. 6-2 style) and the design curves (Fig. 5-13 style).

use super::plots::{Figure, Legend, Series, Style};
use super::result::physical;
use super::spec::listed_zetas;
use crate::case::Case;
use crate::model::ClosedKind;
use crate::model::forced::{FirstModeResponse, Response, first_mode_response, midspan_response};
use crate::model::{Closed, Device};
use crate::refine::{Design, nominal_scenario, scenarios};
use crate::roots::{Spectrum, solve_modes};
use rayon::prelude::*;

/// Stations of a response curve over the first-mode band.
const CURVE_POINTS: usize = 600;

/// The sampled response curve: (ω/ω0, |v(L/2)| with the device, |v(L/2)| of the bare cable).
pub fn response_curve(
    system: &impl Response,
    cable_damping: f64,
    band: (f64, f64),
) -> Vec<(f64, f64, f64)> {
    let bare = Closed::new(system.cable_model(), Device::None, 0.5);
    (0..=CURVE_POINTS)
        .map(|i| {
            let w = band.0 + (band.1 - band.0) * i as f64 / CURVE_POINTS as f64;
            (
                w,
                system.midspan(w, cable_damping).abs(),
                midspan_response(&bare, w, cable_damping).abs(),
            )
        })
        .collect()
}

/// The forced-response figure and its summary.
pub fn forced_response(
    system: &impl Response,
    cable_damping: f64,
) -> (Figure, FirstModeResponse, Vec<(f64, f64, f64)>) {
    let summary = first_mode_response(system, cable_damping);
    let mut curve = response_curve(system, cable_damping, summary.band);
    // Put the exact peaks on the curve so the plot shows their true height.
    let bare_system = Closed::new(system.cable_model(), Device::None, 0.5);
    for p in &summary.peaks {
        curve.push((
            p.freq,
            p.amplitude,
            midspan_response(&bare_system, p.freq, cable_damping).abs(),
        ));
    }
    curve.push((
        summary.bare.freq,
        system.midspan(summary.bare.freq, cable_damping).abs(),
        summary.bare.amplitude,
    ));
    curve.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut figure = Figure::new(
        format!(
            "Mid-span response to a uniform harmonic load (peak ratio {:.1} %, c̄ = {cable_damping})",
            100.0 * summary.peak_ratio
        ),
        "ω/ω0",
        "|v(L/2)| / (fL²/T)",
    );
    figure.log_y = true;
    figure.series.push(Series::new(
        "bare cable",
        curve.iter().map(|c| (c.0, c.2)).collect(),
        Style::Line,
    ));
    figure.series.push(Series::new(
        "with the device",
        curve.iter().map(|c| (c.0, c.1)).collect(),
        Style::Line,
    ));
    (figure, summary, curve)
}

/// ζ of each target mode in the nominal scenario for a family of designs: one series per mode.
fn zeta_series(
    case: &Case,
    design_at: impl Fn(f64) -> Design + Sync,
    xs: &[f64],
    x_of: impl Fn(f64) -> f64,
) -> Vec<Series> {
    let scens = scenarios(case);
    let nominal = nominal_scenario(&scens);
    let sc = scens[nominal];
    let zetas: Vec<Vec<Option<f64>>> = xs
        .par_iter()
        .map(|&x| listed_zetas(case, &sc, &design_at(x), nominal))
        .collect();
    case.file
        .objective
        .modes
        .iter()
        .enumerate()
        .map(|(k, &m)| {
            let points = xs
                .iter()
                .zip(&zetas)
                .filter_map(|(&x, z)| z[k].map(|z| (x_of(x), 100.0 * z)))
                .collect();
            let name = if m == 0 {
                "damper mode".to_string()
            } else {
                format!("mode {m}")
            };
            Series::new(name, points, Style::Line)
        })
        .collect()
}

/// The requirement line and the design marker of a design-curve figure.
fn marks(figure: &mut Figure, case: &Case, x_design: f64, x_range: (f64, f64)) {
    // The damper mode of a TMD runs to over-damping: keep the cable modes readable.
    let cable_top = figure
        .series
        .iter()
        .filter(|s| s.name != "damper mode")
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0, f64::max);
    let req = case.file.requirement.map_or(0.0, |r| 100.0 * r.zeta);
    let top = 2.0 * cable_top.max(req);
    if figure
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .any(|p| p.1 > top)
    {
        figure.y_max = Some(top);
    }
    if let Some(r) = case.file.requirement {
        figure.series.push(Series::new(
            format!("requirement ζ = {:.2} %", 100.0 * r.zeta),
            vec![(x_range.0, 100.0 * r.zeta), (x_range.1, 100.0 * r.zeta)],
            Style::Dashed,
        ));
    }
    figure.series.push(Series::new(
        "design",
        vec![(x_design, 0.0), (x_design, top)],
        Style::Dashed,
    ));
}

fn log_space(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

fn lin_space(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The design curves (Fig. 5-13 style): ζ of the target modes against the damping ratio
/// (η of a TMD, ξ_v of a dashpot; the coefficient C scales with it), the frequency ratio
/// (TMD: spring rate, M and C fixed) and the position, each with the others at the design.
/// `(file stem, figure)` pairs.
pub fn design_curves(case: &Case, design: &Design) -> Vec<(&'static str, Figure)> {
    let mut out = Vec::new();
    let nominal = nominal_scenario(&scenarios(case));
    let ratio = design.damping_ratio(nominal);
    let axis = match design.kind() {
        ClosedKind::Tmd => "η = C/(2M·ω_d)",
        ClosedKind::Viscous => "ξ_v = C/(2mL·ω0)",
    };
    let title = match physical(case, design, nominal) {
        Some(p) => format!(
            "Modal damping against the damping ratio (design: C = {:.0} N·s/m)",
            p.damping_n_s_per_m
        ),
        None => "Modal damping against the damping ratio".to_string(),
    };
    let ks = log_space(0.05, 20.0, 61);
    let mut fig = Figure::new(title, axis, "ζ (%)");
    fig.log_x = true;
    fig.series = zeta_series(case, |k| design.damping_scaled(k), &ks, |k| k * ratio);
    marks(&mut fig, case, ratio, (0.05 * ratio, 20.0 * ratio));
    out.push(("design-damping", fig));

    if let Some(nu) = design.freq_ratio() {
        let ks = lin_space(0.75, 1.25, 61);
        let mut fig = Figure::new(
            "Modal damping against the tuning (spring rate varied, M and C fixed)",
            "ν = ω_d/ω0",
            "ζ (%)",
        );
        fig.series = zeta_series(case, |k| design.detuned(k), &ks, |k| k * nu);
        marks(&mut fig, case, nu, (0.75 * nu, 1.25 * nu));
        out.push(("design-frequency", fig));
    }

    let (lo, hi) = match case.device {
        ClosedKind::Tmd => (0.02, 0.98),
        ClosedKind::Viscous => (0.002, 0.2),
    };
    let rs = lin_space(lo, hi, 73);
    let mut fig = Figure::new("Modal damping against the device position", "x/L", "ζ (%)");
    fig.series = zeta_series(case, |r| design.at_position(r), &rs, |r| r);
    marks(&mut fig, case, design.position, (lo, hi));
    out.push(("design-position", fig));
    out
}

/// The root locus (Fig. 6-2 style): every mode's root as the damping coefficient runs from a
/// hundredth to a hundred times the design's, with the bare cable's and the design's roots.
pub fn root_locus(case: &Case, design: &Design) -> Figure {
    let scens = scenarios(case);
    let nominal = nominal_scenario(&scens);
    let sc = scens[nominal];
    let ks = log_space(0.01, 100.0, 61);
    let spectra: Vec<Spectrum> = ks
        .par_iter()
        .map(|&k| {
            solve_modes(
                &design.damping_scaled(k).system(&sc, nominal),
                case.file.modes,
            )
        })
        .collect();
    let mut fig = Figure::new(
        "Root locus as the damping coefficient varies (×0.01 .. ×100)",
        "Re S",
        "Im S = ω/ω0",
    );
    fig.legend = Legend::UpperLeft;
    let has_damper = case.device == ClosedKind::Tmd;
    for number in (if has_damper { 0 } else { 1 })..=case.file.modes {
        let points = spectra
            .iter()
            .filter_map(|sp| {
                if number == 0 {
                    sp.damper()
                } else {
                    sp.cable(number)
                }
            })
            .filter_map(|m| m.s)
            .filter(|s| s.im > 1e-9)
            .map(|s| (s.re, s.im))
            .collect::<Vec<_>>();
        if points.len() > 1 {
            let name = if number == 0 {
                "damper mode".to_string()
            } else {
                format!("mode {number}")
            };
            fig.series.push(Series::new(name, points, Style::Line));
        }
    }
    let bare = crate::model::bare_modes(&sc.model(), case.file.modes);
    fig.series.push(Series::new(
        "bare cable",
        bare.iter().map(|m| (0.0, m.freq)).collect(),
        Style::Circles,
    ));
    let design_roots = solve_modes(&design.system(&sc, nominal), case.file.modes);
    fig.series.push(Series::new(
        "design",
        design_roots
            .modes
            .iter()
            .filter_map(|m| m.s)
            .filter(|s| s.im > 1e-9)
            .map(|s| (s.re, s.im))
            .collect(),
        Style::Crosses,
    ));
    fig
}

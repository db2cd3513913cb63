//! The figures of a design, as data for `plots`: the forced response (Fig. 6-3 style), the root
//! locus (Fig. 6-2 style) and the design curves (Fig. 5-13 style).

use super::plots::{Figure, Series, Style};
use crate::model::Device;
use crate::model::System;
use crate::model::forced::{FirstModeResponse, first_mode_response, midspan_response};

/// Stations of a response curve over the first-mode band.
const CURVE_POINTS: usize = 600;

/// The sampled response curve: (ω/ω0, |v(L/2)| with the device, |v(L/2)| of the bare cable).
pub fn response_curve(
    system: &System<f64>,
    cable_damping: f64,
    band: (f64, f64),
) -> Vec<(f64, f64, f64)> {
    let bare = System::new(system.model, Device::None, system.position);
    (0..=CURVE_POINTS)
        .map(|i| {
            let w = band.0 + (band.1 - band.0) * i as f64 / CURVE_POINTS as f64;
            (
                w,
                midspan_response(system, w, cable_damping).abs(),
                midspan_response(&bare, w, cable_damping).abs(),
            )
        })
        .collect()
}

/// The forced-response figure and its summary.
pub fn forced_response(
    system: &System<f64>,
    cable_damping: f64,
) -> (Figure, FirstModeResponse, Vec<(f64, f64, f64)>) {
    let summary = first_mode_response(system, cable_damping);
    let mut curve = response_curve(system, cable_damping, summary.band);
    // Put the exact peaks on the curve so the plot shows their true height.
    let bare_system = System::new(system.model, Device::None, system.position);
    for p in &summary.peaks {
        curve.push((
            p.freq,
            p.amplitude,
            midspan_response(&bare_system, p.freq, cable_damping).abs(),
        ));
    }
    curve.push((
        summary.bare.freq,
        midspan_response(system, summary.bare.freq, cable_damping).abs(),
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

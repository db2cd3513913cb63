//! Modal frequencies and damping from a free decay (docs/model.md §13): a hand-pull or
//! release record, mode by mode.
//!
//! From the release (the record's largest value) on: the modes are the peaks of its spectrum
//! in the band ([`super::signal::decay_spectrum`]); each is isolated by a zero-phase band-pass (which keeps a decay rate,
//! [`super::signal::BandPass::zero_phase`]), and the logarithm of its positive peaks (refined
//! to a sub-sample parabola) is fitted by a line in time: slope −σ = −ζω. The frequency is the
//! mean period of the peaks (the damped frequency), ζ = σ/√(σ² + ω_d²), each with the standard
//! error of its regression. Where the decay is not exponential (a friction or MR element:
//! damping changing with amplitude), windows of consecutive cycles give ζ against amplitude.

use super::record::Record;
use super::signal::{BandPass, decay_spectrum, peaks};
use std::f64::consts::PI;

/// What to identify.
#[derive(Clone, Debug, PartialEq)]
pub struct DecayRequest {
    /// The band searched for modes, Hz (`None`: 0 to 0.4 of the sampling rate).
    pub band_hz: Option<(f64, f64)>,
    /// The most modes reported (the strongest peaks of the spectrum).
    pub modes: usize,
    /// The channel analysed (index into the record's channels).
    pub channel: usize,
}

/// ζ over one window of cycles.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AmplitudeBand {
    /// The window's largest peak, in the record's units.
    pub from_amplitude: f64,
    /// Its smallest.
    pub to_amplitude: f64,
    /// ζ over the window.
    pub zeta: f64,
}

/// One identified mode.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct IdentifiedMode {
    /// The damped frequency, Hz.
    pub frequency_hz: f64,
    /// Its standard error, Hz.
    pub frequency_std_hz: f64,
    /// ζ over the whole decay.
    pub zeta: f64,
    /// Its standard error.
    pub zeta_std: f64,
    /// The peaks the fit used.
    pub cycles: usize,
    /// The amplitude range the fit holds over: the first and the last peak used.
    pub amplitude_range: [f64; 2],
    /// ζ over windows of consecutive cycles, largest amplitude first.
    pub by_amplitude: Vec<AmplitudeBand>,
    /// The peaks the fit used: (time s from the release, amplitude).
    #[serde(skip)]
    pub peaks: Vec<(f64, f64)>,
    /// The fitted envelope A(t) = A0·e^{−σt}: (A0, σ).
    #[serde(skip)]
    pub envelope: (f64, f64),
}

/// Peaks per window of the amplitude study, and the step between windows.
const WINDOW: usize = 8;
const WINDOW_STEP: usize = 4;

/// Band-pass sections in cascade (each way) that isolate a mode.
const SECTIONS: usize = 3;

/// The fewest peaks a decay fit takes.
const MIN_PEAKS: usize = 5;

/// A spectral peak counts as a mode above this fraction of the band's highest (−50 dB).
const PEAK_FLOOR: f64 = 1e-5;

/// The band searched at sampling rate `fs`: the one given, checked, or 0 to 0.4·fs.
pub(super) fn band(given: Option<(f64, f64)>, fs: f64) -> Result<(f64, f64), String> {
    let (lo, hi) = given.unwrap_or((0.0, 0.4 * fs));
    if !(lo >= 0.0 && hi > lo && hi <= 0.5 * fs) {
        return Err(format!(
            "--band: {lo}:{hi} Hz is not a band inside 0..{} Hz (half the sampling rate)",
            0.5 * fs
        ));
    }
    Ok((lo, hi))
}

/// Where a free decay starts: the record's largest value (the release).
fn release(x: &[f64]) -> usize {
    (0..x.len())
        .max_by(|&a, &b| x[a].abs().total_cmp(&x[b].abs()))
        .unwrap_or(0)
}

/// A record decays where the RMS of the first quarter after its largest value is this many
/// times that of the last quarter (an ambient record's quarters agree within tens of %).
pub const DECAY_RATIO: f64 = 2.0;

/// Whether channel `x` is a free decay: from its largest value on, the RMS of the first
/// quarter over the last quarter's ([`DECAY_RATIO`] or more), with that ratio. A tail of
/// fewer than 64 samples does not decay.
pub fn decays(x: &[f64]) -> (bool, f64) {
    let tail = &x[release(x)..];
    if tail.len() < 64 {
        return (false, 1.0);
    }
    let q = tail.len() / 4;
    let rms = |s: &[f64]| (s.iter().map(|v| v * v).sum::<f64>() / s.len() as f64).sqrt();
    let (first, last) = (rms(&tail[..q]), rms(&tail[tail.len() - q..]));
    let ratio = if last > 0.0 {
        first / last
    } else if first > 0.0 {
        f64::INFINITY
    } else {
        1.0
    };
    (ratio >= DECAY_RATIO, ratio)
}

/// Identifies up to `request.modes` modes of a free decay.
pub fn free_decay(record: &Record, request: &DecayRequest) -> Result<Vec<IdentifiedMode>, String> {
    let x = record
        .channels
        .get(request.channel)
        .ok_or_else(|| format!("channel {} is not in the record", request.channel))?;
    let fs = record.sample_hz;
    let (lo, hi) = band(request.band_hz, fs)?;
    if x.iter().all(|v| *v == 0.0) {
        return Err(format!(
            "channel {} does not move (every sample is 0)",
            record.names[request.channel]
        ));
    }
    let decay = &x[release(x)..];
    if decay.len() < 64 {
        return Err(format!(
            "{} samples after the release (the record's largest value): too few to identify a decay",
            decay.len()
        ));
    }
    let (freqs, psd) = decay_spectrum(decay, fs);
    let df = freqs[1];
    let in_band: Vec<usize> = (1..psd.len() - 1)
        .filter(|&k| freqs[k] >= lo && freqs[k] <= hi)
        .collect();
    let top = in_band.iter().map(|&k| psd[k]).fold(0.0, f64::max);
    if top <= 0.0 {
        return Err(format!("no power in the band {lo}..{hi} Hz"));
    }
    let mut candidates: Vec<usize> = in_band
        .iter()
        .copied()
        .filter(|&k| psd[k] > psd[k - 1] && psd[k] >= psd[k + 1] && psd[k] > PEAK_FLOOR * top)
        .collect();
    candidates.sort_by(|&a, &b| psd[b].total_cmp(&psd[a]));
    let mut chosen: Vec<f64> = Vec::new();
    for k in candidates {
        // Parabolic refinement on the log spectrum.
        let (a, b, c) = (psd[k - 1].ln(), psd[k].ln(), psd[k + 1].ln());
        let d = a - 2.0 * b + c;
        let shift = if d < 0.0 { 0.5 * (a - c) / d } else { 0.0 };
        let f = freqs[k] + shift * df;
        if chosen.iter().all(|g| (g - f).abs() > 6.0 * df) {
            chosen.push(f);
        }
        if chosen.len() >= request.modes {
            break;
        }
    }
    chosen.sort_by(f64::total_cmp);
    let mut out = Vec::new();
    for (i, &f) in chosen.iter().enumerate() {
        let neighbour = chosen
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, g)| (g - f).abs())
            .fold(f64::INFINITY, f64::min);
        let width = (0.5 * f).min(0.6 * neighbour).max(2.0 * df);
        if let Some(m) = one_mode(decay, fs, f, width) {
            out.push(m);
        }
    }
    if out.is_empty() {
        return Err(format!(
            "no mode in {lo}..{hi} Hz decays over {MIN_PEAKS} cycles or more above the noise"
        ));
    }
    Ok(out)
}

/// The decay of the mode near `f` Hz, isolated by a band-pass `width` Hz wide.
fn one_mode(x: &[f64], fs: f64, f: f64, width: f64) -> Option<IdentifiedMode> {
    let y = BandPass::new(f, width, fs).zero_phase(x, SECTIONS);
    // The sections' own transient (rate about π·width each) has died out after
    // 2·SECTIONS/width s; the noise floor is the RMS of the last tenth.
    let skip = 2.0 * SECTIONS as f64 / width;
    let tail = &y[y.len() - y.len() / 10..];
    let noise = (tail.iter().map(|v| v * v).sum::<f64>() / tail.len().max(1) as f64).sqrt();
    let all = peaks(&y, fs);
    let first_peak = all.iter().position(|(t, _)| *t >= skip)?;
    let mut used: Vec<(f64, f64)> = Vec::new();
    for &(t, a) in &all[first_peak..] {
        if a <= 4.0 * noise * std::f64::consts::SQRT_2 {
            break;
        }
        used.push((t, a));
    }
    if used.len() < MIN_PEAKS {
        return None;
    }
    let (sigma, sigma_std) = log_slope(&used);
    let sigma = -sigma;
    // The line passes through the weighted means (weights A², as fitted).
    let weight: f64 = used.iter().map(|p| p.1 * p.1).sum();
    let mean_t = used.iter().map(|p| p.1 * p.1 * p.0).sum::<f64>() / weight;
    let mean_ln = used.iter().map(|p| p.1 * p.1 * p.1.ln()).sum::<f64>() / weight;
    let a0 = (mean_ln + sigma * mean_t).exp();
    let (period, period_std) = slope(
        &used
            .iter()
            .enumerate()
            .map(|(i, &(t, _))| (i as f64, t))
            .collect::<Vec<_>>(),
    );
    let freq = 1.0 / period;
    let omega_d = 2.0 * PI * freq;
    let zeta_of = |s: f64| s / (s * s + omega_d * omega_d).sqrt();
    let by_amplitude = (0..)
        .map(|w| w * WINDOW_STEP)
        .take_while(|&start| start + WINDOW <= used.len())
        .map(|start| {
            let window = &used[start..start + WINDOW];
            let (s, _) = log_slope(window);
            AmplitudeBand {
                from_amplitude: window[0].1,
                to_amplitude: window[WINDOW - 1].1,
                zeta: zeta_of(-s),
            }
        })
        .collect();
    Some(IdentifiedMode {
        frequency_hz: freq,
        frequency_std_hz: period_std / (period * period),
        zeta: zeta_of(sigma),
        zeta_std: sigma_std / omega_d,
        cycles: used.len(),
        amplitude_range: [used[0].1, used[used.len() - 1].1],
        by_amplitude,
        envelope: (a0, sigma),
        peaks: used,
    })
}

/// The least-squares slope of y against x, and its standard error.
fn slope(points: &[(f64, f64)]) -> (f64, f64) {
    weighted_slope(&points.iter().map(|&(x, y)| (x, y, 1.0)).collect::<Vec<_>>())
}

/// The slope of ln A against t with weights A²: a peak's noise is about the same in A at
/// every amplitude, so its error in ln A grows as 1/A.
fn log_slope(peaks: &[(f64, f64)]) -> (f64, f64) {
    weighted_slope(
        &peaks
            .iter()
            .map(|&(t, a)| (t, a.ln(), a * a))
            .collect::<Vec<_>>(),
    )
}

/// The weighted least-squares slope of y against x (points (x, y, w)) and its standard
/// error, the residual variance estimated from the fit.
fn weighted_slope(points: &[(f64, f64, f64)]) -> (f64, f64) {
    let sw: f64 = points.iter().map(|p| p.2).sum();
    let mx = points.iter().map(|p| p.2 * p.0).sum::<f64>() / sw;
    let my = points.iter().map(|p| p.2 * p.1).sum::<f64>() / sw;
    let sxx: f64 = points.iter().map(|p| p.2 * (p.0 - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|p| p.2 * (p.0 - mx) * (p.1 - my)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let rss: f64 = points
        .iter()
        .map(|p| p.2 * (p.1 - a - b * p.0).powi(2))
        .sum();
    let n = points.len() as f64;
    let se = if points.len() > 2 {
        (rss / (n - 2.0) / sxx).sqrt()
    } else {
        f64::NAN
    };
    (b, se)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_decay_is_told_from_ambient_motion() {
        // ζ = 1 % at 1 Hz over 60 s sampled at 50 Hz, released after 2 s of rest.
        let decay: Vec<f64> = (0..3000)
            .map(|i| {
                let t = i as f64 / 50.0 - 2.0;
                if t < 0.0 {
                    0.0
                } else {
                    (-0.02 * std::f64::consts::PI * t).exp() * (std::f64::consts::TAU * t).cos()
                }
            })
            .collect();
        let (yes, ratio) = decays(&decay);
        assert!(yes && ratio > 10.0, "{ratio}");
        // A stationary motion (two incommensurate sines) does not decay, wherever its peak.
        let ambient: Vec<f64> = (0..3000)
            .map(|i| {
                let t = i as f64 / 50.0;
                (std::f64::consts::TAU * t).sin() + 0.7 * (std::f64::consts::TAU * 2.31 * t).sin()
            })
            .collect();
        let (no, ratio) = decays(&ambient);
        assert!(!no && (ratio - 1.0).abs() < 0.3, "{ratio}");
        assert!(!decays(&[1.0; 10]).0);
        assert!(!decays(&vec![0.0; 1000]).0);
    }

    /// A seeded uniform noise in (−1, 1).
    fn noise(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    #[test]
    fn two_decaying_modes_come_back_with_their_frequency_and_damping() {
        // The 93 m stay's first two modes after a pull: 1.127 Hz at ζ = 0.5 %, 2.255 Hz at
        // 1.2 %, at 50 samples/s for 120 s, with 1 % noise of the first amplitude.
        let fs = 50.0;
        let modes = [(1.127, 0.005, 1.0), (2.255, 0.012, 0.6)];
        let mut seed = 7;
        let x: Vec<f64> = (0..6000)
            .map(|i| {
                let t = i as f64 / fs;
                let signal: f64 = modes
                    .iter()
                    .map(|&(f, z, a): &(f64, f64, f64)| {
                        let w = 2.0 * PI * f;
                        a * (-z * w * t).exp() * (w * (1.0 - z * z).sqrt() * t).cos()
                    })
                    .sum();
                signal + 0.01 * noise(&mut seed)
            })
            .collect();
        let record = Record {
            sample_hz: fs,
            names: vec!["a".into()],
            channels: vec![x],
        };
        let found = free_decay(
            &record,
            &DecayRequest {
                band_hz: Some((0.5, 5.0)),
                modes: 2,
                channel: 0,
            },
        )
        .expect("it identifies");
        assert_eq!(found.len(), 2, "{found:?}");
        for (m, &(f, z, _)) in found.iter().zip(&modes) {
            let fd = f * (1.0 - z * z).sqrt();
            assert!((m.frequency_hz / fd - 1.0).abs() < 1e-3, "{m:?}");
            assert!((m.zeta / z - 1.0).abs() < 0.03, "{m:?}");
            assert!(m.zeta_std < 0.05 * z, "{m:?}");
            assert!(m.cycles >= MIN_PEAKS);
            // Linear damping: every window well above the noise (0.01) reads the same ζ.
            for b in m.by_amplitude.iter().filter(|b| b.to_amplitude > 0.05) {
                assert!((b.zeta / z - 1.0).abs() < 0.1, "{b:?}");
            }
        }
    }

    #[test]
    fn a_record_without_a_decay_is_refused() {
        let record = Record {
            sample_hz: 50.0,
            names: vec!["a".into()],
            channels: vec![vec![0.0; 10]],
        };
        let r = DecayRequest {
            band_hz: None,
            modes: 3,
            channel: 0,
        };
        assert!(
            free_decay(&record, &r)
                .unwrap_err()
                .contains("does not move")
        );
        let short = Record {
            channels: vec![(0..10).map(|i| i as f64).collect()],
            ..record
        };
        assert!(free_decay(&short, &r).unwrap_err().contains("too few"));
    }
}

//! The signal processing of modal identification: the FFT, Welch's power spectral density,
//! a zero-phase band-pass filter and sub-sample peaks.

use crate::model::Complex;
use std::f64::consts::PI;

type C = Complex<f64>;

/// In-place radix-2 FFT (decimation in time) of a power-of-two length, e^{−i2πkn/N}.
pub fn fft(x: &mut [C]) {
    let n = x.len();
    assert!(n.is_power_of_two(), "the FFT takes a power-of-two length");
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            x.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let angle = -2.0 * PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let w = C::new((angle * k as f64).cos(), (angle * k as f64).sin());
                let a = x[start + k];
                let b = x[start + k + len / 2] * w;
                x[start + k] = a + b;
                x[start + k + len / 2] = a - b;
            }
        }
        len <<= 1;
    }
}

/// One-sided power spectral density by Welch's method: Hann segments of `segment` samples (a
/// power of two) overlapping by half, the mean removed from each. Returns (frequencies Hz,
/// PSD in units²/Hz).
pub fn welch(x: &[f64], sample_hz: f64, segment: usize) -> (Vec<f64>, Vec<f64>) {
    let segment = segment.min(x.len().next_power_of_two()).max(8);
    let window: Vec<f64> = (0..segment)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / segment as f64).cos())
        .collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    let half = segment / 2 + 1;
    let mut psd = vec![0.0; half];
    // Full segments only (one zero-padded one for a record shorter than a segment).
    let step = segment / 2;
    let starts: Vec<usize> = if x.len() <= segment {
        vec![0]
    } else {
        (0..=(x.len() - segment) / step).map(|i| i * step).collect()
    };
    let count = starts.len();
    for start in starts {
        let end = (start + segment).min(x.len());
        let piece = &x[start..end];
        let mean = piece.iter().sum::<f64>() / piece.len() as f64;
        let mut buf: Vec<C> = (0..segment)
            .map(|i| C::real(piece.get(i).map_or(0.0, |v| (v - mean) * window[i])))
            .collect();
        fft(&mut buf);
        for (k, p) in psd.iter_mut().enumerate() {
            let two = if k == 0 || k == segment / 2 { 1.0 } else { 2.0 };
            *p += two * buf[k].abs().powi(2) / (sample_hz * power);
        }
    }
    for p in &mut psd {
        *p /= count as f64;
    }
    let freqs = (0..half)
        .map(|k| k as f64 * sample_hz / segment as f64)
        .collect();
    (freqs, psd)
}

/// The spectrum of a decay for finding its modes: the record from its release, tapered by a
/// half Hann window (1 at the release, 0 at the end, so that the strongest part is kept) and
/// zero-padded to twice the next power of two. Returns (frequencies Hz, |X|², unscaled).
pub fn decay_spectrum(x: &[f64], sample_hz: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let size = (2 * n).next_power_of_two();
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<C> = (0..size)
        .map(|i| {
            if i < n {
                let w = (0.5 * PI * i as f64 / n as f64).cos().powi(2);
                C::real((x[i] - mean) * w)
            } else {
                C::real(0.0)
            }
        })
        .collect();
    fft(&mut buf);
    let half = size / 2 + 1;
    (
        (0..half)
            .map(|k| k as f64 * sample_hz / size as f64)
            .collect(),
        buf[..half].iter().map(|z| z.abs().powi(2)).collect(),
    )
}

/// A second-order band-pass section (the RBJ cookbook's, 0 dB at the centre) at `centre_hz`
/// with the −3 dB band `width_hz`, sampled at `sample_hz`.
#[derive(Clone, Copy, Debug)]
pub struct BandPass {
    b: [f64; 3],
    a: [f64; 3],
}

impl BandPass {
    /// The section.
    pub fn new(centre_hz: f64, width_hz: f64, sample_hz: f64) -> Self {
        let w0 = 2.0 * PI * centre_hz / sample_hz;
        let q = centre_hz / width_hz;
        let alpha = w0.sin() / (2.0 * q);
        let a0 = 1.0 + alpha;
        BandPass {
            b: [alpha / a0, 0.0, -alpha / a0],
            a: [1.0, -2.0 * w0.cos() / a0, (1.0 - alpha) / a0],
        }
    }

    fn run(&self, x: &[f64]) -> Vec<f64> {
        let (mut x1, mut x2, mut y1, mut y2) = (0.0, 0.0, 0.0, 0.0);
        x.iter()
            .map(|&x0| {
                let y0 = self.b[0] * x0 + self.b[1] * x1 + self.b[2] * x2
                    - self.a[1] * y1
                    - self.a[2] * y2;
                (x2, x1, y2, y1) = (x1, x0, y1, y0);
                y0
            })
            .collect()
    }

    /// Zero-phase, `sections` times over: forward through the cascade, then backward. A damped
    /// sinusoid e^{−σt}·sin(ω_d·t) comes out as itself times |H|^(2·sections), once the
    /// sections' own transient (rate ≈ πf/Q each) has died out: the decay rate σ is kept. A
    /// tone an octave off the centre of a section with Q = 3 is cut to 0.2 per pass, 6·10⁻⁵
    /// through three sections both ways.
    pub fn zero_phase(&self, x: &[f64], sections: usize) -> Vec<f64> {
        let mut y = x.to_vec();
        for _ in 0..sections {
            y = self.run(&y);
        }
        y.reverse();
        for _ in 0..sections {
            y = self.run(&y);
        }
        y.reverse();
        y
    }
}

/// The positive peaks of `y` (local maxima above 0), each refined by the parabola through it
/// and its neighbours: (time s from the first sample, amplitude).
pub fn peaks(y: &[f64], sample_hz: f64) -> Vec<(f64, f64)> {
    (1..y.len().saturating_sub(1))
        .filter(|&k| y[k] > 0.0 && y[k] > y[k - 1] && y[k] >= y[k + 1])
        .map(|k| {
            let (a, b, c) = (y[k - 1], y[k], y[k + 1]);
            let d = a - 2.0 * b + c;
            let shift = if d < 0.0 { 0.5 * (a - c) / d } else { 0.0 };
            let amplitude = b - 0.25 * (a - c) * shift;
            ((k as f64 + shift) / sample_hz, amplitude)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fft_is_the_dft() {
        let x: Vec<C> = (0..16)
            .map(|i| C::new((0.3 * i as f64).sin(), (0.7 * i as f64).cos()))
            .collect();
        let mut y = x.clone();
        fft(&mut y);
        for (k, yk) in y.iter().enumerate() {
            let mut sum = C::real(0.0);
            for (n, xn) in x.iter().enumerate() {
                let a = -2.0 * PI * (k * n) as f64 / 16.0;
                sum += *xn * C::new(a.cos(), a.sin());
            }
            assert!((sum - *yk).abs() < 1e-12, "{k}");
        }
    }

    #[test]
    fn welch_puts_a_sine_s_power_at_its_frequency() {
        // A sine of amplitude 2 at 5 Hz has mean square 2: the PSD peaks at 5 Hz and
        // integrates to 2.
        let fs = 100.0;
        let x: Vec<f64> = (0..20_000)
            .map(|i| 2.0 * (2.0 * PI * 5.0 * i as f64 / fs).sin())
            .collect();
        let (f, p) = welch(&x, fs, 1024);
        let top = (0..p.len()).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap();
        assert!((f[top] - 5.0).abs() < fs / 1024.0);
        let total: f64 = p.iter().sum::<f64>() * fs / 1024.0;
        assert!((total - 2.0).abs() < 0.02, "{total}");
    }

    #[test]
    fn the_band_pass_keeps_a_decay_rate_and_refined_peaks_find_it() {
        // e^{−σt}·sin(2π·2t) with σ = 0.05/s beside a 7 Hz tone: after the band-pass at 2 Hz
        // the peaks decay at σ.
        let fs = 50.0;
        let sigma = 0.05;
        let x: Vec<f64> = (0..3000)
            .map(|i| {
                let t = i as f64 / fs;
                (-sigma * t).exp() * (2.0 * PI * 2.0 * t).sin() + 0.5 * (2.0 * PI * 7.0 * t).sin()
            })
            .collect();
        let y = BandPass::new(2.0, 0.8, fs).zero_phase(&x, 1);
        let p = peaks(&y, fs);
        let inner: Vec<&(f64, f64)> = p.iter().filter(|(t, _)| *t > 5.0 && *t < 50.0).collect();
        let (t0, a0) = *inner[0];
        let (t1, a1) = *inner[inner.len() - 1];
        let rate = (a0 / a1).ln() / (t1 - t0);
        assert!((rate / sigma - 1.0).abs() < 0.05, "{rate}");
        let period = (t1 - t0) / (inner.len() - 1) as f64;
        assert!((period - 0.5).abs() < 1e-3, "{period}");
    }
}

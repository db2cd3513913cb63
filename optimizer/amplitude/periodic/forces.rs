//! The element's force on the orbit's stroke (docs/model.md §11.4): the sampled period and
//! its odd harmonics (alternating frequency–time), the friction slider's steady state on the
//! sampled stroke, and a Bouc–Wen element's steady cycle.

use super::{BOUC_WEN_SAMPLES, HARMONICS, Law, SAMPLES};
use crate::model::complex::Complex;
use crate::model::mr::BoucWenParams;
use crate::model::mr::cycle::{HalfStroke, Warm, steady_cycle};
use std::cell::Cell;
use std::f64::consts::TAU;

/// The sampled period: cos and sin of kθ_i for the odd harmonics over the first half.
pub(super) struct Aft {
    half: usize,
    /// [m·half + i]: cos((2m+1)·θ_i), θ_i = 2πi/SAMPLES.
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl Aft {
    pub(super) fn new(samples: usize) -> Self {
        let half = samples / 2;
        let mut cos = Vec::with_capacity(HARMONICS * half);
        let mut sin = Vec::with_capacity(HARMONICS * half);
        for m in 0..HARMONICS {
            let k = (2 * m + 1) as f64;
            for i in 0..half {
                let th = TAU * i as f64 / samples as f64;
                cos.push((k * th).cos());
                sin.push((k * th).sin());
            }
        }
        Self { half, cos, sin }
    }
}

impl Aft {
    /// The half-wave antisymmetric signal with odd harmonics `c` and its first two
    /// θ-derivatives, (p, p′, p″), at the samples of the first half and θ = π.
    pub(super) fn synthesise(&self, c: &[Complex<f64>]) -> Vec<[f64; 3]> {
        let half = self.half;
        let mut r = vec![[0.0; 3]; half + 1];
        for (m, ck) in c.iter().enumerate() {
            let k = (2 * m + 1) as f64;
            let (cs, sn) = (&self.cos[m * half..], &self.sin[m * half..]);
            for i in 0..half {
                let v = ck.re * cs[i] - ck.im * sn[i];
                r[i][0] += v;
                r[i][1] -= k * (ck.re * sn[i] + ck.im * cs[i]);
                r[i][2] -= k * k * v;
            }
        }
        r[half] = [-r[0][0], -r[0][1], -r[0][2]];
        r
    }

    /// The first `count` odd harmonics of a half-wave antisymmetric signal sampled over the
    /// first half (the rectangle rule, exact for the trigonometric polynomials it resolves).
    pub(super) fn transform(&self, samples: &[f64], count: usize) -> Vec<Complex<f64>> {
        let half = self.half;
        let scale = 2.0 / half as f64;
        (0..count)
            .map(|m| {
                let (cs, sn) = (
                    &self.cos[m * half..(m + 1) * half],
                    &self.sin[m * half..(m + 1) * half],
                );
                // Four partial sums (independent chains the processor overlaps).
                let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
                for ((x, c), s) in samples[..half]
                    .chunks_exact(4)
                    .zip(cs.chunks_exact(4))
                    .zip(sn.chunks_exact(4))
                {
                    for l in 0..4 {
                        a[l] += x[l] * c[l];
                        b[l] += x[l] * s[l];
                    }
                }
                let (a, b) = (a.iter().sum::<f64>(), b.iter().sum::<f64>());
                Complex::new(a * scale, -b * scale)
            })
            .collect()
    }
}

static AFT: std::sync::OnceLock<Aft> = std::sync::OnceLock::new();
static BOUC_WEN_AFT: std::sync::OnceLock<Aft> = std::sync::OnceLock::new();

/// One step of the slider's state z over a stroke increment dr (exact for the law of
/// [`Law::Slider`] along a monotone stroke), `t` = tanh(|dr|/(ρδ)): the new z, ∂z_new/∂z and
/// ∂z_new/∂dr. Growing from q = z/ρ ≥ 0 (in the direction of motion), q′ = tanh(atanh q +
/// |dr|/(ρδ)) = (q + t)/(1 + q·t) by the addition formula, ∂q′/∂q = (1 − t²)/(1 + q·t)²,
/// ∂q′/∂t = (1 − q²)/(1 + q·t)²; falling, z moves by dr/δ until it crosses 0 and grows from
/// there.
pub(super) fn slide(z: f64, dr: f64, t: f64, rho: f64, delta: f64) -> (f64, f64, f64) {
    if dr == 0.0 {
        let q = z / rho;
        return (z, 1.0, (1.0 - q * q).max(0.0) / delta);
    }
    let s = dr.signum();
    let q = s * z / rho;
    if q < 0.0 {
        let d = dr.abs() / (delta * rho);
        if q + d <= 0.0 {
            return (z + dr / delta, 1.0, 1.0 / delta);
        }
        let q1 = (q + d).tanh();
        let slope = 1.0 - q1 * q1;
        return (s * rho * q1, slope, slope / delta);
    }
    let den = 1.0 + q * t;
    (
        s * rho * (q + t) / den,
        (1.0 - t * t) / (den * den),
        (1.0 - q * q) * (1.0 - t * t) / (den * den * delta),
    )
}

/// The element's force on an orbit's stroke.
pub(super) struct Forces {
    /// f_1, f_3, …, N.
    pub(super) harmonics: Vec<Complex<f64>>,
    /// (peak stroke m, peak force N, slip) over the sampled cycle.
    pub(super) peaks: [f64; 3],
    /// The element's internal states at θ = 0, as the time domain holds them (the slider's
    /// z; a Bouc–Wen element's y, z and command).
    pub(super) start: Vec<f64>,
}

/// The element's force harmonics f_1, f_3, … on the stroke with harmonics `c` (at s_k), the
/// slider in its periodic state; and (peak stroke, peak force, slip) over the sampled cycle.
pub(super) fn force_harmonics(
    law: &Law,
    c: &[Complex<f64>],
    (omega, sigma): (f64, f64),
    warm: &Cell<Option<Warm>>,
) -> Forces {
    if let Law::BoucWen { params, command_v } = *law {
        return bouc_wen_harmonics(&params, command_v, c, (omega, sigma), warm);
    }
    let aft = AFT.get_or_init(|| Aft::new(SAMPLES));
    let half = aft.half;
    let samples = aft.synthesise(c);
    let r: Vec<f64> = samples.iter().map(|v| v[0]).collect();
    let (coef, friction) = law
        .dashpot_and_friction()
        .expect("a Bouc–Wen element's harmonics are its cycle's");
    let mut out: Vec<Complex<f64>> = c
        .iter()
        .enumerate()
        .map(|(m, ck)| *ck * Complex::new(-sigma, (2 * m + 1) as f64 * omega).scale(coef))
        .collect();
    let mut f: Vec<f64> = samples[..half]
        .iter()
        .map(|v| coef * omega * v[1])
        .collect();
    let mut slip = 0.0f64;
    // The slider's z at θ = 0 (0 where it holds no force), the time domain's one state.
    let mut start = match law {
        Law::Slider { .. } => vec![0.0],
        _ => Vec::new(),
    };
    if let Some((fref, rho, delta)) = friction {
        let z = periodic_slider(&r, rho, delta);
        start[0] = z[0];
        for (o, h) in out.iter_mut().zip(aft.transform(&z, c.len())) {
            *o += h.scale(fref);
        }
        for i in 0..half {
            f[i] += fref * z[i];
            slip = slip.max(z[i].abs() / rho);
        }
    }
    let peak_r = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let peak_f = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    Forces {
        harmonics: out,
        peaks: [peak_r, peak_f, slip],
        start,
    }
}

/// [`force_harmonics`] of a Bouc–Wen element: its steady cycle on the stroke with harmonics
/// `c`, sampled at [`BOUC_WEN_SAMPLES`] (u̇ = ω·p′ − σ·p, the decaying motion's velocity at
/// the orbit's amplitude, so that its linear parts see s_k exactly), the force transformed
/// back; the slip the saturation max |z|/z_max. The cycle's shooting starts where `warm`
/// says the last one ended.
pub(super) fn bouc_wen_harmonics(
    params: &BoucWenParams,
    command_v: f64,
    c: &[Complex<f64>],
    (omega, sigma): (f64, f64),
    warm: &Cell<Option<Warm>>,
) -> Forces {
    let aft = BOUC_WEN_AFT.get_or_init(|| Aft::new(BOUC_WEN_SAMPLES));
    let r = aft.synthesise(c);
    let stroke = HalfStroke {
        samples: r
            .iter()
            .map(|&[p, dp, ddp]| [p, omega * dp - sigma * p, dp, omega * ddp - sigma * dp])
            .collect(),
    };
    let cmd = command_v.clamp(0.0, params.max_command_v);
    let cycle = steady_cycle(params, cmd, &stroke, omega, sigma, warm);
    let out = aft.transform(&cycle.force, c.len());
    let peak_r = r.iter().fold(0.0f64, |m, v| m.max(v[0].abs()));
    let peak_f = cycle.force.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    Forces {
        harmonics: out,
        peaks: [peak_r, peak_f, cycle.saturation],
        start: vec![cycle.start[0], cycle.start[1], cmd],
    }
}

/// The slider's z at the samples of the first half period, in the half-wave antisymmetric
/// steady state z(θ + π) = −z(θ): Newton on z0 ↦ z(π; z0) + z0 (monotone, slope ≥ 1), each
/// march keeping its samples, so that the one that converges is the answer.
pub(super) fn periodic_slider(r: &[f64], rho: f64, delta: f64) -> Vec<f64> {
    let half = r.len() - 1;
    let t: Vec<f64> = (0..half)
        .map(|i| ((r[i + 1] - r[i]).abs() / (rho * delta)).tanh())
        .collect();
    let mut z = Vec::with_capacity(half);
    let march = |z0: f64, out: &mut Vec<f64>| -> (f64, f64) {
        out.clear();
        let (mut z, mut dz) = (z0, 1.0);
        for i in 0..half {
            out.push(z);
            let (zn, d, _) = slide(z, r[i + 1] - r[i], t[i], rho, delta);
            z = zn;
            dz *= d;
        }
        (z, dz)
    };
    let (mut lo, mut hi) = (-rho, rho);
    let mut z0 = 0.0;
    for _ in 0..60 {
        let (end, d) = march(z0, &mut z);
        let g = end + z0;
        if g.abs() <= 1e-12 * rho {
            return z;
        }
        if g > 0.0 {
            hi = z0;
        } else {
            lo = z0;
        }
        let step = g / (d + 1.0);
        let next = z0 - step;
        z0 = if next >= lo && next <= hi {
            next
        } else {
            0.5 * (lo + hi)
        };
        if hi - lo <= 1e-13 * rho || step.abs() <= 1e-13 * rho {
            break;
        }
    }
    march(z0, &mut z);
    z
}

/// The slider's friction harmonics on the stroke with harmonics `c` and how they move with
/// it: [`SliderPartials`].
pub(super) struct SliderPartials {
    /// Z_m: the odd harmonics of the periodic z (the force over F_ref).
    pub(super) z: Vec<Complex<f64>>,
    /// ∂Z_m/∂Re c_k and ∂Z_m/∂Im c_k for k = 1, 2, … (pairs in that order), then ∂Z_m/∂ln X
    /// (every c_k scaled together).
    pub(super) along: Vec<Vec<Complex<f64>>>,
}

/// [`SliderPartials`] of the slider (ρ, δ) on the stroke with odd harmonics `c`, exactly: the
/// march z_{i+1} = slide(z_i, r_{i+1} − r_i) differentiated along it, w_{i+1} = a_i·w_i +
/// b_i·(dr_{i+1} − dr_i) with a_i, b_i the step's partials, and the periodic state's start
/// w_0 from w_half + w_0 = 0 (the half-wave antisymmetry): w_0 = −Q/(1 + P), P = Π a_i and Q
/// the march's end from w_0 = 0. w_i = P_i·w_0 + Q_i, so the harmonics of P_i (the same for
/// every direction) are transformed once.
pub(super) fn slider_partials(c: &[Complex<f64>], rho: f64, delta: f64) -> SliderPartials {
    let aft = AFT.get_or_init(|| Aft::new(SAMPLES));
    let half = aft.half;
    let count = c.len();
    let r: Vec<f64> = aft.synthesise(c).iter().map(|v| v[0]).collect();
    let z = periodic_slider(&r, rho, delta);
    let (mut a, mut b) = (Vec::with_capacity(half), Vec::with_capacity(half));
    for i in 0..half {
        let dr = r[i + 1] - r[i];
        let (_, ai, bi) = slide(z[i], dr, (dr.abs() / (rho * delta)).tanh(), rho, delta);
        a.push(ai);
        b.push(bi);
    }
    // P_i = Π_{l<i} a_l and P = P_half.
    let mut product = Vec::with_capacity(half);
    let mut whole = 1.0;
    for &ai in &a {
        product.push(whole);
        whole *= ai;
    }
    let shared = aft.transform(&product, count);
    let mut q = vec![0.0; half];
    // Along a direction of the sampled stroke, w[0..=half] with w[half] = −w[0].
    let mut along = |w: &[f64]| -> Vec<Complex<f64>> {
        let mut end = 0.0;
        for i in 0..half {
            q[i] = end;
            end = a[i] * end + b[i] * (w[i + 1] - w[i]);
        }
        let w0 = -end / (1.0 + whole);
        aft.transform(&q, count)
            .into_iter()
            .zip(&shared)
            .map(|(t, s)| t + s.scale(w0))
            .collect()
    };
    let mut out = Vec::with_capacity(2 * count - 1);
    let mut w = vec![0.0; half + 1];
    for m in 1..count {
        for (table, sign) in [(&aft.cos, 1.0), (&aft.sin, -1.0)] {
            for (v, t) in w[..half].iter_mut().zip(&table[m * half..(m + 1) * half]) {
                *v = sign * t;
            }
            w[half] = -w[0];
            out.push(along(&w));
        }
    }
    out.push(along(&r));
    SliderPartials {
        z: aft.transform(&z, count),
        along: out,
    }
}

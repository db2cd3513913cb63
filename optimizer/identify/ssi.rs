//! Covariance-driven stochastic subspace identification of ambient records (docs/model.md
//! §13; Peeters & De Roeck 1999).
//!
//! The output covariances R_k = E[y_{t+k}·y_tᵀ] (l channels, k = 1…2i) fill the block Toeplitz
//! matrix T = [R_{i+a−b}] (a, b = 0…i−1; li × li). Its SVD truncated to order n gives the
//! observability matrix O = U_n·S_n^½; A follows from O's shift invariance (A = O_top⁺·O_bottom)
//! and C is its first block row. Each eigenvalue μ of A (Im μ > 0) gives λ = ln(μ)·f_s, the
//! frequency |λ|/2π, ζ = −Re λ/|λ| and the mode shape C·ψ (ψ its eigenvector). Over the orders
//! 2, 4, …, a pole is stable when a pole of the order below lies within 1 % in frequency, 5 % in
//! ζ and MAC ≥ 0.98 in shape; the stable poles are clustered by frequency into modes.

use super::record::Record;
use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::PI;

type Cx = Complex<f64>;

/// What to identify.
#[derive(Clone, Debug, PartialEq)]
pub struct SsiRequest {
    /// The band searched, Hz (`None`: 0 to 0.4 of the sampling rate).
    pub band_hz: Option<(f64, f64)>,
    /// The highest model order (even).
    pub max_order: usize,
    /// The most modes reported (the ones stable at the most orders).
    pub modes: usize,
}

/// One pole of the stabilisation diagram.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Pole {
    /// Model order.
    pub order: usize,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// ζ.
    pub zeta: f64,
    /// Whether it is stable against the order below.
    pub stable: bool,
    /// Mode shape over the channels (unit norm, real part after phase alignment).
    #[serde(skip)]
    shape: Vec<Cx>,
}

/// One identified mode: the mean of its cluster of stable poles.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SsiMode {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Its scatter over the cluster, Hz.
    pub frequency_std_hz: f64,
    /// ζ.
    pub zeta: f64,
    /// Its scatter over the cluster.
    pub zeta_std: f64,
    /// Stable poles in the cluster.
    pub poles: usize,
    /// The mode shape over the channels (real, largest component 1).
    pub shape: Vec<f64>,
}

/// What SSI finds: the modes, the MAC between them and every pole of the diagram.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SsiResult {
    /// The modes, by frequency.
    pub modes: Vec<SsiMode>,
    /// MAC between the modes' shapes.
    pub mac: Vec<Vec<f64>>,
    /// Every pole in the band (the stabilisation diagram).
    pub poles: Vec<Pole>,
    /// The record's channels used (the ones that move), by index; the shapes are over them.
    pub channels: Vec<usize>,
}

/// Stability tolerances against the order below: frequency, ζ (relative), MAC.
const STABLE_FREQ: f64 = 0.01;
const STABLE_ZETA: f64 = 0.05;
const STABLE_MAC: f64 = 0.98;

/// Physical poles only: ζ in (0, this).
const MAX_ZETA: f64 = 0.2;

/// MAC of two complex shapes: |φ₁ᴴφ₂|²/((φ₁ᴴφ₁)(φ₂ᴴφ₂)).
pub fn mac(a: &[Cx], b: &[Cx]) -> f64 {
    let dot: Cx = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    let na: f64 = a.iter().map(|x| x.norm_sqr()).sum();
    let nb: f64 = b.iter().map(|x| x.norm_sqr()).sum();
    dot.norm_sqr() / (na * nb)
}

/// Identifies the modes of an ambient record.
pub fn ssi(record: &Record, request: &SsiRequest) -> Result<SsiResult, String> {
    let fs = record.sample_hz;
    let (lo, hi) = super::decay::band(request.band_hz, fs)?;
    // Channels in different units (m, N) weigh alike once each is divided by its RMS; a
    // channel that does not move is left out.
    let mut used: Vec<usize> = Vec::new();
    let mut scale: Vec<f64> = Vec::new();
    let mut y: Vec<Vec<f64>> = Vec::new();
    for (k, c) in record.channels.iter().enumerate() {
        let mean = c.iter().sum::<f64>() / c.len() as f64;
        let centred: Vec<f64> = c.iter().map(|v| v - mean).collect();
        let rms = (centred.iter().map(|v| v * v).sum::<f64>() / c.len() as f64).sqrt();
        if rms > 0.0 && rms.is_finite() {
            used.push(k);
            scale.push(rms);
            y.push(centred.iter().map(|v| v / rms).collect());
        }
    }
    if y.is_empty() {
        return Err("the record does not move (every channel is constant)".into());
    }
    let l = y.len();
    let n_max = request.max_order.max(2) & !1;
    // Block rows: enough for the highest order (l·i ≥ n_max + l).
    let i = n_max.div_ceil(l) + 1;
    let samples = y[0].len();
    if samples < 20 * 2 * i {
        return Err(format!(
            "{samples} samples: too few for model order {n_max} ({} block rows need at least {})",
            i,
            40 * i
        ));
    }
    // R_k, k = 0..2i.
    let cov = |k: usize| -> DMatrix<f64> {
        let n = samples - k;
        DMatrix::from_fn(l, l, |a, b| {
            (0..n).map(|t| y[a][t + k] * y[b][t]).sum::<f64>() / n as f64
        })
    };
    let r: Vec<DMatrix<f64>> = (0..2 * i).map(cov).collect();
    let mut toeplitz = DMatrix::zeros(l * i, l * i);
    for a in 0..i {
        for b in 0..i {
            let k = i + a - b;
            toeplitz.view_mut((a * l, b * l), (l, l)).copy_from(&r[k]);
        }
    }
    let svd = toeplitz.svd(true, false);
    let u = svd.u.ok_or("the SVD failed")?;
    // Singular values are not sorted by nalgebra: order them.
    let mut idx: Vec<usize> = (0..svd.singular_values.len()).collect();
    idx.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let mut poles: Vec<Pole> = Vec::new();
    let mut previous: Vec<Pole> = Vec::new();
    for order in (2..=n_max.min(l * i - l)).step_by(2) {
        let o = DMatrix::from_fn(l * i, order, |row, col| {
            u[(row, idx[col])] * svd.singular_values[idx[col]].sqrt()
        });
        let top = o.rows(0, l * (i - 1)).into_owned();
        let bottom = o.rows(l, l * (i - 1)).into_owned();
        let Ok(pinv) = top.pseudo_inverse(1e-12) else {
            continue;
        };
        let a = pinv * bottom;
        let c = o.rows(0, l).into_owned();
        let mut current = Vec::new();
        for mu in a.clone().complex_eigenvalues().iter() {
            if mu.im <= 0.0 || mu.norm() <= 0.0 {
                continue;
            }
            let lambda = mu.ln() * fs;
            let freq = lambda.norm() / (2.0 * PI);
            let zeta = -lambda.re / lambda.norm();
            if !(freq >= lo && freq <= hi && zeta > 0.0 && zeta < MAX_ZETA) {
                continue;
            }
            let Some(psi) = eigenvector(&a, *mu) else {
                continue;
            };
            // In the channels' own units: the normalisation undone.
            let shape: Vec<Cx> = (0..l)
                .map(|ch| (0..order).map(|k| psi[k] * c[(ch, k)]).sum::<Cx>() * scale[ch])
                .collect();
            let stable = previous.iter().any(|p| {
                (p.frequency_hz / freq - 1.0).abs() < STABLE_FREQ
                    && (p.zeta / zeta - 1.0).abs() < STABLE_ZETA
                    && mac(&p.shape, &shape) >= STABLE_MAC
            });
            current.push(Pole {
                order,
                frequency_hz: freq,
                zeta,
                stable,
                shape,
            });
        }
        poles.extend(current.iter().cloned());
        previous = current;
    }
    let modes = cluster(&poles, request.modes);
    let shapes: Vec<Vec<Cx>> = modes
        .iter()
        .map(|m| m.shape.iter().map(|&v| Cx::new(v, 0.0)).collect())
        .collect();
    let mac_matrix = shapes
        .iter()
        .map(|a| shapes.iter().map(|b| mac(a, b)).collect())
        .collect();
    if modes.is_empty() {
        return Err(format!(
            "no pole is stable over the orders 2..{n_max} in {lo}..{hi} Hz: a longer record, a higher --max-order or another band"
        ));
    }
    Ok(SsiResult {
        modes,
        mac: mac_matrix,
        poles,
        channels: used,
    })
}

/// The eigenvector of `a` for its eigenvalue `mu`, by inverse iteration on the complex matrix.
fn eigenvector(a: &DMatrix<f64>, mu: Cx) -> Option<DVector<Cx>> {
    let n = a.nrows();
    let shift = mu + Cx::new(1e-10 * mu.norm().max(1e-12), 1e-10 * mu.norm().max(1e-12));
    let m = DMatrix::from_fn(n, n, |r, c| {
        let v = Cx::new(a[(r, c)], 0.0);
        if r == c { v - shift } else { v }
    });
    let lu = m.lu();
    let mut x = DVector::from_element(n, Cx::new(1.0, 0.0));
    for _ in 0..3 {
        x = lu.solve(&x)?;
        let norm = x.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        x /= Cx::new(norm, 0.0);
    }
    Some(x)
}

/// Groups the stable poles by frequency (single linkage within [`STABLE_FREQ`]); the
/// `count` clusters with the most poles, by frequency, each as its mean.
fn cluster(poles: &[Pole], count: usize) -> Vec<SsiMode> {
    let mut stable: Vec<&Pole> = poles.iter().filter(|p| p.stable).collect();
    stable.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    let mut groups: Vec<Vec<&Pole>> = Vec::new();
    for p in stable {
        match groups.last_mut() {
            Some(g) if (p.frequency_hz / g[g.len() - 1].frequency_hz - 1.0).abs() < STABLE_FREQ => {
                g.push(p)
            }
            _ => groups.push(vec![p]),
        }
    }
    // A mode holds at several orders: at least three stable poles.
    groups.retain(|g| g.len() >= 3);
    groups.sort_by_key(|g| std::cmp::Reverse(g.len()));
    groups.truncate(count);
    let mut modes: Vec<SsiMode> = groups
        .iter()
        .map(|g| {
            let n = g.len() as f64;
            let mean = |f: &dyn Fn(&Pole) -> f64| g.iter().map(|p| f(p)).sum::<f64>() / n;
            let f = mean(&|p| p.frequency_hz);
            let z = mean(&|p| p.zeta);
            let std = |f: &dyn Fn(&Pole) -> f64, m: f64| {
                (g.iter().map(|p| (f(p) - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt()
            };
            SsiMode {
                frequency_hz: f,
                frequency_std_hz: std(&|p| p.frequency_hz, f),
                zeta: z,
                zeta_std: std(&|p| p.zeta, z),
                poles: g.len(),
                shape: real_shape(&g[g.len() - 1].shape),
            }
        })
        .collect();
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    modes
}

/// A complex shape as a real one: rotated so that its largest component is real and
/// positive, the real parts scaled to a largest magnitude of 1.
fn real_shape(shape: &[Cx]) -> Vec<f64> {
    let Some(big) = shape
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
    else {
        return Vec::new();
    };
    if big.norm() == 0.0 {
        return vec![0.0; shape.len()];
    }
    let rotate = big.conj() / big.norm();
    let real: Vec<f64> = shape.iter().map(|v| (v * rotate).re).collect();
    let top = real.iter().map(|v| v.abs()).fold(0.0, f64::max);
    real.iter().map(|v| v / top).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seeded standard normal (Box–Muller on an LCG).
    fn normal(seed: &mut u64) -> f64 {
        let mut u = || {
            *seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((*seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (2.0 * PI * b).cos()
    }

    #[test]
    fn two_modes_under_white_noise_come_back_with_frequency_damping_and_shape() {
        // Two modes of shapes (1, 0.5) and (1, −0.8), 1.13 Hz at ζ = 1 % and 2.26 Hz at 2 %,
        // each driven by white noise (its exact discrete-time step), seen at 20 samples/s for
        // 2000 s with 5 % measurement noise.
        let fs = 20.0;
        let dt = 1.0 / fs;
        let modes: [(f64, f64, [f64; 2]); 2] =
            [(1.13, 0.01, [1.0, 0.5]), (2.26, 0.02, [1.0, -0.8])];
        let mut seed = 11;
        let n = 40_000;
        let mut y = vec![vec![0.0; n]; 2];
        for &(f, z, shape) in &modes {
            let w = 2.0 * PI * f;
            let wd = w * (1.0 - z * z).sqrt();
            let decay = (-z * w * dt).exp();
            let (c, s) = ((wd * dt).cos(), (wd * dt).sin());
            // x_{k+1} = e^{A dt}·x_k + noise: the damped oscillator's exact transition.
            let m = [
                [decay * (c + z * w / wd * s), decay * s / wd],
                [-decay * w * w / wd * s, decay * (c - z * w / wd * s)],
            ];
            let mut x = [0.0, 0.0];
            for k in 0..n {
                let e = normal(&mut seed);
                x = [
                    m[0][0] * x[0] + m[0][1] * x[1],
                    m[1][0] * x[0] + m[1][1] * x[1] + e,
                ];
                for (channel, s) in y.iter_mut().zip(shape) {
                    channel[k] += s * x[0];
                }
            }
        }
        let rms = (y[0].iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        for ch in &mut y {
            for v in ch.iter_mut() {
                *v += 0.05 * rms * normal(&mut seed);
            }
        }
        let record = Record {
            sample_hz: fs,
            names: vec!["a".into(), "b".into()],
            channels: y,
        };
        let found = ssi(
            &record,
            &SsiRequest {
                band_hz: Some((0.5, 4.0)),
                max_order: 20,
                modes: 2,
            },
        )
        .expect("it identifies");
        assert_eq!(found.modes.len(), 2, "{:?}", found.modes);
        for (m, &(f, z, shape)) in found.modes.iter().zip(&modes) {
            assert!((m.frequency_hz / f - 1.0).abs() < 0.01, "{m:?}");
            assert!((m.zeta / z - 1.0).abs() < 0.3, "{m:?}");
            let expected = [shape[0], shape[1]];
            let got: Vec<Cx> = m.shape.iter().map(|&v| Cx::new(v, 0.0)).collect();
            let want: Vec<Cx> = expected.iter().map(|&v| Cx::new(v, 0.0)).collect();
            assert!(mac(&got, &want) > 0.98, "{m:?}");
        }
        assert!(found.mac[0][1] < 0.5, "{:?}", found.mac);
    }
}

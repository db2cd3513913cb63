//! The control-oriented Galerkin model of the cable in the time domain (docs/model.md §12;
//! dissertation §3.2, Johnson et al. 2003).
//!
//! v(ξ, t) = Σ q_j·φ_j(ξ) with N sines sin(jπξ), the static-deflection shape of each point
//! force (the taut string's triangle t_a(ξ) = min(ξ, a)·(1 − max(ξ, a))) and, for λ² > 0, the
//! sag term's (the parabola ξ(1 − ξ)/2). In physical units, with ξ = x/L:
//!
//! ```text
//! M = m·L·⟨φ_i, φ_j⟩,  K = (T/L)·(⟨φ_i′, φ_j′⟩ + λ²·∫φ_i·∫φ_j),  force F at a: F·φ(a)
//! ```
//!
//! The integrals are closed-form (−t_a″ = δ_a and −p″ = 1 give ⟨t_a′, φ′⟩ = φ(a),
//! ⟨p′, φ′⟩ = ∫φ); the products of the polynomial shapes by Gauss–Legendre quadrature on
//! their pieces (exact). The bare cable is then diagonalised (K·Φ = M·Φ·Ω², ΦᵀMΦ = I): in the
//! modal coordinates η (q = Φη) the cable is N + 2 independent oscillators with
//! mass-proportional damping 2ζ_jω_j = a, coupled only through the point forces, so one
//! right-hand side costs O(N).

use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// The bare cable in modal coordinates.
#[derive(Clone, Debug)]
pub struct CableTd {
    /// Chord length, m.
    pub length_m: f64,
    /// Mass per length, kg/m.
    pub mass_per_m: f64,
    /// Tension, N.
    pub tension_n: f64,
    /// Irvine's λ².
    pub lambda2: f64,
    /// The Galerkin basis.
    basis: Basis,
    /// ω_j of the modal coordinates, rad/s, increasing.
    pub omega: Vec<f64>,
    /// Φ: basis coordinates per modal coordinate (columns).
    phi: DMatrix<f64>,
    /// ∫v dξ per modal coordinate (the uniform load's and the sag term's shape).
    pub uniform: Vec<f64>,
}

/// Point forces closer than this (ξ) share one static shape. Two triangles Δξ apart leave a
/// difference whose mass is O(Δξ²): at Δξ ≈ 10⁻⁹ the mass matrix is no longer positive
/// definite in f64, and well before that the difference is a stiff coordinate (ω ∝ Δξ^−½)
/// that the explicit integrator must resolve (10× the steps at Δξ = 10⁻⁷ on the 93 m cable).
/// Merged at 10⁻⁵ (0.9 mm on 93 m), the load's response at the device changes by O(Δξ).
pub const MERGE_APART: f64 = 1e-5;

/// The Gauss–Legendre nodes and weights on [−1, 1], 4 points (exact to degree 7).
const GAUSS: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

fn triangle(a: f64, x: f64) -> f64 {
    x.min(a) * (1.0 - x.max(a))
}

fn parabola(x: f64) -> f64 {
    0.5 * x * (1.0 - x)
}

/// ∫₀¹ f·g over the pieces split at `breaks` (f·g polynomial of degree ≤ 7 on each).
fn piecewise(f: impl Fn(f64) -> f64, breaks: &[f64]) -> f64 {
    let mut cuts = vec![0.0, 1.0];
    cuts.extend(breaks.iter().copied().filter(|b| *b > 0.0 && *b < 1.0));
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    cuts.windows(2)
        .map(|w| {
            let (mid, half) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
            GAUSS
                .iter()
                .map(|(x, wt)| wt * f(mid + half * x))
                .sum::<f64>()
                * half
        })
        .sum()
}

/// The static shapes' sine coefficients c_k = 2⟨f, sin kπξ⟩ (so f = Σ c_k·sin kπξ):
/// 2 sin(kπa)/(kπ)² for the triangle at a, 2(1 − (−1)^k)/(kπ)³ for the parabola.
fn sine_coefficient(shape: Option<f64>, k: usize) -> f64 {
    let kp = k as f64 * PI;
    match shape {
        Some(a) => 2.0 * (kp * a).sin() / (kp * kp),
        None => {
            if k % 2 == 1 {
                4.0 / kp.powi(3)
            } else {
                0.0
            }
        }
    }
}

/// The basis: N sines, then the static shapes (triangles at `points`, the parabola)
/// orthogonalised against the sines in closed form, f̃ = f − Σ_{k≤N} c_k·sin kπξ, so that
/// mass and stiffness are block diagonal between sines and static shapes (apart from the sag
/// term) and the static block is computed without the cancellation of a raw basis.
#[derive(Clone, Debug)]
struct Basis {
    sines: usize,
    /// None: the parabola; Some(a): the triangle at a.
    statics: Vec<Option<f64>>,
}

impl Basis {
    fn len(&self) -> usize {
        self.sines + self.statics.len()
    }

    fn raw(shape: Option<f64>, x: f64) -> f64 {
        match shape {
            Some(a) => triangle(a, x),
            None => parabola(x),
        }
    }

    fn at(&self, i: usize, x: f64) -> f64 {
        if i < self.sines {
            return ((i + 1) as f64 * PI * x).sin();
        }
        let shape = self.statics[i - self.sines];
        let tail: f64 = (1..=self.sines)
            .map(|k| sine_coefficient(shape, k) * (k as f64 * PI * x).sin())
            .sum();
        Self::raw(shape, x) - tail
    }

    fn integral(&self, i: usize) -> f64 {
        let sine_int = |k: usize| {
            if k % 2 == 1 {
                2.0 / (k as f64 * PI)
            } else {
                0.0
            }
        };
        if i < self.sines {
            return sine_int(i + 1);
        }
        let shape = self.statics[i - self.sines];
        let raw = match shape {
            Some(a) => 0.5 * a * (1.0 - a),
            None => 1.0 / 12.0,
        };
        raw - (1..=self.sines)
            .map(|k| sine_coefficient(shape, k) * sine_int(k))
            .sum::<f64>()
    }

    /// ⟨f_i, f_j⟩ and ⟨f_i′, f_j′⟩ of two static shapes, orthogonalised: the raw products
    /// less ½Σ c_ik·c_jk (times (kπ)² for the derivatives). −t_a″ = δ_a and −p″ = 1 give
    /// ⟨t_a′, t_b′⟩ = t_b(a), ⟨t_a′, p′⟩ = p(a), ⟨p′, p′⟩ = 1/12.
    fn static_products(&self, i: usize, j: usize) -> (f64, f64) {
        let (fi, fj) = (self.statics[i], self.statics[j]);
        let breaks: Vec<f64> = [fi, fj].iter().flatten().copied().collect();
        let mass = piecewise(|x| Self::raw(fi, x) * Self::raw(fj, x), &breaks);
        let deriv = match (fi, fj) {
            (Some(a), Some(b)) => triangle(b, a),
            (Some(a), None) | (None, Some(a)) => parabola(a),
            (None, None) => 1.0 / 12.0,
        };
        let (mut m_tail, mut k_tail) = (0.0, 0.0);
        for k in 1..=self.sines {
            let cc = 0.5 * sine_coefficient(fi, k) * sine_coefficient(fj, k);
            m_tail += cc;
            k_tail += cc * (k as f64 * PI).powi(2);
        }
        (mass - m_tail, deriv - k_tail)
    }
}

impl CableTd {
    /// The model of a cable of length `length_m`, `mass_per_m`, tension `tension_n` and
    /// Irvine's `lambda2`, with `sines` sines and the static shapes of point forces at
    /// `points` (ξ; points within [`MERGE_APART`] of one before are merged: that one's shape
    /// carries both).
    pub fn new(
        length_m: f64,
        mass_per_m: f64,
        tension_n: f64,
        lambda2: f64,
        sines: usize,
        points: &[f64],
    ) -> Self {
        let mut statics: Vec<Option<f64>> = Vec::new();
        for &p in points {
            if !statics
                .iter()
                .flatten()
                .any(|q| (q - p).abs() < MERGE_APART)
            {
                statics.push(Some(p));
            }
        }
        if lambda2 > 0.0 {
            statics.push(None);
        }
        let basis = Basis { sines, statics };
        let n = basis.len();
        let (mut gram, mut stiff) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        for k in 0..sines {
            let kp = (k + 1) as f64 * PI;
            gram[(k, k)] = 0.5;
            stiff[(k, k)] = 0.5 * kp * kp;
        }
        for i in 0..basis.statics.len() {
            for j in i..basis.statics.len() {
                let (m, k) = basis.static_products(i, j);
                let (a, b) = (sines + i, sines + j);
                gram[(a, b)] = m;
                gram[(b, a)] = m;
                stiff[(a, b)] = k;
                stiff[(b, a)] = k;
            }
        }
        let ints: Vec<f64> = (0..n).map(|i| basis.integral(i)).collect();
        for i in 0..n {
            for j in 0..n {
                stiff[(i, j)] += lambda2 * ints[i] * ints[j];
            }
        }
        let mass = gram * (mass_per_m * length_m);
        let stiff = stiff * (tension_n / length_m);
        // K Φ = M Φ Ω²: with M = LLᵀ, the symmetric L⁻¹KL⁻ᵀ = VΩ²Vᵀ and Φ = L⁻ᵀV.
        let chol = mass
            .cholesky()
            .expect("the orthogonalised Galerkin basis is linearly independent");
        let l_inv = chol
            .l()
            .try_inverse()
            .expect("a Cholesky factor is invertible");
        let a = &l_inv * &stiff * l_inv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let eig = a.symmetric_eigen();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&x, &y| eig.eigenvalues[x].total_cmp(&eig.eigenvalues[y]));
        let v = DMatrix::from_fn(n, n, |r, c| eig.eigenvectors[(r, order[c])]);
        let phi = l_inv.transpose() * v;
        let omega = order
            .iter()
            .map(|&c| eig.eigenvalues[c].max(0.0).sqrt())
            .collect();
        let uniform = (phi.transpose() * DVector::from_vec(ints))
            .iter()
            .copied()
            .collect();
        Self {
            length_m,
            mass_per_m,
            tension_n,
            lambda2,
            basis,
            omega,
            phi,
            uniform,
        }
    }

    /// Modal coordinates.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// Whether the model has no coordinates (never).
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// ψ(ξ) = Φᵀφ(ξ): the displacement at ξ per modal coordinate (v(ξ) = ψ(ξ)·η).
    pub fn at(&self, xi: f64) -> Vec<f64> {
        let n = self.len();
        let basis: Vec<f64> = (0..n).map(|i| self.basis.at(i, xi)).collect();
        (0..n)
            .map(|c| (0..n).map(|r| self.phi[(r, c)] * basis[r]).sum())
            .collect()
    }

    /// The modal coordinates of the displacement field v(ξ) (m) by the mass-weighted
    /// projection η = ΦᵀM·q, q the Galerkin coordinates of v (least squares in ⟨·,·⟩).
    pub fn project(&self, v: impl Fn(f64) -> f64) -> Vec<f64> {
        let n = self.len();
        let mut breaks: Vec<f64> = self.basis.statics.iter().flatten().copied().collect();
        breaks.extend((1..256).map(|k| k as f64 / 256.0));
        let rhs = DVector::from_fn(n, |i, _| {
            piecewise(|x| self.basis.at(i, x) * v(x), &breaks) * self.mass_per_m * self.length_m
        });
        (self.phi.transpose() * rhs).iter().copied().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bare_string_has_the_string_s_frequencies() {
        let (l, m, t): (f64, f64, f64) = (93.0, 114.09, 5.017e6);
        let w0 = PI / l * (t / m).sqrt();
        let c = CableTd::new(l, m, t, 0.0, 20, &[0.05, 0.3]);
        // Sines and triangles span the first 20 string modes exactly (each triangle is a
        // combination of all sines: the two extra coordinates are the stiff remainders).
        for k in 0..20 {
            let want = (k + 1) as f64 * w0;
            assert!(
                (c.omega[k] / want - 1.0).abs() < 1e-9,
                "mode {}: {} vs {want}",
                k + 1,
                c.omega[k]
            );
        }
        assert!(c.omega[20] > 20.0 * w0);
    }

    #[test]
    fn the_sagging_cable_has_irvine_s_first_symmetric_root() {
        // λ² = 10: Ω/π = 1.345125 (docs/model.md §8); the parabola carries the sag term.
        let c = CableTd::new(1.0, 1.0, 1.0, 10.0, 30, &[0.2]);
        let w0 = PI;
        let s1 = c.omega.iter().map(|w| w / w0).find(|f| *f > 1.2).unwrap();
        assert!((s1 - 1.345125).abs() < 2e-4, "{s1}");
        assert!(
            c.omega.iter().any(|w| (w / w0 - 2.0).abs() < 1e-9),
            "antisymmetric mode 2"
        );
    }

    #[test]
    fn a_load_beside_the_device_shares_its_shape() {
        // Loads 10⁻⁶ to 10⁻¹² of the span from the device made the mass matrix singular
        // (a panic in Cholesky at 10⁻⁹); within MERGE_APART they share the device's shape.
        for offset in [1e-6, 1.08e-9, 1e-10, 1e-12, 0.0] {
            let c = CableTd::new(93.0, 114.09, 5.017e6, 0.01, 20, &[0.5, 0.5 + offset]);
            assert_eq!(c.len(), 22, "{offset}");
            assert!(
                c.omega.iter().all(|w| w.is_finite() && *w > 0.0),
                "{offset}"
            );
        }
        let c = CableTd::new(
            93.0,
            114.09,
            5.017e6,
            0.0,
            20,
            &[0.5, 0.5 + 2.0 * MERGE_APART],
        );
        assert_eq!(c.len(), 22);
    }

    #[test]
    fn shapes_and_projection_agree() {
        let c = CableTd::new(10.0, 2.0, 1e4, 0.0, 12, &[0.1]);
        let eta = c.project(|x| (PI * x).sin() * 0.3);
        let v = c.at(0.5).iter().zip(&eta).map(|(a, b)| a * b).sum::<f64>();
        assert!((v - 0.3).abs() < 1e-9, "{v}");
    }
}

//! The cable in modal coordinates: the Galerkin model the time domain and the periodic
//! orbits of the amplitude study share (docs/model.md §12;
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

use crate::model::string_basis::{StringBasis, piecewise};
use nalgebra::{DMatrix, DVector};
#[cfg(test)]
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
    basis: StringBasis,
    /// ω_j of the modal coordinates, rad/s, increasing.
    pub omega: Vec<f64>,
    /// Φ: basis coordinates per modal coordinate (columns).
    phi: DMatrix<f64>,
    /// ∫v dξ per modal coordinate (the uniform load's and the sag term's shape).
    pub uniform: Vec<f64>,
}

pub use crate::model::string_basis::MERGE_APART;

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
        let basis = StringBasis::new(sines, points, lambda2 > 0.0);
        let n = basis.len();
        let (gram, stiff) = basis.matrices(lambda2);
        let ints: Vec<f64> = (0..n).map(|i| basis.integral(i)).collect();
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
        let mut breaks: Vec<f64> = self.basis.points().collect();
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

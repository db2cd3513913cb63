//! The Galerkin basis of the string (taut or sagging) that the time domain
//! ([`super::modal_cable`]) and the independent eigen-solver ([`super::galerkin`]) share:
//! N sines sin(kπξ), the static deflection shapes of point forces (the triangle
//! t_a(ξ) = min(ξ, a)·(1 − max(ξ, a))) and the sag term's (the parabola ξ(1 − ξ)/2), each
//! static shape orthogonalised against the sines in closed form. Its Gram and stiffness
//! matrices are those of the PDE of docs/model.md §3; the products of the polynomial shapes
//! are exact (Gauss–Legendre on their pieces).

use nalgebra::DMatrix;
use std::f64::consts::PI;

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
pub fn piecewise(f: impl Fn(f64) -> f64, breaks: &[f64]) -> f64 {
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
pub struct StringBasis {
    sines: usize,
    /// None: the parabola; Some(a): the triangle at a.
    statics: Vec<Option<f64>>,
}

impl StringBasis {
    /// `sines` sines, the triangles of point forces at `points` (ξ; a point within
    /// [`MERGE_APART`] of one before is merged into it: that one's shape carries both) and,
    /// with `parabola`, the sag term's shape.
    pub fn new(sines: usize, points: &[f64], parabola: bool) -> Self {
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
        if parabola {
            statics.push(None);
        }
        StringBasis { sines, statics }
    }

    /// The number of shapes.
    pub fn len(&self) -> usize {
        self.sines + self.statics.len()
    }

    /// Whether there are none (never: a basis has its sines).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The points whose triangles the basis carries.
    pub fn points(&self) -> impl Iterator<Item = f64> + '_ {
        self.statics.iter().flatten().copied()
    }

    /// Every shape's value at x.
    pub fn values_at(&self, x: f64) -> Vec<f64> {
        (0..self.len()).map(|i| self.at(i, x)).collect()
    }

    /// The Gram matrix ⟨φ_i, φ_j⟩ and the stiffness ⟨φ_i′, φ_j′⟩ + λ²·∫φ_i·∫φ_j of the
    /// nondimensional string (docs/model.md §3): block diagonal between the sines and the
    /// static shapes apart from the sag term.
    pub fn matrices(&self, lambda2: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        let (sines, n) = (self.sines, self.len());
        let (mut gram, mut stiff) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        for k in 0..sines {
            let kp = (k + 1) as f64 * PI;
            gram[(k, k)] = 0.5;
            stiff[(k, k)] = 0.5 * kp * kp;
        }
        for i in 0..self.statics.len() {
            for j in i..self.statics.len() {
                let (m, k) = self.static_products(i, j);
                let (a, b) = (sines + i, sines + j);
                gram[(a, b)] = m;
                gram[(b, a)] = m;
                stiff[(a, b)] = k;
                stiff[(b, a)] = k;
            }
        }
        let ints: Vec<f64> = (0..n).map(|i| self.integral(i)).collect();
        for i in 0..n {
            for j in 0..n {
                stiff[(i, j)] += lambda2 * ints[i] * ints[j];
            }
        }
        (gram, stiff)
    }

    fn raw(shape: Option<f64>, x: f64) -> f64 {
        match shape {
            Some(a) => triangle(a, x),
            None => parabola(x),
        }
    }

    /// Shape i at x.
    pub fn at(&self, i: usize, x: f64) -> f64 {
        if i < self.sines {
            return ((i + 1) as f64 * PI * x).sin();
        }
        let shape = self.statics[i - self.sines];
        let tail: f64 = (1..=self.sines)
            .map(|k| sine_coefficient(shape, k) * (k as f64 * PI * x).sin())
            .sum();
        Self::raw(shape, x) - tail
    }

    /// ∫₀¹ of shape i.
    pub fn integral(&self, i: usize) -> f64 {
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
        if (fi, fj) == (None, None) {
            // ⟨p̃, p̃⟩ is a tail of size ~N⁻⁵: summed directly rather than by cancellation.
            let tail: f64 = (self.sines + 1..self.sines + 200_000)
                .rev()
                .map(|k| 0.5 * sine_coefficient(None, k).powi(2))
                .sum();
            let k_tail: f64 = (1..=self.sines)
                .map(|k| 0.5 * sine_coefficient(None, k).powi(2) * (k as f64 * PI).powi(2))
                .sum();
            return (tail, 1.0 / 12.0 - k_tail);
        }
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

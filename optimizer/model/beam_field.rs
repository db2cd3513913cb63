//! Displacement fields of the tensioned beam with a point device (docs/model.md §10): the forced
//! response to a uniform harmonic load and the mode shapes, by linear algebra on the
//! boundary-value problem rather than through the characteristic function.
//!
//! In units of fL²/T: v''''/ξ² − v'' + κ²v = 1 − Z·v(a)·δ(x − a), κ² = π²(S² + c̄S), with
//! clamped or hinged ends. On each side of the device v = v_p + Σ c_k φ_k with the particular
//! solution v_p = 1/κ² and four free solutions that stay bounded on their piece: cosh(p₁t) and
//! sinh(p₁t)/p₁ of the string-like family, e^{−p₂t} and e^{−p₂(ℓ−t)} of the boundary-layer one
//! (t measured from the piece's own end, ℓ its length). Eight conditions fix the eight
//! coefficients: two at each end, continuity of v, v′, v″ and the shear jump
//! [v′ − v‴/ξ²] = Z·v(a) at the device. Without the load the 8×8 matrix is singular exactly at
//! the roots of the characteristic function, which its tests use as an independent check.

use super::beam::{Ends, even_hyp, inverses};
use super::complex::Complex;
use nalgebra::{Complex as Z, DMatrix, DVector};

type C = Complex<f64>;

fn z(c: C) -> Z<f64> {
    Z::new(c.re, c.im)
}

fn c(z: Z<f64>) -> C {
    C::new(z.re, z.im)
}

/// The two families' P = p² for κ²: P₁ = 2κ²/(1 + w), P₂ = ξ²(1 + w)/2, w = √(1 − 4κ²/ξ²).
fn families(kappa2: C, xi: f64) -> [C; 2] {
    let w = (C::one() - kappa2.scale(4.0 / (xi * xi))).sqrt();
    let one_w = w + 1.0;
    [(kappa2 / one_w).scale(2.0), one_w.scale(xi * xi * 0.5)]
}

/// The beam's field: coefficients of the four free solutions on each piece between the ends
/// and the devices.
#[derive(Clone, Debug)]
pub struct BeamField {
    big_p: [C; 2],
    /// The pieces' ends: 0, the device positions (increasing), 1.
    cuts: Vec<f64>,
    /// Each piece's coefficients, its solutions measured from its left end (t = x − x₀).
    coef: Vec<[C; 4]>,
    particular: C,
}

/// The four free solutions on a piece of length `len` and their first three derivatives in t,
/// at t: `[solution][derivative]`.
fn basis(big_p: [C; 2], len: f64, t: f64) -> [[C; 4]; 4] {
    let (p1, p2) = (big_p[0].sqrt(), big_p[1].sqrt());
    let (pp1, pp2) = (big_p[0], big_p[1]);
    // even_hyp is scaled by e^{−t·Re p₁}; undo it (the string-like family stays moderate).
    let (inv_p, inv_2p2) = inverses(p1);
    let h = even_hyp(p1, inv_p, inv_2p2, t, true);
    let unscale = (t * p1.re).exp();
    let (ch, sh) = (h.c.scale(unscale), h.s.scale(unscale));
    let e0 = (-(p2 * t)).exp();
    let e1 = (-(p2 * (len - t))).exp();
    [
        [ch, pp1 * sh, pp1 * ch, pp1 * pp1 * sh],
        [sh, ch, pp1 * sh, pp1 * ch],
        [e0, -(p2 * e0), pp2 * e0, -(p2 * pp2 * e0)],
        [e1, p2 * e1, pp2 * e1, p2 * pp2 * e1],
    ]
}

/// The pieces' ends for devices at `devices` (position, Z·L/T), by increasing position.
fn cuts(devices: &[(f64, C)]) -> Vec<f64> {
    let mut cuts = vec![0.0];
    cuts.extend(devices.iter().map(|d| d.0));
    cuts.push(1.0);
    cuts
}

/// The 4(p + 1)-square matrix and the right-hand side per unit load, for devices (position,
/// term Z·L/T) by increasing position. Unknowns: each piece's four coefficients in turn. Rows:
/// the two conditions at x = 0, the two at x = 1, then per device continuity of v, v′, v″ and
/// the shear jump [v′ − v‴/ξ²] − Z·v = Z·v_p.
fn system(
    kappa2: C,
    devices: &[(f64, C)],
    xi: f64,
    ends: Ends,
) -> (DMatrix<Z<f64>>, DVector<Z<f64>>) {
    let big_p = families(kappa2, xi);
    let cuts = cuts(devices);
    let pieces = cuts.len() - 1;
    let n = 4 * pieces;
    let end_derivative = match ends {
        Ends::Clamped => 1,
        Ends::Hinged => 2,
    };
    let len = |k: usize| cuts[k + 1] - cuts[k];
    let vp = C::one() / kappa2;
    let inv_xi2 = 1.0 / (xi * xi);
    let shear = |d: &[C; 4]| d[1] - d[3].scale(inv_xi2);
    let mut m = DMatrix::<Z<f64>>::zeros(n, n);
    let mut rhs = DVector::<Z<f64>>::zeros(n);
    let first = basis(big_p, len(0), 0.0);
    let last = basis(big_p, len(pieces - 1), len(pieces - 1));
    let right = 4 * (pieces - 1);
    for k in 0..4 {
        m[(0, k)] = z(first[k][0]);
        m[(1, k)] = z(first[k][end_derivative]);
        m[(2, right + k)] = z(last[k][0]);
        m[(3, right + k)] = z(last[k][end_derivative]);
    }
    rhs[0] = z(-vp);
    rhs[2] = z(-vp);
    for (j, &(_, zd)) in devices.iter().enumerate() {
        let (l, r, row) = (4 * j, 4 * (j + 1), 4 + 4 * j);
        let before = basis(big_p, len(j), len(j));
        let after = basis(big_p, len(j + 1), 0.0);
        for k in 0..4 {
            for d in 0..3 {
                m[(row + d, l + k)] = z(before[k][d]);
                m[(row + d, r + k)] = -z(after[k][d]);
            }
            m[(row + 3, l + k)] = z(-shear(&before[k]) - zd * before[k][0]);
            m[(row + 3, r + k)] = z(shear(&after[k]));
        }
        rhs[row + 3] = z(zd * vp);
    }
    (m, rhs)
}

/// κ² = π²(S² + c̄S) at a root S with intrinsic damping c̄.
fn kappa2_at(s: C, intrinsic: f64) -> C {
    (s * s + s.scale(intrinsic)).scale(std::f64::consts::PI.powi(2))
}

impl BeamField {
    /// The piece holding x (a device's point belongs to the piece before it), its t and length.
    fn piece(&self, x: f64) -> (usize, f64, f64) {
        let k = self.cuts[1..self.cuts.len() - 1]
            .iter()
            .take_while(|&&cut| x > cut)
            .count();
        (k, x - self.cuts[k], self.cuts[k + 1] - self.cuts[k])
    }

    /// v at x ∈ [0, 1].
    pub fn at(&self, x: f64) -> C {
        let (piece, t, len) = self.piece(x);
        let f = basis(self.big_p, len, t);
        (0..4).fold(self.particular, |acc, k| {
            acc + self.coef[piece][k] * f[k][0]
        })
    }

    /// v at the stations x = i/n, i = 0..=n (as [`Self::at`] gives them), by recurrences on
    /// each piece: e^{±p₁t} and e^{−p₂t} forward, e^{−p₂(ℓ−t)} backward, one complex
    /// multiplication each per station (rounding grows like n·ε). Where p₁ is small
    /// (sinh(p₁t)/p₁ by a difference would cancel) station by station.
    pub fn stations(&self, n: usize) -> Vec<C> {
        let (p1, p2) = (self.big_p[0].sqrt(), self.big_p[1].sqrt());
        if n == 0 || p1.abs() < 1e-2 {
            return (0..=n)
                .map(|i| self.at(i as f64 / n.max(1) as f64))
                .collect();
        }
        let h = 1.0 / n as f64;
        let mut out = vec![C::zero(); n + 1];
        let mut i0 = 0;
        while i0 <= n {
            let (piece, t0, len) = self.piece(i0 as f64 / n as f64);
            // The stations of this piece: those `piece` assigns to it.
            let count = (i0..=n)
                .take_while(|&i| self.piece(i as f64 / n as f64).0 == piece)
                .count();
            let (up, down, decay) = ((p1 * h).exp(), (-(p1 * h)).exp(), (-(p2 * h)).exp());
            // e^{−p₂(ℓ − t_j)} from the piece's last station back.
            let mut far = vec![C::zero(); count];
            far[count - 1] = (-(p2 * (len - t0 - (count - 1) as f64 * h))).exp();
            for j in (0..count - 1).rev() {
                far[j] = far[j + 1] * decay;
            }
            let [c0, c1, c2, c3] = self.coef[piece];
            let half_inv_p = p1.recip().scale(0.5);
            let (mut plus, mut minus, mut near) =
                ((p1 * t0).exp(), (-(p1 * t0)).exp(), (-(p2 * t0)).exp());
            for (j, &e1) in far.iter().enumerate() {
                let ch = (plus + minus).scale(0.5);
                let sh = (plus - minus) * half_inv_p;
                out[i0 + j] = self.particular + c0 * ch + c1 * sh + c2 * near + c3 * e1;
                plus *= up;
                minus *= down;
                near *= decay;
            }
            i0 += count;
        }
        out
    }

    fn from_solution(big_p: [C; 2], cuts: Vec<f64>, x: &DVector<Z<f64>>, particular: C) -> Self {
        let coef = (0..cuts.len() - 1)
            .map(|p| std::array::from_fn(|k| c(x[4 * p + k])))
            .collect();
        Self {
            big_p,
            cuts,
            coef,
            particular,
        }
    }

    /// The response to a unit uniform load at κ² with device term `zd` at `a`; `None` where
    /// the problem is singular (at a root).
    pub fn forced(kappa2: C, zd: C, a: f64, xi: f64, ends: Ends) -> Option<Self> {
        Self::forced_with(kappa2, &[(a, zd)], xi, ends)
    }

    /// [`Self::forced`] with several devices, (position, Z·L/T) by increasing position.
    pub fn forced_with(kappa2: C, devices: &[(f64, C)], xi: f64, ends: Ends) -> Option<Self> {
        let (m, rhs) = system(kappa2, devices, xi, ends);
        let x = m.lu().solve(&rhs)?;
        Some(Self::from_solution(
            families(kappa2, xi),
            cuts(devices),
            &x,
            C::one() / kappa2,
        ))
    }

    /// The free vibration at a root S (κ² = π²S²) with device term `zd`: the null vector of
    /// the unloaded problem, unnormalised.
    pub fn free(s: C, zd: C, a: f64, xi: f64, ends: Ends) -> Self {
        Self::free_with(s, 0.0, &[(a, zd)], xi, ends)
    }

    /// [`Self::free`] with several devices and intrinsic damping c̄. LU with full pivoting, P·M·Q = L·U: at a root the
    /// last pivot is the one that vanishes, so U·y = 0 with y_n = 1 solved upwards and x = Q·y
    /// (checked against the smallest singular vector, [`Self::free_by_svd`], in a test).
    pub fn free_with(s: C, intrinsic: f64, devices: &[(f64, C)], xi: f64, ends: Ends) -> Self {
        let kappa2 = kappa2_at(s, intrinsic);
        let (m, _) = system(kappa2, devices, xi, ends);
        let n = m.nrows();
        let lu = m.full_piv_lu();
        let u = lu.u();
        let mut y = DVector::<Z<f64>>::zeros(n);
        y[n - 1] = Z::new(1.0, 0.0);
        for i in (0..n - 1).rev() {
            let sum = ((i + 1)..n).fold(Z::new(0.0, 0.0), |acc, j| acc + u[(i, j)] * y[j]);
            y[i] = -sum / u[(i, i)];
        }
        if !y.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
            return Self::free_by_svd_with(s, intrinsic, devices, xi, ends);
        }
        lu.q().inv_permute_rows(&mut y);
        Self::from_solution(families(kappa2, xi), cuts(devices), &y, C::zero())
    }

    /// [`Self::free`] by the smallest singular vector of the unloaded problem.
    pub fn free_by_svd(s: C, zd: C, a: f64, xi: f64, ends: Ends) -> Self {
        Self::free_by_svd_with(s, 0.0, &[(a, zd)], xi, ends)
    }

    fn free_by_svd_with(s: C, intrinsic: f64, devices: &[(f64, C)], xi: f64, ends: Ends) -> Self {
        let kappa2 = kappa2_at(s, intrinsic);
        let (m, _) = system(kappa2, devices, xi, ends);
        let n = m.nrows();
        let svd = m.svd(false, true);
        let v_t = svd.v_t.expect("requested");
        let k = (0..n)
            .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
            .expect("a square matrix");
        let x: DVector<Z<f64>> = v_t.row(k).adjoint();
        Self::from_solution(families(kappa2, xi), cuts(devices), &x, C::zero())
    }
}

/// The determinant of the unloaded problem at S with device term `zd`: zero exactly at the
/// roots (a normalisation that depends on S, unlike the characteristic function's).
pub fn determinant(s: C, zd: C, a: f64, xi: f64, ends: Ends) -> C {
    determinant_with(s, 0.0, &[(a, zd)], xi, ends)
}

/// [`determinant`] with several devices, (position, Z·L/T) by increasing position, and
/// intrinsic damping c̄.
pub fn determinant_with(s: C, intrinsic: f64, devices: &[(f64, C)], xi: f64, ends: Ends) -> C {
    c(system(kappa2_at(s, intrinsic), devices, xi, ends)
        .0
        .determinant())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::beam::{Along, beam_pieces};

    #[test]
    fn the_characteristic_terms_have_the_boundary_value_problem_s_roots() {
        // det M(Z) is affine in Z = q·X, as F = D·(t_D + X·t_N) is in X: the two agree up to
        // a factor that depends on S only, for every device.
        let pi = std::f64::consts::PI;
        for ends in Ends::ALL {
            for (s, a, xi) in [
                (C::new(-0.1, 1.3), 0.3, 7.0),
                (C::new(-0.02, 2.7), 0.05, 50.0),
                (C::new(-0.5, 0.2), 0.5, 5.0),
                (C::new(-0.01, 5.2), 0.02, 150.0),
                (C::new(-0.003, 3.1), 0.01, 2000.0),
                (C::new(-2.0, 0.0), 0.2, 20.0),
                (C::new(0.01, 12.0), 0.7, 30.0),
                (C::new(-3.0, 40.0), 0.1, 8.0),
            ] {
                let t = beam_pieces(s, a, xi, ends, Along::S);
                let q = s.scale(pi);
                let ratio = |x: C| determinant(s, q * x, a, xi, ends) / (t.td.v + x * t.tn.v);
                let (r0, r1, r2) = (
                    ratio(C::zero()),
                    ratio(C::new(0.7, -0.4)),
                    ratio(C::new(-3.0, 25.0)),
                );
                for r in [r1, r2] {
                    assert!(
                        (r / r0 - C::one()).abs() < 1e-8,
                        "{ends:?} ξ {xi} a {a} S {s:?}: {r0:?} vs {r:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn stations_by_recurrence_are_the_field_at_each_station() {
        for (xi, ends, a, kappa2, zd) in [
            (
                8.0,
                Ends::Clamped,
                0.3,
                C::new(-20.0, 3.0),
                C::new(4.0, 1.0),
            ),
            (
                60.0,
                Ends::Hinged,
                0.05,
                C::new(-90.0, 9.0),
                C::new(1.0, 8.0),
            ),
            (
                500.0,
                Ends::Clamped,
                0.5,
                C::new(-400.0, 10.0),
                C::new(0.5, 2.0),
            ),
            (
                200.0,
                Ends::Clamped,
                0.02,
                C::new(-10.0, 1.0),
                C::new(30.0, 5.0),
            ),
        ] {
            let field = BeamField::forced(kappa2, zd, a, xi, ends).unwrap();
            // Against the field's own size (with n = 1 both stations are ends, where v = 0).
            let size = (0..=400)
                .map(|i| field.at(i as f64 / 400.0).abs())
                .fold(0.0, f64::max);
            for n in [1, 7, 48, 200] {
                let fast = field.stations(n);
                for (i, v) in fast.iter().enumerate() {
                    let want = field.at(i as f64 / n as f64);
                    assert!(
                        (*v - want).abs() <= 1e-11 * size,
                        "ξ = {xi}, n = {n}, i = {i}: {v:?} vs {want:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_static_response_of_the_hinged_beam_is_its_sine_series() {
        // Uniform load on the bare hinged beam, κ → 0 limit taken at small κ²: v = Σ over odd n
        // of 4/(nπ)³ /(1 + (nπ/ξ)²)/(nπ)²·… compared through the series of the load.
        let xi = 6.0;
        let kappa2 = C::real(1e-3);
        let field = BeamField::forced(kappa2, C::zero(), 0.3, xi, Ends::Hinged).unwrap();
        let pi = std::f64::consts::PI;
        for x in [0.1, 0.3, 0.5, 0.8] {
            let series: f64 = (1..20000)
                .step_by(2)
                .map(|n| {
                    let k = n as f64 * pi;
                    4.0 / k * (k * x).sin() / (k * k * k * k / (xi * xi) + k * k + kappa2.re)
                })
                .sum();
            let v = field.at(x);
            assert!(
                (v.re - series).abs() < 1e-9 && v.im.abs() < 1e-12,
                "x {x}: {v:?} vs {series}"
            );
        }
    }
}

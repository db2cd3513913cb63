//! The linear part of the damped nonlinear mode (docs/model.md §11.4): the time domain's
//! modal cable at the element's point, a TMD's mass and spring, and a device list's other
//! devices condensed onto the point, as receptances of s.

use crate::design::PassiveKind;
use crate::model::complex::Complex;
use crate::model::modal_cable::CableTd;
use crate::model::network::Poly;

/// Points along the span the antinode is looked for on.
pub(super) const ANTINODE_POINTS: usize = 200;

/// The linear part: the cable's modal model at the device and a TMD's mass and spring.
#[derive(Clone, Debug)]
pub struct Linear {
    /// ω_j, rad/s.
    pub(super) omega: Vec<f64>,
    /// ψ_j at the device.
    pub(super) psi: Vec<f64>,
    /// The cable's mass-proportional damping a, 1/s.
    pub(super) damping_rate: f64,
    /// A TMD's (mass kg, spring N/m); None: the element is grounded.
    pub(super) tmd: Option<(f64, f64)>,
    /// ψ_j at the points the antinode is looked for on.
    pub(super) shapes: Vec<Vec<f64>>,
    /// A device list's other devices, linear as designed.
    pub(super) beside: Vec<Beside>,
}

/// A linear device beside the element (a device list's others, as designed): ψ_j at its
/// point and its point impedance z(s) = N(s)/D(s) in physical units (its force on the cable,
/// N, per metre of the cable's displacement there; s in rad/s).
#[derive(Clone, Debug)]
pub struct Beside {
    /// ψ_j at its point.
    pub(super) psi: Vec<f64>,
    /// What it is (its internal states and stored energy on the orbit).
    pub(super) kind: PassiveKind,
    /// N(s).
    numerator: Poly,
    /// D(s).
    denominator: Poly,
}

/// The modal cable beside other devices at one s: 1/D_j(s) and the effective weights ψ̃_j
/// ([`Linear::effective`]).
pub(super) struct Effective {
    /// 1/D_j(s).
    pub(super) modal: Vec<Complex<f64>>,
    /// ψ̃_j(s).
    pub(super) weights: Vec<Complex<f64>>,
    /// w_b(s): each other device's point moves by v_b = w_b·P under the element's force P.
    pub(super) displacements: Vec<Complex<f64>>,
}

/// The relative step of the difference quotients R′(s) and W′(s) take beside other devices
/// (the functions are analytic in s: the central difference is accurate to about its square).
const SLOPE_STEP: f64 = 1e-5;

impl Beside {
    /// The device `kind` where the cable's modes are ψ_j = `psi`.
    pub(super) fn new(psi: Vec<f64>, kind: PassiveKind) -> Self {
        let (numerator, denominator) = kind.impedance();
        Self {
            psi,
            kind,
            numerator,
            denominator,
        }
    }
}

impl Linear {
    /// The linear part of a device at ξ = `position` on `cable`, with the cable's damping
    /// rate a (1/s) and a TMD's (mass, spring).
    pub fn new(cable: &CableTd, position: f64, damping_rate: f64, tmd: Option<(f64, f64)>) -> Self {
        let shapes = (1..ANTINODE_POINTS)
            .map(|i| cable.at(i as f64 / ANTINODE_POINTS as f64))
            .collect();
        Self {
            omega: cable.omega.clone(),
            psi: cable.at(position),
            damping_rate,
            tmd,
            shapes,
            beside: Vec::new(),
        }
    }

    /// The same with linear devices beside the element: (ξ, the device) of each, its point
    /// impedance N(s)/D(s) in physical units ([`Beside`]), on `cable` (whose basis holds
    /// their static shapes). Their forces are condensed onto the element's point exactly: per
    /// harmonic, the other devices' displacements v_B = w·f solve
    /// (I + G_BB·Z)·w = −G_Ba, so that the cable sees the element's force through the
    /// effective modal weights ψ̃_j = ψ_j(a) + Σ_b ψ_j(b)·z_b·w_b.
    pub fn with_beside(mut self, cable: &CableTd, devices: &[(f64, PassiveKind)]) -> Self {
        self.beside = devices
            .iter()
            .map(|&(xi, kind)| Beside::new(cable.at(xi), kind))
            .collect();
        self
    }

    /// The other devices, in order.
    pub(super) fn beside(&self) -> &[Beside] {
        &self.beside
    }

    /// v_b, each other device's point's displacement under the element's force P·e^{st} on
    /// the cable (empty without any).
    pub(super) fn beside_displacements(
        &self,
        s: Complex<f64>,
        force: Complex<f64>,
    ) -> Vec<Complex<f64>> {
        self.effective(s, 0.0).map_or_else(Vec::new, |eff| {
            eff.displacements.iter().map(|&w| w * force).collect()
        })
    }

    /// ψ̃_j(s) beside other devices ([`Linear::with_beside`]); None without any.
    pub(super) fn effective(&self, s: Complex<f64>, extra: f64) -> Option<Effective> {
        if self.beside.is_empty() {
            return None;
        }
        let d: Vec<Complex<f64>> = self.modal_with(s, extra).collect();
        let g = |x: &[f64], y: &[f64]| {
            d.iter()
                .zip(x)
                .zip(y)
                .fold(Complex::zero(), |acc, ((d, &a), &b)| acc + d.scale(a * b))
        };
        let z: Vec<Complex<f64>> = self
            .beside
            .iter()
            .map(|b| b.numerator.eval(s).0 / b.denominator.eval(s).0)
            .collect();
        let n = self.beside.len();
        let mut a: Vec<Vec<Complex<f64>>> = (0..n)
            .map(|i| {
                let mut row: Vec<Complex<f64>> = (0..n)
                    .map(|k| g(&self.beside[i].psi, &self.beside[k].psi) * z[k])
                    .collect();
                row[i] += Complex::one();
                row.push(-g(&self.beside[i].psi, &self.psi));
                row
            })
            .collect();
        let w = solve_complex(&mut a)?;
        let weights: Vec<Complex<f64>> = (0..self.psi.len())
            .map(|j| {
                self.beside
                    .iter()
                    .zip(&z)
                    .zip(&w)
                    .fold(Complex::real(self.psi[j]), |acc, ((b, &zb), &wb)| {
                        acc + (zb * wb).scale(b.psi[j])
                    })
            })
            .collect();
        Some(Effective {
            modal: d,
            weights,
            displacements: w,
        })
    }

    /// Σ_j x_j·ψ̃_j/D_j(s): with `x` = ψ(a) the receptance G̃, with a span point's φ the
    /// shape W̃ (beside other devices; None without any).
    pub(super) fn effective_sum(
        &self,
        s: Complex<f64>,
        extra: f64,
        x: &[f64],
    ) -> Option<Complex<f64>> {
        let eff = self.effective(s, extra)?;
        Some(
            eff.modal
                .iter()
                .zip(&eff.weights)
                .zip(x)
                .fold(Complex::zero(), |acc, ((&d, &e), &p)| {
                    acc + (d * e).scale(p)
                }),
        )
    }

    /// f(s) and its derivative by the central difference ([`SLOPE_STEP`]).
    pub(super) fn with_slope(
        s: Complex<f64>,
        f: impl Fn(Complex<f64>) -> Complex<f64>,
    ) -> (Complex<f64>, Complex<f64>) {
        let h = SLOPE_STEP * s.abs().max(1.0);
        let (up, down) = (f(s + Complex::real(h)), f(s - Complex::real(h)));
        (f(s), (up - down).scale(0.5 / h))
    }

    /// Whether linear devices are beside the element.
    pub fn has_beside(&self) -> bool {
        !self.beside.is_empty()
    }

    /// 1/D_j(s) = 1/(ω_j² + s² + a·s) per modal coordinate.
    pub(super) fn modal(&self, s: Complex<f64>) -> impl Iterator<Item = Complex<f64>> + '_ {
        self.modal_with(s, 0.0)
    }

    /// 1/D_j(s) with the cable's damping rate raised by `extra` (1/s).
    pub(super) fn modal_with(
        &self,
        s: Complex<f64>,
        extra: f64,
    ) -> impl Iterator<Item = Complex<f64>> + '_ {
        let s2 = s * s + s.scale(self.damping_rate + extra);
        self.omega.iter().map(move |&wj| (s2 + wj * wj).recip())
    }

    /// The stroke's receptance R(s): r = −R·f for an element force f·e^{st}.
    pub(super) fn receptance(&self, s: Complex<f64>) -> Complex<f64> {
        self.receptance_with(s, 0.0)
    }

    /// R(s) with the cable's damping rate raised by `extra` (1/s): the homotopy's.
    pub(super) fn receptance_with(&self, s: Complex<f64>, extra: f64) -> Complex<f64> {
        let g = self.effective_sum(s, extra, &self.psi).unwrap_or_else(|| {
            self.modal_with(s, extra)
                .zip(&self.psi)
                .fold(Complex::zero(), |acc, (d, &p)| acc + d.scale(p * p))
        });
        match self.tmd {
            None => g,
            Some((mass, spring)) => {
                let q = g + (s * s).scale(mass).recip();
                q / (Complex::one() + q.scale(spring))
            }
        }
    }

    /// R(s) and dR/ds with the cable's damping rate raised by `extra` (1/s): G′ = −Σ ψ_j²·(2s +
    /// a)/D_j², Q′ = G′ − 2/(M·s³), R′ = Q′/(1 + K·Q)².
    pub(super) fn receptance_slope(
        &self,
        s: Complex<f64>,
        extra: f64,
    ) -> (Complex<f64>, Complex<f64>) {
        if self.has_beside() {
            return Self::with_slope(s, |s| self.receptance_with(s, extra));
        }
        let a = self.damping_rate + extra;
        let base = s * s + s.scale(a);
        let twice = s.scale(2.0) + Complex::real(a);
        let (mut g, mut dg) = (Complex::zero(), Complex::zero());
        for (&wj, &p) in self.omega.iter().zip(&self.psi) {
            let d = (base + wj * wj).recip();
            g += d.scale(p * p);
            dg -= (twice * d * d).scale(p * p);
        }
        match self.tmd {
            None => (g, dg),
            Some((mass, spring)) => {
                let q = g + (s * s).scale(mass).recip();
                let dq = dg - (s * s * s).scale(mass).recip().scale(2.0);
                let den = Complex::one() + q.scale(spring);
                (q / den, dq / (den * den))
            }
        }
    }

    /// W(s) = Σ_j φ_j(x)·ψ_j/D_j(s) at the span grid's point `at` (the cable's displacement
    /// there is −P·W for a device force P) and dW/ds.
    pub(super) fn shape_slope(&self, s: Complex<f64>, at: usize) -> (Complex<f64>, Complex<f64>) {
        if self.has_beside() {
            let phi = &self.shapes[at];
            return Self::with_slope(s, |s| {
                self.effective_sum(s, 0.0, phi)
                    .expect("devices are beside the element")
            });
        }
        let a = self.damping_rate;
        let twice = s.scale(2.0) + Complex::real(a);
        self.modal(s).zip(&self.psi).zip(&self.shapes[at]).fold(
            (Complex::zero(), Complex::zero()),
            |(w, dw), ((d, &p), &phi)| (w + d.scale(p * phi), dw - (twice * d * d).scale(p * phi)),
        )
    }

    /// The modal responses η_j = −ψ_j·P/D_j(s) to a device force P·e^{st} on the cable.
    pub(super) fn response(&self, s: Complex<f64>, force: Complex<f64>) -> Vec<Complex<f64>> {
        if let Some(eff) = self.effective(s, 0.0) {
            return eff
                .modal
                .iter()
                .zip(&eff.weights)
                .map(|(&d, &e)| -(force * d * e))
                .collect();
        }
        self.modal(s)
            .zip(&self.psi)
            .map(|(d, &p)| -(force * d).scale(p))
            .collect()
    }

    /// The largest |Σ_j ψ_j(x)·η_j| along the span, and the grid point where it is.
    pub(super) fn antinode(&self, eta: &[Complex<f64>]) -> (f64, usize) {
        self.shapes
            .iter()
            .enumerate()
            .map(|(i, psi)| {
                let v = psi
                    .iter()
                    .zip(eta)
                    .fold(Complex::zero(), |acc, (a, b)| acc + b.scale(*a));
                (v.abs(), i)
            })
            .fold((0.0, 0), |m, v| if v.0 > m.0 { v } else { m })
    }

    /// The force the device puts on the cable (positive against it), per harmonic, from the
    /// stroke's c_k and the element's f_k: f_k, or K·c_k + f_k beside a TMD's spring.
    pub(super) fn device_force(&self, c: Complex<f64>, f: Complex<f64>) -> Complex<f64> {
        match self.tmd {
            None => f,
            Some((_, spring)) => c.scale(spring) + f,
        }
    }
}

/// The solution of the square complex system [A | b] (the last column b), by Gaussian
/// elimination with partial pivoting; None where A is singular.
pub(super) fn solve_complex(a: &mut [Vec<Complex<f64>>]) -> Option<Vec<Complex<f64>>> {
    let n = a.len();
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &k| a[i][col].abs().total_cmp(&a[k][col].abs()))?;
        // Zero or NaN: singular.
        if a[pivot][col].abs().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        a.swap(col, pivot);
        let (top, below) = a.split_at_mut(col + 1);
        let pivot_row = &top[col];
        for row in below.iter_mut() {
            let f = row[col] / pivot_row[col];
            for (x, &v) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * v;
            }
        }
    }
    let mut x = vec![Complex::zero(); n];
    for row in (0..n).rev() {
        let tail = (row + 1..n).fold(a[row][n], |acc, k| acc - a[row][k] * x[k]);
        x[row] = tail / a[row][row];
    }
    Some(x)
}

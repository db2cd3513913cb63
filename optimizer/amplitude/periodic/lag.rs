//! How fast a free decay falls through its damped nonlinear mode (docs/model.md §11.4): the
//! mode is a frozen one, its shape the steady state at each amplitude, and where the shape
//! changes fast with the amplitude a decay falls faster than the motion follows. To first
//! order in that rate, on the equivalent-linear system of the orbit (the modal cable with
//! the element replaced by the spring and dashpot its force's first harmonic gives,
//! z = k_e + s·C_e = f_1/c_1 = −1/R(s)):
//!
//! ```text
//! σ_A·(1 + Re u·v′ − Re(∂s/∂ln Z)·Re ε₁) = Re s,    ζ_decay/ζ = (1 + g/2)·σ_A/Re s
//! ```
//!
//! with σ_A = d ln A/dt, v and u the mode's right and left eigenvectors (uᵀv = 1, v's cable
//! displacement 1 at the antinode), v′ = dv/d ln A, ε₁ the other modes' quasi-steady part
//! of the stroke per σ_A (the reduced resolvent of the mode applied to v′), ∂s/∂ln Z the
//! eigenvalue's change with the stroke amplitude Z through the element's k_e and C_e, and
//! g = d ln(E/A²)/d ln A. The derivatives come from three orbits of one branch (quadratic
//! in ln A). Checked against a peer that shares no code (docs/peers/friction_tmd_decay.py)
//! in this module's tests.

use super::{Linear, Orbit};
use crate::design::PassiveKind;
use nalgebra::{Complex, DMatrix, DVector};

type Z = Complex<f64>;

/// The largest ratio of a decay's ζ to its mode's this first-order correction is trusted
/// to give (and the smallest, inverted): beyond it the mode changes so fast over one cycle
/// that no expansion in its rate holds.
const TRUSTED: f64 = 2.0;

/// The equivalent-linear system at one orbit, in the coordinates q = (η_1 … η_n[, y],
/// y_b …) of the modal cable, a TMD's mass and the masses of tuned devices beside the
/// element: M q̈ + C q̇ + K q = 0 with the element's k_e and C_e on the stroke r = bᵀq and
/// the other devices' dashpots and springs on their points.
struct Frozen {
    /// The orbit's s = −σ + iω.
    s: Z,
    /// The mode's displacements, stroke bᵀφ = 1.
    phi: DVector<Z>,
    /// k_e, N/m.
    spring: f64,
    /// C_e, N·s/m.
    dashpot: f64,
}

impl Linear {
    /// Coordinates of the equivalent-linear system.
    fn coordinates(&self) -> usize {
        self.omega.len() + usize::from(self.tmd.is_some()) + self.beside_masses().count()
    }

    /// The devices beside the element that carry a mass, each a coordinate after the
    /// cable's and the element's TMD's.
    fn beside_masses(&self) -> impl Iterator<Item = &super::Beside> + '_ {
        self.beside()
            .iter()
            .filter(|b| matches!(b.kind, PassiveKind::Tuned { .. }))
    }

    /// Whether every device beside the element fits the second-order system: a
    /// dashpot on a support spring has a massless node, which it cannot take.
    fn beside_fits(&self) -> bool {
        self.beside().iter().all(|b| {
            !matches!(
                b.kind,
                PassiveKind::Dashpot {
                    support_n_per_m: Some(_),
                    ..
                }
            )
        })
    }

    /// b: the stroke r = bᵀq (the cable at the device; beside a TMD the mass against it).
    fn stroke_vector(&self) -> DVector<f64> {
        let mut b = DVector::zeros(self.coordinates());
        let sign = if self.tmd.is_some() { -1.0 } else { 1.0 };
        for (j, &p) in self.psi.iter().enumerate() {
            b[j] = sign * p;
        }
        if self.tmd.is_some() {
            b[self.omega.len()] = 1.0;
        }
        b
    }

    /// (M, C, K), complex, with the element's spring k_e and dashpot C_e.
    fn matrices(&self, spring: f64, dashpot: f64) -> [DMatrix<Z>; 3] {
        let n = self.coordinates();
        let b = self.stroke_vector();
        let bb = &b * b.transpose();
        let (mut mass, mut c, mut k) = (DMatrix::identity(n, n), bb.scale(dashpot), bb);
        let tmd_spring = self.tmd.map_or(0.0, |(_, spring)| spring);
        k.scale_mut(spring + tmd_spring);
        for (j, &w) in self.omega.iter().enumerate() {
            c[(j, j)] += self.damping_rate;
            k[(j, j)] += w * w;
        }
        let modes = self.omega.len();
        if let Some((m, _)) = self.tmd {
            mass[(modes, modes)] = m;
        }
        // The other devices on their points: a dashpot's C and K_p, a spring's K, a tuned
        // mass's spring and dashpot between the cable and its own coordinate.
        let mut next = modes + usize::from(self.tmd.is_some());
        for b in self.beside() {
            let mut d = DVector::<f64>::zeros(n);
            d.rows_mut(0, modes)
                .copy_from(&DVector::from_column_slice(&b.psi));
            let (spring, dashpot) = match b.kind {
                PassiveKind::Dashpot {
                    damping_n_s_per_m,
                    parallel_n_per_m,
                    ..
                } => (parallel_n_per_m, damping_n_s_per_m),
                PassiveKind::Spring { stiffness_n_per_m } => (stiffness_n_per_m, 0.0),
                PassiveKind::Tuned {
                    mass_kg,
                    stiffness_n_per_m,
                    damping_n_s_per_m,
                } => {
                    d[next] = -1.0;
                    mass[(next, next)] = mass_kg;
                    next += 1;
                    (stiffness_n_per_m, damping_n_s_per_m)
                }
            };
            let dd = &d * d.transpose();
            k += dd.scale(spring);
            c += dd.scale(dashpot);
        }
        [mass, c, k].map(|a| a.map(Z::from))
    }

    /// The equivalent-linear system of `orbit`: its element's first-harmonic impedance
    /// z = −1/R(s) split into k_e + s·C_e, and the mode's displacements (stroke 1) from the
    /// modal receptances. None where the receptance vanishes.
    fn frozen(&self, orbit: &Orbit) -> Option<Frozen> {
        let own = crate::model::complex::Complex::new(-orbit.sigma, orbit.omega_rad_s);
        let s = Z::new(own.re, own.im);
        let r = self.receptance(own);
        let r = Z::new(r.re, r.im);
        if !(r.norm() > 0.0 && r.is_finite()) {
            return None;
        }
        let z = -r.inv();
        let dashpot = z.im / s.im;
        let spring = z.re - s.re * dashpot;
        let n = self.coordinates();
        let modes = self.omega.len();
        let mut phi = DVector::zeros(n);
        // Grounded: D_j·η_j = −ψ_j·z·r; beside a TMD (r = y − w): D_j·η_j = ψ_j·(K + z)·r and
        // M·s²·y = −(K + z)·r. Beside other devices ψ_j becomes ψ̃_j, and their points move
        // by v_b = −w_b·(K + z)·r ([`Linear::with_beside`]).
        let load = match self.tmd {
            None => -z,
            Some((_, k)) => z + k,
        };
        let to = |c: crate::model::complex::Complex<f64>| Z::new(c.re, c.im);
        match self.effective(own, 0.0) {
            None => {
                for (j, (d, &p)) in self.modal(own).zip(&self.psi).enumerate() {
                    phi[j] = load * to(d) * p;
                }
            }
            Some(eff) => {
                for (j, (&d, &w)) in eff.modal.iter().zip(&eff.weights).enumerate() {
                    phi[j] = load * to(d * w);
                }
                let mut next = modes + usize::from(self.tmd.is_some());
                for (b, &w) in self.beside().iter().zip(&eff.displacements) {
                    if matches!(b.kind, PassiveKind::Tuned { .. }) {
                        // y_b = H_b·v_b, the first of its states.
                        let h = b.kind.states_per_displacement(own)[0];
                        phi[next] = -load * to(h * w);
                        next += 1;
                    }
                }
            }
        }
        if let Some((m, _)) = self.tmd {
            phi[modes] = -load / (s * s * m);
        }
        Some(Frozen {
            s,
            phi,
            spring,
            dashpot,
        })
    }
}

/// The weights of f′(x_at) from f at `x` (three distinct points) by the quadratic through
/// them.
fn derivative_weights(x: [f64; 3], at: f64) -> [f64; 3] {
    let w = |i: usize, j: usize, k: usize| {
        ((at - x[j]) + (at - x[k])) / ((x[i] - x[j]) * (x[i] - x[k]))
    };
    [w(0, 1, 2), w(1, 0, 2), w(2, 0, 1)]
}

/// The ratio of the ζ per cycle a free decay reads at the energy of `orbits[at]` to the
/// orbit's own ζ, to first order in the rate at which the mode changes along the decay
/// (the module's formula), from three orbits of one branch of the same curve (distinct
/// amplitudes; `at` indexes the one it is for). None where an orbit's equivalent-linear
/// system is degenerate, the stroke does not change with the amplitude (no stroke term can
/// be formed) or the correction leaves the range where a first-order one is trusted.
pub fn decay_ratio(linear: &Linear, orbits: [&Orbit; 3], at: usize) -> Option<f64> {
    // The equivalent-linear system below is of second order: a massless node beside the
    // element does not fit it.
    if !linear.beside_fits() {
        return None;
    }
    let centre = orbits[at];
    let frozen: Vec<Frozen> = orbits
        .iter()
        .map(|o| linear.frozen(o))
        .collect::<Option<_>>()?;
    let x = orbits.map(|o| o.amplitude_m.ln());
    if !(x[0] < x[1] && x[1] < x[2]) {
        return None;
    }
    let weights = derivative_weights(x, x[at]);
    let d = |f: &dyn Fn(usize) -> f64| (0..3).map(|i| weights[i] * f(i)).sum::<f64>();
    let ln_stroke = d(&|i| orbits[i].stroke_m.ln());
    // NaN fails this too.
    if ln_stroke.abs().partial_cmp(&0.05) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let n = linear.coordinates();
    // v = (φ, sφ) over the cable's displacement at the centre orbit's antinode.
    let shape = &linear.shapes[centre.antinode_index];
    let state = |f: &Frozen| -> DVector<Z> {
        let w: Z = shape.iter().zip(f.phi.iter()).map(|(&p, &q)| q * p).sum();
        let mut v = DVector::zeros(2 * n);
        for i in 0..n {
            v[i] = f.phi[i] / w;
            v[n + i] = f.phi[i] * f.s / w;
        }
        v
    };
    let states: Vec<DVector<Z>> = frozen.iter().map(state).collect();
    let mut dv = DVector::<Z>::zeros(2 * n);
    for (v, &w) in states.iter().zip(&weights) {
        dv += v * Z::from(w);
    }
    let f = &frozen[at];
    let v = &states[at];
    let (s, b) = (f.s, linear.stroke_vector());
    let [mz, cz, kz] = linear.matrices(f.spring, f.dashpot);
    let phi = v.rows(0, n).into_owned();
    // The left eigenvector (−Kφ/s, Mφ) of the symmetric second-order system, uᵀv = 1.
    let mut u = DVector::<Z>::zeros(2 * n);
    u.rows_mut(0, n).copy_from(&(-(&kz * &phi) / s));
    u.rows_mut(n, n).copy_from(&(&mz * &phi));
    let norm = u.transpose() * v;
    u /= norm[(0, 0)];
    let own = (u.transpose() * &dv)[(0, 0)];
    // The other modes' quasi-steady answer x = Σ_j v_j·u_jᵀv′/(s − s_j): (s − 𝒜)x = v′ − v·uᵀv′
    // with uᵀx = 0, in the displacements x₁ (x₂ = s·x₁ − w₁): Z(s)·x₁ = M·w₂ + (sM + C)·w₁,
    // bordered by φ and the condition φᵀ(sM − K/s)·x₁ = φᵀM·w₁.
    let w = &dv - v * own;
    let (w1, w2) = (w.rows(0, n).into_owned(), w.rows(n, n).into_owned());
    let dynamic = &mz * (s * s) + &cz * s + &kz;
    let mut bordered = DMatrix::<Z>::zeros(n + 1, n + 1);
    bordered.view_mut((0, 0), (n, n)).copy_from(&dynamic);
    bordered.view_mut((0, n), (n, 1)).copy_from(&phi);
    let condition = phi.transpose() * (&mz * s - &kz / s);
    bordered.view_mut((n, 0), (1, n)).copy_from(&condition);
    let mut rhs = DVector::<Z>::zeros(n + 1);
    rhs.rows_mut(0, n)
        .copy_from(&(&mz * &w2 + (&mz * s + &cz) * &w1));
    rhs[n] = (phi.transpose() * &mz * &w1)[(0, 0)];
    let x1 = bordered.lu().solve(&rhs)?.rows(0, n).into_owned();
    let bz = b.map(Z::from);
    let stroke = (bz.transpose() * &phi)[(0, 0)];
    let others = -(bz.transpose() * &x1)[(0, 0)] / stroke;
    // ∂s/∂ln Z through k_e and C_e: ∂s/∂k_e = −(bᵀφ)²/φᵀ(2sM + C)φ, ∂s/∂C_e = s·∂s/∂k_e.
    let ds_dk = -(stroke * stroke) / (phi.transpose() * (&mz * (s * 2.0) + &cz) * &phi)[(0, 0)];
    let dk = d(&|i| frozen[i].spring) / ln_stroke;
    let dc = d(&|i| frozen[i].dashpot) / ln_stroke;
    let ds_dln_z = ds_dk * (dk + s * dc);
    let g = d(&|i| (orbits[i].energy_j / orbits[i].amplitude_m.powi(2)).ln());
    let ratio = (1.0 + 0.5 * g) / (1.0 + own.re - ds_dln_z.re * others.re);
    (ratio.is_finite() && (1.0 / TRUSTED..=TRUSTED).contains(&ratio)).then_some(ratio)
}

#[cfg(test)]
mod tests {
    use super::super::{Law, Linear, guess_from, orbit_at_amplitude, orbit_near};
    use super::*;

    /// The peer's system (docs/peers/friction_tmd_decay.py): one cable mode of unit modal mass
    /// and frequency, a 2 % TMD tuned at 0.93 at its antinode with a friction element of slip
    /// force 0.02 beside its spring (lock-up near A = 1).
    fn peer() -> (Linear, Law) {
        let linear = Linear {
            omega: vec![1.0],
            psi: vec![1.0],
            damping_rate: 0.0,
            tmd: Some((0.02, 0.02 * 0.93 * 0.93)),
            shapes: vec![vec![1.0]],
            beside: Vec::new(),
        };
        let law = Law::Slider {
            c0: 0.0,
            reference_yield_n: 0.02,
            ratio: 1.0,
            pre_yield_m: 1e-4,
        };
        (linear, law)
    }

    /// The orbits at `amplitudes` (increasing), continued down from 6 (the peer's frozen
    /// mode there: ω ≈ 1.04, ζ ≈ 0.0074, the stroke ≈ 4.9·A) in steps of 0.5 %.
    fn orbits(linear: &Linear, law: &Law, amplitudes: [f64; 3]) -> [Orbit; 3] {
        let mut o = orbit_at_amplitude(linear, law, 6.0, 29.4, &guess_from(1.04, 0.0074))
            .expect("an orbit at 6");
        let mut found = Vec::new();
        for &a in amplitudes.iter().rev() {
            while o.amplitude_m > a {
                let next = (o.amplitude_m / 1.005).max(a);
                let stroke = o.stroke_m * next / o.amplitude_m;
                o = orbit_near(linear, law, (next, stroke), &o.next, true)
                    .unwrap_or_else(|| panic!("an orbit at {next}"));
            }
            found.push(o.clone());
        }
        found.reverse();
        found.try_into().unwrap()
    }

    #[test]
    fn the_equivalent_linear_system_has_the_orbit_s_eigenvalue() {
        let (linear, law) = peer();
        let o = &orbits(&linear, &law, [2.0, 2.1, 2.2])[1];
        let f = linear.frozen(o).unwrap();
        let [m, c, k] = linear.matrices(f.spring, f.dashpot);
        let z = m * (f.s * f.s) + c * f.s + k;
        let residual = (&z * &f.phi).norm() / (z.norm() * f.phi.norm());
        assert!(residual < 1e-12, "{residual}");
        assert!(f.dashpot > 0.0 && f.spring.is_finite());
    }

    /// The peer's system with a dashpot (at ψ = 0.4) and a 1 % TMD tuned at 1.2 (at ψ = 0.7)
    /// beside the element, the dashpot's coefficient `c`.
    fn peer_beside(c: f64) -> Linear {
        let (mut linear, _) = peer();
        let (m, nu) = (0.01, 1.2);
        linear.beside = vec![
            super::super::Beside::new(
                vec![0.4],
                PassiveKind::Dashpot {
                    damping_n_s_per_m: c,
                    parallel_n_per_m: 0.0,
                    support_n_per_m: None,
                },
            ),
            super::super::Beside::new(
                vec![0.7],
                PassiveKind::Tuned {
                    mass_kg: m,
                    stiffness_n_per_m: m * nu * nu,
                    damping_n_s_per_m: 2.0 * m * nu * 0.1,
                },
            ),
        ];
        linear
    }

    #[test]
    fn beside_other_devices_the_equivalent_linear_system_has_the_orbit_s_eigenvalue() {
        // The mode shape comes from the condensation (ψ̃, the other points' w_b and a tuned
        // mass's H(s)), the matrices are assembled from the devices directly: the shape
        // must be their null vector at the orbit's s.
        let (_, law) = peer();
        let linear = peer_beside(0.004);
        let o = &orbits(&linear, &law, [2.0, 2.1, 2.2])[1];
        let f = linear.frozen(o).unwrap();
        assert_eq!(f.phi.len(), 3, "the cable mode, the TMD, the other TMD");
        let [m, c, k] = linear.matrices(f.spring, f.dashpot);
        let z = m * (f.s * f.s) + c * f.s + k;
        let residual = (&z * &f.phi).norm() / (z.norm() * f.phi.norm());
        assert!(residual < 1e-12, "{residual}");
        assert!(
            decay_ratio(&linear, [o, o, o], 1).is_none(),
            "one amplitude"
        );
    }

    #[test]
    fn a_device_beside_that_does_nothing_leaves_the_decay_ratio() {
        // A dashpot of vanishing coefficient and a TMD of vanishing mass beside the element:
        // the same ratio as alone, through the other coordinates and the condensation.
        let (alone, law) = peer();
        let mut beside = peer_beside(1e-12);
        if let PassiveKind::Tuned { mass_kg, .. } = &mut beside.beside[1].kind {
            *mass_kg = 1e-12;
        }
        let tuned = beside.beside[1].kind;
        beside.beside[1] = super::super::Beside::new(vec![0.7], tuned);
        let amplitudes = [1.9, 2.0, 2.1];
        let ratio = |l: &Linear| {
            let o = orbits(l, &law, amplitudes);
            decay_ratio(l, [&o[0], &o[1], &o[2]], 1).unwrap()
        };
        let (a, b) = (ratio(&alone), ratio(&beside));
        assert!((a / b - 1.0).abs() < 1e-6, "{a} alone, {b} beside");
    }

    #[test]
    fn a_dashpot_s_decay_is_its_mode_s() {
        let (linear, _) = peer();
        let law = Law::Viscous { coef: 0.003 };
        let [a, b, c] = orbits(&linear, &law, [1.0, 1.3, 1.7]);
        // The mode does not change with the amplitude: no lag.
        let ratio = decay_ratio(&linear, [&a, &b, &c], 1).unwrap();
        assert!((ratio - 1.0).abs() < 1e-9, "{ratio}");
    }

    #[test]
    fn a_friction_tmd_s_decay_lags_as_the_peer_finds() {
        // The peer's lag_ratio at A = 1.75, 2, 3 and 5 (its first-harmonic frozen mode; here
        // the harmonic-balance orbit, whose branch from above ends near 1.55):
        // 0.9407, 0.9578, 0.9830, 0.9941.
        let (linear, law) = peer();
        for (a, peer_ratio) in [(1.75, 0.9407), (2.0, 0.9578), (3.0, 0.9830), (5.0, 0.9941)] {
            for h in [0.02f64, 0.09] {
                let o = orbits(&linear, &law, [a * (-h).exp(), a, a * h.exp()]);
                let ratio = decay_ratio(&linear, [&o[0], &o[1], &o[2]], 1).unwrap();
                let error = (ratio - 1.0) / (peer_ratio - 1.0) - 1.0;
                eprintln!("A {a} h {h}: {ratio:.4} against {peer_ratio} ({error:+.3})");
                assert!(
                    error.abs() < 0.1,
                    "A {a} h {h}: {ratio} against {peer_ratio}"
                );
            }
        }
    }
}

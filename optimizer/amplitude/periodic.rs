//! Damping against amplitude from the nonlinear model itself (docs/model.md §11.4): the
//! nonlinear mode by harmonic balance.
//!
//! The first harmonic ([`super::fixed_point`]) replaces the element by the dashpot its force's
//! first harmonic gives on a sinusoidal stroke. A friction force is a square wave: its odd
//! harmonics drive the cable's higher modes (3ω1 ≈ ω3 on a taut string), the stroke is not
//! the linear mode's, and the damping the first harmonic predicts is not the model's.
//!
//! Here the damping at amplitude A is that of the **damped nonlinear mode** (Laxalde &
//! Thouverez 2009, *J. Sound Vib.* 322): the motion q(t) = e^{−σt}·p(ωt) with p periodic,
//! every harmonic k of p evolving as e^{s_k t}, s_k = −σ + ikω, the element's nonlinear force
//! evaluated on p at its amplitude (the decay is slow over one cycle). For a linear element
//! this is exactly the mode's eigenvalue s = −σ + iω; and a free decay through A shows it as
//! its energy loss per cycle, ln(E_k/E_{k+1}) = 4πσ/ω, which is the definition the time
//! domain reads ([`crate::simulate::metrics::energy_decay`]):
//!
//! ```text
//! ζ(A) = σ / √(σ² + ω²)
//! ```
//!
//! The cable is the time domain's modal model ([`CableTd`](crate::model::modal_cable::CableTd): sines and the static shape of the
//! device's force, mass-normalised, mass-proportional damping a). The element acts at one
//! point, so the balance condenses onto its stroke r(t) = Σ_k Re(c_k·e^{ikωt}) over the odd
//! harmonics k (the element's force is odd, the half-wave antisymmetric orbit is sought): per
//! harmonic, the linear part gives r_k = −R(s_k)·f_k with the exact receptance of the model,
//!
//! ```text
//! grounded:  R = G,   G(s) = Σ_j ψ_j² / (ω_j² + s² + a·s)
//! TMD:       R = Q / (1 + K·Q),   Q = G + 1/(M·s²)
//! ```
//!
//! and f_k the element's force harmonic: its dashpot C·s_k·c_k exactly, its friction by
//! alternating frequency–time (the slider's steady state on the sampled stroke, the force
//! transformed back). The unknowns are ω, σ and c_3, c_5, …; c_1 = X is the parameter and real
//! (the phase); Newton's method solves them, with the exact Jacobian (R′(s) in closed form,
//! the slider's march differentiated along the sampled stroke; differences for a Bouc–Wen
//! element) kept by Broyden's updates, each amplitude starting from the one above and its
//! Jacobian.
//! The antinode amplitude A and the mean energy follow from the modal responses.

use crate::model::complex::Complex;
#[cfg(test)]
use crate::model::modal_cable::CableTd;
use crate::model::mr::BoucWenParams;
use crate::model::mr::cycle::Warm;
use nalgebra::{DMatrix, DVector};
use std::cell::Cell;

mod forces;
mod lag;
mod linear;
mod study;
use forces::force_harmonics;
#[cfg(test)]
use forces::slide;
pub use lag::decay_ratio;
#[cfg(test)]
use linear::ANTINODE_POINTS;
pub use linear::{Beside, Linear};
pub use study::{Along, Method, StudyPoint, along, zeta_at_energy};

/// Odd harmonics balanced (k = 1, 3, …, 2·HARMONICS − 1).
pub const HARMONICS: usize = 8;
/// Samples of the period the force is computed on (a multiple of 8: the half period's
/// transform sums in fours).
pub const SAMPLES: usize = 256;
const _: () = assert!(SAMPLES.is_multiple_of(8));
/// Samples of the period a Bouc–Wen element's cycle is integrated on: its ROS2 steps (three
/// per friction sample; the first harmonic's cycle takes 300 per half).
const BOUC_WEN_SAMPLES: usize = 2 * SAMPLES;
/// Newton iterations at most.
const MAX_ITERATIONS: usize = 40;
/// The residual (relative to the stroke) a solution must reach.
const TOLERANCE: f64 = 1e-8;

/// The element as the orbit sees it: its force on the stroke r, r′.
#[allow(clippy::large_enum_variant)] // A Bouc–Wen table inline (see `model::mr::Coefficients`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Law {
    /// F = C·ṙ.
    Viscous {
        /// C, N·s/m.
        coef: f64,
    },
    /// Bingham's element with the time domain's slider (docs/model.md §12): F = C0·ṙ + F_ref·z
    /// with dz/dr = (1 − (z/ρ)²)/δ while |z| grows and 1/δ while it falls; ρ = F_y/F_ref.
    Slider {
        /// C0, N·s/m.
        c0: f64,
        /// F_ref, N: the slider's force at z = 1.
        reference_yield_n: f64,
        /// ρ = F_y/F_ref (0: no friction).
        ratio: f64,
        /// δ, m: the pre-yield displacement at F_ref.
        pre_yield_m: f64,
    },
    /// Spencer's Bouc–Wen element at a settled command (docs/model.md §11), its steady cycle
    /// on the sampled stroke ([`crate::model::mr::cycle::steady_cycle`]).
    BoucWen {
        /// The parameters (SI, forces scaled).
        params: BoucWenParams,
        /// The settled command, V (or A for an explicit set).
        command_v: f64,
    },
}

/// A slider's friction: (F_ref N, ρ, δ m).
pub(super) type Friction = (f64, f64, f64);

impl Law {
    /// A slider's or dashpot's parts: its dashpot C (N·s/m) and, where it has friction, its
    /// (F_ref, ρ, δ); None for a Bouc–Wen element.
    pub(super) fn dashpot_and_friction(&self) -> Option<(f64, Option<Friction>)> {
        match *self {
            Law::Viscous { coef } => Some((coef, None)),
            Law::Slider {
                c0,
                reference_yield_n,
                ratio,
                pre_yield_m,
            } => Some((
                c0,
                (!self.is_linear()).then_some((reference_yield_n, ratio, pre_yield_m)),
            )),
            Law::BoucWen { .. } => None,
        }
    }

    /// Whether the law is linear (the orbit is the linear mode).
    pub fn is_linear(&self) -> bool {
        match *self {
            Law::Viscous { .. } => true,
            Law::Slider {
                ratio,
                reference_yield_n,
                ..
            } => !(ratio > 0.0 && reference_yield_n > 0.0),
            Law::BoucWen { .. } => false,
        }
    }
}

/// Where Newton starts (a neighbouring orbit, or the first harmonic's fixed point).
#[derive(Clone, Debug)]
pub struct Guess {
    /// ω, rad/s.
    pub omega: f64,
    /// σ, 1/s.
    pub sigma: f64,
    /// c_3, c_5, … over the stroke's c_1 (empty: zeros).
    pub harmonics: Vec<Complex<f64>>,
    /// Where a Bouc–Wen element's cycle was last found (None: from rest).
    warm: Option<Warm>,
    /// The Jacobian the last solve ended with, in its scaled unknowns (None: a fresh one).
    jacobian: Option<DMatrix<f64>>,
}

/// The guess a mode of frequency ω (rad/s) and damping ζ gives.
pub fn guess_from(omega: f64, zeta: f64) -> Guess {
    let z = zeta.clamp(0.0, 0.9);
    Guess {
        omega,
        sigma: z * omega / (1.0 - z * z).sqrt(),
        harmonics: Vec::new(),
        warm: None,
        jacobian: None,
    }
}

/// One orbit of the damped nonlinear mode.
#[derive(Clone, Debug)]
pub struct Orbit {
    /// The stroke's first harmonic X, m.
    pub stroke_m: f64,
    /// ω, rad/s.
    pub omega_rad_s: f64,
    /// σ, 1/s: the decay rate of the amplitude.
    pub sigma: f64,
    /// ζ = σ/√(σ² + ω²) (the element's, and the cable's own where its a is set).
    pub zeta: f64,
    /// The cable's antinode amplitude: the largest first-harmonic displacement along the
    /// span, m.
    pub amplitude_m: f64,
    /// Where the antinode is on the span grid (its index).
    antinode_index: usize,
    /// The mean mechanical energy over the cycle (cable, mass, spring), J.
    pub energy_j: f64,
    /// The largest stroke over the cycle, m.
    pub peak_stroke_m: f64,
    /// The largest element force over the cycle, N.
    pub peak_force_n: f64,
    /// The slider's largest |z|/ρ over the cycle (near 1: it slides at its limit).
    pub slip: f64,
    /// The orbit's state at t = 0, to release a motion on it from.
    pub release: Release,
    /// The guess the next orbit along a continuation starts from.
    pub next: Guess,
}

/// An orbit's state at t = 0 in the time domain's coordinates (docs/model.md §12): a free
/// motion started there follows the damped nonlinear mode.
#[derive(Clone, Debug)]
pub struct Release {
    /// The modal coordinates η_j (the modal cable's, mass-normalised).
    pub eta: Vec<f64>,
    /// Their rates, 1/s times η.
    pub rate: Vec<f64>,
    /// A TMD's mass: its displacement (m) and velocity (m/s).
    pub mass: Option<[f64; 2]>,
    /// The element's internal states (the slider's z; a Bouc–Wen element's y, z, command).
    pub element: Vec<f64>,
    /// A device list's other devices' internal states, device by device in the time
    /// domain's order ([`crate::design::PassiveKind::states_per_displacement`]).
    pub beside: Vec<f64>,
}

/// What fixes the orbit's size.
#[derive(Clone, Copy, Debug)]
enum Size {
    /// The stroke's first harmonic X, m.
    Stroke(f64),
    /// The cable's first-harmonic amplitude |v_1| at the point `at` of the span grid, m;
    /// X (over `stroke_scale`) is then unknown.
    Amplitude {
        amplitude_m: f64,
        at: usize,
        stroke_scale: f64,
    },
}

/// The unknowns: p = (ω/ω_g, σ/ω_g, Re c_3/X, Im c_3/X, … [, ln(X/X_g)]) over `harmonics`
/// odd harmonics.
struct Problem<'a> {
    linear: &'a Linear,
    law: &'a Law,
    size: Size,
    omega_scale: f64,
    harmonics: usize,
    /// Damping rate added to the cable under the higher harmonics (the homotopy; 0 solves).
    extra: f64,
    /// Where a Bouc–Wen element's last cycle was found (the next residual's start).
    warm: &'a Cell<Option<Warm>>,
}

impl Problem<'_> {
    fn unknowns(&self) -> usize {
        2 * self.harmonics + usize::from(matches!(self.size, Size::Amplitude { .. }))
    }

    fn stroke(&self, p: &[f64]) -> f64 {
        match self.size {
            Size::Stroke(x) => x,
            Size::Amplitude { stroke_scale, .. } => stroke_scale * p[2 * self.harmonics].exp(),
        }
    }

    fn harmonics(&self, p: &[f64]) -> Vec<Complex<f64>> {
        let x = self.stroke(p);
        let mut c = vec![Complex::real(x)];
        for m in 1..self.harmonics {
            c.push(Complex::new(p[2 * m], p[2 * m + 1]).scale(x));
        }
        c
    }

    fn residual(&self, p: &[f64]) -> Vec<f64> {
        let (omega, sigma) = (p[0] * self.omega_scale, p[1] * self.omega_scale);
        let c = self.harmonics(p);
        let x = c[0].re;
        let f = force_harmonics(self.law, &c, (omega, sigma), self.warm).harmonics;
        let mut e = Vec::with_capacity(self.unknowns());
        for m in 0..self.harmonics {
            let s = Complex::new(-sigma, (2 * m + 1) as f64 * omega);
            let extra = if m == 0 { 0.0 } else { self.extra };
            let v = (c[m] + self.linear.receptance_with(s, extra) * f[m]).scale(1.0 / x);
            e.push(v.re);
            e.push(v.im);
        }
        if let Size::Amplitude {
            amplitude_m, at, ..
        } = self.size
        {
            let s = Complex::new(-sigma, omega);
            let eta = self
                .linear
                .response(s, self.linear.device_force(c[0], f[0]));
            let v = self.linear.shapes[at]
                .iter()
                .zip(&eta)
                .fold(Complex::zero(), |acc, (a, b)| acc + b.scale(*a));
            e.push(v.abs() / amplitude_m - 1.0);
        }
        e
    }

    /// The Jacobian of [`Problem::residual`] at p, exact for a slider or a dashpot (R′(s)
    /// analytic, the slider's harmonics differentiated along its march:
    /// [`forces::slider_partials`]); None for a Bouc–Wen element, whose cycle is differenced.
    fn jacobian(&self, p: &[f64]) -> Option<DMatrix<f64>> {
        let (coef, friction) = self.law.dashpot_and_friction()?;
        let h = self.harmonics;
        let n = self.unknowns();
        let (omega, sigma) = (p[0] * self.omega_scale, p[1] * self.omega_scale);
        let c = self.harmonics(p);
        let x = c[0].re;
        // The friction force's harmonics and their partials, N (per unit c_k; per ln X last).
        let (fric, dfric) = match friction {
            Some((fref, rho, delta)) => {
                let sp = forces::slider_partials(&c, rho, delta);
                let scale = |v: Vec<Complex<f64>>| v.into_iter().map(|z| z.scale(fref)).collect();
                (
                    scale(sp.z),
                    sp.along.into_iter().map(scale).collect::<Vec<Vec<_>>>(),
                )
            }
            None => (
                vec![Complex::zero(); h],
                vec![vec![Complex::zero(); h]; 2 * h - 1],
            ),
        };
        let s_of = |m: usize| Complex::new(-sigma, (2 * m + 1) as f64 * omega);
        let ds_domega = |m: usize| Complex::imag((2 * m + 1) as f64 * self.omega_scale);
        let ds_dsigma = Complex::real(-self.omega_scale);
        let units = [Complex::one(), Complex::imag(1.0)];
        let mut j = DMatrix::zeros(n, n);
        let mut put = |row: usize, col: usize, v: Complex<f64>| {
            j[(2 * row, col)] = v.re;
            j[(2 * row + 1, col)] = v.im;
        };
        for m in 0..h {
            let s = s_of(m);
            let extra = if m == 0 { 0.0 } else { self.extra };
            let (rec, slope) = self.linear.receptance_slope(s, extra);
            let f = c[m] * s.scale(coef) + fric[m];
            let d_ds = (slope * f + rec * c[m].scale(coef)).scale(1.0 / x);
            put(m, 0, d_ds * ds_domega(m));
            put(m, 1, d_ds * ds_dsigma);
            for k in 1..h {
                for (part, &u) in units.iter().enumerate() {
                    let mut v = rec * dfric[2 * (k - 1) + part][m];
                    if k == m {
                        v += u * (Complex::one() + rec * s.scale(coef));
                    }
                    put(m, 2 * k + part, v);
                }
            }
            if matches!(self.size, Size::Amplitude { .. }) {
                put(
                    m,
                    2 * h,
                    rec * (dfric[2 * h - 2][m] - fric[m]).scale(1.0 / x),
                );
            }
        }
        if let Size::Amplitude {
            amplitude_m, at, ..
        } = self.size
        {
            let s = s_of(0);
            let (w, dw) = self.linear.shape_slope(s, at);
            let f0 = c[0] * s.scale(coef) + fric[0];
            let force = self.linear.device_force(c[0], f0);
            let v = -(force * w);
            let grad = |dv: Complex<f64>| (v.conj() * dv).re / (v.abs() * amplitude_m);
            let dv_ds = -(c[0].scale(coef) * w + force * dw);
            let row = n - 1;
            j[(row, 0)] = grad(dv_ds * ds_domega(0));
            j[(row, 1)] = grad(dv_ds * ds_dsigma);
            for k in 1..h {
                for part in 0..2 {
                    j[(row, 2 * k + part)] = grad(-(w * dfric[2 * (k - 1) + part][0].scale(x)));
                }
            }
            let spring = self.linear.tmd.map_or(0.0, |(_, k)| k);
            let d_force = c[0].scale(spring) + c[0] * s.scale(coef) + dfric[2 * h - 2][0];
            j[(row, 2 * h)] = grad(-(w * d_force));
        }
        Some(j)
    }

    /// p from a guess at stroke X.
    fn start(&self, guess: &Guess) -> Vec<f64> {
        let mut p = vec![0.0; self.unknowns()];
        p[0] = guess.omega / self.omega_scale;
        p[1] = guess.sigma / self.omega_scale;
        for (m, h) in guess.harmonics.iter().take(self.harmonics - 1).enumerate() {
            p[2 * (m + 1)] = h.re;
            p[2 * (m + 1) + 1] = h.im;
        }
        p
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The orbit with stroke first harmonic `stroke_m` (m), from `guess`. None where Newton does
/// not converge, or converges to an orbit without a positive frequency.
pub fn orbit(linear: &Linear, law: &Law, stroke_m: f64, guess: &Guess) -> Option<Orbit> {
    if !(stroke_m > 0.0 && stroke_m.is_finite() && guess.omega > 0.0) {
        return None;
    }
    let mut g = guess.clone();
    let warm = Cell::new(guess.warm);
    // The first harmonic alone first (well conditioned), then every harmonic from it.
    for harmonics in [1, HARMONICS] {
        let prob = Problem {
            linear,
            law,
            size: Size::Stroke(stroke_m),
            omega_scale: guess.omega,
            harmonics,
            extra: 0.0,
            warm: &warm,
        };
        let (p, _) = solve(&prob, prob.start(&g), None)?;
        let o = finish(&prob, &p, None)?;
        if harmonics == HARMONICS {
            return Some(o);
        }
        g.omega = o.omega_rad_s;
        g.sigma = o.sigma;
    }
    None
}

/// The orbit whose cable amplitude is `amplitude_m` (m) at the antinode of the first
/// harmonic's orbit at `stroke_guess` (m), from `guess`: the first harmonic alone first, then
/// every harmonic, X an unknown (by [`homotopy`] where Newton from the guess fails). None
/// where Newton does not converge.
pub fn orbit_at_amplitude(
    linear: &Linear,
    law: &Law,
    amplitude_m: f64,
    stroke_guess: f64,
    guess: &Guess,
) -> Option<Orbit> {
    orbit_near(linear, law, (amplitude_m, stroke_guess), guess, true)
}

/// [`orbit_at_amplitude`] at (amplitude, stroke guess) `at`, with the homotopy where
/// `homotopy` says.
fn orbit_near(
    linear: &Linear,
    law: &Law,
    (amplitude_m, stroke_guess): (f64, f64),
    guess: &Guess,
    homotopy: bool,
) -> Option<Orbit> {
    if !(amplitude_m > 0.0 && stroke_guess > 0.0 && guess.omega > 0.0) {
        return None;
    }
    let warm = Cell::new(guess.warm);
    let probe = Problem {
        linear,
        law,
        size: Size::Stroke(stroke_guess),
        omega_scale: guess.omega,
        harmonics: 1,
        extra: 0.0,
        warm: &warm,
    };
    let first = finish(&probe, &probe.start(guess), None)?;
    let at = first.antinode_index;
    let mut g = guess.clone();
    let mut lnx = 0.0;
    // From a neighbouring orbit every harmonic at once; from a first-harmonic guess, the
    // first harmonic alone first (well conditioned), then every harmonic from it.
    let stages: &[usize] = if guess.harmonics.is_empty() {
        &[1, HARMONICS]
    } else {
        &[HARMONICS]
    };
    for &harmonics in stages {
        let prob = Problem {
            linear,
            law,
            size: Size::Amplitude {
                amplitude_m,
                at,
                stroke_scale: stroke_guess,
            },
            omega_scale: guess.omega,
            harmonics,
            extra: 0.0,
            warm: &warm,
        };
        let mut p0 = prob.start(&g);
        p0[2 * harmonics] = lnx;
        // A neighbour's last Jacobian, where it has these unknowns: its orbit is close.
        let warm_jacobian = g.jacobian.take().filter(|j| j.nrows() == p0.len());
        let (p, jacobian) = match solve(&prob, p0.clone(), warm_jacobian) {
            Some(found) => found,
            None if harmonics == HARMONICS && homotopy => self::homotopy(&prob, p0)?,
            None => return None,
        };
        let o = finish(&prob, &p, jacobian)?;
        if harmonics == HARMONICS {
            return Some(o);
        }
        lnx = p[2 * harmonics];
        g.omega = o.omega_rad_s;
        g.sigma = o.sigma;
    }
    None
}

/// Steps of the homotopy in the higher harmonics' added damping.
const HOMOTOPY_STEPS: usize = 16;

/// The orbit of `prob` reached from p by continuation in a damping added to the cable under
/// the higher harmonics: from 2ω (the cable's higher modes heavily damped, the orbit close to
/// the first harmonic's) halved step by step to 0, each solve from the last. Where a cable
/// mode is nearly commensurate with the orbit (3ω ≈ ω3) Newton from c_3 = 0 misses the orbit
/// the interaction makes; the path leads there. None where a step fails.
fn homotopy(prob: &Problem, mut p: Vec<f64>) -> Option<(Vec<f64>, Option<DMatrix<f64>>)> {
    let top = 2.0 * prob.omega_scale;
    let mut jacobian = None;
    for i in 0..=HOMOTOPY_STEPS {
        let extra = if i == HOMOTOPY_STEPS {
            0.0
        } else {
            top * 0.5f64.powi(i as i32)
        };
        let step = Problem { extra, ..*prob };
        (p, jacobian) = solve(&step, p, jacobian)?;
    }
    Some((p, jacobian))
}

/// Newton's method from p with the exact Jacobian ([`Problem::jacobian`]; differences for a
/// Bouc–Wen element) or `warm`, a neighbouring solve's, kept by Broyden's updates while the
/// steps it gives are taken whole and lower the residual well, rebuilt otherwise. Returns the
/// solution and the Jacobian it ended with.
fn solve(
    prob: &Problem,
    mut p: Vec<f64>,
    warm: Option<DMatrix<f64>>,
) -> Option<(Vec<f64>, Option<DMatrix<f64>>)> {
    let n = p.len();
    let mut e = prob.residual(&p);
    let mut jac: Option<DMatrix<f64>> = warm;
    let exact = prob.law.dashpot_and_friction().is_some();
    for _ in 0..MAX_ITERATIONS {
        if norm(&e) <= TOLERANCE {
            return Some((p, jac));
        }
        let fresh = jac.is_none();
        let j = jac.get_or_insert_with(|| {
            prob.jacobian(&p)
                .unwrap_or_else(|| difference_jacobian(prob, &p, &e))
        });
        let step = j.clone().lu().solve(&DVector::from_column_slice(&e))?;
        let base = norm(&e);
        let mut t = 1.0;
        let mut accepted = None;
        // A fresh Jacobian's step is halved down to 1/2048; a kept one whose whole step fails
        // is rebuilt at once where the exact Jacobian is cheap, else its step is halved too.
        let tries = if exact && !fresh { 1 } else { 12 };
        for _ in 0..tries {
            let trial: Vec<f64> = p.iter().zip(step.iter()).map(|(a, s)| a - t * s).collect();
            if trial[0] > 0.0 {
                let et = prob.residual(&trial);
                if norm(&et) < base * (1.0 - 1e-4 * t) {
                    accepted = Some((trial, et));
                    break;
                }
            }
            t *= 0.5;
        }
        let Some((trial, et)) = accepted else {
            if fresh {
                return None;
            }
            jac = None;
            continue;
        };
        // Rebuilt after a short step; an exact one also where a kept one's step took off less
        // than half of the residual (a fresh one converges in a step or two).
        if t < 0.25 || (exact && !fresh && norm(&et) > 0.5 * base) {
            jac = None;
        } else if let Some(j) = jac.as_mut() {
            let ds = DVector::from_iterator(n, trial.iter().zip(&p).map(|(a, b)| a - b));
            let de = DVector::from_iterator(n, et.iter().zip(&e).map(|(a, b)| a - b));
            let dd = ds.dot(&ds);
            if dd > 0.0 {
                let u = (&de - &*j * &ds) / dd;
                *j += u * ds.transpose();
            }
        }
        p = trial;
        e = et;
    }
    (norm(&e) <= TOLERANCE).then_some((p, jac))
}

fn difference_jacobian(prob: &Problem, p: &[f64], e: &[f64]) -> DMatrix<f64> {
    let n = p.len();
    let mut j = DMatrix::zeros(n, n);
    let mut q = p.to_vec();
    for k in 0..n {
        let h = 1e-7 * p[k].abs().max(1e-3);
        q[k] = p[k] + h;
        let ek = prob.residual(&q);
        for i in 0..n {
            j[(i, k)] = (ek[i] - e[i]) / h;
        }
        q[k] = p[k];
    }
    j
}

/// The orbit at the solution p: its amplitude, energy and peaks.
fn finish(prob: &Problem, p: &[f64], jacobian: Option<DMatrix<f64>>) -> Option<Orbit> {
    let (omega, sigma) = (p[0] * prob.omega_scale, p[1] * prob.omega_scale);
    if !(omega > 0.0 && omega.is_finite() && sigma.is_finite()) {
        return None;
    }
    let lin = prob.linear;
    let c = prob.harmonics(p);
    let forces = force_harmonics(prob.law, &c, (omega, sigma), prob.warm);
    let (f, [peak_r, peak_f, slip]) = (&forces.harmonics, forces.peaks);
    let mut energy = 0.0;
    let mut amplitude = (0.0, 0);
    let n = lin.omega.len();
    let mut release = Release {
        eta: vec![0.0; n],
        rate: vec![0.0; n],
        mass: lin.tmd.map(|_| [0.0; 2]),
        element: forces.start.clone(),
        beside: lin
            .beside()
            .iter()
            .flat_map(|b| vec![0.0; b.kind.states()])
            .collect(),
    };
    for m in 0..prob.harmonics {
        let s = Complex::new(-sigma, (2 * m + 1) as f64 * omega);
        let force = lin.device_force(c[m], f[m]);
        let eta = lin.response(s, force);
        for (j, (eta_j, &wj)) in eta.iter().zip(&lin.omega).enumerate() {
            energy += 0.25 * eta_j.norm_sqr() * (s.norm_sqr() + wj * wj);
            release.eta[j] += eta_j.re;
            release.rate[j] += (s * *eta_j).re;
        }
        if let Some((mass, spring)) = lin.tmd {
            // y = P/(M·s²); the mass's kinetic energy and the spring's on the stroke.
            let y = force / (s * s).scale(mass);
            energy += 0.25 * mass * s.norm_sqr() * y.norm_sqr();
            energy += 0.25 * spring * c[m].norm_sqr();
            if let Some(state) = release.mass.as_mut() {
                state[0] += y.re;
                state[1] += (s * y).re;
            }
        }
        // The other devices: their points' motion under the element's force, their
        // internal states and stored energy on it.
        let mut at = 0;
        for (b, v) in lin.beside().iter().zip(lin.beside_displacements(s, force)) {
            energy += b.kind.mean_energy(s, v);
            for h in b.kind.states_per_displacement(s) {
                release.beside[at] += (h * v).re;
                at += 1;
            }
        }
        if m == 0 {
            amplitude = lin.antinode(&eta);
        }
    }
    let x = c[0].re;
    let harmonics = c[1..].iter().map(|h| h.scale(1.0 / x)).collect();
    Some(Orbit {
        stroke_m: x,
        omega_rad_s: omega,
        sigma,
        zeta: sigma / (omega * omega + sigma * sigma).sqrt(),
        amplitude_m: amplitude.0,
        antinode_index: amplitude.1,
        energy_j: energy,
        peak_stroke_m: peak_r,
        peak_force_n: peak_f,
        slip,
        release,
        next: Guess {
            omega,
            sigma,
            harmonics,
            warm: prob.warm.get(),
            jacobian,
        },
    })
}

/// The mode with the element stuck.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stuck {
    /// ω, rad/s.
    pub omega_rad_s: f64,
    /// ζ of the stuck mode (the element's dashpot C0 in parallel with the stuck spring).
    pub zeta: f64,
    /// Antinode amplitude per unit stroke, m/m.
    pub amplitude_per_stroke: f64,
}

/// How far (relative) from the mode's frequency the stuck mode is looked for: locking a TMD
/// or pinning the cable at a damper moves a mode by less than this, the next mode lies
/// beyond it (mode 3 is 1.5 times mode 2).
const STUCK_BAND: f64 = 0.35;

/// The mode with the slider stuck, linear: the element a spring k_e = F_ref/δ in parallel
/// with C0, the root of 1 + R(s)·(k_e + s·C0) = 0 by Newton in s from iω (rad/s). Beside
/// other devices the stuck mode is damped by them: the scan runs at `zeta_hint` (the
/// first harmonic's locked mode's ζ) instead of just off the axis. None for a linear law or
/// where it is not found.
pub fn stuck(linear: &Linear, law: &Law, omega: f64, zeta_hint: f64) -> Option<Stuck> {
    let Law::Slider {
        c0,
        reference_yield_n,
        pre_yield_m,
        ..
    } = *law
    else {
        return None;
    };
    let spring = reference_yield_n / pre_yield_m;
    let residual = |s: Complex<f64>| Complex::one() + linear.receptance(s) * (s.scale(c0) + spring);
    // Newton from the smallest residual on a scan of 0.9–1.3 ω, slightly damped (off the
    // bare cable's poles, where the residual is infinite; the stuck mode sits near a zero of
    // R, between them).
    let lines: &[f64] = if linear.has_beside() {
        &[1e-3, 3e-3, 1e-2, 3e-2, zeta_hint]
    } else {
        &[1e-3]
    };
    let mut s = lines
        .iter()
        .filter(|z| z.is_finite() && **z >= 0.0)
        .flat_map(|&z| {
            (0..=80).map(move |i| Complex::new(-z * omega, omega * (0.9 + 0.005 * i as f64)))
        })
        .min_by(|a, b| residual(*a).abs().total_cmp(&residual(*b).abs()))
        .expect("the scan is not empty");
    for _ in 0..60 {
        let e = residual(s);
        if e.abs() < 1e-13 {
            break;
        }
        let h = Complex::real(1e-7 * omega);
        let slope = (residual(s + h) - e) / h;
        let step = e / slope;
        if !step.is_finite() {
            return None;
        }
        s -= if step.abs() > 0.2 * omega {
            step.scale(0.2 * omega / step.abs())
        } else {
            step
        };
    }
    // The stuck mode near ω, not another one Newton wandered to.
    if !(residual(s).abs() <= 1e-9 && s.im > 0.0 && (s.im / omega - 1.0).abs() <= STUCK_BAND) {
        return None;
    }
    // The cable's first harmonic under the whole stuck force per unit stroke.
    let force = linear.device_force(Complex::one(), s.scale(c0) + spring);
    let eta = linear.response(s, force);
    Some(Stuck {
        omega_rad_s: s.im,
        zeta: -s.re / s.abs(),
        amplitude_per_stroke: linear.antinode(&eta).0,
    })
}

/// The exact lock-up amplitude of a friction element (m): the antinode amplitude below which
/// the stuck element carries less than its slip force F_y = ρ·F_ref in the stuck mode near
/// ω (rad/s): k_e·X = F_y at the stroke X = ρδ, A_lock = ρδ·(A/X)_stuck. None for a linear
/// law or where the stuck mode is not found ([`stuck`], `zeta_hint` its).
pub fn lock_up_amplitude(linear: &Linear, law: &Law, omega: f64, zeta_hint: f64) -> Option<f64> {
    let Law::Slider {
        ratio, pre_yield_m, ..
    } = *law
    else {
        return None;
    };
    if law.is_linear() {
        return None;
    }
    let s = stuck(linear, law, omega, zeta_hint)?;
    Some(ratio * pre_yield_m * s.amplitude_per_stroke).filter(|a| a.is_finite() && *a > 0.0)
}

#[cfg(test)]
mod tests;

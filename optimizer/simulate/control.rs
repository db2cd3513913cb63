//! Control laws: what sets the coil current (or, for the ideal actuator, the force) at each
//! instant.
//!
//! Every law is a digital controller: it decides the current at each output sample and holds
//! it until the next (the ideal actuator's force and the observer run continuously).
//!
//! - `passive`: a fixed current.
//! - `adaptive`: the amplitude-adaptive schedule of the specification's amplitude study, driven
//!   by a running amplitude estimate (the cable's energy read as the target mode's antinode
//!   amplitude, A = √(4E/(m·L·ω²))).
//! - `clipped-lqg`: the LQG controller's desired force f_c = −K·x̂; the coil is on when f_c is
//!   dissipative and exceeds the element's force with the coil off, (f_c − f_off)·f_off > 0
//!   (Dyke et al. 1996's clipped-optimal rule), else off. The element's force is whatever the
//!   element gives: the law never commands a force it cannot give.
//! - `lyapunov`: on when the element's force takes energy out of the cable, F·v̇_c > 0
//!   (maximum energy dissipation from the cable; an element to ground always does).
//! - `active`: an ideal actuator exerting f = −K·x, the bound: K the full-state LQR of the
//!   whole model on its true state ([`super::active_gain`]).

use super::lqg::Lqg;
use super::plant::{Kinematics, Plant, StateIndex};

/// The law's kind and parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Control {
    /// A fixed current, A.
    Passive {
        /// Current, A.
        current_a: f64,
    },
    /// The schedule: (upper amplitude of the band m, current A), amplitude increasing.
    Adaptive {
        /// Bands.
        bands: Vec<(f64, f64)>,
        /// ω of the mode the amplitude is read in, rad/s.
        omega: f64,
    },
    /// Clipped-optimal on the LQG force.
    ClippedLqg {
        /// The "on" current, A.
        max_current_a: f64,
    },
    /// Maximum energy dissipation from the cable.
    Lyapunov {
        /// The "on" current, A.
        max_current_a: f64,
    },
    /// The ideal actuator.
    Active,
}

/// A law ready to run.
#[derive(Clone, Debug)]
pub struct Law {
    /// Its name in reports ("passive 0.5 A", "clipped-lqg", ...).
    pub name: String,
    /// The kind.
    pub control: Control,
    /// The LQG controller (clipped-lqg, active).
    pub lqg: Option<Lqg>,
}

impl Law {
    /// Observer states.
    pub fn states(&self) -> usize {
        self.lqg.as_ref().map_or(0, |l| l.a.nrows())
    }

    /// The current at rest, A.
    pub fn initial_current(&self) -> f64 {
        match &self.control {
            Control::Passive { current_a } => *current_a,
            Control::Adaptive { bands, .. } => bands.first().map_or(0.0, |b| b.1),
            _ => 0.0,
        }
    }

    /// The LQG force −K·x̂ at state `y`.
    pub fn desired(&self, l: &StateIndex, y: &[f64]) -> f64 {
        let Some(lqg) = &self.lqg else { return 0.0 };
        if lqg.state_feedback {
            return -lqg
                .gain
                .iter()
                .zip(&lqg.coordinates)
                .map(|(k, &i)| k * y[i])
                .sum::<f64>();
        }
        let x = &y[l.control..l.control + l.control_len];
        -lqg.gain.iter().zip(x).map(|(k, x)| k * x).sum::<f64>()
    }

    /// The coil current the law decides at state `y`: a digital controller, sampled at the
    /// output rate and held in between (so that a switching law does not chatter within an
    /// integrator step).
    pub fn decide(&self, p: &Plant, l: &StateIndex, y: &[f64]) -> f64 {
        let k = p.kinematics(l, y);
        self.force_and_current(p, l, y, &k).1
    }

    /// The element (or actuator) force with the coil held at `held` A (the last decision).
    pub fn held_force(
        &self,
        p: &Plant,
        l: &StateIndex,
        y: &[f64],
        k: &Kinematics,
        held: f64,
    ) -> f64 {
        match &self.control {
            Control::Active => self.desired(l, y),
            _ => p
                .element
                .force(k.u, k.du, &y[l.element..l.element + l.element_len], held),
        }
    }

    /// The element (or actuator) force and the coil current at state `y`.
    pub fn force_and_current(
        &self,
        p: &Plant,
        l: &StateIndex,
        y: &[f64],
        k: &Kinematics,
    ) -> (f64, f64) {
        let z = &y[l.element..l.element + l.element_len];
        let at = |i: f64| p.element.force(k.u, k.du, z, i);
        match &self.control {
            Control::Passive { current_a } => (at(*current_a), *current_a),
            Control::Adaptive { bands, omega } => {
                let e = p.energy(l, y);
                let amplitude =
                    (4.0 * e / (p.cable.mass_per_m * p.cable.length_m * omega * omega)).sqrt();
                let current = bands
                    .iter()
                    .find(|b| amplitude <= b.0)
                    .or(bands.last())
                    .map_or(0.0, |b| b.1);
                (at(current), current)
            }
            Control::ClippedLqg { max_current_a } => {
                let fc = self.desired(l, y);
                let off = at(0.0);
                // Dyke's rule, (F_c − F)·F > 0 with F the coil-off force, and the desired force
                // dissipative: a coil-off force that is not (a friction state springing back
                // before it slips) would otherwise let a non-dissipative F_c switch it on.
                let on = (fc - off) * off > 0.0 && fc * k.du > 0.0;
                let current = if on { *max_current_a } else { 0.0 };
                (at(current), current)
            }
            Control::Lyapunov { max_current_a } => {
                let f_on = at(*max_current_a);
                if f_on * k.dv_c > 0.0 {
                    (f_on, *max_current_a)
                } else {
                    (at(0.0), 0.0)
                }
            }
            Control::Active => (self.desired(l, y), 0.0),
        }
    }

    /// The observer's rates (after the plant's, which hold the true accelerations).
    pub fn rates(&self, p: &Plant, l: &StateIndex, y: &[f64], force: f64, d: &mut [f64]) {
        let Some(lqg) = &self.lqg else { return };
        let n = l.n;
        let m = lqg.a.nrows();
        let x = &y[l.control..l.control + m];
        // The accelerometers: y_s = ψ(x_s)·η̈, read from the plant's rates.
        let sensors = lqg.c.nrows();
        let mut innovation = vec![0.0; sensors];
        for (s, inn) in innovation.iter_mut().enumerate() {
            let psi = &p.sensors_psi[s];
            let measured: f64 = (0..n).map(|j| psi[j] * d[n + j]).sum();
            let predicted: f64 =
                (0..m).map(|j| lqg.c[(s, j)] * x[j]).sum::<f64>() + lqg.d[s] * force;
            *inn = measured - predicted;
        }
        for i in 0..m {
            let mut r = lqg.b[i] * force;
            for (j, xj) in x.iter().enumerate() {
                r += lqg.a[(i, j)] * xj;
            }
            for (s, inn) in innovation.iter().enumerate() {
                r += lqg.filter[(i, s)] * inn;
            }
            d[l.control + i] = r;
        }
    }
}

//! The MR element as a force law (docs/model.md §11): linear viscous, Bingham, and Spencer et al.'s
//! 1997 Bouc–Wen model with first-order coil dynamics.
//!
//! An [`MrModel`] is the element over its coil current; [`MrModel::at`] gives the
//! [`MrElement`] at one current, which has
//! - its force along a motion history ([`MrElement::force_history`], and the state-space form
//!   [`MrElement::rates`] / [`MrElement::force`] the time-domain model integrates);
//! - its energy-equivalent viscous coefficient and first-harmonic stiffness for harmonic
//!   motion u = X·sin ωt ([`MrElement::equivalent`]): Bingham in closed form
//!   C_eq = C0 + 4F_y/(πωX), Bouc–Wen by integrating its steady cycle ([`cycle`]: an
//!   L-stable Rosenbrock step and Newton shooting for the antisymmetric orbit).
//!
//! Forces act on the element's two ends along u: the element resists u̇ with F (F·u̇ ≥ 0 is
//! dissipated for the viscous and Bingham forms).

pub mod cycle;
mod table;

pub use table::Tabulated;

use std::f64::consts::PI;

/// A property of the element as a function of the coil current I (A).
#[derive(Clone, Debug, PartialEq)]
pub enum CurrentLaw {
    /// The same at every current.
    Fixed(f64),
    /// value(I) = at_zero + per_a·I.
    Affine {
        /// Value at I = 0.
        at_zero: f64,
        /// Slope per ampere.
        per_a: f64,
    },
    /// Interpolated linearly in a table of (current, value), currents increasing; held
    /// constant beyond the table's ends.
    Table(Vec<(f64, f64)>),
}

impl CurrentLaw {
    /// The value at current `i` (A).
    pub fn at(&self, i: f64) -> f64 {
        match self {
            CurrentLaw::Fixed(v) => *v,
            CurrentLaw::Affine { at_zero, per_a } => at_zero + per_a * i,
            CurrentLaw::Table(rows) => {
                let (first, last) = (rows[0], rows[rows.len() - 1]);
                if i <= first.0 {
                    return first.1;
                }
                if i >= last.0 {
                    return last.1;
                }
                let k = rows.partition_point(|r| r.0 <= i);
                let (a, b) = (rows[k - 1], rows[k]);
                a.1 + (b.1 - a.1) * (i - a.0) / (b.0 - a.0)
            }
        }
    }
}

/// Most rows of a Bouc–Wen coefficient table ([`Coefficients::Table`]).
pub const MAX_BOUC_WEN_ROWS: usize = 16;

/// α, c0 and c1 of a Bouc–Wen element as functions of the filtered command u.
// The table is inline (512 bytes) so that an element stays `Copy` for the time-domain model,
// which takes the element at the commanded current at every evaluation.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Coefficients {
    /// Spencer's form: each value a + b·u, `(a, b)`.
    Affine {
        /// α, N/m (z is a length).
        alpha: (f64, f64),
        /// c0, N·s/m (the viscous part at large velocity).
        c0: (f64, f64),
        /// c1, N·s/m (the roll-off at low velocity).
        c1: (f64, f64),
    },
    /// Rows (u, α, c0, c1), u increasing, interpolated linearly in u and held constant
    /// beyond the ends: the per-current values of a fit ([`crate::identify::mr`]), u in A.
    Table {
        /// The rows; the first `len` are used.
        rows: [[f64; 4]; MAX_BOUC_WEN_ROWS],
        /// How many rows are used (2..=[`MAX_BOUC_WEN_ROWS`], or 1 for one current).
        len: usize,
    },
}

/// α, c0, c1 at one command, and α's slope in the command there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtCommand {
    /// α, N/m.
    pub alpha: f64,
    /// c0, N·s/m.
    pub c0: f64,
    /// c1, N·s/m.
    pub c1: f64,
    /// dα/du.
    pub d_alpha: f64,
}

impl Coefficients {
    /// A table from rows (u, α, c0, c1), u increasing; None beyond [`MAX_BOUC_WEN_ROWS`].
    pub fn table(rows: &[[f64; 4]]) -> Option<Self> {
        if rows.is_empty() || rows.len() > MAX_BOUC_WEN_ROWS {
            return None;
        }
        let mut out = [[0.0; 4]; MAX_BOUC_WEN_ROWS];
        out[..rows.len()].copy_from_slice(rows);
        Some(Coefficients::Table {
            rows: out,
            len: rows.len(),
        })
    }

    /// The values at command `u`.
    pub fn at(&self, u: f64) -> AtCommand {
        match *self {
            Coefficients::Affine { alpha, c0, c1 } => AtCommand {
                alpha: alpha.0 + alpha.1 * u,
                c0: c0.0 + c0.1 * u,
                c1: c1.0 + c1.1 * u,
                d_alpha: alpha.1,
            },
            Coefficients::Table { rows, len } => {
                let rows = &rows[..len];
                let hold = |r: &[f64; 4]| AtCommand {
                    alpha: r[1],
                    c0: r[2],
                    c1: r[3],
                    d_alpha: 0.0,
                };
                if len == 1 || u <= rows[0][0] {
                    return hold(&rows[0]);
                }
                if u >= rows[len - 1][0] {
                    return hold(&rows[len - 1]);
                }
                let k = rows.partition_point(|r| r[0] <= u).clamp(1, len - 1);
                let (a, b) = (rows[k - 1], rows[k]);
                let t = (u - a[0]) / (b[0] - a[0]);
                let lerp = |i: usize| a[i] + (b[i] - a[i]) * t;
                AtCommand {
                    alpha: lerp(1),
                    c0: lerp(2),
                    c1: lerp(3),
                    d_alpha: (b[1] - a[1]) / (b[0] - a[0]),
                }
            }
        }
    }

    /// Every coefficient times `s`.
    fn scaled(&self, s: f64) -> Self {
        match *self {
            Coefficients::Affine { alpha, c0, c1 } => {
                let pair = |(a, b): (f64, f64)| (a * s, b * s);
                Coefficients::Affine {
                    alpha: pair(alpha),
                    c0: pair(c0),
                    c1: pair(c1),
                }
            }
            Coefficients::Table { mut rows, len } => {
                for r in rows.iter_mut().take(len) {
                    for v in &mut r[1..] {
                        *v *= s;
                    }
                }
                Coefficients::Table { rows, len }
            }
        }
    }

    /// The largest α/(c0 + c1) over commands 0..=`max_u` (the pre-yield relaxation rate's
    /// factor; extremes of piecewise-linear laws lie at their nodes and ends).
    fn largest_alpha_ratio(&self, max_u: f64) -> f64 {
        let ratio = |c: AtCommand| c.alpha / (c.c0 + c.c1);
        let mut worst = ratio(self.at(0.0)).max(ratio(self.at(max_u)));
        if let Coefficients::Table { rows, len } = self {
            for r in &rows[..*len] {
                worst = worst.max(r[1] / (r[2] + r[3]));
            }
        }
        worst
    }
}

/// The parameters of Spencer, Dyke, Sain & Carlson (1997)'s model, SI units: α, c0, c1 as
/// functions of the filtered command u ([`Coefficients`]), the rest fixed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoucWenParams {
    /// α (N/m), c0, c1 (N·s/m) against the command.
    pub coefficients: Coefficients,
    /// k0, N/m (the stiffness at large velocity).
    pub k0: f64,
    /// k1, N/m (the accumulator).
    pub k1: f64,
    /// γ, m⁻ⁿ.
    pub gamma: f64,
    /// β, m⁻ⁿ.
    pub beta: f64,
    /// A (nondimensional).
    pub a: f64,
    /// The exponent n.
    pub n: f64,
    /// η_c, the command filter's rate, 1/s.
    pub filter_rate: f64,
    /// The largest command (V for Spencer's set; A for an explicit one).
    pub max_command_v: f64,
    /// The command's unit: "V" (Spencer's voltage) or "A" (an explicit set in the current).
    pub command_unit: &'static str,
}

/// N/cm → N/m, N·s/cm → N·s/m.
const PER_CM: f64 = 100.0;

/// Spencer et al. (1997)'s small damper (docs/model.md §11), converted from N, cm, s, V to SI.
/// γ and β are per length to the n-th power (cm⁻² → ×10⁴ m⁻²); x0 (14.3 cm, the accumulator's
/// initial displacement) only adds the constant preload k1·x0 and is left out.
pub const SPENCER_1997: BoucWenParams = BoucWenParams {
    coefficients: Coefficients::Affine {
        alpha: (140.0 * PER_CM, 695.0 * PER_CM),
        c0: (21.0 * PER_CM, 3.50 * PER_CM),
        c1: (283.0 * PER_CM, 2.95 * PER_CM),
    },
    k0: 46.9 * PER_CM,
    k1: 5.00 * PER_CM,
    gamma: 363.0 * PER_CM * PER_CM,
    beta: 363.0 * PER_CM * PER_CM,
    a: 301.0,
    n: 2.0,
    filter_rate: 190.0,
    max_command_v: 2.25,
    command_unit: "V",
};

/// The element over its coil current.
#[allow(clippy::large_enum_variant)] // A Bouc–Wen table inline (see [`Coefficients`]).
#[derive(Clone, Debug, PartialEq)]
pub enum MrModel {
    /// A linear dashpot.
    Viscous {
        /// C, N·s/m.
        coef_n_s_per_m: f64,
    },
    /// F = C0·u̇ + F_y·sgn(u̇).
    Bingham {
        /// C0(I), N·s/m.
        c0: CurrentLaw,
        /// F_y(I), N.
        yield_force: CurrentLaw,
    },
    /// Spencer's phenomenological model.
    BoucWen {
        /// The parameter set (SI).
        params: BoucWenParams,
        /// Forces and coefficients scaled by this (the loop's shape in displacement kept).
        force_scale: f64,
        /// The command voltage per ampere of coil current (u = I·volts_per_a, capped at the
        /// parameter set's largest command).
        volts_per_a: f64,
    },
}

impl MrModel {
    /// "viscous", "bingham" or "bouc-wen".
    pub fn key(&self) -> &'static str {
        match self {
            MrModel::Viscous { .. } => "viscous",
            MrModel::Bingham { .. } => "bingham",
            MrModel::BoucWen { .. } => "bouc-wen",
        }
    }

    /// The element at coil current `current_a`.
    pub fn at(&self, current_a: f64) -> MrElement {
        match self {
            MrModel::Viscous { coef_n_s_per_m } => MrElement::Viscous {
                coef: *coef_n_s_per_m,
            },
            MrModel::Bingham { c0, yield_force } => MrElement::Bingham {
                c0: c0.at(current_a).max(0.0),
                yield_force: yield_force.at(current_a).max(0.0),
            },
            MrModel::BoucWen {
                params,
                force_scale,
                volts_per_a,
            } => MrElement::BoucWen {
                params: scaled(params, *force_scale),
                command_v: (current_a * volts_per_a).clamp(0.0, params.max_command_v),
            },
        }
    }
}

fn scaled(p: &BoucWenParams, s: f64) -> BoucWenParams {
    BoucWenParams {
        coefficients: p.coefficients.scaled(s),
        k0: p.k0 * s,
        k1: p.k1 * s,
        ..*p
    }
}

/// The element at one current.
#[allow(clippy::large_enum_variant)] // A Bouc–Wen table inline (see [`Coefficients`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MrElement {
    /// F = C·u̇.
    Viscous {
        /// C, N·s/m.
        coef: f64,
    },
    /// F = C0·u̇ + F_y·sgn(u̇).
    Bingham {
        /// C0, N·s/m.
        c0: f64,
        /// F_y, N.
        yield_force: f64,
    },
    /// Spencer's model (forces already scaled).
    BoucWen {
        /// The parameters (SI).
        params: BoucWenParams,
        /// The command voltage v the coil is driven with (the filter's target).
        command_v: f64,
    },
}

/// The first harmonic of the element's force for u = X·sin ωt: F ≈ k·u + c·u̇.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equivalent {
    /// Energy-equivalent viscous coefficient, N·s/m (the cycle dissipates π·c·ω·X²).
    pub coef_n_s_per_m: f64,
    /// In-phase stiffness, N/m.
    pub stiffness_n_per_m: f64,
}

/// An element's first harmonic for harmonic stroke u = X·sin ωt: the element itself, or a
/// table of it ([`Tabulated`]).
pub trait FirstHarmonic: Send + Sync {
    /// C_eq and K_eq at stroke amplitude X (m) and frequency ω (rad/s), both positive.
    fn equivalent(&self, amplitude_m: f64, omega: f64) -> Equivalent;
}

impl FirstHarmonic for MrElement {
    fn equivalent(&self, amplitude_m: f64, omega: f64) -> Equivalent {
        MrElement::equivalent(self, amplitude_m, omega)
    }
}

/// Internal states of a Bouc–Wen element: y (m), z (m), the filtered command u (V).
pub const BOUC_WEN_STATES: usize = 3;

impl MrElement {
    /// How many internal states [`Self::rates`] integrates.
    pub fn states(&self) -> usize {
        match self {
            MrElement::BoucWen { .. } => BOUC_WEN_STATES,
            _ => 0,
        }
    }

    /// The internal states at rest, the command filter settled at the element's command.
    pub fn rest_state(&self) -> Vec<f64> {
        match self {
            MrElement::BoucWen { command_v, .. } => vec![0.0, 0.0, *command_v],
            _ => Vec::new(),
        }
    }

    /// The force at stroke `u`, stroke velocity `du` and internal state `state` (Bingham's
    /// sign exact; the time-domain model integrates its own friction state instead).
    pub fn force(&self, u: f64, du: f64, state: &[f64]) -> f64 {
        match *self {
            MrElement::Viscous { coef } => coef * du,
            MrElement::Bingham { c0, yield_force } => c0 * du + yield_force * sign(du),
            MrElement::BoucWen { params: p, .. } => {
                let (y, z, cmd) = (state[0], state[1], state[2]);
                let c1 = p.coefficients.at(cmd).c1;
                c1 * bouc_wen_dy(&p, u, du, y, z, cmd) + p.k1 * u
            }
        }
    }

    /// The internal states' rates at stroke `u` and velocity `du`, the coil driven with
    /// `command_v` (V; a semi-active law changes it); `out` has [`Self::states`] entries.
    pub fn rates(&self, u: f64, du: f64, state: &[f64], command_v: f64, out: &mut [f64]) {
        if let MrElement::BoucWen { params: p, .. } = *self {
            let (y, z, cmd) = (state[0], state[1], state[2]);
            let dy = bouc_wen_dy(&p, u, du, y, z, cmd);
            let rel = du - dy;
            let az = z.abs();
            let zn1 = if p.n == 2.0 { az } else { az.powf(p.n - 1.0) };
            out[0] = dy;
            out[1] = -p.gamma * rel.abs() * z * zn1 - p.beta * rel * az * zn1 + p.a * rel;
            out[2] = -p.filter_rate * (cmd - command_v.clamp(0.0, p.max_command_v));
            // The hysteretic part stores αz²/(2A) (with γ ≥ |β| it dissipates
            // (α/A)(γ|ẏ_r||z|^{n+1} + β·ẏ_r·z|z|^n) ≥ 0 of the work αz·ẏ_r). Spencer's model
            // was fitted at constant commands; read literally while the command rises, α̇ > 0
            // would add α̇z²/(2A) that no motion stored, and a switching law would draw energy
            // from the element. z is shrunk as α grows, ż −= z·α̇/(2α), so that the stored
            // energy does not grow with the command (a falling command loses it, dissipated).
            let at = p.coefficients.at(cmd);
            let (alpha, d_alpha) = (at.alpha, at.d_alpha * out[2]);
            if d_alpha > 0.0 && alpha > 0.0 {
                out[1] -= z * d_alpha / (2.0 * alpha);
            }
        }
    }

    /// The stiffest rate of the internal states at stroke velocity `du` (1/s): the step an
    /// explicit integrator must respect.
    pub fn stiffness_rate(&self, du: f64) -> f64 {
        match *self {
            MrElement::BoucWen { params: p, .. } => {
                let zmax = bouc_wen_zmax(&p);
                let rest = p.coefficients.at(0.0);
                (p.gamma + p.beta) * p.n * zmax.powf(p.n - 1.0) * du.abs()
                    + p.k0 / (rest.c0 + rest.c1)
                    + p.a * p.coefficients.largest_alpha_ratio(p.max_command_v)
                    + p.filter_rate
            }
            _ => 0.0,
        }
    }

    /// The force along a sampled motion u(t_i) (piecewise linear between samples), starting
    /// at rest: the reference the time-domain model and [`Self::equivalent`] are checked
    /// against. Bingham's sign is exact (u̇ of each interval).
    pub fn force_history(&self, times: &[f64], u: &[f64]) -> Vec<f64> {
        assert_eq!(times.len(), u.len(), "one stroke per time");
        let mut state = self.rest_state();
        let mut out = Vec::with_capacity(u.len());
        let command = self.command_v();
        let mut du_prev = 0.0;
        for i in 0..u.len() {
            let du = if i + 1 < u.len() {
                (u[i + 1] - u[i]) / (times[i + 1] - times[i])
            } else {
                du_prev
            };
            out.push(self.force(u[i], du, &state));
            if i + 1 < u.len() && !state.is_empty() {
                let dt = times[i + 1] - times[i];
                let sub = (dt * self.stiffness_rate(du)).ceil().max(1.0) as usize;
                let h = dt / sub as f64;
                for k in 0..sub {
                    let uk = u[i] + du * (k as f64 * h);
                    rk4_states(self, &mut state, uk, du, command, h);
                }
            }
            du_prev = du;
        }
        out
    }

    /// The command the coil is driven with (Bouc–Wen), else 0.
    pub fn command_v(&self) -> f64 {
        match *self {
            MrElement::BoucWen { command_v, .. } => command_v,
            _ => 0.0,
        }
    }

    /// The first harmonic for u = X·sin ωt in steady state (X > 0 m, ω > 0 rad/s).
    pub fn equivalent(&self, amplitude_m: f64, omega: f64) -> Equivalent {
        match *self {
            MrElement::Viscous { coef } => Equivalent {
                coef_n_s_per_m: coef,
                stiffness_n_per_m: 0.0,
            },
            MrElement::Bingham { c0, yield_force } => Equivalent {
                coef_n_s_per_m: c0 + 4.0 * yield_force / (PI * omega * amplitude_m),
                stiffness_n_per_m: 0.0,
            },
            MrElement::BoucWen { params, command_v } => {
                let cmd = command_v.clamp(0.0, params.max_command_v);
                let (c, k) = cycle::first_harmonic(&params, cmd, amplitude_m, omega);
                Equivalent {
                    coef_n_s_per_m: c,
                    stiffness_n_per_m: k,
                }
            }
        }
    }

    /// The reference [`Self::equivalent`] is tested against: cycles of u = X·sin ωt from rest
    /// (explicit RK4 on a step the z-equation's stiffness allows) until two successive
    /// cycles' first harmonics agree to 10⁻⁶; returns the last.
    #[cfg(test)]
    fn steady_cycle(&self, x: f64, omega: f64) -> Equivalent {
        let rate = self.stiffness_rate(omega * x);
        let period = 2.0 * PI / omega;
        let steps = ((period * rate * 0.7).ceil() as usize).clamp(512, 400_000);
        let h = period / steps as f64;
        let mut state = self.rest_state();
        let command = self.command_v();
        let mut previous: Option<Equivalent> = None;
        for cycle in 0..MAX_CYCLES {
            let (mut sin_sum, mut cos_sum) = (0.0, 0.0);
            for k in 0..steps {
                let t = (cycle * steps + k) as f64 * h;
                let theta = omega * t;
                let (u, du) = (x * theta.sin(), x * omega * theta.cos());
                let f = self.force(u, du, &state);
                sin_sum += f * theta.sin();
                cos_sum += f * theta.cos();
                rk4_harmonic(self, &mut state, x, omega, t, command, h);
            }
            // Rectangle rule over a whole period: exact for trigonometric polynomials.
            let scale = 2.0 / steps as f64;
            let eq = Equivalent {
                coef_n_s_per_m: cos_sum * scale / (omega * x),
                stiffness_n_per_m: sin_sum * scale / x,
            };
            if let Some(p) = previous {
                let tol = 1e-6
                    * eq.coef_n_s_per_m
                        .abs()
                        .max(eq.stiffness_n_per_m.abs() / omega);
                if (eq.coef_n_s_per_m - p.coef_n_s_per_m).abs() <= tol
                    && ((eq.stiffness_n_per_m - p.stiffness_n_per_m) / omega).abs() <= tol
                {
                    return eq;
                }
            }
            previous = Some(eq);
        }
        previous.expect("at least one cycle")
    }
}

/// Most cycles [`MrElement::steady_cycle`] integrates towards the steady state.
#[cfg(test)]
const MAX_CYCLES: usize = 40;

fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// z's bound (A/(γ+β))^{1/n}, m.
fn bouc_wen_zmax(p: &BoucWenParams) -> f64 {
    (p.a / (p.gamma + p.beta)).powf(1.0 / p.n)
}

/// ẏ = [αz + c0·u̇ + k0(u − y)]/(c0 + c1).
fn bouc_wen_dy(p: &BoucWenParams, u: f64, du: f64, y: f64, z: f64, cmd: f64) -> f64 {
    let at = p.coefficients.at(cmd);
    (at.alpha * z + at.c0 * du + p.k0 * (u - y)) / (at.c0 + at.c1)
}

/// One RK4 step of the internal states with the stroke moving at constant velocity `du`
/// from `u`.
fn rk4_states(e: &MrElement, s: &mut [f64], u: f64, du: f64, cmd: f64, h: f64) {
    rk4(s, h, |tau, st, out| e.rates(u + du * tau, du, st, cmd, out));
}

/// One RK4 step of the internal states under u = X·sin ωt from time `t`.
#[cfg(test)]
fn rk4_harmonic(e: &MrElement, s: &mut [f64], x: f64, omega: f64, t: f64, cmd: f64, h: f64) {
    rk4(s, h, |tau, st, out| {
        let th = omega * (t + tau);
        e.rates(x * th.sin(), x * omega * th.cos(), st, cmd, out)
    });
}

fn rk4(s: &mut [f64], h: f64, f: impl Fn(f64, &[f64], &mut [f64])) {
    let n = s.len();
    let (mut k1, mut k2, mut k3, mut k4) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    let mut tmp = [0.0; 3];
    f(0.0, s, &mut k1[..n]);
    for i in 0..n {
        tmp[i] = s[i] + 0.5 * h * k1[i];
    }
    f(0.5 * h, &tmp[..n], &mut k2[..n]);
    for i in 0..n {
        tmp[i] = s[i] + 0.5 * h * k2[i];
    }
    f(0.5 * h, &tmp[..n], &mut k3[..n]);
    for i in 0..n {
        tmp[i] = s[i] + h * k3[i];
    }
    f(h, &tmp[..n], &mut k4[..n]);
    for i in 0..n {
        s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/// The Bingham element with passive part `c0` (N·s/m) whose first harmonic at stroke
/// amplitude X (m) and ω (rad/s) is the viscous `c_eq` (the inverse of
/// [`MrElement::equivalent`]): (yield force (C_eq − C0)·π·ω·X/4, peak force C0·ω·X + F_y), N;
/// None where C0 alone exceeds C_eq.
pub fn bingham_sizing(c_eq: f64, c0: f64, omega: f64, stroke_m: f64) -> Option<(f64, f64)> {
    (c_eq >= c0).then(|| {
        let yield_force = (c_eq - c0) * PI * omega * stroke_m / 4.0;
        (yield_force, c0 * omega * stroke_m + yield_force)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn harmonic(x: f64, omega: f64, cycles: usize, per_cycle: usize) -> (Vec<f64>, Vec<f64>) {
        let n = cycles * per_cycle + 1;
        let dt = 2.0 * PI / omega / per_cycle as f64;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let u = t.iter().map(|&t| x * (omega * t).sin()).collect();
        (t, u)
    }

    /// ∮F du over the last cycle, trapezoidal.
    fn last_cycle_energy(t: &[f64], u: &[f64], f: &[f64], per_cycle: usize) -> f64 {
        let start = t.len() - 1 - per_cycle;
        (start..t.len() - 1)
            .map(|i| 0.5 * (f[i] + f[i + 1]) * (u[i + 1] - u[i]))
            .sum()
    }

    #[test]
    fn bingham_cycle_dissipates_what_its_coefficient_says() {
        let e = MrElement::Bingham {
            c0: 300.0,
            yield_force: 1500.0,
        };
        let (x, omega) = (0.04, 7.0);
        let (t, u) = harmonic(x, omega, 2, 20_000);
        let f = e.force_history(&t, &u);
        let energy = last_cycle_energy(&t, &u, &f, 20_000);
        let c = e.equivalent(x, omega).coef_n_s_per_m;
        // 4·F_y·X + π·C0·ω·X², and the coefficient's π·C_eq·ω·X².
        let exact = 4.0 * 1500.0 * x + PI * 300.0 * omega * x * x;
        assert!((energy / exact - 1.0).abs() < 1e-4, "{energy} vs {exact}");
        assert!((PI * c * omega * x * x / exact - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bouc_wen_cycle_dissipates_what_its_coefficient_says() {
        for (cmd_a, x, omega) in [(0.0, 0.01, 2.0 * PI), (1.0, 0.005, 10.0), (2.0, 0.02, 3.0)] {
            let model = MrModel::BoucWen {
                params: SPENCER_1997,
                force_scale: 1.0,
                volts_per_a: 1.0,
            };
            let e = model.at(cmd_a);
            let per = 40_000;
            let (t, u) = harmonic(x, omega, 6, per);
            let f = e.force_history(&t, &u);
            let energy = last_cycle_energy(&t, &u, &f, per);
            let c = e.equivalent(x, omega).coef_n_s_per_m;
            let said = PI * c * omega * x * x;
            assert!(
                (energy / said - 1.0).abs() < 2e-3,
                "I = {cmd_a}: ∮F du = {energy} J, π·C_eq·ω·X² = {said} J"
            );
        }
    }

    #[test]
    fn the_implicit_steady_cycle_matches_explicit_cycles_from_rest() {
        // The Rosenbrock-shooting cycle against RK4 from rest at the stiff step, over
        // currents, strokes from the pre-yield range to metres, and cable-damper scales.
        let mut worst: f64 = 0.0;
        for (force_scale, cmd_a, x, omega) in [
            (1.0, 0.0, 1e-4, 2.0 * PI),
            (1.0, 0.0, 0.01, 2.0 * PI),
            (1.0, 1.0, 0.005, 10.0),
            (1.0, 2.0, 0.02, 3.0),
            (1.0, 2.25, 0.3, 1.0),
            (20.0, 0.5, 0.05, 7.0),
            (20.0, 2.0, 1.0, 7.0),
            (5.0, 1.5, 2e-3, 25.0),
            (20.0, 2.0, 1.5, 12.6),
        ] {
            let e = MrModel::BoucWen {
                params: SPENCER_1997,
                force_scale,
                volts_per_a: 1.0,
            }
            .at(cmd_a);
            let fast = e.equivalent(x, omega);
            let slow = e.steady_cycle(x, omega);
            let rel_c = fast.coef_n_s_per_m / slow.coef_n_s_per_m - 1.0;
            let rel_k =
                (fast.stiffness_n_per_m - slow.stiffness_n_per_m) / (omega * slow.coef_n_s_per_m);
            eprintln!(
                "scale {force_scale}, {cmd_a} V, X {x} m, ω {omega}: C {:.6e} vs {:.6e} ({rel_c:.1e}), K {:.4e} vs {:.4e}",
                fast.coef_n_s_per_m,
                slow.coef_n_s_per_m,
                fast.stiffness_n_per_m,
                slow.stiffness_n_per_m
            );
            worst = worst.max(rel_c.abs()).max(rel_k.abs());
        }
        assert!(worst < 2e-3, "worst {worst}");
    }

    #[test]
    fn bouc_wen_tends_to_bingham_when_its_loop_is_a_rectangle() {
        // c1 → ∞ freezes y, k0 = k1 = 0 removes the springs: F = c0·u̇ + α·z, and z rises to
        // z_max as z_max·tanh(A·u/z_max) within ~z_max/A = 21 µm of each reversal, so over
        // strokes of centimetres α·z is a friction force α·z_max.
        let Coefficients::Affine { alpha, c0, .. } = SPENCER_1997.coefficients else {
            unreachable!()
        };
        let p = BoucWenParams {
            coefficients: Coefficients::Affine {
                alpha,
                c0,
                c1: (1e12, 0.0),
            },
            k0: 0.0,
            k1: 0.0,
            ..SPENCER_1997
        };
        let e = MrElement::BoucWen {
            params: p,
            command_v: 1.0,
        };
        let at = p.coefficients.at(1.0);
        let (c0, fy) = (at.c0, at.alpha * bouc_wen_zmax(&p));
        for (x, omega) in [(0.02, 5.0), (0.1, 2.0)] {
            let bw = e.equivalent(x, omega);
            let bingham = MrElement::Bingham {
                c0,
                yield_force: fy,
            }
            .equivalent(x, omega);
            let rel = bw.coef_n_s_per_m / bingham.coef_n_s_per_m - 1.0;
            assert!(rel.abs() < 5e-3, "X = {x}: {bw:?} vs {bingham:?}");
        }
    }

    #[test]
    fn spencer_parameters_in_si() {
        let e = MrModel::BoucWen {
            params: SPENCER_1997,
            force_scale: 1.0,
            volts_per_a: 1.0,
        }
        .at(0.0);
        let MrElement::BoucWen { params, .. } = e else {
            unreachable!()
        };
        // z_max = √(A/(γ+β)) = √(301/726) cm = 0.6439 cm.
        assert!((bouc_wen_zmax(&params) - 6.4390e-3).abs() < 1e-6);
        // Yield-like force α·z_max at 0 V: 140 N/cm · 0.644 cm ≈ 90 N (Spencer's Fig. 8 ~ 100 N).
        let fy = params.coefficients.at(0.0).alpha * bouc_wen_zmax(&params);
        assert!((fy - 90.15).abs() < 0.1, "{fy}");
        let scaled = MrModel::BoucWen {
            params: SPENCER_1997,
            force_scale: 50.0,
            volts_per_a: 1.0,
        }
        .at(0.0)
        .equivalent(0.01, 6.0);
        let plain = e.equivalent(0.01, 6.0);
        assert!((scaled.coef_n_s_per_m / plain.coef_n_s_per_m - 50.0).abs() < 1e-6);
    }

    #[test]
    fn current_laws() {
        let t = CurrentLaw::Table(vec![(0.0, 10.0), (1.0, 30.0), (2.0, 40.0)]);
        assert_eq!(t.at(-1.0), 10.0);
        assert_eq!(t.at(0.5), 20.0);
        assert_eq!(t.at(1.5), 35.0);
        assert_eq!(t.at(5.0), 40.0);
        let a = CurrentLaw::Affine {
            at_zero: 5.0,
            per_a: 2.0,
        };
        assert_eq!(a.at(1.5), 8.0);
    }
}

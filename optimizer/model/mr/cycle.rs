//! The steady cycle of a Bouc–Wen element on a periodic stroke: the harmonic stroke
//! u = X·sin ωt (its first harmonic, [`super::MrElement::equivalent`]) or any half-wave
//! antisymmetric one, sampled ([`HalfStroke`]; the damped nonlinear mode's stroke,
//! [`crate::amplitude::periodic`]).
//!
//! Two things make the cycle costly to integrate the obvious way. The z-equation saturates
//! z at z_max within a stroke of ~z_max/A after each reversal: its rate is ~n(γ+β)z_max^{n−1}
//! times the relative velocity, 10⁴–10⁵ /s for a cable damper, so an explicit step must be
//! ~10⁻⁵ s. And the internal displacement y forgets its start only at the slow rate
//! k0/(c0 + c1) (0.15 /s for Spencer's damper), so cycles started from rest repeat only after
//! tens of periods.
//!
//! Here each is met by a method made for it:
//! - the internal states (y, z) are stepped by the L-stable linearly implicit Rosenbrock
//!   method ROS2 (Verwer et al. 1999, γ = 1 + 1/√2) with the exact Jacobian, the forcing
//!   phase θ = ωt carried as a third state so that the method sees an autonomous system: its
//!   step follows the stroke's time scale, not the saturation's, and the saturated transient
//!   is damped, not amplified;
//! - the steady cycle is the half-wave antisymmetric orbit (y, z)(θ + π) = −(y, z)(θ) of the
//!   odd force law, found by Newton's method on the half-period map from (y, z) at θ = 0
//!   (its Jacobian by differences), a few half-cycles instead of tens of cycles.
//!
//! The first harmonic is the rectangle rule over the half cycle, which antisymmetry makes
//! the whole period's. [`super::MrElement::equivalent`] is checked against explicit RK4
//! cycles from rest at the stiff step (the unit tests here) and through the independent
//! force-history path against the energy a cycle dissipates.

use super::BoucWenParams;
use std::f64::consts::PI;

/// ROS2's γ.
const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;
/// Rosenbrock steps per half cycle of a harmonic stroke.
const STEPS_PER_HALF: usize = 300;
/// The harmonic stroke's samples per unit amplitude and frequency, shared by every cycle:
/// (sin θ_k, cos θ_k) at θ_k = kπ/N, k = 0..=N.
static TRIG: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
/// Most Newton iterations of the shooting.
const MAX_NEWTON: usize = 12;
/// Relative tolerance of the antisymmetry residual.
const TOL: f64 = 1e-11;

/// A periodic stroke whose second half is the first's negative, u(θ + π) = −u(θ), sampled
/// over the first half at θ_k = kπ/N, k = 0..=N: per sample (u m, u̇ m/s, du/dθ m,
/// du̇/dθ m/s). The steps run between samples.
pub struct HalfStroke {
    /// The samples, N + 1 of them.
    pub samples: Vec<[f64; 4]>,
}

/// The element's steady cycle on a [`HalfStroke`]: the force at the samples' starts
/// (k = 0..N; the second half is its negative) and the largest |z|/z_max.
pub struct SteadyCycle {
    /// F(θ_k), N.
    pub force: Vec<f64>,
    /// (ŷ, z) at θ = 0, m.
    pub start: [f64; 2],
    /// max |z|/z_max over the cycle.
    pub saturation: f64,
}

/// Where the last shooting ended: its start and the half-period map's Jacobian, the next
/// one's start on a nearby stroke.
#[derive(Clone, Copy, Debug)]
pub struct Warm {
    start: [f64; 2],
    jacobian: [[f64; 2]; 2],
}

/// The first harmonic of the steady cycle: (C_eq in N·s/m, K_eq in N/m), `cmd` the settled
/// command voltage. X > 0 m, ω > 0 rad/s.
pub(super) fn first_harmonic(p: &BoucWenParams, cmd: f64, x: f64, omega: f64) -> (f64, f64) {
    let trig = TRIG.get_or_init(|| {
        (0..=STEPS_PER_HALF)
            .map(|k| (PI * k as f64 / STEPS_PER_HALF as f64).sin_cos())
            .collect()
    });
    // u = X·sin θ: u̇ = Xω·cos θ, du/dθ = X·cos θ, du̇/dθ = −Xω·sin θ.
    let stroke = HalfStroke {
        samples: trig
            .iter()
            .map(|&(sin, cos)| [x * sin, x * omega * cos, x * cos, -x * omega * sin])
            .collect(),
    };
    let cycle = steady_cycle(p, cmd, &stroke, omega, 0.0, &std::cell::Cell::new(None));
    // Rectangle rule over the half cycle (the whole period's by antisymmetry).
    let (mut sin_sum, mut cos_sum) = (0.0, 0.0);
    for (f, &(sin, cos)) in cycle.force.iter().zip(trig) {
        sin_sum += f * sin;
        cos_sum += f * cos;
    }
    let scale = 2.0 / STEPS_PER_HALF as f64;
    (cos_sum * scale / (omega * x), sin_sum * scale / x)
}

/// The steady cycle of the element at command `cmd` on the half-wave antisymmetric stroke
/// `stroke` of frequency ω (rad/s), the stroke decaying at the rate σ (1/s; 0 for a steady
/// stroke). With σ > 0 the stroke is the periodic part p of u = e^{−σt}·p(ωt) (the damped
/// nonlinear mode, docs/model.md §11.4): the internal displacement y is linear in the
/// stroke and is carried scaled the same way, y = e^{−σt}·ŷ, so that dŷ/dt = ẏ + σ·ŷ with
/// ẏ the element's law; z, bounded, is not scaled. For a linear element (α = 0) this is the
/// exact damped motion. The cycle is the orbit (ŷ, z)(θ + π) = −(ŷ, z)(θ), by Newton's
/// method on the half-period map, from where `warm` says the last one on the same element
/// ended (a nearby stroke: one or two half cycles); `warm` is left where this one ends.
pub fn steady_cycle(
    p: &BoucWenParams,
    cmd: f64,
    stroke: &HalfStroke,
    omega: f64,
    sigma: f64,
    warm: &std::cell::Cell<Option<Warm>>,
) -> SteadyCycle {
    let law = Law::new(p, cmd, &stroke.samples, omega, sigma);
    let zmax = law.zmax;
    let n = stroke.samples.len() - 1;
    // Start: y at rest, z saturated in the direction the stroke moved in just before θ = 0
    // (the end of the other half, whose velocity is the negative of this half's end).
    let before = -stroke.samples[n - 1][1];
    let previous = warm.get();
    let mut s0 = previous.map_or([0.0, if before < 0.0 { -zmax } else { zmax }], |w| w.start);
    let peak = stroke.samples.iter().fold(0.0f64, |m, v| m.max(v[0].abs()));
    let scale = [peak.max(zmax), zmax];
    let mut half = law.half(s0);
    // The half-period map is close to affine (the slow mode is y's linear relaxation, z
    // forgets its start within the saturation stroke): Newton with a forward-difference
    // Jacobian once, then Broyden's updates, converges in two or three half cycles.
    let mut jac: Option<[[f64; 2]; 2]> = previous.map(|w| w.jacobian);
    for _ in 0..MAX_NEWTON {
        let r = [half.end[0] + s0[0], half.end[1] + s0[1]];
        if r[0].abs() <= TOL * scale[0] && r[1].abs() <= TOL * scale[1] {
            break;
        }
        let j = *jac.get_or_insert_with(|| {
            let mut j = [[0.0; 2]; 2];
            for k in 0..2 {
                let d = 1e-6 * scale[k];
                let mut a = s0;
                a[k] += d;
                let e = law.half(a).end;
                j[0][k] = (e[0] + a[0] - r[0]) / d;
                j[1][k] = (e[1] + a[1] - r[1]) / d;
            }
            j
        });
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if det == 0.0 || !det.is_finite() {
            break;
        }
        let step = [
            -(j[1][1] * r[0] - j[0][1] * r[1]) / det,
            -(j[0][0] * r[1] - j[1][0] * r[0]) / det,
        ];
        s0 = [s0[0] + step[0], (s0[1] + step[1]).clamp(-zmax, zmax)];
        let next = law.half(s0);
        // Broyden: J += (Δr − J·Δs) Δsᵀ / |Δs|², Δs in the scaled coordinates' norm.
        let r1 = [next.end[0] + s0[0], next.end[1] + s0[1]];
        let ds = step;
        let dr = [r1[0] - r[0], r1[1] - r[1]];
        let norm = (ds[0] / scale[0]).powi(2) + (ds[1] / scale[1]).powi(2);
        if norm > 0.0 {
            let jd = [
                j[0][0] * ds[0] + j[0][1] * ds[1],
                j[1][0] * ds[0] + j[1][1] * ds[1],
            ];
            let mut jn = j;
            for a in 0..2 {
                for b in 0..2 {
                    jn[a][b] += (dr[a] - jd[a]) * ds[b] / scale[b].powi(2) / norm;
                }
            }
            jac = Some(jn);
        }
        half = next;
    }
    if let Some(jacobian) = jac {
        warm.set(Some(Warm {
            start: s0,
            jacobian,
        }));
    }
    SteadyCycle {
        force: half.force,
        start: s0,
        saturation: half.peak_z / zmax,
    }
}

/// Half a cycle from θ = 0: (ŷ, z) at θ = π, the force at the steps' starts and max |z|.
struct Half {
    end: [f64; 2],
    force: Vec<f64>,
    peak_z: f64,
}

/// The force law at one command on one sampled stroke.
struct Law<'a> {
    alpha: f64,
    c0: f64,
    c1: f64,
    k0: f64,
    k1: f64,
    gamma: f64,
    beta: f64,
    a: f64,
    n: f64,
    omega: f64,
    sigma: f64,
    /// z's bound (A/(γ+β))^{1/n}.
    zmax: f64,
    /// 1/(c0 + c1).
    inv_d: f64,
    /// The stroke's samples ([`HalfStroke`]).
    stroke: &'a [[f64; 4]],
}

impl<'a> Law<'a> {
    fn new(p: &BoucWenParams, cmd: f64, stroke: &'a [[f64; 4]], omega: f64, sigma: f64) -> Self {
        let at = p.coefficients.at(cmd);
        Self {
            alpha: at.alpha,
            c0: at.c0,
            c1: at.c1,
            k0: p.k0,
            k1: p.k1,
            gamma: p.gamma,
            beta: p.beta,
            a: p.a,
            n: p.n,
            omega,
            sigma,
            zmax: super::bouc_wen_zmax(p),
            inv_d: 1.0 / (at.c0 + at.c1),
            stroke,
        }
    }

    /// |z|^{n−1}.
    fn zn1(&self, z: f64) -> f64 {
        if self.n == 2.0 {
            z.abs()
        } else {
            z.abs().powf(self.n - 1.0)
        }
    }

    /// ẏ at the k-th sample.
    fn dy(&self, k: usize, y: f64, z: f64) -> f64 {
        let [u, du, _, _] = self.stroke[k];
        (self.alpha * z + self.c0 * du + self.k0 * (u - y)) * self.inv_d
    }

    /// (ẏ, the rates of (ŷ, z), the relative velocity, G) at the k-th sample: ż = rel·G with
    /// G = A − γ·sgn(rel)·z|z|^{n−1} − β|z|^n, dŷ/dt = ẏ + σŷ.
    fn rates(&self, k: usize, y: f64, z: f64) -> (f64, [f64; 2], f64, f64) {
        let dy = self.dy(k, y, z);
        let rel = self.stroke[k][1] - dy;
        let zn1 = self.zn1(z);
        let s = super::sign(rel);
        let g = self.a - (self.gamma * s * z + self.beta * z.abs()) * zn1;
        (dy, [dy + self.sigma * y, rel * g], rel, g)
    }

    /// [`Self::rates`] and the Jacobian of the rates in (ŷ, z, θ).
    fn rates_and_jacobian(&self, k: usize, y: f64, z: f64) -> ([f64; 2], [[f64; 3]; 2]) {
        let (_, f, rel, g) = self.rates(k, y, z);
        let [_, _, du_dth, ddu_dth] = self.stroke[k];
        let s = super::sign(rel);
        let dg_dz = -self.n * self.zn1(z) * (self.gamma * s + self.beta * z.signum());
        let dy_dth = (self.c0 * ddu_dth + self.k0 * du_dth) * self.inv_d;
        let drel_dth = ddu_dth - dy_dth;
        let (k0d, ad) = (self.k0 * self.inv_d, self.alpha * self.inv_d);
        let jac = [
            [self.sigma - k0d, ad, dy_dth],
            [k0d * g, -ad * g + rel * dg_dz, drel_dth * g],
        ];
        (f, jac)
    }

    /// One ROS2 step of (ŷ, z) over time h from the k-th sample to the next.
    fn step(&self, k: usize, s: [f64; 2], h: f64) -> [f64; 2] {
        let (f1, j) = self.rates_and_jacobian(k, s[0], s[1]);
        // W = I − γhJ on the (y, z) block; θ's own rate is ω, so θ's column enters the
        // right-hand sides as γh·J_θ·k_θ with k_θ = ω (stage 1) and −ω (stage 2).
        let gh = GAMMA * h;
        let w = [
            [1.0 - gh * j[0][0], -gh * j[0][1]],
            [-gh * j[1][0], 1.0 - gh * j[1][1]],
        ];
        let det = w[0][0] * w[1][1] - w[0][1] * w[1][0];
        let solve = |r: [f64; 2]| {
            [
                (w[1][1] * r[0] - w[0][1] * r[1]) / det,
                (w[0][0] * r[1] - w[1][0] * r[0]) / det,
            ]
        };
        let om = self.omega;
        let k1 = solve([f1[0] + gh * j[0][2] * om, f1[1] + gh * j[1][2] * om]);
        // |z| ≤ z_max holds for the exact flow; a large step's stage may overshoot it where
        // the saturation is stiffest, so both the stage and the result are held to it.
        let z1 = (s[1] + h * k1[1]).clamp(-self.zmax, self.zmax);
        let (_, f2, _, _) = self.rates(k + 1, s[0] + h * k1[0], z1);
        let k2 = solve([
            f2[0] - 2.0 * k1[0] - gh * j[0][2] * om,
            f2[1] - 2.0 * k1[1] - gh * j[1][2] * om,
        ]);
        [
            s[0] + h * (1.5 * k1[0] + 0.5 * k2[0]),
            (s[1] + h * (1.5 * k1[1] + 0.5 * k2[1])).clamp(-self.zmax, self.zmax),
        ]
    }

    /// Integrates half a cycle from θ = 0 at `s0`.
    fn half(&self, s0: [f64; 2]) -> Half {
        let steps = self.stroke.len() - 1;
        let h = PI / self.omega / steps as f64;
        let mut s = s0;
        let mut force = Vec::with_capacity(steps);
        let mut peak_z = 0.0f64;
        for k in 0..steps {
            force.push(self.c1 * self.dy(k, s[0], s[1]) + self.k1 * self.stroke[k][0]);
            peak_z = peak_z.max(s[1].abs());
            s = self.step(k, s, h);
        }
        Half {
            end: s,
            force,
            peak_z,
        }
    }
}

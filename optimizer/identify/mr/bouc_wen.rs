//! Spencer's Bouc–Wen model fitted to the force histories of every record together
//! (docs/model.md §14).
//!
//! The unknowns: per current α, c0, c1; shared by every current k0, k1 and the hysteresis's
//! shape (z's bound z_max, β/(γ + β), n); per record an offset F0 (k1·x0 and the rig's
//! preload), eliminated in closed form as the mean residual. z's scale is free in the model
//! ((α, A, γ, β) → (α/s, sA, γs^{1−n}, βs^{1−n}) gives the same force), so A = 1: z is then a
//! length, the pre-yield relative displacement, and z_max the yield stroke. The parameters
//! are fitted in logarithms (ρ = β/(γ + β) and n directly), within bounds, by
//! Levenberg–Marquardt ([`super::lm`]) from several starts; the residual of each record is
//! scaled by its RMS force and √samples, so that |r|² is the sum of the records' nrmse².
//!
//! Along a record the internal states (y, z) start at rest (y = x(0), z = 0) and are stepped
//! by ROS2 (the L-stable Rosenbrock method of [`crate::model::mr`]'s steady cycle) with the
//! stroke and its velocity linear between samples. The first cycle is left out of the
//! residual where a record has two or more (the model's start from rest is not the rig's).
//! Near a reversal z rises over a stroke of ~z_max, which a sample interval may exceed: the
//! interval is then cut into substeps; how many is decided at the start of each iteration
//! from the current parameters (the schedule), so that within one iteration the residual is
//! a smooth function of the parameters and its differences a derivative.

use super::lm::{self, Minimum, Residuals};
use crate::identify::loops::TestRecord;
use nalgebra::DMatrix;
use rayon::prelude::*;
use std::sync::Mutex;

/// The shared parameters' count (k0, k1, z_max, ρ, n) and the per-current ones' (α, c0, c1).
pub const SHARED: usize = 5;
/// Per current.
pub const PER_CURRENT: usize = 3;

/// Spencer's model at one current, A = 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Element {
    /// α, N/m.
    pub alpha: f64,
    /// c0, N·s/m.
    pub c0: f64,
    /// c1, N·s/m.
    pub c1: f64,
    /// k0, N/m.
    pub k0: f64,
    /// k1, N/m.
    pub k1: f64,
    /// γ, m⁻ⁿ.
    pub gamma: f64,
    /// β, m⁻ⁿ.
    pub beta: f64,
    /// n.
    pub n: f64,
}

impl Element {
    /// From the fit's coordinates: shared (ln k0, ln k1, ln z_max, ρ, n), per current
    /// (ln α, ln c0, ln c1).
    pub fn from_theta(shared: &[f64], own: &[f64]) -> Self {
        let (zmax, rho, n) = (shared[2].exp(), shared[3], shared[4]);
        let sum = zmax.powf(-n);
        Self {
            alpha: own[0].exp(),
            c0: own[1].exp(),
            c1: own[2].exp(),
            k0: shared[0].exp(),
            k1: shared[1].exp(),
            gamma: (1.0 - rho) * sum,
            beta: rho * sum,
            n,
        }
    }

    /// z's bound (1/(γ + β))^{1/n}, m.
    pub fn zmax(&self) -> f64 {
        (1.0 / (self.gamma + self.beta)).powf(1.0 / self.n)
    }
}

/// The most substeps of one sample interval.
const MAX_SUBSTEPS: usize = 256;
/// A substep moves z by at most this fraction of z_max where it is not saturated.
const Z_STEP: f64 = 0.05;

/// The rates (ẏ, ż) and their Jacobian in (y, z), and the rates' partial derivatives in x
/// and v.
struct Rates {
    f: [f64; 2],
    j: [[f64; 2]; 2],
    dx: [f64; 2],
    dv: [f64; 2],
}

/// An element's constants for stepping: z's bound and the coefficients over c0 + c1.
#[derive(Clone, Copy)]
struct Stepper {
    e: Element,
    zmax: f64,
    k0d: f64,
    ad: f64,
    c0d: f64,
}

impl Stepper {
    fn new(e: &Element) -> Self {
        let inv_d = 1.0 / (e.c0 + e.c1);
        Self {
            e: *e,
            zmax: e.zmax(),
            k0d: e.k0 * inv_d,
            ad: e.alpha * inv_d,
            c0d: e.c0 * inv_d,
        }
    }

    fn zn1(&self, z: f64) -> f64 {
        if self.e.n == 2.0 {
            z.abs()
        } else {
            z.abs().powf(self.e.n - 1.0)
        }
    }

    fn dy(&self, x: f64, v: f64, y: f64, z: f64) -> f64 {
        self.ad * z + self.c0d * v + self.k0d * (x - y)
    }

    /// ż = rel·G, G = 1 − (γ·sgn(rel)·z + β|z|)|z|^{n−1}.
    fn rates(&self, x: f64, v: f64, y: f64, z: f64) -> Rates {
        let dy = self.dy(x, v, y, z);
        let rel = v - dy;
        let zn1 = self.zn1(z);
        let s = rel.signum();
        let (gamma, beta) = (self.e.gamma, self.e.beta);
        let g = 1.0 - (gamma * s * z + beta * z.abs()) * zn1;
        let dg_dz = -self.e.n * zn1 * (gamma * s + beta * z.signum());
        let (k0d, ad, c0d) = (self.k0d, self.ad, self.c0d);
        Rates {
            f: [dy, rel * g],
            j: [[-k0d, ad], [k0d * g, -ad * g + rel * dg_dz]],
            dx: [k0d, -k0d * g],
            dv: [c0d, (1.0 - c0d) * g],
        }
    }

    /// One ROS2 step of (y, z) over h, x and v moving at rates `xr`, `vr` from (x, v).
    fn step(&self, s: [f64; 2], x: f64, v: f64, xr: f64, vr: f64, h: f64) -> [f64; 2] {
        const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;
        let zmax = self.zmax;
        let r1 = self.rates(x, v, s[0], s[1]);
        let gh = GAMMA * h;
        let ft = [r1.dx[0] * xr + r1.dv[0] * vr, r1.dx[1] * xr + r1.dv[1] * vr];
        let w = [
            [1.0 - gh * r1.j[0][0], -gh * r1.j[0][1]],
            [-gh * r1.j[1][0], 1.0 - gh * r1.j[1][1]],
        ];
        let inv_det = 1.0 / (w[0][0] * w[1][1] - w[0][1] * w[1][0]);
        let solve = |r: [f64; 2]| {
            [
                (w[1][1] * r[0] - w[0][1] * r[1]) * inv_det,
                (w[0][0] * r[1] - w[1][0] * r[0]) * inv_det,
            ]
        };
        let k1 = solve([r1.f[0] + gh * ft[0], r1.f[1] + gh * ft[1]]);
        let z1 = (s[1] + h * k1[1]).clamp(-zmax, zmax);
        let r2 = self.rates(x + h * xr, v + h * vr, s[0] + h * k1[0], z1);
        let k2 = solve([
            r2.f[0] - 2.0 * k1[0] - gh * ft[0],
            r2.f[1] - 2.0 * k1[1] - gh * ft[1],
        ]);
        [
            s[0] + h * (1.5 * k1[0] + 0.5 * k2[0]),
            (s[1] + h * (1.5 * k1[1] + 0.5 * k2[1])).clamp(-zmax, zmax),
        ]
    }
}

impl Element {
    /// The force along a record from rest (no offset), with the substeps of `schedule`
    /// (one count per interval) or, without one, a schedule made along the way and returned.
    pub fn force(&self, r: &TestRecord, schedule: Option<&[u16]>) -> (Vec<f64>, Vec<u16>) {
        let (t, x, v) = (&r.time_s, &r.displacement_m, &r.velocity_m_s);
        let n = t.len();
        let st = Stepper::new(self);
        let zmax = st.zmax;
        let mut s = [x[0], 0.0];
        let mut out = Vec::with_capacity(n);
        let mut made = Vec::with_capacity(if schedule.is_some() { 0 } else { n });
        for k in 0..n {
            let dy = st.dy(x[k], v[k], s[0], s[1]);
            out.push(self.c1 * dy + self.k1 * x[k]);
            if k + 1 == n {
                break;
            }
            let dt = t[k + 1] - t[k];
            let (xr, vr) = ((x[k + 1] - x[k]) / dt, (v[k + 1] - v[k]) / dt);
            let m = match schedule {
                Some(sched) => sched[k] as usize,
                None => {
                    // |Δz| over the interval: |ż| = |rel|·G at both ends (the end's rel
                    // with the state held), G bounded by 2 where z unloads (rel·z < 0: it
                    // crosses its range fast) and taken as it is where z loads towards its
                    // bound or rel is small (the L-stable step holds those).
                    let bound = |xk: f64, vk: f64| {
                        let rel = vk - st.dy(xk, vk, s[0], s[1]);
                        let g = if rel * s[1] < 0.0 || s[1] == 0.0 {
                            2.0
                        } else {
                            (st.rates(xk, vk, s[0], s[1]).f[1] / rel).abs().min(2.0)
                        };
                        rel.abs() * g
                    };
                    let rate = bound(x[k], v[k]).max(bound(x[k + 1], v[k + 1]));
                    let m = ((rate * dt / (Z_STEP * zmax)).ceil() as usize).clamp(1, MAX_SUBSTEPS);
                    made.push(m as u16);
                    m
                }
            };
            let h = dt / m as f64;
            for i in 0..m {
                let tau = i as f64 * h;
                s = st.step(s, x[k] + xr * tau, v[k] + vr * tau, xr, vr, h);
            }
        }
        if schedule.is_none() {
            // A reversal may start inside the interval after one that was coarse: widen.
            let base = made.clone();
            for k in 0..base.len() {
                let around = base[k.saturating_sub(1)..(k + 2).min(base.len())]
                    .iter()
                    .max()
                    .copied()
                    .unwrap_or(1);
                made[k] = around;
            }
        }
        (out, made)
    }
}

/// The samples a record's residual is taken over: its whole cycles after the first where
/// it has two or more.
pub fn fitted_span(r: &TestRecord) -> std::ops::Range<usize> {
    let span = r.whole_cycles.clone();
    if r.cycles >= 2 {
        let per = (span.end - span.start) / r.cycles;
        span.start + per..span.end
    } else {
        span
    }
}

/// The fit problem over records grouped by current (`group[i]` the current index of record i).
pub struct Problem<'a> {
    pub records: &'a [&'a TestRecord],
    pub group: Vec<usize>,
    pub currents: usize,
    /// Per record: RMS measured force over its fitted span, and that span.
    scale: Vec<(f64, std::ops::Range<usize>)>,
    /// The substep schedules of the current iteration, per record.
    schedules: Mutex<Vec<Vec<u16>>>,
}

impl<'a> Problem<'a> {
    pub fn new(records: &'a [&'a TestRecord], group: Vec<usize>, currents: usize) -> Self {
        let scale = records
            .iter()
            .map(|r| {
                let span = fitted_span(r);
                let f = &r.force_n[span.clone()];
                let mean = f.iter().sum::<f64>() / f.len() as f64;
                let rms = (f.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / f.len() as f64)
                    .sqrt()
                    .max(1e-12);
                (rms, span)
            })
            .collect();
        Self {
            records,
            group,
            currents,
            scale,
            schedules: Mutex::new(vec![Vec::new(); records.len()]),
        }
    }

    /// The element of record i's current at θ.
    pub fn element(&self, theta: &[f64], i: usize) -> Element {
        let g = self.group[i];
        Element::from_theta(
            &theta[..SHARED],
            &theta[SHARED + PER_CURRENT * g..SHARED + PER_CURRENT * (g + 1)],
        )
    }

    /// Record i's scaled residual over its fitted span (the offset eliminated) and the
    /// offset, with its schedule (made anew when `fresh`).
    fn record_residual(&self, theta: &[f64], i: usize, fresh: bool) -> Option<(Vec<f64>, f64)> {
        let e = self.element(theta, i);
        let r = self.records[i];
        let (force, made) = if fresh {
            e.force(r, None)
        } else {
            let sched = self.schedules.lock().expect("no panic holds it")[i].clone();
            if sched.is_empty() {
                e.force(r, None)
            } else {
                (e.force(r, Some(&sched)).0, sched)
            }
        };
        if fresh {
            self.schedules.lock().expect("no panic holds it")[i] = made;
        }
        let (rms, span) = &self.scale[i];
        let diff: Vec<f64> = span.clone().map(|k| force[k] - r.force_n[k]).collect();
        let offset = -diff.iter().sum::<f64>() / diff.len() as f64;
        let w = 1.0 / (rms * (diff.len() as f64).sqrt());
        let res: Vec<f64> = diff.iter().map(|d| (d + offset) * w).collect();
        res.iter().all(|v| v.is_finite()).then_some((res, offset))
    }

    /// Every record's residuals, concatenated, and the offsets.
    pub fn evaluate(&self, theta: &[f64], fresh: bool) -> Option<(Vec<f64>, Vec<f64>)> {
        let parts: Vec<Option<(Vec<f64>, f64)>> = (0..self.records.len())
            .into_par_iter()
            .map(|i| self.record_residual(theta, i, fresh))
            .collect();
        let mut all = Vec::new();
        let mut offsets = Vec::new();
        for p in parts {
            let (r, o) = p?;
            all.extend(r);
            offsets.push(o);
        }
        Some((all, offsets))
    }

    /// The parameters: SHARED + PER_CURRENT·currents.
    pub fn dimension(&self) -> usize {
        SHARED + PER_CURRENT * self.currents
    }

    fn row_starts(&self) -> Vec<usize> {
        let mut starts = Vec::with_capacity(self.records.len() + 1);
        let mut at = 0;
        for (_, span) in &self.scale {
            starts.push(at);
            at += span.len();
        }
        starts.push(at);
        starts
    }
}

/// Forward-difference steps in the fit's coordinates.
/// 10⁻³ in logarithms: the substep schedule and the clamp of z at its bound make the residual
/// smooth only above ~10⁻⁶ relative changes; steps of 10⁻⁵ and less gave Jacobians that
/// stalled the descent at 4 % nrmse on Spencer's own loops, 10⁻³ reaches the truth.
const DIFF_STEP: f64 = 1e-3;

impl Residuals for Problem<'_> {
    fn residuals(&self, theta: &[f64]) -> Option<Vec<f64>> {
        self.evaluate(theta, false).map(|(r, _)| r)
    }

    fn refresh(&self, theta: &[f64]) -> Option<Vec<f64>> {
        self.evaluate(theta, true).map(|(r, _)| r)
    }

    fn jacobian(&self, theta: &[f64], base: &[f64]) -> Option<DMatrix<f64>> {
        let starts = self.row_starts();
        let p = self.dimension();
        // (parameter, record) pairs a parameter moves: shared ones every record, a current's
        // own ones its records.
        let pairs: Vec<(usize, usize)> = (0..p)
            .flat_map(|k| {
                (0..self.records.len())
                    .filter(move |&i| k < SHARED || (k - SHARED) / PER_CURRENT == self.group[i])
                    .map(move |i| (k, i))
            })
            .collect();
        let columns: Vec<Option<(usize, usize, Vec<f64>)>> = pairs
            .par_iter()
            .map(|&(k, i)| {
                let mut t = theta.to_vec();
                t[k] += DIFF_STEP;
                let (r, _) = self.record_residual(&t, i, false)?;
                Some((k, i, r))
            })
            .collect();
        let mut j = DMatrix::zeros(base.len(), p);
        for c in columns {
            let (k, i, r) = c?;
            for (row, v) in r.iter().enumerate() {
                let at = starts[i] + row;
                j[(at, k)] = (v - base[at]) / DIFF_STEP;
            }
        }
        Some(j)
    }
}

/// The bounds of the fit's coordinates around a start's scales: (lo, hi).
pub fn bounds(problem: &Problem, start: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let p = problem.dimension();
    let mut lo = vec![0.0; p];
    let mut hi = vec![0.0; p];
    for k in 0..p {
        let (l, h) = match k {
            3 => (-1.0, 0.5),
            4 => (1.0, 4.0),
            _ => (start[k] - 12.0, start[k] + 12.0),
        };
        lo[k] = l;
        hi[k] = h;
    }
    (lo, hi)
}

/// Σ nrmse² per record below which a descent stops: RMS nrmse 10⁻³, about the accuracy of
/// the stepping itself (10⁻⁴–10⁻³ against RK4 at the stiff step).
const FLOOR_PER_RECORD: f64 = 1e-6;
/// Iterations of each start's short descent, and of the last.
const START_ITERATIONS: usize = 15;
const LAST_ITERATIONS: usize = 150;

/// Fits from each of `starts` with n held at 2 (Spencer's exponent; a short descent each),
/// continues the best to convergence (restarting a current that fits far worse than the
/// others from its neighbours, [`from_neighbours`]), then frees n and keeps the better.
/// `yield_forces`: each current's Bingham F_y on the same loops.
pub fn fit(problem: &Problem, starts: &[Vec<f64>], yield_forces: &[f64]) -> Option<Minimum> {
    let (lo, hi) = bounds(problem, &starts[0]);
    let (mut lo2, mut hi2) = (lo.clone(), hi.clone());
    lo2[4] = 2.0;
    hi2[4] = 2.0;
    let floor = FLOOR_PER_RECORD * problem.records.len() as f64;
    let short = lm::Stop {
        iterations: START_ITERATIONS,
        cost_floor: floor,
    };
    let long = lm::Stop {
        iterations: LAST_ITERATIONS,
        cost_floor: floor,
    };
    let mut best: Option<Minimum> = None;
    for s in starts {
        if let Some(m) = lm::minimise(problem, s, &lo2, &hi2, short)
            && best.as_ref().is_none_or(|b| m.cost < b.cost)
        {
            best = Some(m);
        }
    }
    let mut held = lm::minimise(problem, &best?.theta, &lo2, &hi2, long)?;
    if held.cost > floor {
        held = from_neighbours(problem, held, yield_forces, &lo2, &hi2, long);
    }
    if held.cost <= floor {
        return Some(held);
    }
    let free = lm::minimise(problem, &held.theta, &lo, &hi, long)?;
    Some(if free.cost < held.cost { free } else { held })
}

/// Σ nrmse² per record of each current at a minimum.
fn cost_by_current(problem: &Problem, m: &Minimum) -> Vec<f64> {
    let starts = problem.row_starts();
    let mut cost = vec![0.0; problem.currents];
    let mut count = vec![0usize; problem.currents];
    for i in 0..problem.records.len() {
        let g = problem.group[i];
        cost[g] += m.residuals[starts[i]..starts[i + 1]]
            .iter()
            .map(|v| v * v)
            .sum::<f64>();
        count[g] += 1;
    }
    cost.iter()
        .zip(&count)
        .map(|(c, &n)| c / n.max(1) as f64)
        .collect()
}

/// A current whose records fit far worse than the others' may sit in another basin of its
/// own (α, c0, c1) (at a high current, friction read as viscosity): its block is restarted
/// from a neighbouring current's, α scaled by the two currents' Bingham yield forces, and
/// the descent kept where it lowers the cost.
fn from_neighbours(
    problem: &Problem,
    mut best: Minimum,
    yield_forces: &[f64],
    lo: &[f64],
    hi: &[f64],
    stop: lm::Stop,
) -> Minimum {
    for _ in 0..2 {
        let cost = cost_by_current(problem, &best);
        let mut sorted = cost.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        let mut changed = false;
        for g in 0..problem.currents {
            if cost[g] <= 2.0 * median {
                continue;
            }
            for nb in [g.wrapping_sub(1), g + 1] {
                if nb >= problem.currents || cost[nb] > 2.0 * median {
                    continue;
                }
                let mut theta = best.theta.clone();
                let (to, from) = (SHARED + PER_CURRENT * g, SHARED + PER_CURRENT * nb);
                theta[to..to + PER_CURRENT].copy_from_slice(&best.theta[from..from + PER_CURRENT]);
                theta[to] += (yield_forces[g] / yield_forces[nb]).ln();
                if let Some(m) = lm::minimise(problem, &theta, lo, hi, stop)
                    && m.cost < best.cost
                {
                    best = m;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    best
}

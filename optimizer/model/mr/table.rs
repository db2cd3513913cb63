//! An element's first harmonic tabulated over stroke amplitude and frequency, for studies
//! that evaluate it thousands of times (the amplitude study's fixed points): a Bouc–Wen
//! C_eq is a cycle integration ([`super::cycle`], ~0.15 ms), the study needs ~10⁵ of them.
//!
//! Nodes are uniform in ln X (`PER_DECADE` a decade) and ln ω (`OMEGA_STEP`); between them
//! ln C_eq and K_eq are interpolated by tensor-product cubic Lagrange polynomials on the 4 × 4
//! nearest nodes. Outside the table the element is evaluated directly. Its accuracy against
//! direct evaluation is tested below (worst 3·10⁻⁴ in C_eq over 300 random points).

use super::{Equivalent, FirstHarmonic, MrElement};
use rayon::prelude::*;

/// Starting nodes per decade of stroke amplitude (refined where the interpolation needs it).
const PER_DECADE: f64 = 5.0;
/// Node spacing in ln ω.
const OMEGA_STEP: f64 = 0.05;
/// The refinement's target: the two one-sided cubic stencils of an interval agree at its
/// midpoint to this in ln C_eq and in K_eq/(ω·C_eq).
const REFINE_TOL: f64 = 1e-4;
/// Most halvings of a starting interval.
const REFINE_LEVELS: usize = 5;
/// Most nodes a table holds (the ω axis is kept, the X axis clipped from the top).
const MAX_NODES: usize = 20_000;

/// Nodes in ln of a quantity, increasing.
#[derive(Clone, Debug)]
struct Axis(Vec<f64>);

impl Axis {
    /// Uniform nodes covering [ln lo, ln hi] with one spare node each side, at least 4.
    fn uniform(lo: f64, hi: f64, step: f64) -> Self {
        let (a, b) = (lo.ln() - step, hi.ln() + step);
        let n = (((b - a) / step).ceil() as usize + 1).max(4);
        Self((0..n).map(|i| a + step * i as f64).collect())
    }
    fn len(&self) -> usize {
        self.0.len()
    }
    fn value(&self, i: usize) -> f64 {
        self.0[i].exp()
    }
    /// The first of the 4 nodes around ln v and their Lagrange weights, or None outside.
    fn stencil(&self, v: f64) -> Option<(usize, [f64; 4])> {
        let t = v.ln();
        let n = self.len();
        if !(t >= self.0[0] && t <= self.0[n - 1]) {
            return None;
        }
        let above = self.0.partition_point(|&a| a <= t).clamp(1, n - 1);
        let first = (above - 1).clamp(1, n - 3) - 1;
        Some((first, lagrange(&self.0[first..first + 4], t)))
    }
}

/// Cubic Lagrange weights of nodes `a` (4) at t.
fn lagrange(a: &[f64], t: f64) -> [f64; 4] {
    let mut w = [1.0; 4];
    for (i, wi) in w.iter_mut().enumerate() {
        for j in 0..4 {
            if j != i {
                *wi *= (t - a[j]) / (a[i] - a[j]);
            }
        }
    }
    w
}

/// (ln C_eq, K_eq/ω) of a node: the pair the refinement compares.
fn pair(e: &Equivalent, omega: f64) -> (f64, f64) {
    (
        e.coef_n_s_per_m.max(1e-300).ln(),
        e.stiffness_n_per_m / omega,
    )
}

/// Refines the X axis where the two one-sided cubic stencils of an interval disagree at
/// its midpoint, on the ω columns `omegas`; returns the axis and those columns' nodes.
fn refine_x(
    element: &MrElement,
    mut x: Vec<f64>,
    omegas: &[f64],
) -> (Vec<f64>, Vec<Vec<Equivalent>>) {
    let eval = |xs: &[f64], w: f64| -> Vec<Equivalent> {
        xs.par_iter()
            .map(|&lx| element.equivalent(lx.exp(), w))
            .collect()
    };
    let mut cols: Vec<Vec<Equivalent>> = omegas.iter().map(|&w| eval(&x, w)).collect();
    for _ in 0..REFINE_LEVELS {
        let n = x.len();
        let wants: Vec<usize> = (1..n.saturating_sub(2))
            .filter(|&i| {
                let mid = 0.5 * (x[i] + x[i + 1]);
                omegas.iter().zip(&cols).any(|(&w, col)| {
                    let guess = |first: usize| {
                        let l = lagrange(&x[first..first + 4], mid);
                        (0..4).fold((0.0, 0.0), |acc, k| {
                            let (c, kk) = pair(&col[first + k], w);
                            (acc.0 + l[k] * c, acc.1 + l[k] * kk)
                        })
                    };
                    let (left, right) = (guess(i - 1), guess((i).min(n - 4)));
                    let c = col[i].coef_n_s_per_m.max(col[i + 1].coef_n_s_per_m);
                    (left.0 - right.0).abs() > REFINE_TOL
                        || (left.1 - right.1).abs() > REFINE_TOL * c
                })
            })
            .collect();
        if wants.is_empty() || x.len() * omegas.len() > MAX_NODES {
            break;
        }
        let mids: Vec<f64> = wants.iter().map(|&i| 0.5 * (x[i] + x[i + 1])).collect();
        let new_cols: Vec<Vec<Equivalent>> = omegas.iter().map(|&w| eval(&mids, w)).collect();
        let mut merged: Vec<(f64, Vec<Equivalent>)> = x
            .iter()
            .enumerate()
            .map(|(i, &lx)| (lx, cols.iter().map(|c| c[i]).collect()))
            .chain(
                mids.iter()
                    .enumerate()
                    .map(|(i, &lx)| (lx, new_cols.iter().map(|c| c[i]).collect())),
            )
            .collect();
        merged.sort_by(|a, b| a.0.total_cmp(&b.0));
        x = merged.iter().map(|m| m.0).collect();
        cols = (0..omegas.len())
            .map(|k| merged.iter().map(|m| m.1[k]).collect())
            .collect();
    }
    (x, cols)
}

/// The table of one element.
pub struct Tabulated {
    element: MrElement,
    x: Axis,
    omega: Axis,
    /// ln C_eq at (i_x, i_ω), row-major in X.
    ln_c: Vec<f64>,
    /// K_eq at the same nodes.
    k: Vec<f64>,
}

impl Tabulated {
    /// The table over strokes `x_range` (m) and frequencies `omega_range` (rad/s), both
    /// positive and increasing; nodes evaluated in parallel.
    pub fn new(element: MrElement, x_range: (f64, f64), omega_range: (f64, f64)) -> Self {
        let omega = Axis::uniform(omega_range.0, omega_range.1, OMEGA_STEP);
        let nw = omega.len();
        let start = Axis::uniform(x_range.0, x_range.1, std::f64::consts::LN_10 / PER_DECADE);
        // Refine X on the first, middle and last columns of ω.
        let refs = [0, nw / 2, nw - 1];
        let ref_omegas: Vec<f64> = refs.iter().map(|&i| omega.value(i)).collect();
        let (mut xs, ref_cols) = refine_x(&element, start.0, &ref_omegas);
        xs.truncate((MAX_NODES / nw).max(4));
        let x = Axis(xs);
        let nodes: Vec<Equivalent> = (0..x.len() * nw)
            .into_par_iter()
            .map(|i| {
                let (ix, iw) = (i / nw, i % nw);
                match refs.iter().position(|&r| r == iw) {
                    Some(k) => ref_cols[k][ix],
                    None => element.equivalent(x.value(ix), omega.value(iw)),
                }
            })
            .collect();
        Self {
            element,
            x,
            omega,
            ln_c: nodes
                .iter()
                .map(|e| e.coef_n_s_per_m.max(1e-300).ln())
                .collect(),
            k: nodes.iter().map(|e| e.stiffness_n_per_m).collect(),
        }
    }

    /// Nodes in the table.
    pub fn nodes(&self) -> usize {
        self.ln_c.len()
    }
}

impl FirstHarmonic for Tabulated {
    fn equivalent(&self, amplitude_m: f64, omega: f64) -> Equivalent {
        let (Some((ix, wx)), Some((iw, ww))) =
            (self.x.stencil(amplitude_m), self.omega.stencil(omega))
        else {
            return self.element.equivalent(amplitude_m, omega);
        };
        let nw = self.omega.len();
        let (mut ln_c, mut k) = (0.0, 0.0);
        for (a, wa) in wx.iter().enumerate() {
            for (b, wb) in ww.iter().enumerate() {
                let at = (ix + a) * nw + iw + b;
                ln_c += wa * wb * self.ln_c[at];
                k += wa * wb * self.k[at];
            }
        }
        Equivalent {
            coef_n_s_per_m: ln_c.exp(),
            stiffness_n_per_m: k,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mr::{MrModel, SPENCER_1997};

    #[test]
    fn the_table_interpolates_the_cycle_within_its_tolerance() {
        // Random points of a cable-sized Bouc–Wen element over strokes from the pre-yield
        // range to a metre and a band of frequencies, against direct cycle integrations.
        let e = MrModel::BoucWen {
            params: SPENCER_1997,
            force_scale: 20.0,
            volts_per_a: 1.0,
        }
        .at(1.0);
        let table = Tabulated::new(e, (1e-6, 1.0), (5.0, 12.0));
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut worst_c, mut worst_k): (f64, f64) = (0.0, 0.0);
        for _ in 0..300 {
            let x = 1e-6 * 1e6f64.powf(next());
            let omega = 5.0 + 7.0 * next();
            let (t, d) = (table.equivalent(x, omega), e.equivalent(x, omega));
            worst_c = worst_c.max((t.coef_n_s_per_m / d.coef_n_s_per_m - 1.0).abs());
            worst_k = worst_k.max(
                ((t.stiffness_n_per_m - d.stiffness_n_per_m) / (omega * d.coef_n_s_per_m)).abs(),
            );
        }
        eprintln!(
            "table: {} nodes, worst C {worst_c:.2e}, K {worst_k:.2e}",
            table.nodes()
        );
        assert!(worst_c < 1e-3 && worst_k < 1e-3, "{worst_c} {worst_k}");
        // Outside the table: the element itself.
        assert_eq!(table.equivalent(3.0, 7.0), e.equivalent(3.0, 7.0));
    }
}

//! Bounded Levenberg–Marquardt for the MR fits: minimise ½|r(θ)|² over a box, the Jacobian
//! supplied by the caller (the Bouc–Wen fit's by differences, record by record).

use nalgebra::{DMatrix, DVector};

/// The problem: residuals and their Jacobian at θ (None where the model cannot be
/// evaluated, a trial the step then shrinks from).
pub trait Residuals: Sync {
    /// r(θ).
    fn residuals(&self, theta: &[f64]) -> Option<Vec<f64>>;
    /// ∂r/∂θ at θ, r = `at` given.
    fn jacobian(&self, theta: &[f64], at: &[f64]) -> Option<DMatrix<f64>>;
    /// r(θ) at the start of an iteration, where a problem may remake what its residuals
    /// depend on besides θ (the Bouc–Wen fit's substep schedule); by default r(θ).
    fn refresh(&self, theta: &[f64]) -> Option<Vec<f64>> {
        self.residuals(theta)
    }
}

/// Where the iteration ended.
#[derive(Clone, Debug)]
pub struct Minimum {
    /// θ at the minimum.
    pub theta: Vec<f64>,
    /// r there.
    pub residuals: Vec<f64>,
    /// J there.
    pub jacobian: DMatrix<f64>,
    /// |r|².
    pub cost: f64,
    /// Iterations taken.
    pub iterations: usize,
}

/// Converged when two accepted steps running lower |r|² by less than this each, relative
/// (near the noise floor a 1 % lower cost is 0.5 % of nrmse; the Bouc–Wen valleys otherwise
/// take hundreds of such steps).
const COST_TOL: f64 = 1e-2;

/// How far [`minimise`] goes.
#[derive(Clone, Copy, Debug)]
pub struct Stop {
    /// Most iterations.
    pub iterations: usize,
    /// Done once |r|² is below this (the accuracy the residuals themselves have).
    pub cost_floor: f64,
}

/// Minimises from `theta0` within [lo, hi] (projected steps) until `stop`, or two accepted
/// steps running gain less than [`COST_TOL`] each, or no step gains. None where r(θ0)
/// cannot be evaluated.
pub fn minimise(
    p: &dyn Residuals,
    theta0: &[f64],
    lo: &[f64],
    hi: &[f64],
    stop: Stop,
) -> Option<Minimum> {
    let max_iter = stop.iterations;
    let clamp = |t: &mut [f64]| {
        for ((v, &l), &h) in t.iter_mut().zip(lo).zip(hi) {
            *v = v.clamp(l, h);
        }
    };
    let mut theta = theta0.to_vec();
    clamp(&mut theta);
    let mut r = p.refresh(&theta)?;
    let mut cost = norm2(&r);
    let mut j = p.jacobian(&theta, &r)?;
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut small = 0;
    while iterations < max_iter && cost > stop.cost_floor {
        if iterations > 0 {
            r = p.refresh(&theta)?;
            cost = norm2(&r);
            j = p.jacobian(&theta, &r)?;
        }
        iterations += 1;
        let jt = j.transpose();
        let jtj = &jt * &j;
        let g = &jt * DVector::from_column_slice(&r);
        let mut improved = false;
        for _ in 0..12 {
            let mut a = jtj.clone();
            for k in 0..a.nrows() {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
            }
            let Some(step) = a.cholesky().map(|c| c.solve(&(-&g))) else {
                lambda *= 10.0;
                continue;
            };
            let mut trial: Vec<f64> = theta.iter().zip(step.iter()).map(|(t, s)| t + s).collect();
            clamp(&mut trial);
            match p.residuals(&trial) {
                Some(rt) if norm2(&rt) < cost => {
                    let new_cost = norm2(&rt);
                    let gain = (cost - new_cost) / cost.max(f64::MIN_POSITIVE);
                    theta = trial;
                    r = rt;
                    cost = new_cost;
                    lambda = (lambda / 3.0).max(1e-9);
                    small = if gain > COST_TOL { 0 } else { small + 1 };
                    improved = small < 2;
                    break;
                }
                _ => lambda *= 8.0,
            }
        }
        if !improved {
            break;
        }
    }
    Some(Minimum {
        theta,
        residuals: r,
        jacobian: j,
        cost,
        iterations,
    })
}

fn norm2(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// The standard deviations of θ from J at the minimum, σ² = |r|²/(m − p) times (JᵀJ)⁻¹'s
/// diagonal; None for a parameter the residuals do not determine (JᵀJ singular there).
pub fn standard_errors(m: &Minimum) -> Vec<Option<f64>> {
    let (rows, cols) = m.jacobian.shape();
    let dof = rows.saturating_sub(cols).max(1) as f64;
    let sigma2 = m.cost / dof;
    let jtj = m.jacobian.transpose() * &m.jacobian;
    // Scaled to unit diagonal so that the test for singularity does not depend on units.
    let d: Vec<f64> = (0..cols).map(|k| jtj[(k, k)].sqrt()).collect();
    if d.iter().any(|&v| !(v > 0.0 && v.is_finite())) {
        return vec![None; cols];
    }
    let scaled = DMatrix::from_fn(cols, cols, |a, b| jtj[(a, b)] / (d[a] * d[b]));
    let svd = scaled.clone().svd(false, false);
    let smallest = svd.singular_values.min();
    let largest = svd.singular_values.max();
    let Some(inv) = (smallest > 1e-12 * largest)
        .then(|| scaled.try_inverse())
        .flatten()
    else {
        return vec![None; cols];
    };
    (0..cols)
        .map(|k| {
            let v = sigma2 * inv[(k, k)] / (d[k] * d[k]);
            (v.is_finite() && v >= 0.0).then(|| v.sqrt())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Exp {
        t: Vec<f64>,
        y: Vec<f64>,
    }
    impl Residuals for Exp {
        fn residuals(&self, th: &[f64]) -> Option<Vec<f64>> {
            Some(
                self.t
                    .iter()
                    .zip(&self.y)
                    .map(|(t, y)| th[0] * (-th[1] * t).exp() - y)
                    .collect(),
            )
        }
        fn jacobian(&self, th: &[f64], _: &[f64]) -> Option<DMatrix<f64>> {
            Some(DMatrix::from_fn(self.t.len(), 2, |i, k| {
                let e = (-th[1] * self.t[i]).exp();
                if k == 0 { e } else { -th[0] * self.t[i] * e }
            }))
        }
    }

    #[test]
    fn fits_an_exponential_within_its_box_and_its_errors_match_the_scatter() {
        let t: Vec<f64> = (0..200).map(|k| k as f64 * 0.02).collect();
        // Deterministic ±0.01 "noise".
        let y: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(k, t)| 3.0 * (-1.3 * t).exp() + 0.01 * ((k * 7919 % 200) as f64 / 100.0 - 1.0))
            .collect();
        let p = Exp { t, y };
        let stop = Stop {
            iterations: 100,
            cost_floor: 0.0,
        };
        let m = minimise(&p, &[1.0, 0.5], &[0.0, 0.0], &[10.0, 10.0], stop).unwrap();
        assert!((m.theta[0] - 3.0).abs() < 0.01 && (m.theta[1] - 1.3).abs() < 0.01);
        let se = standard_errors(&m);
        assert!(
            se.iter().all(|s| s.is_some_and(|s| s > 0.0 && s < 0.01)),
            "{se:?}"
        );
        // A box that excludes the optimum holds the parameter at its bound.
        let m = minimise(&p, &[1.0, 0.5], &[0.0, 0.0], &[2.0, 10.0], stop).unwrap();
        assert_eq!(m.theta[0], 2.0);
    }
}

//! Dormand–Prince 5(4): an explicit embedded Runge–Kutta pair with step-size control
//! (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4–5), written out so that the stepping,
//! the error norm and the stop at each output sample are in plain view.
//!
//! Stiff parts of the MR models (Bouc–Wen's z-equation at high velocity, the pre-yield
//! stiffness that stands for Bingham's sign switch) are met by the step-size control: a
//! step whose embedded error estimate exceeds the tolerance is rejected and retried shorter,
//! so the step settles near the explicit method's stability limit where the dynamics are
//! stiff and grows again where they are not. Steps end exactly on the output samples.

/// Tolerances and limits.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance per state (the same for all).
    pub atol: f64,
    /// Most steps (accepted and rejected) before giving up.
    pub max_steps: usize,
}

/// Why an integration stopped early.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// The step fell below the time's resolution.
    #[error(
        "the integrator's step fell to {0:.3e} s at t = {1:.6} s: the model is too stiff there"
    )]
    StepTooSmall(f64, f64),
    /// Too many steps.
    #[error("the integrator took {0} steps before t = {1:.6} s")]
    TooManySteps(usize, f64),
    /// The state is no longer finite.
    #[error("the state became non-finite at t = {0:.6} s")]
    NotFinite(f64),
}

/// Counters of one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
}

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients b − b̂.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Integrates y′ = f(t, y) from `t0` through each of `samples` (increasing, > t0), calling
/// `record(t, y)` at each; `f` writes the derivative into its last argument. `h0` is the
/// first step tried. `record` may change the state and what `f` computes (a sampled
/// controller's new command, a slip at a command change): the next step starts from the
/// state it leaves, with f evaluated afresh there.
pub fn integrate(
    mut f: impl FnMut(f64, &[f64], &mut [f64]),
    t0: f64,
    y0: &[f64],
    samples: &[f64],
    h0: f64,
    tol: Tolerance,
    mut record: impl FnMut(f64, &mut [f64]),
) -> Result<Stats, IntegrateError> {
    let n = y0.len();
    let mut y = y0.to_vec();
    let mut t = t0;
    let mut h = h0;
    let mut stats = Stats::default();
    let mut k: Vec<Vec<f64>> = (0..7).map(|_| vec![0.0; n]).collect();
    let mut tmp = vec![0.0; n];
    let mut y_new = vec![0.0; n];
    f(t, &y, &mut k[0]);
    for &target in samples {
        while t < target {
            if stats.accepted + stats.rejected >= tol.max_steps {
                return Err(IntegrateError::TooManySteps(tol.max_steps, t));
            }
            let last = h >= target - t;
            let step = if last { target - t } else { h };
            if step <= 1e-14 * t.abs().max(1.0) && !last {
                return Err(IntegrateError::StepTooSmall(step, t));
            }
            let stage = |tmp: &mut [f64], y: &[f64], k: &[Vec<f64>], a: &[f64]| {
                for i in 0..n {
                    let mut acc = 0.0;
                    for (j, aj) in a.iter().enumerate() {
                        acc += aj * k[j][i];
                    }
                    tmp[i] = y[i] + step * acc;
                }
            };
            stage(&mut tmp, &y, &k, &[A21]);
            f(t + C2 * step, &tmp, &mut k[1]);
            stage(&mut tmp, &y, &k, &[A31, A32]);
            f(t + C3 * step, &tmp, &mut k[2]);
            stage(&mut tmp, &y, &k, &[A41, A42, A43]);
            f(t + C4 * step, &tmp, &mut k[3]);
            stage(&mut tmp, &y, &k, &[A51, A52, A53, A54]);
            f(t + C5 * step, &tmp, &mut k[4]);
            stage(&mut tmp, &y, &k, &[A61, A62, A63, A64, A65]);
            f(t + step, &tmp, &mut k[5]);
            for i in 0..n {
                y_new[i] = y[i]
                    + step
                        * (B1 * k[0][i]
                            + B3 * k[2][i]
                            + B4 * k[3][i]
                            + B5 * k[4][i]
                            + B6 * k[5][i]);
            }
            f(t + step, &y_new, &mut k[6]);
            let mut err2 = 0.0;
            for i in 0..n {
                let e = step
                    * (E1 * k[0][i]
                        + E3 * k[2][i]
                        + E4 * k[3][i]
                        + E5 * k[4][i]
                        + E6 * k[5][i]
                        + E7 * k[6][i]);
                let sc = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
                err2 += (e / sc) * (e / sc);
            }
            let err = (err2 / n as f64).sqrt();
            if !err.is_finite() {
                if y_new.iter().all(|v| v.is_finite()) {
                    h = step * 0.1;
                    stats.rejected += 1;
                    continue;
                }
                return Err(IntegrateError::NotFinite(t));
            }
            let factor = (0.9 * err.powf(-0.2)).clamp(0.2, 5.0);
            if err <= 1.0 {
                t = if last { target } else { t + step };
                y.copy_from_slice(&y_new);
                k.swap(0, 6); // first-same-as-last
                stats.accepted += 1;
                if !last {
                    h = step * factor;
                }
            } else {
                h = step * factor.min(1.0);
                stats.rejected += 1;
            }
        }
        record(t, &mut y);
        f(t, &y, &mut k[0]);
    }
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_damped_oscillator_to_the_tolerance() {
        let (w, z) = (3.0, 0.05);
        let f = |_t: f64, y: &[f64], d: &mut [f64]| {
            d[0] = y[1];
            d[1] = -w * w * y[0] - 2.0 * z * w * y[1];
        };
        let samples: Vec<f64> = (1..=100).map(|i| i as f64 * 0.1).collect();
        let wd = w * (1.0 - z * z).sqrt();
        let mut worst: f64 = 0.0;
        let tol = Tolerance {
            rtol: 1e-9,
            atol: 1e-12,
            max_steps: 100_000,
        };
        integrate(f, 0.0, &[1.0, 0.0], &samples, 0.01, tol, |t, y| {
            let exact = (-z * w * t).exp() * ((wd * t).cos() + z * w / wd * (wd * t).sin());
            worst = worst.max((y[0] - exact).abs());
        })
        .unwrap();
        assert!(worst < 1e-8, "{worst}");
    }

    #[test]
    fn a_stiff_relaxation_is_survived_by_shorter_steps() {
        // y′ = −10⁵(y − cos t): the step settles near the stability limit 3.3/10⁵.
        let f = |t: f64, y: &[f64], d: &mut [f64]| d[0] = -1e5 * (y[0] - t.cos());
        let mut last = 0.0;
        let stats = integrate(
            f,
            0.0,
            &[0.0],
            &[1.0],
            1e-3,
            Tolerance {
                rtol: 1e-6,
                atol: 1e-9,
                max_steps: 1_000_000,
            },
            |_, y| last = y[0],
        )
        .unwrap();
        assert!((last - 1f64.cos()).abs() < 1e-4, "{last}");
        assert!(
            stats.accepted > 10_000 && stats.accepted < 100_000,
            "{stats:?}"
        );
    }
}

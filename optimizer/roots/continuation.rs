//! Following one root while the system's parameters change: predictor from the implicit
//! derivative dS/dt = −(∂F/∂t)/(∂F/∂S), Newton corrector, step control that refuses any
//! correction large enough to mean the iterate jumped to a neighbouring root.

use super::newton::{Deflation, NewtonOptions, newton};
use crate::model::{CableModel, Closed, Complex, Param};

/// Step control of a continuation.
#[derive(Clone, Copy, Debug)]
pub struct ContinuationOptions {
    /// Steps a smooth path would take.
    pub initial_steps: usize,
    /// Give up below this step (as a fraction of the path).
    pub min_step: f64,
    /// Newton tolerance of the corrector.
    pub tol: f64,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            initial_steps: 16,
            min_step: 1e-7,
            tol: 1e-12,
        }
    }
}

/// Why a root could not be followed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ContinuationError {
    /// The start point is not a root of the start system.
    #[error("the start point {re} + {im}j is not a root of the start system")]
    NotARoot {
        /// Re S.
        re: f64,
        /// Im S.
        im: f64,
    },
    /// The step shrank below the minimum: a branch point (roots colliding) or a jump.
    #[error(
        "continuation stalled at path fraction {at:.6} (S = {re} + {im}j): roots collide or the branch turns"
    )]
    Stalled {
        /// Path fraction reached.
        at: f64,
        /// Re S there.
        re: f64,
        /// Im S there.
        im: f64,
    },
    /// The two systems differ in model or device kind.
    #[error("start and end systems differ in cable model or device kind")]
    KindMismatch,
}

/// A followed branch: (path fraction t in [0, 1], root) pairs, t = 0 first.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// The points.
    pub points: Vec<(f64, Complex<f64>)>,
}

impl Branch {
    /// The root at the end of the path.
    pub fn end(&self) -> Complex<f64> {
        self.points.last().expect("a branch has its start point").1
    }
}

fn same_kind(a: &Closed<f64>, b: &Closed<f64>) -> bool {
    std::mem::discriminant(&a.device) == std::mem::discriminant(&b.device)
        && a.model.lambda2().is_finite() == b.model.lambda2().is_finite()
        && (a.model.lambda2().is_finite() || a.model == b.model)
        // ξ is not a continuation parameter: a beam follows only along the design.
        && a.model.bending() == b.model.bending()
}

/// Follows `root` of `start` along the straight parameter path to `end`.
pub fn follow_path(
    start: &Closed<f64>,
    end: &Closed<f64>,
    root: Complex<f64>,
    options: &ContinuationOptions,
) -> Result<Branch, ContinuationError> {
    if !same_kind(start, end) {
        return Err(ContinuationError::KindMismatch);
    }
    let moving: Vec<(Param, f64, f64)> = Param::ALL
        .iter()
        .filter_map(|&p| Some((p, start.param(p)?, end.param(p)?)))
        .filter(|(_, a, b)| a != b)
        .collect();
    let at = |t: f64| {
        moving.iter().fold(*start, |sys, &(p, a, b)| {
            let v = if t >= 1.0 { b } else { a + t * (b - a) };
            let mut next = sys.with_param(p, v).expect("parameter exists on both ends");
            if p == Param::Lambda2 {
                next.model = CableModel::from_lambda2(v);
            }
            next
        })
    };
    let corrector = NewtonOptions {
        max_iter: 8,
        tol: options.tol,
        max_step: f64::INFINITY,
    };
    let polish = newton(
        start,
        root,
        &Deflation::none(),
        &NewtonOptions {
            max_iter: 20,
            ..corrector
        },
    );
    if !polish.converged || (polish.s - root).abs() > 1e-6 * root.abs().max(1.0) {
        return Err(ContinuationError::NotARoot {
            re: root.re,
            im: root.im,
        });
    }
    let mut s = polish.s;
    let mut t = 0.0;
    let mut h = 1.0 / options.initial_steps as f64;
    let mut points = vec![(0.0, s)];
    while t < 1.0 {
        h = h.min(1.0 - t);
        let sys = at(t);
        let df_dt = moving.iter().fold(Complex::zero(), |acc, &(p, a, b)| {
            acc + sys.partial(p, s).scale(b - a)
        });
        let tangent = -(df_dt / sys.characteristic(s).df);
        let predicted = s + tangent.scale(h);
        let out = newton(&at(t + h), predicted, &Deflation::none(), &corrector);
        let allowed = 0.2 * (tangent.abs() * h) + 1e-9 * s.abs().max(1.0);
        if out.converged && (out.s - predicted).abs() <= allowed {
            t = if h >= 1.0 - t { 1.0 } else { t + h };
            s = out.s;
            points.push((t, s));
            if out.iterations <= 3 {
                h *= 1.5;
            }
        } else {
            h *= 0.5;
            if h < options.min_step {
                return Err(ContinuationError::Stalled {
                    at: t,
                    re: s.re,
                    im: s.im,
                });
            }
        }
    }
    Ok(Branch { points })
}

/// Follows `root` of `system` while one parameter moves to `to`.
pub fn follow_param(
    system: &Closed<f64>,
    param: Param,
    root: Complex<f64>,
    to: f64,
    options: &ContinuationOptions,
) -> Result<Branch, ContinuationError> {
    let end = system
        .with_param(param, to)
        .ok_or(ContinuationError::KindMismatch)?;
    follow_path(system, &end, root, options)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{CableModel, Device, VarName};
    use crate::roots::newton::newton;

    fn systems() -> Vec<Closed<f64>> {
        let tmd = Device::Tmd {
            mass_ratio: 0.05,
            freq_ratio: 1.0,
            damping_ratio: 0.1,
        };
        vec![
            Closed::new(CableModel::Taut, tmd, 0.5),
            Closed::new(CableModel::Sag { lambda2: 1.0 }, tmd, 0.25),
            Closed::new(
                CableModel::Sag { lambda2: 20.0 },
                Device::Viscous { coef: 0.8 },
                0.05,
            ),
        ]
    }

    fn root_near(sys: &Closed<f64>, seed: Complex<f64>) -> Complex<f64> {
        // Keep Newton off the trivial root S = 0 (simple for (T), fourfold for (S)).
        let zero_multiplicity = if sys.model == CableModel::Taut { 1 } else { 4 };
        let deflation = Deflation {
            roots: &[],
            zero_multiplicity,
        };
        let out = newton(sys, seed, &deflation, &NewtonOptions::reference());
        assert!(out.converged, "{sys:?} from {seed:?}: {out:?}");
        out.s
    }

    #[test]
    fn implicit_root_derivatives_match_finite_differences() {
        let params = [
            Param::Var(VarName::Position),
            Param::Lambda2,
            Param::Var(VarName::MassRatio),
            Param::Var(VarName::FreqRatio),
            Param::Var(VarName::DampingRatio),
            Param::Var(VarName::ViscousCoef),
        ];
        for sys in systems() {
            let s = root_near(&sys, Complex::new(-0.05, 1.1));
            for p in params {
                let Some(v) = sys.param(p) else { continue };
                let h = 1e-6 * v.abs().max(1.0);
                let up = root_near(&sys.with_param(p, v + h).unwrap(), s);
                let dn = root_near(&sys.with_param(p, (v - h).max(0.0)).unwrap(), s);
                let fd = (up - dn).scale(1.0 / (v + h - (v - h).max(0.0)));
                let an = sys.root_sensitivity(p, s);
                assert!(
                    (fd - an).abs() < 1e-5 * (1.0 + an.abs()),
                    "{sys:?} {p:?}: {fd:?} vs {an:?}"
                );
            }
        }
    }

    #[test]
    fn continuation_ends_on_the_root_a_direct_solve_finds() {
        for sys in systems() {
            let s0 = root_near(&sys, Complex::new(-0.05, 1.1));
            let (param, to) = match sys.device {
                Device::Tmd { .. } => (Param::Var(VarName::DampingRatio), 0.4),
                _ => (Param::Var(VarName::ViscousCoef), 2.0),
            };
            let branch =
                follow_param(&sys, param, s0, to, &ContinuationOptions::default()).unwrap();
            let end = sys.with_param(param, to).unwrap();
            assert!(end.characteristic(branch.end()).f.abs() < 1e-9);
            // Consecutive points stay close: no jump across the spectrum.
            assert!(
                branch
                    .points
                    .windows(2)
                    .all(|w| (w[1].1 - w[0].1).abs() < 0.2)
            );
        }
    }

    #[test]
    fn continuation_follows_a_branch_through_a_labelling_swap() {
        // Sweeping ν through the tuning, the amplitude-ratio label passes from one root of the
        // pair to the other; continuation keeps to the branch it started on.
        let sys = Closed::new(
            CableModel::Taut,
            Device::Tmd {
                mass_ratio: 0.05,
                freq_ratio: 0.8,
                damping_ratio: 0.02,
            },
            0.5,
        );
        let upper = root_near(&sys, Complex::new(-0.01, 1.02));
        let branch = follow_param(
            &sys,
            Param::Var(VarName::FreqRatio),
            upper,
            1.3,
            &ContinuationOptions::default(),
        )
        .unwrap();
        // The branch that started as the cable-like root above ends as the root near ν = 1.3.
        assert!((branch.end().im - 1.3).abs() < 0.15, "{:?}", branch.end());
    }
}

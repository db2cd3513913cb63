//! The LQG primary controller of the clipped-optimal and active laws (dissertation Eqs.
//! 3-9 to 3-12): an LQR gain on the cable energy with force weight R, and a Kalman filter on
//! accelerometer outputs. Both algebraic Riccati equations are solved by the matrix sign
//! function of the Hamiltonian (Roberts 1971; Byers 1987, determinant scaling), which needs
//! nothing beyond LU factorisations, and their residuals are checked.

use nalgebra::{DMatrix, DVector};

/// Why a Riccati equation could not be solved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RiccatiError {
    /// The Hamiltonian has eigenvalues on the imaginary axis (no stabilising solution).
    #[error(
        "the sign iteration of the {0} Riccati equation did not converge (eigenvalues on the imaginary axis?)"
    )]
    NoConvergence(&'static str),
    /// The solution leaves a large residual.
    #[error("the {0} Riccati solution leaves a relative residual of {1:.2e}")]
    Residual(&'static str, f64),
}

/// The stabilising P ≥ 0 of AᵀP + PA − P·S·P + Q = 0 (S = B R⁻¹ Bᵀ), with its relative
/// residual ‖AᵀP + PA − PSP + Q‖/(2‖AᵀP‖ + ‖PSP‖ + ‖Q‖).
pub fn care(
    a: &DMatrix<f64>,
    s: &DMatrix<f64>,
    q: &DMatrix<f64>,
    what: &'static str,
) -> Result<(DMatrix<f64>, f64), RiccatiError> {
    let n = a.nrows();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-s));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut z = h;
    let mut converged = false;
    for _ in 0..100 {
        let lu = z.clone().lu();
        let det = lu.determinant();
        let inv = lu.try_inverse().ok_or(RiccatiError::NoConvergence(what))?;
        let c = if det.is_finite() && det != 0.0 {
            det.abs().powf(-1.0 / (2 * n) as f64)
        } else {
            1.0
        };
        let next = (&z * c + inv / c) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if change < 1e-12 {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(RiccatiError::NoConvergence(what));
    }
    let id = DMatrix::<f64>::identity(n, n);
    let w11 = z.view((0, 0), (n, n)).into_owned();
    let w12 = z.view((0, n), (n, n)).into_owned();
    let w21 = z.view((n, 0), (n, n)).into_owned();
    let w22 = z.view((n, n), (n, n)).into_owned();
    // [W12; W22 + I]·P = −[W11 + I; W21], least squares.
    let mut m = DMatrix::zeros(2 * n, n);
    m.view_mut((0, 0), (n, n)).copy_from(&w12);
    m.view_mut((n, 0), (n, n)).copy_from(&(w22 + &id));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(w11 + &id)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    let p = m
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|_| RiccatiError::NoConvergence(what))?;
    let mut p = (&p + p.transpose()) * 0.5;
    let mut rel = residual(a, s, q, &p);
    // Newton (Kleinman) steps polish what the sign function left: P' solves the Lyapunov
    // equation (A − SP)ᵀP' + P'(A − SP) + Q + PSP = 0; kept while the residual falls.
    for _ in 0..NEWTON_STEPS {
        if rel <= 1e-13 {
            break;
        }
        let closed = a - s * &p;
        let w = q + &p * s * &p;
        let Some(next) = lyapunov(&closed, &w) else {
            break;
        };
        let next = (&next + next.transpose()) * 0.5;
        let r = residual(a, s, q, &next);
        if r.is_nan() || r >= rel {
            break;
        }
        (p, rel) = (next, r);
    }
    if rel > 1e-9 || !rel.is_finite() {
        return Err(RiccatiError::Residual(what, rel));
    }
    Ok((p, rel))
}

/// Newton steps after the sign function.
const NEWTON_STEPS: usize = 4;

/// ‖AᵀP + PA − PSP + Q‖ relative to the equation's terms (a backward-error measure: the
/// stiff Galerkin coordinates make ‖AᵀP‖ many orders larger than ‖Q‖).
fn residual(a: &DMatrix<f64>, s: &DMatrix<f64>, q: &DMatrix<f64>, p: &DMatrix<f64>) -> f64 {
    let (ap, psp) = (a.transpose() * p, p * s * p);
    let res = &ap + ap.transpose() - &psp + q;
    let scale = 2.0 * ap.norm() + psp.norm() + q.norm();
    res.norm() / scale.max(1e-300)
}

/// X of AᵀX + XA + W = 0 for a stable A, by Roberts' sign-function iteration
/// (A_{k+1} = (c·A_k + (c·A_k)⁻¹)/2, W_{k+1} = (c·W_k + A_k⁻ᵀW_kA_k⁻¹/c)/2 → X = W_∞/2,
/// c the determinant scaling); None if it does not converge.
pub fn lyapunov(a: &DMatrix<f64>, w: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let (mut ak, mut wk) = (a.transpose(), w.clone());
    for _ in 0..100 {
        let lu = ak.clone().lu();
        let det = lu.determinant();
        let inv = lu.try_inverse()?;
        let c = if det.is_finite() && det != 0.0 {
            det.abs().powf(-1.0 / n as f64)
        } else {
            1.0
        };
        let next_a = (&ak * c + &inv / c) * 0.5;
        wk = (&wk * c + &inv * &wk * inv.transpose() / c) * 0.5;
        let change = (&next_a - &ak).norm() / next_a.norm();
        ak = next_a;
        if change < 1e-13 {
            return Some(wk * 0.5);
        }
    }
    None
}

/// The LQG controller: the gain, the filter and their residuals.
#[derive(Clone, Debug)]
pub struct Lqg {
    /// f = −K·x̂.
    pub gain: DVector<f64>,
    /// The Kalman gain L (states × sensors).
    pub filter: DMatrix<f64>,
    /// The plant's A.
    pub a: DMatrix<f64>,
    /// The force input column.
    pub b: DVector<f64>,
    /// The sensors' rows: y = C·x + D·f.
    pub c: DMatrix<f64>,
    /// D.
    pub d: DVector<f64>,
    /// The two Riccati equations' relative residuals.
    pub residuals: [f64; 2],
    /// The plant's state indices the model's states stand for (its reduced coordinates).
    pub coordinates: Vec<usize>,
    /// Whether the gain acts on the plant's true state at `coordinates` (the ideal
    /// actuator's full-state LQR; no estimator), not on the filter's estimate.
    pub state_feedback: bool,
}

/// The LQG design of plant (A, b) with cost ∫xᵀQx + R·f² and sensors y = C·x + D·f, process
/// noise of intensity `w` through column `g`, sensor noise of intensity `v` per sensor.
#[allow(clippy::too_many_arguments)]
pub fn design(
    a: DMatrix<f64>,
    b: DVector<f64>,
    q: &DMatrix<f64>,
    r: f64,
    c: DMatrix<f64>,
    d: DVector<f64>,
    g: &DVector<f64>,
    w: f64,
    v: f64,
) -> Result<Lqg, RiccatiError> {
    let s = &b * b.transpose() / r;
    let (p, res_p) = care(&a, &s, q, "LQR")?;
    let gain = (b.transpose() * &p).transpose() / r;
    let coordinates = (0..b.len()).collect();
    let sensors = c.nrows();
    let v_inv = DMatrix::<f64>::identity(sensors, sensors) / v;
    let s_f = c.transpose() * &v_inv * &c;
    let q_f = g * g.transpose() * w;
    let (pf, res_f) = care(&a.transpose(), &s_f, &q_f, "Kalman")?;
    let filter = &pf * c.transpose() * &v_inv;
    Ok(Lqg {
        gain,
        filter,
        a,
        b,
        c,
        d,
        residuals: [res_p, res_f],
        coordinates,
        state_feedback: false,
    })
}

/// The full-state LQR of plant (A, b) with cost ∫xᵀQx + R·f²: a gain on the true state, no
/// estimator (the filter and the sensor matrices are empty; the residual of the Kalman
/// equation is 0).
pub fn state_feedback(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    q: &DMatrix<f64>,
    r: f64,
) -> Result<Lqg, RiccatiError> {
    let s = b * b.transpose() / r;
    let (p, res_p) = care(a, &s, q, "LQR")?;
    let gain = (b.transpose() * &p).transpose() / r;
    Ok(Lqg {
        gain,
        filter: DMatrix::zeros(0, 0),
        a: DMatrix::zeros(0, 0),
        b: DVector::zeros(0),
        c: DMatrix::zeros(0, 0),
        d: DVector::zeros(0),
        residuals: [res_p, 0.0],
        coordinates: (0..b.len()).collect(),
        state_feedback: true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lyapunov_equations_of_stable_matrices() {
        let a = DMatrix::from_row_slice(3, 3, &[-1.0, 2.0, 0.0, -3.0, -0.5, 1.0, 0.0, 0.3, -2.0]);
        let w = DMatrix::from_row_slice(3, 3, &[2.0, 0.1, 0.0, 0.1, 1.0, 0.2, 0.0, 0.2, 3.0]);
        let x = lyapunov(&a, &w).unwrap();
        let res = a.transpose() * &x + &x * &a + &w;
        assert!(res.norm() < 1e-12 * w.norm(), "{res}");
        // Scalar: 2aX + w = 0.
        let x = lyapunov(
            &DMatrix::from_element(1, 1, -0.25),
            &DMatrix::from_element(1, 1, 3.0),
        );
        assert!((x.unwrap()[(0, 0)] - 6.0).abs() < 1e-12);
    }

    #[test]
    fn the_scalar_riccati_equation() {
        // 2aP − P²b²/r + q = 0: P = r(a + √(a² + b²q/r))/b².
        let (a, b, q, r) = (-0.5, 2.0, 3.0, 0.7);
        let (p, res) = care(
            &DMatrix::from_element(1, 1, a),
            &DMatrix::from_element(1, 1, b * b / r),
            &DMatrix::from_element(1, 1, q),
            "test",
        )
        .unwrap();
        let want = r * (a + (a * a + b * b * q / r).sqrt()) / (b * b);
        assert!((p[(0, 0)] - want).abs() < 1e-10 && res < 1e-10);
    }

    #[test]
    fn an_oscillator_s_lqr_stabilises_and_satisfies_its_equation() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.01]);
        let b = DVector::from_vec(vec![0.0, 1.0]);
        let q = DMatrix::from_diagonal(&DVector::from_vec(vec![4.0, 1.0]));
        let c = DMatrix::from_row_slice(1, 2, &[-4.0, -0.01]);
        let l = design(
            a.clone(),
            b.clone(),
            &q,
            0.1,
            c,
            DVector::from_vec(vec![1.0]),
            &b,
            1.0,
            0.01,
        )
        .unwrap();
        assert!(l.residuals.iter().all(|r| *r < 1e-9), "{:?}", l.residuals);
        let closed = &a - &b * l.gain.transpose();
        assert!(closed.complex_eigenvalues().iter().all(|z| z.re < 0.0));
        let observer = &a - &l.filter * &l.c;
        assert!(observer.complex_eigenvalues().iter().all(|z| z.re < 0.0));
    }
}

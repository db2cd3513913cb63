//! An independent eigen-solver that never touches the transcendental equations: a Galerkin
//! discretisation of the cable (MODEL.md §3 derives (T) and (S) from the same PDE)
//!
//! ```text
//! π²·v_ττ − v_ξξ + λ²·∫₀¹ v dξ = (F·L/T)·δ(ξ − r1)
//! ```
//!
//! with the basis: sine modes sin(kπξ), k = 1..K, plus the static deflection shapes under a
//! point load at r1 (the taut string's triangle t(ξ)) and under the sag term (the parabola
//! p(ξ) = ξ(1 − ξ)/2). Both static shapes are orthogonalised against the sines in closed form,
//! so the mass and stiffness matrices are block diagonal apart from the rank-one sag and
//! device terms. The device adds its degree of freedom (TMD) or its force (dashpot, spring),
//! and the complex eigenvalues of the first-order state-space matrix (nalgebra, real Schur)
//! are the roots S.
//!
//! Used to cross-check the root finder; too slow for sweeps.

use super::characteristic::{CableModel, System};
use super::complex::Complex;
use super::device::Device;
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// Closed-form integrals of the orthogonalised static shapes t̃, p̃ (see module docs).
struct StaticShapes {
    /// Gram matrix ⟨·,·⟩ of (t̃, p̃): [tt, tp, pp].
    gram: [f64; 3],
    /// Derivative Gram ⟨·',·'⟩ of (t̃, p̃).
    deriv_gram: [f64; 3],
    /// ∫t̃, ∫p̃.
    integral: [f64; 2],
    /// t̃(r1), p̃(r1).
    at_device: [f64; 2],
}

fn sine_integral(k: usize) -> f64 {
    if k % 2 == 1 {
        2.0 / (k as f64 * PI)
    } else {
        0.0
    }
}

fn static_shapes(r1: f64, sines: usize) -> StaticShapes {
    let r2 = 1.0 - r1;
    // Full-space values.
    let mut tt = r1 * r1 * r2 * r2 / 3.0;
    let mut dtt = r1 * r2;
    let mut tp = (r1.powi(4) - 2.0 * r1.powi(3) + r1) / 24.0;
    let mut dtp = r1 * r2 / 2.0;
    let mut dpp = 1.0 / 12.0;
    let mut int_t = r1 * r2 / 2.0;
    let mut int_p = 1.0 / 12.0;
    let mut t_at = r1 * r2;
    let mut p_at = r1 * r2 / 2.0;
    // ⟨p̃,p̃⟩ is a tail of size ~K⁻⁵; sum it directly rather than by cancellation.
    let mut pp_tail = 0.0;
    for k in (sines + 1..sines + 200_000).rev() {
        let kp = k as f64 * PI;
        let b = 2.0 * (1.0 - (-1f64).powi(k as i32)) / kp.powi(3);
        pp_tail += 0.5 * b * b;
    }
    for k in 1..=sines {
        let kp = k as f64 * PI;
        let s = (kp * r1).sin();
        let a = 2.0 * s / (kp * kp);
        let b = 2.0 * (1.0 - (-1f64).powi(k as i32)) / kp.powi(3);
        tt -= 0.5 * a * a;
        dtt -= 0.5 * a * a * kp * kp;
        tp -= 0.5 * a * b;
        dtp -= 0.5 * a * b * kp * kp;
        dpp -= 0.5 * b * b * kp * kp;
        int_t -= a * sine_integral(k);
        int_p -= b * sine_integral(k);
        t_at -= a * s;
        p_at -= b * s;
    }
    StaticShapes {
        gram: [tt, tp, pp_tail],
        deriv_gram: [dtt, dtp, dpp],
        integral: [int_t, int_p],
        at_device: [t_at, p_at],
    }
}

/// The second-order Galerkin model M·q̈ + C·q̇ + K·q = 0 (τ-derivatives), cable coordinates
/// first (sines, then t̃, p̃), the TMD's coordinate last.
struct Assembled {
    mass: DMatrix<f64>,
    damp: DMatrix<f64>,
    stiff: DMatrix<f64>,
}

fn assemble(system: &System<f64>, sines: usize) -> Assembled {
    let r1 = system.position;
    let lambda2 = match system.model {
        CableModel::Taut => 0.0,
        CableModel::Sag { lambda2 } => {
            assert!(lambda2.is_finite(), "the Galerkin model needs a finite λ²");
            lambda2
        }
    };
    let shapes = static_shapes(r1, sines);
    let cable_dofs = sines + 2;
    let has_mass = matches!(system.device, Device::Tmd { .. });
    let dofs = cable_dofs + usize::from(has_mass);
    let pi2 = PI * PI;

    let mut mass = DMatrix::<f64>::zeros(dofs, dofs);
    let mut stiff = DMatrix::<f64>::zeros(dofs, dofs);
    let mut damp = DMatrix::<f64>::zeros(dofs, dofs);
    let mut integral = vec![0.0; cable_dofs];
    let mut at_device = vec![0.0; cable_dofs];
    for k in 1..=sines {
        let kp = k as f64 * PI;
        mass[(k - 1, k - 1)] = pi2 * 0.5;
        stiff[(k - 1, k - 1)] = 0.5 * kp * kp;
        integral[k - 1] = sine_integral(k);
        at_device[k - 1] = (kp * r1).sin();
    }
    let (t, p) = (sines, sines + 1);
    mass[(t, t)] = pi2 * shapes.gram[0];
    mass[(t, p)] = pi2 * shapes.gram[1];
    mass[(p, t)] = pi2 * shapes.gram[1];
    mass[(p, p)] = pi2 * shapes.gram[2];
    stiff[(t, t)] = shapes.deriv_gram[0];
    stiff[(t, p)] = shapes.deriv_gram[1];
    stiff[(p, t)] = shapes.deriv_gram[1];
    stiff[(p, p)] = shapes.deriv_gram[2];
    integral[t] = shapes.integral[0];
    integral[p] = shapes.integral[1];
    at_device[t] = shapes.at_device[0];
    at_device[p] = shapes.at_device[1];
    for i in 0..cable_dofs {
        for j in 0..cable_dofs {
            stiff[(i, j)] += lambda2 * integral[i] * integral[j];
        }
    }

    // Device: a coupling k·(φφᵀ) on the cable block, and for the TMD its own row/column.
    let (spring, dashpot) = match system.device {
        Device::None => (0.0, 0.0),
        Device::Tmd {
            mass_ratio,
            freq_ratio,
            damping_ratio,
        } => (
            mass_ratio * pi2 * freq_ratio * freq_ratio,
            2.0 * mass_ratio * pi2 * damping_ratio * freq_ratio,
        ),
        Device::Viscous { coef } => (0.0, 2.0 * pi2 * coef),
        Device::SpringDashpot { stiffness, coef } => (stiffness, 2.0 * pi2 * coef),
    };
    for i in 0..cable_dofs {
        for j in 0..cable_dofs {
            stiff[(i, j)] += spring * at_device[i] * at_device[j];
            damp[(i, j)] += dashpot * at_device[i] * at_device[j];
        }
    }
    if let Device::Tmd { mass_ratio, .. } = system.device {
        let d = cable_dofs;
        mass[(d, d)] = mass_ratio * pi2;
        stiff[(d, d)] = spring;
        damp[(d, d)] = dashpot;
        for i in 0..cable_dofs {
            stiff[(i, d)] = -spring * at_device[i];
            stiff[(d, i)] = -spring * at_device[i];
            damp[(i, d)] = -dashpot * at_device[i];
            damp[(d, i)] = -dashpot * at_device[i];
        }
    }

    Assembled { mass, damp, stiff }
}

/// The roots S of a cable-device system from a Galerkin model with `sines` sine modes,
/// with Im S ≥ 0 (conjugates dropped), sorted by Im S.
pub fn galerkin_roots(system: &System<f64>, sines: usize) -> Vec<Complex<f64>> {
    let Assembled { mass, damp, stiff } = assemble(system, sines);
    let dofs = mass.nrows();
    let mass_inv = mass
        .clone()
        .try_inverse()
        .expect("the Galerkin mass matrix is positive definite");
    let mut state = DMatrix::<f64>::zeros(2 * dofs, 2 * dofs);
    let mk = -(&mass_inv * &stiff);
    let mc = -(&mass_inv * &damp);
    for i in 0..dofs {
        state[(i, dofs + i)] = 1.0;
        for j in 0..dofs {
            state[(dofs + i, j)] = mk[(i, j)];
            state[(dofs + i, dofs + j)] = mc[(i, j)];
        }
    }
    let mut roots: Vec<Complex<f64>> = state
        .complex_eigenvalues()
        .iter()
        .filter(|z| z.im >= -1e-12)
        .map(|z| Complex::new(z.re, z.im.max(0.0)))
        .collect();
    roots.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    roots
}

/// v(ξ) = Σ q_k sin(kπξ) + q_t·t̃(ξ) + q_p·p̃(ξ) for Galerkin coordinates q (cable part).
fn expand(
    q: &nalgebra::DVector<nalgebra::Complex<f64>>,
    r1: f64,
    sines: usize,
    x: f64,
) -> nalgebra::Complex<f64> {
    let triangle = if x < r1 {
        x * (1.0 - r1)
    } else {
        r1 * (1.0 - x)
    };
    let parabola = x * (1.0 - x) / 2.0;
    let mut v = nalgebra::Complex::new(0.0, 0.0);
    let (mut t_tilde, mut p_tilde) = (triangle, parabola);
    for k in 1..=sines {
        let kp = k as f64 * PI;
        let sine = (kp * x).sin();
        v += q[k - 1] * sine;
        t_tilde -= 2.0 * (kp * r1).sin() / (kp * kp) * sine;
        p_tilde -= 2.0 * (1.0 - (-1f64).powi(k as i32)) / kp.powi(3) * sine;
    }
    v + q[sines] * t_tilde + q[sines + 1] * p_tilde
}

/// Mid-span displacement per unit uniform load (units fL²/T) at ω/ω0 = `freq` from the
/// Galerkin model, with cable damping c̄ acting on the cable's mass: the independent check of
/// the closed-form response in `forced`.
pub fn galerkin_midspan_response(
    system: &System<f64>,
    freq: f64,
    cable_damping: f64,
    sines: usize,
) -> Complex<f64> {
    type Z = nalgebra::Complex<f64>;
    let Assembled { mass, damp, stiff } = assemble(system, sines);
    let dofs = mass.nrows();
    let cable_dofs = sines + 2;
    let s = Z::new(0.0, freq);
    let dynamic = DMatrix::<Z>::from_fn(dofs, dofs, |i, j| {
        let cable = if i < cable_dofs && j < cable_dofs {
            cable_damping * mass[(i, j)]
        } else {
            0.0
        };
        s * s * mass[(i, j)] + s * (damp[(i, j)] + cable) + Z::from(stiff[(i, j)])
    });
    let shapes = static_shapes(system.position, sines);
    let load = nalgebra::DVector::<Z>::from_fn(dofs, |i, _| {
        Z::from(match i {
            i if i < sines => sine_integral(i + 1),
            i if i == sines => shapes.integral[0],
            i if i == sines + 1 => shapes.integral[1],
            _ => 0.0,
        })
    });
    let q = dynamic
        .lu()
        .solve(&load)
        .expect("the dynamic stiffness is invertible off resonance");
    let v = expand(&q, system.position, sines, 0.5);
    Complex::new(v.re, v.im)
}

/// |v(ξ)| / max|v| of the Galerkin mode nearest the root `s` (`sines` sine modes), for
/// cross-checking mode shapes: the eigenvector of (S²M + S·C + K)·q = 0 by inverse iteration,
/// expanded back into v(ξ) = Σ q_k sin(kπξ) + q_t·t̃(ξ) + q_p·p̃(ξ) and sampled on 1000 steps.
pub fn galerkin_mode_ratio(system: &System<f64>, s: Complex<f64>, sines: usize, xi: f64) -> f64 {
    type Z = nalgebra::Complex<f64>;
    let root = galerkin_roots(system, sines)
        .into_iter()
        .min_by(|a, b| (*a - s).abs().total_cmp(&(*b - s).abs()))
        .expect("the Galerkin model has roots");
    let Assembled { mass, damp, stiff } = assemble(system, sines);
    let dofs = mass.nrows();
    // Shift just off the root so the pencil is invertible but nearly singular.
    let shift = Z::new(root.re, root.im) * Z::new(1.0 + 1e-10, 1e-10);
    let pencil = DMatrix::<Z>::from_fn(dofs, dofs, |i, j| {
        shift * shift * mass[(i, j)] + shift * damp[(i, j)] + Z::from(stiff[(i, j)])
    });
    let lu = pencil.lu();
    let mut q = nalgebra::DVector::<Z>::from_element(dofs, Z::new(1.0, 0.0));
    for _ in 0..4 {
        q = lu.solve(&q).expect("shifted pencil is invertible");
        let norm = q.norm();
        q /= Z::from(norm);
    }

    let shape = |x: f64| expand(&q, system.position, sines, x);
    let peak = (0..=1000)
        .map(|i| shape(i as f64 / 1000.0).norm())
        .fold(0.0, f64::max);
    shape(xi).norm() / peak
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bare_taut_cable_has_the_integer_roots() {
        let sys = System::new(CableModel::Taut, Device::None, 0.3);
        let roots = galerkin_roots(&sys, 40);
        for n in 1..=5 {
            let r = roots
                .iter()
                .find(|z| (z.im - n as f64).abs() < 1e-3)
                .expect("root");
            assert!((r.im - n as f64).abs() < 1e-9 && r.re.abs() < 1e-9, "{r:?}");
        }
    }

    #[test]
    fn bare_sagging_cable_has_irvines_root() {
        let sys = System::new(CableModel::Sag { lambda2: 10.0 }, Device::None, 0.3);
        let roots = galerkin_roots(&sys, 80);
        let first = roots.iter().find(|z| z.im > 0.5).unwrap();
        assert!((first.im - 1.345125).abs() < 2e-6, "{first:?}");
    }
}

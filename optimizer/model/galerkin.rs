//! An independent eigen-solver that never touches the transcendental equations: a Galerkin
//! discretisation of the cable (docs/model.md §3 derives (T) and (S) from the same PDE)
//!
//! ```text
//! π²·v_ττ − v_ξξ + λ²·∫₀¹ v dξ = (F·L/T)·δ(ξ − r1)
//! ```
//!
//! with the basis: sine modes sin(kπξ), k = 1..K, plus the static deflection shapes under a
//! point load at r1 (the taut string's triangle t(ξ)) and under the sag term (the parabola
//! p(ξ) = ξ(1 − ξ)/2). Both static shapes are orthogonalised against the sines in closed form,
//! so the mass and stiffness matrices are block diagonal apart from the rank-one sag and
//! device terms. The string's basis is the time domain's ([`super::string_basis`]); the
//! beam's (sines and the beam's own static shapes) is below. The device adds its degree of freedom (TMD) or its force (dashpot, spring),
//! and the complex eigenvalues of the first-order state-space matrix (nalgebra, real Schur)
//! are the roots S.
//!
//! Used to cross-check the root finder; too slow for sweeps.

use super::beam::Ends;
use super::characteristic::{CableModel, Closed};
use super::complex::Complex;
use super::device::Device;
use super::string_basis::StringBasis;
use nalgebra::DMatrix;
use std::f64::consts::PI;

fn sine_integral(k: usize) -> f64 {
    if k % 2 == 1 {
        2.0 / (k as f64 * PI)
    } else {
        0.0
    }
}

/// The second-order Galerkin model M·q̈ + C·q̇ + K·q = 0 (τ-derivatives), cable coordinates
/// first (sines, then t̃, p̃), the TMD's coordinate last.
struct Assembled {
    mass: DMatrix<f64>,
    damp: DMatrix<f64>,
    stiff: DMatrix<f64>,
}

/// The cable block of a Galerkin model: mass and stiffness over the cable coordinates, each
/// coordinate's value at the device and its integral (the work of a uniform load).
struct CableBlock {
    mass: DMatrix<f64>,
    stiff: DMatrix<f64>,
    at_device: Vec<f64>,
    integral: Vec<f64>,
    /// Each coordinate's shape at x.
    shape: Box<dyn Fn(f64) -> Vec<f64>>,
}

impl CableBlock {
    /// v(x) for cable coordinates `q`.
    fn expand(&self, q: &[nalgebra::Complex<f64>], x: f64) -> nalgebra::Complex<f64> {
        q.iter().zip((self.shape)(x)).map(|(q, f)| q * f).sum()
    }
}

/// The string's (taut or sagging) cable block on the basis the time domain shares
/// ([`StringBasis`]): sines, then t̃ at the device, p̃.
fn string_block(r1: f64, lambda2: f64, sines: usize) -> CableBlock {
    let basis = StringBasis::new(sines, &[r1], true);
    let (gram, stiff) = basis.matrices(lambda2);
    let n = basis.len();
    CableBlock {
        mass: gram * (PI * PI),
        stiff,
        at_device: basis.values_at(r1),
        integral: (0..n).map(|i| basis.integral(i)).collect(),
        shape: Box::new(move |x| basis.values_at(x)),
    }
}

/// sinh(ξx)/sinh(ξ) for x in [0, 1], without overflow.
fn sinh_ratio(xi: f64, x: f64) -> f64 {
    (-xi * (1.0 - x)).exp() * -(-2.0 * xi * x).exp_m1() / -(-2.0 * xi).exp_m1()
}

/// The closed forms of the beam's static shapes as full sine series (docs/model.md §10 with
/// 1/λ_k = 1/(kπ)² − 1/((kπ)² + ξ²), λ_k = (kπ)² + (kπ)⁴/ξ² the hinged beam's stiffness):
/// the Green's function G(x, a) = Σ 2 sin(kπa) sin(kπx)/λ_k of a point load at a, and the
/// responses M₀(x) = Σ 2kπ sin(kπx)/λ_k, M₁(x) = Σ 2kπ(−1)^k sin(kπx)/λ_k to unit end
/// moments. The Galerkin model uses their tails beyond the sines it keeps.
#[derive(Clone, Copy)]
struct BeamShapes {
    xi: f64,
    a: f64,
}

impl BeamShapes {
    fn lambda(&self, k: usize) -> f64 {
        let kp = k as f64 * PI;
        kp * kp * (1.0 + kp * kp / (self.xi * self.xi))
    }
    /// Generalized force of each shape's load on sin(kπx): point load, moment at 0, at 1.
    fn force(&self, k: usize) -> [f64; 3] {
        let kp = k as f64 * PI;
        let sign = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
        [(kp * self.a).sin(), kp, kp * sign]
    }
    /// G(x, a), M₀(x), M₁(x).
    fn full_at(&self, x: f64) -> [f64; 3] {
        let (xi, a) = (self.xi, self.a);
        let (lo, hi) = if x < a { (x, a) } else { (a, x) };
        let gb = (-xi * (hi - lo)).exp()
            * -(-2.0 * xi * lo).exp_m1()
            * -(-2.0 * xi * (1.0 - hi)).exp_m1()
            / (2.0 * xi * -(-2.0 * xi).exp_m1());
        [
            lo * (1.0 - hi) - gb,
            (1.0 - x) - sinh_ratio(xi, 1.0 - x),
            -x + sinh_ratio(xi, x),
        ]
    }
    /// d/dx of G(·, a), M₀, M₁ at x = 0 and at x = 1: [[at 0; 3], [at 1; 3]].
    fn full_slopes(&self) -> [[f64; 3]; 2] {
        let xi = self.xi;
        let coth = 1.0 / (-2.0 * xi).exp_m1() * -(1.0 + (-2.0 * xi).exp());
        let csch = 2.0 * (-xi).exp() / -(-2.0 * xi).exp_m1();
        let at = self.full_at(self.a);
        let (end_near, end_far) = (xi * coth - 1.0, xi * csch - 1.0);
        // G′(0; a) = M₀(a) and G′(1; a) = M₁(a) (Σ 2kπ·sin(kπa)/λ_k and with (−1)^k).
        [[at[1], end_near, end_far], [at[2], end_far, end_near]]
    }
    /// Energy products a(T_i, T_j) = Σ 2 f_i f_j/λ_k of the full shapes.
    fn full_energy(&self) -> [[f64; 3]; 3] {
        let at = self.full_at(self.a);
        let slopes = self.full_slopes();
        [
            [at[0], at[1], at[2]],
            [at[1], slopes[0][1], slopes[1][1]],
            [at[2], slopes[0][2], slopes[1][2]],
        ]
    }
    /// ∫₀¹ of G(·, a), M₀, M₁.
    fn full_integral(&self) -> [f64; 3] {
        let (xi, a) = (self.xi, self.a);
        let gb = (1.0 - sinh_ratio(xi, a) - sinh_ratio(xi, 1.0 - a)) / (xi * xi);
        let m = 0.5 - (0.5 * xi).tanh() / xi;
        [0.5 * a * (1.0 - a) - gb, m, -m]
    }
}

/// Sine terms summed directly for the fast-converging mass products (beyond k ≈ ξ/π they fall
/// like k⁻⁶).
const DIRECT_TERMS: usize = 200_000;

/// The tensioned beam's cable block: sines 1..K (the hinged beam's own modes), then the tail
/// of the point-load shape and, for clamped ends, the tails of the two end-moment shapes, with
/// the slopes at both ends constrained to zero (the constraints eliminate the moment shapes'
/// coordinates). The tails make the sines' truncation error that of a static correction, as
/// t̃ does for the string.
fn beam_block(a: f64, xi: f64, ends: Ends, sines: usize) -> CableBlock {
    let shapes = BeamShapes { xi, a };
    let n_shapes = match ends {
        Ends::Hinged => 1,
        Ends::Clamped => 3,
    };
    let full = sines + n_shapes;
    let pi2 = PI * PI;
    // Tails: full closed forms minus the first K terms of their series.
    let mut energy = shapes.full_energy();
    let mut slopes = shapes.full_slopes();
    let mut at_device = shapes.full_at(a);
    let mut integral = shapes.full_integral();
    let mut mass = [[0.0; 3]; 3];
    let mut m = DMatrix::<f64>::zeros(full, full);
    let mut k_mat = DMatrix::<f64>::zeros(full, full);
    let mut dev = vec![0.0; full];
    let mut int = vec![0.0; full];
    let mut constraint = DMatrix::<f64>::zeros(2, full);
    for k in 1..=sines {
        let (lam, f) = (shapes.lambda(k), shapes.force(k));
        let kp = k as f64 * PI;
        let sine_at = (kp * a).sin();
        m[(k - 1, k - 1)] = pi2 * 0.5;
        k_mat[(k - 1, k - 1)] = 0.5 * lam;
        dev[k - 1] = sine_at;
        int[k - 1] = sine_integral(k);
        constraint[(0, k - 1)] = kp;
        constraint[(1, k - 1)] = kp * if k.is_multiple_of(2) { 1.0 } else { -1.0 };
        for i in 0..3 {
            let b = 2.0 * f[i] / lam;
            at_device[i] -= b * sine_at;
            integral[i] -= b * sine_integral(k);
            slopes[0][i] -= b * kp;
            slopes[1][i] -= b * constraint[(1, k - 1)];
            for j in 0..3 {
                energy[i][j] -= 2.0 * f[i] * f[j] / lam;
            }
        }
    }
    for k in (sines + 1..sines + DIRECT_TERMS).rev() {
        let (lam, f) = (shapes.lambda(k), shapes.force(k));
        for i in 0..3 {
            for j in 0..3 {
                mass[i][j] += 2.0 * f[i] * f[j] / (lam * lam);
            }
        }
    }
    for i in 0..n_shapes {
        let r = sines + i;
        dev[r] = at_device[i];
        int[r] = integral[i];
        constraint[(0, r)] = slopes[0][i];
        constraint[(1, r)] = slopes[1][i];
        for j in 0..n_shapes {
            m[(r, sines + j)] = pi2 * mass[i][j];
            k_mat[(r, sines + j)] = energy[i][j];
        }
    }
    // Shapes at x: the sines, then the shapes' tails.
    let shape_full = move |x: f64| {
        let mut out = Vec::with_capacity(sines + n_shapes);
        let mut tails = shapes.full_at(x);
        for k in 1..=sines {
            let (lam, f) = (shapes.lambda(k), shapes.force(k));
            let sine = (k as f64 * PI * x).sin();
            out.push(sine);
            for i in 0..3 {
                tails[i] -= 2.0 * f[i] / lam * sine;
            }
        }
        out.extend_from_slice(&tails[..n_shapes]);
        out
    };
    if ends == Ends::Hinged {
        return CableBlock {
            mass: m,
            stiff: k_mat,
            at_device: dev,
            integral: int,
            shape: Box::new(shape_full),
        };
    }
    // Clamped: u = Z·w with w the sines and the load shape, the moment shapes' coordinates
    // solved from v′(0) = v′(1) = 0.
    let kept = sines + 1;
    let moments = constraint.columns(kept, 2).into_owned();
    let rest = constraint.columns(0, kept).into_owned();
    let solve = moments
        .try_inverse()
        .expect("the end-moment tails constrain both end slopes");
    let mut z = DMatrix::<f64>::zeros(full, kept);
    z.view_mut((0, 0), (kept, kept)).fill_with_identity();
    z.view_mut((kept, 0), (2, kept))
        .copy_from(&(-(solve * rest)));
    let zt = z.transpose();
    let reduce = move |v: Vec<f64>| -> Vec<f64> {
        (&zt * nalgebra::DVector::from_vec(v))
            .iter()
            .copied()
            .collect()
    };
    CableBlock {
        mass: z.transpose() * &m * &z,
        stiff: z.transpose() * &k_mat * &z,
        at_device: reduce(dev),
        integral: reduce(int),
        shape: Box::new(move |x| reduce(shape_full(x))),
    }
}

fn cable_block(system: &Closed<f64>, sines: usize) -> CableBlock {
    let r1 = system.position;
    match system.model {
        CableModel::Taut => string_block(r1, 0.0, sines),
        CableModel::Sag { lambda2 } => {
            assert!(lambda2.is_finite(), "the Galerkin model needs a finite λ²");
            string_block(r1, lambda2, sines)
        }
        CableModel::Beam { xi, ends } => beam_block(r1, xi, ends, beam_sines(xi, sines)),
    }
}

/// The stiffest sine of a beam model vibrates at most this fast (ω/ω0).
const BEAM_MAX_FREQUENCY: f64 = 2000.0;

/// Sines a beam model keeps: at most `sines`, and none stiffer than [`BEAM_MAX_FREQUENCY`].
/// The bending stiffness makes the static tails converge fast (the model agrees to 1e-12 at
/// 40 sines for ξ = 5), while the eigen-solver's error, and for clamped ends the conditioning
/// of the reduced matrices, grow with the stiffest sine's k⁴/ξ².
fn beam_sines(xi: f64, sines: usize) -> usize {
    let freq = |k: usize| {
        let kp = k as f64 * PI / xi;
        k as f64 * (1.0 + kp * kp).sqrt()
    };
    (1..=sines)
        .take_while(|&k| freq(k) <= BEAM_MAX_FREQUENCY)
        .last()
        .unwrap_or(1)
        .max(20.min(sines))
}

fn assemble(system: &Closed<f64>, sines: usize) -> Assembled {
    let CableBlock {
        mass: cable_mass,
        stiff: cable_stiff,
        at_device,
        ..
    } = cable_block(system, sines);
    let cable_dofs = cable_mass.nrows();
    let has_mass = matches!(system.device, Device::Tmd { .. });
    let dofs = cable_dofs + usize::from(has_mass);
    let pi2 = PI * PI;
    let mut mass = DMatrix::<f64>::zeros(dofs, dofs);
    let mut stiff = DMatrix::<f64>::zeros(dofs, dofs);
    let mut damp = DMatrix::<f64>::zeros(dofs, dofs);
    mass.view_mut((0, 0), (cable_dofs, cable_dofs))
        .copy_from(&cable_mass);
    stiff
        .view_mut((0, 0), (cable_dofs, cable_dofs))
        .copy_from(&cable_stiff);
    // Intrinsic cable damping acts on the cable's mass: π²c̄·v_τ, the matrix c̄·M (the
    // device's mass is not the cable's).
    damp.view_mut((0, 0), (cable_dofs, cable_dofs))
        .copy_from(&(&cable_mass * system.intrinsic));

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
        // Its spring and dashpot in series need a massless internal coordinate; the
        // independent checks of this device are the system's transfer-matrix function.
        Device::SupportedViscous { .. } => {
            panic!("the Galerkin model has no dashpot on a series support")
        }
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
pub fn galerkin_roots(system: &Closed<f64>, sines: usize) -> Vec<Complex<f64>> {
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
    let eigen = state.complex_eigenvalues();
    let largest = eigen.iter().map(|z| z.im.abs()).fold(0.0, f64::max);
    let mut roots: Vec<Complex<f64>> = eigen
        .iter()
        .filter(|z| z.im >= -1e-12)
        .map(|z| Complex::new(z.re, z.im.max(0.0)))
        .collect();
    // The eigen-solver's absolute error grows like ε·ω_max², ω_max the stiffest coordinate's
    // frequency: polish when that is not negligible (the beam's k⁴ stiffness), keeping a
    // polished root only where it stays distinct from the others.
    if f64::EPSILON * largest * largest > POLISH_ABOVE {
        let assembled = Assembled { mass, damp, stiff };
        let polished: Vec<Complex<f64>> = roots
            .iter()
            .map(|&z| {
                if z.abs() < POLISH_BELOW {
                    polish(&assembled, z)
                } else {
                    z
                }
            })
            .collect();
        for i in 0..roots.len() {
            let clash = (0..roots.len()).any(|j| {
                j != i && (polished[j] - polished[i]).abs() < 1e-9 * polished[i].abs().max(1.0)
            });
            if !clash {
                roots[i] = polished[i];
            }
        }
    }
    roots.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    roots
}

/// Roots below this |S| are polished by [`polish`]...
const POLISH_BELOW: f64 = 40.0;
/// ... where the eigen-solver's expected error ε·ω_max² exceeds this.
const POLISH_ABOVE: f64 = 1e-11;

/// Newton steps on det(S²M + S·C + K) = 0 from a state-space eigenvalue: the eigen-solver's
/// error grows with the largest eigenvalue (for the beam, with the k⁴ of its stiffest sine),
/// the pencil's does not. The step is −1/tr(P⁻¹P′); a Newton run that does not converge
/// close by (within 1 % of |S|) is refused, keeping the eigenvalue.
fn polish(model: &Assembled, s: Complex<f64>) -> Complex<f64> {
    type Z = nalgebra::Complex<f64>;
    let n = model.mass.nrows();
    let start = Z::new(s.re, s.im);
    let mut z = start;
    let mut converged = false;
    for _ in 0..8 {
        let pencil = DMatrix::<Z>::from_fn(n, n, |i, j| {
            z * z * model.mass[(i, j)] + z * model.damp[(i, j)] + Z::from(model.stiff[(i, j)])
        });
        let slope = DMatrix::<Z>::from_fn(n, n, |i, j| {
            z * (2.0 * model.mass[(i, j)]) + Z::from(model.damp[(i, j)])
        });
        let Some(x) = pencil.lu().solve(&slope) else {
            converged = true; // exactly singular: z is the root
            break;
        };
        let trace = x.trace();
        if trace.norm() == 0.0 || !trace.is_finite() {
            break;
        }
        let step = -Z::new(1.0, 0.0) / trace;
        z += step;
        if step.norm() < 1e-13 * z.norm().max(1.0) {
            converged = true;
            break;
        }
    }
    if converged && (z - start).norm() < 1e-2 * start.norm().max(1.0) && z.is_finite() {
        Complex::new(z.re, z.im.max(0.0))
    } else {
        s
    }
}

/// Mid-span displacement per unit uniform load (units fL²/T) at ω/ω0 = `freq` from the
/// Galerkin model, with cable damping c̄ acting on the cable's mass: the independent check of
/// the closed-form response in `forced`.
pub fn galerkin_midspan_response(
    system: &Closed<f64>,
    freq: f64,
    cable_damping: f64,
    sines: usize,
) -> Complex<f64> {
    type Z = nalgebra::Complex<f64>;
    let Assembled { mass, damp, stiff } = assemble(system, sines);
    let block = cable_block(system, sines);
    let dofs = mass.nrows();
    let cable_dofs = block.integral.len();
    let s = Z::new(0.0, freq);
    let dynamic = DMatrix::<Z>::from_fn(dofs, dofs, |i, j| {
        let cable = if i < cable_dofs && j < cable_dofs {
            cable_damping * mass[(i, j)]
        } else {
            0.0
        };
        s * s * mass[(i, j)] + s * (damp[(i, j)] + cable) + Z::from(stiff[(i, j)])
    });
    let load = nalgebra::DVector::<Z>::from_fn(dofs, |i, _| {
        Z::from(block.integral.get(i).copied().unwrap_or(0.0))
    });
    let q = dynamic
        .lu()
        .solve(&load)
        .expect("the dynamic stiffness is invertible off resonance");
    let v = block.expand(&q.as_slice()[..cable_dofs], 0.5);
    Complex::new(v.re, v.im)
}

/// |v(ξ)| / max|v| of the Galerkin mode nearest the root `s` (`sines` sine modes), for
/// cross-checking mode shapes: the eigenvector of (S²M + S·C + K)·q = 0 by inverse iteration,
/// expanded back into v(ξ) (Σ q_k sin(kπξ) plus the static shapes) and sampled on 1000 steps.
pub fn galerkin_mode_ratio(system: &Closed<f64>, s: Complex<f64>, sines: usize, xi: f64) -> f64 {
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

    let block = cable_block(system, sines);
    let cable = &q.as_slice()[..block.integral.len()];
    let shape = |x: f64| block.expand(cable, x);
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
        let sys = Closed::new(CableModel::Taut, Device::None, 0.3);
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
        let sys = Closed::new(CableModel::Sag { lambda2: 10.0 }, Device::None, 0.3);
        let roots = galerkin_roots(&sys, 80);
        let first = roots.iter().find(|z| z.im > 0.5).unwrap();
        assert!((first.im - 1.345125).abs() < 2e-6, "{first:?}");
    }
}

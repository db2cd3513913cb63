//! Roots of the bare cable (no device): S = j·Ω/π.
//!
//! Taut: Ω/π = n. Sagging: antisymmetric modes keep Ω/π = 2k; symmetric modes solve
//! Irvine's equation tan(Ω/2) = Ω/2 − (4/λ²)(Ω/2)³ (docs/model.md §3). Tensioned beam (docs/model.md
//! §10): hinged, Ω/π = n·√(1 + (nπ/ξ)²); clamped, the n-th root of the beam's t_D on the
//! imaginary axis, which lies between the n-th and (n+1)-th hinged ones.

use super::beam::{Ends, beam_terms};
use super::characteristic::{CableModel, sag_weights};
use super::complex::Complex;

/// Symmetry of a bare-cable mode about mid-span.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Symmetry {
    /// Odd mode number on the taut cable; Irvine's roots on the sagging one.
    Symmetric,
    /// Even mode number; unaffected by sag.
    Antisymmetric,
}

/// One bare-cable mode: S = j·`freq`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BareMode {
    /// Im S = Ω/π, the frequency over ω0.
    pub freq: f64,
    /// Its symmetry.
    pub symmetry: Symmetry,
}

/// The k-th (k ≥ 1) symmetric root of Irvine's equation, as Ω/π.
///
/// With w = Ω/2 the equation is h(w) = c2·(w cos w − sin w) − c1·4w³ cos w = 0 (the
/// λ²-weighted form that also covers λ² = ∞); its k-th root lies in [(k − ½)π, (k + ½)π).
pub fn irvine_symmetric_root(lambda2: f64, k: usize) -> f64 {
    use std::f64::consts::PI;
    let (c1, c2) = sag_weights(lambda2);
    if c2 == 0.0 {
        return (2 * k - 1) as f64;
    }
    let h = |w: f64| c2 * (w * w.cos() - w.sin()) - c1 * 4.0 * w * w * w * w.cos();
    let lo = (k as f64 - 0.5) * PI;
    let hi = (k as f64 + 0.5) * PI;
    let h_lo = h(lo);
    if h_lo == 0.0 {
        return 2.0 * lo / PI;
    }
    2.0 * crate::numerics::sign_change(h, lo, hi, h_lo, 4.0 * f64::EPSILON) / PI
}

/// Bare mode n (≥ 1) of the tensioned beam with ξ = `xi`, as Ω/π.
pub fn beam_frequency(xi: f64, ends: Ends, n: usize) -> f64 {
    let hinged = |n: usize| {
        let k = n as f64 * std::f64::consts::PI / xi;
        n as f64 * (1.0 + k * k).sqrt()
    };
    match ends {
        Ends::Hinged => hinged(n),
        Ends::Clamped => {
            // t_D is real on the imaginary axis (up to rounding); its n-th sign change lies in
            // (hinged n, hinged n + 1): clamping stiffens every mode, by less than a mode.
            let td = |y: f64| beam_terms(Complex::imag(y), 0.5, xi, ends).td.re;
            let (lo, hi) = (hinged(n), hinged(n + 1));
            let samples = 64;
            let mut a = lo;
            let mut fa = td(a);
            for k in 1..=samples {
                let b = lo + (hi - lo) * k as f64 / samples as f64;
                let fb = td(b);
                if fa == 0.0 {
                    return a;
                }
                if (fa > 0.0) != (fb > 0.0) {
                    return bisect(td, a, b, fa);
                }
                a = b;
                fa = fb;
            }
            unreachable!(
                "the clamped beam's mode {n} lies between the hinged modes {n} and {}",
                n + 1
            )
        }
    }
}

/// Frequency (Ω/π) of mode n (≥ 1) of the cable pinned at r1 = `position`: the n-th root of
/// t_N on the imaginary axis (an infinitely stiff device makes F = D·t_D + N·t_N vanish with
/// t_N). Pinning one point raises each frequency by at most one mode (Rayleigh), so the root
/// lies in [ω₀,n, ω₀,n+1]; it is ω₀,n itself when the point is a node of mode n.
pub fn pinned_frequency(model: &CableModel<f64>, position: f64, n: usize) -> f64 {
    let bare = bare_modes(model, n + 1);
    let (lo, hi) = (bare[n - 1].freq, bare[n].freq);
    let system = super::characteristic::Closed::new(*model, super::device::Device::None, position);
    // t_N is real (taut) or imaginary (sag, beam) on the axis: the sum of its parts changes
    // sign where it does.
    let tn = |y: f64| {
        let t = system.terms(Complex::imag(y)).tn;
        t.re + t.im
    };
    let samples = 256;
    let first = tn(lo);
    let scale = (0..=samples)
        .map(|k| tn(lo + (hi - lo) * k as f64 / samples as f64).abs())
        .fold(0.0, f64::max);
    if first.abs() <= 1e-9 * scale {
        return lo;
    }
    let mut a = lo;
    let mut fa = first;
    for k in 1..=samples {
        let b = lo + (hi - lo) * k as f64 / samples as f64;
        let fb = tn(b);
        if (fa > 0.0) != (fb > 0.0) {
            return bisect(tn, a, b, fa);
        }
        a = b;
        fa = fb;
    }
    hi
}

/// The Main–Krenk estimate of the best damping a grounded dashpot at `position` can give mode
/// n: ζ_max ≈ (ω∞ − ω₀)/(2ω₀), ω∞ the frequency with the damper point pinned (Main & Krenk
/// 2005; docs/model.md §10 for the beam).
pub fn main_krenk_zeta(model: &CableModel<f64>, position: f64, n: usize) -> f64 {
    let bare = bare_modes(model, n)[n - 1].freq;
    (pinned_frequency(model, position, n) - bare) / (2.0 * bare)
}

/// A sign change of `f` in [a, b] (f(a) = `fa`), to full precision.
pub fn bisect(f: impl Fn(f64) -> f64, a: f64, b: f64, fa: f64) -> f64 {
    crate::numerics::sign_change(f, a, b, fa, 2.0 * f64::EPSILON)
}

/// The lowest `count` bare-cable modes of a model, by increasing frequency.
pub fn bare_modes(model: &CableModel<f64>, count: usize) -> Vec<BareMode> {
    let mut out = Vec::with_capacity(count + 2);
    match *model {
        CableModel::Taut => {
            for n in 1..=count {
                let symmetry = if n % 2 == 1 {
                    Symmetry::Symmetric
                } else {
                    Symmetry::Antisymmetric
                };
                out.push(BareMode {
                    freq: n as f64,
                    symmetry,
                });
            }
        }
        CableModel::Beam { xi, ends } => {
            for n in 1..=count {
                let symmetry = if n % 2 == 1 {
                    Symmetry::Symmetric
                } else {
                    Symmetry::Antisymmetric
                };
                out.push(BareMode {
                    freq: beam_frequency(xi, ends, n),
                    symmetry,
                });
            }
        }
        CableModel::Sag { lambda2 } => {
            // Both families up to `count` each, merged, then cut.
            for k in 1..=count {
                out.push(BareMode {
                    freq: 2.0 * k as f64,
                    symmetry: Symmetry::Antisymmetric,
                });
                out.push(BareMode {
                    freq: irvine_symmetric_root(lambda2, k),
                    symmetry: Symmetry::Symmetric,
                });
            }
            out.sort_by(|a, b| a.freq.total_cmp(&b.freq));
            out.truncate(count);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn irvine_roots_match_the_published_values() {
        // docs/model.md §8.
        let cases = [
            (1.0, 1.040200),
            (10.0, 1.345125),
            (4.0 * std::f64::consts::PI.powi(2), 2.000000),
            (0.012, 1.000493),
        ];
        for (lambda2, expected) in cases {
            let got = irvine_symmetric_root(lambda2, 1);
            assert!(
                (got - expected).abs() < 5e-7,
                "λ²={lambda2}: {got} vs {expected}"
            );
        }
    }

    #[test]
    fn inextensible_limit_is_the_root_of_tan_w_equals_w() {
        // λ² → ∞: tan(Ω/2) = Ω/2, first root Ω/2 = 4.493409457909064. docs/model.md §8 quotes
        // 2.860582, 1.1e-5 below the exact 2.8605933 (a rounded or finite-λ² value).
        let exact = 2.0 * 4.493409457909064 / std::f64::consts::PI;
        let got = irvine_symmetric_root(f64::INFINITY, 1);
        assert!((got - exact).abs() < 1e-12, "{got}");
        assert!((got - 2.860582).abs() < 2e-5);
        // Large finite λ² approaches it from below.
        assert!(irvine_symmetric_root(1e6, 1) < got);
        assert!((irvine_symmetric_root(1e6, 1) - got).abs() < 1e-4);
    }

    #[test]
    fn irvine_roots_satisfy_the_tangent_form() {
        for lambda2 in [0.3, 5.0, 100.0] {
            for k in 1..=6 {
                let omega = irvine_symmetric_root(lambda2, k) * std::f64::consts::PI;
                let w = omega / 2.0;
                let residual = w.tan() - (w - 4.0 / lambda2 * w.powi(3));
                assert!(
                    residual.abs() < 1e-7 * (1.0 + w.powi(3)),
                    "λ²={lambda2}, k={k}"
                );
            }
        }
    }

    #[test]
    fn first_crossover_is_at_four_pi_squared() {
        let x = 4.0 * std::f64::consts::PI.powi(2);
        assert!(irvine_symmetric_root(x * 0.99, 1) < 2.0);
        assert!(irvine_symmetric_root(x * 1.01, 1) > 2.0);
    }

    #[test]
    fn taut_and_sag_mode_lists_are_ordered() {
        let taut = bare_modes(&CableModel::Taut, 5);
        assert_eq!(
            taut.iter().map(|m| m.freq).collect::<Vec<_>>(),
            vec![1.0, 2.0, 3.0, 4.0, 5.0]
        );
        let sag = bare_modes(&CableModel::Sag { lambda2: 100.0 }, 4);
        // Beyond the first crossover the antisymmetric mode 2j comes first.
        assert_eq!(sag[0].symmetry, Symmetry::Antisymmetric);
        assert!(sag.windows(2).all(|w| w[0].freq <= w[1].freq));
    }
}

#[cfg(test)]
mod beam_tests {
    use super::*;
    use crate::model::beam_field::determinant;

    #[test]
    fn the_clamped_beam_s_first_mode_follows_its_expansion() {
        // ω₁/ω₀ = 1 + 2/ξ + (4 + π²/2)/ξ² + O(ξ⁻³): the remainder times ξ³ stays bounded.
        let pi2 = std::f64::consts::PI.powi(2);
        let mut scaled = Vec::new();
        for xi in [100.0, 300.0, 1000.0, 3000.0] {
            let f = beam_frequency(xi, Ends::Clamped, 1);
            let expansion = 1.0 + 2.0 / xi + (4.0 + pi2 / 2.0) / (xi * xi);
            scaled.push((f - expansion) * xi.powi(3));
        }
        for w in scaled.windows(2) {
            assert!(
                w[0].abs() < 60.0 && (w[1] - w[0]).abs() < 0.1 * w[0].abs(),
                "{scaled:?}"
            );
        }
    }

    #[test]
    fn bare_beam_modes_are_roots_of_the_boundary_value_problem() {
        // The determinant of the 8×8 problem (an independent formulation) changes sign across
        // each bare frequency on the imaginary axis, and the hinged ones are n√(1 + (nπ/ξ)²).
        for ends in Ends::ALL {
            for xi in [5.0, 30.0, 400.0] {
                let modes = bare_modes(&CableModel::Beam { xi, ends }, 6);
                for (n, m) in modes.iter().enumerate() {
                    if ends == Ends::Hinged {
                        let k = (n + 1) as f64 * std::f64::consts::PI / xi;
                        assert!((m.freq - (n + 1) as f64 * (1.0 + k * k).sqrt()).abs() < 1e-12);
                    }
                    let det =
                        |y: f64| determinant(Complex::imag(y), Complex::zero(), 0.37, xi, ends);
                    let h = 1e-7 * m.freq;
                    let (lo, hi) = (det(m.freq - h), det(m.freq + h));
                    // The determinant's phase is constant along the axis; compare along it.
                    let along = lo.conj().scale(1.0 / lo.abs());
                    assert!(
                        (lo * along).re * (hi * along).re < 0.0,
                        "{ends:?} ξ {xi} mode {}: {lo:?} {hi:?}",
                        n + 1
                    );
                }
                assert!(modes.windows(2).all(|w| w[0].freq < w[1].freq));
            }
        }
    }
}

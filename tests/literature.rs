//! The physics against published numbers (docs/model.md §8 and the dissertation's tables).

use crate::common::{sag, taut, tmd, verified, zeta};
use cabledamp::model::{Complex, Device, irvine_symmetric_root};
use cabledamp::roots::{Label, solve_modes};
use std::f64::consts::PI;

#[test]
fn bare_taut_cable_roots_are_j_n() {
    for r1 in [0.02, 0.3, 0.5] {
        let sp = verified(&taut(Device::None, r1), 8);
        assert!(sp.damper().is_none());
        for n in 1..=8 {
            let s = sp.cable(n).unwrap().s.unwrap();
            assert!(
                (s - Complex::imag(n as f64)).abs() < 1e-12,
                "r1={r1} n={n}: {s:?}"
            );
        }
    }
}

#[test]
fn bare_sagging_cable_has_irvine_symmetric_and_2k_antisymmetric_roots() {
    for lambda2 in [1.0, 10.0, 100.0] {
        let sp = verified(&sag(lambda2, Device::None, 0.37), 6);
        let mut expected: Vec<f64> = (1..=4).map(|k| 2.0 * k as f64).collect();
        expected.extend((1..=4).map(|k| irvine_symmetric_root(lambda2, k)));
        expected.sort_by(f64::total_cmp);
        for n in 1..=6 {
            let s = sp.cable(n).unwrap().s.unwrap();
            assert!(s.re.abs() < 1e-12);
            assert!(
                (s.im - expected[n - 1]).abs() < 1e-10,
                "λ²={lambda2} n={n}: {s:?}"
            );
        }
    }
    // λ² = 1: the first symmetric root is 1.040200 (docs/model.md §8), found by the 2-D solver too.
    let sp = verified(&sag(1.0, Device::None, 0.37), 2);
    assert!((sp.cable(1).unwrap().s.unwrap().im - 1.040200).abs() < 5e-7);
}

#[test]
fn first_crossover_swaps_the_first_two_modes_at_four_pi_squared() {
    let x = 4.0 * PI * PI;
    let below = verified(&sag(0.98 * x, Device::None, 0.3), 2);
    let above = verified(&sag(1.02 * x, Device::None, 0.3), 2);
    let at = verified(&sag(x, Device::None, 0.3), 2);
    assert!(below.cable(1).unwrap().s.unwrap().im < 2.0);
    assert!((below.cable(2).unwrap().s.unwrap().im - 2.0).abs() < 1e-12);
    assert!((above.cable(1).unwrap().s.unwrap().im - 2.0).abs() < 1e-12);
    assert!(above.cable(2).unwrap().s.unwrap().im > 2.0);
    // At the crossover the root 2j is double, and both modes are reported there.
    for n in [1, 2] {
        assert!(
            (at.cable(n).unwrap().s.unwrap().im - 2.0).abs() < 1e-6,
            "{:?}",
            at.modes
        );
    }
}

/// Krenk (2000): ζ_n ≈ r1·κ/(1 + κ²), κ = 2π²·n·r1·ξ_v.
fn krenk(r1: f64, n: usize, xi: f64) -> f64 {
    let kappa = 2.0 * PI * PI * n as f64 * r1 * xi;
    r1 * kappa / (1.0 + kappa * kappa)
}

#[test]
fn viscous_damper_near_the_anchorage_follows_krenks_asymptote() {
    // Within 2 % for r1 ≤ 0.01; at r1 = 0.02 within 1.4·r1 (2.1–2.7 % near κ = 1).
    for r1 in [0.005, 0.01, 0.02] {
        for n in 1..=3 {
            for kappa in [0.3, 1.0, 3.0] {
                let xi = kappa / (2.0 * PI * PI * n as f64 * r1);
                let sp = verified(&taut(Device::Viscous { coef: xi }, r1), 3);
                let exact = zeta(&sp, n);
                let asymptote = krenk(r1, n, xi);
                let rel = (exact - asymptote).abs() / asymptote;
                // The asymptote is first order in r1: its own error is about r1 (docs/model.md's
                // maximum 0.5106 at r1 = 0.02 is 2.1 % above its 0.5).
                let bound = if r1 <= 0.01 { 0.02 } else { 1.4 * r1 };
                assert!(
                    rel < bound,
                    "r1={r1} n={n} κ={kappa}: {exact} vs {asymptote} ({rel})"
                );
            }
        }
    }
}

/// max over ξ_v of ζ_1/r1, by golden section in log ξ_v.
fn max_first_mode_damping_over_position(r1: f64) -> f64 {
    let f = |log_xi: f64| {
        zeta(
            &verified(&taut(Device::Viscous { coef: log_xi.exp() }, r1), 1),
            1,
        ) / r1
    };
    let centre = (1.0 / (2.0 * PI * PI * r1)).ln();
    let (mut a, mut b) = (centre - 1.0, centre + 1.0);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..60 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    fc.max(fd)
}

#[test]
fn viscous_damper_maxima_match_model_section_8() {
    assert!((max_first_mode_damping_over_position(0.01) - 0.5051).abs() < 1e-4);
    assert!((max_first_mode_damping_over_position(0.02) - 0.5106).abs() < 1e-4);
}

#[test]
fn sag_reduces_an_end_damper_to_nothing_at_the_first_crossover() {
    let xi = 1.0 / (2.0 * PI * PI * 0.02);
    let first = |lambda2: f64| {
        zeta(
            &verified(&sag(lambda2, Device::Viscous { coef: xi }, 0.02), 2),
            1,
        )
    };
    let z0 = zeta(&verified(&taut(Device::Viscous { coef: xi }, 0.02), 2), 1);
    let z10 = first(10.0);
    let z30 = first(30.0);
    let z_cross = first(4.0 * PI * PI);
    assert!(
        z0 > z10 && z10 > z30 && z30 > z_cross,
        "{z0} {z10} {z30} {z_cross}"
    );
    assert!(z_cross < 1e-6, "{z_cross}");
}

#[test]
fn mid_span_tmd_roots_at_eta_0_1_match_chapter_5() {
    // docs/model.md §8: μ = 0.05, ν = 1, η = 0.1, r1 = 0.5.
    let sp = verified(&taut(tmd(0.05, 1.0, 0.1), 0.5), 5);
    let cable1 = sp.cable(1).unwrap().s.unwrap();
    let damper = sp.damper().unwrap().s.unwrap();
    assert!(
        (cable1 - Complex::new(-0.073797, 1.151713)).abs() < 1e-6,
        "{cable1:?}"
    );
    assert!(
        (damper - Complex::new(-0.030764, 0.855759)).abs() < 1e-6,
        "{damper:?}"
    );
    assert!((zeta(&sp, 1) * 100.0 - 6.394).abs() < 5e-4);
    assert!((zeta(&sp, 3) * 100.0 - 0.413).abs() < 5e-4);
    assert!(zeta(&sp, 2).abs() < 1e-12 && zeta(&sp, 4).abs() < 1e-12);
}

#[test]
fn undamped_limits_of_the_mid_span_tmd() {
    // η → 0: two undamped roots around the first mode.
    let sp = verified(&taut(tmd(0.05, 1.0, 0.0), 0.5), 3);
    let mut ims: Vec<f64> = sp
        .modes
        .iter()
        .filter_map(|m| m.s)
        .map(|s| s.im)
        .filter(|&y| y < 1.5)
        .collect();
    ims.sort_by(f64::total_cmp);
    assert_eq!(ims.len(), 2);
    // Roots of 2·cot(πφ/2) = μπφ/(1 − φ²) (dissertation 5-23), by mpmath: 0.8498555117 and
    // 1.1621454968. docs/model.md §8 prints the second as 1.162150, i.e. 1.16215 to five decimals.
    assert!((ims[0] - 0.849855511697548).abs() < 1e-9, "{ims:?}");
    assert!((ims[1] - 1.162145496773263).abs() < 1e-9, "{ims:?}");
    assert!((ims[0] - 0.849856).abs() < 1e-6 && (ims[1] - 1.16215).abs() < 5e-6);
    assert!(sp.modes.iter().all(|m| m.s.unwrap().re.abs() < 1e-12));
    // η → ∞: the mass is rigidly attached, one undamped root at 0.952465.
    let sp = verified(&taut(tmd(0.05, 1.0, 1e4), 0.5), 3);
    let first = sp.cable(1).unwrap().s.unwrap();
    assert!(
        (first.im - 0.952465).abs() < 2e-6 && first.re.abs() < 1e-4,
        "{first:?}"
    );
    assert!(
        sp.modes
            .iter()
            .filter(|m| m.label == Label::Damper)
            .all(|m| m.s.unwrap().im == 0.0)
    );
}

#[test]
fn over_damping_sets_in_at_eta_0_96325() {
    let overdamped = |eta: f64| {
        let sp = verified(&taut(tmd(0.05, 1.0, eta), 0.5), 2);
        sp.modes.iter().any(|m| m.s.is_some_and(|s| s.im == 0.0))
    };
    assert!(!overdamped(0.5) && overdamped(1.5));
    let (mut lo, mut hi) = (0.5, 1.5);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if overdamped(mid) { hi = mid } else { lo = mid }
    }
    assert!(
        (0.5 * (lo + hi) - 0.96325).abs() < 5e-5,
        "threshold {}",
        0.5 * (lo + hi)
    );
}

#[test]
fn table_5_4_reproduces_under_the_amplitude_ratio_rule() {
    // (position, ν, μ) → ζ1, ζ2, ζ3 in percent, η = 0.1.
    let rows = [
        (0.5, 1.0, 0.05, [6.39, 0.0, 0.40]),
        (0.5, 1.0, 0.20, [7.23, 0.0, 1.58]),
        (0.25, 2.0, 0.05, [0.08, 5.50, 1.05]),
        (0.25, 2.0, 0.20, [0.26, 3.56, 3.53]),
    ];
    for (r1, nu, mu, expected) in rows {
        let sp = verified(&taut(tmd(mu, nu, 0.1), r1), 3);
        for n in 1..=3 {
            let got = zeta(&sp, n) * 100.0;
            assert!(
                (got - expected[n - 1]).abs() <= 0.05,
                "r1={r1} μ={mu} mode {n}: {got:.3} % vs {} %",
                expected[n - 1]
            );
        }
    }
}

#[test]
fn unverifiable_configurations_are_reported_not_hidden() {
    // A band edge cannot be placed inside a root: with ν = 1.5 exactly between modes 1 and 2
    // and no damping, the damper root sits near the edge; the solver must still either verify
    // or say it could not.
    // "Verified" is checked against the independent Galerkin model: every root found has a
    // twin and none in the region is missing. "Not verified" must show on a mode.
    let system = taut(tmd(0.3, 1.5, 0.0), 0.5);
    let sp = solve_modes(&system, 3);
    if sp.verified {
        assert!(
            sp.modes
                .iter()
                .all(|m| m.status == cabledamp::roots::ModeStatus::Ok)
        );
        if let Err(e) = crate::common::galerkin_agrees(&system, &sp, 1e-6) {
            panic!("called verified, but {e}");
        }
    } else {
        assert!(
            sp.modes
                .iter()
                .any(|m| m.status != cabledamp::roots::ModeStatus::Ok)
        );
    }
}

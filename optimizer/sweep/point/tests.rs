//! Unit tests of `sweep/point` (moved beside it: over 300 lines).

use super::*;
use crate::model::{CableModel, bare_modes};
use crate::roots::{Label, solve_modes};

fn bare(model: &CableModel<f64>, modes: usize) -> Vec<f64> {
    bare_modes(model, modes + 1)
        .iter()
        .map(|m| m.freq)
        .collect()
}

/// Asserts that the point solver's cable modes of `sys` agree to 1e-9 with the verified
/// solver's on `system`, the same devices in the transfer-matrix form; returns the
/// point's modes and that spectrum.
fn assert_point_matches_system(
    sys: &Closed<f64>,
    system: &crate::model::system::System,
    bare: &[f64],
    modes: usize,
) -> (PointModes<f64>, crate::roots::Spectrum) {
    let reference = solve_modes(system, modes);
    assert!(reference.verified, "{sys:?}");
    let got = label_point(
        sys,
        &solve_point(sys, bare, modes, None, &point_options()),
        modes,
    );
    assert_eq!(got.status, STATUS_OK, "{sys:?}");
    for n in 1..=modes {
        let z = reference.cable(n).unwrap().zeta().unwrap();
        assert!(
            (got.zeta[n] - z).abs() < 1e-9,
            "{sys:?} mode {n}: {} vs {z}",
            got.zeta[n]
        );
    }
    (got, reference)
}

/// Asserts that the point solver's modes of `sys` are complete and agree with the
/// verified solver's, cable modes and the damper mode, within `tol`. Returns the damper
/// mode's ζ.
fn assert_agrees_with_verified(sys: &Closed<f64>, bare: &[f64], modes: usize, tol: f64) -> f64 {
    let roots = solve_point(sys, bare, modes, None, &point_options());
    let got = label_point(sys, &roots, modes);
    let reference = solve_modes(sys, modes);
    assert!(reference.verified, "{sys:?}");
    assert_eq!(got.status, STATUS_OK, "{sys:?}");
    for n in 1..=modes {
        let z = reference.cable(n).unwrap().zeta().unwrap();
        assert!(
            (got.zeta[n] - z).abs() < tol,
            "{sys:?} mode {n}: {} vs {z}",
            got.zeta[n]
        );
    }
    let damper = reference.modes.iter().find(|m| m.label == Label::Damper);
    let z = damper.unwrap().zeta().unwrap();
    assert!(
        (got.zeta[0] - z).abs() < tol,
        "{sys:?} damper: {} vs {z}",
        got.zeta[0]
    );
    z
}

/// A mid-span TMD tuned high, between even modes: its damper seed lands on an even mode
/// (exact, untouched by the device) and the odd mode it pushed down has no seed of its
/// own; the retry either side of the seed finds it (Fig. 5-5's stiff end, modes 1–7).
#[test]
fn a_tmd_tuned_beside_an_even_mode_leaves_no_mode_missing() {
    let bare = bare(&CableModel::Taut, 7);
    // Without PAIR_NODE, 17 of 61 tunings from 3 to 9 lost mode 7 here. Known still: above
    // ν ≈ 8 the damper root lies beyond the slots and the exact mode 8 takes its label,
    // and at r1 = 0.25 tunings 5.3–6.1 lose a mode (the sweep's best points are
    // re-verified in any case).
    for nu in [5.6, 6.0, 6.95, 7.5, 7.9, 8.4, 8.9] {
        let sys = Closed::new(
            CableModel::Taut,
            Device::Tmd {
                mass_ratio: 0.05,
                freq_ratio: nu,
                damping_ratio: 0.1 / nu.sqrt(),
            },
            0.5,
        );
        let got = label_point(
            &sys,
            &solve_point(&sys, &bare, 7, None, &point_options()),
            7,
        );
        let reference = solve_modes(&sys, 7);
        assert_eq!(got.status, STATUS_OK, "ν = {nu}");
        for n in 1..=7 {
            let z = reference.cable(n).unwrap().zeta().unwrap();
            assert!(
                (got.zeta[n] - z).abs() < 1e-9,
                "ν = {nu}, mode {n}: {} vs {z}",
                got.zeta[n]
            );
        }
    }
}

/// The point solver against the verified solver on a spread of configurations.
#[test]
fn point_solver_agrees_with_the_verified_solver() {
    let modes = 5;
    let mut checked = 0;
    for &lambda2 in &[0.0, 0.5, 3.0] {
        let model = CableModel::from_lambda2(lambda2);
        let b = bare(&model, modes);
        for &r1 in &[0.03, 0.2, 0.5] {
            for &nu in &[0.8, 1.0, 1.9] {
                for &eta in &[0.02, 0.15, 0.6, 0.99] {
                    let dev = Device::Tmd {
                        mass_ratio: 0.03,
                        freq_ratio: nu,
                        damping_ratio: eta,
                    };
                    let sys = Closed::new(model, dev, r1);
                    assert_agrees_with_verified(&sys, &b, modes, 1e-9);
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 108);
}

/// A TMD beside an anchorage dashpot (and a dashpot at the far end beside one at the
/// anchorage): the point solver on the pair's closed form against the verified solver on
/// the several-device transfer-matrix function of the same system (model::system), an
/// independent form of F, with its own labels.
#[test]
fn pair_points_agree_with_the_verified_system_solver() {
    use crate::model::Dashpot;
    use crate::model::network::Network;
    use crate::model::system::System;
    let modes = 5;
    let mut checked = 0;
    for &lambda2 in &[0.0, 0.8, 4.0] {
        let model = CableModel::from_lambda2(lambda2);
        let b = bare(&model, modes);
        for &(rv, xi) in &[(0.02, 0.3), (0.02, 1.5), (0.04, 8.0), (0.97, 1.0)] {
            for &r1 in &[0.1, 0.3, 0.5] {
                for &(nu, eta) in &[(0.95, 0.05), (1.0, 0.2), (1.9, 0.4), (1.05, 0.9)] {
                    let (mu, dashpot) = (
                        0.02,
                        Dashpot {
                            position: rv,
                            coef: xi,
                        },
                    );
                    let dev = Device::Tmd {
                        mass_ratio: mu,
                        freq_ratio: nu,
                        damping_ratio: eta,
                    };
                    let sys = Closed::new(model, dev, r1).with_dashpot(dashpot).unwrap();
                    let system = System::new(
                        lambda2,
                        0.0,
                        vec![(r1, Network::tmd(mu, nu, eta)), (rv, Network::Dashpot(xi))],
                    )
                    .unwrap();
                    let (got, reference) = assert_point_matches_system(&sys, &system, &b, modes);
                    let damper = reference.damper().and_then(|m| m.zeta()).unwrap();
                    assert!(
                        (got.zeta[0] - damper).abs() < 1e-9,
                        "{sys:?} damper: {} vs {damper}",
                        got.zeta[0]
                    );
                    checked += 1;
                }
            }
        }
        // Dashpots at both ends of the cable (no damper mode).
        for &(r1, xi1, xi2) in &[(0.98, 1.0, 1.0), (0.95, 0.3, 3.0), (0.5, 0.05, 1.0)] {
            let dashpot = Dashpot {
                position: 0.02,
                coef: xi2,
            };
            let sys = Closed::new(model, Device::Viscous { coef: xi1 }, r1)
                .with_dashpot(dashpot)
                .unwrap();
            let system = System::new(
                lambda2,
                0.0,
                vec![(r1, Network::Dashpot(xi1)), (0.02, Network::Dashpot(xi2))],
            )
            .unwrap();
            assert_point_matches_system(&sys, &system, &b, modes);
            checked += 1;
        }
    }
    assert_eq!(checked, 3 * (4 * 3 * 4 + 3));
}

/// A dashpot on a flexible support (series(c, k_s)): the point solver on the one-device
/// (T)/(S) with the series N/D against the verified solver on the system's
/// transfer-matrix function of the network, both ends, soft and stiff supports.
#[test]
fn supported_viscous_points_agree_with_the_verified_system_solver() {
    use crate::model::network::Network;
    use crate::model::system::System;
    let modes = 5;
    for &lambda2 in &[0.0, 1.5] {
        let model = CableModel::from_lambda2(lambda2);
        let b = bare(&model, modes);
        for &(r1, xi, k) in &[
            (0.02, 1.0, 50.0),
            (0.02, 3.0, 5.0),
            (0.05, 0.4, 1e4),
            (0.97, 2.0, 20.0),
        ] {
            let sys = Closed::new(
                model,
                Device::SupportedViscous {
                    coef: xi,
                    support: k,
                },
                r1,
            );
            let system = System::new(
                lambda2,
                0.0,
                vec![(r1, Network::viscous(xi, None, Some(k)))],
            )
            .unwrap();
            let (_, reference) = assert_point_matches_system(&sys, &system, &b, modes);
            // The verified solver on the one-device form proves the same spectrum.
            let own = solve_modes(&sys, modes);
            assert!(own.verified, "{sys:?}");
            for n in 1..=modes {
                let (x, y) = (
                    own.cable(n).unwrap().s.unwrap(),
                    reference.cable(n).unwrap().s.unwrap(),
                );
                assert!((x - y).abs() < 1e-9 * y.abs(), "{sys:?} mode {n}");
            }
        }
    }
}

#[test]
fn a_heavy_tmd_whose_damper_seed_fails_is_completed_not_failed() {
    // Three of the beam bench's 200 000 designs (ξ = 100 clamped): μ ≈ 0.1, ν ≈ 1.13–1.19,
    // η ≈ 0.88–0.90. The damper seed's Newton fails; the heavy completion finds the damper
    // root (ζ ≈ 0.95). The point is complete and agrees with the verified solver.
    let model = CableModel::Beam {
        xi: 100.0,
        ends: Ends::Clamped,
    };
    let modes = 5;
    let b = bare(&model, modes);
    for (r1, mu, nu, eta) in [
        (
            0.4887390029325513,
            0.09507820136852396,
            1.185923753665689,
            0.8855520163326847,
        ),
        (
            0.28087976539589443,
            0.09860703812316716,
            1.1253176930596285,
            0.8975924251538929,
        ),
        (
            0.45824046920821115,
            0.09934995112414467,
            1.161290322580645,
            0.8815745457481851,
        ),
    ] {
        let dev = Device::Tmd {
            mass_ratio: mu,
            freq_ratio: nu,
            damping_ratio: eta,
        };
        let sys = Closed::new(model, dev, r1);
        let damper_zeta = assert_agrees_with_verified(&sys, &b, modes, 1e-9);
        assert!(damper_zeta > 0.9, "{damper_zeta}");
    }
}

#[test]
fn beam_points_agree_with_the_verified_solver_down_to_xi_5() {
    // Small ξ puts the degenerate point S_b = −ξ/(2π) (−0.80 at ξ = 5) among the heavily
    // damped TMD roots, where the plain chains stop and the guarded fallback takes over.
    // Every point is complete and agrees with the verified solver, the damper mode too.
    let modes = 4;
    let mut checked = 0;
    for ends in Ends::ALL {
        for xi in [5.0, 12.0, 100.0] {
            let model = CableModel::Beam { xi, ends };
            let b = bare(&model, modes);
            for &r1 in &[0.05, 0.2, 0.5] {
                for &nu in &[0.9, 1.3] {
                    for &eta in &[0.05, 0.5, 1.5] {
                        let dev = Device::Tmd {
                            mass_ratio: 0.05,
                            freq_ratio: nu,
                            damping_ratio: eta,
                        };
                        let sys = Closed::new(model, dev, r1);
                        assert_agrees_with_verified(&sys, &b, modes, 1e-8);
                        checked += 1;
                    }
                }
            }
        }
    }
    assert_eq!(checked, 108);
}

#[test]
fn warm_start_gives_the_same_modes_in_fewer_iterations() {
    // On a sagging cable (plain bare-root cold seeds) and on a taut one (first-order seeds).
    for model in [CableModel::Sag { lambda2: 2.0 }, CableModel::Taut] {
        let modes = 5;
        let b = bare(&model, modes);
        let opts = point_options();
        let at = |eta: f64| {
            Closed::new(
                model,
                Device::Tmd {
                    mass_ratio: 0.02,
                    freq_ratio: 1.0,
                    damping_ratio: eta,
                },
                0.4,
            )
        };
        let p2 = solve_point(&at(0.100), &b, modes, None, &opts);
        let p1 = solve_point(&at(0.105), &b, modes, None, &opts);
        let cold = solve_point(&at(0.11), &b, modes, None, &opts);
        let warm = Warm {
            prev: &p1.roots,
            prev2: Some(&p2.roots),
        };
        let warm = solve_point(&at(0.11), &b, modes, Some(warm), &opts);
        let (lc, lw) = (
            label_point(&at(0.11), &cold, modes),
            label_point(&at(0.11), &warm, modes),
        );
        for k in 0..=modes {
            assert!((lc.zeta[k] - lw.zeta[k]).abs() < 1e-10);
        }
        assert!(
            warm.iterations < cold.iterations,
            "{model:?}: {} vs {}",
            warm.iterations,
            cold.iterations
        );
    }
}

#[test]
fn viscous_points_have_no_damper_mode() {
    let modes = 3;
    let b = bare(&CableModel::Taut, modes);
    let sys = Closed::new(CableModel::Taut, Device::Viscous { coef: 2.5 }, 0.02);
    let roots = solve_point(&sys, &b, modes, None, &point_options());
    let got = label_point(&sys, &roots, modes);
    assert_eq!(got.status, STATUS_OK);
    assert!(got.zeta[0].is_nan());
    // Mode 1 against the independent Galerkin model's root near j, and the Krenk
    // asymptote ζ ≈ r1·κ/(1 + κ²), κ = 2π²·r1·ξ_v (docs/model.md §8), within its O(r1) error.
    let galerkin = crate::model::galerkin::galerkin_roots(&sys, 160);
    let root = galerkin
        .iter()
        .min_by(|a, b| {
            (**a - Complex::imag(1.0))
                .abs()
                .total_cmp(&(**b - Complex::imag(1.0)).abs())
        })
        .unwrap();
    let zeta = -root.re / root.abs();
    assert!(
        (got.zeta[1] - zeta).abs() < 1e-7,
        "{} vs {zeta}",
        got.zeta[1]
    );
    let kappa = 2.0 * std::f64::consts::PI.powi(2) * 0.02 * 2.5;
    let krenk = 0.02 * kappa / (1.0 + kappa * kappa);
    assert!(
        (got.zeta[1] - krenk).abs() < 0.03 * krenk,
        "{} vs {krenk}",
        got.zeta[1]
    );
}

#[test]
fn objectives() {
    let mut modes = PointModes::<f64> {
        zeta: [f64::NAN; MAX_MODES + 1],
        freq: [1.0; MAX_MODES + 1],
        status: STATUS_OK,
    };
    modes.zeta[0] = 0.04;
    modes.zeta[1] = 0.03;
    modes.zeta[2] = 0.01;
    // The kernels' form agrees with the one definition, Objective::term.
    let by_mode = |m: usize| Some(modes.zeta[m]).filter(|z| z.is_finite());
    let mut min = Objective::max_min(vec![0, 1]);
    for weights in [vec![1.0, 1.0], vec![0.5, 2.0], vec![2.0, 0.25]] {
        min.weights = weights;
        let kernel = objective_value(&modes, true, &kernel_weights(&min));
        assert_eq!(kernel, min.term_by_mode(by_mode), "{min:?}");
    }
    let weighted = Objective::weighted(&[(1, 2.0), (2, 1.0)]);
    let kernel = objective_value(&modes, false, &kernel_weights(&weighted));
    assert!((kernel - 0.07).abs() < 1e-15);
    assert_eq!(kernel, weighted.term_by_mode(by_mode));
    let missing = Objective::max_min(vec![3]);
    assert_eq!(
        objective_value(&modes, true, &kernel_weights(&missing)),
        f64::NEG_INFINITY
    );
    assert_eq!(missing.term_by_mode(by_mode), f64::NEG_INFINITY);
}

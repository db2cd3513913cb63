//! The root finder against an independent Galerkin state-space model (no transcendental
//! equation involved).

use crate::common::{galerkin_agrees, sag, taut, tmd, verified};
use cabledamp::model::{Closed, Device};

fn check(system: &Closed<f64>) {
    let spectrum = verified(system, 5);
    if let Err(e) = galerkin_agrees(system, &spectrum, 1e-6) {
        panic!("{system:?}: {e}");
    }
}

#[test]
fn taut_cable_with_each_device() {
    check(&taut(tmd(0.05, 1.0, 0.1), 0.5));
    check(&taut(tmd(0.02, 2.0, 0.3), 0.25));
    check(&taut(Device::Viscous { coef: 2.5 }, 0.02));
    check(&taut(
        Device::SpringDashpot {
            stiffness: 4.0,
            coef: 0.2,
        },
        0.1,
    ));
}

#[test]
fn sagging_cable_with_each_device() {
    check(&sag(1.0, tmd(0.02, 1.0, 0.1), 0.25));
    check(&sag(30.0, tmd(0.05, 1.3, 0.15), 0.4));
    check(&sag(30.0, Device::Viscous { coef: 0.5 }, 0.1));
    check(&sag(
        5.0,
        Device::SpringDashpot {
            stiffness: 5.0,
            coef: 0.3,
        },
        0.3,
    ));
}

#[test]
fn intrinsic_cable_damping_with_each_device() {
    // c̄ = 0.02 (ζ1 = 1 % of the bare string): the one-device solver's transfer-matrix terms
    // against the Galerkin model with the damping matrix c̄·M on the cable.
    for system in [
        taut(tmd(0.02, 1.0, 0.1), 0.5),
        taut(Device::Viscous { coef: 2.5 }, 0.02),
        sag(1.0, tmd(0.02, 1.0, 0.1), 0.25),
        sag(
            5.0,
            Device::SpringDashpot {
                stiffness: 5.0,
                coef: 0.3,
            },
            0.3,
        ),
    ] {
        check(&system.with_intrinsic(0.02));
    }
    // The bare string: ζ_n = c̄/(2n) exactly, the trivial root gone.
    let bare = taut(Device::None, 0.5).with_intrinsic(0.02);
    let sp = verified(&bare, 3);
    assert_eq!(sp.zero_multiplicity, 0);
    for n in 1..=3 {
        let z = sp.cable(n).unwrap().zeta().unwrap();
        assert!((z - 0.01 / n as f64).abs() < 1e-12, "mode {n}: {z}");
    }
}

#[test]
fn a_heavy_tmd_keeps_its_lowest_mode() {
    // μ = 10 and 100 at mid-span: the lowest root lies far below the TMD's own root and the
    // first cable band (0.1944j and 0.0634j); the circle that counts S = 0 must not swallow it.
    for (mu, lowest) in [(10.0, 0.1944), (100.0, 0.0634)] {
        let system = taut(tmd(mu, 1.0, 0.1), 0.5);
        let spectrum = verified(&system, 3);
        assert!(
            spectrum
                .modes
                .iter()
                .any(|m| m.s.is_some_and(|s| (s.im - lowest).abs() < 1e-3)),
            "μ = {mu}: no root near {lowest}j in {:?}",
            spectrum.modes
        );
        if let Err(e) = galerkin_agrees(&system, &spectrum, 1e-6) {
            panic!("μ = {mu}: {e}");
        }
    }
}

#[test]
fn a_stiff_dashpot_keeps_its_slow_relaxation_root() {
    // ξ_v = 275 at mid-span nearly pins the cable: an over-damped root at S ≈ −7.4e-4, inside
    // any circle of the trivial root's first size.
    let system = taut(Device::Viscous { coef: 275.0 }, 0.5);
    let spectrum = verified(&system, 3);
    assert!(
        spectrum.modes.iter().any(|m| m
            .s
            .is_some_and(|s| s.im == 0.0 && (s.re + 7.4e-4).abs() < 1e-5)),
        "{:?}",
        spectrum.modes
    );
    if let Err(e) = galerkin_agrees(&system, &spectrum, 1e-6) {
        panic!("{e}");
    }
}

mod property {
    //! The root finder on random configurations across the documented ranges (μ up to 1,
    //! η up to 10, λ² up to 1000, positions down to 10⁻³): what it calls verified agrees with
    //! the independent Galerkin model root for root, and what it cannot prove it says.

    use crate::common::{galerkin_agrees_within, sag, taut, tmd};
    use cabledamp::model::{Closed, Device};
    use cabledamp::roots::{ModeStatus, solve_modes};
    use proptest::prelude::*;

    fn device() -> impl Strategy<Value = Device<f64>> {
        prop_oneof![
            3 => (-3.0f64..0.0, 0.3f64..3.0, -3.0f64..1.0)
                .prop_map(|(mu, nu, eta)| tmd(10f64.powf(mu), nu, 10f64.powf(eta))),
            1 => (-2.0f64..3.0).prop_map(|xi| Device::Viscous { coef: 10f64.powf(xi) }),
        ]
    }

    fn system() -> impl Strategy<Value = Closed<f64>> {
        (
            device(),
            -3.0f64..-0.301,
            prop_oneof![Just(None), (-2.0f64..3.0).prop_map(Some)],
        )
            .prop_map(|(device, position, lambda2)| {
                let r1 = 10f64.powf(position);
                match lambda2 {
                    None => taut(device, r1),
                    Some(l) => sag(10f64.powf(l), device, r1),
                }
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 96,
            // The same cases in every run (CI must not depend on luck), and no files written.
            rng_seed: proptest::test_runner::RngSeed::Fixed(2026),
            failure_persistence: None,
            ..ProptestConfig::default()
        })]
        #[test]
        fn verified_spectra_agree_with_galerkin_and_the_rest_say_so(system in system()) {
            let spectrum = solve_modes(&system, 3);
            if spectrum.verified {
                prop_assert!(spectrum.modes.iter().all(|m| m.status == ModeStatus::Ok));
                // 1e-5·|S|²: the Galerkin model's own truncation error grows for the deep,
                // localised roots of a damper within 10⁻³ of an anchorage (measured: 1.7e-4
                // at S = −17, r1 = 0.002); a missed or doubled root is off by O(1).
                let agreement =
                    galerkin_agrees_within(&system, &spectrum, |s| 1e-5 * s.max(1.0).powi(2));
                prop_assert!(agreement.is_ok(), "{system:?}: called verified, but {}", agreement.unwrap_err());
            } else {
                prop_assert!(
                    spectrum.modes.iter().any(|m| m.status != ModeStatus::Ok),
                    "{system:?}: unverified, yet every mode says ok"
                );
            }
        }
    }
}

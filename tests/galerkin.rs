//! The root finder against an independent Galerkin state-space model (no transcendental
//! equation involved).

use crate::common::{sag, taut, tmd, verified};
use cabledamp::model::{Device, System, galerkin::galerkin_roots};

fn check(system: &System<f64>) {
    let spectrum = verified(system, 5);
    let galerkin = galerkin_roots(system, 160);
    for mode in &spectrum.modes {
        let s = mode.s.unwrap();
        let nearest = galerkin
            .iter()
            .map(|z| (*z - s).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-6,
            "{system:?}: {mode:?} has no Galerkin twin (nearest {nearest:e})"
        );
    }
    // And no Galerkin root below the highest reported mode is missing from the spectrum.
    let highest = spectrum
        .modes
        .iter()
        .map(|m| m.s.unwrap().im)
        .fold(0.0, f64::max);
    for z in galerkin
        .iter()
        .filter(|z| z.im <= highest + 1e-9 && z.re > spectrum.re_lo && z.abs() > 1e-6)
    {
        let nearest = spectrum
            .modes
            .iter()
            .map(|m| (m.s.unwrap() - *z).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-6,
            "{system:?}: Galerkin root {z:?} missing from the spectrum"
        );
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

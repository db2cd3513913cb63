//! The root finder against an independent Galerkin state-space model (no transcendental
//! equation involved).

use crate::common::{galerkin_agrees, sag, taut, tmd, verified};
use cabledamp::model::{Device, System};

fn check(system: &System<f64>) {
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

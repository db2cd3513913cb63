//! The forced response (docs/model.md §6) against classical modal superposition of the taut
//! string: sine modes with the device's force as a rank-one correction, summed far enough
//! that truncation is below the tolerance. Nothing here calls the closed form's helpers.

use crate::common::{taut, tmd};
use cabledamp::model::forced::{first_mode_response, midspan_response};
use cabledamp::model::{Closed, Complex, Device};
use std::f64::consts::PI;

type C = Complex<f64>;

/// The TMD's force per unit cable displacement (ZL/T): μπ²S²(ν² + 2ηνS)/(S² + 2ηνS + ν²).
fn tmd_impedance(mu: f64, nu: f64, eta: f64, s: C) -> C {
    let spring = C::new(nu * nu, 0.0) + s * (2.0 * eta * nu);
    s * s * spring / (s * s + spring) * (mu * PI * PI)
}

/// Mid-span response by modal superposition of `terms` sine modes.
fn modal_midspan(system: &Closed<f64>, w: f64, cable_damping: f64, terms: usize) -> C {
    let s = C::new(0.0, w);
    let z = match system.device {
        Device::None => C::zero(),
        Device::Tmd {
            mass_ratio,
            freq_ratio,
            damping_ratio,
        } => tmd_impedance(mass_ratio, freq_ratio, damping_ratio, s),
        Device::Viscous { coef } => s * (2.0 * PI * PI * coef),
        Device::SpringDashpot { .. } | Device::SupportedViscous { .. } => unimplemented!(),
    };
    let r1 = system.position;
    // Modal equations ½[π²(S² + c̄S) + (nπ)²]·q_n = f_n − Z·v_c·sin(nπr1), f_n = ∫sin(nπξ).
    let (mut a, mut b) = (C::zero(), C::zero());
    let mut modal = Vec::with_capacity(terms);
    for n in 1..=terms {
        let np = n as f64 * PI;
        let d = ((s * s + s * cable_damping) * (PI * PI) + np * np) * 0.5;
        let f = if n % 2 == 1 { 2.0 / np } else { 0.0 };
        let phi = (np * r1).sin();
        a += C::new(phi * f, 0.0) / d;
        b += C::new(phi * phi, 0.0) / d;
        modal.push((d, f, phi, (np * 0.5).sin()));
    }
    let vc = a / (C::one() + z * b);
    modal.iter().fold(C::zero(), |acc, &(d, f, phi, mid)| {
        acc + (C::new(f, 0.0) - z * vc * phi) / d * mid
    })
}

#[test]
fn bare_string_response_is_the_modal_sum() {
    let sys = taut(Device::None, 0.3);
    for i in 0..=80 {
        let w = 0.0375 * i as f64 + 1e-6;
        let closed = midspan_response(&sys, w, 0.02);
        let modal = modal_midspan(&sys, w, 0.02, 4000);
        assert!(
            (closed - modal).abs() < 1e-8 * modal.abs().max(1.0),
            "ω/ω0 = {w}: {closed:?} vs {modal:?}"
        );
    }
    // The static limit fL²/(8T).
    assert!((modal_midspan(&sys, 1e-9, 0.0, 4000).re - 0.125).abs() < 1e-9);
}

#[test]
fn tmd_and_dashpot_responses_are_the_modal_sum() {
    for sys in [
        taut(tmd(0.02, 1.0, 0.1), 0.5),
        taut(tmd(0.05, 0.95, 0.3), 0.2),
        taut(Device::Viscous { coef: 0.5 }, 0.04),
    ] {
        for i in 1..=60 {
            let w = 0.05 * i as f64;
            let closed = midspan_response(&sys, w, 0.01);
            let modal = modal_midspan(&sys, w, 0.01, 200_000);
            let err = (closed - modal).abs() / closed.abs();
            assert!(
                err < 2e-4,
                "{:?} at ω/ω0 = {w}: {closed:?} vs {modal:?}",
                sys.device
            );
        }
    }
}

#[test]
fn peak_ratio_of_the_modal_sum_matches_section_6_5() {
    // §6.5 from the modal sum alone: peak of |v| with the device over the bare peak.
    let with = taut(tmd(0.02, 1.0, 0.1), 0.5);
    let bare = taut(Device::None, 0.5);
    let scan = |sys: &Closed<f64>| {
        (0..=4000)
            .map(|i| 0.5 + i as f64 / 4000.0)
            .map(|w| modal_midspan(sys, w, 0.01, 2000).abs())
            .fold(0.0, f64::max)
    };
    let ratio = scan(&with) / scan(&bare);
    assert!((ratio - 0.0912).abs() < 0.002, "{ratio}");
    let closed = first_mode_response(&with, 0.01).peak_ratio;
    assert!((ratio - closed).abs() < 0.002, "{ratio} vs {closed}");
}

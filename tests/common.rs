//! Shared helpers.

use cabledamp::model::{CableModel, Device, System};
use cabledamp::roots::{Spectrum, solve_modes};

pub fn tmd(mass_ratio: f64, freq_ratio: f64, damping_ratio: f64) -> Device<f64> {
    Device::Tmd {
        mass_ratio,
        freq_ratio,
        damping_ratio,
    }
}

pub fn taut(device: Device<f64>, position: f64) -> System<f64> {
    System::new(CableModel::Taut, device, position)
}

pub fn sag(lambda2: f64, device: Device<f64>, position: f64) -> System<f64> {
    System::new(CableModel::Sag { lambda2 }, device, position)
}

/// Solves and insists on a verified result.
pub fn verified(system: &System<f64>, modes: usize) -> Spectrum {
    let spectrum = solve_modes(system, modes);
    assert!(
        spectrum.verified,
        "unverified spectrum for {system:?}: {:?}",
        spectrum.bands
    );
    spectrum
}

/// ζ of cable mode n.
pub fn zeta(spectrum: &Spectrum, n: usize) -> f64 {
    spectrum
        .cable(n)
        .and_then(|m| m.zeta())
        .expect("mode present")
}

//! Shared helpers.

use cabledamp::model::{CableModel, Closed, Device};
use cabledamp::roots::{Spectrum, solve_modes};

pub fn tmd(mass_ratio: f64, freq_ratio: f64, damping_ratio: f64) -> Device<f64> {
    Device::Tmd {
        mass_ratio,
        freq_ratio,
        damping_ratio,
    }
}

pub fn taut(device: Device<f64>, position: f64) -> Closed<f64> {
    Closed::new(CableModel::Taut, device, position)
}

pub fn sag(lambda2: f64, device: Device<f64>, position: f64) -> Closed<f64> {
    Closed::new(CableModel::Sag { lambda2 }, device, position)
}

/// Solves and insists on a verified result.
pub fn verified(system: &Closed<f64>, modes: usize) -> Spectrum {
    let spectrum = solve_modes(system, modes);
    assert!(
        spectrum.verified,
        "unverified spectrum for {system:?}: {:?}",
        spectrum.bands
    );
    spectrum
}

/// Sine modes of the Galerkin model of the cross-checks.
pub const GALERKIN_SINES: usize = 160;
/// The Galerkin model resolves roots with |S| up to about this (an eighth of its highest sine
/// mode); the far-field roots of a heavy TMD lie beyond it.
pub const GALERKIN_RESOLVED: f64 = GALERKIN_SINES as f64 / 8.0;

/// Whether a spectrum agrees with the independent Galerkin model: every mode the model
/// resolves has a Galerkin twin within `tol`·max(1, |S|), and no Galerkin root in the region
/// the spectrum covers is missing.
pub fn galerkin_agrees(system: &Closed<f64>, spectrum: &Spectrum, tol: f64) -> Result<(), String> {
    galerkin_agrees_within(system, spectrum, |s| tol * s.max(1.0))
}

/// As [`galerkin_agrees`], with the tolerance a function of |S|.
pub fn galerkin_agrees_within(
    system: &Closed<f64>,
    spectrum: &Spectrum,
    tol: impl Fn(f64) -> f64,
) -> Result<(), String> {
    let galerkin: Vec<_> = cabledamp::model::galerkin::galerkin_roots(system, GALERKIN_SINES)
        .into_iter()
        .filter(|z| z.abs() < GALERKIN_RESOLVED)
        .collect();
    for mode in &spectrum.modes {
        let Some(s) = mode.s else {
            return Err(format!("{mode:?} was not found"));
        };
        if s.abs() >= GALERKIN_RESOLVED {
            continue;
        }
        let nearest = galerkin
            .iter()
            .map(|z| (*z - s).abs())
            .fold(f64::INFINITY, f64::min);
        if nearest >= tol(s.abs()) {
            return Err(format!(
                "{mode:?} has no Galerkin twin (nearest {nearest:e})"
            ));
        }
    }
    let highest = spectrum
        .modes
        .iter()
        .filter_map(|m| m.s)
        .map(|s| s.im)
        .fold(0.0, f64::max);
    for z in galerkin
        .iter()
        .filter(|z| z.im <= highest + 1e-9 && z.re > spectrum.re_lo && z.abs() > 1e-6)
    {
        let nearest = spectrum
            .modes
            .iter()
            .filter_map(|m| m.s)
            .map(|s| (s - *z).abs())
            .fold(f64::INFINITY, f64::min);
        if nearest >= tol(z.abs()) {
            return Err(format!("Galerkin root {z:?} is missing from the spectrum"));
        }
    }
    Ok(())
}

/// ζ of cable mode n.
pub fn zeta(spectrum: &Spectrum, n: usize) -> f64 {
    spectrum
        .cable(n)
        .and_then(|m| m.zeta())
        .expect("mode present")
}

/// Whether the GPU tests must find an adapter (`CI` or `CABLEDAMP_REQUIRE_GPU` set).
pub fn gpu_required() -> bool {
    std::env::var_os("CI").is_some() || std::env::var_os("CABLEDAMP_REQUIRE_GPU").is_some()
}

/// A GPU resource, or `None` with a SKIPPED note where none is usable and none is required;
/// with a GPU required, a missing one fails the test.
pub fn gpu_or_skip<T, E: std::fmt::Display>(made: Result<T, E>) -> Option<T> {
    match made {
        Ok(t) => Some(t),
        Err(e) => {
            assert!(
                !gpu_required(),
                "a GPU adapter is required (CI is set) but none is usable: {e}"
            );
            eprintln!("SKIPPED: no usable GPU adapter ({e})");
            None
        }
    }
}

//! Which root is "mode n": the amplitude-ratio rule of MODEL.md §5.

use crate::model::{Complex, Device};

/// What a root is called.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Label {
    /// The mode the device adds (mode 0): the largest |β| among the complex roots, or an
    /// over-damped (real) root.
    Damper,
    /// A cable mode, numbered 1, 2, … by increasing Im S.
    Cable,
}

/// Roots of one system, labelled.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Labelled {
    /// Index (into the input slice) of the damper mode, if one is labelled.
    pub damper: Option<usize>,
    /// Indices of the cable modes, by increasing Im S (mode 1 first).
    pub cable: Vec<usize>,
}

/// Applies the amplitude-ratio rule to complex roots with Im S > 0.
///
/// `overdamped` says whether negative real roots exist; then every complex root is a cable
/// mode (the damper pair has left the complex plane).
pub fn label_roots(device: &Device<f64>, roots: &[Complex<f64>], overdamped: bool) -> Labelled {
    let damper = if overdamped || !device.has_damper_mode() {
        None
    } else {
        roots
            .iter()
            .enumerate()
            .filter_map(|(i, &s)| device.amplitude_ratio(s).map(|b| (i, b.abs())))
            // A root on the device's own root (a massless TMD) has no finite |β|: never
            // label by NaN or ∞.
            .filter(|(_, b)| b.is_finite())
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    };
    let mut cable: Vec<usize> = (0..roots.len()).filter(|&i| Some(i) != damper).collect();
    cable.sort_by(|&a, &b| roots[a].im.total_cmp(&roots[b].im));
    Labelled { damper, cable }
}

/// ζ = −Re S/|S|.
pub fn damping_ratio(s: Complex<f64>) -> f64 {
    -s.re / s.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_root_without_a_finite_amplitude_ratio_is_not_the_damper_mode() {
        // A massless TMD's root sits on its own root, where β = (ν² + 2ηνS)/D is 0/0.
        let device = Device::<f64>::Tmd {
            mass_ratio: 0.0,
            freq_ratio: 1.0,
            damping_ratio: 0.1,
        };
        let own = device.upper_own_root().unwrap();
        let roots = [Complex::new(-0.01, 1.0), own, Complex::new(-0.01, 2.0)];
        assert!(!device.amplitude_ratio(own).unwrap().abs().is_finite());
        let labels = label_roots(&device, &roots, false);
        assert_ne!(labels.damper, Some(1));
    }
}

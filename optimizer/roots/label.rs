//! Which root is "mode n": the amplitude-ratio rule of docs/model.md §5.

use crate::model::system::System;
use crate::model::{Closed, Complex, Device};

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
    /// The damper modes: (index into the input slice, the device it belongs to), one per
    /// mass-carrying device at most.
    pub dampers: Vec<(usize, usize)>,
    /// The device owning each over-damped (real) root, in the order given (`None`: no
    /// device's; the one-device rule never assigns them).
    pub real_owners: Vec<Option<usize>>,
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
            .filter_map(|(i, &s)| finite_beta(device, s).map(|b| (i, b)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    };
    let mut cable: Vec<usize> = (0..roots.len()).filter(|&i| Some(i) != damper).collect();
    cable.sort_by(|&a, &b| roots[a].im.total_cmp(&roots[b].im));
    Labelled {
        dampers: damper.map(|i| (i, 0)).into_iter().collect(),
        real_owners: Vec::new(),
        cable,
    }
}

/// The rule of docs/model.md §9 for several devices: each mass-carrying device, in the order
/// given, owns the remaining root where its |β| is largest, complex or over-damped (real):
/// its damper mode. Every other complex root is a cable mode, by increasing Im S; other real
/// roots are over-damped modes of no device (a stiff dashpot's short-segment relaxation).
///
/// A strongly damped complex root ([`RELAXATION_MIN_ZETA`]) far below the first cable mode
/// ([`RELAXATION_MAX_FREQ`]) with the cable's largest displacement at a device without mass
/// is that device's relaxation: labelled its damper mode, not a cable mode.
///
/// A device whose own mode went over-damped (it claimed a real root) may keep a second root
/// of its own in the complex plane: a heavy, heavily damped tuned inerter at 2 % of L
/// (b̄ = 1, η = 1) has a root with ζ = 62 % whose shape peaks at the device and decays away
/// from it, no standing wave. Numbered by Im S it would push every cable mode above it one
/// number up (and out of an objective's list). Such a root, strongly damped
/// ([`LOCALISED_MIN_ZETA`]) and with the cable's largest displacement at that device
/// ([`LOCALISED_MIN_PARTICIPATION`]), is the device's too.
pub fn label_system(system: &System, roots: &[Complex<f64>], real: &[f64]) -> Labelled {
    let mut claims = Claims::new(roots.len(), real.len());
    for dev in system.mass_devices() {
        claims.claim(dev.index, roots, real, |s| {
            system.amplitude_ratio(dev.index, s)
        });
    }
    let mass: Vec<usize> = system.mass_devices().iter().map(|d| d.index).collect();
    let split: Vec<usize> = mass
        .iter()
        .copied()
        .filter(|&i| claims.real_owners.contains(&Some(i)))
        .collect();
    let below = relaxation_ceiling(roots, || system.model());
    for (k, &root) in roots.iter().enumerate() {
        let zeta = damping_ratio(root);
        if claims.taken[k] || zeta < LOCALISED_MIN_ZETA {
            continue;
        }
        let relaxation = may_be_relaxation(root, below);
        if split.is_empty() && !relaxation {
            continue;
        }
        let motions = crate::model::forced::device_motions(system, root);
        let owner = motions.iter().find(|m| {
            let device = split.contains(&m.index) || (relaxation && !mass.contains(&m.index));
            device && m.participation >= LOCALISED_MIN_PARTICIPATION
        });
        if let Some(m) = owner {
            claims.taken[k] = true;
            claims.dampers.push((k, m.index));
        }
    }
    claims.finish(roots)
}

/// ζ from which a complex root localised at a device without mass (a dashpot, a spring),
/// below [`RELAXATION_MAX_FREQ`] of the bare cable's first frequency, is that device's
/// relaxation, not a cable mode ([`label_system`]): a stiff dashpot near an anchorage has
/// real relaxation roots (the short segment's), and two of them may meet and leave the real
/// axis as a pair with ζ above 99 %. At Im S ≪ 1 such a pair, numbered by Im S, would take
/// cable mode 1's number and push every cable mode one up (a TMD at 0.21 L with η = 1.5
/// beside a dashpot at 0.02 L: "mode 1" had ζ = 99.97 % at Im S = 0.065).
pub const RELAXATION_MIN_ZETA: f64 = 0.7;
/// Im S over the bare cable's first frequency below which a strongly damped root localised
/// at a device without mass is its relaxation. A cable mode keeps its frequency near its bare
/// one however damped: a dashpot at mid-span near the impedance match damps the symmetric
/// modes to ζ 75–90 % at Im S ≈ 1, 3, …, their shapes peaking at the dashpot, and they stay
/// cable modes 1, 3, ….
pub const RELAXATION_MAX_FREQ: f64 = 0.5;

/// The Im S below which a root may be a relaxation ([`RELAXATION_MAX_FREQ`] of the first
/// bare frequency of `model`), where any root of `roots` is damped enough to be one; the
/// bare modes are solved only then.
fn relaxation_ceiling(
    roots: &[Complex<f64>],
    model: impl FnOnce() -> crate::model::CableModel<f64>,
) -> Option<f64> {
    roots
        .iter()
        .any(|&s| damping_ratio(s) >= RELAXATION_MIN_ZETA)
        .then(|| RELAXATION_MAX_FREQ * crate::model::bare_modes(&model(), 1)[0].freq)
}

/// Whether root `s` is damped enough and low enough (under the ceiling `below` of
/// [`relaxation_ceiling`]) to be a device's relaxation, its shape not yet looked at.
fn may_be_relaxation(s: Complex<f64>, below: Option<f64>) -> bool {
    damping_ratio(s) >= RELAXATION_MIN_ZETA && below.is_some_and(|f| s.im < f)
}

/// ζ from which a complex root may be a device's localised second root ([`label_system`]):
/// the heavy tuned inerters that have one sit at 22–62 %, far above any cable mode a device
/// near an end can damp (the string's optimum is 0.52·a/L).
pub const LOCALISED_MIN_ZETA: f64 = 0.2;
/// |v| at the device over the cable's largest |v| from which a root counts as localised at
/// it (a localised root has its maximum at the device: 1).
pub const LOCALISED_MIN_PARTICIPATION: f64 = 0.99;

/// The labels of one device's closed form: [`label_beside_dashpot`] beside a second dashpot,
/// else [`label_roots`], with a device without mass owning its relaxation as in
/// [`label_system`]: a complex root with ζ ≥ [`RELAXATION_MIN_ZETA`] below
/// [`RELAXATION_MAX_FREQ`] of the first bare frequency whose largest displacement is at the
/// device is its damper mode, not a cable mode (a dashpot ξ 0.4 at
/// 0.27 L of a hinged beam, ξ 25, c̄ 0.03: the root −1.84 + 0.35j, ζ 98 %, was mode 1; the
/// partially pinned first mode at 1.39 was mode 2).
pub fn label_closed(system: &Closed<f64>, roots: &[Complex<f64>], real: &[f64]) -> Labelled {
    if system.dashpot.is_some() {
        return label_beside_dashpot(&system.device, roots, real);
    }
    let mut labels = label_roots(&system.device, roots, !real.is_empty());
    if system.device.has_damper_mode() || matches!(system.device, Device::None) {
        return labels;
    }
    let below = relaxation_ceiling(roots, || system.model);
    let mut owned = Vec::new();
    labels.cable.retain(|&k| {
        let s = roots[k];
        let relaxation = may_be_relaxation(s, below)
            && crate::model::forced::device_participation(system, s) >= LOCALISED_MIN_PARTICIPATION;
        if relaxation {
            owned.push((k, 0));
        }
        !relaxation
    });
    labels.dampers.extend(owned);
    labels
}

/// §9's rule for one device beside a second dashpot ([`crate::model::Dashpot`]): a real
/// root may be the dashpot's, so the device owns the root of largest |β|, complex or real,
/// as in [`label_system`].
pub fn label_beside_dashpot(
    device: &Device<f64>,
    roots: &[Complex<f64>],
    real: &[f64],
) -> Labelled {
    let mut claims = Claims::new(roots.len(), real.len());
    if device.has_damper_mode() {
        claims.claim(0, roots, real, |s| finite_beta(device, s));
    }
    claims.finish(roots)
}

/// The roots the mass-carrying devices have claimed so far.
struct Claims {
    taken: Vec<bool>,
    real_owners: Vec<Option<usize>>,
    dampers: Vec<(usize, usize)>,
}

impl Claims {
    fn new(complex: usize, real: usize) -> Self {
        Self {
            taken: vec![false; complex],
            real_owners: vec![None; real],
            dampers: Vec::new(),
        }
    }

    /// Device `index` (amplitude ratio |β| = `beta`) takes the unclaimed root of largest |β|.
    fn claim(
        &mut self,
        index: usize,
        roots: &[Complex<f64>],
        real: &[f64],
        beta: impl Fn(Complex<f64>) -> Option<f64>,
    ) {
        let complex = (0..roots.len())
            .filter(|&k| !self.taken[k])
            .filter_map(|k| beta(roots[k]).map(|b| (k, b)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let over = (0..real.len())
            .filter(|&k| self.real_owners[k].is_none())
            .filter_map(|k| beta(Complex::real(real[k])).map(|b| (k, b)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        match (complex, over) {
            (Some((_, bc)), Some((k, br))) if br > bc => self.real_owners[k] = Some(index),
            (Some((k, _)), _) => {
                self.taken[k] = true;
                self.dampers.push((k, index));
            }
            (None, Some((k, _))) => self.real_owners[k] = Some(index),
            (None, None) => {}
        }
    }

    /// Every unclaimed complex root is a cable mode, by increasing Im S.
    fn finish(self, roots: &[Complex<f64>]) -> Labelled {
        let mut cable: Vec<usize> = (0..roots.len()).filter(|&k| !self.taken[k]).collect();
        cable.sort_by(|&a, &b| roots[a].im.total_cmp(&roots[b].im));
        Labelled {
            dampers: self.dampers,
            real_owners: self.real_owners,
            cable,
        }
    }
}

/// |β| of `device` at `s`, where finite: a root on the device's own root (a massless TMD), or
/// an over-damped root next to the TMD's own real root, has β = 0/0, and no root is labelled
/// or reported by NaN or ∞.
pub fn finite_beta(device: &Device<f64>, s: Complex<f64>) -> Option<f64> {
    device
        .amplitude_ratio(s)
        .map(|b| b.abs())
        .filter(|b| b.is_finite())
}

/// ζ = −Re S/|S|.
pub fn damping_ratio(s: Complex<f64>) -> f64 {
    -s.re / s.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_heavy_tuned_inerter_keeps_its_localised_root() {
        // b̄ = 1 at 2 % of L, tuned to mode 1: with η = 1 and 2 its own mode splits into a real
        // root and a strongly damped complex one (ζ 62 %, 23 %) localised at the device. The
        // cable modes keep their numbers: mode n near the bare n, lightly damped, its shape a
        // standing wave. (Numbered by Im S, the localised root was cable mode 2, then 3.)
        use crate::model::network::Network;
        for eta in [1.0, 2.0] {
            let system =
                System::new(0.0, 0.0, vec![(0.02, Network::inerter(1.0, 1.0, eta))]).unwrap();
            let spectrum = crate::roots::solve_modes(&system, 4);
            assert!(spectrum.verified);
            for n in 1..=4 {
                let s = spectrum.cable(n).unwrap().s.unwrap();
                assert!(
                    (s.im / n as f64 - 1.0).abs() < 0.05 && damping_ratio(s) < 0.05,
                    "η {eta}: cable mode {n} at {s:?}"
                );
            }
            let localised: Vec<_> = spectrum
                .modes
                .iter()
                .filter(|m| m.label == Label::Damper && m.s.is_some_and(|s| s.im > 0.0))
                .collect();
            assert_eq!(localised.len(), 1, "η {eta}: {:?}", spectrum.modes);
            let s = localised[0].s.unwrap();
            assert!(damping_ratio(s) > 0.2, "{s:?}");
            let m = crate::model::forced::device_motions(&system, s)[0];
            assert!(m.participation > 0.999, "{m:?}");
        }
    }

    #[test]
    fn a_heavily_damped_tmd_s_mass_still_swings_in_the_cable_modes() {
        // Past η ≈ 20–45 a TMD makes no mode of its own (the labels' rule), but its mass still
        // moves: a cable mode's |β| of the list's system is the closed form's (one device,
        // the same TMD), where it read no β at all.
        use crate::model::network::Network;
        use crate::model::{CableModel, Closed, Device};
        let (mu, nu, at) = (0.01, 1.05, 0.21);
        for eta in [45.0, 800.0] {
            let system = System::new(0.27, 0.0, vec![(at, Network::tmd(mu, nu, eta))]).unwrap();
            let closed = Closed::new(
                CableModel::Sag { lambda2: 0.27 },
                Device::Tmd {
                    mass_ratio: mu,
                    freq_ratio: nu,
                    damping_ratio: eta,
                },
                at,
            );
            let list = crate::roots::solve_modes(&system, 3);
            let one = crate::roots::solve_modes(&closed, 3);
            for n in 1..=3 {
                let (a, b) = (list.cable(n).unwrap(), one.cable(n).unwrap());
                let (a, b) = (a.amplitude_ratio.expect("a β"), b.amplitude_ratio.unwrap());
                assert!(
                    (a / b - 1.0).abs() < 1e-6,
                    "η {eta}, mode {n}: {a} against {b}"
                );
            }
        }
    }

    #[test]
    fn a_dashpot_relaxation_pair_is_not_cable_mode_1() {
        // The 93 m example cable (λ² 0.2743) with a 1 % TMD at 0.2129 L (ν 1.0511) and a
        // dashpot ξ 1.0285 at 0.02 L. Between η = 1.46 and 1.48 the dashpot's two real
        // relaxation roots near S = −2.9 meet and leave the axis (ζ > 99.9 %), localised at
        // the dashpot; numbered by Im S they were cable mode 1. Cable modes 1–3 are the same
        // standing waves on both sides of the collision: ζ1 moves by < 1 % of itself, |S| by
        // 1e-5.
        use crate::model::network::Network;
        let at = |eta: f64| {
            let system = System::new(
                0.2743448002158297,
                0.0,
                vec![
                    (0.212865, Network::tmd(0.01, 1.05112, eta)),
                    (0.02, Network::viscous(1.028459, None, None)),
                ],
            )
            .unwrap();
            let spectrum = crate::roots::solve_modes(&system, 3);
            assert!(spectrum.verified, "η {eta}");
            let relaxation = spectrum
                .modes
                .iter()
                .filter(|m| m.label == Label::Damper && m.s.is_some_and(|s| s.im > 0.0))
                .count();
            let cable: Vec<Complex<f64>> = (1..=3)
                .map(|n| spectrum.cable(n).unwrap().s.unwrap())
                .collect();
            (cable, relaxation)
        };
        let (before, none) = at(1.46);
        assert_eq!(none, 0, "the relaxation roots are real below the collision");
        for eta in [1.48, 1.50, 1.55] {
            let (after, pairs) = at(eta);
            assert_eq!(pairs, 1, "η {eta}: the pair is the dashpot's");
            for (n, (a, b)) in after.iter().zip(&before).enumerate() {
                assert!(
                    (a.im - b.im).abs() < 0.01 * (n + 1) as f64
                        && (damping_ratio(*a) / damping_ratio(*b) - 1.0).abs() < 0.05,
                    "η {eta}: cable mode {} at {a:?}, before the collision {b:?}",
                    n + 1
                );
            }
        }
    }

    #[test]
    fn a_dashpot_s_relaxation_on_a_beam_is_not_mode_1_of_either_form() {
        // A dashpot ξ 0.4 at 0.27 L of a hinged beam (ξ 25) with intrinsic damping c̄ 0.03:
        // a root near −1.84 + 0.35j (ζ 98 %) peaks at the dashpot. Mode 1 is the partially
        // pinned first mode, Im S near 1/(1 − 0.27) = 1.37, in the closed form and in the
        // transfer-matrix function alike.
        use crate::model::Ends;
        use crate::model::network::Network;
        let system = System::new(0.0, 0.03, vec![(0.27, Network::viscous(0.4, None, None))])
            .unwrap()
            .with_bending(25.0, Ends::Hinged)
            .unwrap();
        let (closed, _) = system.closed_form().unwrap();
        for (form, spectrum) in [
            ("closed form", crate::roots::solve_modes(&closed, 3)),
            ("system", crate::roots::solve_modes(&system, 3)),
        ] {
            assert!(spectrum.verified, "{form}");
            let s1 = spectrum.cable(1).unwrap().s.unwrap();
            assert!(
                (s1.im - 1.39).abs() < 0.05 && damping_ratio(s1) < 0.3,
                "{form}: mode 1 at {s1:?}"
            );
            let relaxation: Vec<_> = spectrum
                .modes
                .iter()
                .filter(|m| m.label == Label::Damper && m.s.is_some_and(|s| s.im > 0.0))
                .collect();
            assert_eq!(relaxation.len(), 1, "{form}: {:?}", spectrum.modes);
            assert!(damping_ratio(relaxation[0].s.unwrap()) > 0.9, "{form}");
        }
    }

    #[test]
    fn a_heavily_damped_symmetric_mode_stays_a_cable_mode() {
        // A dashpot at mid-span of the 93 m cable (λ² 0.2743) near the impedance match
        // (ξ 0.28–0.317) beside one at 0.02 L: the symmetric modes reach ζ 66–90 % at Im S ≈ 1
        // and 3, their shapes peaking at the mid-span dashpot. They stay cable modes 1 and 3
        // (the relaxation rule is for roots far below the first mode), mode 2 (a node at
        // mid-span) is the lightly damped one at 2.014.
        use crate::model::network::Network;
        for xi in [0.28, 0.30, 0.315, 0.317] {
            let system = System::new(
                0.2743448002158297,
                0.0,
                vec![
                    (0.5, Network::viscous(xi, None, None)),
                    (0.02, Network::viscous(1.0, None, None)),
                ],
            )
            .unwrap();
            let spectrum = crate::roots::solve_modes(&system, 3);
            assert!(spectrum.verified, "ξ {xi}");
            let s: Vec<Complex<f64>> = (1..=3)
                .map(|n| spectrum.cable(n).unwrap().s.unwrap())
                .collect();
            assert!(
                (s[0].im - 1.0).abs() < 0.1 && damping_ratio(s[0]) > 0.6,
                "ξ {xi}: {s:?}"
            );
            assert!(
                (s[1].im - 2.014).abs() < 0.01 && damping_ratio(s[1]) < 0.02,
                "ξ {xi}: {s:?}"
            );
            assert!(
                (s[2].im - 3.0).abs() < 0.1 && damping_ratio(s[2]) > 0.25,
                "ξ {xi}: {s:?}"
            );
        }
    }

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
        assert!(labels.dampers.iter().all(|&(k, _)| k != 1));
    }
}

//! Point devices on the cable, each as its nondimensional impedance X(S) = N(S)/D(S)
//! (docs/model.md §2).

use super::complex::Complex;
use super::network::Network;
use super::real::Real;
use super::var::VarName;
use std::f64::consts::PI;

/// The kind of a device: the one name a case file (`kind`), a result and a spec give it.
/// Each kind's fields are [`crate::case::schema::DeviceFields`]; its physics is a
/// [`Network`] ([`crate::case::device::DeviceTemplate::network`]), and a tuned mass or a
/// dashpot also has closed forms ([`ClosedKind`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DeviceKind {
    /// A tuned mass damper (TMD-MR).
    Tmd,
    /// A viscous damper, with an optional support and parallel spring.
    Viscous,
    /// A tuned inerter damper.
    Inerter,
    /// A grounded spring.
    Spring,
    /// A free-form network of springs, dashpots and inerters.
    Network,
}

impl DeviceKind {
    /// Every kind, in the order messages list them.
    pub const ALL: [DeviceKind; 5] = [
        DeviceKind::Tmd,
        DeviceKind::Viscous,
        DeviceKind::Inerter,
        DeviceKind::Spring,
        DeviceKind::Network,
    ];

    /// The name case files, flags and documents use.
    pub fn key(self) -> &'static str {
        match self {
            DeviceKind::Tmd => "tmd",
            DeviceKind::Viscous => "viscous",
            DeviceKind::Inerter => "inerter",
            DeviceKind::Spring => "spring",
            DeviceKind::Network => "network",
        }
    }

    /// The kind a name stands for.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.key() == key)
    }

    /// Whether it carries a mass (a TMD) or an inertance (a tuned inerter) on its spring and
    /// dashpot: a damper mode of its own.
    pub fn is_tuned(self) -> bool {
        matches!(self, DeviceKind::Tmd | DeviceKind::Inerter)
    }
}

impl std::fmt::Display for DeviceKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

impl From<ClosedKind> for DeviceKind {
    /// The device kind of a closed-form kind.
    fn from(kind: ClosedKind) -> Self {
        match kind {
            ClosedKind::Tmd => DeviceKind::Tmd,
            ClosedKind::Viscous => DeviceKind::Viscous,
        }
    }
}

/// The kinds with closed forms, which a one-device design, a sweep's `--device` and the WGSL
/// kernels take (the kernels' `DEVICE_TMD` and `DEVICE_VISCOUS` mirror it): two of the
/// [`DeviceKind`]s, their parameters a [`Device`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ClosedKind {
    /// A tuned mass damper (TMD-MR): parameters μ, ν, η.
    Tmd,
    /// A viscous dashpot to ground: parameter ξ_v.
    Viscous,
}

impl ClosedKind {
    /// Every kind, in the order messages list them.
    pub const ALL: [ClosedKind; 2] = [ClosedKind::Tmd, ClosedKind::Viscous];

    /// The name case files, flags and documents use: its [`DeviceKind`]'s.
    pub fn key(self) -> &'static str {
        DeviceKind::from(self).key()
    }

    /// The kind a name stands for.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.key() == key)
    }

    /// Whether the device adds a degree of freedom (a damper mode, mode 0).
    pub fn has_damper_mode(self) -> bool {
        DeviceKind::from(self).is_tuned()
    }
}

impl std::fmt::Display for ClosedKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// A point device attached to the cable, in nondimensional parameters (docs/model.md §1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Device<F> {
    /// The bare cable.
    None,
    /// A tuned mass damper: mass `M = μ·m·L` on a spring and a (MR) dashpot.
    Tmd {
        /// μ = M/(mL).
        mass_ratio: F,
        /// ν = ω_d/ω0, the TMD's natural frequency over the taut-cable fundamental.
        freq_ratio: F,
        /// η = C/(2Mω_d).
        damping_ratio: F,
    },
    /// A dashpot to ground, ξ_v = C_v/(2mLω0).
    Viscous {
        /// ξ_v.
        coef: F,
    },
    /// A grounded spring k̄ = k_g·L/T in parallel with a dashpot ξ_v.
    SpringDashpot {
        /// k̄ = k_g·L/T.
        stiffness: F,
        /// ξ_v = C_v/(2mLω0).
        coef: F,
    },
    /// A dashpot ξ_v on a support of stiffness k̄_s = k_s·L/T in series (docs/model.md §9's
    /// series(c, k_s)): N = 2πξ·k̄_s, D = k̄_s + 2π²ξS; k̄_s → ∞ gives the dashpot.
    SupportedViscous {
        /// ξ_v = C_v/(2mLω0).
        coef: F,
        /// k̄_s = k_s·L/T.
        support: F,
    },
}

/// The far-field polynomial of [`Device::far_field_roots`] counts as linear when its leading
/// coefficient is smaller than this.
pub const FAR_FIELD_LINEAR_BELOW: f64 = 1e-6;

/// The impedance polynomials N(S), D(S) at one S, with their S-derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Impedance<F> {
    /// N(S).
    pub n: Complex<F>,
    /// D(S).
    pub d: Complex<F>,
    /// dN/dS.
    pub dn: Complex<F>,
    /// dD/dS.
    pub dd: Complex<F>,
}

impl Device<f64> {
    /// The device a network is, where it has the shape of one the closed forms know: a TMD
    /// or tuned inerter ([`Network::tmd`], k̄ > 0 and b̄ > 0), a dashpot, a dashpot with a
    /// parallel spring or a dashpot on a support ([`Network::viscous`]). `None` for any other
    /// network (it has only the transfer-matrix function).
    pub fn of_network(network: &Network) -> Option<Device<f64>> {
        use Network as N;
        if let Some((k, c, mu)) = network.tmd_elements() {
            if !(mu > 0.0 && k > 0.0) {
                return None;
            }
            let nu = (k / (mu * PI * PI)).sqrt();
            return Some(Device::Tmd {
                mass_ratio: mu,
                freq_ratio: nu,
                damping_ratio: c / (mu * nu),
            });
        }
        match network {
            N::Dashpot(coef) => Some(Device::Viscous { coef: *coef }),
            N::Parallel(parts) => match parts.as_slice() {
                [N::Dashpot(coef), N::Spring(stiffness)] => Some(Device::SpringDashpot {
                    stiffness: *stiffness,
                    coef: *coef,
                }),
                _ => None,
            },
            N::Series(parts) => match parts.as_slice() {
                [N::Dashpot(coef), N::Spring(support)] => Some(Device::SupportedViscous {
                    coef: *coef,
                    support: *support,
                }),
                _ => None,
            },
            _ => None,
        }
    }

    /// The device as a network ([`Network::tmd`], [`Network::viscous`]); `None` for
    /// [`Device::None`].
    pub fn network(&self) -> Option<Network> {
        Some(match *self {
            Device::None => return None,
            Device::Tmd {
                mass_ratio,
                freq_ratio,
                damping_ratio,
            } => Network::tmd(mass_ratio, freq_ratio, damping_ratio),
            Device::Viscous { coef } => Network::viscous(coef, None, None),
            Device::SpringDashpot { stiffness, coef } => {
                Network::viscous(coef, Some(stiffness), None)
            }
            Device::SupportedViscous { coef, support } => {
                Network::viscous(coef, None, Some(support))
            }
        })
    }
}

impl<F: Real> Device<F> {
    /// N, D and their S-derivatives at `s` (docs/model.md §2 table).
    #[inline(always)]
    pub fn impedance(&self, s: Complex<F>) -> Impedance<F> {
        let pi = F::PI;
        match *self {
            Device::None => Impedance {
                n: Complex::zero(),
                d: Complex::one(),
                dn: Complex::zero(),
                dd: Complex::zero(),
            },
            Device::Tmd {
                mass_ratio,
                freq_ratio,
                damping_ratio,
            } => {
                let nu2 = freq_ratio * freq_ratio;
                let two_eta_nu = F::TWO * damping_ratio * freq_ratio;
                let mu_pi = mass_ratio * pi;
                // N = μπS(ν² + 2ηνS),  D = S² + 2ηνS + ν²
                let inner = s * two_eta_nu + nu2;
                Impedance {
                    n: s * inner * mu_pi,
                    d: s * s + s * two_eta_nu + nu2,
                    dn: (s * (F::TWO * two_eta_nu) + nu2) * mu_pi,
                    dd: s * F::TWO + two_eta_nu,
                }
            }
            Device::Viscous { coef } => Impedance {
                n: Complex::real(F::TWO * pi * coef),
                d: Complex::one(),
                dn: Complex::zero(),
                dd: Complex::zero(),
            },
            Device::SpringDashpot { stiffness, coef } => {
                let two_pi2_xi = F::TWO * pi * pi * coef;
                Impedance {
                    n: s * two_pi2_xi + stiffness,
                    d: s * pi,
                    dn: Complex::real(two_pi2_xi),
                    dd: Complex::real(pi),
                }
            }
            Device::SupportedViscous { coef, support } => {
                let two_pi2_xi = F::TWO * pi * pi * coef;
                Impedance {
                    n: Complex::real(F::TWO * pi * coef * support),
                    d: s * two_pi2_xi + support,
                    dn: Complex::zero(),
                    dd: Complex::real(two_pi2_xi),
                }
            }
        }
    }

    /// ∂N/∂p and ∂D/∂p at `s`; zero for parameters the device does not have.
    pub fn impedance_partial(&self, param: VarName, s: Complex<F>) -> (Complex<F>, Complex<F>) {
        let pi = F::PI;
        let zero = Complex::zero();
        match (*self, param) {
            (
                Device::Tmd {
                    mass_ratio,
                    freq_ratio,
                    damping_ratio,
                },
                p,
            ) => {
                let (mu, nu, eta) = (mass_ratio, freq_ratio, damping_ratio);
                match p {
                    // N = μπ(ν²S + 2ηνS²)
                    VarName::MassRatio => {
                        ((s * (s * (F::TWO * eta * nu)) + s * (nu * nu)) * pi, zero)
                    }
                    VarName::FreqRatio => (
                        (s * (s * (F::TWO * eta)) + s * (F::TWO * nu)) * (mu * pi),
                        s * (F::TWO * eta) + F::TWO * nu,
                    ),
                    VarName::DampingRatio => ((s * s) * (F::TWO * nu * mu * pi), s * (F::TWO * nu)),
                    _ => (zero, zero),
                }
            }
            (Device::Viscous { .. }, VarName::ViscousCoef) => (Complex::real(F::TWO * pi), zero),
            (Device::SpringDashpot { .. }, VarName::ViscousCoef) => (s * (F::TWO * pi * pi), zero),
            (Device::SpringDashpot { .. }, VarName::ParallelStiffness) => (Complex::one(), zero),
            (Device::SupportedViscous { support, .. }, VarName::ViscousCoef) => {
                (Complex::real(F::TWO * pi * support), s * (F::TWO * pi * pi))
            }
            (Device::SupportedViscous { coef, .. }, VarName::SupportStiffness) => {
                (Complex::real(F::TWO * pi * coef), Complex::one())
            }
            _ => (zero, zero),
        }
    }

    /// The TMD amplitude ratio β(S) = v_d/v_c = (ν² + 2ηνS)/D(S); `None` for other devices.
    #[inline(always)]
    pub fn amplitude_ratio(&self, s: Complex<F>) -> Option<Complex<F>> {
        match *self {
            Device::Tmd {
                freq_ratio,
                damping_ratio,
                ..
            } => {
                let nu2 = freq_ratio * freq_ratio;
                let two_eta_nu = F::TWO * damping_ratio * freq_ratio;
                let d = s * s + s * two_eta_nu + nu2;
                Some((s * two_eta_nu + nu2).fast_div(d))
            }
            _ => None,
        }
    }

    /// The device's own roots (the TMD on a fixed base) in the closed upper half plane:
    /// ν(−η + j√(1 − η²)), or both real roots ν(−η ± √(η² − 1)) when η ≥ 1, upper (slower)
    /// one first. Empty for devices without a degree of freedom.
    pub fn own_roots(&self) -> Vec<Complex<F>> {
        if let Device::SupportedViscous { coef, support } = *self {
            // D = k̄_s + 2π²ξS: the support's relaxation, S = −k̄_s/(2π²ξ).
            return if coef > F::ZERO {
                vec![Complex::real(-support / (F::TWO * F::PI * F::PI * coef))]
            } else {
                Vec::new()
            };
        }
        match (self.upper_own_root(), self.lower_own_root()) {
            (Some(upper), Some(lower)) if lower.im == F::ZERO => vec![upper, lower],
            (Some(upper), _) => vec![upper],
            _ => Vec::new(),
        }
    }

    /// The other own root: the conjugate ν(−η − j√(1 − η²)) of the upper one, or the faster
    /// real root ν(−η − √(η² − 1)) when η ≥ 1; `None` for devices without a degree of freedom.
    pub fn lower_own_root(&self) -> Option<Complex<F>> {
        match *self {
            Device::Tmd {
                freq_ratio: nu,
                damping_ratio: eta,
                ..
            } => Some(if eta < F::ONE {
                Complex::new(-eta * nu, -nu * (F::ONE - eta * eta).sqrt())
            } else {
                Complex::real(-nu * (eta + (eta * eta - F::ONE).sqrt()))
            }),
            _ => None,
        }
    }

    /// The far-field polynomial (a, b, c) of a·S² + b·S + c = N(S) − 2D(S): deep in the left
    /// half plane the cable hyperbolics are exponentials and F ∝ N − 2D, so its roots are
    /// where heavily damped roots of the system lie. `None` where N − 2D is a constant
    /// (no device, a plain dashpot).
    pub fn far_field_polynomial(&self) -> Option<(F, F, F)> {
        let pi = F::PI;
        match *self {
            Device::Tmd {
                mass_ratio,
                freq_ratio,
                damping_ratio,
            } => {
                let (mu_pi, nu, eta) = (mass_ratio * pi, freq_ratio, damping_ratio);
                // (2μπην − 2)S² + (μπν² − 4ην)S − 2ν²
                Some((
                    F::TWO * mu_pi * eta * nu - F::TWO,
                    mu_pi * nu * nu - F::from_f64(4.0) * eta * nu,
                    -(F::TWO * nu * nu),
                ))
            }
            // (2π²ξ − 2π)S + k̄
            Device::SpringDashpot { stiffness, coef } => {
                Some((F::ZERO, F::TWO * pi * pi * coef - F::TWO * pi, stiffness))
            }
            // −4π²ξS + 2k̄_s(πξ − 1)
            Device::SupportedViscous { coef, support } => Some((
                F::ZERO,
                -(F::from_f64(4.0) * pi * pi * coef),
                F::TWO * support * (pi * coef - F::ONE),
            )),
            Device::None | Device::Viscous { .. } => None,
        }
    }

    /// The far-field roots: the upper (or, for real roots, the right) one first and the
    /// other if there is one; non-finite where the polynomial degenerates. A leading
    /// coefficient below [`FAR_FIELD_LINEAR_BELOW`] in size makes it linear.
    pub fn far_field_roots(&self) -> Option<(Complex<F>, Option<Complex<F>>)> {
        let (a, b, c) = self.far_field_polynomial()?;
        if a.abs() < F::from_f64(FAR_FIELD_LINEAR_BELOW) {
            return Some((Complex::real(-c / b), None));
        }
        let disc = b * b - F::from_f64(4.0) * a * c;
        let centre = -b / (F::TWO * a);
        Some(if disc < F::ZERO {
            let half_width = (-disc).sqrt() / (F::TWO * a).abs();
            (
                Complex::new(centre, half_width),
                Some(Complex::new(centre, -half_width)),
            )
        } else {
            let half = disc.sqrt() / (F::TWO * a);
            (
                Complex::real(centre + half),
                Some(Complex::real(centre - half)),
            )
        })
    }

    /// The upper own root: ν(−η + j√(1 − η²)), or the slower real root ν(−η + √(η² − 1))
    /// when η ≥ 1; `None` for devices without a degree of freedom.
    pub fn upper_own_root(&self) -> Option<Complex<F>> {
        match *self {
            Device::Tmd {
                freq_ratio,
                damping_ratio,
                ..
            } => {
                let (nu, eta) = (freq_ratio, damping_ratio);
                Some(if eta < F::ONE {
                    Complex::new(-eta * nu, nu * (F::ONE - eta * eta).sqrt())
                } else {
                    // −ν(η − √(η² − 1)), written without its cancellation at large η.
                    Complex::real(-nu / (eta + (eta * eta - F::ONE).sqrt()))
                })
            }
            _ => None,
        }
    }

    /// Whether the device adds a degree of freedom (a damper mode).
    pub fn has_damper_mode(&self) -> bool {
        matches!(self, Device::Tmd { .. })
    }

    /// Converts between float types.
    pub fn cast<G: Real>(&self) -> Device<G> {
        let c = |x: F| G::from_f64(x.to_f64());
        match *self {
            Device::None => Device::None,
            Device::Tmd {
                mass_ratio,
                freq_ratio,
                damping_ratio,
            } => Device::Tmd {
                mass_ratio: c(mass_ratio),
                freq_ratio: c(freq_ratio),
                damping_ratio: c(damping_ratio),
            },
            Device::Viscous { coef } => Device::Viscous { coef: c(coef) },
            Device::SpringDashpot { stiffness, coef } => Device::SpringDashpot {
                stiffness: c(stiffness),
                coef: c(coef),
            },
            Device::SupportedViscous { coef, support } => Device::SupportedViscous {
                coef: c(coef),
                support: c(support),
            },
        }
    }

    /// The value of a parameter, if the device has it.
    pub fn param(&self, param: VarName) -> Option<F> {
        match (*self, param) {
            (Device::Tmd { mass_ratio, .. }, VarName::MassRatio) => Some(mass_ratio),
            (Device::Tmd { freq_ratio, .. }, VarName::FreqRatio) => Some(freq_ratio),
            (Device::Tmd { damping_ratio, .. }, VarName::DampingRatio) => Some(damping_ratio),
            (Device::Viscous { coef }, VarName::ViscousCoef)
            | (Device::SpringDashpot { coef, .. }, VarName::ViscousCoef)
            | (Device::SupportedViscous { coef, .. }, VarName::ViscousCoef) => Some(coef),
            (Device::SpringDashpot { stiffness, .. }, VarName::ParallelStiffness)
            | (
                Device::SupportedViscous {
                    support: stiffness, ..
                },
                VarName::SupportStiffness,
            ) => Some(stiffness),
            _ => None,
        }
    }

    /// A copy with one parameter replaced; `None` if the device has no such parameter.
    pub fn with_param(&self, param: VarName, value: F) -> Option<Self> {
        let mut out = *self;
        let slot = match (&mut out, param) {
            (Device::Tmd { mass_ratio, .. }, VarName::MassRatio) => mass_ratio,
            (Device::Tmd { freq_ratio, .. }, VarName::FreqRatio) => freq_ratio,
            (Device::Tmd { damping_ratio, .. }, VarName::DampingRatio) => damping_ratio,
            (Device::Viscous { coef }, VarName::ViscousCoef)
            | (Device::SpringDashpot { coef, .. }, VarName::ViscousCoef)
            | (Device::SupportedViscous { coef, .. }, VarName::ViscousCoef) => coef,
            (Device::SpringDashpot { stiffness, .. }, VarName::ParallelStiffness)
            | (
                Device::SupportedViscous {
                    support: stiffness, ..
                },
                VarName::SupportStiffness,
            ) => stiffness,
            _ => return None,
        };
        *slot = value;
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type C = Complex<f64>;

    fn tmd() -> Device<f64> {
        Device::Tmd {
            mass_ratio: 0.05,
            freq_ratio: 1.1,
            damping_ratio: 0.2,
        }
    }

    fn devices() -> Vec<Device<f64>> {
        vec![
            tmd(),
            Device::Viscous { coef: 0.3 },
            Device::SpringDashpot {
                stiffness: 2.0,
                coef: 0.1,
            },
            Device::SupportedViscous {
                coef: 0.4,
                support: 30.0,
            },
        ]
    }

    #[test]
    fn a_supported_dashpot_is_the_network_series_of_dashpot_and_spring() {
        // Against the network algebra (docs/model.md §9's series(c, k_s)): X = N/D the same.
        let net = super::super::network::Network::viscous(0.4, None, Some(30.0));
        let dev = Device::SupportedViscous {
            coef: 0.4,
            support: 30.0,
        };
        for s in [C::new(-0.1, 1.3), C::new(-3.0, 0.2), C::new(0.4, 7.0)] {
            let z = dev.impedance(s);
            let x = net.ratio().unwrap().x(s);
            assert!((z.n / z.d - x).abs() < 1e-12 * x.abs(), "{s:?}");
        }
        let own = dev.own_roots();
        assert_eq!(own.len(), 1);
        assert!(dev.impedance(own[0]).d.abs() < 1e-12);
    }

    #[test]
    fn s_derivatives_match_finite_differences() {
        let s = C::new(-0.1, 1.3);
        let h = 1e-6;
        for dev in devices() {
            let z = dev.impedance(s);
            let zp = dev.impedance(s + C::new(h, 0.0));
            let zm = dev.impedance(s - C::new(h, 0.0));
            let dn = (zp.n - zm.n).scale(0.5 / h);
            let dd = (zp.d - zm.d).scale(0.5 / h);
            assert!((dn - z.dn).abs() < 1e-8, "{dev:?}");
            assert!((dd - z.dd).abs() < 1e-8, "{dev:?}");
        }
    }

    #[test]
    fn parameter_partials_match_finite_differences() {
        let s = C::new(-0.05, 0.9);
        let h = 1e-6;
        let params = [
            VarName::MassRatio,
            VarName::FreqRatio,
            VarName::DampingRatio,
            VarName::ViscousCoef,
            VarName::ParallelStiffness,
            VarName::SupportStiffness,
        ];
        for dev in devices() {
            for p in params {
                let Some(v) = dev.param(p) else { continue };
                let up = dev.with_param(p, v + h).unwrap().impedance(s);
                let dn = dev.with_param(p, v - h).unwrap().impedance(s);
                let (pn, pd) = dev.impedance_partial(p, s);
                assert!(
                    ((up.n - dn.n).scale(0.5 / h) - pn).abs() < 1e-8,
                    "{dev:?} {p:?}"
                );
                assert!(
                    ((up.d - dn.d).scale(0.5 / h) - pd).abs() < 1e-8,
                    "{dev:?} {p:?}"
                );
            }
        }
    }

    #[test]
    fn tmd_impedance_is_the_physical_one() {
        // X = Z/(s√(Tm)) with Z = M s² (K + C s)/(M s² + C s + K); in nondimensional form
        // X = μπS·β(S) with β the amplitude ratio.
        let dev = tmd();
        let s = C::new(-0.2, 0.7);
        let z = dev.impedance(s);
        let beta = dev.amplitude_ratio(s).unwrap();
        let x = z.n / z.d;
        assert!((x - s * beta.scale(0.05 * std::f64::consts::PI)).abs() < 1e-14);
    }

    #[test]
    fn far_field_roots_zero_n_minus_2d() {
        let devices = [
            tmd(),
            Device::Tmd {
                mass_ratio: 2.0,
                freq_ratio: 0.9,
                damping_ratio: 1.4,
            },
            Device::SpringDashpot {
                stiffness: 2.0,
                coef: 0.1,
            },
        ];
        for dev in devices {
            let (upper, other) = dev.far_field_roots().unwrap();
            for r in std::iter::once(upper).chain(other) {
                let z = dev.impedance(r);
                let f = z.n - z.d.scale(2.0);
                assert!(f.abs() < 1e-12 * (1.0 + z.n.abs()), "{dev:?} at {r:?}");
            }
            assert!(upper.im >= 0.0);
        }
        assert!(
            Device::<f64>::Viscous { coef: 1.0 }
                .far_field_roots()
                .is_none()
        );
    }

    #[test]
    fn own_root_zeroes_the_tmd_denominator() {
        for eta in [0.1, 0.9, 1.5] {
            let dev = Device::Tmd {
                mass_ratio: 0.02,
                freq_ratio: 0.8,
                damping_ratio: eta,
            };
            for r in dev.own_roots() {
                assert!(dev.impedance(r).d.abs() < 1e-14);
            }
            let lower = dev.lower_own_root().unwrap();
            assert!(dev.impedance(lower).d.abs() < 1e-14 && lower.im <= 0.0);
        }
    }
}

//! The one system: a cable (the string, the sagging cable or the tensioned beam, with or
//! without intrinsic damping) and the linear devices placed on it. Its characteristic function
//! is the transfer-matrix function of docs/model.md §9, for the taut and the sagging cable; with
//! bending stiffness (the tensioned beam of §10) in `system/beam.rs`. Where one applies, the
//! system names its fast path itself ([`System::closed_form`]): the closed form of one device,
//! or of one beside a grounded dashpot ([`Closed`], the function the kernels evaluate).
//!
//! Nondimensional, x = X/L in [0, 1]; the in-plane deflection v obeys
//! v'' − q²·v = h, q² = π²(S² + c̄S) (c̄ = c/(mω0), the mass-proportional cable damping),
//! with h the sag's additional-tension term: h = λ²∫v dx (Irvine's compatibility; 0 for the
//! taut cable). At a device the slope jumps by πS·X·v, X = N/D its impedance
//! ([`super::network`]).
//!
//! Two solutions are carried from x = 0 with v = 0: one with v′ = 1, h = 0, one with
//! v′ = 0, h = 1, each as the state (v, v′, I = ∫v, h). The characteristic function is the
//! determinant of the two end conditions v(1) = 0 and h − λ²I = 0, a 2×2 minor of the pair;
//! the six minors are propagated directly (the pair's exterior product), so that every
//! device's map, multiplied by its D, stays polynomial (a device's own map is the identity
//! plus a rank-one term, whose exterior square is linear in X). So F is entire:
//!
//!   F = c1·m_vh − c2·m_vI,  (c1, c2) = (1, λ²)/(1 + λ²),
//!
//! and with one device q·F is (T) exactly, 4b⁴·F (b = πS/2) the scaled (S) of
//! [`super::characteristic`]. The bare cable's F does not vanish at S = 0 (no trivial root):
//! the string's is sinh(q)/q.
//!
//! Hyperbolics are scaled by e^{−|Re q|·l} per segment, so F and dF/dS are the true ones
//! times a positive factor (as in [`super::characteristic`]).

pub use crate::model::limits::{MAX_DEVICES, MIN_DEVICE_SPACING as MIN_SPACING};

mod beam;

use super::beam::Ends;
use super::characteristic::{CableModel, CharValue, Closed, Dashpot, sag_weights};
use super::complex::{Complex, scaled_sinh_cosh};
use super::device::Device;
use super::network::{Network, NetworkError, Ratio, amplitude_ratio_of};
use std::f64::consts::PI;

type C = Complex<f64>;

/// One device on the cable.
#[derive(Clone, Debug, PartialEq)]
pub struct Attached {
    /// Its index in the list the system was built from (reports name devices by it).
    pub index: usize,
    /// r = x/L, in (0, 1).
    pub position: f64,
    /// The network.
    pub network: Network,
    /// Its reduced N/D.
    pub ratio: Ratio,
    /// Its own roots (the zeros of D) with Im S ≥ 0, S ≠ 0.
    pub own_roots: Vec<C>,
    /// The largest |S| of its own and its far-field roots (those of N − 2D).
    pub far_field_radius: f64,
    /// What its amplitude ratio β is made of, for a device with a mode of its own.
    pub amplitude: Option<(Ratio, Ratio)>,
}

impl Attached {
    /// D and πS·N at `s` as jets in S (`ps` = πS): what the device's map on the minors takes.
    fn jets(&self, s: C, ps: Jet) -> (Jet, Jet) {
        let z = self.ratio.eval(s);
        (Jet { v: z.d, d: z.dd }, ps * Jet { v: z.n, d: z.dn })
    }
}

/// A cable with its devices: everything that fixes the characteristic function (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct System {
    /// Irvine's λ² (0: taut; `inf`: inextensible).
    pub lambda2: f64,
    /// c̄ = c/(mω0), mass-proportional cable damping (the bare taut cable's mode n gets
    /// ζ = c̄/(2n)).
    pub intrinsic: f64,
    /// The devices, by increasing position.
    pub devices: Vec<Attached>,
    /// Bending stiffness: ξ = L√(T/EI) and the end conditions (the taut cable only; `None`:
    /// a string). See `system/beam.rs`.
    pub bending: Option<(f64, Ends)>,
}

/// Why a system cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SystemError {
    /// A device's network is no device.
    #[error("device {index}: {source}")]
    Network {
        /// Index of the device (as given).
        index: usize,
        /// What is wrong.
        source: NetworkError,
    },
    /// A position outside (0, 1) or not a number.
    #[error("device {index}: position {position} is not inside (0, 1)")]
    Position {
        /// Index of the device.
        index: usize,
        /// The position.
        position: f64,
    },
    /// Two devices at the same point.
    #[error(
        "devices {first} and {second} are both at r = {position} (devices need distinct positions)"
    )]
    Overlap {
        /// Index of one.
        first: usize,
        /// Index of the other.
        second: usize,
        /// The position.
        position: f64,
    },
    /// More devices than supported.
    #[error("{0} devices: at most {MAX_DEVICES} per cable")]
    TooMany(usize),
    /// λ² negative or NaN, or c̄ negative or not finite.
    #[error("{field} = {value} is out of range")]
    Cable {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// Bending stiffness with a cable field it is not modelled with.
    #[error("{field} = {value}: {why}")]
    Bending {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        why: &'static str,
    },
    /// A real root with S > 0: the cable buckles on its devices (negative stiffness beyond
    /// the cable's).
    #[error(
        "statically unstable: the characteristic function has a real root S = {root:.4} > 0 (a negative stiffness beyond what the cable can hold)"
    )]
    Unstable {
        /// The root.
        root: f64,
    },
}

impl System {
    /// A system from (position, network) pairs, in any order, checked. The static stability
    /// check is [`System::check_stable`] (it costs a scan of the real axis).
    pub fn new(
        lambda2: f64,
        intrinsic: f64,
        devices: Vec<(f64, Network)>,
    ) -> Result<System, SystemError> {
        if lambda2.is_nan() || lambda2 < 0.0 {
            return Err(SystemError::Cable {
                field: "lambda2",
                value: lambda2,
            });
        }
        if !intrinsic.is_finite() || intrinsic < 0.0 {
            return Err(SystemError::Cable {
                field: "intrinsic damping",
                value: intrinsic,
            });
        }
        if devices.len() > MAX_DEVICES {
            return Err(SystemError::TooMany(devices.len()));
        }
        let mut out = Vec::with_capacity(devices.len());
        for (index, (position, network)) in devices.into_iter().enumerate() {
            if !(position > MIN_SPACING && position < 1.0 - MIN_SPACING) {
                return Err(SystemError::Position { index, position });
            }
            let ratio = network
                .ratio()
                .map_err(|source| SystemError::Network { index, source })?;
            let roots = ratio.d.roots();
            let far = ratio.n.add(&ratio.d.scale(-2.0)).roots();
            let far_field_radius = far
                .iter()
                .chain(&roots)
                .map(|z| z.abs())
                .filter(|r| r.is_finite())
                .fold(0.0, f64::max);
            let own_roots = roots
                .into_iter()
                .filter(|z| z.im >= 0.0 && z.abs() > 0.0)
                .collect();
            let amplitude = network.amplitude_parts();
            out.push((
                index,
                Attached {
                    index,
                    position,
                    network,
                    ratio,
                    own_roots,
                    far_field_radius,
                    amplitude,
                },
            ));
        }
        out.sort_by(|a, b| a.1.position.total_cmp(&b.1.position));
        for w in out.windows(2) {
            if w[1].1.position - w[0].1.position < MIN_SPACING {
                return Err(SystemError::Overlap {
                    first: w[0].0.min(w[1].0),
                    second: w[0].0.max(w[1].0),
                    position: w[0].1.position,
                });
            }
        }
        Ok(System {
            lambda2,
            intrinsic,
            devices: out.into_iter().map(|(_, a)| a).collect(),
            bending: None,
        })
    }

    /// The system on a tensioned beam of stiffness ξ = L√(T/EI) with `ends` (docs/model.md §10).
    /// Bending is modelled on the taut cable, as for one device.
    pub fn with_bending(self, xi: f64, ends: Ends) -> Result<System, SystemError> {
        if !(xi.is_finite() && xi > 0.0) {
            return Err(SystemError::Cable {
                field: "bending xi",
                value: xi,
            });
        }
        if self.lambda2 != 0.0 {
            return Err(SystemError::Bending {
                field: "lambda2",
                value: self.lambda2,
                why: "sag is not modelled with bending stiffness",
            });
        }
        Ok(System {
            bending: Some((xi, ends)),
            ..self
        })
    }

    /// The cable model of the bare cable (for its modes as seeds and band edges).
    pub fn model(&self) -> CableModel<f64> {
        match self.bending {
            Some((xi, ends)) => CableModel::Beam { xi, ends },
            None => CableModel::from_lambda2(self.lambda2),
        }
    }

    /// F(S) and dF/dS (module docs).
    pub fn characteristic(&self, s: C) -> CharValue<f64> {
        if let Some((xi, ends)) = self.bending {
            let beam = beam::Beam {
                xi,
                ends,
                intrinsic: self.intrinsic,
            };
            return beam::characteristic(s, beam, &|z| self.beam_points(z));
        }
        let (ps, w, q) = jets(s, self.intrinsic);
        if self.lambda2 == 0.0 {
            return self.taut_characteristic(s, ps, w, q);
        }
        let mut m = START;
        let mut at = 0.0;
        for dev in &self.devices {
            m = segment(&m, w, &even_functions(w, q, dev.position - at, true));
            let (d, g) = dev.jets(s, ps);
            m = device(&m, d, g);
            at = dev.position;
        }
        m = segment(&m, w, &even_functions(w, q, 1.0 - at, true));
        end_value(&m, self.lambda2)
    }

    /// The devices as the beam's points at `s`: (D, πS·N) with their S-derivatives.
    fn beam_points(&self, s: C) -> Vec<beam::Point> {
        let (ps, _, _) = jets(s, 0.0);
        self.devices
            .iter()
            .map(|dev| {
                let (d, qn) = dev.jets(s, ps);
                beam::Point {
                    position: dev.position,
                    d,
                    qn,
                }
            })
            .collect()
    }

    /// The taut cable's F = m_vh: the minors m_vh and m_v′h alone propagate among
    /// themselves (they are the plain string's (v, v′) from v = 0, v′ = 1), and need only
    /// cosh(ql) and sinh(ql)/q.
    fn taut_characteristic(&self, s: C, ps: Jet, w: Jet, q: C) -> CharValue<f64> {
        let (mut vh, mut v1h) = (Jet::zero(), Jet::ONE);
        let mut at = 0.0;
        for dev in &self.devices {
            (vh, v1h) = taut_segment(vh, v1h, w, &even_functions(w, q, dev.position - at, false));
            let (d, g) = dev.jets(s, ps);
            (vh, v1h) = (d * vh, d * v1h + g * vh);
            at = dev.position;
        }
        let (vh, _) = taut_segment(vh, v1h, w, &even_functions(w, q, 1.0 - at, false));
        CharValue { f: vh.v, df: vh.d }
    }

    /// The system's fast path, where it has one: the closed form of one device
    /// ([`Closed`], docs/model.md §3–§4), with the index (as given) of that device. That is
    ///
    /// - one device of a kind the closed forms know ([`Device::of_network`]: a TMD or tuned
    ///   inerter, a dashpot, a dashpot with a parallel spring, a dashpot on a support), on any
    ///   cable, with or without intrinsic damping or bending;
    /// - a TMD (or tuned inerter) or a dashpot beside a plain dashpot ([`Dashpot`]), on a cable
    ///   without intrinsic damping or bending (of two dashpots, the one given first is the
    ///   device).
    ///
    /// `None`: the transfer-matrix function ([`Self::characteristic`]) is the only one. The
    /// closed form is that function up to a factor that does not vanish (tested in
    /// `system/tests.rs`), so both have the same roots.
    pub fn closed_form(&self) -> Option<(Closed<f64>, usize)> {
        match self.devices.as_slice() {
            [one] => {
                let device = Device::of_network(&one.network)?;
                let closed =
                    Closed::new(self.model(), device, one.position).with_intrinsic(self.intrinsic);
                Some((closed, one.index))
            }
            [a, b] => self.pair(a, b),
            _ => None,
        }
    }

    /// [`Self::closed_form`] of two devices: one beside a plain dashpot.
    fn pair(&self, a: &Attached, b: &Attached) -> Option<(Closed<f64>, usize)> {
        if self.intrinsic != 0.0 || self.bending.is_some() {
            return None;
        }
        let plain = |x: &Attached| matches!(x.network, Network::Dashpot(_));
        let (dev, other) = if plain(b) && (!plain(a) || a.index < b.index) {
            (a, b)
        } else {
            (b, a)
        };
        let Network::Dashpot(coef) = other.network else {
            return None;
        };
        let device = Device::of_network(&dev.network)
            .filter(|d| matches!(d, Device::Tmd { .. } | Device::Viscous { .. }))?;
        let closed = Closed::new(self.model(), device, dev.position).with_dashpot(Dashpot {
            position: other.position,
            coef,
        })?;
        Some((closed, dev.index))
    }

    /// The order of the zero of F at S = 0: each device contributes min(ord N + 1, ord D)
    /// (the terms of F's expansion over subsets of devices all have positive leading
    /// coefficients for positive elements; a negative spring that cancels one is statically
    /// unstable and refused). A spring to ground (D = πS, N = k̄) adds none: its term N·πS
    /// carries the order-1 factor the D term has.
    pub fn zero_multiplicity(&self) -> u32 {
        self.devices
            .iter()
            .map(|d| (d.ratio.n.order_at_zero() + 1).min(d.ratio.d.order_at_zero()) as u32)
            .sum()
    }

    /// The devices' own roots (the zeros of their D) with Im S ≥ 0.
    pub fn own_roots(&self) -> Vec<C> {
        self.devices
            .iter()
            .flat_map(|d| d.own_roots.iter().copied())
            .collect()
    }

    /// The largest |S| of the devices' own roots and of their far-field roots, the zeros of
    /// N − 2D (where F's exponentially large part vanishes, Re S → −∞; see
    /// [`super::device::Device::far_field_polynomial`]).
    pub fn far_field_radius(&self) -> f64 {
        self.devices
            .iter()
            .map(|d| d.far_field_radius)
            .fold(0.0, f64::max)
    }

    /// The devices that add a mode of their own (a TMD, a tuned inerter), in the order they
    /// were given.
    pub fn mass_devices(&self) -> Vec<&Attached> {
        let mut out: Vec<&Attached> = self
            .devices
            .iter()
            .filter(|d| d.network.carries_mass())
            .collect();
        out.sort_by_key(|d| d.index);
        out
    }

    /// The device given as `index`.
    pub fn device(&self, index: usize) -> Option<&Attached> {
        self.devices.iter().find(|d| d.index == index)
    }

    /// |β| of the device given as `index` at `s` (its internal node over the cable point),
    /// if it has one.
    pub fn amplitude_ratio(&self, index: usize, s: C) -> Option<f64> {
        self.device(index)?
            .amplitude
            .as_ref()
            .map(|parts| amplitude_ratio_of(parts, s).abs())
            .filter(|b| b.is_finite())
    }

    /// Refuses a statically unstable system: F changes sign along the positive real axis.
    /// (F is real there; a stable passive system has no root with Re S > 0.)
    pub fn check_stable(&self) -> Result<(), SystemError> {
        let f = |x: f64| self.characteristic(C::real(x)).f.re;
        let hi = (100.0 * self.far_field_radius().max(1.0)).ln();
        let lo = (1e-6f64).ln();
        let samples = 600;
        let mut prev = (lo.exp(), f(lo.exp()));
        for k in 1..=samples {
            let x = (lo + (hi - lo) * k as f64 / samples as f64).exp();
            let fx = f(x);
            if fx == 0.0 || (fx > 0.0) != (prev.1 > 0.0) {
                let root = super::bare::bisect(f, prev.0, x, prev.1);
                return Err(SystemError::Unstable { root });
            }
            prev = (x, fx);
        }
        Ok(())
    }
}

/// The one-device function split as F = D·t_D + N·t_N (it is linear in the device's N and
/// D), for a [`super::characteristic::Closed`] with intrinsic damping: (t_D, dt_D/dS) and
/// (t_N, dt_N/dS) at `s`, on the same scale (module docs).
pub fn one_device_terms(
    lambda2: f64,
    intrinsic: f64,
    position: f64,
    s: C,
) -> (CharValue<f64>, CharValue<f64>) {
    let (ps, w, q) = jets(s, intrinsic);
    // The part before the device is common to both terms, and so are the far segment's
    // functions: each is computed once.
    let all = lambda2 != 0.0;
    let near = segment(&START, w, &even_functions(w, q, position, all));
    let far = even_functions(w, q, 1.0 - position, all);
    // t_D: the device map with D = 1, N = 0 is the identity; t_N: D = 0, πS·N = πS.
    let td = segment(&near, w, &far);
    let tn = segment(&device(&near, Jet::zero(), ps), w, &far);
    (end_value(&td, lambda2), end_value(&tn, lambda2))
}

/// [`one_device_terms`] on the tensioned beam (ξ, ends) with intrinsic damping: the
/// several-device function ([`beam`]) with the device's map at D = 1, N = 0 (t_D) and at
/// D = 0, πS·N = πS (t_N), on one scale.
pub fn one_device_beam_terms(
    (xi, ends): (f64, Ends),
    intrinsic: f64,
    position: f64,
    s: C,
) -> (CharValue<f64>, CharValue<f64>) {
    let beam = beam::Beam {
        xi,
        ends,
        intrinsic,
    };
    // The points are evaluated at the guard's nodes too: t_N's πS is the node's.
    let td = beam::characteristic(s, beam, &|_| {
        vec![beam::Point {
            position,
            d: Jet::ONE,
            qn: Jet::zero(),
        }]
    });
    let tn = beam::characteristic(s, beam, &|z| {
        vec![beam::Point {
            position,
            d: Jet::zero(),
            qn: jets(z, 0.0).0,
        }]
    });
    (td, tn)
}

/// πS and w = q² = π²(S² + c̄S) at `s`, with their S-derivatives, and q = √w.
fn jets(s: C, intrinsic: f64) -> (Jet, Jet, C) {
    let ps = Jet {
        v: s.scale(PI),
        d: C::real(PI),
    };
    let w = Jet {
        v: (s * s + s.scale(intrinsic)).scale(PI * PI),
        d: (s.scale(2.0) + C::real(intrinsic)).scale(PI * PI),
    };
    (ps, w, w.v.sqrt())
}

/// The minors at x = 0: the first solution (v′ = 1) against the second (h = 1).
const START: [Jet; 6] = {
    let mut m = [Jet::ZERO; 6];
    m[V1_H] = Jet::ONE;
    m
};

/// F = c1·m_vh − c2·m_vI from the minors at x = 1.
fn end_value(m: &[Jet; 6], lambda2: f64) -> CharValue<f64> {
    let (c1, c2) = sag_weights(lambda2);
    let f = m[V_H].scale(c1) - m[V_I].scale(c2);
    CharValue { f: f.v, df: f.d }
}

// Indices of the minors m_ab of the state (v, v′, I, h), in the order
// (v v′), (v I), (v h), (v′ I), (v′ h), (I h).
const V_I: usize = 1;
const V_H: usize = 2;
const V1_I: usize = 3;
const V1_H: usize = 4;

/// The segment's transfer matrix acting on the minors, m′ = K·m, K_(ab),(cd) =
/// Φ_ac·Φ_bd − Φ_ad·Φ_bc for the state's Φ = [[e0, e1, 0, e2], [w·e1, e0, 0, e1],
/// [e1, e2, 1, e3], [0, 0, 0, 1]], written out with cosh² − sinh² = 1 so that no entry is a
/// difference of growing exponentials (Φ's eigenvalues are e^{±ql}, 1, 1: K's grow no faster
/// than e^{|Re q|·l}, and every entry below is a single even function of that size).
fn segment(m: &[Jet; 6], w: Jet, e: &Even) -> [Jet; 6] {
    let l = e.length;
    let one = Jet::constant(e.sigma);
    let we1 = w * e.e1;
    let [vv1, vi, vh, v1i, v1h, ih] = *m;
    let mut out = [Jet::zero(); 6];
    out[0] = one * vv1 + e.e1 * vh + e.e2 * v1h;
    out[V_I] = e.e0 * vi + e.e4 * vh + e.e1 * v1i + e.e5 * v1h - e.e2 * (vv1 + ih);
    out[V_H] = e.e0 * vh + e.e1 * v1h;
    out[V1_I] = we1 * vi + e.e0 * v1i + e.e4 * v1h - e.e1 * (vv1 + ih + vh.scale(l));
    out[V1_H] = we1 * vh + e.e0 * v1h;
    out[5] = e.e1 * vh + e.e2 * v1h + one * ih;
    out
}

/// [`segment`] on the taut cable's two minors (m_vh, m_v′h).
#[inline(always)]
fn taut_segment(vh: Jet, v1h: Jet, w: Jet, e: &Even) -> (Jet, Jet) {
    (e.e0 * vh + e.e1 * v1h, w * e.e1 * vh + e.e0 * v1h)
}

/// A device's map on the minors, times its D: v′ gains g·v (g = πS·N), every state D.
fn device(m: &[Jet; 6], d: Jet, g: Jet) -> [Jet; 6] {
    let mut out = [Jet::zero(); 6];
    for k in 0..6 {
        out[k] = d * m[k];
    }
    out[V1_I] = out[V1_I] + g * m[V_I];
    out[V1_H] = out[V1_H] + g * m[V_H];
    out
}

/// Entire even functions of q (so functions of w = q²) for a segment of length l, each times
/// σ = e^{−|Re q|·l}, with their S-derivatives:
/// e0 = cosh(ql), e1 = sinh(ql)/q, e2 = (cosh(ql) − 1)/q², e3 = (sinh(ql)/q − l)/q²,
/// e4 = (sinh(ql)/q − l·cosh(ql))/q² = e3 − l·e2, e5 = (2·e2 − l·e1)/q².
struct Even {
    e0: Jet,
    e1: Jet,
    e2: Jet,
    #[cfg_attr(not(test), allow(dead_code))]
    e3: Jet,
    e4: Jet,
    e5: Jet,
    sigma: f64,
    /// l.
    length: f64,
}

/// |w|·l² below which the power series are used (the closed forms divide differences by w).
const SERIES_BELOW: f64 = 4.0;
/// Terms of the series: for |x| < 4 the last, 4^15/30!, is below 1e-23.
const SERIES_TERMS: usize = 16;
/// A series term |x|^k/(2k)! below this ends the sum (its sum is 1 + O(|x|)).
const SERIES_CUTOFF: f64 = 1e-18;
/// 1/n!, n = 0 .. 2·SERIES_TERMS + 4.
const INV_FACTORIAL: [f64; 2 * SERIES_TERMS + 4] = {
    let mut t = [1.0; 2 * SERIES_TERMS + 4];
    let mut n = 1;
    while n < t.len() {
        t[n] = t[n - 1] / n as f64;
        n += 1;
    }
    t
};

/// The even functions of a segment of length `l`, q = √w given; `all`: e2 … e5 as well
/// (the sagging cable's minors need them, the taut cable's only e0 and e1).
fn even_functions(w: Jet, q: C, l: f64, all: bool) -> Even {
    let z = q.scale(l);
    let sigma = (-z.re.abs()).exp();
    let x = w.v.scale(l * l);
    // Values, and derivatives with respect to w.
    let mut vals = [C::zero(); 6];
    let mut dw = [C::zero(); 6];
    if x.abs() < SERIES_BELOW {
        // e_j = l^j·Σ x^k/(2k + j)!  (j = 0..3),  e5 = −l⁴·Σ 2(k + 1)·x^k/(2k + 4)!;
        // d/dw = l²·d/dx. One pass over the powers of x for all of them.
        let top = if all { 4 } else { 2 };
        let mut sums = [C::zero(); 5];
        let mut dsums = [C::zero(); 5];
        let mut power = C::one(); // x^k
        let mut power_prev = C::zero(); // x^{k−1}
        let (size, mut size_k) = (x.abs(), 1.0); // |x|, |x|^k
        for k in 0..SERIES_TERMS {
            // The remaining terms fall faster than geometrically: stop once they are below
            // the last digit (short segments need a few).
            if size_k * INV_FACTORIAL[2 * k] < SERIES_CUTOFF {
                break;
            }
            for j in 0..top {
                let a = INV_FACTORIAL[2 * k + j];
                sums[j] += power.scale(a);
                dsums[j] += power_prev.scale(k as f64 * a);
            }
            if all {
                let a = -2.0 * (k + 1) as f64 * INV_FACTORIAL[2 * k + 4];
                sums[4] += power.scale(a);
                dsums[4] += power_prev.scale(k as f64 * a);
            }
            power_prev = power;
            power *= x;
            size_k *= size;
        }
        let mut lj = sigma;
        for j in 0..top {
            vals[j] = sums[j].scale(lj);
            dw[j] = dsums[j].scale(lj * l * l);
            lj *= l;
        }
        if all {
            let l4 = l.powi(4) * sigma;
            vals[5] = sums[4].scale(l4);
            dw[5] = dsums[4].scale(l4 * l * l);
        }
    } else {
        let (sh, ch) = scaled_sinh_cosh(z);
        let e1 = sh / q;
        vals[0] = ch;
        vals[1] = e1;
        dw[0] = e1.scale(0.5 * l);
        // d(sinh(ql)/q)/dw = (l·cosh(ql) − sinh(ql)/q)/(2w)
        dw[1] = (ch.scale(l) - e1).scale(0.5) / w.v;
        if all {
            let e2 = (ch - C::real(sigma)) / w.v;
            let e3 = (e1 - C::real(l * sigma)) / w.v;
            let e5 = (e2.scale(2.0) - e1.scale(l)) / w.v;
            let d2 = (e1.scale(0.5 * l) - e2) / w.v;
            let d3 = (e2.scale(l) - e3.scale(3.0)) / w.v.scale(2.0);
            let d5 = (d2.scale(2.0) - dw[1].scale(l) - e5) / w.v;
            vals[2] = e2;
            vals[3] = e3;
            vals[5] = e5;
            dw[2] = d2;
            dw[3] = d3;
            dw[5] = d5;
        }
    }
    let jet = |j: usize| Jet {
        v: vals[j],
        d: dw[j] * w.d,
    };
    let (e2, e3) = (jet(2), jet(3));
    Even {
        e0: jet(0),
        e1: jet(1),
        e2,
        e3,
        e4: e3 - e2.scale(l),
        e5: jet(5),
        sigma,
        length: l,
    }
}

/// A value with its S-derivative (forward-mode differentiation of the transfer matrices).
#[derive(Clone, Copy, Debug)]
struct Jet {
    v: C,
    d: C,
}

impl Jet {
    const ZERO: Jet = Jet {
        v: C::new(0.0, 0.0),
        d: C::new(0.0, 0.0),
    };
    const ONE: Jet = Jet {
        v: C::new(1.0, 0.0),
        d: C::new(0.0, 0.0),
    };
    fn zero() -> Self {
        Jet::ZERO
    }
    fn constant(c: f64) -> Self {
        Jet {
            v: C::real(c),
            d: C::zero(),
        }
    }
    fn scale(self, k: f64) -> Self {
        Jet {
            v: self.v.scale(k),
            d: self.d.scale(k),
        }
    }
}

impl std::ops::Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}

impl std::ops::Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}

impl std::ops::Mul for Jet {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}

impl std::ops::Div for Jet {
    type Output = Jet;
    fn div(self, o: Jet) -> Jet {
        let inv = o.v.recip();
        let v = self.v * inv;
        Jet {
            v,
            d: (self.d - v * o.d) * inv,
        }
    }
}

impl Jet {
    /// The principal square root (not at 0).
    fn sqrt(self) -> Jet {
        let v = self.v.sqrt();
        Jet {
            v,
            d: self.d / v.scale(2.0),
        }
    }
}

#[cfg(test)]
mod tests;

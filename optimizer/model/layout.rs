//! Several linear devices on one cable, and intrinsic cable damping: the transfer-matrix
//! characteristic function of docs/model.md §9, for the taut and the sagging cable; with bending
//! stiffness (the tensioned beam of §10) in `layout/beam.rs`, through the same [`Layout`].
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
use super::characteristic::{CableModel, CharValue, Dashpot, System, sag_weights};
use super::complex::{Complex, scaled_sinh_cosh};
use super::device::Device;
use super::network::{Network, NetworkError, Ratio, amplitude_ratio_of};
use std::f64::consts::PI;

type C = Complex<f64>;

/// One device on the cable.
#[derive(Clone, Debug, PartialEq)]
pub struct Attached {
    /// Its index in the list the layout was built from (reports name devices by it).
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

/// A cable with its devices: everything that fixes the characteristic function.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Irvine's λ² (0: taut; `inf`: inextensible).
    pub lambda2: f64,
    /// c̄ = c/(mω0), mass-proportional cable damping (the bare taut cable's mode n gets
    /// ζ = c̄/(2n)).
    pub intrinsic: f64,
    /// The devices, by increasing position.
    pub devices: Vec<Attached>,
    /// Bending stiffness: ξ = L√(T/EI) and the end conditions (the taut cable only; `None`:
    /// a string). See `layout/beam.rs`.
    pub bending: Option<(f64, Ends)>,
}

/// Why a layout cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LayoutError {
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

impl Layout {
    /// A layout from (position, network) pairs, in any order, checked. The static stability
    /// check is [`Layout::check_stable`] (it costs a scan of the real axis).
    pub fn new(
        lambda2: f64,
        intrinsic: f64,
        devices: Vec<(f64, Network)>,
    ) -> Result<Layout, LayoutError> {
        if lambda2.is_nan() || lambda2 < 0.0 {
            return Err(LayoutError::Cable {
                field: "lambda2",
                value: lambda2,
            });
        }
        if !intrinsic.is_finite() || intrinsic < 0.0 {
            return Err(LayoutError::Cable {
                field: "intrinsic damping",
                value: intrinsic,
            });
        }
        if devices.len() > MAX_DEVICES {
            return Err(LayoutError::TooMany(devices.len()));
        }
        let mut out = Vec::with_capacity(devices.len());
        for (index, (position, network)) in devices.into_iter().enumerate() {
            if !(position > MIN_SPACING && position < 1.0 - MIN_SPACING) {
                return Err(LayoutError::Position { index, position });
            }
            let ratio = network
                .ratio()
                .map_err(|source| LayoutError::Network { index, source })?;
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
                return Err(LayoutError::Overlap {
                    first: w[0].0.min(w[1].0),
                    second: w[0].0.max(w[1].0),
                    position: w[0].1.position,
                });
            }
        }
        Ok(Layout {
            lambda2,
            intrinsic,
            devices: out.into_iter().map(|(_, a)| a).collect(),
            bending: None,
        })
    }

    /// The layout on a tensioned beam of stiffness ξ = L√(T/EI) with `ends` (docs/model.md §10).
    /// Bending is modelled on the taut cable, as for one device.
    pub fn with_bending(self, xi: f64, ends: Ends) -> Result<Layout, LayoutError> {
        if !(xi.is_finite() && xi > 0.0) {
            return Err(LayoutError::Cable {
                field: "bending xi",
                value: xi,
            });
        }
        if self.lambda2 != 0.0 {
            return Err(LayoutError::Bending {
                field: "lambda2",
                value: self.lambda2,
                why: "sag is not modelled with bending stiffness",
            });
        }
        Ok(Layout {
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

    /// The layout as one device beside a grounded dashpot ([`super::characteristic::Dashpot`]),
    /// where it is one: two devices, one a plain dashpot and the other a TMD (or tuned inerter,
    /// the same network) or a dashpot, on a cable without intrinsic damping. Returns the
    /// system and the index (as given) of its device. The closed form is the same function as
    /// [`Self::characteristic`] up to a factor that does not vanish (tested below).
    pub fn as_pair(&self) -> Option<(System<f64>, usize)> {
        let [a, b] = self.devices.as_slice() else {
            return None;
        };
        if self.intrinsic != 0.0 || self.bending.is_some() {
            return None;
        }
        // The device is the one that is not a plain dashpot (of two dashpots, the one given
        // first).
        let plain = |x: &Attached| matches!(x.network, Network::Dashpot(_));
        let (dev, other) = if plain(b) && (!plain(a) || a.index < b.index) {
            (a, b)
        } else {
            (b, a)
        };
        let Network::Dashpot(c) = other.network else {
            return None;
        };
        let dashpot = (other.position, c);
        let device = match (&dev.network, dev.network.tmd_elements()) {
            (Network::Dashpot(coef), _) => Device::Viscous { coef: *coef },
            (_, Some((k, c, mu))) if mu > 0.0 && k > 0.0 => {
                let nu = (k / (mu * PI * PI)).sqrt();
                Device::Tmd {
                    mass_ratio: mu,
                    freq_ratio: nu,
                    damping_ratio: c / (mu * nu),
                }
            }
            _ => return None,
        };
        let system = System::new(self.model(), device, dev.position).with_dashpot(Dashpot {
            position: dashpot.0,
            coef: dashpot.1,
        })?;
        Some((system, dev.index))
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

    /// Refuses a statically unstable layout: F changes sign along the positive real axis.
    /// (F is real there; a stable passive system has no root with Re S > 0.)
    pub fn check_stable(&self) -> Result<(), LayoutError> {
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
                return Err(LayoutError::Unstable { root });
            }
            prev = (x, fx);
        }
        Ok(())
    }
}

/// The one-device function split as F = D·t_D + N·t_N (it is linear in the device's N and
/// D), for a [`super::characteristic::System`] with intrinsic damping: (t_D, dt_D/dS) and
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
mod tests {
    use super::*;
    use crate::model::{Device, System};

    fn points() -> Vec<C> {
        vec![
            C::new(-0.07, 1.15),
            C::new(-1.3, 0.4),
            C::new(0.01, 3.7),
            C::new(-3.0, 0.0),
            C::new(-0.02, 0.05),
            C::new(-40.0, 7.0),
        ]
    }

    fn single(device: Device<f64>) -> Network {
        match device {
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
            Device::None => unreachable!(),
        }
    }

    fn devices() -> Vec<Device<f64>> {
        vec![
            Device::Tmd {
                mass_ratio: 0.05,
                freq_ratio: 1.05,
                damping_ratio: 0.12,
            },
            Device::Viscous { coef: 0.4 },
            Device::SpringDashpot {
                stiffness: 3.0,
                coef: 0.2,
            },
            Device::SupportedViscous {
                coef: 0.9,
                support: 12.0,
            },
        ]
    }

    /// The ratio of two values that should be positive multiples of each other, checked.
    fn assert_positive_multiple(ours: C, theirs: C, what: &str) {
        let ratio = ours / theirs;
        assert!(
            ratio.re > 0.0 && ratio.im.abs() < 1e-9 * ratio.re,
            "{what}: ratio {ratio:?} ({ours:?} vs {theirs:?})"
        );
    }

    #[test]
    fn one_device_on_the_string_is_t() {
        // q·F is (T), to a positive constant (the network's D is monic, the spring-dashpot's
        // in docs/model.md §2 is πS); with it F' too: (T)' = k·(F + q·F').
        for dev in devices() {
            for r1 in [0.02, 0.27, 0.5] {
                let layout = Layout::new(0.0, 0.0, vec![(r1, single(dev))]).unwrap();
                let system = System::new(CableModel::Taut, dev, r1);
                let first = |s: C| s.scale(PI) * layout.characteristic(s).f;
                let k = (system.characteristic(C::new(-0.1, 0.7)).f / first(C::new(-0.1, 0.7))).re;
                assert!(k > 0.0);
                for s in points() {
                    let ours = layout.characteristic(s);
                    let theirs = system.characteristic(s);
                    let q = s.scale(PI);
                    let f = (q * ours.f).scale(k);
                    let df = (ours.f.scale(PI) + q * ours.df).scale(k);
                    let tol = 1e-10 * (theirs.f.abs() + theirs.df.abs());
                    assert!(
                        (f - theirs.f).abs() < tol,
                        "{dev:?} {r1} {s:?}: {f:?} vs {:?}",
                        theirs.f
                    );
                    assert!((df - theirs.df).abs() < tol, "{dev:?} {r1} {s:?} df");
                }
            }
        }
    }

    #[test]
    fn one_device_on_the_sagging_cable_is_s() {
        for lambda2 in [0.7, 60.0, f64::INFINITY] {
            for dev in devices() {
                let layout = Layout::new(lambda2, 0.0, vec![(0.27, single(dev))]).unwrap();
                let system = System::new(CableModel::Sag { lambda2 }, dev, 0.27);
                for s in points() {
                    let b = s.scale(PI / 2.0);
                    let ours = layout.characteristic(s).f * (b * b * b * b).scale(4.0);
                    assert_positive_multiple(ours, system.characteristic(s).f, "(S)");
                }
            }
        }
    }

    /// Points S for the beam with ξ: `points()` and two within the degeneracy guard near
    /// ±ξ/(2π).
    fn beam_points(xi: f64) -> Vec<C> {
        let sb = xi / (2.0 * PI);
        let mut out = points();
        out.push(C::new(sb * (1.0 + 1e-4), 2e-4 * sb));
        out.push(C::new(-sb * (1.0 + 2e-3), 0.0));
        out
    }

    #[test]
    fn one_device_on_the_beam_is_the_beam_s_function() {
        // The compound-matrix F of one device is D·t_D + N·t_N of model/beam.rs (derived from
        // the 4×4 continuity conditions in closed form) to a positive constant (the networks'
        // normalisation of N/D), with F' too, on both sides of the degeneracy guard.
        for ends in Ends::ALL {
            for xi in [6.0, 60.0, 700.0] {
                for dev in devices() {
                    for r1 in [0.02, 0.3, 0.75] {
                        let layout = Layout::new(0.0, 0.0, vec![(r1, single(dev))])
                            .unwrap()
                            .with_bending(xi, ends)
                            .unwrap();
                        let system = System::new(CableModel::Beam { xi, ends }, dev, r1);
                        let at = C::new(-0.1, 0.7);
                        let k = system.characteristic(at).f / layout.characteristic(at).f;
                        assert!(k.re > 0.0 && k.im.abs() < 1e-9 * k.re, "{k:?}");
                        for s in beam_points(xi) {
                            let ours = layout.characteristic(s);
                            let theirs = system.characteristic(s);
                            let tol = 1e-9 * (theirs.f.abs() + theirs.df.abs());
                            let what = format!("{ends:?} ξ {xi} {dev:?} r {r1} S {s:?}");
                            assert!(
                                (ours.f * k - theirs.f).abs() < tol,
                                "{what}: {:?} vs {:?}",
                                ours.f * k,
                                theirs.f
                            );
                            assert!(
                                (ours.df * k - theirs.df).abs() < tol,
                                "{what}: F' {:?} vs {:?}",
                                ours.df * k,
                                theirs.df
                            );
                        }
                    }
                }
            }
        }
    }

    /// det·ΠD_j/F at `s` of `devices` on the beam (ξ, ends) with intrinsic damping c̄: the
    /// piecewise boundary-value problem's determinant (model/beam_field.rs) is affine in each
    /// device term Z_j = πS·N_j/D_j, as F/ΠD_j is, with a factor of S alone, so this ratio
    /// does not depend on the devices (F checked finite on the way).
    fn boundary_value_ratio(
        devices: Vec<(f64, Network)>,
        c_bar: f64,
        (xi, ends): (f64, Ends),
        s: C,
    ) -> C {
        let layout = Layout::new(0.0, c_bar, devices)
            .unwrap()
            .with_bending(xi, ends)
            .unwrap();
        let mut prod_d = C::one();
        let terms: Vec<(f64, C)> = layout
            .devices
            .iter()
            .map(|d| {
                let z = d.ratio.eval(s);
                prod_d *= z.d;
                (d.position, s.scale(PI) * z.n / z.d)
            })
            .collect();
        let f = layout.characteristic(s);
        assert!(f.f.is_finite() && f.df.is_finite(), "F {f:?}");
        crate::model::beam_field::determinant_with(s, c_bar, &terms, xi, ends) * prod_d / f.f
    }

    #[test]
    fn several_devices_on_the_beam_have_the_boundary_value_problem_s_roots() {
        // An independent discretisation: the 4(p + 1)-square matrix of the beam's pieces with
        // its continuity and shear-jump conditions (model/beam_field.rs). Its determinant is
        // affine in each device term Z_j = q·N_j/D_j, as F/ΠD_j is, with a factor of S alone:
        // det·ΠD_j/F must not depend on the devices.
        let sets: [Vec<(f64, Network)>; 3] = [
            vec![
                (0.03, Network::viscous(0.5, None, None)),
                (0.45, Network::tmd(0.02, 0.95, 0.1)),
            ],
            vec![
                (0.03, Network::tmd(0.05, 1.3, 0.3)),
                (0.45, Network::viscous(2.0, Some(-1.0), Some(30.0))),
            ],
            vec![
                (0.03, Network::viscous(0.1, Some(5.0), None)),
                (0.45, Network::tmd(0.01, 2.0, 0.05)),
            ],
        ];
        let third = (0.9, Network::tmd(0.03, 0.8, 0.2));
        for ends in Ends::ALL {
            for xi in [8.0, 50.0, 150.0] {
                for s in [
                    C::new(-0.07, 1.15),
                    C::new(-0.3, 2.6),
                    C::new(-2.0, 0.0),
                    C::new(0.05, 4.2),
                ] {
                    // Intrinsic damping enters both as κ² = π²(S² + c̄S).
                    for (with_third, c_bar) in
                        [(false, 0.0), (true, 0.0), (false, 0.05), (true, 0.05)]
                    {
                        let ratios: Vec<C> = sets
                            .iter()
                            .map(|set| {
                                let mut devices = set.clone();
                                if with_third {
                                    devices.push(third.clone());
                                }
                                boundary_value_ratio(devices, c_bar, (xi, ends), s)
                            })
                            .collect();
                        for r in &ratios[1..] {
                            assert!(
                                (*r / ratios[0] - C::one()).abs() < 1e-8,
                                "{ends:?} ξ {xi} c̄ {c_bar} S {s:?} third {with_third}: {ratios:?}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn random_beam_layouts_have_the_boundary_value_problem_s_roots() {
        // The fixed sets above, randomised (fixed seed, 300 cases): 1–4 devices of five kinds at random
        // positions, ξ log-uniform in 5–2000, either ends, S anywhere in the band the
        // solver searches (the degeneracy guard included). At each S two device sets at the
        // same positions give the same det·ΠD_j/F.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let network = |u: &mut dyn FnMut() -> f64| -> Network {
            let x = u();
            match (u() * 5.0) as usize {
                0 => Network::viscous(0.05 + 5.0 * x, None, None),
                1 => Network::tmd(0.005 + 0.05 * x, 0.7 + u(), 0.02 + 0.5 * u()),
                2 => Network::inerter(0.01 + x, 0.7 + u(), 0.02 + 0.5 * u()),
                3 => Network::viscous(0.1 + 3.0 * x, Some(0.5 + 5.0 * u()), None),
                _ => Network::viscous(0.1 + 3.0 * x, None, Some(1.0 + 50.0 * u())),
            }
        };
        for case in 0..300 {
            let p = 1 + (uniform() * 4.0) as usize;
            let mut positions: Vec<f64> = Vec::new();
            while positions.len() < p {
                let r = 0.01 + 0.98 * uniform();
                if positions.iter().all(|q: &f64| (q - r).abs() > 0.01) {
                    positions.push(r);
                }
            }
            let guard = case % 10 == 0;
            // Inside the guard circle around ξ/2π the string-like family grows like e^{ξ/2}
            // over a piece: the boundary-value problem (unscaled) overflows beyond ξ ≈ 200.
            let xi = 5.0 * (if guard { 40f64 } else { 400f64 }).powf(uniform());
            let ends = if uniform() < 0.5 {
                Ends::Clamped
            } else {
                Ends::Hinged
            };
            let c_bar = if uniform() < 0.5 {
                0.0
            } else {
                0.1 * uniform()
            };
            // The families meet where S² + c̄S = ξ²/(4π²).
            let meet = 0.5 * ((c_bar * c_bar + xi * xi / (PI * PI)).sqrt() - c_bar);
            let s = if guard {
                C::new(meet * (1.0 + 0.002 * (uniform() - 0.5)), 0.01 * uniform())
            } else {
                C::new(-3.0 * uniform() + 0.2, 8.0 * uniform())
            };
            let ratio =
                |devices: Vec<(f64, Network)>| boundary_value_ratio(devices, c_bar, (xi, ends), s);
            let first: Vec<(f64, Network)> = positions
                .iter()
                .map(|&r| (r, network(&mut uniform)))
                .collect();
            let second: Vec<(f64, Network)> = positions
                .iter()
                .map(|&r| (r, network(&mut uniform)))
                .collect();
            let (a, b) = (ratio(first.clone()), ratio(second.clone()));
            assert!(
                (b / a - C::one()).abs() < 1e-7,
                "case {case}: {ends:?} ξ {xi} c̄ {c_bar} S {s:?} {first:?} / {second:?}: {a:?} vs {b:?}"
            );
        }
    }

    #[test]
    fn the_damped_bare_beam_has_mass_proportional_modal_damping() {
        // Mass-proportional damping keeps the undamped beam's modes: S² + c̄S + ω_n² = 0, with
        // ω_n the hinged beam's n√(1 + (nπ/ξ)²) or the clamped beam's (model/bare.rs), as a
        // layout without devices and as one device of no impedance.
        let c_bar = 0.04;
        for ends in Ends::ALL {
            for xi in [8.0, 120.0] {
                let model = CableModel::Beam { xi, ends };
                let bare = crate::model::bare_modes(&model, 4);
                let layout = Layout::new(0.0, c_bar, vec![])
                    .unwrap()
                    .with_bending(xi, ends)
                    .unwrap();
                let one = System::new(model, Device::None, 0.3).with_intrinsic(c_bar);
                let (a, b) = (
                    crate::roots::solve_modes(&layout, 4),
                    crate::roots::solve_modes(&one, 4),
                );
                assert!(a.verified && b.verified);
                for n in 1..=4 {
                    let w = bare[n - 1].freq;
                    if ends == Ends::Hinged {
                        let k = n as f64 * PI / xi;
                        assert!((w / (n as f64 * (1.0 + k * k).sqrt()) - 1.0).abs() < 1e-12);
                    }
                    let want = C::new(-0.5 * c_bar, (w * w - 0.25 * c_bar * c_bar).sqrt());
                    for got in [a.cable(n), b.cable(n)] {
                        let got = got.unwrap().s.unwrap();
                        assert!(
                            (got - want).abs() < 1e-10 * w,
                            "{ends:?} ξ {xi} mode {n}: {got:?} vs {want:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn four_devices_on_a_very_slender_beam_are_the_string_s() {
        // ξ = 10⁵ (the top of the range): the beam's roots with four devices (a dashpot, a TMD
        // and a tuned inerter 2·10⁻⁶ L apart, a negative spring) tend to the string's
        // transfer-matrix roots, O(1/ξ) away, through the compound-matrix code's whole range
        // of scales (boundary layers of width 10⁻⁵).
        let devices = vec![
            (0.02, Network::viscous(3.0, None, None)),
            (0.3, Network::tmd(0.02, 1.0, 0.1)),
            (0.300002, Network::inerter(0.1, 2.0, 0.05)),
            (0.99, Network::Spring(-0.5)),
        ];
        let string = Layout::new(0.0, 0.0, devices.clone()).unwrap();
        let reference = crate::roots::solve_modes(&string, 3);
        for ends in Ends::ALL {
            let beam = Layout::new(0.0, 0.0, devices.clone())
                .unwrap()
                .with_bending(1e5, ends)
                .unwrap();
            beam.check_stable().unwrap();
            let spectrum = crate::roots::solve_modes(&beam, 3);
            assert!(spectrum.verified);
            for n in 1..=3 {
                let (a, b) = (
                    spectrum.cable(n).unwrap().s.unwrap(),
                    reference.cable(n).unwrap().s.unwrap(),
                );
                assert!(
                    (a - b).abs() < 1e-4 * b.abs(),
                    "{ends:?} mode {n}: {a:?} vs {b:?}"
                );
            }
        }
    }

    #[test]
    fn beam_derivative_matches_finite_differences() {
        // F carries e^{−Re σ}, σ = p₁ + p₂ (module docs of model/layout/beam.rs): unscale,
        // then difference, away from and within the degeneracy guard.
        for ends in Ends::ALL {
            let xi = 40.0;
            let layout = Layout::new(
                0.0,
                0.0,
                vec![
                    (0.6, Network::tmd(0.02, 0.9, 0.1)),
                    (0.03, Network::viscous(0.5, Some(-2.0), Some(40.0))),
                ],
            )
            .unwrap()
            .with_bending(xi, ends)
            .unwrap();
            let unscaled = |s: C| {
                let q2 = (s * s).scale(PI * PI);
                let w = (C::one() - q2.scale(4.0 / (xi * xi))).sqrt();
                let p1 = (q2.scale(2.0) / (w + 1.0)).sqrt();
                let p2 = (w + 1.0).scale(0.5 * xi * xi).sqrt();
                (p1.re + p2.re).exp()
            };
            let h = 1e-6;
            for s in [
                C::new(-0.07, 1.15),
                C::new(-0.4, 2.6),
                C::new(6.3662, 0.001),
            ] {
                let f = |z: C| layout.characteristic(z).f.scale(unscaled(z));
                let fd = (f(s + C::new(h, 0.0)) - f(s - C::new(h, 0.0))).scale(0.5 / h);
                let an = layout.characteristic(s).df.scale(unscaled(s));
                assert!(
                    (fd - an).abs() < 1e-6 * (f(s).abs() + an.abs()),
                    "{ends:?} {s:?}: {fd:?} vs {an:?}"
                );
            }
        }
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let two = Layout::new(
            2.0,
            0.03,
            vec![
                (0.6, Network::tmd(0.02, 0.9, 0.1)),
                (0.03, Network::viscous(0.5, Some(-2.0), Some(40.0))),
            ],
        )
        .unwrap();
        // The returned F is the true one times e^{−|Re q|}, q = π√(S² + c̄S) (one factor per
        // unit length): unscale, then difference.
        let unscaled = |s: C| {
            let q = (s * s + s.scale(0.03)).sqrt().scale(PI);
            q.re.abs().exp()
        };
        let h = 1e-6;
        for s in [C::new(-0.07, 1.15), C::new(-0.4, 2.6), C::new(-0.01, 0.1)] {
            let f = |z: C| two.characteristic(z).f.scale(unscaled(z));
            let fd = (f(s + C::new(h, 0.0)) - f(s - C::new(h, 0.0))).scale(0.5 / h);
            let an = two.characteristic(s).df.scale(unscaled(s));
            assert!(
                (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                "{s:?}: {fd:?} vs {an:?}"
            );
        }
    }

    #[test]
    fn dashpot_pair_closed_form_is_the_transfer_matrix_function() {
        // The pair's closed form (characteristic.rs, Dashpot) against this module's
        // transfer-matrix F of the same two devices: q·F (string) or 4b⁴·F (sagging cable) is
        // a positive multiple of it at every S, the device on either side of the dashpot; and
        // its F' matches a central difference of the unscaled F (scale e^{−|Re πS|}).
        let cases = [(0.4, 0.03, 0.8), (0.03, 0.6, 2.0), (0.5, 0.97, 0.3)];
        for lambda2 in [0.0, 0.7, 60.0, f64::INFINITY] {
            for &(r1, rv, xi) in &cases {
                for dev in devices() {
                    let layout = Layout::new(
                        lambda2,
                        0.0,
                        vec![(r1, single(dev)), (rv, Network::Dashpot(xi))],
                    )
                    .unwrap();
                    let pair = System::new(CableModel::from_lambda2(lambda2), dev, r1)
                        .with_dashpot(crate::model::Dashpot {
                            position: rv,
                            coef: xi,
                        })
                        .unwrap();
                    match dev {
                        Device::SpringDashpot { .. } | Device::SupportedViscous { .. } => {
                            assert!(layout.as_pair().is_none())
                        }
                        _ => {
                            let (found, index) = layout.as_pair().unwrap();
                            assert_eq!(index, 0);
                            for (x, y) in [
                                (found.position, r1),
                                (found.dashpot.unwrap().position, rv),
                                (found.dashpot.unwrap().coef, xi),
                            ] {
                                assert!((x - y).abs() < 1e-12);
                            }
                            use crate::model::DeviceParam as P;
                            for p in [P::MassRatio, P::FreqRatio, P::DampingRatio, P::ViscousCoef] {
                                let (x, y) = (found.device.param(p), dev.param(p));
                                assert_eq!(x.is_some(), y.is_some(), "{p:?}");
                                if let (Some(x), Some(y)) = (x, y) {
                                    assert!((x - y).abs() < 1e-12, "{p:?}");
                                }
                            }
                        }
                    }
                    for s in points() {
                        let b = s.scale(PI / 2.0);
                        let factor = if lambda2 == 0.0 {
                            s.scale(PI)
                        } else {
                            (b * b * b * b).scale(4.0)
                        };
                        let what = format!("λ² {lambda2} {dev:?} r1 {r1} rv {rv} at {s:?}");
                        assert_positive_multiple(
                            layout.characteristic(s).f * factor,
                            pair.characteristic(s).f,
                            &what,
                        );
                        let unscaled =
                            |z: C| pair.characteristic(z).f.scale((PI * z.re).abs().exp());
                        let h = 1e-6 * (1.0 + s.abs());
                        let fd = (unscaled(s + C::new(h, 0.0)) - unscaled(s - C::new(h, 0.0)))
                            .scale(0.5 / h);
                        let an = pair.characteristic(s).df.scale((PI * s.re).abs().exp());
                        assert!(
                            (fd - an).abs() <= 1e-5 * an.abs().max(unscaled(s).abs()),
                            "{what}: F' {an:?} vs {fd:?}"
                        );
                    }
                }
            }
        }
        // The verified solver on both forms finds the same spectrum.
        for lambda2 in [0.0, 1.5] {
            let tmd = devices()[0];
            let layout = Layout::new(
                lambda2,
                0.0,
                vec![(0.3, single(tmd)), (0.02, Network::Dashpot(1.2))],
            )
            .unwrap();
            let pair = System::new(CableModel::from_lambda2(lambda2), tmd, 0.3)
                .with_dashpot(crate::model::Dashpot {
                    position: 0.02,
                    coef: 1.2,
                })
                .unwrap();
            let a = crate::roots::solve_modes(&layout, 5);
            let b = crate::roots::solve_modes(&pair, 5);
            assert!(a.verified && b.verified, "λ² {lambda2}");
            for n in 1..=5 {
                let (x, y) = (
                    a.cable(n).unwrap().s.unwrap(),
                    b.cable(n).unwrap().s.unwrap(),
                );
                assert!(
                    (x - y).abs() < 1e-9 * x.abs(),
                    "λ² {lambda2} mode {n}: {x:?} vs {y:?}"
                );
            }
            let (x, y) = (
                a.damper().unwrap().s.unwrap(),
                b.damper().unwrap().s.unwrap(),
            );
            assert!((x - y).abs() < 1e-9 * x.abs(), "λ² {lambda2} damper");
        }
    }

    #[test]
    fn series_and_closed_forms_agree_at_the_switch() {
        for w in [C::new(3.99, 0.01), C::new(-2.0, 3.46), C::new(0.0, -3.999)] {
            for l in [1.0, 0.3] {
                let w = w.scale(1.0 / (l * l));
                let a = even_functions(Jet { v: w, d: C::one() }, w.sqrt(), l, true);
                let wb = w.scale(1.0 + 2e-3);
                let b = even_functions(Jet { v: wb, d: C::one() }, wb.sqrt(), l, true);
                // Both sides of |w|l² = 4 (a just inside, b just outside when |w|l² ≈ 4):
                // values and derivatives agree to the step's first order.
                for (x, y) in [
                    (a.e0, b.e0),
                    (a.e1, b.e1),
                    (a.e2, b.e2),
                    (a.e3, b.e3),
                    (a.e5, b.e5),
                ] {
                    let predicted = (x.v + x.d * (wb - w)).scale(1.0 / a.sigma);
                    let got = y.v.scale(1.0 / b.sigma);
                    assert!(
                        (predicted - got).abs() < 1e-5 * got.abs(),
                        "w = {w:?}, l = {l}: {predicted:?} vs {got:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn intrinsic_damping_gives_the_bare_string_c_over_2n() {
        // q² = π²(S² + c̄S): the bare string's roots are S² + c̄S + n² = 0, ζ = c̄/(2n).
        let c = 0.04;
        let bare = Layout::new(0.0, c, vec![]).unwrap();
        for n in 1..=3 {
            let n = n as f64;
            let s = C::new(-c / 2.0, (n * n - c * c / 4.0).sqrt());
            let v = bare.characteristic(s);
            assert!(v.f.abs() < 1e-12 * v.df.abs(), "mode {n}: {v:?}");
        }
    }

    #[test]
    fn bad_layouts_are_refused() {
        let v = || Network::viscous(0.1, None, None);
        assert!(matches!(
            Layout::new(0.0, 0.0, vec![(1.0, v())]),
            Err(LayoutError::Position { index: 0, .. })
        ));
        assert!(matches!(
            Layout::new(0.0, 0.0, vec![(0.3, v()), (f64::NAN, v())]),
            Err(LayoutError::Position { index: 1, .. })
        ));
        assert!(matches!(
            Layout::new(0.0, 0.0, vec![(0.3, v()), (0.1, v()), (0.3, v())]),
            Err(LayoutError::Overlap {
                first: 0,
                second: 2,
                ..
            })
        ));
        assert!(matches!(
            Layout::new(0.0, 0.0, vec![(0.3, v()); 5]),
            Err(LayoutError::TooMany(5))
        ));
        assert!(matches!(
            Layout::new(-1.0, 0.0, vec![(0.3, v())]),
            Err(LayoutError::Cable { .. })
        ));
        assert!(matches!(
            Layout::new(0.0, 0.0, vec![(0.3, Network::tmd(-0.01, 1.0, 0.1))]),
            Err(LayoutError::Network { index: 0, .. })
        ));
    }

    #[test]
    fn negative_stiffness_beyond_the_cables_is_unstable() {
        // A spring k̄ at r1 against the string's static stiffness 1/(r1·r2): unstable below
        // k̄ = −1/(r1·r2).
        let r1: f64 = 0.1;
        let limit = -1.0 / (r1 * (1.0 - r1));
        let at = |k: f64| {
            Layout::new(0.0, 0.0, vec![(r1, Network::viscous(0.05, Some(k), None))])
                .unwrap()
                .check_stable()
        };
        assert_eq!(at(0.9 * limit), Ok(()));
        assert!(matches!(at(1.1 * limit), Err(LayoutError::Unstable { .. })));
        // The sagging cable is stiffer: the same spring that buckles the string is held.
        let sag = Layout::new(
            50.0,
            0.0,
            vec![(r1, Network::viscous(0.05, Some(1.1 * limit), None))],
        )
        .unwrap();
        assert_eq!(sag.check_stable(), Ok(()));
    }
}

//! The characteristic functions (T) and (S) of docs/model.md §3, and the tensioned beam's of §10
//! ([`super::beam`]), in their entire, pole-free forms: the one reference implementation of
//! the physics.
//!
//! Both are written as F(S) = D(S)·t_D(S) + N(S)·t_N(S), where N/D is the device impedance
//! ([`Device::impedance`]) and t_D, t_N are the cable "terms" below. The WGSL kernels mirror
//! [`taut_terms`], [`sag_terms`] and [`Closed::characteristic`] function by function.
//!
//! All hyperbolics are scaled by a common positive factor (see [`scaled_sinh_cosh`]), so the
//! returned F and dF/dS are the true ones times a real positive number that depends on S.
//! Roots, Newton steps F/F', arguments of F, and ratios −(∂F/∂p)/(∂F/∂S) are unaffected.

use super::beam::{Ends, beam_position_partial_tn, beam_terms, beam_terms_unguarded};
use super::complex::{Complex, scaled_sinh_cosh};
use super::device::Device;
use super::real::Real;
use super::var::VarName;

/// The cable's in-plane model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CableModel<F> {
    /// Taut string (λ² = 0), equation (T).
    Taut,
    /// Inclined sagging cable, equation (S), with Irvine's λ² in (0, ∞]; `inf` is the
    /// inextensible cable.
    Sag {
        /// λ².
        lambda2: F,
    },
    /// Taut cable with bending stiffness, a tensioned beam ([`super::beam`]).
    Beam {
        /// ξ = L√(T/EI).
        xi: F,
        /// How the ends are held.
        ends: Ends,
    },
}

impl<F: Real> CableModel<F> {
    /// The taut model for λ² = 0, the sagging one otherwise.
    pub fn from_lambda2(lambda2: F) -> Self {
        if lambda2 == F::ZERO {
            CableModel::Taut
        } else {
            CableModel::Sag { lambda2 }
        }
    }
    /// The model of a cable with Irvine's λ² and, if given, bending stiffness ξ with its end
    /// conditions. Bending is modelled on the taut cable only: `None` for λ² > 0 with bending.
    pub fn with_bending(lambda2: F, bending: Option<(F, Ends)>) -> Option<Self> {
        match bending {
            None => Some(Self::from_lambda2(lambda2)),
            Some((xi, ends)) if lambda2 == F::ZERO => Some(CableModel::Beam { xi, ends }),
            Some(_) => None,
        }
    }
    /// λ² (0 for the taut models).
    pub fn lambda2(&self) -> F {
        match *self {
            CableModel::Taut | CableModel::Beam { .. } => F::ZERO,
            CableModel::Sag { lambda2 } => lambda2,
        }
    }
    /// ξ and the end conditions of a beam.
    pub fn bending(&self) -> Option<(F, Ends)> {
        match *self {
            CableModel::Beam { xi, ends } => Some((xi, ends)),
            _ => None,
        }
    }
    /// Converts between float types.
    pub fn cast<G: Real>(&self) -> CableModel<G> {
        match *self {
            CableModel::Taut => CableModel::Taut,
            CableModel::Sag { lambda2 } => CableModel::Sag {
                lambda2: G::from_f64(lambda2.to_f64()),
            },
            CableModel::Beam { xi, ends } => CableModel::Beam {
                xi: G::from_f64(xi.to_f64()),
                ends,
            },
        }
    }
}

/// The weights (c1, c2) = (1, λ²)/(1 + λ²) that multiply the B- and A-terms of (S), so that
/// λ² = ∞ needs no special case: (S)·4b³/(1 + λ²).
#[inline(always)]
pub fn sag_weights<F: Real>(lambda2: F) -> (F, F) {
    if lambda2.is_finite() {
        let c1 = F::ONE / (F::ONE + lambda2);
        (c1, lambda2 * c1)
    } else {
        (F::ZERO, F::ONE)
    }
}

/// The cable terms of F = D·t_D + N·t_N at one S, with their S-derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Terms<F> {
    /// t_D.
    pub td: Complex<F>,
    /// t_N.
    pub tn: Complex<F>,
    /// dt_D/dS.
    pub dtd: Complex<F>,
    /// dt_N/dS.
    pub dtn: Complex<F>,
}

/// Taut cable, (T): G = D·sinh(πS) + N·sinh(πS r1)·sinh(πS r2).
#[inline(always)]
pub fn taut_terms<F: Real>(s: Complex<F>, r1: F) -> Terms<F> {
    let r2 = F::ONE - r1;
    let z = s * F::PI;
    let (sa, ca) = scaled_sinh_cosh(z * r1);
    let (sb, cb) = scaled_sinh_cosh(z * r2);
    taut_terms_from((sa, ca), (sb, cb), r1, r2)
}

/// [`taut_terms`] from the scaled (sinh, cosh) of πS·r1 and πS·r2.
#[inline(always)]
fn taut_terms_from<F: Real>(
    (sa, ca): (Complex<F>, Complex<F>),
    (sb, cb): (Complex<F>, Complex<F>),
    r1: F,
    r2: F,
) -> Terms<F> {
    let sh = sa * cb + ca * sb;
    let ch = ca * cb + sa * sb;
    Terms {
        td: sh,
        tn: sa * sb,
        dtd: ch * F::PI,
        dtn: (ca * sb * r1 + sa * cb * r2) * F::PI,
    }
}

/// Sagging cable, (S) times 4b³/(1 + λ²), with b = πS/2:
/// t_D = c1·4b³·B0 + c2·A0, t_N = c1·4b³·B1 + c2·A1.
#[inline(always)]
pub fn sag_terms<F: Real>(s: Complex<F>, r1: F, c1: F, c2: F) -> Terms<F> {
    let r2 = F::ONE - r1;
    let b = s * (F::PI * F::HALF);
    let (sa, ca) = scaled_sinh_cosh(b * r1);
    let (sb, cb) = scaled_sinh_cosh(b * r2);
    sag_terms_from(b, (sa, ca), (sb, cb), (r1, r2), (c1, c2))
}

/// [`sag_terms`] from b = πS/2 and the scaled (sinh, cosh) of b·r1 and b·r2.
#[inline(always)]
fn sag_terms_from<F: Real>(
    b: Complex<F>,
    (sa, ca): (Complex<F>, Complex<F>),
    (sb, cb): (Complex<F>, Complex<F>),
    (r1, r2): (F, F),
    (c1, c2): (F, F),
) -> Terms<F> {
    let half_pi = F::PI * F::HALF;
    let sh = sa * cb + ca * sb;
    let ch = ca * cb + sa * sb;
    let p = sa * sb;
    let cc = ca * cb;
    let b2 = b * b;
    let four_b3 = b2 * b * F::from_f64(4.0);
    let twelve_b2 = b2 * F::from_f64(12.0);

    let b0 = sh * ch;
    let a0 = sh * (b * ch - sh);
    let b1 = p * cc * F::TWO;
    let q = b * cc - sh;
    let a1 = p * q * F::TWO;

    let sq = ch * ch + sh * sh;
    let db0 = sq;
    let da0 = b * sq - sh * ch;
    let db1 = (sb * cb * (ca * ca + sa * sa) * r1 + sa * ca * (cb * cb + sb * sb) * r2) * F::TWO;
    let dp = ca * sb * r1 + sa * cb * r2;
    let dq = b * (sa * cb * r1 + ca * sb * r2) - p;
    let da1 = (dp * q + p * dq) * F::TWO;

    Terms {
        td: four_b3 * b0 * c1 + a0 * c2,
        tn: four_b3 * b1 * c1 + a1 * c2,
        dtd: ((twelve_b2 * b0 + four_b3 * db0) * c1 + da0 * c2) * half_pi,
        dtn: ((twelve_b2 * b1 + four_b3 * db1) * c1 + da1 * c2) * half_pi,
    }
}

/// A grounded dashpot at a second point of the cable, beside a system's device: the pair
/// "TMD anywhere + viscous near the anchorage" (or two dashpots) of docs/model.md §9 in closed form.
///
/// For devices at r_a < r_b, the several-device function of docs/model.md §9 with p = 2 is, in the
/// normalisation of (T) and the scaled (S),
///
///   F₂ = D₁D₂·t_D + N₁D₂·t_N(r₁) + D₁N₂·t_N(r₂) + N₁N₂·t_P(r_a, r_b),
///
/// the expansion of t_D·det(I + diag(X)·K) with K the cable's Green's function at the device
/// points (K_ii = t_N(r_i)/t_D); t_P = t_D·(K₁₁K₂₂ − K₁₂²) is the cable held at both points
/// ([`taut_pinned_from`], [`sag_pinned_from`]). A dashpot has N₂ = 2πξ, D₂ = 1, so the pair
/// keeps the one-device form F = D₁·t_D + N₁·t_N with
///
///   t_D ← t_D + 2πξ·t_N(r_v),   t_N ← t_N(r₁) + 2πξ·t_P.
///
/// Every term carries the same scale factor as (T) and (S) (its segments add up to one span).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dashpot<F> {
    /// r_v = x/L of the dashpot, in (0, 1), apart from the device.
    pub position: F,
    /// ξ_v = C_v/(2mLω0).
    pub coef: F,
}

impl<F: Real> Dashpot<F> {
    /// Whether it is one: inside (0, 1) by [`super::system::MIN_SPACING`], ξ ≥ 0 and finite.
    pub fn is_valid(&self) -> bool {
        let gap = F::from_f64(super::system::MIN_SPACING);
        let r = self.position;
        r >= gap && r <= F::ONE - gap && self.coef.is_finite() && self.coef >= F::ZERO
    }

    /// The cable terms of a device at `r1` with this dashpot beside it (string or sagging
    /// cable; a beam is not modelled with it, see [`Closed::with_dashpot`]). Three scaled
    /// (sinh, cosh) pairs, of the segments l₁ = r_a, l₂ = r_b − r_a, l₃ = 1 − r_b, give every
    /// other by the addition theorems: the device's and the dashpot's one-device terms and the
    /// held cable's [`taut_pinned_from`] / [`sag_pinned_from`].
    #[inline(always)]
    pub fn terms(&self, s: Complex<F>, model: CableModel<F>, r1: F) -> Terms<F> {
        let rv = self.position;
        let (lo, hi) = if r1 < rv { (r1, rv) } else { (rv, r1) };
        let l = (lo, hi - lo, F::ONE - hi);
        let x = match model {
            CableModel::Sag { .. } => s * (F::PI * F::HALF),
            _ => s * F::PI,
        };
        let h1 = scaled_sinh_cosh(x * l.0);
        let h2 = scaled_sinh_cosh(x * l.1);
        let h3 = scaled_sinh_cosh(x * l.2);
        let add = |(sa, ca): (Complex<F>, Complex<F>), (sb, cb): (Complex<F>, Complex<F>)| {
            (sa * cb + ca * sb, ca * cb + sa * sb)
        };
        // (sinh, cosh) at x·r and x·(1 − r), for r = r_a and r = r_b.
        let at_lo = (h1, add(h2, h3));
        let at_hi = (add(h1, h2), h3);
        let (own, other) = if r1 < rv {
            (at_lo, at_hi)
        } else {
            (at_hi, at_lo)
        };
        let (t, v, pinned) = match model {
            CableModel::Sag { lambda2 } => {
                let w = sag_weights(lambda2);
                (
                    sag_terms_from(x, own.0, own.1, (r1, F::ONE - r1), w),
                    sag_terms_from(x, other.0, other.1, (rv, F::ONE - rv), w),
                    sag_pinned_from(x, [h1, h2, h3], l, w),
                )
            }
            _ => (
                taut_terms_from(own.0, own.1, r1, F::ONE - r1),
                taut_terms_from(other.0, other.1, rv, F::ONE - rv),
                taut_pinned_from([h1, h2, h3], l),
            ),
        };
        let k = self.coef * (F::TWO * F::PI);
        Terms {
            td: t.td + v.tn * k,
            tn: t.tn + pinned.0 * k,
            dtd: t.dtd + v.dtn * k,
            dtn: t.dtn + pinned.1 * k,
        }
    }

    /// Converts between float types.
    pub fn cast<G: Real>(&self) -> Dashpot<G> {
        Dashpot {
            position: G::from_f64(self.position.to_f64()),
            coef: G::from_f64(self.coef.to_f64()),
        }
    }
}

/// Scaled (sinh, cosh) of the three segments between held points.
type Segments<F> = [(Complex<F>, Complex<F>); 3];

/// The taut string held at r_a < r_b, with its S-derivative: t_P = Π_k sinh(πS·l_k) over the
/// segments l = (r_a, r_b − r_a, 1 − r_b), from their scaled (sinh, cosh) (for p = 1,
/// sinh(πS r₁)·sinh(πS r₂) is (T)'s t_N, the same product over two segments).
#[inline(always)]
fn taut_pinned_from<F: Real>(h: Segments<F>, (l1, l2, l3): (F, F, F)) -> (Complex<F>, Complex<F>) {
    let [(s1, c1), (s2, c2), (s3, c3)] = h;
    let value = s1 * s2 * s3;
    let derivative = (c1 * s2 * s3 * l1 + s1 * c2 * s3 * l2 + s1 * s2 * c3 * l3) * F::PI;
    (value, derivative)
}

/// The sagging cable held at r_a < r_b, scaled as [`sag_terms`], with its S-derivative, from
/// b = πS/2 and the segments' scaled s_k = sinh(b·l_k), c_k = cosh(b·l_k); (w₁, w₂) are the
/// [`sag_weights`]:
///
///   t_P = 4·s₁s₂s₃·[c₁c₂c₃·(4b³w₁ + b·w₂) − w₂·(s₁c₂c₃ + c₁s₂c₃ + c₁c₂s₃)].
///
/// Derivation: in each segment between held points v = A_k·sinh(2b(x − x_k)) + (λ²I/q²)·
/// (cosh(2b(x − m_k))/c_k − 1) (m_k its middle, I = ∫v), and v = 0 at every held point gives
/// A_k·sinh(2b·l_k) = 0 and Irvine's compatibility 1 = (λ²/q²)·Σ_k (tanh(b l_k)/b − l_k).
/// Multiplied by Π sinh(2b l_k) that is entire; over one segment it is (S)'s D-term B₀ +
/// λ²A₀/(4b³), over two 2·(B₁ + λ²A₁/(4b³)) halved, i.e. (S)'s N-term, and the three-segment
/// member, normalised the same way (a factor 2 per added segment), is t_P.
#[inline(always)]
fn sag_pinned_from<F: Real>(
    b: Complex<F>,
    h: Segments<F>,
    (l1, l2, l3): (F, F, F),
    (w1, w2): (F, F),
) -> (Complex<F>, Complex<F>) {
    let [(s1, c1), (s2, c2), (s3, c3)] = h;
    let half_pi = F::PI * F::HALF;
    let four = F::from_f64(4.0);
    let b2 = b * b;
    let a = s1 * s2 * s3;
    let c = c1 * c2 * c3;
    let (s12c3, s1c2s3, c1s23) = (s1 * s2 * c3, s1 * c2 * s3, c1 * s2 * s3);
    let sum = s1 * c2 * c3 + c1 * s2 * c3 + c1 * c2 * s3;
    let g = b2 * b * (four * w1) + b * w2;
    let inner = c * g - sum * w2;
    let value = a * inner * four;
    let da = c1s23 * l1 + s1c2s3 * l2 + s12c3 * l3;
    let dc = s1 * c2 * c3 * l1 + c1 * s2 * c3 * l2 + c1 * c2 * s3 * l3;
    let dsum = c + s12c3 * (l1 + l2) + s1c2s3 * (l1 + l3) + c1s23 * (l2 + l3);
    let dg = b2 * (F::from_f64(12.0) * w1) + Complex::real(w2);
    let dinner = dc * g + c * dg - dsum * w2;
    let derivative = (da * inner + a * dinner) * (four * half_pi);
    (value, derivative)
}

/// F and dF/dS at one S.
#[derive(Clone, Copy, Debug)]
pub struct CharValue<F> {
    /// F(S) (scaled, see the module docs).
    pub f: Complex<F>,
    /// dF/dS (same scale).
    pub df: Complex<F>,
}

impl<F: Real> CharValue<F> {
    /// The Newton step −F/F'.
    #[inline(always)]
    pub fn newton_step(&self) -> Complex<F> {
        -(self.f / self.df)
    }
}

/// Anything with a characteristic function: a [`Closed`] (one device) or a
/// [`super::system::System`] (several). Newton and the argument-principle counts take it.
pub trait Characteristic<F> {
    /// F(S) and dF/dS (scaled by a positive factor, see the module docs).
    fn characteristic(&self, s: Complex<F>) -> CharValue<F>;
}

impl<F: Real> Characteristic<F> for Closed<F> {
    #[inline(always)]
    fn characteristic(&self, s: Complex<F>) -> CharValue<F> {
        Closed::characteristic(self, s)
    }
}

impl Characteristic<f64> for super::system::System {
    fn characteristic(&self, s: Complex<f64>) -> CharValue<f64> {
        super::system::System::characteristic(self, s)
    }
}

/// A parameter of a [`Closed`] with respect to which roots can be differentiated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Param {
    /// Irvine's λ².
    Lambda2,
    /// A design variable: the position r1 = x/L or a device parameter.
    Var(VarName),
}

impl Param {
    /// Every parameter a [`Closed`] may have.
    pub const ALL: [Param; 8] = [
        Param::Var(VarName::Position),
        Param::Lambda2,
        Param::Var(VarName::MassRatio),
        Param::Var(VarName::FreqRatio),
        Param::Var(VarName::DampingRatio),
        Param::Var(VarName::ViscousCoef),
        Param::Var(VarName::ParallelStiffness),
        Param::Var(VarName::SupportStiffness),
    ];
}

/// The closed form of a cable with one point device (and, optionally, a grounded dashpot
/// beside it): the fast path of a [`super::system::System`] that is one
/// ([`super::system::System::closed_form`]), generic over f32/f64 as the CPU twin of the
/// WGSL kernels. The sweep builds it directly from a design's coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closed<F> {
    /// Taut or sagging.
    pub model: CableModel<F>,
    /// The device.
    pub device: Device<F>,
    /// r1 = x/L of the device, in (0, 1).
    pub position: F,
    /// c̄ = c/(mω0), intrinsic (mass-proportional) cable damping; 0 for none. With c̄ > 0 the
    /// terms come from the transfer-matrix form ([`super::system::one_device_terms`]), which
    /// has no trivial root (string and sagging cable only).
    pub intrinsic: F,
    /// A grounded dashpot at a second point ([`Dashpot`]); `None` for the one device.
    pub dashpot: Option<Dashpot<F>>,
}

impl<F: Real> Closed<F> {
    /// The closed form of `device` at `position` on `model`.
    pub fn new(model: CableModel<F>, device: Device<F>, position: F) -> Self {
        Self {
            model,
            device,
            position,
            intrinsic: F::ZERO,
            dashpot: None,
        }
    }

    /// The same system with a grounded dashpot at a second point, or `None` where the closed
    /// form does not apply: a beam, intrinsic damping, the dashpot outside (0, 1) or its ξ
    /// negative or not finite. (At the device's own point the closed form is the two in
    /// parallel, X + 2πξ: the held segment between them has length 0 and t_P vanishes.)
    pub fn with_dashpot(mut self, dashpot: Dashpot<F>) -> Option<Self> {
        let supported = self.intrinsic == F::ZERO && self.model.bending().is_none();
        if !(supported && dashpot.is_valid()) {
            return None;
        }
        self.dashpot = Some(dashpot);
        Some(self)
    }

    /// The same system with intrinsic cable damping c̄ (string, sagging cable or beam).
    pub fn with_intrinsic(mut self, intrinsic: F) -> Self {
        assert!(
            intrinsic == F::ZERO || self.dashpot.is_none(),
            "intrinsic damping is modelled with one device, or with a device list"
        );
        self.intrinsic = intrinsic;
        self
    }

    /// The terms of the damped cable (f64, cast), see [`Self::intrinsic`].
    fn intrinsic_terms(&self, s: Complex<F>) -> Terms<F> {
        let (lambda2, intrinsic, position) = (
            self.model.lambda2().to_f64(),
            self.intrinsic.to_f64(),
            self.position.to_f64(),
        );
        let (d, n) = match self.model.bending() {
            Some((xi, ends)) => super::system::one_device_beam_terms(
                (xi.to_f64(), ends),
                intrinsic,
                position,
                s.cast(),
            ),
            None => super::system::one_device_terms(lambda2, intrinsic, position, s.cast()),
        };
        Terms {
            td: d.f.cast(),
            tn: n.f.cast(),
            dtd: d.df.cast(),
            dtn: n.df.cast(),
        }
    }

    /// The cable terms at `s`.
    #[inline(always)]
    pub fn terms(&self, s: Complex<F>) -> Terms<F> {
        if self.intrinsic != F::ZERO {
            return self.intrinsic_terms(s);
        }
        if let Some(d) = self.dashpot {
            return d.terms(s, self.model, self.position);
        }
        match self.model {
            CableModel::Taut => taut_terms(s, self.position),
            CableModel::Sag { lambda2 } => {
                let (c1, c2) = sag_weights(lambda2);
                sag_terms(s, self.position, c1, c2)
            }
            CableModel::Beam { xi, ends } => beam_terms(s, self.position, xi, ends),
        }
    }

    /// F(S) and dF/dS.
    #[inline(always)]
    pub fn characteristic(&self, s: Complex<F>) -> CharValue<F> {
        self.combine(s, self.terms(s))
    }

    /// [`Self::characteristic`] for the sweep's plain Newton chains: `None` where a beam's
    /// closed forms degenerate (see [`super::beam::beam_terms_unguarded`]); the string's
    /// and the sagging cable's never do.
    #[inline(always)]
    pub fn characteristic_unguarded(&self, s: Complex<F>) -> Option<CharValue<F>> {
        let t = match self.model {
            CableModel::Beam { xi, ends } if self.intrinsic == F::ZERO => {
                beam_terms_unguarded(s, self.position, xi, ends)?
            }
            _ => self.terms(s),
        };
        Some(self.combine(s, t))
    }

    /// F = D·t_D + N·t_N and its derivative from the cable terms at `s`.
    #[inline(always)]
    fn combine(&self, s: Complex<F>, t: Terms<F>) -> CharValue<F> {
        let z = self.device.impedance(s);
        CharValue {
            f: z.d * t.td + z.n * t.tn,
            df: z.dd * t.td + z.d * t.dtd + z.dn * t.tn + z.n * t.dtn,
        }
    }

    /// The order of the trivial root S = 0 of F: sinh(πS) ~ πS makes (T) vanish to first
    /// order where D(0) ≠ 0, and the scaled (S) to fourth (B0 ~ b, A0 ~ b⁴/3, 4b³·B0 ~ 4b⁴);
    /// the beam's F (written with sinh(p)/p) does not vanish there. A device whose D vanishes
    /// at 0 (a grounded spring, D = πS) adds one. (A spring that exactly cancels the cable's
    /// static stiffness, statically unstable, would add more.)
    pub fn zero_multiplicity(&self) -> u32 {
        if self.intrinsic != F::ZERO {
            // The transfer-matrix form does not vanish at 0 for the bare cable; a device adds
            // min(ord N + 1, ord D) ([`super::system::System::zero_multiplicity`]).
            let z = self.device.impedance(Complex::zero());
            let order_d = u32::from(z.d == Complex::zero());
            let order_n = if z.n != Complex::zero() {
                0
            } else if z.dn != Complex::zero() {
                1
            } else {
                2
            };
            return (order_n + 1).min(order_d);
        }
        let base = match self.model {
            CableModel::Taut => 1,
            CableModel::Sag { .. } => 4,
            CableModel::Beam { .. } => 0,
        };
        let d0 = self.device.impedance(Complex::zero()).d;
        base + u32::from(d0 == Complex::zero())
    }

    /// ∂F/∂p at fixed S, on the same scale as [`Self::characteristic`].
    pub fn partial(&self, param: Param, s: Complex<F>) -> Complex<F> {
        let numeric = self.intrinsic != F::ZERO || self.dashpot.is_some();
        if numeric && matches!(param, Param::Var(VarName::Position) | Param::Lambda2) {
            // With intrinsic damping or a second dashpot, position and λ² by a central
            // difference of F at fixed S (the scale factor does not depend on them); the
            // device's partials below hold as they are (F stays D·t_D + N·t_N).
            let v = self.param(param).expect("the system has the parameter");
            if !v.is_finite() {
                return Complex::zero();
            }
            let h = F::from_f64(1e-6) * (F::ONE + v.abs());
            let f = |x: F| {
                self.with_param(param, x)
                    .expect("the parameter can be set")
                    .characteristic(s)
                    .f
            };
            return (f(v + h) - f(v - h)) * (F::HALF / h);
        }
        match param {
            Param::Var(VarName::Position) => {
                self.device.impedance(s).n * self.position_partial_tn(s)
            }
            Param::Var(p) => {
                let t = self.terms(s);
                let (dn, dd) = self.device.impedance_partial(p, s);
                dd * t.td + dn * t.tn
            }
            Param::Lambda2 => self.lambda2_partial(s),
        }
    }

    /// dS/dp = −(∂F/∂p)/(∂F/∂S) at a root `s` (implicit differentiation).
    pub fn root_sensitivity(&self, param: Param, s: Complex<F>) -> Complex<F> {
        -(self.partial(param, s) / self.characteristic(s).df)
    }

    /// ∂t_N/∂r1 (t_D does not depend on the position).
    fn position_partial_tn(&self, s: Complex<F>) -> Complex<F> {
        let r1 = self.position;
        let r2 = F::ONE - r1;
        match self.model {
            CableModel::Taut => {
                let z = s * F::PI;
                let (sa, ca) = scaled_sinh_cosh(z * r1);
                let (sb, cb) = scaled_sinh_cosh(z * r2);
                z * (ca * sb - sa * cb)
            }
            CableModel::Sag { lambda2 } => {
                let (c1, c2) = sag_weights(lambda2);
                let b = s * (F::PI * F::HALF);
                let (sa, ca) = scaled_sinh_cosh(b * r1);
                let (sb, cb) = scaled_sinh_cosh(b * r2);
                let sh = sa * cb + ca * sb;
                let p = sa * sb;
                let q = b * (ca * cb) - sh;
                let cross = ca * sb - sa * cb;
                let d_b1 =
                    b * (sb * cb * (ca * ca + sa * sa) - sa * ca * (cb * cb + sb * sb)) * F::TWO;
                let d_p = b * cross;
                let d_q = -(b * b * cross);
                let d_a1 = (d_p * q + p * d_q) * F::TWO;
                let four_b3 = b * b * b * F::from_f64(4.0);
                four_b3 * d_b1 * c1 + d_a1 * c2
            }
            CableModel::Beam { xi, ends } => beam_position_partial_tn(s, r1, xi, ends),
        }
    }

    /// ∂F/∂λ². For the taut model this is the λ² = 0 member of the sag family, normalised to
    /// (T) at its roots: ((D·A0 + N·A1)/(2b³) − G).
    fn lambda2_partial(&self, s: Complex<F>) -> Complex<F> {
        let z = self.device.impedance(s);
        let lambda2 = self.model.lambda2();
        let inner = sag_terms(s, self.position, F::ONE, F::ZERO); // 4b³·B-terms
        let outer = sag_terms(s, self.position, F::ZERO, F::ONE); // A-terms
        let b_part = z.d * inner.td + z.n * inner.tn;
        let a_part = z.d * outer.td + z.n * outer.tn;
        match self.model {
            CableModel::Taut => {
                let b = s * (F::PI * F::HALF);
                let two_b3 = b * b * b * F::TWO;
                // At λ² = 0 the sag form is 4b³(D·B0 + N·B1) = 2b³·G (same scaling).
                a_part / two_b3 - b_part / two_b3
            }
            CableModel::Sag { .. } => {
                if !lambda2.is_finite() {
                    return Complex::zero();
                }
                let c1 = F::ONE / (F::ONE + lambda2);
                (a_part - b_part) * (c1 * c1)
            }
            // Sag is not modelled with bending ([`Self::param`] has no λ² for a beam).
            CableModel::Beam { .. } => Complex::zero(),
        }
    }

    /// The same system with one parameter replaced.
    pub fn with_param(&self, param: Param, value: F) -> Option<Self> {
        let mut out = *self;
        match param {
            Param::Var(VarName::Position) => out.position = value,
            Param::Lambda2 => {
                out.model = CableModel::with_bending(value, self.model.bending())?;
            }
            Param::Var(p) => out.device = self.device.with_param(p, value)?,
        }
        Some(out)
    }

    /// The value of a parameter, if the system has it.
    pub fn param(&self, param: Param) -> Option<F> {
        match param {
            Param::Var(VarName::Position) => Some(self.position),
            Param::Lambda2 => match self.model {
                CableModel::Beam { .. } => None,
                _ => Some(self.model.lambda2()),
            },
            Param::Var(p) => self.device.param(p),
        }
    }

    /// Converts between float types.
    pub fn cast<G: Real>(&self) -> Closed<G> {
        Closed {
            model: self.model.cast(),
            device: self.device.cast(),
            position: G::from_f64(self.position.to_f64()),
            intrinsic: G::from_f64(self.intrinsic.to_f64()),
            dashpot: self.dashpot.map(|d| d.cast()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type C = Complex<f64>;

    fn systems() -> Vec<Closed<f64>> {
        let tmd = Device::Tmd {
            mass_ratio: 0.05,
            freq_ratio: 1.05,
            damping_ratio: 0.12,
        };
        let visc = Device::Viscous { coef: 0.4 };
        let spring = Device::SpringDashpot {
            stiffness: 3.0,
            coef: 0.2,
        };
        let mut out = Vec::new();
        for model in [
            CableModel::Taut,
            CableModel::Sag { lambda2: 0.7 },
            CableModel::Sag { lambda2: 60.0 },
            CableModel::Sag {
                lambda2: f64::INFINITY,
            },
        ] {
            for dev in [Device::None, tmd, visc, spring] {
                out.push(Closed::new(model, dev, 0.27));
            }
        }
        out
    }

    /// The unscaled characteristic function, straight from docs/model.md §3 with num-free
    /// textbook hyperbolics, to check the scaled, factored implementation.
    fn textbook(sys: &Closed<f64>, s: C) -> C {
        let sinh = |z: C| (z.exp() - (-z).exp()).scale(0.5);
        let cosh = |z: C| (z.exp() + (-z).exp()).scale(0.5);
        let imp = sys.device.impedance(s);
        let r1 = sys.position;
        let r2 = 1.0 - r1;
        match sys.model {
            CableModel::Taut => {
                let z = s.scale(std::f64::consts::PI);
                imp.d * sinh(z) + imp.n * sinh(z.scale(r1)) * sinh(z.scale(r2))
            }
            CableModel::Sag { lambda2 } => {
                let b = s.scale(std::f64::consts::FRAC_PI_2);
                let (sa, ca, sb, cb) = (
                    sinh(b.scale(r1)),
                    cosh(b.scale(r1)),
                    sinh(b.scale(r2)),
                    cosh(b.scale(r2)),
                );
                let b0 = sinh(b) * cosh(b);
                let b1 = (sa * sb * ca * cb).scale(2.0);
                let a0 = sinh(b) * (b * cosh(b) - sinh(b));
                let a1 = (sa * sb).scale(2.0) * (b * ca * cb - sinh(b));
                let (c1, c2) = sag_weights(lambda2);
                let four_b3 = (b * b * b).scale(4.0);
                (imp.d * b0 + imp.n * b1) * four_b3.scale(c1) + (imp.d * a0 + imp.n * a1).scale(c2)
            }
            CableModel::Beam { .. } => unreachable!("checked in beam.rs"),
        }
    }

    #[test]
    fn scaled_form_is_a_positive_multiple_of_the_textbook_form() {
        for sys in systems() {
            for s in [
                C::new(-0.07, 1.15),
                C::new(-1.3, 0.4),
                C::new(0.01, 3.7),
                C::new(-3.0, 0.0),
            ] {
                let ours = sys.characteristic(s).f;
                let reference = textbook(&sys, s);
                let ratio = ours / reference;
                assert!(ratio.re > 0.0, "{sys:?} at {s:?}");
                assert!(
                    ratio.im.abs() < 1e-12 * ratio.re,
                    "{sys:?} at {s:?}: {ratio:?}"
                );
            }
        }
    }

    #[test]
    fn derivative_matches_finite_differences() {
        // The scale factor is constant along a vertical line (fixed Re S), so a difference in
        // the imaginary direction checks dF/dS exactly: dF/dS = −j ∂F/∂(Im S).
        let h = 1e-6;
        for sys in systems() {
            for s in [C::new(-0.07, 1.15), C::new(-0.4, 2.6), C::new(0.02, 0.3)] {
                let up = sys.characteristic(s + C::new(0.0, h)).f;
                let dn = sys.characteristic(s - C::new(0.0, h)).f;
                let fd = (up - dn).scale(0.5 / h) * C::new(0.0, -1.0);
                let an = sys.characteristic(s).df;
                assert!(
                    (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                    "{sys:?} at {s:?}: {fd:?} vs {an:?}"
                );
            }
        }
    }

    #[test]
    fn parameter_partials_match_finite_differences() {
        let h = 1e-6;
        let params = Param::ALL;
        let s = C::new(-0.05, 1.2);
        // With intrinsic damping too (position and λ² by differences there, the device's
        // partials analytic).
        let damped = systems()
            .into_iter()
            .filter(|s| s.model.lambda2().is_finite())
            .map(|s| s.with_intrinsic(0.03));
        for sys in systems().into_iter().chain(damped) {
            for p in params {
                let Some(v) = sys.param(p) else { continue };
                if p == Param::Lambda2 && (!v.is_finite() || (v == 0.0 && sys.intrinsic == 0.0)) {
                    continue; // checked below through the root sensitivity
                }
                let up = sys.with_param(p, v + h).unwrap().characteristic(s).f;
                let dn = sys.with_param(p, v - h).unwrap().characteristic(s).f;
                let fd = (up - dn).scale(0.5 / h);
                let an = sys.partial(p, s);
                assert!(
                    (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                    "{sys:?} {p:?}: {fd:?} vs {an:?}"
                );
            }
        }
    }

    #[test]
    fn derivative_with_intrinsic_damping_matches_finite_differences() {
        let h = 1e-6;
        let s = C::new(-0.05, 1.2);
        for sys in systems()
            .into_iter()
            .filter(|s| s.model.lambda2().is_finite())
        {
            let sys = sys.with_intrinsic(0.03);
            // And dF/dS (the scale e^{−|Re q|} varies with S: compare the logarithmic
            // derivative's imaginary-direction difference of F/scale).
            let unscaled = |z: C| {
                let q = (z * z + z.scale(0.03)).sqrt().scale(std::f64::consts::PI);
                sys.characteristic(z).f.scale(q.re.abs().exp())
            };
            let fd = (unscaled(s + C::new(h, 0.0)) - unscaled(s - C::new(h, 0.0))).scale(0.5 / h);
            let q = (s * s + s.scale(0.03)).sqrt().scale(std::f64::consts::PI);
            let an = sys.characteristic(s).df.scale(q.re.abs().exp());
            assert!(
                (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                "{sys:?}: {fd:?} vs {an:?}"
            );
        }
    }

    #[test]
    fn the_trivial_root_has_the_order_zero_multiplicity_says() {
        // F(S)/S^m tends to a finite non-zero limit at S = 0 exactly when m is the order.
        let damped = systems()
            .into_iter()
            .filter(|s| s.model.lambda2().is_finite())
            .map(|s| s.with_intrinsic(0.05));
        for sys in systems().into_iter().chain(damped) {
            let m = sys.zero_multiplicity() as i32;
            let at = |r: f64| {
                let s = C::new(r, 0.5 * r);
                let power = (0..m).fold(C::one(), |p, _| p * s);
                (sys.characteristic(s).f / power).abs()
            };
            // (With intrinsic damping the scale e^{−|Re q|}, q ~ π√(c̄S), varies like √S:
            // smaller radii.)
            let (a, b) = if sys.intrinsic == 0.0 {
                (at(1e-3), at(1e-4))
            } else {
                (at(1e-7), at(1e-8))
            };
            assert!(
                a.is_finite() && a > 0.0 && (a / b - 1.0).abs() < 1e-2,
                "{sys:?}: m = {m}, |F/S^m| {a:e} then {b:e}"
            );
        }
    }

    #[test]
    fn sag_form_at_small_lambda2_has_the_taut_roots() {
        // Near a root of (T), the λ² → 0 sag function has a root within O(λ²).
        let tmd = Device::Tmd {
            mass_ratio: 0.05,
            freq_ratio: 1.0,
            damping_ratio: 0.1,
        };
        let taut = Closed::new(CableModel::Taut, tmd, 0.5);
        let sag = Closed::new(CableModel::Sag { lambda2: 1e-9 }, tmd, 0.5);
        let mut s = C::new(-0.07, 1.15);
        for _ in 0..50 {
            s += taut.characteristic(s).newton_step();
        }
        let mut t = s;
        for _ in 0..50 {
            t += sag.characteristic(t).newton_step();
        }
        assert!((s - t).abs() < 1e-8, "{s:?} vs {t:?}");
    }

    #[test]
    fn f32_and_f64_agree_to_f32_precision() {
        // Same (f32-representable) inputs; the error is measured against the size of the
        // terms F is made of, in units of f32 epsilon times the phase πS carries (the f32
        // rounding of the hyperbolic arguments alone costs eps·π|S|).
        let mut worst = 0.0f64;
        for sys in systems() {
            let sys32 = sys.cast::<f32>();
            let sys = sys32.cast::<f64>();
            for k in 0..400 {
                let s32 = Complex::<f32>::new(-0.5 + 0.0025 * k as f32, 0.2 + 0.04 * k as f32);
                let s = s32.cast::<f64>();
                let v64 = sys.characteristic(s);
                let v32 = sys32.characteristic(s32);
                let t = sys.terms(s);
                let z = sys.device.impedance(s);
                let size = (z.d * t.td).abs() + (z.n * t.tn).abs();
                let err = (v32.f.cast::<f64>() - v64.f).abs() / size;
                let budget = f32::EPSILON as f64 * (1.0 + std::f64::consts::PI * s.abs());
                worst = worst.max(err / budget);
            }
        }
        assert!(worst < 16.0, "worst error {worst} × eps32·(1 + π|S|)");
    }
}

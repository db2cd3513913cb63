//! The taut cable with bending stiffness, a tensioned beam (docs/model.md §10):
//! EI·v'''' − T·v'' + m·v̈ = 0 with ξ = L√(T/EI), clamped (v = v′ = 0) or hinged (v = v″ = 0)
//! ends and one point device, written as F = D·t_D + N·t_N like the string (see
//! [`super::characteristic`]).
//!
//! In units of L, with q = πS, a free solution is e^{±px} with p² = P a root of
//! P² − ξ²P − ξ²q² = 0: P₁ = 2q²/(1 + w), P₂ = ξ²(1 + w)/2, w = √(1 − 4q²/ξ²), Δ = P₂ − P₁ = ξ²w.
//! P₁ ≈ q² carries the string's wave, P₂ ≈ ξ² the boundary layers of width 1/ξ. Each family
//! enters through functions even in its p, cosh(px) and sinh(px)/p, at x = a (the device,
//! a = r1) and x = b = 1 − a; write C, S at a, Γ, σ at b, K = cosh p, Σ = sinh(p)/p and
//! h = S·σ. Then (derived from the 4×4 continuity and jump conditions, [v′ − v‴/ξ²] = q·X·v
//! with X = N/D):
//!
//! ```text
//! hinged:  t_D = Σ₁Σ₂                    t_N = ξ²q·(h₁Σ₂ − h₂Σ₁)/Δ
//! clamped: t_D = [ξ²Σ₁Σ₂ − 2(K₁K₂ − 1)]/w²     t_N = ξ²q·[Σ₂h₁ + Σ₁h₂
//!              + 2((K₁Σ₂ − K₂Σ₁) + (σ₁Γ₂ − Γ₁σ₂) + (C₂S₁ − C₁S₂))/Δ]/w²
//! ```
//!
//! The clamped brackets vanish where P₁ = P₂ (each end's two clamped solutions, differences of
//! the families, vanish there together): left in, that factor w² = 1 − 4q²/ξ² would add two
//! roots at S = ±ξ/(2π) that no beam has.
//!
//! Both are symmetric in the two families, so they are analytic in S (the square roots and
//! their branches cancel), and as ξ → ∞ they tend to (ξ/2)e^ξ·(string's terms)/q for clamped
//! ends (1/(2ξ)·e^ξ·… for hinged): S = 0 is no root of the beam's F.
//!
//! Scaling: family i at x is multiplied by e^{−x·Re p_i} (as [`scaled_sinh_cosh`] does), and
//! the terms that lack a factor of some family (the 1 of K₁K₂ − 1, the products at one end
//! only) by the missing exponential, so F and F' come out times one positive factor
//! e^{−(Re p₁ + Re p₂)}: finite for ξ in the thousands in f32 and without effect on roots,
//! Newton steps and arguments.
//!
//! Derivatives: every quantity is carried with its derivative ([`Jet`]), along S or along the
//! device position; the even functions give theirs in P (d cosh(px)/dP = x·sinh(px)/(2p)).
//!
//! Degeneracy: the /Δ and /w² terms cancel where P₁ ≈ P₂, i.e. near the two real points
//! S_b = ±ξ/(2π), far from every lightly damped mode; the clamped terms' relative error grows
//! like ε/|w|⁴ there. Within [`cauchy_below`] of w = 0 the terms come from Cauchy's integral
//! formula on a circle around S_b where they are accurate ([`beam_pieces_guarded`]).

use super::characteristic::Terms;
use super::complex::{Complex, scaled_sinh_cosh_with};
use super::real::Real;
use std::ops::{Add, Div, Mul, Sub};

/// How the beam's ends are held.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Ends {
    /// v = v′ = 0: the anchorage holds the cable's slope (a stay grouted in its guide pipe).
    Clamped,
    /// v = v″ = 0: the anchorage lets the cable rotate (a pinned socket).
    Hinged,
}

impl Ends {
    /// Both, in the order the CLI lists them.
    pub const ALL: [Ends; 2] = [Ends::Clamped, Ends::Hinged];

    /// The name cases and flags use: "clamped" or "hinged".
    pub fn name(self) -> &'static str {
        match self {
            Ends::Clamped => "clamped",
            Ends::Hinged => "hinged",
        }
    }

    /// The end condition of a name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|e| e.name() == name)
    }
}

/// Most terms of the power series of sinh(z)/z and of (cosh z − sinh(z)/z)/(2z²) any
/// precision takes (the size of their table).
pub const SERIES_TERMS: u32 = 10;

/// Below this |z| (`series_below`) the even functions come from their series; above it from
/// sinh and cosh, where the derivative's cancellation in cosh z − sinh(z)/z costs a factor
/// 3/|z|² (only the P-derivative: the values stay exact): 300ε in f64 at 0.1, 48ε in f32 at
/// 0.25 (ε = 2.2e-16 and 1.2e-7). Small radii keep the series rare and short: a software
/// renderer runs it at every evaluation (both sides of a branch), the CPU wherever a device
/// sits near an end.
pub fn series_below<F: Real>() -> F {
    F::from_f64(if F::IS_F64 { 0.1 } else { 0.25 })
}

/// The series' terms in a precision, for |w| = |z|² below `series_below`²: in f64 5 (|w| <
/// 0.01: the first term left out, 6·6·w⁵/13!, is 6e-19 of the derivative series' first; shc's,
/// w⁶/13!, 2e-22), in f32 3 (|w| < 0.0625: 6·4·w³/9!, 1.6e-8; w⁴/9!, 4e-11).
pub fn series_terms<F: Real>() -> u32 {
    if F::IS_F64 { 5 } else { 3 }
}
/// The nested series' ratios for k = 1..=[`SERIES_TERMS`]: term k over term k − 1 of
/// shc(z) = Σ w^k/(2k+1)!, 1/((2k)(2k + 1)), and term k + 1 over term k of
/// g(z) = Σ_{k≥1} k·w^{k−1}/(2k+1)!, (k + 1)/(k(2k + 2)(2k + 3)) (a table: the divisions cost
/// more than the rest of the series).
const SERIES: [(f64, f64); SERIES_TERMS as usize] = {
    let mut t = [(0.0, 0.0); SERIES_TERMS as usize];
    let mut k = 1;
    while k <= SERIES_TERMS as usize {
        let (kf, k2) = (k as f64, 2.0 * k as f64);
        t[k - 1] = (
            1.0 / (k2 * (k2 + 1.0)),
            (kf + 1.0) / (kf * (k2 + 2.0) * (k2 + 3.0)),
        );
        k += 1;
    }
    t
};

/// Below this |w| the terms come from a contour integral (see the module docs): on its circle
/// |w| is about twice this, where the clamped terms' cancellation (relative error growing like
/// ε/|w|⁴) costs below 1e-13 in f64 and 1e-6 in f32.
pub fn cauchy_below<F: Real>() -> F {
    F::from_f64(if F::IS_F64 { 0.05 } else { 0.2 })
}

/// Nodes of the contour integral: the trapezoidal rule's error is about 4^−nodes.
pub fn cauchy_nodes<F: Real>() -> u32 {
    if F::IS_F64 { 24 } else { 12 }
}

/// A complex value with its derivative along one direction (forward-mode differentiation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet<F> {
    /// The value.
    pub v: Complex<F>,
    /// Its derivative.
    pub d: Complex<F>,
}

impl<F: Real> Jet<F> {
    /// A value and its derivative.
    #[inline(always)]
    pub fn new(v: Complex<F>, d: Complex<F>) -> Self {
        Self { v, d }
    }
    /// A value that does not change along the direction.
    #[inline(always)]
    pub fn constant(v: Complex<F>) -> Self {
        Self::new(v, Complex::zero())
    }
    /// Multiplication by a real constant.
    #[inline(always)]
    pub fn scale(self, k: F) -> Self {
        Self::new(self.v.scale(k), self.d.scale(k))
    }
    /// The principal square root (its derivative is infinite at 0).
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        Self::new(r, self.d * r.fast_recip().scale(F::HALF))
    }
}

impl<F: Real> Add for Jet<F> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.v + o.v, self.d + o.d)
    }
}
impl<F: Real> Sub for Jet<F> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.v - o.v, self.d - o.d)
    }
}
impl<F: Real> Mul for Jet<F> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self::new(self.v * o.v, self.d * o.v + self.v * o.d)
    }
}
impl<F: Real> Div for Jet<F> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        // One real division (z̄/|z|²): the beam's values stay far inside the float range.
        let inv = o.v.fast_recip();
        let v = self.v * inv;
        Self::new(v, (self.d - v * o.d) * inv)
    }
}

/// cosh(px), sinh(px)/p and their derivatives in P = p², all times e^{−x·Re p}.
#[derive(Clone, Copy, Debug)]
pub struct EvenHyp<F> {
    /// cosh(px).
    pub c: Complex<F>,
    /// sinh(px)/p.
    pub s: Complex<F>,
    /// d cosh(px)/dP = x·sinh(px)/(2p).
    pub dc: Complex<F>,
    /// d(sinh(px)/p)/dP = (x·cosh(px) − sinh(px)/p)/(2P).
    pub ds: Complex<F>,
}

/// (sin y, cos y); in f64 for |y| < [`SMALL_ANGLE`] from their Taylor polynomials (within
/// 3e-18 of y and 2e-21: the boundary-layer family's angles are that small, and the library
/// call costs as much as the rest of a family). f32 keeps [`Real::sin_cos`], as the kernels do.
#[inline(always)]
fn sin_cos<F: Real>(y: F) -> (F, F) {
    if !F::IS_F64 || y.abs() >= F::from_f64(SMALL_ANGLE) {
        return y.sin_cos();
    }
    let y2 = y * y;
    let c = |k: f64| F::from_f64(k);
    let sin = y
        * (F::ONE
            - y2 * c(1.0 / 6.0)
                * (F::ONE
                    - y2 * c(1.0 / 20.0)
                        * (F::ONE - y2 * c(1.0 / 42.0) * (F::ONE - y2 * c(1.0 / 72.0)))));
    let cos = F::ONE
        - y2 * F::HALF
            * (F::ONE
                - y2 * c(1.0 / 12.0)
                    * (F::ONE
                        - y2 * c(1.0 / 30.0)
                            * (F::ONE - y2 * c(1.0 / 56.0) * (F::ONE - y2 * c(1.0 / 90.0)))));
    (sin, cos)
}

/// Below this |y| [`sin_cos`] takes its Taylor polynomials (f64).
const SMALL_ANGLE: f64 = 0.1;

/// [`EvenHyp`] of `p` (Re p ≥ 0) at `x` > 0; `inv_p` = 1/p and `inv_2p2` = 1/(2p²) (each
/// family evaluates at two points: one division serves both). The series serves |px| <
/// [`series_below`] where `series` allows it: the boundary-layer family allows it only at the
/// nearer end's point, as its far point (x ≥ 1/2, |p₂| ≥ ξ/√2) has |px| > 1.7 for ξ ≥ 5 (the
/// kernels then run one series instead of two: a software renderer pays for both sides of
/// every branch).
#[inline(always)]
pub fn even_hyp<F: Real>(
    p: Complex<F>,
    inv_p: Complex<F>,
    inv_2p2: Complex<F>,
    x: F,
    series: bool,
) -> EvenHyp<F> {
    let z = p * x;
    let (sh, ch) = scaled_sinh_cosh_with(z, sin_cos(z.im));
    let w = z * z;
    let terms = series_terms::<F>() as usize;
    let below = series_below::<F>();
    let (s, ds) = if series && w.norm_sqr() < below * below * below * below {
        // shc(z) = Σ w^k/(2k+1)!, g(z) = Σ_{k≥1} k·w^{k−1}/(2k+1)! in nested form (w = z²).
        let mut shc = Complex::one();
        let mut g = Complex::one();
        for k in (1..=terms).rev() {
            shc = Complex::one() + shc * w.scale(F::from_f64(SERIES[k - 1].0));
            if k < terms {
                g = Complex::one() + g * w.scale(F::from_f64(SERIES[k - 1].1));
            }
        }
        let scale = (-z.re.abs()).exp();
        let g = g.scale(scale / F::from_usize(6));
        (shc.scale(scale * x), g.scale(x * x * x))
    } else {
        let s = sh * inv_p;
        (s, (ch.scale(x) - s) * inv_2p2)
    };
    EvenHyp {
        c: ch,
        s,
        dc: s.scale(x * F::HALF),
        ds,
    }
}

/// Along which variable the terms are differentiated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Along {
    /// S.
    S,
    /// The device position r1.
    Position,
}

/// One family's functions at the device, as jets.
#[derive(Clone, Copy, Debug)]
struct Family<F> {
    /// P = p².
    big_p: Jet<F>,
    /// cosh(pa), sinh(pa)/p.
    c_a: Jet<F>,
    s_a: Jet<F>,
    /// cosh(pb), sinh(pb)/p.
    c_b: Jet<F>,
    s_b: Jet<F>,
    /// p (Re p ≥ 0).
    p: Complex<F>,
}

/// 1/p and 1/(2p²) (not used where p is small: there the even functions take the series).
#[inline(always)]
pub fn inverses<F: Real>(p: Complex<F>) -> (Complex<F>, Complex<F>) {
    let inv_p = p.fast_recip();
    (inv_p, (inv_p * inv_p).scale(F::HALF))
}

/// One family's functions at a and b = 1 − a; `layer` for the boundary-layer family, whose
/// series serves only the nearer point (see [`even_hyp`]).
fn family<F: Real>(big_p: Jet<F>, a: F, layer: bool, along: Along) -> Family<F> {
    let p = big_p.v.sqrt();
    let b = F::ONE - a;
    let (inv_p, inv_2p2) = inverses(p);
    let at_a = even_hyp(p, inv_p, inv_2p2, a, !layer || a <= b);
    let at_b = even_hyp(p, inv_p, inv_2p2, b, !layer || b < a);
    let (c_a, s_a, c_b, s_b) = match along {
        Along::S => (
            Jet::new(at_a.c, at_a.dc * big_p.d),
            Jet::new(at_a.s, at_a.ds * big_p.d),
            Jet::new(at_b.c, at_b.dc * big_p.d),
            Jet::new(at_b.s, at_b.ds * big_p.d),
        ),
        // d/da cosh(pa) = P·sinh(pa)/p, d/da sinh(pa)/p = cosh(pa); b = 1 − a.
        Along::Position => (
            Jet::new(at_a.c, big_p.v * at_a.s),
            Jet::new(at_a.s, at_a.c),
            Jet::new(at_b.c, -(big_p.v * at_b.s)),
            Jet::new(at_b.s, -at_b.c),
        ),
    };
    Family {
        big_p,
        c_a,
        s_a,
        c_b,
        s_b,
        p,
    }
}

/// t_D and t_N as jets along `along`, and σ = p₁ + p₂, which sets their common scale.
#[derive(Clone, Copy, Debug)]
pub struct BeamPieces<F> {
    /// t_D with its derivative.
    pub td: Jet<F>,
    /// t_N with its derivative.
    pub tn: Jet<F>,
    /// p₁ + p₂ (Re p ≥ 0 both): the terms are the true ones times e^{−Re σ}.
    pub sigma: Complex<F>,
}

impl<F: Real> BeamPieces<F> {
    /// −Re σ: the log of the scale factor.
    pub fn log_scale(&self) -> F {
        -self.sigma.re
    }
}

/// The beam's terms at `s` without the degeneracy guard (see [`beam_terms`]).
pub fn beam_pieces<F: Real>(
    s: Complex<F>,
    r1: F,
    xi: F,
    ends: Ends,
    along: Along,
) -> BeamPieces<F> {
    let xi2 = xi * xi;
    let q = Jet::new(
        s.scale(F::PI),
        match along {
            Along::S => Complex::one(),
            Along::Position => Complex::zero(),
        },
    );
    let q2 = q * q;
    let w2 = Jet::constant(Complex::one()) - q2.scale(F::from_usize(4) / xi2);
    let w = w2.sqrt();
    let one_w = w + Jet::constant(Complex::one());
    let f1 = family((q2 / one_w).scale(F::TWO), r1, false, along);
    let f2 = family(one_w.scale(xi2 * F::HALF), r1, true, along);
    let delta = w.scale(xi2);
    let sigma = f1.p + f2.p;
    let log_scale = -sigma.re;

    let big_sigma = |f: &Family<F>| f.s_a * f.c_b + f.c_a * f.s_b;
    let (sig1, sig2) = (big_sigma(&f1), big_sigma(&f2));
    let (h1, h2) = (f1.s_a * f1.s_b, f2.s_a * f2.s_b);
    let xi2_q = q.scale(xi2);
    let (td, tn) = match ends {
        Ends::Hinged => (sig1 * sig2, xi2_q * ((h1 * sig2 - h2 * sig1) / delta)),
        Ends::Clamped => {
            let k = |f: &Family<F>, h: Jet<F>| f.c_a * f.c_b + f.big_p * h;
            let (k1, k2) = (k(&f1, h1), k(&f2, h2));
            // The scale factors the terms at one end lack (e^{−a·Re σ}, e^{−b·Re σ}, and
            // their product for the 1 of K₁K₂ − 1).
            let (ea, eb) = ((log_scale * r1).exp(), (log_scale * (F::ONE - r1)).exp());
            let one = Jet::constant(Complex::real(ea * eb));
            let td = (sig1 * sig2).scale(xi2) - (k1 * k2 - one).scale(F::TWO);
            let bracket = (k1 * sig2 - k2 * sig1)
                + (f1.s_b * f2.c_b - f1.c_b * f2.s_b).scale(ea)
                + (f2.c_a * f1.s_a - f1.c_a * f2.s_a).scale(eb);
            let b = sig2 * h1 + sig1 * h2 + (bracket / delta).scale(F::TWO);
            let inv_w2 = Jet::constant(Complex::one()) / w2;
            (td * inv_w2, xi2_q * b * inv_w2)
        }
    };
    BeamPieces { td, tn, sigma }
}

/// The real point S_b = ±ξ/(2π) where the families meet (w = 0) and the radius R of the
/// circle around it that [`beam_pieces_guarded`] integrates on, if `s` lies within R/4 of it
/// (|w| < [`cauchy_below`]; |w|² ≈ 4π|S − S_b|/ξ there, so |w| ≈ 2·[`cauchy_below`] on the
/// circle).
fn degenerate_point<F: Real>(s: Complex<F>, xi: F) -> Option<(Complex<F>, F)> {
    let q = s.scale(F::PI);
    let w2 = Complex::one() - (q * q).scale(F::from_usize(4) / (xi * xi));
    let wn = cauchy_below::<F>();
    if w2.norm_sqr() >= wn * wn * wn * wn {
        return None;
    }
    let sign = if s.re >= F::ZERO { F::ONE } else { -F::ONE };
    let branch = Complex::real(sign * xi / (F::TWO * F::PI));
    Some((branch, xi * wn * wn / F::PI))
}

/// [`beam_pieces`] with the degeneracy guard: near S_b = ±ξ/(2π) the terms come from Cauchy's
/// integral formula on a circle around S_b, where the closed forms are accurate. The scaled
/// terms times e^{−j·Im σ} (σ = p₁ + p₂, analytic near S_b) are t·e^{−σ}, analytic, so
/// t(S) = (1/2πj)∮ t(z)/(z − S) dz and t'(S) = (1/2πj)∮ t(z)/(z − S)² dz, by the trapezoidal
/// rule on [`cauchy_nodes`] nodes (error about 4^−nodes: S lies within a quarter of the
/// radius).
pub fn beam_pieces_guarded<F: Real>(
    s: Complex<F>,
    r1: F,
    xi: F,
    ends: Ends,
    along: Along,
) -> BeamPieces<F> {
    let Some((branch, radius)) = degenerate_point(s, xi) else {
        return beam_pieces(s, r1, xi, ends, along);
    };
    let nodes = cauchy_nodes::<F>();
    let unit = |angle: F| {
        let (sn, cs) = angle.sin_cos();
        Complex::new(cs, sn)
    };
    let mut sum = [Complex::<F>::zero(); 4]; // t_D, t_N, and their derivatives
    for k in 0..nodes {
        let u = unit(F::TWO * F::PI * F::from_usize(k as usize) / F::from_usize(nodes as usize));
        let z = branch + u.scale(radius);
        let p = beam_pieces(z, r1, xi, ends, along);
        let phase = unit(-p.sigma.im);
        // |z − S| ≥ 3R/4: one real division serves the kernel and the derivative's.
        let inv_gap = (z - s).fast_recip();
        let kernel = u.scale(radius) * inv_gap;
        let (gd, gn) = (p.td.v * phase, p.tn.v * phase);
        let (dd, dn) = match along {
            Along::S => (gd * kernel * inv_gap, gn * kernel * inv_gap),
            Along::Position => (p.td.d * phase * kernel, p.tn.d * phase * kernel),
        };
        for (acc, v) in sum.iter_mut().zip([gd * kernel, gn * kernel, dd, dn]) {
            *acc += v;
        }
    }
    let inv = F::ONE / F::from_usize(nodes as usize);
    let [gd, gn, dd, dn] = sum.map(|v| v.scale(inv));
    // Back to the scaled terms at S: times e^{j·Im σ(S)}; along S, d/dq of t = (g' + g·σ')e^σ
    // with σ² = ξ² + 2·sign·ξq, σ' = sign·ξ/σ (g' from the S-integral, over π).
    let sign = if branch.re >= F::ZERO {
        F::ONE
    } else {
        -F::ONE
    };
    let q = s.scale(F::PI);
    let sigma = (q.scale(F::TWO * sign * xi) + xi * xi).sqrt();
    let back = unit(sigma.im);
    let (dd, dn) = match along {
        Along::S => {
            let slope = Complex::real(sign * xi) / sigma;
            (
                dd.scale(F::ONE / F::PI) + gd * slope,
                dn.scale(F::ONE / F::PI) + gn * slope,
            )
        }
        Along::Position => (dd, dn),
    };
    BeamPieces {
        td: Jet::new(gd * back, dd * back),
        tn: Jet::new(gn * back, dn * back),
        sigma,
    }
}

/// The beam's cable terms of F = D·t_D + N·t_N at `s` with their S-derivatives.
#[inline(always)]
pub fn beam_terms<F: Real>(s: Complex<F>, r1: F, xi: F, ends: Ends) -> Terms<F> {
    let p = beam_pieces_guarded(s, r1, xi, ends, Along::S);
    Terms {
        td: p.td.v,
        tn: p.tn.v,
        dtd: p.td.d.scale(F::PI),
        dtn: p.tn.d.scale(F::PI),
    }
}

/// [`beam_terms`] without the degeneracy guard: `None` where `s` lies within the guard's
/// circle (|w| < [`cauchy_below`]), where the closed forms lose their accuracy. For the
/// sweep's plain Newton chains, which stop there and leave the slot to the guarded, deflated
/// fallback (the guard's contour work, run under a mask on every evaluation, costs a software
/// renderer's kernels more than the rare guarded step).
#[inline(always)]
pub fn beam_terms_unguarded<F: Real>(s: Complex<F>, r1: F, xi: F, ends: Ends) -> Option<Terms<F>> {
    if degenerate_point(s, xi).is_some() {
        return None;
    }
    let p = beam_pieces(s, r1, xi, ends, Along::S);
    Some(Terms {
        td: p.td.v,
        tn: p.tn.v,
        dtd: p.td.d.scale(F::PI),
        dtn: p.tn.d.scale(F::PI),
    })
}

/// ∂t_N/∂r1 of the beam at `s` (t_D does not depend on the position).
pub fn beam_position_partial_tn<F: Real>(s: Complex<F>, r1: F, xi: F, ends: Ends) -> Complex<F> {
    beam_pieces_guarded(s, r1, xi, ends, Along::Position).tn.d
}

#[cfg(test)]
mod tests {
    use super::*;

    type C = Complex<f64>;

    fn points() -> Vec<(C, f64, f64)> {
        vec![
            (C::new(-0.1, 1.3), 0.3, 7.0),
            (C::new(-0.02, 2.7), 0.05, 50.0),
            (C::new(-0.5, 0.2), 0.5, 5.0),
            (C::new(-0.01, 5.2), 0.02, 150.0),
            (C::new(-2.0, 0.0), 0.2, 20.0),
            (C::new(0.01, 12.0), 0.7, 30.0),
            (C::new(-3.0, 40.0), 0.1, 8.0),
        ]
    }

    /// F (any fixed device) without the scale factor, for finite differences.
    fn unscaled(s: C, a: f64, xi: f64, ends: Ends, along: Along) -> (C, C) {
        let p = beam_pieces_guarded(s, a, xi, ends, along);
        let x = C::new(0.3, -1.1); // X = N/D of some device
        let k = (-p.log_scale()).exp();
        (
            (p.td.v + x * p.tn.v).scale(k),
            (p.td.d + x * p.tn.d).scale(k),
        )
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for ends in Ends::ALL {
            for (s, a, xi) in points() {
                let h = 1e-6;
                let (_, d) = unscaled(s, a, xi, ends, Along::S);
                let d = d.scale(std::f64::consts::PI); // d/dq → d/dS
                let up = unscaled(s + C::real(h), a, xi, ends, Along::S).0;
                let dn = unscaled(s - C::real(h), a, xi, ends, Along::S).0;
                let fd = (up - dn).scale(0.5 / h);
                assert!(
                    (fd - d).abs() < 1e-6 * d.abs(),
                    "{ends:?} {s:?}: {fd:?} vs {d:?}"
                );
                let (_, da) = unscaled(s, a, xi, ends, Along::Position);
                let up = unscaled(s, a + h, xi, ends, Along::S).0;
                let dn = unscaled(s, a - h, xi, ends, Along::S).0;
                let fd = (up - dn).scale(0.5 / h);
                assert!(
                    (fd - da).abs() < 1e-6 * da.abs().max(1e-3 * d.abs()),
                    "{ends:?} {s:?} ∂/∂a: {fd:?} vs {da:?}"
                );
            }
        }
    }

    #[test]
    fn the_degenerate_points_are_crossed_smoothly() {
        // Near S = ±ξ/(2π) (P₁ = P₂) the guarded values equal the means of the function, its
        // S-derivative and its position derivative over a circle around the point (the
        // mean-value property of analytic functions), taken where the closed forms are
        // accurate. The error is measured by the shift of a root it would cause, |ΔF|/|F'|.
        for ends in Ends::ALL {
            for xi in [5.0, 12.0, 200.0] {
                for sign in [1.0, -1.0] {
                    let branch = C::real(sign * xi / (2.0 * std::f64::consts::PI));
                    let (_, radius) = degenerate_point(branch, xi).unwrap();
                    let offsets = [
                        C::zero(),
                        C::new(0.1, 0.05).scale(radius),
                        C::real(-0.2 * radius),
                    ];
                    for offset in offsets {
                        let s = branch + offset;
                        assert!(degenerate_point(s, xi).is_some());
                        let r = 2.0 * radius;
                        let n = 64;
                        let circle = |along: Along| -> Vec<(C, C)> {
                            (0..n)
                                .map(|k| {
                                    let t = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                                    unscaled(
                                        s + C::new(r * t.cos(), r * t.sin()),
                                        0.3,
                                        xi,
                                        ends,
                                        along,
                                    )
                                })
                                .collect()
                        };
                        let mean = |v: &[(C, C)], derivative: bool| {
                            let pick = |p: &(C, C)| if derivative { p.1 } else { p.0 };
                            v.iter()
                                .map(pick)
                                .fold(C::zero(), |a, b| a + b)
                                .scale(1.0 / n as f64)
                        };
                        let largest = |v: &[(C, C)], derivative: bool| {
                            v.iter()
                                .map(|p| if derivative { p.1 } else { p.0 }.abs())
                                .fold(0.0, f64::max)
                        };
                        let along_s = circle(Along::S);
                        let (value, slope) = unscaled(s, 0.3, xi, ends, Along::S);
                        let f_prime = largest(&along_s, false) / r;
                        let shift = (value - mean(&along_s, false)).abs() / f_prime;
                        assert!(
                            shift < 1e-11,
                            "{ends:?} ξ {xi} at {s:?}: F off by {shift:e}"
                        );
                        let error = (slope - mean(&along_s, true)).abs() / largest(&along_s, true);
                        assert!(
                            error < 1e-9,
                            "{ends:?} ξ {xi} at {s:?}: F' off by {error:e}"
                        );
                        // ∂F/∂a can be exponentially small (a device deep inside a boundary
                        // layer's reach of neither end): measured against |F|.
                        let along_a = circle(Along::Position);
                        let (_, partial) = unscaled(s, 0.3, xi, ends, Along::Position);
                        let error =
                            (partial - mean(&along_a, true)).abs() / largest(&along_a, false);
                        assert!(
                            error < 1e-9,
                            "{ends:?} ξ {xi} at {s:?}: ∂F/∂a off by {error:e}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn finite_and_f32_close_to_f64_for_xi_from_5_to_5000() {
        // Relative to the size of the terms (|t_D| + |X||t_N| for X of order 1), in units of
        // f32 epsilon times the phase the arguments carry.
        let mut worst = 0.0f64;
        for ends in Ends::ALL {
            for xi in [5.0, 20.0, 100.0, 700.0, 5000.0] {
                for a in [0.005, 0.02, 0.3, 0.5] {
                    for k in 0..200 {
                        let s32 =
                            Complex::<f32>::new(-0.6 + 0.003 * k as f32, 0.05 + 0.1 * k as f32);
                        let s = s32.cast::<f64>();
                        let (a32, xi32) = (a as f32, xi as f32);
                        let t64 = beam_terms(s, a32 as f64, xi32 as f64, ends);
                        let t32 = beam_terms(s32, a32, xi32, ends);
                        for v in [t32.td, t32.tn, t32.dtd, t32.dtn] {
                            assert!(v.is_finite(), "{ends:?} ξ {xi} a {a} S {s32:?}: {t32:?}");
                        }
                        assert!(t64.td.is_finite() && t64.tn.is_finite());
                        let size = t64.td.abs() + t64.tn.abs();
                        let err = (t32.td.cast::<f64>() - t64.td).abs()
                            + (t32.tn.cast::<f64>() - t64.tn).abs();
                        let budget = f32::EPSILON as f64 * (1.0 + std::f64::consts::PI * s.abs());
                        worst = worst.max(err / size / budget);
                    }
                }
            }
        }
        assert!(worst < 64.0, "worst error {worst} × eps32·(1 + π|S|)");
    }

    #[test]
    fn even_functions_match_their_definitions_on_both_sides_of_the_series_switch() {
        // |px| = 0.085 and 0.089 (series), 0.103 and 0.85 (sinh and cosh), 1e-8.
        assert_eq!(series_below::<f64>(), 0.1);
        for (p, x) in [
            (C::new(0.03, 0.08), 1.0),
            (C::new(0.09, 0.05), 1.0),
            (C::new(2.0, -1.0), 0.04),
            (C::new(0.3, 0.8), 1.0),
            (C::new(1e-8, 0.0), 1.0),
        ] {
            let (inv_p, inv_2p2) = inverses(p);
            let e = even_hyp(p, inv_p, inv_2p2, x, true);
            let scale = (-(p.re * x)).exp();
            let zx = p.scale(x);
            let cosh = (zx.exp() + (-zx).exp()).scale(0.5 * scale);
            let sinh_p = if zx.abs() > 1e-3 {
                (zx.exp() - (-zx).exp()).scale(0.5 * scale) / p
            } else {
                C::real(x * scale) * (C::one() + (zx * zx).scale(1.0 / 6.0))
            };
            let ds = (cosh.scale(x) - sinh_p) / (p * p).scale(2.0);
            assert!((e.c - cosh).abs() < 1e-14, "{p:?}: {:?} vs {cosh:?}", e.c);
            assert!(
                (e.s - sinh_p).abs() < 1e-14 * sinh_p.abs(),
                "{p:?}: {:?} vs {sinh_p:?}",
                e.s
            );
            if zx.abs() > 1e-3 {
                assert!(
                    (e.ds - ds).abs() < 1e-9 * ds.abs(),
                    "{p:?}: {:?} vs {ds:?}",
                    e.ds
                );
            } else {
                assert!((e.ds - C::real(x * x * x / 6.0 * scale)).abs() < 1e-12);
            }
        }
    }
}

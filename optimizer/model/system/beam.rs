//! Several devices on the taut cable with bending stiffness (docs/model.md §9 and §10): the
//! transfer-matrix characteristic function of the tensioned beam, v'''' − ξ²v'' + ξ²q²v = 0,
//! with clamped or hinged ends.
//!
//! The beam's operator factors as (d² − P₁)(d² − P₂) with P₁ + P₂ = ξ², P₁P₂ = ξ²q² (P₁ ≈ q²
//! the string's wave, P₂ ≈ ξ² the boundary layers; see [`crate::model::beam`]), so every free
//! solution splits as v = v₁ + v₂ with v_i'' = P_i·v_i. In the modal state (v₁, v₁′, v₂, v₂′)
//! a segment's transfer matrix is block-diagonal, diag(Φ₁, Φ₂) with
//! Φ_i = [[C_i, S_i], [P_i·S_i, C_i]] (C = cosh(p·l), S = sinh(p·l)/p, even in p). Two
//! solutions leave x = 0 and the six 2×2 minors m_ij of the pair are propagated (the
//! compound-matrix method): m₁₂ and m₃₄ are unchanged by a segment (det Φ_i = 1), the four
//! cross minors m₁₃, m₁₄, m₂₃, m₂₄ move by Φ₁ ⊗ Φ₂. No entry is a difference of growing
//! exponentials, so boundary layers of any ξ cost no accuracy.
//!
//! At a device v, v′, v″ are continuous and [v′ − v‴/ξ²] = q·X·v; in the modal state this is
//! Δv₁′ = −Δv₂′ = G·v with G = q·X/w (w = (P₂ − P₁)/ξ² = √(1 − 4q²/ξ²)). The map is the
//! identity plus a rank-one term, so on the minors (times D, X = N/D) it is linear in G = qN/w:
//!
//! ```text
//! m₁₂ += G·m₁₃   m₁₄ −= G·m₁₃   m₂₃ += G·m₁₃   m₃₄ += G·m₁₃   m₂₄ += G·(m₁₂ + m₁₄ − m₂₃ + m₃₄)
//! ```
//!
//! Ends, with their free directions at x = 0 and their conditions at x = 1 in the modal state:
//! - hinged (v = v″ = 0 ⇔ v₁ = v₂ = 0): the pair starts as m₂₄ = 1, and F = m₁₃ at x = 1;
//! - clamped (v = v′ = 0): the pair (1, 0, −1, 0), (0, 1, 0, −1), m₁₂ = m₂₃ = m₃₄ = 1,
//!   m₁₄ = −1, and F = (m₁₂ + m₁₄ − m₂₃ + m₃₄)/w² at x = 1.
//!
//! The division by w² removes the double zero that the modal basis puts at P₁ = P₂ (the
//! physical basis's determinant is w²·ξ⁴ times the modal one at each clamped end pair); with
//! it F is the physical boundary-value problem's determinant, entire and symmetric in the two
//! families (each family's functions are even in its p). For one device it is
//! D·t_D + N·t_N of [`crate::model::beam`] exactly (tested), and the bare beam's F has no
//! root at S = 0.
//!
//! Scaling: family i on a segment is multiplied by e^{−l·Re p_i}, the minors that do not
//! move by e^{−l·(Re p₁ + Re p₂)}, so F and F′ are the true ones times e^{−Re σ}, σ = p₁ + p₂.
//!
//! Degeneracy: the 1/w of every device and the clamped ends' 1/w² cancel where P₁ = P₂, at the
//! real points S_b = ±ξ/(2π), far from every lightly damped mode. Within a guard circle there
//! F comes from Cauchy's integral formula, as for one device ([`crate::model::beam`]), on a
//! larger circle since p devices bring a relative error of order ε/|w|^(p+2).

use super::{C, Jet, even_functions, jets};
use crate::model::beam::Ends;
use crate::model::characteristic::CharValue;
use std::f64::consts::PI;

/// |w| below which F comes from the contour integral; on its circle |w| is about twice this,
/// where four devices and clamped ends lose below 1e-12 of F.
const GUARD_W: f64 = 0.15;
/// Nodes of the contour integral (error about 4^−nodes: S lies within a quarter of the
/// radius).
const GUARD_NODES: usize = 28;

/// The minors, in the order m₁₂, m₁₃, m₁₄, m₂₃, m₂₄, m₃₄.
type Minors = [Jet; 6];
const M12: usize = 0;
const M13: usize = 1;
const M14: usize = 2;
const M23: usize = 3;
const M24: usize = 4;
const M34: usize = 5;

/// One device on the beam: its position and (D, q·N) as jets in S.
pub(super) struct Point {
    pub position: f64,
    pub d: Jet,
    pub qn: Jet,
}

/// The beam: ξ, its ends and c̄ of intrinsic (mass-proportional) damping, which enters as
/// q² = π²(S² + c̄S) (the devices' slope jump keeps πS·X).
#[derive(Clone, Copy, Debug)]
pub(super) struct Beam {
    pub xi: f64,
    pub ends: Ends,
    pub intrinsic: f64,
}

impl Beam {
    /// q² = π²(S² + c̄S) with its S-derivative (the string's w of [`jets`]).
    fn q2(&self, s: C) -> Jet {
        jets(s, self.intrinsic).1
    }
}

/// F(S) and dF/dS of `beam` with the devices in `points` (by increasing position), on the
/// scale of the module docs, with the degeneracy guard.
pub(super) fn characteristic(s: C, beam: Beam, points: &dyn Fn(C) -> Vec<Point>) -> CharValue<f64> {
    match guard_circle(s, beam) {
        None => unguarded(s, beam, &points(s)).0,
        Some((centre, radius)) => guarded(s, beam, points, centre, radius),
    }
}

/// The real point S_b nearest `s` where the families meet (q² = ξ²/4: S_b = ±ξ/(2π), shifted
/// by intrinsic damping to the roots of S² + c̄S = ξ²/(4π²)) and the guard circle's radius R,
/// if `s` lies within R/4 of it (|w|² < [`GUARD_W`]²; |w|² ≈ k·|S − S_b| there with
/// k = |dw²/dS| = (4π²/ξ²)·√(c̄² + ξ²/π²), 4π/ξ without damping).
fn guard_circle(s: C, beam: Beam) -> Option<(C, f64)> {
    let xi = beam.xi;
    let w2 = C::one() - beam.q2(s).v.scale(4.0 / (xi * xi));
    if w2.abs() >= GUARD_W * GUARD_W {
        return None;
    }
    let c = beam.intrinsic;
    let root = (c * c + xi * xi / (PI * PI)).sqrt();
    let centre = if s.re >= -0.5 * c {
        0.5 * (root - c)
    } else {
        -0.5 * (root + c)
    };
    let k = 4.0 * PI * PI / (xi * xi) * root;
    Some((C::real(centre), 4.0 * GUARD_W * GUARD_W / k))
}

/// F at `s` by Cauchy's formula on the circle (module docs): the scaled F times e^{−j·Im σ}
/// is F·e^{−σ}, analytic inside (σ² = ξ² + 2ξ·√(q²), away from 0), so its value and derivative
/// at S follow from the nodes; then back to the scale at S.
fn guarded(
    s: C,
    beam: Beam,
    points: &dyn Fn(C) -> Vec<Point>,
    centre: C,
    radius: f64,
) -> CharValue<f64> {
    let unit = |angle: f64| C::new(angle.cos(), angle.sin());
    let (mut g, mut dg) = (C::zero(), C::zero());
    for k in 0..GUARD_NODES {
        let u = unit(2.0 * PI * k as f64 / GUARD_NODES as f64);
        let z = centre + u.scale(radius);
        let (value, sigma) = unguarded(z, beam, &points(z));
        let analytic = value.f * unit(-sigma.im);
        let inv_gap = (z - s).recip();
        let kernel = u.scale(radius) * inv_gap;
        g += analytic * kernel;
        dg += analytic * kernel * inv_gap;
    }
    let (g, dg) = (
        g.scale(1.0 / GUARD_NODES as f64),
        dg.scale(1.0 / GUARD_NODES as f64),
    );
    // F_scaled = g·e^{j·Im σ}, F′ on the same scale = (g′ + g·σ′)·e^{j·Im σ}, with
    // σ = √(ξ² + 2ξq̂), q̂ = √(q²) (near ξ/2 inside the circle), σ′ = ξ·q̂′/σ,
    // q̂′ = (q²)′/(2q̂).
    let xi = beam.xi;
    let q2 = beam.q2(s);
    let q_hat = q2.v.sqrt();
    let sigma = (q_hat.scale(2.0 * xi) + C::real(xi * xi)).sqrt();
    let back = unit(sigma.im);
    let slope = (q2.d / q_hat.scale(2.0)).scale(xi) / sigma;
    CharValue {
        f: g * back,
        df: (dg + g * slope) * back,
    }
}

/// F and dF/dS at `s` without the guard, and σ = p₁ + p₂ (Re ≥ 0 both), whose real part is
/// the log of the scale F carries.
fn unguarded(s: C, beam: Beam, points: &[Point]) -> (CharValue<f64>, C) {
    let (xi, ends) = (beam.xi, beam.ends);
    let xi2 = xi * xi;
    let q2 = beam.q2(s);
    let w2 = Jet::constant(1.0) - q2.scale(4.0 / xi2);
    let w = w2.sqrt();
    let one_w = w + Jet::constant(1.0);
    let big_p = [q2.scale(2.0) / one_w, one_w.scale(0.5 * xi2)];
    let p = [big_p[0].v.sqrt(), big_p[1].v.sqrt()];
    let mut m = start(ends);
    let mut at = 0.0;
    for point in points {
        m = segment(&m, big_p, p, point.position - at);
        m = device(&m, point.d, point.qn / w);
        at = point.position;
    }
    m = segment(&m, big_p, p, 1.0 - at);
    let f = match ends {
        Ends::Hinged => m[M13],
        Ends::Clamped => (m[M12] + m[M14] - m[M23] + m[M34]) / w2,
    };
    (CharValue { f: f.v, df: f.d }, p[0] + p[1])
}

/// The minors of the two solutions that leave x = 0 (module docs).
fn start(ends: Ends) -> Minors {
    let mut m = [Jet::ZERO; 6];
    match ends {
        Ends::Hinged => m[M24] = Jet::ONE,
        Ends::Clamped => {
            m[M12] = Jet::ONE;
            m[M14] = Jet::constant(-1.0);
            m[M23] = Jet::ONE;
            m[M34] = Jet::ONE;
        }
    }
    m
}

/// A segment of length `l`: m₁₂, m₃₄ times the scale alone, the cross minors by Φ₁ ⊗ Φ₂.
fn segment(m: &Minors, big_p: [Jet; 2], p: [C; 2], l: f64) -> Minors {
    let e1 = even_functions(big_p[0], p[0], l, false);
    let e2 = even_functions(big_p[1], p[1], l, false);
    let (c1, s1, c2, s2) = (e1.e0, e1.e1, e2.e0, e2.e1);
    let (ps1, ps2) = (big_p[0] * s1, big_p[1] * s2);
    let scale = Jet::constant(e1.sigma * e2.sigma);
    let [m12, m13, m14, m23, m24, m34] = *m;
    let (cc, cs, sc, ss) = (c1 * c2, c1 * s2, s1 * c2, s1 * s2);
    let mut out = [Jet::ZERO; 6];
    out[M12] = scale * m12;
    out[M34] = scale * m34;
    out[M13] = cc * m13 + cs * m14 + sc * m23 + ss * m24;
    out[M14] = c1 * ps2 * m13 + cc * m14 + s1 * ps2 * m23 + sc * m24;
    out[M23] = ps1 * c2 * m13 + ps1 * s2 * m14 + cc * m23 + cs * m24;
    out[M24] = ps1 * ps2 * m13 + ps1 * c2 * m14 + c1 * ps2 * m23 + cc * m24;
    out
}

/// A device's map on the minors, times its D; `g` = q·N/w.
fn device(m: &Minors, d: Jet, g: Jet) -> Minors {
    let [m12, m13, m14, m23, m24, m34] = *m;
    let gm13 = g * m13;
    [
        d * m12 + gm13,
        d * m13,
        d * m14 - gm13,
        d * m23 + gm13,
        d * m24 + g * (m12 + m14 - m23 + m34),
        d * m34 + gm13,
    ]
}

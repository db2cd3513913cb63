// The characteristic functions (T) and (S) and the device impedances.
// Mirrors optimizer/model/characteristic.rs and optimizer/model/device.rs function by function.

// Pipeline specialisation (set when the pipeline is created, so the driver's compiler drops
// the branches not taken; lavapipe otherwise pays for both sides of a uniform branch).
// MODEL: MODEL_TAUT every point taut (T), MODEL_SAG every point sagging (S), MODEL_BEAM
// every point a tensioned beam, MODEL_MIXED decided per point.
override MODEL: u32 = MODEL_MIXED;
// DEVICE_KIND: DEVICE_TMD or the viscous dashpot.
override DEVICE_KIND: u32 = 0u;
// ENDS: ENDS_CLAMPED or ENDS_HINGED where every bending cable's ends are alike, ENDS_MIXED
// read per point.
override ENDS: u32 = ENDS_MIXED;
// DASHPOTS: whether any cable carries a dashpot beside the device; SUPPORTS: whether any
// viscous damper sits on a flexible support (their code is dropped where not).
override DASHPOTS: bool = false;
override SUPPORTS: bool = false;

// One point's cable-device system (mirrors model::System for the sweep's devices).
struct Sys {
    sag: bool,       // (S) when true (read through is_sag)
    c1: real,        // sag_weights(λ²)
    c2: real,
    beam: bool,      // a tensioned beam when true (read through is_beam); (T) if neither
    bending: real,   // its ξ = L√(T/EI)
    clamped: bool,   // its ends: clamped, or hinged (read through is_clamped)
    position: real,  // r1
    mu: real,
    nu: real,
    eta: real,
    xi: real,        // ξ_v
    dashpot: bool,   // a grounded dashpot beside the device (mirrors System::dashpot)
    dash_position: real,
    dash_coef: real,
    support: real,   // the viscous damper's support stiffness k̄_s in series; 0: rigid
}

fn is_sag(sys: Sys) -> bool {
    if (MODEL == MODEL_TAUT || MODEL == MODEL_BEAM) {
        return false;
    }
    if (MODEL == MODEL_SAG) {
        return true;
    }
    return sys.sag;
}

fn is_beam(sys: Sys) -> bool {
    if (!BEAMS) {
        return false;
    }
    if (MODEL == MODEL_BEAM) {
        return true;
    }
    if (MODEL != MODEL_MIXED) {
        return false;
    }
    return sys.beam;
}

// Mirrors Device::has_damper_mode.
// A bending point's ends: clamped when true.
fn is_clamped(sys: Sys) -> bool {
    if (ENDS == ENDS_CLAMPED) {
        return true;
    }
    if (ENDS == ENDS_HINGED) {
        return false;
    }
    return sys.clamped;
}

fn is_tmd() -> bool {
    return DEVICE_KIND == DEVICE_TMD;
}

struct Terms {
    td: cx,
    tn: cx,
    dtd: cx,
    dtn: cx,
}

struct Impedance {
    n: cx,
    d: cx,
    dn: cx,
    dd: cx,
}

struct CharValue {
    f: cx,
    df: cx,
}

// Mirrors characteristic::taut_terms.
fn taut_terms(s: cx, r1: real) -> Terms {
    let r2 = 1.0 - r1;
    let z = s * PI;
    return taut_terms_from(scaled_sinh_cosh(z * r1), scaled_sinh_cosh(z * r2), r1, r2);
}

// Mirrors characteristic::taut_terms_from.
fn taut_terms_from(a: SinhCosh, b: SinhCosh, r1: real, r2: real) -> Terms {
    let sh = c_mul(a.sh, b.ch) + c_mul(a.ch, b.sh);
    let ch = c_mul(a.ch, b.ch) + c_mul(a.sh, b.sh);
    var t: Terms;
    t.td = sh;
    t.tn = c_mul(a.sh, b.sh);
    t.dtd = ch * PI;
    t.dtn = (c_mul(a.ch, b.sh) * r1 + c_mul(a.sh, b.ch) * r2) * PI;
    return t;
}

// Mirrors characteristic::sag_terms.
fn sag_terms(s: cx, r1: real, c1: real, c2: real) -> Terms {
    let r2 = 1.0 - r1;
    let b = s * (PI * 0.5);
    return sag_terms_from(b, scaled_sinh_cosh(b * r1), scaled_sinh_cosh(b * r2), r1, r2, c1, c2);
}

// Mirrors characteristic::sag_terms_from.
fn sag_terms_from(b: cx, ha: SinhCosh, hb: SinhCosh, r1: real, r2: real, c1: real, c2: real) -> Terms {
    let half_pi = PI * 0.5;
    let sa = ha.sh;
    let ca = ha.ch;
    let sb = hb.sh;
    let cb = hb.ch;
    let sh = c_mul(sa, cb) + c_mul(ca, sb);
    let ch = c_mul(ca, cb) + c_mul(sa, sb);
    let p = c_mul(sa, sb);
    let cc = c_mul(ca, cb);
    let b2 = c_mul(b, b);
    let four_b3 = c_mul(b2, b) * 4.0;
    let twelve_b2 = b2 * 12.0;

    let b0 = c_mul(sh, ch);
    let a0 = c_mul(sh, c_mul(b, ch) - sh);
    let b1 = c_mul(p, cc) * 2.0;
    let q = c_mul(b, cc) - sh;
    let a1 = c_mul(p, q) * 2.0;

    let sq = c_mul(ch, ch) + c_mul(sh, sh);
    let db0 = sq;
    let da0 = c_mul(b, sq) - c_mul(sh, ch);
    let db1 = (c_mul(c_mul(sb, cb), c_mul(ca, ca) + c_mul(sa, sa)) * r1
        + c_mul(c_mul(sa, ca), c_mul(cb, cb) + c_mul(sb, sb)) * r2) * 2.0;
    let dp = c_mul(ca, sb) * r1 + c_mul(sa, cb) * r2;
    let dq = c_mul(b, c_mul(sa, cb) * r1 + c_mul(ca, sb) * r2) - p;
    let da1 = (c_mul(dp, q) + c_mul(p, dq)) * 2.0;

    var t: Terms;
    t.td = c_mul(four_b3, b0) * c1 + a0 * c2;
    t.tn = c_mul(four_b3, b1) * c1 + a1 * c2;
    t.dtd = ((c_mul(twelve_b2, b0) + c_mul(four_b3, db0)) * c1 + da0 * c2) * half_pi;
    t.dtn = ((c_mul(twelve_b2, b1) + c_mul(four_b3, db1)) * c1 + da1 * c2) * half_pi;
    return t;
}

// Whether a dashpot sits beside the device (System::dashpot is Some).
fn has_dashpot(sys: Sys) -> bool {
    return DASHPOTS && sys.dashpot;
}

fn sinh_cosh_add(a: SinhCosh, b: SinhCosh) -> SinhCosh {
    var h: SinhCosh;
    h.sh = c_mul(a.sh, b.ch) + c_mul(a.ch, b.sh);
    h.ch = c_mul(a.ch, b.ch) + c_mul(a.sh, b.sh);
    return h;
}

// Mirrors characteristic::taut_pinned_from: (t_P, dt_P/dS) as the two columns.
fn taut_pinned_from(h1: SinhCosh, h2: SinhCosh, h3: SinhCosh, l1: real, l2: real, l3: real) -> array<cx, 2> {
    let value = c_mul(c_mul(h1.sh, h2.sh), h3.sh);
    let derivative = (c_mul(c_mul(h1.ch, h2.sh), h3.sh) * l1 + c_mul(c_mul(h1.sh, h2.ch), h3.sh) * l2
        + c_mul(c_mul(h1.sh, h2.sh), h3.ch) * l3) * PI;
    return array<cx, 2>(value, derivative);
}

// Mirrors characteristic::sag_pinned_from.
fn sag_pinned_from(b: cx, h1: SinhCosh, h2: SinhCosh, h3: SinhCosh, l1: real, l2: real, l3: real, w1: real, w2: real) -> array<cx, 2> {
    let s1 = h1.sh;
    let c1 = h1.ch;
    let s2 = h2.sh;
    let c2 = h2.ch;
    let s3 = h3.sh;
    let c3 = h3.ch;
    let half_pi = PI * 0.5;
    let b2 = c_mul(b, b);
    let a = c_mul(c_mul(s1, s2), s3);
    let c = c_mul(c_mul(c1, c2), c3);
    let s12c3 = c_mul(c_mul(s1, s2), c3);
    let s1c2s3 = c_mul(c_mul(s1, c2), s3);
    let c1s23 = c_mul(c_mul(c1, s2), s3);
    let sum = c_mul(c_mul(s1, c2), c3) + c_mul(c_mul(c1, s2), c3) + c_mul(c_mul(c1, c2), s3);
    let g = c_mul(b2, b) * (4.0 * w1) + b * w2;
    let inner = c_mul(c, g) - sum * w2;
    let value = c_mul(a, inner) * 4.0;
    let da = c1s23 * l1 + s1c2s3 * l2 + s12c3 * l3;
    let dc = c_mul(c_mul(s1, c2), c3) * l1 + c_mul(c_mul(c1, s2), c3) * l2 + c_mul(c_mul(c1, c2), s3) * l3;
    let dsum = c + s12c3 * (l1 + l2) + s1c2s3 * (l1 + l3) + c1s23 * (l2 + l3);
    let dg = b2 * (12.0 * w1) + cx(w2, 0.0);
    let dinner = c_mul(dc, g) + c_mul(c, dg) - dsum * w2;
    let derivative = (c_mul(da, inner) + c_mul(a, dinner)) * (4.0 * half_pi);
    return array<cx, 2>(value, derivative);
}

// Mirrors Dashpot::terms.
fn dashpot_terms(sys: Sys, s: cx) -> Terms {
    let r1 = sys.position;
    let rv = sys.dash_position;
    let lo = min(r1, rv);
    let hi = max(r1, rv);
    let l1 = lo;
    let l2 = hi - lo;
    let l3 = 1.0 - hi;
    var x = s * PI;
    if (is_sag(sys)) {
        x = s * (PI * 0.5);
    }
    let h1 = scaled_sinh_cosh(x * l1);
    let h2 = scaled_sinh_cosh(x * l2);
    let h3 = scaled_sinh_cosh(x * l3);
    let lo_rest = sinh_cosh_add(h2, h3);
    let hi_first = sinh_cosh_add(h1, h2);
    var own_a = hi_first;
    var own_b = h3;
    var other_a = h1;
    var other_b = lo_rest;
    if (r1 < rv) {
        own_a = h1;
        own_b = lo_rest;
        other_a = hi_first;
        other_b = h3;
    }
    var t: Terms;
    var v: Terms;
    var pinned: array<cx, 2>;
    if (is_sag(sys)) {
        t = sag_terms_from(x, own_a, own_b, r1, 1.0 - r1, sys.c1, sys.c2);
        v = sag_terms_from(x, other_a, other_b, rv, 1.0 - rv, sys.c1, sys.c2);
        pinned = sag_pinned_from(x, h1, h2, h3, l1, l2, l3, sys.c1, sys.c2);
    } else {
        t = taut_terms_from(own_a, own_b, r1, 1.0 - r1);
        v = taut_terms_from(other_a, other_b, rv, 1.0 - rv);
        pinned = taut_pinned_from(h1, h2, h3, l1, l2, l3);
    }
    let k = sys.dash_coef * (2.0 * PI);
    var out: Terms;
    out.td = t.td + v.tn * k;
    out.tn = t.tn + pinned[0] * k;
    out.dtd = t.dtd + v.dtn * k;
    out.dtn = t.dtn + pinned[1] * k;
    return out;
}

// Mirrors System::terms.
fn system_terms(sys: Sys, s: cx) -> Terms {
    if (has_dashpot(sys)) {
        return dashpot_terms(sys, s);
    }
    if (is_sag(sys)) {
        return sag_terms(s, sys.position, sys.c1, sys.c2);
    }
    if (is_beam(sys)) {
        return beam_terms(s, sys.position, sys.bending, is_clamped(sys));
    }
    return taut_terms(s, sys.position);
}

// Mirrors Device::impedance (TMD, viscous dashpot, the dashpot on a series support).
fn device_impedance(sys: Sys, s: cx) -> Impedance {
    var z: Impedance;
    if (is_tmd()) {
        let nu2 = sys.nu * sys.nu;
        let two_eta_nu = 2.0 * sys.eta * sys.nu;
        let mu_pi = sys.mu * PI;
        let inner = s * two_eta_nu + cx(nu2, 0.0);
        z.n = c_mul(s, inner) * mu_pi;
        z.d = c_mul(s, s) + s * two_eta_nu + cx(nu2, 0.0);
        z.dn = (s * (2.0 * two_eta_nu) + cx(nu2, 0.0)) * mu_pi;
        z.dd = s * 2.0 + cx(two_eta_nu, 0.0);
    } else if (SUPPORTS && sys.support > 0.0) {
        let two_pi2_xi = 2.0 * PI * PI * sys.xi;
        z.n = cx(2.0 * PI * sys.xi * sys.support, 0.0);
        z.d = s * two_pi2_xi + cx(sys.support, 0.0);
        z.dn = cx(0.0, 0.0);
        z.dd = cx(two_pi2_xi, 0.0);
    } else {
        z.n = cx(2.0 * PI * sys.xi, 0.0);
        z.d = cx(1.0, 0.0);
        z.dn = cx(0.0, 0.0);
        z.dd = cx(0.0, 0.0);
    }
    return z;
}

// Mirrors System::characteristic.
fn characteristic(sys: Sys, s: cx) -> CharValue {
    return combine(sys, s, system_terms(sys, s));
}

// Whether a beam's closed forms degenerate at s (System::characteristic_unguarded is None).
fn degenerate(sys: Sys, s: cx) -> bool {
    return is_beam(sys) && beam_degenerate(s, sys.bending);
}

// Mirrors System::characteristic_unguarded where `degenerate` is false (the plain Newton
// chains: the guard's contour work runs under a mask at every evaluation otherwise).
fn characteristic_unguarded(sys: Sys, s: cx) -> CharValue {
    var t: Terms;
    if (has_dashpot(sys)) {
        t = dashpot_terms(sys, s);
    } else if (is_sag(sys)) {
        t = sag_terms(s, sys.position, sys.c1, sys.c2);
    } else if (is_beam(sys)) {
        t = beam_terms_unguarded(s, sys.position, sys.bending, is_clamped(sys));
    } else {
        t = taut_terms(s, sys.position);
    }
    return combine(sys, s, t);
}

// Mirrors System::combine.
fn combine(sys: Sys, s: cx, t: Terms) -> CharValue {
    let z = device_impedance(sys, s);
    var v: CharValue;
    v.f = c_mul(z.d, t.td) + c_mul(z.n, t.tn);
    v.df = c_mul(z.dd, t.td) + c_mul(z.d, t.dtd) + c_mul(z.dn, t.tn) + c_mul(z.n, t.dtn);
    return v;
}

// |β(S)|² of the TMD (mirrors Device::amplitude_ratio), 0 for the dashpot.
fn amplitude_ratio_norm_sqr(sys: Sys, s: cx) -> real {
    if (!is_tmd()) {
        return 0.0;
    }
    let nu2 = sys.nu * sys.nu;
    let two_eta_nu = 2.0 * sys.eta * sys.nu;
    let d = c_mul(s, s) + s * two_eta_nu + cx(nu2, 0.0);
    return c_norm_sqr(c_fast_div(s * two_eta_nu + cx(nu2, 0.0), d));
}

fn amplitude_ratio_abs(sys: Sys, s: cx) -> real {
    return sqrt(amplitude_ratio_norm_sqr(sys, s));
}

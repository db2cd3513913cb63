// The tensioned beam's cable terms (docs/model.md §10). Mirrors optimizer/model/beam.rs function by
// function, along S only (the sweep needs no position derivative): jets, the even hyperbolic
// functions of each family, the clamped and hinged forms, and the contour integral that
// replaces them where the two families meet (S near ±ξ/(2π)).

// A complex value with its derivative along S (mirrors beam::Jet).
struct Jet {
    v: cx,
    d: cx,
}

fn j_new(v: cx, d: cx) -> Jet {
    var j: Jet;
    j.v = v;
    j.d = d;
    return j;
}

fn j_const(v: cx) -> Jet {
    return j_new(v, cx(0.0, 0.0));
}

fn j_add(a: Jet, b: Jet) -> Jet {
    return j_new(a.v + b.v, a.d + b.d);
}

fn j_sub(a: Jet, b: Jet) -> Jet {
    return j_new(a.v - b.v, a.d - b.d);
}

fn j_mul(a: Jet, b: Jet) -> Jet {
    return j_new(c_mul(a.v, b.v), c_mul(a.d, b.v) + c_mul(a.v, b.d));
}

fn j_div(a: Jet, b: Jet) -> Jet {
    let inv = c_fast_recip(b.v);
    let v = c_mul(a.v, inv);
    return j_new(v, c_mul(a.d - c_mul(v, b.d), inv));
}

fn j_scale(a: Jet, k: real) -> Jet {
    return j_new(a.v * k, a.d * k);
}

fn j_sqrt(a: Jet) -> Jet {
    let r = c_sqrt(a.v);
    return j_new(r, c_mul(a.d, c_fast_recip(r) * 0.5));
}

// cosh(px), sinh(px)/p and their P-derivatives, times e^{−x·Re p} (mirrors beam::EvenHyp).
struct EvenHyp {
    c: cx,
    s: cx,
    dc: cx,
    ds: cx,
}

// The series of sinh(z)/z·e^{−|Re z|}·x and of its P-derivative at z = px, and whether it
// serves there (|z| < BEAM_SERIES_BELOW: the series branch of beam::even_hyp).
struct EvenSeries {
    applies: bool,
    s: cx,
    ds: cx,
}

fn even_series(p: cx, x: real) -> EvenSeries {
    let z = p * x;
    let w = c_mul(z, z);
    let below2 = BEAM_SERIES_BELOW * BEAM_SERIES_BELOW;
    var out: EvenSeries;
    out.applies = c_norm_sqr(w) < below2 * below2;
    if (out.applies) {
        // shc(z) = Σ w^k/(2k+1)!, g(z) = Σ_{k≥1} k·w^{k−1}/(2k+1)! in nested form.
        var shc = cx(1.0, 0.0);
        var g = cx(1.0, 0.0);
        for (var k = BEAM_SERIES_TERMS; k >= 1u; k--) {
            let k2 = real(2u * k);
            shc = cx(1.0, 0.0) + c_mul(shc, w * (1.0 / (k2 * (k2 + 1.0))));
            if (k < BEAM_SERIES_TERMS) {
                let kr = real(k);
                let ratio = (kr + 1.0) / (kr * (k2 + 2.0) * (k2 + 3.0));
                g = cx(1.0, 0.0) + c_mul(g, w * ratio);
            }
        }
        let scale = r_exp(-abs(z.x));
        out.s = shc * (scale * x);
        out.ds = (g * (scale / 6.0)) * (x * x * x);
    }
    return out;
}

// `e` at x with the series' values where it serves.
fn take_series(e: EvenHyp, t: EvenSeries, x: real) -> EvenHyp {
    var out = e;
    if (t.applies) {
        out.s = t.s;
        out.ds = t.ds;
        out.dc = t.s * (x * 0.5);
    }
    return out;
}

// Mirrors beam::even_hyp with `series` false (inv_p = 1/p, inv_2p2 = 1/(2p²)).
fn even_closed(p: cx, inv_p: cx, inv_2p2: cx, x: real) -> EvenHyp {
    let h = scaled_sinh_cosh(p * x);
    var e: EvenHyp;
    e.c = h.ch;
    e.s = c_mul(h.sh, inv_p);
    e.ds = c_mul(h.ch * x - e.s, inv_2p2);
    e.dc = e.s * (x * 0.5);
    return e;
}

// Mirrors beam::even_hyp with `series` true.
fn even_hyp(p: cx, inv_p: cx, inv_2p2: cx, x: real) -> EvenHyp {
    return take_series(even_closed(p, inv_p, inv_2p2, x), even_series(p, x), x);
}

// One family's functions at the device and at the far side, as jets along S.
struct Family {
    big_p: Jet,
    c_a: Jet,
    s_a: Jet,
    c_b: Jet,
    s_b: Jet,
    p: cx,
}

// Mirrors beam::family along S; `layer` for the boundary-layer family, whose series serves
// only the nearer point (one series code path instead of two: lavapipe runs both sides of
// every branch).
fn beam_family(big_p: Jet, a: real, layer: bool) -> Family {
    let p = c_sqrt(big_p.v);
    // Mirrors beam::inverses.
    let inv_p = c_fast_recip(p);
    let inv_2p2 = c_mul(inv_p, inv_p) * 0.5;
    let b = 1.0 - a;
    var at_a: EvenHyp;
    var at_b: EvenHyp;
    if (layer) {
        at_a = even_closed(p, inv_p, inv_2p2, a);
        at_b = even_closed(p, inv_p, inv_2p2, b);
        let near_a = a <= b;
        let t = even_series(p, select(b, a, near_a));
        if (near_a) {
            at_a = take_series(at_a, t, a);
        } else {
            at_b = take_series(at_b, t, b);
        }
    } else {
        at_a = even_hyp(p, inv_p, inv_2p2, a);
        at_b = even_hyp(p, inv_p, inv_2p2, b);
    }
    var f: Family;
    f.big_p = big_p;
    f.c_a = j_new(at_a.c, c_mul(at_a.dc, big_p.d));
    f.s_a = j_new(at_a.s, c_mul(at_a.ds, big_p.d));
    f.c_b = j_new(at_b.c, c_mul(at_b.dc, big_p.d));
    f.s_b = j_new(at_b.s, c_mul(at_b.ds, big_p.d));
    f.p = p;
    return f;
}

struct BeamPieces {
    td: Jet,
    tn: Jet,
    sigma: cx,
}

fn big_sigma(f: Family) -> Jet {
    return j_add(j_mul(f.s_a, f.c_b), j_mul(f.c_a, f.s_b));
}

// Mirrors beam::beam_pieces along S.
fn beam_pieces(s: cx, r1: real, xi: real, clamped: bool) -> BeamPieces {
    let xi2 = xi * xi;
    let one = j_const(cx(1.0, 0.0));
    let q = j_new(s * PI, cx(1.0, 0.0));
    let q2 = j_mul(q, q);
    let w2 = j_sub(one, j_scale(q2, 4.0 / xi2));
    let w = j_sqrt(w2);
    let one_w = j_add(w, one);
    let f1 = beam_family(j_scale(j_div(q2, one_w), 2.0), r1, false);
    let f2 = beam_family(j_scale(one_w, xi2 * 0.5), r1, true);
    let delta = j_scale(w, xi2);
    var out: BeamPieces;
    out.sigma = f1.p + f2.p;
    let log_scale = -out.sigma.x;
    let sig1 = big_sigma(f1);
    let sig2 = big_sigma(f2);
    let h1 = j_mul(f1.s_a, f1.s_b);
    let h2 = j_mul(f2.s_a, f2.s_b);
    let xi2_q = j_scale(q, xi2);
    if (!clamped) {
        out.td = j_mul(sig1, sig2);
        out.tn = j_mul(xi2_q, j_div(j_sub(j_mul(h1, sig2), j_mul(h2, sig1)), delta));
        return out;
    }
    let k1 = j_add(j_mul(f1.c_a, f1.c_b), j_mul(f1.big_p, h1));
    let k2 = j_add(j_mul(f2.c_a, f2.c_b), j_mul(f2.big_p, h2));
    let ea = r_exp(log_scale * r1);
    let eb = r_exp(log_scale * (1.0 - r1));
    let one_scaled = j_const(cx(ea * eb, 0.0));
    let td = j_sub(j_scale(j_mul(sig1, sig2), xi2), j_scale(j_sub(j_mul(k1, k2), one_scaled), 2.0));
    let bracket = j_add(
        j_add(
            j_sub(j_mul(k1, sig2), j_mul(k2, sig1)),
            j_scale(j_sub(j_mul(f1.s_b, f2.c_b), j_mul(f1.c_b, f2.s_b)), ea),
        ),
        j_scale(j_sub(j_mul(f2.c_a, f1.s_a), j_mul(f1.c_a, f2.s_a)), eb),
    );
    let b = j_add(j_add(j_mul(sig2, h1), j_mul(sig1, h2)), j_scale(j_div(bracket, delta), 2.0));
    let inv_w2 = j_div(one, w2);
    out.td = j_mul(td, inv_w2);
    out.tn = j_mul(j_mul(xi2_q, b), inv_w2);
    return out;
}

fn unit(angle: real) -> cx {
    let sc = r_sincos(angle);
    return cx(sc.y, sc.x);
}

// Mirrors beam::beam_pieces_guarded along S: Cauchy's integral formula on a circle around
// S_b = ±ξ/(2π) when S lies within a quarter of its radius. One call site of beam_pieces
// (the first pass of the loop returns it unless guarded): the driver inlines it once.
fn beam_pieces_guarded(s: cx, r1: real, xi: real, clamped: bool) -> BeamPieces {
    let q = s * PI;
    let wn = BEAM_CAUCHY_BELOW;
    let guarded = beam_degenerate(s, xi);
    let sign = select(real(-1.0), real(1.0), s.x >= 0.0);
    let branch = cx(sign * xi / (2.0 * PI), 0.0);
    let radius = xi * wn * wn / PI;
    var gd = cx(0.0, 0.0);
    var gn = cx(0.0, 0.0);
    var dd = cx(0.0, 0.0);
    var dn = cx(0.0, 0.0);
    for (var k = 0u; k < BEAM_CAUCHY_NODES; k++) {
        var u = cx(1.0, 0.0);
        if (k > 0u) {
            u = unit(2.0 * PI * real(k) / real(BEAM_CAUCHY_NODES));
        }
        let z = select(s, branch + u * radius, guarded);
        let p = beam_pieces(z, r1, xi, clamped);
        if (!guarded) {
            return p;
        }
        let phase = unit(-p.sigma.y);
        // |z − S| ≥ 3R/4: one real division serves the kernel and the derivative's.
        let inv_gap = c_fast_recip(z - s);
        let kernel = c_mul(u * radius, inv_gap);
        let pd = c_mul(p.td.v, phase);
        let pn = c_mul(p.tn.v, phase);
        gd += c_mul(pd, kernel);
        gn += c_mul(pn, kernel);
        dd += c_mul(c_mul(pd, kernel), inv_gap);
        dn += c_mul(c_mul(pn, kernel), inv_gap);
    }
    let inv = 1.0 / real(BEAM_CAUCHY_NODES);
    gd = gd * inv;
    gn = gn * inv;
    dd = dd * inv;
    dn = dn * inv;
    // Back to the scaled terms at S, and d/dq of t = (g' + g·σ')e^σ.
    let sigma = c_sqrt(q * (2.0 * sign * xi) + cx(xi * xi, 0.0));
    let back = unit(sigma.y);
    let slope = c_div(cx(sign * xi, 0.0), sigma);
    dd = dd * (1.0 / PI) + c_mul(gd, slope);
    dn = dn * (1.0 / PI) + c_mul(gn, slope);
    var out: BeamPieces;
    out.td = j_new(c_mul(gd, back), c_mul(dd, back));
    out.tn = j_new(c_mul(gn, back), c_mul(dn, back));
    out.sigma = sigma;
    return out;
}

// The terms and their S-derivatives from the pieces' jets along q = πS.
fn terms_of(p: BeamPieces) -> Terms {
    var t: Terms;
    t.td = p.td.v;
    t.tn = p.tn.v;
    t.dtd = p.td.d * PI;
    t.dtn = p.tn.d * PI;
    return t;
}

// Mirrors beam::beam_terms.
fn beam_terms(s: cx, r1: real, xi: real, clamped: bool) -> Terms {
    return terms_of(beam_pieces_guarded(s, r1, xi, clamped));
}

// Mirrors beam::degenerate_point's test: S within the guard's circle (|w| < BEAM_CAUCHY_BELOW).
fn beam_degenerate(s: cx, xi: real) -> bool {
    let q = s * PI;
    let w2 = cx(1.0, 0.0) - c_mul(q, q) * (4.0 / (xi * xi));
    let wn = BEAM_CAUCHY_BELOW;
    return c_norm_sqr(w2) < wn * wn * wn * wn;
}

// Mirrors beam::beam_terms_unguarded (the caller tests beam_degenerate).
fn beam_terms_unguarded(s: cx, r1: real, xi: real, clamped: bool) -> Terms {
    return terms_of(beam_pieces(s, r1, xi, clamped));
}

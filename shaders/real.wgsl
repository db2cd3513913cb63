// Transcendental functions of `real` (f32 or f64), hand-written so that every driver computes
// the same thing and f64 never touches the WGSL f64 builtins (wrong on lavapipe).
// Mirrors optimizer/model/math.rs; the polynomials poly_* and the constants come from the
// generated prelude (optimizer/sweep/gpu/prelude.rs).

// e^x (mirrors math::exp).
fn r_exp(x: real) -> real {
    if (x < EXP_UNDERFLOW) {
        return real(0.0);
    }
    let k = floor(x * LOG2E + 0.5);
    let r = (x - k * LN2_HI) - k * LN2_LO;
    return ldexp(poly_exp(r), i32(k));
}

// e^x − 1 (mirrors math::exp_m1).
fn r_expm1(x: real) -> real {
    if (abs(x) < EXPM1_SERIES_BELOW) {
        return x * poly_expm1_series(x);
    }
    return r_exp(x) - 1.0;
}

// (sin y, cos y) (mirrors math::sin_cos).
fn r_sincos(y: real) -> vec2<real> {
    let k = floor(y * TWO_OVER_PI + 0.5);
    let r = ((y - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let r2 = r * r;
    let s = r * poly_sin(r2);
    let c = poly_cos(r2);
    let q = i32(k) & 3;
    if (q == 0) {
        return vec2<real>(s, c);
    } else if (q == 1) {
        return vec2<real>(c, -s);
    } else if (q == 2) {
        return vec2<real>(-s, -c);
    }
    return vec2<real>(-c, s);
}

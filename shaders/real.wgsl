// Transcendental functions of `real` (f32 or f64), hand-written so that every driver computes
// the same thing and f64 never touches the WGSL f64 builtins (wrong on lavapipe).
// Mirrors optimizer/model/math.rs; the polynomials poly_* and the constants come from the
// generated prelude (optimizer/sweep/gpu/prelude.rs).

// Branch-free where the Rust uses `if`/`match`: lanes of one SIMD group take different
// sides, and a select costs less than running both sides under a mask.

// e^x (mirrors math::exp).
fn r_exp(x: real) -> real {
    let xc = max(x, EXP_UNDERFLOW);
    let k = floor(xc * LOG2E + 0.5);
    let r = (xc - k * LN2_HI) - k * LN2_LO;
    return select(ldexp(poly_exp(r), i32(k)), real(0.0), x < EXP_UNDERFLOW);
}

// e^x − 1 (mirrors math::exp_m1).
fn r_expm1(x: real) -> real {
    let series = x * poly_expm1_series(x);
    return select(r_exp(x) - 1.0, series, abs(x) < EXPM1_SERIES_BELOW);
}

// (sin y, cos y) (mirrors math::sin_cos).
fn r_sincos(y: real) -> vec2<real> {
    let k = floor(y * TWO_OVER_PI + 0.5);
    let r = ((y - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let r2 = r * r;
    let s = r * poly_sin(r2);
    let c = poly_cos(r2);
    // Quadrant q: (s, c), (c, −s), (−s, −c), (−c, s) for q = 0, 1, 2, 3.
    let q = i32(k);
    let swap = (q & 1) != 0;
    let a = select(s, c, swap);
    let b = select(c, s, swap);
    return vec2<real>(select(a, -a, (q & 2) != 0), select(b, -b, ((q + 1) & 2) != 0));
}

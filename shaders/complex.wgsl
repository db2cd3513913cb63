// Complex numbers as vec2<real> (x = Re, y = Im). Mirrors optimizer/model/complex.rs.

alias cx = vec2<real>;

fn c_mul(a: cx, b: cx) -> cx {
    return cx(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
}

fn c_norm_sqr(a: cx) -> real {
    return a.x * a.x + a.y * a.y;
}

// Mirrors Complex::abs.
fn c_abs(a: cx) -> real {
    return sqrt(c_norm_sqr(a));
}

fn c_conj(a: cx) -> cx {
    return cx(a.x, -a.y);
}

// Smith's algorithm (mirrors `impl Div for Complex`).
fn c_div(a: cx, b: cx) -> cx {
    if (abs(b.x) >= abs(b.y)) {
        let r = b.y / b.x;
        let inv = 1.0 / (b.x + b.y * r);
        return cx((a.x + a.y * r) * inv, (a.y - a.x * r) * inv);
    }
    let r = b.x / b.y;
    let inv = 1.0 / (b.x * r + b.y);
    return cx((a.x * r + a.y) * inv, (a.y * r - a.x) * inv);
}

// Mirrors Complex::fast_div.
fn c_fast_div(a: cx, b: cx) -> cx {
    let inv = 1.0 / c_norm_sqr(b);
    return cx((a.x * b.x + a.y * b.y) * inv, (a.y * b.x - a.x * b.y) * inv);
}

// Mirrors Complex::fast_recip.
fn c_fast_recip(a: cx) -> cx {
    let inv = 1.0 / c_norm_sqr(a);
    return cx(a.x * inv, -a.y * inv);
}

// Principal square root (mirrors Complex::sqrt).
fn c_sqrt(a: cx) -> cx {
    let r = c_abs(a);
    if (r == 0.0) {
        return cx(0.0, 0.0);
    }
    let re = sqrt((r + abs(a.x)) * 0.5);
    if (a.x >= 0.0) {
        return cx(re, a.y / (2.0 * re));
    }
    return cx(abs(a.y) / (2.0 * re), select(-re, re, a.y >= 0.0));
}

fn c_is_finite(a: cx) -> bool {
    // NaN fails every comparison; ±inf fails the bound.
    let m = max(abs(a.x), abs(a.y));
    return m <= REAL_MAX;
}

struct SinhCosh {
    sh: cx,
    ch: cx,
}

// sinh z and cosh z, both times exp(−|Re z|) (mirrors complex::scaled_sinh_cosh).
fn scaled_sinh_cosh(z: cx) -> SinhCosh {
    let x = abs(z.x);
    let one_minus_u = -r_expm1(-(2.0 * x));
    let one_plus_u = 2.0 - one_minus_u;
    let sign = select(real(-1.0), real(1.0), z.x >= 0.0);
    let sc = r_sincos(z.y);
    var out: SinhCosh;
    out.sh = cx(sign * one_minus_u * sc.y * 0.5, one_plus_u * sc.x * 0.5);
    out.ch = cx(one_plus_u * sc.y * 0.5, sign * one_minus_u * sc.x * 0.5);
    return out;
}

//! The scalar methods every stage shares, written once: a sign change by bisection, the edge
//! of a predicate by bisection (in x or in ln x), and the maximiser of a unimodal function by
//! golden sections. Nothing here knows about cables; everything above uses it.

/// A sign change of `f` in [a, b] (f(a) = `fa`), bisected until the bracket is below
/// `rel_tol`·b (at most 200 halvings); the bracket's midpoint.
pub fn sign_change(
    mut f: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    rel_tol: f64,
) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let fm = f(m);
        if fm == 0.0 {
            return m;
        }
        if (fm > 0.0) == (fa > 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
        if b - a <= rel_tol * b {
            break;
        }
    }
    0.5 * (a + b)
}

/// The bracket of the edge of `holds` between `inside` (where it holds) and `outside` (where
/// it does not) after `steps` bisections, as (inside, outside); with `log`, bisected in ln x
/// (both ends positive).
pub fn edge(
    mut holds: impl FnMut(f64) -> bool,
    inside: f64,
    outside: f64,
    steps: usize,
    log: bool,
) -> (f64, f64) {
    type Map = fn(f64) -> f64;
    let (to, from): (Map, Map) = if log {
        (f64::ln, f64::exp)
    } else {
        (|x| x, |x| x)
    };
    let (mut a, mut b) = (to(inside), to(outside));
    for _ in 0..steps {
        let m = 0.5 * (a + b);
        if holds(from(m)) {
            a = m;
        } else {
            b = m;
        }
    }
    (from(a), from(b))
}

/// The middle of a bracket, in x or (with `log`) in ln x.
pub fn middle((a, b): (f64, f64), log: bool) -> f64 {
    if log {
        (0.5 * (a.ln() + b.ln())).exp()
    } else {
        0.5 * (a + b)
    }
}

/// The maximiser of a unimodal `f` on [a, b] after `iterations` golden-section steps (one
/// evaluation each: the interior point kept is reused).
pub fn golden_section_max(
    mut f: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    iterations: usize,
) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..iterations {
        if fc > fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, SQRT_2};

    #[test]
    fn each_method_finds_a_known_answer() {
        // cos changes sign at π/2; to full precision.
        let x = sign_change(f64::cos, 1.0, 2.0, 1f64.cos(), 2.0 * f64::EPSILON);
        assert!((x - FRAC_PI_2).abs() < 4e-16, "{x}");
        // x² < 2 holds below √2: in x and in ln x, the bracket closes on it from both sides.
        for log in [false, true] {
            let (a, b) = edge(|x| x * x < 2.0, 1.0, 3.0, 60, log);
            assert!(a * a < 2.0 && b * b >= 2.0, "{a} {b}");
            assert!((middle((a, b), log) - SQRT_2).abs() < 1e-12);
        }
        // The edge may lie on either side of the start: holds above 2.5 here.
        let (a, b) = edge(|x| x > 2.5, 4.0, 1.0, 50, false);
        assert!(a > 2.5 && b <= 2.5 && a - b < 1e-12);
        // A parabola's peak.
        let x = golden_section_max(|x| -(x - 0.3) * (x - 0.3), -1.0, 2.0, 80);
        assert!((x - 0.3).abs() < 1e-8, "{x}");
    }
}

//! A minimal complex number over [`Real`], with the operations the characteristic functions
//! need. WGSL mirrors these in `shaders/complex.wgsl` under the same names.

use super::real::Real;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A complex number `re + j·im`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Complex<F> {
    /// Real part.
    pub re: F,
    /// Imaginary part.
    pub im: F,
}

impl<F: Real> Complex<F> {
    /// `re + j·im`.
    #[inline(always)]
    pub const fn new(re: F, im: F) -> Self {
        Self { re, im }
    }
    /// A real number as a complex one.
    #[inline(always)]
    pub fn real(re: F) -> Self {
        Self { re, im: F::ZERO }
    }
    /// `j·im`.
    #[inline(always)]
    pub fn imag(im: F) -> Self {
        Self { re: F::ZERO, im }
    }
    /// Zero.
    #[inline(always)]
    pub fn zero() -> Self {
        Self::real(F::ZERO)
    }
    /// One.
    #[inline(always)]
    pub fn one() -> Self {
        Self::real(F::ONE)
    }
    /// Complex conjugate.
    #[inline(always)]
    pub fn conj(self) -> Self {
        Self::new(self.re, -self.im)
    }
    /// |z|², cheap.
    #[inline(always)]
    pub fn norm_sqr(self) -> F {
        self.re * self.re + self.im * self.im
    }
    /// |z| = √(re² + im²). (Plain square root, not hypot: every S, F and β the solvers meet
    /// is far from the overflow range, and this is on the hot path.)
    #[inline(always)]
    pub fn abs(self) -> F {
        self.norm_sqr().sqrt()
    }
    /// self/o as self·ō/|o|²: one real division, no scaling (the Newton step is on the hot path;
    /// |o|² stays far inside the float range for every F' the solvers meet).
    #[inline(always)]
    pub fn fast_div(self, o: Self) -> Self {
        let inv = F::ONE / o.norm_sqr();
        Self::new(
            (self.re * o.re + self.im * o.im) * inv,
            (self.im * o.re - self.re * o.im) * inv,
        )
    }
    /// 1/z as z̄/|z|²: one division (the deflation sums are on the hot path).
    #[inline(always)]
    pub fn fast_recip(self) -> Self {
        let inv = F::ONE / self.norm_sqr();
        Self::new(self.re * inv, -self.im * inv)
    }
    /// The argument in (−π, π].
    #[inline(always)]
    pub fn arg(self) -> F {
        self.im.atan2(self.re)
    }
    /// Both parts finite.
    #[inline(always)]
    pub fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
    /// Multiplication by a real scalar.
    #[inline(always)]
    pub fn scale(self, k: F) -> Self {
        Self::new(self.re * k, self.im * k)
    }
    /// Multiplication by j.
    #[inline(always)]
    pub fn mul_j(self) -> Self {
        Self::new(-self.im, self.re)
    }
    /// 1/z by Smith's algorithm.
    #[inline(always)]
    pub fn recip(self) -> Self {
        Self::one() / self
    }
    /// e^z.
    #[inline(always)]
    pub fn exp(self) -> Self {
        let magnitude = self.re.exp();
        let (s, c) = self.im.sin_cos();
        Self::new(magnitude * c, magnitude * s)
    }
    /// Principal square root.
    pub fn sqrt(self) -> Self {
        let r = self.abs();
        if r == F::ZERO {
            return Self::zero();
        }
        let re = ((r + self.re.abs()) * F::HALF).sqrt();
        if self.re >= F::ZERO {
            Self::new(re, self.im / (F::TWO * re))
        } else {
            let im = if self.im >= F::ZERO { re } else { -re };
            Self::new(self.im.abs() / (F::TWO * re), im)
        }
    }
    /// Converts between float types.
    #[inline(always)]
    pub fn cast<G: Real>(self) -> Complex<G> {
        Complex::new(G::from_f64(self.re.to_f64()), G::from_f64(self.im.to_f64()))
    }
}

/// `sinh z` and `cosh z`, both multiplied by `exp(−|Re z|)`.
///
/// The common real factor keeps the hyperbolics bounded (|·| ≤ 1) whatever Re z is, so the
/// characteristic functions never overflow, and it cancels in every quantity the solver uses
/// (Newton steps F/F', arguments of F, and ratios of partial derivatives).
#[inline(always)]
pub fn scaled_sinh_cosh<F: Real>(z: Complex<F>) -> (Complex<F>, Complex<F>) {
    scaled_sinh_cosh_with(z, z.im.sin_cos())
}

/// [`scaled_sinh_cosh`] given (sin, cos) of Im z.
#[inline(always)]
pub fn scaled_sinh_cosh_with<F: Real>(z: Complex<F>, (s, c): (F, F)) -> (Complex<F>, Complex<F>) {
    let x = z.re.abs();
    // u = e^{-2|x|}; 1 − u computed from expm1 so that tiny |x| keeps its digits. Beyond
    // 2|x| = 40, u is below half an ulp of 1 in f64 (and f32): 1 − u rounds to 1 exactly, and
    // the call is skipped (a beam's boundary-layer family lives there).
    let two_x = F::TWO * x;
    let one_minus_u = if two_x > F::from_f64(40.0) {
        F::ONE
    } else {
        -(-two_x).exp_m1()
    };
    let one_plus_u = F::TWO - one_minus_u;
    let sign = if z.re >= F::ZERO { F::ONE } else { -F::ONE };
    let half = F::HALF;
    let sinh = Complex::new(sign * one_minus_u * c * half, one_plus_u * s * half);
    let cosh = Complex::new(one_plus_u * c * half, sign * one_minus_u * s * half);
    (sinh, cosh)
}

impl<F: Real> Add for Complex<F> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
}
impl<F: Real> Sub for Complex<F> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
}
impl<F: Real> Mul for Complex<F> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}
impl<F: Real> Div for Complex<F> {
    type Output = Self;
    /// Smith's algorithm: no overflow from squaring the divisor.
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let inv = F::ONE / (o.re + o.im * r);
            Self::new((self.re + self.im * r) * inv, (self.im - self.re * r) * inv)
        } else {
            let r = o.re / o.im;
            let inv = F::ONE / (o.re * r + o.im);
            Self::new((self.re * r + self.im) * inv, (self.im * r - self.re) * inv)
        }
    }
}
impl<F: Real> Neg for Complex<F> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::new(-self.re, -self.im)
    }
}
impl<F: Real> Mul<F> for Complex<F> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, k: F) -> Self {
        self.scale(k)
    }
}
impl<F: Real> Add<F> for Complex<F> {
    type Output = Self;
    #[inline(always)]
    fn add(self, k: F) -> Self {
        Self::new(self.re + k, self.im)
    }
}
impl<F: Real> AddAssign for Complex<F> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<F: Real> SubAssign for Complex<F> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl<F: Real> MulAssign for Complex<F> {
    #[inline(always)]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type C = Complex<f64>;

    #[test]
    fn division_inverts_multiplication() {
        let a = C::new(1.5, -2.25);
        let b = C::new(-0.3, 4.0);
        let q = (a * b) / b;
        assert!((q - a).abs() < 1e-15);
        let tiny = C::new(1e-300, 3e-300);
        assert!(((a * tiny) / tiny - a).abs() < 1e-14);
    }

    #[test]
    fn scaled_hyperbolics_match_the_definitions() {
        for &(x, y) in &[
            (0.3, 1.7),
            (-2.0, 5.1),
            (1e-9, -0.4),
            (-40.0, 2.0),
            (0.0, 3.0),
        ] {
            let z = C::new(x, y);
            let (sh, ch) = scaled_sinh_cosh(z);
            let ez = z.exp();
            let emz = (-z).exp();
            let scale = (-f64::abs(x)).exp();
            let sinh = (ez - emz).scale(0.5 * scale);
            let cosh = (ez + emz).scale(0.5 * scale);
            assert!((sh - sinh).abs() < 1e-15, "sinh at {z:?}");
            assert!((ch - cosh).abs() < 1e-15, "cosh at {z:?}");
        }
    }

    #[test]
    fn scaled_sinh_keeps_relative_accuracy_for_tiny_arguments() {
        // sinh(x)·e^{−x} = x − x² + O(x³): the relative error must stay at machine level.
        let x = 1e-12;
        let (sh, _) = scaled_sinh_cosh(C::new(x, 0.0));
        let exact = x - x * x;
        assert!(((sh.re - exact) / exact).abs() < 4.0 * f64::EPSILON);
    }

    #[test]
    fn square_root_is_principal() {
        for &(x, y) in &[
            (4.0, 0.0),
            (-4.0, 0.0),
            (0.0, 2.0),
            (-3.0, -4.0),
            (1.0, 1.0),
        ] {
            let z = C::new(x, y);
            let r = z.sqrt();
            assert!((r * r - z).abs() < 1e-14);
            assert!(r.re >= 0.0);
        }
    }
}

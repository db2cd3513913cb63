//! Counting zeros with the argument principle: the winding number of F along a closed
//! contour, sampled adaptively so that no phase jump of more than π/4 goes unresolved.

use crate::model::{Characteristic, Complex};
use std::f64::consts::PI;

/// Why a count could not be made.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum CountError {
    /// F vanished or was not finite on the contour: a root lies on it.
    #[error("the characteristic function vanishes on the contour near S = {re:.6} + {im:.6}j")]
    OnContour {
        /// Re S of the offending point.
        re: f64,
        /// Im S of the offending point.
        im: f64,
    },
    /// The phase varied too fast to resolve: a root lies (almost) on the contour.
    #[error("the phase could not be resolved near S = {re:.6} + {im:.6}j")]
    Unresolved {
        /// Re S.
        re: f64,
        /// Im S.
        im: f64,
    },
    /// The winding number was not close to an integer.
    #[error("non-integer winding number {0:.3}")]
    NotInteger(f64),
}

/// Samples per unit length of contour before adaptive refinement.
const SAMPLES_PER_UNIT: f64 = 24.0;
/// Largest phase change accepted between two neighbouring samples.
const MAX_PHASE_STEP: f64 = PI / 4.0;
/// Deepest bisection of one initial segment.
const MAX_DEPTH: u32 = 30;

fn value(system: &impl Characteristic<f64>, s: Complex<f64>) -> Result<Complex<f64>, CountError> {
    let f = system.characteristic(s).f;
    if !f.is_finite() || f == Complex::zero() {
        return Err(CountError::OnContour { re: s.re, im: s.im });
    }
    Ok(f)
}

fn refine(
    system: &impl Characteristic<f64>,
    (za, fa): (Complex<f64>, Complex<f64>),
    (zb, fb): (Complex<f64>, Complex<f64>),
    depth: u32,
) -> Result<f64, CountError> {
    let delta = (fb / fa).arg();
    if delta.abs() <= MAX_PHASE_STEP {
        return Ok(delta);
    }
    if depth >= MAX_DEPTH {
        return Err(CountError::Unresolved {
            re: za.re,
            im: za.im,
        });
    }
    let zm = (za + zb).scale(0.5);
    let fm = value(system, zm)?;
    Ok(refine(system, (za, fa), (zm, fm), depth + 1)?
        + refine(system, (zm, fm), (zb, fb), depth + 1)?)
}

/// Beyond this |Re S| the initial samples of a horizontal line grow geometrically: there F is
/// dominated by exponentials and its phase varies slowly, and any root close to the line
/// still shows as a phase jump near π that the refinement resolves.
const GRADED_FROM: f64 = 6.0;
/// Growth of the initial sample spacing beyond [`GRADED_FROM`].
const GRADING: f64 = 0.04;

/// Initial sample points of the segment a → b, as fractions of its length.
fn sample_fractions(a: Complex<f64>, b: Complex<f64>) -> Vec<f64> {
    let length = (b - a).abs();
    let uniform = |n: f64| {
        let n = (n * SAMPLES_PER_UNIT).ceil().max(2.0) as usize;
        (0..=n).map(move |k| k as f64 / n as f64)
    };
    let horizontal = a.im == b.im;
    let far = a.re.min(b.re);
    if !horizontal || far >= -GRADED_FROM {
        return uniform(length).collect();
    }
    // Points in Re S: geometric from the far end to −GRADED_FROM, uniform from there on.
    let near_end = a.re.max(b.re);
    let mut xs = vec![far];
    let mut x = far;
    let split = (-GRADED_FROM).min(near_end);
    while x < split {
        x = (x + (GRADING * x.abs()).max(1.0 / SAMPLES_PER_UNIT)).min(split);
        xs.push(x);
    }
    let rest = near_end - split;
    let n = (rest * SAMPLES_PER_UNIT).ceil() as usize;
    for k in 1..=n {
        xs.push(split + rest * k as f64 / n as f64);
    }
    let mut t: Vec<f64> = xs.iter().map(|&x| (x - a.re) / (b.re - a.re)).collect();
    if a.re > b.re {
        t.reverse();
    }
    t
}

/// The total change of arg F along the straight segment from `a` to `b`.
pub fn phase_change(
    system: &impl Characteristic<f64>,
    a: Complex<f64>,
    b: Complex<f64>,
) -> Result<f64, CountError> {
    let fractions = sample_fractions(a, b);
    let mut total = 0.0;
    let mut prev = (a, value(system, a)?);
    for &t in &fractions[1..] {
        let z = a + (b - a).scale(t);
        let next = (z, value(system, z)?);
        total += refine(system, prev, next, 0)?;
        prev = next;
    }
    Ok(total)
}

/// Rounds a total phase change over a closed contour to a zero count.
pub fn winding_count(total_phase: f64) -> Result<u32, CountError> {
    let turns = total_phase / (2.0 * PI);
    let rounded = turns.round();
    if (turns - rounded).abs() > 0.05 || rounded < 0.0 {
        return Err(CountError::NotInteger(turns));
    }
    Ok(rounded as u32)
}

/// Number of zeros (with multiplicity) inside the circle |S − center| = radius.
pub fn count_in_circle(
    system: &impl Characteristic<f64>,
    center: Complex<f64>,
    radius: f64,
) -> Result<u32, CountError> {
    let n = 64;
    let mut total = 0.0;
    let point = |k: usize| {
        let t = 2.0 * PI * k as f64 / n as f64;
        center + Complex::new(t.cos(), t.sin()).scale(radius)
    };
    let mut prev = (point(0), value(system, point(0))?);
    for k in 1..=n {
        let z = point(k);
        let next = (z, value(system, z)?);
        total += refine(system, prev, next, 0)?;
        prev = next;
    }
    winding_count(total)
}

/// A rectangle of the S-plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Left edge, Re S.
    pub re_lo: f64,
    /// Right edge, Re S.
    pub re_hi: f64,
    /// Bottom edge, Im S.
    pub im_lo: f64,
    /// Top edge, Im S.
    pub im_hi: f64,
}

impl Rect {
    /// Whether `s` is inside (edges excluded).
    pub fn contains(&self, s: Complex<f64>) -> bool {
        s.re > self.re_lo && s.re < self.re_hi && s.im > self.im_lo && s.im < self.im_hi
    }
}

/// Zero counts in a stack of horizontal bands sharing left and right edges.
///
/// `edges` are the band boundaries in Im S, increasing; band k spans edges[k]..edges[k+1].
/// Each horizontal line is integrated once and shared by the two bands it separates.
pub fn count_in_bands(
    system: &impl Characteristic<f64>,
    re_lo: f64,
    re_hi: f64,
    edges: &[f64],
) -> Vec<Result<u32, CountError>> {
    let line = |y: f64| phase_change(system, Complex::new(re_lo, y), Complex::new(re_hi, y));
    let lines: Vec<Result<f64, CountError>> = edges.iter().map(|&y| line(y)).collect();
    edges
        .windows(2)
        .enumerate()
        .map(|(k, w)| {
            let bottom = lines[k]?;
            let top = lines[k + 1]?;
            let right = phase_change(system, Complex::new(re_hi, w[0]), Complex::new(re_hi, w[1]))?;
            let left = phase_change(system, Complex::new(re_lo, w[0]), Complex::new(re_lo, w[1]))?;
            winding_count(bottom + right - top - left)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{CableModel, Closed, Device};

    #[test]
    fn bare_taut_cable_has_one_root_per_unit_band() {
        let sys = Closed::new(CableModel::Taut, Device::None, 0.3);
        let counts = count_in_bands(&sys, -2.0, 0.1, &[0.5, 1.5, 2.5, 3.5]);
        assert_eq!(counts, vec![Ok(1), Ok(1), Ok(1)]);
    }

    #[test]
    fn graded_samples_cover_the_segment_in_order() {
        for (a, b) in [(-500.0, 0.05), (0.05, -500.0), (-3.0, 0.05), (-7.0, -6.5)] {
            let t = sample_fractions(Complex::new(a, 1.0), Complex::new(b, 1.0));
            assert!(
                (t[0] - 0.0).abs() < 1e-12 && (t[t.len() - 1] - 1.0).abs() < 1e-12,
                "{a}→{b}"
            );
            assert!(t.windows(2).all(|w| w[1] > w[0]), "{a}→{b}");
        }
        assert!(sample_fractions(Complex::new(-500.0, 1.0), Complex::new(0.05, 1.0)).len() < 400);
    }

    #[test]
    fn trivial_root_multiplicity_is_counted() {
        let taut = Closed::new(CableModel::Taut, Device::None, 0.3);
        assert_eq!(count_in_circle(&taut, Complex::zero(), 0.1), Ok(1));
        let sag = Closed::new(CableModel::Sag { lambda2: 2.0 }, Device::None, 0.3);
        assert_eq!(count_in_circle(&sag, Complex::zero(), 0.1), Ok(4));
    }

    #[test]
    fn tmd_adds_one_root_to_the_tuned_band() {
        let sys = Closed::new(
            CableModel::Taut,
            Device::Tmd {
                mass_ratio: 0.05,
                freq_ratio: 1.0,
                damping_ratio: 0.1,
            },
            0.5,
        );
        let counts = count_in_bands(&sys, -3.0, 0.05, &[0.5, 1.5, 2.5]);
        assert_eq!(counts, vec![Ok(2), Ok(1)]);
    }
}

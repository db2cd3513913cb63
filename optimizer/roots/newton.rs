//! Newton's method on the characteristic function, deflated against known roots.

use crate::model::{Characteristic, Closed, Complex, Real};

/// Limits of one Newton solve.
#[derive(Clone, Copy, Debug)]
pub struct NewtonOptions<F> {
    /// Iteration cap.
    pub max_iter: u32,
    /// Converged when |ΔS| ≤ tol·max(1, |S|).
    pub tol: F,
    /// Longest step allowed, so a poor seed walks rather than jumps across the spectrum.
    pub max_step: F,
}

impl NewtonOptions<f64> {
    /// Tight defaults for the f64 reference solver.
    pub fn reference() -> Self {
        Self {
            max_iter: 60,
            tol: 1e-13,
            max_step: 0.5,
        }
    }
}

/// The result of one Newton solve.
#[derive(Clone, Copy, Debug)]
pub struct NewtonOutcome<F> {
    /// The last iterate.
    pub s: Complex<F>,
    /// Whether the step criterion was met.
    pub converged: bool,
    /// Iterations used.
    pub iterations: u32,
}

/// Roots to deflate against: F(S)/(S^m0 · Π(S − z_i)).
#[derive(Clone, Copy, Debug)]
pub struct Deflation<'a, F> {
    /// Known roots z_i (each once; include conjugates explicitly when wanted).
    pub roots: &'a [Complex<F>],
    /// Multiplicity of the trivial root S = 0.
    pub zero_multiplicity: u32,
}

impl<F: Real> Deflation<'_, F> {
    /// Nothing deflated.
    pub fn none() -> Self {
        Deflation {
            roots: &[],
            zero_multiplicity: 0,
        }
    }

    /// Σ m/(S − z) over the deflated roots: the logarithmic derivative of the deflator.
    #[inline(always)]
    fn log_derivative(&self, s: Complex<F>) -> Complex<F> {
        let mut acc = Complex::zero();
        for &z in self.roots {
            acc += (s - z).fast_recip();
        }
        if self.zero_multiplicity > 0 {
            acc += s
                .fast_recip()
                .scale(F::from_f64(self.zero_multiplicity as f64));
        }
        acc
    }
}

/// Newton on the deflated characteristic function from `seed`.
///
/// The step is −1/(F'/F − Σ 1/(S − z_i)), clipped to `max_step` in length.
pub fn newton<F: Real>(
    system: &impl Characteristic<F>,
    seed: Complex<F>,
    deflation: &Deflation<'_, F>,
    options: &NewtonOptions<F>,
) -> NewtonOutcome<F> {
    let mut s = seed;
    let max_step2 = options.max_step * options.max_step;
    let tol2 = options.tol * options.tol;
    for iteration in 1..=options.max_iter {
        let v = system.characteristic(s);
        if v.f == Complex::zero() {
            return NewtonOutcome {
                s,
                converged: true,
                iterations: iteration,
            };
        }
        let log_derivative = v.df / v.f - deflation.log_derivative(s);
        let mut step = -log_derivative.fast_recip();
        if !step.is_finite() {
            break;
        }
        let length2 = step.norm_sqr();
        if length2 > max_step2 {
            step = clip_step(step, length2, options.max_step);
        }
        s += step;
        if length2 <= tol2 * s.norm_sqr().max(F::ONE) {
            return NewtonOutcome {
                s,
                converged: true,
                iterations: iteration,
            };
        }
    }
    NewtonOutcome {
        s,
        converged: false,
        iterations: options.max_iter,
    }
}

/// Shortens a step to `max_step` (rare; kept out of line so the hot loop never pays for the
/// square root).
#[cold]
#[inline(never)]
fn clip_step<F: Real>(step: Complex<F>, length2: F, max_step: F) -> Complex<F> {
    step.scale(max_step / length2.sqrt())
}

/// Plain (undeflated) Newton on several seeds at once, iterated in lockstep so that the
/// independent iterations overlap in the CPU's pipeline. `seeds[first..count]` are replaced by
/// the last iterates; returns a bit mask of the converged ones and the total iterations. A
/// chain stops unconverged where [`Closed::characteristic_unguarded`] gives no value.
#[allow(clippy::needless_range_loop)] // mirrors the WGSL kernel's slot loop
pub fn newton_batch<F: Real, const M: usize>(
    system: &Closed<F>,
    seeds: &mut [Complex<F>; M],
    first: usize,
    count: usize,
    options: &NewtonOptions<F>,
) -> (u64, u32) {
    let max_step2 = options.max_step * options.max_step;
    let tol2 = options.tol * options.tol;
    assert!(count < 64);
    let mut active: u64 = ((1u64 << count) - 1) & !((1u64 << first) - 1);
    let mut converged: u64 = 0;
    let mut iterations = 0;
    for _ in 0..options.max_iter {
        if active == 0 {
            break;
        }
        for k in first..count {
            if active & (1 << k) == 0 {
                continue;
            }
            iterations += 1;
            let s = seeds[k];
            // A chain that reaches a beam's degenerate point stops unconverged: the guarded,
            // deflated fallback takes the slot.
            let Some(v) = system.characteristic_unguarded(s) else {
                active &= !(1 << k);
                continue;
            };
            let mut step = -v.f.fast_div(v.df);
            if !step.is_finite() {
                active &= !(1 << k);
                continue;
            }
            let length2 = step.norm_sqr();
            if length2 > max_step2 {
                step = clip_step(step, length2, options.max_step);
            }
            let next = s + step;
            seeds[k] = next;
            if length2 <= tol2 * next.norm_sqr().max(F::ONE) {
                active &= !(1 << k);
                converged |= 1 << k;
            }
        }
    }
    (converged, iterations)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{CableModel, Device};

    #[test]
    fn deflation_finds_a_second_root_from_the_same_seed() {
        let sys = Closed::new(
            CableModel::Taut,
            Device::Tmd {
                mass_ratio: 0.05,
                freq_ratio: 1.0,
                damping_ratio: 0.1,
            },
            0.5,
        );
        let opts = NewtonOptions::reference();
        let seed = Complex::new(0.0, 1.0);
        let first = newton(&sys, seed, &Deflation::none(), &opts);
        assert!(first.converged);
        let known = [first.s, first.s.conj()];
        let deflation = Deflation {
            roots: &known,
            zero_multiplicity: 1,
        };
        let second = newton(&sys, seed, &deflation, &opts);
        assert!(second.converged);
        assert!((second.s - first.s).abs() > 0.1);
        assert!(sys.characteristic(second.s).f.abs() < 1e-10);
    }

    #[test]
    fn a_plain_chain_stops_unconverged_at_a_beams_degenerate_point() {
        use crate::model::Ends;
        // ξ = 5: S_b = −ξ/(2π) ≈ −0.80, where a heavily damped TMD's real root can lie.
        let xi = 5.0;
        let sys = Closed::new(
            CableModel::Beam {
                xi,
                ends: Ends::Clamped,
            },
            Device::Tmd {
                mass_ratio: 0.05,
                freq_ratio: 1.0,
                damping_ratio: 0.1,
            },
            0.3,
        );
        let branch = Complex::real(-xi / (2.0 * std::f64::consts::PI));
        let near = branch + Complex::new(1e-4, 1e-4);
        assert!(sys.characteristic_unguarded(near).is_none());
        assert!(sys.characteristic(near).f.is_finite());
        let away = Complex::new(-0.05, 1.1);
        assert!(sys.characteristic_unguarded(away).is_some());
        let opts = NewtonOptions::reference();
        let mut seeds = [near, away];
        let (converged, iterations) = newton_batch(&sys, &mut seeds, 0, 2, &opts);
        // The chain at the degenerate point stops at once, where it was; the other converges.
        assert_eq!(converged, 0b10);
        assert_eq!(seeds[0], near);
        assert!(iterations > 1);
        let root = sys.characteristic(seeds[1]);
        assert!(root.f.abs() < 1e-9 * root.df.abs(), "{:?}", seeds[1]);
    }
}

//! The per-point solver of a sweep: the reference that `shaders/point.wgsl` mirrors function
//! by function (`solve_point`, `label_point`, `objective_value` and their helpers; the WGSL
//! says which Rust function each of its functions mirrors). Every threshold and count they
//! share is a constant here, emitted into the kernels' prelude.
//!
//! Unlike [`crate::roots::solve_modes`] it does no argument-principle verification (too
//! costly per point): it seeds Newton from the TMD root and the bare-cable roots 1..N+1 (or
//! from the previous point's roots along the fastest axis), deflates, and labels by the
//! amplitude-ratio rule. The sweep's best points are re-solved with the verified solver.

// Index loops over fixed-size root arrays mirror the WGSL kernel line by line.
#![allow(clippy::needless_range_loop)]

use crate::model::{CableModel, Closed, Complex, Device, Ends, Objective, ObjectiveKind, Real};
use crate::roots::newton::{Deflation, NewtonOptions, newton, newton_batch};

/// Most cable modes a sweep reports ([`crate::model::limits::MAX_SWEEP_MODES`]).
pub const MAX_MODES: usize = crate::model::limits::MAX_SWEEP_MODES;
/// Most roots a point solve finds: the damper root, N + 1 cable roots, and up to
/// [`MAX_EXTRA`] heavily damped roots a heavy TMD adds (see [`complete_heavy_tmd`]).
pub const MAX_ROOTS: usize = MAX_MODES + 2 + MAX_EXTRA;
/// Extra slots for heavily damped roots.
pub const MAX_EXTRA: usize = 3;
/// A TMD with η at least this may have over-damped real roots: the negative real axis is
/// scanned for them.
pub const HEAVY_DAMPING: f64 = 0.7;
/// The far-field estimate counts as a separate candidate only this far from the TMD's own
/// root: nearer, the seeds find the damper root anyway (docs/tuning-notes.md).
pub const FAR_FIELD_APART: f64 = 0.15;
/// A far-field root right of this (Re S) is no separate heavy-TMD seed: the damper seed
/// finds it.
pub const FAR_FIELD_LEFT_OF: f64 = -0.2;
/// Newton iterations for each heavy-TMD candidate (a search, not a polish).
pub const CANDIDATE_MAX_ITER: u32 = 10;

/// Status of a converged point.
pub const STATUS_OK: u32 = 0;
/// Status base: `STATUS_FAILED + k` means seed k failed (k = 0 the damper seed, k = n the
/// seed of bare-cable mode n); `STATUS_FAILED + MAX_ROOTS` means too few cable roots.
pub const STATUS_FAILED: u32 = 1;
/// Status of a point with fewer distinct cable roots than requested modes.
pub const STATUS_MISSING: u32 = STATUS_FAILED + MAX_ROOTS as u32;

/// A root closer than this to the real axis (relative to |S|) is over-damped.
pub const REAL_AXIS_TOL: f64 = 1e-5;
/// A TMD with η at most this forms a lightly damped pair with the cable mode nearest its
/// tuning, which [`pair_seeds`] seeds from the local two-degree-of-freedom model.
pub const LIGHT_DAMPING: f64 = 0.3;
/// A converged iterate with |S|² at most this is the trivial root S = 0, not a mode …
pub const MIN_ROOT_NORM2: f64 = 1e-6;
/// … or, below a heavy TMD's slow real root −ν/(η + √(η² − 1)) ≈ −ν/2η, at most this fraction
/// of it: at η ≥ 500 the damper's own mode lies within 10⁻³ of the origin and was taken for
/// the trivial root, so that every point failed ([`min_root_norm2`]).
pub const MIN_ROOT_FRACTION: f64 = 0.1;
/// Two roots within this many Newton tolerances (relative to |S| above 1) are one.
pub const DUPLICATE_TOLS: f64 = 100.0;
/// A real warm-start seed is moved off the axis by this fraction of max(|S|,
/// [`REAL_SEED_MIN_MODULUS`]) (Newton from a real seed stays real).
pub const REAL_SEED_NUDGE: f64 = 0.05;
/// See [`REAL_SEED_NUDGE`].
pub const REAL_SEED_MIN_MODULUS: f64 = 0.1;
/// A cable slot whose seed and deflated retry both fail (its seed sits on a root another
/// slot took: a mid-span TMD tuned next to an even mode) retries, deflated, from this
/// fraction of the mean mode spacing Im S/k below its seed, then above.
pub const RETRY_OFFSET: f64 = 0.5;
/// A taut-cable mode with |sin(kπr1)| below this has a node at the device: a light TMD is
/// not seeded as a pair with it.
pub const PAIR_NODE: f64 = 0.1;
/// Newton steps on the cubic of [`pair_seeds`] to its third root.
pub const PAIR_NEWTON_ITER: u32 = 10;
/// A heavy-TMD candidate seed this close (|ΔS|²) to a known root is skipped.
pub const CANDIDATE_KNOWN_DIST2: f64 = 0.01;
/// Samples of the real-axis scan for over-damped roots ([`scan_real_axis`]).
pub const SCAN_SAMPLES: u32 = 16;
/// The scan runs from x = max(SCAN_LO·ν, SCAN_LO_MIN) …
pub const SCAN_LO: f64 = 0.02;
/// See [`SCAN_LO`].
pub const SCAN_LO_MIN: f64 = 1e-3;
/// … to x = SCAN_HI·ν(1 + η) on the negative real axis.
pub const SCAN_HI: f64 = 4.0;
/// Safeguarded Newton steps per bracket of the scan.
pub const SCAN_MAX_ITER: u32 = 40;
/// A scanned root within √this Newton tolerances of a known one is that one.
pub const SCAN_DUPLICATE_TOLS2: f64 = 1e4;
/// "No slot" (no damper mode labelled).
pub const NO_SLOT: u32 = u32::MAX;
/// Multiplicity of S = 0 as a root of (T).
pub const ZERO_MULT_TAUT: u32 = 1;
/// Multiplicity of S = 0 as a root of the scaled (S).
pub const ZERO_MULT_SAG: u32 = 4;
/// Multiplicity of S = 0 as a root of the beam's F (none: it is written with sinh(p)/p).
pub const ZERO_MULT_BEAM: u32 = 0;

/// Newton settings of the point solver for a float type.
pub fn point_options<F: Real>() -> NewtonOptions<F> {
    // Newton converges quadratically: stopping once a step is below 1e-6 leaves an error
    // near 1e-12 (f64); in f32 the evaluation noise (~1e-6 relative) sets the floor, and a
    // last step below 2e-5 already leaves less than that.
    let tol = if F::EPSILON.to_f64() < 1e-10 {
        1e-6
    } else {
        2e-5
    };
    NewtonOptions {
        max_iter: 40,
        tol: F::from_f64(tol),
        max_step: F::HALF,
    }
}

/// Roots of one point, in seed order (index 0: the damper seed, n: bare mode n).
#[derive(Clone, Copy, Debug)]
pub struct PointRoots<F> {
    /// The roots (folded to Im S ≥ 0); NaN where a seed failed.
    pub roots: [Complex<F>; MAX_ROOTS],
    /// Slots in use: N + 2 (slot 0 unused without a TMD), plus any extra heavily damped roots.
    pub count: usize,
    /// `STATUS_OK` or `STATUS_FAILED + k` for the first failed seed k.
    pub status: u32,
    /// Newton iterations spent.
    pub iterations: u32,
}

/// Multiplicity of S = 0 as a root of (T), the scaled (S) or the beam's F, for TMD and dashpot
/// devices.
pub fn zero_multiplicity<F: Real>(system: &Closed<F>) -> u32 {
    if system.intrinsic != F::ZERO {
        return system.zero_multiplicity();
    }
    match system.model {
        crate::model::CableModel::Taut => ZERO_MULT_TAUT,
        crate::model::CableModel::Sag { .. } => ZERO_MULT_SAG,
        crate::model::CableModel::Beam { .. } => ZERO_MULT_BEAM,
    }
}

/// The TMD's own root as a seed: ν(−η + j√(1 − η²)), or the slower real root when η ≥ 1
/// (`Device::upper_own_root`); j for a device without a degree of freedom.
pub fn damper_seed<F: Real>(device: &Device<F>) -> Complex<F> {
    device
        .upper_own_root()
        .unwrap_or(Complex::new(F::ZERO, F::ONE))
}

/// Cold seeds for the root pair a TMD forms with the bare-cable mode `n` nearest its tuning:
/// near S = jω_n the cable terms are t_D ≈ t_D'(jω_n)(S − jω_n) and t_N ≈ t_N(jω_n), so
/// F ≈ D(S)(S − jω_n) + κ·N(S) with κ = t_N/t_D', a cubic whose two upper roots are the pair.
/// Returns the pair (lower Im first), or `None` when the local model degenerates.
pub fn pair_seeds<F: Real>(system: &Closed<F>, omega: F) -> Option<(Complex<F>, Complex<F>)> {
    let Device::Tmd {
        mass_ratio,
        freq_ratio,
        damping_ratio,
    } = system.device
    else {
        return None;
    };
    let mut jw = Complex::imag(omega);
    let t = system.terms(jw);
    let kappa = t.tn / t.dtd;
    if system.dashpot.is_some() {
        // The dashpot has moved the cable's root off jω_n: linearise about where it went,
        // t_D ≈ t_D(jω_n) + t_D'·(S − jω_n), i.e. centre the local model on jω_n − t_D/t_D'.
        jw -= t.td / t.dtd;
    }
    let a1 = F::TWO * damping_ratio * freq_ratio;
    let a0 = freq_ratio * freq_ratio;
    let mu_pi = mass_ratio * F::PI;
    let k2 = kappa * (mu_pi * a1);
    let k1 = kappa * (mu_pi * a0);
    // Monic cubic S³ + c2 S² + c1 S + c0.
    let c2 = k2 + a1 - jw;
    let c1 = k1 + a0 - jw * a1;
    let c0 = -(jw * a0);
    // The cubic's third root sits near the TMD's lower-half-plane root, far from the pair:
    // Newton converges there reliably, and dividing it out leaves the pair as a quadratic.
    let mut a = system.device.lower_own_root()?;
    for _ in 0..PAIR_NEWTON_ITER {
        let p = ((a + c2) * a + c1) * a + c0;
        let dp = (a * F::from_f64(3.0) + c2 * F::TWO) * a + c1;
        a += -(p / dp);
    }
    let b1 = c2 + a;
    let b0 = c1 + a * b1;
    let root = (b1 * b1 - b0 * F::from_f64(4.0)).sqrt();
    let x = (-b1 + root) * F::HALF;
    let y = (-b1 - root) * F::HALF;
    let (upper, lower) = if x.im >= y.im { (x, y) } else { (y, x) };
    if !(upper.is_finite() && lower.is_finite()) {
        return None;
    }
    Some((lower, upper))
}

/// The far-field estimate of a heavily damped TMD root: the upper root of N − 2D
/// ([`Device::far_field_roots`]) when it lies left of Re S = [`FAR_FIELD_LEFT_OF`]. With a
/// heavy TMD (large μ and η) the damper root moves there, away from the TMD's own root, and
/// Newton from the own root slides to a cable root instead.
pub fn far_field_seed<F: Real>(device: &Device<F>) -> Option<Complex<F>> {
    if !device.has_damper_mode() {
        return None;
    }
    let (upper, _) = device.far_field_roots()?;
    (upper.is_finite() && upper.re < F::from_f64(FAR_FIELD_LEFT_OF)).then_some(upper)
}

/// Whether the TMD root lies close enough to the imaginary axis for the local pair model of
/// [`pair_seeds`] (the cable terms linearised about jω_n) to hold: η ≤ [`LIGHT_DAMPING`].
pub fn damper_is_light<F: Real>(device: &Device<F>) -> bool {
    matches!(*device, Device::Tmd { damping_ratio, .. } if damping_ratio <= F::from_f64(LIGHT_DAMPING))
}

/// The |S|² at and below which a converged iterate is the trivial root S = 0 for `device`:
/// [`MIN_ROOT_NORM2`], or ([`MIN_ROOT_FRACTION`] × a heavy TMD's slow real root)² where that
/// is smaller.
pub fn min_root_norm2<F: Real>(device: &Device<F>) -> F {
    let floor = F::from_f64(MIN_ROOT_NORM2);
    match *device {
        Device::Tmd {
            freq_ratio,
            damping_ratio,
            ..
        } if damping_ratio >= F::ONE => {
            let eta = damping_ratio;
            let slow = freq_ratio / (eta + (eta * eta - F::ONE).sqrt());
            let near = F::from_f64(MIN_ROOT_FRACTION) * slow;
            floor.min(near * near)
        }
        _ => floor,
    }
}

/// A converged iterate that can be a mode: finite and away from the trivial root S = 0
/// (|S|² above `floor`, [`min_root_norm2`]).
pub fn plausible_root<F: Real>(s: Complex<F>, floor: F) -> bool {
    s.is_finite() && s.norm_sqr() > floor
}

/// Whether `known` and `s` are one root: within [`DUPLICATE_TOLS`] Newton tolerances `tol`
/// of each other (relative to |s| where |s| > 1).
pub fn same_root<F: Real>(known: Complex<F>, s: Complex<F>, tol: F) -> bool {
    let t = tol * F::from_f64(DUPLICATE_TOLS);
    (known - s).norm_sqr() <= t * t * s.norm_sqr().max(F::ONE)
}

/// Whether [`complete_heavy_tmd`] has work at a point: a far-field seed apart from the own
/// root ([`FAR_FIELD_APART`]), or η ≥ [`HEAVY_DAMPING`].
pub fn needs_heavy<F: Real>(device: &Device<F>) -> bool {
    let Device::Tmd { damping_ratio, .. } = *device else {
        return false;
    };
    far_field_candidate(device).is_some() || damping_ratio >= F::from_f64(HEAVY_DAMPING)
}

/// The far-field seed when it lies apart from the own root (a separate candidate).
fn far_field_candidate<F: Real>(device: &Device<F>) -> Option<Complex<F>> {
    let own = damper_seed(device);
    let apart = F::from_f64(FAR_FIELD_APART * FAR_FIELD_APART);
    far_field_seed(device).filter(|&f| (f - own).norm_sqr() > apart)
}

/// First-order cold seeds of the taut cable's modes 1..=seeds.len(): at S = jn the terms of
/// (T) are t_D' = π(−1)ⁿ and t_N = (−1)ⁿ sin²(nπr1), so S_n ≈ jn − X(jn)·sin²(nπr1)/π. One
/// sin/cos pair serves every n (Chebyshev recurrence for sin(nπr1)). A second dashpot ξ at
/// a = min(r_v, 1 − r_v) moves mode n by Krenk's small-a asymptote, j·n·a·κ/(κ − j) with
/// κ = 2π²·n·a·ξ (ζ/a = κ/(1 + κ²), docs/model.md §8): first order in ξ it is the same −n·a·κ as
/// the device's formula, and for a stiff dashpot it goes to the pinned span's jn(1 + a),
/// where first order would run off.
pub fn taut_first_order_seeds<F: Real>(system: &Closed<F>, seeds: &mut [Complex<F>]) {
    let (s1, c1) = (F::PI * system.position).sin_cos();
    let (mut prev, mut cur) = (F::ZERO, s1);
    let (coef, near) = system.dashpot.map_or((F::ZERO, F::ZERO), |d| {
        (d.coef, d.position.min(F::ONE - d.position))
    });
    for (i, seed) in seeds.iter_mut().enumerate() {
        let n = F::from_usize(i + 1);
        let jn = Complex::imag(n);
        let z = system.device.impedance(jn);
        let x = z.n.fast_div(z.d);
        let mut correction = x * (cur * cur / F::PI);
        if system.dashpot.is_some() {
            let kappa = F::TWO * F::PI * F::PI * n * near * coef;
            let shift = Complex::imag(n * near * kappa).fast_div(Complex::new(kappa, -F::ONE));
            correction -= shift;
        }
        if correction.is_finite() {
            *seed = jn - correction;
        }
        let next = F::TWO * c1 * cur - prev;
        prev = cur;
        cur = next;
    }
}

/// First-order cold seeds of a tensioned beam's modes 1..=seeds.len() from its bare
/// frequencies ω_n (`bare`): S_n ≈ jω_n − X(jω_n)·φ_n(r1)²/(2πM_n), the string's formula with
/// the beam's mode shape φ_n and modal mass M_n = ∫φ_n². Hinged ends keep the string's shapes,
/// sin(nπx) (M = ½: exact to first order). Clamped ends, to first order in 1/ξ, shift the
/// string inward by δ = 1/ξ at each end and add the boundary layer:
/// φ_n ≈ sin(k(x − δ)) + kδ·e^{−ξx} near x = 0 (k = nπ/(1 − 2δ), M ≈ (1 − 2δ)/2), and its
/// mirror image near x = 1. Seeds only: a poor one costs iterations, not accuracy.
pub fn beam_first_order_seeds<F: Real>(system: &Closed<F>, bare: &[F], seeds: &mut [Complex<F>]) {
    let Some((xi, ends)) = system.model.bending() else {
        return;
    };
    // The nearer end: the shapes are symmetric or antisymmetric, and only φ² enters.
    let a = system.position.min(F::ONE - system.position);
    let (theta, layer, two_m) = match ends {
        Ends::Hinged => (F::PI * a, F::ZERO, F::ONE),
        Ends::Clamped => {
            let delta = F::ONE / xi;
            let span = F::ONE - F::TWO * delta;
            (
                F::PI * (a - delta) / span,
                (-(xi * a)).exp() * F::PI / (xi * span),
                span,
            )
        }
    };
    let (s1, c1) = theta.sin_cos();
    let (mut prev, mut cur) = (F::ZERO, s1);
    for (i, seed) in seeds.iter_mut().enumerate() {
        let jw = Complex::imag(bare[i]);
        let z = system.device.impedance(jw);
        let x = z.n.fast_div(z.d);
        let phi = cur + layer * F::from_usize(i + 1);
        let correction = x * (phi * phi / (F::PI * two_m));
        if correction.is_finite() {
            *seed = jw - correction;
        }
        let next = F::TWO * c1 * cur - prev;
        prev = cur;
        cur = next;
    }
}

/// The previous points' roots along the fastest axis, in seed order.
#[derive(Clone, Copy, Debug)]
pub struct Warm<'a, F> {
    /// The immediately preceding point.
    pub prev: &'a [Complex<F>; MAX_ROOTS],
    /// The one before it, for a linear predictor (`None` at the second point of a run).
    pub prev2: Option<&'a [Complex<F>; MAX_ROOTS]>,
}

/// Finds the damper root and the lowest N + 1 cable roots of one point.
///
/// `bare` holds at least N + 1 bare-cable frequencies (Im S) for this λ²; `warm` the previous
/// points' roots when the point follows its neighbours on the fastest axis. A warm solve that
/// fails is repeated from the cold seeds.
pub fn solve_point<F: Real>(
    system: &Closed<F>,
    bare: &[F],
    modes: usize,
    warm: Option<Warm<'_, F>>,
    options: &NewtonOptions<F>,
) -> PointRoots<F> {
    let out = solve_point_from(system, bare, modes, warm, options);
    if warm.is_some() && out.status != STATUS_OK {
        // The neighbours' roots led astray (a root moved far in one step): start cold.
        let mut cold = solve_point_from(system, bare, modes, None, options);
        cold.iterations += out.iterations;
        return cold;
    }
    out
}

/// The seed of slot k: the linear prediction from the two previous points, the previous root,
/// or the cold seed (TMD root for k = 0, bare mode k otherwise).
#[inline(always)]
fn seed_of<F: Real>(
    system: &Closed<F>,
    bare: &[F],
    k: usize,
    warm: Option<Warm<'_, F>>,
) -> Complex<F> {
    let real_tol = F::from_f64(REAL_AXIS_TOL);
    let off_axis = |p: Complex<F>| p.im.abs() > real_tol * p.abs();
    match warm {
        Some(w) if w.prev[k].is_finite() => {
            let p = w.prev[k];
            if !off_axis(p) {
                // A real seed would keep Newton on the real axis; nudge it off.
                let nudge = F::from_f64(REAL_SEED_NUDGE);
                return Complex::new(
                    p.re,
                    nudge * p.abs().max(F::from_f64(REAL_SEED_MIN_MODULUS)),
                );
            }
            match w.prev2 {
                Some(p2) if p2[k].is_finite() && off_axis(p2[k]) => p.scale(F::TWO) - p2[k],
                _ => p,
            }
        }
        _ if k == 0 => damper_seed(&system.device),
        _ => Complex::imag(bare[k - 1]),
    }
}

fn solve_point_from<F: Real>(
    system: &Closed<F>,
    bare: &[F],
    modes: usize,
    warm: Option<Warm<'_, F>>,
    options: &NewtonOptions<F>,
) -> PointRoots<F> {
    let has_damper = system.device.has_damper_mode();
    let count = modes + 2;
    let nan = Complex::new(F::from_f64(f64::NAN), F::from_f64(f64::NAN));
    let mut out = PointRoots {
        roots: [nan; MAX_ROOTS],
        count,
        status: STATUS_OK,
        iterations: 0,
    };
    let zero = zero_multiplicity(system);
    let first = if has_damper { 0 } else { 1 };

    // Plain Newton from every seed at once: from good seeds each reaches its own root without
    // paying for deflation. Only a duplicate, S = 0, or no convergence needs deflation.
    let mut iterates = [Complex::<F>::zero(); MAX_ROOTS];
    for (k, slot) in iterates.iter_mut().enumerate().take(count).skip(first) {
        *slot = seed_of(system, bare, k, warm);
    }
    // Deflated retries start from these simple seeds (the previous roots, or the TMD root and
    // the bare-cable roots), not from the pair model below.
    let seeds = iterates;
    if warm.is_none() && system.model == CableModel::Taut {
        taut_first_order_seeds(system, &mut iterates[1..count]);
    }
    if warm.is_none() && system.model.bending().is_some() {
        beam_first_order_seeds(system, bare, &mut iterates[1..count]);
    }
    if warm.is_none() && has_damper && damper_is_light(&system.device) {
        // The damper and the cable mode nearest its tuning form a pair: seed both from the
        // local two-degree-of-freedom model.
        // On a taut cable, not a mode with a node at the device: it does not move, and its
        // slot keeps its own seed.
        let target = iterates[0].im;
        let taut = system.model == CableModel::Taut;
        let moves = |k: usize| {
            !taut
                || (F::from_f64(k as f64 * std::f64::consts::PI) * system.position)
                    .sin_cos()
                    .0
                    .abs()
                    >= F::from_f64(PAIR_NODE)
        };
        let mut nearest = 1;
        for k in 2..count {
            if moves(k)
                && (!moves(nearest)
                    || (bare[k - 1] - target).abs() < (bare[nearest - 1] - target).abs())
            {
                nearest = k;
            }
        }
        if let Some((damper, cable)) = pair_seeds(system, bare[nearest - 1]) {
            iterates[0] = damper;
            iterates[nearest] = cable;
        }
    }
    let (converged, iterations) = newton_batch(system, &mut iterates, first, count, options);
    out.iterations += iterations;

    let floor = min_root_norm2(&system.device);
    let accept = |s: Complex<F>, found: &[Complex<F>]| {
        plausible_root(s, floor) && !found.iter().any(|&z| same_root(z, s, options.tol))
    };
    let fold = |s: Complex<F>| if s.im < F::ZERO { s.conj() } else { s };
    let mut found = [Complex::<F>::zero(); MAX_ROOTS];
    let mut n_found = 0;
    for k in first..count {
        let mut s = fold(iterates[k]);
        let mut ok = converged & (1 << k) != 0 && accept(s, &found[..n_found]);
        if !ok {
            let deflation = Deflation {
                roots: &found[..n_found],
                zero_multiplicity: zero,
            };
            let r = newton(system, seeds[k], &deflation, options);
            out.iterations += r.iterations;
            s = fold(r.s);
            ok = r.converged && accept(s, &found[..n_found]);
            if !ok && k >= 1 {
                let spacing = F::from_f64(RETRY_OFFSET) * seeds[k].im / F::from_f64(k as f64);
                for offset in [-spacing, spacing] {
                    let seed = Complex::new(seeds[k].re, seeds[k].im + offset);
                    let r = newton(system, seed, &deflation, options);
                    out.iterations += r.iterations;
                    s = fold(r.s);
                    ok = r.converged && accept(s, &found[..n_found]);
                    if ok {
                        break;
                    }
                }
            }
        }
        if ok {
            out.roots[k] = s;
            found[n_found] = s;
            n_found += 1;
        } else if out.status == STATUS_OK {
            out.status = STATUS_FAILED + k as u32;
        }
    }
    if has_damper {
        complete_heavy_tmd(system, &mut found, &mut n_found, &mut out, options, &accept);
        // A failed seed is made good where the heavy completion found a root in its place
        // (as many roots as seeds: a heavy TMD's damper seed can fail where deflated Newton
        // from the far-field estimate finds its root); the labelling then decides, and flags
        // STATUS_MISSING where a mode still lacks.
        if out.status != STATUS_OK && n_found >= count - first {
            out.status = STATUS_OK;
        }
    }
    out
}

/// Whether a converged iterate is a new, valid root given those already found.
type AcceptRoot<'a, F> = dyn Fn(Complex<F>, &[Complex<F>]) -> bool + 'a;

/// Looks for the heavily damped roots a heavy TMD (far-field estimate left of Re S = −0.2 and
/// [`FAR_FIELD_APART`] from the own root, or η ≥ [`HEAVY_DAMPING`]) can hide from the seeds: deflated Newton from the TMD's own root,
/// the far-field estimate and their midpoint, and a scan of the negative real axis for the
/// over-damped pair. A new root is kept in an extra slot when it lies inside the band the
/// other roots span (it takes its place among the cable modes), is real (over-damped), or has
/// the largest |β| of all (it is the damper mode the others lack).
fn complete_heavy_tmd<F: Real>(
    system: &Closed<F>,
    found: &mut [Complex<F>; MAX_ROOTS],
    n_found: &mut usize,
    out: &mut PointRoots<F>,
    options: &NewtonOptions<F>,
    accept: &AcceptRoot<'_, F>,
) {
    let Device::Tmd {
        freq_ratio,
        damping_ratio,
        ..
    } = system.device
    else {
        return;
    };
    if !needs_heavy(&system.device) {
        return;
    }
    let own = damper_seed(&system.device);
    let far = far_field_candidate(&system.device);
    let heavy = damping_ratio >= F::from_f64(HEAVY_DAMPING);
    let beta = |z: Complex<F>| {
        system
            .device
            .amplitude_ratio(z)
            .map_or(F::ZERO, |b| b.abs())
    };
    let top = found[..*n_found].iter().map(|z| z.im).fold(F::ZERO, F::max);
    let mut candidates = [own, own, own];
    let mut n_candidates = 1;
    if let Some(f) = far {
        candidates[1] = f;
        candidates[2] = (f + own) * F::HALF;
        n_candidates = 3;
    }
    let keep = |s: Complex<F>, found: &[Complex<F>]| {
        let best = found.iter().map(|&z| beta(z)).fold(F::ZERO, F::max);
        s.im < top || s.im == F::ZERO || beta(s) > best
    };
    for &seed in &candidates[..n_candidates] {
        if out.count >= MAX_ROOTS
            || found[..*n_found]
                .iter()
                .any(|&z| (z - seed).norm_sqr() < F::from_f64(CANDIDATE_KNOWN_DIST2))
        {
            continue;
        }
        let deflation = Deflation {
            roots: &found[..*n_found],
            zero_multiplicity: zero_multiplicity(system),
        };
        let search = NewtonOptions {
            max_iter: CANDIDATE_MAX_ITER,
            ..*options
        };
        let r = newton(system, seed, &deflation, &search);
        out.iterations += r.iterations;
        let s = if r.s.im < F::ZERO { r.s.conj() } else { r.s };
        let s = if s.im.abs() <= F::from_f64(REAL_AXIS_TOL) * s.abs() {
            Complex::real(s.re)
        } else {
            s
        };
        if r.converged && accept(s, &found[..*n_found]) && keep(s, &found[..*n_found]) {
            out.roots[out.count] = s;
            out.count += 1;
            found[*n_found] = s;
            *n_found += 1;
        }
    }
    if heavy {
        scan_real_axis(
            system,
            freq_ratio,
            damping_ratio,
            found,
            n_found,
            out,
            options,
        );
    }
}

/// Sign changes of F on the negative real axis around the TMD's real roots
/// ν(η ± √(η² − 1)): 16 samples from x = 0.02ν to 4ν(1 + η), spaced quadratically (denser
/// near the slow root), each sign change refined by bisection-safeguarded Newton and added as
/// an over-damped root.
fn scan_real_axis<F: Real>(
    system: &Closed<F>,
    nu: F,
    eta: F,
    found: &mut [Complex<F>; MAX_ROOTS],
    n_found: &mut usize,
    out: &mut PointRoots<F>,
    options: &NewtonOptions<F>,
) {
    const SAMPLES: usize = SCAN_SAMPLES as usize;
    let f = |x: F| system.characteristic(Complex::real(-x));
    let lo = (nu * F::from_f64(SCAN_LO)).max(F::from_f64(SCAN_LO_MIN));
    let hi = nu * F::from_f64(SCAN_HI) * (F::ONE + eta);
    let abscissa = |i: usize| {
        let u = F::from_usize(i) / F::from_usize(SAMPLES - 1);
        lo + (hi - lo) * u * u
    };
    // The signs first, then the brackets where the sign changes, in order (the GPU kernel's
    // shape: there a loop body runs at least once even where no lane needs it).
    let mut positive = 0u32;
    for i in 0..SAMPLES {
        if f(abscissa(i)).f.re > F::ZERO {
            positive |= 1 << i;
        }
    }
    // Bit i − 1: the sign changes between samples i − 1 and i.
    let mut changes = (positive ^ (positive >> 1)) & ((1 << (SAMPLES - 1)) - 1);
    while changes != 0 {
        let i = changes.trailing_zeros() as usize + 1;
        changes &= changes - 1;
        if out.count < MAX_ROOTS {
            // Safeguarded Newton in the bracket [x(i − 1), x(i)] (F is real on the real axis).
            let (mut a, mut b) = (abscissa(i - 1), abscissa(i));
            let mut a_positive = positive >> (i - 1) & 1 == 1;
            let mut t = (a + b) * F::HALF;
            for _ in 0..SCAN_MAX_ITER {
                let v = f(t);
                out.iterations += 1;
                let ft = v.f.re;
                if (ft > F::ZERO) == a_positive {
                    a = t;
                    a_positive = ft > F::ZERO;
                } else {
                    b = t;
                }
                // d/dx F(−x) = −F'(−x).
                let newton = t + ft / v.df.re;
                let next = if newton > a && newton < b {
                    newton
                } else {
                    (a + b) * F::HALF
                };
                let done = (next - t).abs() <= options.tol * t.max(F::ONE);
                t = next;
                if done {
                    break;
                }
            }
            let s = Complex::real(-t);
            let tol2 = options.tol * options.tol * F::from_f64(SCAN_DUPLICATE_TOLS2);
            if !found[..*n_found]
                .iter()
                .any(|&z| (z - s).norm_sqr() <= tol2 * s.norm_sqr().max(F::ONE))
            {
                out.roots[out.count] = s;
                out.count += 1;
                found[*n_found] = s;
                *n_found += 1;
            }
        }
    }
}

/// ζ and |S| of the damper mode (index 0) and of cable modes 1..N, with a status.
#[derive(Clone, Copy, Debug)]
pub struct PointModes<F> {
    /// ζ; index 0 the damper mode (NaN for a device without one), n cable mode n.
    pub zeta: [F; MAX_MODES + 1],
    /// |S| = ω/ω0, same indexing.
    pub freq: [F; MAX_MODES + 1],
    /// `STATUS_OK`, a failed seed, or `STATUS_MISSING`.
    pub status: u32,
}

/// Labels the roots of one point by the amplitude-ratio rule (docs/model.md §5).
pub fn label_point<F: Real>(
    system: &Closed<F>,
    roots: &PointRoots<F>,
    modes: usize,
) -> PointModes<F> {
    let nan = F::from_f64(f64::NAN);
    let mut out = PointModes {
        zeta: [nan; MAX_MODES + 1],
        freq: [nan; MAX_MODES + 1],
        status: roots.status,
    };
    let real_tol2 = F::from_f64(REAL_AXIS_TOL * REAL_AXIS_TOL);
    // Per slot, once: found, and real (over-damped)? Compared squared: no square roots.
    let mut found = 0u32;
    let mut real = 0u32;
    for k in 0..roots.count {
        let s = roots.roots[k];
        if s.is_finite() {
            found |= 1 << k;
            if s.im * s.im <= real_tol2 * s.norm_sqr() {
                real |= 1 << k;
            }
        }
    }
    let has_damper = system.device.has_damper_mode();

    // The damper mode: an over-damped (real) root if any, else the largest |β|. Beside a
    // second dashpot a real root may be the dashpot's: the largest |β| of all roots, real ones
    // included (docs/model.md §9's rule, as `roots::label_beside_dashpot`).
    let mut damper = NO_SLOT as usize;
    if has_damper {
        if found & real != 0 && system.dashpot.is_none() {
            damper = (found & real).trailing_zeros() as usize;
        } else {
            let mut best = -F::ONE;
            for k in 0..roots.count {
                if found & (1 << k) == 0 {
                    continue;
                }
                if let Some(beta) = system.device.amplitude_ratio(roots.roots[k]) {
                    let b2 = beta.norm_sqr();
                    if b2 > best {
                        best = b2;
                        damper = k;
                    }
                }
            }
        }
        if damper != NO_SLOT as usize {
            let s = roots.roots[damper];
            out.freq[0] = s.abs();
            out.zeta[0] = if real & (1 << damper) != 0 {
                F::ONE
            } else {
                -s.re / out.freq[0]
            };
        }
    }

    // Cable modes: the remaining complex roots by increasing Im S (ties by slot). Each root's
    // rank among them says which mode it is: no data-dependent indexing, which SIMD lanes
    // (the WGSL twin) pay dearly for.
    let damper_bit = if damper == NO_SLOT as usize {
        0
    } else {
        1u32 << damper
    };
    let eligible = found & !real & !damper_bit;
    for k in 0..roots.count {
        if eligible & (1 << k) == 0 {
            continue;
        }
        let s = roots.roots[k];
        let mut rank = 0;
        for j in 0..roots.count {
            let t = roots.roots[j];
            if j != k && eligible & (1 << j) != 0 && (t.im < s.im || (t.im == s.im && j < k)) {
                rank += 1;
            }
        }
        if rank < modes {
            out.freq[rank + 1] = s.abs();
            out.zeta[rank + 1] = -s.re / out.freq[rank + 1];
        }
    }
    if (eligible.count_ones() as usize) < modes && out.status == STATUS_OK {
        out.status = STATUS_MISSING;
    }
    out
}

/// The per-mode weights the kernels combine (index = mode number, 0 the damper mode; 0 marks
/// an unlisted mode): w_m for max-min and weighted objectives. With
/// [`Objective::is_min`] they give [`objective_value`], the kernels' form of
/// [`Objective::term`].
pub fn kernel_weights(objective: &Objective) -> [f64; MAX_MODES + 1] {
    assert!(
        objective.kind != ObjectiveKind::MinMass,
        "sweep kernels rank by damping; the run pipeline ranks min-mass margins itself"
    );
    let mut w = [0.0; MAX_MODES + 1];
    for (&m, &x) in objective.modes.iter().zip(&objective.weights) {
        w[m] += x;
    }
    w
}

/// The objective of one point from [`kernel_weights`]: min_m w_m·ζ_m (`is_min`) or Σ w_m·ζ_m
/// over the weighted modes; −∞ when the point failed or a used mode is missing.
pub fn objective_value<F: Real>(
    modes: &PointModes<F>,
    is_min: bool,
    weights: &[F; MAX_MODES + 1],
) -> F {
    let neg_inf = F::from_f64(f64::NEG_INFINITY);
    if modes.status != STATUS_OK {
        return neg_inf;
    }
    let mut acc = if is_min { F::MAX } else { F::ZERO };
    for k in 0..=MAX_MODES {
        let w = weights[k];
        if w == F::ZERO {
            continue;
        }
        let z = modes.zeta[k];
        if !z.is_finite() {
            return neg_inf;
        }
        acc = if is_min { acc.min(w * z) } else { acc + w * z };
    }
    acc
}

#[cfg(test)]
mod tests;

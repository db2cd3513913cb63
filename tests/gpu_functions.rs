//! The kernels' functions one by one on the GPU (shaders/parity.wgsl) against the Rust
//! functions they mirror, on f32 inputs, with tolerances of a few f32 rounding errors: the
//! polynomial transcendentals, the characteristic function, deflated Newton, the labelling
//! and the integer helpers. (The end-to-end sweep parity in tests/gpu.rs allows rare points to
//! differ; these pin down each function, its rare branches included.) Like the other GPU
//! tests, they run on lavapipe in CI and fail there without an adapter.

use cabledamp::model::characteristic::sag_weights;
use cabledamp::model::{CableModel, Closed, ClosedKind, Complex, Dashpot, Device, Ends, math};
use cabledamp::roots::newton::{Deflation, NewtonOptions, newton};
use cabledamp::sweep::Precision;
use cabledamp::sweep::gpu::parity::{PARITY_SYS, ParityKernel, ParityKernels};
use cabledamp::sweep::job::{hash32, scale_to};
use cabledamp::sweep::point::{MAX_ROOTS, PointRoots, label_point, point_options};

const MODES: usize = 5;

fn kernels(precision: Precision) -> Option<ParityKernels> {
    crate::common::gpu_or_skip(ParityKernels::new(precision, MODES))
}

/// A deterministic stream of uniform numbers in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// A test system: the values the kernel reads and the Rust system they stand for (f32).
#[derive(Clone, Copy, Debug)]
struct Case {
    kind: ClosedKind,
    /// ξ and the ends of a tensioned beam (λ² is then 0).
    beam: Option<(f32, Ends)>,
    lambda2: f32,
    position: f32,
    mu: f32,
    nu: f32,
    eta: f32,
    xi: f32,
    /// A dashpot beside the device: (position, ξ).
    dashpot: Option<(f32, f32)>,
    /// The viscous damper's support stiffness k̄_s in series.
    support: Option<f32>,
}

impl Case {
    fn random(rng: &mut Lcg, kind: ClosedKind) -> Self {
        let lambda2 = match (rng.next() * 4.0) as u32 {
            0 => 0.0,
            1 => rng.range(0.01, 5.0),
            2 => rng.range(5.0, 200.0),
            _ => f64::INFINITY,
        };
        Case {
            kind,
            beam: None,
            lambda2: lambda2 as f32,
            position: rng.range(0.005, 0.5) as f32,
            mu: rng.range(0.002, 0.5) as f32,
            nu: rng.range(0.5, 2.5) as f32,
            // η across light, heavy and over-damped TMDs.
            eta: (10f64.powf(rng.range(-2.5, 0.7))) as f32,
            xi: (10f64.powf(rng.range(-1.0, 1.5))) as f32,
            dashpot: None,
            support: None,
        }
    }

    /// [`Case::random`] beside a dashpot (0.005–0.995 L, ξ 0.05–20) on the string or the
    /// sagging cable, or for a viscous device on a support (k̄_s 1–1e4) instead in half of
    /// the viscous cases.
    fn random_pair(rng: &mut Lcg, kind: ClosedKind) -> Self {
        let base = Case::random(rng, kind);
        let dashpot = Some((
            rng.range(0.005, 0.995) as f32,
            (0.05 * 400f64.powf(rng.next())) as f32,
        ));
        match kind {
            ClosedKind::Viscous if rng.next() < 0.5 => Case {
                support: Some((10f64.powf(rng.range(0.0, 4.0))) as f32),
                ..base
            },
            _ => Case { dashpot, ..base },
        }
    }

    fn system(&self) -> Closed<f32> {
        let device = match self.kind {
            ClosedKind::Tmd => Device::Tmd {
                mass_ratio: self.mu,
                freq_ratio: self.nu,
                damping_ratio: self.eta,
            },
            ClosedKind::Viscous => match self.support {
                None => Device::Viscous { coef: self.xi },
                Some(support) => Device::SupportedViscous {
                    coef: self.xi,
                    support,
                },
            },
        };
        let model = match self.beam {
            Some((xi, ends)) => CableModel::Beam { xi, ends },
            None => CableModel::from_lambda2(self.lambda2),
        };
        let system = Closed::new(model, device, self.position);
        match self.dashpot {
            Some((position, coef)) => system
                .with_dashpot(Dashpot { position, coef })
                .expect("a dashpot inside the span"),
            None => system,
        }
    }

    /// A tensioned beam, ξ log-uniform over 5..5000, either ends.
    fn random_beam(rng: &mut Lcg, kind: ClosedKind) -> Self {
        let xi = 5.0 * 1000f64.powf(rng.next());
        let ends = if rng.next() < 0.5 {
            Ends::Clamped
        } else {
            Ends::Hinged
        };
        Case {
            beam: Some((xi as f32, ends)),
            lambda2: 0.0,
            ..Case::random(rng, kind)
        }
    }

    /// The PARITY_SYS values: sag flag, c1, c2 (as the f32 Rust computes them), r1, μ, ν, η, ξ_v,
    /// the beam's ξ (0: none) and its clamped flag.
    fn values(&self) -> [f64; PARITY_SYS] {
        let (c1, c2) = sag_weights(self.lambda2);
        [
            if self.lambda2 == 0.0 { 0.0 } else { 1.0 },
            c1 as f64,
            c2 as f64,
            self.position as f64,
            self.mu as f64,
            self.nu as f64,
            self.eta as f64,
            self.xi as f64,
            self.beam.map_or(0.0, |(xi, _)| xi as f64),
            f64::from(self.beam.is_some_and(|(_, e)| e == Ends::Clamped)),
            f64::from(self.dashpot.is_some()),
            self.dashpot.map_or(0.5, |(r, _)| r as f64),
            self.dashpot.map_or(0.0, |(_, c)| c as f64),
            self.support.map_or(0.0, f64::from),
        ]
    }
}

fn f32_of(x: f64) -> f64 {
    x as f32 as f64
}

#[test]
fn polynomial_transcendentals_match_the_rust_ones() {
    let Some(k) = kernels(Precision::F32) else {
        return;
    };
    // |x| up to 90: πS for |S| up to ~29, and e^x down to the underflow cut.
    let xs: Vec<f64> = (0..20_001)
        .map(|i| f32_of(-90.0 + 0.0075 * i as f64))
        .collect();
    let out = k.run(ParityKernel::Math, ClosedKind::Tmd, &xs).unwrap();
    let eps = f32::EPSILON as f64;
    let mut worst = [0f64; 4];
    for (i, &x) in xs.iter().enumerate() {
        let x32 = x as f32;
        let (s, c) = math::sin_cos(x32);
        let rust = [
            math::exp(x32) as f64,
            math::exp_m1(x32) as f64,
            s as f64,
            c as f64,
        ];
        for j in 0..4 {
            let scale = if j < 2 {
                rust[j].abs().max(f64::MIN_POSITIVE)
            } else {
                1.0
            };
            worst[j] = worst[j].max((out[4 * i + j] - rust[j]).abs() / scale);
        }
    }
    // Same algorithm, same polynomials: a few roundings apart at most (FMA contraction).
    for (j, name) in ["exp", "expm1", "sin", "cos"].iter().enumerate() {
        assert!(
            worst[j] <= 4.0 * eps,
            "{name}: worst {:.2} eps",
            worst[j] / eps
        );
    }
}

#[test]
fn f64_polynomial_transcendentals_match_the_rust_ones() {
    // In f64 (where the adapter has SHADER_F64: lavapipe does) the kernels never call the
    // WGSL f64 builtins, which are wrong on lavapipe; the polynomials must hold to f64.
    let Ok(k) = ParityKernels::new(Precision::F64, MODES) else {
        eprintln!("SKIPPED: no adapter with SHADER_F64");
        return;
    };
    let xs: Vec<f64> = (0..20_001).map(|i| -90.0 + 0.0075 * i as f64).collect();
    let out = k.run(ParityKernel::Math, ClosedKind::Tmd, &xs).unwrap();
    let mut worst = 0f64;
    for (i, &x) in xs.iter().enumerate() {
        let (s, c) = math::sin_cos(x);
        let rust = [math::exp(x), math::exp_m1(x), s, c];
        for j in 0..4 {
            let scale = if j < 2 {
                rust[j].abs().max(f64::MIN_POSITIVE)
            } else {
                1.0
            };
            worst = worst.max((out[4 * i + j] - rust[j]).abs() / scale);
        }
        // And against the standard library: the algorithm itself is accurate (below the
        // underflow cut it returns 0 by design).
        if x >= math::EXP_UNDERFLOW {
            assert!((out[4 * i] - x.exp()).abs() <= 1e-14 * x.exp(), "exp({x})");
        }
    }
    assert!(
        worst <= 4.0 * f64::EPSILON,
        "worst {:.2} eps",
        worst / f64::EPSILON
    );
}

#[test]
fn the_characteristic_function_matches_the_rust_one() {
    let Some(k) = kernels(Precision::F32) else {
        return;
    };
    let mut rng = Lcg(7);
    for kind in ClosedKind::ALL {
        let mut cases = Vec::new();
        let mut inputs = Vec::new();
        for _ in 0..4000 {
            // Half of them beside a dashpot or (viscous) on a support.
            let case = if cases.len() % 2 == 0 {
                Case::random(&mut rng, kind)
            } else {
                Case::random_pair(&mut rng, kind)
            };
            let s = Complex::new(rng.range(-3.0, 0.1) as f32, rng.range(0.0, 8.0) as f32);
            inputs.extend_from_slice(&case.values());
            inputs.extend_from_slice(&[s.re as f64, s.im as f64]);
            cases.push((case, s));
        }
        let out = k.run(ParityKernel::Characteristic, kind, &inputs).unwrap();
        // (one device, a pair or a supported damper)
        let (mut worst, mut worst_pair) = (0f64, 0f64);
        for (i, (case, s)) in cases.iter().enumerate() {
            let sys = case.system();
            let v = sys.characteristic(*s);
            let t = sys.terms(*s);
            let z = sys.device.impedance(*s);
            // Measured against the size of the terms F is made of (as the f32/f64 test of
            // model::characteristic does); dF likewise against its terms.
            let size = ((z.d * t.td).abs() + (z.n * t.tn).abs()) as f64;
            let dsize = ((z.dd * t.td).abs()
                + (z.d * t.dtd).abs()
                + (z.dn * t.tn).abs()
                + (z.n * t.dtn).abs()) as f64;
            let o = &out[4 * i..4 * i + 4];
            // In units of the f32 rounding the hyperbolic arguments πS·r already carry, and
            // for (S) of the cancellation in b·cosh b − sinh b ~ b³/3 near S = 0 (b = πS/2),
            // which both sides suffer alike but round differently (FMA).
            let b = std::f64::consts::FRAC_PI_2 * s.abs() as f64;
            let cancellation = if case.lambda2 == 0.0 {
                1.0
            } else {
                1.0 + 1.0 / (b * b)
            };
            let phase = (1.0 + std::f64::consts::PI * s.abs() as f64) * cancellation;
            let df = ((o[0] - v.f.re as f64).hypot(o[1] - v.f.im as f64)) / size / phase;
            let ddf = ((o[2] - v.df.re as f64).hypot(o[3] - v.df.im as f64)) / dsize / phase;
            if case.dashpot.is_some() || case.support.is_some() {
                worst_pair = worst_pair.max(df).max(ddf);
            } else {
                worst = worst.max(df).max(ddf);
            }
        }
        let eps = f32::EPSILON as f64;
        assert!(
            worst <= 4.0 * eps,
            "{kind:?}: worst {:.2} eps (of the terms, the phase and the cancellation)",
            worst / eps
        );
        // Beside a dashpot the terms are sums of three-segment products (and t_D, t_N each a
        // sum of two of the measured size's parts): a few roundings more.
        assert!(
            worst_pair <= 8.0 * eps,
            "{kind:?} beside a dashpot or on a support: worst {:.2} eps",
            worst_pair / eps
        );
        eprintln!(
            "{kind:?}: one device {:.2} eps, pairs and supports {:.2} eps",
            worst / eps,
            worst_pair / eps
        );
    }
}

#[test]
fn the_beam_s_characteristic_function_matches_the_rust_one() {
    // The tensioned beam (shaders/beam.wgsl), ξ from 5 to 5000, clamped and hinged, relative
    // to the size of the terms F is made of and in units of the rounding the arguments πS·r
    // carry: against the same f32 Rust within a few roundings where the forms are well
    // conditioned, and against f64 as accurate as that f32 Rust everywhere (the forms cancel
    // where the device sits deep in the boundary layer, ξa/L < 1, and the clamped ones near
    // the contour, |w| < 1: both sides lose alike there, but round differently). A third of the points lie within
    // the contour integral's reach of S_b = −ξ/(2π), where the two families meet.
    let Some(k) = kernels(Precision::F32) else {
        return;
    };
    let mut rng = Lcg(13);
    for kind in ClosedKind::ALL {
        let mut cases = Vec::new();
        let mut inputs = Vec::new();
        for i in 0..3000 {
            let case = Case::random_beam(&mut rng, kind);
            let xi = case.beam.unwrap().0 as f64;
            let s = if i % 3 == 0 {
                // |w| < cauchy_below (0.2 in f32) ⇔ |S − S_b| ≲ ξ·0.04/(4π).
                let r = rng.range(0.0, 0.03) * xi / (4.0 * std::f64::consts::PI);
                let angle = rng.range(0.0, std::f64::consts::PI);
                Complex::new(
                    (-xi / std::f64::consts::TAU + r * angle.cos()) as f32,
                    (r * angle.sin()) as f32,
                )
            } else {
                Complex::new(rng.range(-3.0, 0.1) as f32, rng.range(0.0, 8.0) as f32)
            };
            inputs.extend_from_slice(&case.values());
            inputs.extend_from_slice(&[s.re as f64, s.im as f64]);
            cases.push((case, s));
        }
        let out = k.run(ParityKernel::Characteristic, kind, &inputs).unwrap();
        let eps = f32::EPSILON as f64;
        let (mut worst, mut worst64, mut rust_worst64, mut contour64) = (0f64, 0f64, 0f64, 0f64);
        for (i, (case, s)) in cases.iter().enumerate() {
            let o = &out[4 * i..4 * i + 4];
            assert!(o.iter().all(|x| x.is_finite()), "{case:?} at {s:?}: {o:?}");
            let gpu = (Complex::new(o[0], o[1]), Complex::new(o[2], o[3]));
            let sys = case.system();
            let v = sys.characteristic(*s);
            let (size, dsize) = sizes(&sys, *s);
            let phase = 1.0 + std::f64::consts::PI * s.abs() as f64;
            // The same system in f64, its F and F' rescaled by the ratio of the two scale
            // factors (e^{−Re σ} differs by the f32 rounding of σ).
            let sys64 = sys.cast::<f64>();
            let s64 = Complex::new(s.re as f64, s.im as f64);
            let v64 = sys64.characteristic(s64);
            let (size64, dsize64) = sizes(&sys64, s64);
            let (k0, k1) = (size / size64, dsize / dsize64);
            let apart = |a: Complex<f64>, b: Complex<f64>, size: f64| {
                (a.re - b.re).hypot(a.im - b.im) / size / phase
            };
            let wide = |z: Complex<f32>| Complex::new(z.re as f64, z.im as f64);
            let on64 =
                apart(gpu.0, v64.f.scale(k0), size).max(apart(gpu.1, v64.df.scale(k1), dsize));
            let rust_on64 = apart(wide(v.f), v64.f.scale(k0), size).max(apart(
                wide(v.df),
                v64.df.scale(k1),
                dsize,
            ));
            let on32 = apart(gpu.0, wide(v.f), size).max(apart(gpu.1, wide(v.df), dsize));
            let (xi, _) = case.beam.unwrap();
            let q = s64.scale(std::f64::consts::PI);
            let w = (Complex::new(1.0, 0.0) - (q * q).scale(4.0 / (xi as f64).powi(2)))
                .abs()
                .sqrt();
            let layer = xi as f64 * (case.position as f64).min(1.0 - case.position as f64);
            if layer >= 1.0 && w >= 1.0 {
                assert!(
                    on32 <= 8.0 * eps,
                    "{case:?} at {s:?}: {:.2} eps from the f32 Rust",
                    on32 / eps
                );
                worst = worst.max(on32);
            }
            // Away from S_b (|w| ≥ 0.4, the contour's edge in f32) and from the deep layer.
            if w >= 0.4 && layer >= 1.0 {
                worst64 = worst64.max(on64);
            }
            contour64 = contour64.max(on64);
            rust_worst64 = rust_worst64.max(rust_on64);
        }
        eprintln!(
            "{kind:?} beam: worst {:.2} eps from the f32 Rust where well conditioned; against f64 {worst64:.2e} away from S_b and the layer, {contour64:.2e} anywhere (the f32 Rust {rust_worst64:.2e})",
            worst / eps
        );
        // As accurate as the f32 Rust it mirrors (both round at random: a factor 3), and within
        // f32's accuracy away from S_b and the deep layer; near S_b (on the overdamped real
        // axis) the contour's edge (ε/|w|⁴ at |w| ≈ 0.4) and the layer's cancellation combine.
        assert!(
            contour64 <= 3.0 * rust_worst64 + 8.0 * eps,
            "{kind:?}: {contour64:.2e} against f64, the f32 Rust {rust_worst64:.2e}"
        );
        assert!(
            worst64 <= 5e-5,
            "{kind:?}: {worst64:.2e} against f64 away from S_b"
        );
        assert!(
            contour64 <= 5e-4,
            "{kind:?}: {contour64:.2e} against f64 near S_b"
        );
    }
}

/// The sizes of the terms F and F' are made of.
fn sizes<F: cabledamp::model::Real>(sys: &Closed<F>, s: Complex<F>) -> (f64, f64) {
    let t = sys.terms(s);
    let z = sys.device.impedance(s);
    let size = (z.d * t.td).abs() + (z.n * t.tn).abs();
    let dsize =
        (z.dd * t.td).abs() + (z.d * t.dtd).abs() + (z.dn * t.tn).abs() + (z.n * t.dtn).abs();
    (size.to_f64(), dsize.to_f64())
}

#[test]
fn deflated_newton_matches_the_rust_one() {
    let Some(k) = kernels(Precision::F32) else {
        return;
    };
    let (in_stride, _) = ParityKernel::Newton.strides(MODES);
    let options = point_options::<f32>();
    let mut rng = Lcg(11);
    for kind in ClosedKind::ALL {
        let mut cases = Vec::new();
        let mut inputs = Vec::new();
        for c in 0..2000 {
            let case = Case::random(&mut rng, kind);
            let sys = case.system();
            // Seeds near the bare roots; half of the cases deflate 1–3 roots found first.
            let n = 1 + (rng.next() * 4.0) as usize;
            let seed = Complex::new(-0.05f32, n as f32 + rng.range(-0.3, 0.3) as f32);
            let mut found = Vec::new();
            if c % 2 == 1 {
                for m in 1..=(1 + c % 3) {
                    let r = newton(
                        &sys,
                        Complex::new(-0.01f32, m as f32),
                        &Deflation::none(),
                        &options,
                    );
                    if r.converged {
                        found.push(r.s);
                    }
                }
            }
            let zero = if case.lambda2 == 0.0 { 1.0 } else { 4.0 };
            let max_iter = if c % 3 == 0 { 10 } else { options.max_iter };
            let mut row = case.values().to_vec();
            row.extend_from_slice(&[
                seed.re as f64,
                seed.im as f64,
                zero,
                max_iter as f64,
                found.len() as f64,
            ]);
            for f in &found {
                row.extend_from_slice(&[f.re as f64, f.im as f64]);
            }
            row.resize(in_stride, 0.0);
            inputs.extend(row);
            cases.push((sys, seed, found, zero as u32, max_iter));
        }
        let out = k.run(ParityKernel::Newton, kind, &inputs).unwrap();
        let (mut same_outcome, mut worst) = (0usize, 0f64);
        for (i, (sys, seed, found, zero, max_iter)) in cases.iter().enumerate() {
            let deflation = Deflation {
                roots: found,
                zero_multiplicity: *zero,
            };
            let opts = NewtonOptions {
                max_iter: *max_iter,
                ..options
            };
            let r = newton(sys, *seed, &deflation, &opts);
            let o = &out[4 * i..4 * i + 4];
            let converged = o[2] == 1.0;
            if converged == r.converged && (o[3] as u32).abs_diff(r.iterations) <= 1 {
                same_outcome += 1;
            }
            if converged && r.converged {
                let d = (o[0] - r.s.re as f64).hypot(o[1] - r.s.im as f64);
                worst = worst.max(d / (r.s.abs() as f64).max(1.0));
            }
        }
        // The converged roots agree to the f32 floor of the stopping rule; the outcome
        // (converged, iterations ±1) agrees everywhere but where a step lands on the
        // tolerance boundary.
        assert!(worst < 2e-5, "{kind:?}: roots differ by {worst:.2e}");
        assert!(
            same_outcome as f64 >= 0.995 * cases.len() as f64,
            "{kind:?}: {same_outcome} of {} outcomes agree",
            cases.len()
        );
    }
}

#[test]
fn labelling_matches_the_rust_one() {
    let Some(k) = kernels(Precision::F32) else {
        return;
    };
    let (in_stride, out_stride) = ParityKernel::Label.strides(MODES);
    let slots = MODES + 2 + 3;
    let mut rng = Lcg(13);
    for kind in ClosedKind::ALL {
        let mut cases = Vec::new();
        let mut inputs = Vec::new();
        for c in 0..3000 {
            // Every other case beside a dashpot (a real root need not be the damper's).
            let case = if c % 2 == 0 {
                Case::random(&mut rng, kind)
            } else {
                Case::random_pair(&mut rng, kind)
            };
            let count = MODES + 2 + (c % 4);
            let mut roots = PointRoots::<f32> {
                roots: [Complex::new(f32::NAN, f32::NAN); MAX_ROOTS],
                count,
                status: if c % 17 == 0 { 3 } else { 0 },
                iterations: 0,
            };
            let first = usize::from(kind == ClosedKind::Viscous);
            let mut valid = 0u32;
            for slot in first..count {
                if rng.next() < 0.06 {
                    continue; // a failed seed
                }
                let s = match (rng.next() * 10.0) as u32 {
                    // an over-damped (real) root
                    0 => Complex::new(-rng.range(0.1, 3.0) as f32, 0.0),
                    // two slots with the same Im S (ties go by slot)
                    1 if slot > first => {
                        let prev = roots.roots[slot - 1];
                        Complex::new(-0.02, if prev.im.is_finite() { prev.im } else { 1.0 })
                    }
                    _ => Complex::new(
                        -rng.range(0.0, 0.3) as f32,
                        rng.range(0.3, MODES as f64 + 1.5) as f32,
                    ),
                };
                roots.roots[slot] = s;
                valid |= 1 << slot;
            }
            let mut row = case.values().to_vec();
            row.extend_from_slice(&[count as f64, valid as f64, roots.status as f64]);
            for slot in 0..slots {
                let s = roots.roots[slot];
                let (re, im) = if valid >> slot & 1 == 1 {
                    (s.re as f64, s.im as f64)
                } else {
                    (0.0, 0.0)
                };
                row.extend_from_slice(&[re, im]);
            }
            row.resize(in_stride, 0.0);
            inputs.extend(row);
            cases.push((case.system(), roots));
        }
        let out = k.run(ParityKernel::Label, kind, &inputs).unwrap();
        for (i, (sys, roots)) in cases.iter().enumerate() {
            let rust = label_point(sys, roots, MODES);
            let o = &out[out_stride * i..out_stride * (i + 1)];
            let valid = o[2 * (MODES + 1)] as u32;
            assert_eq!(
                o[2 * (MODES + 1) + 1] as u32,
                rust.status,
                "case {i} status"
            );
            for m in 0..=MODES {
                let has = valid >> m & 1 == 1;
                assert_eq!(has, rust.zeta[m].is_finite(), "case {i} mode {m} presence");
                if has {
                    let (z, f) = (o[2 * m], o[2 * m + 1]);
                    assert!(
                        (z - rust.zeta[m] as f64).abs() <= 4.0 * f32::EPSILON as f64,
                        "case {i} mode {m}: ζ {z} vs {}",
                        rust.zeta[m]
                    );
                    assert!(
                        (f - rust.freq[m] as f64).abs()
                            <= 4.0 * f32::EPSILON as f64 * (rust.freq[m] as f64).max(1.0),
                        "case {i} mode {m}: |S| {f} vs {}",
                        rust.freq[m]
                    );
                }
            }
        }
    }
}

#[test]
fn the_integer_helpers_match_and_run_of_is_a_permutation() {
    let Some(k) = kernels(Precision::F32) else {
        return;
    };
    let mut inputs = Vec::new();
    let mut expected = Vec::new();
    let mut rng = Lcg(17);
    let floats = [
        f32::NEG_INFINITY,
        -3.0e38,
        -1.0,
        -1e-30,
        0.0,
        1e-30,
        0.01,
        0.5,
        3.0e38,
    ];
    for threads in [1u32, 5, 63, 64, 65, 1000, 4096, 10_001] {
        for thread in 0..threads {
            let x = (rng.next() * u32::MAX as f64) as u32;
            let n = 1 + (rng.next() * 65_535.0) as u32;
            let f = floats[(thread as usize) % floats.len()];
            inputs.extend_from_slice(&[
                thread as f64,
                threads as f64,
                (x >> 16) as f64,
                (x & 0xffff) as f64,
                n as f64,
                f as f64,
            ]);
            expected.push((threads, x, n, f));
        }
    }
    let out = k
        .run(ParityKernel::Integers, ClosedKind::Tmd, &inputs)
        .unwrap();
    let word = |hi: f64, lo: f64| ((hi as u32) << 16) | lo as u32;
    let mut seen: std::collections::HashMap<u32, Vec<u32>> = Default::default();
    let mut ordered = Vec::new();
    for (i, &(threads, x, n, f)) in expected.iter().enumerate() {
        let o = &out[6 * i..6 * i + 6];
        seen.entry(threads).or_default().push(o[0] as u32);
        let hash = word(o[3], o[4]);
        assert_eq!(hash, hash32(x), "hash32({x})");
        assert_eq!(o[5] as u32, scale_to(hash32(x), n), "scale_to");
        ordered.push((f, word(o[1], o[2])));
    }
    for (threads, mut runs) in seen {
        runs.sort_unstable();
        assert_eq!(
            runs,
            (0..threads).collect::<Vec<_>>(),
            "run_of over {threads} threads is not a permutation"
        );
    }
    // ordered_bits keeps float order (what the atomicMax of the axis maxima relies on).
    ordered.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in ordered.windows(2) {
        assert!(w[0].1 <= w[1].1, "{w:?}");
    }
}

//! Several devices on one cable (docs/model.md §9): the transfer-matrix characteristic function
//! through the verified solver, against one device's (T)/(S) solver, an independent Galerkin
//! discretisation, and the literature's reference behaviour.

use cabledamp::model::network::Network;
use cabledamp::model::system::System;
use cabledamp::model::{CableModel, Closed, Complex, Device};
use cabledamp::numerics::golden_section_max;
use cabledamp::roots::{Label, ModeStatus, Spectrum, solve_modes};
use nalgebra::DMatrix;
use std::f64::consts::PI;

fn zeta1(system: &System) -> f64 {
    let sp = solve_modes(system, 1);
    assert!(sp.verified, "{system:?}");
    sp.cable(1).unwrap().zeta().unwrap()
}

/// The maximum of a unimodal f over [lo, hi], searched in log space.
fn maximise(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, f64) {
    let x = golden_section_max(|t| f(t.exp()), lo.ln(), hi.ln(), 40).exp();
    (x, f(x))
}

fn dashpots(lambda2: f64, at: &[(f64, f64)]) -> System {
    System::new(
        lambda2,
        0.0,
        at.iter()
            .map(|&(r, xi)| (r, Network::viscous(xi, None, None)))
            .collect(),
    )
    .unwrap()
}

fn assert_same_spectrum(a: &Spectrum, b: &Spectrum, what: &str) {
    assert!(a.verified && b.verified, "{what}");
    assert_eq!(a.modes.len(), b.modes.len(), "{what}");
    for (x, y) in a.modes.iter().zip(&b.modes) {
        assert_eq!((x.label, x.number), (y.label, y.number), "{what}");
        let (sx, sy) = (x.s.unwrap(), y.s.unwrap());
        assert!(
            (sx - sy).abs() < 1e-9 * sy.abs(),
            "{what}: {sx:?} vs {sy:?}"
        );
    }
}

#[test]
fn one_device_systems_have_the_one_device_spectrum() {
    let cases = [
        (
            Device::Tmd {
                mass_ratio: 0.02,
                freq_ratio: 0.98,
                damping_ratio: 0.08,
            },
            Network::tmd(0.02, 0.98, 0.08),
            0.5,
        ),
        (
            Device::Viscous { coef: 0.8 },
            Network::viscous(0.8, None, None),
            0.03,
        ),
        (
            Device::SpringDashpot {
                stiffness: 5.0,
                coef: 0.3,
            },
            Network::viscous(0.3, Some(5.0), None),
            0.2,
        ),
    ];
    for lambda2 in [0.0, 1.5, 40.0] {
        for (device, network, r1) in &cases {
            let closed = Closed::new(CableModel::from_lambda2(lambda2), *device, *r1);
            let system = System::new(lambda2, 0.0, vec![(*r1, network.clone())]).unwrap();
            let (a, b) = (solve_modes(&system, 4), solve_modes(&closed, 4));
            assert_same_spectrum(&a, &b, &format!("{device:?} at {r1}, λ² = {lambda2}"));
            // The complex damper mode belongs to the device (an over-damped real root to
            // none).
            for m in a.modes.iter().filter(|m| m.label == Label::Damper) {
                let complex = m.s.unwrap().im != 0.0;
                assert_eq!(m.device.is_some(), complex, "{m:?}");
            }
        }
    }
}

#[test]
fn dashpots_at_opposite_ends_give_slightly_more_than_the_sum() {
    // One dashpot at r1 = 0.02 at its optimum: ζ1 = 0.5106·r1 (docs/model.md §9).
    let r = 0.02;
    let (xi, one) = maximise(|xi| zeta1(&dashpots(0.0, &[(r, xi)])), 1.0, 100.0);
    assert!((one / r - 0.5106).abs() < 5e-4, "ζ/r1 = {}", one / r);
    let both = zeta1(&dashpots(0.0, &[(r, xi), (1.0 - r, xi)]));
    assert!(both > 2.0 * one, "{both} vs 2 × {one}");
    assert!(both < 2.1 * one, "{both} vs 2 × {one}: slightly more");
}

#[test]
fn dashpots_at_the_same_end_interact() {
    // Each at its own optimum, the inner one added to the outer lowers the total below
    // the outer's alone (it pins the cable the outer one works against).
    let (inner, outer) = (0.02, 0.04);
    let (xi_in, z_in) = maximise(|xi| zeta1(&dashpots(0.0, &[(inner, xi)])), 1.0, 100.0);
    let (xi_out, z_out) = maximise(|xi| zeta1(&dashpots(0.0, &[(outer, xi)])), 0.5, 50.0);
    let both = zeta1(&dashpots(0.0, &[(inner, xi_in), (outer, xi_out)]));
    assert!(both < z_in + z_out, "{both} vs {z_in} + {z_out}");
    assert!(both < z_out, "{both} vs the outer alone {z_out}");
}

#[test]
fn stiffness_laws_against_the_exact_optimum() {
    // Krenk's small-a/L asymptotes (docs/model.md §9), α = k·a/T = k̄·r1, κ = 2π²·ξ·r1:
    // parallel ζ_max ≈ r1/(2(1 + α)) at κ ≈ 1 + α; series ζ_max ≈ r1·α/(2(1 + α)) at
    // κ ≈ α/(1 + α). The exact optimum lies about 2 % above at r1 = 0.02.
    let r1 = 0.02;
    let kappa = |xi: f64| 2.0 * PI * PI * xi * r1;
    for alpha in [-0.5, 0.0, 1.0, 3.0] {
        let system = |xi: f64| {
            System::new(
                0.0,
                0.0,
                vec![(r1, Network::viscous(xi, Some(alpha / r1), None))],
            )
            .unwrap()
        };
        let (xi, z) = maximise(|xi| zeta1(&system(xi)), 0.5, 200.0);
        let law = r1 / (2.0 * (1.0 + alpha));
        assert!(
            z / law > 1.0 && z / law < 1.05,
            "parallel α = {alpha}: {z} vs {law}"
        );
        let k = kappa(xi) / (1.0 + alpha);
        assert!(
            (k - 1.0).abs() < 0.1,
            "parallel α = {alpha}: κ/(1 + α) = {k}"
        );
    }
    for alpha in [1.0, 4.0, 20.0] {
        let system = |xi: f64| {
            System::new(
                0.0,
                0.0,
                vec![(r1, Network::viscous(xi, None, Some(alpha / r1)))],
            )
            .unwrap()
        };
        let (xi, z) = maximise(|xi| zeta1(&system(xi)), 0.1, 200.0);
        let law = r1 * alpha / (2.0 * (1.0 + alpha));
        assert!(
            z / law > 1.0 && z / law < 1.05,
            "series α = {alpha}: {z} vs {law}"
        );
        let k = kappa(xi) * (1.0 + alpha) / alpha;
        assert!(
            (k - 1.0).abs() < 0.1,
            "series α = {alpha}: κ(1 + α)/α = {k}"
        );
    }
}

#[test]
fn intrinsic_damping_adds_to_every_mode() {
    // Bare taut cable: ζ_n = c̄/(2n) exactly, mode 1's ζ the given intrinsic ratio.
    let c = 0.01;
    let sp = solve_modes(&System::new(0.0, c, vec![]).unwrap(), 3);
    assert!(sp.verified);
    for n in 1..=3 {
        let z = sp.cable(n).unwrap().zeta().unwrap();
        assert!((z - c / (2.0 * n as f64)).abs() < 1e-12, "mode {n}: {z}");
    }
    // With a device, the intrinsic part adds nearly linearly (small damping).
    let system = |c| System::new(0.0, c, vec![(0.03, Network::viscous(1.0, None, None))]).unwrap();
    let (with, without) = (zeta1(&system(c)), zeta1(&system(0.0)));
    assert!(
        ((with - without) - c / 2.0).abs() < 0.1 * c / 2.0,
        "{with} − {without}"
    );
}

#[test]
fn two_tmds_label_their_own_damper_modes() {
    // TMDs tuned to modes 1 and 2, at mid-span and at the quarter point.
    let system = System::new(
        0.0,
        0.0,
        vec![
            (0.5, Network::tmd(0.02, 0.98, 0.08)),
            (0.25, Network::tmd(0.01, 1.96, 0.06)),
        ],
    )
    .unwrap();
    let sp = solve_modes(&system, 3);
    assert!(sp.verified);
    let dampers: Vec<_> = sp
        .modes
        .iter()
        .filter(|m| m.label == Label::Damper)
        .collect();
    assert_eq!(dampers.len(), 2);
    assert_eq!(dampers[0].device, Some(0));
    assert_eq!(dampers[1].device, Some(1));
    // Each damper mode sits near its TMD's tuning.
    assert!((dampers[0].freq().unwrap() - 1.0).abs() < 0.15);
    assert!((dampers[1].freq().unwrap() - 2.0).abs() < 0.25);
    assert!(sp.modes.iter().all(|m| m.status == ModeStatus::Ok));
}

/// Elements of the independent discretisation.
pub(crate) enum Element {
    Dashpot { at: f64, xi: f64 },
    Spring { at: f64, k: f64 },
    Tmd { at: f64, mu: f64, nu: f64, eta: f64 },
}

impl Element {
    fn at(&self) -> f64 {
        match *self {
            Element::Dashpot { at, .. } | Element::Spring { at, .. } | Element::Tmd { at, .. } => {
                at
            }
        }
    }
}

/// Roots S of the cable π²v_ττ + π²c̄v_τ − v_ξξ + λ²∫v = Σ forces, in a basis of `sines`
/// sine modes plus each device point's static triangle (so the slope kinks are exact),
/// with every device as the ODE of its elements: the quadratic eigenproblem
/// (π²S²M + S·C + K)x = 0, linearised and solved by nalgebra. Nothing of (T), (S), the
/// networks or the transfer matrices is used.
struct Discrete {
    mass: DMatrix<f64>,
    damp: DMatrix<f64>,
    stiff: DMatrix<f64>,
    /// ∫φ_i (the uniform load), 0 on the TMD coordinates.
    load: Vec<f64>,
    /// φ_i(½).
    at_half: Vec<f64>,
}

impl Discrete {
    fn roots(&self) -> Vec<Complex<f64>> {
        let n = self.mass.nrows();
        let minv = self
            .mass
            .clone()
            .try_inverse()
            .expect("mass matrix invertible");
        let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n))
            .copy_from(&(-(&minv * &self.stiff)));
        a.view_mut((n, n), (n, n))
            .copy_from(&(-(&minv * &self.damp)));
        a.complex_eigenvalues()
            .iter()
            .map(|z| Complex::new(z.re, z.im))
            .collect()
    }

    /// v(½) for the unit uniform load at S = jω: (π²S²M + S·C + K)x = ∫φ.
    fn midspan(&self, freq: f64) -> Complex<f64> {
        type Z = nalgebra::Complex<f64>;
        let n = self.mass.nrows();
        let s = Z::new(0.0, freq);
        let pencil = DMatrix::<Z>::from_fn(n, n, |i, j| {
            s * s * self.mass[(i, j)] + s * self.damp[(i, j)] + Z::from(self.stiff[(i, j)])
        });
        let b = nalgebra::DVector::<Z>::from_fn(n, |i, _| Z::from(self.load[i]));
        let x = pencil.lu().solve(&b).expect("not at a resonance");
        let v: Z = (0..n).map(|i| x[i] * self.at_half[i]).sum();
        Complex::new(v.re, v.im)
    }
}

pub(crate) fn galerkin(
    lambda2: f64,
    intrinsic: f64,
    devices: &[Element],
    sines: usize,
) -> Vec<Complex<f64>> {
    discretise(lambda2, intrinsic, devices, sines).roots()
}

fn discretise(lambda2: f64, intrinsic: f64, devices: &[Element], sines: usize) -> Discrete {
    let points: Vec<f64> = devices.iter().map(Element::at).collect();
    let tmds = devices
        .iter()
        .filter(|d| matches!(d, Element::Tmd { .. }))
        .count();
    let nc = sines + points.len();
    let n = nc + tmds;
    let tri = |r: f64, x: f64| if x < r { x * (1.0 - r) } else { r * (1.0 - x) };
    // Basis values at a point, and integrals.
    let value = |i: usize, x: f64| {
        if i < sines {
            ((i + 1) as f64 * PI * x).sin()
        } else {
            tri(points[i - sines], x)
        }
    };
    let integral = |i: usize| {
        if i < sines {
            let k = (i + 1) as f64;
            if (i + 1) % 2 == 1 {
                2.0 / (k * PI)
            } else {
                0.0
            }
        } else {
            let r = points[i - sines];
            r * (1.0 - r) / 2.0
        }
    };
    let mut breaks = vec![0.0, 1.0];
    breaks.extend(&points);
    breaks.sort_by(f64::total_cmp);
    let (gx, gw) = gauss(4);
    let mut mass = DMatrix::<f64>::zeros(n, n);
    let mut stiff = DMatrix::<f64>::zeros(n, n);
    let mut damp = DMatrix::<f64>::zeros(n, n);
    for i in 0..nc {
        for j in 0..nc {
            // ∫φ_iφ_j: sines δ/2, sine–triangle sin(kπr)/(kπ)², triangle–triangle by
            // Gauss–Legendre on the pieces between device points (exact: cubic pieces).
            let kp = |i: usize| (i + 1) as f64 * PI;
            let m = match (i < sines, j < sines) {
                (true, true) if i == j => 0.5,
                (true, true) => 0.0,
                (true, false) => value(i, points[j - sines]) / kp(i).powi(2),
                (false, true) => value(j, points[i - sines]) / kp(j).powi(2),
                (false, false) => {
                    let mut m = 0.0;
                    for w in breaks.windows(2) {
                        let (a, b) = (w[0], w[1]);
                        for (x, wt) in gx.iter().zip(&gw) {
                            let t = a + (b - a) * (x + 1.0) / 2.0;
                            m += wt * (b - a) / 2.0 * value(i, t) * value(j, t);
                        }
                    }
                    m
                }
            };
            mass[(i, j)] = PI * PI * m;
            // ∫φ_i′φ_j′: sines (kπ)²/2 δ, sine–triangle sin(kπr), triangle–triangle t_j(r_i).
            stiff[(i, j)] = match (i < sines, j < sines) {
                (true, true) if i == j => ((i + 1) as f64 * PI).powi(2) / 2.0,
                (true, true) => 0.0,
                (true, false) => value(i, points[j - sines]),
                (false, true) => value(j, points[i - sines]),
                (false, false) => tri(points[j - sines], points[i - sines]),
            } + lambda2 * integral(i) * integral(j);
            damp[(i, j)] = intrinsic * mass[(i, j)];
        }
    }
    let mut extra = nc;
    for d in devices {
        let phi: Vec<f64> = (0..nc).map(|i| value(i, d.at())).collect();
        match *d {
            Element::Dashpot { xi, .. } => {
                for i in 0..nc {
                    for j in 0..nc {
                        damp[(i, j)] += 2.0 * PI * PI * xi * phi[i] * phi[j];
                    }
                }
            }
            Element::Spring { k, .. } => {
                for i in 0..nc {
                    for j in 0..nc {
                        stiff[(i, j)] += k * phi[i] * phi[j];
                    }
                }
            }
            Element::Tmd { mu, nu, eta, .. } => {
                // Mass π²μ, spring μπ²ν², dashpot 2π²μην between the mass and the cable point.
                let (k, c) = (mu * PI * PI * nu * nu, 2.0 * PI * PI * mu * eta * nu);
                let u = extra;
                extra += 1;
                mass[(u, u)] = PI * PI * mu;
                let mut coupling = phi.clone();
                coupling.push(0.0);
                let mut rel = vec![0.0; n];
                for i in 0..nc {
                    rel[i] = -coupling[i];
                }
                rel[u] = 1.0; // u − v(r)
                for i in 0..n {
                    for j in 0..n {
                        stiff[(i, j)] += k * rel[i] * rel[j];
                        damp[(i, j)] += c * rel[i] * rel[j];
                    }
                }
            }
        }
    }
    let mut load = vec![0.0; n];
    let mut at_half = vec![0.0; n];
    for i in 0..nc {
        load[i] = integral(i);
        at_half[i] = value(i, 0.5);
    }
    Discrete {
        mass,
        damp,
        stiff,
        load,
        at_half,
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on the Legendre recurrence).
fn gauss(n: usize) -> (Vec<f64>, Vec<f64>) {
    let legendre = |z: f64| {
        let (mut p0, mut p1) = (1.0, z);
        for k in 2..=n {
            let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
            p0 = p1;
            p1 = p2;
        }
        (p1, n as f64 * (z * p1 - p0) / (z * z - 1.0))
    };
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..50 {
            let (p, dp) = legendre(z);
            z -= p / dp;
        }
        let (_, dp) = legendre(z);
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-12, "Gauss weights");
    (x, w)
}

#[test]
fn two_devices_agree_with_an_independent_galerkin_discretisation() {
    type Case = (f64, f64, Vec<Element>, Vec<(f64, Network)>);
    let cases: Vec<Case> = vec![
        // A TMD at 0.4 and a dashpot at the anchorage, taut.
        (
            0.0,
            0.0,
            vec![
                Element::Tmd {
                    at: 0.4,
                    mu: 0.02,
                    nu: 0.97,
                    eta: 0.1,
                },
                Element::Dashpot { at: 0.03, xi: 1.2 },
            ],
            vec![
                (0.4, Network::tmd(0.02, 0.97, 0.1)),
                (0.03, Network::viscous(1.2, None, None)),
            ],
        ),
        // Dashpots at both ends of a sagging cable with intrinsic damping, and a spring.
        (
            2.0,
            0.01,
            vec![
                Element::Dashpot { at: 0.02, xi: 1.5 },
                Element::Dashpot { at: 0.97, xi: 1.0 },
                Element::Spring { at: 0.6, k: 3.0 },
            ],
            vec![
                (0.02, Network::viscous(1.5, None, None)),
                (0.97, Network::viscous(1.0, None, None)),
                (0.6, Network::Spring(3.0)),
            ],
        ),
    ];
    for (lambda2, c, elements, networks) in cases {
        let system = System::new(lambda2, c, networks).unwrap();
        let sp = solve_modes(&system, 3);
        assert!(sp.verified, "λ² = {lambda2}");
        let reference = galerkin(lambda2, c, &elements, 60);
        // The complex modes (an over-damped real root lives on the short segment between the
        // anchorage and a dashpot, which 120 sines do not resolve).
        for m in sp.modes.iter().filter(|m| m.s.unwrap().im != 0.0) {
            let s = m.s.unwrap();
            let nearest = reference
                .iter()
                .map(|z| (*z - s).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest < 1e-7 * s.abs(),
                "λ² = {lambda2}: {:?} {} at {s:?}: Galerkin's nearest is {nearest:e} away",
                m.label,
                m.number
            );
            let zeta = m.zeta().unwrap();
            let gz = reference
                .iter()
                .min_by(|a, b| (**a - s).abs().total_cmp(&(**b - s).abs()))
                .map(|z| -z.re / z.abs())
                .unwrap();
            assert!((zeta - gz).abs() < 1e-6 * zeta, "ζ {zeta} vs {gz}");
        }
    }
}

#[test]
fn forced_response_with_two_devices_agrees_with_the_galerkin_discretisation() {
    use cabledamp::model::forced::Response;
    // A TMD at 0.45 and a dashpot at the anchorage on a sagging cable, c̄ = 0.01.
    let (lambda2, c) = (1.5, 0.01);
    let system = System::new(
        lambda2,
        c,
        vec![
            (0.45, Network::tmd(0.02, 0.95, 0.1)),
            (0.03, Network::viscous(1.0, None, None)),
        ],
    )
    .unwrap();
    let elements = [
        Element::Tmd {
            at: 0.45,
            mu: 0.02,
            nu: 0.95,
            eta: 0.1,
        },
        Element::Dashpot { at: 0.03, xi: 1.0 },
    ];
    // The uniform load's static part is no basis shape: its sine tail falls as K⁻³, 240 sines
    // for 1e-6.
    let reference = discretise(lambda2, c, &elements, 240);
    for w in [0.3, 0.8, 0.95, 1.0, 1.1, 1.7, 2.4] {
        let ours = system.midspan(w, c);
        let theirs = reference.midspan(w);
        assert!(
            (ours - theirs).abs() < 1e-6 * theirs.abs(),
            "ω = {w}: {ours:?} vs {theirs:?}"
        );
    }
    // One device: the system's response is the one-device Closed's.
    let one = System::new(0.0, 0.0, vec![(0.5, Network::tmd(0.02, 1.0, 0.1))]).unwrap();
    let closed = Closed::new(
        CableModel::Taut,
        Device::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 1.0,
            damping_ratio: 0.1,
        },
        0.5,
    );
    for w in [0.5, 0.9, 1.05, 1.3] {
        let (a, b) = (one.midspan(w, 0.01), closed.midspan(w, 0.01));
        assert!((a - b).abs() < 1e-12 * b.abs(), "ω = {w}");
    }
}

fn system_case(name: &str) -> String {
    format!("{}/cases/systems/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn modes_and_frf_take_a_device_list() {
    use crate::cli::{f, json_of};
    let path = system_case("tmd-plus-anchorage-viscous");
    let doc = json_of(&["modes", "--system", &path, "--modes", "3", "--json"]);
    assert_eq!(doc["verified"], true);
    assert_eq!(doc["devices"].as_array().unwrap().len(), 2);
    let modes = doc["modes"].as_array().unwrap();
    // The TMD (device 0) owns a damper mode; the cable modes 1..3 follow; the intrinsic
    // ζ1 = 0.1 % is part of every mode's damping.
    let damper: Vec<_> = modes.iter().filter(|m| m["device"] == 0).collect();
    assert_eq!(damper.len(), 1, "{modes:?}");
    assert_eq!(damper[0]["label"], "damper");
    let cable: Vec<_> = modes.iter().filter(|m| m["label"] == "cable").collect();
    assert_eq!(cable.len(), 3);
    // Each cable mode lists both devices' motion: the dashpot (to ground) strokes what the
    // cable does at it, a small part of the antinode amplitude at 2 % of L.
    for m in &cable {
        let motion = m["device_motion"].as_array().unwrap();
        assert_eq!(motion.len(), 2, "{m}");
        let dashpot = &motion[1];
        assert_eq!(f(&dashpot["stroke"]), f(&dashpot["participation"]));
        assert!(f(&dashpot["participation"]) < 0.1, "{m}");
    }
    assert!(cable.iter().all(|m| f(&m["zeta"]) > 0.001));
    // The same configuration in the library, built by hand, gives the same mode 1.
    let sys = cabledamp::case::system::load_system(std::path::Path::new(&path)).unwrap();
    let s = solve_modes(&sys.system, 3).cable(1).unwrap().s.unwrap();
    assert!((f(&cable[0]["s_im"]) - s.im).abs() < 1e-12);
    // frf: the two devices cut the first-mode peak.
    let frf = json_of(&["frf", "--system", &path, "--json"]);
    assert!(f(&frf["peak_ratio"]) < 0.05, "{frf}");
    assert!((f(&frf["cable_damping"]) - sys.system.intrinsic).abs() < 1e-15);
}

#[test]
fn the_flags_device_kinds_are_the_case_files() {
    // `modes --device spring` is the case kind `spring`; with --viscous-coef a dashpot beside
    // it, which a case writes as a viscous damper with a parallel spring. Both by the flags
    // (the closed forms) and by a --system file (the transfer-matrix function).
    use crate::cli::{f, json_of};
    let dir = tempfile::tempdir().unwrap();
    let flags = |extra: &[&str]| {
        let mut args = vec![
            "modes",
            "--lambda2",
            "0.5",
            "--position",
            "0.08",
            "--modes",
            "3",
        ];
        args.extend_from_slice(extra);
        args.push("--json");
        json_of(&args)
    };
    let file = |name: &str, device: &str| {
        let path = dir.path().join(name);
        let text = format!("[cable]\nlambda2 = 0.5\n\n[[devices]]\nposition = 0.08\n{device}\n");
        std::fs::write(&path, text).unwrap();
        json_of(&[
            "modes",
            "--system",
            path.to_str().unwrap(),
            "--modes",
            "3",
            "--json",
        ])
    };
    let pairs = [
        (
            flags(&["--device", "spring", "--spring-stiffness", "4"]),
            file("spring.toml", "kind = \"spring\"\nstiffness = 4.0"),
        ),
        (
            flags(&[
                "--device",
                "spring",
                "--spring-stiffness",
                "4",
                "--viscous-coef",
                "0.3",
            ]),
            file(
                "spring-dashpot.toml",
                "kind = \"viscous\"\nviscous_coef = 0.3\nparallel_stiffness = 4.0",
            ),
        ),
    ];
    for (damped, (by_flags, by_file)) in [false, true].into_iter().zip(pairs) {
        let cable = |doc: &serde_json::Value| -> Vec<(f64, f64)> {
            doc["modes"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|m| m["label"] == "cable")
                .map(|m| (f(&m["s_re"]), f(&m["s_im"])))
                .collect()
        };
        let (a, b) = (cable(&by_flags), cable(&by_file));
        assert_eq!(a.len(), 3, "{by_flags}");
        assert_eq!(b.len(), 3, "{by_file}");
        for ((ar, ai), (br, bi)) in a.iter().zip(&b) {
            assert!(
                (ar - br).abs() < 1e-9 && (ai - bi).abs() < 1e-9,
                "{a:?} vs {b:?}"
            );
        }
        // A spring alone stores energy: no damping; with the dashpot, mode 1 decays.
        assert_eq!(a[0].0 < -1e-4, damped, "{a:?}");
        assert!(a.iter().all(|(re, _)| damped || re.abs() < 1e-9), "{a:?}");
    }
}

#[test]
fn system_files_with_bad_devices_exit_2_naming_the_field() {
    use crate::cli::cabledamp;
    let dir = tempfile::tempdir().unwrap();
    let cable = "[cable]\nlambda2 = 0.5\n";
    let cases = [
        (
            "[[devices]]\nkind = \"viscous\"\nposition = 1.5\nviscous_coef = 1",
            "devices[0].position",
        ),
        (
            "[[devices]]\nkind = \"tmd\"\nposition = 0.5\nmass_ratio = -1\nfreq_ratio = 1\ndamping_ratio = 0.1",
            "devices[0].mass_ratio",
        ),
        (
            "[[devices]]\nkind = \"viscous\"\nposition = 0.3\nviscous_coef = 1\n[[devices]]\nkind = \"viscous\"\nposition = 0.3\nviscous_coef = 2",
            "devices[1].position",
        ),
        (
            "[[devices]]\nkind = \"spring\"\nposition = 0.5\nstiffness = -10",
            "statically unstable",
        ),
        (
            "[[devices]]\nkind = \"viscous\"\nposition_m = 3\nviscous_coef = 1",
            "devices[0].position_m",
        ),
    ];
    for (i, (devices, expect)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("{i}.toml"));
        std::fs::write(&path, format!("{cable}{devices}")).unwrap();
        for cmd in ["modes", "frf"] {
            let out = cabledamp(&[cmd, "--system", path.to_str().unwrap()]);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{devices}: {stderr}");
            assert!(stderr.contains(expect), "{devices}: {stderr}");
            assert!(out.stdout.is_empty());
        }
    }
    // The configuration flags are refused beside --system; a missing file is named.
    let ok = dir.path().join("0.toml");
    let out = cabledamp(&[
        "modes",
        "--system",
        ok.to_str().unwrap(),
        "--mass-ratio",
        "0.1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--mass-ratio"));
    let out = cabledamp(&["modes", "--system", "/nonexistent/x.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/x.toml"));
    // A device file is not read forever, for --system or a case (a bounded read).
    for args in [
        &["modes", "--system", "/dev/zero"][..],
        &["run", "/dev/zero"][..],
        &["simulate", "/dev/zero"][..],
    ] {
        let out = cabledamp(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("larger than"),
            "{args:?}"
        );
    }
    // `run` says where fixed device lists go.
    let run_case = dir.path().join("run.toml");
    std::fs::write(
        &run_case,
        std::fs::read_to_string(system_case("two-end-viscous")).unwrap(),
    )
    .unwrap();
    let out = cabledamp(&["run", run_case.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("modes --system"));
}

#[test]
fn the_shipped_configurations_are_verified() {
    for name in [
        "tmd-plus-anchorage-viscous",
        "two-end-viscous",
        "inerter-anchorage",
        "viscous-anchorage",
    ] {
        let sys =
            cabledamp::case::system::load_system(std::path::Path::new(&system_case(name))).unwrap();
        let sp = solve_modes(&sys.system, 3);
        assert!(sp.verified, "{name}");
        assert!(
            sp.modes.iter().all(|m| m.status == ModeStatus::Ok),
            "{name}"
        );
    }
}

#[test]
fn run_counts_intrinsic_cable_damping_in_the_total() {
    use cabledamp::case::parse;
    use cabledamp::refine::run_case;
    use cabledamp::sweep::{CpuBackend, Precision};
    struct Silent;
    impl cabledamp::sweep::SweepObserver for Silent {}
    impl cabledamp::refine::RefineObserver for Silent {}
    impl cabledamp::refine::RunObserver for Silent {}
    let text = include_str!("../cases/example-mid-span.toml");
    let damped_text = text.replace(
        "diameter_m = 0.225",
        "diameter_m = 0.225\nintrinsic_damping_ratio = 0.002",
    );
    assert_ne!(text, damped_text);
    let bare = parse(text, "bare.toml").unwrap();
    let damped = parse(&damped_text, "damped.toml").unwrap();
    assert_eq!(damped.file.intrinsic_damping_ratio, 0.002);
    let cpu = || CpuBackend::new(Precision::F64);
    let a = run_case(&bare, &mut cpu(), &Silent).unwrap();
    let b = run_case(&damped, &mut cpu(), &Silent).unwrap();
    assert!(b.spectra.iter().all(|s| s.verified));
    // Mode 1's bare ζ is 0.2 %; the max-min optimum of a 2 % TMD gains about that (the
    // intrinsic part of the damper mode, which is mostly the TMD's, is smaller).
    let gain = b.objective - a.objective;
    assert!(
        gain > 0.001 && gain < 0.0025,
        "{} → {}",
        a.objective,
        b.objective
    );
    // The damped cable's mode 2 (a node at the TMD) keeps exactly its intrinsic ζ = c̄/(2ω2).
    let sp = &b.spectra[0];
    let z2 = sp.cable(2).unwrap().zeta().unwrap();
    let c_bar = cabledamp::refine::intrinsic_at_nominal(&damped);
    let omega2 = cabledamp::model::bare_modes(
        &CableModel::from_lambda2(damped.file.cable.lambda2_at(1.0)),
        2,
    )[1]
    .freq;
    assert!((z2 - c_bar / (2.0 * omega2)).abs() < 1e-6, "{z2}");
}

#[test]
fn the_gpu_refuses_intrinsic_damping_with_the_reason() {
    use crate::cli::cabledamp;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("damped.toml");
    std::fs::write(
        &path,
        include_str!("../cases/example-mid-span.toml").replace(
            "diameter_m = 0.225",
            "diameter_m = 0.225\nintrinsic_damping_ratio = 0.002",
        ),
    )
    .unwrap();
    let out = cabledamp(&["run", path.to_str().unwrap(), "--backend", "gpu"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("intrinsic cable damping"), "{stderr}");
    let out = cabledamp(&["run", path.to_str().unwrap(), "--backend", "auto", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("the CPU backend") && stderr.contains("intrinsic"),
        "{stderr}"
    );
}

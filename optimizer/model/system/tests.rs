//! Unit tests of `model/system` (moved beside it: over 300 lines).

use super::*;
use crate::model::{Closed, Device};

fn points() -> Vec<C> {
    vec![
        C::new(-0.07, 1.15),
        C::new(-1.3, 0.4),
        C::new(0.01, 3.7),
        C::new(-3.0, 0.0),
        C::new(-0.02, 0.05),
        C::new(-40.0, 7.0),
    ]
}

fn single(device: Device<f64>) -> Network {
    device.network().expect("a device")
}

fn devices() -> Vec<Device<f64>> {
    vec![
        Device::Tmd {
            mass_ratio: 0.05,
            freq_ratio: 1.05,
            damping_ratio: 0.12,
        },
        Device::Viscous { coef: 0.4 },
        Device::SpringDashpot {
            stiffness: 3.0,
            coef: 0.2,
        },
        Device::SupportedViscous {
            coef: 0.9,
            support: 12.0,
        },
    ]
}

/// The ratio of two values that should be positive multiples of each other, checked.
fn assert_positive_multiple(ours: C, theirs: C, what: &str) {
    let ratio = ours / theirs;
    assert!(
        ratio.re > 0.0 && ratio.im.abs() < 1e-9 * ratio.re,
        "{what}: ratio {ratio:?} ({ours:?} vs {theirs:?})"
    );
}

#[test]
fn one_device_on_the_string_is_t() {
    // q·F is (T), to a positive constant (the network's D is monic, the spring-dashpot's
    // in docs/model.md §2 is πS); with it F' too: (T)' = k·(F + q·F').
    for dev in devices() {
        for r1 in [0.02, 0.27, 0.5] {
            let system = System::new(0.0, 0.0, vec![(r1, single(dev))]).unwrap();
            let closed = Closed::new(CableModel::Taut, dev, r1);
            let first = |s: C| s.scale(PI) * system.characteristic(s).f;
            let k = (closed.characteristic(C::new(-0.1, 0.7)).f / first(C::new(-0.1, 0.7))).re;
            assert!(k > 0.0);
            for s in points() {
                let ours = system.characteristic(s);
                let theirs = closed.characteristic(s);
                let q = s.scale(PI);
                let f = (q * ours.f).scale(k);
                let df = (ours.f.scale(PI) + q * ours.df).scale(k);
                let tol = 1e-10 * (theirs.f.abs() + theirs.df.abs());
                assert!(
                    (f - theirs.f).abs() < tol,
                    "{dev:?} {r1} {s:?}: {f:?} vs {:?}",
                    theirs.f
                );
                assert!((df - theirs.df).abs() < tol, "{dev:?} {r1} {s:?} df");
            }
        }
    }
}

#[test]
fn one_device_on_the_sagging_cable_is_s() {
    for lambda2 in [0.7, 60.0, f64::INFINITY] {
        for dev in devices() {
            let system = System::new(lambda2, 0.0, vec![(0.27, single(dev))]).unwrap();
            let closed = Closed::new(CableModel::Sag { lambda2 }, dev, 0.27);
            for s in points() {
                let b = s.scale(PI / 2.0);
                let ours = system.characteristic(s).f * (b * b * b * b).scale(4.0);
                assert_positive_multiple(ours, closed.characteristic(s).f, "(S)");
            }
        }
    }
}

/// Points S for the beam with ξ: `points()` and two within the degeneracy guard near
/// ±ξ/(2π).
fn beam_points(xi: f64) -> Vec<C> {
    let sb = xi / (2.0 * PI);
    let mut out = points();
    out.push(C::new(sb * (1.0 + 1e-4), 2e-4 * sb));
    out.push(C::new(-sb * (1.0 + 2e-3), 0.0));
    out
}

#[test]
fn one_device_on_the_beam_is_the_beam_s_function() {
    // The compound-matrix F of one device is D·t_D + N·t_N of model/beam.rs (derived from
    // the 4×4 continuity conditions in closed form) to a positive constant (the networks'
    // normalisation of N/D), with F' too, on both sides of the degeneracy guard.
    for ends in Ends::ALL {
        for xi in [6.0, 60.0, 700.0] {
            for dev in devices() {
                for r1 in [0.02, 0.3, 0.75] {
                    let system = System::new(0.0, 0.0, vec![(r1, single(dev))])
                        .unwrap()
                        .with_bending(xi, ends)
                        .unwrap();
                    let closed = Closed::new(CableModel::Beam { xi, ends }, dev, r1);
                    let at = C::new(-0.1, 0.7);
                    let k = closed.characteristic(at).f / system.characteristic(at).f;
                    assert!(k.re > 0.0 && k.im.abs() < 1e-9 * k.re, "{k:?}");
                    for s in beam_points(xi) {
                        let ours = system.characteristic(s);
                        let theirs = closed.characteristic(s);
                        let tol = 1e-9 * (theirs.f.abs() + theirs.df.abs());
                        let what = format!("{ends:?} ξ {xi} {dev:?} r {r1} S {s:?}");
                        assert!(
                            (ours.f * k - theirs.f).abs() < tol,
                            "{what}: {:?} vs {:?}",
                            ours.f * k,
                            theirs.f
                        );
                        assert!(
                            (ours.df * k - theirs.df).abs() < tol,
                            "{what}: F' {:?} vs {:?}",
                            ours.df * k,
                            theirs.df
                        );
                    }
                }
            }
        }
    }
}

/// det·ΠD_j/F at `s` of `devices` on the beam (ξ, ends) with intrinsic damping c̄: the
/// piecewise boundary-value problem's determinant (model/beam_field.rs) is affine in each
/// device term Z_j = πS·N_j/D_j, as F/ΠD_j is, with a factor of S alone, so this ratio
/// does not depend on the devices (F checked finite on the way).
fn boundary_value_ratio(
    devices: Vec<(f64, Network)>,
    c_bar: f64,
    (xi, ends): (f64, Ends),
    s: C,
) -> C {
    let system = System::new(0.0, c_bar, devices)
        .unwrap()
        .with_bending(xi, ends)
        .unwrap();
    let mut prod_d = C::one();
    let terms: Vec<(f64, C)> = system
        .devices
        .iter()
        .map(|d| {
            let z = d.ratio.eval(s);
            prod_d *= z.d;
            (d.position, s.scale(PI) * z.n / z.d)
        })
        .collect();
    let f = system.characteristic(s);
    assert!(f.f.is_finite() && f.df.is_finite(), "F {f:?}");
    crate::model::beam_field::determinant_with(s, c_bar, &terms, xi, ends) * prod_d / f.f
}

#[test]
fn several_devices_on_the_beam_have_the_boundary_value_problem_s_roots() {
    // An independent discretisation: the 4(p + 1)-square matrix of the beam's pieces with
    // its continuity and shear-jump conditions (model/beam_field.rs). Its determinant is
    // affine in each device term Z_j = q·N_j/D_j, as F/ΠD_j is, with a factor of S alone:
    // det·ΠD_j/F must not depend on the devices.
    let sets: [Vec<(f64, Network)>; 3] = [
        vec![
            (0.03, Network::viscous(0.5, None, None)),
            (0.45, Network::tmd(0.02, 0.95, 0.1)),
        ],
        vec![
            (0.03, Network::tmd(0.05, 1.3, 0.3)),
            (0.45, Network::viscous(2.0, Some(-1.0), Some(30.0))),
        ],
        vec![
            (0.03, Network::viscous(0.1, Some(5.0), None)),
            (0.45, Network::tmd(0.01, 2.0, 0.05)),
        ],
    ];
    let third = (0.9, Network::tmd(0.03, 0.8, 0.2));
    for ends in Ends::ALL {
        for xi in [8.0, 50.0, 150.0] {
            for s in [
                C::new(-0.07, 1.15),
                C::new(-0.3, 2.6),
                C::new(-2.0, 0.0),
                C::new(0.05, 4.2),
            ] {
                // Intrinsic damping enters both as κ² = π²(S² + c̄S).
                for (with_third, c_bar) in [(false, 0.0), (true, 0.0), (false, 0.05), (true, 0.05)]
                {
                    let ratios: Vec<C> = sets
                        .iter()
                        .map(|set| {
                            let mut devices = set.clone();
                            if with_third {
                                devices.push(third.clone());
                            }
                            boundary_value_ratio(devices, c_bar, (xi, ends), s)
                        })
                        .collect();
                    for r in &ratios[1..] {
                        assert!(
                            (*r / ratios[0] - C::one()).abs() < 1e-8,
                            "{ends:?} ξ {xi} c̄ {c_bar} S {s:?} third {with_third}: {ratios:?}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn random_beam_systems_have_the_boundary_value_problem_s_roots() {
    // The fixed sets above, randomised (fixed seed, 300 cases): 1–4 devices of five kinds at random
    // positions, ξ log-uniform in 5–2000, either ends, S anywhere in the band the
    // solver searches (the degeneracy guard included). At each S two device sets at the
    // same positions give the same det·ΠD_j/F.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let network = |u: &mut dyn FnMut() -> f64| -> Network {
        let x = u();
        match (u() * 5.0) as usize {
            0 => Network::viscous(0.05 + 5.0 * x, None, None),
            1 => Network::tmd(0.005 + 0.05 * x, 0.7 + u(), 0.02 + 0.5 * u()),
            2 => Network::inerter(0.01 + x, 0.7 + u(), 0.02 + 0.5 * u()),
            3 => Network::viscous(0.1 + 3.0 * x, Some(0.5 + 5.0 * u()), None),
            _ => Network::viscous(0.1 + 3.0 * x, None, Some(1.0 + 50.0 * u())),
        }
    };
    for case in 0..300 {
        let p = 1 + (uniform() * 4.0) as usize;
        let mut positions: Vec<f64> = Vec::new();
        while positions.len() < p {
            let r = 0.01 + 0.98 * uniform();
            if positions.iter().all(|q: &f64| (q - r).abs() > 0.01) {
                positions.push(r);
            }
        }
        let guard = case % 10 == 0;
        // Inside the guard circle around ξ/2π the string-like family grows like e^{ξ/2}
        // over a piece: the boundary-value problem (unscaled) overflows beyond ξ ≈ 200.
        let xi = 5.0 * (if guard { 40f64 } else { 400f64 }).powf(uniform());
        let ends = if uniform() < 0.5 {
            Ends::Clamped
        } else {
            Ends::Hinged
        };
        let c_bar = if uniform() < 0.5 {
            0.0
        } else {
            0.1 * uniform()
        };
        // The families meet where S² + c̄S = ξ²/(4π²).
        let meet = 0.5 * ((c_bar * c_bar + xi * xi / (PI * PI)).sqrt() - c_bar);
        let s = if guard {
            C::new(meet * (1.0 + 0.002 * (uniform() - 0.5)), 0.01 * uniform())
        } else {
            C::new(-3.0 * uniform() + 0.2, 8.0 * uniform())
        };
        let ratio =
            |devices: Vec<(f64, Network)>| boundary_value_ratio(devices, c_bar, (xi, ends), s);
        let first: Vec<(f64, Network)> = positions
            .iter()
            .map(|&r| (r, network(&mut uniform)))
            .collect();
        let second: Vec<(f64, Network)> = positions
            .iter()
            .map(|&r| (r, network(&mut uniform)))
            .collect();
        let (a, b) = (ratio(first.clone()), ratio(second.clone()));
        assert!(
            (b / a - C::one()).abs() < 1e-7,
            "case {case}: {ends:?} ξ {xi} c̄ {c_bar} S {s:?} {first:?} / {second:?}: {a:?} vs {b:?}"
        );
    }
}

#[test]
fn the_damped_bare_beam_has_mass_proportional_modal_damping() {
    // Mass-proportional damping keeps the undamped beam's modes: S² + c̄S + ω_n² = 0, with
    // ω_n the hinged beam's n√(1 + (nπ/ξ)²) or the clamped beam's (model/bare.rs), as a
    // system without devices and as one device of no impedance.
    let c_bar = 0.04;
    for ends in Ends::ALL {
        for xi in [8.0, 120.0] {
            let model = CableModel::Beam { xi, ends };
            let bare = crate::model::bare_modes(&model, 4);
            let system = System::new(0.0, c_bar, vec![])
                .unwrap()
                .with_bending(xi, ends)
                .unwrap();
            let one = Closed::new(model, Device::None, 0.3).with_intrinsic(c_bar);
            let (a, b) = (
                crate::roots::solve_modes(&system, 4),
                crate::roots::solve_modes(&one, 4),
            );
            assert!(a.verified && b.verified);
            for n in 1..=4 {
                let w = bare[n - 1].freq;
                if ends == Ends::Hinged {
                    let k = n as f64 * PI / xi;
                    assert!((w / (n as f64 * (1.0 + k * k).sqrt()) - 1.0).abs() < 1e-12);
                }
                let want = C::new(-0.5 * c_bar, (w * w - 0.25 * c_bar * c_bar).sqrt());
                for got in [a.cable(n), b.cable(n)] {
                    let got = got.unwrap().s.unwrap();
                    assert!(
                        (got - want).abs() < 1e-10 * w,
                        "{ends:?} ξ {xi} mode {n}: {got:?} vs {want:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn four_devices_on_a_very_slender_beam_are_the_string_s() {
    // ξ = 10⁵ (the top of the range): the beam's roots with four devices (a dashpot, a TMD
    // and a tuned inerter 2·10⁻⁶ L apart, a negative spring) tend to the string's
    // transfer-matrix roots, O(1/ξ) away, through the compound-matrix code's whole range
    // of scales (boundary layers of width 10⁻⁵).
    let devices = vec![
        (0.02, Network::viscous(3.0, None, None)),
        (0.3, Network::tmd(0.02, 1.0, 0.1)),
        (0.300002, Network::inerter(0.1, 2.0, 0.05)),
        (0.99, Network::Spring(-0.5)),
    ];
    let string = System::new(0.0, 0.0, devices.clone()).unwrap();
    let reference = crate::roots::solve_modes(&string, 3);
    for ends in Ends::ALL {
        let beam = System::new(0.0, 0.0, devices.clone())
            .unwrap()
            .with_bending(1e5, ends)
            .unwrap();
        beam.check_stable().unwrap();
        let spectrum = crate::roots::solve_modes(&beam, 3);
        assert!(spectrum.verified);
        for n in 1..=3 {
            let (a, b) = (
                spectrum.cable(n).unwrap().s.unwrap(),
                reference.cable(n).unwrap().s.unwrap(),
            );
            assert!(
                (a - b).abs() < 1e-4 * b.abs(),
                "{ends:?} mode {n}: {a:?} vs {b:?}"
            );
        }
    }
}

#[test]
fn beam_derivative_matches_finite_differences() {
    // F carries e^{−Re σ}, σ = p₁ + p₂ (module docs of model/system/beam.rs): unscale,
    // then difference, away from and within the degeneracy guard.
    for ends in Ends::ALL {
        let xi = 40.0;
        let system = System::new(
            0.0,
            0.0,
            vec![
                (0.6, Network::tmd(0.02, 0.9, 0.1)),
                (0.03, Network::viscous(0.5, Some(-2.0), Some(40.0))),
            ],
        )
        .unwrap()
        .with_bending(xi, ends)
        .unwrap();
        let unscaled = |s: C| {
            let q2 = (s * s).scale(PI * PI);
            let w = (C::one() - q2.scale(4.0 / (xi * xi))).sqrt();
            let p1 = (q2.scale(2.0) / (w + 1.0)).sqrt();
            let p2 = (w + 1.0).scale(0.5 * xi * xi).sqrt();
            (p1.re + p2.re).exp()
        };
        let h = 1e-6;
        for s in [
            C::new(-0.07, 1.15),
            C::new(-0.4, 2.6),
            C::new(6.3662, 0.001),
        ] {
            let f = |z: C| system.characteristic(z).f.scale(unscaled(z));
            let fd = (f(s + C::new(h, 0.0)) - f(s - C::new(h, 0.0))).scale(0.5 / h);
            let an = system.characteristic(s).df.scale(unscaled(s));
            assert!(
                (fd - an).abs() < 1e-6 * (f(s).abs() + an.abs()),
                "{ends:?} {s:?}: {fd:?} vs {an:?}"
            );
        }
    }
}

#[test]
fn derivative_matches_finite_differences() {
    let two = System::new(
        2.0,
        0.03,
        vec![
            (0.6, Network::tmd(0.02, 0.9, 0.1)),
            (0.03, Network::viscous(0.5, Some(-2.0), Some(40.0))),
        ],
    )
    .unwrap();
    // The returned F is the true one times e^{−|Re q|}, q = π√(S² + c̄S) (one factor per
    // unit length): unscale, then difference.
    let unscaled = |s: C| {
        let q = (s * s + s.scale(0.03)).sqrt().scale(PI);
        q.re.abs().exp()
    };
    let h = 1e-6;
    for s in [C::new(-0.07, 1.15), C::new(-0.4, 2.6), C::new(-0.01, 0.1)] {
        let f = |z: C| two.characteristic(z).f.scale(unscaled(z));
        let fd = (f(s + C::new(h, 0.0)) - f(s - C::new(h, 0.0))).scale(0.5 / h);
        let an = two.characteristic(s).df.scale(unscaled(s));
        assert!(
            (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
            "{s:?}: {fd:?} vs {an:?}"
        );
    }
}

#[test]
fn dashpot_pair_closed_form_is_the_transfer_matrix_function() {
    // The pair's closed form (characteristic.rs, Dashpot) against this module's
    // transfer-matrix F of the same two devices: q·F (string) or 4b⁴·F (sagging cable) is
    // a positive multiple of it at every S, the device on either side of the dashpot; and
    // its F' matches a central difference of the unscaled F (scale e^{−|Re πS|}).
    let cases = [(0.4, 0.03, 0.8), (0.03, 0.6, 2.0), (0.5, 0.97, 0.3)];
    for lambda2 in [0.0, 0.7, 60.0, f64::INFINITY] {
        for &(r1, rv, xi) in &cases {
            for dev in devices() {
                let system = System::new(
                    lambda2,
                    0.0,
                    vec![(r1, single(dev)), (rv, Network::Dashpot(xi))],
                )
                .unwrap();
                let pair = Closed::new(CableModel::from_lambda2(lambda2), dev, r1)
                    .with_dashpot(crate::model::Dashpot {
                        position: rv,
                        coef: xi,
                    })
                    .unwrap();
                match dev {
                    Device::SpringDashpot { .. } | Device::SupportedViscous { .. } => {
                        assert!(system.closed_form().is_none())
                    }
                    _ => {
                        let (found, index) = system.closed_form().unwrap();
                        assert_eq!(index, 0);
                        for (x, y) in [
                            (found.position, r1),
                            (found.dashpot.unwrap().position, rv),
                            (found.dashpot.unwrap().coef, xi),
                        ] {
                            assert!((x - y).abs() < 1e-12);
                        }
                        use crate::model::VarName as P;
                        for p in [P::MassRatio, P::FreqRatio, P::DampingRatio, P::ViscousCoef] {
                            let (x, y) = (found.device.param(p), dev.param(p));
                            assert_eq!(x.is_some(), y.is_some(), "{p:?}");
                            if let (Some(x), Some(y)) = (x, y) {
                                assert!((x - y).abs() < 1e-12, "{p:?}");
                            }
                        }
                    }
                }
                for s in points() {
                    let b = s.scale(PI / 2.0);
                    let factor = if lambda2 == 0.0 {
                        s.scale(PI)
                    } else {
                        (b * b * b * b).scale(4.0)
                    };
                    let what = format!("λ² {lambda2} {dev:?} r1 {r1} rv {rv} at {s:?}");
                    assert_positive_multiple(
                        system.characteristic(s).f * factor,
                        pair.characteristic(s).f,
                        &what,
                    );
                    let unscaled = |z: C| pair.characteristic(z).f.scale((PI * z.re).abs().exp());
                    let h = 1e-6 * (1.0 + s.abs());
                    let fd = (unscaled(s + C::new(h, 0.0)) - unscaled(s - C::new(h, 0.0)))
                        .scale(0.5 / h);
                    let an = pair.characteristic(s).df.scale((PI * s.re).abs().exp());
                    assert!(
                        (fd - an).abs() <= 1e-5 * an.abs().max(unscaled(s).abs()),
                        "{what}: F' {an:?} vs {fd:?}"
                    );
                }
            }
        }
    }
    // The verified solver on both forms finds the same spectrum.
    for lambda2 in [0.0, 1.5] {
        let tmd = devices()[0];
        let system = System::new(
            lambda2,
            0.0,
            vec![(0.3, single(tmd)), (0.02, Network::Dashpot(1.2))],
        )
        .unwrap();
        let pair = Closed::new(CableModel::from_lambda2(lambda2), tmd, 0.3)
            .with_dashpot(crate::model::Dashpot {
                position: 0.02,
                coef: 1.2,
            })
            .unwrap();
        let a = crate::roots::solve_modes(&system, 5);
        let b = crate::roots::solve_modes(&pair, 5);
        assert!(a.verified && b.verified, "λ² {lambda2}");
        for n in 1..=5 {
            let (x, y) = (
                a.cable(n).unwrap().s.unwrap(),
                b.cable(n).unwrap().s.unwrap(),
            );
            assert!(
                (x - y).abs() < 1e-9 * x.abs(),
                "λ² {lambda2} mode {n}: {x:?} vs {y:?}"
            );
        }
        let (x, y) = (
            a.damper().unwrap().s.unwrap(),
            b.damper().unwrap().s.unwrap(),
        );
        assert!((x - y).abs() < 1e-9 * x.abs(), "λ² {lambda2} damper");
    }
}

#[test]
fn series_and_closed_forms_agree_at_the_switch() {
    for w in [C::new(3.99, 0.01), C::new(-2.0, 3.46), C::new(0.0, -3.999)] {
        for l in [1.0, 0.3] {
            let w = w.scale(1.0 / (l * l));
            let a = even_functions(Jet { v: w, d: C::one() }, w.sqrt(), l, true);
            let wb = w.scale(1.0 + 2e-3);
            let b = even_functions(Jet { v: wb, d: C::one() }, wb.sqrt(), l, true);
            // Both sides of |w|l² = 4 (a just inside, b just outside when |w|l² ≈ 4):
            // values and derivatives agree to the step's first order.
            for (x, y) in [
                (a.e0, b.e0),
                (a.e1, b.e1),
                (a.e2, b.e2),
                (a.e3, b.e3),
                (a.e5, b.e5),
            ] {
                let predicted = (x.v + x.d * (wb - w)).scale(1.0 / a.sigma);
                let got = y.v.scale(1.0 / b.sigma);
                assert!(
                    (predicted - got).abs() < 1e-5 * got.abs(),
                    "w = {w:?}, l = {l}: {predicted:?} vs {got:?}"
                );
            }
        }
    }
}

#[test]
fn intrinsic_damping_gives_the_bare_string_c_over_2n() {
    // q² = π²(S² + c̄S): the bare string's roots are S² + c̄S + n² = 0, ζ = c̄/(2n).
    let c = 0.04;
    let bare = System::new(0.0, c, vec![]).unwrap();
    for n in 1..=3 {
        let n = n as f64;
        let s = C::new(-c / 2.0, (n * n - c * c / 4.0).sqrt());
        let v = bare.characteristic(s);
        assert!(v.f.abs() < 1e-12 * v.df.abs(), "mode {n}: {v:?}");
    }
}

#[test]
fn bad_systems_are_refused() {
    let v = || Network::viscous(0.1, None, None);
    assert!(matches!(
        System::new(0.0, 0.0, vec![(1.0, v())]),
        Err(SystemError::Position { index: 0, .. })
    ));
    assert!(matches!(
        System::new(0.0, 0.0, vec![(0.3, v()), (f64::NAN, v())]),
        Err(SystemError::Position { index: 1, .. })
    ));
    assert!(matches!(
        System::new(0.0, 0.0, vec![(0.3, v()), (0.1, v()), (0.3, v())]),
        Err(SystemError::Overlap {
            first: 0,
            second: 2,
            ..
        })
    ));
    assert!(matches!(
        System::new(0.0, 0.0, vec![(0.3, v()); 5]),
        Err(SystemError::TooMany(5))
    ));
    assert!(matches!(
        System::new(-1.0, 0.0, vec![(0.3, v())]),
        Err(SystemError::Cable { .. })
    ));
    assert!(matches!(
        System::new(0.0, 0.0, vec![(0.3, Network::tmd(-0.01, 1.0, 0.1))]),
        Err(SystemError::Network { index: 0, .. })
    ));
}

#[test]
fn negative_stiffness_beyond_the_cables_is_unstable() {
    // A spring k̄ at r1 against the string's static stiffness 1/(r1·r2): unstable below
    // k̄ = −1/(r1·r2).
    let r1: f64 = 0.1;
    let limit = -1.0 / (r1 * (1.0 - r1));
    let at = |k: f64| {
        System::new(0.0, 0.0, vec![(r1, Network::viscous(0.05, Some(k), None))])
            .unwrap()
            .check_stable()
    };
    assert_eq!(at(0.9 * limit), Ok(()));
    assert!(matches!(at(1.1 * limit), Err(SystemError::Unstable { .. })));
    // The sagging cable is stiffer: the same spring that buckles the string is held.
    let sag = System::new(
        50.0,
        0.0,
        vec![(r1, Network::viscous(0.05, Some(1.1 * limit), None))],
    )
    .unwrap();
    assert_eq!(sag.check_stable(), Ok(()));
}

#[test]
fn one_device_systems_take_their_closed_form() {
    // Every kind the closed forms know, on the string, the sagging cable, the beam and with
    // intrinsic damping: the system's fast path gives back the device as built, and its
    // verified roots are the transfer-matrix function's (an independent evaluation).
    use crate::roots::solve_modes;
    type Cable = (f64, f64, Option<(f64, Ends)>);
    let cables: Vec<Cable> = vec![
        (0.0, 0.0, None),
        (0.7, 0.0, None),
        (60.0, 0.0, None),
        (0.0, 0.03, None),
        (0.7, 0.03, None),
        (0.0, 0.0, Some((40.0, Ends::Clamped))),
        (0.0, 0.03, Some((25.0, Ends::Hinged))),
    ];
    for (lambda2, intrinsic, bending) in cables {
        for dev in devices() {
            let mut system = System::new(lambda2, intrinsic, vec![(0.27, single(dev))]).unwrap();
            if let Some((xi, ends)) = bending {
                system = system.with_bending(xi, ends).unwrap();
            }
            let what = format!("{dev:?} on λ² = {lambda2}, c̄ = {intrinsic}, {bending:?}");
            let (closed, index) = system.closed_form().expect(&what);
            assert_eq!(index, 0);
            assert_eq!(closed.model, system.model(), "{what}");
            assert_eq!(closed.intrinsic, intrinsic, "{what}");
            assert!((closed.position - 0.27).abs() < 1e-15, "{what}");
            assert!(closed.dashpot.is_none());
            use crate::model::VarName as P;
            for p in [
                P::MassRatio,
                P::FreqRatio,
                P::DampingRatio,
                P::ViscousCoef,
                P::ParallelStiffness,
                P::SupportStiffness,
            ] {
                let (x, y) = (closed.device.param(p), dev.param(p));
                assert_eq!(x.is_some(), y.is_some(), "{what}: {p:?}");
                if let (Some(x), Some(y)) = (x, y) {
                    assert!((x - y).abs() < 1e-12 * y.abs().max(1.0), "{what}: {p:?}");
                }
            }
            let (fast, slow) = (solve_modes(&closed, 3), solve_modes(&system, 3));
            assert!(fast.verified && slow.verified, "{what}");
            for n in 1..=3 {
                let (a, b) = (fast.cable(n).unwrap(), slow.cable(n).unwrap());
                let (a, b) = (a.s.unwrap(), b.s.unwrap());
                assert!(
                    (a - b).abs() < 1e-9 * b.abs(),
                    "{what}: mode {n}: {a:?} vs {b:?}"
                );
            }
        }
    }
}

#[test]
fn other_systems_have_no_closed_form() {
    // The transfer-matrix function is their only one: a network of no closed-form shape,
    // three devices, and a pair beside a dashpot with intrinsic damping or bending.
    let tmd = single(devices()[0]);
    let inerter_alone = Network::Series(vec![Network::Dashpot(0.3), Network::Inerter(0.02)]);
    let none = [
        System::new(0.0, 0.0, vec![(0.3, inerter_alone)]).unwrap(),
        System::new(
            0.0,
            0.0,
            vec![
                (0.1, tmd.clone()),
                (0.5, Network::Dashpot(0.2)),
                (0.9, Network::Dashpot(0.2)),
            ],
        )
        .unwrap(),
        System::new(
            0.0,
            0.02,
            vec![(0.4, tmd.clone()), (0.05, Network::Dashpot(0.2))],
        )
        .unwrap(),
        System::new(
            0.0,
            0.0,
            vec![(0.4, tmd.clone()), (0.05, Network::Dashpot(0.2))],
        )
        .unwrap()
        .with_bending(30.0, Ends::Clamped)
        .unwrap(),
    ];
    for system in none {
        assert!(system.closed_form().is_none(), "{system:?}");
    }
    // A TMD network with no spring is no TMD.
    assert!(Device::of_network(&Network::tmd(0.02, 0.0, 0.1)).is_none());
}

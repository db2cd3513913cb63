use super::*;

/// The 93 m example cable (docs/model.md §8).
const L: f64 = 93.0;
const M: f64 = 114.09;
const T: f64 = 5.017e6;

fn string(position: f64, sines: usize) -> CableTd {
    CableTd::new(L, M, T, 0.0, sines, &[position])
}

#[test]
fn the_slider_step_is_its_law_integrated() {
    // dz/dr = (1 − (z/ρ)²)/δ while |z| grows, 1/δ while it falls; RK4 on a fine step.
    let (rho, delta) = (0.6, 2e-4);
    let law = |z: f64, dr: f64| {
        if dr * z > 0.0 {
            (1.0 - (z / rho) * (z / rho)) / delta
        } else {
            1.0 / delta
        }
    };
    for &(z0, dr) in &[
        (0.3, 1e-4),
        (-0.3, 2e-4),
        (-0.5, 5e-4),
        (0.59, -3e-4),
        (0.0, -1e-4),
    ] {
        let (got, _, _) = slide(z0, dr, (dr.abs() / (rho * delta)).tanh(), rho, delta);
        let steps = 200_000;
        let h = dr / steps as f64;
        let mut z: f64 = z0;
        for _ in 0..steps {
            // The branch is set by the sign of z·dr; RK4 within a branch.
            let f = |z: f64| law(z, dr) * h;
            let k1 = f(z);
            let k2 = f(z + 0.5 * k1);
            let k3 = f(z + 0.5 * k2);
            let k4 = f(z + k3);
            z += (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
        }
        assert!(
            (got - z).abs() < 1e-6 * rho,
            "z0 {z0} dr {dr}: {got} vs {z}"
        );
    }
}

#[test]
fn a_viscous_element_s_orbit_is_the_linear_mode() {
    // The exact characteristic equation's mode 1 with a dashpot at 0.05 L (the root finder)
    // against the orbit on the 60-sine modal model.
    use crate::model::characteristic::{CableModel, Closed};
    use crate::model::device::Device;
    let pos = 0.05;
    let w0 = std::f64::consts::PI / L * (T / M).sqrt();
    let coef_nd = 0.5 / (pos * std::f64::consts::PI); // near the optimum, ζ ≈ 2.5 %
    let coef = coef_nd * 2.0 * M * L * w0;
    let sys = Closed::new(CableModel::Taut, Device::Viscous { coef: coef_nd }, pos);
    let s = crate::roots::solve_modes(&sys, 1)
        .cable(1)
        .unwrap()
        .s
        .unwrap();
    let want = -s.re / s.abs();
    let lin = Linear::new(&string(pos, 60), pos, 0.0, None);
    let law = Law::Viscous { coef };
    let o = orbit(&lin, &law, 1e-3, &guess_from(s.im * w0, want)).expect("orbit");
    assert!((o.zeta / want - 1.0).abs() < 1e-6, "{} vs {want}", o.zeta);
    assert!((o.omega_rad_s / (s.im * w0) - 1.0).abs() < 1e-9);
    assert!(o.next.harmonics.iter().all(|h| h.abs() < 1e-9));
}

#[test]
fn a_friction_damper_on_a_string_locks_where_the_pinned_mode_carries_its_yield_force() {
    // Pinned at a = ξL, mode 1 is the long segment's: the pin's reaction T·πA/(L − a) at
    // antinode amplitude A, so it locks below A = F_y·(L − a)/(πT) (the slider's pre-yield
    // displacement 10⁻⁶ m makes the stuck element nearly rigid).
    let pos = 0.03;
    let fy = 2.0e4;
    let law = Law::Slider {
        c0: 0.0,
        reference_yield_n: fy,
        ratio: 1.0,
        pre_yield_m: 1e-6,
    };
    let lin = Linear::new(&string(pos, 60), pos, 0.0, None);
    let w_pinned = std::f64::consts::PI / (L * (1.0 - pos)) * (T / M).sqrt();
    let a = lock_up_amplitude(&lin, &law, w_pinned, 0.0).expect("stuck mode");
    let want = fy * L * (1.0 - pos) / (std::f64::consts::PI * T);
    assert!((a / want - 1.0).abs() < 2e-3, "{a} vs {want}");
}

/// The slider's pre-yield displacement of the friction tests, m (the time domain's D/1000).
const FRICTION_PRE_YIELD_M: f64 = 2.25e-4;

/// A pure friction damper of yield force `fy` (N) at ξ = `pos` on the 93 m cable with sag
/// `lambda2` (30 sines): the modal cable, its linear part, the slider, ω1 (rad/s) and the exact
/// lock-up amplitude (m).
fn friction_damper(pos: f64, fy: f64, lambda2: f64) -> (CableTd, Linear, Law, f64, f64) {
    let cable = CableTd::new(L, M, T, lambda2, 30, &[pos]);
    let lin = Linear::new(&cable, pos, 0.0, None);
    let law = Law::Slider {
        c0: 0.0,
        reference_yield_n: fy,
        ratio: 1.0,
        pre_yield_m: FRICTION_PRE_YIELD_M,
    };
    let w1 = cable.omega[0];
    let a_lock = lock_up_amplitude(&lin, &law, w1, 0.0).expect("stuck mode");
    (cable, lin, law, w1, a_lock)
}

/// Orbits from antinode amplitude `top` down to `top`·`ratio` on `count` log-spaced
/// amplitudes, each from the one above (the first from `guess` at a stroke of 0.09 of the
/// amplitude); the amplitudes without one left out.
fn orbits_down(
    lin: &Linear,
    law: &Law,
    (top, ratio, count): (f64, f64, usize),
    guess: Guess,
) -> Vec<Orbit> {
    let mut orbits: Vec<Orbit> = Vec::new();
    let mut g = guess;
    for i in 0..count {
        let a = top * ratio.powf(i as f64 / (count - 1) as f64);
        let x = orbits
            .last()
            .map_or(0.09 * a, |o| o.stroke_m * a / o.amplitude_m);
        if let Some(o) = orbit_at_amplitude(lin, law, a, x, &g) {
            g = o.next.clone();
            orbits.push(o);
        }
    }
    orbits
}

/// A free decay of the time domain's model (the same modal cable, the element's law
/// integrated by Dormand–Prince), released from sin(πx) at antinode amplitude `a0`, or from
/// an orbit's state where `from` is given: ζ per cycle against the energy of the cycle (J),
/// as `simulate` reads it.
pub(super) fn time_domain_decay(
    cable: &CableTd,
    (position, tmd): (f64, Option<(f64, f64)>),
    element: crate::model::mr::MrModel,
    pre_yield_m: f64,
    (a0, period_s, cycles): (f64, f64, f64),
    from: Option<&Release>,
) -> Vec<(f64, f64)> {
    use crate::simulate::integrate::{Tolerance, integrate};
    use crate::simulate::metrics::energy_decay;
    use crate::simulate::plant::{Element, Load, Mount, Plant};
    let n = cable.len();
    let plant = Plant {
        cable: cable.clone(),
        damping_rate: 0.0,
        position,
        psi_device: cable.at(position),
        mount: match tmd {
            Some((mass_kg, stiffness_n_per_m)) => Mount::Tmd {
                mass_kg,
                stiffness_n_per_m,
            },
            None => Mount::Grounded,
        },
        element: Element::new(element, pre_yield_m, 1.0),
        passive: Vec::new(),
        load: Load::None,
        psi_load: vec![0.0; n],
        sensors_psi: Vec::new(),
    };
    let l = plant.state_index(0);
    let mut y0 = vec![0.0; l.len()];
    let eta = cable.project(|x| a0 * (std::f64::consts::PI * x).sin());
    y0[..n].copy_from_slice(&eta);
    if let Some(m) = l.mass {
        y0[m] = eta.iter().zip(&plant.psi_device).map(|(a, b)| a * b).sum();
    }
    if let Some(r) = from {
        l.start_on(&mut y0, r);
    }
    let dt = period_s / 64.0;
    let count = (cycles * 64.0).round() as usize;
    let samples: Vec<f64> = (1..=count).map(|i| i as f64 * dt).collect();
    let mut energy = vec![plant.energy(&l, &y0)];
    let tol = Tolerance {
        rtol: 1e-9,
        atol: 1e-12,
        max_steps: 50_000_000,
    };
    let mut rates = |t: f64, y: &[f64], d: &mut [f64]| {
        let k = plant.kinematics(&l, y);
        let z = &y[l.element..l.element + l.element_len];
        let f = plant.element.force(k.u, k.du, z, 1.0);
        plant.rates(&l, t, y, &k, f, 1.0, d);
    };
    integrate(&mut rates, 0.0, &y0, &samples, 1e-5, tol, |_, y| {
        energy.push(plant.energy(&l, y));
    })
    .expect("the decay integrates");
    let e0 = energy[0];
    energy_decay(&energy, dt, period_s, 1.0)
        .into_iter()
        .map(|p| (p.amplitude_m * p.amplitude_m * e0, p.zeta))
        .collect()
}

#[test]
fn a_grounded_friction_damper_decays_as_its_nonlinear_mode_predicts() {
    // A friction damper (F_y = 3.5 kN, the time domain's slider with δ = 0.225 mm) at 0.03 L
    // of the 93 m cable with sag (λ² = 2: modes 1 and 3 not commensurate), released from
    // sin(πx) at 10 times its lock-up amplitude, integrated for 40 cycles by the time
    // domain's Dormand–Prince (tolerance 1e-9) on the same modal cable: ζ per cycle from the
    // energy, as `simulate` reads it, against the nonlinear mode at the same energy (the
    // first three cycles, the release's transient, left out). Measured: within 2 % from 10
    // to 4 times the lock-up amplitude.
    use crate::model::mr::{CurrentLaw, MrModel};
    let (pos, fy, delta) = (0.03, 3.5e3, FRICTION_PRE_YIELD_M);
    let (cable, lin, law, w1, a_lock) = friction_damper(pos, fy, 2.0);
    let mut orbits = orbits_down(&lin, &law, (12.0 * a_lock, 0.25, 30), guess_from(w1, 0.004));
    assert!(orbits.len() >= 28, "{} orbits of 30", orbits.len());
    orbits.sort_by(|a, b| a.energy_j.total_cmp(&b.energy_j));
    let pairs: Vec<(f64, f64)> = orbits.iter().map(|o| (o.energy_j, o.zeta)).collect();
    let element = MrModel::Bingham {
        c0: CurrentLaw::Fixed(0.0),
        yield_force: CurrentLaw::Fixed(fy),
    };
    let period = std::f64::consts::TAU / w1;
    let release = (10.0 * a_lock, period, 40.0);
    let decay = time_domain_decay(&cable, (pos, None), element, delta, release, None);
    let mut compared = 0;
    for (e, zeta) in decay.iter().skip(3) {
        if let Some(want) = zeta_at_energy(&pairs, *e) {
            assert!(
                (want / zeta - 1.0).abs() < 0.03,
                "E {e}: mode {want} decay {zeta}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 30, "{compared} cycles compared");
}

/// Spencer's damper (docs/model.md §11) with forces ×40 at 1 V, as the orbit sees it.
fn spencer_at_one_volt() -> (crate::model::mr::MrModel, Law) {
    use crate::model::mr::{MrElement, MrModel, SPENCER_1997};
    let element = MrModel::BoucWen {
        params: SPENCER_1997,
        force_scale: 40.0,
        volts_per_a: 1.0,
    };
    let MrElement::BoucWen { params, command_v } = element.at(1.0) else {
        unreachable!("a Bouc–Wen model gives a Bouc–Wen element")
    };
    (element, Law::BoucWen { params, command_v })
}

#[test]
fn a_bouc_wen_element_s_orbit_on_a_harmonic_stroke_is_its_first_harmonic() {
    // On a sinusoidal stroke (no higher harmonics, σ = 0) the cycle on the orbit's grid gives
    // the force's first harmonic the element's own first-harmonic cycle does (sin stroke, its
    // own grid of 300 steps per half): f_1 = X·(K_eq + iω·C_eq) for r = X·cos θ.
    let (element, law) = spencer_at_one_volt();
    let e = element.at(1.0);
    for &(x, omega) in &[(1e-3, 7.0), (0.02, 7.0), (0.01, 20.0)] {
        let f =
            force_harmonics(&law, &[Complex::real(x)], (omega, 0.0), &Cell::new(None)).harmonics;
        let eq = e.equivalent(x, omega);
        let want = Complex::new(eq.stiffness_n_per_m, omega * eq.coef_n_s_per_m).scale(x);
        assert!(
            (f[0] - want).abs() < 2e-3 * want.abs(),
            "X {x} ω {omega}: {:?} vs {want:?}",
            f[0]
        );
    }
}

#[test]
fn a_grounded_bouc_wen_damper_decays_as_its_nonlinear_mode_predicts() {
    // Spencer's damper (forces ×40, 1 V: it yields near 3.7 kN) at 0.03 L of the 93 m cable
    // with λ² = 2, released from sin(πx) at 0.5 m and integrated for 40 cycles by the time
    // domain's Dormand–Prince (tolerance 1e-9) on the same modal cable, the Bouc–Wen
    // equations with it: ζ per cycle from the energy against the nonlinear mode at the same
    // energy, above 1.2 times the amplitude where the orbit's z first saturates (the
    // element's yield), the release's first three cycles left out: per cycle within 3 %,
    // over five cycles (the decay's ζ swings a little with its release's memory) within 2 %.
    // Measured: 0.974–1.008 per cycle over 14 cycles. The first harmonic on the same modal
    // cable is 7–12 % above the orbit at 0.2–0.45 m and 15 % below it at 0.16 m.
    let pos = 0.03;
    let cable = CableTd::new(L, M, T, 2.0, 30, &[pos]);
    let lin = Linear::new(&cable, pos, 0.0, None);
    let (element, law) = spencer_at_one_volt();
    let w1 = cable.omega[0];
    let mut orbits = orbits_down(&lin, &law, (0.6, 0.05, 30), guess_from(w1, 0.01));
    assert_eq!(orbits.len(), 30, "every amplitude has its orbit");
    let yield_m = orbits
        .iter()
        .filter(|o| o.slip > 0.99)
        .map(|o| o.amplitude_m)
        .fold(f64::INFINITY, f64::min);
    assert!(yield_m > 0.1 && yield_m < 0.15, "yield at {yield_m} m");
    orbits.sort_by(|a, b| a.energy_j.total_cmp(&b.energy_j));
    let pairs: Vec<(f64, f64)> = orbits.iter().map(|o| (o.energy_j, o.zeta)).collect();
    let e_yield = orbits
        .iter()
        .find(|o| o.amplitude_m >= 1.2 * yield_m)
        .expect("an orbit above the yield")
        .energy_j;
    let period = std::f64::consts::TAU / w1;
    let decay = time_domain_decay(
        &cable,
        (pos, None),
        element,
        2.25e-4,
        (0.5, period, 40.0),
        None,
    );
    let ratios: Vec<f64> = decay
        .iter()
        .skip(3)
        .take_while(|(e, _)| *e >= e_yield)
        .map(|(e, zeta)| zeta_at_energy(&pairs, *e).expect("an orbit at the energy") / zeta)
        .collect();
    assert!(ratios.len() >= 12, "{} cycles compared", ratios.len());
    for (i, r) in ratios.iter().enumerate() {
        assert!((r - 1.0).abs() < 0.03, "cycle {}: mode/decay {r}", i + 3);
    }
    for w in ratios.windows(5) {
        let mean = w.iter().sum::<f64>() / 5.0;
        assert!((mean - 1.0).abs() < 0.02, "over five cycles: {mean}");
    }
}

#[test]
fn a_motion_released_from_the_orbit_decays_on_it() {
    // A friction damper (6.7 kN) at 0.02 L of the 93 m cable with λ² = 1 (mode 3 nearly
    // commensurate: 3ω1 − ω3 is 4 % of 3ω1), released at 8 times its lock-up amplitude from
    // the orbit's own state (modal coordinates, rates, the slider's z) and integrated by the
    // time domain: its first ten cycles decay at the orbit's ζ within 2 % (measured 0.986–
    // 0.998), and within 10 % over sixty (measured down to 0.92 near 1.3 times the lock-up,
    // where the frozen-amplitude approximation fails). The state mapping is what is tested:
    // a wrong sign or scale of any part starts a transient far larger.
    use crate::model::mr::{CurrentLaw, MrModel};
    let (pos, fy, delta) = (0.02, 6.7e3, FRICTION_PRE_YIELD_M);
    let (cable, lin, law, w1, a_lock) = friction_damper(pos, fy, 1.0);
    let mut orbits = orbits_down(&lin, &law, (8.0 * a_lock, 0.125, 40), guess_from(w1, 0.004));
    assert_eq!(orbits.len(), 40, "every amplitude has its orbit");
    let top = orbits[0].clone();
    orbits.sort_by(|a, b| a.energy_j.total_cmp(&b.energy_j));
    let pairs: Vec<(f64, f64)> = orbits.iter().map(|o| (o.energy_j, o.zeta)).collect();
    let element = MrModel::Bingham {
        c0: CurrentLaw::Fixed(0.0),
        yield_force: CurrentLaw::Fixed(fy),
    };
    let period = std::f64::consts::TAU / top.omega_rad_s;
    let release = (top.amplitude_m, period, 60.0);
    let decay = time_domain_decay(
        &cable,
        (pos, None),
        element,
        delta,
        release,
        Some(&top.release),
    );
    let ratios: Vec<f64> = decay
        .iter()
        .map(|(e, z)| zeta_at_energy(&pairs, *e).expect("an orbit at the energy") / z)
        .collect();
    assert!(ratios.len() >= 55, "{} cycles", ratios.len());
    for (i, r) in ratios.iter().enumerate() {
        let tolerance = if i < 10 { 0.02 } else { 0.1 };
        assert!((r - 1.0).abs() < tolerance, "cycle {i}: orbit/decay {r}");
    }
}

#[test]
fn the_exact_jacobian_is_the_difference_one() {
    // Problem::jacobian (R′ analytic, the slider's march differentiated) against central
    // differences of the residual, at points off any orbit: a sliding friction damper with a
    // dashpot beside it, the same as a TMD's element, a dashpot alone; with the stroke given
    // and with the amplitude given (ln X an unknown), with and without the homotopy's extra
    // damping. A wrong sign or a missing term in any column shows as an O(1) difference.
    let pos = 0.03;
    let cable = CableTd::new(L, M, T, 2.0, 30, &[pos]);
    let w1 = cable.omega[0];
    let slider = Law::Slider {
        c0: 500.0,
        reference_yield_n: 3.5e3,
        ratio: 1.3,
        pre_yield_m: FRICTION_PRE_YIELD_M,
    };
    let tmd_mass = 0.02 * M * L;
    let tmd = Some((tmd_mass, tmd_mass * w1 * w1));
    let cases = [
        (Linear::new(&cable, pos, 0.01, None), slider, 4e-3),
        (Linear::new(&cable, 0.3, 0.0, tmd), slider, 2e-2),
        (
            Linear::new(&cable, pos, 0.0, None),
            Law::Viscous { coef: 2e5 },
            4e-3,
        ),
    ];
    let warm = Cell::new(None);
    for (ci, (lin, law, stroke)) in cases.iter().enumerate() {
        for (size, extra) in [
            (Size::Stroke(*stroke), 0.0),
            (
                Size::Amplitude {
                    amplitude_m: 0.1,
                    at: ANTINODE_POINTS / 2,
                    stroke_scale: *stroke,
                },
                0.0,
            ),
            (Size::Stroke(*stroke), 0.3 * w1),
        ] {
            let prob = Problem {
                linear: lin,
                law,
                size,
                omega_scale: w1,
                harmonics: HARMONICS,
                extra,
                warm: &warm,
            };
            let n = prob.unknowns();
            let p: Vec<f64> = (0..n)
                .map(|k| match k {
                    0 => 1.01,
                    1 => 0.02,
                    _ if k == 2 * HARMONICS => 0.1,
                    _ => 0.08 / k as f64 * if k % 3 == 0 { -1.0 } else { 1.0 },
                })
                .collect();
            let exact = prob.jacobian(&p).expect("a slider or a dashpot");
            let scale = exact.abs().max();
            for k in 0..n {
                let h = 1e-6 * p[k].abs().max(1e-2);
                let (mut up, mut down) = (p.clone(), p.clone());
                up[k] += h;
                down[k] -= h;
                let (eu, ed) = (prob.residual(&up), prob.residual(&down));
                for i in 0..n {
                    let diff = (eu[i] - ed[i]) / (2.0 * h);
                    assert!(
                        (exact[(i, k)] - diff).abs() <= 1e-5 * scale,
                        "case {ci}, {size:?}, extra {extra}: ∂e{i}/∂p{k} {} against {diff}",
                        exact[(i, k)]
                    );
                }
            }
        }
    }
}

#[test]
fn a_linear_bouc_wen_element_s_orbit_is_its_network_s_mode() {
    // Spencer's element at 0 V with γ and β a millionth of theirs: z = A·(u − y) to 4e-5 at
    // this stroke, so the element is the
    // linear network of the spring α·A and c0 (u to y), c1 and k0 (y's equation) and k1,
    // F = c1·ẏ + k1·u with (c0 + c1)·ẏ = α·A·(u − y) + c0·u̇ + k0·(u − y): its impedance
    // Z(s) = c1·s·(αA + k0 + c0·s)/((c0 + c1)·s + αA + k0) + k1. On a decaying orbit
    // (σ > 0) the cycle integrated on the sampled stroke must give the network's damped mode,
    // the root of 1 + R(s)·Z(s) = 0 (Newton here), within the ROS2 steps' error. Measured:
    // ζ within 3.4e-4 and ω within 7e-7. (Driving z by the rate of the path u − ŷ at the
    // orbit's amplitude instead of u̇ − ẏ, exact for a linear z, gave 1.0e-4 and 2e-7 here
    // but moved the grounded damper's decay below by 0.5 % near its yield; not taken.)
    use crate::model::mr::SPENCER_1997;
    let params = crate::model::mr::BoucWenParams {
        gamma: 1e-6 * SPENCER_1997.gamma,
        beta: 1e-6 * SPENCER_1997.beta,
        ..SPENCER_1997
    };
    let law = Law::BoucWen {
        params,
        command_v: 0.0,
    };
    let pos = 0.04;
    let cable = CableTd::new(L, M, T, 1.0, 30, &[pos]);
    let lin = Linear::new(&cable, pos, 0.0, None);
    let at = params.coefficients.at(0.0);
    let (stiff, c0, c1) = (at.alpha * params.a + params.k0, at.c0, at.c1);
    let z = |s: Complex<f64>| {
        s.scale(c1) * (Complex::real(stiff) + s.scale(c0)) / (s.scale(c0 + c1) + stiff) + params.k1
    };
    let f = |s: Complex<f64>| Complex::one() + lin.receptance(s) * z(s);
    let mut s = Complex::new(-0.01 * cable.omega[0], cable.omega[0]);
    for _ in 0..30 {
        let h = Complex::real(1e-7 * s.abs());
        let slope = (f(s + h) - f(s)) / h;
        s = s - f(s) / slope;
    }
    assert!(f(s).abs() < 1e-10, "the network's root: {:?}", f(s));
    let zeta = -s.re / s.abs();
    // The orbit at a stroke of 0.1 mm, from near the root: z ≈ 0.03, (γ + β)·z² ≈ 4e-5·A.
    let o = orbit(&lin, &law, 1e-4, &guess_from(s.im, 0.5 * zeta)).expect("an orbit");
    assert!(zeta > 1e-4, "the network damps: ζ {zeta}");
    assert!(
        (o.zeta / zeta - 1.0).abs() < 5e-4 && (o.omega_rad_s / s.im - 1.0).abs() < 1e-6,
        "orbit ζ {} ω {} against the network's {zeta} {}",
        o.zeta,
        o.omega_rad_s,
        s.im
    );
}

#[test]
fn an_element_beside_other_devices_has_the_list_s_modes() {
    // A viscous element's orbit with linear devices beside it (condensed onto its point,
    // `Linear::with_beside`) against the device list's modes by the transfer-matrix function
    // and the verified solver (docs/model.md §9), on the sagging cable (λ² = 1): the element
    // a TMD's dashpot beside a dashpot at 0.02 L, and a dashpot at 0.05 L beside a TMD.
    use crate::model::network::Network;
    use crate::model::system::System;
    use crate::simulate::plant::PassiveKind;
    let lambda2 = 1.0;
    let w0 = std::f64::consts::PI / L * (T / M).sqrt();
    let (mu, nu, eta, tmd_at) = (0.01, 1.05, 0.34, 0.2129);
    let mass = mu * M * L;
    let (spring, tmd_c) = (mass * (nu * w0).powi(2), 2.0 * mass * nu * w0 * eta);
    let (xi_v, dashpot_at) = (1.0, 0.02);
    let dashpot_c = xi_v * 2.0 * M * L * w0;
    let system = System::new(
        lambda2,
        0.0,
        vec![
            (tmd_at, Network::tmd(mu, nu, eta)),
            (dashpot_at, Network::viscous(xi_v, None, None)),
        ],
    )
    .expect("a system");
    let spectrum = crate::roots::solve_modes(&system, 3);
    let cable = CableTd::new(L, M, T, lambda2, 60, &[dashpot_at, tmd_at]);
    let tuned = PassiveKind::Tuned {
        mass_kg: mass,
        stiffness_n_per_m: spring,
        damping_n_s_per_m: tmd_c,
    };
    let grounded = PassiveKind::Dashpot {
        damping_n_s_per_m: dashpot_c,
        parallel_n_per_m: 0.0,
        support_n_per_m: None,
    };
    let beside = |at: f64, kind: PassiveKind| vec![(at, kind)];
    // (the element's linear part, its dashpot) both ways round.
    let cases = [
        (
            Linear::new(&cable, tmd_at, 0.0, Some((mass, spring)))
                .with_beside(&cable, &beside(dashpot_at, grounded)),
            tmd_c,
        ),
        (
            Linear::new(&cable, dashpot_at, 0.0, None).with_beside(&cable, &beside(tmd_at, tuned)),
            dashpot_c,
        ),
    ];
    for (ci, (lin, coef)) in cases.iter().enumerate() {
        for n in 1..=3 {
            let s = spectrum.cable(n).and_then(|m| m.s).expect("mode found");
            let want = -s.re / s.abs();
            let law = Law::Viscous { coef: *coef };
            // From 0.5 % off in ω and 0.8 times the ζ (Newton must move).
            let guess = guess_from(0.995 * s.im * w0, 0.8 * want);
            let o = orbit(lin, &law, 1e-3, &guess).expect("an orbit");
            assert!(
                (o.zeta / want - 1.0).abs() < 1e-6
                    && (o.omega_rad_s / (s.im * w0) - 1.0).abs() < 1e-9,
                "case {ci} mode {n}: orbit ζ {} ω {} against the list's {want} {}",
                o.zeta,
                o.omega_rad_s,
                s.im * w0
            );
        }
    }
}

//! The time-domain model (docs/model.md §12) against the frequency domain: its linear limit against
//! the characteristic-equation roots, free decays against ζ and against the equivalent
//! linearisation, and the energy balance.

use cabledamp::case::{Case, parse};
use cabledamp::model::mr::{CurrentLaw, MrModel};
use cabledamp::refine::{Design, DeviceDesign, nominal_scenario, scenarios};
use cabledamp::roots::solve_modes;
use cabledamp::simulate::{
    Control, DecayPoint, Excitation, Law, Predicted, Release, Setup, prepare, run,
};

const CABLE: &str = "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ndiameter_m = 0.225\n[environment]\nair_density = 1.29\n[device]\nkind = \"tmd\"\n[design]\nposition = 0.3\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n[objective]\nkind = \"max-min-damping\"\nmodes = [1, 2]\n[requirement]\nscruton = 10\n";

pub fn case() -> Case {
    parse(CABLE, "<test>").unwrap()
}

pub fn design() -> Design {
    Design {
        position: 0.3,
        device: DeviceDesign::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 0.95,
            damping_ratio: vec![0.08],
        },
    }
}

pub fn setup(excitation: Excitation, element: Option<MrModel>, duration_s: f64) -> Setup {
    Setup {
        sines: 20,
        cable_damping_ratio: 0.0,
        element,
        pre_yield_m: 2e-4,
        top_current_a: 0.0,
        excitation,
        duration_s,
        sample_hz: 200.0,
        sensors: vec![0.3, 0.5],
        lqr_weight: 1e-4,
        histories: false,
        beside: Default::default(),
    }
}

fn passive(i: f64) -> Law {
    Law {
        name: format!("passive {i} A"),
        control: Control::Passive { current_a: i },
        lqg: None,
    }
}

/// A passive (0 A) free decay of `design` with `element`, released from mode 1 (`from`) at
/// `amplitude_m` for `duration_s`, and `simulate::predicted` at its decay's amplitudes: the
/// run, its decay, the prediction's ζ.
fn decay_and_prediction(
    case: &Case,
    design: &Design,
    element: &MrModel,
    release: (f64, Release),
    duration_s: f64,
) -> (cabledamp::simulate::Run, Vec<DecayPoint>, Vec<Option<f64>>) {
    let (r, decay, want) = decay_and_predicted(case, design, element, release, duration_s);
    (r, decay, want.zeta)
}

/// [`decay_and_prediction`] with the whole prediction.
fn decay_and_predicted(
    case: &Case,
    design: &Design,
    element: &MrModel,
    (amplitude_m, from): (f64, Release),
    duration_s: f64,
) -> (cabledamp::simulate::Run, Vec<DecayPoint>, Predicted) {
    let s = setup(
        Excitation::FreeDecay {
            mode: 1,
            amplitude_m,
            from,
        },
        Some(element.clone()),
        duration_s,
    );
    let prep = prepare(case, design, &s).unwrap();
    let r = run(&prep, &s, &passive(0.0)).unwrap();
    let decay = r.decay.clone().unwrap();
    let amps: Vec<f64> = decay.iter().map(|p| p.amplitude_m).collect();
    let start = Some((amplitude_m, r.energy_input_j));
    let want = cabledamp::simulate::predicted(
        (case, design, None),
        &prep,
        element,
        0.0,
        1,
        (&amps, start),
    );
    (r, decay, want)
}

#[test]
fn the_linear_model_has_the_characteristic_equation_s_roots() {
    let (case, design) = (case(), design());
    let s = setup(
        Excitation::FreeDecay {
            mode: 1,
            amplitude_m: 0.1,
            from: Release::LinearMode,
        },
        None,
        1.0,
    );
    let prep = prepare(&case, &design, &s).unwrap();
    let (a, _) = prep.plant.linear(prep.design_coef, 0.0);
    let eig = a.complex_eigenvalues();
    let scens = scenarios(&case);
    let nominal = nominal_scenario(&scens);
    let spectrum = solve_modes(&design.system(&scens[nominal], nominal), 4);
    for m in [0usize, 1, 2, 3] {
        let mode = if m == 0 {
            spectrum.damper()
        } else {
            spectrum.cable(m)
        }
        .unwrap();
        let root = mode.s.unwrap() * prep.omega0;
        let near = eig
            .iter()
            .min_by(|x, y| {
                ((x.re - root.re).hypot(x.im - root.im))
                    .total_cmp(&(y.re - root.re).hypot(y.im - root.im))
            })
            .unwrap();
        let zeta = -near.re / near.norm();
        let want = mode.zeta().unwrap();
        eprintln!("mode {m}: Galerkin ζ {zeta:.6}, characteristic {want:.6}");
        assert!(
            (zeta / want - 1.0).abs() < 5e-3,
            "mode {m}: {zeta} vs {want}"
        );
    }
}

#[test]
fn a_free_decay_of_the_linear_design_decays_at_its_damping() {
    let (case, design) = (case(), design());
    let s = setup(
        Excitation::FreeDecay {
            mode: 1,
            amplitude_m: 0.2,
            from: Release::LinearMode,
        },
        None,
        20.0,
    );
    let prep = prepare(&case, &design, &s).unwrap();
    let r = run(&prep, &s, &passive(0.0)).unwrap();
    let scens = scenarios(&case);
    let want = solve_modes(&design.system(&scens[0], 0), 2)
        .cable(1)
        .unwrap()
        .zeta()
        .unwrap();
    let decay = r.decay.unwrap();
    eprintln!(
        "{:?} steps {:?} balance {}",
        &decay[..4],
        r.steps,
        r.energy_balance
    );
    for p in &decay[..10] {
        assert!((p.zeta / want - 1.0).abs() < 0.01, "{p:?} vs {want}");
    }
    assert!(r.energy_balance.abs() < 1e-3, "{}", r.energy_balance);
}

const VISCOUS: &str = "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ndiameter_m = 0.225\n[device]\nkind = \"viscous\"\n[design]\nposition = 0.03\nviscous_coef = [0.1, 30]\n[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n";

#[test]
fn bouc_wen_free_decay_against_its_nonlinear_mode() {
    // Spencer's damper (force scale 1, 0 V) as the TMD's element, released from mode 1 at
    // 0.5 m: the simulated decay (the Bouc–Wen equations integrated with the cable) against
    // `predicted`, the damped nonlinear mode with the element's steady cycle on the orbit's
    // stroke, after the release's first three peaks, down to 0.017 m.
    let case = case();
    let element = MrModel::BoucWen {
        params: cabledamp::model::mr::SPENCER_1997,
        force_scale: 1.0,
        volts_per_a: 1.0,
    };
    let (r, decay, want) =
        decay_and_prediction(&case, &design(), &element, (0.5, Release::LinearMode), 60.0);
    let ratios: Vec<f64> = decay
        .iter()
        .zip(&want)
        .skip(3)
        .map(|(p, w)| p.zeta / w.expect("the nonlinear mode covers the decay"))
        .collect();
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let (lo, hi) = ratios
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &r| (l.min(r), h.max(r)));
    eprintln!(
        "Bouc–Wen decay: {} cycles compared, mean ratio {mean:.4}, {lo:.3}–{hi:.3}",
        ratios.len()
    );
    // The energy lost per cycle of the cable and the TMD (the decay's definition) swings
    // below the prediction with the beat of the TMD's own mode, which the release from the
    // linear design's mode excites (0.89–1.00 over ~8 cycles; its peaks touch the mode). The
    // first harmonic gives the same ζ within 1 % at the top but falls away below 0.05 m
    // (0.0027 at 0.017 m, where the decay reads 0.0042 and the nonlinear mode 0.0040).
    assert!(ratios.len() > 50, "{}", ratios.len());
    assert!((mean - 1.0).abs() < 0.06, "{mean}");
    assert!(lo > 0.87 && hi < 1.06, "{lo}–{hi}");
    assert!(r.energy_balance.abs() < 0.01, "{}", r.energy_balance);
}

#[test]
fn bingham_free_decay_against_equivalent_linearisation() {
    // A friction damper near the anchorage (one mode, no damper mode to beat with).
    let case = parse(VISCOUS, "<test>").unwrap();
    let design = Design {
        position: 0.03,
        device: DeviceDesign::Viscous { viscous_coef: 3.0 },
    };
    let element = MrModel::Bingham {
        c0: CurrentLaw::Fixed(500.0),
        yield_force: CurrentLaw::Fixed(8000.0),
    };
    let t0 = std::time::Instant::now();
    let (r, decay, want) =
        decay_and_prediction(&case, &design, &element, (0.4, Release::LinearMode), 45.0);
    eprintln!(
        "45 s Bingham run and its prediction in {:.3} s, steps {:?}",
        t0.elapsed().as_secs_f64(),
        r.steps
    );
    // The element locks below F_y·L/(T·π²/4) = 0.060 m (docs/model.md §11); near the lock-up the
    // stroke sticks for part of each cycle and the first harmonic no longer describes it.
    // Compare where it slides all the cycle (above 2.5× the lock-up), after the first three
    // cycles (the release from the linear design's mode shape).
    let lock = 8000.0 * 93.0 / (5.017e6 * std::f64::consts::PI.powi(2) / 4.0);
    let mut compared = 0;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for (p, w) in decay.iter().zip(&want).skip(3) {
        let w = w.expect("the fixed point converged");
        if p.amplitude_m > 2.5 * lock {
            compared += 1;
            lo = lo.min(p.zeta / w);
            hi = hi.max(p.zeta / w);
        }
    }
    eprintln!("Bingham decay over its prediction: {lo:.4}..{hi:.4} over {compared} cycles");
    // The prediction is the damped nonlinear mode (docs/model.md §11.4; reached by the
    // homotopy in the higher harmonics' damping, this cable's λ² = 0.27 leaving 3ω1 close to
    // ω3). The decay reads 0.906–0.993 of it here (of the first harmonic: 0.890–0.993): the
    // cable's third mode, nearly commensurate, keeps the memory of the release, which no
    // periodic orbit has. Near the lock-up the decay slides on down to about 0.73 of the
    // orbit's exact lock-up (0.048 m), for the same reason.
    assert!(compared > 10, "{compared}");
    assert!(lo > 0.85 && hi < 1.02, "{lo}..{hi}");
    // Below the lock-up the decay stops: the last peaks barely decay.
    assert!(decay.last().unwrap().zeta < 0.003 && decay.last().unwrap().amplitude_m > 0.5 * lock);
    assert!(r.energy_balance.abs() < 0.01, "{}", r.energy_balance);
}

#[test]
fn a_stepped_sine_gives_the_frequency_domain_response() {
    // The linear design under a uniform load stepped through the first mode's band: the steady
    // amplitude of each step at mid-span against the exact forced response of docs/model.md §6
    // (Green's functions of the continuous cable, no Galerkin model) at the same frequency.
    let case = case();
    let design = Design {
        position: 0.3,
        device: DeviceDesign::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 0.95,
            damping_ratio: vec![0.2],
        },
    };
    let scens = scenarios(&case);
    let nominal = nominal_scenario(&scens);
    let sys = design.system(&scens[nominal], nominal);
    let f1 = solve_modes(&sys, 2).cable(1).unwrap().s.unwrap().im;
    let cable = *case.file.cable.physical().unwrap();
    let omega0 = cable.omega0_rad_s();
    let hz = |nd: f64| nd * omega0 / std::f64::consts::TAU;
    let force_n = 1000.0;
    let steps = 5;
    let mut s = setup(
        Excitation::SteppedSine {
            force_n,
            from_hz: hz(0.9 * f1),
            to_hz: hz(1.1 * f1),
            steps,
            at: None,
        },
        None,
        steps as f64 * 60.0,
    );
    s.sensors = vec![0.3, 0.5];
    let prep = prepare(&case, &design, &s).unwrap();
    let r = run(&prep, &s, &passive(0.0)).unwrap();
    let points = r.stepped.unwrap();
    assert_eq!(points.len(), steps);
    let mut worst: f64 = 0.0;
    for p in &points {
        let nd = p.freq_hz * std::f64::consts::TAU / omega0;
        // v(L/2) per unit uniform load f in units of f·L²/T; f = F/L.
        let exact = cabledamp::model::forced::midspan_response(&sys, nd, 0.0).abs()
            * force_n
            * cable.length_m
            / cable.tension_n;
        let err = (p.midspan_m - exact).abs() / exact;
        eprintln!(
            "stepped sine {:.4} Hz: simulated {:.6e} m, frequency domain {exact:.6e} m ({err:.2e})",
            p.freq_hz, p.midspan_m
        );
        worst = worst.max(err);
    }
    assert!(worst < 0.005, "{worst}");
}

#[test]
fn the_ideal_actuator_stabilises_the_whole_model_and_balances_its_energy() {
    // The active law's full-state LQR on every Galerkin coordinate and the TMD mass: its
    // Riccati residual, the closed loop's eigenvalues (all decaying, the lightest faster than
    // the open loop's), and a white-noise run's energy balance with the actuator's work.
    let (case, design) = (case(), design());
    let mut s = setup(
        Excitation::WhiteNoise {
            force_n: 200.0,
            band_hz: 5.0,
            at: 0.2,
            seed: 3,
        },
        None,
        10.0,
    );
    let cable = *case.file.cable.physical().unwrap();
    s.lqr_weight = 1e-3 * cable.length_m / cable.tension_n;
    // Modes with a node at the device are beyond any actuator there: they need damping of
    // their own for the LQR to have a stabilising solution.
    s.cable_damping_ratio = 0.001;
    let prep = prepare(&case, &design, &s).unwrap();
    let gain = cabledamp::simulate::active_gain(&prep, &s).unwrap();
    assert!(gain.residuals[0] < 1e-8, "{:?}", gain.residuals);
    let (a, b) = prep.plant.linear(0.0, 0.0);
    let b = nalgebra::DVector::from_vec(b);
    let closed = &a - &b * gain.gain.transpose();
    let slowest = |m: &nalgebra::DMatrix<f64>| {
        m.complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (open, shut) = (slowest(&a), slowest(&closed));
    eprintln!("active LQR: slowest decay rate open {open:.3e} 1/s, closed {shut:.3e} 1/s");
    assert!(shut < 0.0 && shut < open, "{open} {shut}");
    let law = Law {
        name: "active".into(),
        control: Control::Active,
        lqg: Some(gain),
    };
    let r = run(&prep, &s, &law).unwrap();
    let passive = run(&prep, &s, &passive(0.0)).unwrap();
    eprintln!(
        "active: sigma {:.4e} m, F_rms {:.1} N, balance {:.1e}; design's dashpot: sigma {:.4e} m",
        r.sigma_disp_m, r.rms_force_n, r.energy_balance, passive.sigma_disp_m
    );
    assert!(r.energy_balance.abs() < 0.01, "{}", r.energy_balance);
    assert!(r.sigma_disp_m.is_finite() && r.rms_force_n > 0.0);
}

/// A seeded uniform draw in [0, 1) (xorshift64).
fn uniform(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

/// ln-uniform in [lo, hi].
fn log_uniform(seed: &mut u64, lo: f64, hi: f64) -> f64 {
    lo * (hi / lo).powf(uniform(seed))
}

/// Runs the two semi-active laws on `design` of `case` with `element` switched between 0 and
/// `on` A, released from mode 1 at `amplitude` m, and checks that the element never gave back
/// more than it took: its running work stays ≥ 0 (to the integrator's tolerance).
fn assert_semi_active_is_passive(
    case: &Case,
    design: &Design,
    element: MrModel,
    on: f64,
    amplitude: f64,
    what: &str,
) {
    let cable = case.file.cable.physical().unwrap();
    let mut s = setup(
        Excitation::FreeDecay {
            mode: 1,
            amplitude_m: amplitude,
            from: Release::LinearMode,
        },
        Some(element),
        3.0,
    );
    s.top_current_a = on;
    // The cable's own damping, as `simulate` defaults it: a mode with every device at its
    // node is not controllable, and the LQR needs it damped.
    s.cable_damping_ratio = 0.001;
    s.pre_yield_m = 1e-3 * cable.diameter_m;
    s.sensors = vec![design.position, 0.5];
    s.lqr_weight = 0.03 * cable.length_m / cable.tension_n;
    let prep = prepare(case, design, &s).unwrap();
    let lqg = cabledamp::simulate::lqg_for(&prep, &s).unwrap();
    for (control, lqg) in [
        (Control::ClippedLqg { max_current_a: on }, Some(lqg)),
        (Control::Lyapunov { max_current_a: on }, None),
    ] {
        let law = Law {
            name: format!("{control:?}"),
            control,
            lqg,
        };
        let r = run(&prep, &s, &law).unwrap();
        let floor = -1e-6 * r.energy_input_j;
        assert!(
            r.min_element_work_j >= floor && r.energy_dissipated_j >= floor,
            "{what}, {}: the element's work fell to {:.4e} J (ends at {:.4e}) of {:.4e} J put in",
            law.name,
            r.min_element_work_j,
            r.energy_dissipated_j,
            r.energy_input_j
        );
        assert!(
            !r.warnings.iter().any(|w| w.contains("work fell")),
            "{what}: {:?}",
            r.warnings
        );
        assert!(
            r.energy_balance.abs() < 1e-3,
            "{what}: balance {}",
            r.energy_balance
        );
    }
}

#[test]
fn a_semi_active_element_never_creates_energy() {
    // The element's work over a run is never negative, whatever the law commands: the
    // friction slider's spring does not change with the current (simulate::plant::Element)
    // and the Bouc–Wen hysteresis does not store energy as its α rises. Random designs
    // (positions at binary fractions of the span among them), amplitudes from 0.1 mm to 1 m,
    // yield forces and currents, on the 93 m cable with a TMD-MR and on the laboratory cable
    // with its MR damper to ground. The first draw is the defect's own case: the default
    // design's mid-span TMD with a 4500 N Bingham element at 3 A, released at 1 mm, where the
    // clipped-LQG law read −3.07 J of element work against 0.348 J put in.
    let tmd_case = case();
    let first = mid_span_design();
    let bingham = |c0: f64, fy: f64, on: f64| MrModel::Bingham {
        c0: CurrentLaw::Fixed(c0),
        yield_force: CurrentLaw::Affine {
            at_zero: 0.0,
            per_a: fy / on,
        },
    };
    assert_semi_active_is_passive(
        &tmd_case,
        &first,
        bingham(100.0, 4500.0, 3.0),
        3.0,
        1e-3,
        "the default design at 1 mm",
    );
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let positions = [0.5, 0.25, 0.75, 0.3, 0.125];
    for k in 0..8 {
        let design = Design {
            position: positions[k % positions.len()],
            device: DeviceDesign::Tmd {
                mass_ratio: 0.005 + 0.045 * uniform(&mut seed),
                freq_ratio: 0.85 + 0.3 * uniform(&mut seed),
                damping_ratio: vec![0.02 + 0.3 * uniform(&mut seed)],
            },
        };
        let on = 0.5 + 2.5 * uniform(&mut seed);
        let amplitude = log_uniform(&mut seed, 1e-4, 1.0);
        let element = if k % 4 == 3 {
            MrModel::BoucWen {
                params: cabledamp::model::mr::SPENCER_1997,
                force_scale: log_uniform(&mut seed, 1.0, 300.0),
                volts_per_a: 2.25 / on,
            }
        } else {
            bingham(
                500.0 * uniform(&mut seed),
                log_uniform(&mut seed, 50.0, 2e4),
                on,
            )
        };
        let what = format!("TMD draw {k} at A = {amplitude:.3e} m, {on:.2} A");
        assert_semi_active_is_passive(&tmd_case, &design, element, on, amplitude, &what);
    }
    let lab_text = std::fs::read_to_string("cases/lab-semiactive.toml").unwrap();
    let lab = parse(&lab_text, "lab-semiactive").unwrap();
    let lab_element = lab.file.mr.as_ref().and_then(|m| m.model.clone()).unwrap();
    for k in 0..6 {
        let design = Design {
            position: 2.01 / 7.16,
            device: DeviceDesign::Viscous {
                viscous_coef: log_uniform(&mut seed, 0.05, 5.0),
            },
        };
        let on = 0.1 + 0.4 * uniform(&mut seed);
        let amplitude = log_uniform(&mut seed, 1e-4, 0.3);
        let what = format!("lab draw {k} at A = {amplitude:.3e} m, {on:.2} A");
        assert_semi_active_is_passive(&lab, &design, lab_element.clone(), on, amplitude, &what);
    }
}

/// The default case's optimum: a 2 % TMD at mid-span (ζ = 10.01 % in mode 1).
fn mid_span_design() -> Design {
    Design {
        position: 0.5,
        device: DeviceDesign::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 0.97606,
            damping_ratio: vec![0.19913],
        },
    }
}

#[test]
fn the_decay_is_read_from_what_decays() {
    // Peak picking at the antinode read the beat of the mid-span TMD's two close modes as
    // decay: 10.2 % with no damping at all, 14–20 % against the design's exact 10.0 %. The
    // energy lost per cycle reads 0 without damping (and says that two modes beat), the
    // linear design's exact ζ within 2 %, and the prediction of an element with C = 0 and
    // F_y = 0 is 0, not the floor of its coefficient grid.
    let case = case();
    let design = mid_span_design();
    let free = |element: Option<MrModel>| {
        setup(
            Excitation::FreeDecay {
                mode: 1,
                amplitude_m: 0.225,
                from: Release::LinearMode,
            },
            element,
            20.0,
        )
    };
    // An element that gives no force, released from the linear design's mode (an element that
    // is not a dashpot starts from the design's mode): the undamped system's two close modes
    // beat at the antinode.
    let nothing = MrModel::Bingham {
        c0: CurrentLaw::Fixed(0.0),
        yield_force: CurrentLaw::Fixed(0.0),
    };
    let s = free(Some(nothing));
    let prep = prepare(&case, &design, &s).unwrap();
    let r = run(&prep, &s, &passive(0.0)).unwrap();
    let decay = r.decay.as_ref().unwrap();
    assert!(decay.len() > 15, "{}", decay.len());
    for p in decay {
        assert!(p.zeta.abs() < 1e-6, "{p:?}");
        assert!((p.amplitude_m / 0.225 - 1.0).abs() < 1e-5, "{p:?}");
    }
    assert!(
        r.warnings.iter().any(|w| w.contains("two modes beat")),
        "{:?}",
        r.warnings
    );
    // A dashpot of another coefficient starts from its own system's mode: no beat, and a
    // dashpot of 1e8 N·s/m (the mass locked to the cable) reports the locked mass's force,
    // not C·u̇(0) of the design mode's relative velocity (1e9–1e10 N before).
    for coef in [0.0, 1e8] {
        let s = free(Some(MrModel::Viscous {
            coef_n_s_per_m: coef,
        }));
        let prep = prepare(&case, &design, &s).unwrap();
        let r = run(&prep, &s, &passive(0.0)).unwrap();
        assert!(r.warnings.is_empty(), "{coef}: {:?}", r.warnings);
        assert!(r.peak_force_n < 1e4, "{coef}: {}", r.peak_force_n);
        if coef == 0.0 {
            for p in r.decay.as_ref().unwrap() {
                assert!(p.zeta.abs() < 1e-6, "{p:?}");
            }
        }
    }
    // The linear design: its element the design's dashpot.
    let s = free(None);
    let prep = prepare(&case, &design, &s).unwrap();
    let r = run(&prep, &s, &passive(0.0)).unwrap();
    let scens = scenarios(&case);
    let want = solve_modes(&design.system(&scens[0], 0), 2)
        .cable(1)
        .unwrap()
        .zeta()
        .unwrap();
    let decay = r.decay.unwrap();
    assert!(decay.len() > 10, "{}", decay.len());
    for p in &decay {
        assert!((p.zeta / want - 1.0).abs() < 0.02, "{p:?} vs {want}");
    }
    // The prediction of an element that does nothing.
    let idle = MrModel::Bingham {
        c0: CurrentLaw::Fixed(0.0),
        yield_force: CurrentLaw::Fixed(0.0),
    };
    let s = free(Some(idle.clone()));
    let prep = prepare(&case, &design, &s).unwrap();
    let want = cabledamp::simulate::predicted(
        (&case, &design, None),
        &prep,
        &idle,
        0.0,
        1,
        (&[0.01, 0.1, 1.0], None),
    );
    for z in want.zeta.into_iter().chain(want.first_harmonic) {
        let z = z.expect("a prediction");
        assert!(z.abs() < 1e-9, "{z}");
    }
}

#[test]
fn motion_beyond_the_small_displacement_model_is_said() {
    // 1.5 m at the antinode of a 93 m cable (1.6 % of the span): the run says that the model
    // leaves out the tension's change with the motion; 0.2 m does not.
    let (case, design) = (case(), mid_span_design());
    for (amplitude, warned) in [(1.5, true), (0.2, false)] {
        let s = setup(
            Excitation::FreeDecay {
                mode: 1,
                amplitude_m: amplitude,
                from: Release::LinearMode,
            },
            None,
            2.0,
        );
        let prep = prepare(&case, &design, &s).unwrap();
        let r = run(&prep, &s, &passive(0.0)).unwrap();
        let said = r.warnings.iter().any(|w| w.contains("small-displacement"));
        assert_eq!(said, warned, "{amplitude}: {:?}", r.warnings);
    }
}

#[test]
fn quiet_hides_no_warning_about_the_result() {
    // Round 2, item 19: the stepped sine's transient warning went to stderr and --quiet hid it;
    // it is now in the summary and the JSON, as every run's warnings are.
    use crate::cli::{cabledamp, case_path};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let o = cabledamp(&[
        "run",
        &case_path("lab-semiactive"),
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let result = out.join("result.json");
    let args = |json: bool| {
        let mut v = vec![
            "simulate".to_string(),
            result.to_str().unwrap().to_string(),
            "--excitation".into(),
            "stepped-sine".into(),
            "--steps".into(),
            "3".into(),
            "--duration-s".into(),
            "1.5".into(),
            "--quiet".into(),
        ];
        if json {
            v.push("--json".into());
        }
        v
    };
    fn refs(v: &[String]) -> Vec<&str> {
        v.iter().map(String::as_str).collect()
    }
    let text = cabledamp(&refs(&args(false)));
    assert!(
        String::from_utf8_lossy(&text.stdout).contains("warning: each step's second half"),
        "{}",
        String::from_utf8_lossy(&text.stdout)
    );
    let json = cabledamp(&refs(&args(true)));
    let doc: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert!(
        doc["warnings"].to_string().contains("second half"),
        "{}",
        doc["warnings"]
    );
}

#[test]
fn a_friction_tmd_decays_as_its_nonlinear_mode_predicts_over_the_beat() {
    // The TMD of design() (0.3 L, 2 %) with a pure friction element (500 N) released from the
    // linear design's mode 1 at 0.4 m, on the 93 m cable nearly taut (λ² = 0.27) and with sag
    // (λ² ≈ 2). ζ per cycle swings ±15 % about the prediction with the beat of the two modes the
    // TMD splits mode 1 into (the release excites both); over the cycles above 0.12 m (3× the
    // lock-up, the first three left out) the decay's sum over the prediction's (the damped
    // nonlinear mode at the decay's energy) is measured 0.989 and 0.991.
    for axial in ["3.2e9", "2.33e10"] {
        let text = CABLE.replace(
            "axial_stiffness_n = 3.2e9",
            &format!("axial_stiffness_n = {axial}"),
        );
        let case = parse(&text, "<test>").unwrap();
        let element = MrModel::Bingham {
            c0: CurrentLaw::Fixed(0.0),
            yield_force: CurrentLaw::Fixed(500.0),
        };
        let (_, decay, want) =
            decay_and_prediction(&case, &design(), &element, (0.4, Release::LinearMode), 60.0);
        let compared: Vec<(f64, f64)> = decay
            .iter()
            .zip(&want)
            .skip(3)
            .filter(|(p, _)| p.amplitude_m > 0.12)
            .map(|(p, w)| (p.zeta, w.expect("an orbit covers the sliding decay")))
            .collect();
        let ratio =
            compared.iter().map(|c| c.0).sum::<f64>() / compared.iter().map(|c| c.1).sum::<f64>();
        eprintln!(
            "axial {axial}: {} cycles, decay/predicted {ratio:.4}",
            compared.len()
        );
        assert!(compared.len() >= 10, "{}", compared.len());
        assert!((ratio - 1.0).abs() < 0.03, "axial {axial}: {ratio}");
    }
}

#[test]
fn a_decay_released_from_the_nonlinear_mode_follows_it_without_the_beat() {
    // The friction TMD above (500 N, λ² = 0.27) released from its damped nonlinear mode at
    // 0.4 m instead of the linear design's: the two modes the TMD splits mode 1 into no longer
    // beat, and ζ per cycle follows the prediction cycle by cycle. Measured: within 1.4 % over
    // the 13 cycles down to 0.16 m (from the linear mode the same cycles swing by 36 %).
    // Closer to the lock-up the decay falls behind the orbit (on λ² = 1, 13 % at 1.4 times
    // the lock-up: `cargo bench --bench amplitude_accuracy`).
    let case = case();
    let element = MrModel::Bingham {
        c0: CurrentLaw::Fixed(0.0),
        yield_force: CurrentLaw::Fixed(500.0),
    };
    let ratios = |from: Release| -> Vec<f64> {
        let (r, decay, want) = decay_and_prediction(&case, &design(), &element, (0.4, from), 30.0);
        // Started on the orbit the slider holds energy (F_ref·δ·z²/2) it may give back: no
        // warning that it created energy, and the balance holds.
        assert!(
            r.warnings.iter().all(|w| !w.contains("gave back")),
            "{:?}",
            r.warnings
        );
        assert!(r.energy_balance.abs() < 1e-6, "{}", r.energy_balance);
        decay
            .iter()
            .zip(&want)
            .filter(|(p, _)| p.amplitude_m > 0.16)
            .map(|(p, w)| w.expect("an orbit covers the sliding decay") / p.zeta)
            .collect()
    };
    let on_mode = ratios(Release::NonlinearMode);
    let linear = ratios(Release::LinearMode);
    let spread = |v: &[f64]| v.iter().fold(0.0f64, |m, r| m.max((r - 1.0).abs()));
    eprintln!(
        "from the nonlinear mode: {} cycles, worst {:.4}; from the linear mode: worst {:.4}",
        on_mode.len(),
        spread(&on_mode),
        spread(&linear)
    );
    assert!(on_mode.len() >= 8, "{}", on_mode.len());
    assert!(spread(&on_mode) < 0.03, "{on_mode:?}");
    assert!(
        spread(&linear) > 0.1,
        "the linear release beats: {linear:?}"
    );
}

#[test]
fn a_release_on_the_orbit_starts_the_slider_loaded() {
    // Started on its orbit a friction damper's slider holds F_ref·δ·z²/2, which it gives back
    // to the cable as the motion turns: the element's work falls below zero by at most that,
    // which is not energy created (without the allowance the run warned that it was).
    let case = parse(VISCOUS, "<test>").unwrap();
    let design = Design {
        position: 0.02,
        device: DeviceDesign::Viscous { viscous_coef: 2.5 },
    };
    let element = MrModel::Bingham {
        c0: CurrentLaw::Fixed(0.0),
        yield_force: CurrentLaw::Fixed(3000.0),
    };
    let (r, _, _) =
        decay_and_prediction(&case, &design, &element, (0.3, Release::NonlinearMode), 5.0);
    assert!(r.min_element_work_j < 0.0, "{}", r.min_element_work_j);
    assert!(
        r.warnings.iter().all(|w| !w.contains("gave back")),
        "{:?}",
        r.warnings
    );
    assert!(r.energy_balance.abs() < 1e-6, "{}", r.energy_balance);
}

#[test]
fn below_the_end_of_the_orbit_from_above_a_decay_slides_faster_than_predicted() {
    // cases/viscous-2pct.toml's damper as a friction element at 2 A (F_y 43 kN at 0.02 L of
    // the 93 m cable; lock-up 0.25 m), released from its damped nonlinear mode at 0.8 m. The
    // orbit followed down from there ends at about twice the lock-up; below it the study
    // finds only the nearly stuck element's orbits (ζ 0.001–0.006), while the decay goes on
    // sliding at about the damping above (0.013–0.015). The prediction says where that
    // happens, and the time domain bears it out on both sides. Measured: above the end the
    // decay 0.92–0.99 of the prediction per cycle (released at 0.6 m: 0.99–1.00); below it,
    // down to 1.1 times the lock-up, 1.6–9.2 times.
    let case = parse(VISCOUS, "<test>").unwrap();
    let design = Design {
        position: 0.02,
        device: DeviceDesign::Viscous { viscous_coef: 2.5 },
    };
    let element = MrModel::Bingham {
        c0: CurrentLaw::Fixed(100.0),
        yield_force: CurrentLaw::Fixed(42966.0),
    };
    let (_, decay, want) = decay_and_predicted(
        &case,
        &design,
        &element,
        (0.8, Release::NonlinearMode),
        30.0,
    );
    let lock = want.lock_up_m.expect("a friction element locks");
    let end = want
        .branch_end_m
        .expect("the orbit from above ends above the lock-up");
    let ratios = |keep: &dyn Fn(f64) -> bool| -> Vec<f64> {
        decay
            .iter()
            .zip(&want.zeta)
            .skip(1)
            .filter(|(p, _)| keep(p.amplitude_m))
            .map(|(p, w)| p.zeta / w.expect("a prediction at every sliding amplitude"))
            .collect()
    };
    let above = ratios(&|a| a > 1.05 * end);
    let below = ratios(&|a| a < 0.95 * end && a > 1.1 * lock);
    eprintln!(
        "lock-up {lock:.4} m, end {end:.4} m; decay/prediction above {above:?}, below {below:?}"
    );
    assert!(end > 1.3 * lock && end < 2.5 * lock, "{end} against {lock}");
    assert!(above.len() >= 4 && below.len() >= 4, "{above:?} {below:?}");
    assert!(above.iter().all(|r| (r - 1.0).abs() < 0.1), "{above:?}");
    assert!(below.iter().all(|&r| r > 1.5), "{below:?}");
}

//! The time-domain model (MODEL.md §12) against the frequency domain: its linear limit against
//! the characteristic-equation roots, free decays against ζ and against the equivalent
//! linearisation, and the energy balance.

use cabledamp::case::{Case, parse};
use cabledamp::model::mr::{CurrentLaw, MrModel};
use cabledamp::refine::{Design, DeviceDesign, nominal_scenario, scenarios};
use cabledamp::roots::solve_modes;
use cabledamp::simulate::{Control, Excitation, Law, Setup, prepare, run};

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
        excitation,
        duration_s,
        sample_hz: 200.0,
        sensors: vec![0.3, 0.5],
        lqr_weight: 1e-4,
        histories: false,
    }
}

fn passive(i: f64) -> Law {
    Law {
        name: format!("passive {i} A"),
        control: Control::Passive { current_a: i },
        lqg: None,
    }
}

#[test]
fn the_linear_model_has_the_characteristic_equation_s_roots() {
    let (case, design) = (case(), design());
    let s = setup(
        Excitation::FreeDecay {
            mode: 1,
            amplitude_m: 0.1,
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
    let s = setup(
        Excitation::FreeDecay {
            mode: 1,
            amplitude_m: 0.4,
        },
        Some(element.clone()),
        45.0,
    );
    let prep = prepare(&case, &design, &s).unwrap();
    let t0 = std::time::Instant::now();
    let r = run(&prep, &s, &passive(0.0)).unwrap();
    eprintln!(
        "30 s Bingham run in {:.3} s, steps {:?}",
        t0.elapsed().as_secs_f64(),
        r.steps
    );
    let decay = r.decay.unwrap();
    let amps: Vec<f64> = decay.iter().map(|p| p.amplitude_m).collect();
    let want = cabledamp::simulate::predicted(&case, &design, &prep, &element, 0.0, 1, &amps);
    // The element locks below F_y·L/(T·π²/4) = 0.060 m (MODEL.md §11); near the lock-up the
    // stroke sticks for part of each cycle and the first harmonic no longer describes it.
    // Compare where it slides all the cycle (above 2.5× the lock-up), after the first three
    // cycles (the release from the linear design's mode shape).
    let lock = 8000.0 * 93.0 / (5.017e6 * std::f64::consts::PI.powi(2) / 4.0);
    let mut compared = 0;
    for (p, w) in decay.iter().zip(&want).skip(3) {
        let w = w.expect("the fixed point converged");
        if p.amplitude_m > 2.5 * lock {
            compared += 1;
            assert!(
                (p.zeta / w - 1.0).abs() < 0.10,
                "A = {}: {} vs {w}",
                p.amplitude_m,
                p.zeta
            );
        }
    }
    assert!(compared > 10, "{compared}");
    // Below the lock-up the decay stops: the last peaks barely decay.
    assert!(decay.last().unwrap().zeta < 0.003 && decay.last().unwrap().amplitude_m > 0.5 * lock);
    assert!(r.energy_balance.abs() < 0.01, "{}", r.energy_balance);
}

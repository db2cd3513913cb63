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
fn bouc_wen_free_decay_against_equivalent_linearisation() {
    // Spencer's damper (force scale 1, 0 V) as the TMD's element, released from mode 1 at
    // 0.5 m: the simulated decay (the Bouc–Wen equations integrated with the cable) against
    // the fixed point on the tabulated first harmonic of its steady cycles, where the element
    // slides (predicted ζ at least half its largest), after the release's first three peaks.
    let case = case();
    let element = MrModel::BoucWen {
        params: cabledamp::model::mr::SPENCER_1997,
        force_scale: 1.0,
        volts_per_a: 1.0,
    };
    let s = setup(
        Excitation::FreeDecay {
            mode: 1,
            amplitude_m: 0.5,
        },
        Some(element.clone()),
        60.0,
    );
    let prep = prepare(&case, &design(), &s).unwrap();
    let r = run(&prep, &s, &passive(0.0)).unwrap();
    let decay = r.decay.unwrap();
    let amps: Vec<f64> = decay.iter().map(|p| p.amplitude_m).collect();
    let want = cabledamp::simulate::predicted(&case, &design(), &prep, &element, 0.0, 1, &amps);
    let top = want.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
    let mut compared = 0;
    let mut worst: f64 = 0.0;
    for (p, w) in decay.iter().zip(&want).skip(3) {
        let w = w.expect("the fixed point converged");
        if w >= 0.5 * top {
            compared += 1;
            worst = worst.max((p.zeta / w - 1.0).abs());
        }
    }
    eprintln!("Bouc–Wen decay: {compared} peaks compared, worst {worst:.3}, top ζ {top:.5}");
    assert!(compared > 10, "{compared}");
    assert!(worst < 0.10, "{worst}");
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

mod cli {
    use crate::cli::{cabledamp, case_path};

    /// `simulate RESULT` under 10 N RMS of white noise at the lab's shaker for `seconds`.
    fn lab_white_noise<'a>(result: &'a str, seconds: &'a str) -> Vec<&'a str> {
        vec![
            "simulate",
            result,
            "--excitation",
            "white-noise",
            "--load-position-m",
            "0.79",
            "--force-n",
            "10",
            "--duration-s",
            seconds,
        ]
    }

    fn lab_result(dir: &std::path::Path) -> String {
        let out = dir.join("lab");
        let o = cabledamp(&[
            "run",
            &case_path("lab-semiactive"),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--backend",
            "cpu",
        ]);
        assert!(
            o.status.code().is_some_and(|c| c <= 1),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        out.join("result.json").display().to_string()
    }

    #[test]
    fn on_the_lab_cable_active_beats_semi_active_beats_passive() {
        // The dissertation's Table 3-1 comparison on the same white noise at the shaker
        // (four seeds of 10 s, σ_disp averaged per law): the ideal actuator below the
        // clipped-LQG semi-active damper, below the MR damper at 0 A, below the optimal
        // viscous damper; the semi-active force the largest of the four.
        let dir = tempfile::tempdir().unwrap();
        let result = lab_result(dir.path());
        let sim = |extra: &[&str]| -> serde_json::Value {
            let base = [
                &lab_white_noise(&result, "10")[..],
                &["--batch", "--seeds", "1,2,3,4", "--json", "--quiet"][..],
            ]
            .concat();
            let o = cabledamp(&[&base[..], extra].concat());
            assert_eq!(
                o.status.code(),
                Some(0),
                "{}",
                String::from_utf8_lossy(&o.stderr)
            );
            serde_json::from_slice(&o.stdout).unwrap()
        };
        let doc = sim(&["--control", "active,clipped-lqg,passive-off,lyapunov"]);
        let viscous = sim(&["--mr-model", "viscous"]);
        let mean = |d: &serde_json::Value, control: &str, key: &str| -> f64 {
            let runs: Vec<f64> = d["runs"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|r| r["control"].as_str().unwrap().starts_with(control))
                .map(|r| r[key].as_f64().unwrap())
                .collect();
            assert_eq!(runs.len(), 4, "{control}: one run per seed");
            runs.iter().sum::<f64>() / 4.0
        };
        let [active, clipped, mr0, optimal_viscous] = [
            mean(&doc, "active", "sigma_disp_m"),
            mean(&doc, "clipped-lqg", "sigma_disp_m"),
            mean(&doc, "passive", "sigma_disp_m"),
            mean(&viscous, "passive", "sigma_disp_m"),
        ];
        eprintln!(
            "lab mean sigma_disp (mm): active {:.4}, clipped {:.4}, MR 0 A {:.4}, viscous {:.4}",
            1e3 * active,
            1e3 * clipped,
            1e3 * mr0,
            1e3 * optimal_viscous
        );
        assert!(active < clipped, "active {active} vs clipped {clipped}");
        assert!(clipped < mr0, "clipped {clipped} vs MR 0 A {mr0}");
        assert!(
            mr0 < optimal_viscous,
            "MR 0 A {mr0} vs viscous {optimal_viscous}"
        );
        let clipped_force = mean(&doc, "clipped-lqg", "rms_force_n");
        for other in [
            mean(&doc, "active", "rms_force_n"),
            mean(&doc, "passive", "rms_force_n"),
            mean(&viscous, "passive", "rms_force_n"),
        ] {
            assert!(clipped_force > other, "{clipped_force} vs {other}");
        }
        for r in doc["runs"].as_array().unwrap() {
            assert!(r["energy_balance"].as_f64().unwrap().abs() < 0.01, "{r}");
        }
    }

    #[test]
    fn a_batch_runs_every_combination_and_matches_single_runs() {
        let dir = tempfile::tempdir().unwrap();
        let result = lab_result(dir.path());
        let out = dir.path().join("batch");
        let common = [
            "simulate",
            &result,
            "--mr-model",
            "bingham",
            "--yield-force-n",
            "60",
            "--duration-s",
            "2",
            "--json",
            "--quiet",
        ];
        let batch = [
            "--batch",
            "--amplitudes-m",
            "0.005,0.02",
            "--currents-a",
            "0,1",
            "--control",
            "passive,passive-off",
            "--out",
            out.to_str().unwrap(),
        ];
        let o = cabledamp(&[&common[..], &batch[..]].concat());
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let runs = doc["runs"].as_array().unwrap();
        // 2 amplitudes × (passive at 0 and 1 A, passive-off once: it takes no current).
        assert_eq!(runs.len(), 6, "{doc}");
        let csv = std::fs::read_to_string(out.join("batch.csv")).unwrap();
        assert_eq!(csv.lines().count(), 7, "{csv}");
        assert!(!out.join("history-1.csv").exists());
        // Each run is the run a single command gives with the same values.
        let r = runs
            .iter()
            .find(|r| r["batch"]["amplitude_m"] == 0.02 && r["batch"]["current_a"] == 1.0)
            .unwrap();
        assert_eq!(r["control"], "passive 1 A");
        let one = cabledamp(
            &[
                &common[..],
                &[
                    "--amplitude-m",
                    "0.02",
                    "--current-a",
                    "1",
                    "--control",
                    "passive",
                ][..],
            ]
            .concat(),
        );
        assert_eq!(
            one.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&one.stderr)
        );
        let single: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
        let s = &single["runs"][0];
        assert!(s.get("batch").is_none());
        for key in [
            "sigma_disp_m",
            "peak_force_n",
            "max_stroke_m",
            "energy_dissipated_j",
        ] {
            assert_eq!(r[key], s[key], "{key}");
        }
        // Lists need --batch, and each list its excitation.
        for bad in [
            &["--amplitudes-m", "0.01,0.02"][..],
            &["--batch", "--seeds", "1,2"][..],
            &["--batch", "--forces-n", "1,2"][..],
            &["--batch", "--amplitudes-m", "0.01,-1"][..],
            &["--batch", "--amplitudes-m", "0.01,nan"][..],
        ] {
            let o = cabledamp(&[&common[..], bad].concat());
            assert_eq!(
                o.status.code(),
                Some(2),
                "{bad:?}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
    }

    #[test]
    fn a_comparison_of_laws_on_white_noise_balances_its_energy() {
        let dir = tempfile::tempdir().unwrap();
        let result = lab_result(dir.path());
        let out = dir.path().join("sim");
        let noise = lab_white_noise(&result, "4");
        let o = cabledamp(
            &[
                &noise[..],
                &[
                    "--control",
                    "passive-off,passive-on,clipped-lqg,lyapunov",
                    "--json",
                    "--quiet",
                    "--out",
                    out.to_str().unwrap(),
                ][..],
            ]
            .concat(),
        );
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let runs = doc["runs"].as_array().unwrap();
        assert_eq!(runs.len(), 4);
        for r in runs {
            for key in [
                "sigma_disp_m",
                "peak_disp_m",
                "rms_force_n",
                "peak_force_n",
                "max_stroke_m",
                "energy_dissipated_j",
            ] {
                assert!(r[key].as_f64().unwrap().is_finite(), "{key}: {r}");
            }
            assert!(r["energy_balance"].as_f64().unwrap().abs() < 0.01, "{r}");
            // The element only dissipates, and the clipped law never asks it for a force
            // that is not dissipative.
            assert!(r["energy_dissipated_j"].as_f64().unwrap() > 0.0);
            assert_eq!(r["non_dissipative_commands"], 0, "{r}");
        }
        // The same excitation: the off and on coils differ, and more friction moves less.
        assert!(runs[1]["max_stroke_m"].as_f64() < runs[0]["max_stroke_m"].as_f64());
        for f in ["simulate.json", "history-1.csv", "time-history.svg"] {
            assert!(out.join(f).exists(), "{f}");
        }
    }

    #[test]
    fn free_decay_reports_decay_and_prediction() {
        let dir = tempfile::tempdir().unwrap();
        let result = lab_result(dir.path());
        let doc = crate::cli::json_of(&[
            "simulate",
            &result,
            "--mr-model",
            "bingham",
            "--yield-force-n",
            "20",
            "--amplitude-m",
            "0.02",
            "--duration-s",
            "3",
            "--json",
            "--quiet",
        ]);
        let run = &doc["runs"][0];
        assert!(run["decay"].as_array().unwrap().len() > 5);
        assert!(!run["predicted"].as_array().unwrap().is_empty());
        assert!(run["decay"][0]["zeta"].as_f64().unwrap() > 0.0);
    }

    #[test]
    fn bad_simulate_input_exits_2_naming_the_flag() {
        let dir = tempfile::tempdir().unwrap();
        let result = lab_result(dir.path());
        let out = dir.path().join("never");
        for (args, flag) in [
            (vec!["--control", "magic"], "--control"),
            (
                vec![
                    "--excitation",
                    "stepped-sine",
                    "--from-hz",
                    "12",
                    "--to-hz",
                    "8",
                ],
                "--from-hz",
            ),
            (
                vec!["--excitation", "stepped-sine", "--steps", "1"],
                "--steps",
            ),
            (vec!["--steps", "5"], "--steps"),
            (vec!["--duration-s", "nan"], "--duration-s"),
            (vec!["--duration-s", "-1"], "--duration-s"),
            (
                vec!["--load-position-m", "7.16", "--excitation", "harmonic"],
                "--load-position-m",
            ),
            (vec!["--force-n", "5"], "--force-n"),
            (
                vec!["--mr-model", "viscous", "--yield-force-n", "3"],
                "--yield-force-n",
            ),
            (vec!["--shapes", "100000"], "--shapes"),
            (vec!["--duration-s", "3000"], "--duration-s"),
        ] {
            let mut all = vec![
                "simulate",
                result.as_str(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
            ];
            all.extend(args.iter().copied());
            let o = cabledamp(&all);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains(flag), "{args:?}: {err}");
            assert!(!out.exists(), "{args:?}: no partial output");
        }
        // A case with a free design is refused.
        let o = cabledamp(&["simulate", &case_path("example-mid-span"), "--quiet"]);
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains("free"));
    }
}

#[test]
fn a_stepped_sine_gives_the_frequency_domain_response() {
    // The linear design under a uniform load stepped through the first mode's band: the steady
    // amplitude of each step at mid-span against the exact forced response of MODEL.md §6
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
    let cable = *case.cable.physical().unwrap();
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
    let cable = *case.cable.physical().unwrap();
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

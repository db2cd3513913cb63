//! The fits against loops synthesised from known elements ([`super::synthetic`]).

use super::synthetic::{LoopTest, Wave, records};
use super::*;
use crate::model::mr::{CurrentLaw, MrModel, SPENCER_1997};

fn tests_at(currents: &[f64], freqs: &[f64], amplitude_m: f64, cycles: usize) -> Vec<LoopTest> {
    currents
        .iter()
        .flat_map(|&current_a| {
            freqs.iter().map(move |&frequency_hz| LoopTest {
                wave: Wave::Sine,
                current_a,
                frequency_hz,
                amplitude_m,
                cycles,
                sample_hz: 200.0 * frequency_hz.max(1.0),
            })
        })
        .collect()
}

#[test]
fn bingham_coefficients_come_back_within_2_percent_through_2_percent_noise() {
    let truth = MrModel::Bingham {
        c0: CurrentLaw::Affine {
            at_zero: 200.0,
            per_a: 200.0,
        },
        yield_force: CurrentLaw::Affine {
            at_zero: 20.0,
            per_a: 160.0,
        },
    };
    let currents = [0.0, 0.25, 0.5];
    for with_velocity in [true, false] {
        let recs = records(
            &truth,
            &tests_at(&currents, &[1.0, 2.5], 0.01, 5),
            0.02,
            7,
            with_velocity,
        );
        let request = FitRequest {
            model: FitModel::Bingham,
            law: LawForm::Affine,
            sliding_above: SLIDING_ABOVE,
        };
        let fit = fit(&recs, &[], &request).unwrap();
        for c in &fit.currents {
            let crate::model::mr::MrElement::Bingham { c0, yield_force } = truth.at(c.current_a)
            else {
                unreachable!()
            };
            let got_c0 = c.parameters["c0_n_s_per_m"].as_f64().unwrap();
            let got_fy = c.parameters["yield_force_n"].as_f64().unwrap();
            eprintln!(
                "v {with_velocity} I {}: C0 {got_c0} ({c0}), F_y {got_fy} ({yield_force}), nrmse {}",
                c.current_a, c.nrmse
            );
            assert!((got_c0 / c0 - 1.0).abs() < 0.02, "C0 {got_c0} vs {c0}");
            assert!(
                (got_fy / yield_force - 1.0).abs() < 0.02,
                "F_y {got_fy} vs {yield_force}"
            );
            // The residual is the noise and the samples at the reversals, where a sample's
            // sign of u̇ decides a jump of 2F_y.
            assert!(
                c.nrmse < 0.2 && (c.energy_ratio - 1.0).abs() < 0.02,
                "{c:?}"
            );
        }
        assert!((fit.law["yield_force_n_per_a"].as_f64().unwrap() / 160.0 - 1.0).abs() < 0.02);
    }
}

#[test]
fn bouc_wen_fitted_to_spencer_predicts_held_out_loops_and_its_damping() {
    let truth = MrModel::BoucWen {
        params: SPENCER_1997,
        force_scale: 1.0,
        volts_per_a: 1.0,
    };
    let currents = [0.0, 1.0, 2.0];
    let fit_set = tests_at(&currents, &[0.5, 2.0, 5.0], 0.01, 4);
    let hold_set: Vec<LoopTest> = currents
        .iter()
        .flat_map(|&current_a| {
            [(1.0, 0.005), (3.5, 0.015)].map(|(frequency_hz, amplitude_m)| LoopTest {
                wave: Wave::Sine,
                current_a,
                frequency_hz,
                amplitude_m,
                cycles: 3,
                sample_hz: 200.0 * frequency_hz,
            })
        })
        .collect();
    // A triangle stroke too (constant speed between reversals, the velocity a square wave):
    // a waveform the fit has not seen.
    let hold_set: Vec<LoopTest> = hold_set
        .into_iter()
        .chain(currents.iter().map(|&current_a| LoopTest {
            wave: Wave::Triangle,
            current_a,
            frequency_hz: 1.5,
            amplitude_m: 0.008,
            cycles: 3,
            sample_hz: 600.0,
        }))
        .collect();
    let recs = records(&truth, &fit_set, 0.0, 1, true);
    let hold = records(&truth, &hold_set, 0.0, 2, true);
    let request = FitRequest {
        model: FitModel::BoucWen,
        law: LawForm::Table,
        sliding_above: SLIDING_ABOVE,
    };
    let t0 = std::time::Instant::now();
    let fit = fit(&recs, &hold, &request).unwrap();
    eprintln!("fit in {:.2} s", t0.elapsed().as_secs_f64());
    for q in &fit.holdout {
        eprintln!(
            "holdout {} A {} Hz {} m: nrmse {:.4} energy {:.4}",
            q.current_a, q.frequency_hz, q.amplitude_m, q.nrmse, q.energy_ratio
        );
    }
    for q in &fit.holdout {
        assert!(q.nrmse < 0.05, "{q:?}");
    }
    // C_eq over the strokes of the amplitude study (1 mm to a few cable diameters) and the
    // frequencies of the loops, through the element's own steady cycle (the shooting of
    // model::mr, not the fit's integrator).
    let mut worst: f64 = 0.0;
    for &i in &currents {
        for x in [0.001, 0.002, 0.005, 0.01, 0.02, 0.03] {
            for f_hz in [0.5, 1.0, 2.5, 5.0] {
                let w = 2.0 * std::f64::consts::PI * f_hz;
                let want = truth.at(i).equivalent(x, w).coef_n_s_per_m;
                let got = fit.element.at(i).equivalent(x, w).coef_n_s_per_m;
                worst = worst.max((got / want - 1.0).abs());
            }
        }
    }
    eprintln!("worst C_eq deviation {worst:.2e}");
    assert!(worst < 0.05, "{worst}");
}

#[test]
fn the_fit_integrator_reproduces_the_generating_element() {
    // At the true parameters (A = 301 rescaled to 1), the ROS2 force along a record against
    // the RK4 force history that made it.
    let truth = MrModel::BoucWen {
        params: SPENCER_1997,
        force_scale: 1.0,
        volts_per_a: 1.0,
    };
    for t in tests_at(&[0.0, 2.0], &[0.5, 5.0], 0.01, 3) {
        let recs = records(&truth, &[t], 0.0, 1, true);
        let r = &recs[0];
        let crate::model::mr::MrElement::BoucWen { params, command_v } = truth.at(t.current_a)
        else {
            unreachable!()
        };
        let e = bouc_wen_element(&params, command_v);
        let q = quality(r, e.force(r, None).0, bouc_wen::fitted_span(r));
        eprintln!(
            "{} A {} Hz: nrmse {:.2e}, energy {:.6}",
            t.current_a, t.frequency_hz, q.nrmse, q.energy_ratio
        );
        assert!(q.nrmse < 2e-3, "{q:?}");
    }
}

#[test]
fn the_lab_damper_has_the_dissertations_peak_forces() {
    // Chapter 2: about 10 N at 0 A and 80 N at 0.5 A at 1 Hz and 10 mm (steady cycles).
    let m = super::synthetic::lab_damper();
    let peak = |i: f64, f_hz: f64| {
        let t = LoopTest {
            wave: Wave::Sine,
            current_a: i,
            frequency_hz: f_hz,
            amplitude_m: 0.01,
            cycles: 3,
            sample_hz: 1000.0 * f_hz,
        };
        let (_, _, _, f) = super::synthetic::record(&m, &t, 0.0, 0);
        f[1000..].iter().fold(0.0f64, |a, v| a.max(v.abs()))
    };
    assert!((peak(0.0, 1.0) - 10.0).abs() < 0.01, "{}", peak(0.0, 1.0));
    assert!((peak(0.5, 1.0) - 80.0).abs() < 0.08, "{}", peak(0.5, 1.0));
    // Its force rises with frequency at 0 A (the fluid's viscosity) far more than at 0.4 A
    // (the field's yield stress), as §2.2 measured (4.4 against 2.3 times from 0.5 to 5 Hz;
    // the dissertation calls the 0.4 A force flat).
    let rise = |i: f64| peak(i, 5.0) / peak(i, 0.5);
    assert!(
        rise(0.0) > 1.5 * rise(0.4),
        "{} vs {}",
        rise(0.0),
        rise(0.4)
    );
}

use super::*;

/// The laboratory cable of cases/lab-semiactive.toml with its dashpot fixed at ξ_v.
fn lab(coef: f64) -> (Case, Design) {
    let text = include_str!("../../../cases/lab-semiactive.toml").replace(
        "viscous_coef = [0.01, 10.0]",
        &format!("viscous_coef = {coef}"),
    );
    let case = crate::case::parse(&text, "lab").expect("the shipped case reads");
    let coords = crate::refine::Coordinates::new(&case, scenarios(&case).len());
    let design = coords.design(&[]);
    (case, design)
}

/// `simulate`'s defaults: a free decay of the lowest target mode under the passive law.
fn request() -> Request {
    Request {
        mr_model: None,
        yield_force_n: None,
        mr_c0_n_s_per_m: None,
        current_a: None,
        control: vec![LawKind::Passive],
        excitation: ExcitationKind::FreeDecay,
        mode: None,
        amplitude_m: None,
        release: None,
        force_n: None,
        frequency_hz: None,
        load_position_m: None,
        from_hz: None,
        to_hz: None,
        steps: None,
        duration_s: 2.0,
        shapes: 8,
        cable_damping_ratio: None,
        lqr_weight: None,
        seed: 1,
        batch: false,
        amplitudes_m: Vec::new(),
        forces_n: Vec::new(),
        currents_a: Vec::new(),
        seeds: Vec::new(),
    }
}

fn no_schedule() -> Result<Vec<(f64, f64)>, PlanError> {
    Err(PlanError::Input("no schedule here".into()))
}

fn planned(r: &Request) -> Result<Plan, PlanError> {
    planned_at(r, 0.02)
}

fn planned_at(r: &Request, coef: f64) -> Result<Plan, PlanError> {
    let (case, design) = lab(coef);
    plan(r, (case, design, None), false, &no_schedule)
}

#[test]
fn the_default_plan_samples_forty_times_the_released_mode() {
    // The taut string's f1 = √(T/m)/(2L) = 7.71 Hz; a light damper (ξ_v = 0.02) at
    // r = 0.28 and the sag (λ² = 0.059) move it by under 3 %; a rigid one pins the
    // cable there, f1/(1 − r) = 10.7 Hz. 40 samples per period, one run at 0 A.
    let f1 = (9438.7f64 / 0.775).sqrt() / (2.0 * 7.16);
    let r = 2.01 / 7.16;
    for (coef, f) in [(0.02, f1), (1e4, f1 / (1.0 - r))] {
        let p = planned_at(&request(), coef).expect("the defaults plan");
        let hz = p.batch[0].setup.sample_hz;
        assert!(
            (hz / (40.0 * f) - 1.0).abs() < 0.03,
            "ξ_v = {coef}: {hz} samples/s"
        );
    }
    let p = planned(&request()).expect("the defaults plan");
    assert_eq!(p.batch.len(), 1);
    let b = &p.batch[0];
    assert_eq!(b.controls, vec![Control::Passive { current_a: 0.0 }]);
    let f1 = (9438.7f64 / 0.775).sqrt() / (2.0 * 7.16);
    let ratio = b.setup.sample_hz / (40.0 * f1);
    assert!(
        (ratio - 1.0).abs() < 0.05,
        "{} samples/s",
        b.setup.sample_hz
    );
    assert!(matches!(
        b.setup.excitation,
        Excitation::FreeDecay {
            mode: 1,
            amplitude_m,
            ..
        } if amplitude_m == 0.0127
    ));
    assert_eq!(b.setup.cable_damping_ratio, defaults::CABLE_DAMPING_RATIO);
}

#[test]
fn flags_that_do_not_apply_are_refused_by_name() {
    let refused = |r: Request, flag: &str| match planned(&r) {
        Err(PlanError::Input(m)) => assert!(m.starts_with(flag), "{flag}: {m}"),
        Err(e) => panic!("{flag}: {e}"),
        Ok(_) => panic!("{flag}: planned"),
    };
    refused(
        Request {
            force_n: Some(10.0),
            ..request()
        },
        "--force-n: a free decay has no load",
    );
    refused(
        Request {
            excitation: ExcitationKind::Harmonic,
            mode: Some(1),
            ..request()
        },
        "--mode: a harmonic load sets its own amplitude",
    );
    refused(
        Request {
            steps: Some(5),
            ..request()
        },
        "--steps: only a stepped sine steps",
    );
    refused(
        Request {
            currents_a: vec![0.0, 0.5],
            ..request()
        },
        "--currents-a: a list runs a batch; add --batch",
    );
    refused(
        Request {
            batch: true,
            seeds: vec![1, 2],
            ..request()
        },
        "--seeds: a free decay has no load",
    );
    refused(
        Request {
            control: vec![LawKind::Adaptive],
            ..request()
        },
        "no schedule here",
    );
    // A batch of two currents under the passive law: two combinations.
    let p = planned(&Request {
        batch: true,
        currents_a: vec![0.0, 0.5],
        ..request()
    })
    .expect("a batch plans");
    assert_eq!(jobs(&p).len(), 2);
}

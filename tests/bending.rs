//! The tensioned beam (docs/model.md §10): the root finder against the Galerkin beam model, the
//! bare beam's frequencies, and the damper behaviour the literature reports.

use crate::common::{GALERKIN_SINES, galerkin_agrees, tmd, verified};
use cabledamp::model::galerkin::galerkin_roots;
use cabledamp::model::{CableModel, Closed, Complex, Device, Ends, bare_modes};

fn beam(xi: f64, ends: Ends, device: Device<f64>, position: f64) -> Closed<f64> {
    Closed::new(CableModel::Beam { xi, ends }, device, position)
}

#[test]
fn the_galerkin_beam_has_the_bare_frequencies() {
    for ends in Ends::ALL {
        for xi in [5.0, 30.0, 400.0, 3000.0] {
            let system = beam(xi, ends, Device::None, 0.3);
            let roots = galerkin_roots(&system, GALERKIN_SINES);
            for m in bare_modes(&system.model, 5) {
                let nearest = roots
                    .iter()
                    .map(|z| (z.im - m.freq).abs() + z.re.abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    nearest < 1e-7 * m.freq,
                    "{ends:?} ξ {xi}: {} off by {nearest:e}",
                    m.freq
                );
            }
        }
    }
}

#[test]
fn beams_with_each_device_agree_with_galerkin() {
    for ends in Ends::ALL {
        for (xi, device, position) in [
            (50.0, Device::Viscous { coef: 2.0 }, 0.02),
            (8.0, tmd(0.05, 1.0, 0.1), 0.4),
            (300.0, tmd(0.02, 2.0, 0.3), 0.1),
            (
                20.0,
                Device::SpringDashpot {
                    stiffness: 4.0,
                    coef: 0.2,
                },
                0.15,
            ),
            (1500.0, Device::Viscous { coef: 1.0 }, 0.01),
        ] {
            let system = beam(xi, ends, device, position);
            let spectrum = verified(&system, 5);
            if let Err(e) = galerkin_agrees(&system, &spectrum, 1e-6) {
                panic!("{system:?}: {e}");
            }
        }
    }
}

mod property {
    //! The root finder on random beams across the documented ranges (ξ from 5 to 5000, both
    //! end conditions, μ up to 1, η up to 10, dashpots, positions down to 10⁻³): what it calls
    //! verified agrees with the Galerkin beam model root for root, and what it cannot prove it
    //! says.

    use super::beam;
    use crate::common::{galerkin_agrees_within, tmd};
    use cabledamp::model::{Closed, Device, Ends};
    use cabledamp::roots::{ModeStatus, solve_modes};
    use proptest::prelude::*;

    fn system() -> impl Strategy<Value = Closed<f64>> {
        let device = prop_oneof![
            3 => (-3.0f64..0.0, 0.3f64..3.0, -3.0f64..1.0)
                .prop_map(|(mu, nu, eta)| tmd(10f64.powf(mu), nu, 10f64.powf(eta))),
            1 => (-2.0f64..3.0).prop_map(|c| Device::Viscous { coef: 10f64.powf(c) }),
        ];
        (device, -3.0f64..-0.301, 0.7f64..3.7, prop::bool::ANY).prop_map(
            |(device, position, xi, clamped)| {
                let ends = if clamped { Ends::Clamped } else { Ends::Hinged };
                beam(10f64.powf(xi), ends, device, 10f64.powf(position))
            },
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: std::env::var("CABLEDAMP_BEAM_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48),
            rng_seed: proptest::test_runner::RngSeed::Fixed(2027),
            failure_persistence: None,
            ..ProptestConfig::default()
        })]
        #[test]
        fn verified_beam_spectra_agree_with_galerkin(system in system()) {
            let spectrum = solve_modes(&system, 3);
            if spectrum.verified {
                prop_assert!(spectrum.modes.iter().all(|m| m.status == ModeStatus::Ok));
                // 1e-6, times |S|² above 1: the Galerkin model's own truncation error grows for
                // the deep, localised roots of a damper near an anchorage (measured 2e-5 at
                // S = −19, r1 = 0.005), while a missed or doubled root is off by O(1).
                let agreement =
                    galerkin_agrees_within(&system, &spectrum, |s| 1e-6 * s.max(1.0).powi(2));
                prop_assert!(agreement.is_ok(), "{system:?}: called verified, but {}", agreement.unwrap_err());
            } else {
                prop_assert!(
                    spectrum.modes.iter().any(|m| m.status != ModeStatus::Ok),
                    "{system:?}: unverified, yet every mode says ok"
                );
            }
        }
    }
}

/// Mid-span response of the hinged beam by modal superposition: its own modes are the sines,
/// with stiffness ½[(nπ)² + (nπ)⁴/ξ²], and the device's force a rank-one correction.
fn hinged_modal_midspan(
    xi: f64,
    device: Device<f64>,
    r1: f64,
    w: f64,
    damping: f64,
) -> Complex<f64> {
    use std::f64::consts::PI;
    let s = Complex::new(0.0, w);
    let z = cabledamp::model::forced::device_term(&device, s);
    let (mut a, mut b) = (Complex::zero(), Complex::zero());
    let mut modal = Vec::new();
    for n in 1..=20000 {
        let np = n as f64 * PI;
        let d = ((s * s + s * damping) * (PI * PI) + np * np * (1.0 + np * np / (xi * xi))) * 0.5;
        let f = if n % 2 == 1 { 2.0 / np } else { 0.0 };
        let phi = (np * r1).sin();
        a += Complex::real(phi * f) / d;
        b += Complex::real(phi * phi) / d;
        modal.push((d, f, phi, (np * 0.5).sin()));
    }
    let vc = a / (Complex::one() + z * b);
    modal
        .iter()
        .fold(Complex::zero(), |acc, &(d, f, phi, mid)| {
            acc + (Complex::real(f) - z * vc * phi) / d * mid
        })
}

#[test]
fn the_beam_s_forced_response_is_the_modal_sum_and_the_galerkin_one() {
    use cabledamp::model::forced::midspan_response;
    use cabledamp::model::galerkin::galerkin_midspan_response;
    for (xi, device, r1) in [
        (6.0, tmd(0.03, 1.4, 0.12), 0.35),
        (40.0, Device::Viscous { coef: 0.8 }, 0.05),
        (400.0, tmd(0.02, 1.0, 0.1), 0.1),
    ] {
        for i in 1..=40 {
            let w = 0.075 * i as f64;
            let closed = midspan_response(&beam(xi, Ends::Hinged, device, r1), w, 0.01);
            let modal = hinged_modal_midspan(xi, device, r1, w, 0.01);
            let err = (closed - modal).abs() / closed.abs().max(1e-3);
            assert!(err < 1e-6, "hinged ξ {xi} ω {w}: {closed:?} vs {modal:?}");
            let clamped = beam(xi, Ends::Clamped, device, r1);
            let closed = midspan_response(&clamped, w, 0.01);
            let galerkin = galerkin_midspan_response(&clamped, w, 0.01, GALERKIN_SINES);
            let err = (closed - galerkin).abs() / closed.abs().max(1e-3);
            assert!(
                err < 1e-6,
                "clamped ξ {xi} ω {w}: {closed:?} vs {galerkin:?}"
            );
        }
    }
}

#[test]
fn the_beam_s_mode_shapes_agree_with_the_galerkin_eigenvectors() {
    use cabledamp::model::forced::{device_participation, mode_shape};
    use cabledamp::model::galerkin::galerkin_mode_ratio;
    for ends in Ends::ALL {
        for (xi, device, r1) in [
            (8.0, tmd(0.02, 1.2, 0.15), 0.3),
            (60.0, Device::Viscous { coef: 1.5 }, 0.03),
        ] {
            let system = beam(xi, ends, device, r1);
            let s = verified(&system, 3).cable(1).unwrap().s.unwrap();
            let shape = mode_shape(&system, s, 2000);
            let at_device = shape[(r1 * 2000.0).round() as usize].abs();
            assert!((device_participation(&system, s) - at_device).abs() < 1e-9);
            let reference = galerkin_mode_ratio(&system, s, GALERKIN_SINES, r1);
            assert!(
                (at_device - reference).abs() < 1e-6,
                "{ends:?} ξ {xi}: {at_device} vs {reference}"
            );
            // Clamped ends hold the slope too: the shape leaves each end flat.
            if ends == Ends::Clamped {
                let slope = (shape[1] - shape[0]).abs() * 2000.0;
                let inner = (shape[201] - shape[200]).abs() * 2000.0;
                assert!(
                    slope < 0.05 * inner.max(1e-9) + 1e-3 * xi,
                    "slope at the end {slope} vs {inner}"
                );
            }
        }
    }
}

#[test]
fn no_root_where_the_two_families_meet() {
    // At S = ±ξ/(2π) the two families' P coincide; the closed forms divide there (and the
    // clamped one by w²). The winding number around both points is 0: no spurious root, and
    // the argument principle can run through them.
    use cabledamp::roots::count_in_circle;
    for ends in Ends::ALL {
        for xi in [5.0, 12.0, 80.0] {
            for device in [
                Device::None,
                Device::Viscous { coef: 3.0 },
                tmd(0.1, 1.0, 2.0),
            ] {
                let system = beam(xi, ends, device, 0.2);
                for sign in [1.0, -1.0] {
                    let at = Complex::real(sign * xi / (2.0 * std::f64::consts::PI));
                    for radius in [1e-6, 1e-3] {
                        let count = count_in_circle(&system, at, radius);
                        assert_eq!(
                            count,
                            Ok(0),
                            "{ends:?} ξ {xi} {device:?} at {at:?} r {radius}"
                        );
                    }
                }
            }
        }
    }
}

/// The best damping of mode 1 a grounded dashpot at `position` gives, over its coefficient,
/// and that coefficient: golden sections on log ξ_v of the verified solver's ζ₁.
fn optimum(model: CableModel<f64>, position: f64) -> (f64, f64) {
    use cabledamp::model::forced::golden_section_max;
    let zeta = |log_c: f64| {
        let system = Closed::new(
            model,
            Device::Viscous {
                coef: 10f64.powf(log_c),
            },
            position,
        );
        cabledamp::roots::solve_modes(&system, 1)
            .cable(1)
            .and_then(|m| m.zeta())
            .unwrap_or(0.0)
    };
    let best = golden_section_max(zeta, -2.0, 4.0, 60);
    (zeta(best), 10f64.powf(best))
}

#[test]
fn a_near_end_dashpot_on_a_bending_cable_behaves_as_published() {
    // docs/model.md §10, a/L = 0.02, mode 1. The string: ζ_max = 0.5106·a/L. Clamped ends lower
    // the best damping, governed by ξa/L: ≈ ζ_string·(1 − 1/(2ξa/L)) for ξa/L ≳ 10, bottoming
    // out near 0.84 of it at ξa/L ≈ 1, and raise the optimal coefficient; hinged ends raise
    // the damping. The Main–Krenk estimate (ω∞ − ω0)/(2ω0) holds within 1 %.
    use cabledamp::model::main_krenk_zeta;
    let a = 0.02;
    let (string, c_string) = optimum(CableModel::Taut, a);
    assert!(
        (string / a - 0.5106).abs() < 5e-4,
        "string ζ_max/a = {}",
        string / a
    );
    assert!((main_krenk_zeta(&CableModel::Taut, a, 1) / string - 1.0).abs() < 0.01);
    let steps = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 200.0, 2000.0];
    for ends in Ends::ALL {
        let mut previous: Option<(f64, f64)> = None;
        for xia in steps {
            let model = CableModel::Beam { xi: xia / a, ends };
            let (zeta, coef) = optimum(model, a);
            let (ratio, coef_ratio) = (zeta / string, coef / c_string);
            let estimate = main_krenk_zeta(&model, a, 1);
            assert!(
                (estimate / zeta - 1.0).abs() < 0.01,
                "{ends:?} ξa {xia}: Main–Krenk {estimate} vs {zeta}"
            );
            match ends {
                Ends::Clamped => {
                    assert!(
                        ratio < 1.0 && coef_ratio > 1.0,
                        "ξa {xia}: {ratio}, {coef_ratio}"
                    );
                    if xia >= 10.0 {
                        let formula = 1.0 - 1.0 / (2.0 * xia);
                        assert!(
                            (ratio - formula).abs() < 0.01,
                            "ξa {xia}: {ratio} vs {formula}"
                        );
                    }
                    if xia == 1.0 {
                        assert!((ratio - 0.84).abs() < 0.01, "ξa 1: {ratio}");
                    }
                    // More bending (smaller ξa), less damping and a stiffer optimum.
                    if let Some((r, c)) = previous {
                        assert!(ratio > r && coef_ratio < c, "ξa {xia}: {ratio} after {r}");
                    }
                }
                Ends::Hinged => {
                    assert!(ratio > 1.0, "ξa {xia}: {ratio}");
                    if let Some((r, _)) = previous {
                        assert!(ratio < r, "ξa {xia}: {ratio} after {r}");
                    }
                }
            }
            if xia == 2000.0 {
                assert!(
                    (ratio - 1.0).abs() < 1e-3,
                    "{ends:?}: ξ → ∞ gives {ratio} of the string"
                );
            }
            previous = Some((ratio, coef_ratio));
        }
    }
}

struct Silent;
impl cabledamp::sweep::SweepObserver for Silent {}
impl cabledamp::refine::RefineObserver for Silent {}
impl cabledamp::refine::RunObserver for Silent {}

fn run_text(text: &str) -> (cabledamp::case::Case, cabledamp::refine::CaseResult) {
    use cabledamp::sweep::{CpuBackend, Precision};
    let case = cabledamp::case::parse(text, "bending-case.toml").unwrap();
    let result =
        cabledamp::refine::run_case(&case, &mut CpuBackend::new(Precision::F64), &Silent).unwrap();
    (case, result)
}

/// ζ of mode `n` of a design's system rebuilt here on `model` (not through the scenario).
fn zeta_on(
    model: CableModel<f64>,
    result: &cabledamp::refine::CaseResult,
    s: usize,
    n: usize,
) -> f64 {
    let mut system = result.evaluation.scenarios[s].system;
    system.model = model;
    cabledamp::roots::solve_modes(&system, n)
        .cable(n)
        .and_then(|m| m.zeta())
        .unwrap()
}

#[test]
fn run_designs_on_the_beam_in_every_objective() {
    // A dashpot at a/L = 0.03 on a clamped beam, ξ = 40 (ξa/L = 1.2): the best damping is
    // the one golden sections on the coefficient find, well below the string's.
    let a = 0.03;
    let dashpot = |objective: &str| {
        format!(
            "[cable]\nlambda2 = 0\nbending_xi = 40\nends = \"clamped\"\n[device]\nkind = \"viscous\"\n\
             [design]\nposition = {a}\nviscous_coef = [0.1, 50]\n[objective]\n{objective}\n"
        )
    };
    let (best, _) = optimum(
        CableModel::Beam {
            xi: 40.0,
            ends: Ends::Clamped,
        },
        a,
    );
    let (string, _) = optimum(CableModel::Taut, a);
    assert!(best < 0.9 * string, "{best} vs the string's {string}");
    for objective in [
        "kind = \"max-min-damping\"\nmodes = [1]",
        "kind = \"weighted-damping\"\nmodes = [1]\nweights = [1]",
    ] {
        let (_, result) = run_text(&dashpot(objective));
        assert!(result.spectra.iter().all(|s| s.verified));
        assert!(
            (result.objective / best - 1.0).abs() < 1e-4,
            "{objective}: {} vs {best}",
            result.objective
        );
    }
    // The lightest TMD giving 1 % to modes 1 and 2 on a hinged beam: the requirement holds on
    // the beam (solved afresh here), and the same design on the string gives other damping.
    let text = "[cable]\nlambda2 = 0\nbending_xi = 30\nends = \"hinged\"\n[device]\nkind = \"tmd\"\n\
                [design]\nposition = 0.1\nmass_ratio = [0.002, 0.1]\nfreq_ratio = [0.5, 2.5]\n\
                damping_ratio = [0.01, 0.6]\n[objective]\nkind = \"min-mass\"\nmodes = [0, 1, 2]\n\
                [requirement]\ndamping_ratio = 0.01\n[robust]\ntension_factors = [0.9, 1.1]\n";
    let (case, result) = run_text(text);
    assert!(result.requirement_met);
    for (s, sc) in result.scenarios.iter().enumerate() {
        let xi = 30.0 * case.file.tension_factors[s].sqrt();
        assert_eq!(sc.bending, Some((xi, Ends::Hinged)));
        let beam = CableModel::Beam {
            xi,
            ends: Ends::Hinged,
        };
        for n in [1, 2] {
            let on_beam = zeta_on(beam, &result, s, n);
            assert!(on_beam >= 0.01 - 1e-6, "scenario {s} mode {n}: ζ {on_beam}");
            let on_string = zeta_on(CableModel::Taut, &result, s, n);
            assert!(
                (on_string - on_beam).abs() > 1e-4,
                "scenario {s} mode {n}: the beam changed nothing ({on_beam} vs {on_string})"
            );
        }
    }
}

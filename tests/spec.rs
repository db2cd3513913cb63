//! The fabrication specification against independent numbers: docs/model.md §8's physical TMD,
//! the root finder run directly on the tolerance edges, hand-written TMD amplitude ratios and
//! the Bingham energy balance.

use cabledamp::case::{Case, parse};
use cabledamp::export::build_spec;
use cabledamp::model::{CableModel, Closed, Complex, Device};
use cabledamp::refine::{Design, DeviceDesign};
use cabledamp::roots::solve_modes;
use std::f64::consts::PI;

const EXAMPLE_CABLE: &str = "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ndiameter_m = 0.225\n[environment]\nair_density = 1.29\n";

fn case(extra: &str) -> Case {
    parse(&format!("{EXAMPLE_CABLE}{extra}"), "<test>").expect("valid case")
}

fn tmd_case(position: &str) -> Case {
    case(&format!(
        "[device]\nkind = \"tmd\"\n[design]\nposition = {position}\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n[objective]\nkind = \"max-min-damping\"\nmodes = [0, 1]\n[requirement]\nscruton = 10\n"
    ))
}

fn design(position: f64, mu: f64, nu: f64, eta: f64) -> Design {
    Design {
        position,
        device: DeviceDesign::Tmd {
            mass_ratio: mu,
            freq_ratio: nu,
            damping_ratio: vec![eta],
        },
    }
}

#[test]
fn the_example_tmd_in_physical_units() {
    // docs/model.md §8: a 2 % TMD on the example cable is M = 212.2 kg, K = 10 648.2 N/m at ν = 1,
    // η = 0.14 gives C = 420.7 N·s/m; ω0 = 7.08 rad/s; m/(ρD²) = 1747, ζ_req = 0.57 %.
    let spec = build_spec(
        &tmd_case("0.5"),
        &design(0.5, 0.02, 1.0, 0.14),
        "test",
        None,
    )
    .unwrap();
    let d = &spec.device;
    assert!((d.mass_kg.unwrap() - 212.2).abs() < 0.05, "{:?}", d.mass_kg);
    assert!(
        (d.stiffness_n_per_m.unwrap() - 10648.2).abs() < 1.0,
        "{:?}",
        d.stiffness_n_per_m
    );
    // 420.7 used the rounded ω0 = 7.08 rad/s; the exact ω0 = 7.0843 gives 420.9.
    assert!(
        (d.damping_n_s_per_m - 420.7).abs() < 0.25,
        "{}",
        d.damping_n_s_per_m
    );
    assert!((d.position_m - 46.5).abs() < 1e-9);
    assert!((spec.cable.omega0_rad_s - 7.08).abs() < 0.005);
    assert!((spec.cable.mass_parameter - 1747.0).abs() < 1.0);
    let req = spec.requirement.as_ref().unwrap().zeta;
    assert!((req - 0.0057).abs() < 0.00005, "{req}");
    // Every mode's Scruton number is m·ζ/(ρD²), and pass means ζ ≥ ζ_req.
    for m in &spec.modes {
        if let Some(z) = m.zeta {
            assert!((m.scruton.unwrap() - z * 114.09 / (1.29 * 0.225 * 0.225)).abs() < 1e-9);
        }
        if m.targeted {
            assert_eq!(m.pass, Some(m.zeta.unwrap() >= req));
        } else {
            assert_eq!(m.pass, None);
        }
    }
    // Mode 2 has a node at mid-span: reported with ζ = 0 and flagged.
    let mode2 = spec.modes.iter().find(|m| m.number == 2).unwrap();
    assert_eq!(mode2.zeta, Some(0.0));
    assert!(
        spec.warnings
            .iter()
            .any(|w| w.starts_with("modes 2 (0.000 %, Sc 0.0), ")),
        "{:?}",
        spec.warnings
    );
}

/// ζ of mode n of the example cable with a TMD given in physical units, by the root finder.
fn zeta_physical(position: f64, mass_kg: f64, k_n_per_m: f64, c_n_s_per_m: f64, n: usize) -> f64 {
    let (m, l, t): (f64, f64, f64) = (114.09, 93.0, 5.017e6);
    let omega0 = PI / l * (t / m).sqrt();
    let omega_d = (k_n_per_m / mass_kg).sqrt();
    let lambda2 = build_spec(&tmd_case("0.5"), &design(0.5, 0.02, 1.0, 0.1), "", None)
        .unwrap()
        .cable
        .lambda2;
    let sys = Closed::new(
        CableModel::from_lambda2(lambda2),
        Device::Tmd {
            mass_ratio: mass_kg / (m * l),
            freq_ratio: omega_d / omega0,
            damping_ratio: c_n_s_per_m / (2.0 * mass_kg * omega_d),
        },
        position,
    );
    let spectrum = solve_modes(&sys, 3);
    let root = if n == 0 {
        spectrum.damper()
    } else {
        spectrum.cable(n)
    };
    root.and_then(|m| m.zeta()).unwrap()
}

#[test]
fn tolerance_edges_are_where_the_criterion_fails() {
    let spec = build_spec(
        &tmd_case("0.3"),
        &design(0.3, 0.02, 0.95, 0.15),
        "test",
        None,
    )
    .unwrap();
    let d = &spec.device;
    let (mass, k, c) = (
        d.mass_kg.unwrap(),
        d.stiffness_n_per_m.unwrap(),
        d.damping_n_s_per_m,
    );
    let crit = spec.sensitivity.criterion_zeta;
    let worst = |k: f64, c: f64| {
        [0, 1]
            .iter()
            .map(|&n| zeta_physical(0.3, mass, k, c, n))
            .fold(f64::INFINITY, f64::min)
    };
    assert!(worst(k, c) > crit);
    let kt = spec
        .sensitivity
        .detuning_stiffness_n_per_m
        .as_ref()
        .unwrap();
    for (edge, at_bound, outward) in [
        (kt.lo, kt.lo_at_search_bound, 0.99),
        (kt.hi, kt.hi_at_search_bound, 1.01),
    ] {
        if !at_bound {
            assert!(worst(edge, c) >= crit - 1e-9, "inside edge {edge}");
            assert!(worst(edge * outward, c) < crit, "beyond edge {edge}");
        }
    }
    let ct = spec.sensitivity.damping_n_s_per_m.as_ref().unwrap();
    assert!(!ct.lo_at_search_bound && !ct.hi_at_search_bound, "{ct:?}");
    assert!(worst(k, ct.lo) >= crit - 1e-9 && worst(k, ct.lo * 0.99) < crit);
    assert!(worst(k, ct.hi) >= crit - 1e-9 && worst(k, ct.hi * 1.01) < crit);
    // Half-value bandwidth: ζ1 at both ends is half of its peak over C.
    let h = &spec.sensitivity.half_value_bandwidth[0];
    assert_eq!(h.mode, 1);
    let z = |c: f64| zeta_physical(0.3, mass, k, c, 1);
    for edge in [h.lo_n_s_per_m.unwrap(), h.hi_n_s_per_m.unwrap()] {
        assert!(
            (z(edge) - 0.5 * h.peak_zeta).abs() < 1e-6 * h.peak_zeta.max(1.0),
            "{edge}"
        );
    }
    assert!(z(h.peak_damping_n_s_per_m) >= z(h.peak_damping_n_s_per_m * 1.02));
    assert!(z(h.peak_damping_n_s_per_m) >= z(h.peak_damping_n_s_per_m / 1.02));
}

#[test]
fn loads_follow_the_mode_shape_and_the_tmd_amplitude_ratio() {
    // A light, stiff TMD barely changes mode 1, so its shape at r1 = 0.25 is sin(π/4); the
    // stroke is |1 − β|·amplitude with β = (ν² + 2ηνS)/(S² + 2ηνS + ν²) written out here.
    let case = tmd_case("0.25");
    let (mu, nu, eta) = (0.001, 3.0, 0.1);
    let spec = build_spec(&case, &design(0.25, mu, nu, eta), "test", None).unwrap();
    let load = &spec.loads.per_mode[0];
    assert_eq!(load.number, 1);
    assert!(
        (load.participation - (PI / 4.0).sin()).abs() < 2e-3,
        "{}",
        load.participation
    );
    assert!(
        (spec.loads.design_amplitude_m - 0.225).abs() < 1e-12,
        "default amplitude is D"
    );
    let lambda2 = spec.cable.lambda2;
    let sys = Closed::new(
        CableModel::from_lambda2(lambda2),
        Device::Tmd {
            mass_ratio: mu,
            freq_ratio: nu,
            damping_ratio: eta,
        },
        0.25,
    );
    let s = solve_modes(&sys, 2).cable(1).unwrap().s.unwrap();
    let num = Complex::new(nu * nu, 0.0) + s * (2.0 * eta * nu);
    let beta = num / (s * s + s * (2.0 * eta * nu) + nu * nu);
    let expect = (Complex::one() - beta).abs() * load.amplitude_at_device_m;
    assert!(
        (load.stroke_m - expect).abs() < 1e-9 * expect,
        "{} vs {expect}",
        load.stroke_m
    );
    let omega = s.im * spec.cable.omega0_rad_s;
    assert!(
        (load.damper_force_n - spec.device.damping_n_s_per_m * omega * load.stroke_m).abs()
            < 1e-6 * load.damper_force_n
    );
    assert!(
        (load.spring_force_n.unwrap() - spec.device.stiffness_n_per_m.unwrap() * load.stroke_m)
            .abs()
            < 1e-6
    );
}

#[test]
fn the_mr_yield_force_dissipates_what_the_equivalent_dashpot_does() {
    // Per cycle of amplitude X at ω: a dashpot C_eq dissipates πC_eq·ωX², the Bingham element
    // πC0·ωX² + 4F_y·X.
    let case = case(
        "[device]\nkind = \"tmd\"\n[design]\nposition = 0.4\nmass_ratio = 0.02\nfreq_ratio = 1.0\ndamping_ratio = [0.01, 0.5]\n\
         [objective]\nkind = \"max-min-damping\"\nmodes = [1]\n[robust]\ntension_factors = [0.9, 1.0, 1.1]\nadaptive_damping = true\n\
         [requirement]\nscruton = 10\n[spec]\ndesign_amplitude_m = 0.3\nmr_passive_n_s_per_m = 150\n",
    );
    let mut d = design(0.4, 0.02, 1.0, 0.2);
    let DeviceDesign::Tmd { damping_ratio, .. } = &mut d.device else {
        unreachable!()
    };
    *damping_ratio = vec![0.18, 0.2, 0.23];
    let spec = build_spec(&case, &d, "test", None).unwrap();
    assert_eq!(spec.mr.per_scenario.len(), 3);
    let mut forces = Vec::new();
    for m in &spec.mr.per_scenario {
        let omega = 2.0 * PI * m.freq_hz;
        let x = m.stroke_m;
        let fy = m.yield_force_n.unwrap();
        let dashpot = PI * m.equivalent_n_s_per_m * omega * x * x;
        let bingham = PI * 150.0 * omega * x * x + 4.0 * fy * x;
        assert!((dashpot - bingham).abs() < 1e-9 * dashpot);
        forces.push(fy);
    }
    // The equivalent coefficient follows each scenario's η: C = 2ηMω_d with ω_d fixed.
    let c: Vec<f64> = spec
        .mr
        .per_scenario
        .iter()
        .map(|m| m.equivalent_n_s_per_m)
        .collect();
    assert!((c[0] / c[1] - 0.18 / 0.2).abs() < 1e-12 && (c[2] / c[1] - 0.23 / 0.2).abs() < 1e-12);
    assert!((spec.loads.design_amplitude_m - 0.3).abs() < 1e-12);
}

#[test]
fn a_nondimensional_case_has_no_specification() {
    let case = parse(
        "[cable]\nlambda2 = 1.0\n[device]\nkind = \"tmd\"\n[design]\nposition = 0.5\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n",
        "<test>",
    )
    .unwrap();
    let err = build_spec(&case, &design(0.5, 0.02, 1.0, 0.1), "test", None).unwrap_err();
    assert!(err.to_string().contains("physical"), "{err}");
}

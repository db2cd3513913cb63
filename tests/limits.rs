//! Stroke and force limits at the design amplitude (`[requirement] max_stroke_m`,
//! `max_force_n`): the constrained optimum of `run` against a brute-force grid of exact
//! strokes, the sweep's screen against the exact antinode search, and bad limits refused.

use cabledamp::case::{Case, parse};
use cabledamp::model::forced::{Antinode, device_stroke, device_stroke_by};
use cabledamp::model::{CableModel, Closed, Device};
use cabledamp::refine::motion::{ACTIVE_TOL, SCAN_DECIDES_ABOVE, excess, motions};
use cabledamp::refine::{CaseResult, RunObserver, run_case};
use cabledamp::roots::solve_modes;
use cabledamp::sweep::{CpuBackend, Precision, SweepObserver};

struct Silent;
impl SweepObserver for Silent {}
impl cabledamp::refine::RefineObserver for Silent {}
impl RunObserver for Silent {}

const CABLE: &str = "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ninclination_deg = 0.0\ndiameter_m = 0.225\n[environment]\nair_density = 1.29\n[device]\nkind = \"tmd\"\n";

fn default_with(limits: &str) -> Case {
    let text = format!(
        "{CABLE}[design]\nposition = 0.5\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n\
         [objective]\nkind = \"max-min-damping\"\nmodes = [0, 1]\n[requirement]\nscruton = 10\n{limits}"
    );
    parse(&text, "<test>").unwrap()
}

fn run(case: &Case) -> CaseResult {
    run_case(case, &mut CpuBackend::new(Precision::F64), &Silent).unwrap()
}

#[test]
fn a_stroke_limit_gives_the_best_design_within_it() {
    // The default case (ν, η free) with a 0.3 m stroke limit at 0.225 m antinode amplitude,
    // against every design of a 60 × 60 grid over the same box, each solved by the verified
    // root finder and its stroke taken from the exact mode shape.
    let case = default_with("max_stroke_m = 0.3\n");
    let result = run(&case);
    let stroke = result.motion[0].stroke_m;
    assert!(stroke <= 0.3 * (1.0 + ACTIVE_TOL), "stroke {stroke}");
    let model = result.scenarios[0].model();
    let n = 60;
    let mut best_within = f64::NEG_INFINITY;
    let mut best_any = f64::NEG_INFINITY;
    for i in 0..n {
        for j in 0..n {
            let nu = 0.8 + 0.4 * i as f64 / (n - 1) as f64;
            let eta = 0.01 * 50f64.powf(j as f64 / (n - 1) as f64);
            let sys = Closed::new(
                model,
                Device::Tmd {
                    mass_ratio: 0.02,
                    freq_ratio: nu,
                    damping_ratio: eta,
                },
                0.5,
            );
            let spectrum = solve_modes(&sys, case.file.modes);
            let (Some(d), Some(m1)) = (
                spectrum.damper().and_then(|m| m.zeta()),
                spectrum.cable(1).and_then(|m| m.s),
            ) else {
                continue;
            };
            let objective = d.min(-m1.re / m1.abs());
            best_any = best_any.max(objective);
            if 0.225 * device_stroke(&sys, m1) <= 0.3 {
                best_within = best_within.max(objective);
            }
        }
    }
    eprintln!(
        "0.3 m stroke: run {:.6} (stroke {stroke:.6} m), grid best within {best_within:.6}, unlimited grid best {best_any:.6}",
        result.objective
    );
    assert!(
        result.objective >= best_within - 1e-9,
        "a grid design within the limit does better: {best_within} > {}",
        result.objective
    );
    // The grid's spacing bounds how much better the continuous optimum can be.
    assert!(
        result.objective <= best_within + 2e-3,
        "{}",
        result.objective
    );
    // The limit costs damping: the unlimited optimum is far better, and the limited one
    // sits on the limit.
    assert!(best_any > 2.0 * result.objective);
    assert!(
        (stroke - 0.3).abs() < 1e-4,
        "the limit is not active: {stroke}"
    );
}

#[test]
fn limits_hold_in_every_scenario_and_mode_with_position_and_mass_free() {
    // Four free variables, three tension scenarios, modes 1 and 2, a stroke and a force limit:
    // the sweep's ranking screens every grid point, the refinement keeps within both.
    let text = format!(
        "{CABLE}[design]\nposition = [0.05, 0.5]\nmass_ratio = [0.005, 0.05]\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n\
         [objective]\nkind = \"max-min-damping\"\nmodes = [1, 2]\n[robust]\ntension_factors = [0.9, 1.0, 1.1]\n\
         [requirement]\nscruton = 10\nmax_stroke_m = 0.15\nmax_force_n = 1500\n[sweep]\nresolution = 9\n"
    );
    let case = parse(&text, "<test>").unwrap();
    let result = run(&case);
    assert_eq!(result.motion.len(), 6);
    let e = excess(&case, &result.scenarios, &result.evaluation);
    eprintln!(
        "limited robust design: objective {:.6}, excess {e:.2e}, {:?}",
        result.objective, result.motion
    );
    assert!(e <= ACTIVE_TOL, "a limit is exceeded by {e}");
    for m in &result.motion {
        assert!(m.stroke_m <= 0.15 * (1.0 + ACTIVE_TOL), "{m:?}");
        assert!(m.force_n.unwrap() <= 1500.0 * (1.0 + ACTIVE_TOL), "{m:?}");
    }
    // The sweep's best grid point was ranked within the limits by the screen: the exact
    // antinode search agrees.
    let best = result.sweep.best.as_ref().unwrap();
    assert!(excess(&case, &result.scenarios, best) <= 1e-3);
    // The same case without limits exceeds them: the limits shaped the design.
    let free = parse(
        &text.replace("max_stroke_m = 0.15\nmax_force_n = 1500\n", ""),
        "<test>",
    )
    .unwrap();
    let unlimited = run(&free);
    let would = motions(&case, &unlimited.scenarios, &unlimited.evaluation);
    let stroke = would.iter().map(|m| m.stroke_m).fold(0.0, f64::max);
    let force = would.iter().map(|m| m.force_n.unwrap()).fold(0.0, f64::max);
    eprintln!(
        "without limits: objective {:.6}, stroke {stroke:.4} m, force {force:.0} N",
        unlimited.objective
    );
    assert!(stroke > 0.15 || force > 1500.0);
    assert!(unlimited.objective >= result.objective - 1e-9);
}

#[test]
fn the_screen_finds_the_exact_stroke() {
    // Pseudo-random designs on taut and sagging cables, modes 1 to 4, TMDs and dashpots.
    let mut x = 0x2545_f491_u64;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst: f64 = 0.0;
    let mut worst_scan: f64 = 0.0;
    for k in 0..200 {
        let model = if k % 2 == 0 {
            CableModel::Taut
        } else {
            CableModel::Sag {
                lambda2: 4.0 * next(),
            }
        };
        let device = if k % 5 == 0 {
            Device::Viscous {
                coef: 0.01 + 0.2 * next(),
            }
        } else {
            Device::Tmd {
                mass_ratio: 0.005 + 0.05 * next(),
                freq_ratio: 0.8 + 3.0 * next(),
                damping_ratio: 0.01 + 0.5 * next(),
            }
        };
        let sys = Closed::new(model, device, 0.02 + 0.48 * next());
        let spectrum = solve_modes(&sys, 4);
        for mode in 1..=4 {
            let Some(s) = spectrum.cable(mode).and_then(|m| m.s) else {
                continue;
            };
            let exact = device_stroke(&sys, s);
            let screen = device_stroke_by(&sys, s, Antinode::Screen);
            let scan = device_stroke_by(&sys, s, Antinode::Scan);
            // All three search the same field, the screen more coarsely; the scan's stations
            // never reach above the antinode, so its stroke is an upper bound, and within
            // the margin the sweep lets it decide by.
            worst = worst.max((screen - exact).abs() / exact.max(1e-12));
            assert!(scan >= exact * (1.0 - 1e-12), "{scan} < {exact}");
            worst_scan = worst_scan.max(scan / exact - 1.0);
        }
    }
    eprintln!(
        "screen stroke: worst relative difference {worst:.2e}; scan: worst excess {worst_scan:.2e}"
    );
    assert!(worst < 3e-4, "{worst}");
    assert!(worst_scan < 0.5 * SCAN_DECIDES_ABOVE, "{worst_scan}");
}

#[test]
fn bad_limits_name_the_field() {
    let problem = |limits: &str, objective: &str, cable: &str| {
        let text = format!(
            "{cable}[device]\nkind = \"tmd\"\n[design]\nposition = 0.5\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n\
             [objective]\nkind = \"max-min-damping\"\nmodes = {objective}\n[requirement]\ndamping_ratio = 0.01\n{limits}"
        );
        let err = parse(&text, "<test>").unwrap_err();
        err.problems
            .iter()
            .map(|p| format!("{}: {}", p.path, p.message))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let physical = CABLE.split("[device]").next().unwrap();
    for bad in ["-0.3", "0", "nan", "inf", "1e300"] {
        let e = problem(&format!("max_stroke_m = {bad}\n"), "[0, 1]", physical);
        assert!(e.contains("requirement.max_stroke_m"), "{bad}: {e}");
    }
    let e = problem("max_force_n = -5\n", "[0, 1]", physical);
    assert!(e.contains("requirement.max_force_n"), "{e}");
    let e = problem("max_stroke_m = 0.3\n", "[0]", physical);
    assert!(
        e.contains("requirement.max_stroke_m") && e.contains("cable modes"),
        "{e}"
    );
    let nondim = "[cable]\nlambda2 = 0.5\n";
    let e = problem("max_stroke_m = 0.3\n", "[0, 1]", nondim);
    assert!(e.contains("spec.design_amplitude_m"), "{e}");
    let e = problem(
        "max_force_n = 100\n[spec]\ndesign_amplitude_m = 0.2\n",
        "[0, 1]",
        nondim,
    );
    assert!(e.contains("requirement.max_force_n"), "{e}");
    // A nondimensional cable with a design amplitude takes a stroke limit.
    let text = format!(
        "{nondim}[device]\nkind = \"tmd\"\n[design]\nposition = 0.5\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n\
         [objective]\nkind = \"max-min-damping\"\nmodes = [0, 1]\n[requirement]\ndamping_ratio = 0.01\nmax_stroke_m = 0.3\n[spec]\ndesign_amplitude_m = 0.2\n"
    );
    let case = parse(&text, "<test>").unwrap();
    assert_eq!(case.file.limits.unwrap().amplitude_m, 0.2);
}

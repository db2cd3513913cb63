//! The MR element beyond one amplitude (docs/model.md §11): the `[mr]` section, the amplitude
//! study of a specification against the linear design it was sized on, and against a friction
//! TMD's lock-up limit derived by hand.

use crate::cli::{cabledamp, case_path};
use cabledamp::amplitude::FixedPointStatus;
use cabledamp::amplitude::periodic::Method;
use cabledamp::case::parse;
use cabledamp::export::build_spec;
use cabledamp::refine::{Design, DeviceDesign};

const CABLE: &str = "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ndiameter_m = 0.225\n[environment]\nair_density = 1.29\n[device]\nkind = \"tmd\"\n[design]\nposition = 0.3\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n[requirement]\nscruton = 10\n";

fn design() -> Design {
    Design {
        position: 0.3,
        device: DeviceDesign::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 0.95,
            damping_ratio: vec![0.08],
        },
    }
}

#[test]
fn the_sized_element_gives_the_linear_design_at_its_sizing_point() {
    // The default element is the Bingham element the specification sizes on mode 1 at the
    // design amplitude by its first harmonic: there, at 1 A, the first harmonic's fixed point
    // must be the linear design itself; the nonlinear mode (the study's ζ) is near it, since a
    // TMD's relative stroke is close to sinusoidal (measured: 2.801 % against 2.786 %).
    let case = parse(CABLE, "<test>").unwrap();
    let spec = build_spec(&case, &design(), "test", None).unwrap();
    let a = &spec.amplitude;
    let linear = spec
        .modes
        .iter()
        .find(|m| m.number == 1 && m.scenario == 0)
        .and_then(|m| m.zeta)
        .unwrap();
    let curve = a
        .curves
        .iter()
        .find(|c| c.mode == 1 && c.current_a == 1.0)
        .unwrap();
    let at = curve
        .points
        .iter()
        .find(|p| p.amplitude_m == a.design_amplitude_m)
        .unwrap();
    assert_eq!(at.status, FixedPointStatus::Converged);
    assert_eq!(at.method, Method::HarmonicBalance);
    assert!(
        (at.first_harmonic_zeta.unwrap() - linear).abs() < 1e-9,
        "{at:?} vs {linear}"
    );
    assert!(
        (at.zeta.unwrap() / linear - 1.0).abs() < 0.02,
        "{at:?} vs {linear}"
    );
    let stroke = spec.mr.per_scenario[0].stroke_m;
    assert!(
        (at.stroke_m / stroke - 1.0).abs() < 0.05,
        "{} vs {stroke}",
        at.stroke_m
    );
    assert_eq!(a.failures, 0);
    // The mr section carries the same orbit; sliding, the element's largest force is its
    // yield force plus at most its dashpot's C0 at the largest stroke velocity (ω times the
    // largest stroke, within the higher harmonics' few per cent).
    let mr = &spec.mr.per_scenario[0];
    let d = mr
        .at_design
        .as_ref()
        .expect("the sized element at the design amplitude");
    assert_eq!((d.zeta, d.method), (at.zeta, Method::HarmonicBalance));
    let (fy, c0) = (mr.yield_force_n.unwrap(), spec.mr.passive_n_s_per_m);
    let dashpot = c0 * 2.0 * std::f64::consts::PI * mr.freq_hz * d.stroke_m;
    let peak = d.peak_force_n.expect("the orbit's force");
    assert!(
        peak > 0.99 * fy && peak < fy + 1.1 * dashpot,
        "{peak} against F_y {fy} and C0·ω·X {dashpot}"
    );
}

#[test]
fn a_friction_tmd_locks_where_the_spring_force_balance_says() {
    // Pure friction on a TMD: with the mass locked to the cable (no relative motion, the
    // spring idle) the element carries the mass's inertia, M·ω²·|v_c|, |v_c| = A·(the locked
    // mode's participation), ω its frequency: it stays locked while F_y > M·ω²·|v_c|. (The
    // first harmonic's fixed point at C → ∞ puts the edge at F_y = (π/4)·M·ω²·|v_c|, 4/π too
    // high in amplitude: its square-wave force carries 4/π of F_y in its first harmonic.)
    let fy = 800.0;
    let case = parse(
        &format!("{CABLE}[mr]\nmodel = \"bingham\"\nyield_force_n = {fy}\n"),
        "<test>",
    )
    .unwrap();
    let spec = build_spec(&case, &design(), "test", None).unwrap();
    let summary = &spec.amplitude.per_current[0];
    let lock = summary.may_lock_below_m.expect("a locked state exists");
    assert!(summary.lock_up_m.expect("it locks") <= lock);
    // The locked system: the mass rigidly on the cable (η → ∞), its mode 1.
    let locked = Design {
        position: 0.3,
        device: DeviceDesign::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 0.95,
            damping_ratio: vec![1e4],
        },
    };
    let scen = cabledamp::refine::scenarios(&case);
    let sys = locked.system(&scen[0], 0);
    let s = cabledamp::roots::solve_modes(&sys, 2)
        .cable(1)
        .unwrap()
        .s
        .unwrap();
    let participation = cabledamp::model::forced::device_participation(&sys, s);
    let cable = case.file.cable.physical().unwrap();
    let omega = s.im * cable.omega0_rad_s();
    let mass = 0.02 * cable.mass_per_m * cable.length_m;
    let want = fy / (mass * omega * omega * participation);
    assert!(
        (lock / want - 1.0).abs() < 0.01,
        "locks below {lock} m, the force balance says {want} m"
    );
}

#[test]
fn mr_sections_are_checked_field_by_field() {
    let bad = [
        ("model = \"magic\"", "mr.model"),
        (
            "model = \"bingham\"\nyield_force_n = -5",
            "mr.yield_force_n",
        ),
        (
            "model = \"bingham\"\nyield_force_n = nan",
            "mr.yield_force_n",
        ),
        (
            "model = \"bingham\"\nyield_force_n = 10\nforce_scale = 2",
            "mr.force_scale",
        ),
        ("model = \"bingham\"", "mr.yield_force_n"),
        (
            "model = \"bingham\"\ntable_current_a = [0, 1]\ntable_yield_force_n = [1]\ntable_c0_n_s_per_m = [1, 2]",
            "mr.table_yield_force_n",
        ),
        (
            "model = \"bingham\"\ntable_current_a = [1, 0]\ntable_yield_force_n = [1, 2]\ntable_c0_n_s_per_m = [1, 2]",
            "mr.table_current_a",
        ),
        ("model = \"bouc-wen\"\nforce_scale = 0", "mr.force_scale"),
        ("model = \"bouc-wen\"\nparameters = \"x\"", "mr.parameters"),
        (
            "model = \"viscous\"\ncurrent_a = [1, 200]",
            "mr.current_a[1]",
        ),
        (
            "model = \"viscous\"\ncoef_n_s_per_m = 1e30",
            "mr.coef_n_s_per_m",
        ),
        ("model = \"viscous\"\nwhatever = 1", "mr.whatever"),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (section, field) in bad {
        let path = dir.path().join("c.toml");
        std::fs::write(&path, format!("{CABLE}[mr]\n{section}\n")).unwrap();
        let out_dir = dir.path().join("out");
        let out = cabledamp(&[
            "run",
            path.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
            "--quiet",
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{section}: {err}");
        assert!(err.contains(field), "{section}: {err}");
        assert!(!out_dir.exists(), "{section}: no partial output");
    }
}

#[test]
fn run_writes_the_amplitude_section_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = cabledamp(&[
        "run",
        &case_path("example-mid-span"),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let svg = std::fs::read_to_string(out.join("amplitude-damping.svg")).unwrap();
    roxmltree::Document::parse(&svg).expect("the plot is SVG");
    let md = std::fs::read_to_string(out.join("spec.md")).unwrap();
    assert!(md.contains("## Damping against cable amplitude"), "{md}");
    let spec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("spec.json")).unwrap()).unwrap();
    let a = &spec["amplitude"];
    assert_eq!(a["per_current"].as_array().unwrap().len(), 3);
    assert!(a["curves"][0]["points"].as_array().unwrap().len() > 40);
}

#[test]
fn a_bouc_wen_element_gets_its_amplitude_study() {
    // Spencer's damper at force scale 1 on the 93 m cable's TMD: the study is computed on the
    // tabulated first harmonic with no failure, and the element's nonlinearity shows: ζ
    // rises with amplitude as it slides, and a higher command keeps it stuck to larger
    // amplitudes (docs/model.md §11).
    let case = parse(
        &format!("{CABLE}[mr]\nmodel = \"bouc-wen\"\nforce_scale = 1\ncurrent_a = [0, 1]\n"),
        "<test>",
    )
    .unwrap();
    let t0 = std::time::Instant::now();
    let spec = build_spec(&case, &design(), "test", None).unwrap();
    eprintln!("Bouc–Wen spec in {:.2} s", t0.elapsed().as_secs_f64());
    let a = &spec.amplitude;
    assert_eq!(a.model, "bouc-wen");
    assert_eq!(a.failures, 0);
    let zeta = |current: f64, amplitude: f64| {
        let c = a.curves.iter().find(|c| c.current_a == current).unwrap();
        let p = c
            .points
            .iter()
            .min_by(|x, y| {
                (x.amplitude_m / amplitude)
                    .ln()
                    .abs()
                    .total_cmp(&(y.amplitude_m / amplitude).ln().abs())
            })
            .unwrap();
        p.zeta.unwrap()
    };
    assert!(zeta(0.0, 0.3) > 3.0 * zeta(0.0, 0.003), "slides at 0 V");
    assert!(
        zeta(1.0, 0.05) < 0.5 * zeta(0.0, 0.05),
        "sticks longer at 1 V"
    );
}

#[test]
fn the_amplitude_study_stays_on_its_mode() {
    // min-mass-robust's TMD-MR (the design `run` finds): along every curve of the study, a
    // point solved by harmonic balance has a stroke per cable amplitude at most three times
    // that of the harmonic-balance point above it. An orbit of the TMD's other mode (the mass
    // swinging while the cable barely moves) breaks this: the continuation once reported one
    // at 1.14× the lock-up of mode 2 at 0.5 A, ζ 0.053 with a stroke 12 times the amplitude
    // where the curve's own orbits have 1.1 and ζ 0.008–0.0095.
    let case = cabledamp::case::load(std::path::Path::new(&case_path("min-mass-robust"))).unwrap();
    let design = Design {
        position: 0.413_475,
        device: DeviceDesign::Tmd {
            mass_ratio: 0.020_291,
            freq_ratio: 1.552_942,
            damping_ratio: vec![0.421_492],
        },
    };
    let study = cabledamp::export::spec::amplitude_study(&case, &design, true).unwrap();
    let mut solved = 0;
    for c in &study.curves {
        let orbits: Vec<_> = c
            .points
            .iter()
            .filter(|p| p.method == Method::HarmonicBalance)
            .map(|p| (p.amplitude_m, p.stroke_m / p.amplitude_m, p.zeta))
            .collect();
        solved += orbits.len();
        for w in orbits.windows(2) {
            assert!(
                w[0].1 <= 3.0 * w[1].1,
                "mode {} at {} A: stroke/amplitude {:.3} at {:.4} m (ζ {:?}) against {:.3} above",
                c.mode,
                c.current_a,
                w[0].1,
                w[0].0,
                w[0].2,
                w[1].1
            );
        }
    }
    assert!(solved > 400, "{solved} points by harmonic balance");
}

//! Accuracy of ζ(A) from the nonlinear model against the time domain (issue 32), on
//! configurations that are not the tests' own: grounded friction dampers at 0.02–0.05 L,
//! friction TMDs and Bouc–Wen elements on sagging cables. Each is released from the linear
//! design's mode 1, and again from the element's damped nonlinear mode, and decays in
//! `simulate` (Dormand–Prince, energy-defined ζ per cycle);
//! `simulate::predicted` gives the nonlinear mode and the first harmonic at the same
//! amplitudes. Printed per configuration: the worst deviation per cycle above 1.2× the exact
//! lock-up (after the release's first three cycles), the worst over ten cycles running, the
//! cycles the prediction takes over the decay's envelope against the decay's, the same for
//! the first harmonic, and where the decay stops against the exact lock-up. Run with
//! `cargo bench --bench amplitude_accuracy`; `ONLY=text` runs the configurations whose name
//! holds it, `DETAIL=1` prints every cycle.

use cabledamp::case::parse;
use cabledamp::model::mr::{CurrentLaw, MrModel, SPENCER_1997};
use cabledamp::refine::{Design, DeviceDesign};
use cabledamp::simulate::{Control, Excitation, Law, Release, Setup, predicted, prepare, run};
use std::time::Instant;

/// The 93 m example cable with the axial stiffness that gives λ² ≈ `lambda2`.
fn cable_93(lambda2: f64) -> String {
    format!(
        "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = {}\ndiameter_m = 0.225\n",
        3.2e9 * lambda2 / 0.274
    )
}

/// The 450 m cable of cases/long-sagging-cable.toml (λ² ≈ 1).
const CABLE_450: &str = "[cable]\nlength_m = 450.0\nmass_per_m = 90.0\ntension_n = 8.0e6\naxial_stiffness_n = 4.0e9\ninclination_deg = 25.0\ndiameter_m = 0.2\n";

const VISCOUS: &str = "[device]\nkind = \"viscous\"\n[design]\nposition = 0.03\nviscous_coef = [0.1, 30]\n[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n";
const TMD: &str = "[device]\nkind = \"tmd\"\n[design]\nposition = 0.3\nmass_ratio = 0.02\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n";

#[derive(Clone)]
struct Config {
    name: &'static str,
    case: String,
    design: Design,
    element: MrModel,
    current_a: f64,
    release_m: f64,
    duration_s: f64,
}

fn grounded(position: f64) -> Design {
    Design {
        position,
        device: DeviceDesign::Viscous {
            viscous_coef: 0.5 / (std::f64::consts::PI * position),
        },
    }
}

fn tmd(position: f64) -> Design {
    Design {
        position,
        device: DeviceDesign::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 0.97,
            damping_ratio: vec![0.08],
        },
    }
}

fn friction(yield_n: f64) -> MrModel {
    MrModel::Bingham {
        c0: CurrentLaw::Fixed(0.0),
        yield_force: CurrentLaw::Fixed(yield_n),
    }
}

fn spencer(scale: f64) -> MrModel {
    MrModel::BoucWen {
        params: SPENCER_1997,
        force_scale: scale,
        volts_per_a: 1.0,
    }
}

fn configs() -> Vec<Config> {
    vec![
        Config {
            name: "friction 6.7 kN at 0.02 L, 93 m, λ² 1",
            case: cable_93(1.0) + VISCOUS,
            design: grounded(0.02),
            element: friction(6.7e3),
            current_a: 1.0,
            release_m: 0.3,
            duration_s: 60.0,
        },
        Config {
            name: "friction 6.7 kN at 0.05 L, 93 m, λ² 5",
            case: cable_93(5.0) + VISCOUS,
            design: grounded(0.05),
            element: friction(6.7e3),
            current_a: 1.0,
            release_m: 0.3,
            duration_s: 40.0,
        },
        Config {
            name: "friction 6.7 kN at 0.035 L, 450 m, λ² ≈ 1",
            case: CABLE_450.to_string() + VISCOUS,
            design: grounded(0.035),
            element: friction(6.7e3),
            current_a: 1.0,
            release_m: 0.9,
            duration_s: 180.0,
        },
        Config {
            name: "friction TMD 500 N at 0.25 L, 93 m, λ² 1",
            case: cable_93(1.0) + TMD,
            design: tmd(0.25),
            element: friction(500.0),
            current_a: 1.0,
            release_m: 0.4,
            duration_s: 60.0,
        },
        Config {
            name: "Bouc–Wen ×30 at 0.04 L, 93 m, λ² 1",
            case: cable_93(1.0) + VISCOUS,
            design: grounded(0.04),
            element: spencer(30.0),
            current_a: 1.0,
            release_m: 0.4,
            duration_s: 40.0,
        },
        Config {
            name: "Bouc–Wen ×1 (0 V) TMD at 0.25 L, 93 m, λ² 1",
            case: cable_93(1.0) + TMD,
            design: tmd(0.25),
            element: spencer(1.0),
            current_a: 0.0,
            release_m: 0.4,
            duration_s: 60.0,
        },
    ]
}

fn main() {
    println!(
        "| configuration | cycles | nonlinear mode, per cycle | over ten | envelope's cycles | first harmonic, per cycle | envelope's cycles | decay stops / lock-up | orbit from above ends: per cycle above it | s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (c, from) in configs().into_iter().flat_map(|c| {
        [
            (c.clone(), Release::LinearMode),
            (c, Release::NonlinearMode),
        ]
    }) {
        if std::env::var("ONLY").is_ok_and(|o| !c.name.contains(&o)) {
            continue;
        }
        let t0 = Instant::now();
        let case = parse(&c.case, "<bench>").unwrap();
        let setup = Setup {
            sines: 30,
            cable_damping_ratio: 0.0,
            element: Some(c.element.clone()),
            pre_yield_m: 2.25e-4,
            top_current_a: 1.0,
            excitation: Excitation::FreeDecay {
                mode: 1,
                amplitude_m: c.release_m,
                from,
            },
            duration_s: c.duration_s,
            sample_hz: 400.0,
            sensors: vec![c.design.position, 0.5],
            lqr_weight: 1e-4,
            histories: false,
            beside: Default::default(),
        };
        let prep = prepare(&case, &c.design, &setup).unwrap();
        let law = Law {
            name: "passive".into(),
            control: Control::Passive {
                current_a: c.current_a,
            },
            lqg: None,
        };
        let r = match run(&prep, &setup, &law) {
            Ok(r) => r,
            Err(e) => {
                println!("| {} | {e} |", c.name);
                continue;
            }
        };
        let decay = r.decay.unwrap();
        let amps: Vec<f64> = decay.iter().map(|p| p.amplitude_m).collect();
        let want = predicted(
            (&case, &c.design, None),
            &prep,
            &c.element,
            c.current_a,
            1,
            (&amps, Some((c.release_m, r.energy_input_j))),
        );
        let lock = want.lock_up_m.unwrap_or(0.0);
        // Where the decay stops: the first cycle after the release's three whose ζ is under a
        // twentieth of the largest after them.
        let peak = decay.iter().skip(3).fold(0.0f64, |m, p| m.max(p.zeta));
        let stops = decay
            .iter()
            .skip(3)
            .find(|p| p.zeta < 0.05 * peak)
            .map(|p| p.amplitude_m);
        if std::env::var("DETAIL").is_ok() {
            for (i, p) in decay.iter().enumerate() {
                eprintln!(
                    "{i} A {:.4} decay {:.5} nl {:?} fh {:?}",
                    p.amplitude_m, p.zeta, want.zeta[i], want.first_harmonic[i]
                );
            }
        }
        // Above where the orbit followed from above ends (the study's ζ below it is the nearly
        // stuck element's orbit's, which a decay from above does not follow).
        let end = want.branch_end_m.unwrap_or(0.0);
        let on_branch: Vec<f64> = decay
            .iter()
            .zip(&want.zeta)
            .skip(3)
            .filter(|(p, _)| p.amplitude_m >= 1.2 * lock && p.amplitude_m > end)
            .take_while(|(p, _)| stops.is_none_or(|s| p.amplitude_m > s))
            .filter_map(|(p, w)| w.map(|w| w / p.zeta - 1.0))
            .collect();
        let mut nonlinear = Vec::new();
        let mut first = Vec::new();
        for (i, p) in decay.iter().enumerate().skip(3) {
            if p.amplitude_m < 1.2 * lock || stops.is_some_and(|s| p.amplitude_m <= s) {
                break;
            }
            if let (Some(n), Some(f)) = (want.zeta[i], want.first_harmonic[i]) {
                nonlinear.push(n / p.zeta - 1.0);
                first.push(f / p.zeta - 1.0);
            }
        }
        let span = |v: &[f64]| {
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            format!("{:+.1} … {:+.1} %", 100.0 * lo, 100.0 * hi)
        };
        let windows: Vec<f64> = nonlinear
            .windows(10)
            .map(|w| w.iter().sum::<f64>() / 10.0)
            .collect();
        // Over the whole envelope: the cycles the prediction takes for the decay's energy
        // loss (each cycle's loss at the predicted rate takes ζ_decay/ζ_predicted cycles)
        // over the cycles the decay took.
        let cycles = |v: &[f64]| {
            if v.iter().any(|d| *d <= -0.99) {
                return "∞ (it locks where the decay slides)".to_string();
            }
            let taken: f64 = v.iter().map(|d| 1.0 / (1.0 + d)).sum();
            format!("{:+.1} %", 100.0 * (taken / v.len() as f64 - 1.0))
        };
        let stop = match (stops, want.lock_up_m) {
            (Some(s), Some(l)) => format!("{:.3} / {:.3} m = {:.2}", s, l, s / l),
            (None, Some(l)) => format!("slides to the end / {l:.3} m"),
            (_, None) => "no lock-up".into(),
        };
        let branch = match want.branch_end_m {
            Some(b) if on_branch.is_empty() => format!("{b:.3} m: no cycle above"),
            Some(b) => format!("{b:.3} m: {} ({})", span(&on_branch), on_branch.len()),
            None => "–".into(),
        };
        let released = match from {
            Release::LinearMode => "linear",
            Release::NonlinearMode => "nonlinear",
        };
        println!(
            "| {}, from the {released} mode | {} | {} | {} | {} | {} | {} | {} | {} | {:.1} |",
            c.name,
            nonlinear.len(),
            span(&nonlinear),
            span(&windows),
            cycles(&nonlinear),
            span(&first),
            cycles(&first),
            stop,
            branch,
            t0.elapsed().as_secs_f64()
        );
    }
}

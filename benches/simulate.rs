//! Speed of the time-domain model (issue 11): 10 s of the 20-shape Galerkin model of the 93 m
//! example cable with its mid-span TMD-MR, released from mode 1 at 0.225 m, with a Bingham
//! element and with a Bouc–Wen one, on one thread; the ratio Bouc–Wen / Bingham on the same
//! run. Run with `cargo bench --bench simulate`.

use cabledamp::case::parse;
use cabledamp::model::mr::{CurrentLaw, MrModel, SPENCER_1997};
use cabledamp::refine::{Design, DeviceDesign};
use cabledamp::simulate::{Control, Excitation, Law, Release, Setup, prepare, run};
use std::time::Instant;

const CASE: &str = "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 5.017e6\naxial_stiffness_n = 3.2e9\ndiameter_m = 0.225\n[device]\nkind = \"tmd\"\n[design]\nposition = 0.5\nmass_ratio = 0.02\nfreq_ratio = 0.97\ndamping_ratio = [0.01, 0.5]\n[objective]\nkind = \"max-min-damping\"\nmodes = [0, 1]\n";

fn seconds(element: MrModel) -> (f64, [usize; 2]) {
    let case = parse(CASE, "<bench>").unwrap();
    let design = Design {
        position: 0.5,
        device: DeviceDesign::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 0.97,
            damping_ratio: vec![0.1],
        },
    };
    let setup = Setup {
        sines: 20,
        cable_damping_ratio: 0.001,
        element: Some(element),
        pre_yield_m: 0.225e-3,
        top_current_a: 1.0,
        excitation: Excitation::FreeDecay {
            mode: 1,
            amplitude_m: 0.225,
            from: Release::LinearMode,
        },
        duration_s: 10.0,
        sample_hz: 100.0,
        sensors: vec![0.5],
        lqr_weight: 1.0,
        histories: false,
        beside: Default::default(),
    };
    let prep = prepare(&case, &design, &setup).unwrap();
    let law = Law {
        name: "passive".into(),
        control: Control::Passive { current_a: 1.0 },
        lqg: None,
    };
    let _ = run(&prep, &setup, &law).unwrap();
    (0..3)
        .map(|_| {
            let t = Instant::now();
            let r = run(&prep, &setup, &law).unwrap();
            (t.elapsed().as_secs_f64(), r.steps)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap()
}

fn main() {
    let bingham = seconds(MrModel::Bingham {
        c0: CurrentLaw::Fixed(100.0),
        yield_force: CurrentLaw::Fixed(1500.0),
    });
    let bouc_wen = seconds(MrModel::BoucWen {
        params: SPENCER_1997,
        force_scale: 10.0,
        volts_per_a: 1.0,
    });
    println!("simulate 10 s, 20 shapes, TMD-MR on the 93 m cable (one thread, best of 3):");
    println!("  bingham  {:.3} s  steps {:?}", bingham.0, bingham.1);
    println!("  bouc-wen {:.3} s  steps {:?}", bouc_wen.0, bouc_wen.1);
    println!("  bouc-wen / bingham = {:.2}", bouc_wen.0 / bingham.0);
}

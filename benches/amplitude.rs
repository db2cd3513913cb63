//! Cost of the specification's amplitude study (issue 32): the min-mass-robust design's study
//! (its TMD-MR with the sized Bingham element at three currents, target modes 1–3 and its own,
//! three tension scenarios, 41 amplitudes) with the damped nonlinear mode by harmonic balance
//! against the first harmonic alone on the same run, and the same for the design with a
//! Bouc–Wen element (Spencer's).
//! Run with `cargo bench --bench amplitude`; `ONLY=bingham` or `ONLY=bouc` runs one.

use cabledamp::case::load;
use cabledamp::export::spec::amplitude_study;
use cabledamp::refine::{Design, DeviceDesign};
use std::path::Path;
use std::time::Instant;

fn design() -> Design {
    // The design `cabledamp run cases/min-mass-robust.toml` finds.
    Design {
        position: 0.413_475,
        device: DeviceDesign::Tmd {
            mass_ratio: 0.020_291,
            freq_ratio: 1.552_942,
            damping_ratio: vec![0.421_492],
        },
    }
}

/// The best of seven runs of each of `first` and `second`, alternated (the machine's load
/// falls on both alike), after one run of each to warm up.
fn best_of_seven(first: impl Fn() -> usize, second: impl Fn() -> usize) -> (f64, f64, usize) {
    let (_, points) = (first(), second());
    let time = |f: &dyn Fn() -> usize| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64()
    };
    (0..7).fold((f64::INFINITY, f64::INFINITY, points), |(a, b, n), _| {
        (a.min(time(&first)), b.min(time(&second)), n)
    })
}

/// The study of `design` on `case` by the first harmonic alone and by the nonlinear mode, on
/// the same run.
fn compare(label: &str, case: &cabledamp::case::Case, design: &Design) {
    let run = |nonlinear: bool| {
        let a = amplitude_study(case, design, nonlinear).unwrap();
        a.curves.iter().map(|c| c.points.len()).sum()
    };
    let (first, nonlinear, points) = best_of_seven(|| run(false), || run(true));
    println!("amplitude study, min-mass-robust, {label}, {points} points (best of seven):");
    println!("  first harmonic only      {first:8.3} s");
    println!(
        "  damped nonlinear mode    {nonlinear:8.3} s   ({:.2} × the first harmonic)",
        nonlinear / first
    );
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let file = dir.join("min-mass-robust.toml");
    let design = design();
    let only = |label: &str| match std::env::var("ONLY") {
        Ok(o) => label.to_lowercase().contains(&o.to_lowercase()),
        Err(_) => true,
    };
    if only("Bingham") {
        compare("Bingham", &load(&file).unwrap(), &design);
    }
    if !only("Bouc–Wen") {
        return;
    }
    let text = std::fs::read_to_string(&file).unwrap()
        + "\n[mr]\nmodel = \"bouc-wen\"\ncurrent_a = [0.0, 0.5, 1.0]\n";
    let bouc_wen = cabledamp::case::parse(&text, "<bench>").unwrap();
    compare("Bouc–Wen", &bouc_wen, &design);
}

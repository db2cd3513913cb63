//! Test loops synthesised from a known element: how the checks of [`super`] and the shipped
//! example (`cases/measured/lab-mr-damper.csv`) are made. The force is the element's own
//! [`crate::model::mr::MrElement::force_history`] (explicit RK4 at the stiff step, an
//! integrator independent of the fit's ROS2), from rest, under a sine or triangle stroke.

use crate::identify::loops::TestRecord;
use crate::model::mr::{BoucWenParams, Coefficients, MrModel, SPENCER_1997};
use std::f64::consts::PI;

/// The stroke's waveform.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wave {
    /// X·sin(2πft).
    Sine,
    /// X·(2/π)·asin(sin 2πft): constant speed 4Xf between reversals.
    Triangle,
}

/// One test: the coil at `current_a`, stroke of amplitude `amplitude_m` at `frequency_hz` for
/// `cycles` (and a quarter), from rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopTest {
    /// The waveform.
    pub wave: Wave,
    /// A.
    pub current_a: f64,
    /// Hz.
    pub frequency_hz: f64,
    /// m.
    pub amplitude_m: f64,
    /// Whole cycles.
    pub cycles: usize,
    /// Samples per second.
    pub sample_hz: f64,
}

/// The CSV rows (without header) of `tests` on `element`, the force with Gaussian noise of
/// `noise` times each record's RMS force (seeded), the velocity column with them when
/// `with_velocity`. Columns: time_s, displacement_m, force_n[, velocity_m_s], current_a.
pub fn csv(
    element: &MrModel,
    tests: &[LoopTest],
    noise: f64,
    seed: u64,
    with_velocity: bool,
) -> String {
    let mut s = String::from("time_s,displacement_m,force_n");
    if with_velocity {
        s.push_str(",velocity_m_s");
    }
    s.push_str(",current_a\n");
    for (k, t) in tests.iter().enumerate() {
        let (time, x, v, f) = record(element, t, noise, seed.wrapping_add(k as u64));
        for i in 0..time.len() {
            s.push_str(&format!("{:.6},{:.9e},{:.6e}", time[i], x[i], f[i]));
            if with_velocity {
                s.push_str(&format!(",{:.9e}", v[i]));
            }
            s.push_str(&format!(",{}\n", t.current_a));
        }
    }
    s
}

/// Times, stroke, velocity and (noisy) force of one test.
pub fn record(
    element: &MrModel,
    t: &LoopTest,
    noise: f64,
    seed: u64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    // A quarter period past the last cycle, so that its end is a crossing inside the record.
    let n = ((t.cycles as f64 + 0.25) / t.frequency_hz * t.sample_hz).round() as usize + 1;
    let w = 2.0 * PI * t.frequency_hz;
    let time: Vec<f64> = (0..n).map(|i| i as f64 / t.sample_hz).collect();
    let x: Vec<f64> = time
        .iter()
        .map(|&s| t.amplitude_m * (w * s).sin())
        .collect();
    let v: Vec<f64> = time
        .iter()
        .map(|&s| t.amplitude_m * w * (w * s).cos())
        .collect();
    // The force history at 20 points per sample (its stroke piecewise linear between them).
    const FINE: usize = 20;
    let fine_t: Vec<f64> = (0..(n - 1) * FINE + 1)
        .map(|i| i as f64 / (t.sample_hz * FINE as f64))
        .collect();
    let fine_x: Vec<f64> = fine_t
        .iter()
        .map(|&s| t.amplitude_m * (w * s).sin())
        .collect();
    let fine_f = element.at(t.current_a).force_history(&fine_t, &fine_x);
    let mut f: Vec<f64> = (0..n).map(|i| fine_f[i * FINE]).collect();
    if noise > 0.0 {
        let rms = (f.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        for (fi, g) in f.iter_mut().zip(crate::simulate::gaussian(seed, n)) {
            *fi += noise * rms * g;
        }
    }
    (time, x, v, f)
}

/// The records of `tests`, read back through the reader the command uses.
pub fn records(
    element: &MrModel,
    tests: &[LoopTest],
    noise: f64,
    seed: u64,
    with_velocity: bool,
) -> Vec<TestRecord> {
    crate::identify::loops::read_test_records(
        &csv(element, tests, noise, seed, with_velocity),
        "synthetic",
        None,
        None,
    )
    .expect("a synthesised file reads")
}

/// Spencer's forces scaled by this for the laboratory damper ([`lab_damper`]).
const LAB_FORCE_SCALE: f64 = 0.046316;
/// And his command per ampere of coil current, V/A.
const LAB_VOLTS_PER_A: f64 = 7.254309;

/// The dissertation's laboratory MR damper as a model (chapter 2 reports its loops, not a
/// model): Spencer et al.'s shape with its forces scaled by 0.0463 and 7.254 V of his
/// command per ampere, so that the steady peak force at 1 Hz and 10 mm is 10.0 N at 0 A and
/// 80.0 N at 0.5 A, its reported values (Spencer's own damper spans 5.4 to one there; the
/// law is his affine one carried to 3.6 V). In the current, as an explicit set.
pub fn lab_damper() -> MrModel {
    let (s, v) = (LAB_FORCE_SCALE, LAB_VOLTS_PER_A);
    let Coefficients::Affine { alpha, c0, c1 } = SPENCER_1997.coefficients else {
        unreachable!("Spencer's law is affine")
    };
    let per_a = |(a, b): (f64, f64)| (s * a, s * b * v);
    MrModel::BoucWen {
        params: BoucWenParams {
            coefficients: Coefficients::Affine {
                alpha: per_a(alpha),
                c0: per_a(c0),
                c1: per_a(c1),
            },
            k0: s * SPENCER_1997.k0,
            k1: s * SPENCER_1997.k1,
            max_command_v: 0.5,
            command_unit: "A",
            ..SPENCER_1997
        },
        force_scale: 1.0,
        volts_per_a: 1.0,
    }
}

/// Samples per second of the laboratory's records.
pub const LAB_SAMPLE_HZ: f64 = 400.0;

/// The shipped fit set (`cases/measured/lab-mr-damper.csv`): five currents 0–0.5 A, each at
/// 10 mm and 1 Hz and 5 Hz (peak velocities 0.063 and 0.31 m/s), ten cycles: ten records.
pub fn lab_fit_tests() -> Vec<LoopTest> {
    [0.0, 0.1, 0.2, 0.35, 0.5]
        .iter()
        .flat_map(|&current_a| {
            [(1.0, 0.01), (5.0, 0.01)].map(|(frequency_hz, amplitude_m)| LoopTest {
                wave: Wave::Sine,
                current_a,
                frequency_hz,
                amplitude_m,
                cycles: 10,
                sample_hz: LAB_SAMPLE_HZ,
            })
        })
        .collect()
}

/// The shipped held-out set (`cases/measured/lab-mr-damper-holdout.csv`): other frequencies
/// and amplitudes (0.5 Hz at 15 mm, 3 Hz at 5 mm) at 0, 0.2 and 0.5 A, 2 Hz at 8 mm at
/// 0.3 A, a current the fit has not seen, and a triangle stroke (1 Hz, 8 mm) at 0.35 A;
/// four cycles each.
pub fn lab_holdout_tests() -> Vec<LoopTest> {
    let mut out: Vec<LoopTest> = [0.0, 0.2, 0.5]
        .iter()
        .flat_map(|&current_a| {
            [(0.5, 0.015), (3.0, 0.005)].map(|(frequency_hz, amplitude_m)| LoopTest {
                wave: Wave::Sine,
                current_a,
                frequency_hz,
                amplitude_m,
                cycles: 4,
                sample_hz: LAB_SAMPLE_HZ,
            })
        })
        .collect();
    out.push(LoopTest {
        wave: Wave::Sine,
        current_a: 0.3,
        frequency_hz: 2.0,
        amplitude_m: 0.008,
        cycles: 4,
        sample_hz: LAB_SAMPLE_HZ,
    });
    // Chapter 2 ran triangle motion too.
    out.push(LoopTest {
        wave: Wave::Triangle,
        current_a: 0.35,
        frequency_hz: 1.0,
        amplitude_m: 0.008,
        cycles: 4,
        sample_hz: LAB_SAMPLE_HZ,
    });
    out
}

/// Noise on the shipped records' force: 1 % of each record's RMS force.
pub const LAB_NOISE: f64 = 0.01;

//! Speed of modal identification (issue 30): one hour of ambient data at 100 samples/s on four
//! channels (three modes of the 93 m stay under white noise, 5 % measurement noise) through
//! covariance-driven SSI over the orders 2..40, and a two-minute free decay through the
//! free-decay fit; and (issue 31) the Bouc–Wen fit of the laboratory damper's ten test
//! records of ten cycles, against the Bingham fit of the same records. Run with
//! `cargo bench --bench identify`.

use cabledamp::identify::Record;
use cabledamp::identify::decay::{DecayRequest, free_decay};
use cabledamp::identify::ssi::{SsiRequest, ssi};
use std::f64::consts::PI;
use std::time::Instant;

/// A seeded standard normal (Box–Muller on an LCG).
fn normal(seed: &mut u64) -> f64 {
    let mut u = || {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let (a, b) = (u(), u());
    (-2.0 * a.ln()).sqrt() * (2.0 * PI * b).cos()
}

/// `seconds` of three modes (1.13, 2.26, 3.39 Hz at ζ 1, 1.5, 2 %) under white noise, seen on
/// four channels at 0.1, 0.3, 0.5, 0.7 L.
fn ambient(seconds: f64, fs: f64) -> Record {
    let n = (seconds * fs) as usize;
    let dt = 1.0 / fs;
    let at = [0.1, 0.3, 0.5, 0.7];
    let mut y = vec![vec![0.0; n]; at.len()];
    let mut seed = 3;
    for (m, (f, z)) in [(1.13, 0.01), (2.26, 0.015), (3.39, 0.02)]
        .into_iter()
        .enumerate()
    {
        let w = 2.0 * PI * f;
        let wd = w * (1.0f64 - z * z).sqrt();
        let decay = (-z * w * dt).exp();
        let (c, s) = ((wd * dt).cos(), (wd * dt).sin());
        let a = [
            [decay * (c + z * w / wd * s), decay * s / wd],
            [-decay * w * w / wd * s, decay * (c - z * w / wd * s)],
        ];
        let shape: Vec<f64> = at.iter().map(|x| ((m + 1) as f64 * PI * x).sin()).collect();
        let mut x = [0.0, 0.0];
        for k in 0..n {
            let e = normal(&mut seed);
            x = [
                a[0][0] * x[0] + a[0][1] * x[1],
                a[1][0] * x[0] + a[1][1] * x[1] + e,
            ];
            for (channel, s) in y.iter_mut().zip(&shape) {
                channel[k] += s * x[0];
            }
        }
    }
    for channel in &mut y {
        let rms = (channel.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        for v in channel.iter_mut() {
            *v += 0.05 * rms * normal(&mut seed);
        }
    }
    Record {
        sample_hz: fs,
        names: at.iter().map(|x| format!("a_{x}L")).collect(),
        channels: y,
    }
}

fn main() {
    let record = ambient(3600.0, 100.0);
    let start = Instant::now();
    let found = ssi(
        &record,
        &SsiRequest {
            band_hz: Some((0.5, 5.0)),
            max_order: 40,
            modes: 3,
        },
    )
    .expect("SSI identifies");
    let ssi_s = start.elapsed().as_secs_f64();
    println!(
        "ssi: 1 h at 100 samples/s, 4 channels, orders 2..40: {ssi_s:.3} s, {} poles",
        found.poles.len()
    );
    for m in &found.modes {
        println!(
            "  mode {:.4} Hz  zeta {:.3} %  shape {:?}",
            m.frequency_hz,
            100.0 * m.zeta,
            m.shape
                .iter()
                .map(|v| (v * 1000.0).round() / 1000.0)
                .collect::<Vec<_>>()
        );
    }
    // A free decay: the same modes released, two minutes.
    let fs = 100.0;
    let x: Vec<f64> = (0..12_000)
        .map(|i| {
            let t = i as f64 / fs;
            [(1.13, 0.01, 1.0), (2.26, 0.015, 0.5)]
                .iter()
                .map(|&(f, z, a): &(f64, f64, f64)| {
                    let w = 2.0 * PI * f;
                    a * (-z * w * t).exp() * (w * (1.0 - z * z).sqrt() * t).cos()
                })
                .sum()
        })
        .collect();
    let decay = Record {
        sample_hz: fs,
        names: vec!["a".into()],
        channels: vec![x],
    };
    let start = Instant::now();
    let modes = free_decay(
        &decay,
        &DecayRequest {
            band_hz: None,
            modes: 2,
            channel: 0,
        },
    )
    .expect("the decay identifies");
    println!(
        "free decay: 2 min at 100 samples/s: {:.4} s, {} modes",
        start.elapsed().as_secs_f64(),
        modes.len()
    );
    mr_fits();
}

/// The laboratory damper's ten records, as shipped (the model's synthesis, 1 % noise, no
/// velocity column), fitted by Bouc–Wen and by Bingham.
fn mr_fits() {
    use cabledamp::identify::mr::synthetic::{LAB_NOISE, csv, lab_damper, lab_fit_tests};
    use cabledamp::identify::mr::{FitModel, FitRequest, LawForm, SLIDING_ABOVE, fit};
    let text = csv(&lab_damper(), &lab_fit_tests(), LAB_NOISE, 2006, false);
    let records = cabledamp::identify::loops::read_test_records(&text, "lab", None, None)
        .expect("the records read");
    for model in [FitModel::BoucWen, FitModel::Bingham] {
        let request = FitRequest {
            model,
            law: LawForm::Table,
            sliding_above: SLIDING_ABOVE,
        };
        let start = Instant::now();
        let f = fit(&records, &[], &request).expect("the records fit");
        let worst = f.currents.iter().map(|c| c.nrmse).fold(0.0, f64::max);
        println!(
            "mr fit {model:?}: {} records, {} samples: {:.3} s, worst nrmse {worst:.4}",
            records.len(),
            records.iter().map(|r| r.time_s.len()).sum::<usize>(),
            start.elapsed().as_secs_f64()
        );
    }
}

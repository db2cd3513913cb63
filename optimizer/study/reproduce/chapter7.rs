//! §6.5's forced response and chapter 7: an inclined sagging cable with a TMD (Table 7-1's
//! basic set: λ² = 0.012, θ = 11.27°, r1 = 0.25, μ = 0.02, ρ = ν = 1, η = 0.1), Figs. 7-1 to
//! 7-8.
//!
//! Chapter 7's frequency ratio ρ is ω_d/ω0 (ν), its mass ratio r_m is μ. The inclination
//! enters only through λ² (docs/model.md §3): with the chord tension fixed, λ² ∝ cos²θ, scaled
//! from the basic set's λ² at θ = 11.27°. Fig. 7-3(b)'s cable (T = 1 075 N) is chapter 8's
//! λ² = 39.88 cable at the basic inclination; its tension sets λ² ∝ T⁻³ from the basic set
//! (0.012·(16 057/1 075)³ = 39.99), which chapter 8 prints as 39.88.

use super::{
    CURVE_POINTS, Panel, Plot, Point, Study, fundamental, local_maxima, spaced, system_of,
    tmd_point,
};
use crate::model::forced::{Response, first_mode_response, peaks};
use crate::model::{CableModel, Closed, ClosedKind, Device, bare_modes};

const TMD: ClosedKind = ClosedKind::Tmd;
const LAMBDA2: f64 = 0.012;
const THETA: f64 = 11.27;
const R1: f64 = 0.25;
const MU: f64 = 0.02;
const ETA: f64 = 0.1;
/// The distributed cable damping c̄ = c/(mω0) of §6.5 and §8.4.
pub const CABLE_DAMPING: f64 = 0.01;
/// ω_c1 of §6.5's cable, rad/s (it prints frequencies in rad/s).
const OMEGA_C1: f64 = 64.01;

fn base(lambda2: f64, r1: f64, mu: f64, nu: f64, eta: f64) -> Point {
    tmd_point(lambda2, r1, mu, nu, eta)
}

/// One figure (or group of figures) of the chapter, added to the study.
type Figure = fn(&mut Study) -> Result<(), String>;

/// §6.5 and chapter 7: the figures in the book's order.
pub fn run(study: &mut Study) -> Result<(), String> {
    study.damper_name = "Mode 0 (damper)";
    section_6_5(study);
    let figures: [Figure; 6] = [
        lambda2_figures,
        inclination,
        position,
        mass_ratio,
        frequency_ratio,
        damper_damping,
    ];
    figures.iter().try_for_each(|figure| figure(study))
}

/// Figs. 7-1 and 7-2: λ², at the quarter point and at mid-span.
fn lambda2_figures(study: &mut Study) -> Result<(), String> {
    let n = CURVE_POINTS;
    let all = [0, 1, 2, 3, 4, 5];
    let l2s = spaced(0.0004, 68.0, n, true);
    for (file, figure, r1, place) in [
        ("fig-7-01", "Fig. 7-1", 0.25, "1/4 of the length"),
        ("fig-7-02", "Fig. 7-2", 0.5, "mid-span"),
    ] {
        let at = |l2: f64| base(l2, r1, MU, 1.0, ETA);
        let v = study.curve(
            &format!("{file}a"),
            &format!("{figure}(a)"),
            &format!("λ² on the modal damping, TMD at {place} (μ = 0.02, ν = 1, η = 0.1)"),
            "λ²",
            &l2s,
            true,
            &at,
            &all,
        )?;
        let mut p = Panel {
            file: &format!("{file}b"),
            figure: &format!("{figure}(b)"),
            caption: &format!("λ² on the modal frequency, TMD at {place}; dashed: the pure cable"),
            x_label: "λ²",
            log_x: true,
        }
        .plot(&l2s, &v, &[0, 1, 2, 3], study.damper_name, true);
        for k in 0..2 {
            p.series.push((
                format!("pure cable mode {}", k + 1),
                l2s.iter()
                    .map(|&l| bare_modes(&CableModel::from_lambda2(l), 3)[k].freq)
                    .collect(),
            ));
        }
        study.plot(p);
    }
    study.item_within(
        "Fig. 7-1(b)",
        "λ² of the first frequency crossover of the pure cable",
        "§7.2.1, p. 110",
        "40",
        4.0 * std::f64::consts::PI.powi(2),
        0.5,
        "Irvine's 4π² (docs/model.md §3), which the text rounds to 40",
    );
    Ok(())
}

/// Fig. 7-3: inclination at two tensions.
fn inclination(study: &mut Study) -> Result<(), String> {
    let n = CURVE_POINTS;
    let all = [0, 1, 2, 3, 4, 5];
    let thetas = spaced(0.0, 60.0, n, false);
    let cos2 = |t: f64| (t.to_radians().cos() / THETA.to_radians().cos()).powi(2);
    for (sub, l2, tension) in [("a", LAMBDA2, "16 057"), ("b", 39.88, "1 075")] {
        let at = move |t: f64| base(l2 * cos2(t), R1, MU, 1.0, ETA);
        study.curve(
            &format!("fig-7-03{sub}"),
            &format!("Fig. 7-3({sub})"),
            &format!("Inclination at T = {tension} N (λ² = {l2} at 11.27°, ∝ cos²θ), r1 = 0.25"),
            "θ (°)",
            &thetas,
            false,
            &at,
            &all,
        )?;
    }
    Ok(())
}

/// Fig. 7-4: position.
fn position(study: &mut Study) -> Result<(), String> {
    let n = CURVE_POINTS;
    let all = [0, 1, 2, 3, 4, 5];
    let r1s = spaced(0.01, 0.5, n, false);
    let at = |r1: f64| base(LAMBDA2, r1, MU, 1.0, ETA);
    let v = study.curve(
        "fig-7-04a",
        "Fig. 7-4(a)",
        "Damper position, all modes (λ² = 0.012, μ = 0.02, ν = 1, η = 0.1)",
        "r1",
        &r1s,
        false,
        &at,
        &all,
    )?;
    study.plot(
        Panel {
            file: "fig-7-04b",
            figure: "Fig. 7-4(b)",
            caption: "Damper position, the higher modes only",
            x_label: "r1",
            log_x: false,
        }
        .plot(&r1s, &v, &[2, 3, 4, 5], study.damper_name, false),
    );
    let z0 = study.verified(TMD, &at(0.02), 0);
    study.item_within(
        "Fig. 7-4(a)",
        "damper-mode ζ0 near the end (r1 = 0.02), \"close to the damper damping ratio 0.1\"",
        "§7.2.3, p. 113",
        "0.1",
        z0,
        0.01,
        "a rough value: tolerance 0.01",
    );
    Ok(())
}

/// Fig. 7-5: mass ratio.
fn mass_ratio(study: &mut Study) -> Result<(), String> {
    let n = CURVE_POINTS;
    let all = [0, 1, 2, 3, 4, 5];
    let mus = spaced(0.008, 0.2, n, false);
    let at = |mu: f64| base(LAMBDA2, R1, mu, 1.0, ETA);
    let v = study.curve(
        "fig-7-05a",
        "Fig. 7-5(a)",
        "Mass ratio on the modal damping (λ² = 0.012, r1 = 0.25, ν = 1, η = 0.1)",
        "r_m",
        &mus,
        false,
        &at,
        &all,
    )?;
    study.plot(
        Panel {
            file: "fig-7-05b",
            figure: "Fig. 7-5(b)",
            caption: "Mass ratio on the damped frequency",
            x_label: "r_m",
            log_x: false,
        }
        .plot(&mus, &v, &[0, 1, 2, 3], study.damper_name, true),
    );
    let z = study.verified(TMD, &at(0.008), 1);
    study.item(
        "Fig. 7-5(a)",
        "ζ1 at r_m = 0.008",
        "§7.2.4, p. 115",
        "0.027",
        z,
        "the text says \"about\"",
    );
    let (t, z) = study.curve_max(TMD, &v, &mus, at, 1, false);
    study.item(
        "Fig. 7-5(a)",
        "peak ζ1 over r_m",
        "§7.2.4, p. 115",
        "0.044",
        z,
        format!("at r_m = {t:.4}"),
    );
    study.item(
        "Fig. 7-5(a)",
        "r_m of the peak ζ1",
        "§7.2.4, p. 115",
        "0.0175",
        t,
        "golden section on the verified solver",
    );
    let z = study.verified(TMD, &at(0.2), 1);
    study.item(
        "Fig. 7-5(a)",
        "ζ1 at r_m = 0.2",
        "§7.2.4, p. 115",
        "0.031",
        z,
        "the text says \"about\"",
    );
    Ok(())
}

/// Fig. 7-6: frequency ratio at two λ².
fn frequency_ratio(study: &mut Study) -> Result<(), String> {
    let n = CURVE_POINTS;
    let all = [0, 1, 2, 3, 4, 5];
    let rhos = spaced(0.1, 5.0, n, false);
    for (sub, l2) in [("a", LAMBDA2), ("b", 39.88)] {
        let at = move |rho: f64| base(l2, R1, MU, rho, ETA);
        study.curve(
            &format!("fig-7-06{sub}"),
            &format!("Fig. 7-6({sub})"),
            &format!("Frequency ratio ρ (λ² = {l2}, r1 = 0.25, μ = 0.02, η = 0.1)"),
            "ρ",
            &rhos,
            false,
            &at,
            &all,
        )?;
    }
    study.item(
        "Fig. 7-6(a)",
        "ω_c1/ω0 of the basic cable (λ² = 0.012)",
        "§7.2.5, p. 117",
        "1.00049",
        fundamental(LAMBDA2),
        "Irvine's first symmetric root",
    );
    Ok(())
}

/// Figs. 7-7 and 7-8: damper damping ratio, first and second mode tuning.
fn damper_damping(study: &mut Study) -> Result<(), String> {
    let n = CURVE_POINTS;
    let etas = spaced(0.01, 1.0, n, true);
    let cables = [1, 2, 3, 4, 5];
    for (sub, l2) in [("a", LAMBDA2), ("b", 6.19)] {
        let at = move |eta: f64| base(l2, R1, MU, 1.0, eta);
        let v = study.curve(
            &format!("fig-7-07{sub}"),
            &format!("Fig. 7-7({sub})"),
            &format!("Damper damping ratio, first mode tuning (λ² = {l2}, r1 = 0.25, ν = 1)"),
            "η",
            &etas,
            true,
            &at,
            &cables,
        )?;
        if sub == "a" {
            for (k, z, e) in [(1, "0.053", "0.14"), (2, "0.013", "0.7")] {
                let (t, zk) = study.curve_max(TMD, &v, &etas, at, k, true);
                study.item(
                    "Fig. 7-7(a)",
                    format!("maximum ζ{k}"),
                    "§7.2.6, p. 120",
                    z,
                    zk,
                    format!("at η = {t:.4}"),
                );
                study.item(
                    "Fig. 7-7(a)",
                    format!("η of the maximum ζ{k}"),
                    "§7.2.6, p. 120",
                    e,
                    t,
                    "golden section on the verified solver",
                );
            }
        }
    }
    for (sub, l2) in [("a", LAMBDA2), ("b", 6.19)] {
        let at2 = move |eta: f64| base(l2, R1, MU, 2.0, eta);
        let v2 = study.curve(
            &format!("fig-7-08{sub}"),
            &format!("Fig. 7-8({sub})"),
            &format!("Damper damping ratio, second mode tuning (λ² = {l2}, r1 = 0.25, ν = 2)"),
            "η",
            &etas,
            true,
            &at2,
            &cables,
        )?;
        study.item(
            format!("Fig. 7-8({sub})"),
            "peaks of the ζ2 curve",
            "§7.3, p. 122",
            "2",
            local_maxima(&v2.zeta_of(2)).len() as f64,
            "local maxima of the swept curve: the damping passes between mode 0 and mode 2 at η ≈ 0.1",
        );
    }
    Ok(())
}

/// The mid-span TMD of §6.5 (μ = 0.02, η = 0.1, λ² = 0.012) tuned to ω_c1 × `tuning`.
fn section_6_5_system(tuning: f64) -> Closed<f64> {
    system_of(
        TMD,
        &base(LAMBDA2, 0.5, MU, tuning * fundamental(LAMBDA2), ETA),
    )
}

/// §6.5: the transfer function of Fig. 6-3 and its printed numbers.
fn section_6_5(study: &mut Study) {
    let started = std::time::Instant::now();
    let with = section_6_5_system(1.0);
    let bare = Closed::new(CableModel::from_lambda2(LAMBDA2), Device::None, 0.5);
    let wc1 = fundamental(LAMBDA2);
    let x = spaced(0.5, 3.5, 1201, false);
    let curve = |s: &Closed<f64>| -> Vec<f64> {
        x.iter()
            .map(|&w| s.midspan(w * wc1, CABLE_DAMPING).abs())
            .collect()
    };
    study.plot(Plot {
        file: "fig-6-03".into(),
        figure: "Fig. 6-3".into(),
        caption: "Transfer function |v(L/2)| (units fL²/T) with and without a mid-span TMD (μ = 0.02, η = 0.1, ω_d = ω_c1, c̄ = 0.01, λ² = 0.012)".into(),
        x_label: "ω/ω_c1".into(),
        y_label: "|v(L/2)|·T/(fL²)".into(),
        log_x: false,
        log_y: true,
        y_max: None,
        x: x.clone(),
        series: vec![
            ("pure cable".into(), curve(&bare)),
            ("cable-TMD".into(), curve(&with)),
        ],
    });
    let r = first_mode_response(&with, CABLE_DAMPING);
    study.out.solves += 2;
    study.item(
        "§6.5 (Fig. 6-3)",
        "peak |v| with the TMD over the bare peak (%)",
        "§6.5, p. 101",
        "9.12",
        100.0 * r.peak_ratio,
        "closed-form response (docs/model.md §6), first-mode band",
    );
    let freqs: Vec<f64> = r.peaks.iter().map(|p| p.freq / wc1 * OMEGA_C1).collect();
    for (i, printed) in ["58.38", "69.30"].iter().enumerate() {
        study.item(
            "§6.5 (Fig. 6-3)",
            format!("split peak {} (rad/s, with ω_c1 = 64.01 rad/s)", i + 1),
            "§6.5, p. 101",
            printed,
            freqs.get(i).copied().unwrap_or(f64::NAN),
            "peak frequency over ω_c1, times the printed 64.01 rad/s",
        );
    }
    // The optimal tuning: the dissertation's 0.01 steps of ρ.
    let (best, ratio) = (80..=110)
        .map(|i| {
            let t = i as f64 / 100.0;
            (
                t,
                first_mode_response(&section_6_5_system(t), CABLE_DAMPING).peak_ratio,
            )
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a range");
    study.out.solves += 31;
    study.item(
        "§6.5",
        "lowest peak ratio over the tuning (%)",
        "§6.5, p. 101",
        "7.19",
        100.0 * ratio,
        format!("ρ = ω_d/ω_c1 in steps of 0.01, best at {best:.2}"),
    );
    study.item(
        "§6.5",
        "tuning ρ of the lowest peak ratio",
        "§6.5, p. 101",
        "0.96",
        best,
        "Den Hartog's 1/(1 + r_m) = 0.98 for a single mode",
    );
    let third = |s: &Closed<f64>| {
        peaks(s, CABLE_DAMPING, 2.5 * wc1, 3.5 * wc1)
            .iter()
            .map(|p| p.amplitude)
            .fold(0.0, f64::max)
    };
    study.item(
        "§6.5",
        "third-mode peak with the TMD over the bare one (%)",
        "§6.5, p. 102",
        "49",
        100.0 * third(&with) / third(&bare),
        "peaks in 2.5–3.5 ω_c1",
    );
    study.out.solve_seconds += started.elapsed().as_secs_f64();
}

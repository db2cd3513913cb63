//! Chapter 5: a taut cable with a TMD (Table 5-1's basic set: r1 = 0.5, μ = 0.05, ν = 1,
//! η = 0.1), Figs. 5-4 to 5-14 and Tables 5-1 to 5-6.
//!
//! Chapter 5's ρ is 1/ν and its ξ is η; its stiffness K/K0 is ν² (K0 = Mω0²).

use super::{CURVE_POINTS, CurveValues, Point, Study, spaced, tmd_point};
use crate::model::ClosedKind;
use crate::model::physical::PhysicalTmd;
use crate::roots::solve_modes;

const TMD: ClosedKind = ClosedKind::Tmd;
/// Table 5-1's basic set.
const MU: f64 = 0.05;
const ETA: f64 = 0.1;
/// The ξ range of the design curves, Figs. 5-13 and 5-14 (from just above 0).
const DESIGN_ETA: (f64, f64) = (1e-6, 0.3);

/// Adds to the last plot each cable mode of `modes` followed by continuation from the
/// basic set at `base` (dashed), where it differs from the amplitude-ratio label.
fn add_followed(
    study: &mut Study,
    point: &dyn Fn(f64) -> Point,
    base: f64,
    modes: &[usize],
    log: bool,
) {
    let x = study.out.plots.last().expect("a plot").x.clone();
    for &k in modes.iter().filter(|&&k| k > 0) {
        let z = study.followed(TMD, point, base, k, &x, log);
        let plot = study.out.plots.last_mut().expect("a plot");
        let labelled = &plot
            .series
            .iter()
            .find(|(n, _)| *n == format!("Mode {k}"))
            .expect("plotted")
            .1;
        let differs = z
            .iter()
            .zip(labelled)
            .any(|(a, b)| a.is_finite() && b.is_finite() && (a - b).abs() > 1e-6);
        if differs {
            plot.series
                .push((format!("Mode {k} followed from the basic set"), z));
        }
    }
}

/// How an optimum of a published table is read.
#[derive(Clone, Copy)]
enum Reading {
    /// The branch of mode n followed from the basic set at this parameter (docs/model.md §5: the
    /// dissertation's stiffness and mass sweeps reproduce that way only).
    Followed(f64),
    /// The amplitude-ratio label at each point.
    Labelled,
}

/// A published optimum of mode `n` along a curve: ζ at the published parameter, the true
/// maximum and where it is, in the table's reading (and ζ by the amplitude-ratio label
/// where the reading is a followed branch).
#[allow(clippy::too_many_arguments)]
fn optimum(
    study: &mut Study,
    id: &str,
    source: &str,
    values: &CurveValues,
    x: &[f64],
    log: bool,
    point: &dyn Fn(f64) -> Point,
    n: usize,
    reading: Reading,
    (zeta_printed, param_name, param_printed): (&str, &str, &str),
) {
    let at: f64 = param_printed.parse().expect("a printed number");
    let labelled = 100.0 * study.verified(TMD, &point(at), n);
    let (z_at, (t, z), how) = match reading {
        Reading::Followed(base) => {
            let z_at = 100.0 * study.followed(TMD, point, base, n, &[at], log)[0];
            let max = study.followed_max(TMD, point, base, n, x, log, at);
            (
                z_at,
                max,
                format!("mode {n} followed by continuation from {param_name} = {base}"),
            )
        }
        Reading::Labelled => (
            labelled,
            study.curve_max(TMD, values, x, point, n, log),
            "amplitude-ratio label, verified solver".to_string(),
        ),
    };
    let where_max = match reading {
        Reading::Followed(_) => "the local maximum nearest the printed optimum",
        Reading::Labelled => "the maximum over the figure's range",
    };
    study.item(
        id,
        format!("ζ{n} at the printed optimum {param_name} = {param_printed} (%)"),
        source,
        zeta_printed,
        z_at,
        how.clone(),
    );
    if matches!(reading, Reading::Followed(_)) && (labelled - z_at).abs() > 1e-6 {
        study.item(
            id,
            format!("ζ{n} at {param_name} = {param_printed}, amplitude-ratio label (%)"),
            source,
            zeta_printed,
            labelled,
            "the other reading: past the tuning the followed root is the one the amplitude ratio calls the damper mode",
        );
    }
    study.item(
        id,
        format!("maximum ζ{n} (%)"),
        source,
        zeta_printed,
        100.0 * z,
        if t.is_finite() {
            format!("{how}; {where_max}, at {param_name} = {t:.4} (golden section)")
        } else {
            format!("{how}: the branch has no interior maximum on the figure's range (it runs monotonically to an end, towards the TMD's own root)")
        },
    );
    study.item(
        id,
        format!("{param_name} of the maximum ζ{n}"),
        source,
        param_printed,
        t,
        "the printed optimum is the best of a few computed cases (Table 5-2's footnote): a coarse-grid optimum",
    );
}

/// The cable modes of the mid-span figures (the even ones have a node there).
const ODD_MODES: [usize; 4] = [1, 3, 5, 7];
/// The cable modes of the second mode tuning at r1 = 0.25.
const SECOND_TUNED_MODES: [usize; 4] = [1, 2, 3, 5];

/// The stiffness ratios K/K0 of Figs. 5-5, 5-6 and 5-10.
fn stiffness_ratios() -> Vec<f64> {
    spaced(0.01, 100.0, CURVE_POINTS, true)
}

/// The mass ratios of Figs. 5-7, 5-8 and 5-11.
fn mass_ratios() -> Vec<f64> {
    spaced(0.005, 0.25, CURVE_POINTS, false)
}

/// The damping ratios η of Fig. 5-9 and Table 5-5.
fn damping_ratios() -> Vec<f64> {
    spaced(0.01, 2.5, CURVE_POINTS, true)
}

/// Strategy two at mid-span: the stiffness K/K0 = `k` varies, η stays (Figs. 5-6, 5-10).
fn strategy_two(k: f64) -> Point {
    tmd_point(0.0, 0.5, MU, k.sqrt(), ETA)
}

/// The basic set at mid-span with damping ratio `eta` (Fig. 5-9, §5.3).
fn basic_by_eta(eta: f64) -> Point {
    tmd_point(0.0, 0.5, MU, 1.0, eta)
}

/// Figs. 5-4 to 5-14, Tables 5-1 to 5-6, in the book's order.
pub fn run(study: &mut Study) -> Result<(), String> {
    study.damper_name = "Mode 1,2 (damper)";
    position(study)?;
    let stiffness_two = stiffness(study)?;
    mass(study)?;
    damping_ratio(study)?;
    second_mode(study, &stiffness_two)?;
    table_5_4(study)?;
    over_damping(study)?;
    example(study)
}

/// Fig. 5-4: position.
fn position(study: &mut Study) -> Result<(), String> {
    let n = CURVE_POINTS;
    let r1s = spaced(0.02, 0.5, n, false);
    let at_r1 = |r1: f64| tmd_point(0.0, r1, MU, 1.0, ETA);
    let v = study.curve(
        "fig-5-04",
        "Fig. 5-4",
        "Effect of the TMD-MR position (μ = 0.05, ν = 1, η = 0.1, taut)",
        "l1/L",
        &r1s,
        false,
        &at_r1,
        &[0, 1, 2, 3, 4],
    )?;
    let z = 100.0 * study.verified(TMD, &at_r1(0.5), 1);
    study.item(
        "Fig. 5-4",
        "ζ1 at mid-span (%)",
        "§5.5.1, p. 77",
        "6.27",
        z,
        "the text's 6.27 % contradicts Table 5-4's 6.39 % for the same case (μ = 0.05, ν = 1, η = 0.1, r1 = 0.5); this value reproduces the table",
    );
    let (t, z2) = study.curve_max(TMD, &v, &r1s, at_r1, 2, false);
    study.item(
        "Fig. 5-4",
        "maximum ζ2 over the position (%)",
        "§5.5.1, p. 77",
        "0.84",
        100.0 * z2,
        format!("at r1 = {t:.4} (the text: \"near the 1/4th point\")"),
    );

    Ok(())
}

/// Figs. 5-5 and 5-6: stiffness K/K0 = ν²; strategy one keeps C (η = 0.1/ν), two keeps η.
/// The second strategy's curve is also Fig. 5-10's reference.
fn stiffness(study: &mut Study) -> Result<CurveValues, String> {
    let ks = stiffness_ratios();
    let one = |k: f64| tmd_point(0.0, 0.5, MU, k.sqrt(), ETA / k.sqrt());
    let two = strategy_two;
    let odd = ODD_MODES;
    let v1 = study.curve(
        "fig-5-05",
        "Fig. 5-5",
        "Stiffness, strategy one: K varies, M and C fixed (η = 0.1/√(K/K0)), r1 = 0.5",
        "K/K0",
        &ks,
        true,
        &one,
        &odd,
    )?;
    add_followed(study, &one, 1.0, &odd, true);
    let v2 = study.curve(
        "fig-5-06",
        "Fig. 5-6",
        "Stiffness, strategy two: K and C vary, η = 0.1 fixed, r1 = 0.5",
        "K/K0",
        &ks,
        true,
        &two,
        &odd,
    )?;
    add_followed(study, &two, 1.0, &odd, true);
    let table_5_2 = [
        (1, ("6.94", "1.23"), ("8.88", "2.04")),
        (3, ("1.35", "6.25"), ("5.84", "11.1")),
        (5, ("0.47", "11.1"), ("3.82", "25")),
        (7, ("0.22", "11.1"), ("2.56", "50")),
    ];
    for (mode, s1, s2) in table_5_2 {
        optimum(
            study,
            &format!("Table 5-2 strategy one, mode {mode}"),
            "Table 5-2, p. 80",
            &v1,
            &ks,
            true,
            &one,
            mode,
            Reading::Followed(1.0),
            (s1.0, "K/K0", s1.1),
        );
        optimum(
            study,
            &format!("Table 5-2 strategy two, mode {mode}"),
            "Table 5-2, p. 80",
            &v2,
            &ks,
            true,
            &two,
            mode,
            Reading::Followed(1.0),
            (s2.0, "K/K0", s2.1),
        );
    }
    let z = 100.0 * study.followed(TMD, &one, 1.0, 1, &[1.23], true)[0];
    study.item(
        "Fig. 5-5",
        "ζ1 at K/K0 = 1.23 (ρ = 0.9, ξ = 0.09), followed from K/K0 = 1 (%)",
        "§5.5.2, p. 78",
        "6.95",
        z,
        "the text's 6.95 % against Table 5-2's 6.94 % for the same point",
    );

    Ok(v2)
}

/// Figs. 5-7 and 5-8: mass; strategy one keeps C (η = 0.1·0.05/μ), two keeps η.
fn mass(study: &mut Study) -> Result<(), String> {
    let odd = ODD_MODES;
    let mus = mass_ratios();
    let m_one = |mu: f64| tmd_point(0.0, 0.5, mu, 1.0, ETA * MU / mu);
    let m_two = |mu: f64| tmd_point(0.0, 0.5, mu, 1.0, ETA);
    let w1 = study.curve(
        "fig-5-07",
        "Fig. 5-7",
        "Mass, strategy one: C fixed (η = 0.005/μ), ν = 1, r1 = 0.5",
        "M/(L·m)",
        &mus,
        false,
        &m_one,
        &odd,
    )?;
    study.curve(
        "fig-5-08",
        "Fig. 5-8",
        "Mass, strategy two: η = 0.1 fixed, ν = 1, r1 = 0.5",
        "M/(L·m)",
        &mus,
        false,
        &m_two,
        &odd,
    )?;
    let (t, z) = study.curve_max(TMD, &w1, &mus, m_one, 1, false);
    const FIG_5_7: &str = "the figure keeps C fixed without saying at which value; read here as the basic set's (η = 0.1 at μ = 0.05), through which no curve peaking at 5.93 % can pass (Table 5-4: 6.39 % at μ = 0.05)";
    study.item(
        "Fig. 5-7",
        "maximum ζ1, mass strategy one (%)",
        "§5.5.3, p. 80",
        "5.93",
        100.0 * z,
        format!("at μ = {t:.4}, just below the two roots' coalescence; {FIG_5_7}"),
    );
    let z3 = 100.0 * study.verified(TMD, &m_one(0.03), 1);
    study.item(
        "Fig. 5-7",
        "ζ1 at μ = 3 %, mass strategy one (%)",
        "§5.5.3, p. 80",
        "5.93",
        z3,
        FIG_5_7,
    );
    let z = 100.0 * study.verified(TMD, &m_two(0.2), 1);
    study.item(
        "Fig. 5-8",
        "ζ1 at μ = 0.20, mass strategy two (%)",
        "§5.5.3, p. 81",
        "7.25",
        z,
        "the text's 7.25 % against Table 5-4's 7.23 % for the same case",
    );

    Ok(())
}

/// Fig. 5-9: damping ratio (Table 5-5, first mode tuning).
fn damping_ratio(study: &mut Study) -> Result<(), String> {
    let odd = ODD_MODES;
    let etas = damping_ratios();
    let by_eta = basic_by_eta;
    let u = study.curve(
        "fig-5-09",
        "Fig. 5-9",
        "Damping ratio ξ (= η), r1 = 0.5, μ = 0.05, ν = 1",
        "ξ",
        &etas,
        true,
        &by_eta,
        &odd,
    )?;
    for (mode, z, at) in [(1, "7.58", "0.3"), (3, "2.75", "1")] {
        optimum(
            study,
            &format!("Table 5-5 first mode tuning, mode {mode}"),
            "Table 5-5, p. 86",
            &u,
            &etas,
            true,
            &by_eta,
            mode,
            Reading::Labelled,
            (z, "ξ", at),
        );
    }
    let (_, z3) = study.curve_max(TMD, &u, &etas, by_eta, 3, true);
    study.item_within(
        "Fig. 5-9",
        "maximum ζ3 (%), \"about 2 %\"",
        "§5.5.4, p. 82",
        "2",
        100.0 * z3,
        0.5,
        "the text's \"about 2 %\" against Table 5-5's 2.75 % for the same curve",
    );

    Ok(())
}

/// Figs. 5-10 to 5-12: second mode tuning at r1 = 0.25.
fn second_mode(study: &mut Study, v2: &CurveValues) -> Result<(), String> {
    let ks = stiffness_ratios();
    let two = strategy_two;
    let mus = mass_ratios();
    let q_two = |k: f64| tmd_point(0.0, 0.25, MU, k.sqrt(), ETA);
    let second = SECOND_TUNED_MODES;
    let q = study.curve(
        "fig-5-10",
        "Fig. 5-10",
        "Stiffness, second mode tuning: r1 = 0.25, η = 0.1, μ = 0.05",
        "K/K0",
        &ks,
        true,
        &q_two,
        &second,
    )?;
    add_followed(study, &q_two, 1.0, &second, true);
    for (mode, z, at) in [(1, "8.95", "0.44"), (2, "5.52", "4"), (3, "6.56", "11.1")] {
        optimum(
            study,
            &format!("Table 5-3 second mode tuning, mode {mode}"),
            "Table 5-3, p. 83",
            &q,
            &ks,
            true,
            &q_two,
            mode,
            Reading::Followed(1.0),
            (z, "K/K0", at),
        );
    }
    for (mode, z, at) in [(1, "8.88", "2.04"), (3, "5.84", "11.1")] {
        optimum(
            study,
            &format!("Table 5-3 first mode tuning, mode {mode}"),
            "Table 5-3, p. 83",
            v2,
            &ks,
            true,
            &two,
            mode,
            Reading::Followed(1.0),
            (z, "K/K0", at),
        );
    }
    let z = 100.0 * study.verified(TMD, &two(1.0), 2);
    study.item(
        "Table 5-3 first mode tuning, mode 2",
        "ζ2 (%)",
        "Table 5-3, p. 83",
        "0",
        z,
        "mid-span is a node of mode 2",
    );
    let q_mass = |mu: f64| tmd_point(0.0, 0.25, mu, 2.0, ETA);
    study.curve(
        "fig-5-11",
        "Fig. 5-11",
        "Mass, second mode tuning: r1 = 0.25, ν = 2 (ρ = 1/2), η = 0.1",
        "M/(L·m)",
        &mus,
        false,
        &q_mass,
        &second,
    )?;
    Ok(())
}

/// Table 5-4: (position, ν, μ) → ζ1, ζ2, ζ3 (%).
fn table_5_4(study: &mut Study) -> Result<(), String> {
    let etas = damping_ratios();
    let second = SECOND_TUNED_MODES;
    let rows = [
        ("first", 0.5, 1.0, 0.05, ["6.39", "0", "0.40"]),
        ("first", 0.5, 1.0, 0.20, ["7.23", "0", "1.58"]),
        ("second", 0.25, 2.0, 0.05, ["0.08", "5.50", "1.05"]),
        ("second", 0.25, 2.0, 0.20, ["0.26", "3.56", "3.53"]),
    ];
    for (tuning, r1, nu, mu, zs) in rows {
        for (i, z) in zs.iter().enumerate() {
            let k = i + 1;
            let c = 100.0 * study.verified(TMD, &tmd_point(0.0, r1, mu, nu, ETA), k);
            study.item(
                format!(
                    "Table 5-4 mode {k}, μ = {:.0} %, {tuning} mode tuning",
                    100.0 * mu
                ),
                format!("ζ{k} (%)"),
                "Table 5-4, p. 84",
                z,
                c,
                "amplitude-ratio rule (docs/model.md §5)",
            );
        }
    }
    let q_eta = |eta: f64| tmd_point(0.0, 0.25, MU, 2.0, eta);
    let qe = study.curve(
        "fig-5-12",
        "Fig. 5-12",
        "Damping ratio, second mode tuning: r1 = 0.25, ν = 2, μ = 0.05",
        "ξ",
        &etas,
        true,
        &q_eta,
        &second,
    )?;
    for (mode, z, at) in [(1, "0.45", "0.7"), (2, "6.86", "0.3"), (3, "2.32", "0.3")] {
        optimum(
            study,
            &format!("Table 5-5 second mode tuning, mode {mode}"),
            "Table 5-5, p. 86",
            &qe,
            &etas,
            true,
            &q_eta,
            mode,
            Reading::Labelled,
            (z, "ξ", at),
        );
    }

    Ok(())
}

/// §5.3: the over-damping threshold of the basic set.
fn over_damping(study: &mut Study) -> Result<(), String> {
    let by_eta = basic_by_eta;
    let overdamped = |study: &mut Study, eta: f64| {
        study.out.solves += 1;
        solve_modes(&super::system_of(TMD, &by_eta(eta)), 2)
            .modes
            .iter()
            .any(|m| m.s.is_some_and(|s| s.im == 0.0))
    };
    let (hi, lo) = crate::numerics::edge(|eta| overdamped(study, eta), 1.5, 0.5, 30, false);
    study.item(
        "§5.3",
        "η above which the roots are over-damped (real)",
        "§5.3, p. 73",
        "0.963",
        0.5 * (lo + hi),
        "bisection on the verified solver: the first η with a negative real root",
    );

    Ok(())
}

/// §5.6: the example cable (Table 5-6) and its 2 % TMD, Figs. 5-13 and 5-14.
fn example(study: &mut Study) -> Result<(), String> {
    design_example(study)
}

/// §5.6 and Table 5-6: the 93 m example cable and its 2 % TMD-MR.
fn design_example(study: &mut Study) -> Result<(), String> {
    let cable = super::example_cable();
    let air = 1.29;
    study.item(
        "Table 5-6",
        "ω0 = (π/L)√(T/m) (rad/s)",
        "Table 5-6, p. 86",
        "7.08",
        cable.omega0_rad_s(),
        "",
    );
    study.item(
        "§5.6 (5-30)",
        "mass parameter m/(ρD²)",
        "Eq. (5-30), p. 86",
        "1747",
        cable.mass_parameter(air),
        "",
    );
    study.item(
        "§5.6 (5-30)",
        "required ζ for Sc = 10 (%)",
        "Eq. (5-30), p. 86",
        "0.57",
        100.0 * cable.required_damping_ratio(10.0, air),
        "",
    );
    let tmd = PhysicalTmd::from_ratios(&cable, 0.02, 1.0, 0.026);
    study.item(
        "§5.6 (5-31)",
        "TMD mass M = 0.02·mL (kg)",
        "Eq. (5-31), p. 86",
        "212.2",
        tmd.mass_kg,
        "",
    );
    study.item(
        "§5.6 (5-32)",
        "stiffness K = M(π/L)²T/m at ν = 1, T = 5.017e6 N (N/m)",
        "Eq. (5-32), p. 87",
        "6403.3",
        tmd.stiffness_n_per_m,
        "(5-32) substitutes T = 3.017e6 N, a typo for Table 5-6's 5.017e6 N (docs/model.md §8); Eq. (8-16) prints 10 648.2 for the same TMD",
    );
    let typo = printed_arithmetic(3.017e6);
    study.item(
        "§5.6 (5-32)",
        "stiffness as printed: M = 212.2 kg, π = 3.14159, T = 3.017e6 N (N/m)",
        "Eq. (5-32), p. 87",
        "6403.3",
        typo,
        "the typo's reading, with the equation's own rounded M and π: the printed arithmetic reproduces",
    );
    study.item(
        "§5.6 (5-33)",
        "stiffness 4M(π/L)²T/m at ν = 2, T = 5.017e6 N (N/m)",
        "Eq. (5-33), p. 88",
        "25613.2",
        4.0 * tmd.stiffness_n_per_m,
        "the same typo (T = 3.017e6 N)",
    );
    study.item(
        "§5.6 (5-33)",
        "stiffness at ν = 2 as printed: M = 212.2 kg, π = 3.14159, T = 3.017e6 N (N/m)",
        "Eq. (5-33), p. 88",
        "25613.2",
        4.0 * typo,
        "the typo's reading; the printed 25 613.2 is 4 × the rounded 6 403.3",
    );
    let n = CURVE_POINTS;
    let etas = spaced(0.0, 0.3, n, false);
    let first = |eta: f64| tmd_point(0.0, 0.5, 0.02, 1.0, eta);
    let second = |eta: f64| tmd_point(0.0, 0.25, 0.02, 2.0, eta);
    study.curve(
        "fig-5-13",
        "Fig. 5-13",
        "Design curve, μ = 0.02, first mode tuning (r1 = 0.5, ν = 1)",
        "ξ",
        &etas,
        false,
        &first,
        &[1, 2, 3, 5],
    )?;
    study.curve(
        "fig-5-14",
        "Fig. 5-14",
        "Design curve, μ = 0.02, second mode tuning (r1 = 0.25, ν = 2)",
        "ξ",
        &etas,
        false,
        &second,
        &[1, 2, 3, 5, 7],
    )?;
    let e1 = study.crossing(TMD, &first, 1, 0.01, DESIGN_ETA, false);
    study.item(
        "Fig. 5-13",
        "ξ giving ζ1 = 1 % (%)",
        "§5.6, p. 87",
        "2.6",
        100.0 * e1,
        "bisection on the verified solver, on the rising branch",
    );
    let e2 = study.crossing(TMD, &second, 2, 0.01, DESIGN_ETA, false);
    study.item(
        "Fig. 5-14",
        "ξ giving ζ2 = 1 % (the tuned mode) (%)",
        "§5.6, p. 88",
        "2.54",
        100.0 * e2,
        "the text asks for \"ζ1 = 1 %\" but tunes to mode 2, and the figure's legend lists modes 1, 3, 5, 7: read as the tuned mode 2 here, and as mode 1 in the next item",
    );
    let e1q = study.crossing(TMD, &second, 1, 0.01, DESIGN_ETA, false);
    study.item(
        "Fig. 5-14",
        "ξ giving ζ1 = 1 % (the text's words) (%)",
        "§5.6, p. 88",
        "2.54",
        100.0 * e1q,
        "the literal reading: ζ1 with the second mode tuning (NaN-free only if ζ1 reaches 1 % below ξ = 0.3)",
    );
    Ok(())
}

/// K = M(π/L)²T/m of the 93 m cable's 2 % TMD as the dissertation computes it: its rounded
/// M = 212.2 kg and π = 3.14159, with the tension `t` it substitutes.
pub fn printed_arithmetic(t: f64) -> f64 {
    // The dissertation's five-digit π, not the constant.
    let pi_printed: f64 = "3.14159".parse().expect("a number");
    212.2 * (pi_printed / 93.0).powi(2) * t / 114.09
}

//! Chapter 8: a viscous damper against a TMD-MR on four cables (λ² = 0.012, 6.19, 39.88,
//! 49.54; T = 16 057, 2 000, 1 075 and 1 000 N), Figs. 8-2 to 8-6 and Tables 8-1 and 8-2.
//!
//! The viscous damper's ξ is the project's ξ_v = C_v/(2mLω0), chapter 8's printed definition;
//! its design numbers (§8.5.1) behave as if ξ were C_v/(mLω0) = 2ξ_v (docs/model.md §8), and the
//! items show both readings. The TMD is tuned to the cable's own fundamental
//! (ω_d/ω_c1 = 1, §8.3): ν = ω_c1/ω0.

use super::chapter7::CABLE_DAMPING;
use super::{
    CURVE_POINTS, CurveValues, Panel, Plot, Point, Study, fundamental, spaced, system_of,
    tmd_point, viscous_point,
};
use crate::model::ClosedKind;
use crate::model::forced::{Response, first_mode_response};
use crate::model::physical::{PhysicalTmd, viscous_coefficient_n_s_per_m};
use crate::model::{CableModel, Closed, Device};
use rayon::prelude::*;

/// The four cables: (λ², tension in N).
const CABLES: [(f64, &str); 4] = [
    (0.012, "16 057"),
    (6.19, "2 000"),
    (39.88, "1 075"),
    (49.54, "1 000"),
];
const SUB: [&str; 4] = ["a", "b", "c", "d"];
const MU: f64 = 0.02;

fn modes_plot(
    file: String,
    figure: String,
    caption: String,
    x_label: &str,
    x: &[f64],
    values: &CurveValues,
) -> Plot {
    let panel = Panel {
        file: &file,
        figure: &figure,
        caption: &caption,
        x_label,
        log_x: true,
    };
    panel.plot(x, values, &[1, 2, 3, 4, 5], "damper", false)
}

/// Figs. 8-2 to 8-6, Tables 8-1 and 8-2.
pub fn run(study: &mut Study) -> Result<(), String> {
    let n = CURVE_POINTS;
    // Fig. 8-2: a viscous damper at r1 = 0.02 on the four cables, against r1·ξ.
    let r1xi = spaced(1e-3, 1.0, n, true);
    let mut viscous: Vec<CurveValues> = Vec::new();
    for (i, &(l2, tension)) in CABLES.iter().enumerate() {
        let points: Vec<Point> = r1xi
            .iter()
            .map(|&x| viscous_point(l2, 0.02, x / 0.02))
            .collect();
        let v = study.sweep(ClosedKind::Viscous, &points, 5)?;
        study.plot(modes_plot(
            format!("fig-8-02{}", SUB[i]),
            format!("Fig. 8-2({})", SUB[i]),
            format!("Viscous damper at r1 = 0.02, λ² = {l2} (T = {tension} N)"),
            "r1·ξ",
            &r1xi,
            &v,
        ));
        viscous.push(v);
    }
    // Fig. 8-3: each mode against r1·ξ on the four cables.
    for mode in 1..=4 {
        study.plot(Plot {
            file: format!("fig-8-03{}", SUB[mode - 1]),
            figure: format!("Fig. 8-3({})", SUB[mode - 1]),
            caption: format!("Mode {mode} of the four cables, viscous damper at r1 = 0.02"),
            x_label: "r1·ξ".into(),
            y_label: "ζ".into(),
            log_x: true,
            log_y: false,
            y_max: None,
            x: r1xi.clone(),
            series: CABLES
                .iter()
                .zip(&viscous)
                .map(|(&(l2, t), v)| {
                    (
                        format!("T = {t} N (λ² = {l2}), mode {mode}"),
                        v.zeta_of(mode),
                    )
                })
                .collect(),
        });
    }
    // Fig. 8-4: the viscous damper at r1 = 0.05, λ² = 0.012.
    let points: Vec<Point> = r1xi
        .iter()
        .map(|&x| viscous_point(0.012, 0.05, x / 0.05))
        .collect();
    let v = study.sweep(ClosedKind::Viscous, &points, 5)?;
    study.plot(modes_plot(
        "fig-8-04".into(),
        "Fig. 8-4".into(),
        "Viscous damper at r1 = 0.05, λ² = 0.012".into(),
        "r1·ξ",
        &r1xi,
        &v,
    ));
    // Fig. 8-5: the TMD at r1 = 0.25 on the four cables, against η.
    let etas = spaced(0.01, 1.0, n, true);
    let mut tmd_first = None;
    for (i, &(l2, tension)) in CABLES.iter().enumerate() {
        let nu = fundamental(l2);
        let at = move |eta: f64| tmd_point(l2, 0.25, MU, nu, eta);
        let points: Vec<Point> = etas.iter().map(|&e| at(e)).collect();
        let v = study.sweep(ClosedKind::Tmd, &points, 5)?;
        study.plot(modes_plot(
            format!("fig-8-05{}", SUB[i]),
            format!("Fig. 8-5({})", SUB[i]),
            format!(
                "TMD-MR at r1 = 0.25, μ = 0.02, ω_d = ω_c1 (ν = {nu:.4}), λ² = {l2} (T = {tension} N)"
            ),
            "η",
            &etas,
            &v,
        ));
        if i == 0 {
            tmd_first = Some(v);
        }
    }
    let tmd_first = tmd_first.expect("the first cable");
    let nu = fundamental(0.012);
    let at = move |eta: f64| tmd_point(0.012, 0.25, MU, nu, eta);
    let (eta_opt, z_tmd) = study.curve_max(ClosedKind::Tmd, &tmd_first, &etas, at, 1, true);
    let xi_at = |x: f64| viscous_point(0.012, 0.02, x / 0.02);
    let (x_opt, z_visc) = study.curve_max(ClosedKind::Viscous, &viscous[0], &r1xi, xi_at, 1, true);
    study.item_within(
        "Fig. 8-5(a)",
        "peak ζ1 of the TMD over the viscous damper's peak, \"almost 5 times\"",
        "§8.3, p. 141",
        "5",
        z_tmd / z_visc,
        0.5,
        format!(
            "ζ1 = {:.4} % (TMD, η = {eta_opt:.3}) against {:.4} % (viscous at r1 = 0.02, r1·ξ_v = {x_opt:.4})",
            100.0 * z_tmd,
            100.0 * z_visc
        ),
    );
    design(study, &at, eta_opt, z_tmd, x_opt)?;
    table_8_1(study);
    Ok(())
}

/// §8.5 and Table 8-2: both dampers designed for the 93 m example cable.
fn design(
    study: &mut Study,
    tmd_at: &dyn Fn(f64) -> Point,
    eta_opt: f64,
    z_opt: f64,
    r1xi_opt: f64,
) -> Result<(), String> {
    let cable = super::example_cable();
    let required = cable.required_damping_ratio(10.0, 1.29);
    study.item(
        "Table 8-2",
        "ω0 (rad/s)",
        "Table 8-2, p. 146",
        "7.08",
        cable.omega0_rad_s(),
        "",
    );
    study.item(
        "§8.5 (8-13)",
        "required ζ for Sc = 10 (%)",
        "Eq. (8-13), p. 147",
        "0.57",
        100.0 * required,
        "",
    );
    // §8.5.1: the viscous damper at r1 = 0.02 (Fig. 8-2(a)), its feasible r1·ξ range.
    let visc = |x: f64| viscous_point(0.012, 0.02, x / 0.02);
    let (viscous, tmd) = (ClosedKind::Viscous, ClosedKind::Tmd);
    let low = study.crossing(viscous, &visc, 1, required, (1e-4, r1xi_opt), true);
    let high = study.crossing(viscous, &visc, 1, required, (r1xi_opt, 10.0), true);
    for (which, printed, x) in [("lower", "0.032", low), ("upper", "0.32", high)] {
        study.item(
            "§8.5.1 (Fig. 8-2(a))",
            format!("{which} end of the r1·ξ range giving ζ1 ≥ 0.57 %, ξ = C_v/(2mLω0)"),
            "§8.5.1, p. 147",
            printed,
            x,
            "the printed definition of ξ: the range comes out half the printed one",
        );
        study.item(
            "§8.5.1 (Fig. 8-2(a))",
            format!("{which} end of the r1·ξ range, read as ξ = C_v/(mLω0)"),
            "§8.5.1, p. 147",
            printed,
            2.0 * x,
            "the factor-2 reading (docs/model.md §8): it reproduces the printed range",
        );
    }
    let c_opt = viscous_coefficient_n_s_per_m(&cable, r1xi_opt / 0.02);
    study.item(
        "§8.5.1 (8-14)",
        "optimal viscous coefficient C_v (N·s/m)",
        "Eq. (8-14), p. 147",
        "901457",
        c_opt,
        format!(
            "C_v = 2mLω0·ξ_v at the exact optimum of ζ1 (r1·ξ_v = {r1xi_opt:.4}); the printed value is {:.2} × this, {:.2} × the factor-2 reading's: §8.5.1 reads its optimum off Fig. 8-2(a) (r1·ξ = 0.12 against the exact 0.101 of that reading)",
            901457.0 / c_opt,
            901457.0 / (2.0 * c_opt)
        ),
    );
    study.item(
        "§8.5.1 (8-14)",
        "optimal C_v, read as ξ = C_v/(mLω0) (N·s/m)",
        "Eq. (8-14), p. 147",
        "901457",
        2.0 * c_opt,
        "the factor-2 reading",
    );
    // §8.5.2: the TMD at r1 = 0.25 (Fig. 8-5(a)).
    let low = study.crossing(tmd, tmd_at, 1, required, (1e-3, eta_opt), true);
    let high = study.crossing(tmd, tmd_at, 1, required, (eta_opt, 5.0), true);
    study.item(
        "§8.5.2 (Fig. 8-5(a))",
        "lower end of the η range giving ζ1 ≥ 0.57 %",
        "§8.5.2, p. 147",
        "0.012",
        low,
        "bisection on the verified solver",
    );
    study.item(
        "§8.5.2 (Fig. 8-5(a))",
        "upper end of the η range giving ζ1 ≥ 0.57 %",
        "§8.5.2, p. 147",
        "0.83",
        high,
        "bisection on the verified solver",
    );
    study.item(
        "§8.5.2 (Fig. 8-5(a))",
        "optimal η",
        "§8.5.2, p. 147",
        "0.14",
        eta_opt,
        format!("the maximum ζ1 = {:.3} %", 100.0 * z_opt),
    );
    let tmd = PhysicalTmd::from_ratios(&cable, MU, 1.0, 0.14);
    study.item(
        "§8.5.2 (8-15)",
        "TMD mass (kg)",
        "Eq. (8-15), p. 147",
        "212.2",
        tmd.mass_kg,
        "",
    );
    study.item(
        "§8.5.2 (8-16)",
        "TMD stiffness at ω_d = ω0 (N/m)",
        "Eq. (8-16), p. 147",
        "10648.2",
        tmd.stiffness_n_per_m,
        "K = μmLω0² exactly",
    );
    study.item(
        "§8.5.2 (8-16)",
        "TMD stiffness as printed: M = 212.2 kg, π = 3.14159 (N/m)",
        "Eq. (8-16), p. 147",
        "10648.2",
        super::chapter5::printed_arithmetic(5.017e6),
        "the equation's own rounded M and π",
    );
    study.item_within(
        "§8.5.2",
        "TMD damping coefficient at η = 0.14 (N·s/m)",
        "§8.5.2, p. 147",
        "420.7",
        tmd.damping_n_s_per_m,
        0.25,
        "the printed value used the rounded ω0 = 7.08 rad/s; the exact ω0 = 7.0843 gives 420.9 (tolerance 0.25)",
    );
    Ok(())
}

/// A viscous damper of coefficient ξ_v at r1 on the cable of λ².
fn viscous_system(lambda2: f64, r1: f64, coef: f64) -> Closed<f64> {
    Closed::new(
        CableModel::from_lambda2(lambda2),
        Device::Viscous { coef },
        r1,
    )
}

/// §8.4, Table 8-1 and Fig. 8-6: the first-mode reduction ratio of the mid-span and the
/// quarter-point TMD and of the viscous damper at r1 = 0.05.
fn table_8_1(study: &mut Study) {
    let started = std::time::Instant::now();
    let reduction = |s: &Closed<f64>| first_mode_response(s, CABLE_DAMPING).peak_ratio;
    let tmd = |l2: f64, r1: f64, tuning: f64, eta: f64| {
        system_of(
            ClosedKind::Tmd,
            &tmd_point(l2, r1, MU, tuning * fundamental(l2), eta),
        )
    };
    // (λ², place, r1, η, ω_d/ω_c1, r_red) and (λ², ξ, r_red) as printed.
    let tmd_rows = [
        (0.012, "mid-span", 0.5, "0.15", "0.96", "0.0776"),
        (0.012, "1/4 point", 0.25, "0.15", "1", "0.1495"),
        (6.19, "mid-span", 0.5, "0.17", "0.96", "0.0677"),
        (6.19, "1/4 point", 0.25, "0.15", "1.01", "0.1259"),
    ];
    for (l2, place, r1, eta, tuning, r_red) in tmd_rows {
        let (e, t): (f64, f64) = (eta.parse().unwrap(), tuning.parse().unwrap());
        let id = format!("Table 8-1 λ² = {l2}, TMD at {place}");
        study.item(
            &id,
            format!("reduction ratio r_red at η = {eta}, ω_d/ω_c1 = {tuning}"),
            "Table 8-1, p. 146",
            r_red,
            reduction(&tmd(l2, r1, t, e)),
            "closed-form forced response (docs/model.md §6), c̄ = 0.01; docs/model.md §8: the printed ratios are 6–23 % above what a model reproducing §6.5 gives",
        );
        // The optimum on the dissertation's 0.01 grid of η and ω_d/ω_c1.
        let grid: Vec<(f64, f64)> = (0..=30)
            .flat_map(|i| (0..=20).map(move |j| (0.05 + 0.01 * i as f64, 0.9 + 0.01 * j as f64)))
            .collect();
        let best = grid
            .par_iter()
            .map(|&(ee, tt)| (reduction(&tmd(l2, r1, tt, ee)), ee, tt))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("a grid");
        study.out.solves += 31 * 21;
        study.item(
            &id,
            "optimal reduction ratio (η and ω_d/ω_c1 in steps of 0.01)",
            "Table 8-1, p. 146",
            r_red,
            best.0,
            format!("best at η = {:.2}, ω_d/ω_c1 = {:.2}", best.1, best.2),
        );
    }
    for (l2, xi, r_red) in [(0.012, "1.05", "0.185"), (6.19, "0.85", "0.2936")] {
        let x: f64 = xi.parse().unwrap();
        let id = format!("Table 8-1 λ² = {l2}, viscous damper at r1 = 0.05");
        study.item(
            &id,
            format!("reduction ratio at ξ = {xi}, ξ = C_v/(2mLω0)"),
            "Table 8-1, p. 146",
            r_red,
            reduction(&viscous_system(l2, 0.05, x)),
            "the printed definition of ξ",
        );
        study.item(
            &id,
            format!("reduction ratio at ξ = {xi}, read as C_v/(mLω0)"),
            "Table 8-1, p. 146",
            r_red,
            reduction(&viscous_system(l2, 0.05, 0.5 * x)),
            "the factor-2 reading of §8.5.1",
        );
        let (r, at) = (1..=300)
            .into_par_iter()
            .map(|i| {
                let xi = 0.01 * i as f64;
                (reduction(&viscous_system(l2, 0.05, xi)), xi)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("a range");
        study.out.solves += 302;
        study.item(
            &id,
            "optimal reduction ratio (ξ in steps of 0.01)",
            "Table 8-1, p. 146",
            r_red,
            r,
            format!("best at ξ_v = {at:.2} (C_v/(2mLω0))"),
        );
    }
    // Fig. 8-6: the transfer functions behind Table 8-1's first rows (λ² = 0.012).
    let wc1 = fundamental(0.012);
    let x = spaced(0.5, 3.0, 1001, false);
    let curve = |s: &Closed<f64>| -> Vec<f64> {
        x.iter()
            .map(|&w| s.midspan(w * wc1, CABLE_DAMPING).abs().log10())
            .collect()
    };
    let bare = Closed::new(CableModel::from_lambda2(0.012), Device::None, 0.5);
    let viscous = viscous_system(0.012, 0.05, 1.05);
    for (sub, place, with) in [
        ("a", "mid-span", tmd(0.012, 0.5, 0.96, 0.15)),
        ("b", "1/4 point", tmd(0.012, 0.25, 1.0, 0.15)),
    ] {
        study.plot(Plot {
            file: format!("fig-8-06{sub}"),
            figure: format!("Fig. 8-6({sub})"),
            caption: format!(
                "Transfer functions, λ² = 0.012: TMD at the {place} (Table 8-1's η and tuning), viscous damper at r1 = 0.05 with ξ = 1.05"
            ),
            x_label: "ω/ω_c1".into(),
            y_label: "log10 |v(L/2)|·T/(fL²)".into(),
            log_x: false,
            log_y: false,
            y_max: None,
            x: x.clone(),
            series: vec![
                ("pure cable".into(), curve(&bare)),
                ("cable-TMD".into(), curve(&with)),
                ("cable-viscous".into(), curve(&viscous)),
            ],
        });
    }
    study.out.solve_seconds += started.elapsed().as_secs_f64();
}

//! The files of `cabledamp charts`: CSV tables, SVG charts and `charts.md`, from
//! [`crate::study::chart::Charts`].

use super::plots::{Figure, Legend, Series, Style, render_svg};
use crate::study::chart::{
    ChartSettings, Charts, TmdCell, ViscousOptimum, ViscousPoint, WorkedExample,
};
use std::fmt::Write as _;

/// Positions drawn as the line families of the TMD charts (the nearest charted ones).
pub const DRAWN_POSITIONS: [f64; 6] = [0.02, 0.06, 0.1, 0.2, 0.3, 0.5];

/// The CSV of the TMD charts: one row per grid point, every optimal parameter.
pub fn tmd_csv(cells: &[TmdCell]) -> String {
    let mut out = String::from(
        "mode,lambda2,mass_ratio,position,zeta,freq_ratio,damping_ratio,zeta_cable,zeta_damper,grid_zeta,refined,verified\n",
    );
    for c in cells {
        let _ = writeln!(
            out,
            "{},{},{},{},{:.8},{:.8},{:.8},{:.8},{:.8},{:.8},{},{}",
            c.mode,
            c.lambda2,
            c.mass_ratio,
            c.position,
            c.zeta,
            c.freq_ratio,
            c.damping_ratio,
            c.zeta_cable,
            c.zeta_damper,
            c.grid_zeta,
            c.refined,
            c.verified
        );
    }
    out
}

/// The CSV of the viscous curves, with Krenk's asymptote beside each point.
pub fn viscous_csv(points: &[ViscousPoint], support: Option<f64>) -> String {
    let mut out = String::from("mode,lambda2,position,kappa,zeta,zeta_over_position,krenk\n");
    for p in points {
        let _ = writeln!(
            out,
            "{},{},{},{:.8},{:.8},{:.8},{:.8}",
            p.mode,
            p.lambda2,
            p.position,
            p.kappa,
            p.zeta,
            p.zeta / p.position,
            krenk_supported(p.kappa, support.map(|k| k * p.position))
        );
    }
    out
}

/// The CSV of the viscous optima.
pub fn optima_csv(optima: &[ViscousOptimum]) -> String {
    let mut out = String::from("mode,lambda2,position,kappa,zeta,zeta_over_position,verified\n");
    for o in optima {
        let _ = writeln!(
            out,
            "{},{},{},{:.8},{:.8},{:.8},{}",
            o.mode,
            o.lambda2,
            o.position,
            o.kappa,
            o.zeta,
            o.zeta / o.position,
            o.verified
        );
    }
    out
}

/// Krenk's small-r1 asymptote of ζ_n/r1 for a dashpot on a taut cable: κ/(1 + κ²).
pub fn krenk(kappa: f64) -> f64 {
    kappa / (1.0 + kappa * kappa)
}

/// Krenk's asymptote Im Y/|1 + Y|² (docs/model.md §9) for a dashpot on a support of stiffness
/// α = k·a/T in series: Y = jκα/(α + jκ); `None` is the rigid support, [`krenk`].
pub fn krenk_supported(kappa: f64, alpha: Option<f64>) -> f64 {
    match alpha {
        None => krenk(kappa),
        Some(a) => {
            let d = a * a + kappa * kappa;
            let (re, im) = (kappa * kappa * a / d, kappa * a * a / d);
            im / ((1.0 + re) * (1.0 + re) + im * im)
        }
    }
}

fn sorted_unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// The charted positions nearest [`DRAWN_POSITIONS`].
fn drawn_positions(positions: &[f64]) -> Vec<f64> {
    sorted_unique(
        DRAWN_POSITIONS
            .iter()
            .filter_map(|&p| {
                positions
                    .iter()
                    .copied()
                    .min_by(|a, b| (a - p).abs().total_cmp(&(b - p).abs()))
            })
            .collect(),
    )
}

/// A file-name form of λ².
fn l2_name(l: f64) -> String {
    format!("{l}")
}

/// Every figure, with its file name.
pub fn figures(charts: &Charts, settings: &ChartSettings) -> Vec<(String, Figure)> {
    let mut out = Vec::new();
    let drawn = drawn_positions(&settings.positions);
    for &mode in &settings.modes {
        for &l2 in &settings.lambda2 {
            let chart: Vec<&TmdCell> = charts
                .tmd
                .iter()
                .filter(|c| c.mode == mode && c.lambda2 == l2)
                .collect();
            if chart.is_empty() {
                continue;
            }
            let family = |title: &str, y: &str, value: &dyn Fn(&TmdCell) -> f64| {
                let mut f = Figure::new(
                    format!("{title}, mode {mode}, λ² = {l2}"),
                    "mass ratio μ = M/(mL)",
                    y,
                );
                f.log_x = true;
                f.legend = Legend::UpperLeft;
                for &r in &drawn {
                    let mut pts: Vec<(f64, f64)> = chart
                        .iter()
                        .filter(|c| c.position == r)
                        .map(|c| (c.mass_ratio, value(c)))
                        .collect();
                    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                    f.series
                        .push(Series::new(format!("r1 = {r:.3}"), pts, Style::Line));
                }
                f
            };
            out.push((
                format!("tmd-zeta-mode{mode}-lambda2-{}.svg", l2_name(l2)),
                family(
                    "Best attainable ζ (max-min of the cable mode and the damper mode)",
                    "ζ_max (%)",
                    &|c| 100.0 * c.zeta,
                ),
            ));
            out.push((
                format!("tmd-tuning-mode{mode}-lambda2-{}.svg", l2_name(l2)),
                family("Optimal tuning ν = ω_d/ω0", "ν_opt", &|c| c.freq_ratio),
            ));
            out.push((
                format!("tmd-damping-mode{mode}-lambda2-{}.svg", l2_name(l2)),
                family("Optimal damping ratio η", "η_opt", &|c| c.damping_ratio),
            ));
        }
    }
    let positions = sorted_unique(charts.viscous.iter().map(|p| p.position).collect());
    for &mode in &settings.modes {
        for &l2 in &settings.lambda2 {
            let mut f = Figure::new(
                format!("Viscous damper: universal curve, mode {mode}, λ² = {l2}"),
                "κ = 2π²·n·r1·ξ_v",
                "ζ_n / r1",
            );
            f.log_x = true;
            for &r in &positions {
                let pts: Vec<(f64, f64)> = charts
                    .viscous
                    .iter()
                    .filter(|p| p.mode == mode && p.lambda2 == l2 && p.position == r)
                    .map(|p| (p.kappa, p.zeta / p.position))
                    .collect();
                if !pts.is_empty() {
                    f.series
                        .push(Series::new(format!("r1 = {r}"), pts, Style::Line));
                }
            }
            if f.series.is_empty() {
                continue;
            }
            let ks: Vec<f64> = sorted_unique(charts.viscous.iter().map(|p| p.kappa).collect());
            match settings.support {
                None => f.series.push(Series::new(
                    "Krenk: κ/(1 + κ²)",
                    ks.iter().map(|&k| (k, krenk(k))).collect(),
                    Style::Dashed,
                )),
                Some(support) => {
                    f.title = format!("{}, support k·L/T = {support}", f.title);
                    for &r in &positions {
                        let alpha = Some(support * r);
                        f.series.push(Series::new(
                            format!("Krenk, r1 = {r}: α = k·a/T = {}", support * r),
                            ks.iter().map(|&k| (k, krenk_supported(k, alpha))).collect(),
                            Style::Dashed,
                        ));
                    }
                }
            }
            out.push((
                format!("viscous-universal-mode{mode}-lambda2-{}.svg", l2_name(l2)),
                f,
            ));
        }
        let mut f = Figure::new(
            format!("Viscous damper: optimum ζ_n/r1 against λ², mode {mode}"),
            "λ²",
            "max ζ_n / r1",
        );
        for &r in &positions {
            let mut pts: Vec<(f64, f64)> = charts
                .viscous_optima
                .iter()
                .filter(|o| o.mode == mode && o.position == r)
                .map(|o| (o.lambda2, o.zeta / o.position))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            if !pts.is_empty() {
                f.series
                    .push(Series::new(format!("r1 = {r}"), pts, Style::Line));
            }
        }
        if !f.series.is_empty() {
            out.push((format!("viscous-optimum-mode{mode}.svg"), f));
        }
    }
    out
}

/// Timings and sizes for the report.
#[derive(Clone, Debug)]
pub struct RunFacts {
    /// The backend's description.
    pub backend: String,
    /// Total seconds.
    pub seconds: f64,
}

/// `charts.md`.
pub fn charts_md(
    charts: &Charts,
    settings: &ChartSettings,
    figures: &[(String, Figure)],
    example: Option<&WorkedExample>,
    facts: &RunFacts,
) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Design charts\n");
    let _ = writeln!(
        md,
        "Written by `cabledamp charts` on {} in {:.1} s: {} sweep points ({:.1} s), {} designs refined and re-solved with the verified root finder ({:.1} s).\n",
        facts.backend,
        facts.seconds,
        charts.points,
        charts.sweep_seconds,
        charts.refined,
        charts.refine_seconds
    );
    if let Some((xi, ends)) = settings.bending {
        let _ = writeln!(
            md,
            "Cable: a tensioned beam, bending parameter ξ = L√(T/EI) = {xi}, {} ends (λ² = 0).\n",
            ends.name()
        );
    }
    if !charts.tmd.is_empty() {
        tmd_md(&mut md, charts, settings, figures, example);
    }
    if !charts.viscous.is_empty() {
        viscous_md(&mut md, charts, settings, figures);
    }
    md
}

/// The TMD-MR section of `charts.md`: how the charts were made and how to use them, the
/// worked example, each chart and its table.
fn tmd_md(
    md: &mut String,
    charts: &Charts,
    settings: &ChartSettings,
    figures: &[(String, Figure)],
    example: Option<&WorkedExample>,
) {
    let pct = |z: f64| format!("{:.3} %", 100.0 * z);
    let verified = charts.tmd.iter().filter(|c| c.verified).count();
    let _ = writeln!(
        md,
        "## TMD-MR: best attainable damping\n\n\
         Each chart gives, for a TMD-MR of mass ratio μ = M/(mL) hung at r1 = x/L on a cable of \
         Irvine parameter λ², the largest damping it can give cable mode n. *Best attainable* \
         is the max-min rule `run` uses for a tuned mode: the smallest of ζ of cable mode n and \
         ζ of the damper mode, maximised over the tuning ν = ω_d/ω0 and the damping ratio \
         η = C/(2Mω_d). Grid: μ {} values (log, {}–{}), r1 {} values ({}–{}), per cell (ν, η) \
         on {} × {} values (ν from {} to {} times the bare frequency of mode n, η log {}–{}). \
         Each cell's best grid point is refined by the trust-region stage with ν and η free and \
         re-solved by the verified root finder; {} of {} optima are verified by the argument \
         principle. `tmd.csv` holds every grid point with its optimal ν and η.\n",
        settings.mass_ratios.len(),
        settings.mass_ratios[0],
        settings.mass_ratios[settings.mass_ratios.len() - 1],
        settings.positions.len(),
        settings.positions[0],
        settings.positions[settings.positions.len() - 1],
        settings.tuning.count(),
        settings.damping.count(),
        settings.tuning.ends().0,
        settings.tuning.ends().1,
        settings.damping.ends().0,
        settings.damping.ends().1,
        verified,
        charts.tmd.len()
    );
    let _ = writeln!(
        md,
        "**How to use them.** Work out the cable's λ² and the damping the criterion asks \
         (`cabledamp cable` prints both: for the rain–wind criterion Sc = mζ/(ρ_air D²) ≥ 10, \
         ζ_req = 10·ρ_air·D²/m). Pick the chart of the mode to be damped at the λ² nearest the \
         cable's (or interpolate between two), go along the curve of the position the TMD can \
         hang at, and read the least μ whose ζ_max clears ζ_req with a margin. The ν and η \
         charts at the same μ and r1 give the starting tuning; confirm the design with `run` \
         (the charts are nondimensional: ζ holds for any cable with that λ²). Between charted \
         points, interpolate linearly in log μ and in r1: a test checks that this agrees with a \
         direct `run` within 2 % of ζ.\n"
    );
    if let Some(e) = example {
        let _ = writeln!(
            md,
            "**Worked example.** The 93 m example cable (Wu 2006, Table 5-6: m = 114.09 kg/m, \
             T = 5.017 MN, EA = 3.2 GN, D = 0.225 m, ρ_air = 1.29 kg/m³) has λ² = {:.4} and \
             needs ζ ≥ {} for Sc ≥ 10. With the TMD at r1 = {} ({:.1} m from the anchorage), \
             interpolating the mode-1 charts between the λ² that bracket the cable's, the least \
             μ with ζ_max ≥ {} × ζ_req is μ = {} (chart ζ_max = {}). `run` of that design (the \
             case below: μ and r1 fixed, ν and η free) gives ζ = {} at ν = {:.4}, η = {:.4}: \
             requirement {}. The chart and `run` differ by {:.2} % of ζ.\n",
            e.lambda2,
            pct(e.zeta_required),
            e.position,
            93.0 * e.position,
            e.margin_factor,
            e.mass_ratio,
            pct(e.chart_zeta),
            pct(e.run_zeta),
            e.run_freq_ratio,
            e.run_damping_ratio,
            if e.requirement_met { "met" } else { "NOT met" },
            100.0 * (e.chart_zeta / e.run_zeta - 1.0)
        );
        let _ = writeln!(md, "```toml\n{}```\n", e.case_text);
    }
    let drawn = drawn_positions(&settings.positions);
    for &mode in &settings.modes {
        let _ = writeln!(md, "### Mode {mode}\n");
        for &l2 in &settings.lambda2 {
            let _ = writeln!(md, "#### λ² = {l2}\n");
            for kind in ["zeta", "tuning", "damping"] {
                let name = format!("tmd-{kind}-mode{mode}-lambda2-{}.svg", l2_name(l2));
                if figures.iter().any(|(n, _)| *n == name) {
                    let _ = writeln!(md, "![{kind}, mode {mode}, λ² = {l2}]({name})\n");
                }
            }
            let _ = write!(md, "| μ |");
            for r in &drawn {
                let _ = write!(md, " ζ_max at r1 = {r:.3} |");
            }
            let _ = writeln!(md);
            let _ = writeln!(md, "|---|{}", "---|".repeat(drawn.len()));
            for &mu in &settings.mass_ratios {
                let _ = write!(md, "| {mu:.4} |");
                for &r in &drawn {
                    let z = charts
                        .tmd
                        .iter()
                        .find(|c| {
                            c.mode == mode
                                && c.lambda2 == l2
                                && c.mass_ratio == mu
                                && c.position == r
                        })
                        .map_or("—".to_string(), |c| pct(c.zeta));
                    let _ = write!(md, " {z} |");
                }
                let _ = writeln!(md);
            }
            let _ = writeln!(md);
        }
    }
}

/// The viscous damper's section of `charts.md`: the universal curve, its optima, the figures.
fn viscous_md(
    md: &mut String,
    charts: &Charts,
    settings: &ChartSettings,
    figures: &[(String, Figure)],
) {
    let _ = writeln!(
        md,
        "## Viscous damper: the universal curve\n\n\
         ζ_n/r1 of a dashpot ξ_v = C_v/(2mLω0) at r1 against κ = 2π²·n·r1·ξ_v, exact (the \
         characteristic equation solved at every point), beside Krenk's small-r1 asymptote \
         κ/(1 + κ²) (dashed; docs/model.md §8: its maximum 0.5 at κ = 1, the exact 0.5051 at \
         r1 = 0.01 and 0.5106 at r1 = 0.02 on the taut cable). Sag lowers the symmetric \
         modes' curves, to nothing at λ² = 4π² ≈ 39.48 for mode 1. Each curve's maximum over \
         ξ_v is refined by a golden-section search on the verified solver (`viscous-optimum.csv`); \
         the last chart of each mode draws it against λ². `viscous.csv` holds the curves.\n"
    );
    if let Some(k) = settings.support {
        let _ = writeln!(
            md,
            "Here the damper sits on a support of stiffness k·L/T = {k} in series \
             (α = k·a/T = {k}·r1): the dashed asymptotes are Im Y/|1 + Y|² with \
             Y = jκα/(α + jκ), whose maximum α/(2(1 + α)) at κ = α/(1 + α) (docs/model.md §9) \
             the exact curves lie about r1 above. These curves are solved point by point \
             on the CPU.\n"
        );
    }
    let _ = writeln!(
        md,
        "| mode | r1 | λ² | κ_opt | max ζ_n/r1 | verified |\n|---|---|---|---|---|---|"
    );
    for o in charts
        .viscous_optima
        .iter()
        .filter(|o| settings.lambda2.contains(&o.lambda2))
    {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.4} | {:.4} | {} |",
            o.mode,
            o.position,
            o.lambda2,
            o.kappa,
            o.zeta / o.position,
            if o.verified { "yes" } else { "no" }
        );
    }
    let _ = writeln!(md);
    for (name, f) in figures.iter().filter(|(n, _)| n.starts_with("viscous")) {
        let _ = writeln!(md, "![{}]({name})\n", f.title);
    }
}

/// Every file of the output directory: the CSVs, the SVGs and `charts.md`.
pub fn chart_files(
    charts: &Charts,
    settings: &ChartSettings,
    example: Option<&WorkedExample>,
    facts: &RunFacts,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let figs = figures(charts, settings);
    let mut files = Vec::new();
    if !charts.tmd.is_empty() {
        files.push(("tmd.csv".to_string(), tmd_csv(&charts.tmd).into_bytes()));
    }
    if !charts.viscous.is_empty() {
        files.push((
            "viscous.csv".to_string(),
            viscous_csv(&charts.viscous, settings.support).into_bytes(),
        ));
        files.push((
            "viscous-optimum.csv".to_string(),
            optima_csv(&charts.viscous_optima).into_bytes(),
        ));
    }
    for (name, f) in &figs {
        let svg = render_svg(f).map_err(|e| format!("{name}: {e}"))?;
        files.push((name.clone(), svg.into_bytes()));
    }
    files.push((
        "charts.md".to_string(),
        charts_md(charts, settings, &figs, example, facts).into_bytes(),
    ));
    Ok(files)
}

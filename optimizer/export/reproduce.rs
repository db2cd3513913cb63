//! The files of `cabledamp reproduce`: one CSV and one SVG per figure panel, `items.csv`
//! and `report.md`, from [`crate::study::reproduce::Reproduction`].

use super::plots::{Figure, Legend, Series, Style, render_svg};
use crate::study::reproduce::{Item, Plot, Reproduction};
use std::fmt::Write as _;

/// What the report says about the run.
#[derive(Clone, Debug)]
pub struct ReportFacts {
    /// The backend's description.
    pub backend: String,
    /// Total seconds.
    pub seconds: f64,
}

fn number(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// A plot's CSV: the abscissa, then one column per series (empty where no value).
pub fn plot_csv(plot: &Plot) -> String {
    let column = |s: &str| s.replace([',', '\n'], ";");
    let mut out = column(&plot.x_label);
    for (name, _) in &plot.series {
        out.push(',');
        out.push_str(&column(name));
    }
    out.push('\n');
    for (i, x) in plot.x.iter().enumerate() {
        out.push_str(&number(*x));
        for (_, y) in &plot.series {
            out.push(',');
            out.push_str(&number(y[i]));
        }
        out.push('\n');
    }
    out
}

/// The figure of a plot: its series as lines, gaps where a value is missing.
pub fn plot_figure(plot: &Plot) -> Figure {
    let mut f = Figure::new(
        format!("{}: {}", plot.figure, plot.caption),
        plot.x_label.clone(),
        plot.y_label.clone(),
    );
    f.log_x = plot.log_x;
    f.log_y = plot.log_y;
    f.y_max = plot.y_max;
    f.legend = Legend::UpperRight;
    for (name, y) in &plot.series {
        let points: Vec<(f64, f64)> = plot
            .x
            .iter()
            .zip(y)
            .filter(|(x, y)| x.is_finite() && y.is_finite() && (!plot.log_y || **y > 0.0))
            .map(|(&x, &y)| (x, y))
            .collect();
        let style = if name.starts_with("pure cable") || name.contains("followed") {
            Style::Dashed
        } else {
            Style::Line
        };
        if !points.is_empty() {
            f.series.push(Series::new(name.clone(), points, style));
        }
    }
    f
}

/// `items.csv`: every compared number.
pub fn items_csv(items: &[Item]) -> String {
    let quote = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
    let mut out =
        String::from("id,quantity,source,published,computed,difference,tolerance,agrees,note\n");
    for i in items {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{}",
            quote(&i.id),
            quote(&i.quantity),
            quote(&i.source),
            i.printed,
            number(i.computed),
            number(i.computed - i.published),
            i.tolerance,
            i.agrees,
            quote(&i.note)
        );
    }
    out
}

/// A computed value with as many decimals as the printed one, and two more.
fn shown(value: f64, printed: &str) -> String {
    if !value.is_finite() {
        return "—".into();
    }
    let decimals = printed.split('.').nth(1).map_or(0, str::len) + 2;
    format!("{value:.decimals$}")
}

/// The report's introduction.
const INTRODUCTION: &str = "\
This report regenerates the parametric study of W. Wu's dissertation (LSU 2006, \
`wu-2006-dissertation.txt`): chapter 5 (a taut cable with a TMD-MR), §6.5 (forced \
response), chapter 7 (an inclined sagging cable with a TMD-MR) and chapter 8 (a viscous \
damper against a TMD-MR). Every figure is redrawn in the dissertation's axes and parameter \
values from a sweep on the chosen backend; every number the dissertation prints for those \
figures and its tables is compared with the value computed here.

How the numbers are computed. Curves come from the sweep backend (GPU or CPU), one point \
per abscissa. Compared numbers never come from a backend: each is a verified solve of the \
f64 root finder (argument-principle count), a golden-section optimum on it, a bisection on \
it, or the closed-form forced response of docs/model.md §6. Modes are labelled by the \
amplitude-ratio rule (docs/model.md §5): the damper mode (the dissertation's \"mode 1,2\" or \
\"mode 0\") is the root with the largest TMD-to-cable amplitude ratio.

When a number agrees. A computed value agrees when it rounds to the printed one: it lies \
within half a unit of the last digit the dissertation prints (the tolerance column). A few \
numbers the text gives as \"about\" carry a stated, wider tolerance. A disagreement is \
reported, never hidden: the note says why, and where the dissertation is wrong or \
ambiguous the other reading is an item of its own.";

/// Known problems of the dissertation, and the reading the report follows.
const PROBLEMS: &str = "\
- **6.27 % vs 6.39 %** (§5.5.1 against Table 5-4): the same case (mid-span, μ = 0.05, ν = 1, \
η = 0.1) is quoted twice; the computed 6.394 % reproduces the table, not the text.
- **The T typo** (Eqs. 5-32, 5-33): the stiffness substitutes T = 3.017e6 N for Table 5-6's \
5.017e6 N. Both readings are items; Eq. (8-16) prints the correct 10 648.2 N/m.
- **Chapter 8's factor 2**: ξ is printed as C_v/(2mLω0), but §8.5.1's design range \
(r1·ξ = 0.032–0.32) reproduces only as ξ = C_v/(mLω0); its optimum, read off the figure, \
lies 18 % above that reading's exact optimum. Both readings are items. The figures plot the \
printed definition.
- **Table 8-1**: the reduction ratios come out lower than printed with the forced-response \
model that reproduces §6.5 (docs/model.md §8).
- **Coarse-grid optima**: Tables 5-2, 5-3 and 5-5 print the best of a few computed cases \
(Table 5-2's footnote says so). Each such entry has three items: ζ at the printed optimum, \
the true maximum, and where the true maximum lies.
- **Mode labelling**: near a tuned mode the two roots share the damping. Chapters 7–8 \
define the damper mode by the amplitude ratio, and so does this report, except where a \
table follows a branch: Tables 5-2 and 5-3 reproduce only as the root that was mode n at \
the basic set (K/K0 = 1) followed by continuation (6.94 % at K/K0 = 1.23; the \
amplitude-ratio label gives 1.98 % there, because past the tuning that root is the one with \
the larger amplitude ratio). Both readings are items, and Figs. 5-5, 5-6 and 5-10 draw the \
followed branches dashed. Fig. 5-14's text asks for ζ1 = 1 % with the damper tuned to \
mode 2 and a legend without mode 2: both readings are items.
- **Fig. 5-7's fixed C**: the figure keeps the damping coefficient fixed without saying at \
which value; read as the basic set's, its curve passes through Table 5-4's 6.39 % at \
μ = 0.05, which no curve peaking at the printed 5.93 % can.
- **Fig. 7-3(b)'s cable**: the dissertation does not print the cable's properties; the \
inclination is applied as λ² ∝ cos²θ at fixed chord tension, from the λ² of chapter 8's \
T = 1 075 N cable (39.88) at the basic 11.27°.";

/// The tables and passages whose numbers a figure's curves carry, beyond the items named
/// after the figure itself.
fn related(figure: &str) -> &'static [&'static str] {
    match figure {
        "Fig. 5-5" | "Fig. 5-6" => &["Table 5-2"],
        "Fig. 5-9" => &["Table 5-5 first"],
        "Fig. 5-10" => &["Table 5-3"],
        "Fig. 5-11" => &["Table 5-4"],
        "Fig. 5-12" => &["Table 5-5 second"],
        "Fig. 5-13" | "Fig. 5-14" => &["§5.6", "Table 5-6"],
        "Fig. 6-3" => &["§6.5"],
        "Fig. 8-2(a)" => &["§8.5.1"],
        "Fig. 8-5(a)" => &["§8.5.2"],
        "Fig. 8-6(a)" | "Fig. 8-6(b)" => &["Table 8-1"],
        _ => &[],
    }
}

/// How many items a figure panel's numbers have, and how many agree.
fn compared(figure: &str, items: &[Item]) -> (usize, usize) {
    let mine = |i: &&Item| {
        i.id == figure
            || i.id.starts_with(&format!("{figure} "))
            || related(figure).iter().any(|r| i.id.starts_with(r))
    };
    let all: Vec<&Item> = items.iter().filter(mine).collect();
    (all.len(), all.iter().filter(|i| i.agrees).count())
}

/// `report.md`.
pub fn report_md(r: &Reproduction, facts: &ReportFacts) -> String {
    let mut out = String::new();
    let agree = r.items.iter().filter(|i| i.agrees).count();
    let _ = writeln!(out, "# The dissertation regenerated\n");
    let _ = writeln!(out, "{INTRODUCTION}\n");
    let _ = writeln!(
        out,
        "This run: {} figure panels, {} compared numbers of which {} agree; {} points swept on \
{} in {:.2} s, {} verified solves and forced responses in {:.2} s; {:.1} s in all.\n",
        r.plots.len(),
        r.items.len(),
        agree,
        r.points,
        facts.backend,
        r.sweep_seconds,
        r.solves,
        r.solve_seconds,
        facts.seconds
    );
    let _ = writeln!(
        out,
        "## Where the dissertation is wrong or ambiguous\n\n{PROBLEMS}\n"
    );
    let _ = writeln!(out, "## Index of figures\n");
    let _ = writeln!(
        out,
        "| figure | what it shows | files | printed numbers compared (agree) |\n|---|---|---|---|"
    );
    for p in &r.plots {
        let (n, agree) = compared(&p.figure, &r.items);
        let numbers = if n == 0 {
            "none: the text describes it qualitatively".to_string()
        } else {
            format!("{n} ({agree})")
        };
        let _ = writeln!(
            out,
            "| {} | {} | [svg]({f}.svg), [csv]({f}.csv) | {numbers} |",
            p.figure,
            p.caption.replace('|', "\\|"),
            f = p.file
        );
    }
    let _ = writeln!(out);
    let _ = writeln!(out, "## Parameter sets\n");
    let _ = writeln!(
        out,
        "- **Table 5-1** (chapter 5, taut): l1/L = 0.5, K/K0 = 1 (ν = 1), M/(Lm) = 0.05, \
ξ = η = 0.1, ρ = 1/ν = 1; ranges l1/L 0.05–0.5, K/K0 0.01–100, μ 0.01–0.20, ξ 0.01–2, \
ρ 0.1–10."
    );
    let _ = writeln!(
        out,
        "- **Table 7-1** (chapter 7): λ² = 0.012, θ = 11.27°, r1 = 0.25, r_m = 0.02, \
ρ = ω_d/ω0 = 1, η = 0.1; ranges λ² 0.0004–68, θ 0–60°, r1 0.01–0.5, r_m 0.008–0.20, \
ρ 0.1–5, η 0.01–1."
    );
    let _ = writeln!(
        out,
        "- **Tables 5-6 and 8-2** (the example cable): m = 114.09 kg/m, L = 93 m, \
T = 5.017e6 N, ρ_air = 1.29 kg/m³, D = 0.225 m, ω0 = 7.08 rad/s.\n"
    );
    let _ = writeln!(out, "## Compared numbers\n");
    let _ = writeln!(
        out,
        "| item | quantity | source | published | computed | difference | agrees | note |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|");
    for i in &r.items {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            i.id,
            i.quantity,
            i.source,
            i.printed,
            shown(i.computed, &i.printed),
            shown(i.computed - i.published, &i.printed),
            if i.agrees { "yes" } else { "**no**" },
            i.note.replace('|', "\\|")
        );
    }
    let _ = writeln!(out, "\n## Figures\n");
    for p in &r.plots {
        let _ = writeln!(
            out,
            "### {}\n\n{}. Data: [{f}.csv]({f}.csv).\n\n![{}]({f}.svg)\n",
            p.figure,
            p.caption,
            p.figure,
            f = p.file
        );
    }
    out
}

/// Every file of a reproduction.
pub fn reproduce_files(
    r: &Reproduction,
    facts: &ReportFacts,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let mut files = Vec::new();
    for p in &r.plots {
        files.push((format!("{}.csv", p.file), plot_csv(p).into_bytes()));
        let svg = render_svg(&plot_figure(p)).map_err(|e| format!("{}: {e}", p.figure))?;
        files.push((format!("{}.svg", p.file), svg.into_bytes()));
    }
    files.push(("items.csv".into(), items_csv(&r.items).into_bytes()));
    files.push(("report.md".into(), report_md(r, facts).into_bytes()));
    Ok(files)
}

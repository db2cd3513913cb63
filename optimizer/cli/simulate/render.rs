//! What `simulate` writes: the JSON document, the files under `--out` (histories, SVGs, a
//! batch's table) and the summary.

use crate::case::Case;
use crate::cli::args::SimulateArgs;
use crate::cli::error::CliError;
use crate::cli::output::{Table, write_json};
use crate::export::plots::{Figure, Series, Style, render_svg};
use crate::refine::Design;
use crate::simulate::plan::Plan;
use crate::simulate::{DecayPoint, Excitation, PreparedPlant, Run, Setup};
use std::io::Write;
use std::process::ExitCode;

/// The document, the files under `--out` and the summary (or the JSON) of the runs.
pub(super) fn render(
    a: &SimulateArgs,
    out: &mut dyn Write,
    staged: Option<crate::export::write::OutputDir>,
    plan: &Plan,
    runs: &[Run],
) -> Result<ExitCode, CliError> {
    let setup = &plan.batch[0].setup;
    let prep0 = &plan.prep0;
    let mut doc = document(&plan.case, &plan.design, prep0, setup, runs, &plan.warnings);
    if let Some(l) = &plan.list {
        doc.device.index = Some(l.element);
        let length_m = prep0.plant.cable.length_m;
        doc.beside = Some(
            prep0
                .plant
                .passive
                .iter()
                .map(|p| BesideDoc {
                    position: p.position,
                    position_m: p.position * length_m,
                    linear: p.kind,
                })
                .collect(),
        );
    }
    if let Some(staged) = staged {
        let mut files = files(&doc, runs, setup, a.batch)?;
        if a.batch {
            files.push(("batch.csv".to_string(), batch_csv(runs).into_bytes()));
        }
        staged
            .write(&files, &crate::cli::output::command_line())
            .map_err(CliError::output("--out"))?;
    }
    if a.json {
        write_json(out, &doc)?;
        return Ok(ExitCode::SUCCESS);
    }
    if a.batch {
        batch_table(out, &plan.case, setup, runs)?;
    } else {
        table(out, &plan.case, setup, runs)?;
    }
    for w in &plan.warnings {
        writeln!(out, "warning: {w}")?;
    }
    Ok(ExitCode::SUCCESS)
}

/// A batch's runs, one row each.
pub(super) fn batch_rows(runs: &[Run]) -> Vec<[String; 11]> {
    let opt = |x: Option<f64>, scale: f64| x.map_or(String::new(), |v| format!("{}", v * scale));
    runs.iter()
        .map(|r| {
            let p = r.batch.unwrap_or_default();
            let first = r.decay.as_ref().and_then(|d| d.first()).map(|d| d.zeta);
            [
                r.control.clone(),
                opt(p.amplitude_m, 1.0),
                opt(p.force_n, 1.0),
                format!("{}", p.current_a),
                p.seed.map_or(String::new(), |s| s.to_string()),
                format!("{:.6e}", r.sigma_disp_m),
                format!("{:.6e}", r.midspan_peak_m),
                format!("{:.6e}", r.rms_force_n),
                format!("{:.6e}", r.peak_force_n),
                format!("{:.6e}", r.max_stroke_m),
                first.map_or(String::new(), |z| format!("{z:.6e}")),
            ]
        })
        .collect()
}

pub(super) const BATCH_COLUMNS: [&str; 11] = [
    "control",
    "amplitude_m",
    "force_n",
    "current_a",
    "seed",
    "sigma_disp_m",
    "midspan_peak_m",
    "rms_force_n",
    "peak_force_n",
    "max_stroke_m",
    "first_decay_zeta",
];

pub(super) fn batch_csv(runs: &[Run]) -> String {
    let mut s = BATCH_COLUMNS.join(",");
    s.push('\n');
    for row in batch_rows(runs) {
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

pub(super) fn batch_table(
    out: &mut dyn Write,
    case: &Case,
    setup: &Setup,
    runs: &[Run],
) -> std::io::Result<()> {
    writeln!(
        out,
        "case {}: a batch of {} {} runs of {} s",
        case.file.name,
        runs.len(),
        setup.excitation.key(),
        setup.duration_s
    )?;
    let load = if matches!(setup.excitation, Excitation::FreeDecay { .. }) {
        "amplitude (mm)"
    } else {
        "force (N)"
    };
    let mut t = Table::new([
        "control",
        load,
        "current (A)",
        "seed",
        "sigma_disp (mm)",
        "mid-span peak (mm)",
        "F_rms (N)",
        "F_max (N)",
        "stroke (mm)",
        "first decay zeta (%)",
    ])
    .left_aligned(1);
    for r in runs {
        let p = r.batch.unwrap_or_default();
        t.push([
            r.control.clone(),
            p.amplitude_m
                .map(|x| format!("{:.2}", 1e3 * x))
                .or(p.force_n.map(|f| format!("{f}")))
                .unwrap_or_default(),
            format!("{}", p.current_a),
            p.seed.map_or(String::new(), |s| s.to_string()),
            format!("{:.4}", 1e3 * r.sigma_disp_m),
            format!("{:.3}", 1e3 * r.midspan_peak_m),
            format!("{:.2}", r.rms_force_n),
            format!("{:.2}", r.peak_force_n),
            format!("{:.2}", 1e3 * r.max_stroke_m),
            r.decay
                .as_ref()
                .and_then(|d| d.first())
                .map_or(String::new(), |d| format!("{:.3}", 100.0 * d.zeta)),
        ]);
    }
    t.write(out)
}

/// `simulate`'s document (simulate.json, `--json`).
#[derive(serde::Serialize)]
pub(super) struct SimulateDoc<'a> {
    /// The cable and its Galerkin model.
    cable: CableDoc,
    /// The device that carries the element.
    device: DeviceDoc,
    /// The runs.
    runs: &'a [Run],
    /// What the numbers need said beside them.
    warnings: &'a [String],
    /// A device list's other devices, linear beside the element's.
    #[serde(skip_serializing_if = "Option::is_none")]
    beside: Option<Vec<BesideDoc>>,
}

/// The cable of [`SimulateDoc`].
#[derive(serde::Serialize)]
struct CableDoc {
    length_m: Option<f64>,
    mass_per_m: Option<f64>,
    tension_n: Option<f64>,
    lambda2: f64,
    omega0_rad_s: f64,
    galerkin_coordinates: usize,
    sines: usize,
    cable_damping_ratio: f64,
}

/// The element's device of [`SimulateDoc`].
#[derive(serde::Serialize)]
struct DeviceDoc {
    kind: &'static str,
    position: f64,
    mount: MountDoc,
    element: &'static str,
    design_damping_n_s_per_m: f64,
    /// Its index in a device list.
    #[serde(skip_serializing_if = "Option::is_none")]
    index: Option<usize>,
}

/// How the element is mounted: on a TMD's mass, or grounded.
#[derive(serde::Serialize)]
#[serde(untagged)]
enum MountDoc {
    Tmd {
        mass_kg: f64,
        stiffness_n_per_m: f64,
    },
    Grounded(&'static str),
}

/// A device beside the element's, linear.
#[derive(serde::Serialize)]
struct BesideDoc {
    position: f64,
    position_m: f64,
    linear: crate::simulate::plant::PassiveKind,
}

pub(super) fn document<'a>(
    case: &Case,
    design: &Design,
    prep: &PreparedPlant,
    setup: &Setup,
    runs: &'a [Run],
    warnings: &'a [String],
) -> SimulateDoc<'a> {
    let cable = case.file.cable.physical();
    SimulateDoc {
        cable: CableDoc {
            length_m: cable.map(|c| c.length_m),
            mass_per_m: cable.map(|c| c.mass_per_m),
            tension_n: cable.map(|c| c.tension_n),
            lambda2: prep.plant.cable.lambda2,
            omega0_rad_s: prep.omega0,
            galerkin_coordinates: prep.plant.cable.len(),
            sines: setup.sines,
            cable_damping_ratio: setup.cable_damping_ratio,
        },
        device: DeviceDoc {
            kind: design.kind().key(),
            position: design.position,
            mount: match prep.plant.mount {
                crate::simulate::plant::Mount::Tmd {
                    mass_kg,
                    stiffness_n_per_m,
                } => MountDoc::Tmd {
                    mass_kg,
                    stiffness_n_per_m,
                },
                crate::simulate::plant::Mount::Grounded => MountDoc::Grounded("grounded"),
            },
            element: prep.plant.element.model.key(),
            design_damping_n_s_per_m: prep.design_coef,
            index: None,
        },
        runs,
        warnings,
        beside: None,
    }
}

pub(super) fn csv(r: &Run) -> String {
    let mut s = String::from("time_s,load_point_m,midspan_m,stroke_m,force_n,current_a\n");
    if let Some(h) = &r.histories {
        for i in 0..h.time_s.len() {
            s.push_str(&format!(
                "{},{},{},{},{},{}\n",
                h.time_s[i],
                h.load_point_m[i],
                h.midspan_m[i],
                h.stroke_m[i],
                h.force_n[i],
                h.current_a[i]
            ));
        }
    }
    s
}

pub(super) fn files(
    doc: &SimulateDoc,
    runs: &[Run],
    setup: &Setup,
    batch: bool,
) -> Result<Vec<(String, Vec<u8>)>, CliError> {
    let mut files = vec![(
        "simulate.json".to_string(),
        serde_json::to_vec_pretty(doc).expect("JSON serialises"),
    )];
    let mut history = Figure::new(
        "Displacement at the load point (free decay: the antinode)",
        "t (s)",
        "v (m)",
    );
    for (i, r) in runs.iter().enumerate().filter(|_| !batch) {
        files.push((format!("history-{}.csv", i + 1), csv(r).into_bytes()));
        if let Some(h) = &r.histories {
            let step = (h.time_s.len() / 4000).max(1);
            history.series.push(Series::new(
                r.control.clone(),
                h.time_s
                    .iter()
                    .zip(&h.load_point_m)
                    .step_by(step)
                    .map(|(t, v)| (*t, *v))
                    .collect(),
                Style::Line,
            ));
        }
    }
    let mut figures = Vec::new();
    if !batch {
        figures.push(("time-history.svg", history));
    }
    if matches!(setup.excitation, Excitation::SteppedSine { .. }) {
        let mut frf = Figure::new(
            "Stepped sine: steady amplitude at the load point",
            "f (Hz)",
            "v (mm)",
        );
        for r in runs {
            if let Some(steps) = &r.stepped {
                frf.series.push(Series::new(
                    r.control.clone(),
                    steps
                        .iter()
                        .map(|s| (s.freq_hz, 1e3 * s.load_point_m))
                        .collect(),
                    Style::Line,
                ));
            }
        }
        figures.push(("stepped-sine.svg", frf));
    }
    if matches!(setup.excitation, Excitation::FreeDecay { .. }) {
        let mut zeta = Figure::new(
            "Damping against amplitude: free decay and prediction",
            "antinode amplitude (m)",
            "ζ (%)",
        );
        zeta.log_x = true;
        for r in runs {
            if let Some(d) = &r.decay {
                zeta.series.push(Series::new(
                    format!("{} (decay)", r.control),
                    d.iter().map(|p| (p.amplitude_m, 100.0 * p.zeta)).collect(),
                    Style::Circles,
                ));
            }
            if let Some(p) = &r.predicted {
                zeta.series.push(Series::new(
                    format!("{} (predicted)", r.control),
                    p.iter().map(|p| (p.amplitude_m, 100.0 * p.zeta)).collect(),
                    Style::Line,
                ));
            }
            if let Some(p) = &r.predicted_first_harmonic {
                zeta.series.push(Series::new(
                    format!("{} (first harmonic)", r.control),
                    p.iter().map(|p| (p.amplitude_m, 100.0 * p.zeta)).collect(),
                    Style::Dashed,
                ));
            }
        }
        figures.push(("zeta-amplitude.svg", zeta));
    }
    for (name, fig) in figures {
        // A figure without a point (a free decay too short for two cycles) is left out with a
        // note, as `run` leaves out its plots.
        let points = fig
            .series
            .iter()
            .flat_map(|s| &s.points)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .count();
        if points == 0 {
            eprintln!("simulate: {name} left out: nothing to plot (a run too short for its data)");
            continue;
        }
        let svg = render_svg(&fig)
            .map_err(|e| CliError::Other(anyhow::anyhow!("plotting {name}: {e}")))?;
        files.push((name.to_string(), svg.into_bytes()));
    }
    Ok(files)
}

pub(super) fn table(
    out: &mut dyn Write,
    case: &Case,
    setup: &Setup,
    runs: &[Run],
) -> std::io::Result<()> {
    writeln!(
        out,
        "case {}: {} for {} s (Table 3-1 layout)",
        case.file.name,
        setup.excitation.key(),
        setup.duration_s
    )?;
    let mut t = Table::new([
        "control",
        "sigma_disp (mm)",
        "peak disp (mm)",
        "F_rms (N)",
        "F_max (N)",
        "stroke (mm)",
        "energy (J)",
        "balance",
    ])
    .left_aligned(1);
    for r in runs {
        t.push([
            r.control.clone(),
            format!("{:.4}", 1e3 * r.sigma_disp_m),
            format!("{:.3}", 1e3 * r.peak_disp_m),
            format!("{:.2}", r.rms_force_n),
            format!("{:.2}", r.peak_force_n),
            format!("{:.2}", 1e3 * r.max_stroke_m),
            format!("{:.4e}", r.energy_dissipated_j),
            format!("{:.1e}", r.energy_balance),
        ]);
    }
    t.write(out)?;
    for r in runs {
        if let Some(steps) = &r.stepped {
            let line: Vec<String> = steps
                .iter()
                .map(|s| format!("{:.3} Hz {:.3} mm", s.freq_hz, 1e3 * s.load_point_m))
                .collect();
            writeln!(
                out,
                "{}: steady amplitude at the load point per step: {}",
                r.control,
                line.join(", ")
            )?;
        }
    }
    for r in runs {
        if let (Some(d), Some(p)) = (&r.decay, &r.predicted) {
            let show = |v: &[DecayPoint]| {
                v.iter()
                    .step_by((v.len() / 6).max(1))
                    .map(|p| format!("{:.3} m {:.3} %", p.amplitude_m, 100.0 * p.zeta))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            writeln!(
                out,
                "{}: decay {}\n  predicted {}",
                r.control,
                show(d),
                show(p)
            )?;
        }
    }
    Ok(())
}

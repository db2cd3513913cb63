//! `cabledamp run`: optimise a damper for a case file and report it.

use super::args::{BackendChoice, RunArgs};
use super::backend::select_for;
use super::error::CliError;
use super::output::{Table, clean, command_line, fixed, write_json};
use super::progress::Progress;
use crate::case::bridge::parse_cables_with;
use crate::case::devices::ListCase;
use crate::case::{BackendPreference, CableCase, Case, Form, parse_form};
use crate::export::list::{list_design_curves, list_spec_md};
use crate::export::result::ResultKind;
use crate::export::sheet::schedule_json;
use crate::export::spec::list::{ListSpec, list_csv, list_spec};
use crate::export::{
    BridgeResultDoc, Device, RESULT_FORMAT, ResultDoc, SpecError, SweepSummary, physical,
    result_doc, specification,
};
use crate::model::ObjectiveKind;
use crate::refine::list::ListResult;
use crate::refine::{
    CaseResult, DeviceDesign, RefineObserver, RunObserver, nominal_scenario, run_case, run_cases,
    sweep_evaluations,
};
use crate::sweep::SweepObserver;
use std::io::Write;
use std::process::ExitCode;

/// The built-in default case (the dissertation's example cable, first-mode TMD at mid-span).
pub const DEFAULT_CASE: &str = crate::case::EXAMPLE_CASE;

/// Progress of both stages on one bar.
struct Bars {
    bar: Progress,
}

impl SweepObserver for Bars {
    fn progress(&self, done: u64, _total: u64) {
        self.bar.set(done);
    }
}
impl RefineObserver for Bars {
    fn iteration(&self, _candidate: usize, _iteration: usize) {
        self.bar.tick();
    }
}
impl RunObserver for Bars {
    fn stage(&self, name: &str, total: u64) {
        self.bar.restart(total, name);
    }
}

fn backend_choice(arg: Option<BackendChoice>, case: &Case) -> BackendChoice {
    choice_for(arg, case.file.backend)
}

/// The flag's backend, else the case file's preference.
fn choice_for(arg: Option<BackendChoice>, preference: BackendPreference) -> BackendChoice {
    arg.unwrap_or(match preference {
        BackendPreference::Auto => BackendChoice::Auto,
        BackendPreference::Gpu => BackendChoice::Gpu,
        BackendPreference::Cpu => BackendChoice::Cpu,
    })
}

fn write_summary(out: &mut dyn Write, case: &Case, r: &CaseResult) -> std::io::Result<()> {
    writeln!(
        out,
        "case {}{}",
        case.file.name,
        case.file
            .description
            .as_ref()
            .map(|t| format!(": {t}"))
            .unwrap_or_default()
    )?;
    let modes: Vec<String> = case
        .file
        .objective
        .modes
        .iter()
        .map(|m| m.to_string())
        .collect();
    match case.file.objective.kind {
        ObjectiveKind::MinMass => writeln!(
            out,
            "objective: min-mass, every one of modes {} at the requirement: mass ratio {:.5}",
            modes.join(", "),
            r.objective
        )?,
        k => writeln!(
            out,
            "objective: {} over modes {}: {:.4} %",
            k.key(),
            modes.join(", "),
            r.objective * 100.0
        )?,
    }
    write_design(out, case, r)?;
    write_scenarios(out, case, r)?;
    match case.file.requirement {
        Some(q) => writeln!(
            out,
            "requirement: {}ζ ≥ {:.4} % in every listed mode and scenario: {} (margin {:+.4} %)",
            q.scruton.map(|s| format!("Sc ≥ {s}, ")).unwrap_or_default(),
            q.zeta * 100.0,
            if r.requirement_met { "met" } else { "NOT met" },
            r.margin.unwrap_or(0.0) * 100.0
        )?,
        None => writeln!(out, "requirement: none given")?,
    }
    if let Some(doc) = crate::export::result::limits_doc(case, r) {
        write_limits(out, &doc)?;
    }
    writeln!(
        out,
        "sweep: {} points × {} scenario(s) on {} ({}) in {:.2} s, {} failed; best grid point {}",
        r.sweep.points,
        r.scenarios.len(),
        r.sweep.info.backend,
        r.sweep
            .info
            .adapter
            .as_deref()
            .unwrap_or(r.sweep.info.precision.name()),
        r.sweep.seconds,
        r.sweep.failed,
        fixed(r.sweep.best_objective, 6)
    )?;
    let summary = SweepSummary {
        points: r.sweep.points,
        evaluations: r.sweep.evaluations,
        failed: r.sweep.failed,
    };
    if let Some(w) = summary.warning() {
        writeln!(out, "warning: {w}")?;
    }
    let chosen = r.refine.chosen.map(|i| &r.refine.candidates[i]);
    writeln!(
        out,
        "refine: {} candidates in {:.2} s; {}",
        r.refine.candidates.len(),
        r.refine.seconds,
        match chosen {
            Some(c) => format!(
                "best after {} iterations ({:?}): {:.6}",
                c.iterations, c.outcome, r.objective
            ),
            None => "no candidate improved on the grid point".into(),
        }
    )?;
    Ok(())
}

/// The design, nondimensional with its physical values.
fn write_design(out: &mut dyn Write, case: &Case, r: &CaseResult) -> std::io::Result<()> {
    let nominal = nominal_scenario(&r.scenarios);
    let d = &r.evaluation.design;
    let p = physical(case, d, nominal);
    let m = |v: Option<f64>, unit: &str| v.map(|x| format!(" ({x:.4} {unit})")).unwrap_or_default();
    writeln!(out, "design:")?;
    writeln!(
        out,
        "  position        {:.5}{}",
        d.position,
        m(p.map(|p| p.position_m), "m from the anchorage")
    )?;
    match &d.device {
        DeviceDesign::Tmd {
            mass_ratio,
            freq_ratio,
            ..
        } => {
            writeln!(
                out,
                "  mass ratio      {:.5}{}",
                mass_ratio,
                m(p.and_then(|p| p.mass_kg), "kg")
            )?;
            writeln!(
                out,
                "  freq ratio      {:.5}{}",
                freq_ratio,
                m(p.and_then(|p| p.stiffness_n_per_m), "N/m spring")
            )?;
            for (i, sc) in r.scenarios.iter().enumerate() {
                if i == 0 || case.file.adaptive_damping {
                    let label = if case.file.adaptive_damping {
                        format!(" at T×{:.3}", sc.factor)
                    } else {
                        String::new()
                    };
                    let c = physical(case, d, i).map(|p| p.damping_n_s_per_m);
                    writeln!(
                        out,
                        "  damping ratio   {:.5}{}{label}",
                        d.damping_ratio(i),
                        m(c, "N·s/m")
                    )?;
                }
            }
        }
        DeviceDesign::Viscous { viscous_coef } => {
            writeln!(
                out,
                "  viscous coef    {:.5}{}",
                viscous_coef,
                m(p.map(|p| p.damping_n_s_per_m), "N·s/m")
            )?;
        }
    }
    Ok(())
}

/// Each scenario's listed modes against the requirement.
fn write_scenarios(out: &mut dyn Write, case: &Case, r: &CaseResult) -> std::io::Result<()> {
    let nominal = nominal_scenario(&r.scenarios);
    let d = &r.evaluation.design;
    let req = case.file.requirement.map(|r| r.zeta);
    for (i, sc) in r.scenarios.iter().enumerate() {
        let model = match crate::export::result::BendingDoc::new(case, sc.factor, d.position) {
            Some(b) => b.describe(),
            None => format!("λ² = {:.4}", sc.lambda2),
        };
        writeln!(
            out,
            "scenario: tension × {:.3} ({model}){}",
            sc.factor,
            if i == nominal { ", nominal" } else { "" }
        )?;
        let mut table = Table::new(["mode", "f (Hz)", "|S|", "zeta %", "required %", "margin %"]);
        for (k, &mode) in case.file.objective.modes.iter().enumerate() {
            let z = r.evaluation.scenarios[i].zeta[k];
            let s = r.evaluation.scenarios[i].roots[k];
            table.push([
                mode.to_string(),
                fixed(crate::export::result::hz(sc, s.abs()), 4),
                format!("{:.5}", s.abs()),
                format!("{:.4}", clean(z, 1.0) * 100.0),
                fixed(req.map(|q| q * 100.0), 4),
                fixed(req.map(|q| (z - q) * 100.0), 4),
            ]);
        }
        table.write(out)?;
    }
    Ok(())
}

/// The stroke and force limits against the design: the largest value of each, and the
/// limit nearest to binding.
fn write_limits(
    out: &mut dyn Write,
    doc: &crate::export::result::LimitsDoc,
) -> std::io::Result<()> {
    let largest = |f: &dyn Fn(&crate::export::result::MotionDoc) -> Option<f64>| {
        doc.motion.iter().filter_map(f).fold(0.0, f64::max)
    };
    let mut parts = Vec::new();
    if let Some(max) = doc.max_stroke_m {
        parts.push(format!(
            "stroke {:.4} m ≤ {} m",
            largest(&|m| Some(m.stroke_m)),
            crate::case::rules::show(max)
        ));
    }
    if let Some(max) = doc.max_force_n {
        parts.push(format!(
            "force {:.1} N ≤ {} N",
            largest(&|m| m.force_n),
            crate::case::rules::show(max)
        ));
    }
    let binding = doc.binding.as_ref().map_or(String::new(), |b| {
        let state = b.state();
        let how = if b.margin < -1.0 {
            format!(
                "{} times the limit",
                crate::case::rules::approx(1.0 - b.margin)
            )
        } else {
            format!("margin {:+.2} %", b.margin * 100.0)
        };
        format!(
            "; {state}: {} in mode {} of scenario {} ({how})",
            b.quantity.name(),
            b.mode,
            b.scenario
        )
    });
    writeln!(
        out,
        "limits at {} m antinode amplitude: {}: {}{binding}",
        crate::case::rules::show(doc.amplitude_m),
        parts.join(", "),
        if doc.met { "met" } else { "NOT met" }
    )
}

/// The cables a `run` command line names, read once in their form: one for a single-cable
/// case (or the built-in default), many for a whole-bridge case; one-device cases, or device
/// lists.
pub enum Cables {
    /// `[device]` + `[design]`.
    One(Vec<CableCase>),
    /// `[[devices]]`.
    Lists(Vec<CableCase<ListCase>>),
}

/// Reads the case of a `run` command line ([`Cables`]).
pub fn load_cases(path: Option<&std::path::Path>) -> Result<Cables, CliError> {
    let (text, source, dir) = match path {
        Some(p) => (
            crate::case::read_input(p)
                .map_err(|e| CliError::Input(format!("{}: cannot be read: {e}", p.display())))?,
            p.display().to_string(),
            p.parent().unwrap_or(std::path::Path::new(".")),
        ),
        None => (
            DEFAULT_CASE.to_string(),
            "<built-in example-mid-span>".to_string(),
            std::path::Path::new("."),
        ),
    };
    let cables = parse_cables_with(&text, &source, dir, |t, s| {
        parse_form(t, s).and_then(|f| f.to_optimise(s))
    })
    .map_err(|e| CliError::Input(e.to_string()))?;
    let label = |c: &CableCase<Form>| {
        c.id.as_ref()
            .map_or(String::new(), |id| format!(" (cable {id})"))
    };
    let lists = cables
        .iter()
        .filter(|c| matches!(c.case, Form::List(_)))
        .count();
    if lists > 0 && lists < cables.len() {
        let one = cables.iter().find(|c| matches!(c.case, Form::One(_)));
        return Err(CliError::Input(format!(
            "{source}{}: a bridge's cables are all one-device cases or all device lists",
            one.map_or(String::new(), label)
        )));
    }
    if lists > 0 {
        let lists = cables
            .into_iter()
            .map(|c| match c.case {
                Form::List(case) => CableCase {
                    id: c.id,
                    case,
                    text: c.text,
                },
                Form::One(_) => unreachable!("counted"),
            })
            .collect();
        return Ok(Cables::Lists(lists));
    }
    // A design with nothing free is valid input (spec, simulate, modes --system and
    // frf --system take one); only `run` needs something to optimise.
    let mut ones = Vec::with_capacity(cables.len());
    for c in cables {
        let cable = label(&c);
        let Form::One(case) = c.case else {
            unreachable!("counted")
        };
        if case.free().next().is_none() {
            return Err(CliError::Input(format!(
                "{source}{cable}: design: every variable is fixed: `run` optimises, so give at least one [lo, hi] range (a fixed design goes to `spec`, `simulate`, `modes --system` or `frf --system` as it is)"
            )));
        }
        ones.push(CableCase {
            id: c.id,
            case,
            text: c.text,
        });
    }
    Ok(Cables::One(ones))
}

fn write_bridge_summary(
    out: &mut dyn Write,
    cables: &[CableCase],
    results: &[CaseResult],
    shared: bool,
) -> std::io::Result<()> {
    let case = &cables[0].case;
    writeln!(
        out,
        "case {}{}: {} cables",
        case.file.name,
        case.file
            .description
            .as_ref()
            .map(|t| format!(": {t}"))
            .unwrap_or_default(),
        cables.len()
    )?;
    let mut table = Table::new([
        "cable",
        "L (m)",
        "lambda2",
        "xi",
        "x/L",
        "x (m)",
        "mu",
        "C (N·s/m)",
        "objective",
        "margin %",
        "met",
    ]);
    for (c, r) in cables.iter().zip(results) {
        let nominal = nominal_scenario(&r.scenarios);
        let d = &r.evaluation.design;
        let p = physical(&c.case, d, nominal);
        let objective = match c.case.file.objective.kind {
            ObjectiveKind::MinMass => format!("mu {:.5}", r.objective),
            _ => format!("{:.4} %", 100.0 * r.objective),
        };
        table.push([
            c.id.clone().unwrap_or_default(),
            fixed(c.case.file.cable.physical().map(|p| p.length_m), 1),
            // The cable's own λ² (neglected where it bends: the beam is modelled taut).
            format!(
                "{:.4}",
                c.case.file.cable.lambda2_at(r.scenarios[nominal].factor)
            ),
            r.scenarios[nominal]
                .bending
                .map_or("—".into(), |(xi, ends)| {
                    format!("{xi:.0} {}", &ends.name()[..1])
                }),
            format!("{:.4}", d.position),
            fixed(p.map(|p| p.position_m), 2),
            fixed(d.mass_ratio(), 4),
            fixed(p.map(|p| p.damping_n_s_per_m), 1),
            objective,
            fixed(r.margin.map(|m| 100.0 * m), 4),
            if r.requirement_met { "yes" } else { "NO" }.to_string(),
        ]);
    }
    table.write(out)?;
    let first = &results[0];
    writeln!(
        out,
        "sweep: {} points per cable × {} scenario(s) on {}, {} in {:.2} s",
        first.sweep.points,
        first.scenarios.len(),
        first.sweep.info.backend,
        if shared {
            format!("all {} cables in one sweep", cables.len())
        } else {
            "one sweep per cable (their design grids differ)".into()
        },
        if shared {
            first.sweep.seconds
        } else {
            results.iter().map(|r| r.sweep.seconds).sum()
        }
    )?;
    let refine: f64 = results.iter().map(|r| r.refine.seconds).sum();
    let met = results.iter().filter(|r| r.requirement_met).count();
    writeln!(
        out,
        "refine: {:.2} s in all; {met} of {} cables meet the requirement",
        refine,
        results.len()
    )
}

/// Why the GPU kernels do not run a several-device sweep.
pub const NO_GPU_LIST: &str = "the GPU cannot sweep this device list";

/// The sweep and refinement of every cable of a case with `[[devices]]`: the GPU sweeps a
/// device beside a dashpot (`pair_jobs`), every other list, and every list under `auto`
/// below the work the adapter pays off at, the CPU.
fn optimise_lists(
    a: &RunArgs,
    cables: Vec<CableCase<ListCase>>,
    bars: &Bars,
) -> Result<Optimised, CliError> {
    use crate::refine::list::{ListProblem, pair_jobs};
    let choice = choice_for(a.backend, cables[0].case.backend);
    let mut gpu: Option<Box<dyn crate::sweep::SweepBackend>> = None;
    let mut on_gpu = Vec::with_capacity(cables.len());
    let which = |c: &CableCase<ListCase>| {
        c.id.as_ref()
            .map_or(String::new(), |id| format!("cable {id}: "))
    };
    for c in &cables {
        let problem = ListProblem::new(&c.case);
        let use_gpu = match (choice, pair_jobs(&problem)) {
            (BackendChoice::Cpu, _) => false,
            (BackendChoice::Gpu, Err(why)) => {
                return Err(CliError::Input(format!(
                    "--backend gpu: {}{NO_GPU_LIST}: {why}",
                    which(c)
                )));
            }
            (BackendChoice::Auto, Err(why)) => {
                eprintln!(
                    "cabledamp: --backend auto: {}the CPU backend ({NO_GPU_LIST}: {why})",
                    which(c)
                );
                false
            }
            (_, Ok(_)) => {
                if gpu.is_none() {
                    let points = problem.points() * problem.scenarios.len() as u64;
                    let backend = super::backend::select(choice, None, Some(points))?;
                    if backend.info().backend == "gpu" {
                        gpu = Some(backend);
                    }
                }
                gpu.is_some()
            }
        };
        on_gpu.push(use_gpu);
    }
    let mut results = Vec::with_capacity(cables.len());
    for (c, &use_gpu) in cables.iter().zip(&on_gpu) {
        let backend = match gpu.as_mut() {
            Some(b) if use_gpu => Some(b.as_mut() as &mut dyn crate::sweep::SweepBackend),
            _ => None,
        };
        let result = crate::refine::list::run_list(&c.case, backend, bars)
            .map_err(|e| CliError::Other(anyhow::anyhow!("{}{e}", which(c))))?;
        results.push(result);
    }
    Ok(Optimised::Lists { cables, results })
}

/// The sweep and refinement of every cable of a one-device case: one sweep for all cables
/// where their grids agree ([`run_cases`]).
fn optimise_one(a: &RunArgs, cables: Vec<CableCase>, bars: &Bars) -> Result<Optimised, CliError> {
    let cases: Vec<&Case> = cables.iter().map(|c| &c.case).collect();
    let evaluations = sweep_evaluations(&cases);
    let unsupported = cases
        .iter()
        .any(|c| c.file.intrinsic_damping_ratio > 0.0)
        .then_some(crate::sweep::gpu::NO_INTRINSIC);
    let mut backend = select_for(
        backend_choice(a.backend, &cables[0].case),
        None,
        Some(evaluations),
        unsupported,
    )?;
    let (results, shared) = if cables.len() > 1 || cables[0].id.is_some() {
        run_cases(&cases, backend.as_mut(), bars)
            .map_err(|e| CliError::Other(anyhow::anyhow!("{e}")))?
    } else {
        let result = run_case(&cables[0].case, backend.as_mut(), bars)
            .map_err(|e| CliError::Other(anyhow::anyhow!("{e}")))?;
        (vec![result], false)
    };
    Ok(Optimised::One {
        cables,
        results,
        shared,
    })
}

/// Output files, (name, contents).
type Files = Vec<(String, Vec<u8>)>;

/// What `run` optimised: every cable's case and result, one-device cases or device lists.
enum Optimised {
    /// `[device]` + `[design]`, and whether the cables shared one sweep.
    One {
        cables: Vec<CableCase>,
        results: Vec<CaseResult>,
        shared: bool,
    },
    /// `[[devices]]`.
    Lists {
        cables: Vec<CableCase<ListCase>>,
        results: Vec<ListResult>,
    },
}

impl Optimised {
    /// The first cable's case file (a bridge's name and description).
    fn file(&self) -> &crate::case::CheckedFile {
        match self {
            Optimised::One { cables, .. } => &cables[0].case.file,
            Optimised::Lists { cables, .. } => &cables[0].case,
        }
    }

    /// Whether the case is a whole bridge (its cables have ids).
    fn bridge(&self) -> bool {
        let (n, id) = match self {
            Optimised::One { cables, .. } => (cables.len(), cables[0].id.is_some()),
            Optimised::Lists { cables, .. } => (cables.len(), cables[0].id.is_some()),
        };
        n > 1 || id
    }

    /// Each cable's result document.
    fn docs(&self, command: &str) -> Vec<ResultDoc> {
        match self {
            Optimised::One {
                cables, results, ..
            } => cables
                .iter()
                .zip(results)
                .map(|(c, r)| ResultDoc {
                    cable_id: c.id.clone(),
                    ..result_doc(&c.case, &c.text, r, command)
                })
                .collect(),
            Optimised::Lists { cables, results } => cables
                .iter()
                .zip(results)
                .map(|(c, r)| ResultDoc {
                    cable_id: c.id.clone(),
                    ..crate::export::list::list_doc(&c.case, &c.text, r, command)
                })
                .collect(),
        }
    }

    /// Whether every cable meets its requirement (a device list's: its limits too, and
    /// verified): a bridge document's `requirement_met`.
    fn requirement_met(&self) -> bool {
        match self {
            Optimised::One { results, .. } => results.iter().all(|r| r.requirement_met),
            Optimised::Lists { results, .. } => results
                .iter()
                .all(|r| r.requirement_met && r.limits_met && r.verified),
        }
    }

    /// Whether `run` exits 0: every cable meets its requirement and limits.
    fn met(&self) -> bool {
        match self {
            Optimised::One { results, .. } => {
                results.iter().all(|r| r.requirement_met && r.limits_met)
            }
            Optimised::Lists { .. } => self.requirement_met(),
        }
    }

    /// The result document: one cable's, or a whole bridge's of `docs`.
    fn document(&self, mut docs: Vec<ResultDoc>, command: &str) -> serde_json::Value {
        if !self.bridge() {
            return serde_json::to_value(docs.remove(0)).expect("a result document serialises");
        }
        let (kind, shared_sweep) = match self {
            Optimised::One { shared, .. } => (None, Some(*shared)),
            Optimised::Lists { .. } => (Some(ResultKind::SeveralDevices), None),
        };
        serde_json::to_value(BridgeResultDoc {
            format: RESULT_FORMAT,
            case: self.file().name.clone(),
            description: self.file().description.clone(),
            kind,
            command: command.to_string(),
            shared_sweep,
            requirement_met: self.requirement_met(),
            cables: docs,
        })
        .expect("a result document serialises")
    }

    /// The specification's files beside result.json, and its warnings about the element as
    /// it behaves (for the summary too).
    fn spec_files(
        &self,
        docs: &[ResultDoc],
        command: &str,
    ) -> Result<(Files, Vec<String>), CliError> {
        match self {
            Optimised::One {
                cables, results, ..
            } => {
                let devices: Vec<Device> = cables
                    .iter()
                    .zip(results)
                    .map(|(c, r)| Device {
                        id: c.id.clone(),
                        case: &c.case,
                        design: &r.evaluation.design,
                        sweep: Some(SweepSummary {
                            points: r.sweep.points,
                            evaluations: r.sweep.evaluations,
                            failed: r.sweep.failed,
                        }),
                        warnings: Vec::new(),
                    })
                    .collect();
                match specification(&devices, command) {
                    Ok(spec) => {
                        let warnings = spec
                            .specs
                            .iter()
                            .filter_map(|s| crate::export::spec::met_nowhere(&s.amplitude))
                            .collect();
                        Ok((spec.files, warnings))
                    }
                    Err(e @ SpecError::NotPhysical(_)) => {
                        eprintln!("note: no specification written: {e}");
                        Ok((Vec::new(), Vec::new()))
                    }
                    Err(e) => Err(CliError::Other(anyhow::anyhow!("{e}"))),
                }
            }
            Optimised::Lists { cables, results } => {
                let designs: Vec<(&ListCase, &ListResult, &[String])> = cables
                    .iter()
                    .zip(results)
                    .map(|(c, r)| (&c.case, r, &[][..]))
                    .collect();
                Ok((list_spec_files(&designs, docs, self.bridge())?, Vec::new()))
            }
        }
    }

    /// The summary: one cable's, or a bridge's schedule.
    fn summary(&self, out: &mut dyn Write, docs: &[ResultDoc]) -> std::io::Result<()> {
        match (self, self.bridge()) {
            (
                Optimised::One {
                    cables,
                    results,
                    shared,
                },
                true,
            ) => write_bridge_summary(out, cables, results, *shared),
            (
                Optimised::One {
                    cables, results, ..
                },
                false,
            ) => write_summary(out, &cables[0].case, &results[0]),
            (Optimised::Lists { .. }, true) => write!(out, "{}", list_schedule_md(docs)),
            (Optimised::Lists { .. }, false) => write_list_summary(out, &docs[0]),
        }
    }

    /// What `--out DIR` would have written, said where it was not given.
    fn without_out(&self) -> &'static str {
        match self {
            Optimised::One { .. } => {
                "(--out DIR writes result.json and the fabrication specification)"
            }
            Optimised::Lists { .. } => {
                "(--out DIR writes result.json, the specification spec.json, spec.csv, spec.md and each free parameter's design curve)"
            }
        }
    }
}

/// The specification files of a several-device design (one per cable of a bridge, `docs`
/// aligned with `designs`, each with the warnings about its design): spec.json and spec.csv
/// ([`list_spec`]), spec.md (a bridge's schedule first) and each free parameter's design
/// curve, `device-I-PARAM.svg` (a bridge's prefixed with the cable's id). `run` and `spec`
/// write the same.
pub(super) fn list_spec_files(
    designs: &[(&ListCase, &ListResult, &[String])],
    docs: &[ResultDoc],
    bridge: bool,
) -> Result<Vec<(String, Vec<u8>)>, CliError> {
    let specs: Vec<ListSpec> = designs
        .iter()
        .zip(docs)
        .map(|((case, r, warnings), doc)| list_spec(case, r, doc.clone(), warnings.to_vec()))
        .collect();
    let json = if bridge {
        let met = specs
            .iter()
            .all(|s| s.requirement_met && s.limits.as_ref().is_none_or(|l| l.met) && s.verified);
        let head = docs.first().map(|d| (d.case.clone(), d.command.clone()));
        schedule_json(head, met, &specs)
    } else {
        serde_json::to_value(&specs[0]).expect("a specification serialises")
    };
    let mut spec = String::new();
    if bridge {
        spec.push_str(&list_schedule_md(docs));
    }
    for d in docs {
        spec.push_str(&list_spec_md(d));
        spec.push('\n');
    }
    let mut files = vec![
        (
            "spec.json".to_string(),
            serde_json::to_vec_pretty(&json).expect("JSON serialises"),
        ),
        ("spec.csv".to_string(), list_csv(&specs).into_bytes()),
        ("spec.md".to_string(), spec.into_bytes()),
    ];
    for ((case, r, _), doc) in designs.iter().zip(docs) {
        for (name, figure) in list_design_curves(case, r) {
            let name = match &doc.cable_id {
                Some(id) => format!("{id}-{name}"),
                None => name,
            };
            let svg = crate::export::plots::render_svg(&figure)
                .map_err(|e| CliError::Other(anyhow::anyhow!("{name}: {e}")))?;
            files.push((name, svg.into_bytes()));
        }
    }
    Ok(files)
}

/// The schedule of a bridge with device lists: one row per cable, its objective, margin and
/// each device's position and main physical value.
fn list_schedule_md(docs: &[ResultDoc]) -> String {
    let mut table = Table::new([
        "cable",
        "objective",
        "margin %",
        "met",
        "verified",
        "devices",
    ]);
    for d in docs {
        let devices: Vec<String> = d
            .devices
            .iter()
            .map(|dev| {
                let p = dev.physical.as_ref();
                let get = |k: &str| p.and_then(|p| p.get(k)).copied();
                let main = get("mass_kg")
                    .map(|m| format!("{m:.0} kg"))
                    .or(get("inertance_kg").map(|b| format!("b {b:.0} kg")))
                    .or(get("damping_n_s_per_m").map(|c| format!("{c:.3e} N·s/m")))
                    .or(get("stiffness_n_per_m").map(|k| format!("{k:.3e} N/m")))
                    .unwrap_or_default();
                format!(
                    "{} at {} {main}",
                    dev.kind,
                    get("position_m").map_or_else(
                        || format!("{:.4} L", dev.parameters["position"]),
                        |x| format!("{x:.2} m")
                    )
                )
            })
            .collect();
        let objective = if d.objective.kind == crate::model::ObjectiveKind::MinMass {
            format!("mu {:.5}", d.objective.value)
        } else {
            format!("{:.4} %", 100.0 * d.objective.value)
        };
        table.push([
            d.cable_id.clone().unwrap_or_default(),
            objective,
            fixed(d.margin().map(|m| 100.0 * m), 4),
            if d.requirement_met { "yes" } else { "NO" }.to_string(),
            if d.verified == Some(true) {
                "yes"
            } else {
                "NO"
            }
            .to_string(),
            devices.join("; "),
        ]);
    }
    let mut buf = Vec::new();
    table.write(&mut buf).expect("writes to memory");
    format!(
        "{} cables, each with its own device list optimised\n{}\n",
        docs.len(),
        String::from_utf8(buf).expect("UTF-8")
    )
}

fn write_list_summary(out: &mut dyn Write, doc: &ResultDoc) -> std::io::Result<()> {
    writeln!(
        out,
        "case {}{}",
        doc.case,
        doc.description
            .as_ref()
            .map(|t| format!(": {t}"))
            .unwrap_or_default()
    )?;
    let modes: Vec<String> = doc.objective.modes.iter().map(|m| m.to_string()).collect();
    if doc.objective.kind == crate::model::ObjectiveKind::MinMass {
        writeln!(
            out,
            "objective: min-mass, every one of modes {} at the requirement: total TMD mass ratio {:.5}",
            modes.join(", "),
            doc.objective.value
        )?;
    } else {
        writeln!(
            out,
            "objective: {} over modes {}: {:.4} %",
            doc.objective.kind,
            modes.join(", "),
            doc.objective.value * 100.0
        )?;
    }
    writeln!(out, "devices:")?;
    for d in &doc.devices {
        let params: Vec<String> = d
            .parameters
            .iter()
            .map(|(k, v)| format!("{k} {v:.5}{}", if d.free.contains(k) { "*" } else { "" }))
            .collect();
        writeln!(out, "  {} {}: {}", d.index, d.kind, params.join(", "))?;
        if let Some(p) = &d.physical {
            let phys: Vec<String> = p.iter().map(|(k, v)| format!("{k} {v:.4e}")).collect();
            writeln!(out, "      {}", phys.join(", "))?;
        }
    }
    writeln!(out, "  (* chosen by the optimiser)")?;
    for (i, sc) in doc.scenarios.iter().enumerate() {
        writeln!(
            out,
            "scenario {i}: tension × {:.3} ({}){}",
            sc.tension_factor,
            sc.model(),
            if sc.verified { "" } else { ", NOT verified" }
        )?;
        let required = doc.required_zeta();
        let mut table = Table::new(["mode", "f (Hz)", "zeta %", "required %", "margin %"]);
        for t in &sc.target_modes {
            table.push([
                t.number.to_string(),
                fixed(sc.cable_mode(t.number).and_then(|m| m.freq_hz), 4),
                format!("{:.4}", t.zeta * 100.0),
                fixed(required.map(|q| q * 100.0), 4),
                fixed(required.map(|q| (t.zeta - q) * 100.0), 4),
            ]);
        }
        for m in sc.damper_modes() {
            table.push([
                format!("damper (device {})", m.device.unwrap_or(0)),
                fixed(m.freq_hz, 4),
                fixed(m.zeta.map(|z| z * 100.0), 4),
                "—".into(),
                "—".into(),
            ]);
        }
        table.write(out)?;
    }
    writeln!(
        out,
        "verified: {}",
        if doc.verified == Some(true) {
            "yes (argument principle in every scenario)"
        } else {
            "NO: a band's root count did not match"
        }
    )?;
    writeln!(out, "requirement: {}", doc.requirement_text())?;
    if let Some(l) = &doc.limits {
        writeln!(out, "limits: {}", l.every_device_text())?;
    }
    writeln!(
        out,
        "sweep: {} points ({} per axis over {} free parameters) on the {} in {:.2} s, {} failed",
        doc.sweep.points,
        doc.sweep.resolution,
        doc.sweep.axes.as_ref().map_or(0, Vec::len),
        doc.sweep.backend.to_uppercase(),
        doc.sweep.seconds,
        doc.sweep.failed
    )?;
    writeln!(
        out,
        "refine: {} candidates in {:.2} s",
        doc.refine.candidates.len(),
        doc.refine.seconds
    )
}

/// Runs `run`: one pipeline for every case (load → stage the output → optimise each cable
/// → the result document → the specification → the summary), the optimisation one device's
/// or a device list's ([`Optimised`]).
pub fn run(a: &RunArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let cables = load_cases(a.case.as_deref())?;
    // The output directory is checked (and its replacement staged) before the optimisation.
    let staged = super::output::staged_out(a.out.as_deref())?;
    let bars = Bars {
        bar: Progress::new(1, "run", a.quiet),
    };
    let optimised = match cables {
        Cables::One(cables) => optimise_one(a, cables, &bars)?,
        Cables::Lists(cables) => optimise_lists(a, cables, &bars)?,
    };
    bars.bar.finish();
    let command = command_line();
    let docs = optimised.docs(&command);
    let mut written = 0;
    let mut element_warnings = Vec::new();
    let doc = optimised.document(docs.clone(), &command);
    if let Some(staged) = staged {
        let mut files = vec![(
            "result.json".to_string(),
            serde_json::to_vec_pretty(&doc).expect("JSON serialises"),
        )];
        let (spec, warnings) = optimised.spec_files(&docs, &command)?;
        files.extend(spec);
        element_warnings = warnings;
        staged
            .write(&files, &command)
            .map_err(CliError::output("--out"))?;
        written = files.len();
    }
    if a.json {
        write_json(out, &doc)?;
    } else {
        optimised.summary(out, &docs)?;
        for w in &element_warnings {
            writeln!(out, "warning: {w}")?;
        }
        match &a.out {
            Some(dir) => writeln!(out, "wrote {written} files into {}", dir.display())?,
            None => writeln!(out, "{}", optimised.without_out())?,
        }
    }
    Ok(if optimised.met() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

//! `cabledamp run`: optimise a damper for a case file and report it.

mod summary;

use super::args::{BackendChoice, RunArgs};
use super::backend::select_for;
use super::error::CliError;
use super::output::{command_line, write_json};
use super::progress::Progress;
use crate::case::bridge::parse_cables_with;
use crate::case::devices::ListCase;
use crate::case::{BackendPreference, CableCase, Case, Form, parse_form};
use crate::export::list::{list_design_curves, list_spec_md};
use crate::export::result::ResultKind;
use crate::export::sheet::schedule_json;
use crate::export::spec::amplitude::figure as amplitude_figure;
use crate::export::spec::list::{ListSpec, list_csv, list_spec};
use crate::export::{
    BridgeResultDoc, Device, RESULT_FORMAT, ResultDoc, SpecError, SweepSummary, result_doc,
    specification,
};
use crate::refine::list::ListResult;
use crate::refine::{
    CaseResult, RefineObserver, RunObserver, run_case, run_cases, sweep_evaluations,
};
use crate::sweep::SweepObserver;
use std::io::Write;
use std::process::ExitCode;
use summary::{schedule_table, write_bridge_summary, write_summary};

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

    /// Whether every cable meets its requirement (each cable's own `requirement_met`): a
    /// bridge document's `requirement_met`.
    fn requirement_met(&self) -> bool {
        match self {
            Optimised::One { results, .. } => results.iter().all(|r| r.requirement_met),
            Optimised::Lists { results, .. } => results.iter().all(|r| r.requirement_met),
        }
    }

    /// Whether `run` exits 0: every cable meets its requirement and its limits, its modes
    /// verified by the argument principle in every scenario.
    fn met(&self) -> bool {
        self.requirement_met()
            && match self {
                Optimised::One { results, .. } => results
                    .iter()
                    .all(|r| r.limits_met && r.spectra.iter().all(|s| s.verified)),
                Optimised::Lists { results, .. } => {
                    results.iter().all(|r| r.limits_met && r.verified)
                }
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

    /// The summary: one cable's (from its result document, either kind), or a bridge's
    /// schedule.
    fn summary(&self, out: &mut dyn Write, docs: &[ResultDoc]) -> std::io::Result<()> {
        if !self.bridge() {
            return write_summary(out, &docs[0]);
        }
        let files: Vec<&crate::case::CheckedFile> = match self {
            Optimised::One { cables, .. } => cables.iter().map(|c| &c.case.file).collect(),
            Optimised::Lists { cables, .. } => cables.iter().map(|c| &c.case).collect(),
        };
        let cables: Vec<_> = files.into_iter().zip(docs).collect();
        write_bridge_summary(out, &cables)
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
/// curve, `device-I-PARAM.svg`, and the amplitude study's `amplitude-damping.svg` (a
/// bridge's prefixed with the cable's id). `run` and `spec`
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
        let met = specs.iter().all(|s| s.requirement_met);
        let head = docs.first().map(|d| (d.case.clone(), d.command.clone()));
        schedule_json(head, met, &specs)
    } else {
        serde_json::to_value(&specs[0]).expect("a specification serialises")
    };
    let mut spec = String::new();
    if bridge {
        let cables: Vec<_> = designs.iter().map(|d| d.0).zip(docs).collect();
        spec.push_str(&format!(
            "{} cables, each with its own device list optimised\n{}\n",
            docs.len(),
            schedule_table(&cables)
        ));
    }
    for (d, s) in docs.iter().zip(&specs) {
        spec.push_str(&list_spec_md(d, s));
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
    for (((case, r, _), doc), spec) in designs.iter().zip(docs).zip(&specs) {
        let amplitude = spec.amplitude.as_ref().map(|a| {
            (
                "amplitude-damping.svg".to_string(),
                amplitude_figure(&a.study),
            )
        });
        for (name, figure) in list_design_curves(case, r).into_iter().chain(amplitude) {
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

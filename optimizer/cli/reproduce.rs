//! `cabledamp reproduce`: the dissertation's parametric study regenerated.

use super::args::ReproduceArgs;
use super::backend::select;
use super::error::CliError;
use super::output::{command_line, write_json};
use super::progress::Progress;
use crate::export::reproduce::{ReportFacts, reproduce_files};
use crate::study::reproduce::{StudyObserver, reproduce};
use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

struct Bar(Progress);

impl StudyObserver for Bar {
    fn stage(&self, name: &str, total: u64) {
        self.0.restart(total, name);
    }
    fn advance(&self, n: u64) {
        self.0.advance(n);
    }
}

/// Runs `reproduce`.
pub fn run(a: &ReproduceArgs, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let staged = super::output::staged_out(Some(&a.out))?.expect("--out has a default");
    let mut backend = select(a.backend, None, None)?;
    let info = backend.info();
    let started = Instant::now();
    let bar = Bar(Progress::new(1, "reproduce", a.quiet));
    let r = reproduce(backend.as_mut(), &bar)
        .map_err(|e| CliError::Other(anyhow::anyhow!("reproduce: {e}")))?;
    bar.0.finish();
    let seconds = started.elapsed().as_secs_f64();
    let facts = ReportFacts {
        backend: super::backend::describe(&info),
        seconds,
    };
    let files = reproduce_files(&r, &facts)
        .map_err(|e| CliError::Other(anyhow::anyhow!("reproduce: {e}")))?;
    staged
        .write(&files, &command_line())
        .map_err(CliError::output("--out"))?;
    let agree = r.items.iter().filter(|i| i.agrees).count();
    if a.json {
        write_json(
            out,
            &ReproduceReport {
                items: &r.items,
                seconds,
                points: r.points,
                sweep_seconds: r.sweep_seconds,
                solves: r.solves,
                solve_seconds: r.solve_seconds,
                figures: r.plots.len(),
                backend: &facts.backend,
            },
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    writeln!(
        out,
        "reproduce: {} figure panels; {} of {} published numbers agree within the printed precision",
        r.plots.len(),
        agree,
        r.items.len()
    )?;
    writeln!(
        out,
        "sweep: {} points on {} in {:.2} s; items: {} verified solves and forced responses in {:.2} s; {:.2} s in all",
        r.points, facts.backend, r.sweep_seconds, r.solves, r.solve_seconds, seconds
    )?;
    writeln!(
        out,
        "wrote {} files into {} (report.md lists every number and why the others differ)",
        files.len() + 1,
        a.out.display()
    )?;
    Ok(ExitCode::SUCCESS)
}

/// `reproduce --json`: each published number against the computed one, and the run's figures.
#[derive(serde::Serialize)]
struct ReproduceReport<'a> {
    /// The published numbers with the computed ones.
    items: &'a [crate::study::reproduce::Item],
    /// Wall-clock seconds in all.
    seconds: f64,
    /// Points swept.
    points: u64,
    /// Seconds of the sweep.
    sweep_seconds: f64,
    /// Verified solves and forced responses.
    solves: u64,
    /// Their seconds.
    solve_seconds: f64,
    /// Figure panels written.
    figures: usize,
    /// The backend, in words.
    backend: &'a str,
}

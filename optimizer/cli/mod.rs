//! Command-line front end: argument definitions, output style, and one module per command.

mod args;
mod backend;
mod bench;
mod cable;
mod charts;
mod error;
mod frf;
mod identify;
mod identify_mr;
mod modes;
mod output;
mod progress;
mod reproduce;
mod run;
mod simulate;
mod spec;
mod sweep;

pub use args::{Cli, Command};
pub use error::CliError;

use clap::{CommandFactory, FromArgMatches};
use std::process::ExitCode;

/// Entry point of the binary: parse, run, map errors to an exit code (0 success, 1 targets
/// not met, 2 bad input or I/O).
pub fn main() -> ExitCode {
    // clap exits 0 for --help/--version and 2 for usage errors.
    let matches = Cli::command().get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    let given = Given::of(&matches);
    match run(cli, &given) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            e.exit_code()
        }
    }
}

/// Which flags of the subcommand the user wrote (as opposed to defaults): flags that do not
/// apply to the chosen device are refused, not silently ignored.
pub struct Given(Vec<String>);

impl Given {
    /// The flags given on the command line of the parsed subcommand.
    pub fn of(matches: &clap::ArgMatches) -> Self {
        let Some((_, sub)) = matches.subcommand() else {
            return Given(Vec::new());
        };
        Given(
            sub.ids()
                .filter(|id| {
                    sub.value_source(id.as_str()) == Some(clap::parser::ValueSource::CommandLine)
                })
                .map(|id| id.as_str().to_string())
                .collect(),
        )
    }

    /// Whether the flag with this id (the field name) was given.
    pub fn has(&self, id: &str) -> bool {
        self.0.iter().any(|g| g == id)
    }

    /// Refuses each given flag of `ids` with the reason `why`.
    pub fn refuse(&self, ids: &[&str], why: &str) -> Result<(), CliError> {
        match ids.iter().find(|id| self.has(id)) {
            Some(id) => Err(CliError::Input(format!(
                "--{}: {why}; leave it out",
                id.replace('_', "-")
            ))),
            None => Ok(()),
        }
    }
}

/// Runs one parsed command line; `given` says which flags the user wrote.
pub fn run(cli: Cli, given: &Given) -> Result<ExitCode, CliError> {
    let mut stdout = std::io::stdout().lock();
    match cli.command {
        Command::Run(a) => run::run(&a, &mut stdout),
        Command::Modes(a) => modes::run(&a, given, &mut stdout),
        Command::Frf(a) => frf::run(&a, given, &mut stdout),
        Command::Cable(a) => cable::run(&a, &mut stdout),
        Command::Spec(a) => spec::run(&a, &mut stdout),
        Command::Sweep(a) => sweep::run(&a, given, &mut stdout),
        Command::Simulate(a) => simulate::run(&a, given, &mut stdout),
        Command::Bench(a) => bench::run(&a, &mut stdout),
        Command::Charts(a) => charts::run(&a, given, &mut stdout),
        Command::Reproduce(a) => reproduce::run(&a, &mut stdout),
        Command::Identify(c) => identify::run(&c, &mut stdout),
    }
}

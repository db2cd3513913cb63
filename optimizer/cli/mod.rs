//! Command-line front end: argument definitions, output style, and one module per command.

mod args;
mod backend;
mod bench;
mod cable;
mod error;
mod frf;
mod modes;
mod output;
mod progress;
mod run;
mod spec;
mod sweep;

pub use args::{Cli, Command};
pub use error::CliError;

use clap::Parser;
use std::process::ExitCode;

/// Entry point of the binary: parse, run, map errors to an exit code (0 success, 1 targets
/// not met, 2 bad input or I/O).
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // clap exits 0 for --help/--version and 2 for usage errors.
            e.exit();
        }
    };
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            e.exit_code()
        }
    }
}

/// Runs one parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode, CliError> {
    let mut stdout = std::io::stdout().lock();
    match cli.command {
        Command::Run(a) => run::run(&a, &mut stdout),
        Command::Modes(a) => modes::run(&a, &mut stdout),
        Command::Frf(a) => frf::run(&a, &mut stdout),
        Command::Cable(a) => cable::run(&a, &mut stdout),
        Command::Spec(a) => spec::run(&a, &mut stdout),
        Command::Sweep(a) => sweep::run(&a, &mut stdout),
        Command::Bench(a) => bench::run(&a, &mut stdout),
    }
}

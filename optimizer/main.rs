//! The `cabledamp` command: parse, run, map errors to an exit code.

fn main() -> std::process::ExitCode {
    cabledamp::cli::main()
}

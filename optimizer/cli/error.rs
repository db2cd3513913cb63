//! Errors at the command-line edge and their exit codes.

use std::process::ExitCode;

/// What can end a command unsuccessfully.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input: a flag, a case file, a value out of range (exit code 2).
    #[error("{0}")]
    Input(String),
    /// Reading or writing files or streams failed (exit code 2).
    #[error("{context}: {source}")]
    Io {
        /// What was being done.
        context: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An output file or directory could not be written (exit code 2).
    #[error("{flag} {source}")]
    Output {
        /// The flag that named it.
        flag: &'static str,
        /// What went wrong, with the path.
        source: crate::export::write::OutputError,
    },
    /// A computation could not be carried out (exit code 2).
    #[error(transparent)]
    Other(#[from] anyhow::Error),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> ExitCode {
        ExitCode::from(2)
    }

    /// An output error of the file `flag` named.
    pub fn output(flag: &'static str) -> impl FnOnce(crate::export::write::OutputError) -> Self {
        move |source| CliError::Output { flag, source }
    }

    /// An I/O error with context.
    pub fn io(context: impl Into<String>, source: std::io::Error) -> Self {
        CliError::Io {
            context: context.into(),
            source,
        }
    }
}

impl From<std::io::Error> for CliError {
    fn from(source: std::io::Error) -> Self {
        CliError::io("writing the output", source)
    }
}

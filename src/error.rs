//! The harness's error type.

use std::path::PathBuf;

/// Why the harness could not do what it was asked. Every variant names the file involved.
///
/// Underlying errors are part of the message (fields named `error`, not `source`), so a
/// report that prints the error chain does not say the same thing twice.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RallyError {
    /// A file could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        error: std::io::Error,
    },
    /// A scenario or model file did not parse or match its schema.
    #[error("{path}:{line}:{column}: {message}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A value in a file parsed but is not acceptable.
    #[error("{path}:{line}:{column}: field `{field}`: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Dotted path of the field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A track file is bad.
    #[error(transparent)]
    Track(#[from] tracks::TrackError),
    /// The simulator rejected its settings.
    #[error("{path}: {error}")]
    Sim {
        /// The scenario.
        path: PathBuf,
        /// The simulator's error.
        error: sim::SimError,
    },
    /// The controller rejected its settings.
    #[error("{path}: {error}")]
    Controller {
        /// The scenario.
        path: PathBuf,
        /// The controller's error.
        error: stack::MppiError,
    },
    /// An output could not be encoded.
    #[error("{path}: {message}")]
    Output {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

impl RallyError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, error: std::io::Error) -> Self {
        RallyError::Io {
            path: path.into(),
            error,
        }
    }

    /// A serde_yaml error on `path`, with its line and column.
    pub fn yaml(path: impl Into<PathBuf>, e: &serde_yaml::Error) -> Self {
        let (line, column) = e
            .location()
            .map(|l| (l.line(), l.column()))
            .unwrap_or((1, 1));
        RallyError::Syntax {
            path: path.into(),
            line,
            column,
            message: e.to_string(),
        }
    }

    /// An invalid field of the YAML file `text` read from `path`.
    pub fn invalid(
        path: impl Into<PathBuf>,
        text: &str,
        field: &str,
        message: impl Into<String>,
    ) -> Self {
        let (line, column) = tracks::yaml::locate(text, field);
        RallyError::Invalid {
            path: path.into(),
            line,
            column,
            field: field.to_owned(),
            message: message.into(),
        }
    }
}

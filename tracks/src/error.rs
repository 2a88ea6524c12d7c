use crate::yaml;
use std::path::PathBuf;

/// Why one of the project's YAML files (a track, a scenario, a model) could not be used: it
/// could not be read, did not match its schema, or holds an unacceptable value. Every variant
/// names the file; the last two also the line and column.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// The file could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error (part of the message, so a printed error chain says it once).
        error: std::io::Error,
    },
    /// The YAML did not parse or did not match the schema (unknown field, wrong type).
    #[error("{path}:{line}:{column}: {message}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What serde said.
        message: String,
    },
    /// The file parsed but a value is not acceptable.
    #[error("{path}:{line}:{column}: field `{field}`: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// 1-based line of the offending field (best effort: the line of its key or list item).
        line: usize,
        /// 1-based column.
        column: usize,
        /// Dotted path of the field, for example `centreline[3]`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
}

/// Why a track could not be loaded.
pub type TrackError = FileError;

impl FileError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, error: std::io::Error) -> Self {
        FileError::Io {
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
        FileError::Syntax {
            path: path.into(),
            line,
            column,
            message: e.to_string(),
        }
    }

    /// An unacceptable value at the dotted `field` of the YAML `text` read from `path`; the
    /// line and column are found by walking the text along the field's path.
    pub fn invalid(
        path: impl Into<PathBuf>,
        text: &str,
        field: &str,
        message: impl Into<String>,
    ) -> Self {
        let (line, column) = yaml::locate(text, field);
        FileError::Invalid {
            path: path.into(),
            line,
            column,
            field: field.to_owned(),
            message: message.into(),
        }
    }
}

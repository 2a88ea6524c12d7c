use std::path::PathBuf;

/// Why a track could not be loaded.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrackError {
    /// The file could not be read.
    #[error("{path}: cannot read the track file: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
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

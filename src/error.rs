//! The harness's error type.

use std::path::PathBuf;

/// Why the harness could not do what it was asked. Every variant names the file involved.
///
/// Underlying errors are part of the message (fields named `error`, not `source`), so a
/// report that prints the error chain does not say the same thing twice. File errors are the
/// shared [`tracks::FileError`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RallyError {
    /// A track, scenario or model file could not be read, did not match its schema, or holds
    /// an unacceptable value (with line and column).
    #[error(transparent)]
    File(#[from] tracks::FileError),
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
    /// The camera could not be set up or failed to render.
    #[error("{path}: camera: {error}")]
    Camera {
        /// The scenario.
        path: PathBuf,
        /// The camera's error.
        error: sim::camera::CameraError,
    },
    /// The perception network could not be loaded or run.
    #[error("{path}: perception: {error}")]
    Perception {
        /// The scenario.
        path: PathBuf,
        /// The network's error.
        error: stack::perception::PerceptionError,
    },
    /// An output could not be encoded.
    #[error("{path}: {message}")]
    Output {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Sweep shards that cannot be merged as they are.
    #[error("{0}")]
    Merge(String),
    /// A recording cannot be read or replayed as asked.
    #[error("{path}: {message}")]
    Recording {
        /// The recording.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A learned-dynamics file whose names, shapes or values the network cannot take.
    #[error("{path}: `{field}`: {message}")]
    DynamicsFile {
        /// The file.
        path: PathBuf,
        /// The field at fault (`layers[1].weights[3]`).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A run's thread pool could not be started.
    #[error("cannot start the run's threads: {0}")]
    Threads(String),
}

impl RallyError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, error: std::io::Error) -> Self {
        tracks::FileError::io(path, error).into()
    }

    /// A serde_yaml error on `path`, with its line and column.
    pub fn yaml(path: impl Into<PathBuf>, e: &serde_yaml::Error) -> Self {
        tracks::FileError::yaml(path, e).into()
    }

    /// An invalid field of the YAML file `text` read from `path`.
    pub fn invalid(
        path: impl Into<PathBuf>,
        text: &str,
        field: &str,
        message: impl Into<String>,
    ) -> Self {
        tracks::FileError::invalid(path, text, field, message).into()
    }
}

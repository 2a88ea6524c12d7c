//! Perception sources: camera frame (or truth) to local cost map.

mod oracle;
mod source;

pub use oracle::{OracleFile, OraclePerception};
pub use source::PerceptionSource;

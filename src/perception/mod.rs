//! Perception sources: camera frame (or truth) to local cost map.

mod oracle;

pub use oracle::{OracleFile, OraclePerception};

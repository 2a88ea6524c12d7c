//! Planning-model files: an identified single-track model (`.yaml`, a [`ModelFile`]) or a
//! learned network (`.json`, a [`stack::NeuralDynamicsFile`]), chosen by the file's extension.

use crate::identify::ModelFile;
use crate::RallyError;
use stack::dynamics::NeuralDynamicsFile;
use stack::{NeuralDynamics, PlanningModel, SingleTrack};
use std::path::Path;

/// Reads a planning model; every error names the file (and, for a network, the field).
pub fn load_planning_model(path: &Path) -> Result<PlanningModel, RallyError> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("yaml" | "yml") => Ok(PlanningModel::SingleTrack(SingleTrack::new(
            ModelFile::load(path)?.params,
        ))),
        Some("json") => Ok(PlanningModel::Network(Box::new(load_network(path)?))),
        _ => Err(RallyError::Output {
            path: path.to_path_buf(),
            message:
                "a planning model is a single-track model (.yaml) or a learned network (.json)"
                    .into(),
        }),
    }
}

/// Reads a learned-dynamics network file.
pub fn load_network(path: &Path) -> Result<NeuralDynamics, RallyError> {
    let text = std::fs::read_to_string(path).map_err(|e| RallyError::io(path, e))?;
    network_from_json_str(&text, path)
}

/// Parses a learned-dynamics network file's text; `path` names errors.
pub fn network_from_json_str(text: &str, path: &Path) -> Result<NeuralDynamics, RallyError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let file: NeuralDynamicsFile = serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        RallyError::File(tracks::FileError::Syntax {
            path: path.to_path_buf(),
            line: inner.line(),
            column: inner.column(),
            message: if field == "." {
                inner.to_string()
            } else {
                format!("{field}: {inner}")
            },
        })
    })?;
    NeuralDynamics::from_file(&file).map_err(|e| RallyError::DynamicsFile {
        path: path.to_path_buf(),
        field: e.field,
        message: e.message,
    })
}

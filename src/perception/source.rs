//! The perception source a scenario wires into the filter: the oracle or a network.

use super::OraclePerception;
use msgs::CameraFrame;
use sim::TrueState;
use stack::perception::{OnnxPerception, PerceptionError};

/// Where the filter's local cost maps come from.
pub enum PerceptionSource {
    /// The true local map from the true pose, degraded as configured.
    Oracle(OraclePerception),
    /// A network run on camera frames.
    Network(Box<OnnxPerception>),
}

impl PerceptionSource {
    /// The map for this measurement: from the truth (oracle) or from `frame` (network; no
    /// frame, no map).
    pub fn perceive(
        &mut self,
        truth: &TrueState,
        frame: Option<&CameraFrame>,
    ) -> Result<Option<Vec<f32>>, PerceptionError> {
        match self {
            PerceptionSource::Oracle(o) => {
                let p = truth.state.pose;
                Ok(o.perceive([p.x, p.y, p.yaw]))
            }
            PerceptionSource::Network(n) => match frame {
                Some(f) => n.infer(f).map(Some),
                None => Ok(None),
            },
        }
    }

    /// Whether the source needs camera frames.
    pub fn needs_camera(&self) -> bool {
        matches!(self, PerceptionSource::Network(_))
    }
}

//! The perception source a scenario wires into the filter: the oracle or a network.

use super::OraclePerception;
use msgs::{CameraFrame, Pose2};
use stack::perception::{OnnxPerception, PerceptionError};

/// Where the filter's local cost maps come from.
pub enum PerceptionSource {
    /// The true local map from the true pose, degraded as configured.
    Oracle(OraclePerception),
    /// A network run on camera frames.
    Network(Box<OnnxPerception>),
}

impl PerceptionSource {
    /// The map for this measurement: from the true pose at the frame's time (oracle) or from `frame` (network; no
    /// frame, no map).
    pub fn perceive(
        &mut self,
        pose: Pose2,
        frame: Option<&CameraFrame>,
    ) -> Result<Option<Vec<f32>>, PerceptionError> {
        match self {
            PerceptionSource::Oracle(o) => Ok(o.perceive([pose.x, pose.y, pose.yaw])),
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

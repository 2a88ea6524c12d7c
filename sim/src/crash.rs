use serde::{Deserialize, Serialize};

/// What kind of crash happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CrashKind {
    /// The chassis touched a barrier.
    Barrier,
    /// The car rolled over (its up axis tipped below the limit).
    Rollover,
    /// The car left the track area (beyond the barriers).
    OffTrack,
    /// The car stood still for too long although driven.
    Stuck,
}

/// A crash, with when and where it happened.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrashEvent {
    /// What happened.
    pub kind: CrashKind,
    /// Seconds since the start of the run.
    pub time_s: f64,
    /// Track progress where it happened, metres.
    pub s_m: f64,
    /// Lateral offset from the centreline, metres (positive left of the forward direction).
    pub lateral_m: f64,
    /// Map position, metres.
    pub x_m: f64,
    /// Map position, metres.
    pub y_m: f64,
    /// Speed at that moment, m/s.
    pub speed_mps: f64,
}

/// Turns per-step observations into crash events, one per incident: a barrier contact that
/// lasts many steps is one event, and a new one is raised only after the car is clear again.
#[derive(Debug, Clone, Default)]
pub(crate) struct CrashDetector {
    in_contact: bool,
    rolled: bool,
    off_track: bool,
    still_since: Option<f64>,
    stuck: bool,
}

/// The per-step facts the detector needs.
pub(crate) struct CrashInputs {
    pub barrier_contact: bool,
    pub up_z: f64,
    pub outside_barriers: bool,
    pub speed: f64,
    pub driven: bool,
    pub time_s: f64,
}

/// Tilt of the up axis (its world z) below which the car counts as rolled over.
const ROLLOVER_UP_Z: f64 = 0.3;
/// Speed below which the car counts as standing still, m/s.
const STUCK_SPEED: f64 = 0.2;
/// How long the car may stand still while driven before it counts as stuck, s.
const STUCK_AFTER_S: f64 = 3.0;

impl CrashDetector {
    /// The kinds of crash that start at this step.
    pub fn update(&mut self, i: &CrashInputs) -> Vec<CrashKind> {
        let mut out = Vec::new();
        if i.barrier_contact && !self.in_contact {
            out.push(CrashKind::Barrier);
        }
        self.in_contact = i.barrier_contact;
        let rolled = i.up_z < ROLLOVER_UP_Z;
        if rolled && !self.rolled {
            out.push(CrashKind::Rollover);
        }
        self.rolled = rolled;
        if i.outside_barriers && !self.off_track {
            out.push(CrashKind::OffTrack);
        }
        self.off_track = i.outside_barriers;
        if i.speed < STUCK_SPEED && i.driven {
            let since = *self.still_since.get_or_insert(i.time_s);
            if i.time_s - since >= STUCK_AFTER_S && !self.stuck {
                self.stuck = true;
                out.push(CrashKind::Stuck);
            }
        } else {
            self.still_since = None;
            self.stuck = false;
        }
        out
    }
}

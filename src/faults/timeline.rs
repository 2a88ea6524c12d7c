//! Resolved faults and the timeline that starts and ends them.

use super::file::{CorruptMode, KidnapTarget, LatencyStage};
use serde::Serialize;
use sim::camera::CameraFault;

/// What an active fault does, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum FaultAction {
    /// A camera fault (oracle perception honours blackout and frozen only).
    Camera(CameraFault),
    /// IMU bias step.
    ImuBias {
        /// Accelerometer, m/s^2.
        accel: [f64; 3],
        /// Gyro, rad/s.
        gyro: [f64; 3],
    },
    /// Extra IMU noise.
    ImuNoise {
        /// Accelerometer, m/s^2.
        accel_std: f64,
        /// Gyro, rad/s.
        gyro_std: f64,
    },
    /// No IMU samples.
    ImuDropout,
    /// No wheel speeds.
    WheelDropout,
    /// Wheel speeds scaled.
    WheelScale(f64),
    /// A friction patch.
    Mud {
        /// Friction.
        friction: f64,
        /// Start, m past the start line.
        from_m: f64,
        /// End, m past the start line.
        to_m: f64,
    },
    /// A jump of the car or of the estimate.
    Kidnap {
        /// What jumps.
        target: KidnapTarget,
        /// [forward m, left m, yaw deg] in the car's frame.
        offset: [f64; 3],
    },
    /// Extra latency on a stage.
    Latency {
        /// The stage.
        stage: LatencyStage,
        /// Milliseconds.
        ms: f64,
    },
    /// Corrupted perception output.
    CorruptMap {
        /// How.
        mode: CorruptMode,
        /// Noise level or shift in pixels.
        amount: f64,
    },
}

/// When a fault starts: every condition given must hold.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Trigger {
    /// At or after this time, s.
    pub time_s: Option<f64>,
    /// At or past this distance past the start line in the lap, m.
    pub s_m: Option<f64>,
    /// In this lap (1-based) or later.
    pub lap: Option<usize>,
}

impl Trigger {
    /// Whether the trigger holds at time `t` in lap `lap` (1-based), `in_lap_m` past the line.
    pub fn holds(&self, t: f64, lap: usize, in_lap_m: f64) -> bool {
        let time_ok = self.time_s.is_none_or(|ts| t >= ts);
        let place_ok = match (self.lap, self.s_m) {
            (None, None) => true,
            (Some(l), None) => lap >= l,
            (None, Some(s)) => in_lap_m >= s,
            (Some(l), Some(s)) => lap > l || (lap == l && in_lap_m >= s),
        };
        time_ok && place_ok
    }
}

/// A fault resolved from the scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fault {
    /// Its name in reports.
    pub name: String,
    /// What it does.
    pub action: FaultAction,
    /// When it starts.
    pub trigger: Trigger,
    /// How long it lasts (None: to the end; kidnaps are instantaneous).
    pub duration_s: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    Pending,
    Active { since: f64 },
    Done,
}

/// A fault starting or ending.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultEvent {
    /// Index in the scenario's `faults:`.
    pub index: usize,
    /// The fault's name.
    pub name: String,
    /// When it started, s.
    pub start_s: f64,
    /// When it ended, s (None while active or for a fault to the end of the run).
    pub end_s: Option<f64>,
}

/// The faults of a run and their states.
#[derive(Debug, Clone)]
pub struct FaultTimeline {
    faults: Vec<Fault>,
    states: Vec<State>,
    events: Vec<FaultEvent>,
}

impl FaultTimeline {
    /// A timeline of `faults`, none started.
    pub fn new(faults: Vec<Fault>) -> Self {
        let n = faults.len();
        FaultTimeline {
            faults,
            states: vec![State::Pending; n],
            events: Vec::new(),
        }
    }

    /// Whether there are no faults at all.
    pub fn is_empty(&self) -> bool {
        self.faults.is_empty()
    }

    /// Advances to time `t` in lap `lap`, `in_lap_m` past the line; returns the indices of the
    /// faults that started now (kidnaps act once, at their start) and whether anything changed.
    pub fn update(&mut self, t: f64, lap: usize, in_lap_m: f64) -> (Vec<usize>, bool) {
        let mut started = Vec::new();
        let mut changed = false;
        for (i, f) in self.faults.iter().enumerate() {
            match self.states[i] {
                State::Pending if f.trigger.holds(t, lap, in_lap_m) => {
                    let instant = matches!(f.action, FaultAction::Kidnap { .. });
                    self.states[i] = if instant {
                        State::Done
                    } else {
                        State::Active { since: t }
                    };
                    self.events.push(FaultEvent {
                        index: i,
                        name: f.name.clone(),
                        start_s: t,
                        end_s: instant.then_some(t),
                    });
                    started.push(i);
                    changed = true;
                }
                State::Active { since } if f.duration_s.is_some_and(|d| t >= since + d) => {
                    self.states[i] = State::Done;
                    if let Some(e) = self.events.iter_mut().rev().find(|e| e.index == i) {
                        e.end_s = Some(t);
                    }
                    changed = true;
                }
                _ => {}
            }
        }
        (started, changed)
    }

    /// The fault at `index`.
    pub fn fault(&self, index: usize) -> &Fault {
        &self.faults[index]
    }

    /// The actions of the faults active now.
    pub fn active(&self) -> impl Iterator<Item = &FaultAction> {
        self.faults
            .iter()
            .zip(&self.states)
            .filter(|(_, s)| matches!(s, State::Active { .. }))
            .map(|(f, _)| &f.action)
    }

    /// Names of the faults active now, joined by `+` (empty when none).
    pub fn active_names(&self) -> String {
        self.faults
            .iter()
            .zip(&self.states)
            .filter(|(_, s)| matches!(s, State::Active { .. }))
            .map(|(f, _)| f.name.as_str())
            .collect::<Vec<_>>()
            .join("+")
    }

    /// Every start and end so far.
    pub fn events(&self) -> &[FaultEvent] {
        &self.events
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fault(trigger: Trigger, duration_s: Option<f64>) -> Fault {
        Fault {
            name: "f".into(),
            action: FaultAction::ImuDropout,
            trigger,
            duration_s,
        }
    }

    #[test]
    fn triggers_by_time_place_and_lap() {
        let t = Trigger {
            time_s: Some(2.0),
            ..Default::default()
        };
        assert!(!t.holds(1.99, 1, 50.0) && t.holds(2.0, 1, -1.0));
        let p = Trigger {
            s_m: Some(30.0),
            ..Default::default()
        };
        assert!(!p.holds(9.0, 1, 29.9) && p.holds(9.0, 1, 30.0));
        let l = Trigger {
            lap: Some(2),
            s_m: Some(10.0),
            ..Default::default()
        };
        assert!(
            !l.holds(0.0, 1, 100.0)
                && !l.holds(0.0, 2, 9.0)
                && l.holds(0.0, 2, 10.0)
                && l.holds(0.0, 3, 0.0)
        );
        let both = Trigger {
            time_s: Some(5.0),
            s_m: Some(10.0),
            lap: None,
        };
        assert!(!both.holds(4.0, 1, 20.0) && both.holds(5.0, 1, 20.0));
    }

    #[test]
    fn faults_start_once_and_end_after_their_duration() {
        let mut tl = FaultTimeline::new(vec![fault(
            Trigger {
                time_s: Some(1.0),
                ..Default::default()
            },
            Some(0.5),
        )]);
        assert_eq!(tl.update(0.9, 1, 0.0).0.len(), 0);
        assert_eq!(tl.update(1.0, 1, 0.0).0, vec![0]);
        assert_eq!(tl.active().count(), 1);
        tl.update(1.49, 1, 0.0);
        assert_eq!(tl.active().count(), 1);
        tl.update(1.5, 1, 0.0);
        assert_eq!(tl.active().count(), 0);
        assert_eq!(tl.update(3.0, 1, 0.0).0.len(), 0, "never again");
        assert_eq!(tl.events()[0].end_s, Some(1.5));
    }
}

//! Stalls: the car at (near) standstill for a while with laps still to drive, whatever the
//! commands. A stall is a failure with its own name: it ends the run under
//! `crash_policy: end`, and suites and sweeps count stalled runs apart from crashed ones.

use msgs::Control;
use serde::{Deserialize, Serialize};
use sim::TrueState;

/// When a car at a standstill counts as stalled (scenario section `stall:`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StallFile {
    /// Speed below which the car stands still, m/s.
    pub speed_mps: f64,
    /// How long it may stand still before it has stalled, s.
    pub after_s: f64,
}

impl Default for StallFile {
    fn default() -> Self {
        StallFile {
            speed_mps: 0.3,
            after_s: 5.0,
        }
    }
}

/// A stall: when it was declared, since when the car stood still, where, and what the
/// controller was commanding.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StallEvent {
    /// When the car had stood still for `stall.after_s`, s.
    pub time_s: f64,
    /// When it began to stand still, s.
    pub since_s: f64,
    /// Track progress, m.
    pub s_m: f64,
    /// Lateral offset from the centreline, m (positive left).
    pub lateral_m: f64,
    /// Map position, m.
    pub x_m: f64,
    /// Map position, m.
    pub y_m: f64,
    /// Heading, rad.
    pub yaw_rad: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Steering command.
    pub steering: f64,
    /// Throttle command (negative: braking).
    pub throttle: f64,
}

/// Watches the car's speed for stalls; one event per standstill.
#[derive(Debug, Clone)]
pub struct StallDetector {
    rules: StallFile,
    still_since: Option<f64>,
    reported: bool,
}

impl StallDetector {
    /// A detector with these rules.
    pub fn new(rules: StallFile) -> Self {
        StallDetector {
            rules,
            still_since: None,
            reported: false,
        }
    }

    /// The stall declared at `time_s`, if the car has now stood still for `after_s` (once per
    /// standstill: the car must move again before another is declared).
    pub fn update(
        &mut self,
        time_s: f64,
        truth: &TrueState,
        applied: &Control,
    ) -> Option<StallEvent> {
        let speed = truth.state.speed();
        if speed >= self.rules.speed_mps {
            self.still_since = None;
            self.reported = false;
            return None;
        }
        let since = *self.still_since.get_or_insert(time_s);
        if self.reported || time_s - since < self.rules.after_s {
            return None;
        }
        self.reported = true;
        let p = truth.state.pose;
        Some(StallEvent {
            time_s,
            since_s: since,
            s_m: truth.s,
            lateral_m: truth.lateral,
            x_m: p.x,
            y_m: p.y,
            yaw_rad: p.yaw,
            speed_mps: speed,
            steering: applied.steering,
            throttle: applied.throttle,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(speed: f64) -> TrueState {
        let mut t = TrueState::default();
        t.state.vx = speed;
        t
    }

    #[test]
    fn a_standstill_is_a_stall_after_its_time_once_whatever_the_commands() {
        let mut d = StallDetector::new(StallFile::default());
        let brake = Control {
            steering: 1.0,
            throttle: -1.0,
        };
        assert!(d.update(0.0, &at(0.1), &brake).is_none());
        assert!(d.update(4.99, &at(0.1), &brake).is_none());
        let e = d.update(5.0, &at(0.1), &brake).expect("stalled after 5 s");
        assert_eq!((e.since_s, e.throttle, e.steering), (0.0, -1.0, 1.0));
        assert!(
            d.update(6.0, &at(0.1), &brake).is_none(),
            "one event per standstill"
        );
        // Moving again re-arms it; a short stop is no stall.
        assert!(d.update(7.0, &at(2.0), &brake).is_none());
        assert!(d.update(8.0, &at(0.0), &Control::default()).is_none());
        assert!(d.update(12.5, &at(0.5), &Control::default()).is_none());
        assert!(d.update(20.0, &at(0.0), &Control::default()).is_none());
        assert!(d.update(25.0, &at(0.0), &Control::default()).is_some());
    }
}

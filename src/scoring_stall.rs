//! Stalls: the car at (near) standstill for a while with laps still to drive, whatever the
//! commands. A stall is a failure with its own name: it ends the run under
//! `crash_policy: end`, and suites and sweeps count stalled runs apart from crashed ones.
//!
//! "Standstill" is judged by the headway made good along the track in the driving direction
//! over the last `after_s`, not by the speed at an instant: a car that rocks back and forth on
//! the spot, circles, or creeps backwards makes no headway either, and is as stuck as one that
//! stands.

use msgs::Control;
use serde::{Deserialize, Serialize};
use sim::TrueState;

/// When a car at a standstill counts as stalled (scenario section `stall:`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StallFile {
    /// Mean speed along the track below which the car stands still, m/s: it has stalled when
    /// it made less than `speed_mps * after_s` of headway in the last `after_s`.
    pub speed_mps: f64,
    /// How long it may stand still before it has stalled, s.
    pub after_s: f64,
}

impl Default for StallFile {
    fn default() -> Self {
        StallFile {
            speed_mps: 0.3,
            // Long enough for a multi-point turn off the spot (the recovery from a standstill
            // across the track takes up to about 8 s), short enough to end a hopeless run early.
            after_s: 10.0,
        }
    }
}

/// A stall: when it was declared, since when the car stood still, where, and what the
/// controller was commanding.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StallEvent {
    /// When the car had stood still for `stall.after_s`, s.
    pub time_s: f64,
    /// The start of the window in which it made too little headway, s.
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

/// How often the headway is sampled, s.
const SAMPLE_S: f64 = 0.05;
/// A step of progress longer than this between two updates is a jump (a teleport), not headway, m.
const MAX_STEP_M: f64 = 5.0;

/// Watches the car's headway for stalls; one event per standstill.
#[derive(Debug, Clone)]
pub struct StallDetector {
    rules: StallFile,
    /// Track length, m, and sign of progress in the driving direction.
    length: f64,
    sign: f64,
    /// Headway made good since the first update (started there).
    progress: Option<tracks::ProgressTracker>,
    /// (time, headway) every [`SAMPLE_S`] over the last `after_s`, oldest first.
    history: std::collections::VecDeque<(f64, f64)>,
    reported: bool,
}

impl StallDetector {
    /// A detector with these rules on a track of `length` m driven with progress sign `sign`.
    pub fn new(rules: StallFile, length: f64, sign: f64) -> Self {
        StallDetector {
            rules,
            length,
            sign,
            progress: None,
            history: std::collections::VecDeque::new(),
            reported: false,
        }
    }

    /// The stall declared at `time_s`, if the car has now made too little headway for `after_s`
    /// (once per standstill: it must make headway again before another is declared).
    pub fn update(
        &mut self,
        time_s: f64,
        truth: &TrueState,
        applied: &Control,
    ) -> Option<StallEvent> {
        let (length, sign) = (self.length, self.sign);
        let progress = self
            .progress
            .get_or_insert_with(|| tracks::ProgressTracker::new(length, truth.s, sign, MAX_STEP_M));
        progress.update(truth.s);
        let headway = progress.progress();
        if self
            .history
            .back()
            .is_none_or(|&(t, _)| time_s - t >= SAMPLE_S - 1e-9)
        {
            self.history.push_back((time_s, headway));
        }
        let after = self.rules.after_s;
        while self.history.len() >= 2 && time_s - self.history[1].0 >= after - 1e-9 {
            self.history.pop_front();
        }
        let &(since, then) = self.history.front()?;
        if time_s - since < after - 1e-9 {
            return None;
        }
        if headway - then >= self.rules.speed_mps * after {
            self.reported = false;
            return None;
        }
        if self.reported {
            return None;
        }
        self.reported = true;
        let p = truth.state.pose;
        let speed = truth.state.speed();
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

    /// Stalled after 5 s below 0.3 m/s of headway.
    fn five_s() -> StallFile {
        StallFile {
            speed_mps: 0.3,
            after_s: 5.0,
        }
    }

    /// The car at track progress `s` (a 100 m track).
    fn at(s: f64) -> TrueState {
        TrueState {
            s: s.rem_euclid(100.0),
            ..TrueState::default()
        }
    }

    /// Feeds the detector the progress `s_of(t)` every 10 ms from `from` to `to` s; the times
    /// of the stalls it declares.
    fn drive(d: &mut StallDetector, from: f64, to: f64, s_of: impl Fn(f64) -> f64) -> Vec<f64> {
        let brake = Control {
            steering: 1.0,
            throttle: -1.0,
        };
        let steps = ((to - from) / 0.01).round() as usize;
        (0..steps)
            .map(|k| from + k as f64 * 0.01)
            .filter_map(|t| d.update(t, &at(s_of(t)), &brake).map(|e| e.time_s))
            .collect()
    }

    #[test]
    fn a_standstill_is_a_stall_after_its_time_once_whatever_the_commands() {
        let mut d = StallDetector::new(five_s(), 100.0, 1.0);
        let stalls = drive(&mut d, 0.0, 8.0, |_| 40.0);
        assert_eq!(stalls.len(), 1, "one event per standstill: {stalls:?}");
        assert!((stalls[0] - 5.0).abs() < 0.02, "after 5 s: {stalls:?}");
        // Driving again (across the line) re-arms it; a short stop is no stall.
        assert!(drive(&mut d, 8.0, 20.0, |t| 40.0 + 6.0 * (t - 8.0)).is_empty());
        assert!(drive(&mut d, 20.0, 23.0, |_| 112.0).is_empty());
        assert!(drive(&mut d, 23.0, 30.0, |t| 112.0 + 6.0 * (t - 23.0)).is_empty());
        let again = drive(&mut d, 30.0, 36.0, |_| 154.0);
        assert_eq!(again.len(), 1);
        // The window's headway falls below 1.5 m 0.25 s early: the last 0.25 s at 6 m/s.
        assert!((again[0] - 34.75).abs() < 0.06, "{again:?}");
    }

    #[test]
    fn rocking_on_the_spot_or_reversing_is_a_stall_and_driving_the_other_way_counts_backwards() {
        // Rocking 0.5 m back and forth at up to 1.5 m/s.
        let mut d = StallDetector::new(five_s(), 100.0, 1.0);
        let rock = drive(&mut d, 0.0, 6.0, |t| 50.0 + 0.5 * (3.0 * t).sin());
        assert_eq!(rock.len(), 1);
        // Backwards at 1 m/s.
        let mut d = StallDetector::new(five_s(), 100.0, 1.0);
        assert_eq!(drive(&mut d, 0.0, 6.0, |t| 50.0 - t).len(), 1);
        // Clockwise (progress falling) at 1 m/s is headway.
        let mut d = StallDetector::new(five_s(), 100.0, -1.0);
        assert!(drive(&mut d, 0.0, 6.0, |t| 50.0 - t).is_empty());
        // A crawl at 0.4 m/s is headway.
        let mut d = StallDetector::new(five_s(), 100.0, 1.0);
        assert!(drive(&mut d, 0.0, 6.0, |t| 50.0 + 0.4 * t).is_empty());
    }
}

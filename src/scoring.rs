//! Episode scoring, kept apart from physics: laps from the track-progress coordinate, lap times,
//! speeds, slip and crashes.

use serde::Serialize;
use sim::{CrashEvent, TrueState};
use tracks::{ProgressTracker, Track};

/// Longest credible progress between two physics steps, metres (a jump beyond it, such as a
/// teleport, is not counted as driving).
const MAX_STEP_M: f64 = 2.0;

/// Scores a run from the true state at every physics step.
#[derive(Debug, Clone)]
pub struct LapScorer {
    progress: ProgressTracker,
    length: f64,
    /// Progress at which the start/finish line is first crossed.
    line_at: f64,
    timing_started_at: Option<f64>,
    last_line_time: f64,
    lap_times: Vec<f64>,
    top_speed: f64,
    speed_sum: f64,
    samples: u64,
    max_slip: f64,
    crashes: Vec<CrashEvent>,
}

/// The scores of a run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Scores {
    /// Complete laps (line to line in the driving direction).
    pub laps_completed: usize,
    /// Time of each complete lap, s.
    pub lap_times_s: Vec<f64>,
    /// Fastest lap, s.
    pub best_lap_s: Option<f64>,
    /// Net distance driven along the track, m.
    pub progress_m: f64,
    /// Highest speed, m/s.
    pub top_speed_mps: f64,
    /// Mean speed over the run, m/s.
    pub mean_speed_mps: f64,
    /// Largest body slip angle with the car moving above 2 m/s, degrees.
    pub max_body_slip_deg: f64,
    /// Every crash.
    pub crashes: Vec<CrashEvent>,
}

impl LapScorer {
    /// Starts scoring a car at progress `s0` driving with `sign` (+1 along the control points)
    /// on `track`; laps are timed from the first crossing of the start/finish line.
    pub fn new(track: &Track, s0: f64, sign: f64) -> Self {
        let length = track.centreline().length();
        // Distance from the start position to the line in the driving direction.
        let line_at = ((track.start_s() - s0) * sign).rem_euclid(length);
        LapScorer {
            progress: ProgressTracker::new(length, s0, sign, MAX_STEP_M),
            length,
            line_at,
            timing_started_at: None,
            last_line_time: 0.0,
            lap_times: Vec::new(),
            top_speed: 0.0,
            speed_sum: 0.0,
            samples: 0,
            max_slip: 0.0,
            crashes: Vec::new(),
        }
    }

    /// Feeds the state after a physics step at `time_s`; returns true when a lap was completed.
    pub fn update(&mut self, time_s: f64, truth: &TrueState) -> bool {
        self.progress.update(truth.s);
        let speed = truth.state.speed();
        self.top_speed = self.top_speed.max(speed);
        self.speed_sum += speed;
        self.samples += 1;
        if speed > 2.0 {
            self.max_slip = self
                .max_slip
                .max(truth.state.body_slip().abs().to_degrees());
        }
        let p = self.progress.progress();
        match self.timing_started_at {
            None if p >= self.line_at => {
                self.timing_started_at = Some(time_s);
                self.last_line_time = time_s;
                false
            }
            Some(_) => {
                // Lap k ends when net progress passes the line k laps later: driving backwards
                // and forwards again, or crossing the line twice, never counts twice.
                let next = self.line_at + self.length * (self.lap_times.len() + 1) as f64;
                if p >= next {
                    self.lap_times.push(time_s - self.last_line_time);
                    self.last_line_time = time_s;
                    true
                } else {
                    false
                }
            }
            None => false,
        }
    }

    /// Records a crash.
    pub fn crash(&mut self, event: CrashEvent) {
        self.crashes.push(event);
    }

    /// Laps completed so far.
    pub fn laps(&self) -> usize {
        self.lap_times.len()
    }

    /// The lap being driven (1 before the first lap is done) and the distance past the start
    /// line in it, m (negative before the car first reaches the line).
    pub fn lap_position(&self) -> (usize, f64) {
        let laps = self.lap_times.len();
        (
            laps + 1,
            self.progress.progress() - self.line_at - self.length * laps as f64,
        )
    }

    /// Net progress so far, m.
    pub fn progress_m(&self) -> f64 {
        self.progress.progress()
    }

    /// The scores so far.
    pub fn scores(&self) -> Scores {
        Scores {
            laps_completed: self.lap_times.len(),
            lap_times_s: self.lap_times.clone(),
            best_lap_s: self.lap_times.iter().cloned().reduce(f64::min),
            progress_m: self.progress.progress(),
            top_speed_mps: self.top_speed,
            mean_speed_mps: if self.samples > 0 {
                self.speed_sum / self.samples as f64
            } else {
                0.0
            },
            max_body_slip_deg: self.max_slip,
            crashes: self.crashes.clone(),
        }
    }
}

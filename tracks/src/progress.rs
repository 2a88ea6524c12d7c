use serde::{Deserialize, Serialize};

/// A driving direction around a closed track.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Counter-clockwise seen from above.
    CounterClockwise,
    /// Clockwise seen from above.
    Clockwise,
}

impl Direction {
    /// The other direction.
    pub fn reversed(self) -> Self {
        match self {
            Direction::CounterClockwise => Direction::Clockwise,
            Direction::Clockwise => Direction::CounterClockwise,
        }
    }
}

/// Accumulates signed track progress from successive projections, so that laps can be counted in
/// either direction without double counts and without shortcuts.
///
/// Progress is unwrapped from successive `s` values: each step adds the wrapped difference,
/// signed by the driving direction. A step longer than `max_step` (a jump across the infield,
/// a teleport) is not counted as progress and is reported.
#[derive(Debug, Clone)]
pub struct ProgressTracker {
    length: f64,
    sign: f64,
    max_step: f64,
    last_s: f64,
    progress: f64,
    rejected_jumps: usize,
}

impl ProgressTracker {
    /// Starts at progress `s0` on a track of `length`, driving with `sign` (+1 follows the
    /// control points). Steps longer than `max_step` metres are rejected.
    pub fn new(length: f64, s0: f64, sign: f64, max_step: f64) -> Self {
        ProgressTracker {
            length,
            sign,
            max_step,
            last_s: s0,
            progress: 0.0,
            rejected_jumps: 0,
        }
    }

    /// Feeds the next projection's `s`; returns the signed progress made (0 for a rejected jump).
    pub fn update(&mut self, s: f64) -> f64 {
        let mut d = (s - self.last_s).rem_euclid(self.length);
        if d > self.length / 2.0 {
            d -= self.length;
        }
        self.last_s = s;
        if d.abs() > self.max_step {
            self.rejected_jumps += 1;
            return 0.0;
        }
        let step = d * self.sign;
        self.progress += step;
        step
    }

    /// Net signed progress since the start, metres (negative when driving the wrong way).
    pub fn progress(&self) -> f64 {
        self.progress
    }

    /// How many steps were rejected as jumps.
    pub fn rejected_jumps(&self) -> usize {
        self.rejected_jumps
    }
}

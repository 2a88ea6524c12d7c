use serde::Serialize;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// The stages of one closed-loop tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// Sensor sampling (IMU, wheel speeds, truth).
    Sense,
    /// Rendering a camera frame.
    Camera,
    /// Camera frame to local cost map.
    Perceive,
    /// State estimation.
    Estimate,
    /// MPPI.
    Plan,
    /// Applying the command.
    Actuate,
    /// The rapier step and crash detection.
    Physics,
    /// Scoring and the trace.
    Score,
    /// Writing the recording (only when the run is recorded).
    Record,
}

/// Wall-clock time spent in each stage. Measured only: it never feeds back into the simulation.
#[derive(Debug, Clone, Default)]
pub struct StageTimer {
    totals: BTreeMap<Stage, (Duration, u64)>,
}

impl StageTimer {
    /// Runs `f` and books its wall time to `stage`.
    pub fn time<R>(&mut self, stage: Stage, f: impl FnOnce() -> R) -> R {
        let t0 = Instant::now();
        let r = f();
        let e = self.totals.entry(stage).or_default();
        e.0 += t0.elapsed();
        e.1 += 1;
        r
    }

    /// Books `elapsed` as one call of `stage`.
    pub fn add(&mut self, stage: Stage, elapsed: Duration) {
        let e = self.totals.entry(stage).or_default();
        e.0 += elapsed;
        e.1 += 1;
    }

    /// Mean milliseconds per call of each stage.
    pub fn mean_ms(&self) -> BTreeMap<Stage, f64> {
        self.totals
            .iter()
            .map(|(s, (d, n))| (*s, d.as_secs_f64() * 1e3 / (*n).max(1) as f64))
            .collect()
    }

    /// Calls of each stage.
    pub fn calls(&self) -> BTreeMap<Stage, u64> {
        self.totals.iter().map(|(s, (_, n))| (*s, *n)).collect()
    }
}

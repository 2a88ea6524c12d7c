//! One finished run of a sweep, as written to `runs/<id>.json`.

use crate::report::Summary;
use crate::runner::Stage;
use crate::scenario::Scenario;
use crate::scoring_errors::EstimatorOutcome;
use serde::{Deserialize, Serialize};
use serde_yaml::Value;

/// The figures of one run that sweeps aggregate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// The run passed its assertions (by default: laps done, no crash, estimator tracked).
    pub passed: bool,
    /// The assertions it failed, each with its measured value and bound.
    #[serde(default)]
    pub failed: Vec<String>,
    /// Laps completed.
    pub laps_completed: usize,
    /// Mean lap time, s.
    pub mean_lap_s: Option<f64>,
    /// Best lap time, s.
    pub best_lap_s: Option<f64>,
    /// Crash events.
    pub crashes: usize,
    /// Stalls (records written before stalls were counted read 0).
    #[serde(default)]
    pub stalls: usize,
    /// Mean position error of the estimate, m.
    pub position_error_mean_m: f64,
    /// 95th percentile of the position error, m.
    pub position_error_p95_m: f64,
    /// Largest position error, m.
    pub position_error_max_m: f64,
    /// The estimator tracked the car throughout.
    pub estimator_tracked: bool,
    /// Top speed, m/s.
    pub top_speed_mps: f64,
    /// Largest body slip angle, deg (records written before it was kept read 0).
    #[serde(default)]
    pub max_body_slip_deg: f64,
    /// Wall-clock milliseconds of perception and estimation per measurement update (one
    /// camera-rate cycle, with the IMU propagation steps in between).
    pub estimator_ms_per_update: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
    /// Simulated seconds.
    pub sim_time_s: f64,
}

impl RunMetrics {
    /// The metrics of a run's summary.
    pub fn of(summary: &Summary, scenario: &Scenario) -> RunMetrics {
        let c = &summary.compute;
        let total = |s: Stage| {
            c.stage_ms.get(&s).copied().unwrap_or(0.0)
                * c.stage_calls.get(&s).copied().unwrap_or(0) as f64
        };
        let updates = (summary.sim_time_s * scenario.file.estimation.measurement_hz).max(1.0);
        RunMetrics {
            passed: summary.passed,
            failed: summary
                .assertions
                .iter()
                .filter(|a| !a.passed)
                .map(|a| a.describe())
                .collect(),
            laps_completed: summary.laps_completed,
            mean_lap_s: summary.mean_lap_s,
            best_lap_s: summary.best_lap_s,
            crashes: summary.crashes.len(),
            stalls: summary.stalls.len(),
            position_error_mean_m: summary.position_error_m.mean,
            position_error_p95_m: summary.position_error_m.p95,
            position_error_max_m: summary.position_error_m.max,
            estimator_tracked: summary.estimator_outcome == EstimatorOutcome::Tracked,
            top_speed_mps: summary.top_speed_mps,
            max_body_slip_deg: summary.max_body_slip_deg,
            estimator_ms_per_update: (total(Stage::Estimate) + total(Stage::Perceive)) / updates,
            real_time_factor: c.real_time_factor,
            sim_time_s: summary.sim_time_s,
        }
    }
}

/// A finished run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The sweep's name.
    pub sweep: String,
    /// Position in the grid.
    pub index: usize,
    /// `r<index>`, the record's file stem.
    pub id: String,
    /// Runs in the whole grid.
    pub grid_size: usize,
    /// The swept fields.
    pub keys: Vec<String>,
    /// Their values in this run.
    pub values: Vec<Value>,
    /// The run's seed.
    pub seed: u64,
    /// FNV-1a hash of the resolved scenario: a resumed sweep reruns a record whose scenario
    /// changed.
    pub scenario_hash: String,
    /// Hash of every run's resolved scenario in the whole grid: the same for every record of one
    /// version of the sweep, so shards of an edited sweep file do not merge (empty in records
    /// written before it existed).
    #[serde(default)]
    pub sweep_hash: String,
    /// The aggregated figures.
    pub metrics: RunMetrics,
    /// The run's whole `summary.json`.
    pub summary: serde_json::Value,
}

/// The hash of a whole sweep: of its runs' resolved scenarios, in grid order.
pub fn sweep_hash<'a>(scenarios: impl IntoIterator<Item = &'a str>) -> String {
    let joined: Vec<String> = scenarios.into_iter().map(scenario_hash).collect();
    scenario_hash(&joined.join("\n"))
}

/// FNV-1a 64 of `text`, as 16 hex digits.
pub fn scenario_hash(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

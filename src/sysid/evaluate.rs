//! Open-loop prediction error of planning models on held-out manoeuvre runs.

use super::{Split, SysidData, SYSID_RATE_HZ};
use serde::{Deserialize, Serialize};
use stack::{Dynamics, PlanningModel};

/// Prediction horizons of the table, s.
pub const HORIZONS_S: [f64; 3] = [0.2, 1.0, 2.0];
/// Start samples are taken every this many samples (0.1 s) along each run.
const START_STRIDE: usize = 5;

/// A planning model with a label for the table.
#[derive(Debug, Clone)]
pub struct ModelUnderTest {
    /// The label (the file's name).
    pub label: String,
    /// The model.
    pub model: PlanningModel,
}

/// One model's errors at one horizon, over every start sample of the test runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PredictionRow {
    /// The model.
    pub model: String,
    /// Horizon, s.
    pub horizon_s: f64,
    /// Predictions scored.
    pub predictions: usize,
    /// RMS position error, m.
    pub position_rms_m: f64,
    /// RMS heading error, deg.
    pub heading_rms_deg: f64,
    /// RMS error of v_x, m/s.
    pub vx_rms_mps: f64,
    /// RMS error of v_y, m/s.
    pub vy_rms_mps: f64,
    /// RMS error of the yaw rate, rad/s.
    pub yaw_rate_rms: f64,
}

/// Rolls each model forward from every start sample of the `split` runs under the logged
/// commands and scores it against the log at each horizon.
pub fn evaluate(data: &SysidData, split: Split, models: &[ModelUnderTest]) -> Vec<PredictionRow> {
    let dt = (1.0 / SYSID_RATE_HZ) as f32;
    let steps: Vec<usize> = HORIZONS_S
        .iter()
        .map(|h| (h * SYSID_RATE_HZ).round() as usize)
        .collect();
    let mut rows = Vec::new();
    for m in models {
        // Sums of squares per horizon: position, heading, vx, vy, yaw rate; and the count.
        let mut sums = vec![[0.0f64; 6]; steps.len()];
        for (_, run) in data.split(split) {
            let mut start = 0;
            while start < run.len() {
                let mut s = run[start].model_state();
                let mut k = 0;
                for (h, &n) in steps.iter().enumerate() {
                    if start + n >= run.len() {
                        break;
                    }
                    while k < n {
                        m.model.step(&mut s, run[start + k].model_control(), dt);
                        k += 1;
                    }
                    let truth = run[start + n].model_state();
                    let dyaw = (s.yaw - truth.yaw + std::f32::consts::PI)
                        .rem_euclid(std::f32::consts::TAU)
                        - std::f32::consts::PI;
                    let e = [
                        ((s.x - truth.x) as f64).hypot((s.y - truth.y) as f64),
                        (dyaw as f64).to_degrees(),
                        (s.vx - truth.vx) as f64,
                        (s.vy - truth.vy) as f64,
                        (s.yaw_rate - truth.yaw_rate) as f64,
                    ];
                    for (acc, v) in sums[h].iter_mut().zip(e) {
                        // A diverged prediction counts as a large, finite error.
                        let v = if v.is_finite() { v.min(1e3) } else { 1e3 };
                        *acc += v * v;
                    }
                    sums[h][5] += 1.0;
                }
                start += START_STRIDE;
            }
        }
        for (h, sum) in sums.iter().enumerate() {
            let n = sum[5].max(1.0);
            let rms = |i: usize| (sum[i] / n).sqrt();
            rows.push(PredictionRow {
                model: m.label.clone(),
                horizon_s: HORIZONS_S[h],
                predictions: sum[5] as usize,
                position_rms_m: rms(0),
                heading_rms_deg: rms(1),
                vx_rms_mps: rms(2),
                vy_rms_mps: rms(3),
                yaw_rate_rms: rms(4),
            });
        }
    }
    rows
}

/// The rows as a Markdown table.
pub fn prediction_table(rows: &[PredictionRow]) -> String {
    let mut t = String::from(
        "| model | horizon | predictions | position RMS (m) | heading RMS (deg) | v_x RMS (m/s) | v_y RMS (m/s) | yaw rate RMS (rad/s) |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for r in rows {
        t.push_str(&format!(
            "| {} | {} s | {} | {:.3} | {:.2} | {:.3} | {:.3} | {:.3} |\n",
            r.model,
            r.horizon_s,
            r.predictions,
            r.position_rms_m,
            r.heading_rms_deg,
            r.vx_rms_mps,
            r.vy_rms_mps,
            r.yaw_rate_rms
        ));
    }
    t
}

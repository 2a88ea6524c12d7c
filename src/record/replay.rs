//! Off-policy replay: perception and estimation run again on a recorded drive (its sensor
//! samples, frames and measurement times), with the recorded settings or others, scored
//! against the recorded truth. No physics, no MPPI, no rendering.

use super::Recording;
use crate::runner::{
    filter_stack, score_estimate, start_pose, FrameLook, MapDelivery, Measurement,
};
use crate::scenario::{EstimationMode, Scenario};
use crate::scoring_errors::{ErrorTracker, EstimatorOutcome, OutcomeRules};
use crate::RallyError;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;
use tracks::{GlobalCostMap, LocalMapSpec};

/// What one replay measured.
#[derive(Debug, Clone, Serialize)]
pub struct ReplayResult {
    /// The recording's run name.
    pub recording: String,
    /// The setting's label.
    pub setting: String,
    /// Estimates produced.
    pub estimates: usize,
    /// Estimates equal, bit for bit, to the recorded ones.
    pub identical: usize,
    /// Time of the first estimate that differs from the recorded one, s.
    pub first_difference_s: Option<f64>,
    /// Position error mean, m (from convergence on, as `rally run` scores it).
    pub position_error_mean_m: f64,
    /// Position error 95th percentile, m.
    pub position_error_p95_m: f64,
    /// Position error maximum, m.
    pub position_error_max_m: f64,
    /// Heading error mean, degrees.
    pub heading_error_mean_deg: f64,
    /// Whether the estimator tracked the car, lost it or never initialised.
    pub outcome: EstimatorOutcome,
    /// Simulated time replayed, s.
    pub sim_time_s: f64,
    /// Wall time of the replay (loading the network and the map aside), s.
    pub wall_s: f64,
}

/// The scenario of a recording as it was run (its faults aside: their effects are in the
/// recorded streams), for replay with the recorded settings or with `sets` (dotted field
/// paths and YAML values, as a sweep's grid) applied to it.
pub fn recorded_scenario(
    rec: &Recording,
    sets: &[(String, String)],
) -> Result<Scenario, RallyError> {
    let bad = |message: String| RallyError::Recording {
        path: rec.path.clone(),
        message,
    };
    let mut doc: serde_yaml::Value = serde_yaml::from_str(&rec.scenario_resolved)
        .map_err(|e| bad(format!("its scenario does not parse: {e}")))?;
    if let serde_yaml::Value::Mapping(m) = &mut doc {
        m.remove("faults");
        m.remove("extends");
    }
    for (k, v) in sets {
        let value: serde_yaml::Value =
            serde_yaml::from_str(v).map_err(|e| bad(format!("--set {k}={v}: {e}")))?;
        crate::sweep::set_field(&mut doc, k, value).map_err(|e| bad(format!("--set {k}: {e}")))?;
    }
    let text = serde_yaml::to_string(&doc).map_err(|e| bad(e.to_string()))?;
    Scenario::from_yaml_str(&text, &rec.scenario_path)
}

/// Replays `rec` with the estimator and perception of `scenario` (its seed replaced by the
/// recording's: the seed belongs to the drive), labelled `setting`.
pub fn replay(
    rec: &Recording,
    scenario: &Scenario,
    setting: &str,
) -> Result<ReplayResult, RallyError> {
    let bad = |message: String| RallyError::Recording {
        path: rec.path.clone(),
        message,
    };
    let mut scenario = scenario.clone();
    scenario.file.seed = rec.seed;
    if scenario.track.name() != rec.track {
        return Err(bad(format!(
            "recorded on track `{}`, but the setting {} drives `{}`",
            rec.track,
            scenario.path.display(),
            scenario.track.name()
        )));
    }
    if rec.ticks.is_empty() {
        return Err(bad(
            "holds no estimator inputs (/rally/estimator): it is a recording of a run on the true state; record a particle-filter run to replay it".into(),
        ));
    }
    if scenario.file.estimation.mode != EstimationMode::ParticleFilter {
        return Err(bad(format!(
            "the setting {} estimates with `ground_truth`: replay runs a particle filter (set estimation.mode: particle_filter)",
            scenario.path.display()
        )));
    }
    let global_map = GlobalCostMap::from_track(&scenario.track);
    let (start, _, _) = start_pose(&scenario);
    let (mut fe, mut perception) = filter_stack(&scenario, &global_map, start)?;
    let network = perception.needs_camera();
    if network && rec.frames.is_empty() {
        return Err(bad(format!(
            "holds no camera frames ({}): the run used oracle perception; replay it with oracle perception (perception: oracle) or record a run with a network",
            super::topics::IMAGE
        )));
    }
    let f = &scenario.file;
    let e = &f.estimation;
    let guard = e.image_guard.clone();
    let limit = guard.enabled.then_some(guard.max_best_difference as f32);
    let mut delivery = MapDelivery::new(guard.clone(), f.seed, LocalMapSpec::SMALL.cols);
    let mut errors = ErrorTracker::new(OutcomeRules::of(e));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(crate::runner::run_threads())
        .thread_name(|i| format!("rally-replay-{i}"))
        .build()
        .map_err(|e| RallyError::Threads(e.to_string()))?;
    let mut seen: Option<Vec<u8>> = None;
    // When each measurement's frame was taken: a network reads the newest frame taken by then
    // that it has not read yet (as in the loop), whichever perception the run had.
    let marked: std::collections::HashMap<u64, u64> = rec
        .ticks
        .iter()
        .filter_map(|t| t.mark.map(|id| (id, t.t.0)))
        .collect();
    let mut read_up_to: Option<u64> = None;
    let (mut estimates, mut identical, mut first_difference) = (0usize, 0usize, None);
    let wall0 = Instant::now();
    for tick in &rec.ticks {
        let mut map: Option<(u64, Vec<f32>)> = None;
        for a in &tick.arrived {
            // A network reads a frame; oracle perception the pose.
            let frame = if network {
                let taken = marked.get(&a.id).copied().ok_or_else(|| {
                    bad(format!("measurement {} arrives but was never taken", a.id))
                })?;
                let from = read_up_to.map_or(0, |t| t + 1);
                // (A range whose start passed its end would panic.)
                let newest = (from <= taken)
                    .then(|| rec.frames.range(from..=taken).next_back())
                    .flatten();
                match newest {
                    Some((&stamp, _)) => {
                        read_up_to = Some(stamp);
                        Some(rec.frame(msgs::SimTime(stamp))?)
                    }
                    None => None,
                }
            } else {
                None
            };
            let look = frame
                .as_ref()
                .filter(|_| guard.enabled)
                .map(|fr| FrameLook::of(fr, seen.as_deref()));
            if let (Some(fr), true) = (&frame, guard.enabled) {
                seen = Some(fr.rgb.clone());
            }
            let perceived = perception
                .perceive(a.pose, frame.as_ref())
                .map_err(|error| RallyError::Perception {
                    path: scenario.path.clone(),
                    error,
                })?;
            let m = Measurement {
                id: a.id,
                faults: a.faults.clone(),
                map: perceived,
                pose: a.pose,
                frame_stamp: a.frame,
                frame: look,
                // Replay scores each map where the filter applies it (the same bits).
                scored: None,
            };
            if let Some(delivered) = delivery.deliver(&m, network) {
                map = Some((a.id, delivered.map));
            }
        }
        let map = map.as_ref().map(|(id, m)| (*id, m.as_slice()));
        let produced = fe.apply(tick, map, limit, &pool);
        if let (Some(est), Some(truth)) = (produced, &tick.estimate) {
            estimates += 1;
            if tick.produced.is_some_and(|r| same_bits(&r, &est)) {
                identical += 1;
            } else if first_difference.is_none() {
                first_difference = Some(tick.t.as_secs_f64());
            }
            score_estimate(
                &mut errors,
                &scenario.track,
                tick.t.as_secs_f64(),
                truth,
                &est,
            );
        }
    }
    let wall_s = wall0.elapsed().as_secs_f64();
    let pos = errors.position_stats();
    let head = errors.heading_stats();
    Ok(ReplayResult {
        recording: rec.name.clone(),
        setting: setting.to_string(),
        estimates,
        identical,
        first_difference_s: first_difference,
        position_error_mean_m: pos.mean,
        position_error_p95_m: pos.p95,
        position_error_max_m: pos.max,
        heading_error_mean_deg: head.mean,
        outcome: errors.outcome(),
        sim_time_s: rec.ticks.last().map_or(0.0, |t| t.t.as_secs_f64()),
        wall_s,
    })
}

fn same_bits(a: &msgs::VehicleState, b: &msgs::VehicleState) -> bool {
    let f = |s: &msgs::VehicleState| {
        [
            s.pose.x, s.pose.y, s.pose.yaw, s.vx, s.vy, s.yaw_rate, s.roll, s.steering,
        ]
        .map(f64::to_bits)
    };
    a.stamp == b.stamp && f(a) == f(b)
}

/// The recordings under `path`: the file itself, or every `.mcap` file below a directory, in
/// name order.
pub fn recordings_under(path: &Path) -> Result<Vec<std::path::PathBuf>, RallyError> {
    if !path.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let mut found = Vec::new();
    let mut stack = vec![path.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let entries = std::fs::read_dir(&dir).map_err(|e| RallyError::io(&dir, e))?;
        for entry in entries {
            let p = entry.map_err(|e| RallyError::io(&dir, e))?.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "mcap") {
                found.push(p);
            }
        }
    }
    found.sort();
    if found.is_empty() {
        return Err(RallyError::Recording {
            path: path.to_path_buf(),
            message: "holds no .mcap recordings".into(),
        });
    }
    Ok(found)
}

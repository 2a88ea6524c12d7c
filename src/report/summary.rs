use crate::assertions::{check_run, AssertionResult, RunFigures};
use crate::runner::{Outcome, RunResult, Stage};
use crate::scenario::EstimationMode;
use crate::scenario::Scenario;
use crate::scoring_errors::{EstimatorOutcome, Stats};
use serde::Serialize;
use sim::CrashEvent;
use std::collections::BTreeMap;

/// `summary.json`: everything but `compute` is a pure function of binary, scenario and seed.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Track name.
    pub track: String,
    /// Driving direction.
    pub direction: tracks::Direction,
    /// Seed.
    pub seed: u64,
    /// How the run ended.
    pub outcome: Outcome,
    /// Whether the run passed: completed, no crash, and the estimator tracked the car.
    pub passed: bool,
    /// Laps completed.
    pub laps_completed: usize,
    /// Lap times, s.
    pub lap_times_s: Vec<f64>,
    /// Fastest lap, s.
    pub best_lap_s: Option<f64>,
    /// Mean lap time, s.
    pub mean_lap_s: Option<f64>,
    /// Crash events.
    pub crashes: Vec<CrashEvent>,
    /// Stalls: the car at a standstill with laps to drive (`stall:`).
    pub stalls: Vec<crate::scoring_stall::StallEvent>,
    /// Recoveries from a standstill across the track (`controller.recovery`): when each started
    /// and ended, and where.
    pub recoveries: Vec<crate::runner::RecoveryEvent>,
    /// Highest speed, m/s.
    pub top_speed_mps: f64,
    /// Mean speed, m/s.
    pub mean_speed_mps: f64,
    /// Largest body slip angle above 2 m/s, degrees.
    pub max_body_slip_deg: f64,
    /// Net distance along the track, m.
    pub progress_m: f64,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Where the controller's state came from.
    pub estimation: EstimationMode,
    /// Distance of the estimate from the true position, m (from its first convergence on).
    pub position_error_m: Stats,
    /// Heading error of the estimate, degrees (from its first convergence on).
    pub heading_error_deg: Stats,
    /// Whether the estimator initialised, tracked or got lost.
    pub estimator_outcome: EstimatorOutcome,
    /// When the estimate first came within the convergence distance, s.
    pub estimator_converged_s: Option<f64>,
    /// Camera frames taken (0 when the run had no camera).
    pub camera_frames: u64,
    /// Each fault: when it started and ended and how long the estimate took to recover.
    pub faults: Vec<FaultReport>,
    /// Each assertion with its measured value and verdict (the defaults when the scenario has
    /// no `assert:` section).
    pub assertions: Vec<AssertionResult>,
    /// Wall-clock figures: vary from run to run and machine to machine.
    pub compute: Compute,
}

/// A fault of the run.
#[derive(Debug, Clone, Serialize)]
pub struct FaultReport {
    /// Its name.
    pub name: String,
    /// Start, s.
    pub start_s: f64,
    /// End, s (None: lasted to the end of the run).
    pub end_s: Option<f64>,
    /// Seconds from its end until the position error came within `estimation.recovered_m` to
    /// stay there for `estimation.recovered_for_s` (None: it never did, or the fault lasted to
    /// the end).
    pub recovered_after_s: Option<f64>,
}

/// Wall-clock compute figures of a run.
#[derive(Debug, Clone, Serialize)]
pub struct Compute {
    /// Wall time of the loop, s.
    pub wall_s: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
    /// Mean milliseconds per call of each stage.
    pub stage_ms: BTreeMap<Stage, f64>,
    /// Calls of each stage.
    pub stage_calls: BTreeMap<Stage, u64>,
    /// Threads of each of the run's two pools (the controller's rollouts and the filter's image
    /// update).
    pub threads: usize,
    /// Whether MPPI and the camera and perception ran on their own threads.
    pub pipelined: bool,
    /// The camera's graphics adapter (name, backend, device type), when the run had a camera.
    pub camera_adapter: Option<String>,
}

/// The figures of a run that assertions read.
pub fn run_figures(scenario: &Scenario, r: &RunResult, faults: &[FaultReport]) -> RunFigures {
    let s = &r.scores;
    let p = r.errors.position_stats();
    let ended: Vec<&FaultReport> = faults.iter().filter(|f| f.end_s.is_some()).collect();
    RunFigures {
        laps: s.laps_completed,
        lap_times_s: s.lap_times_s.clone(),
        crashes: s.crashes.len(),
        stalls: r.stalls.len(),
        position_error: (!r.errors.samples.is_empty()).then_some([p.mean, p.p95, p.max]),
        worst_recovery_s: (!ended.is_empty()).then(|| {
            ended
                .iter()
                .map(|f| f.recovered_after_s.unwrap_or(f64::INFINITY))
                .fold(0.0, f64::max)
        }),
        tracked: r.errors.outcome() == EstimatorOutcome::Tracked,
        laps_asked: scenario.file.laps.map(|l| l as usize),
        completed: r.outcome == Outcome::Completed,
    }
}

impl Summary {
    /// The summary of a run.
    pub fn new(scenario: &Scenario, r: &RunResult) -> Self {
        let s = &r.scores;
        let faults: Vec<FaultReport> = r
            .fault_events
            .iter()
            .map(|e| FaultReport {
                name: e.name.clone(),
                start_s: e.start_s,
                end_s: e.end_s,
                recovered_after_s: e.end_s.and_then(|end| r.errors.recovered_after(end)),
            })
            .collect();
        let figures = run_figures(scenario, r, &faults);
        let assertions = check_run(scenario.file.assert.as_ref(), &figures);
        let mean_lap_s = if s.lap_times_s.is_empty() {
            None
        } else {
            Some(s.lap_times_s.iter().sum::<f64>() / s.lap_times_s.len() as f64)
        };
        Summary {
            scenario: scenario.name.clone(),
            track: scenario.track.name().to_owned(),
            direction: scenario.direction,
            seed: scenario.file.seed,
            outcome: r.outcome,
            passed: assertions.iter().all(|a| a.passed),
            laps_completed: s.laps_completed,
            lap_times_s: s.lap_times_s.clone(),
            best_lap_s: s.best_lap_s,
            mean_lap_s,
            crashes: s.crashes.clone(),
            stalls: r.stalls.clone(),
            recoveries: r.recoveries.clone(),
            top_speed_mps: s.top_speed_mps,
            mean_speed_mps: s.mean_speed_mps,
            max_body_slip_deg: s.max_body_slip_deg,
            progress_m: s.progress_m,
            sim_time_s: r.sim_time_s,
            estimation: r.estimation,
            position_error_m: r.errors.position_stats(),
            heading_error_deg: r.errors.heading_stats(),
            estimator_outcome: r.errors.outcome(),
            estimator_converged_s: r.errors.converged_at(),
            camera_frames: r.frames,
            faults,
            assertions,
            compute: Compute {
                wall_s: r.wall_s,
                real_time_factor: r.sim_time_s / r.wall_s.max(1e-9),
                stage_ms: r.timer.mean_ms(),
                stage_calls: r.timer.calls(),
                threads: r.threads,
                pipelined: r.pipelined,
                camera_adapter: r.camera_adapter.clone(),
            },
        }
    }
}

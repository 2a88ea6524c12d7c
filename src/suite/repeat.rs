//! A scenario over its seeds: every run, their statistics and the assertions on them.

use crate::assertions::{check_seeds, AssertionResult, RunFigures, SeedStats};
use crate::report::{run_figures, Summary};
use crate::runner::{ClosedLoop, RunResult};
use crate::scenario::Scenario;
use crate::RallyError;
use serde::Serialize;

/// One run of a repeated scenario.
pub struct SeedRun {
    /// The scenario with this run's seed.
    pub scenario: Scenario,
    /// What the run produced.
    pub result: RunResult,
    /// Its summary.
    pub summary: Summary,
}

/// A run in brief, for reports.
#[derive(Debug, Clone, Serialize)]
pub struct RunBrief {
    /// Seed.
    pub seed: u64,
    /// Whether its own assertions held.
    pub passed: bool,
    /// Laps completed.
    pub laps_completed: usize,
    /// Lap times, s.
    pub lap_times_s: Vec<f64>,
    /// Crash events.
    pub crashes: usize,
    /// Mean position error, m.
    pub position_error_mean_m: f64,
    /// 95th-percentile position error, m.
    pub position_error_p95_m: f64,
    /// How the estimator fared.
    pub estimator_outcome: crate::scoring_errors::EstimatorOutcome,
    /// Its assertions that failed.
    pub failed: Vec<String>,
}

/// A scenario over its seeds.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioReport {
    /// Scenario name.
    pub scenario: String,
    /// Its file.
    pub file: String,
    /// Whether every run passed and every over-seeds assertion held.
    pub passed: bool,
    /// Statistics over the runs.
    pub stats: SeedStats,
    /// Mean over runs of the mean position error, m.
    pub position_error_mean_m: f64,
    /// Standard deviation over runs of the mean position error, m (0 for one run).
    pub position_error_sd_m: f64,
    /// Mean over runs of the 95th-percentile position error, m.
    pub position_error_p95_m: f64,
    /// Standard deviation over runs of the 95th-percentile position error, m (0 for one run).
    pub position_error_p95_sd_m: f64,
    /// Runs whose estimator was lost or failed to initialise.
    pub lost_runs: usize,
    /// Over-seeds assertions.
    pub assertions: Vec<AssertionResult>,
    /// Every run.
    pub runs: Vec<RunBrief>,
    /// Wall time of all runs together, s.
    pub wall_s: f64,
}

/// The seeds a scenario runs with.
pub fn seeds_of(scenario: &Scenario) -> Vec<u64> {
    let n = scenario.file.seeds.unwrap_or(1) as u64;
    (0..n).map(|k| scenario.file.seed + k).collect()
}

/// Runs `scenario` once per seed, `jobs` at a time; a scenario with `output.record` records
/// each run into `dir/seed-<seed>/run.mcap`.
pub fn run_seeds(
    scenario: &Scenario,
    dir: &std::path::Path,
    jobs: usize,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<SeedRun>, RallyError> {
    let seeds = seeds_of(scenario);
    crate::jobs::run_parallel(seeds.len(), jobs, |i| {
        let record = record_path(scenario, &dir.join(format!("seed-{}", seeds[i])));
        let run = run_seed(scenario, seeds[i], jobs, record)?;
        done();
        Ok(run)
    })
}

/// Where a run of `scenario` whose outputs go to `run_dir` is recorded (none: it is not).
pub fn record_path(scenario: &Scenario, run_dir: &std::path::Path) -> Option<std::path::PathBuf> {
    scenario
        .file
        .output
        .record
        .then(|| run_dir.join("run.mcap"))
}

/// One run of `scenario` with `seed`, while `jobs` runs share the machine; recorded into
/// `record` when given.
pub fn run_seed(
    scenario: &Scenario,
    seed: u64,
    jobs: usize,
    record: Option<std::path::PathBuf>,
) -> Result<SeedRun, RallyError> {
    let mut s = scenario.clone();
    s.file.seed = seed;
    let mut closed_loop = ClosedLoop::new(&s)?.sharing_the_machine(jobs);
    if let Some(path) = record {
        closed_loop = closed_loop.with_recording(path);
    }
    let result = closed_loop.run(|_, _| {})?;
    let summary = Summary::new(&s, &result);
    Ok(SeedRun {
        scenario: s,
        result,
        summary,
    })
}

impl ScenarioReport {
    /// The report of `runs` of `scenario`.
    pub fn of(scenario: &Scenario, runs: &[SeedRun], wall_s: f64) -> ScenarioReport {
        let figures: Vec<RunFigures> = runs
            .iter()
            .map(|r| run_figures(&r.scenario, &r.result, &r.summary.faults))
            .collect();
        let stats = SeedStats::of(&figures);
        let assertions = check_seeds(scenario.file.assert.as_ref(), &figures);
        let briefs: Vec<RunBrief> = runs
            .iter()
            .map(|r| RunBrief {
                seed: r.scenario.file.seed,
                passed: r.summary.passed,
                laps_completed: r.summary.laps_completed,
                lap_times_s: r.summary.lap_times_s.clone(),
                crashes: r.summary.crashes.len(),
                position_error_mean_m: r.summary.position_error_m.mean,
                position_error_p95_m: r.summary.position_error_m.p95,
                estimator_outcome: r.summary.estimator_outcome,
                failed: r
                    .summary
                    .assertions
                    .iter()
                    .filter(|a| !a.passed)
                    .map(|a| a.describe())
                    .collect(),
            })
            .collect();
        let means: Vec<f64> = briefs.iter().map(|b| b.position_error_mean_m).collect();
        let p95s: Vec<f64> = briefs.iter().map(|b| b.position_error_p95_m).collect();
        let (mean, sd) = (crate::sweep::mean(&means), crate::sweep::sd(&means));
        ScenarioReport {
            scenario: scenario.name.clone(),
            file: scenario.path.display().to_string(),
            passed: briefs.iter().all(|b| b.passed) && assertions.iter().all(|a| a.passed),
            stats,
            position_error_mean_m: mean,
            position_error_sd_m: sd,
            position_error_p95_m: crate::sweep::mean(&p95s),
            position_error_p95_sd_m: crate::sweep::sd(&p95s),
            lost_runs: briefs
                .iter()
                .filter(|b| b.estimator_outcome != crate::scoring_errors::EstimatorOutcome::Tracked)
                .count(),
            assertions,
            runs: briefs,
            wall_s,
        }
    }
}

//! `rally suite`: every scenario of a directory, in parallel, with a table, a markdown report
//! and JUnit XML.

use super::repeat::{run_seed, seeds_of, ScenarioReport, SeedRun};
use crate::report::write_run;
use crate::scenario::Scenario;
use crate::RallyError;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A suite's results.
#[derive(Debug, Clone, Serialize)]
pub struct SuiteReport {
    /// The suite directory.
    pub suite: String,
    /// Every scenario, in file order.
    pub scenarios: Vec<ScenarioReport>,
    /// Whether every scenario passed.
    pub passed: bool,
    /// Wall time, s.
    pub wall_s: f64,
}

/// The scenario files of a suite directory: its `*.yaml` files, sorted by name.
pub fn find_scenarios(dir: &Path) -> Result<Vec<PathBuf>, RallyError> {
    let entries = std::fs::read_dir(dir).map_err(|e| RallyError::io(dir, e))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
        .collect();
    files.sort();
    Ok(files)
}

/// Loads every scenario of `dir` (all are checked before anything runs), runs each over its
/// seeds in a pool of `jobs` threads, writes each run's outputs under `out/<scenario>/` and
/// returns the report. `done()` is called as each run finishes; `total` receives the number of
/// runs first.
pub fn run_suite(
    dir: &Path,
    out: &Path,
    jobs: usize,
    total: &dyn Fn(usize),
    done: &(dyn Fn() + Sync),
) -> Result<SuiteReport, RallyError> {
    let wall0 = Instant::now();
    let files = find_scenarios(dir)?;
    let scenarios: Vec<Scenario> = files.iter().map(Scenario::load).collect::<Result<_, _>>()?;
    total(
        scenarios
            .iter()
            .map(|s| s.file.seeds.unwrap_or(1) as usize)
            .sum(),
    );
    // Every run of every scenario in one queue, `jobs` at a time, then grouped back.
    let runs: Vec<(usize, u64)> = scenarios
        .iter()
        .enumerate()
        .flat_map(|(k, s)| seeds_of(s).into_iter().map(move |seed| (k, seed)))
        .collect();
    let done_runs = crate::jobs::run_parallel(runs.len(), jobs, |i| {
        let (k, seed) = runs[i];
        let s = &scenarios[k];
        let dir = out.join(run_dir(&s.name, s.file.seeds.unwrap_or(1) as usize, seed));
        let run = run_seed(s, seed, jobs, super::repeat::record_path(s, &dir))?;
        done();
        Ok(run)
    })?;
    let mut grouped: Vec<Vec<SeedRun>> = scenarios.iter().map(|_| Vec::new()).collect();
    for ((k, _), run) in runs.iter().zip(done_runs) {
        grouped[*k].push(run);
    }
    let mut reports = Vec::with_capacity(scenarios.len());
    for (s, runs) in scenarios.iter().zip(&grouped) {
        for r in runs {
            let d = out.join(run_dir(&s.name, runs.len(), r.scenario.file.seed));
            write_run(&d, &r.scenario, &r.result, &r.summary)?;
        }
        // The scenario's wall time: its runs' wall times added (they ran among the others).
        let wall: f64 = runs.iter().map(|r| r.result.wall_s).sum();
        reports.push(ScenarioReport::of(s, runs, wall));
    }
    Ok(SuiteReport {
        suite: dir.display().to_string(),
        passed: reports.iter().all(|r| r.passed),
        scenarios: reports,
        wall_s: wall0.elapsed().as_secs_f64(),
    })
}

/// Where a suite writes a run, relative to its output directory: `<scenario>/` for a scenario
/// of one run, `<scenario>/seed-<seed>/` for each run of one over several seeds.
pub fn run_dir(scenario: &str, runs: usize, seed: u64) -> PathBuf {
    let dir = PathBuf::from(scenario);
    if runs > 1 {
        dir.join(format!("seed-{seed}"))
    } else {
        dir
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "-".into())
}

/// The suite as a markdown table plus the failures in detail.
pub fn report_markdown(r: &SuiteReport) -> String {
    let mut s = format!(
        "# Suite `{}`: {}\n\n{} scenarios, {:.0} s wall.\n\n| scenario | verdict | runs | laps | lap mean (s) | lap sd (s) | lap p90 (s) | crash rate [95% CI] | stall rate | error mean (m) |\n| --- | --- | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: |\n",
        r.suite,
        if r.passed { "PASS" } else { "FAIL" },
        r.scenarios.len(),
        r.wall_s
    );
    for sc in &r.scenarios {
        let st = &sc.stats;
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {:.2} [{:.2}, {:.2}] | {:.2} | {:.3} |\n",
            sc.scenario,
            if sc.passed { "pass" } else { "FAIL" },
            st.runs,
            st.laps,
            opt(st.lap_time_mean_s, 2),
            opt(st.lap_time_sd_s, 2),
            opt(st.lap_time_p90_s, 2),
            st.crash_rate,
            st.crash_rate_ci[0],
            st.crash_rate_ci[1],
            st.stall_rate,
            sc.position_error_mean_m
        ));
    }
    let failures: Vec<String> = failure_lines(r);
    if !failures.is_empty() {
        s.push_str("\n## Failures\n\n");
        for f in failures {
            s.push_str(&format!("- {f}\n"));
        }
    }
    s
}

/// One line per failed assertion: scenario, run and measured value.
pub fn failure_lines(r: &SuiteReport) -> Vec<String> {
    let mut out = Vec::new();
    for sc in &r.scenarios {
        for run in &sc.runs {
            for f in &run.failed {
                out.push(format!("{} (seed {}): {f}", sc.scenario, run.seed));
            }
        }
        for a in sc.assertions.iter().filter(|a| !a.passed) {
            out.push(format!(
                "{} (over {} seeds): {}",
                sc.scenario,
                sc.runs.len(),
                a.describe()
            ));
        }
    }
    out
}

//! Baselines: a suite's figures recorded to a committed file, and the check that fails when lap
//! times or crash rates regress beyond what the seeds' spread explains.

use super::run_suite::SuiteReport;
use crate::sweep::wilson;
use crate::RallyError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Lap time differences below this are never a regression, s.
const LAP_ABS_TOLERANCE_S: f64 = 0.05;
/// ... nor below this fraction of the baseline's lap time.
const LAP_REL_TOLERANCE: f64 = 0.005;
/// Standard errors of the difference of means that a regression must exceed.
const LAP_SIGMAS: f64 = 3.0;

/// One scenario's recorded figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaselineEntry {
    /// Runs (seeds).
    pub runs: usize,
    /// Laps timed over all runs.
    pub laps: usize,
    /// Mean lap time, s.
    pub lap_time_mean_s: Option<f64>,
    /// Standard deviation of the lap times, s.
    pub lap_time_sd_s: Option<f64>,
    /// Runs with a crash.
    pub crashed_runs: usize,
    /// Fraction of runs with a crash.
    pub crash_rate: f64,
    /// Mean position error, m.
    pub position_error_mean_m: f64,
}

/// A baseline file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Baseline {
    /// The suite it was recorded from.
    pub suite: String,
    /// The command that recorded it.
    pub recorded_with: String,
    /// Scenario name -> figures.
    pub scenarios: BTreeMap<String, BaselineEntry>,
}

impl Baseline {
    /// The baseline of a suite's results.
    pub fn of(report: &SuiteReport, command: &str) -> Baseline {
        Baseline {
            suite: report.suite.clone(),
            recorded_with: command.to_owned(),
            scenarios: report
                .scenarios
                .iter()
                .map(|s| {
                    (
                        s.scenario.clone(),
                        BaselineEntry {
                            runs: s.stats.runs,
                            laps: s.stats.laps,
                            lap_time_mean_s: s.stats.lap_time_mean_s,
                            lap_time_sd_s: s.stats.lap_time_sd_s,
                            crashed_runs: s.stats.crashed_runs,
                            crash_rate: s.stats.crash_rate,
                            position_error_mean_m: s.position_error_mean_m,
                        },
                    )
                })
                .collect(),
        }
    }

    /// Reads a baseline file.
    pub fn load(path: &Path) -> Result<Baseline, RallyError> {
        let text = std::fs::read_to_string(path).map_err(|e| RallyError::io(path, e))?;
        serde_yaml::from_str(&text).map_err(|e| RallyError::yaml(path, &e))
    }
}

/// How a scenario compares with its baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Within tolerance.
    Ok,
    /// Worse beyond tolerance.
    Regressed,
    /// Not in the baseline (recorded on the next `rally baseline`).
    New,
    /// In the baseline but not in the suite.
    Missing,
}

/// One scenario's comparison.
#[derive(Debug, Clone, Serialize)]
pub struct CheckRow {
    /// Scenario.
    pub scenario: String,
    /// The verdict.
    pub verdict: Verdict,
    /// What changed and by how much, in words.
    pub detail: Vec<String>,
}

/// Compares a suite's results with a baseline.
pub fn check_against(report: &SuiteReport, baseline: &Baseline) -> Vec<CheckRow> {
    let mut rows = Vec::new();
    for s in &report.scenarios {
        let Some(b) = baseline.scenarios.get(&s.scenario) else {
            rows.push(CheckRow {
                scenario: s.scenario.clone(),
                verdict: Verdict::New,
                detail: vec!["no baseline".into()],
            });
            continue;
        };
        let st = &s.stats;
        let mut detail = Vec::new();
        let mut regressed = false;
        match (st.lap_time_mean_s, b.lap_time_mean_s) {
            (Some(now), Some(base)) => {
                let se = (b.lap_time_sd_s.unwrap_or(0.0).powi(2) / b.laps.max(1) as f64
                    + st.lap_time_sd_s.unwrap_or(0.0).powi(2) / st.laps.max(1) as f64)
                    .sqrt();
                let tol = (LAP_SIGMAS * se)
                    .max(LAP_ABS_TOLERANCE_S)
                    .max(LAP_REL_TOLERANCE * base);
                let d = now - base;
                if d > tol {
                    regressed = true;
                    detail.push(format!("lap time {now:.3} s vs {base:.3} s: {d:+.3} s ({:+.1}%), tolerance {tol:.3} s", 100.0 * d / base));
                } else {
                    detail.push(format!(
                        "lap time {now:.3} s vs {base:.3} s ({d:+.3} s, tolerance {tol:.3} s)"
                    ));
                }
            }
            (None, Some(base)) => {
                regressed = true;
                detail.push(format!("no lap completed (baseline {base:.3} s)"));
            }
            _ => {}
        }
        // Laps per run must not fall (time-outs and crashes cut laps).
        let laps_now = st.laps as f64 / st.runs.max(1) as f64;
        let laps_base = b.laps as f64 / b.runs.max(1) as f64;
        if laps_now + 1e-9 < laps_base {
            regressed = true;
            detail.push(format!("{laps_now:.2} laps per run vs {laps_base:.2}"));
        }
        // A crash rate is worse when even the low end of its 95% interval exceeds the baseline's.
        let low = wilson(st.crashed_runs, st.runs)[0];
        if st.crash_rate > b.crash_rate && low > b.crash_rate {
            regressed = true;
            detail.push(format!(
                "crash rate {:.2} ({}/{}; 95% interval from {low:.2}) vs {:.2}",
                st.crash_rate, st.crashed_runs, st.runs, b.crash_rate
            ));
        } else {
            detail.push(format!(
                "crash rate {:.2} vs {:.2}",
                st.crash_rate, b.crash_rate
            ));
        }
        rows.push(CheckRow {
            scenario: s.scenario.clone(),
            verdict: if regressed {
                Verdict::Regressed
            } else {
                Verdict::Ok
            },
            detail,
        });
    }
    for name in baseline.scenarios.keys() {
        if !report.scenarios.iter().any(|s| &s.scenario == name) {
            rows.push(CheckRow {
                scenario: name.clone(),
                verdict: Verdict::Missing,
                detail: vec!["in the baseline, not in the suite".into()],
            });
        }
    }
    rows
}

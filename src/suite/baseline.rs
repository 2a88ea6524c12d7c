//! Baselines: a suite's figures recorded to a committed file, and the check that fails when lap
//! times, laps, crash rates, position errors or estimator outcomes regress beyond what the seeds'
//! spread explains, or when the suite and the baseline do not hold the same scenarios.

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
/// Standard errors of the difference of means that a regression must exceed (lap times and
/// position errors alike).
const SIGMAS: f64 = 3.0;
/// Position-error increases below this are never a regression, m ...
const ERROR_ABS_TOLERANCE_M: f64 = 0.03;
/// ... nor below this fraction of the baseline's error.
const ERROR_REL_TOLERANCE: f64 = 0.15;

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
    /// Runs with a stall (a baseline recorded before stalls were counted reads 0).
    #[serde(default)]
    pub stalled_runs: usize,
    /// Mean over runs of the mean position error, m.
    pub position_error_mean_m: f64,
    /// Standard deviation over runs of the mean position error, m.
    pub position_error_sd_m: f64,
    /// Mean over runs of the 95th-percentile position error, m.
    pub position_error_p95_m: f64,
    /// Standard deviation over runs of the 95th-percentile position error, m (a baseline
    /// recorded before it was kept reads 0: only the suite's own spread then counts).
    #[serde(default)]
    pub position_error_p95_sd_m: f64,
    /// Runs whose estimator was lost or failed to initialise.
    pub lost_runs: usize,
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
                            stalled_runs: s.stats.stalled_runs,
                            position_error_mean_m: s.position_error_mean_m,
                            position_error_sd_m: s.position_error_sd_m,
                            position_error_p95_m: s.position_error_p95_m,
                            position_error_p95_sd_m: s.position_error_p95_sd_m,
                            lost_runs: s.lost_runs,
                        },
                    )
                })
                .collect(),
        }
    }

    /// Reads a baseline file.
    pub fn load(path: &Path) -> Result<Baseline, RallyError> {
        let text = std::fs::read_to_string(path).map_err(|e| RallyError::io(path, e))?;
        crate::scenario::located::from_yaml_str(&text, path)
    }
}

/// The standard error of the difference of two means, each given as (sd, samples).
fn standard_error_of_difference(base: (f64, usize), now: (f64, usize)) -> f64 {
    (base.0.powi(2) / base.1.max(1) as f64 + now.0.powi(2) / now.1.max(1) as f64).sqrt()
}

/// How far a figure may rise before it regresses: the larger of [`SIGMAS`] standard errors of
/// the difference, an absolute floor and a share of the baseline's value.
fn tolerance(se: f64, floor: f64, relative: f64, base: f64) -> f64 {
    (SIGMAS * se).max(floor).max(relative * base)
}
/// How a scenario compares with its baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Within tolerance.
    Ok,
    /// Worse beyond tolerance.
    Regressed,
    /// Not in the baseline: fails the check unless new scenarios are allowed (record it with
    /// `rally baseline`).
    New,
    /// In the baseline but not in the suite (renamed or deleted): fails the check.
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

/// Whether `k` of `n` runs is a worse rate of `what` than `base`: the rate is higher and so is
/// the low end of its Wilson 95% interval; and the comparison as the check prints it.
fn rate_regression(what: &str, k: usize, n: usize, base: f64) -> (bool, String) {
    let rate = k as f64 / n.max(1) as f64;
    let low = wilson(k, n)[0];
    (
        rate > base && low > base,
        format!("{what} rate {rate:.2} ({k}/{n}; 95% interval from {low:.2}) vs {base:.2}"),
    )
}

/// Compares a suite's results with a baseline.
pub fn check_against(report: &SuiteReport, baseline: &Baseline) -> Vec<CheckRow> {
    let mut rows = Vec::new();
    for s in &report.scenarios {
        let Some(b) = baseline.scenarios.get(&s.scenario) else {
            rows.push(CheckRow {
                scenario: s.scenario.clone(),
                verdict: Verdict::New,
                detail: vec!["not in the baseline (record it with `rally baseline`)".into()],
            });
            continue;
        };
        let st = &s.stats;
        let mut detail = Vec::new();
        let mut regressed = false;
        // Every compared figure goes into the detail; a worse one is marked and regresses.
        let mut compare = |worse: bool, text: String| {
            regressed |= worse;
            detail.push(if worse {
                format!("{text}: REGRESSED")
            } else {
                text
            });
        };
        match (st.lap_time_mean_s, b.lap_time_mean_s) {
            (Some(now), Some(base)) => {
                let se = standard_error_of_difference(
                    (b.lap_time_sd_s.unwrap_or(0.0), b.laps),
                    (st.lap_time_sd_s.unwrap_or(0.0), st.laps),
                );
                let tol = tolerance(se, LAP_ABS_TOLERANCE_S, LAP_REL_TOLERANCE, base);
                let d = now - base;
                compare(
                    d > tol,
                    format!(
                        "lap time {now:.3} s vs {base:.3} s ({d:+.3} s, {:+.1}%, tolerance {tol:.3} s)",
                        100.0 * d / base
                    ),
                );
            }
            (None, Some(base)) => {
                compare(true, format!("no lap completed (baseline {base:.3} s)"));
            }
            _ => {}
        }
        // Laps per run must not fall (time-outs and crashes cut laps).
        let laps_now = st.laps as f64 / st.runs.max(1) as f64;
        let laps_base = b.laps as f64 / b.runs.max(1) as f64;
        compare(
            laps_now + 1e-9 < laps_base,
            format!("{laps_now:.2} laps per run vs {laps_base:.2}"),
        );
        // Position error, mean and p95: an increase beyond the runs' spread of that very figure
        // and a small floor. (A run's p95 varies far more from seed to seed, and from machine
        // to machine where the network's bits do, than its mean.)
        let se_of = |base_sd: f64, now_sd: f64| {
            standard_error_of_difference((base_sd, b.runs), (now_sd, st.runs))
        };
        for (what, now, base, se) in [
            (
                "position error mean",
                s.position_error_mean_m,
                b.position_error_mean_m,
                se_of(b.position_error_sd_m, s.position_error_sd_m),
            ),
            (
                "position error p95",
                s.position_error_p95_m,
                b.position_error_p95_m,
                se_of(b.position_error_p95_sd_m, s.position_error_p95_sd_m),
            ),
        ] {
            let tol = tolerance(se, ERROR_ABS_TOLERANCE_M, ERROR_REL_TOLERANCE, base);
            let d = now - base;
            compare(
                d > tol || !now.is_finite(),
                format!("{what} {now:.3} m vs {base:.3} m ({d:+.3} m, tolerance {tol:.3} m)"),
            );
        }
        // A larger share of runs whose estimator is lost fails (shares, as laps and crashes
        // are compared per run: the suite may run another number of seeds than the baseline).
        compare(
            s.lost_runs * b.runs > b.lost_runs * st.runs,
            format!(
                "estimator lost in {} of {} runs vs {} of {}",
                s.lost_runs, st.runs, b.lost_runs, b.runs
            ),
        );
        // A crash rate is worse when even the low end of its 95% interval exceeds the baseline's;
        // stalls likewise, apart from crashes.
        let (worse, text) = rate_regression("crash", st.crashed_runs, st.runs, b.crash_rate);
        compare(worse, text);
        let base_stall = b.stalled_runs as f64 / b.runs.max(1) as f64;
        let (worse, text) = rate_regression("stall", st.stalled_runs, st.runs, base_stall);
        compare(worse, text);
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
                detail: vec!["in the baseline, not in the suite (renamed or removed?)".into()],
            });
        }
    }
    rows
}

impl CheckRow {
    /// Whether this row fails the check (`allow_new`: scenarios not in the baseline pass).
    pub fn fails(&self, allow_new: bool) -> bool {
        match self.verdict {
            Verdict::Ok => false,
            Verdict::New => !allow_new,
            Verdict::Regressed | Verdict::Missing => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assertions::SeedStats;
    use crate::suite::repeat::ScenarioReport;

    /// A scenario of two runs, two laps of 20 s each, with this error and lost count.
    fn scenario(name: &str, error_mean: f64, error_p95: f64, lost_runs: usize) -> ScenarioReport {
        ScenarioReport {
            scenario: name.into(),
            file: format!("{name}.yaml"),
            passed: true,
            stats: SeedStats {
                runs: 2,
                laps: 4,
                lap_time_mean_s: Some(20.0),
                lap_time_sd_s: Some(0.1),
                ..SeedStats::default()
            },
            position_error_mean_m: error_mean,
            position_error_sd_m: 0.01,
            position_error_p95_m: error_p95,
            position_error_p95_sd_m: 0.01,
            lost_runs,
            assertions: Vec::new(),
            runs: Vec::new(),
            wall_s: 1.0,
        }
    }

    fn suite(scenarios: Vec<ScenarioReport>) -> SuiteReport {
        SuiteReport {
            suite: "s".into(),
            scenarios,
            passed: true,
            wall_s: 1.0,
        }
    }

    fn verdicts(now: Vec<ScenarioReport>, base: Vec<ScenarioReport>) -> Vec<(String, Verdict)> {
        let b = Baseline::of(&suite(base), "test");
        check_against(&suite(now), &b)
            .into_iter()
            .map(|r| (r.scenario, r.verdict))
            .collect()
    }

    /// A scenario of `runs` runs and `laps` laps in all, with this lap-time mean and spread, no
    /// estimator error spread and no crash.
    fn laps_of(runs: usize, laps: usize, mean: Option<f64>, sd: f64) -> ScenarioReport {
        let mut s = scenario("lap", 0.1, 0.2, 0);
        s.stats.runs = runs;
        s.stats.laps = laps;
        s.stats.lap_time_mean_s = mean;
        s.stats.lap_time_sd_s = mean.map(|_| sd);
        s
    }

    /// The verdict of one scenario against its baseline.
    fn verdict(now: ScenarioReport, base: ScenarioReport) -> Verdict {
        let v = verdicts(vec![now], vec![base]);
        assert_eq!(v.len(), 1, "{v:?}");
        v[0].1
    }

    /// A slower mean lap regresses only beyond the largest of three standard errors of the
    /// difference of the means, 0.05 s and 0.5% of the baseline; exactly the tolerance is within.
    #[test]
    fn a_slower_lap_time_regresses_only_beyond_its_tolerance() {
        let lap = |mean: f64, sd: f64| laps_of(2, 4, Some(mean), sd);
        // sd 0.1 s over 4 laps on both sides: se = sqrt(0.01 / 4 + 0.01 / 4) = 0.0707 s, so the
        // tolerance is 3 se = 0.212 s (above 0.05 s and 0.1 s).
        assert_eq!(verdict(lap(20.21, 0.1), lap(20.0, 0.1)), Verdict::Ok);
        assert_eq!(
            verdict(lap(20.215, 0.1), lap(20.0, 0.1)),
            Verdict::Regressed
        );
        // No spread: a 100 s lap may slow by 0.5 s (0.5%) ...
        assert_eq!(verdict(lap(100.4, 0.0), lap(100.0, 0.0)), Verdict::Ok);
        assert_eq!(
            verdict(lap(100.6, 0.0), lap(100.0, 0.0)),
            Verdict::Regressed
        );
        // ... and a 5 s lap by 0.05 s (the absolute floor).
        assert_eq!(verdict(lap(5.04, 0.0), lap(5.0, 0.0)), Verdict::Ok);
        assert_eq!(verdict(lap(5.06, 0.0), lap(5.0, 0.0)), Verdict::Regressed);
        // Baseline sd 1 s over 4 laps, none now: se = 0.5 s, tolerance 1.5 s, which a slowdown of
        // exactly 1.5 s does not exceed.
        assert_eq!(verdict(lap(101.5, 0.0), lap(100.0, 1.0)), Verdict::Ok);
    }

    /// No lap completed where the baseline timed laps regresses, and says so (here with the same
    /// lap count, so that only the missing lap time can fail it).
    #[test]
    fn no_lap_time_where_the_baseline_had_one_is_a_regression() {
        let b = Baseline::of(&suite(vec![laps_of(2, 4, Some(20.0), 0.1)]), "test");
        let rows = check_against(&suite(vec![laps_of(2, 4, None, 0.0)]), &b);
        assert_eq!(rows[0].verdict, Verdict::Regressed);
        assert!(
            rows[0]
                .detail
                .iter()
                .any(|d| d.contains("no lap completed")),
            "{:?}",
            rows[0].detail
        );
    }

    /// Laps are compared per run: four runs with 6 laps in all (1.5 per run) against two runs
    /// with 4 (2 per run) regress although the total is higher; 8 laps in four runs do not.
    #[test]
    fn fewer_laps_per_run_is_a_regression() {
        let base = || laps_of(2, 4, Some(20.0), 0.0);
        assert_eq!(
            verdict(laps_of(4, 6, Some(20.0), 0.0), base()),
            Verdict::Regressed
        );
        assert_eq!(verdict(laps_of(4, 8, Some(20.0), 0.0), base()), Verdict::Ok);
    }

    /// The position-error tolerance widens with the runs' spread: with sd 0.1 m over 2 runs on
    /// both sides se is 0.1 m and the tolerance 0.3 m; with sd 0.5 m it is 1.5 m, and an increase
    /// of exactly that is within it.
    #[test]
    fn the_position_error_tolerance_follows_the_spread_of_the_runs() {
        let err = |e: f64, sd: f64| {
            let mut s = scenario("pf", e, e, 0);
            s.position_error_sd_m = sd;
            s.position_error_p95_sd_m = sd;
            s
        };
        assert_eq!(verdict(err(0.79, 0.1), err(0.5, 0.1)), Verdict::Ok);
        assert_eq!(verdict(err(0.81, 0.1), err(0.5, 0.1)), Verdict::Regressed);
        assert_eq!(verdict(err(2.5, 0.5), err(1.0, 0.5)), Verdict::Ok);
    }

    /// The p95's tolerance is its own spread's, not the mean's: runs whose means agree to
    /// 1 cm but whose p95s spread by 0.2 m (sd) may move their p95 by 3 x 0.2 = 0.6 m (2 runs on
    /// both sides: se 0.2 m); with the p95s as close as the means, 0.1 m more regresses.
    #[test]
    fn the_p95_tolerance_follows_the_spread_of_the_p95() {
        let err = |mean: f64, p95: f64, p95_sd: f64| {
            let mut s = scenario("pf", mean, p95, 0);
            s.position_error_sd_m = 0.01;
            s.position_error_p95_sd_m = p95_sd;
            s
        };
        assert_eq!(
            verdict(err(0.3, 1.19, 0.2), err(0.3, 0.6, 0.2)),
            Verdict::Ok
        );
        assert_eq!(
            verdict(err(0.3, 1.21, 0.2), err(0.3, 0.6, 0.2)),
            Verdict::Regressed
        );
        assert_eq!(
            verdict(err(0.3, 0.7, 0.01), err(0.3, 0.6, 0.01)),
            Verdict::Regressed
        );
        // The mean's own tolerance is not widened by the p95's spread.
        assert_eq!(
            verdict(err(0.4, 0.6, 0.2), err(0.3, 0.6, 0.2)),
            Verdict::Regressed
        );
    }

    /// A higher crash rate regresses only when the low end of its Wilson 95% interval is above
    /// the baseline's rate: 4 crashes in 4 runs (interval from 0.51) against none do; 1 in 2
    /// (from 0.09) against 1 in 4 (0.25) does not, although its rate is twice as high.
    #[test]
    fn a_crash_rate_regresses_when_its_interval_clears_the_baseline() {
        let crashes = |runs: usize, crashed: usize| {
            let mut s = laps_of(runs, 2 * runs, Some(20.0), 0.1);
            s.stats.crashed_runs = crashed;
            s.stats.crash_rate = crashed as f64 / runs as f64;
            s
        };
        assert_eq!(verdict(crashes(4, 4), crashes(4, 0)), Verdict::Regressed);
        assert_eq!(verdict(crashes(2, 1), crashes(4, 1)), Verdict::Ok);
        assert_eq!(verdict(crashes(4, 0), crashes(4, 1)), Verdict::Ok);
    }

    /// Stalls are compared like crashes, apart from them: 3 stalled runs of 4 (interval from
    /// 0.30) against none regress; 1 of 2 (from 0.09) against 1 of 4 (0.25) does not.
    #[test]
    fn a_stall_rate_regresses_when_its_interval_clears_the_baseline() {
        let stalls = |runs: usize, stalled: usize| {
            let mut s = laps_of(runs, 2 * runs, Some(20.0), 0.1);
            s.stats.stalled_runs = stalled;
            s.stats.stall_rate = stalled as f64 / runs as f64;
            s
        };
        assert_eq!(verdict(stalls(4, 3), stalls(4, 0)), Verdict::Regressed);
        assert_eq!(verdict(stalls(2, 1), stalls(4, 1)), Verdict::Ok);
        assert_eq!(verdict(stalls(4, 0), stalls(4, 2)), Verdict::Ok);
    }

    #[test]
    fn a_worse_estimator_is_a_regression() {
        let base = || vec![scenario("pf", 0.10, 0.25, 0)];
        let ok = verdicts(vec![scenario("pf", 0.11, 0.26, 0)], base());
        assert_eq!(ok, [("pf".to_string(), Verdict::Ok)]);
        let doubled = verdicts(vec![scenario("pf", 0.20, 0.26, 0)], base());
        assert_eq!(doubled[0].1, Verdict::Regressed, "mean error doubled");
        let tail = verdicts(vec![scenario("pf", 0.10, 0.40, 0)], base());
        assert_eq!(tail[0].1, Verdict::Regressed, "p95 error up by 60%");
        let lost = verdicts(vec![scenario("pf", 0.10, 0.25, 1)], base());
        assert_eq!(lost[0].1, Verdict::Regressed, "a newly lost run");
        // Below the floor: truth runs at 0 m stay at 0 m; 2 cm more is noise.
        let truth = verdicts(
            vec![scenario("t", 0.02, 0.02, 0)],
            vec![scenario("t", 0.0, 0.0, 0)],
        );
        assert_eq!(truth[0].1, Verdict::Ok);
    }

    /// With no spread between runs, the error's tolerance is the larger of the 3 cm floor and
    /// 15% of the baseline: each term decides one of these cases.
    #[test]
    fn the_error_floor_and_share_each_bound_the_tolerance() {
        let exact = |e: f64| {
            let mut s = scenario("e", e, e, 0);
            s.position_error_sd_m = 0.0;
            s
        };
        assert_eq!(verdict(exact(0.02), exact(0.0)), Verdict::Ok);
        assert_eq!(verdict(exact(0.04), exact(0.0)), Verdict::Regressed);
        assert_eq!(verdict(exact(1.14), exact(1.0)), Verdict::Ok);
        assert_eq!(verdict(exact(1.16), exact(1.0)), Verdict::Regressed);
    }

    /// Lost runs are compared as shares: the one run of a single-seed suite lost against one
    /// of four in the baseline regresses; one of four against one of two does not.
    #[test]
    fn lost_runs_are_compared_as_shares_of_the_runs() {
        let lost = |runs: usize, lost: usize| {
            let mut s = laps_of(runs, 2 * runs, Some(20.0), 0.1);
            s.lost_runs = lost;
            s
        };
        assert_eq!(verdict(lost(1, 1), lost(4, 1)), Verdict::Regressed);
        assert_eq!(verdict(lost(4, 1), lost(2, 1)), Verdict::Ok);
    }

    #[test]
    fn missing_and_new_scenarios_fail_unless_new_ones_are_allowed() {
        let b = Baseline::of(&suite(vec![scenario("old", 0.1, 0.2, 0)]), "test");
        let rows = check_against(&suite(vec![scenario("renamed", 0.1, 0.2, 0)]), &b);
        let get = |name: &str| rows.iter().find(|r| r.scenario == name).unwrap();
        assert_eq!(get("old").verdict, Verdict::Missing);
        assert_eq!(get("renamed").verdict, Verdict::New);
        assert!(get("old").fails(true) && get("old").fails(false));
        assert!(get("renamed").fails(false) && !get("renamed").fails(true));
    }

    #[test]
    fn every_compared_figure_is_printed_with_its_tolerance() {
        let b = Baseline::of(&suite(vec![scenario("pf", 0.1, 0.2, 0)]), "test");
        let rows = check_against(&suite(vec![scenario("pf", 0.1, 0.2, 0)]), &b);
        let text = rows[0].detail.join("; ");
        for what in [
            "lap time",
            "laps per run",
            "position error mean",
            "position error p95",
            "estimator lost",
            "crash rate",
        ] {
            assert!(text.contains(what), "{what} missing from: {text}");
        }
        assert!(text.matches("tolerance").count() >= 3, "{text}");
    }
}

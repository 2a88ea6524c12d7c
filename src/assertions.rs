//! What a scenario asserts about its run (or its runs over seeds), each checked against the
//! measured value and reported with its verdict.

use serde::{Deserialize, Serialize};

/// The `assert:` section of a scenario. Every bound is optional; per-run bounds must hold in
/// every run, the `*_rate` and `*_mean`/`*_p90` bounds apply to the runs over all seeds.
///
/// The section adds to the default checks (the run completed, the laps asked for, no crash,
/// the estimator never lost): a bound given here replaces the default of the same check,
/// `filter_never_lost: false` turns that one off, and `defaults: false` turns them all off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AssertFile {
    /// Whether the default checks apply as well (default true).
    pub defaults: bool,
    /// At least this many laps completed.
    pub min_laps: Option<usize>,
    /// Every lap at most this long, s.
    pub max_lap_time_s: Option<f64>,
    /// Best lap at most this long, s.
    pub max_best_lap_s: Option<f64>,
    /// At most this many crash events.
    pub max_crashes: Option<usize>,
    /// At most this many stalls (a stall under `crash_policy: end` also fails `completed`).
    pub max_stalls: Option<usize>,
    /// Mean position error at most, m.
    pub max_position_error_mean_m: Option<f64>,
    /// 95th-percentile position error at most, m.
    pub max_position_error_p95_m: Option<f64>,
    /// Largest position error at most, m.
    pub max_position_error_max_m: Option<f64>,
    /// After every fault ends, the estimate is back within `estimation.converged_m` of the
    /// truth within this many seconds.
    pub max_recovery_s: Option<f64>,
    /// The estimator initialises and is never lost.
    pub filter_never_lost: Option<bool>,
    /// Over seeds: the fraction of runs with a crash at most this.
    pub max_crash_rate: Option<f64>,
    /// Over seeds: mean lap time at most, s.
    pub max_lap_time_mean_s: Option<f64>,
    /// Over seeds: 90th-percentile lap time at most, s.
    pub max_lap_time_p90_s: Option<f64>,
}

impl Default for AssertFile {
    fn default() -> Self {
        AssertFile {
            defaults: true,
            min_laps: None,
            max_lap_time_s: None,
            max_best_lap_s: None,
            max_crashes: None,
            max_stalls: None,
            max_position_error_mean_m: None,
            max_position_error_p95_m: None,
            max_position_error_max_m: None,
            max_recovery_s: None,
            filter_never_lost: None,
            max_crash_rate: None,
            max_lap_time_mean_s: None,
            max_lap_time_p90_s: None,
        }
    }
}

/// One assertion's verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AssertionResult {
    /// The assertion (its field name in `assert:`).
    pub name: String,
    /// The bound, in words (`<= 37`).
    pub bound: String,
    /// The measured value (None: nothing to measure, which fails).
    pub measured: Option<f64>,
    /// Whether it holds.
    pub passed: bool,
}

impl AssertionResult {
    /// `measured <= bound`.
    pub fn at_most(name: &str, measured: Option<f64>, bound: f64) -> Self {
        AssertionResult {
            name: name.into(),
            bound: format!("<= {bound}"),
            measured,
            passed: measured.is_some_and(|m| m <= bound),
        }
    }

    /// `measured >= bound`.
    pub fn at_least(name: &str, measured: Option<f64>, bound: f64) -> Self {
        AssertionResult {
            name: name.into(),
            bound: format!(">= {bound}"),
            measured,
            passed: measured.is_some_and(|m| m >= bound),
        }
    }

    /// `name: measured M (bound B)`, for reports.
    pub fn describe(&self) -> String {
        format!(
            "{}: measured {} (bound {})",
            self.name,
            self.measured
                .map(|m| format!("{m:.3}"))
                .unwrap_or_else(|| "nothing".into()),
            self.bound
        )
    }

    /// `measured == 1` (a flag).
    pub fn holds(name: &str, value: bool) -> Self {
        AssertionResult {
            name: name.into(),
            bound: "true".into(),
            measured: Some(if value { 1.0 } else { 0.0 }),
            passed: value,
        }
    }
}

/// The per-run figures the assertions read.
#[derive(Debug, Clone, Default)]
pub struct RunFigures {
    /// Laps completed.
    pub laps: usize,
    /// Every lap time, s.
    pub lap_times_s: Vec<f64>,
    /// Crash events.
    pub crashes: usize,
    /// Stalls.
    pub stalls: usize,
    /// Position error mean, p95, max, m (None without an estimator error series).
    pub position_error: Option<[f64; 3]>,
    /// The slowest recovery after a fault, s (Some(inf) when one never recovered; None when
    /// no fault ended).
    pub worst_recovery_s: Option<f64>,
    /// The estimator tracked the car.
    pub tracked: bool,
    /// The laps asked for.
    pub laps_asked: Option<usize>,
    /// The run completed.
    pub completed: bool,
}

/// Checks the per-run assertions of `a` and, unless it turns them off, the defaults: the run
/// completed, the laps asked for, no crash, the estimator never lost.
pub fn check_run(a: Option<&AssertFile>, f: &RunFigures) -> Vec<AssertionResult> {
    let fallback = AssertFile::default();
    let a = a.unwrap_or(&fallback);
    let mut out = Vec::new();
    if a.defaults {
        out.push(AssertionResult::holds("completed", f.completed));
    }
    let min_laps = a.min_laps.or(f.laps_asked.filter(|_| a.defaults));
    let max_crashes = a.max_crashes.or(a.defaults.then_some(0));
    let never_lost = a.filter_never_lost.unwrap_or(a.defaults);
    let max_lap = f.lap_times_s.iter().copied().reduce(f64::max);
    let best = f.lap_times_s.iter().copied().reduce(f64::min);
    if let Some(b) = min_laps {
        out.push(AssertionResult::at_least(
            "min_laps",
            Some(f.laps as f64),
            b as f64,
        ));
    }
    if let Some(b) = a.max_lap_time_s {
        out.push(AssertionResult::at_most("max_lap_time_s", max_lap, b));
    }
    if let Some(b) = a.max_best_lap_s {
        out.push(AssertionResult::at_most("max_best_lap_s", best, b));
    }
    if let Some(b) = max_crashes {
        out.push(AssertionResult::at_most(
            "max_crashes",
            Some(f.crashes as f64),
            b as f64,
        ));
    }
    if let Some(b) = a.max_stalls {
        out.push(AssertionResult::at_most(
            "max_stalls",
            Some(f.stalls as f64),
            b as f64,
        ));
    }
    let e = f.position_error;
    if let Some(b) = a.max_position_error_mean_m {
        out.push(AssertionResult::at_most(
            "max_position_error_mean_m",
            e.map(|e| e[0]),
            b,
        ));
    }
    if let Some(b) = a.max_position_error_p95_m {
        out.push(AssertionResult::at_most(
            "max_position_error_p95_m",
            e.map(|e| e[1]),
            b,
        ));
    }
    if let Some(b) = a.max_position_error_max_m {
        out.push(AssertionResult::at_most(
            "max_position_error_max_m",
            e.map(|e| e[2]),
            b,
        ));
    }
    if let Some(b) = a.max_recovery_s {
        out.push(AssertionResult::at_most(
            "max_recovery_s",
            f.worst_recovery_s,
            b,
        ));
    }
    if never_lost {
        out.push(AssertionResult::holds("filter_never_lost", f.tracked));
    }
    out
}

/// Checks the over-seeds assertions of `a` on the runs' figures.
pub fn check_seeds(a: Option<&AssertFile>, runs: &[RunFigures]) -> Vec<AssertionResult> {
    let Some(a) = a else { return Vec::new() };
    let stats = SeedStats::of(runs);
    let mut out = Vec::new();
    if let Some(b) = a.max_crash_rate {
        out.push(AssertionResult::at_most(
            "max_crash_rate",
            Some(stats.crash_rate),
            b,
        ));
    }
    if let Some(b) = a.max_lap_time_mean_s {
        out.push(AssertionResult::at_most(
            "max_lap_time_mean_s",
            stats.lap_time_mean_s,
            b,
        ));
    }
    if let Some(b) = a.max_lap_time_p90_s {
        out.push(AssertionResult::at_most(
            "max_lap_time_p90_s",
            stats.lap_time_p90_s,
            b,
        ));
    }
    out
}

/// Statistics of runs over seeds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SeedStats {
    /// Runs.
    pub runs: usize,
    /// Runs with a crash.
    pub crashed_runs: usize,
    /// Fraction of runs with a crash.
    pub crash_rate: f64,
    /// Wilson 95% interval of the crash rate.
    pub crash_rate_ci: [f64; 2],
    /// Runs with a stall (counted apart from crashes).
    pub stalled_runs: usize,
    /// Fraction of runs with a stall.
    pub stall_rate: f64,
    /// Laps timed over all runs.
    pub laps: usize,
    /// Mean lap time over all laps of all runs, s.
    pub lap_time_mean_s: Option<f64>,
    /// Standard deviation of the lap times, s.
    pub lap_time_sd_s: Option<f64>,
    /// 10th, 50th and 90th percentile lap times, s.
    pub lap_time_p10_s: Option<f64>,
    /// Median lap time, s.
    pub lap_time_p50_s: Option<f64>,
    /// 90th percentile lap time, s.
    pub lap_time_p90_s: Option<f64>,
}

/// The `q` quantile of sorted `v` by linear interpolation.
fn quantile(v: &[f64], q: f64) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let x = q * (v.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x - x.floor());
    Some(v[i] + f * (v[(i + 1).min(v.len() - 1)] - v[i]))
}

impl SeedStats {
    /// The statistics of `runs`.
    pub fn of(runs: &[RunFigures]) -> SeedStats {
        let crashed = runs.iter().filter(|r| r.crashes > 0).count();
        let stalled = runs.iter().filter(|r| r.stalls > 0).count();
        let mut laps: Vec<f64> = runs
            .iter()
            .flat_map(|r| r.lap_times_s.iter().copied())
            .collect();
        laps.sort_by(f64::total_cmp);
        let n = laps.len() as f64;
        let mean = (!laps.is_empty()).then(|| laps.iter().sum::<f64>() / n);
        let sd = mean.map(|m| {
            if laps.len() < 2 {
                0.0
            } else {
                (laps.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
            }
        });
        SeedStats {
            runs: runs.len(),
            crashed_runs: crashed,
            crash_rate: if runs.is_empty() {
                0.0
            } else {
                crashed as f64 / runs.len() as f64
            },
            crash_rate_ci: crate::sweep::wilson(crashed, runs.len()),
            stalled_runs: stalled,
            stall_rate: if runs.is_empty() {
                0.0
            } else {
                stalled as f64 / runs.len() as f64
            },
            laps: laps.len(),
            lap_time_mean_s: mean,
            lap_time_sd_s: sd,
            lap_time_p10_s: quantile(&laps, 0.1),
            lap_time_p50_s: quantile(&laps, 0.5),
            lap_time_p90_s: quantile(&laps, 0.9),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(laps: &[f64], crashes: usize) -> RunFigures {
        RunFigures {
            laps: laps.len(),
            lap_times_s: laps.to_vec(),
            crashes,
            ..RunFigures::default()
        }
    }

    #[test]
    fn seed_statistics_and_their_assertions() {
        let runs = [
            run(&[10.0, 11.0], 0),
            run(&[12.0], 1),
            run(&[13.0, 14.0], 0),
        ];
        let s = SeedStats::of(&runs);
        assert_eq!((s.runs, s.crashed_runs, s.laps), (3, 1, 5));
        assert!((s.crash_rate - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(s.lap_time_mean_s, Some(12.0));
        assert_eq!(s.lap_time_p50_s, Some(12.0));
        assert!((s.lap_time_p90_s.unwrap() - 13.6).abs() < 1e-9);
        assert!((s.lap_time_sd_s.unwrap() - 2.5f64.sqrt()).abs() < 1e-12);
        // Wilson 95% for 1 of 3: [0.0615, 0.7923].
        assert!(
            (s.crash_rate_ci[0] - 0.0615).abs() < 1e-3
                && (s.crash_rate_ci[1] - 0.7923).abs() < 1e-3
        );
        let a = AssertFile {
            max_crash_rate: Some(0.3),
            max_lap_time_mean_s: Some(12.5),
            ..AssertFile::default()
        };
        let r = check_seeds(Some(&a), &runs);
        assert_eq!(r.len(), 2);
        assert!(!r[0].passed && r[0].measured == Some(1.0 / 3.0), "{r:?}");
        assert!(r[1].passed);
    }

    /// Quantiles interpolate linearly between sorted lap times (a 4 s gap, so that the weight
    /// shows); a single lap is every quantile of itself with no spread, the spread of two uses
    /// n - 1, and no lap gives no figure at all.
    #[test]
    fn lap_time_quantiles_and_spread_of_one_and_two_laps() {
        let one = SeedStats::of(&[run(&[12.5], 0)]);
        assert_eq!(
            (one.lap_time_p10_s, one.lap_time_p50_s, one.lap_time_p90_s),
            (Some(12.5), Some(12.5), Some(12.5))
        );
        assert_eq!(one.lap_time_sd_s, Some(0.0));
        let two = SeedStats::of(&[run(&[14.0], 0), run(&[10.0], 0)]);
        assert!(
            (two.lap_time_p10_s.unwrap() - 10.4).abs() < 1e-12,
            "{two:?}"
        );
        assert_eq!(two.lap_time_p50_s, Some(12.0));
        assert!(
            (two.lap_time_p90_s.unwrap() - 13.6).abs() < 1e-12,
            "{two:?}"
        );
        assert!(
            (two.lap_time_sd_s.unwrap() - 8f64.sqrt()).abs() < 1e-12,
            "{two:?}"
        );
        let none = SeedStats::of(&[run(&[], 1)]);
        assert_eq!(
            (
                none.lap_time_mean_s,
                none.lap_time_sd_s,
                none.lap_time_p90_s
            ),
            (None, None, None)
        );
    }

    #[test]
    fn without_an_assert_section_the_defaults_apply() {
        let mut f = run(&[10.0], 0);
        f.completed = true;
        f.tracked = true;
        f.laps_asked = Some(2);
        let r = check_run(None, &f);
        assert!(r.iter().any(|a| a.name == "min_laps" && !a.passed));
        f.laps = 2;
        assert!(check_run(None, &f).iter().all(|a| a.passed));
        let a = AssertFile {
            max_recovery_s: Some(1.0),
            ..AssertFile::default()
        };
        f.worst_recovery_s = Some(f64::INFINITY);
        let r = check_run(Some(&a), &f);
        assert!(
            r.iter().any(|x| x.name == "max_recovery_s" && !x.passed),
            "never recovered fails"
        );
    }

    #[test]
    fn an_assert_section_adds_to_the_defaults() {
        let mut f = run(&[10.0, 10.5], 0);
        f.completed = true;
        f.laps_asked = Some(2);
        f.tracked = false;
        let bound = AssertFile {
            max_lap_time_s: Some(11.0),
            ..AssertFile::default()
        };
        let r = check_run(Some(&bound), &f);
        let names: Vec<&str> = r.iter().map(|x| x.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "completed",
                "min_laps",
                "max_lap_time_s",
                "max_crashes",
                "filter_never_lost"
            ]
        );
        assert!(
            r.iter().any(|x| x.name == "filter_never_lost" && !x.passed),
            "a lost estimator fails a scenario that only bounds lap times"
        );
        // A bound replaces its default; `filter_never_lost: false` turns that default off.
        let own = AssertFile {
            max_crashes: Some(2),
            filter_never_lost: Some(false),
            ..AssertFile::default()
        };
        f.crashes = 1;
        let r = check_run(Some(&own), &f);
        assert!(r.iter().all(|x| x.passed), "{r:?}");
        assert!(!r.iter().any(|x| x.name == "filter_never_lost"));
        // `defaults: false` leaves only what the section names.
        let only = AssertFile {
            defaults: false,
            max_lap_time_s: Some(11.0),
            ..AssertFile::default()
        };
        assert_eq!(check_run(Some(&only), &f).len(), 1);
    }
}

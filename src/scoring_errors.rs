//! Estimator scoring: position and heading error of the estimate against the truth, and whether
//! the estimator initialised, tracked or got lost.

use serde::Serialize;

/// Mean, 95th percentile and maximum of a series.
#[derive(Debug, Clone, Copy, Default, Serialize, PartialEq)]
pub struct Stats {
    /// Mean.
    pub mean: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

impl Stats {
    /// The statistics of `values` (zeros when empty).
    pub fn of(values: &[f64]) -> Stats {
        if values.is_empty() {
            return Stats::default();
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let p95 = v[((v.len() as f64 * 0.95).ceil() as usize).clamp(1, v.len()) - 1];
        Stats {
            mean: v.iter().sum::<f64>() / v.len() as f64,
            p95,
            max: v[v.len() - 1],
        }
    }
}

/// How an estimator fared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorOutcome {
    /// Converged and stayed with the car.
    Tracked,
    /// Never got close enough within the initialisation window.
    FailedToInitialise,
    /// Converged, then lost the car.
    Lost,
}

/// Thresholds of the outcome.
#[derive(Debug, Clone, Copy)]
pub struct OutcomeRules {
    /// Error below which the estimator counts as initialised, m ...
    pub converged_m: f64,
    /// ... once it has stayed below it this long, s (a spread-out cloud's mean can pass near
    /// the car by chance).
    pub converged_for_s: f64,
    /// Time allowed to initialise, s.
    pub init_window_s: f64,
    /// After initialising, the estimator is losing the car while the estimate is off the
    /// track's surface or further from the truth than this fraction of the local width ...
    pub lost_width_fraction: f64,
    /// ... and lost once that has lasted this long, s.
    pub lost_after_s: f64,
    /// After a fault, recovered once the error stays within this, m ...
    pub recovered_m: f64,
    /// ... for this long, s.
    pub recovered_for_s: f64,
}

impl OutcomeRules {
    /// The rules a scenario's estimation settings give.
    pub fn of(e: &crate::scenario::EstimationFile) -> Self {
        OutcomeRules {
            converged_m: e.converged_m,
            converged_for_s: e.converged_for_s,
            init_window_s: e.init_window_s,
            lost_width_fraction: e.lost_width_fraction,
            lost_after_s: e.lost_after_s,
            recovered_m: e.recovered_m,
            recovered_for_s: e.recovered_for_s,
        }
    }
}

/// Where the truth and the estimate are on the track, for the lost verdict.
#[derive(Debug, Clone, Copy)]
pub struct TrackContext {
    /// The track's width at the car, m.
    pub width_m: f64,
    /// Whether the estimate lies on the track's surface.
    pub estimate_on_track: bool,
    /// Whether the car itself is on the track's surface (an estimate that follows a car off
    /// the track is not lost).
    pub truth_on_track: bool,
}

/// Tracks a condition that must hold for `hold` seconds: `since` is when it last became true
/// (None while false). Returns that start once the condition has held for `hold` at `t`.
fn held(since: &mut Option<f64>, t: f64, condition: bool, hold: f64) -> Option<f64> {
    if condition {
        let start = *since.get_or_insert(t);
        (t - start >= hold).then_some(start)
    } else {
        *since = None;
        None
    }
}

/// Accumulates the errors.
#[derive(Debug, Clone)]
pub struct ErrorTracker {
    rules: OutcomeRules,
    /// (time, track progress, position error m, heading error deg).
    pub samples: Vec<(f64, f64, f64, f64)>,
    converged_at: Option<f64>,
    below_since: Option<f64>,
    above_since: Option<f64>,
    lost_at: Option<f64>,
}

impl ErrorTracker {
    /// A tracker with these rules.
    pub fn new(rules: OutcomeRules) -> Self {
        ErrorTracker {
            rules,
            samples: Vec::new(),
            converged_at: None,
            below_since: None,
            above_since: None,
            lost_at: None,
        }
    }

    /// Records the error at time `t` (progress `s`): estimate (x, y, yaw) against the truth,
    /// with the track around them.
    pub fn record(
        &mut self,
        t: f64,
        s: f64,
        estimate: [f64; 3],
        truth: [f64; 3],
        track: TrackContext,
    ) {
        let pos = (estimate[0] - truth[0]).hypot(estimate[1] - truth[1]);
        let mut dyaw = (estimate[2] - truth[2]).rem_euclid(std::f64::consts::TAU);
        if dyaw > std::f64::consts::PI {
            dyaw = std::f64::consts::TAU - dyaw;
        }
        self.samples.push((t, s, pos, dyaw.to_degrees()));
        if self.converged_at.is_none() {
            let below = pos < self.rules.converged_m;
            self.converged_at = held(&mut self.below_since, t, below, self.rules.converged_for_s);
        }
        if self.converged_at.is_some() && self.lost_at.is_none() {
            let off_surface = !track.estimate_on_track && track.truth_on_track;
            let losing = off_surface || pos > self.rules.lost_width_fraction * track.width_m;
            if held(&mut self.above_since, t, losing, self.rules.lost_after_s).is_some() {
                self.lost_at = Some(t);
            }
        }
    }

    /// Seconds from `end` (a fault's end) until the error came within `recovered_m` to stay
    /// there for `recovered_for_s`; None when it never did before the run ended.
    pub fn recovered_after(&self, end: f64) -> Option<f64> {
        let mut since: Option<f64> = None;
        self.samples
            .iter()
            .filter(|x| x.0 >= end)
            .find_map(|&(t, _, pos, _)| {
                let within = pos <= self.rules.recovered_m;
                held(&mut since, t, within, self.rules.recovered_for_s)
            })
            .map(|start| start - end)
    }

    /// Time the estimator first converged, s.
    pub fn converged_at(&self) -> Option<f64> {
        self.converged_at
    }

    /// The outcome so far, for a run that lasted `duration_s`.
    pub fn outcome(&self) -> EstimatorOutcome {
        match (self.converged_at, self.lost_at) {
            (Some(t), _) if t > self.rules.init_window_s => EstimatorOutcome::FailedToInitialise,
            (None, _) => EstimatorOutcome::FailedToInitialise,
            (Some(_), Some(_)) => EstimatorOutcome::Lost,
            (Some(_), None) => EstimatorOutcome::Tracked,
        }
    }

    /// Position error statistics, m (from the first convergence on, so that a global
    /// initialisation's search does not swamp the tracking figures).
    pub fn position_stats(&self) -> Stats {
        Stats::of(&self.after_convergence().map(|s| s.2).collect::<Vec<_>>())
    }

    /// Heading error statistics, degrees (from the first convergence on).
    pub fn heading_stats(&self) -> Stats {
        Stats::of(&self.after_convergence().map(|s| s.3).collect::<Vec<_>>())
    }

    fn after_convergence(&self) -> impl Iterator<Item = &(f64, f64, f64, f64)> {
        let t0 = self.converged_at.unwrap_or(f64::INFINITY);
        self.samples.iter().filter(move |s| s.0 >= t0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RULES: OutcomeRules = OutcomeRules {
        converged_m: 1.0,
        converged_for_s: 0.5,
        init_window_s: 5.0,
        lost_width_fraction: 0.5,
        lost_after_s: 1.0,
        recovered_m: 1.0,
        recovered_for_s: 1.0,
    };
    /// A 6 m wide track, the estimate on it.
    const ON: TrackContext = TrackContext {
        width_m: 6.0,
        estimate_on_track: true,
        truth_on_track: true,
    };

    /// Records an error of `error_x` m (along x, heading right) every 0.1 s over the ticks `ks`.
    fn hold(t: &mut ErrorTracker, ks: std::ops::Range<i32>, error_x: f64, ctx: TrackContext) {
        for k in ks {
            t.record(k as f64 * 0.1, 0.0, [error_x, 0.0, 0.0], [0.0; 3], ctx);
        }
    }

    #[test]
    fn stats_and_outcomes() {
        let s = Stats::of(&(1..=100).map(|v| v as f64).collect::<Vec<_>>());
        assert_eq!((s.mean, s.p95, s.max), (50.5, 95.0, 100.0));
        let mut t = ErrorTracker::new(RULES);
        for k in 0..100 {
            t.record(k as f64 * 0.1, 0.0, [0.5, 0.0, 0.1], [0.0, 0.0, 0.0], ON);
        }
        assert_eq!(t.outcome(), EstimatorOutcome::Tracked);
        assert!((t.position_stats().mean - 0.5).abs() < 1e-12);
        assert!((t.heading_stats().max - 0.1f64.to_degrees()).abs() < 1e-9);
        hold(&mut t, 100..130, 5.0, ON);
        assert_eq!(t.outcome(), EstimatorOutcome::Lost);
        let mut never = ErrorTracker::new(RULES);
        never.record(1.0, 0.0, [2.0, 0.0, 0.0], [0.0, 0.0, 0.0], ON);
        assert_eq!(never.outcome(), EstimatorOutcome::FailedToInitialise);
        // A mean that passes near the car for a moment has not converged.
        let mut passing = ErrorTracker::new(RULES);
        passing.record(0.0, 0.0, [5.0, 0.0, 0.0], [0.0, 0.0, 0.0], ON);
        passing.record(0.1, 0.0, [0.5, 0.0, 0.0], [0.0, 0.0, 0.0], ON);
        hold(&mut passing, 2..30, 5.0, ON);
        hold(&mut passing, 30..50, 0.2, ON);
        assert_eq!(passing.converged_at(), Some(3.0));
        assert_eq!(passing.outcome(), EstimatorOutcome::Tracked);
    }

    #[test]
    fn lost_is_in_the_track_terms() {
        let mut converged = ErrorTracker::new(RULES);
        hold(&mut converged, 0..20, 0.2, ON);
        // 2.5 m off on a 6 m track is within half its width: not lost, however long.
        let mut wide = converged.clone();
        hold(&mut wide, 20..60, 2.5, ON);
        assert_eq!(wide.outcome(), EstimatorOutcome::Tracked);
        // The same error on a 4 m track is more than half its width.
        let narrow = TrackContext { width_m: 4.0, ..ON };
        let mut lost = converged.clone();
        hold(&mut lost, 20..60, 2.5, narrow);
        assert_eq!(lost.outcome(), EstimatorOutcome::Lost);
        // An estimate off the surface is losing the car even when close to it ...
        let off = TrackContext {
            estimate_on_track: false,
            ..ON
        };
        let mut off_track = converged.clone();
        hold(&mut off_track, 20..25, 0.5, off);
        assert_eq!(
            off_track.outcome(),
            EstimatorOutcome::Tracked,
            "not yet for 1 s"
        );
        hold(&mut off_track, 25..35, 0.5, off);
        assert_eq!(off_track.outcome(), EstimatorOutcome::Lost);
        // ... but not when it follows the car off the track (a run-off, a slide wide).
        let both_off = TrackContext {
            estimate_on_track: false,
            truth_on_track: false,
            ..ON
        };
        let mut run_off = converged.clone();
        hold(&mut run_off, 20..35, 0.5, both_off);
        assert_eq!(run_off.outcome(), EstimatorOutcome::Tracked);
    }

    /// The position error is the distance from the truth wherever the car is, not from the
    /// origin (a 3-4-5 triangle away from it).
    #[test]
    fn the_error_is_measured_from_the_truth() {
        let mut t = ErrorTracker::new(RULES);
        t.record(0.0, 0.0, [13.0, -2.0, 0.0], [10.0, 2.0, 0.0], ON);
        assert!((t.samples[0].2 - 5.0).abs() < 1e-12, "{:?}", t.samples);
    }

    /// Converged means strictly below `converged_m` (an error of exactly 1 m never converges),
    /// held for `converged_for_s` counted from when it came below, not from the run's start.
    #[test]
    fn convergence_is_strictly_below_the_bound_for_the_hold_time() {
        let mut at_bound = ErrorTracker::new(RULES);
        for k in 0..30 {
            at_bound.record(k as f64 / 10.0, 0.0, [1.0, 0.0, 0.0], [0.0; 3], ON);
        }
        assert_eq!(at_bound.converged_at(), None);
        assert_eq!(at_bound.outcome(), EstimatorOutcome::FailedToInitialise);
        // Below from 2.0 s on: held 0.4 s at 2.4 s is not yet converged; at 2.5 s it is.
        let mut late = ErrorTracker::new(RULES);
        for k in 0..25 {
            let e = if k < 20 { 3.0 } else { 0.5 };
            late.record(k as f64 / 10.0, 0.0, [e, 0.0, 0.0], [0.0; 3], ON);
        }
        assert_eq!(late.converged_at(), None, "held 0.4 s of 0.5 s");
        late.record(2.5, 0.0, [0.5, 0.0, 0.0], [0.0; 3], ON);
        assert_eq!(late.converged_at(), Some(2.0));
    }

    /// Losing the car means strictly further from the truth than the width fraction: exactly
    /// half of a 6 m track (3 m), however long, is still tracking.
    #[test]
    fn an_error_of_exactly_the_lost_fraction_is_not_lost() {
        let mut t = ErrorTracker::new(RULES);
        for k in 0..20 {
            t.record(k as f64 / 10.0, 0.0, [0.2, 0.0, 0.0], [0.0; 3], ON);
        }
        for k in 20..60 {
            t.record(k as f64 / 10.0, 0.0, [3.0, 0.0, 0.0], [0.0; 3], ON);
        }
        assert_eq!(t.outcome(), EstimatorOutcome::Tracked);
    }

    /// Initialising counts only within `init_window_s` (5 s): converged at exactly 5 s is in
    /// time, at 5.5 s it is a failure to initialise however well it tracks afterwards.
    #[test]
    fn converging_after_the_initialisation_window_fails_to_initialise() {
        let converging_from = |t0: f64| {
            let mut t = ErrorTracker::new(RULES);
            for k in 0..100 {
                let time = k as f64 / 10.0;
                let e = if time < t0 { 3.0 } else { 0.2 };
                t.record(time, 0.0, [e, 0.0, 0.0], [0.0; 3], ON);
            }
            t
        };
        let in_time = converging_from(5.0);
        assert_eq!(in_time.converged_at(), Some(5.0));
        assert_eq!(in_time.outcome(), EstimatorOutcome::Tracked);
        let late = converging_from(5.5);
        assert_eq!(late.converged_at(), Some(5.5));
        assert_eq!(late.outcome(), EstimatorOutcome::FailedToInitialise);
    }

    #[test]
    fn recovery_needs_the_error_held_within_bounds() {
        let mut t = ErrorTracker::new(RULES);
        // Fault ends at 1.0; one sample within 1 m at 1.5, then out again; within from 2.0 on.
        let errs = [
            (1.0, 3.0),
            (1.5, 0.5),
            (1.6, 2.0),
            (2.0, 0.8),
            (2.5, 0.7),
            (3.0, 0.9),
            (3.1, 0.9),
        ];
        for (time, e) in errs {
            t.record(time, 0.0, [e, 0.0, 0.0], [0.0, 0.0, 0.0], ON);
        }
        assert_eq!(t.recovered_after(1.0), Some(1.0));
        assert_eq!(
            t.recovered_after(2.6),
            None,
            "0.5 s within is not recovered"
        );
    }

    #[test]
    fn heading_error_wraps() {
        let mut t = ErrorTracker::new(RULES);
        t.record(0.0, 0.0, [0.0, 0.0, 3.1], [0.0, 0.0, -3.1], ON);
        assert!((t.samples[0].3 - (std::f64::consts::TAU - 6.2).to_degrees()).abs() < 1e-9);
    }
}

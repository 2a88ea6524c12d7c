//! Recovery from a standstill across the track: when the car has made (almost) no headway along
//! the track for a while and points away from the driving direction, MPPI's cost gains a heading
//! term until the car drives along the track again.
//!
//! Why: the paper's cost has no notion of direction. At speed the planning horizon spans 10 to
//! 20 m of track and the map's shape says which way the track goes; from a standstill it spans a
//! metre or two, every rollout pays about the same speed term whatever it does, and any move
//! towards an edge (which a turn across the track needs) costs more than standing still, so the
//! weighted mean holds the brake; nor does anything in it tell the right way round the track
//! from the wrong one, so a car that turned on the spot may drive off backwards. The heading
//! error towards the schematic map's driving direction is what the planner lacks there; the
//! car's reverse lets it make the multi-point turn a tight spot needs. The switch reads only what
//! the stack has: the state it plans from and the schematic map.

use msgs::SimTime;
use serde::{Deserialize, Serialize};
use stack::{AlignObjective, ModelState};
use std::sync::Arc;
use tracks::Track;

/// A step of progress longer than this between two plans is a jump (a teleport), not headway, m.
const MAX_STEP_M: f64 = 5.0;

/// Settings of the recovery from a standstill (`controller.recovery`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RecoveryConfig {
    /// Whether the controller recovers at all (`false`: the paper's cost throughout).
    pub enabled: bool,
    /// Mean speed along the track below which the car counts as making no headway, m/s: the
    /// progress made good in the driving direction over the last `after_s`, over `after_s`, so
    /// that a car rocking on the spot, or driving the wrong way, counts too. Recovery ends once
    /// the car points along the track and moves forward faster than this.
    pub below_speed_mps: f64,
    /// The window over which the car must have made no headway before recovery starts, s.
    pub after_s: f64,
    /// Heading error from the driving direction above which a still car recovers, deg.
    pub enter_heading_deg: f64,
    /// Heading error below which recovery ends (moving forward) and the paper's cost drives
    /// alone again, deg.
    pub exit_heading_deg: f64,
    /// Cost per step of pointing the opposite way (scaled by (1 - cos error) / 2): twice the
    /// track weight, so that turning towards the driving direction outweighs the track cost of
    /// the room the turn needs, while the crash term still keeps the car off the barriers.
    pub weight: f32,
}

impl Default for RecoveryConfig {
    fn default() -> Self {
        RecoveryConfig {
            enabled: true,
            below_speed_mps: 0.5,
            after_s: 2.0,
            enter_heading_deg: 30.0,
            exit_heading_deg: 10.0,
            weight: 400.0,
        }
    }
}

impl RecoveryConfig {
    /// Checks the settings' ranges; the error names the field (under `controller.recovery`).
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let positive = |field: &'static str, v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err((field, format!("must be positive, got {v}")))
            }
        };
        positive("below_speed_mps", self.below_speed_mps)?;
        positive("after_s", self.after_s)?;
        positive("weight", self.weight as f64)?;
        if !(self.exit_heading_deg > 0.0
            && self.exit_heading_deg < self.enter_heading_deg
            && self.enter_heading_deg < 180.0)
        {
            return Err((
                "exit_heading_deg",
                format!(
                    "need 0 < exit_heading_deg < enter_heading_deg < 180, got {} and {}",
                    self.exit_heading_deg, self.enter_heading_deg
                ),
            ));
        }
        Ok(())
    }
}

/// A recovery, as the run's summary lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecoveryEvent {
    /// When it started (the plan's stamp), s.
    pub time_s: f64,
    /// When the car pointed along the track again, s (`None`: still recovering at the end).
    pub end_s: Option<f64>,
    /// Heading error from the driving direction when it started, deg.
    pub heading_error_deg: f64,
    /// Where: progress along the centreline, m, and lateral offset (positive left), m.
    pub s_m: f64,
    /// Lateral offset from the centreline, m.
    pub lateral_m: f64,
}

/// What one plan changed in the recovery.
#[derive(Debug, Clone, PartialEq)]
pub enum RecoveryChange {
    /// A recovery started.
    Started(RecoveryEvent),
    /// The running recovery ended at this time, s.
    Ended(f64),
}

/// The recovery's state machine: fed the state of each plan, it says which heading term the cost
/// gains.
pub struct Recovery {
    cfg: RecoveryConfig,
    track: Arc<Track>,
    /// Sign of progress in the driving direction (+1 or -1).
    sign: f64,
    /// Headway made good at each plan of the last `after_s`, oldest first.
    history: std::collections::VecDeque<(SimTime, f64)>,
    /// Headway made good since the first plan (started there).
    progress: Option<tracks::ProgressTracker>,
    active: bool,
}

impl Recovery {
    /// A recovery on `track` driven in the direction of progress sign `sign`.
    pub fn new(cfg: RecoveryConfig, track: Arc<Track>, sign: f64) -> Self {
        Recovery {
            cfg,
            track,
            sign,
            history: std::collections::VecDeque::new(),
            progress: None,
            active: false,
        }
    }

    /// The driving direction at a map point, rad.
    fn driving_heading(&self, x: f64, y: f64) -> (f64, tracks::Projection) {
        let c = self.track.centreline();
        let proj = c.project([x, y]);
        let forward = if self.sign < 0.0 {
            std::f64::consts::PI
        } else {
            0.0
        };
        (c.heading_at(proj.s) + forward, proj)
    }

    /// Updates with the state a plan starts from (stamped `stamp`); returns the heading term
    /// added to the cost for this plan (`None`: the paper's cost) and what changed.
    pub fn update(
        &mut self,
        stamp: SimTime,
        state: &ModelState,
    ) -> (Option<AlignObjective>, Option<RecoveryChange>) {
        let (heading, proj) = self.driving_heading(state.x as f64, state.y as f64);
        let (length, sign) = (self.track.centreline().length(), self.sign);
        let progress = self
            .progress
            .get_or_insert_with(|| tracks::ProgressTracker::new(length, proj.s, sign, MAX_STEP_M));
        progress.update(proj.s);
        let headway = progress.progress();
        let window = SimTime::ns_of_ms(self.cfg.after_s * 1e3);
        // Keep the newest sample at least `after_s` old, and everything after it.
        while self.history.len() >= 2 && stamp.0.saturating_sub(self.history[1].0 .0) >= window {
            self.history.pop_front();
        }
        self.history.push_back((stamp, headway));
        let still = match self.history.front() {
            Some(&(then, made)) if stamp.0.saturating_sub(then.0) >= window => {
                headway - made < self.cfg.below_speed_mps * self.cfg.after_s
            }
            _ => false,
        };
        let error = wrap_pi(state.yaw as f64 - heading).to_degrees();
        let mut change = None;
        let forward = state.vx as f64 > self.cfg.below_speed_mps;
        if self.active && error.abs() < self.cfg.exit_heading_deg && forward {
            self.active = false;
            // The still window starts again: the car needs time to drive off.
            self.history.clear();
            change = Some(RecoveryChange::Ended(stamp.as_secs_f64()));
        } else if !self.active && still && error.abs() > self.cfg.enter_heading_deg {
            self.active = true;
            change = Some(RecoveryChange::Started(RecoveryEvent {
                time_s: stamp.as_secs_f64(),
                end_s: None,
                heading_error_deg: error,
                s_m: proj.s,
                lateral_m: proj.lateral * self.sign,
            }));
        }
        let objective = self.active.then_some(AlignObjective {
            heading: heading as f32,
            weight: self.cfg.weight,
        });
        (objective, change)
    }
}

/// An angle wrapped to (-pi, pi].
fn wrap_pi(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let r = a.rem_euclid(two_pi);
    if r > std::f64::consts::PI {
        r - two_pi
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oval() -> Arc<Track> {
        Arc::new(Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/oval.yaml")).unwrap())
    }

    /// The car `ds` m past the start line of the oval on the centreline, pointing
    /// `heading_error_deg` away from the driving direction, at forward speed `vx`.
    fn car_at(track: &Track, ds: f64, heading_error_deg: f64, vx: f32) -> ModelState {
        let c = track.centreline();
        let s = c.wrap(track.start_s() + ds);
        let p = c.point_at(s);
        ModelState {
            x: p[0] as f32,
            y: p[1] as f32,
            yaw: (c.heading_at(s) + heading_error_deg.to_radians()) as f32,
            vx,
            ..Default::default()
        }
    }

    /// A still car at the start line pointing `heading_error_deg` away from the driving
    /// direction.
    fn still_at(track: &Track, heading_error_deg: f64) -> ModelState {
        car_at(track, 0.0, heading_error_deg, 0.0)
    }

    #[test]
    fn starts_after_the_still_time_and_ends_when_aligned() {
        let track = oval();
        let mut r = Recovery::new(RecoveryConfig::default(), track.clone(), 1.0);
        let across = still_at(&track, 70.0);
        let t = |s: f64| SimTime::from_secs_f64(s);
        assert_eq!(r.update(t(0.0), &across), (None, None));
        assert_eq!(r.update(t(1.0), &across), (None, None));
        assert_eq!(r.update(t(1.98), &across), (None, None));
        let (objective, change) = r.update(t(2.0), &across);
        let objective = objective.expect("recovering after 2 s still");
        assert!(
            matches!(change, Some(RecoveryChange::Started(e)) if (e.heading_error_deg - 70.0).abs() < 1e-3)
        );
        let expected = track.centreline().heading_at(track.start_s());
        assert!((objective.heading as f64 - expected).abs() < 1e-5);
        // Still recovering at 20 deg (above exit, below entry): hysteresis.
        assert!(r.update(t(2.5), &still_at(&track, 20.0)).0.is_some());
        // Aligned but not yet moving: the heading term stays until the car drives forward.
        assert!(r.update(t(2.8), &still_at(&track, 5.0)).0.is_some());
        let (objective, change) = r.update(t(3.0), &car_at(&track, 0.01, 5.0, 1.0));
        assert_eq!(
            (objective, change),
            (None, Some(RecoveryChange::Ended(3.0)))
        );
    }

    #[test]
    fn a_moving_or_aligned_car_does_not_recover_but_a_rocking_one_does() {
        let track = oval();
        let mut r = Recovery::new(RecoveryConfig::default(), track.clone(), 1.0);
        let t = |k: usize| SimTime::from_secs_f64(k as f64 * 0.02);
        let aligned = still_at(&track, 20.0);
        for k in 0..200 {
            assert_eq!(r.update(t(k), &aligned), (None, None));
        }
        // Crabbing along the track at 0.6 m/s, 60 deg off: headway.
        let mut r = Recovery::new(RecoveryConfig::default(), track.clone(), 1.0);
        let crawl = |k: usize| car_at(&track, 0.012 * (k - 200) as f64, 60.0, 0.3);
        for k in 200..400 {
            assert_eq!(r.update(t(k), &crawl(k)), (None, None));
        }
        // Then rocking 0.4 m back and forth at up to 1.2 m/s: no headway.
        let rock = |k: usize| {
            car_at(
                &track,
                2.4 + 0.2 * ((k - 400) as f64 * 0.3).sin(),
                60.0,
                1.2,
            )
        };
        let started = (400..600).find(|&k| r.update(t(k), &rock(k)).1.is_some());
        assert!(
            started.is_some_and(|k| k > 400 && k <= 500),
            "recovery within 2 s of the crawl's end: {started:?}"
        );
    }

    #[test]
    fn driving_the_wrong_way_recovers() {
        let track = oval();
        let mut r = Recovery::new(RecoveryConfig::default(), track.clone(), 1.0);
        let t = |k: usize| SimTime::from_secs_f64(k as f64 * 0.02);
        // Backwards round the track at 5 m/s, pointing the wrong way.
        let started = (0..200).find(|&k| {
            let car = car_at(&track, -0.1 * k as f64, 180.0, 5.0);
            r.update(t(k), &car).1.is_some()
        });
        assert_eq!(started, Some(100), "after the 2 s window");
    }

    #[test]
    fn the_driving_direction_follows_the_progress_sign() {
        let track = oval();
        let mut r = Recovery::new(RecoveryConfig::default(), track.clone(), -1.0);
        // Pointing along the nominal direction is 180 deg off when driving the other way.
        let nominal = still_at(&track, 0.0);
        r.update(SimTime::from_secs_f64(0.0), &nominal);
        let (objective, change) = r.update(SimTime::from_secs_f64(2.0), &nominal);
        assert!(objective.is_some());
        assert!(
            matches!(change, Some(RecoveryChange::Started(e)) if e.heading_error_deg.abs() > 179.0)
        );
    }

    #[test]
    fn bad_settings_are_named() {
        let bad = RecoveryConfig {
            exit_heading_deg: 40.0,
            ..Default::default()
        };
        assert_eq!(bad.validate().unwrap_err().0, "exit_heading_deg");
        let bad = RecoveryConfig {
            after_s: 0.0,
            ..Default::default()
        };
        assert_eq!(bad.validate().unwrap_err().0, "after_s");
    }
}

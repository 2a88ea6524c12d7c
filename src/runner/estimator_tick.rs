//! One tick of the particle-filter estimator's inputs, as the loop hands them over and as a
//! recording keeps them: what replay feeds the filter again.

use super::{FilterEstimator, MapFaults};
use crate::scoring_errors::{ErrorTracker, TrackContext};
use msgs::{ImuSample, Pose2, SimTime, VehicleState, WheelSpeeds};
use serde::{Deserialize, Serialize};
use stack::pf::{FramePoses, FrameScore, WheelContext};
use std::sync::Arc;
use tracks::Track;

/// Everything the estimator is given in one tick of the loop, in the order it is applied:
/// a shift of the estimate (a kidnap fault), the IMU sample, the mark of a frame taken now,
/// the wheel speeds, the measurements whose maps arrive now, a resampling, an estimate asked.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EstimatorTick {
    /// Simulated time of the tick.
    pub t: SimTime,
    /// Shifts of every particle by (dx, dy, dyaw) in the map frame (m, m, rad), in order.
    pub shifts: Vec<[f64; 3]>,
    /// The IMU sample delivered now.
    pub imu: Option<ImuSample>,
    /// The number of the measurement whose frame is taken now (the filter keeps the
    /// particles' poses under it).
    pub mark: Option<u64>,
    /// The wheel speeds delivered now.
    pub wheels: Option<WheelSpeeds>,
    /// What the actuators did while they were taken: the steering angle at the wheels and the
    /// brakes (absent in recordings made before it was kept: the filter then knows neither).
    #[serde(default)]
    pub wheel_context: Option<WheelContext>,
    /// The measurements whose maps arrive now, in order (the last one delivered is applied).
    pub arrived: Vec<Arrival>,
    /// Whether the filter resamples now.
    pub resample: bool,
    /// The truth when an estimate is asked now (the estimate's stamp and steering come from
    /// it, and the estimate is scored against it).
    pub estimate: Option<EstimateTruth>,
    /// The estimate the filter gave (recorded; replay compares its own with it).
    pub produced: Option<VehicleState>,
}

/// A measurement whose map arrives: what perception was asked and what it read.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Arrival {
    /// The measurement's number.
    pub id: u64,
    /// Stamp of the camera frame the network read (none: oracle perception, or no new frame).
    pub frame: Option<SimTime>,
    /// The car's true pose at the frame's time (oracle perception reads it).
    pub pose: Pose2,
    /// The camera faults of the frame's time.
    pub faults: MapFaults,
}

/// The truth at an estimate's time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EstimateTruth {
    /// The truth's stamp.
    pub stamp: SimTime,
    /// True pose.
    pub pose: Pose2,
    /// True track progress, m.
    pub s: f64,
    /// True lateral offset, m.
    pub lateral: f64,
    /// Steering as the servo reports it (the estimate carries it).
    pub steering: f64,
}

impl EstimatorTick {
    /// Whether the tick gives the estimator nothing at all.
    pub fn is_empty(&self) -> bool {
        self.shifts.is_empty()
            && self.imu.is_none()
            && self.mark.is_none()
            && self.wheels.is_none()
            && self.arrived.is_empty()
            && !self.resample
            && self.estimate.is_none()
    }
}

impl EstimateTruth {
    /// The truth of a simulator state.
    pub fn of(truth: &sim::TrueState) -> Self {
        EstimateTruth {
            stamp: truth.state.stamp,
            pose: truth.state.pose,
            s: truth.s,
            lateral: truth.lateral,
            steering: truth.state.steering,
        }
    }
}

/// A map delivered to the estimator in a tick.
#[derive(Debug, Clone, Copy)]
pub struct DeliveredMap<'a> {
    /// The measurement's number.
    pub id: u64,
    /// The map.
    pub map: &'a [f32],
    /// The image term's sums of this very map at the poses the filter marked for the
    /// measurement, when they were computed already (the vision stage does, as soon as the map
    /// exists); the filter maps them through the particles' ancestry instead of computing them.
    pub scored: Option<&'a FrameScore>,
}

impl FilterEstimator {
    /// Applies one tick's inputs, with `map` the delivered map of measurement `id` (if any)
    /// and `max_best_difference` the image guard's limit; the image update runs on `pool`.
    /// Returns the estimate when one was asked. The same as
    /// [`apply_until_mark`](Self::apply_until_mark) then [`apply_rest`](Self::apply_rest).
    pub fn apply(
        &mut self,
        tick: &EstimatorTick,
        map: Option<(u64, &[f32])>,
        max_best_difference: Option<f32>,
        pool: &rayon::ThreadPool,
    ) -> Option<VehicleState> {
        self.apply_until_mark(tick);
        let map = map.map(|(id, map)| DeliveredMap {
            id,
            map,
            scored: None,
        });
        self.apply_rest(tick, map, max_best_difference, pool)
    }

    /// The tick's inputs up to the mark of a frame taken now: shifts, the IMU sample, the
    /// mark. Returns the marked poses (the frame's map is to be scored at them).
    pub fn apply_until_mark(&mut self, tick: &EstimatorTick) -> Option<Arc<FramePoses>> {
        for d in &tick.shifts {
            let shifted: Vec<[f32; 5]> = (0..self.filter.len())
                .map(|k| {
                    let mut p = self.filter.particle(k);
                    p[0] += d[0] as f32;
                    p[1] += d[1] as f32;
                    p[2] += d[2] as f32;
                    p
                })
                .collect();
            self.filter.set_particles(&shifted);
        }
        if let Some(imu) = &tick.imu {
            self.on_imu(imu);
        }
        // The particles' poses at the frame's time, for its map when it arrives.
        tick.mark.map(|id| self.filter.mark_frame(id))
    }

    /// The rest of the tick's inputs, after [`apply_until_mark`](Self::apply_until_mark): the
    /// wheel speeds, the map delivered now, the resampling, the estimate (returned when
    /// asked).
    pub fn apply_rest(
        &mut self,
        tick: &EstimatorTick,
        map: Option<DeliveredMap<'_>>,
        max_best_difference: Option<f32>,
        pool: &rayon::ThreadPool,
    ) -> Option<VehicleState> {
        if let Some(w) = &tick.wheels {
            let ctx = tick.wheel_context.unwrap_or(WheelContext::UNKNOWN);
            self.on_wheels(w, super::WHEEL_HZ as f32, &ctx);
        }
        if let Some(m) = map {
            // The one part of the filter's work worth a hand-over to the pool (milliseconds,
            // 20 times a second, unless its sums came computed); the rest runs here.
            pool.install(|| {
                self.filter
                    .update_image_scored(m.map, m.id, max_best_difference, m.scored)
            });
        }
        if tick.resample {
            self.filter.resample();
        }
        tick.estimate.map(|truth| self.estimate_at(&truth))
    }
}

/// Scores estimate `e` at time `t` against `truth` on `track`: the verdict's terms are the
/// track's (its width there, and whether the estimate is on its surface while the car is).
pub fn score_estimate(
    errors: &mut ErrorTracker,
    track: &Track,
    t: f64,
    truth: &EstimateTruth,
    e: &VehicleState,
) {
    let p = truth.pose;
    let c = track.centreline();
    let width = |s: f64| c.width_at(s);
    let on = c.project([e.pose.x, e.pose.y]);
    errors.record(
        t,
        truth.s,
        [e.pose.x, e.pose.y, e.pose.yaw],
        [p.x, p.y, p.yaw],
        TrackContext {
            width_m: width(truth.s),
            estimate_on_track: on.lateral.abs() <= 0.5 * width(on.s),
            truth_on_track: truth.lateral.abs() <= 0.5 * width(truth.s),
        },
    );
}

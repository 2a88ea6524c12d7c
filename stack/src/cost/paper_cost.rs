use super::{Cost, MapView};
use crate::fastmath;
use crate::{ModelControl, ModelState};
use serde::{Deserialize, Serialize};

/// What the speed term rewards.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SpeedObjective {
    /// Squared difference from a target speed, m/s.
    Target(f32),
    /// Race mode: absolute difference from a speed above reach, m/s (the paper uses 25).
    Race(f32),
}

/// Weights and thresholds of the paper's running cost (AutoRally's defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CostWeights {
    /// Weight of the track cost.
    pub track: f32,
    /// Weight of the speed term.
    pub speed: f32,
    /// Weight of the crash indicator.
    pub crash: f32,
    /// Discount of the crash indicator per step.
    pub crash_discount: f32,
    /// Weight of the slip penalty beta^2.
    pub slip: f32,
    /// Track cost above which a state counts as a crash.
    pub track_crash_threshold: f32,
    /// Body slip angle above which a state counts as a crash, rad.
    pub slip_crash_threshold: f32,
    /// Roll above which a state counts as a crash, rad.
    pub roll_crash_threshold: f32,
    /// Distance ahead of and behind the centre of mass at which the map is read, m.
    pub map_probe_distance: f32,
}

impl Default for CostWeights {
    fn default() -> Self {
        CostWeights {
            track: 200.0,
            speed: 4.25,
            crash: 10000.0,
            crash_discount: 0.9,
            slip: 10.0,
            track_crash_threshold: 0.65,
            slip_crash_threshold: 1.25,
            roll_crash_threshold: 1.57,
            map_probe_distance: 0.5,
        }
    }
}

/// The paper's running cost: q(x) = track + speed + discounted crash indicator + slip.
#[derive(Debug, Clone)]
pub struct PaperCost {
    map: MapView,
    weights: CostWeights,
    speed: SpeedObjective,
    discount: Vec<f32>,
}

impl PaperCost {
    /// A cost on `map` with `weights`, for `horizon` steps.
    pub fn new(map: MapView, weights: CostWeights, speed: SpeedObjective, horizon: usize) -> Self {
        let discount = (0..horizon)
            .map(|t| weights.crash_discount.powi(t as i32))
            .collect();
        PaperCost {
            map,
            weights,
            speed,
            discount,
        }
    }

    /// Plans on `map` from now on (the `direct` mode replaces it with each new egocentric map).
    pub fn set_map(&mut self, map: MapView) {
        self.map = map;
    }

    /// The track cost at a state: the mean of the map ahead of and behind the centre of mass.
    #[inline(always)]
    pub fn track_cost(&self, s: &ModelState) -> f32 {
        let d = self.weights.map_probe_distance;
        let (sy, cy) = (fastmath::sin(s.yaw), fastmath::cos(s.yaw));
        let front = self.map.value(s.x + d * cy, s.y + d * sy);
        let back = self.map.value(s.x - d * cy, s.y - d * sy);
        0.5 * (front + back)
    }
}

impl Cost for PaperCost {
    #[inline(always)]
    fn running(&self, s: &ModelState, _u: ModelControl, t: usize) -> f32 {
        let w = &self.weights;
        let track = self.track_cost(s);
        let speed = match self.speed {
            SpeedObjective::Target(v) => (s.vx - v) * (s.vx - v),
            SpeedObjective::Race(v) => (s.vx - v).abs(),
        };
        let beta = -fastmath::atan(s.vy / s.vx.abs().max(0.1));
        let crashed = track > w.track_crash_threshold
            || beta.abs() > w.slip_crash_threshold
            || s.roll.abs() > w.roll_crash_threshold;
        let crash = if crashed {
            self.discount[t.min(self.discount.len() - 1)]
        } else {
            0.0
        };
        w.track * track + w.speed * speed + w.crash * crash + w.slip * beta * beta
    }
}

use super::map_view::MapReader;
use super::{Cost, MapView};
use crate::fastmath;
use crate::{LaneControl, LaneState, ModelControl, ModelState, LANES};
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

/// Forward speed below which a car beyond the crash threshold is judged from where it starts,
/// m/s (the planning model's low-speed regime, `dynamics::single_track`'s `LOW_SPEED`).
const WALKING_PACE: f32 = 1.5;
/// Distance from the centre of mass to the farther axle of the car the cost is for, m, for the
/// wheel-speed bound (AutoRally: 0.31 m).
const WHEEL_ARM: f32 = 0.31;

/// What the cost adds while the car recovers from a standstill: a term for turning towards the
/// driving direction. The paper's cost has no notion of direction: at speed its horizon spans 10 to 20 m
/// of track, and the map's shape tells which way the track goes; at a standstill the horizon
/// spans a metre or two, every rollout pays the same speed term, and any move towards an edge
/// costs more than standing still. The heading error gives the planner the gradient it lacks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlignObjective {
    /// The driving direction to turn to, rad (map frame).
    pub heading: f32,
    /// Cost per step of a heading opposite to it (the term is weight * (1 - cos error) / 2).
    pub weight: f32,
}

/// The paper's running cost: q(x) = track + speed + discounted crash indicator + slip.
#[derive(Debug, Clone)]
pub struct PaperCost {
    map: MapView,
    weights: CostWeights,
    speed: SpeedObjective,
    discount: Vec<f32>,
    align: Option<AlignObjective>,
    /// The weights and objectives as plain values, kept current by `new`, `start` and
    /// `set_align`: every rollout step reads them, and building them costs a sine and a cosine.
    terms: Terms,
}

impl PaperCost {
    /// A cost on `map` with `weights`, for `horizon` steps.
    pub fn new(map: MapView, weights: CostWeights, speed: SpeedObjective, horizon: usize) -> Self {
        let discount = (0..horizon)
            .map(|t| weights.crash_discount.powi(t as i32))
            .collect();
        PaperCost {
            terms: Terms::new(&weights, speed, None, weights.track_crash_threshold),
            map,
            weights,
            speed,
            discount,
            align: None,
        }
    }

    /// Adds the heading term `align` from now on (`None`: the paper's cost alone again).
    pub fn set_align(&mut self, align: Option<AlignObjective>) {
        self.align = align;
        self.terms = Terms::new(&self.weights, self.speed, align, self.terms.track_crash);
    }

    /// The heading term added to the paper's cost, if any.
    pub fn align(&self) -> Option<AlignObjective> {
        self.align
    }

    /// Plans on `map` from now on (the `direct` mode replaces it with each new egocentric map).
    pub fn set_map(&mut self, map: MapView) {
        self.map = map;
    }

    /// The track cost at a state: the mean of the map ahead of and behind the centre of mass.
    #[inline(always)]
    pub fn track_cost(&self, s: &ModelState) -> f32 {
        track_cost(self.map.reader(), self.weights.map_probe_distance, s)
    }

    /// The crash discount of step `t`.
    #[inline(always)]
    fn discount_at(&self, t: usize) -> f32 {
        self.discount[t.min(self.discount.len() - 1)]
    }
}

/// The weights and thresholds of [`PaperCost`] copied out of it.
#[derive(Debug, Clone, Copy)]
struct Terms {
    track: f32,
    speed_weight: f32,
    crash: f32,
    slip: f32,
    /// The track cost above which a rollout's state counts as a crash in this optimisation:
    /// the threshold, or where the car starts when it is already beyond it.
    track_crash: f32,
    slip_crash: f32,
    roll_crash: f32,
    probe: f32,
    speed: f32,
    race: bool,
    aligning: bool,
    align_half_weight: f32,
    align_sin: f32,
    align_cos: f32,
}

impl Terms {
    /// The running cost's terms as plain values, for the lane loop's locals, with the crash
    /// threshold `track_crash`.
    fn new(
        w: &CostWeights,
        speed: SpeedObjective,
        align: Option<AlignObjective>,
        track_crash: f32,
    ) -> Terms {
        let (speed, race) = match speed {
            SpeedObjective::Target(v) => (v, false),
            SpeedObjective::Race(v) => (v, true),
        };
        let (align_sin, align_cos) = align.map_or((0.0, 1.0), |a| {
            fastmath::sin_cos_pi(fastmath::wrap_pi(a.heading))
        });
        Terms {
            track: w.track,
            speed_weight: w.speed,
            crash: w.crash,
            slip: w.slip,
            track_crash,
            slip_crash: w.slip_crash_threshold,
            roll_crash: w.roll_crash_threshold,
            probe: w.map_probe_distance,
            speed,
            race,
            aligning: align.is_some(),
            align_half_weight: 0.5 * align.map_or(0.0, |a| a.weight),
            align_sin,
            align_cos,
        }
    }
}

/// The mean of the map `d` ahead of and behind the centre of mass.
#[inline(always)]
fn track_cost(map: MapReader<'_>, d: f32, s: &ModelState) -> f32 {
    let (sy, cy) = fastmath::sin_cos_pi(fastmath::wrap_pi(s.yaw));
    track_cost_at(map, d, s, sy, cy)
}

/// [`track_cost`] with the heading's sine and cosine given.
#[inline(always)]
fn track_cost_at(map: MapReader<'_>, d: f32, s: &ModelState, sy: f32, cy: f32) -> f32 {
    let front = map.bilinear(s.x + d * cy, s.y + d * sy);
    let back = map.bilinear(s.x - d * cy, s.y - d * sy);
    0.5 * (front + back)
}

/// The running cost of one state with crash discount `discount`: one function for the scalar
/// and the lane paths, so that both give the same bits. Every choice is a select, not a branch,
/// so that the lane loop vectorises.
#[inline(always)]
fn stage(map: MapReader<'_>, w: Terms, s: &ModelState, discount: f32) -> f32 {
    let (sy, cy) = fastmath::sin_cos_pi(fastmath::wrap_pi(s.yaw));
    let track = track_cost_at(map, w.probe, s, sy, cy);
    let dv = s.vx - w.speed;
    let speed = w.speed_weight * if w.race { dv.abs() } else { dv * dv };
    let misalignment = w.align_half_weight * (1.0 - (cy * w.align_cos + sy * w.align_sin));
    let objective = speed + if w.aligning { misalignment } else { 0.0 };
    let beta = -fastmath::atan(s.vy / s.vx.abs().max(0.1));
    let crashed =
        (track > w.track_crash) | (beta.abs() > w.slip_crash) | (s.roll.abs() > w.roll_crash);
    let crash = if crashed { discount } else { 0.0 };
    w.track * track + objective + w.crash * crash + w.slip * beta * beta
}

impl Cost for PaperCost {
    /// A car at walking pace beyond the track-cost crash threshold (stopped after a slide wide,
    /// or placed there) is not judged crashed for being where it is, only for going further
    /// out: it cannot get back inside within the indicator's horizon, so with the fixed
    /// threshold every rollout is "crashed" from its first step, the indicator no longer tells
    /// them apart, and nothing keeps the car from driving on into the barrier (the map
    /// saturates at the edge). At speed, or inside the threshold, this is the paper's
    /// indicator: a moving car can return inside at once, and should.
    fn start(&mut self, x0: &ModelState) {
        let threshold = self.weights.track_crash_threshold;
        // The same bound on the fastest wheel's speed as the planning model's walking pace: a
        // car sliding sideways or spinning is not at rest.
        let wheel_speed = x0.vx.abs() + x0.vy.abs() + WHEEL_ARM * x0.yaw_rate.abs();
        let track_crash = if wheel_speed < WALKING_PACE {
            threshold.max(self.track_cost(x0))
        } else {
            threshold
        };
        self.terms = Terms::new(&self.weights, self.speed, self.align, track_crash);
    }

    #[inline(always)]
    fn running(&self, s: &ModelState, _u: ModelControl, t: usize) -> f32 {
        stage(self.map.reader(), self.terms, s, self.discount_at(t))
    }

    #[inline(always)]
    fn running_lanes(
        &self,
        states: &LaneState,
        _u: &LaneControl,
        t: usize,
        totals: &mut [f32; LANES],
    ) {
        let (map, w, discount) = (self.map.reader(), self.terms, self.discount_at(t));
        for (i, total) in totals.iter_mut().enumerate() {
            *total += stage(map, w, &states.get(i), discount);
        }
    }
}

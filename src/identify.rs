//! `rally identify`: collects driving data from the simulator on a flat skid pad and fits the
//! planning model's parameters to it (the fit itself is `stack::identify`).

use crate::sysid::Ou;
use crate::RallyError;
use msgs::{derive_seed, Control, Pose2, SplitMix64};
use serde::{Deserialize, Serialize};
use sim::{SimConfig, Simulator, VehicleParams};
use stack::cornering_limit::{
    model_cornering_limit, run_cornering_test, TestObservation, TEST_DT, TEST_RADIUS_M,
};
use stack::identify::{identify, Identified, Sample};
use stack::SingleTrackParams;
use std::path::Path;
use std::sync::Arc;
use tracks::{CircleSpec, Track, TrackFile};

/// Prediction horizon of the fit, model steps (0.2 s).
pub const IDENTIFICATION_HORIZON: usize = 10;

/// A planning-model file: the parameters and how they were obtained.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// The single-track model's parameters.
    pub params: SingleTrackParams,
    /// How they were identified (absent for hand-written files).
    #[serde(default)]
    pub identification: Option<IdentificationRecord>,
}

/// A record of an identification run.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdentificationRecord {
    /// The command that produced the file.
    pub command: String,
    /// Samples used (at 50 Hz).
    pub samples: usize,
    /// Prediction RMS error (v_x, v_y, yaw rate / 2) over the fit's horizon, nominal parameters.
    pub rms_before: f32,
    /// The same for the identified parameters.
    pub rms_after: f32,
    /// The steady-state cornering test on the car and on the identified model (absent in files
    /// written before it was recorded).
    #[serde(default)]
    pub cornering_limit: Option<CorneringLimitRecord>,
}

/// The largest lateral acceleration held on the steady-state cornering test
/// ([`stack::cornering_limit`]), by the simulated car and by the identified model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorneringLimitRecord {
    /// Radius of the test circle, m.
    pub radius_m: f32,
    /// The simulated car, g.
    pub car_g: f32,
    /// The identified model, g.
    pub model_g: f32,
}

impl ModelFile {
    /// Reads a model file.
    pub fn load(path: &Path) -> Result<ModelFile, RallyError> {
        let text = std::fs::read_to_string(path).map_err(|e| RallyError::io(path, e))?;
        Self::from_yaml_str(&text, path)
    }

    /// Parses a model file's text; `path` names errors.
    pub fn from_yaml_str(text: &str, path: &Path) -> Result<ModelFile, RallyError> {
        let m: ModelFile = crate::scenario::located::from_yaml_str(text, path)?;
        let p = &m.params;
        for (field, v) in [
            ("params.mass", p.mass),
            ("params.yaw_inertia", p.yaw_inertia),
            ("params.mu", p.mu),
            ("params.tire_b", p.tire_b),
            ("params.tire_c", p.tire_c),
            ("params.no_load_speed", p.no_load_speed),
            ("params.max_steer", p.max_steer),
            ("params.steer_rate", p.steer_rate),
            ("params.reverse_speed", p.reverse_speed),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(RallyError::invalid(
                    path,
                    text,
                    field,
                    format!("must be positive, got {v}"),
                ));
            }
        }
        if p.max_steer >= std::f32::consts::FRAC_PI_2 {
            return Err(RallyError::invalid(
                path,
                text,
                "params.max_steer",
                format!("must be below pi/2 rad, got {}", p.max_steer),
            ));
        }
        if !(0.0..=1.0).contains(&p.reverse_share) {
            return Err(RallyError::invalid(
                path,
                text,
                "params.reverse_share",
                format!("must be in 0..1, got {}", p.reverse_share),
            ));
        }
        if p.reverse_below.is_nan() || p.reverse_below.abs() >= 5.0 {
            return Err(RallyError::invalid(
                path,
                text,
                "params.reverse_below",
                format!("must be within +-5 m/s, got {}", p.reverse_below),
            ));
        }
        // The magic formula's shape factor: at 2 or more the curve turns back on itself (and
        // the planning model's sine is evaluated without range reduction up to C pi / 2 < pi).
        if p.tire_c >= 2.0 {
            return Err(RallyError::invalid(
                path,
                text,
                "params.tire_c",
                format!("must be below 2, got {}", p.tire_c),
            ));
        }
        Ok(m)
    }
}

/// Reads a vehicle-parameter file (the `vehicle:` section of a scenario on its own); fields
/// left out keep the default car's values.
pub fn load_vehicle(path: &Path) -> Result<VehicleParams, RallyError> {
    let text = std::fs::read_to_string(path).map_err(|e| RallyError::io(path, e))?;
    crate::scenario::located::from_yaml_str(&text, path)
}

/// Settings of a data collection.
#[derive(Debug, Clone)]
pub struct CollectionPlan {
    /// Simulated seconds of driving.
    pub seconds: f64,
    /// Seed of the random driving.
    pub seed: u64,
    /// The car.
    pub vehicle: VehicleParams,
    /// Throttle limits of the controller the model is for.
    pub throttle_limits: [f64; 2],
}

/// A flat circular skid pad, wide enough to drive at the limit and slide.
pub fn skid_pad() -> Arc<Track> {
    flat_circle("skid-pad", 22.0)
}

/// A flat circular pad 14 m wide whose centreline has `radius`, with barriers 0.5 m beyond it.
fn flat_circle(name: &str, radius: f64) -> Arc<Track> {
    flat_pad(
        name,
        CircleSpec {
            radius,
            width: 14.0,
            points: 40,
            barrier_offset: 0.5,
        },
    )
}

/// A flat circular pad of the shape `spec`, built in (friction 0.9).
pub(crate) fn flat_pad(name: &str, spec: CircleSpec) -> Arc<Track> {
    let file = TrackFile::circle(name, "flat circular pad (built in)", spec);
    Arc::new(
        Track::from_file(file, Path::new(&format!("{name} (built in)")), "")
            .expect("a built-in pad is valid"),
    )
}

/// Drives the car around the pad with a pure-pursuit steering law and a speed controller, both
/// perturbed by smooth random excitation and random speed targets, and logs samples at 50 Hz.
/// Runs are split at crashes (the car is put back on the pad).
pub fn collect(plan: &CollectionPlan) -> Result<Vec<Vec<Sample>>, RallyError> {
    let track = skid_pad();
    let start = Pose2 {
        x: 22.0,
        y: 0.0,
        yaw: std::f64::consts::FRAC_PI_2,
    };
    let mut sim = Simulator::new(
        track.clone(),
        plan.vehicle.clone(),
        SimConfig::default(),
        start,
        plan.seed,
    )
    .map_err(|error| RallyError::Sim {
        path: "identify".into(),
        error,
    })?;
    let mut rng = SplitMix64::new(derive_seed(plan.seed, "identify.excitation"));
    let mut steer_noise = Ou::new(0.4, 0.35);
    let mut throttle_noise = Ou::new(0.5, 0.35);
    let per_sample = (sim.dt().recip() / 50.0).round() as usize;
    let samples = (plan.seconds * 50.0) as usize;
    let mut runs = vec![Vec::new()];
    let mut target = 4.0;
    let mut slow_for = 0;
    let c = track.centreline();
    for k in 0..samples {
        if k % 150 == 0 {
            target = 2.0 + 11.0 * rng.next_f64();
        }
        let t = sim.true_state();
        let s = &t.state;
        // Pure pursuit on the pad's centreline, 3 m ahead, driving counter-clockwise.
        let ahead = c.point_at(t.s + 3.0 + s.vx.max(0.0) * 0.3);
        let (dx, dy) = (ahead[0] - s.pose.x, ahead[1] - s.pose.y);
        let local_y = -s.pose.yaw.sin() * dx + s.pose.yaw.cos() * dy;
        let d2 = dx * dx + dy * dy;
        let curvature = 2.0 * local_y / d2.max(1.0);
        let steer =
            (curvature * 0.57).atan() / 21f64.to_radians() + steer_noise.step(0.02, &mut rng);
        // Gentle speed control: full throttle from standstill only spins the car on the spot.
        let throttle =
            (0.08 * (target - s.vx) + 0.15).clamp(-0.6, 0.5) + throttle_noise.step(0.02, &mut rng);
        // Commands within the controller's limits: the model must be right where it is used.
        let u = Control {
            steering: steer.clamp(-1.0, 1.0),
            throttle: throttle.clamp(plan.throttle_limits[0], plan.throttle_limits[1]),
        };
        runs.last_mut()
            .unwrap()
            .push(crate::sysid::SysidSample::of(0.0, s, u).identify_sample());
        let mut crashed = false;
        for _ in 0..per_sample {
            crashed |= !sim.step(u).is_empty();
        }
        // A car spinning on the spot or pinned at the edge teaches the model nothing.
        slow_for = if s.speed() < 1.0 { slow_for + 1 } else { 0 };
        if crashed || t.lateral.abs() > 6.0 || slow_for > 100 {
            slow_for = 0;
            let p = c.point_at(t.s);
            sim.teleport(Pose2 {
                x: p[0],
                y: p[1],
                yaw: c.heading_at(t.s),
            });
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| r.len() > 20);
    Ok(runs)
}

/// Collects data and identifies the model from the nominal parameters.
pub fn run_identification(
    plan: &CollectionPlan,
    max_evals: usize,
) -> Result<Identified, RallyError> {
    let runs = collect(plan)?;
    Ok(identify(
        &nominal_for(&plan.vehicle),
        &runs,
        0.02,
        IDENTIFICATION_HORIZON,
        max_evals,
    ))
}

/// The nominal parameters with the geometry of `vehicle`.
pub fn nominal_for(vehicle: &VehicleParams) -> SingleTrackParams {
    let mut nominal = SingleTrackParams::nominal();
    let c = &vehicle.chassis;
    nominal.mass = c.mass as f32;
    nominal.lf = c.cg_to_front as f32;
    nominal.lr = (c.wheelbase - c.cg_to_front) as f32;
    nominal.cg_height = c.cg_height as f32;
    nominal.max_steer = (vehicle.steering.max_angle_deg as f32).to_radians();
    // Identification driving never reverses: the reverse is the car's, as specified.
    let m = &vehicle.motor;
    nominal.reverse_below = m.reverse_below_speed as f32;
    nominal.reverse_share = m.reverse_torque_share as f32;
    nominal.reverse_speed = m.reverse_no_load_speed as f32;
    nominal
}

/// Weight of the cornering-limit term when identifying from limit manoeuvres: a 5% miss adds
/// 0.1 to the objective, about a third of a typical prediction RMS.
pub const LIMIT_WEIGHT: f32 = 40.0;

/// Identifies the model from the training runs of a `rally sysid collect` directory (the
/// manoeuvres at and past the limit), with the car's cornering limit in the objective.
pub fn identify_from_sysid(
    data: &crate::sysid::SysidData,
    vehicle: &VehicleParams,
    max_evals: usize,
    seed: u64,
) -> Result<Identified, RallyError> {
    let runs: Vec<Vec<Sample>> = data
        .split(crate::sysid::Split::Train)
        .map(|(_, r)| r.iter().map(|s| s.identify_sample()).collect())
        .collect();
    let car_g = car_cornering_limit(vehicle, seed)?;
    Ok(stack::identify::identify_with_limit(
        &nominal_for(vehicle),
        &runs,
        0.02,
        IDENTIFICATION_HORIZON,
        max_evals,
        Some(stack::identify::LimitTarget {
            car_g,
            radius_m: TEST_RADIUS_M,
            weight: LIMIT_WEIGHT,
        }),
    ))
}

/// Runs the steady-state cornering test on the simulated `vehicle` (a flat circle of
/// [`TEST_RADIUS_M`]) and on the identified model `params`.
pub fn cornering_limits(
    vehicle: &VehicleParams,
    params: &SingleTrackParams,
    seed: u64,
) -> Result<CorneringLimitRecord, RallyError> {
    Ok(CorneringLimitRecord {
        radius_m: TEST_RADIUS_M,
        car_g: car_cornering_limit(vehicle, seed)?,
        model_g: model_cornering_limit(params, TEST_RADIUS_M),
    })
}

/// The steady-state cornering test on the simulated `vehicle`, g.
pub fn car_cornering_limit(vehicle: &VehicleParams, seed: u64) -> Result<f32, RallyError> {
    let radius = TEST_RADIUS_M as f64;
    let track = flat_circle("cornering-pad", radius);
    let start = Pose2 {
        x: radius,
        y: 0.0,
        yaw: std::f64::consts::FRAC_PI_2,
    };
    let mut sim = Simulator::new(track, vehicle.clone(), SimConfig::default(), start, seed)
        .map_err(|error| RallyError::Sim {
            path: "identify".into(),
            error,
        })?;
    let per_step = (sim.dt().recip() * TEST_DT as f64).round() as usize;
    let observe = |sim: &Simulator| {
        let s = sim.true_state().state;
        TestObservation {
            pose: [s.pose.x as f32, s.pose.y as f32, s.pose.yaw as f32],
            vx: s.vx as f32,
            yaw_rate: s.yaw_rate as f32,
        }
    };
    let start_seen = observe(&sim);
    let car_g = run_cornering_test(
        TEST_RADIUS_M,
        vehicle.chassis.wheelbase as f32,
        (vehicle.steering.max_angle_deg as f32).to_radians(),
        start_seen,
        |u| {
            let control = Control {
                steering: u.steering as f64,
                throttle: u.throttle as f64,
            };
            for _ in 0..per_step {
                sim.step(control);
            }
            observe(&sim)
        },
    );
    Ok(car_g)
}

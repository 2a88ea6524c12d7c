//! Drives the identification manoeuvres on a flat pad and logs them.

use super::manoeuvre::{Driver, Manoeuvre, ManoeuvreKind};
use super::{write_run, RunEntry, Split, SysidIndex, SysidSample, SYSID_RATE_HZ};
use crate::RallyError;
use msgs::{derive_seed, Pose2};
use sim::{MudPatch, SimConfig, Simulator, VehicleParams};
use std::path::Path;
use std::sync::Arc;
use tracks::{CircleSpec, Track};

/// Radius of the pad's centreline, m.
const PAD_RADIUS: f64 = 30.0;
/// Width of the pad, m: an annulus from 15 to 45 m, room for a 12 m circle anywhere on it.
const PAD_WIDTH: f64 = 30.0;

/// What to drive.
#[derive(Debug, Clone)]
pub struct SysidPlan {
    /// Seed of the random parts (random drives, sensor noise).
    pub seed: u64,
    /// The car.
    pub vehicle: VehicleParams,
    /// Surface friction levels; every manoeuvre is driven on each.
    pub frictions: Vec<f64>,
    /// Command limits of the controller the models are for.
    pub throttle_limits: [f64; 2],
    /// Runs at a time.
    pub jobs: usize,
}

/// One run to drive: the manoeuvre and where it starts.
struct RunSpec {
    name: String,
    manoeuvre: Manoeuvre,
    start: Pose2,
    friction: f64,
    split: Split,
}

fn pad() -> Arc<Track> {
    crate::identify::flat_pad(
        "sysid-pad",
        CircleSpec {
            radius: PAD_RADIUS,
            width: PAD_WIDTH,
            points: 64,
            barrier_offset: 0.5,
        },
    )
}

/// Heading of travel at `at` on a circle about `centre` in `direction`.
fn tangent_heading(centre: [f64; 2], at: [f64; 2], direction: f64) -> f64 {
    let (rx, ry) = (at[0] - centre[0], at[1] - centre[1]);
    // Counter-clockwise travel is the radius turned +90 degrees.
    (direction * rx).atan2(-direction * ry)
}

/// The manoeuvre list: every kind, in both directions, at several settings.
fn plan_runs(plan: &SysidPlan) -> Vec<RunSpec> {
    use ManoeuvreKind::*;
    let mut specs = Vec::new();
    let mut slot = 0usize;
    for &friction in &plan.frictions {
        // kind, settings (radius or speed, speed or amplitude, level or ramp), time limit
        let mut list: Vec<(ManoeuvreKind, f64, f64, f64, f64)> = Vec::new();
        for r in [4.0, 5.5, 7.0, 9.0, 11.0] {
            list.push((Circle, r, 0.0, 0.25, 50.0));
        }
        for (v, a) in [
            (4.0, 0.5),
            (5.5, 1.0),
            (7.0, 0.5),
            (8.5, 1.0),
            (10.0, 0.5),
            (4.0, 1.0),
            (5.5, 0.5),
            (7.0, 1.0),
            (8.5, 0.5),
            (10.0, 1.0),
        ] {
            list.push((StepSteer, PAD_RADIUS, v, a, 20.0));
        }
        for (r, v) in [(5.0, 4.0), (8.0, 6.0), (11.0, 8.0), (6.5, 5.0), (9.5, 7.0)] {
            list.push((PowerSlide, r, v, 0.0, 20.0));
        }
        for (r, v, b) in [
            (7.0, 6.0, 0.5),
            (11.0, 8.0, 1.0),
            (7.0, 5.0, 1.0),
            (9.0, 7.0, 0.7),
            (5.0, 4.5, 0.8),
        ] {
            list.push((BrakeInTurn, r, v, b, 20.0));
        }
        for (r, ramp) in [(6.0, 0.15), (9.0, 0.2), (7.0, 0.25), (8.0, 0.3), (5.0, 0.2)] {
            list.push((FigureEight, r, 0.0, ramp, 60.0));
        }
        for _ in 0..5 {
            list.push((RandomDrive, PAD_RADIUS, 0.0, 0.0, 30.0));
        }
        let mut per_kind = std::collections::BTreeMap::<ManoeuvreKind, usize>::new();
        for (kind, a, b, c, limit) in list {
            for direction in [1.0, -1.0] {
                let k = per_kind.entry(kind).or_default();
                let i = *k;
                *k += 1;
                // Split by setting, both directions of a setting together (the pad is flat, so
                // a right-hand run is the mirror image of its left-hand twin): of every five
                // settings of a kind three train, one validates and one tests.
                let split = match (i / 2) % 5 {
                    3 => Split::Validation,
                    4 => Split::Test,
                    _ => Split::Train,
                };
                // Spread the starts around the pad.
                let theta = slot as f64 * 0.73;
                slot += 1;
                let c0 = [PAD_RADIUS * theta.cos(), PAD_RADIUS * theta.sin()];
                let out = [theta.cos(), theta.sin()];
                let along = [-theta.sin(), theta.cos()];
                let seed = derive_seed(plan.seed, &format!("sysid.{slot}"));
                let (manoeuvre, start) = match kind {
                    Circle | PowerSlide | BrakeInTurn => {
                        let circle = super::manoeuvre::Circle {
                            centre: c0,
                            radius: a,
                            direction,
                        };
                        let at = [c0[0] + a * out[0], c0[1] + a * out[1]];
                        let m = Manoeuvre::new(kind, direction, circle, None, b, c, c, limit, seed);
                        (
                            m,
                            Pose2 {
                                x: at[0],
                                y: at[1],
                                yaw: tangent_heading(c0, at, direction),
                            },
                        )
                    }
                    FigureEight => {
                        let first = super::manoeuvre::Circle {
                            centre: [c0[0] + a * along[0], c0[1] + a * along[1]],
                            radius: a,
                            direction,
                        };
                        let second = super::manoeuvre::Circle {
                            centre: [c0[0] - a * along[0], c0[1] - a * along[1]],
                            radius: a,
                            direction: -direction,
                        };
                        let m = Manoeuvre::new(
                            kind,
                            direction,
                            first,
                            Some(second),
                            0.0,
                            c,
                            0.0,
                            limit,
                            seed,
                        );
                        let yaw = tangent_heading(first.centre, c0, direction);
                        (
                            m,
                            Pose2 {
                                x: c0[0],
                                y: c0[1],
                                yaw,
                            },
                        )
                    }
                    StepSteer | RandomDrive => {
                        // Along the pad's own centreline (radius 30: nearly straight), the run
                        // direction alternating with the step's side.
                        let circle = super::manoeuvre::Circle {
                            centre: [0.0, 0.0],
                            radius: PAD_RADIUS,
                            direction,
                        };
                        let m =
                            Manoeuvre::new(kind, direction, circle, None, b, 0.0, c, limit, seed);
                        (
                            m,
                            Pose2 {
                                x: c0[0],
                                y: c0[1],
                                yaw: tangent_heading([0.0, 0.0], c0, direction),
                            },
                        )
                    }
                };
                let side = if direction > 0.0 { "left" } else { "right" };
                let name = format!(
                    "{}-{:02}-{side}-mu{:.2}",
                    serde_json::to_value(kind)
                        .ok()
                        .and_then(|v| v.as_str().map(str::to_owned))
                        .unwrap_or_default(),
                    i / 2,
                    friction
                );
                specs.push(RunSpec {
                    name,
                    manoeuvre,
                    start,
                    friction,
                    split,
                });
            }
        }
    }
    specs
}

/// Drives one run and logs it.
fn drive(
    plan: &SysidPlan,
    track: &Arc<Track>,
    spec: &RunSpec,
    seed: u64,
) -> Result<(RunEntry, Vec<SysidSample>), RallyError> {
    let mut sim = Simulator::new(
        track.clone(),
        plan.vehicle.clone(),
        SimConfig::default(),
        spec.start,
        seed,
    )
    .map_err(|error| RallyError::Sim {
        path: "sysid".into(),
        error,
    })?;
    sim.set_mud(vec![MudPatch {
        from_s: 0.0,
        to_s: track.centreline().length(),
        friction: spec.friction,
    }]);
    let driver = Driver {
        wheelbase: plan.vehicle.chassis.wheelbase,
        max_steer: plan.vehicle.steering.max_angle_deg.to_radians(),
        throttle_limits: plan.throttle_limits,
    };
    let mut m = spec.manoeuvre.clone();
    let per_sample = (sim.dt().recip() / SYSID_RATE_HZ).round() as usize;
    let mut samples = Vec::new();
    let mut top_speed = 0.0f64;
    let mut max_slip = 0.0f64;
    let ended;
    let mut k = 0usize;
    loop {
        let t = k as f64 / SYSID_RATE_HZ;
        let truth = sim.true_state();
        let s = truth.state;
        if truth.lateral.abs() > PAD_WIDTH / 2.0 - 1.0 {
            ended = "left the pad".to_string();
            break;
        }
        let Some(u) = m.command(&driver, &s, t) else {
            ended = if t >= m.limit_s {
                "time limit".into()
            } else {
                "manoeuvre complete".into()
            };
            break;
        };
        top_speed = top_speed.max(s.speed());
        if s.speed() > 1.0 {
            max_slip = max_slip.max(s.body_slip().abs().to_degrees());
        }
        samples.push(SysidSample::of(t, &s, u));
        let mut crashed = false;
        for _ in 0..per_sample {
            crashed |= !sim.step(u).is_empty();
        }
        k += 1;
        if crashed {
            ended = "crash".into();
            break;
        }
    }
    let entry = RunEntry {
        name: spec.name.clone(),
        manoeuvre: m.kind,
        direction: if m.direction > 0.0 { 1 } else { -1 },
        setting: m.describe(),
        friction: spec.friction,
        split: spec.split,
        samples: samples.len(),
        ended,
        top_speed_mps: (top_speed * 100.0).round() / 100.0,
        max_body_slip_deg: (max_slip * 10.0).round() / 10.0,
    };
    Ok((entry, samples))
}

/// Drives every manoeuvre of `plan` and writes the data directory `out` (runs already written
/// are driven again: a collection is cheap next to its use).
pub fn collect(plan: &SysidPlan, out: &Path, command: &str) -> Result<SysidIndex, RallyError> {
    let track = pad();
    let specs = plan_runs(plan);
    let runs_dir = out.join("runs");
    std::fs::create_dir_all(&runs_dir).map_err(|e| RallyError::io(&runs_dir, e))?;
    let results = crate::jobs::run_parallel(specs.len(), plan.jobs, |i| {
        let spec = &specs[i];
        let (entry, samples) = drive(
            plan,
            &track,
            spec,
            derive_seed(plan.seed, &format!("sysid.run.{i}")),
        )?;
        write_run(&runs_dir.join(format!("{}.csv", entry.name)), &samples)?;
        Ok(entry)
    })?;
    let index = SysidIndex {
        command: command.into(),
        rate_hz: SYSID_RATE_HZ,
        runs: results,
    };
    let json = serde_json::to_string_pretty(&index).map_err(|e| RallyError::Output {
        path: out.join("index.json"),
        message: e.to_string(),
    })?;
    crate::report::write_atomic(&out.join("index.json"), json.as_bytes())?;
    Ok(index)
}

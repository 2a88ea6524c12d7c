//! The vehicle simulator against physical expectations, with tolerances that do not depend on
//! the machine's speed.
mod common;
use msgs::{Control, Pose2};
use sim::{CrashKind, ImuParams, SimConfig, Simulator, VehicleParams};

fn pad_sim(config: SimConfig) -> Simulator {
    let track = common::circle_track(60.0, 30.0);
    let start = Pose2 {
        x: 60.0,
        y: 0.0,
        yaw: std::f64::consts::FRAC_PI_2,
    };
    Simulator::new(track, VehicleParams::default(), config, start, 7).unwrap()
}

fn quiet_config() -> SimConfig {
    SimConfig {
        imu: ImuParams {
            accel_noise: 0.0,
            gyro_noise: 0.0,
            accel_bias_walk: 0.0,
            gyro_bias_walk: 0.0,
            ..ImuParams::default()
        },
        ..SimConfig::default()
    }
}

#[test]
fn full_throttle_reaches_12_mps_in_plausible_time_and_distance() {
    let mut sim = pad_sim(SimConfig::default());
    let p0 = sim.true_state().state.pose;
    let mut reached = None;
    for _ in 0..4000 {
        sim.step(Control {
            steering: 0.0,
            throttle: 1.0,
        });
        if sim.true_state().state.vx >= 12.0 {
            reached = Some(sim.time().as_secs_f64());
            break;
        }
    }
    let t = reached.expect("12 m/s within 10 s");
    let p = sim.true_state().state.pose;
    let d = (p.x - p0.x).hypot(p.y - p0.y);
    assert!((1.5..6.0).contains(&t), "time to 12 m/s: {t:.2} s");
    assert!((10.0..45.0).contains(&d), "distance to 12 m/s: {d:.1} m");
}

#[test]
fn steady_circles_show_a_lateral_limit_near_mu_g() {
    // The classic steady-state cornering test: fixed steering, speed held by a throttle loop at
    // rising targets; the settled lateral acceleration climbs, then saturates at the tyres' limit.
    let mu_g = 0.9 * 9.81;
    let track = common::circle_track(60.0, 50.0);
    let start = Pose2 {
        x: 60.0,
        y: 0.0,
        yaw: std::f64::consts::FRAC_PI_2,
    };
    for steer in [0.5, 1.0] {
        let mut best: f64 = 0.0;
        for target in [3.0, 5.0, 7.0, 9.0, 11.0] {
            let mut sim = Simulator::new(
                track.clone(),
                VehicleParams::default(),
                SimConfig::default(),
                start,
                7,
            )
            .unwrap();
            let mut sum = 0.0;
            let mut n = 0;
            for k in 0..3200 {
                let s = sim.true_state().state;
                let throttle = (0.3 * (target - s.vx)).clamp(-0.3, 0.5);
                assert!(
                    sim.step(Control {
                        steering: steer,
                        throttle
                    })
                    .is_empty(),
                    "the circle stays clear of the barriers"
                );
                assert!(sim.true_state().up_z > 0.8, "the car must not tip over");
                if k >= 2800 {
                    sum += s.speed() * s.yaw_rate.abs();
                    n += 1;
                }
            }
            best = best.max(sum / n as f64);
        }
        println!(
            "steer {steer}: settled lateral acceleration {best:.2} m/s^2 ({:.2} mu g)",
            best / mu_g
        );
        assert!(
            best > 0.7 * mu_g && best < 1.05 * mu_g,
            "steer {steer}: settled lateral acceleration {best:.2} vs mu g {mu_g:.2}"
        );
    }
}

#[test]
fn power_oversteer_makes_the_car_slide() {
    let mut sim = pad_sim(SimConfig::default());
    // Settle into a turn at moderate speed, then floor it.
    for _ in 0..1200 {
        let v = sim.true_state().state.vx;
        sim.step(Control {
            steering: 0.5,
            throttle: (0.3 * (5.0 - v)).clamp(0.0, 0.4),
        });
    }
    let mut max_slip: f64 = 0.0;
    for _ in 0..400 {
        sim.step(Control {
            steering: 0.5,
            throttle: 1.0,
        });
        let t = sim.true_state();
        max_slip = max_slip.max(t.state.body_slip().abs().to_degrees());
        assert!(t.up_z > 0.8, "sliding, not flipping");
    }
    assert!(max_slip > 20.0, "body slip under power: {max_slip:.1} deg");
}

#[test]
fn a_barrier_hit_is_detected_with_time_and_place() {
    let mut sim = pad_sim(SimConfig::default());
    // Straight ahead from the centreline of a circular pad: the outer barrier comes at the side.
    let mut events = Vec::new();
    for _ in 0..8000 {
        events.extend(sim.step(Control {
            steering: 0.0,
            throttle: 0.3,
        }));
        if !events.is_empty() {
            break;
        }
    }
    let e = events.first().expect("a crash event");
    assert_eq!(e.kind, CrashKind::Barrier);
    assert!(
        e.lateral_m < -14.0 && e.lateral_m > -17.0,
        "at the outer barrier: lateral {}",
        e.lateral_m
    );
    assert!(e.time_s > 0.5);
}

#[test]
fn integrating_the_imu_over_one_second_reproduces_the_velocity_change() {
    let mut sim = pad_sim(quiet_config());
    for _ in 0..800 {
        sim.step(Control {
            steering: 0.0,
            throttle: 0.3,
        });
    }
    let v0 = sim.true_state().state;
    let (mut vx, mut vy) = (
        v0.pose.yaw.cos() * v0.vx - v0.pose.yaw.sin() * v0.vy,
        v0.pose.yaw.sin() * v0.vx + v0.pose.yaw.cos() * v0.vy,
    );
    let dt = 1.0 / 200.0;
    for k in 0..400 {
        let steer = 0.4 * (k as f64 * 0.01).sin();
        sim.step(Control {
            steering: steer,
            throttle: 0.4,
        });
        if k % 2 == 1 {
            // 200 Hz: integrate the specific force, rotated to the map frame by the true heading.
            let imu = sim.imu_sample();
            let yaw = sim.true_state().state.pose.yaw;
            vx += (yaw.cos() * imu.accel[0] - yaw.sin() * imu.accel[1]) * dt;
            vy += (yaw.sin() * imu.accel[0] + yaw.cos() * imu.accel[1]) * dt;
        }
    }
    let v1 = sim.true_state().state;
    let (tx, ty) = (
        v1.pose.yaw.cos() * v1.vx - v1.pose.yaw.sin() * v1.vy,
        v1.pose.yaw.sin() * v1.vx + v1.pose.yaw.cos() * v1.vy,
    );
    let err = (vx - tx).hypot(vy - ty);
    let change = (tx - v0.vx * v0.pose.yaw.cos()).hypot(ty - v0.vx * v0.pose.yaw.sin());
    assert!(
        change > 1.0,
        "the manoeuvre must change the velocity ({change:.2} m/s)"
    );
    assert!(
        err < 0.25,
        "integrated IMU misses the velocity change by {err:.3} m/s"
    );
}

#[test]
fn the_imu_reads_gravity_at_rest_and_shows_an_impact() {
    let mut sim = pad_sim(quiet_config());
    for _ in 0..400 {
        sim.step(Control::default());
    }
    let imu = sim.imu_sample();
    assert!(
        (imu.accel[2] - 9.81).abs() < 0.2 && imu.accel[0].abs() < 0.3,
        "{:?}",
        imu.accel
    );
    let mut peak: f64 = 0.0;
    let mut hit = false;
    for k in 0..8000 {
        hit |= !sim
            .step(Control {
                steering: 0.0,
                throttle: 0.4,
            })
            .is_empty();
        if k % 2 == 0 {
            let a = sim.imu_sample().accel;
            peak = peak.max(a[0].hypot(a[1]));
        }
        if hit && k > 7000 {
            break;
        }
    }
    assert!(hit, "the car must reach the barrier");
    // The impact shows in the delivered samples (its shaping by the sensor's filter and range
    // is tested on the IMU model itself, in sim/src/imu.rs).
    assert!(
        peak > 2.0 * 9.81,
        "the impact must show in the IMU: peak {peak:.0} m/s^2"
    );
}

#[test]
fn wheel_speeds_show_rear_wheel_spin_under_power() {
    let mut sim = pad_sim(quiet_config());
    let mut spin: f64 = 0.0;
    for _ in 0..200 {
        sim.step(Control {
            steering: 0.0,
            throttle: 1.0,
        });
        let w = sim.wheel_speeds();
        spin = spin.max(0.5 * (w.speeds[2] + w.speeds[3]) - w.front_mean());
    }
    assert!(
        spin > 0.3,
        "rear wheels spin faster than the front: {spin:.2} m/s"
    );
}

#[test]
fn two_runs_are_bit_identical() {
    let run = || {
        let mut sim = pad_sim(SimConfig::default());
        let mut out = Vec::new();
        for k in 0..2000 {
            sim.step(Control {
                steering: 0.5 * (k as f64 * 0.003).sin(),
                throttle: 0.6,
            });
            if k % 10 == 0 {
                let t = sim.true_state();
                out.push((
                    t.state.pose.x.to_bits(),
                    t.state.vy.to_bits(),
                    sim.imu_sample().accel[1].to_bits(),
                    sim.wheel_speeds().speeds[2].to_bits(),
                ));
            }
        }
        out
    };
    assert_eq!(run(), run());
}

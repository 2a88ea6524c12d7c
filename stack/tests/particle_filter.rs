//! The particle filter's terms against hand-computed values, its tracking of a known trajectory,
//! and its determinism across thread counts.
use msgs::{ImuSample, SimTime, SplitMix64, WheelSpeeds};
use stack::pf::{
    mean_abs_difference, FrameScore, InitMode, InitSpec, MapPatch, ParticleFilter,
    ParticleFilterConfig, WheelContext, WheelLockGate, WheelModel,
};
use tracks::{GlobalCostMap, LocalMapSpec, Track};

fn gtarf() -> Track {
    Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../tracks/gtarf.yaml")).unwrap()
}

fn filter(
    track: &Track,
    config: ParticleFilterConfig,
    start: [f64; 4],
) -> (ParticleFilter, GlobalCostMap) {
    let map = GlobalCostMap::from_track(track);
    let patch = MapPatch::new(&map, LocalMapSpec::SMALL);
    (ParticleFilter::new(config, patch, track, start, 9), map)
}

fn still() -> ParticleFilterConfig {
    ParticleFilterConfig {
        particles: 1,
        sigma_psi: 0.0,
        sigma_v: 0.0,
        init: InitSpec {
            mode: InitMode::Known,
            position_std: 0.0,
            heading_std: 0.0,
            speed_std: 0.0,
        },
        ..Default::default()
    }
}

/// `still()` with the wheel likelihood `model` and slow-side sigma `slip_sigma`.
fn still_with_wheels(model: WheelModel, slip_sigma: f32) -> ParticleFilterConfig {
    ParticleFilterConfig {
        wheel_model: model,
        wheel_slip_sigma: slip_sigma,
        ..still()
    }
}

/// A wheel-speed sample with both front wheels at `front` (rear wheels are ignored).
fn front_wheels(front: f64) -> WheelSpeeds {
    WheelSpeeds {
        stamp: SimTime(0),
        speeds: [front, front, 9.0, 9.0],
    }
}

fn imu(accel: [f64; 2], gyro_z: f64) -> ImuSample {
    ImuSample {
        stamp: SimTime(0),
        accel: [accel[0], accel[1], 9.81],
        gyro: [0.0, 0.0, gyro_z],
    }
}

#[test]
fn propagation_follows_the_motion_model() {
    let track = gtarf();
    let (mut pf, _) = filter(&track, still(), [0.0, 0.0, 0.0, 0.0]);
    pf.set_particles(&[[1.0, 2.0, 0.5, 4.0, 0.5]]);
    pf.propagate(&imu([1.0, 0.2], 0.3), 0.01);
    let e = pf.estimate();
    // dp_x = (v_x cos psi - v_y sin psi) dt, dp_y = (v_x sin psi + v_y cos psi) dt.
    let (s, c) = 0.5f64.sin_cos();
    assert!(
        (e.x - (1.0 + (4.0 * c - 0.5 * s) * 0.01)).abs() < 1e-5,
        "x {}",
        e.x
    );
    assert!(
        (e.y - (2.0 + (4.0 * s + 0.5 * c) * 0.01)).abs() < 1e-5,
        "y {}",
        e.y
    );
    // dpsi = omega dt; dv = (a + omega x v) dt in the turning body frame.
    assert!((e.yaw - (0.5 + 0.3 * 0.01)).abs() < 1e-5);
    assert!(
        (e.vx - (4.0 + (1.0 + 0.3 * 0.5) * 0.01)).abs() < 1e-5,
        "vx {}",
        e.vx
    );
    assert!(
        (e.vy - (0.5 + (0.2 - 0.3 * 4.0) * 0.01)).abs() < 1e-5,
        "vy {}",
        e.vy
    );
}

#[test]
fn diffusion_has_the_papers_spread() {
    let track = gtarf();
    let mut cfg = still();
    cfg.particles = 4000;
    cfg.sigma_psi = 0.275;
    let (mut pf, _) = filter(&track, cfg, [0.0, 0.0, 0.0, 0.0]);
    for _ in 0..200 {
        pf.propagate(&imu([0.0, 0.0], 0.0), 0.005);
    }
    // After 1 s the heading spread is sigma_psi * sqrt(1 s), the velocity spread sigma_v.
    let spread = |k: usize| {
        let v: Vec<f64> = (0..pf.len()).map(|i| pf.particle(i)[k] as f64).collect();
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
    };
    assert!(
        (spread(2) - 0.275).abs() < 0.02,
        "heading spread {}",
        spread(2)
    );
    assert!(spread(3) < 1e-9, "sigma_v was 0");
}

#[test]
fn wheel_likelihood_is_gaussian_in_the_front_wheel_speed() {
    let track = gtarf();
    // The paper's model.
    let config = still_with_wheels(WheelModel::BodyForward, 2.5);
    let (mut pf, _) = filter(&track, config, [0.0, 0.0, 0.0, 0.0]);
    pf.set_particles(&[
        [0.0, 0.0, 0.0, 3.0, 0.0],
        [0.0, 0.0, 0.0, -3.0, 0.0],
        [0.0, 0.0, 0.0, 5.5, 0.0],
    ]);
    // Front wheels 5.0 and 6.0: W = 5.5; rear wheels are ignored.
    pf.update_wheels(&WheelSpeeds {
        stamp: SimTime(0),
        speeds: [5.0, 6.0, 9.0, 9.0],
    });
    let lw = pf.log_weights();
    assert!(
        (lw[0] - (-0.5 * (2.5f32 / 2.5).powi(2))).abs() < 1e-6,
        "{}",
        lw[0]
    );
    assert_eq!(lw[0], lw[1], "the model uses |v_x|");
    assert!(lw[2].abs() < 1e-9);
}

#[test]
fn wheels_reading_slow_weigh_by_the_slip_sigma_and_fast_by_the_wheel_sigma() {
    let track = gtarf();
    let config = still_with_wheels(WheelModel::BodyForward, 10.0);
    let (mut pf, _) = filter(&track, config, [0.0, 0.0, 0.0, 0.0]);
    pf.set_particles(&[[0.0, 0.0, 0.0, 7.5, 0.0], [0.0, 0.0, 0.0, 2.5, 0.0]]);
    // W = 5: the first particle is 2.5 m/s faster than the wheels read (they may be slipping
    // under the brakes), the second 2.5 m/s slower (the undriven wheels cannot read fast).
    pf.update_wheels(&front_wheels(5.0));
    let lw = pf.log_weights();
    assert!(
        (lw[0] - (-0.5 * (2.5f32 / 10.0).powi(2))).abs() < 1e-6,
        "{}",
        lw[0]
    );
    assert!((lw[1] - (-0.5f32)).abs() < 1e-6, "{}", lw[1]);
}

#[test]
fn the_wheel_lock_gate_keeps_locked_wheels_out_for_at_most_its_hold() {
    let track = gtarf();
    let gate = WheelLockGate {
        margin_mps: 1.5,
        // Five samples at 10 Hz, with room for the sum of their periods to round.
        max_hold_s: 0.45,
    };
    let config = |gate| ParticleFilterConfig {
        wheel_lock_gate: gate,
        ..still_with_wheels(WheelModel::BodyForward, 2.5)
    };
    let particles = [[0.0, 0.0, 0.0, 7.0, 0.0], [0.0, 0.0, 0.0, 5.0, 0.0]];
    let (mut gated, _) = filter(&track, config(Some(gate)), [0.0, 0.0, 0.0, 0.0]);
    let (mut plain, _) = filter(&track, config(None), [0.0, 0.0, 0.0, 0.0]);
    gated.set_particles(&particles);
    plain.set_particles(&particles);
    // Within the margin of the predicted 6 m/s: used, as without a gate.
    gated.update_wheels_at(&front_wheels(5.0), 10.0);
    plain.update_wheels_at(&front_wheels(5.0), 10.0);
    assert_eq!(gated.log_weights(), plain.log_weights());
    // Locked wheels (0 m/s while the particles move at 5 to 7): kept out for 0.5 s, five
    // samples at 10 Hz, and the weights stay as they were.
    let before = gated.log_weights().to_vec();
    for _ in 0..5 {
        gated.update_wheels_at(&front_wheels(0.0), 10.0);
    }
    assert_eq!(gated.log_weights(), &before[..]);
    assert_eq!(gated.update_counts().wheels_gated, 5);
    assert_eq!(gated.update_counts().wheels, 1);
    // The hold ran out: the wheels are believed again, until a sample agrees once more.
    gated.update_wheels_at(&front_wheels(0.0), 10.0);
    gated.update_wheels_at(&front_wheels(0.0), 10.0);
    assert_eq!(gated.update_counts().wheels, 3);
    assert!(gated.log_weights()[1] > gated.log_weights()[0]);
    gated.update_wheels_at(&front_wheels(5.5), 10.0);
    gated.update_wheels_at(&front_wheels(0.0), 10.0);
    assert_eq!(
        gated.update_counts().wheels_gated,
        6,
        "re-armed by the agreeing sample"
    );
}

#[test]
fn the_front_axle_wheel_model_reads_the_front_axle_s_speed_over_the_ground() {
    let track = gtarf();
    let config = still_with_wheels(WheelModel::FrontAxle, 2.5);
    let (pf, _) = filter(&track, config, [0.0, 0.0, 0.0, 0.0]);
    let mut pf = pf.with_front_axle(0.3);
    pf.set_particles(&[
        // Sliding at 40 deg: forward 4, sideways -3.6 (so the axle's sideways speed is -3.0).
        [0.0, 0.0, 0.0, 4.0, -3.6],
        // The body-forward model's answer for the same wheels: v_x = W.
        [0.0, 0.0, 0.0, 5.0, -3.6],
        // Rolling backwards at 5 m/s reads -5, not 5.
        [0.0, 0.0, 0.0, -4.0, -3.6],
    ]);
    // Yaw rate 2 rad/s (the latest IMU sample's): the front axle moves sideways at
    // v_y + 0.3 * 2.
    pf.propagate(&imu([0.0, 0.0], 2.0), 0.0);
    pf.update_wheels(&front_wheels(5.0));
    let lw = pf.log_weights();
    // sqrt(4^2 + 3^2) = 5 = W: no penalty.
    assert!(lw[0].abs() < 1e-6, "{}", lw[0]);
    let e1 = (5.0f32 * 5.0 + 3.0 * 3.0).sqrt() - 5.0;
    assert!(
        (lw[1] - (-0.5 * (e1 / 2.5).powi(2))).abs() < 1e-6,
        "{}",
        lw[1]
    );
    assert!(
        (lw[2] - (-0.5 * (10.0f32 / 2.5).powi(2))).abs() < 1e-5,
        "{}",
        lw[2]
    );
    // The paper's model weighs the sliding particle down and the one that matches |v_x| = W
    // not at all.
    let paper = still_with_wheels(WheelModel::BodyForward, 2.5);
    let (pf, _) = filter(&track, paper, [0.0, 0.0, 0.0, 0.0]);
    let mut pf = pf.with_front_axle(0.3);
    pf.set_particles(&[[0.0, 0.0, 0.0, 4.0, -3.6], [0.0, 0.0, 0.0, 5.0, -3.6]]);
    pf.update_wheels(&front_wheels(5.0));
    let lw = pf.log_weights();
    assert!(lw[0] < -0.07 && lw[1].abs() < 1e-9, "{lw:?}");
}

#[test]
fn the_front_wheel_model_reads_the_axle_s_velocity_along_the_steered_wheels() {
    let track = gtarf();
    let config = still_with_wheels(WheelModel::FrontWheel, 2.5);
    let (pf, _) = filter(&track, config.clone(), [0.0, 0.0, 0.0, 0.0]);
    let mut pf = pf.with_front_axle(0.3);
    // Cornering left at 6 m/s with 2 rad/s of yaw: the front axle moves sideways at
    // v_y + 0.3 * 2 = 0.4 m/s; the wheels are steered 0.3 rad left.
    pf.propagate(&imu([0.0, 0.0], 2.0), 0.0);
    let steer = 0.3f32;
    let read = |vx: f32, vy: f32| vx * steer.cos() + (vy + 0.6) * steer.sin();
    pf.set_particles(&[[0.0, 0.0, 0.0, 6.0, -0.2], [0.0, 0.0, 0.0, 6.3, -0.2]]);
    let w = read(6.0, -0.2);
    let ctx = WheelContext {
        steering_rad: steer,
        braking: false,
    };
    pf.update_wheels_in(&front_wheels(w as f64), 20.0, &ctx);
    let lw = pf.log_weights();
    // The first particle reads what the wheels read (to the polynomial sine's rounding).
    assert!(lw[0].abs() < 1e-6, "{}", lw[0]);
    let e = read(6.3, -0.2) - w;
    assert!(
        (lw[1] - (-0.5 * (e / 2.5).powi(2))).abs() < 1e-5,
        "{} against {}",
        lw[1],
        -0.5 * (e / 2.5).powi(2)
    );
    // The front axle's speed over the ground is sqrt(6^2 + 0.4^2), above what the steered
    // wheels read: that model weighs the first particle down.
    let (pf, _) = filter(
        &track,
        still_with_wheels(WheelModel::FrontAxle, 2.5),
        [0.0, 0.0, 0.0, 0.0],
    );
    let mut pf = pf.with_front_axle(0.3);
    pf.propagate(&imu([0.0, 0.0], 2.0), 0.0);
    pf.set_particles(&[[0.0, 0.0, 0.0, 6.0, -0.2]]);
    pf.update_wheels_in(&front_wheels(w as f64), 20.0, &ctx);
    assert!(pf.log_weights()[0] < -1e-3, "{}", pf.log_weights()[0]);
    // Without a context the steering is unknown and taken as straight ahead: the signed v_x
    // (rolling backwards at 5 m/s the wheels read -5, which |v_x| would put 10 m/s off).
    let (pf, _) = filter(&track, config, [0.0, 0.0, 0.0, 0.0]);
    let mut pf = pf.with_front_axle(0.3);
    pf.set_particles(&[[0.0, 0.0, 0.0, -5.0, -0.2]]);
    pf.update_wheels(&front_wheels(-5.0));
    assert!(pf.log_weights()[0].abs() < 1e-9, "{}", pf.log_weights()[0]);
}

#[test]
fn with_braking_only_the_slow_side_is_wide_only_under_the_brakes() {
    let track = gtarf();
    let config = ParticleFilterConfig {
        wheel_sigma: 0.5,
        wheel_slip_sigma_braking_only: true,
        ..still_with_wheels(WheelModel::BodyForward, 2.5)
    };
    // A particle 1 m/s faster than the wheels read, off the brakes, under them, and with
    // nothing known (the brakes may be on: the slow side's sigma, as without the setting).
    let weigh = |ctx: Option<WheelContext>| {
        let (mut pf, _) = filter(&track, config.clone(), [0.0, 0.0, 0.0, 0.0]);
        pf.set_particles(&[[0.0, 0.0, 0.0, 6.0, 0.0]]);
        match ctx {
            Some(ctx) => pf.update_wheels_in(&front_wheels(5.0), 20.0, &ctx),
            None => pf.update_wheels(&front_wheels(5.0)),
        }
        pf.log_weights()[0]
    };
    let rolling = WheelContext {
        steering_rad: 0.0,
        braking: false,
    };
    let braking = WheelContext {
        braking: true,
        ..rolling
    };
    let tight = -0.5 * (1.0f32 / 0.5).powi(2);
    let wide = -0.5 * (1.0f32 / 2.5).powi(2);
    assert!((weigh(Some(rolling)) - tight).abs() < 1e-6);
    assert!((weigh(Some(braking)) - wide).abs() < 1e-6);
    assert!((weigh(None) - wide).abs() < 1e-6);
    // A particle 1 m/s slower than the wheels read is weighed by the tight sigma under the
    // brakes too: the wheels do not read fast.
    let (mut pf, _) = filter(&track, config.clone(), [0.0, 0.0, 0.0, 0.0]);
    pf.set_particles(&[[0.0, 0.0, 0.0, 4.0, 0.0]]);
    pf.update_wheels_in(&front_wheels(5.0), 20.0, &braking);
    assert!((pf.log_weights()[0] - tight).abs() < 1e-6);
    // Without the setting the slow side is wide whatever the brakes do.
    let (mut pf, _) = filter(
        &track,
        ParticleFilterConfig {
            wheel_slip_sigma_braking_only: false,
            ..config.clone()
        },
        [0.0, 0.0, 0.0, 0.0],
    );
    pf.set_particles(&[[0.0, 0.0, 0.0, 6.0, 0.0]]);
    pf.update_wheels_in(&front_wheels(5.0), 20.0, &rolling);
    assert!((pf.log_weights()[0] - wide).abs() < 1e-6);
}

#[test]
fn image_likelihood_is_the_papers_exponential() {
    let track = gtarf();
    let spec = LocalMapSpec::SMALL;
    let (mut pf, map) = filter(&track, still(), [0.0, 0.0, 0.0, 0.0]);
    let p = track.centreline().point_at(60.0);
    let yaw = track.centreline().heading_at(60.0);
    pf.set_particles(&[[p[0] as f32, p[1] as f32, yaw as f32, 5.0, 0.0]]);
    // Against an all-ones map: log p = ln(lambda) - (lambda / N) sum |M - 1|.
    let ones = vec![1.0f32; spec.rows * spec.cols];
    let slice = map.local_slice(&spec, [p[0], p[1], yaw]);
    let expected = 30f32.ln() - 30.0 * mean_abs_difference(&slice, &ones);
    pf.update_image(&ones);
    let got = pf.log_weights()[0];
    // The filter reads the nearest pixel, the slice is bilinear: a small difference only.
    assert!((got - expected).abs() < 0.5, "log p {got} vs {expected}");
}

#[test]
fn a_late_map_is_scored_at_the_poses_of_its_frame() {
    let track = gtarf();
    let spec = LocalMapSpec::SMALL;
    let (mut pf, map) = filter(&track, still(), [0.0, 0.0, 0.0, 0.0]);
    let c = track.centreline();
    let at = |s: f64| {
        let p = c.point_at(s);
        [p[0] as f32, p[1] as f32, c.heading_at(s) as f32, 5.0, 0.0]
    };
    let (then, now) = (at(60.0), at(61.5));
    let seen = map.local_slice(&spec, [then[0] as f64, then[1] as f64, then[2] as f64]);
    // Now: the map of the frame's pose scored where the car was.
    pf.set_particles(&[then]);
    pf.update_image(&seen);
    let on_time = pf.log_weights()[0];
    // Late: marked at the frame's pose, scored after the particle moved 1.5 m on.
    pf.set_particles(&[then]);
    pf.mark_frame(7);
    let (mut moved, _) = filter(&track, still(), [0.0, 0.0, 0.0, 0.0]);
    moved.set_particles(&[now]);
    moved.update_image(&seen);
    let stale = moved.log_weights()[0];
    pf.propagate(&imu([0.0, 0.0], 0.0), 0.3);
    assert!(
        (pf.particle(0)[0] - then[0]).abs() > 1.0,
        "the particle moved"
    );
    pf.update_image_at(&seen, 7);
    assert_eq!(pf.log_weights()[0], on_time, "scored at the frame's pose");
    assert!(
        stale < on_time - 1.0,
        "at the current pose it scores worse: {stale} vs {on_time}"
    );
    assert_eq!(pf.pending_marks(), 0, "the mark is used up");
}

/// 37 particles (two vector groups and a remainder) spread along gtarf from s = 40 m, each a
/// little off the centreline, driving at 5 m/s.
fn spread(track: &Track) -> Vec<[f32; 5]> {
    let c = track.centreline();
    (0..37)
        .map(|k| {
            let s = 40.0 + 0.4 * k as f64;
            let p = c.point_at(s);
            let t = c.tangent_at(s);
            let d = 0.05 * ((k % 5) as f64 - 2.0);
            let yaw = c.heading_at(s) + 0.01 * (k % 3) as f64;
            [
                (p[0] - t[1] * d) as f32,
                (p[1] + t[0] * d) as f32,
                yaw as f32,
                5.0,
                0.0,
            ]
        })
        .collect()
}

#[test]
fn a_late_map_is_scored_at_the_frame_poses_of_each_particles_ancestor() {
    let track = gtarf();
    let spec = LocalMapSpec::SMALL;
    let (mut pf, map) = filter(&track, still(), [0.0, 0.0, 0.0, 0.0]);
    let start = spread(&track);
    pf.set_particles(&start);
    let poses = pf.mark_frame(7);
    assert_eq!(poses.len(), 37);
    // A map of one particle's view weights the particles unevenly; resampling then copies
    // some and drops others, so particle k no longer is the k-th marked.
    let first = &start[5];
    pf.update_image(&map.local_slice(&spec, [first[0] as f64, first[1] as f64, first[2] as f64]));
    pf.resample();
    let ancestors: Vec<[f32; 5]> = (0..pf.len()).map(|k| pf.particle(k)).collect();
    let distinct = ancestors
        .iter()
        .filter(|a| start.contains(a))
        .map(|a| start.iter().position(|s| s == a))
        .collect::<std::collections::BTreeSet<_>>();
    assert!(
        distinct.len() < 37 && ancestors.iter().all(|a| start.contains(a)),
        "resampling copied some particles: {} distinct",
        distinct.len()
    );
    // The particles drive on; the frame's map arrives.
    pf.propagate(&imu([0.0, 0.0], 0.0), 0.2);
    let probe = &start[20];
    let seen = map.local_slice(&spec, [probe[0] as f64, probe[1] as f64, probe[2] as f64]);
    pf.update_image_at(&seen, 7);
    let lambda = pf.config().lambda;
    let n = pf.patch().window().pixels() as f32;
    for (k, a) in ancestors.iter().enumerate() {
        let sum = pf.patch().abs_difference(a[0], a[1], a[2], &seen);
        let want = lambda.ln() - (lambda / n) * sum;
        assert_eq!(
            pf.log_weights()[k].to_bits(),
            want.to_bits(),
            "particle {k} scored at its ancestor's pose of the frame's time"
        );
    }
}

/// The filter of `a_late_map_is_scored_at_the_frame_poses_of_each_particles_ancestor`, up to
/// the frame's map: its marked poses and the map.
fn marked_and_moved(
    track: &Track,
) -> (
    ParticleFilter,
    std::sync::Arc<stack::pf::FramePoses>,
    Vec<f32>,
) {
    let spec = LocalMapSpec::SMALL;
    let (mut pf, map) = filter(track, still(), [0.0, 0.0, 0.0, 0.0]);
    let start = spread(track);
    pf.set_particles(&start);
    let poses = pf.mark_frame(7);
    let first = &start[5];
    pf.update_image(&map.local_slice(&spec, [first[0] as f64, first[1] as f64, first[2] as f64]));
    pf.resample();
    pf.propagate(&imu([0.0, 0.0], 0.0), 0.2);
    let probe = &start[20];
    let seen = map.local_slice(&spec, [probe[0] as f64, probe[1] as f64, probe[2] as f64]);
    (pf, poses, seen)
}

fn log_weight_bits(pf: &ParticleFilter) -> Vec<u32> {
    pf.log_weights().iter().map(|w| w.to_bits()).collect()
}

#[test]
fn sums_computed_beside_the_filter_give_the_update_it_computes_itself() {
    let track = gtarf();
    let (mut own, _, seen) = marked_and_moved(&track);
    own.update_image_at(&seen, 7);
    let reference = log_weight_bits(&own);
    // The sums of the frame's poses computed elsewhere (as the vision stage does), handed in.
    let (mut handed, poses, seen) = marked_and_moved(&track);
    let score = FrameScore::of(poses, handed.patch(), &seen);
    assert!(handed.update_image_scored(&seen, 7, None, Some(&score)));
    assert_eq!(log_weight_bits(&handed), reference);
    assert_eq!(handed.update_counts().images_scored_ahead, 1);
    assert_eq!(own.update_counts().images_scored_ahead, 0);
    // Sums of other poses (even equal ones, but not the ones marked; here of another map, so
    // that taking them would show) are not used.
    let (mut foreign, poses, seen) = marked_and_moved(&track);
    let copy = std::sync::Arc::new((*poses).clone());
    let wrong = FrameScore::of(copy, foreign.patch(), &vec![0.0; seen.len()]);
    foreign.update_image_scored(&seen, 7, None, Some(&wrong));
    assert_eq!(log_weight_bits(&foreign), reference);
    assert_eq!(foreign.update_counts().images_scored_ahead, 0);
    // Nor once the particles were replaced: the mark is gone, the current poses are scored.
    let (mut replaced, poses, seen) = marked_and_moved(&track);
    let now: Vec<[f32; 5]> = (0..replaced.len()).map(|k| replaced.particle(k)).collect();
    replaced.set_particles(&now);
    let stale = FrameScore::of(poses, replaced.patch(), &seen);
    replaced.update_image_scored(&seen, 7, None, Some(&stale));
    let (mut current, _, seen) = marked_and_moved(&track);
    current.set_particles(&now);
    current.update_image(&seen);
    assert_eq!(log_weight_bits(&replaced), log_weight_bits(&current));
    assert_ne!(log_weight_bits(&current), reference);
}

#[test]
fn resampling_copies_the_heavy_particles() {
    let track = gtarf();
    let (mut pf, _) = filter(&track, still(), [0.0, 0.0, 0.0, 0.0]);
    pf.set_particles(&[[0.0, 0.0, 0.0, 5.5, 0.0], [10.0, 0.0, 0.0, -20.0, 0.0]]);
    pf.update_wheels(&WheelSpeeds {
        stamp: SimTime(0),
        speeds: [5.5; 4],
    });
    pf.resample();
    let e = pf.estimate();
    assert!(e.x.abs() < 1e-9 && (e.vx - 5.5).abs() < 1e-6, "{e:?}");
    // Uniform weights after resampling: the estimate must not read the weights from before.
    assert_eq!(e.effective_samples, 2.0, "{e:?}");
}

#[test]
fn the_heading_estimate_is_a_circular_mean() {
    let track = gtarf();
    let (mut pf, _) = filter(&track, still(), [0.0, 0.0, 0.0, 0.0]);
    let a = std::f32::consts::PI - 0.1;
    pf.set_particles(&[[0.0, 0.0, a, 1.0, 0.0], [0.0, 0.0, -a, 1.0, 0.0]]);
    let e = pf.estimate();
    assert!(
        e.yaw.abs() > 3.1,
        "mean of +-(pi - 0.1) is pi, got {}",
        e.yaw
    );
}

/// Drives a known trajectory along the centreline at 5 m/s, feeding the filter the IMU readings
/// the motion implies (with noise) and the true local maps; returns the position errors.
fn track_known_trajectory(particles: usize, seconds: f64) -> Vec<(f64, f64, f64)> {
    let track = gtarf();
    let c = track.centreline();
    let spec = LocalMapSpec::SMALL;
    let v = 5.0;
    let s0 = 20.0;
    let p0 = c.point_at(s0);
    let cfg = ParticleFilterConfig {
        particles,
        ..ParticleFilterConfig::default()
    };
    let (mut pf, map) = filter(
        &track,
        cfg,
        [p0[0] + 0.4, p0[1] - 0.3, c.heading_at(s0) + 0.05, v],
    );
    let mut noise = SplitMix64::new(5);
    let mut out = Vec::new();
    let dt = 0.005;
    for k in 0..(seconds / dt) as usize {
        let s = s0 + v * k as f64 * dt;
        let kappa = c.curvature_at(s);
        let reading = imu(
            [
                0.05 * noise.next_normal(),
                v * v * kappa + 0.05 * noise.next_normal(),
            ],
            v * kappa + 0.005 * noise.next_normal(),
        );
        pf.propagate(&reading, dt as f32);
        if k % 10 == 0 {
            let p = c.point_at(s);
            let yaw = c.heading_at(s);
            pf.update_image(&map.local_slice(&spec, [p[0], p[1], yaw]));
            pf.update_wheels(&WheelSpeeds {
                stamp: SimTime(0),
                speeds: [v; 4],
            });
            let e = pf.estimate();
            out.push((e.x, e.y, (e.x - p[0]).hypot(e.y - p[1])));
        }
        if k % 40 == 0 {
            pf.resample();
        }
    }
    out
}

#[test]
fn the_filter_tracks_a_known_trajectory() {
    let errors = track_known_trajectory(2000, 12.0);
    let tail: Vec<f64> = errors.iter().skip(20).map(|e| e.2).collect();
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    let max = tail.iter().cloned().fold(0.0, f64::max);
    assert!(mean < 0.3, "mean position error {mean:.3} m");
    assert!(max < 1.0, "max position error {max:.3} m");
}

#[test]
fn results_are_bit_identical_for_any_thread_count() {
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| track_known_trajectory(1000, 2.0))
    };
    let (a, b) = (run(1), run(2));
    assert!(a
        .iter()
        .zip(&b)
        .all(|(x, y)| x.0.to_bits() == y.0.to_bits() && x.1.to_bits() == y.1.to_bits()));
}

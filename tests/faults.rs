//! Every fault type takes effect at the moment its trigger names, and ends after its duration:
//! short runs on the oval, read through the trace's fault and sensor columns.
use rally::runner::{ClosedLoop, RunResult, TraceRow};
use rally::scenario::Scenario;

use crate::common;

/// A 3 s run on the oval at a steady 5 m/s with the particle filter and `faults`.
fn run_with(faults: &str, extra: &str) -> (Scenario, RunResult) {
    run_on(
        "{ mode: particle_filter, particle_filter: { particles: 800 } }",
        faults,
        extra,
    )
}

/// The same with the estimation section `estimation`.
fn run_on(estimation: &str, faults: &str, extra: &str) -> (Scenario, RunResult) {
    let s = common::scenario_on(
        "oval",
        4,
        &format!(
            "duration_s: 3.0\nstart: {{ speed_mps: 5.0 }}\nestimation: {estimation}\nfaults:\n{faults}\n{extra}"
        ),
    );
    let r = ClosedLoop::new(&s).unwrap().run(|_, _| {}).unwrap();
    (s, r)
}

/// Rows strictly inside [from, to) and well outside it (before `from` and after `to`), leaving
/// one trace period at each edge.
fn split(trace: &[TraceRow], from: f64, to: f64) -> (Vec<&TraceRow>, Vec<&TraceRow>) {
    let inside = trace
        .iter()
        .filter(|r| r.t > from + 0.021 && r.t < to - 0.001)
        .collect();
    let outside = trace
        .iter()
        .filter(|r| (r.t < from - 0.001 && r.t > 0.5) || r.t > to + 0.05)
        .collect();
    (inside, outside)
}

fn window(r: &RunResult) -> (f64, f64) {
    let e = &r.fault_events[0];
    (e.start_s, e.end_s.unwrap_or(f64::INFINITY))
}

#[test]
fn a_time_trigger_starts_and_ends_on_time() {
    let (_, r) = run_with(
        "  - { kind: imu_dropout, at: { time_s: 1.0 }, duration_s: 0.5 }",
        "",
    );
    let (from, to) = window(&r);
    assert!((from - 1.0).abs() < 0.003, "started at {from}");
    assert!((to - 1.5).abs() < 0.003, "ended at {to}");
    let (inside, outside) = split(&r.trace, from, to);
    assert!(inside.iter().all(|row| row.faults == "imu_dropout#0"));
    assert!(outside.iter().all(|row| row.faults.is_empty()));
    assert!(
        inside.iter().all(|row| row.imu_accel_x.is_nan()),
        "IMU samples in the dropout"
    );
    assert!(outside.iter().all(|row| !row.imu_accel_x.is_nan()));
}

#[test]
fn a_place_trigger_starts_where_the_car_passes_that_distance() {
    let (s, r) = run_with(
        "  - { kind: wheel_dropout, at: { lap: 1, s_m: 6.0 }, duration_s: 0.3 }",
        "",
    );
    let (from, _) = window(&r);
    let track = &s.track;
    let row = r.trace.iter().find(|row| row.t >= from - 1e-9).unwrap();
    let sign = track.progress_sign(s.direction);
    let past_line = ((row.s - track.start_s()) * sign).rem_euclid(track.centreline().length());
    assert!(
        (past_line - 6.0).abs() < 0.3,
        "started {past_line:.2} m past the line"
    );
    let (inside, outside) = split(&r.trace, from, from + 0.3);
    assert!(inside.iter().all(|row| row.wheel_front.is_nan()));
    assert!(outside.iter().all(|row| !row.wheel_front.is_nan()));
}

#[test]
fn imu_bias_and_noise_change_the_delivered_samples() {
    // On the true state: the controller then does not react to the biased samples, so the
    // car's own acceleration is the same inside the window and out, and the shift is the bias.
    let (_, r) = run_on(
        "{ mode: ground_truth }",
        "  - { kind: imu_bias, at: { time_s: 1.0 }, duration_s: 1.0, accel: [4.0, 0.0, 0.0], gyro: [0.0, 0.0, 1.0] }",
        "",
    );
    let (from, to) = window(&r);
    let (inside, outside) = split(&r.trace, from, to);
    let mean = |rows: &[&TraceRow], f: fn(&TraceRow) -> f64| {
        rows.iter().map(|r| f(r)).sum::<f64>() / rows.len() as f64
    };
    let da = mean(&inside, |r| r.imu_accel_x) - mean(&outside, |r| r.imu_accel_x);
    // The gyro against the true yaw rate: the bends and straights inside and outside the
    // window then do not matter.
    let dg = mean(&inside, |r| r.imu_gyro_z - r.yaw_rate)
        - mean(&outside, |r| r.imu_gyro_z - r.yaw_rate);
    assert!((da - 4.0).abs() < 1.0, "accel shift {da:.2}");
    assert!((dg - 1.0).abs() < 0.15, "gyro shift {dg:.2}");

    let (_, r) = run_with(
        "  - { kind: imu_noise, at: { time_s: 1.0 }, duration_s: 1.0, accel_std: 3.0 }",
        "",
    );
    let (from, to) = window(&r);
    let (inside, outside) = split(&r.trace, from, to);
    let jitter = |rows: &[&TraceRow]| {
        rows.windows(2)
            .map(|w| (w[1].imu_accel_x - w[0].imu_accel_x).abs())
            .sum::<f64>()
            / (rows.len() - 1) as f64
    };
    // White noise of std 3 makes successive samples differ by 3 sqrt(2) sqrt(2 / pi) = 3.39
    // on average; the car's own motion changes its acceleration far less from sample to sample.
    let expected = 3.0 * 2f64.sqrt() * (2.0 / std::f64::consts::PI).sqrt();
    let (jin, jout) = (jitter(&inside), jitter(&outside));
    assert!(
        jin > 0.7 * expected && jout < 0.5 * expected,
        "sample-to-sample change {jin:.2} inside, {jout:.2} outside, noise alone {expected:.2}"
    );
}

#[test]
fn wheel_scale_scales_the_delivered_speeds() {
    let (_, r) = run_with(
        "  - { kind: wheel_scale, at: { time_s: 1.0 }, duration_s: 1.0, scale: 1.5 }",
        "",
    );
    let (from, to) = window(&r);
    let (inside, outside) = split(&r.trace, from, to);
    let ratio = |rows: &[&TraceRow]| {
        rows.iter().map(|r| r.wheel_front / r.vx).sum::<f64>() / rows.len() as f64
    };
    assert!(
        (ratio(&inside) / ratio(&outside) - 1.5).abs() < 0.1,
        "{} vs {}",
        ratio(&inside),
        ratio(&outside)
    );
}

#[test]
fn mud_changes_the_friction_on_its_stretch_only() {
    let (s, r) = run_with(
        "  - { kind: mud, friction: 0.3, from_m: 3.0, to_m: 8.0 }",
        "",
    );
    let track = &s.track;
    let sign = track.progress_sign(s.direction);
    let mut seen = false;
    for row in r.trace.iter().filter(|r| r.t > 0.05) {
        let past = ((row.s - track.start_s()) * sign).rem_euclid(track.centreline().length());
        if (3.2..7.8).contains(&past) {
            assert_eq!(row.friction, 0.3, "in the mud at {past:.2} m");
            seen = true;
        } else if !(2.8..8.2).contains(&past) {
            assert_eq!(
                row.friction,
                track.spec().friction,
                "outside the mud at {past:.2} m"
            );
        }
    }
    assert!(seen, "the car never reached the mud");
}

#[test]
fn kidnaps_move_the_car_or_the_estimate_at_the_trigger() {
    let (_, r) = run_with(
        "  - { kind: kidnap, target: vehicle, at: { time_s: 1.5 }, offset: [0.0, 0.5, 0.0] }",
        "",
    );
    let t = r.fault_events[0].start_s;
    let before = r.trace.iter().rfind(|row| row.t < t).unwrap();
    let after = r.trace.iter().find(|row| row.t > t).unwrap();
    let jump = (after.x - before.x).hypot(after.y - before.y);
    // 0.5 m sideways plus at most one trace period of driving (0.1 m at 5 m/s).
    assert!((0.45..0.65).contains(&jump), "the car moved {jump:.3} m");

    let (_, r) = run_with(
        "  - { kind: kidnap, target: estimate, at: { time_s: 1.5 }, offset: [1.0, 0.0, 0.0] }",
        "",
    );
    let t = r.fault_events[0].start_s;
    let err = |row: &TraceRow| {
        (row.est_x.expect("an estimate") - row.x).hypot(row.est_y.expect("an estimate") - row.y)
    };
    let before = r.trace.iter().rfind(|row| row.t < t).unwrap();
    let after = r.trace.iter().find(|row| row.t > t + 0.025).unwrap();
    assert!(
        err(before) < 0.4 && err(after) > 0.7,
        "error {:.2} -> {:.2}",
        err(before),
        err(after)
    );
}

#[test]
fn latency_faults_age_the_stage_they_name() {
    // Each stage's own latency (the defaults: controller 20 ms, estimate 5 ms, camera and
    // perception 17 + 17 ms) comes first; the fault adds 80 ms to it.
    for (stage, column, base) in [
        ("controller", 0, 20.0),
        ("estimation", 1, 5.0),
        ("perception", 2, 34.0),
    ] {
        let (_, r) = run_with(
            &format!("  - {{ kind: latency, stage: {stage}, latency_ms: 80.0, at: {{ time_s: 1.0 }}, duration_s: 1.0 }}"),
            "",
        );
        let (from, to) = window(&r);
        let age =
            |row: &TraceRow| [row.command_age_ms, row.estimate_age_ms, row.map_age_ms][column];
        // Values produced during the fault arrive 80 ms late; wait for the old ones to drain.
        let (inside, outside) = split(&r.trace, from + 0.15, to);
        let worst_outside = outside
            .iter()
            .filter(|r| r.t < from)
            .map(|r| age(r))
            .fold(0.0, f64::max);
        assert!(
            inside.iter().all(|row| age(row) >= base + 79.9),
            "{stage}: ages inside {:?}",
            inside.iter().map(|r| age(r)).take(5).collect::<Vec<_>>()
        );
        assert!(
            worst_outside < base + 60.0,
            "{stage}: age before the fault {worst_outside}"
        );
    }
}

#[test]
fn camera_faults_reach_the_maps_and_corruption_changes_them() {
    let (_, r) = run_with(
        "  - { kind: camera_blackout, at: { time_s: 1.0 }, duration_s: 0.5 }",
        "",
    );
    let (from, to) = window(&r);
    let (inside, outside) = split(&r.trace, from, to);
    assert!(
        inside.iter().all(|row| row.map_mean.is_nan()),
        "no maps in a blackout"
    );
    assert!(outside.iter().filter(|row| !row.map_mean.is_nan()).count() > 20);
    // Every map delivered is the one perception made: each was scored on the vision stage.
    let u = r.filter_updates.unwrap();
    assert!(u.images > 20 && u.images_scored_ahead == u.images, "{u:?}");

    let (s, r) = run_with(
        "  - { kind: corrupt_map, mode: zero, at: { time_s: 1.0 }, duration_s: 0.5 }",
        "",
    );
    let (from, to) = window(&r);
    let (inside, outside) = split(&r.trace, from, to);
    assert!(inside
        .iter()
        .filter(|row| !row.map_mean.is_nan())
        .all(|row| row.map_mean == 0.0));
    assert!(outside
        .iter()
        .filter(|row| !row.map_mean.is_nan())
        .all(|row| row.map_mean > 0.05));
    // A corrupted map is not the one the vision stage scored: the filter scores it itself,
    // each of the half second's maps (give or take one at either end).
    let u = r.filter_updates.unwrap();
    let own = u.images - u.images_scored_ahead;
    let corrupted = (s.file.estimation.measurement_hz * 0.5).round() as u64;
    assert!(
        (corrupted - 1..=corrupted + 1).contains(&own) && u.images > 20,
        "{u:?}, {corrupted} maps corrupted"
    );

    // A frozen camera delivers the same map again.
    let (_, r) = run_with(
        "  - { kind: camera_frozen, at: { time_s: 1.0 }, duration_s: 0.5 }",
        "",
    );
    let (from, to) = window(&r);
    let (inside, _) = split(&r.trace, from, to);
    let means: Vec<f64> = inside
        .iter()
        .filter(|row| !row.map_mean.is_nan())
        .map(|r| r.map_mean)
        .collect();
    assert!(
        means.len() >= 5 && means.windows(2).all(|w| w[0] == w[1]),
        "{means:?}"
    );
}

#[test]
fn camera_image_faults_reach_the_frames_at_their_times() {
    use std::sync::{Arc, Mutex};
    let s = common::scenario_on(
        "oval",
        4,
        "duration_s: 2.0\nstart: { speed_mps: 5.0 }\nfaults:\n  - { kind: camera_exposure, gain: 3.0, at: { time_s: 0.5 }, duration_s: 0.3 }\n  - { kind: camera_glare, strength: 0.7, at: { time_s: 1.0 }, duration_s: 0.3 }\n  - { kind: camera_noise, std: 30.0, at: { time_s: 1.5 }, duration_s: 0.3 }\n",
    );
    let mut s = s;
    s.file.output.save_frames = true;
    let frames = Arc::new(Mutex::new(Vec::new()));
    let sink = frames.clone();
    ClosedLoop::new(&s)
        .unwrap()
        .with_frame_sink(Box::new(move |f, _| {
            sink.lock().unwrap().push(f.clone());
            Ok(())
        }))
        .run(|_, _| {})
        .unwrap();
    let frames = frames.lock().unwrap();
    let luma =
        |f: &msgs::CameraFrame| f.rgb.iter().map(|&v| v as f64).sum::<f64>() / f.rgb.len() as f64;
    let at = |t: f64| {
        frames
            .iter()
            .find(|f| (f.stamp.as_secs_f64() - t).abs() < 1e-6)
            .unwrap()
    };
    let roughness = |f: &msgs::CameraFrame| {
        f.rgb
            .windows(4)
            .step_by(3)
            .map(|w| (w[0] as f64 - w[3] as f64).abs())
            .sum::<f64>()
            / f.rgb.len() as f64
    };
    let normal = at(0.4);
    assert!(luma(at(0.6)) > luma(normal) + 30.0, "exposure");
    assert!(luma(at(0.85)) < luma(normal) + 10.0, "exposure ended");
    assert!(luma(at(1.1)) > luma(normal) + 40.0, "glare");
    assert!(roughness(at(1.6)) > 2.0 * roughness(at(1.4)), "noise");
}

#[test]
fn a_wheel_dropout_removes_the_wheel_speeds_and_a_blackout_leaves_them() {
    let (_, r) = run_with(
        "  - { kind: wheel_dropout, at: { time_s: 1.0 }, duration_s: 1.0 }",
        "",
    );
    let (from, to) = window(&r);
    let (inside, outside) = split(&r.trace, from, to);
    assert!(
        inside.iter().all(|row| row.filter_wheel_updates == 0),
        "the filter used wheel speeds in the dropout"
    );
    assert!(inside.iter().any(|row| row.filter_image_updates > 0));
    // The wheel sensor runs at 70 Hz, faster than the trace's rows.
    assert!(outside.iter().all(|row| row.filter_wheel_updates > 0));
    // A camera blackout (oracle perception: no map) silences the image update only.
    let (_, r) = run_with(
        "  - { kind: camera_blackout, at: { time_s: 1.0 }, duration_s: 1.0 }",
        "",
    );
    let (from, to) = window(&r);
    let (inside, outside) = split(&r.trace, from, to);
    assert!(inside.iter().all(|row| row.filter_image_updates == 0));
    assert!(
        inside.iter().all(|row| row.filter_wheel_updates > 0),
        "a blackout must not silence the wheel sensor"
    );
    assert!(outside.iter().any(|row| row.filter_image_updates > 0));
}

#[test]
fn the_trace_has_no_estimate_before_the_estimator_gives_one() {
    let (_, r) = run_on(
        "{ mode: particle_filter, particle_filter: { particles: 800 } }",
        "  []",
        "latency: { estimation_ms: 200 }",
    );
    let early: Vec<&TraceRow> = r.trace.iter().filter(|row| row.t < 0.195).collect();
    assert!(!early.is_empty());
    assert!(
        early
            .iter()
            .all(|row| row.est_x.is_none() && row.est_y.is_none() && row.est_yaw.is_none()),
        "an estimate in the trace before the first one arrived"
    );
    assert!(r
        .trace
        .iter()
        .filter(|row| row.t > 0.25)
        .all(|row| row.est_x.is_some()));
}

/// The deep-mud known failure (scenarios/faults/known-failures/mud-deep.yaml) is reported as
/// what it is: planning for the track's friction, the car slides wide in the mud and hits the
/// outside barrier there, and the run ends `crashed` with that crash (not a time-out with no
/// cause).
#[test]
fn the_deep_mud_known_failure_ends_in_the_outside_barrier_in_the_mud() {
    let s = common::extending("scenarios/faults/known-failures/mud-deep.yaml", "");
    let r = common::run(&s);
    assert_eq!(r.outcome, rally::runner::Outcome::Crashed, "{:?}", r.stalls);
    assert_eq!(r.scores.crashes.len(), 1, "{:?}", r.scores.crashes);
    let c = &r.scores.crashes[0];
    assert_eq!(c.kind, sim::CrashKind::Barrier, "{c:?}");
    // In (or just past) the mud, 45 to 65 m past the line, on the outside (right) of the bend.
    assert!((40.0..=75.0).contains(&c.s_m), "crashed at s = {} m", c.s_m);
    assert!(c.lateral_m < 0.0, "{c:?}");
}

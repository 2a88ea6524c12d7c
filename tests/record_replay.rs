//! Recording and replay: a recorded run read by an independent MCAP reader, the same bytes for
//! any thread count, and replay giving back the recorded estimates bit for bit.

use rally::record::{recorded_scenario, replay, Recording};
use rally::runner::ClosedLoop;
use rally::scenario::Scenario;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common;

/// The default vision scenario (camera, ED-R-S, particle filter, MPPI) for `seconds`, with a
/// camera blackout from 2.5 s for 0.3 s (so that the events channel has messages) and the
/// image guard on (so that the guard's look at the frames is replayed too).
fn vision(seconds: f64) -> Scenario {
    let text = format!(
        "extends: gtarf-6ms-pf-edrs.yaml\nduration_s: {seconds}\noutput: {{ plot: false }}\nestimation: {{ image_guard: {{ enabled: true }} }}\nfaults:\n  - kind: camera_blackout\n    at: {{ time_s: 2.5 }}\n    duration_s: 0.3\n"
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test-record.yaml");
    Scenario::from_yaml_str(&text, &path).unwrap()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rally-record-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn record(s: &Scenario, path: &Path, threads: usize) -> rally::runner::RunResult {
    ClosedLoop::new(s)
        .unwrap()
        .with_threads(threads)
        .with_recording(path)
        .run(|_, _| {})
        .unwrap()
}

/// A Python with the `mcap` and `mcap-protobuf-support` packages: `RALLY_MCAP_PYTHON`, or a
/// virtual environment under target/ made from PyPI on first use.
fn mcap_python() -> PathBuf {
    if let Ok(p) = std::env::var("RALLY_MCAP_PYTHON") {
        return PathBuf::from(p);
    }
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/mcap-venv");
    let python = venv.join("bin/python");
    let ready = Command::new(&python)
        .args(["-c", "import mcap, mcap_protobuf"])
        .status()
        .is_ok_and(|s| s.success());
    if !ready {
        let made = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&venv)
            .status()
            .expect("python3 runs");
        assert!(made.success(), "python3 -m venv {} failed", venv.display());
        let pip = Command::new(venv.join("bin/pip"))
            .args([
                "install",
                "--quiet",
                "mcap==1.6.*",
                "mcap-protobuf-support==0.6.*",
            ])
            .status()
            .expect("pip runs");
        assert!(
            pip.success(),
            "installing mcap and mcap-protobuf-support from PyPI failed"
        );
    }
    python
}

#[test]
fn a_recorded_vision_run_reads_back_in_an_independent_reader() {
    let seconds = 6.0;
    let s = vision(seconds);
    let dir = temp("reader");
    let path = dir.join("run.mcap");
    let r = record(&s, &path, 2);
    // The expectations below are those of a run that lasted: no crash.
    assert!(r.scores.crashes.is_empty(), "{:?}", r.scores.crashes);
    let rec = r.record.expect("the run was recorded");
    assert!(rec.bytes > 100_000, "{} bytes", rec.bytes);
    let f = &s.file;
    let proto = |schema: &str, rate: f64| serde_json::json!({ "schema": schema, "encoding": "protobuf", "rate_hz": rate });
    let json = |schema: &str, rate: f64| serde_json::json!({ "schema": schema, "encoding": "json", "rate_hz": rate });
    let once =
        |schema: &str| serde_json::json!({ "schema": schema, "encoding": "protobuf", "count": 1 });
    // The maps that reach the filter: every measurement after the first arrives (camera and
    // perception latency), less the blackout's (the guard is off: the network's maps of the
    // black frames are delivered too).
    let expected = serde_json::json!({
        "duration_s": r.sim_time_s,
        "metadata": ["name", "scenario", "scenario_resolved", "seed", "track", "version"],
        "topics": {
            "/camera/image": proto("foxglove.CompressedImage", f.camera.rate_hz),
            "/camera/calibration": once("foxglove.CameraCalibration"),
            "/tf": proto("foxglove.FrameTransforms", 50.0),
            "/pose/true": proto("foxglove.PoseInFrame", 50.0),
            "/pose/estimate": proto("foxglove.PoseInFrame", f.estimation.rate_hz),
            "/filter/particles": proto("foxglove.PointCloud", 10.0),
            "/costmap/perceived": proto("foxglove.Grid", f.estimation.measurement_hz),
            "/costmap/true": proto("foxglove.Grid", f.estimation.measurement_hz),
            "/track": once("foxglove.SceneUpdate"),
            "/mppi/paths": proto("foxglove.SceneUpdate", f.controller.rate_hz / 5.0),
            "/events": { "schema": "foxglove.Log", "encoding": "protobuf", "count": 2 },
            "/sensors/imu": json("rally.ImuSample", 200.0),
            "/sensors/wheels": json("rally.WheelSpeeds", rally::runner::WHEEL_HZ),
            "/trace": json("rally.TraceRow", f.output.trace_hz),
            // A tick whenever the filter is given something: at least every IMU sample.
            "/rally/estimator": { "schema": "rally.EstimatorTick", "encoding": "json",
                "min_rate_hz": 200.0 },
        }
    });
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mcap_check.py");
    let out = Command::new(mcap_python())
        .arg(&script)
        .arg(&path)
        .arg(expected.to_string())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("0 failures"), "{text}");
}

#[test]
fn a_recording_is_the_same_bytes_for_any_thread_count_and_changes_no_result() {
    let s = vision(3.0);
    let dir = temp("bytes");
    let (a, b) = (dir.join("a.mcap"), dir.join("b.mcap"));
    let ra = record(&s, &a, 1);
    let rb = record(&s, &b, 2);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert_eq!(
        common::deterministic_bytes(&s, &ra),
        common::deterministic_bytes(&s, &rb)
    );
    // Recording changes nothing of the run.
    let plain = common::run_with_threads(&s, 2);
    assert_eq!(
        common::deterministic_bytes(&s, &plain),
        common::deterministic_bytes(&s, &ra)
    );
    assert!(plain.record.is_none());
}

#[test]
fn each_wheel_sample_carries_the_servo_s_steering_and_the_brakes_as_applied() {
    // Race mode on oracle perception (no camera), 8 s: full steering both ways and hard braking.
    let text = "extends: gtarf-race-pf-oracle.yaml\nlaps: null\nduration_s: 8.0\noutput: { plot: false }\n";
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test-record.yaml");
    let s = Scenario::from_yaml_str(text, &path).unwrap();
    let max_rad = s.file.vehicle.steering.max_angle_deg.to_radians();
    let dir = temp("wheel-context");
    let file = dir.join("race.mcap");
    let run = record(&s, &file, 2);
    let rec = Recording::open(&file).unwrap();
    // The command over the step before each tick. Commands change only at plan ticks (every
    // 20 ms; the race scenario has no feedback and no dither), and a trace row, every 20 ms, is
    // stamped at the end of its physics step with that step's command: the one the plan tick
    // before it set. So the first row at or after the tick's time.
    let rows: Vec<(u64, f64, f64)> = run
        .trace
        .iter()
        .map(|r| (msgs::SimTime::from_secs_f64(r.t).0, r.steering, r.throttle))
        .collect();
    let (mut samples, mut brakes_agree, mut braking) = (0usize, 0usize, 0usize);
    let (mut sxy, mut sxx, mut syy, mut widest) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for tick in &rec.ticks {
        let Some(ctx) = tick.wheel_context else {
            assert!(
                tick.wheels.is_none(),
                "a wheel sample without its context at {:?}",
                tick.t
            );
            continue;
        };
        assert!(tick.wheels.is_some(), "a context without a wheel sample");
        let Some(&(_, steering, throttle)) = rows.get(rows.partition_point(|r| r.0 < tick.t.0))
        else {
            continue;
        };
        samples += 1;
        braking += usize::from(ctx.braking);
        brakes_agree += usize::from(ctx.braking == (throttle < 0.0));
        // The servo's angle follows the command at its rate: same sign and scale, lagging.
        let (x, y) = (ctx.steering_rad as f64, steering * max_rad);
        assert!(x.abs() <= max_rad + 1e-6, "{x} rad beyond the lock");
        sxy += x * y;
        sxx += x * x;
        syy += y * y;
        widest = widest.max(x.abs());
    }
    assert!(samples > 400, "{samples} wheel samples");
    assert!(
        braking > 10 && braking < samples - 10,
        "{braking} of {samples} braking"
    );
    assert!(
        brakes_agree as f64 >= 0.99 * samples as f64,
        "brakes as commanded in {brakes_agree} of {samples}"
    );
    let correlation = sxy / (sxx * syy).sqrt();
    assert!(
        correlation > 0.9,
        "steering against the command: {correlation}"
    );
    assert!(widest > 0.5 * max_rad, "the widest angle {widest} rad");
}

#[test]
fn replay_with_the_recorded_settings_gives_the_recorded_estimates_bit_for_bit() {
    let s = vision(5.0);
    let dir = temp("replay");
    let path = dir.join("run.mcap");
    let run = record(&s, &path, 2);
    assert!(run.scores.crashes.is_empty(), "{:?}", run.scores.crashes);
    let rec = Recording::open(&path).unwrap();
    let same = recorded_scenario(&rec, &[]).unwrap();
    // The run scored each map on its vision stage, replay where the filter applies it: the
    // same bits.
    let r = replay(&rec, &same, "recorded").unwrap();
    let asked = 5.0 * s.file.estimation.rate_hz;
    assert!(
        r.estimates as f64 >= 0.9 * asked,
        "{} estimates",
        r.estimates
    );
    assert_eq!(
        r.identical, r.estimates,
        "first difference at {:?} s",
        r.first_difference_s
    );
    // Scored as the run scored itself.
    let p = run.errors.position_stats();
    assert_eq!(r.position_error_mean_m.to_bits(), p.mean.to_bits());
    assert_eq!(r.position_error_max_m.to_bits(), p.max.to_bits());
    // Another setting on the same drive gives other estimates: replay measures the choice.
    let fewer = recorded_scenario(
        &rec,
        &[("estimation.particle_filter.particles".into(), "1600".into())],
    )
    .unwrap();
    let r = replay(&rec, &fewer, "1600").unwrap();
    assert_eq!(r.estimates, run.errors.samples.len());
    assert!(
        r.identical < r.estimates / 2,
        "{} of {}",
        r.identical,
        r.estimates
    );
    let eds = recorded_scenario(
        &rec,
        &[(
            "estimation.perception.onnx.model".into(),
            "../models/ed-s.onnx".into(),
        )],
    )
    .unwrap();
    let r = replay(&rec, &eds, "ed-s").unwrap();
    assert!(
        r.identical < r.estimates / 2,
        "{} of {}",
        r.identical,
        r.estimates
    );
}

fn rally(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rally"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

/// Replays `path` with ED-R-S only; asserts exit 2 and returns what it said.
fn refused_with_a_network(path: &Path) -> String {
    let out = rally(&[
        "replay",
        path.to_str().unwrap(),
        "--no-recorded",
        "--variant",
        "net:estimation.perception.mode=onnx,estimation.perception.onnx.model=../models/ed-r-s.onnx",
    ]);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{err}");
    err
}

#[test]
fn replay_refuses_what_it_cannot_replay_with_a_clear_message() {
    let dir = temp("refuse");
    // Not an MCAP file.
    let text = dir.join("notes.mcap");
    std::fs::write(&text, "not a recording").unwrap();
    let out = rally(&["replay", text.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("notes.mcap") && err.contains("not an MCAP file"),
        "{err}"
    );

    // An oracle-perception run without a camera, replayed with a network: no frames.
    let oracle = common::scenario_on(
        "gtarf",
        1,
        "duration_s: 2\nestimation: { mode: particle_filter }\n",
    );
    let path = dir.join("oracle.mcap");
    record(&oracle, &path, 2);
    let err = refused_with_a_network(&path);
    assert!(
        err.contains("oracle.mcap") && err.contains("no camera frames"),
        "{err}"
    );

    // Frames of another size than the network reads: perception says so.
    let small = Scenario::from_yaml_str(
        "track: ../tracks/gtarf.yaml\nseed: 1\nobjective: { target_speed_mps: 5.0 }\nduration_s: 2\nestimation: { mode: particle_filter }\ncamera: { width: 128, height: 96 }\noutput: { plot: false, save_frames: true, dir: /tmp/rally-record-frames }\n",
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test.yaml"),
    )
    .unwrap();
    let path = dir.join("small.mcap");
    ClosedLoop::new(&small)
        .unwrap()
        .with_recording(&path)
        .run(|_, _| {})
        .unwrap();
    let err = refused_with_a_network(&path);
    assert!(
        err.contains("a 128x96 frame, the network takes 160x128"),
        "{err}"
    );

    // A run on the true state holds no estimator inputs.
    let truth = common::scenario_on("gtarf", 1, "duration_s: 2\n");
    let path = dir.join("truth.mcap");
    record(&truth, &path, 2);
    let out = rally(&["replay", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("truth.mcap") && err.contains("no estimator inputs"),
        "{err}"
    );
}

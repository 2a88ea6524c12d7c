//! The vision stack in the loop: camera frames through the shipped ED-R-S network into the
//! particle filter, MPPI driving on the estimate, on gtarf.
use rally::runner::ClosedLoop;

use crate::common;

#[test]
fn the_network_localises_the_car_while_it_drives() {
    let s = common::scenario_on(
        "gtarf",
        2,
        "duration_s: 8.0\nestimation: { mode: particle_filter, particle_filter: { particles: 3200 }, perception: { mode: onnx, onnx: { model: ../models/ed-r-s.onnx } } }\n",
    );
    let r = ClosedLoop::new(&s).unwrap().run(|_, _| {}).unwrap();
    assert!(r.scores.crashes.is_empty(), "{:?}", r.scores.crashes);
    assert!(r.frames >= 159, "{} frames", r.frames);
    let p = r.errors.position_stats();
    assert_eq!(
        r.errors.outcome(),
        rally::scoring_errors::EstimatorOutcome::Tracked
    );
    assert!(p.mean < 0.6, "mean position error {:.3} m", p.mean);
    // Each map was scored at its frame's poses on the vision stage, off the loop's thread.
    let u = r.filter_updates.unwrap();
    assert!(
        u.images >= 150 && u.images_scored_ahead == u.images,
        "{u:?}"
    );
    assert!(
        r.scores.progress_m > 25.0,
        "drove {:.1} m",
        r.scores.progress_m
    );
}

/// Everything of a vision run that must not depend on how it ran: the summary without
/// `compute`, and the trace.
fn vision_bytes(pipelined: bool, threads: usize) -> (String, Vec<u8>) {
    let s = common::scenario_on(
        "gtarf",
        3,
        &format!("duration_s: 3.0
execution: {{ pipelined: {pipelined} }}
estimation: {{ mode: particle_filter, particle_filter: {{ particles: 1000 }}, perception: {{ mode: onnx, onnx: {{ model: ../models/ed-r-s.onnx }} }} }}
faults:
  - {{ kind: latency, stage: perception, latency_ms: 60, at: {{ time_s: 1.0 }}, duration_s: 1.0 }}
"),
    );
    let r = common::run_with_threads(&s, threads);
    assert_eq!(r.pipelined, pipelined);
    assert!(r.frames >= 59, "{} frames", r.frames);
    common::deterministic_bytes(&s, &r)
}

#[test]
fn pipelined_and_sequential_loops_give_the_same_bytes_for_one_and_two_threads() {
    // With the default latencies (and a perception latency that changes mid-run), MPPI and the
    // camera and network run on their own threads while the simulation advances, or in turn.
    let reference = vision_bytes(false, 1);
    assert!(reference.1.len() > 10_000);
    for (pipelined, threads) in [(true, 1), (true, 2), (false, 2)] {
        let got = vision_bytes(pipelined, threads);
        assert_eq!(
            got.0, reference.0,
            "summary, pipelined {pipelined}, {threads} threads"
        );
        assert!(
            got.1 == reference.1,
            "trace differs, pipelined {pipelined}, {threads} threads"
        );
    }
}

#[test]
fn a_missing_or_unfit_model_is_a_clear_error() {
    let text = "track: ../tracks/oval.yaml\nduration_s: 1.0\nobjective: { target_speed_mps: 5.0 }\nestimation: { mode: particle_filter, perception: { mode: onnx, onnx: { model: ../models/none.onnx } } }\n";
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test.yaml");
    let e = rally::scenario::Scenario::from_yaml_str(text, &path)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("estimation.perception.onnx.model")
            && e.contains("none.onnx")
            && e.contains("does not exist"),
        "{e}"
    );
}

/// A short vision run on gtarf with a camera blackout from 1 to 2 s and `guard` under
/// `estimation.image_guard`.
fn blackout_run(guard: &str) -> (rally::scenario::Scenario, rally::runner::RunResult) {
    let s = common::scenario_on(
        "gtarf",
        2,
        &format!("duration_s: 3.0\nestimation: {{ mode: particle_filter, particle_filter: {{ particles: 1000 }}, perception: {{ mode: onnx, onnx: {{ model: ../models/ed-r-s.onnx }} }}, image_guard: {guard} }}\nfaults:\n  - {{ kind: camera_blackout, at: {{ time_s: 1.0 }}, duration_s: 1.0 }}\n"),
    );
    let r = common::run(&s);
    (s, r)
}

#[test]
fn the_image_guard_off_changes_nothing_and_on_keeps_black_frames_out() {
    let images_in = |r: &rally::runner::RunResult, from: f64, to: f64| -> u32 {
        r.trace
            .iter()
            .filter(|row| row.t > from && row.t < to)
            .map(|row| row.filter_image_updates)
            .sum()
    };
    // Off, with thresholds that would reject every frame: the paper's filter, bit for bit.
    let (s, default) = blackout_run("{}");
    let (_, off) = blackout_run("{ enabled: false, black_level: 1.0, max_best_difference: 0.001 }");
    assert!(
        common::deterministic_bytes(&s, &default) == common::deterministic_bytes(&s, &off),
        "the guard off changed the run"
    );
    assert!(
        images_in(&default, 1.1, 1.95) > 10,
        "without the guard the black frames' maps reach the filter"
    );
    // On: no image update from a black frame; updates before and after it.
    let (_, on) = blackout_run("{ enabled: true }");
    assert_eq!(images_in(&on, 1.1, 1.95), 0);
    assert!(images_in(&on, 0.1, 0.95) > 10 && images_in(&on, 2.2, 3.0) > 5);
}

/// The guard's scenario file passes its own assertions on seed 5. Seeds 1 to 4 of the same file
/// are in the CI suite (scenarios/ci/gtarf-blackout-vision-guard.yaml), which the check runs
/// after the tests: together, seeds 1 to 5.
#[test]
fn with_the_guard_a_blackout_on_the_vision_stack_is_survived_on_seed_5() {
    let s = common::extending(
        "scenarios/faults/vision/camera-blackout-straight-guard.yaml",
        "seed: 5\n",
    );
    let runs = rally::suite::run_seeds(
        &s,
        &std::env::temp_dir(),
        rally::runner::run_threads(),
        &|| {},
    )
    .unwrap();
    assert_eq!(runs.len(), 1);
    for r in &runs {
        // The file's own assertions: a lap, no crash, never lost, back within 1 m at once.
        assert!(
            r.summary.passed,
            "seed {}: {:?}",
            r.scenario.file.seed,
            r.summary
                .assertions
                .iter()
                .filter(|a| !a.passed)
                .map(|a| a.describe())
                .collect::<Vec<_>>()
        );
    }
}

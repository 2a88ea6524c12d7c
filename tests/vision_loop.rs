//! The vision stack in the loop: camera frames through the shipped ED-R-S network into the
//! particle filter, MPPI driving on the estimate, on gtarf.
use rally::runner::ClosedLoop;

mod common;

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
    let mut json = serde_json::to_value(rally::report::Summary::new(&s, &r)).unwrap();
    json.as_object_mut().unwrap().remove("compute");
    let mut w = csv::Writer::from_writer(Vec::new());
    for row in &r.trace {
        w.serialize(row).unwrap();
    }
    (json.to_string(), w.into_inner().unwrap())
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

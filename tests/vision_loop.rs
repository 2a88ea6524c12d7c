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

//! Helpers shared by the integration tests.
use rally::scenario::Scenario;
use std::path::Path;

/// A scenario on `track` (a file stem under tracks/) at a 5 m/s target with `seed`, no pictures,
/// plus the YAML lines in `extra`; it resolves paths as a file in scenarios/ would.
pub fn scenario_on(track: &str, seed: u64, extra: &str) -> Scenario {
    let text = format!(
        "track: ../tracks/{track}.yaml\nseed: {seed}\nobjective: {{ target_speed_mps: 5.0 }}\noutput: {{ plot: false }}\n{extra}"
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test.yaml");
    Scenario::from_yaml_str(&text, &path).unwrap()
}

/// The shipped scenario file `file` (a path from the package root) with the YAML lines in
/// `extra` laid over it, and no trace or pictures; paths resolve as in that file's folder.
pub fn extending(file: &str, extra: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let text = format!(
        "extends: {}\noutput: {{ trace: false, plot: false }}\n{extra}",
        path.display()
    );
    Scenario::from_yaml_str(&text, &path.with_file_name("test.yaml")).unwrap()
}

/// Runs `s` to its end, without progress reports.
pub fn run(s: &Scenario) -> rally::runner::RunResult {
    rally::runner::ClosedLoop::new(s)
        .unwrap()
        .run(|_, _| {})
        .unwrap()
}

/// Runs `s` to its end with its parallel work on `threads` threads.
pub fn run_with_threads(s: &Scenario, threads: usize) -> rally::runner::RunResult {
    rally::runner::ClosedLoop::new(s)
        .unwrap()
        .with_threads(threads)
        .run(|_, _| {})
        .unwrap()
}

/// Runs `s` and asserts that it completed, naming the crashes when it did not.
pub fn run_completed(s: &Scenario) -> rally::runner::RunResult {
    let r = run(s);
    assert_eq!(
        r.outcome,
        rally::runner::Outcome::Completed,
        "crashes: {:?}",
        r.scores.crashes
    );
    r
}

/// The largest distance from the centreline a run's trace reached, m.
pub fn widest_lateral(r: &rally::runner::RunResult) -> f64 {
    r.trace
        .iter()
        .map(|row| row.lateral.abs())
        .fold(0.0, f64::max)
}

/// Everything of a run that must not depend on the machine or on how the loop ran: the summary
/// without `compute`, and the trace as CSV.
pub fn deterministic_bytes(s: &Scenario, r: &rally::runner::RunResult) -> (String, Vec<u8>) {
    let mut json = serde_json::to_value(rally::report::Summary::new(s, r)).unwrap();
    json.as_object_mut().unwrap().remove("compute");
    let mut w = csv::Writer::from_writer(Vec::new());
    for row in &r.trace {
        w.serialize(row).unwrap();
    }
    (json.to_string(), w.into_inner().unwrap())
}

//! Bad scenario files through the `rally` binary: each is a clear error naming the file, the
//! field, the line and the column, with exit code 2.
use std::path::PathBuf;
use std::process::Command;

fn scenario_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// Writes `text` as a scenario beside the shipped ones (so `../tracks` resolves), runs it and
/// returns (exit code, stderr).
fn run_text(name: &str, text: &str) -> (i32, String) {
    let path = scenario_dir().join(format!("test-{name}-{}.yaml", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rally"))
        .args(["run", "--quiet", "--out"])
        .arg(std::env::temp_dir().join("rally-cli-errors"))
        .arg(&path)
        .output()
        .unwrap();
    let _ = std::fs::remove_file(&path);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const BASE: &str =
    "track: ../tracks/oval.yaml\nduration_s: 1.0\nobjective: { target_speed_mps: 5.0 }\n";

#[test]
fn unknown_field() {
    let (code, err) = run_text(
        "unknown",
        &format!("{BASE}estimation:\n  particle_fliter: {{}}\n"),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("unknown field `particle_fliter`") && err.contains(":5:"),
        "{err}"
    );
}

#[test]
fn wrong_type() {
    let (code, err) = run_text("type", &format!("{BASE}seeds: many\n"));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("seeds") && err.contains(":4:"), "{err}");
}

#[test]
fn missing_files() {
    let (code, err) = run_text(
        "notrack",
        "track: ../tracks/nowhere.yaml\nduration_s: 1.0\nobjective: { target_speed_mps: 5.0 }\n",
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("nowhere.yaml") && err.contains("does not exist") && err.contains(":1:"),
        "{err}"
    );
    let out = Command::new(env!("CARGO_BIN_EXE_rally"))
        .args(["run", "no/such/scenario.yaml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/scenario.yaml"));
    let (code, err) = run_text("nobase", "extends: missing-base.yaml\nlaps: 1\n");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("missing-base.yaml") && err.contains("extends"),
        "{err}"
    );
}

#[test]
fn a_fault_that_names_a_missing_stage() {
    let (code, err) = run_text(
        "stage",
        &format!("{BASE}faults:\n  - kind: latency\n    stage: planner\n    latency_ms: 10\n"),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("unknown variant `planner`") && err.contains(":6:"),
        "{err}"
    );
    // Perception latency in a run without perception.
    let (code, err) = run_text(
        "noperception",
        &format!("{BASE}faults:\n  - kind: latency\n    stage: perception\n    latency_ms: 10\n"),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("faults[0].stage")
            && err.contains("no perception stage")
            && err.contains(":6:"),
        "{err}"
    );
    // A fault without its parameter.
    let (code, err) = run_text("param", &format!("{BASE}faults:\n  - kind: wheel_scale\n"));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("missing field `scale`") && err.contains("faults[0]") && err.contains(":5:3"),
        "{err}"
    );
}

#[test]
fn an_extending_scenario_reports_errors_in_its_own_file() {
    let (code, err) = run_text(
        "extends",
        "extends: oval-6ms-truth.yaml\ncontroller:\n  mppi:\n    rolouts: 10\n",
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("unknown field `rolouts`") && err.contains("test-extends"),
        "{err}"
    );
}

#[test]
fn a_comparison_window_larger_than_the_local_map() {
    let (code, err) = run_text(
        "window",
        &format!(
            "{BASE}estimation:\n  mode: particle_filter\n  particle_filter:\n    window: {{ rows: 60, cols: 25 }}\n"
        ),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("estimation.particle_filter.window")
            && err.contains("rows must be in 1..=56")
            && err.contains(":7:"),
        "{err}"
    );
}

#[test]
fn a_negative_noise_correlation_time() {
    let (code, err) = run_text(
        "correlation",
        &format!("{BASE}controller:\n  mppi:\n    noise_correlation_s: -0.1\n"),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("controller.mppi.noise_correlation_s")
            && err.contains("must not be negative")
            && err.contains(":6:"),
        "{err}"
    );
}

//! Bad scenario files give clear errors that name the file, the field, the line and column.
use rally::scenario::Scenario;
use std::path::{Path, PathBuf};

fn path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/bad.yaml")
}

fn error(text: &str) -> String {
    Scenario::from_yaml_str(text, &path())
        .unwrap_err()
        .to_string()
}

const GOOD: &str = "track: ../tracks/oval.yaml\nlaps: 1\nobjective:\n  target_speed_mps: 6.0\n";

#[test]
fn the_good_base_loads() {
    let s = Scenario::from_yaml_str(GOOD, &path()).unwrap();
    assert_eq!(s.name, "bad");
    assert_eq!(s.duration_s, 60.0);
}

#[test]
fn an_unknown_field_names_its_line_and_column() {
    let e = error(&format!("{GOOD}controler:\n  rate_hz: 50\n"));
    assert!(e.contains("bad.yaml:5:1") && e.contains("controler"), "{e}");
}

#[test]
fn an_unknown_nested_field_names_its_line() {
    let e = error(&format!("{GOOD}controller:\n  mppi:\n    rolouts: 100\n"));
    assert!(e.contains("bad.yaml:7:") && e.contains("rolouts"), "{e}");
}

#[test]
fn a_wrong_type_names_its_line() {
    let e = error("track: ../tracks/oval.yaml\nlaps: three\nobjective:\n  target_speed_mps: 6.0\n");
    assert!(e.contains("bad.yaml:2:") && e.contains("laps"), "{e}");
}

#[test]
fn a_missing_track_file_is_named() {
    let e = error("track: ../tracks/nowhere.yaml\nlaps: 1\nobjective:\n  target_speed_mps: 6.0\n");
    assert!(
        e.contains("bad.yaml:1:1") && e.contains("nowhere.yaml") && e.contains("does not exist"),
        "{e}"
    );
}

#[test]
fn an_objective_needs_exactly_one_mode() {
    let e = error(
        "track: ../tracks/oval.yaml\nlaps: 1\nobjective:\n  target_speed_mps: 6.0\n  race: 25\n",
    );
    assert!(
        e.contains("bad.yaml:3:1") && e.contains("exactly one"),
        "{e}"
    );
}

#[test]
fn out_of_range_values_name_their_field() {
    let e = error(&format!("{GOOD}controller:\n  rate_hz: -5\n"));
    assert!(
        e.contains("bad.yaml:6:3") && e.contains("controller.rate_hz"),
        "{e}"
    );
    let e = error("track: ../tracks/oval.yaml\nlaps: 0\nobjective:\n  target_speed_mps: 6.0\n");
    assert!(e.contains("bad.yaml:2:1") && e.contains("laps"), "{e}");
}

#[test]
fn a_bad_controller_setting_names_its_field_and_line_at_load() {
    let e = error(&format!("{GOOD}controller:\n  mppi:\n    rollouts: 0\n"));
    assert!(
        e.contains("rollouts") && e.contains("controller.mppi.rollouts") && e.contains(":7:"),
        "{e}"
    );
}

#[test]
fn a_generated_track_loads_and_its_bad_settings_name_the_field() {
    let text = "track: { generate: { seed: 5 } }\nlaps: 1\nobjective:\n  target_speed_mps: 6.0\n";
    let s = Scenario::from_yaml_str(text, &path()).unwrap();
    assert_eq!(s.track.name(), "generated-5");
    let e =
        error("laps: 1\nobjective:\n  target_speed_mps: 6.0\ntrack: { generate: { sed: 5 } }\n");
    assert!(
        e.contains("bad.yaml:4:") && e.contains("sed") && e.contains("seed"),
        "{e}"
    );
    let e = error("laps: 1\nobjective:\n  target_speed_mps: 6.0\ntrack: { generate: { seed: 5, twist: 2.0 } }\n");
    assert!(e.contains("bad.yaml:4:") && e.contains("twist"), "{e}");
    let e = error("laps: 1\nobjective:\n  target_speed_mps: 6.0\ntrack: 5\n");
    assert!(e.contains("bad.yaml:4:") && e.contains("generate"), "{e}");
}

#[test]
fn bad_start_reverse_and_recovery_settings_name_their_field() {
    for (extra, field) in [
        (
            "start:\n  lateral_fraction: 1.2\n",
            "start.lateral_fraction",
        ),
        (
            "start:\n  lateral_m: 0.5\n  lateral_fraction: 0.5\n",
            "start.lateral_fraction",
        ),
        ("start:\n  lateral_m: 9.0\n", "start.lateral_m"),
        (
            "vehicle:\n  motor:\n    reverse_below_speed: .nan\n",
            "vehicle.motor.reverse_below_speed",
        ),
        (
            "vehicle:\n  motor:\n    reverse_torque_share: 1.5\n",
            "vehicle.motor.reverse_torque_share",
        ),
        (
            "controller:\n  recovery:\n    exit_heading_deg: 45\n",
            "controller.recovery.exit_heading_deg",
        ),
    ] {
        let e = error(&format!("{GOOD}{extra}"));
        assert!(e.contains("bad.yaml:") && e.contains(field), "{field}: {e}");
    }
}

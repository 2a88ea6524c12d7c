//! Suites, baselines and the regression check, through the `rally` binary: a suite passes on its
//! own baseline, a planted regression (a deliberately slowed controller) is caught and named,
//! and a failed assertion fails the suite with a JUnit failure.
use std::path::{Path, PathBuf};
use std::process::Command;

fn rally(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rally"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

/// One lap of the oval on the true state, on `seeds` seeds, with `extra` lines.
fn write_scenario_seeds(dir: &Path, name: &str, seeds: u32, extra: &str) {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/oval-6ms-truth.yaml");
    std::fs::write(
        dir.join(format!("{name}.yaml")),
        format!(
            "extends: {}\nlaps: 1\nseeds: {seeds}\n{extra}",
            base.display()
        ),
    )
    .unwrap();
}

/// The check's suite: one seed a scenario, as the check test runs the suite five times and a
/// truth-state run is the same bytes every time (the planted regression moves the lap time by
/// a fifth, far beyond any tolerance).
fn write_scenario(dir: &Path, name: &str, extra: &str) {
    write_scenario_seeds(dir, name, 1, extra);
}

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rally-suite-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("suite")).unwrap();
    d
}

#[test]
fn check_passes_on_its_baseline_and_catches_a_slowed_controller() {
    let d = fresh("check");
    let suite = d.join("suite");
    write_scenario(&suite, "cw", "direction: clockwise\n");
    write_scenario(&suite, "ccw", "direction: counter_clockwise\n");
    let (s, out) = (suite.to_str().unwrap(), d.join("out"));
    let baseline = d.join("baseline.yaml");
    let (code, text) = rally(&[
        "baseline",
        s,
        "--out",
        baseline.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{text}");
    let check = |extra: &[&str]| {
        let mut args = vec![
            "check",
            s,
            "--baseline",
            baseline.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ];
        args.extend_from_slice(extra);
        rally(&args)
    };
    let (code, text) = check(&[]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("check passed"), "{text}");
    let junit = std::fs::read_to_string(out.join("junit.xml")).unwrap();
    assert!(
        junit.contains("name=\"cw\"")
            && junit.contains("name=\"ccw\"")
            && junit.contains("failures=\"0\""),
        "{junit}"
    );
    assert!(out.join("report.md").exists());

    // Plant a regression: the controller of one scenario slowed to a 5 m/s target.
    write_scenario(
        &suite,
        "ccw",
        "direction: counter_clockwise\nobjective: { target_speed_mps: 5.0 }\n",
    );
    let (code, text) = check(&[]);
    assert_eq!(code, 1, "{text}");
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("ccw"))
        .unwrap_or_default();
    assert!(
        line.contains("Regressed") && line.contains("lap time"),
        "{text}"
    );
    let cw = text
        .lines()
        .find(|l| l.trim_start().starts_with("cw "))
        .unwrap_or_default();
    assert!(
        cw.contains("Ok"),
        "the untouched scenario must pass: {text}"
    );

    // A renamed scenario: the old name is missing from the suite, the new one from the baseline.
    write_scenario(&suite, "ccw", "direction: counter_clockwise\n");
    std::fs::rename(suite.join("cw.yaml"), suite.join("cw-renamed.yaml")).unwrap();
    let (code, text) = check(&[]);
    assert_eq!(code, 1, "{text}");
    let row = |name: &str| {
        text.lines()
            .find(|l| l.trim_start().starts_with(&format!("{name} ")))
            .unwrap_or_default()
            .to_owned()
    };
    assert!(row("cw").contains("Missing"), "{text}");
    assert!(row("cw-renamed").contains("New"), "{text}");
    assert!(row("ccw").contains("Ok"), "{text}");
    assert!(
        text.contains("check FAILED") && text.contains("cw (Missing)"),
        "{text}"
    );
    // New scenarios may be allowed; a missing one still fails.
    let (code, text) = check(&["--allow-new"]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("cw (Missing)") && !text.contains("cw-renamed (New)"),
        "{text}"
    );
}

#[test]
fn a_failed_assertion_fails_the_suite_with_a_junit_failure() {
    let d = fresh("assert");
    let suite = d.join("suite");
    write_scenario_seeds(
        &suite,
        "too-slow",
        2,
        "assert: { max_lap_time_s: 5.0, max_crash_rate: 0.0 }\n",
    );
    let out = d.join("out");
    let (code, text) = rally(&[
        "suite",
        suite.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 1, "{text}");
    let junit = std::fs::read_to_string(out.join("junit.xml")).unwrap();
    assert!(
        junit.contains("<failure") && junit.contains("max_lap_time_s"),
        "{junit}"
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("suite.json")).unwrap()).unwrap();
    let sc = &report["scenarios"][0];
    assert_eq!(sc["stats"]["runs"], 2);
    assert_eq!(sc["stats"]["crash_rate"], 0.0);
    // The over-seeds assertion is reported with its measured value and verdict.
    let a = &sc["assertions"][0];
    assert_eq!(a["name"], "max_crash_rate");
    assert_eq!(a["passed"], true);
}

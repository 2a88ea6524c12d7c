//! Bad input a new user can write: every case is a clear error naming the file, the field and,
//! for YAML, the line and column, with exit code 2; never an aborted process. Sizes the input
//! decides are refused against documented limits before anything is allocated.
use rally::scenario::Scenario;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh directory for one test's files.
fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rally-bad-input-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A base scenario on the oval, with an absolute track path so that it can live anywhere.
fn base_text() -> String {
    format!(
        "track: {}\nduration_s: 1.0\nobjective:\n  target_speed_mps: 5.0\n",
        root().join("tracks/oval.yaml").display()
    )
}

/// Writes `files` (name, text) into a fresh directory and loads the first one.
fn load(name: &str, files: &[(&str, &str)]) -> String {
    let dir = fresh_dir(name);
    for (f, text) in files {
        std::fs::write(dir.join(f), text).unwrap();
    }
    Scenario::load(dir.join(files[0].0))
        .unwrap_err()
        .to_string()
}

/// Runs the binary with `args` in `dir`; returns (exit code, stderr).
fn rally(dir: &Path, args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rally"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn an_unknown_field_in_an_extending_file_keeps_its_place() {
    let base = base_text();
    let e = load(
        "extends-unknown",
        &[
            (
                "top.yaml",
                "extends: base.yaml\nlaps: 1\nobjective:\n  bogus: 3\n",
            ),
            ("base.yaml", &base),
        ],
    );
    assert!(
        e.contains("top.yaml:4:3")
            && e.contains("objective.bogus")
            && e.contains("unknown field `bogus`"),
        "{e}"
    );
}

#[test]
fn an_error_in_the_base_names_the_base() {
    let base = format!(
        "{}vehicle:\n  chassis: {{}}\n  bogus_field: 1\n",
        base_text()
    );
    let e = load(
        "extends-base",
        &[
            ("top.yaml", "extends: base.yaml\nlaps: 1\n"),
            ("base.yaml", &base),
        ],
    );
    assert!(
        e.contains("base.yaml:7:3") && e.contains("vehicle.bogus_field"),
        "{e}"
    );
}

#[test]
fn a_type_error_in_an_extending_file_names_its_field_and_line() {
    let base = base_text();
    let e = load(
        "extends-type",
        &[
            (
                "top.yaml",
                "extends: base.yaml\nestimation:\n  rate_hz: fast\n",
            ),
            ("base.yaml", &base),
        ],
    );
    assert!(
        e.contains("top.yaml:3:3")
            && e.contains("estimation.rate_hz")
            && e.contains("invalid type"),
        "{e}"
    );
}

#[test]
fn an_unknown_field_in_a_vehicle_section_keeps_its_place() {
    let base = base_text();
    let e = load(
        "extends-vehicle",
        &[
            ("top.yaml", "extends: base.yaml\nvehicle:\n  mass: 21\n"),
            ("base.yaml", &base),
        ],
    );
    assert!(
        e.contains("top.yaml:3:3") && e.contains("vehicle.mass"),
        "{e}"
    );
}

#[test]
fn a_field_of_another_fault_kind_is_refused_where_it_is_written() {
    let base = base_text();
    let top = "extends: base.yaml\nfaults:\n  - kind: camera_blackout\n    at: { time_s: 1.0 }\n    latency_ms: 20\n";
    let e = load("fault-foreign", &[("top.yaml", top), ("base.yaml", &base)]);
    assert!(
        e.contains("top.yaml:5:5")
            && e.contains("faults[0].latency_ms")
            && e.contains("camera_blackout")
            && e.contains("unknown field `latency_ms`"),
        "{e}"
    );
    // The same in a file of its own.
    let text = format!("{base}faults:\n  - kind: mud\n    friction: 0.5\n    from_m: 1\n    to_m: 5\n    gain: 2\n");
    let e = load("fault-foreign-single", &[("one.yaml", &text)]);
    assert!(
        e.contains("one.yaml:10:5") && e.contains("faults[0].gain") && e.contains("`mud`"),
        "{e}"
    );
}

#[test]
fn a_fault_without_a_required_field_names_the_field() {
    let text = format!(
        "{}faults:\n  - kind: latency\n    stage: controller\n",
        base_text()
    );
    let e = load("fault-missing", &[("one.yaml", &text)]);
    assert!(
        e.contains("faults[0]")
            && e.contains("missing field `latency_ms`")
            && e.contains("one.yaml:6:"),
        "{e}"
    );
    let text = format!("{}faults:\n  - at: {{ time_s: 1.0 }}\n", base_text());
    let e = load("fault-nokind", &[("one.yaml", &text)]);
    assert!(
        e.contains("field `faults[0]`") && e.contains("missing field `kind`"),
        "{e}"
    );
    let text = format!("{}faults:\n  - kind: meteor\n", base_text());
    let e = load("fault-badkind", &[("one.yaml", &text)]);
    assert!(
        e.contains("field `faults[0].kind`")
            && e.contains("unknown variant `meteor`")
            && e.contains("one.yaml:6:"),
        "{e}"
    );
}

#[test]
fn a_kidnap_takes_no_duration_and_corrupt_map_modes_check_their_amount() {
    let text = format!(
        "{}estimation: {{ mode: particle_filter }}\nfaults:\n  - kind: kidnap\n    target: vehicle\n    offset: [1, 0, 0]\n    duration_s: 2\n",
        base_text()
    );
    let e = load("kidnap-duration", &[("one.yaml", &text)]);
    assert!(
        e.contains("faults[0].duration_s") && e.contains("instantaneous"),
        "{e}"
    );
    let text = format!(
        "{}estimation: {{ mode: particle_filter }}\nfaults:\n  - kind: corrupt_map\n    mode: invert\n    amount: 3\n",
        base_text()
    );
    let e = load("corrupt-amount", &[("one.yaml", &text)]);
    assert!(e.contains("faults[0].amount"), "{e}");
}

#[test]
fn sizes_beyond_the_limits_are_refused_by_name() {
    let cases = [
        ("duration_s: 1.0\nseeds: 4000000000\n", "seeds", "limit"),
        ("duration_s: 1.0\nseeds: 20000\n", "seeds", "limit of 10000"),
        ("laps: 100000\n", "laps", "limit of 1000"),
        ("laps: 100\n", "laps", "give `duration_s`"),
        ("duration_s: 1.0e9\n", "duration_s", "limit of 3600"),
        (
            "duration_s: 3600\nsim: { physics_hz: 2000 }\noutput: { trace_hz: 2000 }\n",
            "output.trace_hz",
            "trace rows",
        ),
        (
            "duration_s: 1.0\nseed: 18446744073709551615\nseeds: 2\n",
            "seed",
            "overflows",
        ),
        (
            "duration_s: 3600\ncamera: { rate_hz: 40 }\noutput: { save_frames: true }\n",
            "output.frames_every",
            "saved frames",
        ),
    ];
    let track = root().join("tracks/oval.yaml");
    for (extra, field, words) in cases {
        let text = format!(
            "track: {}\nobjective: {{ target_speed_mps: 5.0 }}\n{extra}",
            track.display()
        );
        let e = load("limits", &[("one.yaml", &text)]);
        assert!(
            e.contains(&format!("field `{field}`")) && e.contains(words),
            "{extra}: {e}"
        );
    }
}

#[test]
fn the_largest_seed_is_a_seed() {
    // One run on seed 2^64 - 1 overflows nothing: only `seeds` beyond it would.
    let text = format!("{}seed: 18446744073709551615\n", base_text());
    let dir = fresh_dir("largest-seed");
    std::fs::write(dir.join("one.yaml"), text).unwrap();
    let s = Scenario::load(dir.join("one.yaml")).unwrap();
    assert_eq!(s.file.seed, u64::MAX);
}

#[test]
fn the_controller_rate_must_match_the_plan_step() {
    let text = format!("{}controller:\n  rate_hz: 25\n", base_text());
    let e = load("rate", &[("one.yaml", &text)]);
    assert!(
        e.contains("controller.rate_hz") && e.contains("one.yaml:6:3") && e.contains("1 / dt"),
        "{e}"
    );
}

#[test]
fn the_binary_never_aborts_on_huge_sizes() {
    let dir = fresh_dir("binary");
    let track = root().join("tracks/oval.yaml");
    let huge_seeds = format!(
        "track: {}\nduration_s: 1.0\nseeds: 4000000000\nobjective: {{ target_speed_mps: 5.0 }}\n",
        track.display()
    );
    std::fs::write(dir.join("seeds.yaml"), huge_seeds).unwrap();
    let (code, err) = rally(&dir, &["suite", "--quiet", "."]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("seeds.yaml") && err.contains("seeds") && err.contains("limit"),
        "{err}"
    );
    // A track whose control points span 1e9 m.
    let oval = std::fs::read_to_string(&track).unwrap();
    let mut lines: Vec<String> = Vec::new();
    let mut skipping = false;
    for l in oval.lines() {
        if l.starts_with("centreline:") {
            lines.push(
                "centreline: [[0, 0, 4], [1.0e9, 0, 4], [1.0e9, 1.0e9, 4], [0, 1.0e9, 4]]".into(),
            );
            skipping = true;
            continue;
        }
        if skipping && (l.starts_with(' ') || l.starts_with('-')) {
            continue;
        }
        skipping = false;
        lines.push(l.to_owned());
    }
    std::fs::write(dir.join("huge-track.yaml"), lines.join("\n") + "\n").unwrap();
    let (code, err) = rally(
        &dir,
        &["track", "show", "huge-track.yaml", "--png", "huge.png"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("huge-track.yaml") && err.contains("centreline"),
        "{err}"
    );
    // Dataset sizes on the command line.
    let (code, err) = rally(&dir, &["dataset", "--runs", "4000000000", "--out", "d"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--runs"), "{err}");
    let (code, err) = rally(&dir, &["dataset", "--seconds", "1e12", "--out", "d"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--seconds") && err.contains("3600"), "{err}");
}

#[test]
fn a_sweep_grid_beyond_the_limit_is_refused() {
    let dir = fresh_dir("sweep-limit");
    std::fs::write(dir.join("base.yaml"), base_text()).unwrap();
    let values: Vec<String> = (0..400).map(|k| (100 + k).to_string()).collect();
    let sweep = format!(
        "base: base.yaml\ngrid:\n  estimation.particle_filter.particles: [{}]\n  controller.mppi.rollouts: [{}]\nseeds: 1000\n",
        values.join(", "),
        values.join(", ")
    );
    std::fs::write(dir.join("big.yaml"), sweep).unwrap();
    let (code, err) = rally(&dir, &["sweep", "--quiet", "big.yaml"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("big.yaml") && err.contains("grid") && err.contains("limit of 100000"),
        "{err}"
    );
    std::fs::write(
        dir.join("seeds.yaml"),
        "base: base.yaml\ngrid:\n  laps: [1]\nseeds: 4000000000\n",
    )
    .unwrap();
    let (code, err) = rally(&dir, &["sweep", "--quiet", "seeds.yaml"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("seeds.yaml") && err.contains("seeds") && err.contains("limit"),
        "{err}"
    );
}

//! Planning models and MPPI's AutoRally options: identification driving, the learned network's
//! load errors, MPPI planning with the network in the closed loop, state feedback along the plan
//! and the control-cost term.
use crate::common;

use rally::planning_model::load_network;
use std::path::{Path, PathBuf};
use std::process::Command;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rally-dyn-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn shipped_network() -> serde_json::Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/autorally-network.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Writes `value` as a network file and loads it; the error as text.
fn load_error(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let e = load_network(&path).expect_err("a bad file must be refused");
    let e = e.to_string();
    assert!(
        e.contains(&path.display().to_string()),
        "names the file: {e}"
    );
    e
}

#[test]
fn identification_driving_covers_every_manoeuvre_in_every_split_and_repeats_exactly() {
    let dir = temp_dir("collect");
    let collect = |out: &Path, jobs: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_rally"))
            .args(["sysid", "collect", "--quiet", "--jobs", jobs, "--out"])
            .arg(out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let (a, b) = (dir.join("a"), dir.join("b"));
    collect(&a, "2");
    collect(&b, "1");
    let data = rally::sysid::SysidData::load(&a).unwrap();
    use rally::sysid::{ManoeuvreKind::*, Split};
    for kind in [
        Circle,
        StepSteer,
        PowerSlide,
        BrakeInTurn,
        FigureEight,
        RandomDrive,
    ] {
        for split in [Split::Train, Split::Validation, Split::Test] {
            for direction in [1, -1] {
                assert!(
                    data.index.runs.iter().any(|r| r.manoeuvre == kind
                        && r.split == split
                        && r.direction == direction),
                    "{kind:?} {split:?} {direction}"
                );
            }
        }
    }
    // Past the limit: the power slides spin the car, and the circles end when the car can no
    // longer hold them, not at their time limit.
    let slides = data.index.runs.iter().filter(|r| r.manoeuvre == PowerSlide);
    assert!(slides.clone().all(|r| r.max_body_slip_deg > 30.0));
    let circles = data.index.runs.iter().filter(|r| r.manoeuvre == Circle);
    assert!(circles.clone().all(|r| r.ended == "manoeuvre complete"));
    // Held-out runs are whole settings: a run's mirror twin is in the same split.
    for r in &data.index.runs {
        let twin = r.name.replace("-left-", "-right-");
        let t = data.index.runs.iter().find(|o| o.name == twin).unwrap();
        assert_eq!(t.split, r.split, "{}", r.name);
    }
    // The same data for one and two runs at a time.
    for r in &data.index.runs {
        let file = format!("runs/{}.csv", r.name);
        assert_eq!(
            std::fs::read(a.join(&file)).unwrap(),
            std::fs::read(b.join(&file)).unwrap(),
            "{file}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn network_files_of_the_wrong_shape_names_or_values_are_refused_naming_file_and_field() {
    let dir = temp_dir("bad");
    let net = shipped_network();
    let mut short = net.clone();
    short["layers"][1]["weights"][4]
        .as_array_mut()
        .unwrap()
        .pop();
    let e = load_error(&dir, "short.json", &short.to_string());
    assert!(
        e.contains("layers[1].weights[4]") && e.contains("needs 32 values"),
        "{e}"
    );
    let mut deep = net.clone();
    deep["layers"]
        .as_array_mut()
        .unwrap()
        .push(net["layers"][1].clone());
    let e = load_error(&dir, "deep.json", &deep.to_string());
    assert!(
        e.contains("`layers`") && e.contains("needs 3 layers"),
        "{e}"
    );
    let mut names = net.clone();
    names["inputs"][4] = "steering_cmd".into();
    let e = load_error(&dir, "names.json", &names.to_string());
    assert!(e.contains("`inputs`"), "{e}");
    let mut outputs = net.clone();
    outputs["outputs"] = serde_json::json!(["vx_dot", "vy_dot", "yaw_acc"]);
    let e = load_error(&dir, "outputs.json", &outputs.to_string());
    assert!(e.contains("`outputs`"), "{e}");
    // A NaN as Python's json module writes it is not JSON: refused with its line and column.
    let pretty = serde_json::to_string_pretty(&net).unwrap();
    let first = net["layers"][0]["bias"][0].to_string();
    let nan = pretty.replacen(
        &format!("\"bias\": [\n        {first}"),
        "\"bias\": [\n        NaN",
        1,
    );
    assert_ne!(nan, pretty, "the bias is where the test expects it");
    let e = load_error(&dir, "nan.json", &nan);
    assert!(e.contains("nan.json:"), "line and column: {e}");
    // A value beyond f32: refused with its field, line and column.
    let mut huge = net.clone();
    huge["layers"][2]["bias"][1] = serde_json::json!(1e39);
    let e = load_error(&dir, "huge.json", &huge.to_string());
    assert!(
        e.contains("layers[2].bias[1]") && e.contains("out of range"),
        "{e}"
    );
    let mut unknown = net.clone();
    unknown["activation"] = "relu".into();
    let e = load_error(&dir, "unknown.json", &unknown.to_string());
    assert!(e.contains("activation"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scenario_refuses_a_network_trained_for_another_step_or_an_unknown_model_kind() {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test.yaml");
    let text = "track: ../tracks/gtarf.yaml\nlaps: 1\nobjective: { target_speed_mps: 5.0 }\ncontroller: { model: ../vehicles/autorally-network.json, mppi: { dt: 0.025 }, rate_hz: 40 }\n";
    let e = rally::scenario::Scenario::from_yaml_str(text, &base)
        .unwrap_err()
        .to_string();
    assert!(e.contains("controller.model") && e.contains("0.025"), "{e}");
    let text = "track: ../tracks/gtarf.yaml\nlaps: 1\nobjective: { target_speed_mps: 5.0 }\ncontroller: { model: ../README.md }\n";
    let e = rally::scenario::Scenario::from_yaml_str(text, &base)
        .unwrap_err()
        .to_string();
    assert!(e.contains("README.md") && e.contains(".json"), "{e}");
}

#[test]
fn mppi_with_the_learned_network_drives_a_lap_without_a_crash() {
    // On the oval: the network's rollouts cost several times the single-track model's, and a
    // lap there takes a third of gtarf's.
    let s = common::scenario_on(
        "oval",
        1,
        "laps: 1\nduration_s: 30\ncontroller: { model: ../vehicles/autorally-network.json }\n",
    );
    let r = common::run_completed(&s);
    assert_eq!(r.scores.laps_completed, 1);
    // The same scenario on the single-track model plans otherwise: the network is in use.
    let st = common::scenario_on("oval", 1, "laps: 1\nduration_s: 30\n");
    let r_st = common::run_completed(&st);
    assert_ne!(r.scores.lap_times_s, r_st.scores.lap_times_s);
}

#[test]
fn feedback_along_the_plan_drives_a_lagging_car_faster_than_the_held_plan() {
    // 80 ms between the state MPPI plans from and its command taking effect: the held plan
    // slides wider in gtarf's bends and loses speed there; the tracked plan corrects between
    // optimisations. Three seeds, because how much the lag costs depends on where the held
    // plan slides: with the planning model stepping once at speed, seed 1 gained 0.1 s, seed 2
    // 1.5 s and seed 3 0.8 s (with the model substepped everywhere, seed 1 alone gained 1.3 s).
    // (Before the planning model's low-speed fix the held plan's slide ended in a standstill it
    // never left.)
    let run = |seed: u64, feedback: bool| {
        let text = format!(
            "track: ../tracks/gtarf.yaml\nseed: {seed}\nobjective: {{ race: 25.0 }}\noutput: {{ plot: false, trace: false }}\nlaps: 1\nduration_s: 60\nlatency: {{ controller_ms: 80 }}\ncontroller: {{ mppi: {{ noise_correlation_s: 0.1 }}, feedback: {{ enabled: {feedback} }} }}\nestimation: {{ mode: ground_truth }}\n"
        );
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test.yaml");
        let r = common::run(&rally::scenario::Scenario::from_yaml_str(&text, &path).unwrap());
        assert_eq!(
            r.outcome,
            rally::runner::Outcome::Completed,
            "seed {seed}, feedback {feedback}: {:?} {:?}",
            r.scores.crashes,
            r.stalls
        );
        r.scores.lap_times_s[0]
    };
    let mut gains = Vec::new();
    for seed in 1..=3 {
        let (held, tracked) = (run(seed, false), run(seed, true));
        gains.push(held - tracked);
    }
    // Faster on every seed, and by more than half a second a lap on average.
    assert!(
        gains.iter().all(|g| *g > 0.0) && gains.iter().sum::<f64>() / 3.0 > 0.5,
        "lap time saved by the feedback, seeds 1 to 3: {gains:?} s"
    );
}

#[test]
fn the_control_cost_term_changes_the_plan_and_feedback_settings_are_checked() {
    let on = common::scenario_on(
        "gtarf",
        1,
        "duration_s: 4\ncontroller: { mppi: { control_cost: true } }\n",
    );
    let off = common::scenario_on("gtarf", 1, "duration_s: 4\n");
    let (a, b) = (common::run(&on), common::run(&off));
    let steer =
        |r: &rally::runner::RunResult| r.trace.iter().map(|t| t.steering).collect::<Vec<_>>();
    assert_ne!(steer(&a), steer(&b));
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test.yaml");
    let text = "track: ../tracks/gtarf.yaml\nlaps: 1\nobjective: { target_speed_mps: 5.0 }\ncontroller:\n  feedback:\n    enabled: true\n    heading_rad: 0\n";
    let e = rally::scenario::Scenario::from_yaml_str(text, &base)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("controller.feedback.heading_rad") && e.contains(":7:"),
        "{e}"
    );
}

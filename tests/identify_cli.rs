//! `rally identify` through the binary: a car of the user's own is identified from its file, and
//! a bad vehicle file is a located error.
use std::process::Command;

fn identify(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rally"))
        .arg("identify")
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_vehicle_file_changes_the_identified_model() {
    let dir = std::env::temp_dir().join(format!("rally-identify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let heavy = dir.join("heavy.yaml");
    std::fs::write(&heavy, "chassis: { mass: 30.0 }\n").unwrap();
    let (out_default, out_heavy) = (dir.join("default.yaml"), dir.join("heavy-model.yaml"));
    let (code, out, err) = identify(&[
        "--seconds",
        "20",
        "--evals",
        "200",
        "--out",
        out_default.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    // The steady-state cornering test runs on the car and on the model, and is recorded.
    assert!(out.contains("steady-state cornering limit"), "{out}");
    let record: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(&out_default).unwrap()).unwrap();
    let limit = &record["identification"]["cornering_limit"];
    let car = limit["car_g"].as_f64().unwrap();
    let model = limit["model_g"].as_f64().unwrap();
    assert!((0.5..0.9).contains(&car), "car {car} g");
    assert!((0.3..1.0).contains(&model), "model {model} g");
    let (code, _, err) = identify(&[
        "--seconds",
        "20",
        "--evals",
        "200",
        "--vehicle",
        heavy.to_str().unwrap(),
        "--out",
        out_heavy.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let default = std::fs::read_to_string(&out_default).unwrap();
    let heavy_model = std::fs::read_to_string(&out_heavy).unwrap();
    // The mass is taken from the car, not fitted; the record names the vehicle file.
    assert!(default.contains("mass: 23.9"), "{default}");
    assert!(heavy_model.contains("mass: 30.0"), "{heavy_model}");
    assert!(heavy_model.contains("--vehicle"), "{heavy_model}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_vehicle_file_names_its_field_and_line() {
    let dir = std::env::temp_dir().join(format!("rally-identify-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, "chassis:\n  mass: 23.9\n  wheelbas: 0.6\n").unwrap();
    let (code, _, err) = identify(&["--seconds", "5", "--vehicle", bad.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("bad.yaml") && err.contains("unknown field `wheelbas`") && err.contains(":3:"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

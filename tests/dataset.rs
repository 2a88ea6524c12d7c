//! `rally dataset`: frames with their true local cost maps and poses, in the documented layout,
//! the maps matching the poses, runs split whole.
use rally::dataset::{collect, DatasetPlan};
use rally::scenario::{GenerateFile, TrackSource};
use std::path::Path;
use tracks::{GlobalCostMap, LocalMapSpec, Track};

/// How far, in map levels (0..255), the last frame's stored small map of run `dir` (`frames`
/// frames) is from `map`'s slice at the pose `poses.csv` records for it.
fn last_map_error(map: &GlobalCostMap, dir: &Path, frames: usize) -> f32 {
    let small = std::fs::read(dir.join("cost_small.u8")).unwrap();
    assert_eq!(small.len(), frames * 56 * 40);
    let poses = std::fs::read_to_string(dir.join("poses.csv")).unwrap();
    let last = poses.lines().nth(frames).unwrap();
    let f: Vec<f64> = last.split(',').map(|v| v.parse().unwrap()).collect();
    let expect = map.local_slice(&LocalMapSpec::SMALL, [f[2], f[3], f[4]]);
    let got = &small[(frames - 1) * 56 * 40..];
    expect
        .iter()
        .zip(got)
        .map(|(e, &g)| (e.clamp(0.0, 1.0) * 255.0 - g as f32).abs())
        .fold(0.0, f32::max)
}

#[test]
fn a_dataset_pairs_each_frame_with_the_true_map_of_its_pose() {
    let out = std::env::temp_dir().join(format!("rally-dataset-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let track_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/oval.yaml");
    let plan = DatasetPlan {
        tracks: vec![TrackSource::File(track_path.clone())],
        runs: 2,
        seconds: 2.0,
        seed: 5,
        frames_every: 2,
        race: false,
    };
    let index = collect(&plan, &out, &|_| {}).unwrap();
    assert_eq!(index.runs.len(), 2);
    assert_ne!(
        index.runs[0].direction, index.runs[1].direction,
        "runs alternate direction"
    );
    let track = Track::load(&track_path).unwrap();
    let map = GlobalCostMap::from_track(&track);
    for run in &index.runs {
        // 20 Hz camera, every second frame, over 2 s.
        assert!((20..=21).contains(&run.frames), "{} frames", run.frames);
        let d = out.join(&run.name);
        let n = run.frames;
        assert_eq!(
            std::fs::metadata(d.join("frames.u8")).unwrap().len() as usize,
            n * 128 * 160 * 3
        );
        assert_eq!(
            std::fs::metadata(d.join("cost_large.u8")).unwrap().len() as usize,
            n * 128 * 160
        );
        let worst = last_map_error(&map, &d, n);
        assert!(worst <= 0.51, "map and pose disagree by {worst} levels");
    }
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("index.json")).unwrap()).unwrap();
    assert_eq!(json["frame_shape"], serde_json::json!([128, 160, 3]));
    assert_eq!(json["cost_small_shape"], serde_json::json!([56, 40]));

    // The figure of `rally eval-perception`: an unknown run is an error that lists the runs, and
    // the recurrent model is found whichever order the models come in.
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let eval = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_rally"))
            .arg("eval-perception")
            .arg("--data")
            .arg(&out)
            .args(args)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let ed_s = models.join("ed-s.onnx");
    let ed_r_s = models.join("ed-r-s.onnx");
    let fig = out.join("fig.png");
    let (s1, s2, r, f) = (
        ed_s.to_str().unwrap(),
        ed_r_s.to_str().unwrap(),
        "--model",
        fig.to_str().unwrap(),
    );
    let (code, err) = eval(&[r, s1, r, s2, "--figure", f, "--figure-run", "no-such-run"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("no-such-run") && err.contains(&index.runs[0].name),
        "{err}"
    );
    let (code, err) = eval(&[r, s1, r, s1, "--figure", f]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("recurrent"), "{err}");
    let (code, err) = eval(&[
        r,
        s2,
        r,
        s1,
        "--figure",
        f,
        "--figure-run",
        &index.runs[1].name,
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert!(fig.exists());

    // The accuracy table: a row per split and one over every run, which pools the splits'
    // frames. Relabel the second run a validation run, so that "all" has two splits to pool.
    let index_path = out.join("index.json");
    let mut json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&index_path).unwrap()).unwrap();
    json["runs"][1]["split"] = "val".into();
    std::fs::write(&index_path, serde_json::to_vec(&json).unwrap()).unwrap();
    let table = out.join("table.md");
    let (code, err) = eval(&[r, s2, "--table", table.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let md = std::fs::read_to_string(&table).unwrap();
    let cell = |row: &str| {
        md.lines()
            .find(|l| l.starts_with(&format!("| {row} (")))
            .unwrap_or_else(|| panic!("no {row} row in\n{md}"))
            .split('|')
            .nth(2)
            .unwrap()
            .trim()
            .to_owned()
    };
    let value = |row: &str| cell(row).parse::<f64>().unwrap_or_else(|_| panic!("{md}"));
    assert_eq!(cell("test"), "-", "{md}");
    let (n0, n1) = (index.runs[0].frames as f64, index.runs[1].frames as f64);
    let pooled = (value("train") * n0 + value("val") * n1) / (n0 + n1);
    // Each cell is rounded to 0.01.
    assert!((value("all") - pooled).abs() <= 0.011, "{md}");
    assert_ne!(value("train"), value("val"), "two runs, two scores: {md}");
}

/// One run of `seconds` on the oval, seed 5, at the speed targets.
fn one_oval_run(seconds: f64) -> DatasetPlan {
    DatasetPlan {
        tracks: vec![TrackSource::File(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/oval.yaml"),
        )],
        runs: 1,
        seconds,
        seed: 5,
        frames_every: 2,
        race: false,
    }
}

#[test]
fn a_dataset_grows_by_its_run_count_and_redrives_changed_runs() {
    let out = std::env::temp_dir().join(format!("rally-dataset-grow-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut plan = one_oval_run(1.0);
    let stamp = |dir: &Path| {
        std::fs::metadata(dir.join("frames.u8"))
            .unwrap()
            .modified()
            .unwrap()
    };
    collect(&plan, &out, &|_| {}).unwrap();
    let first = stamp(&out.join("run000"));
    // Two runs: run000 is complete and unchanged, so only run001 is driven.
    plan.runs = 2;
    let index = collect(&plan, &out, &|_| {}).unwrap();
    assert_eq!(index.runs.len(), 2);
    assert_eq!(stamp(&out.join("run000")), first, "run000 was kept");
    assert!(out.join("run001/scenario.yaml").exists());
    // Longer runs: the kept runs no longer match their scenario and are driven again.
    plan.seconds = 1.5;
    let index = collect(&plan, &out, &|_| {}).unwrap();
    assert!(
        index.runs.iter().all(|r| r.frames >= 15),
        "{:?}",
        index.runs
    );
    assert_ne!(stamp(&out.join("run000")), first, "run000 was driven again");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_dataset_over_several_tracks_names_each_run_s_track_and_draws_its_map() {
    let out = std::env::temp_dir().join(format!("rally-dataset-tracks-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let generate = GenerateFile {
        seed: 5001,
        length_m: 110.0,
        width_m: [2.8, 4.6],
        twist: 0.4,
    };
    let plan = DatasetPlan {
        tracks: vec![
            TrackSource::File(Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/oval.yaml")),
            TrackSource::Generated {
                generate: generate.clone(),
            },
        ],
        runs: 1,
        seconds: 1.0,
        seed: 5,
        frames_every: 2,
        race: false,
    };
    let index = collect(&plan, &out, &|_| {}).unwrap();
    assert_eq!(index.tracks, ["oval", "generated-5001"]);
    let names: Vec<(&str, &str)> = index
        .runs
        .iter()
        .map(|r| (r.name.as_str(), r.track.as_str()))
        .collect();
    assert_eq!(
        names,
        [
            ("oval-run000", "oval"),
            ("generated-5001-run000", "generated-5001")
        ]
    );
    assert_ne!(
        index.runs[0].seed, index.runs[1].seed,
        "each run has its own seed"
    );
    // The generated run's maps are those of the generated track at the recorded poses.
    let run = &index.runs[1];
    let track = tracks::generate::generate(&generate.spec()).unwrap().track;
    let map = GlobalCostMap::from_track(&track);
    let worst = last_map_error(&map, &out.join(&run.name), run.frames);
    assert!(worst <= 0.51, "map and pose disagree by {worst} levels");
    let _ = std::fs::remove_dir_all(&out);
}

/// The fastest speed `poses.csv` of run `dir` records, m/s.
fn top_speed(dir: &Path) -> f64 {
    let poses = std::fs::read_to_string(dir.join("poses.csv")).unwrap();
    poses
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(5).unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max)
}

#[test]
fn a_race_dataset_drives_at_the_limit_where_the_same_run_keeps_its_target() {
    let root = std::env::temp_dir().join(format!("rally-dataset-race-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let mut plan = one_oval_run(4.0);
    let target = collect(&plan, &root.join("target"), &|_| {}).unwrap();
    plan.race = true;
    let race = collect(&plan, &root.join("race"), &|_| {}).unwrap();
    assert!(!target.runs[0].race && race.runs[0].race);
    let scenario = std::fs::read_to_string(root.join("race/run000/scenario.yaml")).unwrap();
    assert!(scenario.contains("race: 25"), "{scenario}");
    // Run 0 of a dataset has the 4 m/s target; in race mode the same run goes well past it.
    let (slow, fast) = (
        top_speed(&root.join("target/run000")),
        top_speed(&root.join("race/run000")),
    );
    assert!(slow < 4.6, "the target run reached {slow} m/s");
    assert!(fast > slow + 1.0, "race {fast} m/s, target {slow} m/s");
    let _ = std::fs::remove_dir_all(&root);
}

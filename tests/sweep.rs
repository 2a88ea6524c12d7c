//! Sweeps: the grid expands as written, shards partition it, merged shards equal the unsharded
//! sweep, a resumed sweep skips finished runs, and bad sweep files are clear errors.
use rally::sweep::{merge_records, run_sweep, RunRecord, Shard, Sweep};
use std::path::{Path, PathBuf};

/// A sweep file written into a fresh temporary directory, with the scenarios directory as base.
fn sweep_file(name: &str, body: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("rally-sweep-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/oval-6ms-pf-oracle.yaml");
    let text = format!("base: {}\n{body}", base.display());
    let path = dir.join(format!("{name}.yaml"));
    std::fs::write(&path, text).unwrap();
    (path, dir)
}

const SHORT: &str = "overrides:\n  laps: null\n  duration_s: 1.5\n";

#[test]
fn the_grid_is_the_product_of_the_values_in_file_order_times_seeds() {
    let (path, _) = sweep_file(
        "grid",
        &format!("grid:\n  estimation.particle_filter.particles: [100, 400, 1600]\n  objective.target_speed_mps: [4.0, 6.0]\nseeds: [7, 9]\n{SHORT}"),
    );
    let s = Sweep::load(&path).unwrap();
    assert_eq!(s.points.len(), 3 * 2 * 2);
    let mut expect = Vec::new();
    for p in [100u64, 400, 1600] {
        for v in [4.0, 6.0] {
            for seed in [7u64, 9] {
                expect.push((p, v, seed));
            }
        }
    }
    for (point, (p, v, seed)) in s.points.iter().zip(expect) {
        let sc = s.scenario(point).unwrap();
        assert_eq!(sc.file.estimation.particle_filter.particles as u64, p);
        assert_eq!(sc.file.objective.target_speed_mps, Some(v));
        assert_eq!(sc.file.seed, seed);
        assert_eq!(point.seed, seed);
        assert_eq!(
            sc.file.duration_s,
            Some(1.5),
            "overrides apply to every run"
        );
        assert!(!sc.file.output.trace, "sweep runs keep only their summary");
    }
}

#[test]
fn shards_partition_the_grid_exactly() {
    for count in 1..6 {
        let mut owners = vec![0; 37];
        for index in 0..count {
            let shard = Shard { index, count };
            for (i, o) in owners.iter_mut().enumerate() {
                if shard.contains(i) {
                    *o += 1;
                }
            }
        }
        assert!(owners.iter().all(|&o| o == 1), "{count} shards: {owners:?}");
    }
    assert!(Shard::parse("2/2").is_err());
    assert!(Shard::parse("0/0").is_err());
    assert_eq!(Shard::parse("1/3"), Ok(Shard { index: 1, count: 3 }));
}

/// A record without its wall-clock figures.
fn deterministic(r: &RunRecord) -> RunRecord {
    let mut r = r.clone();
    r.metrics.real_time_factor = 0.0;
    r.metrics.estimator_ms_per_update = 0.0;
    if let Some(o) = r.summary.as_object_mut() {
        o.remove("compute");
    }
    r
}

#[test]
fn merged_shards_equal_the_unsharded_sweep_and_resume_skips_finished_runs() {
    let (path, dir) = sweep_file(
        "merge",
        &format!("grid:\n  estimation.particle_filter.particles: [200, 800]\nseeds: 2\n{SHORT}"),
    );
    let sweep = Sweep::load(&path).unwrap();
    let whole = dir.join("whole");
    let p = run_sweep(&sweep, &whole, Shard::ALL, 2, &|_| {}).unwrap();
    assert_eq!((p.in_shard, p.skipped, p.ran), (4, 0, 4));
    let shards: Vec<PathBuf> = (0..2)
        .map(|i| {
            let d = dir.join(format!("shard{i}"));
            let p = run_sweep(&sweep, &d, Shard { index: i, count: 2 }, 1, &|_| {}).unwrap();
            assert_eq!(p.ran, 2);
            d
        })
        .collect();
    let merged = merge_records(&shards, false).unwrap();
    let unsharded = rally::sweep::load_records(&whole).unwrap();
    assert_eq!(
        merged.iter().map(deterministic).collect::<Vec<_>>(),
        unsharded.iter().map(deterministic).collect::<Vec<_>>()
    );
    // One shard alone is not the whole grid: the error says what each directory holds.
    let e = merge_records(&shards[..1], false).unwrap_err().to_string();
    assert!(
        e.contains("2 of the 4 runs") && e.contains(&format!("{}: 2", shards[0].display())),
        "{e}"
    );
    assert_eq!(merge_records(&shards[..1], true).unwrap().len(), 2);

    // Resume: shard 0's directory already holds two runs; the whole sweep there runs only two.
    let p = run_sweep(&sweep, &shards[0], Shard::ALL, 2, &|_| {}).unwrap();
    assert_eq!((p.skipped, p.ran), (2, 2));
    let p = run_sweep(&sweep, &shards[0], Shard::ALL, 2, &|_| {}).unwrap();
    assert_eq!((p.skipped, p.ran), (4, 0));
    // A record of a different scenario (the sweep file changed) is run again.
    let (path2, _) = sweep_file(
        "merge-changed",
        "grid:\n  estimation.particle_filter.particles: [200, 800]\nseeds: 2\noverrides:\n  laps: null\n  duration_s: 1.0\n",
    );
    let mut changed = Sweep::load(&path2).unwrap();
    changed.name = sweep.name.clone();
    let p = run_sweep(&changed, &shards[0], Shard::ALL, 2, &|_| {}).unwrap();
    assert_eq!((p.skipped, p.ran), (0, 4));
    // Shards of two versions of the sweep file do not merge.
    let e = merge_records(&shards, false).unwrap_err().to_string();
    assert!(e.contains("another version of the sweep file"), "{e}");
    // The combined outputs are written.
    let files = rally::sweep::write_reports(&whole, &unsharded).unwrap();
    for f in [
        "results.csv",
        "results.json",
        "table.md",
        "error.svg",
        "compute.svg",
        "crash_rate.svg",
    ] {
        assert!(files.iter().any(|p| p.ends_with(f)), "{f} missing");
    }
}

fn load_err(name: &str, body: &str) -> String {
    let (path, _) = sweep_file(name, body);
    Sweep::load(&path).unwrap_err().to_string()
}

#[test]
fn bad_sweep_files_are_clear_errors() {
    let e = load_err("unknown", "grid:\n  seed_count: [1]\nsedes: 3\n");
    assert!(
        e.contains("unknown field `sedes`")
            && e.contains("unknown.yaml:4:1")
            && e.contains("field `sedes`: unknown field"),
        "{e}"
    );
    let e = load_err(
        "badvalue",
        "grid:\n  estimation.particle_filter.particles: [100, 0]\n",
    );
    assert!(
        e.contains("grid.estimation.particle_filter.particles") && e.contains("particles=0"),
        "{e}"
    );
    assert!(e.contains("badvalue.yaml:3:3:"), "{e}");
    let e = load_err(
        "badfield",
        "grid:\n  estimation.particle_filter.bogus: [1]\n",
    );
    assert!(e.contains("unknown field `bogus`"), "{e}");
    let e = load_err("empty", "grid:\n  laps: []\n");
    assert!(
        e.contains("grid.laps") && e.contains("non-empty list"),
        "{e}"
    );
    let (path, dir) = sweep_file("nobase", "grid:\n  laps: [1]\n");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("oval-6ms-pf-oracle", "missing");
    std::fs::write(&path, text).unwrap();
    let e = Sweep::load(&path).unwrap_err().to_string();
    assert!(e.contains("base") && e.contains("missing.yaml"), "{e}");
    let _ = dir;
}

#[test]
fn a_sweep_names_its_failing_runs_and_fails_only_when_asked() {
    let (path, dir) = sweep_file(
        "failing",
        &format!("grid:\n  assert.max_position_error_mean_m: [0.000001, 10.0]\n{SHORT}"),
    );
    let run = |extra: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_rally"))
            .args(["sweep", "--quiet", "--out"])
            .arg(&dir)
            .args(extra)
            .arg(&path)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned()
                + &String::from_utf8_lossy(&out.stderr),
        )
    };
    let (code, text) = run(&[]);
    assert_eq!(code, Some(0), "failing runs are data: {text}");
    assert!(
        text.contains("1 of 2 runs of this shard failed their assertions")
            && text.contains("r00000 [")
            && text.contains("max_position_error_mean_m"),
        "{text}"
    );
    assert!(!text.contains("r00001 ["), "{text}");
    // Resumed (nothing runs again), with the flag: exit 1.
    let (code, text) = run(&["--fail-on-failed-runs"]);
    assert_eq!(code, Some(1), "{text}");
    assert!(
        text.contains("0 run now") && text.contains("sweep FAILED"),
        "{text}"
    );
}

#[test]
fn every_shipped_sweep_loads_and_every_run_of_it_resolves() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sweeps");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("yaml") {
            continue;
        }
        let sweep = rally::sweep::Sweep::load(&path).unwrap_or_else(|e| panic!("{e}"));
        for p in &sweep.points {
            sweep
                .scenario(p)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
        n += 1;
    }
    assert!(n >= 10, "{n} sweep files");
    // The latency table runs the shipped race settings; the older tables pin what they were
    // measured with: the paper's wheel likelihood (or the front axle's), the velocity
    // diffusion of then, no gate, and the wide slow side whatever the brakes do.
    use stack::pf::WheelModel;
    let wheels = |s: &rally::scenario::Scenario| {
        let pf = &s.file.estimation.particle_filter;
        (
            pf.wheel_model,
            pf.wheel_slip_sigma,
            pf.sigma_v,
            pf.wheel_lock_gate.is_some(),
        )
    };
    let fast_side = |s: &rally::scenario::Scenario| {
        let pf = &s.file.estimation.particle_filter;
        (pf.wheel_sigma, pf.wheel_slip_sigma_braking_only)
    };
    let latency = rally::sweep::Sweep::load(&dir.join("latency-vision.yaml")).unwrap();
    let s = latency.scenario(&latency.points[0]).unwrap();
    let race = rally::scenario::Scenario::load(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/gtarf-race-pf-edrs.yaml"),
    )
    .unwrap();
    assert!(matches!(race.model, stack::PlanningModel::SingleTrack(_)));
    assert!(matches!(s.model, stack::PlanningModel::SingleTrack(_)));
    assert_eq!(wheels(&race), (WheelModel::FrontWheel, 2.5, 0.4, true));
    assert_eq!(fast_side(&race), (0.5, true));
    assert_eq!(wheels(&s), wheels(&race));
    assert_eq!(fast_side(&s), fast_side(&race));
    for name in [
        "filter-wheels-vision-race.yaml",
        "filter-race-candidate.yaml",
    ] {
        let sweep = rally::sweep::Sweep::load(&dir.join(name)).unwrap();
        for p in &sweep.points {
            let s = sweep.scenario(p).unwrap();
            assert!(
                matches!(s.model, stack::PlanningModel::Network(_)),
                "{name}"
            );
            assert!(!wheels(&s).3, "{name}");
            assert_eq!(fast_side(&s), (2.5, false), "{name}");
        }
        let s = sweep.scenario(&sweep.points[0]).unwrap();
        assert_eq!(wheels(&s).2, 0.75, "{name}");
    }
    let candidate = rally::sweep::Sweep::load(&dir.join("filter-race-candidate.yaml")).unwrap();
    for p in &candidate.points {
        let c = candidate.scenario(p).unwrap();
        assert_eq!(wheels(&c).0, WheelModel::FrontAxle);
    }
    let dynamics = rally::sweep::Sweep::load(&dir.join("dynamics-race-vision.yaml")).unwrap();
    let d = dynamics.scenario(&dynamics.points[0]).unwrap();
    assert_eq!(wheels(&d), (WheelModel::BodyForward, 2.5, 0.75, false));
    assert_eq!(fast_side(&d), (2.5, false));
}

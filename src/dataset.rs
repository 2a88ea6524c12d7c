//! `rally dataset`: drives many runs under MPPI with the true state and writes camera frames with
//! their true local cost maps and poses, for training perception networks. A dataset may span
//! several tracks (track files and generated tracks); each track gets the same number of runs,
//! split the same way, and each run names its track in the index.
//!
//! Layout (`training/README.md` reads it): `<out>/index.json` lists the runs, their settings,
//! the array shapes and the splits; each run is a directory `<out>/<run>/` with
//! - `frames.u8`: N x 128 x 160 x 3 bytes, sRGB, rows top to bottom;
//! - `cost_small.u8`: N x 56 x 40 bytes, the 8 px/m local cost map times 255;
//! - `cost_large.u8`: N x 128 x 160 bytes, the paper's 15 px/m map times 255;
//! - `poses.csv`: per frame: index, time, x, y, yaw, vx, vy, yaw rate, track progress, lateral;
//! - `scenario.yaml`: the scenario the run was driven from.
//!
//! A run ends at its first crash, and its frames end when the car comes to rest after driving
//! (frames of a car pinned against a barrier are not driving data). A run's directory is
//! written under a temporary name and renamed when complete; a later collection into the same
//! directory keeps the complete runs whose scenario is unchanged, so `--runs` can grow a
//! dataset.

use crate::report::write_atomic;
use crate::runner::ClosedLoop;
use crate::scenario::{Scenario, TrackSource};
use crate::RallyError;
use msgs::{derive_seed, SplitMix64};
use serde::{Deserialize, Serialize};
use stack::perception::{FRAME_HEIGHT, FRAME_WIDTH};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use tracks::{GlobalCostMap, LocalMapSpec, Track};

/// What to collect.
#[derive(Debug, Clone)]
pub struct DatasetPlan {
    /// The tracks: track files or generated tracks. Each track gets `runs` runs.
    pub tracks: Vec<TrackSource>,
    /// Runs to drive on each track.
    pub runs: usize,
    /// Simulated seconds per run.
    pub seconds: f64,
    /// First seed (run k of track j uses seed + 10000 j + k).
    pub seed: u64,
    /// Keep every n-th camera frame (the camera runs at 20 Hz).
    pub frames_every: u32,
    /// Drive every run in race mode (the speed cost of `objective: { race: RACE_REFERENCE_MPS }`)
    /// instead of at a 4 to 8 m/s target: frames at the grip limit, with the body slip, pitch and
    /// roll that race mode has and the speed targets do not.
    pub race: bool,
}

/// The reference speed of a race-mode run, m/s: the shipped race scenarios' (far above what
/// the car reaches on these tracks, so that MPPI drives at the limit).
pub const RACE_REFERENCE_MPS: f64 = 25.0;

/// One run of the dataset.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunInfo {
    /// Directory name.
    pub name: String,
    /// The track's name (`gtarf`, `generated-5001`, ...).
    pub track: String,
    /// Frames.
    pub frames: usize,
    /// Driving direction.
    pub direction: tracks::Direction,
    /// Speed target, m/s (in race mode, the race's reference speed).
    pub target_speed_mps: f64,
    /// Driven in race mode (`--race`); absent in indices written before race mode.
    #[serde(default)]
    pub race: bool,
    /// Steering dither.
    pub steering_dither: f64,
    /// The run's seed (also its scene seed).
    pub seed: u64,
    /// Lighting.
    pub lighting: sim::camera::Lighting,
    /// Split by whole runs: `train`, `val` or `test`.
    pub split: String,
}

/// The dataset's index.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetIndex {
    /// Format version (2: several tracks, each run names its own).
    pub format: u32,
    /// The tracks' names, in the order of the plan.
    pub tracks: Vec<String>,
    /// Shapes: frame [H, W, 3], small map [rows, cols], large map [rows, cols].
    pub frame_shape: [usize; 3],
    /// Small map shape.
    pub cost_small_shape: [usize; 2],
    /// Large map shape.
    pub cost_large_shape: [usize; 2],
    /// Frames per second kept.
    pub frame_hz: f64,
    /// The runs.
    pub runs: Vec<RunInfo>,
    /// Leave one direction out: train on clockwise runs, test on counter-clockwise ones.
    pub leave_direction_out: LeaveOut,
}

/// A split by direction.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeaveOut {
    /// Runs to train on.
    pub train: Vec<String>,
    /// Runs to test on.
    pub test: Vec<String>,
}

/// The split of run `k`: of every seven runs, five train, one validation, one test.
fn split_of(k: usize) -> &'static str {
    match k % 7 {
        5 => "val",
        6 => "test",
        _ => "train",
    }
}

/// Seeds between the first runs of two tracks of a plan.
const SEEDS_PER_TRACK: u64 = 10_000;

/// A plan's track, loaded, with the text that names it in a run's scenario.
struct PlanTrack {
    track: Arc<Track>,
    /// The scenario's `track:` value (an absolute path, or the generator's settings).
    yaml: String,
}

impl PlanTrack {
    fn load(source: &TrackSource) -> Result<PlanTrack, RallyError> {
        match source {
            TrackSource::File(path) => {
                let track = Arc::new(Track::load(path)?);
                let abs = std::fs::canonicalize(path).unwrap_or_else(|_| path.clone());
                Ok(PlanTrack {
                    track,
                    yaml: abs.display().to_string(),
                })
            }
            TrackSource::Generated { generate } => {
                // The kept track: each of the plan's runs resolves its scenario to this same
                // track, so it is made once.
                let track = crate::scenario::generated_tracks::generated_track(&generate.spec())
                    .map_err(|e| RallyError::Output {
                        path: PathBuf::from(format!("generate: {{ seed: {} }}", generate.seed)),
                        message: e.to_string(),
                    })?;
                // Flow-style YAML is JSON: the generator's settings as one line.
                let yaml = format!(
                    "{{ generate: {} }}",
                    serde_json::to_string(generate).unwrap_or_default()
                );
                Ok(PlanTrack { track, yaml })
            }
        }
    }
}

/// The name of run `k` on track `j`: `run007` when the plan has one track, `<track>-run007`
/// when it has several.
fn run_name(tracks: &[PlanTrack], j: usize, k: usize) -> String {
    if tracks.len() == 1 {
        format!("run{k:03}")
    } else {
        format!("{}-run{k:03}", tracks[j].track.name())
    }
}

/// Builds the scenario of run `k` on track `j`: the scenario, its text and the run's index
/// entry.
fn run_scenario(
    plan: &DatasetPlan,
    tracks: &[PlanTrack],
    j: usize,
    k: usize,
) -> Result<(Scenario, String, RunInfo), RallyError> {
    let track = &tracks[j].track;
    let seed = plan.seed + j as u64 * SEEDS_PER_TRACK + k as u64;
    let mut rng = SplitMix64::new(derive_seed(seed, "dataset.variant"));
    let direction = if k.is_multiple_of(2) {
        track.spec().nominal_direction
    } else {
        track.spec().nominal_direction.reversed()
    };
    // Race mode as the shipped race scenarios drive it (scenarios/gtarf-race-truth.yaml): smooth
    // exploration, without which MPPI hardly tries a committed slide.
    let (speed, objective, mppi) = if plan.race {
        let speed = RACE_REFERENCE_MPS;
        let mppi = ", mppi: { noise_correlation_s: 0.1 }";
        (speed, format!("race: {speed}"), mppi)
    } else {
        let speed = [4.0, 5.0, 6.0, 7.0, 8.0][(k / 2) % 5];
        (speed, format!("target_speed_mps: {speed}"), "")
    };
    // The dither is a wandering steering offset MPPI does not know about: larger offsets than
    // these put the car into the barriers within seconds.
    let dither = [0.03, 0.06, 0.09][k % 3];
    let lighting = sim::camera::Lighting {
        sun_azimuth_deg: rng.next_f64() * 360.0,
        sun_elevation_deg: 20.0 + 50.0 * rng.next_f64(),
        sun_intensity: 0.6 + 0.6 * rng.next_f64(),
        ambient: 0.3 + 0.3 * rng.next_f64(),
        exposure: 0.75 + 0.6 * rng.next_f64(),
        white_balance: [0.9 + 0.2 * rng.next_f64(), 1.0, 0.9 + 0.2 * rng.next_f64()],
        haze_m: 300.0 + 300.0 * rng.next_f64(),
    };
    let offset = (k as f64 * 37.3) % track.centreline().length();
    let text = format!(
        "track: {}\nseed: {seed}\ndirection: {}\nduration_s: {}\nstart: {{ offset_m: {offset:.2} }}\nobjective: {{ {objective} }}\ncrash_policy: end\ncontroller: {{ steering_dither: {dither}{mppi} }}\ncamera:\n  lighting: {}\noutput: {{ trace: false, plot: false, save_frames: true }}\n",
        tracks[j].yaml,
        serde_yaml::to_string(&direction).unwrap_or_default().trim(),
        plan.seconds,
        serde_json::to_string(&lighting).unwrap_or_default(),
    );
    let name = run_name(tracks, j, k);
    let scenario = Scenario::from_yaml_str(&text, Path::new(&format!("{name}.yaml")))?;
    let info = RunInfo {
        name,
        track: track.name().to_owned(),
        frames: 0,
        direction,
        target_speed_mps: speed,
        race: plan.race,
        steering_dither: dither,
        seed,
        lighting,
        split: split_of(k).to_owned(),
    };
    Ok((scenario, text, info))
}

struct RunWriter {
    frames: std::io::BufWriter<std::fs::File>,
    small: std::io::BufWriter<std::fs::File>,
    large: std::io::BufWriter<std::fs::File>,
    poses: String,
    count: usize,
    seen: u64,
    every: u64,
    map: Arc<GlobalCostMap>,
    stall: StallWatch,
}

/// Notices a car that has come to rest after driving (against a barrier, or braked to a stop):
/// frames from then on show the same view again and are not driving data.
#[derive(Default)]
struct StallWatch {
    moved: bool,
    still_frames: u32,
    stalled: bool,
}

impl StallWatch {
    /// Camera frames (20 Hz) at rest after which the car counts as stalled.
    const STILL_FRAMES: u32 = 10;

    /// Feeds the speed at a camera frame; true once the car has stalled.
    fn update(&mut self, speed: f64) -> bool {
        if speed > 1.0 {
            self.moved = true;
        }
        if self.moved && speed < 0.3 {
            self.still_frames += 1;
        } else {
            self.still_frames = 0;
        }
        self.stalled |= self.still_frames >= Self::STILL_FRAMES;
        self.stalled
    }
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> RallyError + '_ {
    move |e| RallyError::io(path, e)
}

/// Collects the dataset; `done(k)` is called as run k finishes. Runs already complete in `out`
/// are kept.
pub fn collect(
    plan: &DatasetPlan,
    out: &Path,
    done: &(dyn Fn(usize) + Sync),
) -> Result<DatasetIndex, RallyError> {
    if plan.tracks.is_empty() {
        return Err(RallyError::Output {
            path: out.to_owned(),
            message: "a dataset needs at least one track".into(),
        });
    }
    let tracks = plan
        .tracks
        .iter()
        .map(PlanTrack::load)
        .collect::<Result<Vec<_>, _>>()?;
    // Runs are named by their track: two tracks of one name would write the same runs.
    for (j, t) in tracks.iter().enumerate() {
        if tracks[..j].iter().any(|o| o.track.name() == t.track.name()) {
            return Err(RallyError::Output {
                path: out.to_owned(),
                message: format!("the track `{}` is in the plan twice", t.track.name()),
            });
        }
    }
    std::fs::create_dir_all(out).map_err(io(out))?;
    let maps: Vec<Arc<GlobalCostMap>> = tracks
        .iter()
        .map(|t| Arc::new(GlobalCostMap::from_track(&t.track)))
        .collect();
    let (small, large) = (LocalMapSpec::SMALL, LocalMapSpec::LARGE);
    // Runs on plain threads, each with its share of the cores (crate::jobs::run_parallel).
    let jobs = crate::runner::run_threads();
    let infos: Vec<RunInfo> = {
        crate::jobs::run_parallel(plan.runs * tracks.len(), jobs, |g| {
            let (j, k) = (g / plan.runs, g % plan.runs);
            let (scenario, text, mut info) = run_scenario(plan, &tracks, j, k)?;
            let dir = out.join(&info.name);
            // A run is kept only when it is complete and was driven from this very
            // scenario; anything else (other seconds, seed, settings) is driven again.
            let kept = std::fs::read_to_string(dir.join("scenario.yaml"))
                .ok()
                .filter(|old| *old == text)
                .and_then(|_| std::fs::read_to_string(dir.join("count.txt")).ok())
                .and_then(|n| n.trim().parse::<usize>().ok());
            if let Some(n) = kept {
                info.frames = n;
                done(g);
                return Ok(info);
            }
            let tmp = out.join(format!("{}.partial", info.name));
            let _ = std::fs::remove_dir_all(&tmp);
            std::fs::create_dir_all(&tmp).map_err(io(&tmp))?;
            let open = |f: &str| {
                let p = tmp.join(f);
                std::fs::File::create(&p)
                    .map(std::io::BufWriter::new)
                    .map_err(|e| RallyError::io(&p, e))
            };
            let writer = Arc::new(Mutex::new(RunWriter {
                frames: open("frames.u8")?,
                small: open("cost_small.u8")?,
                large: open("cost_large.u8")?,
                poses: String::from("index,t,x,y,yaw,vx,vy,yaw_rate,s,lateral\n"),
                count: 0,
                seen: 0,
                every: plan.frames_every.max(1) as u64,
                map: maps[j].clone(),
                stall: StallWatch::default(),
            }));
            let w = writer.clone();
            let tmp_path = tmp.clone();
            // The sink sees every frame; it keeps every n-th.
            ClosedLoop::new(&scenario)?
                .with_frame_sink(Box::new(move |frame, truth| {
                    let mut w = w.lock().expect("writer");
                    if w.stall.update(truth.state.speed()) {
                        return Ok(());
                    }
                    w.seen += 1;
                    if !(w.seen - 1).is_multiple_of(w.every) {
                        return Ok(());
                    }
                    let p = truth.state.pose;
                    let pose = [p.x, p.y, p.yaw];
                    let q = |v: &[f32]| {
                        v.iter()
                            .map(|&c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)
                            .collect::<Vec<u8>>()
                    };
                    let s = q(&w.map.local_slice(&small, pose));
                    let l = q(&w.map.local_slice(&large, pose));
                    let path = tmp_path.clone();
                    w.frames.write_all(&frame.rgb).map_err(io(&path))?;
                    w.small.write_all(&s).map_err(io(&path))?;
                    w.large.write_all(&l).map_err(io(&path))?;
                    let st = &truth.state;
                    let line = format!(
                        "{},{:.4},{:.5},{:.5},{:.6},{:.5},{:.5},{:.5},{:.4},{:.4}\n",
                        w.count,
                        frame.stamp.as_secs_f64(),
                        p.x,
                        p.y,
                        p.yaw,
                        st.vx,
                        st.vy,
                        st.yaw_rate,
                        truth.s,
                        truth.lateral
                    );
                    w.poses.push_str(&line);
                    w.count += 1;
                    Ok(())
                }))
                .sharing_the_machine(jobs)
                .run(|_, _| {})?;
            let mut guard = writer.lock().expect("writer");
            let w = &mut *guard;
            for f in [&mut w.frames, &mut w.small, &mut w.large] {
                f.flush().map_err(io(&tmp))?;
            }
            std::fs::write(tmp.join("poses.csv"), &w.poses).map_err(io(&tmp))?;
            std::fs::write(tmp.join("scenario.yaml"), &text).map_err(io(&tmp))?;
            std::fs::write(tmp.join("count.txt"), w.count.to_string()).map_err(io(&tmp))?;
            info.frames = w.count;
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::rename(&tmp, &dir).map_err(io(&dir))?;
            done(g);
            Ok(info)
        })?
    };
    let cw: Vec<String> = infos
        .iter()
        .filter(|r| r.direction == tracks::Direction::Clockwise)
        .map(|r| r.name.clone())
        .collect();
    let ccw: Vec<String> = infos
        .iter()
        .filter(|r| r.direction == tracks::Direction::CounterClockwise)
        .map(|r| r.name.clone())
        .collect();
    let index = DatasetIndex {
        format: 2,
        tracks: tracks.iter().map(|t| t.track.name().to_owned()).collect(),
        frame_shape: [FRAME_HEIGHT, FRAME_WIDTH, 3],
        cost_small_shape: [small.rows, small.cols],
        cost_large_shape: [large.rows, large.cols],
        frame_hz: 20.0 / plan.frames_every.max(1) as f64,
        runs: infos,
        leave_direction_out: LeaveOut {
            train: cw,
            test: ccw,
        },
    };
    let path = out.join("index.json");
    let json = serde_json::to_vec_pretty(&index).map_err(|e| RallyError::Output {
        path: path.clone(),
        message: e.to_string(),
    })?;
    write_atomic(&path, &json)?;
    Ok(index)
}

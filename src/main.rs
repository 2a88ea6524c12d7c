//! The `rally` command line. Exit codes: 0 the run passed, 1 a crash, a time-out or a failed
//! assertion, 2 an error (bad input, missing file).

use anyhow::Context;
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use rally::identify::{
    cornering_limits, run_identification, CollectionPlan, IdentificationRecord, ModelFile,
};
use rally::report::{draw_track, write_atomic, write_run, FrameWriter, Summary};
use rally::runner::ClosedLoop;
use rally::scenario::{GenerateFile, Scenario, TrackSource};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The scenario `rally` runs when given no command.
const DEFAULT_SCENARIO: &str = "scenarios/gtarf-6ms-pf-edrs.yaml";

/// rally: simulation-in-the-loop test harness for vision-based aggressive driving.
///
/// With no command, runs the default scenario (scenarios/gtarf-6ms-pf-edrs.yaml).
/// Exit codes: 0 passed, 1 a crash, time-out or failed assertion, 2 an error.
#[derive(Parser)]
#[command(name = "rally", version, about, long_about)]
struct Cli {
    /// Threads for the controller's rollouts (default: all cores). Results do not depend on it.
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Runs one scenario closed-loop and writes results/<name>/ (summary.json, trace.csv,
    /// trajectory.png, position_error.png, report.html).
    Run {
        /// The scenario file.
        scenario: PathBuf,
        /// Directory for results (overrides the scenario's output.dir).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Save the camera frames under <name>/frames/ with a contact sheet frames.png
        /// (as the scenario's output.save_frames).
        #[arg(long)]
        save_frames: bool,
        /// Record the run into <name>/run.mcap (MCAP in Foxglove's schemas; as the
        /// scenario's output.record). `rally replay` reads it.
        #[arg(long)]
        record: bool,
    },
    /// Replays recordings open-loop: perception and the particle filter run again on the
    /// recorded sensor samples, frames and measurement times (no physics, no MPPI, no
    /// rendering), scored against the recorded truth. With the recorded settings the estimates
    /// are the recorded ones, bit for bit; each --scenario (its estimation, perception and
    /// network; the drive's seed and track stay the recording's) and each --variant is
    /// another setting on the very same drives. Prints the table setting x recording.
    Replay {
        /// Recordings (run.mcap), or directories searched for .mcap files.
        #[arg(required = true)]
        recordings: Vec<PathBuf>,
        /// A scenario whose estimator and perception to replay with (repeatable; a row each).
        #[arg(long)]
        scenario: Vec<PathBuf>,
        /// A setting made of the recorded one: LABEL:FIELD=VALUE[,FIELD=VALUE...] with dotted
        /// scenario fields, e.g. 6400:estimation.particle_filter.particles=6400 (repeatable).
        #[arg(long)]
        variant: Vec<String>,
        /// Leave out the row of the recorded settings.
        #[arg(long)]
        no_recorded: bool,
        /// Write replay.json and replay.md into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Renders camera frames along a lap (or at one pose) and writes PNGs and a contact sheet.
    Render {
        /// A track file (default camera), or a scenario file (its track, direction, camera,
        /// lighting and seed).
        file: PathBuf,
        /// Frames evenly spaced around the lap.
        #[arg(long, default_value_t = 24)]
        frames: usize,
        /// Direction around the lap: forward (the scenario's or the track's nominal), reverse
        /// or both.
        #[arg(long, value_enum, default_value_t = Directions::Both)]
        direction: Directions,
        /// Lateral offset from the centreline, m (positive left).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        lateral: f64,
        /// One view at map pose X,Y,YAW_DEG instead of a lap.
        #[arg(long, value_parser = parse_pose, allow_hyphen_values = true)]
        pose: Option<[f64; 3]>,
        /// Image width, pixels (overrides the camera's).
        #[arg(long)]
        width: Option<u32>,
        /// Image height, pixels (overrides the camera's).
        #[arg(long)]
        height: Option<u32>,
        /// Scene seed (textures, landmarks, noise); default the scenario's seed or 1.
        #[arg(long)]
        seed: Option<u64>,
        /// Sheet columns.
        #[arg(long, default_value_t = 6)]
        columns: usize,
        /// Output directory.
        #[arg(long, default_value = "results/render")]
        out: PathBuf,
    },
    /// Runs a parameter sweep: a base scenario times a grid of field values times seeds, in
    /// parallel; resumable (finished runs are skipped); writes runs/<id>.json per run, then
    /// results.csv, results.json, table.md and plots (error.svg, compute.svg, crash_rate.svg).
    Sweep {
        /// The sweep file.
        file: PathBuf,
        /// Run only shard I of N (I/N, 0-based): run index mod N == I. Merge with `rally merge`.
        #[arg(long, value_parser = rally::sweep::Shard::parse)]
        shard: Option<rally::sweep::Shard>,
        /// Runs at a time (default: the number of cores). Compute figures are cleanest with 1.
        #[arg(long)]
        jobs: Option<usize>,
        /// Directory under which <name>/ is written (overrides the sweep's output).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Exit 1 when any run of the shard failed its assertions (by default failing runs are
        /// data: listed, exit 0). A run that cannot run at all always fails the sweep (exit 2).
        #[arg(long)]
        fail_on_failed_runs: bool,
    },
    /// Merges the run records of sweep shards (directories holding runs/) and writes the
    /// combined results.csv, results.json, table.md and plots.
    Merge {
        /// Shard directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where to write the merged sweep.
        #[arg(long)]
        out: PathBuf,
        /// Merge even when runs of the grid are missing.
        #[arg(long)]
        allow_partial: bool,
    },
    /// Runs every scenario of a directory in parallel (each over its seeds), prints a table,
    /// writes report.md, junit.xml and suite.json; exit code 1 when any scenario fails.
    Suite {
        /// The suite directory (its *.yaml files).
        dir: PathBuf,
        /// Output directory (default results/suite-<dir name>).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        parallel: Parallel,
    },
    /// The fault library's finding table: each fault scenario given (default: those of
    /// scenarios/faults/ that touch the camera or perception) on oracle perception, ED-S, ED-R-S
    /// and ED-R-S with the image guard; prints the markdown table and writes it to --out.
    FaultTable {
        /// Fault scenario files (oracle perception, as in scenarios/faults/).
        files: Vec<PathBuf>,
        /// Where to write the table (markdown).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        parallel: Parallel,
    },
    /// Runs a suite and records its figures (lap times, crash rates, errors) to a baseline file
    /// to commit.
    Baseline {
        /// The suite directory.
        dir: PathBuf,
        /// The baseline file to write.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        parallel: Parallel,
    },
    /// Runs a suite and compares it with a baseline: exit code 1 when a lap time or crash rate
    /// regressed beyond the seeds' spread, or a scenario failed.
    Check {
        /// The suite directory.
        dir: PathBuf,
        /// The baseline file.
        #[arg(long)]
        baseline: PathBuf,
        /// Output directory (default results/suite-<dir name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Scenarios of the suite that the baseline does not hold pass (they fail otherwise).
        #[arg(long)]
        allow_new: bool,
        #[command(flatten)]
        parallel: Parallel,
    },
    /// Drives runs under MPPI with the true state (both directions, speeds 4-8 m/s or race mode,
    /// steering dither for off-centre views, random lighting and scenes) and writes camera frames with
    /// their true local cost maps and poses for training (format in training/README.md).
    Dataset {
        /// Output directory.
        #[arg(long, default_value = "data/gtarf")]
        out: PathBuf,
        /// A track file (repeat for several; tracks/gtarf.yaml when neither this nor
        /// --generated is given).
        #[arg(long)]
        track: Vec<PathBuf>,
        /// Generated tracks to drive as well: the generator's default settings, seeds
        /// --generated-seed onwards (`rally track generate --seed N` shows each).
        #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u64).range(0..=1000))]
        generated: u64,
        /// The first generated track's seed.
        #[arg(long, default_value_t = 5001)]
        generated_seed: u64,
        /// Runs on each track (at most rally::limits::MAX_DATASET_RUNS in all).
        #[arg(long, default_value_t = 21, value_parser = clap::value_parser!(u64).range(1..=rally::limits::MAX_DATASET_RUNS as u64))]
        runs: u64,
        /// Simulated seconds per run (at most rally::limits::MAX_DATASET_SECONDS).
        #[arg(long, default_value_t = 40.0, value_parser = bounded_seconds)]
        seconds: f64,
        /// First seed.
        #[arg(long, default_value_t = 100)]
        seed: u64,
        /// Keep every n-th frame of the 20 Hz camera.
        #[arg(long, default_value_t = 2)]
        frames_every: u32,
        /// Drive every run in race mode (at the grip limit, as scenarios/gtarf-race-truth.yaml)
        /// instead of at the 4-8 m/s targets.
        #[arg(long)]
        race: bool,
    },
    /// The paper's accuracy A_t (100 x (1 - per-frame mean absolute error), the recurrent state
    /// carried through each run) of ONNX networks on a dataset's splits, as a table; optionally a
    /// picture like the paper's Fig. 3.
    EvalPerception {
        /// The dataset directory (written by `rally dataset`).
        #[arg(long, default_value = "data/gtarf")]
        data: PathBuf,
        /// Networks to evaluate (ONNX files).
        #[arg(long = "model", required = true)]
        models: Vec<PathBuf>,
        /// Write the markdown table here too.
        #[arg(long)]
        table: Option<PathBuf>,
        /// Draw input / first model / second model / truth for a validation run to this PNG
        /// (give a single-frame model first and a recurrent one second).
        #[arg(long)]
        figure: Option<PathBuf>,
        /// The run the figure is drawn from (default: the first validation run).
        #[arg(long)]
        figure_run: Option<String>,
    },
    /// Track tools.
    Track {
        #[command(subcommand)]
        command: TrackCommand,
    },
    /// Collects driving data on a skid pad and identifies the planning model's parameters.
    Identify {
        /// Simulated seconds of driving data (at most rally::limits::MAX_DATASET_SECONDS).
        #[arg(long, default_value_t = 240.0, value_parser = bounded_seconds)]
        seconds: f64,
        /// Seed of the random driving.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Maximum evaluations of the fit.
        #[arg(long, default_value_t = 4000)]
        evals: usize,
        /// Where to write the model file.
        #[arg(long, default_value = "vehicles/autorally-single-track.yaml")]
        out: PathBuf,
        /// A YAML file of vehicle parameters (the `vehicle:` section of a scenario) to
        /// identify instead of the default car.
        #[arg(long)]
        vehicle: Option<PathBuf>,
        /// Fit to the training runs of a `rally sysid collect` directory (manoeuvres at and past
        /// the limit), with the car's cornering limit in the objective, instead of collecting
        /// random driving on the skid pad.
        #[arg(long)]
        data: Option<PathBuf>,
    },
    /// System-identification driving at and past the limit, and planning models' prediction
    /// error on it.
    Sysid {
        #[command(subcommand)]
        command: SysidCommand,
    },
}

#[derive(Subcommand)]
enum SysidCommand {
    /// Drives the manoeuvres (circles at rising speed, step steer, power slides, brake in a turn,
    /// figure eights, random driving; both directions) on a flat pad and logs them at 50 Hz,
    /// split into train, validation and test runs.
    Collect {
        /// The data directory to write (index.json, runs/*.csv).
        #[arg(long)]
        out: PathBuf,
        /// Seed of the random parts.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Surface friction levels, comma-separated; every manoeuvre is driven on each.
        #[arg(long, value_delimiter = ',', default_value = "0.9")]
        friction: Vec<f64>,
        /// A YAML file of vehicle parameters instead of the default car.
        #[arg(long)]
        vehicle: Option<PathBuf>,
        #[command(flatten)]
        parallel: Parallel,
    },
    /// Open-loop prediction error at 0.2, 1 and 2 s on the test runs, and the steady-state
    /// cornering limit, for each planning model (.yaml single-track, .json network).
    Evaluate {
        /// The data directory.
        #[arg(long)]
        data: PathBuf,
        /// A planning model file; give several to compare.
        #[arg(long, required = true)]
        model: Vec<PathBuf>,
        /// A YAML file of vehicle parameters (the car the cornering limit is measured on).
        #[arg(long)]
        vehicle: Option<PathBuf>,
        /// Write the tables (Markdown) here as well.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// How many runs go at once, and whether a progress bar shows.
#[derive(clap::Args, Clone, Copy)]
struct Parallel {
    /// Runs at a time (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Which ways round the lap `rally render` looks.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Directions {
    /// The nominal (or the scenario's) direction.
    Forward,
    /// The other way.
    Reverse,
    /// Both: the forward frames, then the reverse ones.
    Both,
}

fn parse_pose(text: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>().map_err(|e| format!("`{p}`: {e}")))
        .collect::<Result<_, _>>()?;
    match v.as_slice() {
        [x, y, yaw] => Ok([*x, *y, *yaw]),
        _ => Err(format!("expected X,Y,YAW_DEG, got `{text}`")),
    }
}

#[derive(Subcommand)]
enum TrackCommand {
    /// Loads a track, prints its figures and draws it (surface shaded by the cost map,
    /// barriers, centreline, start line).
    Show {
        /// The track file.
        file: PathBuf,
        /// Where to write the picture.
        #[arg(long)]
        png: Option<PathBuf>,
    },
    /// Generates a valid closed track, deterministic in the seed: straights up to 35 m,
    /// hairpins down to 2.5 m radius, S curves, chicanes and sweepers, varying width, barriers
    /// and terrain (tracks/src/generate.rs).
    Generate {
        /// The seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Where to write the track file.
        #[arg(long)]
        out: PathBuf,
        /// Length of the centreline, m (within about 10%).
        #[arg(long, default_value_t = 150.0)]
        length: f64,
        /// Narrowest track, m.
        #[arg(long, default_value_t = 2.8)]
        width_min: f64,
        /// Widest track, m.
        #[arg(long, default_value_t = 4.6)]
        width_max: f64,
        /// How twisty, 0 to 1.
        #[arg(long, default_value_t = 0.6)]
        twist: f64,
        /// Also draw it here.
        #[arg(long)]
        png: Option<PathBuf>,
    },
}

/// A positive, finite number of simulated seconds within the dataset limit.
fn bounded_seconds(text: &str) -> Result<f64, String> {
    let v: f64 = text.parse().map_err(|e| format!("{e}"))?;
    let max = rally::limits::MAX_DATASET_SECONDS;
    if v > 0.0 && v <= max {
        Ok(v)
    } else {
        Err(format!("must be in 0..{max} s, got {v}"))
    }
}

/// The faults of scenarios/faults/ that reach the camera or perception, for `rally fault-table`.
const CAMERA_FAULTS: [&str; 7] = [
    "camera-blackout-straight.yaml",
    "camera-frozen.yaml",
    "camera-image-faults.yaml",
    "corrupt-map.yaml",
    "latency-perception.yaml",
    "kidnap-estimate.yaml",
    "kidnap-vehicle.yaml",
];

fn main() -> ExitCode {
    // Mesa's llvmpipe renders the camera with its own worker threads by default, which then
    // compete with the controller's and the filter's for the same cores; rendering on the
    // calling thread made the default scenario about 13% faster on two cores. Set before any
    // other thread exists; a value the user gives is kept.
    if std::env::var_os("LP_NUM_THREADS").is_none() {
        std::env::set_var("LP_NUM_THREADS", "0");
    }
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    if let Some(n) = cli.threads {
        rally::runner::set_run_threads(n);
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .context("setting up the thread pool")?;
    }
    match cli.command {
        None => {
            let path = if Path::new(DEFAULT_SCENARIO).exists() {
                PathBuf::from(DEFAULT_SCENARIO)
            } else {
                Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SCENARIO)
            };
            run_scenario(&path, None, false, false, false)
        }
        Some(Command::Run {
            scenario,
            out,
            quiet,
            save_frames,
            record,
        }) => run_scenario(&scenario, out, quiet, save_frames, record),
        Some(Command::Replay {
            recordings,
            scenario,
            variant,
            no_recorded,
            out,
        }) => replay_cli(&recordings, &scenario, &variant, no_recorded, out),
        Some(Command::Dataset {
            out,
            track,
            generated,
            generated_seed,
            runs,
            seconds,
            seed,
            frames_every,
            race,
        }) => {
            let runs = runs as usize;
            let mut tracks: Vec<TrackSource> = track.into_iter().map(TrackSource::File).collect();
            let defaults = tracks::generate::GenerateSpec::default();
            tracks.extend((0..generated).map(|i| TrackSource::Generated {
                generate: GenerateFile {
                    seed: generated_seed + i,
                    length_m: defaults.length_m,
                    width_m: defaults.width_m,
                    twist: defaults.twist,
                },
            }));
            if tracks.is_empty() {
                tracks.push(TrackSource::File(PathBuf::from("tracks/gtarf.yaml")));
            }
            if runs * tracks.len() > rally::limits::MAX_DATASET_RUNS {
                anyhow::bail!(
                    "{runs} runs on each of {} tracks exceed the limit of {} runs",
                    tracks.len(),
                    rally::limits::MAX_DATASET_RUNS
                );
            }
            let total = (runs * tracks.len()) as u64;
            let plan = rally::dataset::DatasetPlan {
                tracks,
                runs,
                seconds,
                seed,
                frames_every,
                race,
            };
            let bar = progress_bar(total, false, "{spinner} dataset [{bar:40}] {pos}/{len} runs, {elapsed_precise} elapsed, about {eta} left");
            let index = rally::dataset::collect(&plan, &out, &|_| bar.inc(1));
            bar.finish_and_clear();
            let index = index?;
            let frames: usize = index.runs.iter().map(|r| r.frames).sum();
            println!(
                "{} runs, {frames} frames in {}",
                index.runs.len(),
                out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::EvalPerception {
            data,
            models,
            table,
            figure,
            figure_run,
        }) => {
            let runs = rally::perception_eval::read_dataset(&data)?;
            let mut loaded = models
                .iter()
                .map(|m| rally::perception_eval::load_model(m))
                .collect::<Result<Vec<_>, _>>()?;
            let names: Vec<String> = models
                .iter()
                .map(|m| {
                    m.file_stem()
                        .map(|s| s.to_string_lossy().into_owned())
                        .unwrap_or_default()
                })
                .collect();
            let md = rally::perception_eval::accuracy_table(&runs, &names, &mut loaded)?;
            print!("{md}");
            if let Some(t) = table {
                write_atomic(&t, md.as_bytes())?;
            }
            if let Some(fig) = figure {
                let single = loaded.iter().position(|m| !m.is_recurrent());
                let recurrent = loaded.iter().position(|m| m.is_recurrent());
                let (Some(si), Some(ri)) = (single, recurrent) else {
                    anyhow::bail!(
                        "--figure needs a single-frame and a recurrent model among --model; got {}",
                        models
                            .iter()
                            .zip(&loaded)
                            .map(|(p, m)| format!(
                                "{} ({})",
                                p.display(),
                                if m.is_recurrent() {
                                    "recurrent"
                                } else {
                                    "single-frame"
                                }
                            ))
                            .collect::<Vec<_>>()
                            .join(", ")
                    );
                };
                let run = match &figure_run {
                    Some(name) => runs.iter().find(|r| &r.name == name).with_context(|| {
                        format!(
                            "--figure-run {name}: no such run in {}; its runs: {}",
                            data.display(),
                            runs.iter()
                                .map(|r| r.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    })?,
                    None => runs
                        .iter()
                        .find(|r| r.split == "val")
                        .or(runs.first())
                        .context("the dataset has no runs")?,
                };
                let n = run.frames.len();
                let picks = [n / 5, 2 * n / 5, 3 * n / 5, 4 * n / 5];
                // Two distinct models: borrow both mutably from either side of the split.
                let (lo, hi) = loaded.split_at_mut(si.max(ri));
                let (single, recurrent) = if si < ri {
                    (&mut lo[si], &mut hi[0])
                } else {
                    (&mut hi[0], &mut lo[ri])
                };
                let img = rally::perception_eval::figure(run, &picks, single, recurrent)?;
                rally::report::write_png(&fig, &img)?;
                println!(
                    "wrote {} (run {}, frames {:?})",
                    fig.display(),
                    run.name,
                    picks
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Suite { dir, out, parallel }) => {
            let report = suite_cli(&dir, out, parallel)?;
            Ok(if report.passed {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        Some(Command::FaultTable {
            files,
            out,
            parallel,
        }) => {
            let root = Path::new(env!("CARGO_MANIFEST_DIR"));
            let files = if files.is_empty() {
                CAMERA_FAULTS
                    .iter()
                    .map(|f| root.join("scenarios/faults").join(f))
                    .collect()
            } else {
                files
            };
            let sources = rally::fault_table::sources(&root.join("models"));
            let jobs = parallel.jobs.unwrap_or_else(rally::runner::run_threads);
            let bar = progress_bar(
                (files.len() * sources.len()) as u64,
                parallel.quiet,
                "{spinner} fault table [{bar:40}] {pos}/{len} runs, {elapsed_precise}",
            );
            let rows = rally::fault_table::run(&files, &sources, jobs, &|| bar.inc(1))?;
            bar.finish_and_clear();
            let table = rally::fault_table::markdown(
                &rows,
                &sources,
                "cargo run --release -- fault-table --out docs/faults/table.md",
            );
            print!("{table}");
            if let Some(out) = out {
                if let Some(d) = out.parent() {
                    std::fs::create_dir_all(d)?;
                }
                write_atomic(&out, table.as_bytes())?;
                println!("wrote {}", out.display());
            }
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Baseline { dir, out, parallel }) => {
            let report = suite_cli(&dir, None, parallel)?;
            let b = rally::suite::Baseline::of(
                &report,
                &format!("rally baseline {} --out {}", dir.display(), out.display()),
            );
            let text = format!("# Figures of the suite {}, recorded by `rally baseline`; `rally check` compares with them.\n{}", dir.display(), serde_yaml::to_string(&b)?);
            write_atomic(&out, text.as_bytes())?;
            println!(
                "recorded {} scenarios in {}",
                b.scenarios.len(),
                out.display()
            );
            Ok(if report.passed {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        Some(Command::Check {
            dir,
            baseline,
            out,
            allow_new,
            parallel,
        }) => {
            let b = rally::suite::Baseline::load(&baseline)?;
            let report = suite_cli(&dir, out, parallel)?;
            let rows = rally::suite::check_against(&report, &b);
            println!("\ncompared with {}:", baseline.display());
            let mut failing = Vec::new();
            for r in &rows {
                if r.fails(allow_new) {
                    failing.push(format!("{} ({:?})", r.scenario, r.verdict));
                }
                println!(
                    "  {:<28} {:<10} {}",
                    r.scenario,
                    format!("{:?}", r.verdict),
                    r.detail.join("; ")
                );
            }
            Ok(if !failing.is_empty() || !report.passed {
                println!(
                    "check FAILED: {}",
                    if failing.is_empty() {
                        "a scenario failed its assertions".to_string()
                    } else {
                        format!("against the baseline: {}", failing.join(", "))
                    }
                );
                ExitCode::from(1)
            } else {
                println!("check passed");
                ExitCode::SUCCESS
            })
        }
        Some(Command::Sweep {
            file,
            shard,
            jobs,
            out,
            quiet,
            fail_on_failed_runs,
        }) => run_sweep_command(&file, shard, jobs, out, quiet, fail_on_failed_runs),
        Some(Command::Merge {
            dirs,
            out,
            allow_partial,
        }) => {
            let records = rally::sweep::merge_records(&dirs, allow_partial)?;
            for r in &records {
                let path = out.join("runs").join(format!("{}.json", r.id));
                write_atomic(&path, &serde_json::to_vec_pretty(r)?)?;
            }
            rally::sweep::write_reports(&out, &records)?;
            println!(
                "merged {} runs from {} directories into {}",
                records.len(),
                dirs.len(),
                out.display()
            );
            print!(
                "{}",
                std::fs::read_to_string(out.join("table.md")).unwrap_or_default()
            );
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Render {
            file,
            frames,
            direction,
            lateral,
            pose,
            width,
            height,
            seed,
            columns,
            out,
        }) => {
            let text =
                std::fs::read_to_string(&file).map_err(|e| rally::RallyError::io(&file, e))?;
            let is_track = serde_yaml::from_str::<serde_yaml::Value>(&text)
                .ok()
                .and_then(|v| v.get("centreline").map(|_| ()))
                .is_some();
            let (track, forward, mut camera, run_seed) = if is_track {
                let track = tracks::Track::from_yaml_str(&text, &file)?;
                let d = track.spec().nominal_direction;
                (
                    std::sync::Arc::new(track),
                    d,
                    rally::scenario::CameraFile::default(),
                    1,
                )
            } else {
                let s = Scenario::from_yaml_str(&text, &file)?;
                (
                    s.track.clone(),
                    s.direction,
                    s.file.camera.clone(),
                    s.file.seed,
                )
            };
            camera.width = width.unwrap_or(camera.width);
            camera.height = height.unwrap_or(camera.height);
            let seed = seed.unwrap_or(run_seed);
            let views = match pose {
                Some([x, y, yaw]) => vec![rally::render::pose_view(&track, x, y, yaw.to_radians())],
                None => {
                    let dirs = match direction {
                        Directions::Forward => vec![forward],
                        Directions::Reverse => vec![forward.reversed()],
                        Directions::Both => vec![forward, forward.reversed()],
                    };
                    dirs.into_iter()
                        .flat_map(|d| rally::render::lap_views(&track, d, frames, lateral))
                        .collect()
                }
            };
            let t0 = std::time::Instant::now();
            let rendered = rally::render::render_views(&track, &camera, seed, &views)
                .with_context(|| format!("rendering {}", file.display()))?;
            let ms = t0.elapsed().as_secs_f64() * 1e3 / rendered.len().max(1) as f64;
            std::fs::create_dir_all(&out).map_err(|e| rally::RallyError::io(&out, e))?;
            let mut index = String::from("file\tview\n");
            for (k, (f, v)) in rendered.iter().zip(&views).enumerate() {
                let path = out.join(format!("frame_{k:03}.png"));
                write_atomic(&path, &rally::report::frame_png(f)?)?;
                index.push_str(&format!("frame_{k:03}.png\t{}\n", v.label));
            }
            write_atomic(&out.join("views.tsv"), index.as_bytes())?;
            let sheet = out.join("contact_sheet.png");
            rally::report::write_png(&sheet, &rally::report::contact_sheet(&rendered, columns))?;
            println!(
                "rendered {} frames of {}x{} on {} ({ms:.2} ms a frame with set-up); wrote {} and {}",
                rendered.len(),
                camera.width,
                camera.height,
                track.name(),
                out.join("frame_*.png").display(),
                sheet.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Track {
            command: TrackCommand::Show { file, png },
        }) => {
            let track = tracks::Track::load(&file)?;
            let c = track.centreline();
            let b = c.bounds();
            println!("track {}: {:.1} m of centreline, {:.1} x {:.1} m (centreline box), width {:.2}..{:.2} m, control points run {:?}",
                track.name(), c.length(), b[2] - b[0], b[3] - b[1], c.min_width(), c.max_width(), track.forward_direction());
            if let Some(png) = png {
                write_atomic(&png, &draw_track(&track).png_bytes())?;
                println!("wrote {}", png.display());
            }
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Track {
            command:
                TrackCommand::Generate {
                    seed,
                    out,
                    length,
                    width_min,
                    width_max,
                    twist,
                    png,
                },
        }) => {
            let spec = tracks::generate::GenerateSpec {
                seed,
                length_m: length,
                width_m: [width_min, width_max],
                twist,
            };
            let g = tracks::generate::generate(&spec)?;
            let text = format!(
                "# Generated track; regenerate with the command in `description`.\n{}",
                serde_yaml::to_string(&g.file)?
            );
            write_atomic(&out, text.as_bytes())?;
            let c = g.track.centreline();
            println!(
                "generated {} ({} attempt(s)): {:.1} m, width {:.2}..{:.2} m, longest straight {:.1} m, tightest radius {:.2} m; wrote {}",
                g.file.name,
                g.attempts,
                c.length(),
                c.min_width(),
                c.max_width(),
                tracks::generate::longest_straight(&g.track),
                tracks::generate::tightest_radius(&g.track),
                out.display()
            );
            if let Some(png) = png {
                write_atomic(&png, &draw_track(&g.track).png_bytes())?;
                println!("wrote {}", png.display());
            }
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Sysid { command }) => sysid_command(command),
        Some(Command::Identify {
            seconds,
            seed,
            evals,
            out,
            vehicle,
            data,
        }) => {
            let limits = stack::MppiConfig::default().throttle_limits;
            let car = match &vehicle {
                Some(path) => rally::identify::load_vehicle(path)?,
                None => sim::VehicleParams::default(),
            };
            let plan = CollectionPlan {
                seconds,
                seed,
                vehicle: car,
                throttle_limits: [limits[0] as f64, limits[1] as f64],
            };
            let found = match &data {
                Some(dir) => {
                    let data = rally::sysid::SysidData::load(dir)?;
                    eprintln!(
                        "fitting the single-track model to the training runs of {} with the car's cornering limit...",
                        dir.display()
                    );
                    rally::identify::identify_from_sysid(&data, &plan.vehicle, evals, seed)?
                }
                None => {
                    eprintln!("collecting {seconds} s of driving on the skid pad and fitting the single-track model...");
                    run_identification(&plan, evals)?
                }
            };
            let cornering = cornering_limits(&plan.vehicle, &found.params, seed)?;
            let file = ModelFile {
                params: found.params,
                identification: Some(IdentificationRecord {
                    command: format!(
                        "rally identify{} --seed {seed} --evals {evals}{}",
                        match &data {
                            Some(d) => format!(" --data {}", d.display()),
                            None => format!(" --seconds {seconds}"),
                        },
                        vehicle
                            .as_ref()
                            .map(|p| format!(" --vehicle {}", p.display()))
                            .unwrap_or_default()
                    ),
                    samples: found.samples,
                    rms_before: found.rms_before,
                    rms_after: found.rms_after,
                    cornering_limit: Some(cornering),
                }),
            };
            let text = format!("# Planning model identified from simulator data; regenerate with the command below.\n{}", serde_yaml::to_string(&file)?);
            write_atomic(&out, text.as_bytes())?;
            println!(
                "prediction RMS over {} steps of 0.02 s:",
                rally::identify::IDENTIFICATION_HORIZON
            );
            println!(
                "   {:.4} -> {:.4} ({} samples); wrote {}",
                found.rms_before,
                found.rms_after,
                found.samples,
                out.display()
            );
            println!(
                "steady-state cornering limit on a {} m circle: car {:.3} g, model {:.3} g",
                cornering.radius_m, cornering.car_g, cornering.model_g
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn sysid_command(command: SysidCommand) -> anyhow::Result<ExitCode> {
    let load_car = |vehicle: &Option<PathBuf>| -> anyhow::Result<sim::VehicleParams> {
        Ok(match vehicle {
            Some(path) => rally::identify::load_vehicle(path)?,
            None => sim::VehicleParams::default(),
        })
    };
    match command {
        SysidCommand::Collect {
            out,
            seed,
            friction,
            vehicle,
            parallel,
        } => {
            if let Some(f) = friction.iter().find(|f| !(**f > 0.05 && **f <= 2.0)) {
                anyhow::bail!("--friction: {f} is outside 0.05..2");
            }
            let limits = stack::MppiConfig::default().throttle_limits;
            let plan = rally::sysid::SysidPlan {
                seed,
                vehicle: load_car(&vehicle)?,
                frictions: friction.clone(),
                throttle_limits: [limits[0] as f64, limits[1] as f64],
                jobs: parallel.jobs.unwrap_or_else(rally::runner::run_threads),
            };
            let command = format!(
                "rally sysid collect --out {} --seed {seed} --friction {}{}",
                out.display(),
                friction
                    .iter()
                    .map(|f| f.to_string())
                    .collect::<Vec<_>>()
                    .join(","),
                vehicle
                    .as_ref()
                    .map(|p| format!(" --vehicle {}", p.display()))
                    .unwrap_or_default()
            );
            let index = rally::sysid::collect(&plan, &out, &command)?;
            let seconds: f64 = index
                .runs
                .iter()
                .map(|r| r.samples as f64 / index.rate_hz)
                .sum();
            let count = |s: rally::sysid::Split| index.runs.iter().filter(|r| r.split == s).count();
            println!(
                "{} runs, {seconds:.0} s of driving ({} train, {} validation, {} test); wrote {}",
                index.runs.len(),
                count(rally::sysid::Split::Train),
                count(rally::sysid::Split::Validation),
                count(rally::sysid::Split::Test),
                out.join("index.json").display()
            );
            Ok(ExitCode::SUCCESS)
        }
        SysidCommand::Evaluate {
            data,
            model,
            vehicle,
            out,
        } => {
            let car = load_car(&vehicle)?;
            let data = rally::sysid::SysidData::load(&data)?;
            let models = model
                .iter()
                .map(|p| {
                    Ok(rally::sysid::ModelUnderTest {
                        label: p
                            .file_name()
                            .map(|n| n.to_string_lossy().into_owned())
                            .unwrap_or_default(),
                        model: rally::planning_model::load_planning_model(p)?,
                    })
                })
                .collect::<Result<Vec<_>, rally::RallyError>>()?;
            let rows = rally::sysid::evaluate(&data, rally::sysid::Split::Test, &models);
            let mut text = String::from("Open-loop prediction on the test runs, from a start every 0.1 s, under the logged commands:\n\n");
            text.push_str(&rally::sysid::prediction_table(&rows));
            let radius = stack::cornering_limit::TEST_RADIUS_M;
            let car_g = rally::identify::car_cornering_limit(&car, 1)?;
            text.push_str(&format!(
                "\nSteady-state cornering limit on a {radius} m circle (stack::cornering_limit):\n\n| who | limit (g) | against the car |\n| --- | ---: | ---: |\n| simulated car | {car_g:.3} | |\n"
            ));
            let wheelbase = car.chassis.wheelbase as f32;
            let max_steer = (car.steering.max_angle_deg as f32).to_radians();
            for m in &models {
                let g = stack::cornering_limit::dynamics_cornering_limit(
                    &m.model, wheelbase, max_steer, radius,
                );
                text.push_str(&format!(
                    "| {} | {g:.3} | {:+.1}% |\n",
                    m.label,
                    100.0 * (g - car_g) / car_g
                ));
            }
            print!("{text}");
            if let Some(out) = out {
                write_atomic(&out, text.as_bytes())?;
                println!("wrote {}", out.display());
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn run_scenario(
    path: &Path,
    out: Option<PathBuf>,
    quiet: bool,
    save_frames: bool,
    record: bool,
) -> anyhow::Result<ExitCode> {
    let mut scenario = Scenario::load(path)?;
    scenario.file.output.save_frames |= save_frames;
    scenario.file.output.record |= record;
    if scenario.file.seeds.unwrap_or(1) > 1 {
        return run_repeated(&scenario, out, quiet);
    }
    let bar = progress_bar(
        (scenario.duration_s * 10.0) as u64,
        quiet,
        "{spinner} {msg} [{bar:40}] {elapsed_precise}",
    );
    let laps = scenario.file.laps;
    let dir = out
        .unwrap_or_else(|| scenario.file.output.dir.clone())
        .join(&scenario.name);
    let mut closed_loop = ClosedLoop::new(&scenario)?;
    if let Some(path) = rally::suite::record_path(&scenario, &dir) {
        closed_loop = closed_loop.with_recording(path);
    }
    let frame_writer = if scenario.file.output.save_frames {
        let writer = std::sync::Arc::new(std::sync::Mutex::new(FrameWriter::new(
            &dir.join("frames"),
            scenario.file.output.frames_every,
        )?));
        let w = writer.clone();
        closed_loop = closed_loop.with_frame_sink(Box::new(move |f, _| {
            w.lock().expect("frame writer").push(f)
        }));
        Some(writer)
    } else {
        None
    };
    let result = closed_loop.run(|t, l| {
        bar.set_position((t * 10.0) as u64);
        bar.set_message(match laps {
            Some(n) => format!("{}: t={t:.1} s, lap {l}/{n}", scenario.name),
            None => format!("{}: t={t:.1} s", scenario.name),
        });
    });
    bar.finish_and_clear();
    let result = result?;
    let summary = Summary::new(&scenario, &result);
    // The contact sheet first: the run's report.html embeds it.
    let frames = match frame_writer {
        Some(w) => {
            let sheet = dir.join(rally::report::CONTACT_SHEET);
            Some((w.lock().expect("frame writer").finish(&sheet)?, sheet))
        }
        None => None,
    };
    write_run(&dir, &scenario, &result, &summary)?;
    if let Some((n, sheet)) = frames {
        println!(
            "  {n} camera frames in {}, contact sheet {}",
            dir.join("frames").display(),
            sheet.display()
        );
    }
    print_summary(&summary, &dir);
    if let Some(r) = &result.record {
        let c = &summary.compute;
        let stage = rally::runner::Stage::Record;
        let ms = c.stage_ms.get(&stage).copied().unwrap_or(0.0)
            * c.stage_calls.get(&stage).copied().unwrap_or(0) as f64;
        let sim = result.sim_time_s.max(1e-9);
        println!(
            "  recorded {} messages, {:.1} MB ({:.0} kB per simulated second, {:.1} ms of the loop's time per simulated second) into {}",
            r.messages,
            r.bytes as f64 / 1e6,
            r.bytes as f64 / 1e3 / sim,
            ms / sim,
            dir.join("run.mcap").display()
        );
    }
    Ok(if summary.passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn suite_cli(
    dir: &Path,
    out: Option<PathBuf>,
    parallel: Parallel,
) -> anyhow::Result<rally::suite::SuiteReport> {
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "suite".into());
    let out = out.unwrap_or_else(|| PathBuf::from("results").join(format!("suite-{name}")));
    let Parallel { jobs, quiet } = parallel;
    let jobs = jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let bar = progress_bar(0, quiet, "{spinner} suite {msg} [{bar:40}] {pos}/{len} runs, {elapsed_precise} elapsed, about {eta} left");
    bar.set_message(name.clone());
    let report = rally::suite::run_suite(dir, &out, jobs, &|n| bar.set_length(n as u64), &|| {
        bar.inc(1)
    });
    bar.finish_and_clear();
    let report = report?;
    let md = rally::suite::report_markdown(&report);
    write_atomic(&out.join("report.md"), md.as_bytes())?;
    write_atomic(
        &out.join("junit.xml"),
        rally::suite::junit_xml(&report).as_bytes(),
    )?;
    write_atomic(
        &out.join("suite.json"),
        &serde_json::to_vec_pretty(&report)?,
    )?;
    write_atomic(
        &out.join("report.html"),
        rally::suite::report_html(&report, &out).as_bytes(),
    )?;
    print!("{md}");
    println!(
        "\nwrote report.md, junit.xml, suite.json and report.html in {}",
        out.display()
    );
    Ok(report)
}

fn run_sweep_command(
    file: &Path,
    shard: Option<rally::sweep::Shard>,
    jobs: Option<usize>,
    out: Option<PathBuf>,
    quiet: bool,
    fail_on_failed_runs: bool,
) -> anyhow::Result<ExitCode> {
    let sweep = rally::sweep::Sweep::load(file)?;
    let shard = shard.unwrap_or(rally::sweep::Shard::ALL);
    let dir = sweep.dir(out.as_deref());
    let jobs = jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let mine = sweep
        .points
        .iter()
        .filter(|p| shard.contains(p.index))
        .count();
    let bar = progress_bar(
        mine as u64,
        quiet,
        "{spinner} {msg} [{bar:40}] {pos}/{len} runs, {elapsed_precise} elapsed, about {eta} left",
    );
    bar.set_message(format!(
        "sweep {} (shard {}/{})",
        sweep.name, shard.index, shard.count
    ));
    let progress = rally::sweep::run_sweep(&sweep, &dir, shard, jobs, &|r| {
        bar.inc(1);
        let line = format!(
            "  {} {:?} seed {}: error {:.3} m, laps {}, crashes {}",
            r.id,
            r.values
                .iter()
                .map(rally::sweep::yaml_scalar)
                .collect::<Vec<_>>(),
            r.seed,
            r.metrics.position_error_mean_m,
            r.metrics.laps_completed,
            r.metrics.crashes
        );
        // Without a terminal (a batch job's log) the bar is hidden and prints nothing: the
        // line per finished run still belongs in the log.
        if bar.is_hidden() && !quiet {
            println!("{line}");
        } else {
            bar.println(line);
        }
    });
    bar.finish_and_clear();
    let progress = progress?;
    println!(
        "sweep {}: {} runs in this shard, {} already done, {} run now; records in {}",
        sweep.name,
        progress.in_shard,
        progress.skipped,
        progress.ran,
        dir.join("runs").display()
    );
    let records = rally::sweep::load_records(&dir)?;
    // Failing runs are data in a sweep: say how many and which, and fail only when asked.
    let failed: Vec<&rally::sweep::RunRecord> = records
        .iter()
        .filter(|r| !r.metrics.passed && shard.contains(r.index))
        .collect();
    let complete = records.len() >= sweep.points.len();
    if shard == rally::sweep::Shard::ALL || complete {
        rally::sweep::write_reports(&dir, &records)?;
        print!(
            "{}",
            std::fs::read_to_string(dir.join("table.md")).unwrap_or_default()
        );
        println!(
            "wrote results.csv, results.json, table.md, plots and report.html in {}",
            dir.display()
        );
    } else {
        println!(
            "{} of {} runs of the grid are here; combine the shards with `rally merge`",
            records.len(),
            sweep.points.len()
        );
    }
    if failed.is_empty() {
        println!("every run of this shard passed its assertions");
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{} of {} runs of this shard failed their assertions:",
        failed.len(),
        progress.in_shard
    );
    for r in &failed {
        let values: Vec<String> = r.values.iter().map(rally::sweep::yaml_scalar).collect();
        println!(
            "  {} [{}] seed {}: {}",
            r.id,
            values.join(", "),
            r.seed,
            if r.metrics.failed.is_empty() {
                "failed".to_string()
            } else {
                r.metrics.failed.join("; ")
            }
        );
    }
    Ok(if fail_on_failed_runs {
        println!(
            "sweep FAILED: --fail-on-failed-runs and {} failing runs",
            failed.len()
        );
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// `rally run` of a scenario with `seeds: N`: every seed in parallel, each written to
/// `seed-<s>/`, the statistics and over-seeds assertions to `summary.json`.
fn run_repeated(
    scenario: &Scenario,
    out: Option<PathBuf>,
    quiet: bool,
) -> anyhow::Result<ExitCode> {
    let dir = out
        .unwrap_or_else(|| scenario.file.output.dir.clone())
        .join(&scenario.name);
    let n = scenario.file.seeds.unwrap_or(1) as u64;
    let bar = progress_bar(
        n,
        quiet,
        "{spinner} {msg} [{bar:40}] {pos}/{len} seeds, about {eta} left",
    );
    bar.set_message(scenario.name.clone());
    let t0 = std::time::Instant::now();
    let jobs = rally::runner::run_threads();
    let runs = rally::suite::run_seeds(scenario, &dir, jobs, &|| bar.inc(1));
    bar.finish_and_clear();
    let runs = runs?;
    for r in &runs {
        let d = dir.join(format!("seed-{}", r.scenario.file.seed));
        write_run(&d, &r.scenario, &r.result, &r.summary)?;
        print_summary(&r.summary, &d);
    }
    let report = rally::suite::ScenarioReport::of(scenario, &runs, t0.elapsed().as_secs_f64());
    write_atomic(
        &dir.join("summary.json"),
        &serde_json::to_vec_pretty(&report)?,
    )?;
    let st = &report.stats;
    println!(
        "{} over {} seeds: {}; crash rate {:.2} [{:.2}, {:.2}], lap time mean {} s, sd {} s, p10/p50/p90 {} / {} / {} s",
        report.scenario,
        st.runs,
        if report.passed { "PASS" } else { "FAIL" },
        st.crash_rate,
        st.crash_rate_ci[0],
        st.crash_rate_ci[1],
        fmt_opt(st.lap_time_mean_s),
        fmt_opt(st.lap_time_sd_s),
        fmt_opt(st.lap_time_p10_s),
        fmt_opt(st.lap_time_p50_s),
        fmt_opt(st.lap_time_p90_s)
    );
    print_assertions(&report.assertions);
    Ok(if report.passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// A replay setting: its label and scenario.
struct ReplaySetting {
    label: String,
    /// None: the recording's own scenario, with these field settings.
    scenario: Option<Scenario>,
    sets: Vec<(String, String)>,
}

fn parse_variant(v: &str) -> anyhow::Result<ReplaySetting> {
    let (label, fields) = v.split_once(':').ok_or_else(|| {
        anyhow::anyhow!("--variant `{v}`: write LABEL:FIELD=VALUE[,FIELD=VALUE...]")
    })?;
    let sets = fields
        .split(',')
        .map(|kv| {
            kv.split_once('=')
                .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                .ok_or_else(|| anyhow::anyhow!("--variant `{v}`: `{kv}` is not FIELD=VALUE"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(ReplaySetting {
        label: label.to_string(),
        scenario: None,
        sets,
    })
}

fn replay_cli(
    paths: &[PathBuf],
    scenarios: &[PathBuf],
    variants: &[String],
    no_recorded: bool,
    out: Option<PathBuf>,
) -> anyhow::Result<ExitCode> {
    use rally::record::{recorded_scenario, recordings_under, replay, Recording};
    let mut files = Vec::new();
    for p in paths {
        files.extend(recordings_under(p)?);
    }
    let mut settings = Vec::new();
    if !no_recorded {
        settings.push(ReplaySetting {
            label: "recorded".into(),
            scenario: None,
            sets: Vec::new(),
        });
    }
    for p in scenarios {
        settings.push(ReplaySetting {
            label: p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| p.display().to_string()),
            scenario: Some(Scenario::load(p)?),
            sets: Vec::new(),
        });
    }
    for v in variants {
        settings.push(parse_variant(v)?);
    }
    if settings.is_empty() {
        anyhow::bail!("nothing to replay with: --no-recorded without --scenario or --variant");
    }
    let mut results = Vec::new();
    for file in &files {
        let rec = Recording::open(file)?;
        // The closed-loop run's wall time, from its summary beside the recording.
        let run_wall = file
            .parent()
            .map(|d| d.join("summary.json"))
            .and_then(|p| std::fs::read(p).ok())
            .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
            .and_then(|v| v.pointer("/compute/wall_s").and_then(|w| w.as_f64()));
        for s in &settings {
            let scenario = match &s.scenario {
                Some(sc) => sc.clone(),
                None => recorded_scenario(&rec, &s.sets)?,
            };
            let r = replay(&rec, &scenario, &s.label)?;
            println!(
                "{} x {}: position error mean {:.3} m, p95 {:.3} m, max {:.3} m, {:?}; {} of {} estimates identical to the recording; {:.1} s simulated in {:.1} s{}",
                r.setting,
                r.recording,
                r.position_error_mean_m,
                r.position_error_p95_m,
                r.position_error_max_m,
                r.outcome,
                r.identical,
                r.estimates,
                r.sim_time_s,
                r.wall_s,
                run_wall
                    .map(|w| format!(" (the closed-loop run: {w:.1} s)"))
                    .unwrap_or_default()
            );
            results.push((file.display().to_string(), run_wall, r));
        }
    }
    let table = replay_table(&settings, &files, &results);
    println!("\n{table}");
    if let Some(dir) = out {
        std::fs::create_dir_all(&dir)?;
        let json: Vec<serde_json::Value> = results
            .iter()
            .map(|(file, run_wall, r)| {
                let mut v = serde_json::to_value(r).expect("a result serialises");
                v["file"] = serde_json::json!(file);
                v["closed_loop_wall_s"] = serde_json::json!(run_wall);
                v
            })
            .collect();
        write_atomic(&dir.join("replay.json"), &serde_json::to_vec_pretty(&json)?)?;
        write_atomic(&dir.join("replay.md"), table.as_bytes())?;
        println!(
            "wrote {} and {}",
            dir.join("replay.json").display(),
            dir.join("replay.md").display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The paper-style table: a row per setting, a column per recording, each cell the position
/// error mean / p95 (m) and whether the filter lost the car.
fn replay_table(
    settings: &[ReplaySetting],
    files: &[PathBuf],
    results: &[(String, Option<f64>, rally::record::ReplayResult)],
) -> String {
    let mut t = String::from("| setting |");
    let names: Vec<String> = files
        .iter()
        .map(|f| {
            f.parent()
                .and_then(|d| d.file_name())
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| f.display().to_string())
        })
        .collect();
    for n in &names {
        t.push_str(&format!(" {n} |"));
    }
    t.push_str(" mean over recordings | replay wall s |\n|---|");
    t.push_str(&"---|".repeat(names.len() + 2));
    t.push('\n');
    for s in settings {
        t.push_str(&format!("| {} |", s.label));
        let mine: Vec<&rally::record::ReplayResult> = results
            .iter()
            .filter(|(_, _, r)| r.setting == s.label)
            .map(|(_, _, r)| r)
            .collect();
        for r in &mine {
            let lost = match r.outcome {
                rally::scoring_errors::EstimatorOutcome::Tracked => "",
                rally::scoring_errors::EstimatorOutcome::Lost => ", lost",
                rally::scoring_errors::EstimatorOutcome::FailedToInitialise => ", no init",
            };
            t.push_str(&format!(
                " {:.3} / {:.3}{lost} |",
                r.position_error_mean_m, r.position_error_p95_m
            ));
        }
        let n = mine.len().max(1) as f64;
        let mean: f64 = mine.iter().map(|r| r.position_error_mean_m).sum::<f64>() / n;
        let wall: f64 = mine.iter().map(|r| r.wall_s).sum();
        t.push_str(&format!(" {mean:.3} | {wall:.1} |\n"));
    }
    t
}

fn print_assertions(assertions: &[rally::assertions::AssertionResult]) {
    for a in assertions {
        println!(
            "  assert {} {}: measured {} -> {}",
            a.name,
            a.bound,
            fmt_opt(a.measured),
            if a.passed { "ok" } else { "FAILED" }
        );
    }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.2}")).unwrap_or_else(|| "-".into())
}

/// A progress bar of `len` steps in `template` (hidden when `quiet`).
fn progress_bar(len: u64, quiet: bool, template: &str) -> ProgressBar {
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(len)
    };
    bar.set_style(
        ProgressStyle::with_template(template)
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar
}

fn print_summary(s: &Summary, dir: &Path) {
    let laps: Vec<String> = s.lap_times_s.iter().map(|t| format!("{t:.2}")).collect();
    println!(
        "{} on {} ({:?}, seed {}): {:?}, {}",
        s.scenario,
        s.track,
        s.direction,
        s.seed,
        s.outcome,
        if s.passed { "PASS" } else { "FAIL" }
    );
    println!(
        "  laps {} [{}] s, best {}",
        s.laps_completed,
        laps.join(", "),
        s.best_lap_s
            .map(|b| format!("{b:.2} s"))
            .unwrap_or_else(|| "-".into())
    );
    println!(
        "  speed top {:.2} m/s, mean {:.2} m/s; max body slip {:.1} deg",
        s.top_speed_mps, s.mean_speed_mps, s.max_body_slip_deg
    );
    if s.estimation != rally::scenario::EstimationMode::GroundTruth {
        let (p, h) = (&s.position_error_m, &s.heading_error_deg);
        println!(
            "  estimator {:?} ({:?}): position error mean {:.3} m, p95 {:.3} m, max {:.3} m; heading mean {:.2} deg, max {:.2} deg",
            s.estimation, s.estimator_outcome, p.mean, p.p95, p.max, h.mean, h.max
        );
    }
    for e in &s.stalls {
        println!(
            "  stalled at {:.1} s (standing since {:.1} s) at s = {:.1} m, lateral {:.2} m, ({:.2}, {:.2}), {:.2} m/s; commands steering {:.2}, throttle {:.2}",
            e.time_s, e.since_s, e.s_m, e.lateral_m, e.x_m, e.y_m, e.speed_mps, e.steering, e.throttle
        );
    }
    for c in &s.crashes {
        println!(
            "  crash {:?} at t={:.2} s, s={:.1} m, lateral {:.2} m, {:.1} m/s",
            c.kind, c.time_s, c.s_m, c.lateral_m, c.speed_mps
        );
    }
    let stages: Vec<String> = s
        .compute
        .stage_ms
        .iter()
        .map(|(k, v)| format!("{k:?} {v:.3}"))
        .collect();
    println!(
        "  {:.1} s simulated in {:.1} s wall: real-time factor {:.2}; ms per call: {}",
        s.sim_time_s,
        s.compute.wall_s,
        s.compute.real_time_factor,
        stages.join(", ")
    );
    print_assertions(&s.assertions);
    for f in &s.faults {
        println!(
            "  fault {} from {:.2} s to {} s, estimate back within bounds after {} s",
            f.name,
            f.start_s,
            fmt_opt(f.end_s),
            fmt_opt(f.recovered_after_s)
        );
    }
    println!("  results in {}", dir.display());
}

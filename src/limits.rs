//! Upper bounds on every size that an input file or a command-line argument decides, checked
//! before anything is allocated so that a typo (`seeds: 4000000000`) is a located error, never
//! an aborted process. Each is far beyond any real use; `scenarios/README.md` lists them with
//! their fields.

/// Seeds of one scenario (`seeds:`) or of one sweep (`seeds:` count or list).
pub const MAX_SEEDS: u64 = 10_000;
/// Laps of one run (`laps:`).
pub const MAX_LAPS: u32 = 1_000;
/// Simulated time of one run, s (`duration_s:`, and the limit that `laps:` implies, 60 s a lap,
/// when no `duration_s` is given).
pub const MAX_DURATION_S: f64 = 3_600.0;
/// Rows of one run's trace (`output.trace_hz` times the run's duration).
pub const MAX_TRACE_ROWS: f64 = 2_000_000.0;
/// Camera frames one run saves (`output.save_frames`: the camera rate times the duration over
/// `output.frames_every`).
pub const MAX_SAVED_FRAMES: f64 = 100_000.0;
/// Runs of one sweep: grid points times seeds.
pub const MAX_SWEEP_RUNS: u64 = 100_000;
/// Runs of one dataset (`rally dataset --runs`).
pub const MAX_DATASET_RUNS: usize = 10_000;
/// Simulated seconds of one dataset run (`rally dataset --seconds`).
pub const MAX_DATASET_SECONDS: f64 = 3_600.0;

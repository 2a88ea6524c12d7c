//! How many threads a run's parallel work uses: each of its two pools (the controller's
//! rollouts, the filter's image update) gets this many.

use std::sync::atomic::{AtomicUsize, Ordering};

/// The process-wide default, 0 until set: all cores.
static RUN_THREADS: AtomicUsize = AtomicUsize::new(0);

/// Sets the threads of every run started from now on that does not choose its own (the
/// `--threads` option). Results never depend on it.
pub fn set_run_threads(threads: usize) {
    RUN_THREADS.store(threads, Ordering::Relaxed);
}

/// The threads a run uses when it does not choose: the value set, else the machine's cores.
pub fn run_threads() -> usize {
    match RUN_THREADS.load(Ordering::Relaxed) {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
}

/// The threads each run gets when `jobs` runs share the machine: the value set (`--threads`),
/// else the machine's cores divided among the runs (at least one). Runs that each took every
/// core would oversubscribe it: with two runs on two cores, each with two threads of parallel
/// work and its planner and camera threads, the pair ran at half the throughput of one run at a
/// time.
pub fn threads_per_run(jobs: usize) -> usize {
    match RUN_THREADS.load(Ordering::Relaxed) {
        0 => (run_threads() / jobs.max(1)).max(1),
        n => n,
    }
}

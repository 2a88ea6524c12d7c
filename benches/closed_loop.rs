//! The default vision scenario's loop (camera, ED-R-S, the particle filter and MPPI on gtarf)
//! for a stretch of simulated time, pipelined and sequential: the real-time factor and each
//! stage's wall milliseconds per simulated second, and how many of the cores it kept busy.
//!
//! `cargo bench --bench closed_loop` (20 simulated seconds each way; `RALLY_BENCH_SECONDS`
//! changes it, `RALLY_BENCH_THREADS` the run's threads).
use rally::runner::{ClosedLoop, Stage};
use rally::scenario::Scenario;
use std::path::Path;

fn main() {
    // As the binary does: llvmpipe renders on the calling thread unless told otherwise.
    if std::env::var_os("LP_NUM_THREADS").is_none() {
        std::env::set_var("LP_NUM_THREADS", "0");
    }
    let seconds: f64 = std::env::var("RALLY_BENCH_SECONDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20.0);
    let threads = std::env::var("RALLY_BENCH_THREADS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(rally::runner::run_threads);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let base = root.join("scenarios/gtarf-6ms-pf-edrs.yaml");
    println!(
        "closed loop: {} for {seconds} simulated s, {threads} threads, LP_NUM_THREADS={}, \
         vector set {:?}, image update with gathers: {}",
        base.display(),
        std::env::var("LP_NUM_THREADS").unwrap_or_default(),
        stack::simd::VectorIsa::current(),
        stack::pf::gather_is_faster(),
    );
    println!(
        "| loop | real-time factor | wall ms per sim s | camera | perceive | estimate | plan | physics | rest | cores busy |"
    );
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for pipelined in [true, false] {
        let text = format!(
            "extends: {}\nlaps: null\nduration_s: {seconds}\noutput: {{ trace: false, plot: false }}\nexecution: {{ pipelined: {pipelined} }}\n",
            base.display()
        );
        let scenario = Scenario::from_yaml_str(&text, &root.join("scenarios/bench.yaml"))
            .expect("the default scenario loads");
        let run = ClosedLoop::new(&scenario)
            .expect("the loop builds")
            .with_threads(threads);
        let cpu0 = process_cpu_s();
        let r = run.run(|_, _| {}).expect("the loop runs");
        // How much of the machine the loop kept busy: CPU time of every thread (the run's
        // pools included, which end with it) over the run's wall time.
        let cores_busy = match (cpu0, process_cpu_s()) {
            (Some(a), Some(b)) => format!("{:.2}", (b - a) / r.wall_s),
            _ => "n/a".to_string(),
        };
        let per_s = |s: Stage| {
            let ms = r.timer.mean_ms().get(&s).copied().unwrap_or(0.0);
            let n = r.timer.calls().get(&s).copied().unwrap_or(0) as f64;
            ms * n / r.sim_time_s
        };
        let wall = r.wall_s * 1e3 / r.sim_time_s;
        let staged: f64 = [
            Stage::Camera,
            Stage::Perceive,
            Stage::Estimate,
            Stage::Plan,
            Stage::Physics,
        ]
        .iter()
        .map(|s| per_s(*s))
        .sum();
        println!(
            "| {} | {:.2} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {cores_busy} |",
            if pipelined { "pipelined" } else { "sequential" },
            r.sim_time_s / r.wall_s,
            wall,
            per_s(Stage::Camera),
            per_s(Stage::Perceive),
            per_s(Stage::Estimate),
            per_s(Stage::Plan),
            per_s(Stage::Physics),
            // Pipelined, the stages overlap: their sum exceeds the wall time.
            (wall - staged).max(0.0),
        );
    }
}

/// User plus system CPU time of this process so far, every thread's (those that have ended
/// too), s; None where /proc is not there. /proc/self/stat counts in clock ticks of USER_HZ,
/// which is 100 on Linux.
fn process_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The command name (field 2) may hold spaces: count fields after its closing parenthesis,
    // where field 3 (the state) comes first, so utime (14) and stime (15) are at 11 and 12.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i)?.parse::<f64>().ok();
    Some((ticks(11)? + ticks(12)?) / 100.0)
}

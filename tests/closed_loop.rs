//! Short closed loops on the oval: MPPI on the true state completes laps without crashing, in
//! both directions, and the result does not depend on the thread count.
use rally::runner::Outcome;
use rally::scenario::Scenario;

use crate::common;

fn scenario(extra: &str) -> Scenario {
    common::scenario_on("oval", 3, extra)
}

#[test]
fn mppi_on_the_true_state_laps_the_oval_counter_clockwise() {
    let s = scenario("laps: 2\ndirection: counter_clockwise\n");
    let r = common::run_completed(&s);
    assert_eq!(r.scores.laps_completed, 2);
    assert!(r.scores.crashes.is_empty());
    for t in &r.scores.lap_times_s {
        // 69 m at a 5 m/s target: about 14-16 s; anything near that means the laps are real.
        assert!((10.0..25.0).contains(t), "lap time {t}");
    }
}

#[test]
fn mppi_on_the_true_state_laps_the_oval_clockwise() {
    let s = scenario("laps: 1\ndirection: clockwise\n");
    let r = common::run_completed(&s);
    assert_eq!(r.scores.laps_completed, 1);
    assert!(
        r.scores.progress_m > 69.0,
        "net progress {}",
        r.scores.progress_m
    );
}

#[test]
fn a_run_that_cannot_finish_times_out_and_fails() {
    let s = scenario("laps: 3\nduration_s: 4\n");
    let r = common::run(&s);
    assert_eq!(r.outcome, Outcome::TimedOut);
    assert!(r.scores.laps_completed < 3);
}

/// Everything of a run that must not depend on the machine: the summary without `compute`,
/// and the trace.
fn deterministic_bytes(threads: usize, extra: &str) -> (String, Vec<u8>) {
    let s = scenario(&format!("duration_s: 6\n{extra}"));
    let r = common::run_with_threads(&s, threads);
    common::deterministic_bytes(&s, &r)
}

#[test]
fn results_are_byte_identical_for_one_and_two_threads() {
    let (a_json, a_trace) = deterministic_bytes(1, "");
    let (b_json, b_trace) = deterministic_bytes(2, "");
    assert!(a_trace.len() > 1000);
    assert_eq!(a_json, b_json);
    assert!(a_trace == b_trace, "traces differ between 1 and 2 threads");
}

#[test]
fn correlated_exploration_is_byte_identical_for_one_and_two_threads_and_takes_effect() {
    let smooth = "controller: { mppi: { noise_correlation_s: 0.1 } }\n";
    let (a_json, a_trace) = deterministic_bytes(1, smooth);
    let (b_json, b_trace) = deterministic_bytes(2, smooth);
    assert_eq!(a_json, b_json);
    assert!(a_trace == b_trace, "traces differ between 1 and 2 threads");
    let (_, white_trace) = deterministic_bytes(2, "");
    assert!(
        a_trace != white_trace,
        "correlated noise drove exactly as white noise"
    );
}

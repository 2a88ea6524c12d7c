//! Recovery from a standstill anywhere on the surface: started at rest on a grid of poses across
//! the track (lateral offsets of 0.8 of the half-width both sides and the centre, heading errors of
//! 60 deg both ways and none), the car in race mode on the true state drives off and completes a
//! lap, on gtarf and on the oval, with no crash and no stall.
//!
//! Before the planning model's low-speed fix, the reverse and the recovery
//! (`controller.recovery`), three of the nine gtarf poses stalled and one ended stuck.

use rally::runner::{ClosedLoop, Outcome};
use rally::scenario::Scenario;
use rayon::prelude::*;
use std::path::Path;

/// Lateral offsets as shares of the half-width, and heading errors, deg.
const LATERAL: [f64; 3] = [-0.8, 0.0, 0.8];
const HEADING: [f64; 3] = [-60.0, 0.0, 60.0];

/// Runs every pose of the grid on `base` (a scenario in scenarios/); the failures, described.
/// The poses run side by side, one thread each (results do not depend on the thread count).
fn failures_on(base: &str) -> Vec<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/standstill-grid.yaml");
    let poses: Vec<(f64, f64)> = LATERAL
        .iter()
        .flat_map(|&lateral| HEADING.iter().map(move |&heading| (lateral, heading)))
        .collect();
    poses
        .par_iter()
        .filter_map(|&(lateral, heading)| {
            // Just behind the line, so that one lap is one lap of driving; 90 s is three times
            // the slowest lap.
            let text = format!(
                "extends: {base}\nlaps: 1\nduration_s: 90\n\
                 start: {{ offset_m: -3, lateral_fraction: {lateral}, heading_deg: {heading} }}\n\
                 output: {{ trace: false, plot: false }}\n"
            );
            let scenario = Scenario::from_yaml_str(&text, &path).expect("the grid scenario loads");
            let run = ClosedLoop::new(&scenario)
                .expect("the loop builds")
                .with_threads(1)
                .run(|_, _| {})
                .expect("the loop runs");
            let ok = run.outcome == Outcome::Completed
                && run.scores.laps_completed >= 1
                && run.scores.crashes.is_empty()
                && run.stalls.is_empty();
            (!ok).then(|| {
                format!(
                    "{base} lateral {lateral} heading {heading}: {:?}, {} laps, crashes {:?}, stalls {:?}, recoveries {:?}",
                    run.outcome, run.scores.laps_completed, run.scores.crashes, run.stalls, run.recoveries
                )
            })
        })
        .collect()
}

#[test]
fn from_a_standstill_anywhere_on_gtarf_the_car_drives_off_and_laps() {
    let failures = failures_on("gtarf-race-truth.yaml");
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn from_a_standstill_anywhere_on_the_oval_the_car_drives_off_and_laps() {
    let failures = failures_on("oval-race-truth.yaml");
    assert!(failures.is_empty(), "{failures:#?}");
}

/// A car at rest pointing the wrong way: the paper's cost cannot tell the two ways round the
/// track apart, so without the recovery the car drives off backwards (no headway: stalled); with
/// it, it turns round and laps.
#[test]
fn pointing_the_wrong_way_the_recovery_turns_the_car_round() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/standstill-grid.yaml");
    let run = |recovery: bool| {
        let text = format!(
            "extends: gtarf-race-truth.yaml\nlaps: 1\nduration_s: 90\n\
             start: {{ offset_m: -3, heading_deg: 180 }}\n\
             controller: {{ recovery: {{ enabled: {recovery} }} }}\n\
             output: {{ trace: false, plot: false }}\n"
        );
        let scenario = Scenario::from_yaml_str(&text, &path).unwrap();
        ClosedLoop::new(&scenario).unwrap().run(|_, _| {}).unwrap()
    };
    let with = run(true);
    assert_eq!(with.outcome, Outcome::Completed, "{:?}", with.stalls);
    assert!(!with.recoveries.is_empty());
    let without = run(false);
    assert_eq!(without.outcome, Outcome::Stalled, "{:?}", without.stalls);
    assert!(without.recoveries.is_empty());
}

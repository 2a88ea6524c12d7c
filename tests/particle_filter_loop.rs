//! The particle filter in the closed loop: MPPI drives on its estimate, it tracks
//! the car, and a global initialisation finds the car within a few seconds.

use rally::scenario::Scenario;
use rally::scoring_errors::EstimatorOutcome;

use crate::common;

fn scenario_on(track: &str, extra: &str) -> Scenario {
    common::scenario_on(track, 4, extra)
}

fn scenario(extra: &str) -> Scenario {
    scenario_on("oval", extra)
}

#[test]
fn mppi_on_the_filter_laps_the_oval_and_the_filter_tracks() {
    let s = scenario(
        "laps: 1\nestimation:\n  mode: particle_filter\n  particle_filter:\n    particles: 1600\n",
    );
    let r = common::run_completed(&s);
    assert_eq!(r.errors.outcome(), EstimatorOutcome::Tracked);
    let p = r.errors.position_stats();
    assert!(p.mean < 0.3, "mean position error {:.3} m", p.mean);
}

#[test]
fn global_initialisation_finds_the_car_within_a_few_seconds() {
    // On gtarf: the oval is too symmetric for any filter to tell its two halves apart.
    let s = scenario_on(
        "gtarf",
        "duration_s: 10\nestimation:\n  mode: particle_filter\n  particle_filter:\n    particles: 6400\n    init:\n      mode: global\n",
    );
    let r = common::run(&s);
    let t = r.errors.converged_at().expect("the filter converges");
    assert!(t < 6.0, "converged after {t:.1} s");
    assert_eq!(r.errors.outcome(), EstimatorOutcome::Tracked);
}

#[test]
fn a_blind_filter_is_scored_as_failing_to_initialise() {
    // Every frame dropped and particles over the whole track: nothing can locate the car.
    let s = scenario(
        "duration_s: 12\ncrash_policy: count\nestimation:\n  mode: particle_filter\n  particle_filter:\n    particles: 400\n    init:\n      mode: global\n  perception:\n    oracle:\n      drop_probability: 1.0\n",
    );
    let r = common::run(&s);
    assert_eq!(r.errors.outcome(), EstimatorOutcome::FailedToInitialise);
}

#[test]
fn the_direct_mode_drives_on_the_egocentric_perception_output() {
    // A lap of the oval planned on the perception output alone, close to the centreline.
    let direct = "controller: { planning_map: direct }\nestimation: { mode: particle_filter, particle_filter: { particles: 800 } }\n";
    let s = common::scenario_on("oval", 3, &format!("laps: 1\n{direct}"));
    let r = common::run_completed(&s);
    let half_width = 0.5 * s.track.centreline().min_width();
    let widest = common::widest_lateral(&r);
    assert!(
        widest < 0.5 * half_width,
        "{widest:.2} m off the centreline (half width {half_width:.2} m)"
    );
    // The perception output is what it plans on: zeroed (every cell looks like the centreline),
    // the same controller no longer sees the barriers and leaves the track at the first bend.
    let blind = common::scenario_on(
        "oval",
        3,
        &format!("duration_s: 15\ncrash_policy: count\n{direct}faults:\n  - {{ kind: corrupt_map, mode: zero }}\n"),
    );
    let r = common::run(&blind);
    let widest = common::widest_lateral(&r);
    assert!(
        !r.scores.crashes.is_empty() || widest > half_width,
        "a controller blind to the map stayed on the track ({widest:.2} m off the centreline)"
    );
}

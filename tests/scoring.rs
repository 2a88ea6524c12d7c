//! Lap scoring from the track-progress coordinate: direction checked, no double counts.
use rally::scoring::LapScorer;
use sim::{CrashEvent, CrashKind, TrueState};
use tracks::Track;

fn oval() -> Track {
    Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/oval.yaml")).unwrap()
}

fn at(s: f64) -> TrueState {
    let mut t = TrueState {
        s,
        ..TrueState::default()
    };
    t.state.vx = 5.0;
    t
}

/// Drives `distance` metres from `s0` with sign `sign` in 1 cm steps at 5 m/s; returns the laps.
fn drive(
    scorer: &mut LapScorer,
    len: f64,
    s0: f64,
    sign: f64,
    distance: f64,
    t0: &mut f64,
) -> usize {
    let steps = (distance / 0.01) as usize;
    let mut laps = 0;
    for k in 1..=steps {
        let s = (s0 + sign * k as f64 * 0.01).rem_euclid(len);
        *t0 += 0.002;
        if scorer.update(*t0, &at(s)) {
            laps += 1;
        }
    }
    laps
}

#[test]
fn laps_count_in_the_driving_direction_only() {
    let track = oval();
    let len = track.centreline().length();
    let s0 = track.start_s() - 2.0;
    let mut t = 0.0;
    let mut fwd = LapScorer::new(&track, s0, 1.0);
    assert_eq!(drive(&mut fwd, len, s0, 1.0, 2.5 * len, &mut t), 2);
    let laps = fwd.scores();
    assert_eq!(laps.laps_completed, 2);
    assert!(
        (laps.lap_times_s[0] - len / 5.0).abs() < 0.01,
        "{:?}",
        laps.lap_times_s
    );

    // The same motion scored for the other direction counts nothing.
    let mut t = 0.0;
    let mut rev = LapScorer::new(&track, s0, -1.0);
    assert_eq!(drive(&mut rev, len, s0, 1.0, 2.5 * len, &mut t), 0);
    assert!(rev.progress_m() < 0.0);
}

#[test]
fn rocking_across_the_line_never_double_counts() {
    let track = oval();
    let len = track.centreline().length();
    let line = track.start_s();
    let mut scorer = LapScorer::new(&track, line - 1.0, 1.0);
    let mut t = 0.0;
    // Cross the line, back off, cross again, many times.
    let mut s = line - 1.0;
    for _ in 0..10 {
        drive(&mut scorer, len, s, 1.0, 2.0, &mut t);
        s += 2.0;
        drive(&mut scorer, len, s, -1.0, 2.0, &mut t);
        s -= 2.0;
    }
    assert_eq!(scorer.laps(), 0);
    // One real lap from here counts once.
    assert_eq!(drive(&mut scorer, len, s, 1.0, len + 2.0, &mut t), 1);
}

#[test]
fn a_teleport_is_not_progress() {
    let track = oval();
    let len = track.centreline().length();
    let mut scorer = LapScorer::new(&track, 0.0, 1.0);
    let mut t = 0.0;
    drive(&mut scorer, len, 0.0, 1.0, 5.0, &mut t);
    // Jump 20 m ahead in one step.
    scorer.update(t + 0.01, &at(25.0));
    assert!(
        (scorer.progress_m() - 5.0).abs() < 0.05,
        "progress {}",
        scorer.progress_m()
    );
}

/// A state at progress `s` with body velocities `vx`, `vy`.
fn moving(s: f64, vx: f64, vy: f64) -> TrueState {
    let mut t = TrueState {
        s,
        ..TrueState::default()
    };
    t.state.vx = vx;
    t.state.vy = vy;
    t
}

/// Top and mean speed are over every step, and a scorer fed nothing reports a mean of 0 (not
/// NaN). Body slip counts only above 2 m/s: the 45 degree slip at 1.4 m/s and the 90 degree one
/// at exactly 2 m/s are ignored, so the largest slip is the 18.4 degrees at 3.2 m/s.
#[test]
fn speeds_and_slip_are_scored_over_every_step() {
    let track = oval();
    let mut scorer = LapScorer::new(&track, 10.0, 1.0);
    let empty = scorer.scores();
    assert_eq!(
        (
            empty.top_speed_mps,
            empty.mean_speed_mps,
            empty.max_body_slip_deg
        ),
        (0.0, 0.0, 0.0)
    );
    scorer.update(0.1, &moving(10.0, 1.0, 1.0));
    scorer.update(0.2, &moving(10.0, 0.0, 2.0));
    scorer.update(0.3, &moving(10.0, 3.0, -1.0));
    scorer.update(0.4, &moving(10.0, 6.0, 0.0));
    let s = scorer.scores();
    assert_eq!(s.top_speed_mps, 6.0);
    let mean = (2f64.sqrt() + 2.0 + 10f64.sqrt() + 6.0) / 4.0;
    assert!(
        (s.mean_speed_mps - mean).abs() < 1e-12,
        "{}",
        s.mean_speed_mps
    );
    let slip = (1.0f64 / 3.0).atan().to_degrees();
    assert!(
        (s.max_body_slip_deg - slip).abs() < 1e-9,
        "{}",
        s.max_body_slip_deg
    );
}

/// `lap_position` is the lap being driven, from 1, and the distance past the start line in it:
/// negative before the car first reaches the line, and measured from the line again after every
/// completed lap (two laps here, so that the laps times the length shows).
#[test]
fn lap_position_counts_laps_from_one_and_distance_from_the_line() {
    let track = oval();
    let len = track.centreline().length();
    let s0 = track.start_s() - 2.0;
    let mut scorer = LapScorer::new(&track, s0, 1.0);
    let mut t = 0.0;
    drive(&mut scorer, len, s0, 1.0, 0.5, &mut t);
    let (lap, past) = scorer.lap_position();
    assert_eq!(lap, 1);
    assert!((past + 1.5).abs() < 0.02, "{past}");
    // On to 3 m past the line two laps later.
    assert_eq!(
        drive(&mut scorer, len, s0 + 0.5, 1.0, 2.0 * len + 4.5, &mut t),
        2
    );
    assert_eq!(scorer.laps(), 2);
    let (lap, past) = scorer.lap_position();
    assert_eq!(lap, 3);
    assert!((past - 3.0).abs() < 0.02, "{past}");
}

/// Every recorded crash is in the scores.
#[test]
fn recorded_crashes_are_in_the_scores() {
    let mut scorer = LapScorer::new(&oval(), 0.0, 1.0);
    let crash = CrashEvent {
        kind: CrashKind::Barrier,
        time_s: 1.5,
        s_m: 3.0,
        lateral_m: 1.2,
        x_m: 4.0,
        y_m: -2.0,
        speed_mps: 4.0,
    };
    scorer.crash(crash);
    assert_eq!(scorer.scores().crashes, vec![crash]);
}

/// A car at a standstill with laps to drive is stalled after `stall.after_s`, whatever the
/// commands: the run ends `stalled` under `crash_policy: end` (not a crash, not a time-out), and
/// goes on with the stall counted under `count`.
#[test]
fn a_car_at_a_standstill_with_laps_to_drive_is_stalled() {
    let load = |extra: &str| {
        let text = format!(
            "track: ../tracks/oval.yaml\nseed: 1\nlaps: 1\nduration_s: 12\nobjective: {{ target_speed_mps: 0.05 }}\noutput: {{ plot: false }}\nstall: {{ after_s: 3.0, speed_mps: 0.5 }}\n{extra}"
        );
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test.yaml");
        rally::scenario::Scenario::from_yaml_str(&text, &path).unwrap()
    };
    let run = |s: &rally::scenario::Scenario| {
        rally::runner::ClosedLoop::new(s)
            .unwrap()
            .run(|_, _| {})
            .unwrap()
    };
    let ended = run(&load(""));
    assert_eq!(ended.outcome, rally::runner::Outcome::Stalled);
    assert!(
        ended.scores.crashes.is_empty(),
        "{:?}",
        ended.scores.crashes
    );
    assert_eq!(ended.stalls.len(), 1);
    let e = ended.stalls[0];
    assert!(
        e.speed_mps < 0.5 && (e.time_s - e.since_s - 3.0).abs() < 0.01,
        "{e:?}"
    );
    assert!((ended.sim_time_s - e.time_s).abs() < 0.01);
    let counted = run(&load("crash_policy: count\n"));
    assert_eq!(counted.outcome, rally::runner::Outcome::TimedOut);
    assert_eq!(counted.stalls.len(), 1, "one stall per standstill");
    let summary = rally::report::Summary::new(&load(""), &ended);
    assert!(!summary.passed);
    assert_eq!(summary.stalls.len(), 1);
}

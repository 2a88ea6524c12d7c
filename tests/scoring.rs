//! Lap scoring from the track-progress coordinate: direction checked, no double counts.
use rally::scoring::LapScorer;
use sim::TrueState;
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

//! The paper's running cost where the car starts: beyond the crash threshold, and with the
//! recovery's heading term.
use stack::cost::MapView;
use stack::{
    AlignObjective, Cost, CostWeights, ModelControl, ModelState, PaperCost, SpeedObjective,
};
use tracks::{GlobalCostMap, Track};

fn gtarf() -> Track {
    Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../tracks/gtarf.yaml")).unwrap()
}

/// The paper's cost with its default weights on gtarf's map, for the 100-step horizon.
fn cost_on_gtarf(objective: SpeedObjective) -> PaperCost {
    let map = GlobalCostMap::from_track(&gtarf());
    PaperCost::new(MapView::new(&map), CostWeights::default(), objective, 100)
}

/// A state at rest on gtarf's start straight (heading +x), `lateral` m left of the centreline.
fn on_straight(lateral: f32, yaw: f32) -> ModelState {
    ModelState {
        x: 10.0,
        y: lateral,
        yaw,
        ..Default::default()
    }
}

#[test]
fn a_car_at_rest_beyond_the_crash_threshold_is_judged_crashed_only_for_going_further_out() {
    let mut cost = cost_on_gtarf(SpeedObjective::Target(6.0));
    let u = ModelControl::default();
    // Half-width 2.1 m there: 0.8 of it is 1.68 m, beyond the 0.65 threshold.
    let at = on_straight(1.68, 0.0);
    let further = on_straight(1.9, 0.0);
    let inside = on_straight(1.2, 0.0);
    let crash = CostWeights::default().crash;
    // The paper's indicator: every state past the threshold is a crash.
    assert!(cost.running(&at, u, 0) > crash);
    cost.start(&at);
    assert!(
        cost.running(&at, u, 0) < crash,
        "where it starts is no crash"
    );
    assert!(cost.running(&further, u, 0) > crash, "further out is");
    assert!(cost.running(&inside, u, 0) < crash);
    // A start inside the threshold leaves the paper's indicator as it was.
    cost.start(&inside);
    assert!(cost.running(&at, u, 0) > crash);
    // So does a start beyond it at speed: a moving car can return inside at once.
    cost.start(&ModelState { vx: 5.0, ..at });
    assert!(cost.running(&at, u, 0) > crash);
}

#[test]
fn the_heading_term_rises_with_the_error_from_its_heading() {
    let mut cost = cost_on_gtarf(SpeedObjective::Race(25.0));
    let at = |cost: &PaperCost, deg: f32| {
        cost.running(
            &on_straight(0.0, deg.to_radians()),
            ModelControl::default(),
            0,
        )
    };
    let plain = [at(&cost, 0.0), at(&cost, 90.0)];
    cost.set_align(Some(AlignObjective {
        heading: 0.0,
        weight: 400.0,
    }));
    // Within the polynomial cosine's error (about 1e-5) times the weight.
    assert!(
        (at(&cost, 0.0) - plain[0]).abs() < 1e-2,
        "aligned: nothing added"
    );
    assert!(
        (at(&cost, 90.0) - plain[1] - 200.0).abs() < 0.5,
        "90 deg: half the weight"
    );
    let (a, b, c) = (at(&cost, 30.0), at(&cost, 60.0), at(&cost, 120.0));
    assert!(a < b && b < c, "{a} {b} {c}");
    cost.set_align(None);
    assert_eq!(at(&cost, 90.0).to_bits(), plain[1].to_bits());
}

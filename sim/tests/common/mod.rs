//! Test tracks built in code.
use std::sync::Arc;
use tracks::{BarrierSpec, Direction, StartSpec, TerrainSpec, Track, TrackFile};

/// A flat circular track of centreline radius `radius` and `width`, counter-clockwise.
pub fn circle_track(radius: f64, width: f64) -> Arc<Track> {
    let n = 48;
    let centreline = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            vec![radius * a.cos(), radius * a.sin()]
        })
        .collect();
    let file = TrackFile {
        name: "circle".into(),
        description: String::new(),
        centreline,
        width,
        friction: 0.9,
        patches: vec![],
        barrier: BarrierSpec {
            height: 0.5,
            offset: 0.3,
            thickness: 0.2,
        },
        start: StartSpec { s: 0.0 },
        nominal_direction: Direction::CounterClockwise,
        terrain: TerrainSpec::default(),
        map_px_per_m: 5.0,
    };
    Arc::new(Track::from_file(file, std::path::Path::new("circle.yaml"), "").unwrap())
}

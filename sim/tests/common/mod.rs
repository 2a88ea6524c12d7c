//! Test tracks built in code.
use std::sync::Arc;
use tracks::{CircleSpec, Track, TrackFile};

/// A flat circular track of centreline radius `radius` and `width`, counter-clockwise.
pub fn circle_track(radius: f64, width: f64) -> Arc<Track> {
    let spec = CircleSpec {
        radius,
        width,
        points: 48,
        barrier_offset: 0.3,
    };
    let file = TrackFile::circle("circle", "", spec);
    Arc::new(Track::from_file(file, std::path::Path::new("circle.yaml"), "").unwrap())
}

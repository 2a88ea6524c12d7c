use serde::{Deserialize, Serialize};

/// A track file exactly as written in YAML (the "low" form; [`crate::Track`] is the validated,
/// resolved form). Every field is documented in `tracks/README.md`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackFile {
    /// Short name, used in results paths.
    pub name: String,
    /// Free text for people.
    #[serde(default)]
    pub description: String,
    /// Control points of the closed centreline, in order of the track's forward direction:
    /// `[x, y]` in metres, or `[x, y, width]` to set the width at that point. At most
    /// [`crate::MAX_CONTROL_POINTS`] of them, spanning at most [`crate::MAX_EXTENT_M`], for a
    /// centreline of at most [`crate::MAX_LENGTH_M`].
    pub centreline: Vec<Vec<f64>>,
    /// Track width in metres where a control point does not give its own.
    pub width: f64,
    /// Tyre-ground friction coefficient of the track surface.
    pub friction: f64,
    /// Stretches of track with another friction (mud, gravel).
    #[serde(default)]
    pub patches: Vec<FrictionPatch>,
    /// The barriers along both edges.
    pub barrier: BarrierSpec,
    /// The start/finish line.
    pub start: StartSpec,
    /// The direction the track is normally driven: `counter_clockwise` or `clockwise`.
    pub nominal_direction: crate::Direction,
    /// Gentle bumps of the ground.
    #[serde(default)]
    pub terrain: TerrainSpec,
    /// Resolution of the global schematic cost map, pixels per metre: 1 to 100, and low enough
    /// that the map holds at most [`crate::MAX_COSTMAP_CELLS`] cells.
    #[serde(default = "default_map_resolution")]
    pub map_px_per_m: f64,
}

fn default_map_resolution() -> f64 {
    10.0
}

/// A stretch of track, by track progress, with its own surface friction.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionPatch {
    /// Name for people and reports (for example `mud`).
    pub name: String,
    /// Start, metres of track progress in the forward direction.
    pub from_s: f64,
    /// End, metres of track progress (may wrap past the start line).
    pub to_s: f64,
    /// Friction coefficient on the patch.
    pub friction: f64,
}

/// Barrier geometry, the same on both edges.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarrierSpec {
    /// Height above the ground, metres.
    pub height: f64,
    /// Gap between the track edge and the barrier's inner face, metres.
    pub offset: f64,
    /// Thickness of the barrier, metres.
    #[serde(default = "default_barrier_thickness")]
    pub thickness: f64,
}

fn default_barrier_thickness() -> f64 {
    0.2
}

/// The start/finish line: a line across the track at a given progress.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    /// Track progress of the line, metres from the first control point.
    pub s: f64,
}

/// Terrain bumps: a sum of a few smooth waves with seeded directions and phases.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainSpec {
    /// Peak-to-mean height of the bumps, metres (0 for flat ground).
    #[serde(default)]
    pub amplitude: f64,
    /// Typical wavelength of the bumps, metres.
    #[serde(default = "default_wavelength")]
    pub wavelength: f64,
    /// Seed of the bump pattern (part of the track, not of a run).
    #[serde(default)]
    pub seed: u64,
}

fn default_wavelength() -> f64 {
    8.0
}

impl Default for TerrainSpec {
    fn default() -> Self {
        TerrainSpec {
            amplitude: 0.0,
            wavelength: default_wavelength(),
            seed: 0,
        }
    }
}

/// The shape of a flat circular pad built in code (identification runs, tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleSpec {
    /// Centreline radius, m.
    pub radius: f64,
    /// Width, m.
    pub width: f64,
    /// Control points on the circle.
    pub points: usize,
    /// Gap between the edge and the barriers, m.
    pub barrier_offset: f64,
}

impl TrackFile {
    /// A flat circular track, counter-clockwise, friction 0.9, start line at s = 0.
    pub fn circle(name: &str, description: &str, c: CircleSpec) -> TrackFile {
        let centreline = (0..c.points)
            .map(|i| {
                let a = i as f64 / c.points as f64 * std::f64::consts::TAU;
                vec![c.radius * a.cos(), c.radius * a.sin()]
            })
            .collect();
        TrackFile {
            name: name.into(),
            description: description.into(),
            centreline,
            width: c.width,
            friction: 0.9,
            patches: vec![],
            barrier: BarrierSpec {
                height: 0.5,
                offset: c.barrier_offset,
                thickness: 0.2,
            },
            start: StartSpec { s: 0.0 },
            nominal_direction: crate::Direction::CounterClockwise,
            terrain: TerrainSpec::default(),
            map_px_per_m: 5.0,
        }
    }
}

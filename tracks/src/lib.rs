//! Track files, centreline geometry, the track-progress coordinate and schematic cost maps.
//!
//! A track is a closed centreline (control points smoothed into a C2 periodic cubic spline), a
//! width along it, surface friction with optional patches, barriers, a start/finish line, its
//! nominal driving direction and a gentle terrain. See `tracks/README.md` for the file format.
//! Every size a file decides is bounded ([`MAX_CONTROL_POINTS`], [`MAX_EXTENT_M`],
//! [`MAX_LENGTH_M`], [`MAX_COSTMAP_CELLS`]) and checked before it is allocated.
//!
//! ```no_run
//! let track = tracks::Track::load("tracks/oval.yaml").unwrap();
//! let p = track.centreline().point_at(10.0);
//! let proj = track.centreline().project(p);
//! assert!((proj.s - 10.0).abs() < 1e-6);
//! ```
#![deny(missing_docs)]

mod centreline;
mod costmap;
mod error;
mod format;
pub mod generate;
mod limits;
mod progress;
mod spline;
mod terrain;
mod track;
pub mod yaml;

pub use centreline::{Centreline, Projection};
pub use costmap::{track_cost, GlobalCostMap, LocalMapSpec};
pub use error::{FileError, TrackError};
pub use format::{BarrierSpec, CircleSpec, FrictionPatch, StartSpec, TerrainSpec, TrackFile};
pub use limits::{MAX_CONTROL_POINTS, MAX_COSTMAP_CELLS, MAX_EXTENT_M, MAX_LENGTH_M};
pub use progress::{Direction, ProgressTracker};
pub use terrain::Terrain;
pub use track::Track;

/// The car's overall width in metres: a track narrower than this anywhere is rejected.
pub const CAR_WIDTH_M: f64 = 0.45;

//! Upper bounds on every size a track file decides.
//!
//! A track's memory and loading time grow with its length (centreline samples every 5 cm), its
//! extent (the projection grid) and its extent times the cost-map resolution squared (the global
//! cost map). A typing slip such as metres for millimetres would otherwise make a track ask for
//! terabytes and abort the process, so loading checks each bound before the size it limits is
//! allocated, and refuses the file with the field and the limit. The bounds are far beyond any
//! track we drive (the shipped ones are under 50 m across and 200 m long); `tracks/README.md`
//! lists them.

/// Most control points a centreline may have (field `centreline`). The spline fit and the
/// search for the control point nearest an error are linear in this; a hand-made or generated
/// track needs a few hundred at most.
pub const MAX_CONTROL_POINTS: usize = 10_000;

/// Largest extent of the control points, metres: the longer side of their bounding box (field
/// `centreline[i]`, the first point that takes the box beyond it). Checked before the spline is
/// fitted, as the clearest message for coordinates in the wrong unit.
pub const MAX_EXTENT_M: f64 = 10_000.0;

/// Longest centreline, metres (field `centreline`). The length sets the number of centreline
/// samples (one per 5 cm, so at most 400,000) and, as a closed curve spans at most half its
/// length, also bounds the projection grid. The control polygon's perimeter, a lower bound of
/// the spline's length, is checked before the arc length is measured; the measured length
/// before the samples are allocated.
pub const MAX_LENGTH_M: f64 = 20_000.0;

/// Most cells of the global schematic cost map (field `map_px_per_m`): the raster covers the
/// centreline's bounding box plus a margin at the file's resolution, so its size grows with
/// extent times resolution squared. 2^26 cells are 256 MiB of `f32`; at the default 10 px/m
/// that is a square of about 800 m.
pub const MAX_COSTMAP_CELLS: usize = 1 << 26;

use crate::centreline::{Centreline, TooLong};
use crate::costmap::raster_size;
use crate::format::TrackFile;
use crate::terrain::Terrain;
use crate::{
    Direction, TrackError, CAR_WIDTH_M, MAX_CONTROL_POINTS, MAX_COSTMAP_CELLS, MAX_EXTENT_M,
    MAX_LENGTH_M,
};
use std::path::{Path, PathBuf};

/// A validated track, ready for geometry queries, cost maps and the simulator.
#[derive(Debug, Clone)]
pub struct Track {
    file: TrackFile,
    path: PathBuf,
    centreline: Centreline,
    terrain: Terrain,
    orientation: Direction,
}

impl Track {
    /// Loads and validates a track file.
    pub fn load(path: impl AsRef<Path>) -> Result<Track, TrackError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|error| TrackError::io(path, error))?;
        Track::from_yaml_str(&text, path)
    }

    /// Parses and validates a track from YAML text; `path` is used in error messages.
    pub fn from_yaml_str(text: &str, path: impl AsRef<Path>) -> Result<Track, TrackError> {
        let path = path.as_ref().to_owned();
        let file: TrackFile =
            serde_yaml::from_str(text).map_err(|e| TrackError::yaml(path.clone(), &e))?;
        Track::from_file(file, &path, text)
    }

    /// Validates a parsed track file. `text` is the YAML it came from (to locate errors; may be
    /// empty for a track built in code).
    ///
    /// Every size the file decides is checked against its limit ([`crate::MAX_CONTROL_POINTS`],
    /// [`crate::MAX_EXTENT_M`], [`crate::MAX_LENGTH_M`], [`crate::MAX_COSTMAP_CELLS`]) before
    /// anything of that size is allocated, so a file in the wrong unit is an error, not an
    /// aborted process.
    pub fn from_file(file: TrackFile, path: &Path, text: &str) -> Result<Track, TrackError> {
        let invalid =
            |field: &str, message: String| TrackError::invalid(path, text, field, message);
        if file.centreline.len() < 4 {
            return Err(invalid(
                "centreline",
                format!(
                    "needs at least 4 control points, has {}",
                    file.centreline.len()
                ),
            ));
        }
        if file.centreline.len() > MAX_CONTROL_POINTS {
            return Err(invalid(
                "centreline",
                format!(
                    "has {} control points, more than the limit of {MAX_CONTROL_POINTS}",
                    file.centreline.len()
                ),
            ));
        }
        if !(file.width.is_finite() && file.width >= CAR_WIDTH_M * 2.0) {
            return Err(invalid(
                "width",
                format!(
                    "{} m is narrower than twice the car's width ({} m)",
                    file.width,
                    CAR_WIDTH_M * 2.0
                ),
            ));
        }
        let mut points = Vec::with_capacity(file.centreline.len());
        for (i, p) in file.centreline.iter().enumerate() {
            let field = format!("centreline[{i}]");
            if p.len() != 2 && p.len() != 3 {
                return Err(invalid(
                    &field,
                    format!(
                        "a control point is [x, y] or [x, y, width], got {} numbers",
                        p.len()
                    ),
                ));
            }
            if p.iter().any(|v| !v.is_finite()) {
                return Err(invalid(&field, "values must be finite numbers".into()));
            }
            let w = p.get(2).copied().unwrap_or(file.width);
            if w < CAR_WIDTH_M * 2.0 {
                return Err(invalid(
                    &field,
                    format!(
                        "width {w} m is narrower than twice the car's width ({} m)",
                        CAR_WIDTH_M * 2.0
                    ),
                ));
            }
            let prev = points.last().or(None::<&Vec<f64>>);
            if let Some(q) = prev {
                if (q[0] - p[0]).hypot(q[1] - p[1]) < 1e-3 {
                    return Err(invalid(
                        &field,
                        "coincides with the previous control point".into(),
                    ));
                }
            }
            points.push(vec![p[0], p[1], w]);
        }
        if let Some((i, extent)) = first_point_beyond_extent(&points, MAX_EXTENT_M) {
            return Err(invalid(
                &format!("centreline[{i}]"),
                format!(
                    "the control points up to this one span {} m (the longer side of their \
                     bounding box), more than the limit of {MAX_EXTENT_M} m; are the coordinates \
                     in metres?",
                    metres(extent)
                ),
            ));
        }
        if !(file.friction.is_finite() && file.friction > 0.0) {
            return Err(invalid(
                "friction",
                format!("must be positive, got {}", file.friction),
            ));
        }
        for (i, patch) in file.patches.iter().enumerate() {
            if !(patch.friction.is_finite() && patch.friction > 0.0) {
                return Err(invalid(
                    &format!("patches[{i}].friction"),
                    format!("must be positive, got {}", patch.friction),
                ));
            }
        }
        if !(file.barrier.height > 0.0
            && file.barrier.offset >= 0.0
            && file.barrier.thickness > 0.0)
        {
            return Err(invalid(
                "barrier",
                "height and thickness must be positive and offset not negative".into(),
            ));
        }
        if !(file.map_px_per_m >= 1.0 && file.map_px_per_m <= 100.0) {
            return Err(invalid(
                "map_px_per_m",
                format!("must be between 1 and 100, got {}", file.map_px_per_m),
            ));
        }
        if !(file.terrain.amplitude >= 0.0
            && file.terrain.amplitude <= 0.5
            && file.terrain.wavelength > 1.0)
        {
            return Err(invalid(
                "terrain",
                "amplitude must be in 0..0.5 m and wavelength above 1 m".into(),
            ));
        }

        let centreline = Centreline::from_control_points(&points, MAX_LENGTH_M)
            .map_err(|e| invalid("centreline", too_long_message(e)))?;
        let (columns, rows) = raster_size(&centreline, file.map_px_per_m);
        let cells = columns * rows;
        if cells.is_nan() || cells > MAX_COSTMAP_CELLS as f64 {
            return Err(invalid(
                "map_px_per_m",
                format!(
                    "the global cost map at {} px/m would be {columns} x {rows} cells, more than \
                     the limit of {MAX_COSTMAP_CELLS}; lower `map_px_per_m` (10 by default)",
                    file.map_px_per_m
                ),
            ));
        }
        let nearest_point = |s: f64| {
            let p = centreline.point_at(s);
            (0..points.len())
                .min_by(|&a, &b| {
                    let da = (points[a][0] - p[0]).hypot(points[a][1] - p[1]);
                    let db = (points[b][0] - p[0]).hypot(points[b][1] - p[1]);
                    da.partial_cmp(&db).unwrap()
                })
                .unwrap()
        };
        if let Some((s1, s2)) = centreline.self_intersection() {
            return Err(invalid(
                &format!("centreline[{}]", nearest_point(s1)),
                format!("the centreline crosses itself near s = {s1:.1} m and s = {s2:.1} m (near control points {} and {})", nearest_point(s1), nearest_point(s2)),
            ));
        }
        let beyond_edge = file.barrier.offset + file.barrier.thickness;
        if let Some(bend) = centreline.tightest_bend(beyond_edge) {
            let i = nearest_point(bend.s);
            return Err(invalid(
                &format!("centreline[{i}]"),
                format!(
                    "the centreline bends with a radius of {:.2} m at s = {:.1} m (near control \
                     point {i}), tighter than the half-width plus barrier offset and thickness \
                     ({:.2} m): the inner edge and barrier would fold over",
                    bend.radius, bend.s, bend.needed
                ),
            ));
        }
        if let Some(s) = centreline.edge_overlap(2.0 * beyond_edge) {
            return Err(invalid(
                &format!("centreline[{}]", nearest_point(s)),
                format!("the track overlaps another part of itself near s = {s:.1} m (edges and barriers need room)"),
            ));
        }
        if !file.start.s.is_finite() {
            return Err(invalid("start.s", "must be a finite number".into()));
        }
        let orientation = if signed_area(&centreline) > 0.0 {
            Direction::CounterClockwise
        } else {
            Direction::Clockwise
        };
        let terrain = Terrain::new(&file.terrain);
        Ok(Track {
            file,
            path: path.to_owned(),
            centreline,
            terrain,
            orientation,
        })
    }

    /// The file this track was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The track's name.
    pub fn name(&self) -> &str {
        &self.file.name
    }

    /// The file as written.
    pub fn spec(&self) -> &TrackFile {
        &self.file
    }

    /// The centreline geometry.
    pub fn centreline(&self) -> &Centreline {
        &self.centreline
    }

    /// The terrain.
    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// Whether the control points run counter-clockwise or clockwise.
    pub fn forward_direction(&self) -> Direction {
        self.orientation
    }

    /// +1 when driving `direction` follows the control-point order, -1 when it runs against it.
    pub fn progress_sign(&self, direction: Direction) -> f64 {
        if direction == self.orientation {
            1.0
        } else {
            -1.0
        }
    }

    /// Track progress of the start/finish line, metres (wrapped).
    pub fn start_s(&self) -> f64 {
        self.centreline.wrap(self.file.start.s)
    }

    /// Surface friction at progress `s` and lateral offset (patches cover the full width).
    pub fn friction_at(&self, s: f64) -> f64 {
        let len = self.centreline.length();
        for patch in &self.file.patches {
            // A patch runs forward from `from_s` for `to_s - from_s` metres (wrapping past the
            // start line; a length of a lap or more covers the whole track).
            let extent = (patch.to_s - patch.from_s).rem_euclid(len);
            let covers_all = patch.to_s - patch.from_s >= len;
            let along = (s - patch.from_s).rem_euclid(len);
            if covers_all || along < extent {
                return patch.friction;
            }
        }
        self.file.friction
    }

    /// Lateral distance from the centreline to the inner face of the barrier at `s`.
    pub fn barrier_distance_at(&self, s: f64) -> f64 {
        self.centreline.width_at(s) / 2.0 + self.file.barrier.offset
    }
}

/// The first control point at which the bounding box of the points so far has a side longer
/// than `max_extent`, with that side's length.
fn first_point_beyond_extent(points: &[Vec<f64>], max_extent: f64) -> Option<(usize, f64)> {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for (i, p) in points.iter().enumerate() {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        if extent.is_nan() || extent > max_extent {
            return Some((i, extent));
        }
    }
    None
}

/// The message for a centreline over [`MAX_LENGTH_M`].
fn too_long_message(e: TooLong) -> String {
    let length = if e.lower_bound {
        // Only the control polygon was measured; the curve through its corners is longer.
        format!(
            "at least {} m long (the polygon through its control points is)",
            metres(e.length)
        )
    } else {
        format!("{} m long", metres(e.length))
    };
    format!("the centreline is {length}, more than the limit of {MAX_LENGTH_M} m")
}

/// A distance for a message: whole metres, or in scientific notation when the number would
/// run to dozens of digits (coordinates near the limit of `f64`).
fn metres(v: f64) -> String {
    if v.abs() < 1e15 {
        format!("{v:.0}")
    } else {
        format!("{v:.3e}")
    }
}

fn signed_area(c: &Centreline) -> f64 {
    let n = c.samples();
    (0..n)
        .map(|i| {
            let a = c.sample(i);
            let b = c.sample((i + 1) % n);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0
}

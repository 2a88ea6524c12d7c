use crate::{Centreline, Track, MAX_COSTMAP_CELLS};

/// Margin of the global map beyond the centreline's bounding box, metres.
const MAP_MARGIN_M: f64 = 6.0;

/// The schematic cost map of a whole track: 0 on the centreline, rising linearly to 1 at the
/// track edge and 1 beyond (AutoRally's convention, clipped to 0..1), rasterised from the exact
/// distance to the centreline.
#[derive(Debug, Clone)]
pub struct GlobalCostMap {
    /// Map x of the centre of pixel column 0, metres.
    pub origin_x: f64,
    /// Map y of the centre of pixel row 0, metres (rows grow with y).
    pub origin_y: f64,
    /// Pixels per metre.
    pub px_per_m: f64,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Row-major values, row 0 at `origin_y`.
    pub data: Vec<f32>,
}

impl GlobalCostMap {
    /// Rasterises the cost of `track` at its file's resolution.
    pub fn from_track(track: &Track) -> Self {
        Self::from_track_at(track, track.spec().map_px_per_m)
    }

    /// Rasterises the cost of `track` at `px_per_m`.
    ///
    /// # Panics
    ///
    /// When the raster would hold more than [`MAX_COSTMAP_CELLS`] cells. A loaded track's own
    /// resolution never does (loading refuses it); a finer one chosen in code may.
    pub fn from_track_at(track: &Track, px_per_m: f64) -> Self {
        let (width, height) = raster_size(track.centreline(), px_per_m);
        assert!(
            width * height <= MAX_COSTMAP_CELLS as f64,
            "a cost map of {width} x {height} cells at {px_per_m} px/m is over MAX_COSTMAP_CELLS ({MAX_COSTMAP_CELLS})"
        );
        let (width, height) = (width as usize, height as usize);
        let b = track.centreline().bounds();
        let pad = map_pad(track.centreline());
        let origin_x = b[0] - pad;
        let origin_y = b[1] - pad;
        let mut data = vec![0f32; width * height];
        // A point farther than the widest half-width from every segment costs exactly 1 (its
        // |lateral| exceeds the half-width wherever it projects): the grid tells so without a
        // projection, whose search widens ring by ring far from the track.
        let reach = track.centreline().max_width() / 2.0;
        for r in 0..height {
            for c in 0..width {
                let p = [
                    origin_x + c as f64 / px_per_m,
                    origin_y + r as f64 / px_per_m,
                ];
                data[r * width + c] = if track.centreline().is_farther_than(p, reach) {
                    1.0
                } else {
                    track_cost(track, p) as f32
                };
            }
        }
        GlobalCostMap {
            origin_x,
            origin_y,
            px_per_m,
            width,
            height,
            data,
        }
    }

    /// The cost at map point (x, y), bilinear between pixel centres; 1 outside the raster.
    pub fn value(&self, x: f64, y: f64) -> f64 {
        let fx = (x - self.origin_x) * self.px_per_m;
        let fy = (y - self.origin_y) * self.px_per_m;
        if !(fx >= 0.0
            && fy >= 0.0
            && fx < (self.width - 1) as f64
            && fy < (self.height - 1) as f64)
        {
            return 1.0;
        }
        let (c, r) = (fx.floor() as usize, fy.floor() as usize);
        let (tx, ty) = (fx - c as f64, fy - r as f64);
        let i = r * self.width + c;
        let (v00, v10) = (self.data[i] as f64, self.data[i + 1] as f64);
        let (v01, v11) = (
            self.data[i + self.width] as f64,
            self.data[i + self.width + 1] as f64,
        );
        (v00 * (1.0 - tx) + v10 * tx) * (1.0 - ty) + (v01 * (1.0 - tx) + v11 * tx) * ty
    }

    /// Cuts the local map a car at pose (x, y, yaw) would see, bilinear, into `out`
    /// (row-major, `spec.rows * spec.cols`).
    pub fn local_slice_into(&self, spec: &LocalMapSpec, pose: [f64; 3], out: &mut [f32]) {
        let (sin, cos) = pose[2].sin_cos();
        for r in 0..spec.rows {
            for c in 0..spec.cols {
                let (fwd, left) = spec.pixel_offset(r, c);
                let x = pose[0] + fwd * cos - left * sin;
                let y = pose[1] + fwd * sin + left * cos;
                out[r * spec.cols + c] = self.value(x, y) as f32;
            }
        }
    }

    /// The local map a car at pose (x, y, yaw) would see, as a new vector.
    pub fn local_slice(&self, spec: &LocalMapSpec, pose: [f64; 3]) -> Vec<f32> {
        let mut out = vec![0.0; spec.rows * spec.cols];
        self.local_slice_into(spec, pose, &mut out);
        out
    }
}

/// Margin of the raster beyond the centreline's bounding box: the widest half-width plus
/// [`MAP_MARGIN_M`], so that the whole track and some ground around it are on the map.
fn map_pad(c: &Centreline) -> f64 {
    MAP_MARGIN_M + c.max_width() / 2.0
}

/// Columns and rows of the global cost map of centreline `c` at `px_per_m`, as floats so that
/// a size too large for memory can still be compared with [`MAX_COSTMAP_CELLS`] before anything
/// is allocated.
pub(crate) fn raster_size(c: &Centreline, px_per_m: f64) -> (f64, f64) {
    let b = c.bounds();
    let pad = map_pad(c);
    let width = ((b[2] - b[0] + 2.0 * pad) * px_per_m).ceil() + 1.0;
    let height = ((b[3] - b[1] + 2.0 * pad) * px_per_m).ceil() + 1.0;
    (width, height)
}

/// The exact schematic cost at a map point: |lateral| / half-width, clipped to 1.
pub fn track_cost(track: &Track, p: [f64; 2]) -> f64 {
    let proj = track.centreline().project(p);
    let half = track.centreline().width_at(proj.s) / 2.0;
    (proj.lateral.abs() / half).min(1.0)
}

/// The layout of a local (egocentric) cost map: the vehicle at the bottom centre looking up the
/// image, row 0 the far edge, column 0 on the vehicle's left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalMapSpec {
    /// Columns (across the vehicle).
    pub cols: usize,
    /// Rows (ahead of the vehicle).
    pub rows: usize,
    /// Pixels per metre.
    pub px_per_m: f64,
}

impl LocalMapSpec {
    /// The small map of the paper's "S" networks and of the particle filter: 40 x 56 at 8 px/m
    /// (5 m wide, 7 m ahead).
    pub const SMALL: LocalMapSpec = LocalMapSpec {
        cols: 40,
        rows: 56,
        px_per_m: 8.0,
    };
    /// The paper's large map: 160 x 128 at 15 px/m (10.7 m wide, 8.5 m ahead).
    pub const LARGE: LocalMapSpec = LocalMapSpec {
        cols: 160,
        rows: 128,
        px_per_m: 15.0,
    };

    /// Offset of the centre of pixel (row, col) from the vehicle: (forward, left), metres.
    pub fn pixel_offset(&self, row: usize, col: usize) -> (f64, f64) {
        let fwd = (self.rows as f64 - row as f64 - 0.5) / self.px_per_m;
        let left = (self.cols as f64 / 2.0 - col as f64 - 0.5) / self.px_per_m;
        (fwd, left)
    }
}

use crate::spline::PeriodicSpline;

/// Target spacing of the dense centreline samples, metres.
const SAMPLE_SPACING_M: f64 = 0.05;
/// Cell size of the projection grid, metres, on any track up to about a kilometre across.
const GRID_CELL_M: f64 = 1.0;
/// Most cells of the projection grid: beyond it (a track over a kilometre across) the cells grow
/// instead, so that the grid's memory stays bounded (an empty cell costs 24 bytes).
const MAX_GRID_CELLS: f64 = (1 << 20) as f64;

/// The projection of a point onto the centreline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Track progress (arc length from the first control point) of the nearest centreline point.
    pub s: f64,
    /// Signed distance from the centreline, positive to the left of the forward direction.
    pub lateral: f64,
    /// Index of the dense segment the nearest point lies on.
    pub segment: usize,
}

/// Why a centreline was not sampled: it is longer than the limit it was given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TooLong {
    /// The length, metres; only a lower bound of it when `lower_bound` is set.
    pub length: f64,
    /// Whether `length` is the control polygon's perimeter, measured before the spline was.
    pub lower_bound: bool,
}

/// A place where the centreline bends too tightly for the track around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bend {
    /// Track progress of the tightest place, metres.
    pub s: f64,
    /// Radius of curvature of the centreline there, metres.
    pub radius: f64,
    /// The radius the track needs there, metres.
    pub needed: f64,
}

/// The closed centreline as a dense polyline sampled from its C2 spline, with arc length,
/// tangent, curvature and width at every sample, and a uniform grid for O(1) projection.
#[derive(Debug, Clone)]
pub struct Centreline {
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// Arc length at each sample; `s[0] = 0`; the closing segment ends at `length`.
    s: Vec<f64>,
    curvature: Vec<f64>,
    width: Vec<f64>,
    length: f64,
    grid: SegmentGrid,
}

impl Centreline {
    /// Samples the spline through `points` (`[x, y, width]` each) densely, or says it is longer
    /// than `max_length` metres before anything in proportion to its length is allocated.
    pub(crate) fn from_control_points(
        points: &[Vec<f64>],
        max_length: f64,
    ) -> Result<Self, TooLong> {
        let spline = PeriodicSpline::fit(points, 3);
        let period = spline.period();
        // The parameter is the chord length, so the period is the control polygon's perimeter;
        // the curve passes through every point and so is at least that long. Checking it first
        // bounds the oversampling below. NaN (from coordinates near the limit of f64) is
        // refused too.
        if period.is_nan() || period > max_length {
            return Err(TooLong {
                length: period,
                lower_bound: true,
            });
        }
        // Oversample the parameter to measure arc length, then resample evenly in arc length.
        let fine = ((period / (SAMPLE_SPACING_M * 0.25)).ceil() as usize).max(64);
        let fine_s = fine_arc_lengths(&spline, fine);
        let length = fine_s[fine];
        // Between control points the spline may swing wider than the polygon: the measured
        // length decides the samples, so it is checked again.
        if length.is_nan() || length > max_length {
            return Err(TooLong {
                length,
                lower_bound: false,
            });
        }
        let n = ((length / SAMPLE_SPACING_M).round() as usize).max(16);
        let (mut xs, mut ys, mut s, mut curvature, mut width) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        let mut j = 0;
        let mut cursor = spline.cursor();
        for i in 0..n {
            let target = length * i as f64 / n as f64;
            while fine_s[j + 1] < target {
                j += 1;
            }
            let f = (target - fine_s[j]) / (fine_s[j + 1] - fine_s[j]).max(1e-12);
            let t = period * (j as f64 + f) / fine as f64;
            let (x, dx, ddx) = cursor.eval(0, t);
            let (y, dy, ddy) = cursor.eval(1, t);
            let (w, _, _) = cursor.eval(2, t);
            xs.push(x);
            ys.push(y);
            s.push(target);
            curvature.push((dx * ddy - dy * ddx) / (dx * dx + dy * dy).powf(1.5));
            width.push(w);
        }
        // The polyline's own length differs from the spline's by far less than a millimetre;
        // keep the sample arc lengths as the truth and close the loop at `length`.
        let grid = SegmentGrid::build(&xs, &ys);
        Ok(Centreline {
            xs,
            ys,
            s,
            curvature,
            width,
            length,
            grid,
        })
    }

    /// Total arc length, metres.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Number of dense samples.
    pub fn samples(&self) -> usize {
        self.xs.len()
    }

    /// The dense sample `i`: (x, y).
    pub fn sample(&self, i: usize) -> [f64; 2] {
        [self.xs[i], self.ys[i]]
    }

    /// Wraps any progress into [0, length).
    pub fn wrap(&self, s: f64) -> f64 {
        s.rem_euclid(self.length)
    }

    /// Index of the sample at or before `s` and the fraction to the next.
    fn locate(&self, s: f64) -> (usize, usize, f64) {
        let s = self.wrap(s);
        let n = self.xs.len();
        let ds = self.length / n as f64;
        let i = ((s / ds).floor() as usize).min(n - 1);
        let f = ((s - self.s[i]) / ds).clamp(0.0, 1.0);
        (i, (i + 1) % n, f)
    }

    /// The centreline point at progress `s` (wrapped), metres.
    pub fn point_at(&self, s: f64) -> [f64; 2] {
        let (i, j, f) = self.locate(s);
        [
            self.xs[i] + f * (self.xs[j] - self.xs[i]),
            self.ys[i] + f * (self.ys[j] - self.ys[i]),
        ]
    }

    /// Unit tangent (forward direction) at progress `s`.
    pub fn tangent_at(&self, s: f64) -> [f64; 2] {
        let (i, j, _) = self.locate(s);
        let (dx, dy) = (self.xs[j] - self.xs[i], self.ys[j] - self.ys[i]);
        let l = dx.hypot(dy).max(1e-12);
        [dx / l, dy / l]
    }

    /// Heading of the forward direction at progress `s`, radians.
    pub fn heading_at(&self, s: f64) -> f64 {
        let t = self.tangent_at(s);
        t[1].atan2(t[0])
    }

    /// Signed curvature at `s` (1/m, positive turning left in the forward direction).
    pub fn curvature_at(&self, s: f64) -> f64 {
        let (i, j, f) = self.locate(s);
        self.curvature[i] + f * (self.curvature[j] - self.curvature[i])
    }

    /// Track width at `s`, metres.
    pub fn width_at(&self, s: f64) -> f64 {
        let (i, j, f) = self.locate(s);
        self.width[i] + f * (self.width[j] - self.width[i])
    }

    /// The narrowest width anywhere, metres.
    pub fn min_width(&self) -> f64 {
        self.width.iter().cloned().fold(f64::INFINITY, f64::min)
    }

    /// The widest width anywhere, metres.
    pub fn max_width(&self) -> f64 {
        self.width.iter().cloned().fold(0.0, f64::max)
    }

    /// Bounding box of the centreline: (min x, min y, max x, max y).
    pub fn bounds(&self) -> [f64; 4] {
        self.grid.bounds
    }

    /// Whether every point of the centreline is certainly farther than `r` metres from `p`: no
    /// segment reaches the square of side 2r about it. It may answer `false` for a point that is
    /// in fact that far (a segment's bounding cells are coarser than the segment); never `true`
    /// for one that is not.
    pub fn is_farther_than(&self, p: [f64; 2], r: f64) -> bool {
        self.grid.is_farther_than(p, r)
    }

    /// Projects a point onto the nearest centreline point. O(1) on average: a uniform grid of
    /// segments is searched ring by ring outwards until no closer segment can exist.
    pub fn project(&self, p: [f64; 2]) -> Projection {
        let seg = self.grid.nearest(p, |i| self.segment_distance2(i, p));
        let n = self.xs.len();
        let j = (seg + 1) % n;
        let (ax, ay) = (self.xs[seg], self.ys[seg]);
        let (dx, dy) = (self.xs[j] - ax, self.ys[j] - ay);
        let l2 = (dx * dx + dy * dy).max(1e-18);
        let t = (((p[0] - ax) * dx + (p[1] - ay) * dy) / l2).clamp(0.0, 1.0);
        let (qx, qy) = (ax + t * dx, ay + t * dy);
        let cross = dx * (p[1] - ay) - dy * (p[0] - ax);
        let dist = (p[0] - qx).hypot(p[1] - qy);
        let seg_len = self.length / n as f64;
        Projection {
            s: self.wrap(self.s[seg] + t * seg_len),
            lateral: if cross >= 0.0 { dist } else { -dist },
            segment: seg,
        }
    }

    fn segment_distance2(&self, i: usize, p: [f64; 2]) -> f64 {
        let j = (i + 1) % self.xs.len();
        let (ax, ay) = (self.xs[i], self.ys[i]);
        let (dx, dy) = (self.xs[j] - ax, self.ys[j] - ay);
        let l2 = (dx * dx + dy * dy).max(1e-18);
        let t = (((p[0] - ax) * dx + (p[1] - ay) * dy) / l2).clamp(0.0, 1.0);
        let (ex, ey) = (p[0] - ax - t * dx, p[1] - ay - t * dy);
        ex * ex + ey * ey
    }

    /// The first pair of non-adjacent dense segments that cross, if any, as progress values.
    pub(crate) fn self_intersection(&self) -> Option<(f64, f64)> {
        let n = self.xs.len();
        for i in 0..n {
            let a = [self.xs[i], self.ys[i]];
            let b = [self.xs[(i + 1) % n], self.ys[(i + 1) % n]];
            for j in self.grid.candidates(a, b) {
                if j <= i + 1 || (i == 0 && j == n - 1) {
                    continue;
                }
                let c = [self.xs[j], self.ys[j]];
                let d = [self.xs[(j + 1) % n], self.ys[(j + 1) % n]];
                if segments_cross(a, b, c, d) {
                    return Some((self.s[i], self.s[j]));
                }
            }
        }
        None
    }

    /// The place where the centreline's radius of curvature falls furthest below half the
    /// width there plus `beyond_edge` (the barrier's offset and thickness), if it does anywhere.
    /// On the inside of a bend that tight, the offset curves of the edge and of the barrier's
    /// outer face turn back on themselves: the track folds over.
    pub(crate) fn tightest_bend(&self, beyond_edge: f64) -> Option<Bend> {
        let mut worst: Option<Bend> = None;
        for i in 0..self.xs.len() {
            let k = self.curvature[i];
            // A cusp of the spline (no tangent, curvature not finite) is the tightest bend.
            let radius = if k.is_finite() { 1.0 / k.abs() } else { 0.0 };
            let needed = self.width[i] / 2.0 + beyond_edge;
            let margin = radius - needed;
            if margin < 0.0 && worst.is_none_or(|w| margin < w.radius - w.needed) {
                worst = Some(Bend {
                    s: self.s[i],
                    radius,
                    needed,
                });
            }
        }
        worst
    }

    /// The first place where the track's two edges come closer than `clearance` to another part
    /// of the track (so that the road would overlap itself), as a progress value.
    pub(crate) fn edge_overlap(&self, clearance: f64) -> Option<f64> {
        let n = self.xs.len();
        let step = (0.25 / (self.length / n as f64)).max(1.0) as usize;
        // Once, not per sample: it is a pass over all samples.
        let max_width = self.max_width();
        for i in (0..n).step_by(step) {
            let p = [self.xs[i], self.ys[i]];
            let reach = self.width[i] / 2.0 + max_width / 2.0 + clearance;
            // Any sample within `reach` but far along the track belongs to another part of it.
            for j in self.grid.within(p, reach) {
                let ds = (self.s[j] - self.s[i]).abs();
                let ds = ds.min(self.length - ds);
                let q = [self.xs[j], self.ys[j]];
                let d = (p[0] - q[0]).hypot(p[1] - q[1]);
                let needed = self.width[i] / 2.0 + self.width[j] / 2.0 + clearance;
                // Along-track neighbours are always close; only far-apart parts count.
                if ds > needed * std::f64::consts::FRAC_PI_2 + 1.0 && d < needed {
                    return Some(self.s[i]);
                }
            }
        }
        None
    }
}

/// Cumulative chord lengths of the spline sampled at `fine + 1` evenly spaced parameters over
/// one period: `fine_s[0] = 0` and `fine_s[fine]` is the measured arc length.
fn fine_arc_lengths(spline: &PeriodicSpline, fine: usize) -> Vec<f64> {
    let period = spline.period();
    let mut fine_s = Vec::with_capacity(fine + 1);
    let mut cursor = spline.cursor();
    let mut prev = cursor.eval_xy(0.0);
    let mut acc = 0.0;
    fine_s.push(0.0);
    for k in 1..=fine {
        let t = period * k as f64 / fine as f64;
        let p = cursor.eval_xy(t);
        acc += (p.0 - prev.0).hypot(p.1 - prev.1);
        fine_s.push(acc);
        prev = p;
    }
    fine_s
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    o1 * o2 < 0.0 && o3 * o4 < 0.0
}

/// A uniform grid over the centreline's bounding box; each cell lists the segments whose
/// bounding box touches it.
#[derive(Debug, Clone)]
struct SegmentGrid {
    bounds: [f64; 4],
    /// Side of a cell, metres.
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<u32>>,
}

impl SegmentGrid {
    fn build(xs: &[f64], ys: &[f64]) -> Self {
        let n = xs.len();
        let min_x = xs.iter().cloned().fold(f64::INFINITY, f64::min);
        let max_x = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let min_y = ys.iter().cloned().fold(f64::INFINITY, f64::min);
        let max_y = ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let (w, h) = (max_x - min_x, max_y - min_y);
        let cell = GRID_CELL_M.max((w * h / MAX_GRID_CELLS).sqrt());
        let nx = ((w / cell).ceil() as usize).max(1);
        let ny = ((h / cell).ceil() as usize).max(1);
        let mut grid = SegmentGrid {
            bounds: [min_x, min_y, max_x, max_y],
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        };
        for i in 0..n {
            let j = (i + 1) % n;
            let (c0, r0) = grid.cell_of([xs[i].min(xs[j]), ys[i].min(ys[j])]);
            let (c1, r1) = grid.cell_of([xs[i].max(xs[j]), ys[i].max(ys[j])]);
            for r in r0..=r1 {
                for c in c0..=c1 {
                    grid.cells[r * nx + c].push(i as u32);
                }
            }
        }
        grid
    }

    fn cell_of(&self, p: [f64; 2]) -> (usize, usize) {
        let c = ((p[0] - self.bounds[0]) / self.cell)
            .floor()
            .clamp(0.0, (self.nx - 1) as f64) as usize;
        let r = ((p[1] - self.bounds[1]) / self.cell)
            .floor()
            .clamp(0.0, (self.ny - 1) as f64) as usize;
        (c, r)
    }

    /// Whether no segment's cells reach the square of side 2r about `p` (then every segment is
    /// farther than r: a segment lies inside the cells of its bounding box).
    fn is_farther_than(&self, p: [f64; 2], r: f64) -> bool {
        if self.outside_distance(p) > r {
            return true;
        }
        let (c0, r0) = self.cell_of([p[0] - r, p[1] - r]);
        let (c1, r1) = self.cell_of([p[0] + r, p[1] + r]);
        (r0..=r1).all(|row| (c0..=c1).all(|c| self.cells[row * self.nx + c].is_empty()))
    }

    /// Distance from `p` to the nearest point of the grid's box (0 inside).
    fn outside_distance(&self, p: [f64; 2]) -> f64 {
        let dx = (self.bounds[0] - p[0]).max(p[0] - self.bounds[2]).max(0.0);
        let dy = (self.bounds[1] - p[1]).max(p[1] - self.bounds[3]).max(0.0);
        dx.hypot(dy)
    }

    fn nearest(&self, p: [f64; 2], dist2: impl Fn(usize) -> f64) -> usize {
        let (c0, r0) = self.cell_of(p);
        let base = self.outside_distance(p);
        let mut best = (f64::INFINITY, 0usize);
        let max_ring = self.nx.max(self.ny);
        for ring in 0..=max_ring {
            let (rlo, rhi) = (r0 as isize - ring as isize, r0 as isize + ring as isize);
            let (clo, chi) = (c0 as isize - ring as isize, c0 as isize + ring as isize);
            for r in rlo..=rhi {
                for c in clo..=chi {
                    let on_ring = r == rlo || r == rhi || c == clo || c == chi;
                    if !on_ring || r < 0 || c < 0 || r >= self.ny as isize || c >= self.nx as isize
                    {
                        continue;
                    }
                    for &seg in &self.cells[r as usize * self.nx + c as usize] {
                        let d = dist2(seg as usize);
                        // Ties go to the lower index so the answer never depends on visit order.
                        if d < best.0 || (d == best.0 && (seg as usize) < best.1) {
                            best = (d, seg as usize);
                        }
                    }
                }
            }
            // Any segment in a further ring is at least `ring * cell` away, and never closer
            // than the box itself when the point lies outside it.
            let bound = base.max(ring as f64 * self.cell);
            if best.0.is_finite() && best.0.sqrt() <= bound {
                break;
            }
        }
        best.1
    }

    fn candidates(&self, a: [f64; 2], b: [f64; 2]) -> Vec<usize> {
        let (c0, r0) = self.cell_of([a[0].min(b[0]), a[1].min(b[1])]);
        let (c1, r1) = self.cell_of([a[0].max(b[0]), a[1].max(b[1])]);
        let mut out = Vec::new();
        for r in r0..=r1 {
            for c in c0..=c1 {
                out.extend(self.cells[r * self.nx + c].iter().map(|&i| i as usize));
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    fn within(&self, p: [f64; 2], radius: f64) -> Vec<usize> {
        self.candidates(
            [p[0] - radius, p[1] - radius],
            [p[0] + radius, p[1] + radius],
        )
    }
}

//! The hot loop of the filter: each particle cuts its local slice of the global schematic map
//! and compares it with the perceived local cost map, pixel by pixel.

use super::WindowBounds;
use crate::padded_map::PaddedMap;
use tracks::{GlobalCostMap, LocalMapSpec};

/// Widest local map the comparison supports, pixels.
pub const MAX_COLS: usize = 256;

/// The global map prepared for the comparison: a border of 1s wide enough that every slice
/// of a particle anywhere near the track reads inside it, so the inner loop clamps its index
/// instead of testing bounds (nearest pixel).
#[derive(Debug, Clone)]
pub struct MapPatch {
    map: PaddedMap,
    spec: LocalMapSpec,
    window: WindowBounds,
}

impl MapPatch {
    /// Prepares `map` for slices of `spec`.
    ///
    /// # Panics
    /// If `spec` is wider than [`MAX_COLS`] or the padded map exceeds 2^31 pixels.
    pub fn new(map: &GlobalCostMap, spec: LocalMapSpec) -> Self {
        assert!(spec.cols <= MAX_COLS, "local maps up to {MAX_COLS} columns");
        let reach_m = ((spec.rows as f64 / spec.px_per_m).powi(2)
            + (spec.cols as f64 / 2.0 / spec.px_per_m).powi(2))
        .sqrt();
        let pad = (reach_m * map.px_per_m).ceil() as usize + 2;
        let map = PaddedMap::new(map, pad);
        let window = WindowBounds {
            row0: 0,
            rows: spec.rows,
            col0: 0,
            cols: spec.cols,
        };
        MapPatch { map, spec, window }
    }

    /// The same patch comparing only the pixels of `window` (from
    /// [`super::ImageWindow::resolve`] on this patch's layout).
    ///
    /// # Panics
    /// If `window` reaches outside the layout.
    pub fn with_window(mut self, window: WindowBounds) -> Self {
        assert!(
            window.row0 + window.rows <= self.spec.rows
                && window.col0 + window.cols <= self.spec.cols,
            "the window lies inside the local map"
        );
        self.window = window;
        self
    }

    /// The local map layout compared.
    pub fn spec(&self) -> LocalMapSpec {
        self.spec
    }

    /// The pixels compared.
    pub fn window(&self) -> WindowBounds {
        self.window
    }

    /// Sum over the window's pixels of |map slice at pose - observed|, nearest pixel.
    #[inline(always)]
    pub fn abs_difference(&self, x: f32, y: f32, yaw: f32, observed: &[f32]) -> f32 {
        let m = &self.map;
        let spec = self.spec;
        let (sin, cos) = (crate::fastmath::sin(yaw), crate::fastmath::cos(yaw));
        let k = m.px_per_m;
        let inv = 1.0 / spec.px_per_m as f32;
        let (w, max_c, max_r) = (m.width, (m.width - 1) as f32, (m.height - 1) as f32);
        let w32 = w as i32;
        let data = &m.data[..];
        // Map-pixel coordinates of local pixel (row, col) are affine in (row, col): step them.
        let half = spec.cols as f32 / 2.0;
        let rows = spec.rows as f32;
        // Per-column sums across rows: element-wise adds vectorise, where one running sum would
        // not (float addition is not associative); the columns are added in a fixed order at
        // the end, so the result is the same on every CPU path.
        let cols = spec.cols;
        let win = self.window;
        let mut colsum = [0.0f32; MAX_COLS];
        let (dx, dy) = (sin * inv * k, -cos * inv * k); // one column right is one pixel less left
        for r in win.row0..win.row0 + win.rows {
            let fwd = (rows - r as f32 - 0.5) * inv;
            let left0 = (half - 0.5 - win.col0 as f32) * inv;
            let x0 = (x + fwd * cos - left0 * sin - m.origin_x) * k + 0.5;
            let y0 = (y + fwd * sin + left0 * cos - m.origin_y) * k + 0.5;
            let start = r * cols + win.col0;
            let row_obs = &observed[start..start + win.cols];
            for (c, (acc, &o)) in colsum[..win.cols].iter_mut().zip(row_obs).enumerate() {
                let cf = c as f32;
                let fx = (x0 + dx * cf).clamp(0.0, max_c);
                let fy = (y0 + dy * cf).clamp(0.0, max_r);
                // SAFETY: fx and fy are clamped to [0, width - 1] and [0, height - 1] just above,
                // so the casts are exact and the index lies inside `data` (width * height
                // values, checked below i32::MAX at construction). Unchecked, these loads
                // become vector gathers.
                let v = unsafe {
                    let i = fy.to_int_unchecked::<i32>() * w32 + fx.to_int_unchecked::<i32>();
                    *data.get_unchecked(i as usize)
                };
                *acc += (v - o).abs();
            }
        }
        let mut total = 0.0f32;
        for v in &colsum[..win.cols] {
            total += v;
        }
        total
    }
}

impl MapPatch {
    /// [`MapPatch::abs_difference`] for `PARTICLE_LANES` particles at once, lane by lane equal
    /// to it bit for bit: the lanes are the vector (one gather serves all of them), so every
    /// sum stays a per-lane running sum in the same order as the one-particle form.
    #[inline(always)]
    pub fn abs_difference_lanes(
        &self,
        x: &[f32; PARTICLE_LANES],
        y: &[f32; PARTICLE_LANES],
        yaw: &[f32; PARTICLE_LANES],
        observed: &[f32],
    ) -> [f32; PARTICLE_LANES] {
        let m = &self.map;
        let (max_c, max_r) = ((m.width - 1) as f32, (m.height - 1) as f32);
        let w32 = m.width as i32;
        let data = &m.data[..];
        let cols = self.spec.cols;
        let lanes = self.lane_geometry(yaw);
        let (dx, dy) = (lanes.dx, lanes.dy);
        let win = self.window;
        let mut colsum = [[0.0f32; PARTICLE_LANES]; MAX_COLS];
        for r in win.row0..win.row0 + win.rows {
            let (x0, y0) = self.row_start(&lanes, r, x, y);
            let start = r * cols + win.col0;
            let row_obs = &observed[start..start + win.cols];
            for (c, (acc, &o)) in colsum[..win.cols].iter_mut().zip(row_obs).enumerate() {
                let cf = c as f32;
                for l in 0..PARTICLE_LANES {
                    let fx = (x0[l] + dx[l] * cf).clamp(0.0, max_c);
                    let fy = (y0[l] + dy[l] * cf).clamp(0.0, max_r);
                    // SAFETY: as in `abs_difference`: clamped, so exact casts and an index
                    // inside `data`.
                    let v = unsafe {
                        let i = fy.to_int_unchecked::<i32>() * w32 + fx.to_int_unchecked::<i32>();
                        *data.get_unchecked(i as usize)
                    };
                    acc[l] += (v - o).abs();
                }
            }
        }
        let mut total = [0.0f32; PARTICLE_LANES];
        for col in &colsum[..win.cols] {
            for l in 0..PARTICLE_LANES {
                total[l] += col[l];
            }
        }
        total
    }
}

/// The heading's sine and cosine of each lane and the map-pixel step of one column to the right.
struct LaneGeometry {
    sin: [f32; PARTICLE_LANES],
    cos: [f32; PARTICLE_LANES],
    dx: [f32; PARTICLE_LANES],
    dy: [f32; PARTICLE_LANES],
}

impl MapPatch {
    /// Each lane's [`LaneGeometry`]; both lane forms call it, so they start from the same bits.
    #[inline(always)]
    fn lane_geometry(&self, yaw: &[f32; PARTICLE_LANES]) -> LaneGeometry {
        let k = self.map.px_per_m;
        let inv = 1.0 / self.spec.px_per_m as f32;
        let mut g = LaneGeometry {
            sin: [0.0; PARTICLE_LANES],
            cos: [0.0; PARTICLE_LANES],
            dx: [0.0; PARTICLE_LANES],
            dy: [0.0; PARTICLE_LANES],
        };
        for (l, &a) in yaw.iter().enumerate() {
            g.sin[l] = crate::fastmath::sin(a);
            g.cos[l] = crate::fastmath::cos(a);
            // One column right is one pixel less left.
            g.dx[l] = g.sin[l] * inv * k;
            g.dy[l] = -g.cos[l] * inv * k;
        }
        g
    }

    /// Map-pixel coordinates (plus a half, for truncation to the nearest pixel) of the window's
    /// first pixel in local row `r`, per lane.
    #[inline(always)]
    fn row_start(
        &self,
        g: &LaneGeometry,
        r: usize,
        x: &[f32; PARTICLE_LANES],
        y: &[f32; PARTICLE_LANES],
    ) -> ([f32; PARTICLE_LANES], [f32; PARTICLE_LANES]) {
        let m = &self.map;
        let k = m.px_per_m;
        let inv = 1.0 / self.spec.px_per_m as f32;
        let fwd = (self.spec.rows as f32 - r as f32 - 0.5) * inv;
        let left0 = (self.spec.cols as f32 / 2.0 - 0.5 - self.window.col0 as f32) * inv;
        let (mut x0, mut y0) = ([0.0f32; PARTICLE_LANES], [0.0f32; PARTICLE_LANES]);
        for l in 0..PARTICLE_LANES {
            x0[l] = (x[l] + fwd * g.cos[l] - left0 * g.sin[l] - m.origin_x) * k + 0.5;
            y0[l] = (y[l] + fwd * g.sin[l] + left0 * g.cos[l] - m.origin_y) * k + 0.5;
        }
        (x0, y0)
    }
}

/// Particles compared together by [`MapPatch::abs_difference_lanes`].
pub const PARTICLE_LANES: usize = 16;

#[cfg(target_arch = "x86_64")]
impl MapPatch {
    /// [`MapPatch::abs_difference_lanes`] written with AVX2 gathers, bit for bit equal to it:
    /// the same operations on each lane in the same order (a multiply then an add, never fused;
    /// the clamp as max then min, equal to `f32::clamp` on every number; truncation; the sign
    /// bit cleared for the absolute value).
    ///
    /// Why: the compiler turns the portable form's unchecked loads into one scalar load and
    /// insert per lane (it rates gathers as slow on every CPU), and on CPUs whose gathers are
    /// fast that is most of the update's time. [`gather_is_faster`] decides which form runs.
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA.
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn abs_difference_lanes_avx2(
        &self,
        x: &[f32; PARTICLE_LANES],
        y: &[f32; PARTICLE_LANES],
        yaw: &[f32; PARTICLE_LANES],
        observed: &[f32],
    ) -> [f32; PARTICLE_LANES] {
        use std::arch::x86_64::*;
        const HALVES: usize = PARTICLE_LANES / 8;
        let m = &self.map;
        let (max_c, max_r) = ((m.width - 1) as f32, (m.height - 1) as f32);
        let data = m.data.as_ptr();
        let cols = self.spec.cols;
        // The per-lane set-up is the portable form's own code.
        let lanes = self.lane_geometry(yaw);
        let load = |a: &[f32; PARTICLE_LANES]| -> [__m256; HALVES] {
            // SAFETY: each half reads 8 of the array's 16 values.
            std::array::from_fn(|h| unsafe { _mm256_loadu_ps(a.as_ptr().add(8 * h)) })
        };
        let (dxv, dyv) = (load(&lanes.dx), load(&lanes.dy));
        let zero = _mm256_setzero_ps();
        let (max_cv, max_rv) = (_mm256_set1_ps(max_c), _mm256_set1_ps(max_r));
        let width = _mm256_set1_epi32(m.width as i32);
        let magnitude = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff));
        let win = self.window;
        let mut colsum = [[zero; HALVES]; MAX_COLS];
        for r in win.row0..win.row0 + win.rows {
            let (x0, y0) = self.row_start(&lanes, r, x, y);
            let (x0v, y0v) = (load(&x0), load(&y0));
            let start = r * cols + win.col0;
            let row_obs = &observed[start..start + win.cols];
            for (c, (acc, &o)) in colsum[..win.cols].iter_mut().zip(row_obs).enumerate() {
                let cf = _mm256_set1_ps(c as f32);
                let ov = _mm256_set1_ps(o);
                for h in 0..HALVES {
                    let fx = _mm256_add_ps(x0v[h], _mm256_mul_ps(dxv[h], cf));
                    let fy = _mm256_add_ps(y0v[h], _mm256_mul_ps(dyv[h], cf));
                    let fx = _mm256_min_ps(_mm256_max_ps(fx, zero), max_cv);
                    let fy = _mm256_min_ps(_mm256_max_ps(fy, zero), max_rv);
                    let i = _mm256_add_epi32(
                        _mm256_mullo_epi32(_mm256_cvttps_epi32(fy), width),
                        _mm256_cvttps_epi32(fx),
                    );
                    // SAFETY: as in `abs_difference`: the coordinates are clamped to the map,
                    // so every index lies inside `data`.
                    let v = _mm256_i32gather_ps::<4>(data, i);
                    let d = _mm256_and_ps(_mm256_sub_ps(v, ov), magnitude);
                    acc[h] = _mm256_add_ps(acc[h], d);
                }
            }
        }
        let mut total = [zero; HALVES];
        for col in &colsum[..win.cols] {
            for (t, c) in total.iter_mut().zip(col) {
                *t = _mm256_add_ps(*t, *c);
            }
        }
        let mut out = [0.0f32; PARTICLE_LANES];
        for (h, t) in total.iter().enumerate() {
            _mm256_storeu_ps(out.as_mut_ptr().add(8 * h), *t);
        }
        out
    }
}

/// Whether [`MapPatch::abs_difference_lanes_avx2`] runs faster on this CPU than the compiled
/// portable form: timed once per process on a small synthetic map (a few milliseconds), as
/// gathers are fast on some CPUs and slow on others (microcode that mitigates gather data
/// sampling makes them several times slower). Both forms give the same bits, so the choice
/// changes only the speed. `RALLY_PF_GATHER` (`on`, `off`) decides instead.
pub fn gather_is_faster() -> bool {
    static CHOSEN: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *CHOSEN.get_or_init(|| match std::env::var("RALLY_PF_GATHER").as_deref() {
        Ok("on") => gather_available(),
        Ok("off") => false,
        _ => gather_available() && time_gather_against_portable(),
    })
}

fn gather_available() -> bool {
    crate::simd::VectorIsa::current() != crate::simd::VectorIsa::Baseline
}

/// Times both forms on the same particles, alternating, and compares their best rounds.
fn time_gather_against_portable() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        use std::hint::black_box;
        use std::time::Instant;
        let spec = LocalMapSpec::SMALL;
        let (w, h) = (240usize, 240usize);
        let map = GlobalCostMap {
            origin_x: 0.0,
            origin_y: 0.0,
            px_per_m: 10.0,
            width: w,
            height: h,
            data: (0..w * h)
                .map(|i| ((i as u32).wrapping_mul(2_654_435_761) >> 22) as f32 / 1024.0)
                .collect(),
        };
        let patch = MapPatch::new(&map, spec);
        let observed = vec![0.5f32; spec.rows * spec.cols];
        let groups = 16;
        let lanes = |g: usize, f: &dyn Fn(usize) -> f32| -> [f32; PARTICLE_LANES] {
            std::array::from_fn(|l| f(g * PARTICLE_LANES + l))
        };
        let time = |gather: bool| {
            let t0 = Instant::now();
            for g in 0..groups {
                let x = lanes(g, &|i| 12.0 + 0.01 * i as f32);
                let y = lanes(g, &|i| 12.0 - 0.013 * i as f32);
                let yaw = lanes(g, &|i| 0.05 * i as f32);
                let sums = if gather {
                    // SAFETY: `gather_available` checked the CPU for AVX2 and FMA.
                    unsafe { patch.abs_difference_lanes_avx2(&x, &y, &yaw, &observed) }
                } else {
                    crate::simd::run(PortableLanes {
                        patch: &patch,
                        x: &x,
                        y: &y,
                        yaw: &yaw,
                        observed: &observed,
                    })
                };
                black_box(sums);
            }
            t0.elapsed()
        };
        let (mut best_gather, mut best_portable) = (u128::MAX, u128::MAX);
        for _ in 0..5 {
            best_gather = best_gather.min(time(true).as_nanos());
            best_portable = best_portable.min(time(false).as_nanos());
        }
        best_gather < best_portable
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// The portable form as a [`crate::simd::Kernel`], compiled for the CPU's vector set.
pub(crate) struct PortableLanes<'a> {
    pub patch: &'a MapPatch,
    pub x: &'a [f32; PARTICLE_LANES],
    pub y: &'a [f32; PARTICLE_LANES],
    pub yaw: &'a [f32; PARTICLE_LANES],
    pub observed: &'a [f32],
}

impl crate::simd::Kernel for PortableLanes<'_> {
    type Output = [f32; PARTICLE_LANES];
    #[inline(always)]
    fn run(self) -> [f32; PARTICLE_LANES] {
        self.patch
            .abs_difference_lanes(self.x, self.y, self.yaw, self.observed)
    }
}

/// Mean absolute difference of two local maps (the paper's 1 - accuracy).
pub fn mean_abs_difference(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum::<f32>() / a.len().max(1) as f32
}

#[cfg(test)]
mod tests {
    use super::*;
    use tracks::Track;

    #[test]
    fn the_true_pose_matches_its_own_slice_and_a_wrong_one_does_not() {
        let track =
            Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../tracks/gtarf.yaml")).unwrap();
        let map = GlobalCostMap::from_track(&track);
        let spec = LocalMapSpec::SMALL;
        let patch = MapPatch::new(&map, spec);
        let p = track.centreline().point_at(40.0);
        let yaw = track.centreline().heading_at(40.0);
        let observed = map.local_slice(&spec, [p[0], p[1], yaw]);
        let n = (spec.rows * spec.cols) as f32;
        let at_truth = patch.abs_difference(p[0] as f32, p[1] as f32, yaw as f32, &observed) / n;
        let shifted = patch.abs_difference(
            p[0] as f32 + 1.0,
            p[1] as f32 - 0.5,
            yaw as f32 + 0.2,
            &observed,
        ) / n;
        // Nearest against bilinear: a few hundredths at most at the truth.
        assert!(at_truth < 0.03, "at the truth {at_truth}");
        assert!(
            shifted > at_truth + 0.05,
            "shifted {shifted} vs truth {at_truth}"
        );
    }

    #[test]
    fn the_lane_form_equals_the_one_particle_form_bit_for_bit() {
        let track =
            Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../tracks/gtarf.yaml")).unwrap();
        let map = GlobalCostMap::from_track(&track);
        let spec = LocalMapSpec::SMALL;
        let patch = MapPatch::new(&map, spec);
        let p = track.centreline().point_at(70.0);
        let observed = map.local_slice(&spec, [p[0], p[1], 0.3]);
        let mut xs = [0.0f32; PARTICLE_LANES];
        let mut ys = [0.0f32; PARTICLE_LANES];
        let mut yaws = [0.0f32; PARTICLE_LANES];
        for l in 0..PARTICLE_LANES {
            xs[l] = p[0] as f32 + 0.37 * l as f32 - 3.0;
            ys[l] = p[1] as f32 - 0.21 * l as f32 + 1.0;
            yaws[l] = -3.0 + 0.4 * l as f32;
        }
        let lanes = patch.abs_difference_lanes(&xs, &ys, &yaws, &observed);
        for l in 0..PARTICLE_LANES {
            let one = patch.abs_difference(xs[l], ys[l], yaws[l], &observed);
            assert_eq!(lanes[l].to_bits(), one.to_bits(), "lane {l}");
        }
    }

    /// gtarf, its cost map, the small local map and the paper's 35 x 25 crop of it.
    fn gtarf_with_crop() -> (Track, GlobalCostMap, LocalMapSpec, WindowBounds) {
        let track =
            Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../tracks/gtarf.yaml")).unwrap();
        let map = GlobalCostMap::from_track(&track);
        let spec = LocalMapSpec::SMALL;
        let window = crate::pf::ImageWindow { rows: 35, cols: 25 }
            .resolve(spec)
            .unwrap();
        (track, map, spec, window)
    }

    #[test]
    fn the_gather_form_equals_the_portable_form_bit_for_bit() {
        if !gather_available() {
            return;
        }
        let (track, map, spec, window) = gtarf_with_crop();
        for patch in [
            MapPatch::new(&map, spec),
            MapPatch::new(&map, spec).with_window(window),
        ] {
            // Enough particles that a form rounding one coordinate otherwise (a fused
            // multiply-add, say) moves some lookup to the next pixel: 300 groups of 16 at
            // scattered poses along the track.
            for k in 0..300u32 {
                let s = 0.61 * k as f64;
                let p = track.centreline().point_at(s);
                let mut observed = map.local_slice(&spec, [p[0], p[1], 0.7 * k as f64]);
                // Values no map has, and a few far off the track (clamped at the border).
                observed[3] = 0.37;
                observed[100] = -2.0;
                let jitter = |l: usize, salt: u32| {
                    let h = (k * 16 + l as u32 + salt).wrapping_mul(2_654_435_761);
                    (h >> 8) as f32 / (1u32 << 24) as f32 - 0.5
                };
                let xs = std::array::from_fn(|l| p[0] as f32 + 3.0 * jitter(l, 1));
                let ys = std::array::from_fn(|l| p[1] as f32 + 3.0 * jitter(l, 7));
                let mut yaws: [f32; PARTICLE_LANES] = std::array::from_fn(|l| 7.0 * jitter(l, 13));
                yaws[2] = 40.0;
                let mut far = xs;
                far[5] = 1.0e4;
                far[9] = -1.0e4;
                for xs in [xs, far] {
                    let portable = patch.abs_difference_lanes(&xs, &ys, &yaws, &observed);
                    // SAFETY: `gather_available` checked the CPU.
                    let gather =
                        unsafe { patch.abs_difference_lanes_avx2(&xs, &ys, &yaws, &observed) };
                    for l in 0..PARTICLE_LANES {
                        assert_eq!(gather[l].to_bits(), portable[l].to_bits(), "lane {l}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_window_compares_only_its_own_pixels() {
        let (track, map, spec, window) = gtarf_with_crop();
        assert_eq!((window.row0, window.col0), (21, 7));
        let full = MapPatch::new(&map, spec);
        let patch = MapPatch::new(&map, spec).with_window(window);
        let p = track.centreline().point_at(120.0);
        let yaw = track.centreline().heading_at(120.0) as f32;
        let truth = map.local_slice(&spec, [p[0], p[1], yaw as f64]);
        // Garbage outside the window changes the full comparison, not the windowed one.
        let mut observed = truth.clone();
        for r in 0..spec.rows {
            for c in 0..spec.cols {
                let inside = (window.row0..window.row0 + window.rows).contains(&r)
                    && (window.col0..window.col0 + window.cols).contains(&c);
                if !inside {
                    observed[r * spec.cols + c] = 7.0;
                }
            }
        }
        let (x, y) = (p[0] as f32 + 0.3, p[1] as f32 - 0.2);
        let clean = patch.abs_difference(x, y, yaw, &truth);
        assert_eq!(patch.abs_difference(x, y, yaw, &observed), clean);
        assert!(full.abs_difference(x, y, yaw, &observed) > clean + 100.0);
        // Lanes agree with the one-particle form under a window too.
        let xs = std::array::from_fn(|l| x + 0.1 * l as f32);
        let ys = [y; PARTICLE_LANES];
        let yaws = [yaw; PARTICLE_LANES];
        let lanes = patch.abs_difference_lanes(&xs, &ys, &yaws, &observed);
        for l in 0..PARTICLE_LANES {
            let one = patch.abs_difference(xs[l], ys[l], yaws[l], &observed);
            assert_eq!(lanes[l].to_bits(), one.to_bits(), "lane {l}");
        }
    }

    #[test]
    fn windows_outside_the_map_are_refused() {
        let spec = LocalMapSpec::SMALL;
        use crate::pf::ImageWindow;
        assert!(ImageWindow { rows: 56, cols: 40 }.resolve(spec).is_ok());
        assert!(ImageWindow { rows: 0, cols: 25 }.resolve(spec).is_err());
        assert!(ImageWindow { rows: 57, cols: 25 }.resolve(spec).is_err());
        assert!(ImageWindow { rows: 35, cols: 41 }
            .resolve(spec)
            .unwrap_err()
            .contains("cols"));
    }
}

use crate::padded_map::PaddedMap;
use tracks::GlobalCostMap;

/// The global cost map as the rollout loops read it: bilinear, with a one-pixel border of 1s.
///
/// A point off the map reads the nearest point of the map's edge, border included: 1 beyond its
/// first row and column, its last row or column beyond the others. A track's cost map is 1 along
/// all its edges (off the track), so every point off it reads 1.
#[derive(Debug, Clone)]
pub struct MapView {
    map: PaddedMap,
}

impl MapView {
    /// Copies `map` with a border.
    ///
    /// # Panics
    /// If the map has 2^31 pixels or more (see `PaddedMap::new`).
    pub fn new(map: &GlobalCostMap) -> Self {
        MapView {
            map: PaddedMap::new(map, 1),
        }
    }

    /// Bilinear value at (x, y); points outside the map read the border (1).
    #[inline(always)]
    pub fn value(&self, x: f32, y: f32) -> f32 {
        self.reader().bilinear(x, y)
    }

    /// The map's dimensions and data as plain values, for a loop to copy into its locals.
    #[inline(always)]
    pub(crate) fn reader(&self) -> MapReader<'_> {
        let m = &self.map;
        MapReader {
            origin_x: m.origin_x,
            origin_y: m.origin_y,
            px_per_m: m.px_per_m,
            width: m.width as i32,
            max_x: (m.width - 2) as f32,
            max_y: (m.height - 2) as f32,
            data: &m.data,
        }
    }
}

/// A copy of a [`MapView`]'s dimensions (reading them through a reference inside a loop keeps
/// the loop scalar) with branch-free bilinear reads.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MapReader<'a> {
    origin_x: f32,
    origin_y: f32,
    px_per_m: f32,
    width: i32,
    max_x: f32,
    max_y: f32,
    data: &'a [f32],
}

impl MapReader<'_> {
    /// Bilinear value at (x, y), clamped onto the map (whose border reads 1).
    #[inline(always)]
    pub fn bilinear(self, x: f32, y: f32) -> f32 {
        // Clamp in float first (max and min map a NaN coordinate to the border), then convert
        // without the saturating cast's checks and index in 32 bits: the lane loop then uses the
        // CPU's 16-wide gathers.
        let fx = ((x - self.origin_x) * self.px_per_m)
            .max(0.0)
            .min(self.max_x);
        let fy = ((y - self.origin_y) * self.px_per_m)
            .max(0.0)
            .min(self.max_y);
        // SAFETY: 0 <= fx <= width - 2 and 0 <= fy <= height - 2 (finite, far below 2^31).
        let (c, r) = unsafe { (fx.to_int_unchecked::<i32>(), fy.to_int_unchecked::<i32>()) };
        let (tx, ty) = (fx - c as f32, fy - r as f32);
        // Every index in 32 bits: a 64-bit one halves the width of the gathers.
        let w = self.width;
        let i = r * w + c;
        debug_assert!(((i + w + 1) as usize) < self.data.len());
        // SAFETY: c <= width - 2 and r <= height - 2 (the clamps above), so the largest index
        // read, i + width + 1, is at most width * height - 1.
        let (a, b, cc, d) = unsafe {
            let at = |k: i32| *self.data.get_unchecked(k as usize);
            (at(i), at(i + 1), at(i + w), at(i + w + 1))
        };
        let top = a + (b - a) * tx;
        let bottom = cc + (d - cc) * tx;
        top + (bottom - top) * ty
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3 x 3 map as a track's: 1 along its edges, 0 inside.
    fn track_like() -> MapView {
        let mut data = vec![1.0; 9];
        data[4] = 0.0;
        MapView::new(&GlobalCostMap {
            origin_x: -1.0,
            origin_y: -1.0,
            px_per_m: 1.0,
            width: 3,
            height: 3,
            data,
        })
    }

    #[test]
    fn reads_on_the_map_are_bilinear() {
        let m = track_like();
        assert_eq!(m.value(0.0, 0.0), 0.0);
        assert_eq!(m.value(0.5, 0.0), 0.5);
        assert_eq!(m.value(0.0, -0.25), 0.25);
    }

    #[test]
    fn every_point_off_a_track_map_reads_1_nan_and_infinity_included() {
        let m = track_like();
        for (x, y) in [
            (f32::NAN, 0.0),
            (0.0, f32::NAN),
            (f32::NAN, f32::NAN),
            (f32::INFINITY, 0.0),
            (f32::NEG_INFINITY, 0.0),
            (0.0, f32::INFINITY),
            (0.0, f32::NEG_INFINITY),
            (1e30, -1e30),
            (-1e30, 1e30),
            (10.0, 0.0),
            (-10.0, 0.0),
            (0.0, 10.0),
            (0.0, -10.0),
        ] {
            assert_eq!(m.value(x, y), 1.0, "at ({x}, {y})");
        }
    }
}

use tracks::GlobalCostMap;

/// A compact copy of a global cost map for the rollout loops: dimensions held by value (reading
/// them through a reference inside the loop keeps it scalar) and a one-pixel border of 1s so
/// that lookups clamp their index instead of testing bounds.
#[derive(Debug, Clone)]
pub struct MapView {
    origin_x: f32,
    origin_y: f32,
    px_per_m: f32,
    width: usize,
    height: usize,
    data: Vec<f32>,
}

impl MapView {
    /// Copies `map` with a border.
    pub fn new(map: &GlobalCostMap) -> Self {
        let (w, h) = (map.width + 2, map.height + 2);
        let mut data = vec![1.0f32; w * h];
        for r in 0..map.height {
            data[(r + 1) * w + 1..(r + 1) * w + 1 + map.width]
                .copy_from_slice(&map.data[r * map.width..(r + 1) * map.width]);
        }
        MapView {
            origin_x: map.origin_x as f32 - 1.0 / map.px_per_m as f32,
            origin_y: map.origin_y as f32 - 1.0 / map.px_per_m as f32,
            px_per_m: map.px_per_m as f32,
            width: w,
            height: h,
            data,
        }
    }

    /// Bilinear value at (x, y); points outside the map read the border (1).
    #[inline(always)]
    pub fn value(&self, x: f32, y: f32) -> f32 {
        let max_x = (self.width - 2) as f32;
        let max_y = (self.height - 2) as f32;
        // Clamp in float first: a saturating float-to-int cast would keep the loop scalar.
        let fx = ((x - self.origin_x) * self.px_per_m).clamp(0.0, max_x);
        let fy = ((y - self.origin_y) * self.px_per_m).clamp(0.0, max_y);
        let (c, r) = (fx as usize, fy as usize);
        let (tx, ty) = (fx - c as f32, fy - r as f32);
        let i = r * self.width + c;
        let d = &self.data;
        let top = d[i] + (d[i + 1] - d[i]) * tx;
        let bottom = d[i + self.width] + (d[i + self.width + 1] - d[i + self.width]) * tx;
        top + (bottom - top) * ty
    }
}

use crate::padded_map::PaddedMap;
use tracks::GlobalCostMap;

/// The global cost map as the rollout loops read it: bilinear, with a one-pixel border of 1s.
#[derive(Debug, Clone)]
pub struct MapView {
    map: PaddedMap,
}

impl MapView {
    /// Copies `map` with a border.
    pub fn new(map: &GlobalCostMap) -> Self {
        MapView {
            map: PaddedMap::new(map, 1),
        }
    }

    /// Bilinear value at (x, y); points outside the map read the border (1).
    #[inline(always)]
    pub fn value(&self, x: f32, y: f32) -> f32 {
        let m = &self.map;
        let max_x = (m.width - 2) as f32;
        let max_y = (m.height - 2) as f32;
        // Clamp in float first: a saturating float-to-int cast would keep the loop scalar.
        let fx = ((x - m.origin_x) * m.px_per_m).clamp(0.0, max_x);
        let fy = ((y - m.origin_y) * m.px_per_m).clamp(0.0, max_y);
        let (c, r) = (fx as usize, fy as usize);
        let (tx, ty) = (fx - c as f32, fy - r as f32);
        let i = r * m.width + c;
        let d = &m.data;
        let top = d[i] + (d[i + 1] - d[i]) * tx;
        let bottom = d[i + m.width] + (d[i + m.width + 1] - d[i + m.width]) * tx;
        top + (bottom - top) * ty
    }
}

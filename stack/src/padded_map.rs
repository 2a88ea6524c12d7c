use tracks::GlobalCostMap;

/// A global cost map copied to f32 with a border of 1s (off track) `pad` pixels wide, for the
/// hot loops: with the border, lookups clamp their index instead of testing bounds, and the
/// dimensions are plain values to copy into locals (reading them through a reference inside a
/// loop keeps it scalar).
#[derive(Debug, Clone)]
pub(crate) struct PaddedMap {
    /// Map x of pixel column 0, m.
    pub origin_x: f32,
    /// Map y of pixel row 0, m.
    pub origin_y: f32,
    /// Pixels per metre.
    pub px_per_m: f32,
    /// Columns, border included.
    pub width: usize,
    /// Rows, border included.
    pub height: usize,
    /// Row-major values.
    pub data: Vec<f32>,
}

impl PaddedMap {
    /// Copies `map` inside a border `pad` pixels wide.
    ///
    /// # Panics
    /// If the padded map has 2^31 pixels or more: the hot loops index it with 32-bit integers
    /// and unchecked reads, which this bound keeps sound. (Track files are limited to 2^26
    /// cells, tracks/README.md.)
    pub fn new(map: &GlobalCostMap, pad: usize) -> Self {
        let (w, h) = (map.width + 2 * pad, map.height + 2 * pad);
        assert!(
            w.checked_mul(h).is_some_and(|n| n < i32::MAX as usize),
            "the padded map must index with 32 bits"
        );
        let mut data = vec![1.0f32; w * h];
        for r in 0..map.height {
            data[(r + pad) * w + pad..(r + pad) * w + pad + map.width]
                .copy_from_slice(&map.data[r * map.width..(r + 1) * map.width]);
        }
        PaddedMap {
            origin_x: (map.origin_x - pad as f64 / map.px_per_m) as f32,
            origin_y: (map.origin_y - pad as f64 / map.px_per_m) as f32,
            px_per_m: map.px_per_m as f32,
            width: w,
            height: h,
            data,
        }
    }
}

use crate::TerrainSpec;

/// Number of waves summed into the terrain.
const WAVES: usize = 6;

/// The ground height as a smooth function of position: a sum of plane waves with seeded
/// directions, wavelengths and phases, scaled so that the peak never exceeds the amplitude.
#[derive(Debug, Clone)]
pub struct Terrain {
    waves: Vec<[f64; 4]>, // (kx, ky, phase, amplitude)
}

impl Terrain {
    /// Builds the terrain a spec describes.
    pub fn new(spec: &TerrainSpec) -> Self {
        let mut rng = msgs_free_rng(spec.seed);
        let waves = if spec.amplitude <= 0.0 {
            Vec::new()
        } else {
            (0..WAVES)
                .map(|_| {
                    let dir = rng() * std::f64::consts::TAU;
                    let wl = spec.wavelength * (0.6 + 0.8 * rng());
                    let k = std::f64::consts::TAU / wl;
                    [
                        k * dir.cos(),
                        k * dir.sin(),
                        rng() * std::f64::consts::TAU,
                        spec.amplitude / WAVES as f64,
                    ]
                })
                .collect()
        };
        Terrain { waves }
    }

    /// Flat ground.
    pub fn flat() -> Self {
        Terrain { waves: Vec::new() }
    }

    /// Ground height at (x, y), metres.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        self.waves
            .iter()
            .map(|w| w[3] * (w[0] * x + w[1] * y + w[2]).sin())
            .sum()
    }
}

/// A small local generator (SplitMix64) so that `tracks` depends on no crate of ours.
fn msgs_free_rng(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed ^ 0x5eed_7e11_a1a2_0001;
    move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

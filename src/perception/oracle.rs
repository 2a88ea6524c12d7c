use msgs::{derive_seed, SplitMix64};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use tracks::{GlobalCostMap, LocalMapSpec};

/// Degradations of the oracle cost map, set in the scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OracleFile {
    /// White noise added to every pixel (then clipped to 0..1).
    pub pixel_noise: f32,
    /// Passes of a 3x3 box blur.
    pub blur_passes: u32,
    /// Random rectangular occlusions per frame (filled with 0.5, "unknown").
    pub occlusions: u32,
    /// Side of an occlusion, pixels.
    pub occlusion_px: usize,
    /// Probability that a frame is dropped.
    pub drop_probability: f64,
    /// Frames of lag: the map delivered is the one of this many frames ago.
    pub lag_frames: usize,
}

impl Default for OracleFile {
    fn default() -> Self {
        OracleFile {
            pixel_noise: 0.0,
            blur_passes: 0,
            occlusions: 0,
            occlusion_px: 10,
            drop_probability: 0.0,
            lag_frames: 0,
        }
    }
}

/// The `oracle` perception source: the true local cost map cut from the schematic map at the
/// true pose (what a perfect network would output), degraded on request. It isolates the
/// estimator and controller from the network.
pub struct OraclePerception {
    map: GlobalCostMap,
    spec: LocalMapSpec,
    settings: OracleFile,
    rng: SplitMix64,
    history: VecDeque<Vec<f32>>,
}

impl OraclePerception {
    /// A source on `map` producing `spec` maps; its randomness derives from the run's seed.
    pub fn new(map: GlobalCostMap, spec: LocalMapSpec, settings: OracleFile, seed: u64) -> Self {
        OraclePerception {
            map,
            spec,
            settings,
            rng: SplitMix64::new(derive_seed(seed, "perception.oracle")),
            history: VecDeque::new(),
        }
    }

    /// The map for a frame taken at the true pose (x, y, yaw), or `None` when the frame is dropped.
    pub fn perceive(&mut self, pose: [f64; 3]) -> Option<Vec<f32>> {
        let mut m = self.map.local_slice(&self.spec, pose);
        let (cols, rows) = (self.spec.cols, self.spec.rows);
        for _ in 0..self.settings.blur_passes {
            m = box_blur(&m, cols, rows);
        }
        for _ in 0..self.settings.occlusions {
            let side = self.settings.occlusion_px.min(cols).min(rows);
            let c0 = (self.rng.next_f64() * (cols - side + 1) as f64) as usize;
            let r0 = (self.rng.next_f64() * (rows - side + 1) as f64) as usize;
            for r in r0..r0 + side {
                m[r * cols + c0..r * cols + c0 + side]
                    .iter_mut()
                    .for_each(|v| *v = 0.5);
            }
        }
        if self.settings.pixel_noise > 0.0 {
            for v in &mut m {
                *v = (*v + self.settings.pixel_noise * self.rng.next_normal() as f32)
                    .clamp(0.0, 1.0);
            }
        }
        self.history.push_back(m);
        while self.history.len() > self.settings.lag_frames + 1 {
            self.history.pop_front();
        }
        let dropped = self.settings.drop_probability > 0.0
            && self.rng.next_f64() < self.settings.drop_probability;
        if dropped || self.history.len() <= self.settings.lag_frames {
            return None;
        }
        self.history.front().cloned()
    }
}

fn box_blur(m: &[f32], cols: usize, rows: usize) -> Vec<f32> {
    let mut out = vec![0.0; m.len()];
    for r in 0..rows {
        for c in 0..cols {
            let (mut s, mut n) = (0.0, 0.0);
            for rr in r.saturating_sub(1)..(r + 2).min(rows) {
                for cc in c.saturating_sub(1)..(c + 2).min(cols) {
                    s += m[rr * cols + cc];
                    n += 1.0;
                }
            }
            out[r * cols + c] = s / n;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use tracks::Track;

    fn source(settings: OracleFile) -> (OraclePerception, [f64; 3], Vec<f32>) {
        let track = Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/oval.yaml")).unwrap();
        let map = GlobalCostMap::from_track(&track);
        let p = track.centreline().point_at(5.0);
        let pose = [p[0], p[1], track.centreline().heading_at(5.0)];
        let truth = map.local_slice(&LocalMapSpec::SMALL, pose);
        (
            OraclePerception::new(map, LocalMapSpec::SMALL, settings, 1),
            pose,
            truth,
        )
    }

    #[test]
    fn a_clean_oracle_returns_the_true_map() {
        let (mut o, pose, truth) = source(OracleFile::default());
        assert_eq!(o.perceive(pose).unwrap(), truth);
    }

    #[test]
    fn degradations_take_effect() {
        let (mut o, pose, truth) = source(OracleFile {
            pixel_noise: 0.1,
            ..OracleFile::default()
        });
        let m = o.perceive(pose).unwrap();
        let d = stack::pf::mean_abs_difference(&m, &truth);
        assert!(d > 0.03 && d < 0.15, "noise {d}");
        let (mut o, pose, _) = source(OracleFile {
            lag_frames: 2,
            ..OracleFile::default()
        });
        assert!(
            o.perceive(pose).is_none() && o.perceive(pose).is_none() && o.perceive(pose).is_some()
        );
        let (mut o, pose, _) = source(OracleFile {
            drop_probability: 1.0,
            ..OracleFile::default()
        });
        assert!(o.perceive(pose).is_none());
        let (mut o, pose, truth) = source(OracleFile {
            occlusions: 3,
            occlusion_px: 8,
            ..OracleFile::default()
        });
        let m = o.perceive(pose).unwrap();
        assert!(m.iter().filter(|v| **v == 0.5).count() >= 64 && m != truth);
    }
}

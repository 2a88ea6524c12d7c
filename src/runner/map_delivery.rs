//! What reaches the filter of a measurement's map: the faults of its frame's time, the image
//! guard, corruption. One piece of code for the closed loop and for replay, so that a replay
//! with the recorded settings hands the filter the very maps the run did.

use super::{MapFaults, Measurement};
use crate::faults::CorruptMode;
use crate::scenario::ImageGuardFile;
use msgs::{derive_seed, SplitMix64};

/// Decides, measurement by measurement, the map the filter is given.
pub struct MapDelivery {
    guard: ImageGuardFile,
    /// The last map delivered (a frozen camera gives oracle perception this one again).
    last: Option<Vec<f32>>,
    rng: SplitMix64,
    cols: usize,
}

impl MapDelivery {
    /// Delivery under `guard`; corruption noise draws from the run's `seed`; maps are `cols`
    /// wide.
    pub fn new(guard: ImageGuardFile, seed: u64, cols: usize) -> Self {
        MapDelivery {
            guard,
            last: None,
            rng: SplitMix64::new(derive_seed(seed, "faults.corrupt_map")),
            cols,
        }
    }

    /// The map the filter receives of `m` (none: nothing to update with). `network` says
    /// whether the map came from a network, which sees camera faults in the frames themselves;
    /// oracle perception is told of a blacked-out (no map) or frozen (the last map again) camera.
    pub fn deliver(&mut self, m: &Measurement, network: bool) -> Option<Vec<f32>> {
        let g = &self.guard;
        // The guard, when on: a black, saturated or frozen frame carries nothing.
        let unreadable = m.frame.is_some_and(|l| {
            l.mean < g.black_level || l.saturated > g.saturated_fraction || l.frozen
        });
        let faults: &MapFaults = &m.faults;
        let delivered = if (!network && faults.blackout) || (g.enabled && unreadable) {
            None
        } else if !network && faults.frozen && self.last.is_some() {
            self.last.clone()
        } else {
            m.map.clone().map(|mut map| {
                self.corrupt(&faults.corrupt, &mut map);
                map
            })
        };
        if let Some(map) = &delivered {
            self.last = Some(map.clone());
        }
        delivered
    }

    fn corrupt(&mut self, corrupt: &[(CorruptMode, f64)], map: &mut [f32]) {
        for &(mode, amount) in corrupt {
            match mode {
                CorruptMode::Noise => {
                    for v in map.iter_mut() {
                        *v = (*v + amount as f32 * self.rng.next_normal() as f32).clamp(0.0, 1.0);
                    }
                }
                CorruptMode::Zero => map.iter_mut().for_each(|v| *v = 0.0),
                CorruptMode::Invert => map.iter_mut().for_each(|v| *v = 1.0 - *v),
                CorruptMode::Shift => {
                    let k = amount.round() as usize;
                    for row in map.chunks_mut(self.cols) {
                        row.rotate_right(k.min(self.cols));
                    }
                }
            }
        }
    }
}

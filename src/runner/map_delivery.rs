//! What reaches the filter of a measurement's map: the faults of its frame's time, the image
//! guard, corruption. One piece of code for the closed loop and for replay, so that a replay
//! with the recorded settings hands the filter the very maps the run did.

use super::{MapFaults, Measurement};
use crate::faults::CorruptMode;
use crate::scenario::ImageGuardFile;
use msgs::{derive_seed, SplitMix64};

/// A map handed to the filter.
pub struct Delivered {
    /// The map.
    pub map: Vec<f32>,
    /// Whether it is the very map perception made (not corrupted, not the last map again).
    pub as_made: bool,
}

impl MapFaults {
    /// Whether [`MapDelivery::deliver`] hands over the map perception makes under these faults
    /// as it was made (for a network's map when `network`), if it hands one over at all: no
    /// corruption, and for oracle perception no blackout or frozen camera. Known when the frame
    /// is taken, so work on the map can be done before it is delivered.
    pub fn leave_map_as_made(&self, network: bool) -> bool {
        self.corrupt.is_empty() && (network || !(self.blackout || self.frozen))
    }
}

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
    pub fn deliver(&mut self, m: &Measurement, network: bool) -> Option<Delivered> {
        let g = &self.guard;
        // The guard, when on: a black, saturated or frozen frame carries nothing.
        let unreadable = m.frame.is_some_and(|l| {
            l.mean < g.black_level || l.saturated > g.saturated_fraction || l.frozen
        });
        let faults: &MapFaults = &m.faults;
        let delivered = if (!network && faults.blackout) || (g.enabled && unreadable) {
            None
        } else if !network && faults.frozen && self.last.is_some() {
            self.last.clone().map(|map| Delivered {
                map,
                as_made: false,
            })
        } else {
            m.map.clone().map(|mut map| {
                self.corrupt(&faults.corrupt, &mut map);
                Delivered {
                    map,
                    as_made: faults.corrupt.is_empty(),
                }
            })
        };
        if let Some(d) = &delivered {
            self.last = Some(d.map.clone());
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

#[cfg(test)]
mod tests {
    use super::*;

    fn measurement(faults: MapFaults, value: f32) -> Measurement {
        Measurement {
            id: 1,
            faults,
            map: Some(vec![value; 40 * 56]),
            pose: msgs::Pose2::default(),
            frame_stamp: None,
            frame: None,
            scored: None,
        }
    }

    /// What the vision stage predicts when the frame is taken (`leave_map_as_made`) is what
    /// delivery then does, for every camera fault, corruption and perception source, with and
    /// without a map delivered before: a map predicted as made comes out as made, bit for bit.
    #[test]
    fn the_prediction_at_the_frame_agrees_with_delivery() {
        let corruptions = [
            vec![],
            vec![(CorruptMode::Zero, 0.0)],
            vec![(CorruptMode::Shift, 2.0)],
        ];
        let mut predicted_as_made = 0;
        for network in [false, true] {
            for blackout in [false, true] {
                for frozen in [false, true] {
                    for corrupt in &corruptions {
                        for earlier in [false, true] {
                            let faults = MapFaults {
                                blackout,
                                frozen,
                                corrupt: corrupt.clone(),
                            };
                            let mut d = MapDelivery::new(ImageGuardFile::default(), 3, 40);
                            if earlier {
                                d.deliver(&measurement(MapFaults::default(), 0.25), network);
                            }
                            let m = measurement(faults.clone(), 0.75);
                            let out = d.deliver(&m, network);
                            if faults.leave_map_as_made(network) {
                                predicted_as_made += 1;
                                let out = out.expect("a map as made is delivered");
                                assert!(out.as_made, "{faults:?}, network {network}");
                                assert_eq!(Some(out.map), m.map, "{faults:?}");
                            } else if let Some(out) = out {
                                if out.as_made {
                                    // Only where the prediction is cautious: oracle perception
                                    // with a frozen camera and no map before gets the new one.
                                    assert!(!network && frozen && !blackout && !earlier);
                                    assert!(corrupt.is_empty());
                                }
                            }
                        }
                    }
                }
            }
        }
        assert_eq!(
            predicted_as_made,
            2 + 8,
            "oracle clean, network any camera fault"
        );
    }
}

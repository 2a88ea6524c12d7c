//! Generated tracks, kept once made: a sweep over generated tracks resolves every point's
//! scenario (when it loads, and again when it runs), and many points share a track, while making
//! one (tracks::generate, with its retries) takes tens of milliseconds. The generator is
//! deterministic in its spec, so a kept track is the one that would be made again.

use std::sync::{Arc, Mutex};
use tracks::generate::{GenerateError, GenerateSpec};
use tracks::Track;

/// How many tracks are kept: more than any shipped sweep draws (30), and a bound on the memory
/// of a long sweep over many seeds (a track is a few hundred kB).
const KEPT: usize = 64;

/// A spec by its bits (its lengths are floats).
type SpecKey = (u64, u64, [u64; 2], u64);

fn key(spec: &GenerateSpec) -> SpecKey {
    (
        spec.seed,
        spec.length_m.to_bits(),
        spec.width_m.map(f64::to_bits),
        spec.twist.to_bits(),
    )
}

/// The tracks made so far, oldest first.
static KEPT_TRACKS: Mutex<Vec<(SpecKey, Arc<Track>)>> = Mutex::new(Vec::new());

/// The track `spec` generates: made on first use, then shared.
pub(crate) fn generated_track(spec: &GenerateSpec) -> Result<Arc<Track>, GenerateError> {
    let k = key(spec);
    let kept = |list: &Vec<(SpecKey, Arc<Track>)>| {
        list.iter().find(|(kk, _)| *kk == k).map(|(_, t)| t.clone())
    };
    // A poisoned lock only means another thread panicked while holding it; the list itself is
    // always whole.
    if let Some(t) = kept(&KEPT_TRACKS.lock().unwrap_or_else(|e| e.into_inner())) {
        return Ok(t);
    }
    // Made outside the lock: other threads' lookups do not wait for it.
    let track = Arc::new(tracks::generate::generate(spec)?.track);
    let mut list = KEPT_TRACKS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(t) = kept(&list) {
        return Ok(t);
    }
    if list.len() == KEPT {
        list.remove(0);
    }
    list.push((k, track.clone()));
    Ok(track)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kept_track_is_shared_and_is_the_track_the_generator_makes() {
        let spec = GenerateSpec {
            seed: 7_001,
            ..GenerateSpec::default()
        };
        let (a, b) = (
            generated_track(&spec).unwrap(),
            generated_track(&spec).unwrap(),
        );
        assert!(Arc::ptr_eq(&a, &b), "the second use makes the track again");
        let fresh = tracks::generate::generate(&spec).unwrap().track;
        let (c, f) = (a.centreline(), fresh.centreline());
        assert_eq!(c.samples(), f.samples());
        for i in 0..c.samples() {
            assert_eq!(c.sample(i), f.sample(i), "sample {i}");
        }
        // Another spec is another track.
        let other = GenerateSpec {
            twist: spec.twist * 0.5,
            ..spec
        };
        assert!(!Arc::ptr_eq(&a, &generated_track(&other).unwrap()));
    }
}

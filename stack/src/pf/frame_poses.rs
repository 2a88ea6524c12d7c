//! The particles' poses at one frame's time and the image term's sums of a map at those poses:
//! the part of an image update that depends only on the map and on where each particle was
//! when the frame was taken, so that it can be computed as soon as the map exists, on any
//! thread, and applied when the map falls due.

use super::image_likelihood::{gather_is_faster, PortableLanes, PARTICLE_LANES};
use super::MapPatch;
use rayon::prelude::*;
use std::sync::Arc;

/// Particles handled by one task of the comparison.
const CHUNK: usize = 256;

/// Every particle's pose at one frame's time, in the order the particles had then (one x, y
/// and heading per particle: only the filter makes them).
#[derive(Debug, Clone, PartialEq)]
pub struct FramePoses {
    /// Map x, m.
    pub(super) px: Vec<f32>,
    /// Map y, m.
    pub(super) py: Vec<f32>,
    /// Heading, rad.
    pub(super) psi: Vec<f32>,
}

/// The image term's sums of one map at one frame's poses, one per particle: what
/// [`ParticleFilter::update_image_scored`](super::ParticleFilter::update_image_scored) maps
/// through the particles' ancestry instead of scoring the map itself.
#[derive(Debug, Clone)]
pub struct FrameScore {
    poses: Arc<FramePoses>,
    sums: Vec<f32>,
}

impl FrameScore {
    /// Scores `observed` on `patch` at `poses`, on the rayon pool the caller is in.
    pub fn of(poses: Arc<FramePoses>, patch: &MapPatch, observed: &[f32]) -> Self {
        let mut sums = Vec::new();
        poses.abs_difference_sums_into(patch, observed, &mut sums);
        FrameScore { poses, sums }
    }

    /// The poses scored at.
    pub fn poses(&self) -> &Arc<FramePoses> {
        &self.poses
    }

    /// The sums, in the poses' order.
    pub fn sums(&self) -> &[f32] {
        &self.sums
    }
}

impl FramePoses {
    /// Particles held.
    pub fn len(&self) -> usize {
        self.px.len()
    }

    /// Whether no particle is held.
    pub fn is_empty(&self) -> bool {
        self.px.is_empty()
    }

    /// The sum of absolute differences between `observed` and each particle's slice of the
    /// map, over `patch`'s window, in the particles' order, into `out` (resized to the
    /// particles held, so a kept buffer serves every map): see [`abs_difference_sums`].
    pub(super) fn abs_difference_sums_into(
        &self,
        patch: &MapPatch,
        observed: &[f32],
        out: &mut Vec<f32>,
    ) {
        out.resize(self.len(), 0.0);
        abs_difference_sums(patch, [&self.px, &self.py, &self.psi], observed, out);
    }
}

/// Writes into `out[k]` the sum over `patch`'s window of |slice_k - observed|, where slice_k is
/// the map cut at pose k of `poses` (x, y, yaw). Chunks of particles run as tasks of the rayon
/// pool the caller is in; each particle's sum depends on its own pose alone (the vector lanes
/// are independent), so the bits do not depend on the thread count or on which particles share
/// a vector.
///
/// # Panics
/// If `observed` is not in the patch's layout or the slices differ in length.
pub(super) fn abs_difference_sums(
    patch: &MapPatch,
    poses: [&[f32]; 3],
    observed: &[f32],
    out: &mut [f32],
) {
    let spec = patch.spec();
    assert_eq!(
        observed.len(),
        spec.rows * spec.cols,
        "the observed map has the patch's layout"
    );
    let [px, py, psi] = poses;
    assert!(
        px.len() == out.len() && py.len() == out.len() && psi.len() == out.len(),
        "one pose per sum"
    );
    // Decided once per process (the first call times both forms), here, before the work is
    // split across threads.
    let gather = gather_is_faster();
    out.par_chunks_mut(CHUNK)
        .enumerate()
        .for_each(|(k, out)| chunk_sums(patch, poses, observed, gather, k * CHUNK, out));
}

/// The sums of the particles from `base` on, one per element of `out`.
fn chunk_sums(
    patch: &MapPatch,
    poses: [&[f32]; 3],
    observed: &[f32],
    gather: bool,
    base: usize,
    out: &mut [f32],
) {
    let [px, py, psi] = poses;
    let mut groups = out.chunks_exact_mut(PARTICLE_LANES);
    let mut g0 = base;
    for group in &mut groups {
        let xs: &[f32; PARTICLE_LANES] = px[g0..g0 + PARTICLE_LANES].try_into().unwrap();
        let ys: &[f32; PARTICLE_LANES] = py[g0..g0 + PARTICLE_LANES].try_into().unwrap();
        let yaws: &[f32; PARTICLE_LANES] = psi[g0..g0 + PARTICLE_LANES].try_into().unwrap();
        group.copy_from_slice(&lane_sums(patch, xs, ys, yaws, observed, gather));
        g0 += PARTICLE_LANES;
    }
    let rest = groups.into_remainder();
    if !rest.is_empty() {
        // The last few particles ride in one more group, padded with copies of the last one;
        // lanes are independent, so the padding changes nothing.
        let last = g0 + rest.len() - 1;
        let lane = |v: &[f32], l: usize| v[(g0 + l).min(last)];
        let xs = std::array::from_fn(|l| lane(px, l));
        let ys = std::array::from_fn(|l| lane(py, l));
        let yaws = std::array::from_fn(|l| lane(psi, l));
        let sums = lane_sums(patch, &xs, &ys, &yaws, observed, gather);
        rest.copy_from_slice(&sums[..rest.len()]);
    }
}

/// The image term of `PARTICLE_LANES` particles, on the widest vector instructions available;
/// with `gather` (what [`gather_is_faster`] answered), the form written with AVX2 gathers.
#[inline]
fn lane_sums(
    patch: &MapPatch,
    x: &[f32; PARTICLE_LANES],
    y: &[f32; PARTICLE_LANES],
    yaw: &[f32; PARTICLE_LANES],
    observed: &[f32],
    gather: bool,
) -> [f32; PARTICLE_LANES] {
    #[cfg(target_arch = "x86_64")]
    if gather {
        // SAFETY: `gather_is_faster` answers true only on a CPU with AVX2 and FMA.
        return unsafe { patch.abs_difference_lanes_avx2(x, y, yaw, observed) };
    }
    let _ = gather;
    crate::simd::run(PortableLanes {
        patch,
        x,
        y,
        yaw,
        observed,
    })
}

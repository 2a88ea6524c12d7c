//! Sensor effects and faults applied to rendered frames: noise, vibration, motion blur,
//! blackout, frozen frames, exposure changes and glare.

use serde::{Deserialize, Serialize};

/// Effects every frame carries.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraEffects {
    /// Standard deviation of per-pixel sensor noise, in 8-bit levels.
    pub noise_std: f64,
    /// Standard deviation of the mount's vibration per frame, degrees (roll and pitch).
    pub vibration_deg: f64,
    /// Number of poses over the exposure that are averaged (1: no motion blur).
    pub motion_blur_samples: usize,
    /// Exposure time over which motion blur spreads, s.
    pub exposure_s: f64,
}

impl Default for CameraEffects {
    fn default() -> Self {
        CameraEffects {
            noise_std: 2.0,
            vibration_deg: 0.15,
            motion_blur_samples: 1,
            exposure_s: 0.01,
        }
    }
}

/// A fault that changes what the camera delivers while it is active.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum CameraFault {
    /// Every pixel black.
    Blackout,
    /// The previous frame again, with a new stamp.
    Frozen,
    /// Exposure multiplied by this gain (above 1 over-exposes).
    Exposure(f64),
    /// A bright veil and flare of this strength (0 to 1) from the sun's side of the image.
    Glare(f64),
    /// Extra sensor noise, standard deviation in 8-bit levels.
    Noise(f64),
}

/// Adds zero-mean sensor noise of standard deviation `std` (in 0-255 units) to every channel
/// value. Each value's draw is the sum of four 16-bit uniforms of one 64-bit random number,
/// centred and scaled to unit variance (Irwin-Hall of order 4): a normal's shape within 3.5
/// standard deviations at a twentieth of the cost of a Box-Muller draw, which at 61,440 values a
/// frame had cost more than rendering it.
pub fn add_noise(rgb: &mut [u8], std: f64, mut next_u64: impl FnMut() -> u64) {
    if std <= 0.0 {
        return;
    }
    // (sum of four U(0, 1) - 2) * sqrt(3) has unit variance.
    let scale = (std * 3f64.sqrt() / 65536.0) as f32;
    let offset = (std * 2.0 * 3f64.sqrt()) as f32;
    for v in rgb.iter_mut() {
        let r = next_u64();
        let sum = (r & 0xffff) + ((r >> 16) & 0xffff) + ((r >> 32) & 0xffff) + (r >> 48);
        let noisy = *v as f32 + (sum as f32 + 2.0) * scale - offset;
        *v = noisy.round().clamp(0.0, 255.0) as u8;
    }
}

/// Adds glare of `strength` centred on image point `centre` (pixels): a veil over the whole
/// image plus a bright flare that falls off over a third of the image width.
pub fn add_glare(rgb: &mut [u8], width: u32, height: u32, centre: [f64; 2], strength: f64) {
    let s = strength.clamp(0.0, 1.0);
    let sigma = width as f64 / 3.0;
    for y in 0..height {
        for x in 0..width {
            let (dx, dy) = (x as f64 + 0.5 - centre[0], y as f64 + 0.5 - centre[1]);
            let flare = (-(dx * dx + dy * dy) / (2.0 * sigma * sigma)).exp();
            let a = s * (0.35 + 0.65 * flare);
            let i = ((y * width + x) * 3) as usize;
            for v in &mut rgb[i..i + 3] {
                *v = (*v as f64 + a * (255.0 - *v as f64)).round() as u8;
            }
        }
    }
}

/// Averages equally sized frames byte by byte (motion blur over poses of one exposure).
pub fn average(frames: &[Vec<u8>]) -> Vec<u8> {
    let n = frames.len().max(1) as u32;
    (0..frames[0].len())
        .map(|i| ((frames.iter().map(|f| f[i] as u32).sum::<u32>() + n / 2) / n) as u8)
        .collect()
}

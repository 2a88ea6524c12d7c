use serde::{Deserialize, Serialize};

use crate::SimTime;

/// One camera frame: tightly packed 8-bit sRGB, rows top to bottom, 3 bytes a pixel.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct CameraFrame {
    /// Simulated time of the exposure.
    pub stamp: SimTime,
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// `width * height * 3` bytes.
    pub rgb: Vec<u8>,
}

impl CameraFrame {
    /// A black frame.
    pub fn black(stamp: SimTime, width: u32, height: u32) -> Self {
        CameraFrame {
            stamp,
            width,
            height,
            rgb: vec![0; (width * height * 3) as usize],
        }
    }

    /// The pixel at column `x`, row `y`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = ((y * self.width + x) * 3) as usize;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

//! Camera frames as files: one PNG a frame and contact sheets (a grid of frames) for people.

use super::write_atomic;
use crate::RallyError;
use image::{ImageEncoder, Rgb, RgbImage};
use msgs::CameraFrame;
use std::path::{Path, PathBuf};

/// The file name of a run's contact sheet in its directory.
pub const CONTACT_SHEET: &str = "frames.png";

/// Gap between frames on a contact sheet, pixels.
const SHEET_GAP: u32 = 2;

/// A frame encoded as PNG.
pub fn frame_png(frame: &CameraFrame) -> Result<Vec<u8>, image::ImageError> {
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes).write_image(
        &frame.rgb,
        frame.width,
        frame.height,
        image::ExtendedColorType::Rgb8,
    )?;
    Ok(bytes)
}

/// Lays `frames` (all the same size) out in a grid `columns` wide on a dark background.
pub fn contact_sheet(frames: &[CameraFrame], columns: usize) -> RgbImage {
    let Some(first) = frames.first() else {
        return RgbImage::new(1, 1);
    };
    let (w, h) = (first.width, first.height);
    let columns = columns.clamp(1, frames.len()) as u32;
    let rows = (frames.len() as u32).div_ceil(columns);
    let mut sheet = RgbImage::from_pixel(
        columns * (w + SHEET_GAP) + SHEET_GAP,
        rows * (h + SHEET_GAP) + SHEET_GAP,
        Rgb([24, 24, 24]),
    );
    for (k, f) in frames.iter().enumerate() {
        let (cx, cy) = (k as u32 % columns, k as u32 / columns);
        let (x0, y0) = (
            SHEET_GAP + cx * (w + SHEET_GAP),
            SHEET_GAP + cy * (h + SHEET_GAP),
        );
        for y in 0..h.min(f.height) {
            for x in 0..w.min(f.width) {
                sheet.put_pixel(x0 + x, y0 + y, Rgb(f.pixel(x, y)));
            }
        }
    }
    sheet
}

/// Writes an RGB image as PNG, whole or not at all.
pub fn write_png(path: &Path, img: &RgbImage) -> Result<(), RallyError> {
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(
            img.as_raw(),
            img.width(),
            img.height(),
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|e| RallyError::Output {
            path: path.to_owned(),
            message: e.to_string(),
        })?;
    write_atomic(path, &bytes)
}

/// Writes the frames of a run as `frames/NNNNNN.png` while it goes, and keeps a thinned set of
/// them for the contact sheet.
pub struct FrameWriter {
    dir: PathBuf,
    every: u64,
    seen: u64,
    written: u64,
    kept: Vec<CameraFrame>,
}

/// Frames kept for a run's contact sheet (the rest are dropped evenly as the run goes on).
const SHEET_FRAMES: usize = 48;

impl FrameWriter {
    /// A writer into `dir` (created) that saves every `every`-th frame.
    pub fn new(dir: &Path, every: u32) -> Result<Self, RallyError> {
        std::fs::create_dir_all(dir).map_err(|e| RallyError::io(dir, e))?;
        Ok(FrameWriter {
            dir: dir.to_owned(),
            every: every.max(1) as u64,
            seen: 0,
            written: 0,
            kept: Vec::new(),
        })
    }

    /// Takes one frame.
    pub fn push(&mut self, frame: &CameraFrame) -> Result<(), RallyError> {
        self.seen += 1;
        if !(self.seen - 1).is_multiple_of(self.every) {
            return Ok(());
        }
        let path = self.dir.join(format!("{:06}.png", self.written));
        let bytes = frame_png(frame).map_err(|e| RallyError::Output {
            path: path.clone(),
            message: e.to_string(),
        })?;
        write_atomic(&path, &bytes)?;
        self.written += 1;
        self.kept.push(frame.clone());
        if self.kept.len() >= 2 * SHEET_FRAMES {
            // Keep every other frame: the sheet still spans the whole run.
            self.kept = self.kept.iter().step_by(2).cloned().collect();
        }
        Ok(())
    }

    /// Writes the contact sheet to `path`.
    pub fn finish(&self, path: &Path) -> Result<u64, RallyError> {
        if !self.kept.is_empty() {
            write_png(path, &contact_sheet(&self.kept, 8))?;
        }
        Ok(self.written)
    }
}

use super::Summary;
use crate::runner::TraceRow;
use image::{Rgb, RgbImage};
use tracks::{GlobalCostMap, Track};

/// Pixels per metre of the pictures.
const PX_PER_M: f64 = 16.0;
/// Margin around the track, metres.
const MARGIN_M: f64 = 2.0;

/// An image with a map-to-pixel transform (y up in the map is up in the picture).
pub struct Canvas {
    /// The picture.
    pub image: RgbImage,
    x0: f64,
    y1: f64,
    scale: f64,
}

impl Canvas {
    fn for_track(track: &Track, extra_bottom_px: u32) -> Self {
        let b = track.centreline().bounds();
        let pad = MARGIN_M
            + track.centreline().max_width() / 2.0
            + track.spec().barrier.offset
            + track.spec().barrier.thickness;
        let (x0, y0, x1, y1) = (b[0] - pad, b[1] - pad, b[2] + pad, b[3] + pad);
        let w = ((x1 - x0) * PX_PER_M).ceil() as u32;
        let h = ((y1 - y0) * PX_PER_M).ceil() as u32;
        Canvas {
            image: RgbImage::new(w, h + extra_bottom_px),
            x0,
            y1,
            scale: PX_PER_M,
        }
    }

    fn to_px(&self, x: f64, y: f64) -> (i64, i64) {
        (
            ((x - self.x0) * self.scale) as i64,
            ((self.y1 - y) * self.scale) as i64,
        )
    }

    fn to_map(&self, px: u32, py: u32) -> (f64, f64) {
        (
            self.x0 + (px as f64 + 0.5) / self.scale,
            self.y1 - (py as f64 + 0.5) / self.scale,
        )
    }

    fn dot(&mut self, x: f64, y: f64, r: i64, c: Rgb<u8>) {
        let (cx, cy) = self.to_px(x, y);
        for dy in -r..=r {
            for dx in -r..=r {
                if dx * dx + dy * dy <= r * r {
                    self.put(cx + dx, cy + dy, c);
                }
            }
        }
    }

    fn put(&mut self, x: i64, y: i64, c: Rgb<u8>) {
        if x >= 0 && y >= 0 && (x as u32) < self.image.width() && (y as u32) < self.image.height() {
            self.image.put_pixel(x as u32, y as u32, c);
        }
    }

    fn line(&mut self, a: (f64, f64), b: (f64, f64), r: i64, c: Rgb<u8>) {
        let n = (((b.0 - a.0).hypot(b.1 - a.1) * self.scale).ceil() as usize).max(1);
        for i in 0..=n {
            let t = i as f64 / n as f64;
            self.dot(a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1), r, c);
        }
    }

    /// The picture as PNG bytes.
    pub fn png_bytes(&self) -> Vec<u8> {
        let mut out = std::io::Cursor::new(Vec::new());
        self.image
            .write_to(&mut out, image::ImageFormat::Png)
            .expect("encoding a PNG in memory cannot fail");
        out.into_inner()
    }
}

/// Draws the track: the schematic cost map as shading (dark on the centreline, light towards the
/// edge), grass beyond, the barriers in black, the centreline and the start/finish line.
pub fn draw_track(track: &Track) -> Canvas {
    draw_track_with(track, 0)
}

fn draw_track_with(track: &Track, extra_bottom_px: u32) -> Canvas {
    let mut canvas = Canvas::for_track(track, extra_bottom_px);
    let map = GlobalCostMap::from_track(track);
    let (w, h) = (
        canvas.image.width(),
        canvas.image.height() - extra_bottom_px,
    );
    for py in 0..h {
        for px in 0..w {
            let (x, y) = canvas.to_map(px, py);
            let cost = map.value(x, y);
            let c = if cost >= 1.0 {
                Rgb([96, 128, 72])
            } else {
                // Dirt, shaded by the cost: the map the controller sees.
                let k = cost.clamp(0.0, 1.0);
                Rgb([
                    (150.0 + 80.0 * k) as u8,
                    (110.0 + 80.0 * k) as u8,
                    (70.0 + 80.0 * k) as u8,
                ])
            };
            canvas.image.put_pixel(px, py, c);
        }
    }
    for py in h..canvas.image.height() {
        for px in 0..w {
            canvas.image.put_pixel(px, py, Rgb([255, 255, 255]));
        }
    }
    let c = track.centreline();
    let n = (c.length() / 0.05) as usize;
    let barrier = track.spec().barrier.clone();
    for i in 0..n {
        let s = c.length() * i as f64 / n as f64;
        let p = c.point_at(s);
        let t = c.tangent_at(s);
        for side in [-1.0, 1.0] {
            let d = (track.barrier_distance_at(s) + barrier.thickness / 2.0) * side;
            canvas.dot(
                p[0] - t[1] * d,
                p[1] + t[0] * d,
                (barrier.thickness * PX_PER_M / 2.0).max(1.0) as i64,
                Rgb([15, 15, 15]),
            );
        }
        if i % 8 < 4 {
            canvas.dot(p[0], p[1], 0, Rgb([240, 240, 200]));
        }
    }
    let s = track.start_s();
    let p = c.point_at(s);
    let t = c.tangent_at(s);
    let half = c.width_at(s) / 2.0;
    canvas.line(
        (p[0] - t[1] * half, p[1] + t[0] * half),
        (p[0] + t[1] * half, p[1] - t[0] * half),
        1,
        Rgb([255, 255, 255]),
    );
    canvas
}

/// A colour map from slow (blue) to fast (red), "turbo"-like.
fn speed_colour(f: f64) -> Rgb<u8> {
    let f = f.clamp(0.0, 1.0);
    let stops = [
        (0.0, [48, 18, 59]),
        (0.25, [40, 150, 240]),
        (0.5, [60, 230, 110]),
        (0.75, [250, 190, 40]),
        (1.0, [180, 20, 10]),
    ];
    for w in stops.windows(2) {
        let ((a, ca), (b, cb)) = (w[0], w[1]);
        if f <= b {
            let t = (f - a) / (b - a);
            return Rgb([0, 1, 2].map(|i| (ca[i] as f64 + t * (cb[i] as f64 - ca[i] as f64)) as u8));
        }
    }
    Rgb([180, 20, 10])
}

/// Draws a run: the track, the trajectory coloured by speed (colour bar along the bottom from 0 to
/// the top speed in the summary), and a red cross at each crash.
pub fn draw_trajectory(track: &Track, trace: &[TraceRow], summary: &Summary) -> Canvas {
    let bar = 24;
    let mut canvas = draw_track_with(track, bar);
    let top = summary.top_speed_mps.max(1.0);
    for pair in trace.windows(2) {
        let c = speed_colour(pair[1].speed / top);
        canvas.line((pair[0].x, pair[0].y), (pair[1].x, pair[1].y), 1, c);
    }
    for crash in &summary.crashes {
        let (x, y) = (crash.x_m, crash.y_m);
        canvas.line((x - 0.6, y - 0.6), (x + 0.6, y + 0.6), 2, Rgb([230, 0, 0]));
        canvas.line((x - 0.6, y + 0.6), (x + 0.6, y - 0.6), 2, Rgb([230, 0, 0]));
    }
    let (w, h) = (canvas.image.width(), canvas.image.height());
    for px in 0..w {
        let c = speed_colour(px as f64 / w as f64);
        for py in h - bar + 6..h - 4 {
            canvas.image.put_pixel(px, py, c);
        }
    }
    canvas
}

/// Position error against track progress, one colour per pass of the track (lap), as in the
/// paper's error plots. Scale: the frame spans the track's length left to right with a vertical
/// grid line every 10 m, and 0 to the larger of 2 m and the largest error bottom to top with a
/// horizontal grid line every 0.5 m.
pub fn draw_error_plot(track_length: f64, samples: &[(f64, f64, f64, f64)]) -> Canvas {
    let (w, h) = (900u32, 300u32);
    let top = samples.iter().map(|s| s.2).fold(2.0f64, f64::max);
    let scale_x = w as f64 / track_length;
    let scale_y = h as f64 / top;
    let mut canvas = Canvas {
        image: RgbImage::from_pixel(w, h, Rgb([255, 255, 255])),
        x0: 0.0,
        y1: top,
        scale: 1.0,
    };
    let grey = Rgb([215, 215, 215]);
    let mut gx = 0.0;
    while gx < track_length {
        let px = (gx * scale_x) as u32;
        for py in 0..h {
            canvas.image.put_pixel(px.min(w - 1), py, grey);
        }
        gx += 10.0;
    }
    let mut gy = 0.0;
    while gy < top {
        let py = h - 1 - ((gy * scale_y) as u32).min(h - 1);
        for px in 0..w {
            canvas.image.put_pixel(px, py, grey);
        }
        gy += 0.5;
    }
    let colours = [
        Rgb([31, 119, 180]),
        Rgb([214, 39, 40]),
        Rgb([44, 160, 44]),
        Rgb([148, 103, 189]),
        Rgb([255, 127, 14]),
        Rgb([23, 190, 207]),
    ];
    let mut pass = 0;
    for pair in samples.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if (b.1 - a.1).abs() > track_length / 2.0 {
            pass += 1; // wrapped past s = 0
            continue;
        }
        let c = colours[pass % colours.len()];
        let (x0, y0) = (a.1 * scale_x, h as f64 - a.2 * scale_y);
        let (x1, y1) = (b.1 * scale_x, h as f64 - b.2 * scale_y);
        let n = ((x1 - x0).abs().max((y1 - y0).abs()).ceil() as usize).max(1);
        for i in 0..=n {
            let t = i as f64 / n as f64;
            canvas.put((x0 + t * (x1 - x0)) as i64, (y0 + t * (y1 - y0)) as i64, c);
        }
    }
    canvas
}

//! The paper's `direct` mode: MPPI plans on the perception output itself, placed in the frame
//! of the car at the moment of the frame, instead of on the schematic map at the estimated pose.

use msgs::Pose2;
use tracks::{GlobalCostMap, LocalMapSpec};

/// The planning raster reaches this far behind the car, m.
const BEHIND_M: f64 = 2.0;
/// ... and this far beyond the perceived map ahead, m (the farthest row is carried on: MPPI's
/// two-second horizon looks past the 7 m the small map covers).
const BEYOND_M: f64 = 8.0;
/// ... and this far beyond its sides, m (outside the map's width the cost is 1).
const SIDE_M: f64 = 1.0;

/// A raster in the car's frame at the frame's time (x forward, y left) from a local map of
/// `spec`: inside, the map's nearest pixel; behind the car and beyond the far edge, the nearest
/// row carried on; beside it, cost 1.
pub fn egocentric_map(local: &[f32], spec: &LocalMapSpec) -> GlobalCostMap {
    let px = spec.px_per_m;
    let (rows, cols) = (spec.rows as f64, spec.cols as f64);
    let length = rows / px;
    let half = cols / 2.0 / px;
    // Raster nodes on the local map's pixel centres, so that inside the map it is exact.
    let origin_x = -BEHIND_M + 0.5 / px;
    let origin_y = -half - SIDE_M + 0.5 / px;
    let width = ((BEHIND_M + length + BEYOND_M) * px).ceil() as usize + 1;
    let height = ((2.0 * (half + SIDE_M)) * px).ceil() as usize + 1;
    let mut data = vec![1.0f32; width * height];
    for r in 0..height {
        for c in 0..width {
            let (fwd, left) = (origin_x + c as f64 / px, origin_y + r as f64 / px);
            let col = (cols / 2.0 - 0.5 - left * px).round();
            if col < 0.0 || col >= cols {
                continue;
            }
            let row = (rows - 0.5 - fwd * px).round().clamp(0.0, rows - 1.0);
            data[r * width + c] = local[row as usize * spec.cols + col as usize];
        }
    }
    GlobalCostMap {
        origin_x,
        origin_y,
        px_per_m: px,
        width,
        height,
        data,
    }
}

/// `pose` in the frame of `origin`.
pub fn relative_pose(origin: Pose2, pose: Pose2) -> Pose2 {
    let (s, c) = origin.yaw.sin_cos();
    let (dx, dy) = (pose.x - origin.x, pose.y - origin.y);
    Pose2 {
        x: c * dx + s * dy,
        y: -s * dx + c * dy,
        yaw: pose.yaw - origin.yaw,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_raster_holds_the_local_map_in_the_cars_frame() {
        let spec = LocalMapSpec::SMALL;
        // A map whose value encodes its pixel: row * cols + col, scaled.
        let n = spec.rows * spec.cols;
        let local: Vec<f32> = (0..n).map(|i| i as f32 / n as f32).collect();
        let m = egocentric_map(&local, &spec);
        for (row, col) in [(0, 0), (10, 20), (55, 39), (30, 5)] {
            let (fwd, left) = spec.pixel_offset(row, col);
            let v = m.value(fwd, left);
            let want = (row * spec.cols + col) as f64 / n as f64;
            assert!(
                (v - want).abs() < 1e-6,
                "pixel ({row}, {col}) at ({fwd:.2}, {left:.2}): {v} vs {want}"
            );
        }
        assert_eq!(m.value(3.0, 3.2), 1.0, "beside the map: cost 1");
    }

    #[test]
    fn relative_poses_undo_the_origin() {
        let o = Pose2 {
            x: 1.0,
            y: 2.0,
            yaw: std::f64::consts::FRAC_PI_2,
        };
        let p = relative_pose(
            o,
            Pose2 {
                x: 1.0,
                y: 3.0,
                yaw: std::f64::consts::FRAC_PI_2,
            },
        );
        assert!((p.x - 1.0).abs() < 1e-12 && p.y.abs() < 1e-12 && p.yaw.abs() < 1e-12);
    }
}

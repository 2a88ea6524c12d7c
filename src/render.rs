//! Frames for people to look at: views along a lap or at a given pose, rendered with the
//! scenario's (or the default) camera.

use crate::scenario::CameraFile;
use msgs::{CameraFrame, SimTime};
use sim::camera::{Camera, CameraError, ChassisPose};
use tracks::{Direction, Track};

/// Height of the centre of mass above the ground when the car stands still, m.
pub const RESTING_COM_HEIGHT_M: f64 = 0.14;

/// One view to render: a label for people and the chassis pose.
#[derive(Debug, Clone)]
pub struct View {
    /// Where the view is, in words (progress, direction, offset).
    pub label: String,
    /// The car's pose.
    pub chassis: ChassisPose,
}

/// `count` views evenly spaced along a lap driven in `direction`, `lateral` metres left of the
/// centreline (in the driving direction), starting at the start line.
pub fn lap_views(track: &Track, direction: Direction, count: usize, lateral: f64) -> Vec<View> {
    let c = track.centreline();
    let sign = track.progress_sign(direction);
    (0..count)
        .map(|k| {
            let s = c.wrap(track.start_s() + sign * c.length() * k as f64 / count as f64);
            let p = c.point_at(s);
            let t = c.tangent_at(s);
            let d = lateral * sign;
            let yaw = c.heading_at(s)
                + if sign < 0.0 {
                    std::f64::consts::PI
                } else {
                    0.0
                };
            let (x, y) = (p[0] - t[1] * d, p[1] + t[0] * d);
            View {
                label: format!("{direction:?} s={s:.1} m lateral={lateral:.2} m"),
                chassis: ChassisPose::resting(track, x, y, yaw, RESTING_COM_HEIGHT_M),
            }
        })
        .collect()
}

/// The view from map pose (x, y, yaw in radians).
pub fn pose_view(track: &Track, x: f64, y: f64, yaw: f64) -> View {
    View {
        label: format!("x={x:.2} y={y:.2} yaw={:.1} deg", yaw.to_degrees()),
        chassis: ChassisPose::resting(track, x, y, yaw, RESTING_COM_HEIGHT_M),
    }
}

/// Renders `views` with the camera of `camera`, scene seed `seed`; frames are stamped 0.05 s
/// apart so that sensor noise differs from frame to frame as in a run.
pub fn render_views(
    track: &Track,
    camera: &CameraFile,
    seed: u64,
    views: &[View],
) -> Result<Vec<CameraFrame>, CameraError> {
    let mut cam = Camera::new(
        track,
        &camera.scene(seed),
        &camera.params(),
        camera.lighting,
        camera.effects,
        seed,
    )?;
    views
        .iter()
        .enumerate()
        .map(|(k, v)| cam.capture(SimTime::from_secs_f64(0.05 * k as f64), &[v.chassis]))
        .collect()
}

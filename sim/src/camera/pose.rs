//! The camera's pose in the world: from the chassis pose through the mount.

use serde::Serialize;
use tracks::Track;

use super::params::CameraParams;

/// The chassis pose in the map frame: centre of mass and orientation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChassisPose {
    /// Centre of mass, m.
    pub position: [f64; 3],
    /// Unit quaternion body to map, (w, x, y, z).
    pub rotation: [f64; 4],
}

impl ChassisPose {
    /// The car at rest and level at (x, y) with heading `yaw`, centre of mass `com_height` above
    /// the terrain (for renders without a simulation).
    pub fn resting(track: &Track, x: f64, y: f64, yaw: f64, com_height: f64) -> Self {
        let z = track.terrain().height(x, y) + com_height;
        let (s, c) = (yaw / 2.0).sin_cos();
        ChassisPose {
            position: [x, y, z],
            rotation: [c, 0.0, 0.0, s],
        }
    }

    /// The same pose with extra roll and pitch (radians, pitch positive nose down) applied in the
    /// body frame.
    pub fn tilted(self, roll: f64, pitch: f64) -> Self {
        let (sr, cr) = (roll / 2.0).sin_cos();
        let (sp, cp) = (pitch / 2.0).sin_cos();
        let q_roll = [cr, sr, 0.0, 0.0];
        let q_pitch = [cp, 0.0, sp, 0.0]; // +y rotation tips the nose down
        ChassisPose {
            position: self.position,
            rotation: quat_mul(quat_mul(self.rotation, q_pitch), q_roll),
        }
    }

    /// Body vector `v` in the map frame.
    pub fn rotate(&self, v: [f64; 3]) -> [f64; 3] {
        let [w, x, y, z] = self.rotation;
        let r = [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ];
        [
            r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
            r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
            r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
        ]
    }
}

fn quat_mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// The optical centre and axes of the camera in the map frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    /// Optical centre, m.
    pub position: [f64; 3],
    /// Optical axis.
    pub forward: [f64; 3],
    /// Image right.
    pub right: [f64; 3],
    /// Image up.
    pub up: [f64; 3],
}

impl CameraPose {
    /// The camera of `params` on the chassis at `chassis`.
    pub fn of(chassis: &ChassisPose, params: &CameraParams) -> Self {
        let m = &params.mount;
        let offset = chassis.rotate([m.forward_m, m.left_m, m.height_m]);
        let (sp, cp) = m.pitch_deg.to_radians().sin_cos();
        let forward = chassis.rotate([cp, 0.0, -sp]);
        let up = chassis.rotate([sp, 0.0, cp]);
        let left = chassis.rotate([0.0, 1.0, 0.0]);
        CameraPose {
            position: [
                chassis.position[0] + offset[0],
                chassis.position[1] + offset[1],
                chassis.position[2] + offset[2],
            ],
            forward,
            right: [-left[0], -left[1], -left[2]],
            up,
        }
    }

    /// Where the map point `p` appears in the image of `params`: (column, row) in pixels from the
    /// top-left corner, or `None` when it is behind the camera.
    pub fn project(&self, params: &CameraParams, p: [f64; 3]) -> Option<[f64; 2]> {
        let rel = [
            p[0] - self.position[0],
            p[1] - self.position[1],
            p[2] - self.position[2],
        ];
        let z = dot(rel, self.forward);
        if z <= params.near_m {
            return None;
        }
        let f = params.focal_px();
        Some([
            params.width as f64 / 2.0 + f * dot(rel, self.right) / z,
            params.height as f64 / 2.0 - f * dot(rel, self.up) / z,
        ])
    }

    /// The view-projection matrix, column-major, for wgpu's clip space (depth 0 near to 1 far).
    pub fn view_projection(&self, params: &CameraParams) -> [[f32; 4]; 4] {
        let tx = (params.fov_deg.to_radians() / 2.0).tan();
        let ty = tx * params.height as f64 / params.width as f64;
        let (n, f) = (params.near_m, params.far_m);
        let a = f / (f - n);
        let b = -f * n / (f - n);
        let row = |axis: [f64; 3], scale: f64, shift: f64| {
            [
                axis[0] * scale,
                axis[1] * scale,
                axis[2] * scale,
                -dot(axis, self.position) * scale + shift,
            ]
        };
        let rows = [
            row(self.right, 1.0 / tx, 0.0),
            row(self.up, 1.0 / ty, 0.0),
            row(self.forward, a, b),
            row(self.forward, 1.0, 0.0),
        ];
        let mut m = [[0.0f32; 4]; 4];
        for (c, column) in m.iter_mut().enumerate() {
            for (r, value) in column.iter_mut().enumerate() {
                *value = rows[r][c] as f32;
            }
        }
        m
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

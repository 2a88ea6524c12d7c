//! Camera, mount and lighting parameters, as scenarios set them.

use serde::{Deserialize, Serialize};

/// Which graphics API the renderer may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GraphicsBackend {
    /// A hardware adapter if there is one (Vulkan before OpenGL); without one, Mesa's llvmpipe
    /// through OpenGL (the frames the baselines and the networks' datasets were made with)
    /// before its lavapipe through Vulkan. Frames are bit-identical only within one backend.
    #[default]
    Auto,
    /// Vulkan only (lavapipe on a machine without a GPU).
    Vulkan,
    /// OpenGL ES through EGL only.
    Gl,
    /// Metal only (macOS).
    Metal,
    /// Direct3D 12 only (Windows).
    Dx12,
}

/// Where the camera sits on the chassis. Body frame: x forward, y left, z up, from the centre of
/// mass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraMount {
    /// Forward of the centre of mass, m.
    pub forward_m: f64,
    /// Left of the centre of mass, m.
    pub left_m: f64,
    /// Above the centre of mass, m (the centre of mass is about 0.14 m above the ground).
    pub height_m: f64,
    /// Downward tilt of the optical axis, degrees.
    pub pitch_deg: f64,
}

impl Default for CameraMount {
    fn default() -> Self {
        CameraMount {
            forward_m: 0.25,
            left_m: 0.0,
            height_m: 0.21,
            pitch_deg: 12.0,
        }
    }
}

/// The camera itself.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraParams {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Horizontal field of view, degrees.
    pub fov_deg: f64,
    /// Frame rate, Hz.
    pub rate_hz: f64,
    /// Mounting on the chassis.
    pub mount: CameraMount,
    /// Near clipping distance, m.
    pub near_m: f64,
    /// Far clipping distance, m.
    pub far_m: f64,
    /// Graphics API.
    pub backend: GraphicsBackend,
}

impl Default for CameraParams {
    fn default() -> Self {
        CameraParams {
            width: 160,
            height: 128,
            fov_deg: 80.0,
            rate_hz: 20.0,
            mount: CameraMount::default(),
            near_m: 0.05,
            far_m: 3000.0,
            backend: GraphicsBackend::Auto,
        }
    }
}

impl CameraParams {
    /// Focal length in pixels (square pixels).
    pub fn focal_px(&self) -> f64 {
        self.width as f64 / 2.0 / (self.fov_deg.to_radians() / 2.0).tan()
    }
}

/// Sun, sky light and the camera's exposure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Lighting {
    /// Compass direction of the sun, degrees counter-clockwise from the map's +x.
    pub sun_azimuth_deg: f64,
    /// Height of the sun above the horizon, degrees.
    pub sun_elevation_deg: f64,
    /// Direct sunlight, relative (1 a clear day).
    pub sun_intensity: f64,
    /// Light from the sky on every surface, relative to full sun.
    pub ambient: f64,
    /// Exposure gain (1 nominal; 2 one stop over).
    pub exposure: f64,
    /// White-balance gains of red, green and blue.
    pub white_balance: [f64; 3],
    /// Distance over which haze takes 63% of the contrast, m.
    pub haze_m: f64,
}

impl Default for Lighting {
    fn default() -> Self {
        Lighting {
            sun_azimuth_deg: 135.0,
            sun_elevation_deg: 40.0,
            sun_intensity: 1.0,
            ambient: 0.45,
            exposure: 1.0,
            white_balance: [1.0, 1.0, 1.0],
            haze_m: 400.0,
        }
    }
}

impl Lighting {
    /// Unit vector towards the sun in the map frame.
    pub fn sun_direction(&self) -> [f64; 3] {
        let (az, el) = (
            self.sun_azimuth_deg.to_radians(),
            self.sun_elevation_deg.to_radians(),
        );
        [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()]
    }
}

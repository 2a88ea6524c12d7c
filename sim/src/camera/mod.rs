//! The monocular camera: a wgpu offscreen renderer of the track world, mounted on the chassis,
//! with sensor effects and faults.
//!
//! Frames are rendered headless: on a machine without a GPU wgpu's GL backend runs on Mesa's
//! llvmpipe (or Vulkan on lavapipe, which `auto` takes only where llvmpipe's GL is missing). The
//! same pose and settings give identical bytes on one backend.

mod bake;
mod effects;
mod mesh;
mod params;
mod pose;
mod renderer;
mod scene;

pub use effects::{CameraEffects, CameraFault};
pub use params::{CameraMount, CameraParams, GraphicsBackend, Lighting};
pub use pose::{CameraPose, ChassisPose};
pub use renderer::{CameraError, Renderer, INSTALL_HINT};
pub use scene::SceneParams;

use msgs::{derive_seed, CameraFrame, SimTime, SplitMix64};
use tracks::Track;

/// A camera on the car: renderer, lighting, effects and the faults active now.
pub struct Camera {
    renderer: Renderer,
    lighting: Lighting,
    effects: CameraEffects,
    rng: SplitMix64,
    last: Option<CameraFrame>,
    faults: Vec<CameraFault>,
}

impl Camera {
    /// A camera of `params` in the scene of `track`; `seed` keys its noise and vibration.
    pub fn new(
        track: &Track,
        scene: &SceneParams,
        params: &CameraParams,
        lighting: Lighting,
        effects: CameraEffects,
        seed: u64,
    ) -> Result<Camera, CameraError> {
        if effects.motion_blur_samples == 0 {
            return Err(CameraError::Params(
                "motion_blur_samples must be at least 1".into(),
            ));
        }
        Ok(Camera {
            renderer: Renderer::new(track, scene, params)?,
            lighting,
            effects,
            rng: SplitMix64::new(derive_seed(seed, "camera.noise")),
            last: None,
            faults: Vec::new(),
        })
    }

    /// The renderer (adapter name, parameters).
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// The lighting frames are rendered under.
    pub fn lighting(&self) -> &Lighting {
        &self.lighting
    }

    /// Changes the lighting (a scenario's lighting change).
    pub fn set_lighting(&mut self, lighting: Lighting) {
        self.lighting = lighting;
    }

    /// The effects every frame carries.
    pub fn effects(&self) -> &CameraEffects {
        &self.effects
    }

    /// Sets the faults active from the next frame on (empty: none).
    pub fn set_faults(&mut self, faults: &[CameraFault]) {
        self.faults.clear();
        self.faults.extend_from_slice(faults);
    }

    /// Forgets the previous frame (a new run).
    pub fn reset(&mut self) {
        self.last = None;
    }

    /// Takes a frame stamped `stamp`. `exposure` holds chassis poses over the exposure, oldest
    /// first, the last at `stamp`; with motion blur on, up to `motion_blur_samples` of the newest
    /// are averaged, else only the last is used.
    pub fn capture(
        &mut self,
        stamp: SimTime,
        exposure: &[ChassisPose],
    ) -> Result<CameraFrame, CameraError> {
        let Some(&current) = exposure.last() else {
            return Err(CameraError::Params(
                "capture needs at least one pose".into(),
            ));
        };
        if self.faults.contains(&CameraFault::Frozen) {
            if let Some(last) = &self.last {
                let mut frame = last.clone();
                frame.stamp = stamp;
                return Ok(frame);
            }
        }
        let params = *self.renderer.params();
        let (w, h) = (params.width, params.height);
        if self.faults.contains(&CameraFault::Blackout) {
            let frame = CameraFrame::black(stamp, w, h);
            self.last = Some(frame.clone());
            return Ok(frame);
        }
        let mut lighting = self.lighting;
        let mut glare = 0.0;
        let mut noise = self.effects.noise_std;
        for fault in &self.faults {
            match *fault {
                CameraFault::Exposure(gain) => lighting.exposure *= gain,
                CameraFault::Glare(s) => glare = f64::max(glare, s),
                CameraFault::Noise(std) => noise = (noise * noise + std * std).sqrt(),
                CameraFault::Blackout | CameraFault::Frozen => {}
            }
        }
        // One vibration draw per frame: the mount shakes between frames, not within one.
        let vib = self.effects.vibration_deg.to_radians();
        let (jr, jp) = (vib * self.rng.next_normal(), vib * self.rng.next_normal());
        let samples = self.effects.motion_blur_samples.min(exposure.len()).max(1);
        let mut renders = Vec::with_capacity(samples);
        for pose in &exposure[exposure.len() - samples..] {
            let camera = CameraPose::of(&pose.tilted(jr, jp), &params);
            renders.push(self.renderer.render(&camera, &lighting, stamp)?.rgb);
        }
        let mut rgb = if renders.len() == 1 {
            renders.pop().unwrap_or_default()
        } else {
            effects::average(&renders)
        };
        if glare > 0.0 {
            let camera = CameraPose::of(&current, &params);
            let sun = lighting.sun_direction();
            let far = [
                camera.position[0] + 1000.0 * sun[0],
                camera.position[1] + 1000.0 * sun[1],
                camera.position[2] + 1000.0 * sun[2],
            ];
            let centre = camera
                .project(&params, far)
                .unwrap_or([w as f64 / 2.0, 0.0]);
            effects::add_glare(&mut rgb, w, h, centre, glare);
        }
        let rng = &mut self.rng;
        effects::add_noise(&mut rgb, noise, || rng.next_u64());
        let frame = CameraFrame {
            stamp,
            width: w,
            height: h,
            rgb,
        };
        self.last = Some(frame.clone());
        Ok(frame)
    }
}

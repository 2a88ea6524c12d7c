//! The camera: determinism, geometry against the pinhole model, content, and the error when no
//! adapter exists. These tests render with whatever adapter the machine has (Mesa's llvmpipe on
//! a machine without a GPU).

use msgs::SimTime;
use sim::camera::{
    CameraError, CameraParams, CameraPose, ChassisPose, GraphicsBackend, Lighting, Renderer,
    SceneParams,
};
use std::path::Path;
use std::sync::Arc;
use tracks::{CircleSpec, Track, TrackFile};

/// A flat circle of radius 30 m, 3 m wide, with barriers of `barrier_height` 0.5 m past the edge.
fn pad(barrier_height: f64) -> Arc<Track> {
    let mut file = TrackFile::circle(
        "pad",
        "",
        CircleSpec {
            radius: 30.0,
            width: 3.0,
            points: 64,
            barrier_offset: 0.5,
        },
    );
    file.barrier.height = barrier_height;
    Arc::new(Track::from_file(file, Path::new("pad.yaml"), "").unwrap())
}

fn gtarf() -> Arc<Track> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tracks/gtarf.yaml");
    Arc::new(Track::load(path).unwrap())
}

/// A level camera with no pitch, no haze.
fn level_camera() -> CameraParams {
    let mut p = CameraParams::default();
    p.mount.pitch_deg = 0.0;
    p
}

fn clear_air() -> Lighting {
    Lighting {
        haze_m: 1e7,
        ..Lighting::default()
    }
}

fn bare() -> SceneParams {
    SceneParams {
        landmarks: false,
        ..SceneParams::default()
    }
}

fn luma(p: [u8; 3]) -> f64 {
    0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64
}

fn render(
    track: &Track,
    scene: &SceneParams,
    params: &CameraParams,
    chassis: &ChassisPose,
    lighting: &Lighting,
) -> msgs::CameraFrame {
    let mut r = Renderer::new(track, scene, params).unwrap();
    r.render(&CameraPose::of(chassis, params), lighting, SimTime(0))
        .unwrap()
}

#[test]
fn the_same_pose_and_settings_give_identical_bytes() {
    let track = gtarf();
    let params = CameraParams::default();
    let c = track.centreline();
    let p = c.point_at(40.0);
    let chassis =
        ChassisPose::resting(&track, p[0], p[1], c.heading_at(40.0), 0.14).tilted(0.03, -0.02);
    let scene = SceneParams::default();
    let mut a = Renderer::new(&track, &scene, &params).unwrap();
    let mut b = Renderer::new(&track, &scene, &params).unwrap();
    let cam = CameraPose::of(&chassis, &params);
    let l = Lighting::default();
    let fa = a.render(&cam, &l, SimTime(0)).unwrap();
    let fa2 = a.render(&cam, &l, SimTime(0)).unwrap();
    let fb = b.render(&cam, &l, SimTime(0)).unwrap();
    assert_eq!(fa.rgb, fa2.rgb, "one renderer, twice");
    assert_eq!(fa.rgb, fb.rgb, "two renderers");
    // A different scene seed changes the textures.
    let mut other = Renderer::new(&track, &SceneParams { seed: 7, ..scene }, &params).unwrap();
    let fo = other.render(&cam, &l, SimTime(0)).unwrap();
    assert_ne!(fa.rgb, fo.rgb, "another seed must change the scene");
}

#[test]
fn a_barrier_in_front_appears_where_the_pinhole_model_puts_it() {
    let track = pad(0.3);
    let params = level_camera();
    // On the centreline at angle 0 (x = 30, y = 0), facing outwards (+x): the outer barrier's
    // inner face is 1.5 + 0.5 m ahead.
    let chassis = ChassisPose::resting(&track, 30.0, 0.0, 0.0, 0.14);
    let frame = render(&track, &bare(), &params, &chassis, &clear_air());
    let cam = CameraPose::of(&chassis, &params);
    let f = params.focal_px();
    let dist = 2.0 - cam.position[0] + 30.0;
    let cz = cam.position[2];
    let top = params.height as f64 / 2.0 - f * (0.3 - cz) / dist;
    let foot = params.height as f64 / 2.0 + f * cz / dist;
    let col = params.width / 2;
    // Inside the barrier's image: black. Just above: sky. Below its foot: the track surface.
    for row in (top.ceil() as u32 + 1)..(foot.floor() as u32 - 1) {
        let l = luma(frame.pixel(col, row));
        assert!(
            l < 60.0,
            "row {row} (barrier from {top:.1} to {foot:.1}) has luma {l:.0}"
        );
    }
    for row in [top.floor() as u32 - 3, top.floor() as u32 - 8] {
        let l = luma(frame.pixel(col, row));
        assert!(
            l > 100.0,
            "row {row} above the barrier top {top:.1} has luma {l:.0}"
        );
    }
    for row in [foot.ceil() as u32 + 2, foot.ceil() as u32 + 8] {
        let l = luma(frame.pixel(col, row));
        assert!(
            l > 80.0,
            "row {row} below the barrier foot {foot:.1} has luma {l:.0}"
        );
    }
    // The barrier's left end of view: turning the car 10 degrees right moves the barrier's top
    // edge no higher or lower (a wall square to the view) but keeps it in the image.
    let yawed = ChassisPose::resting(&track, 30.0, 0.0, -0.17, 0.14);
    let frame2 = render(&track, &bare(), &params, &yawed, &clear_air());
    let mid = ((top + foot) / 2.0) as u32;
    assert!(luma(frame2.pixel(col, mid)) < 60.0);
}

/// The first row from the top whose centre pixel is not sky (more green than blue).
fn horizon_row(frame: &msgs::CameraFrame) -> u32 {
    let col = frame.width / 2;
    (0..frame.height)
        .find(|&r| {
            let p = frame.pixel(col, r);
            p[1] as i32 > p[2] as i32
        })
        .expect("ground in view")
}

#[test]
fn the_horizon_moves_with_mount_pitch_and_chassis_pitch() {
    // Low barriers so that the true horizon (the far ground plane) shows above them.
    let track = pad(0.05);
    // Facing along the track (tangent at angle 0 is +y), level.
    let chassis = ChassisPose::resting(&track, 30.0, 0.0, std::f64::consts::FRAC_PI_2, 0.14);
    let level = level_camera();
    let f = level.focal_px();
    let h0 = horizon_row(&render(&track, &bare(), &level, &chassis, &clear_air())) as f64;
    assert!(
        (h0 - 64.0).abs() <= 2.0,
        "level horizon at row {h0}, expected 64"
    );
    let mut pitched = level;
    pitched.mount.pitch_deg = 10.0;
    let h1 = horizon_row(&render(&track, &bare(), &pitched, &chassis, &clear_air())) as f64;
    let expected = 64.0 - f * 10f64.to_radians().tan();
    assert!(
        (h1 - expected).abs() <= 2.0,
        "pitched mount: horizon at {h1}, expected {expected:.1}"
    );
    // The same tilt from the chassis (nose down under braking) moves it the same way.
    let nose_down = chassis.tilted(0.0, 10f64.to_radians());
    let h2 = horizon_row(&render(&track, &bare(), &level, &nose_down, &clear_air())) as f64;
    assert!(
        (h2 - expected).abs() <= 2.0,
        "pitched chassis: horizon at {h2}, expected {expected:.1}"
    );
    // Roll tilts the horizon: the left and right ends differ.
    let rolled = chassis.tilted(8f64.to_radians(), 0.0);
    let frame = render(&track, &bare(), &level, &rolled, &clear_air());
    let row_at = |col: u32| {
        (0..frame.height)
            .find(|&r| {
                let p = frame.pixel(col, r);
                p[1] as i32 > p[2] as i32
            })
            .unwrap() as f64
    };
    let (left, right) = (row_at(20), row_at(140));
    let slope = (right - left) / 120.0;
    // Rolling right side down (positive roll about the forward axis lifts the left side):
    // the horizon drops on the left of the image, rises on the right.
    assert!(
        (slope.abs() - 8f64.to_radians().tan()).abs() < 0.05,
        "roll slope {slope:.3}"
    );
}

#[test]
fn frames_of_the_track_are_neither_blank_nor_uniform() {
    let track = gtarf();
    let params = CameraParams::default();
    let c = track.centreline();
    let mut r = Renderer::new(&track, &SceneParams::default(), &params).unwrap();
    for s in [10.0, 60.0, 120.0, 170.0] {
        let p = c.point_at(s);
        let chassis = ChassisPose::resting(&track, p[0], p[1], c.heading_at(s), 0.14);
        let frame = r
            .render(
                &CameraPose::of(&chassis, &params),
                &Lighting::default(),
                SimTime(0),
            )
            .unwrap();
        let l: Vec<f64> = frame
            .rgb
            .chunks(3)
            .map(|p| luma([p[0], p[1], p[2]]))
            .collect();
        let mean = l.iter().sum::<f64>() / l.len() as f64;
        let std = (l.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / l.len() as f64).sqrt();
        assert!(mean > 40.0 && mean < 220.0, "s={s}: mean luma {mean:.0}");
        assert!(std > 15.0, "s={s}: luma spread {std:.1} is too uniform");
        // Sky (blue), dirt (red over blue) and barrier (dark) are all present.
        let px: Vec<[u8; 3]> = frame.rgb.chunks(3).map(|p| [p[0], p[1], p[2]]).collect();
        assert!(px.iter().any(|p| p[2] > p[0] + 30), "s={s}: no sky");
        assert!(
            px.iter().any(|p| p[0] > p[2] + 25 && luma(*p) > 70.0),
            "s={s}: no dirt"
        );
        assert!(
            px.iter().filter(|p| luma(**p) < 50.0).count() > 100,
            "s={s}: no black barrier"
        );
    }
}

#[cfg(target_os = "linux")]
#[test]
fn a_missing_adapter_gives_the_install_hint() {
    let track = pad(0.3);
    let params = CameraParams {
        backend: GraphicsBackend::Metal,
        ..CameraParams::default()
    };
    match Renderer::new(&track, &SceneParams::default(), &params) {
        Err(e @ CameraError::NoAdapter { .. }) => {
            let text = e.to_string();
            assert!(text.contains("no graphics adapter"), "{text}");
            assert!(text.contains("apt-get install"), "{text}");
        }
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("a Metal adapter on Linux?"),
    }
}

fn mean_luma(frame: &msgs::CameraFrame) -> f64 {
    frame
        .rgb
        .chunks(3)
        .map(|p| luma([p[0], p[1], p[2]]))
        .sum::<f64>()
        / (frame.width * frame.height) as f64
}

#[test]
fn camera_faults_and_effects_change_the_frame_as_named() {
    use sim::camera::{Camera, CameraEffects, CameraFault};
    let track = gtarf();
    let c = track.centreline();
    let p = c.point_at(30.0);
    let pose = ChassisPose::resting(&track, p[0], p[1], c.heading_at(30.0), 0.14);
    let new_camera = |effects: CameraEffects| {
        Camera::new(
            &track,
            &SceneParams::default(),
            &CameraParams::default(),
            Lighting::default(),
            effects,
            3,
        )
        .unwrap()
    };
    let quiet = CameraEffects {
        noise_std: 0.0,
        vibration_deg: 0.0,
        ..CameraEffects::default()
    };
    let mut cam = new_camera(quiet);
    let clean = cam.capture(SimTime(0), &[pose]).unwrap();
    cam.set_faults(&[CameraFault::Frozen]);
    let moved = ChassisPose::resting(&track, p[0] + 1.0, p[1], c.heading_at(30.0), 0.14);
    let frozen = cam.capture(SimTime(50), &[moved]).unwrap();
    assert_eq!(
        frozen.rgb, clean.rgb,
        "a frozen camera repeats the last image"
    );
    assert_eq!(frozen.stamp, SimTime(50), "with a new stamp");
    cam.set_faults(&[CameraFault::Blackout]);
    let black = cam.capture(SimTime(100), &[pose]).unwrap();
    assert!(black.rgb.iter().all(|&v| v == 0));
    cam.set_faults(&[CameraFault::Exposure(2.5)]);
    let bright = cam.capture(SimTime(150), &[pose]).unwrap();
    assert!(mean_luma(&bright) > mean_luma(&clean) + 30.0);
    cam.set_faults(&[CameraFault::Glare(0.6)]);
    let glare = cam.capture(SimTime(200), &[pose]).unwrap();
    assert!(mean_luma(&glare) > mean_luma(&clean) + 40.0);
    cam.set_faults(&[]);
    let again = cam.capture(SimTime(250), &[pose]).unwrap();
    assert_eq!(again.rgb, clean.rgb, "faults cleared");

    // Noise: seeded, so two cameras of one seed agree; the noise has the asked spread.
    let noisy = CameraEffects {
        noise_std: 6.0,
        ..quiet
    };
    let a = new_camera(noisy).capture(SimTime(0), &[pose]).unwrap();
    let b = new_camera(noisy).capture(SimTime(0), &[pose]).unwrap();
    assert_eq!(a.rgb, b.rgb);
    let diff: Vec<f64> = a
        .rgb
        .iter()
        .zip(&clean.rgb)
        .filter(|(_, &c)| c > 20 && c < 235)
        .map(|(&x, &c)| x as f64 - c as f64)
        .collect();
    let std = (diff.iter().map(|d| d * d).sum::<f64>() / diff.len() as f64).sqrt();
    assert!((std - 6.0).abs() < 0.6, "noise std {std:.2}");

    // Motion blur averages the poses of the exposure: moving poses blur, equal poses do not.
    let blur = CameraEffects {
        motion_blur_samples: 3,
        ..quiet
    };
    let mut cam = new_camera(blur);
    let still = cam.capture(SimTime(0), &[pose, pose, pose]).unwrap();
    assert_eq!(still.rgb, clean.rgb);
    let step = |d: f64| ChassisPose::resting(&track, p[0] + d, p[1], c.heading_at(30.0) + d, 0.14);
    let blurred = cam
        .capture(SimTime(0), &[step(0.0), step(0.05), step(0.1)])
        .unwrap();
    assert_ne!(blurred.rgb, clean.rgb);
}

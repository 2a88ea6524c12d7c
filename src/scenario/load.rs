use super::ScenarioFile;
use crate::identify::ModelFile;
use crate::RallyError;
use stack::SpeedObjective;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use tracks::{Direction, Track};

/// The planning model shipped with the project, identified by `rally identify`.
const DEFAULT_MODEL: &str = include_str!("../../vehicles/autorally-single-track.yaml");

/// A resolved scenario: the file, with its track loaded, paths resolved, defaults filled in and
/// every value checked.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file as written.
    pub file: ScenarioFile,
    /// Where it was read from.
    pub path: PathBuf,
    /// The run's name.
    pub name: String,
    /// The track.
    pub track: Arc<Track>,
    /// The driving direction.
    pub direction: Direction,
    /// The time limit, simulated seconds.
    pub duration_s: f64,
    /// The planning model (`controller.model`).
    pub model: stack::PlanningModel,
    /// The speed objective.
    pub objective: SpeedObjective,
    /// The faults, resolved and checked.
    pub faults: Vec<crate::faults::Fault>,
    /// The perception network's file, for `onnx` perception.
    pub perception_model: Option<PathBuf>,
    /// The pixels of the local map the particle filter compares, resolved from its `window`.
    pub pf_window: stack::pf::WindowBounds,
}

impl Scenario {
    /// Loads a scenario file and everything it names.
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, RallyError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| RallyError::io(path, e))?;
        Scenario::from_yaml_str(&text, path)
    }

    /// Parses a scenario from YAML text; `path` locates relative files and names errors.
    pub fn from_yaml_str(text: &str, path: &Path) -> Result<Scenario, RallyError> {
        let (merged, layers) = super::extends::resolve(text, path)?;
        // Every schema error names the dotted path of its field; it is reported in the file of
        // the chain that writes that field (the top file for a field nobody sets).
        let invalid = |field: &str, msg: String| {
            let l = super::extends::layer_of(&layers, field);
            RallyError::invalid(&l.path, &l.text, field, msg)
        };
        let file: ScenarioFile = super::located::from_value(merged).map_err(|message| {
            let (field, rest) = super::located::split(&message);
            invalid(&field.unwrap_or_default(), rest)
        })?;
        let base = path.parent().unwrap_or(Path::new("."));

        let track = match &file.track {
            super::file::TrackSource::File(f) => {
                let track_path = base.join(f);
                if !track_path.exists() {
                    return Err(invalid(
                        "track",
                        format!("the track file {} does not exist", track_path.display()),
                    ));
                }
                Arc::new(Track::load(&track_path)?)
            }
            super::file::TrackSource::Generated { generate } => {
                super::generated_tracks::generated_track(&generate.spec())
                    .map_err(|e| invalid("track.generate", e.to_string()))?
            }
        };
        let direction = file.direction.unwrap_or(track.spec().nominal_direction);
        use crate::limits::{
            MAX_DURATION_S, MAX_LAPS, MAX_SAVED_FRAMES, MAX_SEEDS, MAX_TRACE_ROWS,
        };
        if let Some(0) = file.laps {
            return Err(invalid("laps", "must be at least 1".into()));
        }
        if let Some(l) = file.laps.filter(|l| *l > MAX_LAPS) {
            return Err(invalid(
                "laps",
                format!("{l} laps exceed the limit of {MAX_LAPS}"),
            ));
        }
        let duration_s = match (file.duration_s, file.laps) {
            (Some(d), _) if !(d > 0.0 && d.is_finite()) => {
                return Err(invalid("duration_s", format!("must be positive, got {d}")))
            }
            (Some(d), _) if d > MAX_DURATION_S => {
                return Err(invalid(
                    "duration_s",
                    format!(
                        "{d} s exceeds the limit of {MAX_DURATION_S} s of simulated time a run"
                    ),
                ))
            }
            (Some(d), _) => d,
            (None, Some(l)) if 60.0 * l as f64 > MAX_DURATION_S => {
                return Err(invalid(
                    "laps",
                    format!(
                        "{l} laps at 60 s a lap exceed the limit of {MAX_DURATION_S} s of simulated time a run; give `duration_s` (at most {MAX_DURATION_S} s) with them"
                    ),
                ))
            }
            (None, Some(l)) => (60.0 * l as f64).max(30.0),
            (None, None) => {
                return Err(invalid("laps", "give `laps`, `duration_s` or both".into()))
            }
        };
        let positive = |field: &str, v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(invalid(field, format!("must be positive, got {v}")))
            }
        };
        let not_negative = |field: &str, v: f64| {
            if v >= 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(invalid(field, format!("must not be negative, got {v}")))
            }
        };
        positive("controller.rate_hz", file.controller.rate_hz)?;
        let l = &file.latency;
        not_negative("latency.camera_ms", l.camera_ms)?;
        not_negative("latency.perception_ms", l.perception_ms)?;
        not_negative("latency.estimation_ms", l.estimation_ms)?;
        not_negative("latency.controller_ms", l.controller_ms)?;
        not_negative(
            "controller.steering_dither",
            file.controller.steering_dither,
        )?;
        // The controller's own range checks, reported where the file sets the field.
        if let Err(stack::MppiError::Config { field, message }) = file.controller.mppi.validate() {
            return Err(invalid(&format!("controller.mppi.{field}"), message));
        }
        if let Err((field, message)) = file.controller.recovery.validate() {
            return Err(invalid(&format!("controller.recovery.{field}"), message));
        }
        if let Err((field, message)) = file.controller.feedback.validate() {
            return Err(invalid(&format!("controller.feedback.{field}"), message));
        }
        // Direct planning plans in the frame of the latest map, which the estimates are not in.
        if file.controller.feedback.enabled
            && file.controller.planning_map == crate::scenario::file::PlanningMap::Direct
        {
            return Err(invalid(
                "controller.feedback.enabled",
                "feedback tracks the plan in the map frame; `planning_map: direct` plans in the car's".into(),
            ));
        }
        // The warm start shifts the plan by one step a call: right only when a call comes
        // every step.
        let steps_per_call = file.controller.rate_hz * file.controller.mppi.dt as f64;
        if (steps_per_call - 1.0).abs() > 1e-3 {
            return Err(invalid(
                "controller.rate_hz",
                format!(
                    "{} Hz with controller.mppi.dt = {} s is {steps_per_call:.3} plan steps a call; the warm start shifts the plan by one step a call, so rate_hz must be 1 / dt ({:.3} Hz)",
                    file.controller.rate_hz,
                    file.controller.mppi.dt,
                    1.0 / file.controller.mppi.dt as f64
                ),
            ));
        }
        positive("estimation.rate_hz", file.estimation.rate_hz)?;
        not_negative(
            "estimation.position_noise_m",
            file.estimation.position_noise_m,
        )?;
        not_negative(
            "estimation.heading_noise_rad",
            file.estimation.heading_noise_rad,
        )?;
        not_negative(
            "estimation.velocity_noise_mps",
            file.estimation.velocity_noise_mps,
        )?;
        positive("output.trace_hz", file.output.trace_hz)?;
        positive(
            "vehicle.motor.reverse_no_load_speed",
            file.vehicle.motor.reverse_no_load_speed,
        )?;
        let below = file.vehicle.motor.reverse_below_speed;
        if !(below.is_finite() && below.abs() < 5.0) {
            return Err(invalid(
                "vehicle.motor.reverse_below_speed",
                format!("must be within +-5 m/s (negative: no reverse), got {below}"),
            ));
        }
        let share = file.vehicle.motor.reverse_torque_share;
        if !(0.0..=1.0).contains(&share) {
            return Err(invalid(
                "vehicle.motor.reverse_torque_share",
                format!("must be in 0..1, got {share}"),
            ));
        }
        positive("stall.speed_mps", file.stall.speed_mps)?;
        positive("stall.after_s", file.stall.after_s)?;
        let e = &file.estimation;
        positive("estimation.measurement_hz", e.measurement_hz)?;
        positive("estimation.resample_hz", e.resample_hz)?;
        positive("estimation.converged_m", e.converged_m)?;
        positive("estimation.converged_for_s", e.converged_for_s)?;
        positive("estimation.init_window_s", e.init_window_s)?;
        positive("estimation.lost_width_fraction", e.lost_width_fraction)?;
        positive("estimation.lost_after_s", e.lost_after_s)?;
        positive("estimation.recovered_m", e.recovered_m)?;
        positive("estimation.recovered_for_s", e.recovered_for_s)?;
        let pf = &e.particle_filter;
        if pf.particles == 0 || pf.particles > 1 << 22 {
            return Err(invalid(
                "estimation.particle_filter.particles",
                format!("must be in 1..{}, got {}", 1 << 22, pf.particles),
            ));
        }
        for (field, v) in [
            ("estimation.particle_filter.sigma_psi", pf.sigma_psi),
            ("estimation.particle_filter.sigma_v", pf.sigma_v),
        ] {
            not_negative(field, v as f64)?;
        }
        positive(
            "estimation.particle_filter.wheel_sigma",
            pf.wheel_sigma as f64,
        )?;
        positive(
            "estimation.particle_filter.wheel_slip_sigma",
            pf.wheel_slip_sigma as f64,
        )?;
        positive(
            "estimation.particle_filter.wheel_sigma_rate_hz",
            pf.wheel_sigma_rate_hz as f64,
        )?;
        if let Some(gate) = pf.wheel_lock_gate {
            positive(
                "estimation.particle_filter.wheel_lock_gate.margin_mps",
                gate.margin_mps as f64,
            )?;
            positive(
                "estimation.particle_filter.wheel_lock_gate.max_hold_s",
                gate.max_hold_s as f64,
            )?;
        }
        positive("estimation.particle_filter.lambda", pf.lambda as f64)?;
        let g = &file.estimation.image_guard;
        let fraction = |field: &str, v: f64| {
            if (0.0..=1.0).contains(&v) {
                Ok(())
            } else {
                Err(invalid(field, format!("must be in 0..1, got {v}")))
            }
        };
        fraction("estimation.image_guard.black_level", g.black_level)?;
        fraction(
            "estimation.image_guard.saturated_fraction",
            g.saturated_fraction,
        )?;
        positive(
            "estimation.image_guard.max_best_difference",
            g.max_best_difference,
        )?;
        let pf_window = pf
            .window
            .resolve(tracks::LocalMapSpec::SMALL)
            .map_err(|message| invalid("estimation.particle_filter.window", message))?;
        let o = &e.perception.oracle;
        not_negative(
            "estimation.perception.oracle.pixel_noise",
            o.pixel_noise as f64,
        )?;
        if !(0.0..=1.0).contains(&o.drop_probability) {
            return Err(invalid(
                "estimation.perception.oracle.drop_probability",
                format!("must be in 0..1, got {}", o.drop_probability),
            ));
        }
        if o.occlusion_px == 0 {
            return Err(invalid(
                "estimation.perception.oracle.occlusion_px",
                "must be at least 1".to_string(),
            ));
        }
        let cam = &file.camera;
        if !(1..=4096).contains(&cam.width) || !(1..=4096).contains(&cam.height) {
            return Err(invalid(
                "camera.width",
                format!(
                    "{}x{} must be between 1x1 and 4096x4096",
                    cam.width, cam.height
                ),
            ));
        }
        if !(cam.fov_deg > 1.0 && cam.fov_deg < 170.0) {
            return Err(invalid(
                "camera.fov_deg",
                format!("must be between 1 and 170 degrees, got {}", cam.fov_deg),
            ));
        }
        positive("camera.rate_hz", cam.rate_hz)?;
        positive("camera.lighting.exposure", cam.lighting.exposure)?;
        not_negative("camera.lighting.ambient", cam.lighting.ambient)?;
        not_negative("camera.lighting.sun_intensity", cam.lighting.sun_intensity)?;
        positive("camera.lighting.haze_m", cam.lighting.haze_m)?;
        for (k, g) in cam.lighting.white_balance.iter().enumerate() {
            positive(&format!("camera.lighting.white_balance.{k}"), *g)?;
        }
        not_negative("camera.effects.noise_std", cam.effects.noise_std)?;
        not_negative("camera.effects.vibration_deg", cam.effects.vibration_deg)?;
        positive("camera.effects.exposure_s", cam.effects.exposure_s)?;
        if cam.effects.motion_blur_samples == 0 || cam.effects.motion_blur_samples > 16 {
            return Err(invalid(
                "camera.effects.motion_blur_samples",
                format!("must be in 1..16, got {}", cam.effects.motion_blur_samples),
            ));
        }
        if file.output.frames_every == 0 {
            return Err(invalid("output.frames_every", "must be at least 1".into()));
        }
        not_negative("start.speed_mps", file.start.speed_mps)?;
        let start_half_width = {
            let sign = track.progress_sign(direction);
            let c = track.centreline();
            c.width_at(c.wrap(track.start_s() + sign * file.start.offset_m)) / 2.0
        };
        match file.start.lateral_fraction {
            Some(_) if file.start.lateral_m != 0.0 => {
                return Err(invalid(
                    "start.lateral_fraction",
                    "give either start.lateral_m or start.lateral_fraction, not both".into(),
                ))
            }
            Some(f) if f.is_nan() || f.abs() >= 1.0 => {
                return Err(invalid(
                    "start.lateral_fraction",
                    format!("must be within -1 to 1 (the track's edges), got {f}"),
                ))
            }
            Some(_) => {}
            None if file.start.lateral_m.abs() >= start_half_width => {
                return Err(invalid(
                    "start.lateral_m",
                    format!(
                    "{} m puts the car off the track (half-width {start_half_width:.2} m there)",
                    file.start.lateral_m
                ),
                ))
            }
            None => {}
        }
        if file.start.heading_deg.is_nan() || file.start.heading_deg.abs() > 180.0 {
            return Err(invalid(
                "start.heading_deg",
                format!("must be within -180 to 180, got {}", file.start.heading_deg),
            ));
        }
        let physics_hz = file.sim.physics_hz;
        for (field, hz) in [
            ("controller.rate_hz", file.controller.rate_hz),
            ("estimation.rate_hz", file.estimation.rate_hz),
            ("output.trace_hz", file.output.trace_hz),
            ("camera.rate_hz", cam.rate_hz),
        ] {
            if hz > physics_hz {
                return Err(invalid(
                    field,
                    format!("{hz} Hz is faster than the physics rate ({physics_hz} Hz)"),
                ));
            }
        }
        let objective = match (file.objective.target_speed_mps, file.objective.race) {
            (Some(v), None) if v > 0.0 && v < 40.0 => SpeedObjective::Target(v as f32),
            (Some(v), None) => {
                return Err(invalid(
                    "objective.target_speed_mps",
                    format!("must be in 0..40 m/s, got {v}"),
                ))
            }
            (None, Some(v)) if v > 0.0 && v < 60.0 => SpeedObjective::Race(v as f32),
            (None, Some(v)) => {
                return Err(invalid(
                    "objective.race",
                    format!("must be in 0..60 m/s, got {v}"),
                ))
            }
            _ => {
                return Err(invalid(
                    "objective",
                    "give exactly one of `target_speed_mps` or `race`".into(),
                ))
            }
        };
        let model = match &file.controller.model {
            Some(m) => {
                let mp = base.join(m);
                if !mp.exists() {
                    return Err(invalid(
                        "controller.model",
                        format!("the model file {} does not exist", mp.display()),
                    ));
                }
                let model = crate::planning_model::load_planning_model(&mp)?;
                if let stack::PlanningModel::Network(n) = &model {
                    let dt = file.controller.mppi.dt;
                    if (n.trained_dt() - dt).abs() > 1e-6 {
                        return Err(invalid(
                            "controller.model",
                            format!(
                                "the network {} was trained for steps of {} s; `controller.mppi.dt` is {dt} s",
                                mp.display(),
                                n.trained_dt()
                            ),
                        ));
                    }
                }
                model
            }
            None => stack::PlanningModel::SingleTrack(stack::SingleTrack::new(
                ModelFile::from_yaml_str(
                    DEFAULT_MODEL,
                    Path::new("vehicles/autorally-single-track.yaml"),
                )?
                .params,
            )),
        };
        // The reverse is the car's (`vehicle.motor`), not the model file's: a scenario that
        // changes or removes its car's reverse plans with that.
        let model = match model {
            stack::PlanningModel::SingleTrack(mut st) => {
                let m = &file.vehicle.motor;
                st.p.reverse_below = m.reverse_below_speed as f32;
                st.p.reverse_share = m.reverse_torque_share as f32;
                st.p.reverse_speed = m.reverse_no_load_speed as f32;
                stack::PlanningModel::SingleTrack(st)
            }
            other => other,
        };
        let name = file.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "run".into())
        });
        if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
            return Err(invalid(
                "name",
                format!("`{name}` cannot name a results directory"),
            ));
        }
        let perception_model = match (
            &file.estimation.perception.mode,
            &file.estimation.perception.onnx.model,
        ) {
            (super::file::PerceptionMode::Onnx, Some(m)) => {
                let mp = base.join(m);
                if !mp.exists() {
                    return Err(invalid(
                        "estimation.perception.onnx.model",
                        format!("the model file {} does not exist", mp.display()),
                    ));
                }
                if file.estimation.mode != super::EstimationMode::ParticleFilter {
                    return Err(invalid(
                        "estimation.perception.mode",
                        "network perception feeds the particle filter: set estimation.mode: particle_filter".into(),
                    ));
                }
                Some(mp)
            }
            (super::file::PerceptionMode::Onnx, None) => {
                return Err(invalid(
                    "estimation.perception.onnx.model",
                    "`onnx` perception needs `onnx: { model: FILE }`".into(),
                ))
            }
            _ => None,
        };
        if file.controller.planning_map == super::PlanningMap::Direct
            && file.estimation.mode != super::EstimationMode::ParticleFilter
        {
            return Err(invalid(
                "controller.planning_map",
                "`direct` plans on the perception output: set estimation.mode: particle_filter (the filter then runs alongside for scoring)".into(),
            ));
        }
        if file.seeds == Some(0) {
            return Err(invalid("seeds", "must be at least 1".into()));
        }
        if let Some(n) = file.seeds.filter(|n| *n as u64 > MAX_SEEDS) {
            return Err(invalid(
                "seeds",
                format!("{n} seeds exceed the limit of {MAX_SEEDS}"),
            ));
        }
        // The runs use seeds `seed` to `seed + seeds - 1` (`seeds` is at least 1 here).
        if file
            .seed
            .checked_add(file.seeds.unwrap_or(1) as u64 - 1)
            .is_none()
        {
            return Err(invalid(
                "seed",
                format!("seed {} plus `seeds` overflows a 64-bit seed", file.seed),
            ));
        }
        if file.output.trace && file.output.trace_hz * duration_s > MAX_TRACE_ROWS {
            return Err(invalid(
                "output.trace_hz",
                format!(
                    "{} Hz for {duration_s} s is more than the limit of {MAX_TRACE_ROWS} trace rows a run",
                    file.output.trace_hz
                ),
            ));
        }
        if file.output.save_frames
            && cam.rate_hz * duration_s / file.output.frames_every as f64 > MAX_SAVED_FRAMES
        {
            return Err(invalid(
                "output.frames_every",
                format!(
                    "saving every {} frame(s) at {} Hz for {duration_s} s exceeds the limit of {MAX_SAVED_FRAMES} saved frames a run",
                    file.output.frames_every, cam.rate_hz
                ),
            ));
        }
        let stages = crate::faults::RunStages {
            perception: file.estimation.mode == super::EstimationMode::ParticleFilter,
            particle_filter: file.estimation.mode == super::EstimationMode::ParticleFilter,
        };
        let mut faults = Vec::with_capacity(file.faults.len());
        for (i, f) in file.faults.iter().enumerate() {
            faults.push(
                f.resolve(i, stages)
                    .map_err(|(field, msg)| invalid(&format!("faults[{i}].{field}"), msg))?,
            );
        }
        Ok(Scenario {
            perception_model,
            pf_window,
            faults,
            file,
            path: path.to_owned(),
            name,
            track,
            direction,
            duration_s,
            model,
            objective,
        })
    }
}

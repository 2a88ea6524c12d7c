use super::ScenarioFile;
use crate::identify::ModelFile;
use crate::RallyError;
use stack::{SingleTrackParams, SpeedObjective};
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
    /// The planning model's parameters.
    pub model: SingleTrackParams,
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
        let file: ScenarioFile = if layers.len() == 1 {
            serde_yaml::from_str(text).map_err(|e| RallyError::yaml(path, &e))?
        } else {
            // serde_yaml names the field path of a schema error ("a.b: unknown field ..."):
            // report it in the file of the chain that sets that field.
            serde_yaml::from_value(merged).map_err(|e| {
                let message = e.to_string();
                let field = message.split_once(": ").map(|(f, _)| f).unwrap_or("");
                let l = super::extends::layer_of(&layers, field);
                RallyError::invalid(&l.path, &l.text, field, message.clone())
            })?
        };
        let base = path.parent().unwrap_or(Path::new("."));
        let invalid = |field: &str, msg: String| {
            let l = super::extends::layer_of(&layers, field);
            RallyError::invalid(&l.path, &l.text, field, msg)
        };

        let track_path = base.join(&file.track);
        if !track_path.exists() {
            return Err(invalid(
                "track",
                format!("the track file {} does not exist", track_path.display()),
            ));
        }
        let track = Arc::new(Track::load(&track_path)?);
        let direction = file.direction.unwrap_or(track.spec().nominal_direction);
        if let Some(0) = file.laps {
            return Err(invalid("laps", "must be at least 1".into()));
        }
        let duration_s = match (file.duration_s, file.laps) {
            (Some(d), _) if !(d > 0.0 && d.is_finite()) => {
                return Err(invalid("duration_s", format!("must be positive, got {d}")))
            }
            (Some(d), _) => d,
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
        not_negative("controller.latency_ms", file.controller.latency_ms)?;
        not_negative(
            "controller.steering_dither",
            file.controller.steering_dither,
        )?;
        // The controller's own range checks, reported where the file sets the field.
        if let Err(stack::MppiError::Config { field, message }) = file.controller.mppi.validate() {
            return Err(invalid(&format!("controller.mppi.{field}"), message));
        }
        positive("estimation.rate_hz", file.estimation.rate_hz)?;
        not_negative("estimation.latency_ms", file.estimation.latency_ms)?;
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
        let e = &file.estimation;
        positive("estimation.measurement_hz", e.measurement_hz)?;
        positive("estimation.resample_hz", e.resample_hz)?;
        positive("estimation.converged_m", e.converged_m)?;
        positive("estimation.converged_for_s", e.converged_for_s)?;
        positive("estimation.init_window_s", e.init_window_s)?;
        positive("estimation.lost_m", e.lost_m)?;
        positive("estimation.lost_after_s", e.lost_after_s)?;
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
        positive("estimation.particle_filter.lambda", pf.lambda as f64)?;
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
        if file.start.lateral_m.abs() > track.centreline().min_width() / 2.0 {
            return Err(invalid(
                "start.lateral_m",
                format!("{} m puts the car off the track", file.start.lateral_m),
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
                ModelFile::load(&mp)?.params
            }
            None => {
                ModelFile::from_yaml_str(
                    DEFAULT_MODEL,
                    Path::new("vehicles/autorally-single-track.yaml"),
                )?
                .params
            }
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

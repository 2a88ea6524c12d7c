use serde::{Deserialize, Serialize};

/// Where the particles start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitMode {
    /// Around the known start pose, with the spreads below.
    Known,
    /// Uniformly over the whole track surface, heading along it in either direction.
    Global,
}

/// How the filter starts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitSpec {
    /// Known start or global initialisation.
    pub mode: InitMode,
    /// Known start: position spread (one sigma), m.
    pub position_std: f32,
    /// Known start: heading spread, rad.
    pub heading_std: f32,
    /// Known start: speed spread, m/s.
    pub speed_std: f32,
}

impl Default for InitSpec {
    fn default() -> Self {
        InitSpec {
            mode: InitMode::Known,
            position_std: 0.5,
            heading_std: 0.1,
            speed_std: 0.3,
        }
    }
}

/// Settings of the particle filter (the paper's values by default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ParticleFilterConfig {
    /// Number of particles.
    pub particles: usize,
    /// Heading diffusion, rad per sqrt(s).
    pub sigma_psi: f32,
    /// Velocity diffusion, m/s per sqrt(s).
    pub sigma_v: f32,
    /// Standard deviation of the front wheels' mean speed, m/s.
    pub wheel_sigma: f32,
    /// Sharpness lambda of the image likelihood lambda exp(-(lambda/N) sum |M - I|).
    pub lambda: f32,
    /// Start.
    pub init: InitSpec,
}

impl Default for ParticleFilterConfig {
    fn default() -> Self {
        ParticleFilterConfig {
            particles: 6400,
            sigma_psi: 0.275,
            sigma_v: 0.75,
            wheel_sigma: 2.5,
            lambda: 30.0,
            init: InitSpec::default(),
        }
    }
}

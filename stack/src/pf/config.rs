use serde::{Deserialize, Serialize};
use tracks::LocalMapSpec;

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

/// The part of the local map the image likelihood compares: the rows nearest the car and the
/// columns about its centre line. By default the paper's: its GPU code compared a 35 x 25 crop
/// of the 40 x 56 output, which helps a network that errs in the far rows and the outer columns
/// (a bias there shifts the estimate along the track), costs look-ahead at speed, and costs
/// less than half the comparison of every pixel. With the shipped ED-R-S it localises as well
/// as every pixel on the default vision scenario, 0.03 m worse on unseen generated tracks, and
/// at race speed every pixel localises clearly better (docs/sweeps/window-vision/).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImageWindow {
    /// Rows compared, counted from the row nearest the car (35 of the 56 by default).
    pub rows: usize,
    /// Columns compared, centred across the map (25 of the 40 by default).
    pub cols: usize,
}

impl Default for ImageWindow {
    fn default() -> Self {
        ImageWindow { rows: 35, cols: 25 }
    }
}

/// The pixels of a local map that [`ImageWindow`] selects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WindowBounds {
    /// First row compared (row 0 is the farthest from the car).
    pub row0: usize,
    /// Rows compared.
    pub rows: usize,
    /// First column compared.
    pub col0: usize,
    /// Columns compared.
    pub cols: usize,
}

impl WindowBounds {
    /// Pixels compared.
    pub fn pixels(&self) -> usize {
        self.rows * self.cols
    }
}

impl ImageWindow {
    /// The pixels selected on `spec`'s layout; an error says which count does not fit.
    pub fn resolve(&self, spec: LocalMapSpec) -> Result<WindowBounds, String> {
        let (rows, cols) = (self.rows, self.cols);
        if rows == 0 || rows > spec.rows {
            return Err(format!(
                "rows must be in 1..={} (the local map's rows), got {rows}",
                spec.rows
            ));
        }
        if cols == 0 || cols > spec.cols {
            return Err(format!(
                "cols must be in 1..={} (the local map's columns), got {cols}",
                spec.cols
            ));
        }
        Ok(WindowBounds {
            row0: spec.rows - rows,
            rows,
            col0: (spec.cols - cols) / 2,
            cols,
        })
    }
}

/// What the wheel-speed likelihood compares the front wheels' mean speed with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WheelModel {
    /// The paper's: the body's forward speed, |v_x|.
    BodyForward,
    /// The front axle's speed over the ground, sqrt(v_x^2 + (v_y + l_f r)^2), signed by v_x:
    /// what a front wheel rolling at a small slip angle reads at any body slip angle. In a
    /// slide the front wheels point along the front axle's motion, not along the body: at 40
    /// deg of body slip |v_x| is a quarter below what they read, and the body-forward model
    /// pulls every particle's speed up by that much. Rolling backwards the wheels read a
    /// negative speed, as the signed model says.
    FrontAxle,
    /// The front axle's velocity along the steered front wheels' heading,
    /// v_x cos(delta) + (v_y + l_f r) sin(delta), delta the steering angle at the wheels (a
    /// [`WheelContext`] with each sample): what an undriven front wheel rolling without
    /// longitudinal slip reads at any slip angle. [`FrontAxle`](Self::FrontAxle) ignores the
    /// slip angle, so in a bend it predicts more than the wheels read (race mode on the true
    /// state: 0.14 m/s above them at up to 5 deg of body slip, 0.44 m/s at 5 to 15 deg, off the
    /// brakes), where this model is within 0.02 to 0.05 m/s of them (spread 0.09 to 0.13 m/s).
    /// Without a context (steering unknown) it is v_x, the body's signed forward speed (to the
    /// polynomial cosine's rounding, a few parts per million).
    FrontWheel,
}

/// What the car's own actuators did while a wheel-speed sample was taken: the steering angle at
/// the front wheels (the servo's feedback) and whether the brakes were on. The car knows both;
/// [`WheelModel::FrontWheel`] needs the angle and `wheel_slip_sigma_braking_only` the brakes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelContext {
    /// Steering angle at the front wheels, rad, positive left.
    pub steering_rad: f32,
    /// Whether the brakes were applied.
    pub braking: bool,
}

impl WheelContext {
    /// Nothing known: wheels straight ahead, and the brakes possibly on (so the slow side's
    /// `wheel_slip_sigma` holds, as it always does without a context).
    pub const UNKNOWN: WheelContext = WheelContext {
        steering_rad: 0.0,
        braking: true,
    };
}

/// A gate on the front wheels' speed: a sample that reads more than `margin_mps` slower than
/// the speed the filter predicts for the front axle is not used, for at most `max_hold_s` in a
/// row.
///
/// Why: under hard braking the undriven front wheels lock and read near zero while the car
/// still moves at metres a second; every sample then pulls the particles' speeds down, and the
/// estimate falls behind the car along the track (race mode on gtarf: 1 to 3 m behind after the
/// braking zones, with oracle perception as with the network). The particles' speeds are carried
/// through the lock by the IMU, which measures the body's deceleration directly. Held for longer
/// than `max_hold_s`, the gate believes the wheels again until a sample agrees with the
/// prediction, so a filter whose speed has drifted high is still pulled back.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelLockGate {
    /// How far below the predicted front-axle speed a sample may read and still be used, m/s.
    pub margin_mps: f32,
    /// The longest run of gated samples, s.
    pub max_hold_s: f32,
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
    /// Standard deviation of the front wheels' mean speed, m/s, for updates at
    /// `wheel_sigma_rate_hz`.
    pub wheel_sigma: f32,
    /// The rate of wheel updates `wheel_sigma` is meant for, Hz: the paper processed its
    /// measurements at 20 Hz. Samples applied at another rate (each wheel-speed sample as it
    /// arrives, 70 Hz) are tempered by this rate over theirs, so the wheel term carries the same
    /// information per second whatever the sensor's rate: treated as independent at 3.5 times
    /// the rate, its errors (wheel slip under power and braking) would pin the particles'
    /// speeds 3.5 times harder.
    pub wheel_sigma_rate_hz: f32,
    /// What the front wheels' mean speed is compared with.
    pub wheel_model: WheelModel,
    /// Standard deviation of the wheel-speed likelihood where the front wheels read slower
    /// than the particle's speed, m/s (for updates at `wheel_sigma_rate_hz`). The front wheels
    /// are not driven: beyond their noise they never read fast, but under the brakes they slip
    /// and read slow, by metres a second when they lock. A symmetric likelihood then pulls
    /// every particle back by the slip, and the estimate falls behind the car under braking
    /// (race mode: 0.3 to 1.5 m/s of along-track drift while the wheels read 2 to 4 m/s slow).
    pub wheel_slip_sigma: f32,
    /// Whether `wheel_slip_sigma` holds only while the brakes are on (off: whenever the wheels
    /// read slow). Off the brakes the undriven front wheels roll freely and read what
    /// [`WheelModel::FrontWheel`] predicts to about 0.1 m/s, so a particle faster than they
    /// read is as unlikely as a slower one; the slow side's wide sigma there let a filter whose
    /// speed had drifted high after a slide stay fast along a straight, where the cost map
    /// cannot place the car along the track.
    pub wheel_slip_sigma_braking_only: bool,
    /// A gate that keeps the samples of locked front wheels out of the filter (none by default,
    /// so the paper's filter is what is tested).
    pub wheel_lock_gate: Option<WheelLockGate>,
    /// Sharpness lambda of the image likelihood lambda exp(-(lambda/N) sum |M - I|).
    pub lambda: f32,
    /// Start.
    pub init: InitSpec,
    /// The part of the local map the image likelihood compares.
    pub window: ImageWindow,
}

impl Default for ParticleFilterConfig {
    fn default() -> Self {
        ParticleFilterConfig {
            particles: 6400,
            sigma_psi: 0.275,
            sigma_v: 0.75,
            wheel_sigma: 2.5,
            wheel_sigma_rate_hz: 20.0,
            wheel_model: WheelModel::BodyForward,
            wheel_slip_sigma: 2.5,
            wheel_slip_sigma_braking_only: false,
            wheel_lock_gate: None,
            lambda: 30.0,
            init: InitSpec::default(),
            window: ImageWindow::default(),
        }
    }
}

use serde::{Deserialize, Serialize};

/// Every physical parameter of the car. Defaults are the AutoRally platform's figures; a
/// scenario may override any field.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleParams {
    /// Mass, inertia and geometry.
    pub chassis: ChassisParams,
    /// Springs and dampers.
    pub suspension: SuspensionParams,
    /// The tyre model.
    pub tire: TireParams,
    /// Drive motor and brakes.
    pub motor: MotorParams,
    /// The steering servo.
    pub steering: SteeringParams,
}

/// Mass properties and geometry of the chassis (wheels lumped into the one rigid body; their
/// spin is a separate state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChassisParams {
    /// Total mass, kg (AutoRally: 20.5 kg chassis plus four wheels, about 23.9 kg).
    pub mass: f64,
    /// Principal moments of inertia about the centre of mass (roll, pitch, yaw), kg m^2.
    pub inertia: [f64; 3],
    /// Wheelbase, m.
    pub wheelbase: f64,
    /// Distance from the centre of mass forward to the front axle, m.
    pub cg_to_front: f64,
    /// Track width (hub to hub), m.
    pub track_width: f64,
    /// Height of the centre of mass above flat ground at rest, m.
    pub cg_height: f64,
    /// Half-extents of the collision box (length, width, height), m.
    pub half_extents: [f64; 3],
    /// Aerodynamic drag area Cd*A, m^2.
    pub drag_area: f64,
}

impl Default for ChassisParams {
    fn default() -> Self {
        ChassisParams {
            mass: 23.9,
            inertia: [0.35, 1.1, 1.25],
            wheelbase: 0.57,
            cg_to_front: 0.31,
            track_width: 0.40,
            cg_height: 0.14,
            half_extents: [0.46, 0.23, 0.085],
            drag_area: 0.03,
        }
    }
}

/// Ray-cast suspension, per wheel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SuspensionParams {
    /// Spring stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N s/m.
    pub damping: f64,
    /// Static compression on flat ground (sets the spring's rest length), m.
    pub static_compression: f64,
    /// Travel before the bump stop, m.
    pub travel: f64,
}

impl Default for SuspensionParams {
    fn default() -> Self {
        SuspensionParams {
            stiffness: 4000.0,
            damping: 160.0,
            static_compression: 0.015,
            travel: 0.05,
        }
    }
}

/// The tyre: `F = mu * Fz * sin(C * atan(B * s))` on the combined slip
/// `s = sqrt(kappa^2 + tan(alpha)^2)`, split between the longitudinal and lateral directions in
/// proportion to each slip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TireParams {
    /// Stiffness factor B.
    pub b: f64,
    /// Shape factor C (above 1 the force falls past the peak, which lets the car slide).
    pub c: f64,
    /// Wheel radius, m.
    pub radius: f64,
    /// Spin inertia of a front wheel, kg m^2.
    pub front_inertia: f64,
    /// Spin inertia of a rear wheel including its share of the drivetrain, kg m^2.
    pub rear_inertia: f64,
    /// Rolling resistance coefficient (fraction of the load).
    pub rolling_resistance: f64,
    /// Speed below which slip is computed against this floor instead of the speed, m/s (keeps
    /// the slip equations well conditioned at standstill).
    pub low_speed: f64,
}

impl Default for TireParams {
    fn default() -> Self {
        TireParams {
            b: 10.0,
            c: 1.5,
            radius: 0.095,
            front_inertia: 0.004,
            rear_inertia: 0.012,
            rolling_resistance: 0.015,
            low_speed: 1.0,
        }
    }
}

/// Rear-wheel drive motor and four-wheel brakes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorParams {
    /// Total drive torque at the rear wheels at standstill and full throttle, N m.
    pub max_torque: f64,
    /// Wheel surface speed at which the drive torque falls to zero, m/s.
    pub no_load_speed: f64,
    /// Drag torque of the drivetrain when coasting, N m per (rad/s) at the rear wheels.
    pub coast_drag: f64,
    /// Total brake torque at full brake, N m, over all four wheels.
    pub max_brake_torque: f64,
    /// Share of the brake torque on the front axle.
    pub brake_front_share: f64,
    /// Reverse, as the car's speed controller has it: a brake command while the car rolls
    /// forward slower than this (m/s, over the ground) drives it backwards instead. Without reverse a
    /// car that stops nose to a barrier, or across the track, can never get away (set a
    /// negative value to leave the car without reverse).
    pub reverse_below_speed: f64,
    /// Drive torque in reverse at full command, as a share of `max_torque`.
    pub reverse_torque_share: f64,
    /// Wheel surface speed backwards at which the reverse torque falls to zero, m/s.
    pub reverse_no_load_speed: f64,
}

impl Default for MotorParams {
    fn default() -> Self {
        MotorParams {
            max_torque: 30.0,
            no_load_speed: 28.0,
            coast_drag: 0.004,
            max_brake_torque: 22.0,
            brake_front_share: 0.6,
            // A hobby-grade speed controller's reverse: engaged from (near) standstill, with
            // part of the forward power and a low top speed.
            reverse_below_speed: 0.3,
            reverse_torque_share: 0.5,
            reverse_no_load_speed: 4.0,
        }
    }
}

/// The steering servo.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SteeringParams {
    /// Wheel angle at a command of +-1, degrees.
    pub max_angle_deg: f64,
    /// Servo slew rate at the wheels, degrees per second.
    pub max_rate_deg_s: f64,
}

impl Default for SteeringParams {
    fn default() -> Self {
        SteeringParams {
            max_angle_deg: 21.0,
            max_rate_deg_s: 240.0,
        }
    }
}

/// The IMU's error model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuParams {
    /// Accelerometer white noise, standard deviation per sample, m/s^2.
    pub accel_noise: f64,
    /// Gyro white noise, standard deviation per sample, rad/s.
    pub gyro_noise: f64,
    /// Initial accelerometer bias (each axis), m/s^2.
    pub accel_bias: [f64; 3],
    /// Initial gyro bias (each axis), rad/s.
    pub gyro_bias: [f64; 3],
    /// Accelerometer bias random walk, m/s^2 per sqrt(s).
    pub accel_bias_walk: f64,
    /// Gyro bias random walk, rad/s per sqrt(s).
    pub gyro_bias_walk: f64,
    /// Corner frequency of the sensor's anti-aliasing filter, Hz.
    pub bandwidth_hz: f64,
    /// Full-scale range of the accelerometer, m/s^2 (readings saturate there).
    pub accel_range: f64,
    /// Full-scale range of the gyro, rad/s.
    pub gyro_range: f64,
}

impl Default for ImuParams {
    fn default() -> Self {
        ImuParams {
            accel_noise: 0.05,
            gyro_noise: 0.005,
            accel_bias: [0.0; 3],
            gyro_bias: [0.0; 3],
            accel_bias_walk: 0.002,
            gyro_bias_walk: 0.0002,
            bandwidth_hz: 40.0,
            accel_range: 16.0 * 9.81,
            gyro_range: 2000f64.to_radians(),
        }
    }
}

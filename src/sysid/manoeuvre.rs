//! The identification manoeuvres: each a small state machine that turns the car's true state into
//! commands, from a standstill to (and past) the limit, and says when it is done.

use msgs::{Control, SplitMix64, VehicleState};
use serde::{Deserialize, Serialize};

/// What kind of manoeuvre a run is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ManoeuvreKind {
    /// A steady circle at a slowly rising speed until the car cannot hold it.
    Circle,
    /// A straight run-up, then a step of the steering held with the throttle.
    StepSteer,
    /// A steady circle, then full throttle with the steering held, then counter-steer.
    PowerSlide,
    /// A steady circle, then the brake with the steering held.
    BrakeInTurn,
    /// Two tangent circles driven in turn at a rising speed.
    FigureEight,
    /// Pure pursuit along the pad with smooth random steering, throttle and speed targets.
    RandomDrive,
}

/// A circle in the pad's plane, driven counter-clockwise (`direction` +1) or clockwise (-1).
#[derive(Debug, Clone, Copy)]
pub struct Circle {
    /// Centre, m.
    pub centre: [f64; 2],
    /// Radius, m.
    pub radius: f64,
    /// +1 counter-clockwise, -1 clockwise.
    pub direction: f64,
}

impl Circle {
    /// Distance of `p` from the circle, m.
    pub fn error(&self, p: [f64; 2]) -> f64 {
        ((p[0] - self.centre[0]).hypot(p[1] - self.centre[1]) - self.radius).abs()
    }

    /// The point `ahead` metres along the circle from the projection of `p`.
    fn ahead(&self, p: [f64; 2], ahead: f64) -> [f64; 2] {
        let phi = (p[1] - self.centre[1]).atan2(p[0] - self.centre[0]);
        let a = phi + self.direction * ahead / self.radius;
        [
            self.centre[0] + self.radius * a.cos(),
            self.centre[1] + self.radius * a.sin(),
        ]
    }

    /// Angle of `p` around the centre, rad.
    fn angle(&self, p: [f64; 2]) -> f64 {
        (p[1] - self.centre[1]).atan2(p[0] - self.centre[0])
    }
}

/// Settings the state machines share: the car's steering geometry and the command limits.
#[derive(Debug, Clone, Copy)]
pub struct Driver {
    /// Wheelbase, m.
    pub wheelbase: f64,
    /// Steering angle at a command of 1, rad.
    pub max_steer: f64,
    /// Throttle limits [min, max].
    pub throttle_limits: [f64; 2],
}

impl Driver {
    /// Pure-pursuit steering toward `target`.
    pub fn pursue(&self, s: &VehicleState, target: [f64; 2]) -> f64 {
        let (dx, dy) = (target[0] - s.pose.x, target[1] - s.pose.y);
        let local_y = -s.pose.yaw.sin() * dx + s.pose.yaw.cos() * dy;
        let curvature = 2.0 * local_y / (dx * dx + dy * dy).max(0.25);
        (curvature * self.wheelbase).atan() / self.max_steer
    }

    /// A gentle speed loop: full throttle from standstill only spins the car on the spot.
    pub fn hold_speed(&self, s: &VehicleState, target: f64) -> f64 {
        (0.12 * (target - s.vx) + 0.12).clamp(-0.6, 0.5)
    }

    /// Pure pursuit on `circle`, with a lookahead that grows with speed.
    fn on_circle(&self, s: &VehicleState, circle: &Circle) -> f64 {
        let p = [s.pose.x, s.pose.y];
        self.pursue(s, circle.ahead(p, 1.5 + 0.25 * s.vx.max(0.0)))
    }

    fn control(&self, steering: f64, throttle: f64) -> Control {
        Control {
            steering: steering.clamp(-1.0, 1.0),
            throttle: throttle.clamp(self.throttle_limits[0], self.throttle_limits[1]),
        }
    }
}

/// An Ornstein-Uhlenbeck process: smooth random excitation.
#[derive(Debug, Clone)]
pub(crate) struct Ou {
    x: f64,
    tau: f64,
    std: f64,
}

impl Ou {
    /// A process at 0 with time constant `tau` (s) and standard deviation `std`.
    pub(crate) fn new(tau: f64, std: f64) -> Ou {
        Ou { x: 0.0, tau, std }
    }

    /// Advances by `dt` seconds and returns the new value.
    pub(crate) fn step(&mut self, dt: f64, rng: &mut SplitMix64) -> f64 {
        let a = (-dt / self.tau).exp();
        self.x = a * self.x + self.std * (1.0 - a * a).sqrt() * rng.next_normal();
        self.x
    }
}

/// Where a manoeuvre is in its course.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Reaching the entry speed on the path.
    Settle,
    /// The manoeuvre proper, since this time (s), with the commands it holds.
    Act { since: f64, held: [f64; 2] },
    /// A recovery after the act (power slide's counter-steer), since this time.
    Recover { since: f64 },
}

/// One manoeuvre run in progress.
#[derive(Debug, Clone)]
pub struct Manoeuvre {
    /// Its kind.
    pub kind: ManoeuvreKind,
    /// +1 left, -1 right.
    pub direction: f64,
    /// The path it follows (for the figure eight, the first circle).
    circle: Circle,
    /// The figure eight's other circle.
    other: Option<Circle>,
    /// Entry speed (circle manoeuvres, step steer), m/s.
    speed: f64,
    /// Speed ramp, m/s per s (rising circles and eights).
    ramp: f64,
    /// Step steer amplitude, or the brake level of a brake in a turn.
    level: f64,
    phase: Phase,
    /// Angle swept on the current figure-eight circle, rad.
    swept: f64,
    last_angle: Option<f64>,
    noise: Option<(Ou, Ou, SplitMix64)>,
    /// Random drive: the current speed target.
    target: f64,
    /// Time limit, s.
    pub limit_s: f64,
}

impl Manoeuvre {
    /// A manoeuvre of `kind` to the side `direction` (+1 left) on `circle`, with its entry
    /// `speed`, `ramp` and `level` as each kind reads them.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        kind: ManoeuvreKind,
        direction: f64,
        circle: Circle,
        other: Option<Circle>,
        speed: f64,
        ramp: f64,
        level: f64,
        limit_s: f64,
        seed: u64,
    ) -> Manoeuvre {
        let noise = (kind == ManoeuvreKind::RandomDrive).then(|| {
            (
                Ou::new(0.4, 0.35),
                Ou::new(0.5, 0.35),
                SplitMix64::new(seed),
            )
        });
        Manoeuvre {
            kind,
            direction,
            circle,
            other,
            speed,
            ramp,
            level,
            phase: Phase::Settle,
            swept: 0.0,
            last_angle: None,
            noise,
            target: 4.0,
            limit_s,
        }
    }

    /// What the manoeuvre was set to, for the index.
    pub fn describe(&self) -> String {
        match self.kind {
            ManoeuvreKind::Circle => format!(
                "radius {} m, speed from 2 m/s rising {} m/s per s",
                self.circle.radius, self.ramp
            ),
            ManoeuvreKind::FigureEight => format!(
                "radius {} m, speed from 2 m/s rising {} m/s per s",
                self.circle.radius, self.ramp
            ),
            ManoeuvreKind::StepSteer => {
                format!("{} m/s, step of {} to the side", self.speed, self.level)
            }
            ManoeuvreKind::PowerSlide => format!(
                "radius {} m at {} m/s, then full throttle",
                self.circle.radius, self.speed
            ),
            ManoeuvreKind::BrakeInTurn => format!(
                "radius {} m at {} m/s, then brake {}",
                self.circle.radius, self.speed, self.level
            ),
            ManoeuvreKind::RandomDrive => {
                "pure pursuit with random steering, throttle and speed targets 2-13 m/s".into()
            }
        }
    }

    /// Whether the run-up is over: the entry speed held after 2 s, or 12 s gone.
    fn settled(&self, s: &VehicleState, t: f64) -> bool {
        (s.vx - self.speed).abs() < 0.3 && t > 2.0 || t > 12.0
    }

    /// The commands for the state `s` at time `t` (s since the run's start), or `None` when the
    /// manoeuvre is over.
    pub fn command(&mut self, d: &Driver, s: &VehicleState, t: f64) -> Option<Control> {
        if t >= self.limit_s {
            return None;
        }
        let p = [s.pose.x, s.pose.y];
        match self.kind {
            ManoeuvreKind::Circle => {
                let target = 2.0 + self.ramp * t;
                // The car is past what it can hold once it has drifted well off the circle
                // at speed: the data up to there covers the limit.
                if t > 3.0 && self.circle.error(p) > 2.0 {
                    return None;
                }
                Some(d.control(d.on_circle(s, &self.circle), d.hold_speed(s, target)))
            }
            ManoeuvreKind::FigureEight => {
                let target = 2.0 + self.ramp * t;
                let a = self.circle.angle(p);
                if let Some(last) = self.last_angle {
                    let da = (a - last + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI;
                    self.swept += da * self.circle.direction;
                }
                self.last_angle = Some(a);
                if self.swept >= std::f64::consts::TAU {
                    // A full loop: over to the other circle at the tangent point.
                    let other = self.other.expect("a figure eight has two circles");
                    self.other = Some(self.circle);
                    self.circle = other;
                    self.swept = 0.0;
                    self.last_angle = None;
                }
                if t > 3.0 && self.circle.error(p) > 2.5 {
                    return None;
                }
                Some(d.control(d.on_circle(s, &self.circle), d.hold_speed(s, target)))
            }
            ManoeuvreKind::StepSteer => match self.phase {
                Phase::Settle => {
                    let steer = d.on_circle(s, &self.circle);
                    let thr = d.hold_speed(s, self.speed);
                    if self.settled(s, t) {
                        self.phase = Phase::Act {
                            since: t,
                            held: [self.direction * self.level, thr],
                        };
                    }
                    Some(d.control(steer, thr))
                }
                Phase::Act { since, held } => {
                    (t - since < 2.0).then(|| d.control(held[0], held[1]))
                }
                Phase::Recover { .. } => None,
            },
            ManoeuvreKind::PowerSlide => match self.phase {
                Phase::Settle => {
                    let steer = d.on_circle(s, &self.circle);
                    if self.settled(s, t) {
                        self.phase = Phase::Act {
                            since: t,
                            held: [steer, d.throttle_limits[1]],
                        };
                    }
                    Some(d.control(steer, d.hold_speed(s, self.speed)))
                }
                Phase::Act { since, held } => {
                    if t - since >= 1.5 {
                        self.phase = Phase::Recover { since: t };
                    }
                    Some(d.control(held[0], held[1]))
                }
                Phase::Recover { since } => {
                    (t - since < 1.5).then(|| d.control(-0.6 * self.direction, 0.15))
                }
            },
            ManoeuvreKind::BrakeInTurn => match self.phase {
                Phase::Settle => {
                    let steer = d.on_circle(s, &self.circle);
                    if self.settled(s, t) {
                        self.phase = Phase::Act {
                            since: t,
                            held: [steer, -self.level],
                        };
                    }
                    Some(d.control(steer, d.hold_speed(s, self.speed)))
                }
                Phase::Act { since, held } => (t - since < 2.5 && (s.vx > 0.3 || t - since < 0.5))
                    .then(|| d.control(held[0], held[1])),
                Phase::Recover { .. } => None,
            },
            ManoeuvreKind::RandomDrive => {
                let (steer_noise, throttle_noise, rng) =
                    self.noise.as_mut().expect("a random drive has its noise");
                let dt = 1.0 / super::SYSID_RATE_HZ;
                if ((t * super::SYSID_RATE_HZ).round() as u64).is_multiple_of(150) {
                    self.target = 2.0 + 11.0 * rng.next_f64();
                }
                let steer = d.on_circle(s, &self.circle) + steer_noise.step(dt, rng);
                let thr = d.hold_speed(s, self.target) + throttle_noise.step(dt, rng);
                Some(d.control(steer, thr))
            }
        }
    }
}

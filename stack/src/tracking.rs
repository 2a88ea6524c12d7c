//! State feedback along MPPI's plan (the paper's lesson C, as AutoRally runs it): the plan's
//! nominal trajectory is linearised on the planning model and a time-varying LQR gives gains
//! `K_t`, so that between optimisations the command follows fresher state estimates:
//! `u = u_nom(t) + K_t (x - x_nom(t))`.
//!
//! The error state is (x, y, yaw, v_x, v_y, yaw rate, steering angle); roll is carried at its
//! nominal value. Jacobians are central differences of the planning model's step, the Riccati
//! recursion runs in f64.

use crate::{Dynamics, ModelControl, ModelState};
use serde::{Deserialize, Serialize};

/// Size of the error state.
const NX: usize = 7;
/// Size of the command.
const NU: usize = 2;

/// Settings of the feedback: whether it runs, and the LQR's weights, each the inverse square of
/// an error one is willing to accept (so they read in the state's units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FeedbackConfig {
    /// Track the plan with state feedback between optimisations (false: the plan's command is
    /// held until the next one, the paper's MPPI as written).
    pub enabled: bool,
    /// Acceptable position error, m.
    pub position_m: f32,
    /// Acceptable heading error, rad.
    pub heading_rad: f32,
    /// Acceptable forward-speed error, m/s.
    pub speed_mps: f32,
    /// Acceptable lateral-speed error, m/s.
    pub lateral_speed_mps: f32,
    /// Acceptable yaw-rate error, rad/s.
    pub yaw_rate_rps: f32,
    /// Acceptable steering correction (normalised command).
    pub steering: f32,
    /// Acceptable throttle correction (normalised command).
    pub throttle: f32,
}

impl Default for FeedbackConfig {
    fn default() -> Self {
        FeedbackConfig {
            enabled: false,
            position_m: 0.5,
            heading_rad: 0.1,
            speed_mps: 1.0,
            lateral_speed_mps: 1.0,
            yaw_rate_rps: 0.5,
            steering: 0.2,
            throttle: 0.3,
        }
    }
}

impl FeedbackConfig {
    /// Checks that every tolerance is a positive number; the error names the field.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        for (field, v) in [
            ("position_m", self.position_m),
            ("heading_rad", self.heading_rad),
            ("speed_mps", self.speed_mps),
            ("lateral_speed_mps", self.lateral_speed_mps),
            ("yaw_rate_rps", self.yaw_rate_rps),
            ("steering", self.steering),
            ("throttle", self.throttle),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err((field, format!("must be positive, got {v}")));
            }
        }
        Ok(())
    }

    fn q(&self) -> [f64; NX] {
        let w = |e: f32| 1.0 / (e as f64 * e as f64);
        [
            w(self.position_m),
            w(self.position_m),
            w(self.heading_rad),
            w(self.speed_mps),
            w(self.lateral_speed_mps),
            w(self.yaw_rate_rps),
            0.0,
        ]
    }

    fn r(&self) -> [f64; NU] {
        let w = |e: f32| 1.0 / (e as f64 * e as f64);
        [w(self.steering), w(self.throttle)]
    }
}

/// The plan with its gains: what the loop tracks until the next optimisation.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingPlan {
    /// The nominal states, from the state the plan started at, one per step (`controls.len()`
    /// + 1 of them).
    pub states: Vec<ModelState>,
    /// The nominal commands, one per step.
    pub controls: Vec<ModelControl>,
    /// The gains of each step: command correction per unit of error state.
    pub gains: Vec<[[f32; NX]; NU]>,
    /// Step length, s.
    pub dt: f32,
    /// Command limits: steering [min, max], throttle [min, max].
    pub limits: [[f32; 2]; 2],
}

fn to_vec(s: &ModelState) -> [f64; NX] {
    [
        s.x as f64,
        s.y as f64,
        s.yaw as f64,
        s.vx as f64,
        s.vy as f64,
        s.yaw_rate as f64,
        s.steer as f64,
    ]
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// `x - nominal` as an error state, the heading difference wrapped.
fn error(x: &ModelState, nominal: &ModelState) -> [f64; NX] {
    let (a, b) = (to_vec(x), to_vec(nominal));
    let mut e = [0.0; NX];
    for i in 0..NX {
        e[i] = a[i] - b[i];
    }
    e[2] = wrap(e[2]);
    e
}

fn perturbed(s: &ModelState, i: usize, d: f32) -> ModelState {
    let mut p = *s;
    match i {
        0 => p.x += d,
        1 => p.y += d,
        2 => p.yaw += d,
        3 => p.vx += d,
        4 => p.vy += d,
        5 => p.yaw_rate += d,
        _ => p.steer += d,
    }
    p
}

/// Step sizes of the central differences, per error-state entry and per command.
const STATE_STEP: [f32; NX] = [0.01, 0.01, 0.002, 0.01, 0.01, 0.005, 0.002];
const CONTROL_STEP: [f32; NU] = [0.002, 0.002];

type Mat = [[f64; NX]; NX];

/// The linearisation of one step at (x, u): A (NX x NX) and B (NX x NU). Inlined into
/// [`tracking_plan`], so that its steps are compiled for the caller's vector set.
#[inline(always)]
fn jacobians<D: Dynamics>(
    model: &D,
    x: &ModelState,
    u: ModelControl,
    dt: f32,
) -> (Mat, [[f64; NU]; NX]) {
    let step = |s: ModelState, u: ModelControl| {
        let mut s = s;
        model.step(&mut s, u, dt);
        s
    };
    let mut a = [[0.0; NX]; NX];
    let mut b = [[0.0; NU]; NX];
    for j in 0..NX {
        let h = STATE_STEP[j];
        let plus = step(perturbed(x, j, h), u);
        let minus = step(perturbed(x, j, -h), u);
        let d = error(&plus, &minus);
        for i in 0..NX {
            a[i][j] = d[i] / (2.0 * h as f64);
        }
    }
    for j in 0..NU {
        let h = CONTROL_STEP[j];
        let nudge = |sign: f32| {
            let mut v = u;
            if j == 0 {
                v.steering += sign * h;
            } else {
                v.throttle += sign * h;
            }
            v
        };
        let d = error(&step(*x, nudge(1.0)), &step(*x, nudge(-1.0)));
        for i in 0..NX {
            b[i][j] = d[i] / (2.0 * h as f64);
        }
    }
    (a, b)
}

/// The nominal trajectory of `controls` from `x0` on `model`, and its time-varying LQR gains
/// for `cfg`'s weights (the terminal cost is the running state cost). Inlined, so that a
/// caller compiled for a vector set (the controller's) compiles the model's steps for it too.
#[inline(always)]
pub fn tracking_plan<D: Dynamics>(
    model: &D,
    x0: &ModelState,
    controls: &[ModelControl],
    dt: f32,
    limits: [[f32; 2]; 2],
    cfg: &FeedbackConfig,
) -> TrackingPlan {
    let n = controls.len();
    let mut states = Vec::with_capacity(n + 1);
    let mut x = *x0;
    states.push(x);
    for u in controls {
        model.step(&mut x, *u, dt);
        states.push(x);
    }
    let (q, r) = (cfg.q(), cfg.r());
    let mut p: Mat = [[0.0; NX]; NX];
    for i in 0..NX {
        p[i][i] = q[i];
    }
    let mut gains = vec![[[0.0f32; NX]; NU]; n];
    for t in (0..n).rev() {
        let (a, b) = jacobians(model, &states[t], controls[t], dt);
        // PB = P B (NX x NU), PA = P A (NX x NX).
        let mut pb = [[0.0; NU]; NX];
        let mut pa = [[0.0; NX]; NX];
        for i in 0..NX {
            for k in 0..NX {
                let pik = p[i][k];
                for j in 0..NU {
                    pb[i][j] += pik * b[k][j];
                }
                for j in 0..NX {
                    pa[i][j] += pik * a[k][j];
                }
            }
        }
        // S = R + B^T P B (NU x NU), G = B^T P A (NU x NX).
        let mut s = [[0.0; NU]; NU];
        let mut g = [[0.0; NX]; NU];
        for i in 0..NU {
            s[i][i] = r[i];
            for k in 0..NX {
                for j in 0..NU {
                    s[i][j] += b[k][i] * pb[k][j];
                }
                for j in 0..NX {
                    g[i][j] += b[k][i] * pa[k][j];
                }
            }
        }
        let det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
        let inv = [
            [s[1][1] / det, -s[0][1] / det],
            [-s[1][0] / det, s[0][0] / det],
        ];
        // K = -S^-1 G: u - u_nom = K (x - x_nom).
        let mut k = [[0.0; NX]; NU];
        for i in 0..NU {
            for j in 0..NX {
                k[i][j] = -(inv[i][0] * g[0][j] + inv[i][1] * g[1][j]);
            }
        }
        // P = Q + A^T P A + A^T P B K (the last term is -G^T S^-1 G).
        let mut next: Mat = [[0.0; NX]; NX];
        for i in 0..NX {
            next[i][i] = q[i];
            for j in 0..NX {
                let mut v = 0.0;
                for m in 0..NX {
                    v += a[m][i] * pa[m][j];
                }
                for m in 0..NU {
                    v += g[m][i] * k[m][j];
                }
                next[i][j] += v;
            }
        }
        // Kept symmetric against rounding.
        #[allow(clippy::needless_range_loop)] // a triangle of a square matrix
        for i in 0..NX {
            for j in 0..i {
                let m = 0.5 * (next[i][j] + next[j][i]);
                next[i][j] = m;
                next[j][i] = m;
            }
        }
        p = next;
        for i in 0..NU {
            for j in 0..NX {
                gains[t][i][j] = if k[i][j].is_finite() {
                    k[i][j] as f32
                } else {
                    0.0
                };
            }
        }
    }
    TrackingPlan {
        states,
        controls: controls.to_vec(),
        gains,
        dt,
        limits,
    }
}

impl TrackingPlan {
    /// The command `elapsed` seconds into the plan for the state `x`: the nominal command of that
    /// step plus its gains times the error from the nominal state (interpolated within the step),
    /// within the command limits. Past the plan's end, its last step.
    pub fn command(&self, elapsed: f32, x: &ModelState) -> ModelControl {
        let n = self.controls.len();
        let pos = (elapsed / self.dt).max(0.0);
        let k = (pos.floor() as usize).min(n - 1);
        let frac = (pos - k as f32).clamp(0.0, 1.0);
        let (s0, s1) = (&self.states[k], &self.states[k + 1]);
        let lerp = |a: f32, b: f32| a + (b - a) * frac;
        let dyaw = wrap((s1.yaw - s0.yaw) as f64) as f32;
        let nominal = ModelState {
            x: lerp(s0.x, s1.x),
            y: lerp(s0.y, s1.y),
            yaw: s0.yaw + dyaw * frac,
            vx: lerp(s0.vx, s1.vx),
            vy: lerp(s0.vy, s1.vy),
            yaw_rate: lerp(s0.yaw_rate, s1.yaw_rate),
            steer: lerp(s0.steer, s1.steer),
            roll: lerp(s0.roll, s1.roll),
        };
        let e = error(x, &nominal);
        let kk = &self.gains[k];
        let du = |row: &[f32; NX]| -> f32 {
            row.iter().zip(&e).map(|(g, v)| *g as f64 * v).sum::<f64>() as f32
        };
        let u = self.controls[k];
        let [s, t] = self.limits;
        ModelControl {
            steering: (u.steering + du(&kk[0])).clamp(s[0], s[1]),
            throttle: (u.throttle + du(&kk[1])).clamp(t[0], t[1]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{SingleTrack, SingleTrackParams};

    fn straight_plan() -> (SingleTrack, TrackingPlan) {
        let m = SingleTrack::new(SingleTrackParams::nominal());
        let x0 = ModelState {
            vx: 6.0,
            ..Default::default()
        };
        let u = vec![
            ModelControl {
                steering: 0.0,
                throttle: 0.2,
            };
            50
        ];
        let limits = [[-0.99, 0.99], [-0.99, 0.65]];
        let plan = tracking_plan(&m, &x0, &u, 0.02, limits, &FeedbackConfig::default());
        (m, plan)
    }

    #[test]
    fn the_gains_steer_back_toward_the_plan_and_slow_a_car_that_is_fast() {
        let (_, plan) = straight_plan();
        let on = plan.command(0.1, &plan.states[5]);
        assert!(
            (on.steering - plan.controls[5].steering).abs() < 1e-4,
            "on the plan: {on:?}"
        );
        // 0.3 m left of the plan, heading along it: steer right.
        let mut left = plan.states[5];
        left.y += 0.3;
        assert!(plan.command(0.1, &left).steering < -0.01);
        // Heading 0.1 rad to the left: steer right.
        let mut turned = plan.states[5];
        turned.yaw += 0.1;
        assert!(plan.command(0.1, &turned).steering < -0.01);
        // 1 m/s faster than the plan: less throttle.
        let mut fast = plan.states[5];
        fast.vx += 1.0;
        assert!(plan.command(0.1, &fast).throttle < plan.controls[5].throttle - 0.01);
    }

    #[test]
    fn feedback_holds_a_disturbed_car_closer_to_the_plan_than_the_open_plan_does() {
        let (m, plan) = straight_plan();
        let start = ModelState {
            y: 0.4,
            yaw: 0.05,
            ..plan.states[0]
        };
        let (mut open, mut closed) = (start, start);
        for k in 0..40 {
            m.step(&mut open, plan.controls[k], 0.02);
            let u = plan.command(k as f32 * 0.02, &closed);
            m.step(&mut closed, u, 0.02);
        }
        let off = |s: &ModelState| (s.y - plan.states[40].y).abs();
        assert!(
            off(&closed) < 0.5 * off(&open),
            "closed {} open {}",
            off(&closed),
            off(&open)
        );
    }
}

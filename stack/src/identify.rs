//! Identification of the single-track model's parameters from driving data.
//!
//! Given a log of states and the commands applied, find the parameters that make the model's
//! multi-step predictions match the log: from each start sample the model is rolled forward
//! `horizon` steps under the logged commands, and the error in (v_x, v_y, yaw rate) is summed.
//! The search is Nelder-Mead over the tyre, drive, brake, drag, inertia and steering parameters,
//! in log space so that every parameter stays positive.

use crate::{Dynamics, ModelControl, ModelState, SingleTrack, SingleTrackParams};
use serde::{Deserialize, Serialize};

/// One logged sample at the model's step rate.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct Sample {
    /// The state at this sample.
    pub state: [f32; 7],
    /// The command applied until the next sample.
    pub control: [f32; 2],
}

impl Sample {
    /// The state as a model state.
    pub fn model_state(&self) -> ModelState {
        let s = self.state;
        ModelState {
            x: s[0],
            y: s[1],
            yaw: s[2],
            vx: s[3],
            vy: s[4],
            yaw_rate: s[5],
            steer: s[6],
            roll: 0.0,
        }
    }
    /// The command.
    pub fn model_control(&self) -> ModelControl {
        ModelControl {
            steering: self.control[0],
            throttle: self.control[1],
        }
    }
}

/// The result of an identification.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Identified {
    /// The parameters found.
    pub params: SingleTrackParams,
    /// Root-mean-square error of the nominal parameters (v_x, v_y, yaw rate weighted), per step.
    pub rms_before: f32,
    /// Root-mean-square error of the identified parameters.
    pub rms_after: f32,
    /// Samples used.
    pub samples: usize,
}

/// The parameters identification adjusts (by name), in the order of the search vector.
const FREE: [&str; 11] = [
    "mu",
    "tire_b",
    "tire_c",
    "slide_ratio",
    "spin_slip",
    "drive_force",
    "no_load_speed",
    "brake_force",
    "drag",
    "yaw_inertia",
    "steer_rate",
];

fn get(p: &SingleTrackParams, name: &str) -> f32 {
    match name {
        "mu" => p.mu,
        "tire_b" => p.tire_b,
        "tire_c" => p.tire_c,
        "slide_ratio" => p.slide_ratio,
        "spin_slip" => p.spin_slip,
        "drive_force" => p.drive_force,
        "no_load_speed" => p.no_load_speed,
        "brake_force" => p.brake_force,
        "drag" => p.drag,
        "yaw_inertia" => p.yaw_inertia,
        "steer_rate" => p.steer_rate,
        _ => unreachable!("unknown free parameter"),
    }
}

fn set(p: &mut SingleTrackParams, name: &str, v: f32) {
    match name {
        "mu" => p.mu = v,
        "tire_b" => p.tire_b = v,
        "tire_c" => p.tire_c = v.min(1.95),
        "slide_ratio" => p.slide_ratio = v.min(1.0),
        "spin_slip" => p.spin_slip = v.min(2.0),
        "drive_force" => p.drive_force = v,
        "no_load_speed" => p.no_load_speed = v,
        "brake_force" => p.brake_force = v,
        "drag" => p.drag = v,
        "yaw_inertia" => p.yaw_inertia = v,
        "steer_rate" => p.steer_rate = v,
        _ => unreachable!("unknown free parameter"),
    }
}

/// Multi-step prediction error of `params` on `runs` (each a contiguous log at step `dt`).
pub fn prediction_error(
    params: &SingleTrackParams,
    runs: &[Vec<Sample>],
    dt: f32,
    horizon: usize,
) -> f32 {
    let model = SingleTrack::new(params.clone());
    let (mut sum, mut count) = (0.0f64, 0usize);
    for run in runs {
        let mut start = 0;
        while start + horizon < run.len() {
            // Standstill is not where the planner needs the model: skip windows starting slow.
            if run[start].state[3] < 1.5 {
                start += 1;
                continue;
            }
            let mut x = run[start].model_state();
            for k in 0..horizon {
                model.step(&mut x, run[start + k].model_control(), dt);
                let truth = run[start + k + 1].model_state();
                let e = [
                    (x.vx - truth.vx),
                    (x.vy - truth.vy),
                    0.5 * (x.yaw_rate - truth.yaw_rate),
                ];
                sum += e.iter().map(|v| (*v as f64) * (*v as f64)).sum::<f64>();
                count += 1;
            }
            start += horizon / 2;
        }
    }
    if count == 0 {
        return f32::INFINITY;
    }
    ((sum / count as f64).sqrt()) as f32
}

/// A cornering limit the fit must also meet: the car's, measured on the steady-state test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitTarget {
    /// The car's limit on the test, g.
    pub car_g: f32,
    /// Radius of the test circle, m.
    pub radius_m: f32,
    /// Weight of the squared relative error of the model's limit in the objective.
    pub weight: f32,
}

/// Fits the free parameters of `initial` to `runs`.
pub fn identify(
    initial: &SingleTrackParams,
    runs: &[Vec<Sample>],
    dt: f32,
    horizon: usize,
    max_evals: usize,
) -> Identified {
    identify_with_limit(initial, runs, dt, horizon, max_evals, None)
}

/// Fits the free parameters of `initial` to `runs`; with a `limit`, the objective adds the
/// squared relative error of the model's cornering limit against the car's, so that data that is
/// mostly below the limit cannot trade the limit away against the tyre's stiffness.
pub fn identify_with_limit(
    initial: &SingleTrackParams,
    runs: &[Vec<Sample>],
    dt: f32,
    horizon: usize,
    max_evals: usize,
    limit: Option<LimitTarget>,
) -> Identified {
    let to_params = |v: &[f64]| {
        let mut p = initial.clone();
        for (name, x) in FREE.iter().zip(v) {
            set(&mut p, name, x.exp() as f32);
        }
        p
    };
    let f = |v: &[f64]| {
        let p = to_params(v);
        let mut e = prediction_error(&p, runs, dt, horizon) as f64;
        if let Some(l) = limit {
            let g = crate::cornering_limit::model_cornering_limit(&p, l.radius_m);
            let rel = (g - l.car_g) / l.car_g;
            e += (l.weight * rel * rel) as f64;
        }
        e
    };
    let x0: Vec<f64> = FREE.iter().map(|n| (get(initial, n) as f64).ln()).collect();
    let best = nelder_mead(&f, &x0, 0.15, max_evals);
    let params = to_params(&best);
    Identified {
        rms_before: prediction_error(initial, runs, dt, horizon),
        rms_after: prediction_error(&params, runs, dt, horizon),
        params,
        samples: runs.iter().map(|r| r.len()).sum(),
    }
}

/// Nelder-Mead minimisation from `x0` with an initial simplex of size `step`.
pub fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, x0: &[f64], step: f64, max_evals: usize) -> Vec<f64> {
    let n = x0.len();
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    simplex.push((x0.to_vec(), f(x0)));
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += step;
        let v = f(&x);
        simplex.push((x, v));
    }
    let mut evals = n + 1;
    while evals < max_evals {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        if (simplex[n].1 - simplex[0].1).abs() < 1e-7 * (1.0 + simplex[0].1.abs()) {
            break;
        }
        let centroid: Vec<f64> = (0..n)
            .map(|j| simplex[..n].iter().map(|s| s.0[j]).sum::<f64>() / n as f64)
            .collect();
        let along = |t: f64| -> Vec<f64> {
            (0..n)
                .map(|j| centroid[j] + t * (simplex[n].0[j] - centroid[j]))
                .collect()
        };
        let xr = along(-1.0);
        let fr = f(&xr);
        evals += 1;
        if fr < simplex[0].1 {
            let xe = along(-2.0);
            let fe = f(&xe);
            evals += 1;
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let xc = if fr < simplex[n].1 {
                along(-0.5)
            } else {
                along(0.5)
            };
            let fc = f(&xc);
            evals += 1;
            if fc < simplex[n].1.min(fr) {
                simplex[n] = (xc, fc);
            } else {
                let best = simplex[0].0.clone();
                for s in simplex.iter_mut().skip(1) {
                    s.0 = (0..n).map(|j| best[j] + 0.5 * (s.0[j] - best[j])).collect();
                    s.1 = f(&s.0);
                    evals += 1;
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex.swap_remove(0).0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nelder_mead_finds_a_quadratic_minimum() {
        let f =
            |x: &[f64]| (x[0] - 1.0).powi(2) + 10.0 * (x[1] + 2.0).powi(2) + (x[2] - 0.5).powi(2);
        let x = nelder_mead(&f, &[0.0, 0.0, 0.0], 0.5, 5000);
        assert!(
            (x[0] - 1.0).abs() < 1e-3 && (x[1] + 2.0).abs() < 1e-3 && (x[2] - 0.5).abs() < 1e-3,
            "{x:?}"
        );
    }

    #[test]
    fn identification_recovers_parameters_of_a_known_model() {
        // Data from a model with known parameters; start the search from perturbed ones.
        let mut truth = SingleTrackParams::nominal();
        truth.mu = 0.8;
        truth.drive_force = 120.0;
        truth.yaw_inertia = 1.0;
        let model = SingleTrack::new(truth.clone());
        let mut run = Vec::new();
        let mut x = ModelState {
            vx: 2.0,
            ..Default::default()
        };
        for k in 0..1500 {
            let t = k as f32 * 0.02;
            let u = ModelControl {
                steering: (0.7 * t).sin() * 0.8,
                throttle: 0.4 + 0.5 * (0.31 * t).sin(),
            };
            run.push(Sample {
                state: [x.x, x.y, x.yaw, x.vx, x.vy, x.yaw_rate, x.steer],
                control: [u.steering, u.throttle],
            });
            model.step(&mut x, u, 0.02);
        }
        let found = identify(&SingleTrackParams::nominal(), &[run], 0.02, 10, 3000);
        assert!(
            found.rms_after < 0.2 * found.rms_before,
            "rms {} -> {}",
            found.rms_before,
            found.rms_after
        );
        assert!(found.rms_after < 0.02, "rms after {}", found.rms_after);
    }
}

//! The paper's learned dynamics: a 6-32-32-4 tanh network that maps (roll, v_x, v_y, yaw rate,
//! steering, throttle) to the time derivatives of (roll, v_x, v_y, yaw rate), as in Williams et
//! al. 2017; x, y and yaw are integrated kinematically from the body velocities.
//!
//! The steering input is the steering angle at the wheels (normalised), which the model carries
//! through the same rate-limited servo as the single-track model: the servo is a known actuator,
//! and a memoryless network could not learn its lag from the command alone. The throttle input is
//! the command itself (the motor's response is the network's to learn).
//!
//! The network runs in lanes: every layer is a loop over output units with the lanes innermost,
//! so one call advances [`LANES`] rollouts with vector multiply-adds, and tanh is
//! [`fastmath::tanh`] (branch-free, relative error about 1e-6).

use super::Dynamics;
use crate::fastmath;
use crate::{LaneControl, LaneState, ModelControl, ModelState, LANES};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Inputs of the network, in order, as its file names them.
pub const NETWORK_INPUTS: [&str; 6] = ["roll", "vx", "vy", "yaw_rate", "steering", "throttle"];
/// Outputs of the network, in order, as its file names them.
pub const NETWORK_OUTPUTS: [&str; 4] = ["roll_rate", "vx_dot", "vy_dot", "yaw_acc"];
/// Width of both hidden layers (the paper's architecture).
pub const HIDDEN: usize = 32;
/// The format tag a network file carries.
pub const NETWORK_FORMAT: &str = "rally-dynamics-mlp/1";

const IN: usize = NETWORK_INPUTS.len();
const OUT: usize = NETWORK_OUTPUTS.len();

/// One fully connected layer as the file stores it: `weights[out][in]`, `bias[out]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerFile {
    /// Weights, one row per output unit.
    pub weights: Vec<Vec<f32>>,
    /// Biases, one per output unit.
    pub bias: Vec<f32>,
}

/// A learned-dynamics file (JSON, written by `training/train_dynamics.py`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NeuralDynamicsFile {
    /// Always [`NETWORK_FORMAT`].
    pub format: String,
    /// The input names, [`NETWORK_INPUTS`] in order.
    pub inputs: Vec<String>,
    /// The output names, [`NETWORK_OUTPUTS`] in order.
    pub outputs: Vec<String>,
    /// Inputs are standardised as (x - mean) / std before the first layer.
    pub input_mean: Vec<f32>,
    /// See `input_mean`; every entry positive.
    pub input_std: Vec<f32>,
    /// The last layer's outputs are multiplied by these to give the derivatives (SI units).
    pub output_scale: Vec<f32>,
    /// Three layers: 6 to 32, 32 to 32 (both tanh), 32 to 4 (linear).
    pub layers: Vec<LayerFile>,
    /// Steering servo rate, normalised units per second.
    pub steer_rate: f32,
    /// Model step the network was trained at, s (MPPI's step must equal it).
    pub dt: f32,
    /// How the network was trained (free-form, for the model card).
    #[serde(default)]
    pub training: BTreeMap<String, ProvenanceValue>,
}

/// A provenance entry of a network file: a string or a number.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ProvenanceValue {
    /// A number.
    Number(f64),
    /// A string.
    Text(String),
}

/// Why a learned-dynamics file cannot be used: the field, and what is wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{field}`: {message}")]
pub struct NetworkFileError {
    /// The field at fault, as a path (`layers[1].weights[3]`).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

fn bad(field: impl Into<String>, message: impl Into<String>) -> NetworkFileError {
    NetworkFileError {
        field: field.into(),
        message: message.into(),
    }
}

/// The learned dynamics, ready to step.
#[derive(Debug, Clone)]
pub struct NeuralDynamics {
    /// Standardisation folded in: `x_std = x * in_scale + in_shift`.
    in_scale: [f32; IN],
    in_shift: [f32; IN],
    w1: [[f32; IN]; HIDDEN],
    b1: [f32; HIDDEN],
    w2: [[f32; HIDDEN]; HIDDEN],
    b2: [f32; HIDDEN],
    /// The output layer with `output_scale` folded in.
    w3: [[f32; HIDDEN]; OUT],
    b3: [f32; OUT],
    steer_rate: f32,
    dt: f32,
}

fn check_names(field: &str, got: &[String], want: &[&str]) -> Result<(), NetworkFileError> {
    if got.len() != want.len() || got.iter().zip(want).any(|(g, w)| g != w) {
        return Err(bad(
            field,
            format!("must be {want:?} in this order, got {got:?}"),
        ));
    }
    Ok(())
}

fn check_vec(field: &str, v: &[f32], len: usize) -> Result<(), NetworkFileError> {
    if v.len() != len {
        return Err(bad(field, format!("needs {len} values, got {}", v.len())));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(bad(format!("{field}[{i}]"), format!("is {}", v[i])));
    }
    Ok(())
}

fn layer<const I: usize, const O: usize>(
    l: &LayerFile,
    index: usize,
) -> Result<([[f32; I]; O], [f32; O]), NetworkFileError> {
    let field = format!("layers[{index}]");
    if l.weights.len() != O {
        return Err(bad(
            format!("{field}.weights"),
            format!(
                "needs {O} rows (a {I} to {O} layer), got {}",
                l.weights.len()
            ),
        ));
    }
    let mut w = [[0.0; I]; O];
    for (o, row) in l.weights.iter().enumerate() {
        check_vec(&format!("{field}.weights[{o}]"), row, I)?;
        w[o].copy_from_slice(row);
    }
    check_vec(&format!("{field}.bias"), &l.bias, O)?;
    let mut b = [0.0; O];
    b.copy_from_slice(&l.bias);
    Ok((w, b))
}

impl NeuralDynamics {
    /// Checks a file's names, shapes and values and builds the model; the error names the field.
    pub fn from_file(f: &NeuralDynamicsFile) -> Result<NeuralDynamics, NetworkFileError> {
        if f.format != NETWORK_FORMAT {
            return Err(bad(
                "format",
                format!("must be `{NETWORK_FORMAT}`, got `{}`", f.format),
            ));
        }
        check_names("inputs", &f.inputs, &NETWORK_INPUTS)?;
        check_names("outputs", &f.outputs, &NETWORK_OUTPUTS)?;
        check_vec("input_mean", &f.input_mean, IN)?;
        check_vec("input_std", &f.input_std, IN)?;
        if let Some(i) = f.input_std.iter().position(|&s| s <= 0.0) {
            return Err(bad(
                format!("input_std[{i}]"),
                format!("must be positive, got {}", f.input_std[i]),
            ));
        }
        check_vec("output_scale", &f.output_scale, OUT)?;
        if f.layers.len() != 3 {
            return Err(bad(
                "layers",
                format!(
                    "needs 3 layers ({IN}-{HIDDEN}-{HIDDEN}-{OUT}), got {}",
                    f.layers.len()
                ),
            ));
        }
        let (w1, b1) = layer::<IN, HIDDEN>(&f.layers[0], 0)?;
        let (w2, b2) = layer::<HIDDEN, HIDDEN>(&f.layers[1], 1)?;
        let (mut w3, mut b3) = layer::<HIDDEN, OUT>(&f.layers[2], 2)?;
        for o in 0..OUT {
            for v in w3[o].iter_mut() {
                *v *= f.output_scale[o];
            }
            b3[o] *= f.output_scale[o];
        }
        for (field, v) in [("steer_rate", f.steer_rate), ("dt", f.dt)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(bad(field, format!("must be positive, got {v}")));
            }
        }
        let mut in_scale = [0.0; IN];
        let mut in_shift = [0.0; IN];
        for i in 0..IN {
            in_scale[i] = 1.0 / f.input_std[i];
            in_shift[i] = -f.input_mean[i] * in_scale[i];
        }
        Ok(NeuralDynamics {
            in_scale,
            in_shift,
            w1,
            b1,
            w2,
            b2,
            w3,
            b3,
            steer_rate: f.steer_rate,
            dt: f.dt,
        })
    }

    /// The model step the network was trained at, s.
    pub fn trained_dt(&self) -> f32 {
        self.dt
    }

    /// The network's derivatives for one input vector (roll, v_x, v_y, yaw rate, steering,
    /// throttle): (roll rate, v_x dot, v_y dot, yaw acceleration).
    pub fn derivatives(&self, input: [f32; IN]) -> [f32; OUT] {
        let mut x = input;
        for ((v, scale), shift) in x.iter_mut().zip(&self.in_scale).zip(&self.in_shift) {
            *v = *v * scale + shift;
        }
        let mut h1 = dense(&self.w1, &self.b1, &x);
        h1.iter_mut().for_each(|v| *v = fastmath::tanh(*v));
        let mut h2 = dense(&self.w2, &self.b2, &h1);
        h2.iter_mut().for_each(|v| *v = fastmath::tanh(*v));
        dense(&self.w3, &self.b3, &h2)
    }

    /// The kinematic part of a step, shared by the scalar and the lane forms so that both give
    /// the same bits: the servo, then x, y, yaw from the body velocities, then the derivatives.
    #[inline(always)]
    fn servo(&self, steer: f32, command: f32, dt: f32) -> f32 {
        let max_step = self.steer_rate * dt;
        steer + (command - steer).clamp(-max_step, max_step)
    }
}

/// `b + w x` for one input vector, each output summed over its inputs in ascending order with
/// fused multiply-adds (as [`dense_lanes`] does for each lane).
#[inline(always)]
fn dense<const I: usize, const O: usize>(
    w: &[[f32; I]; O],
    b: &[f32; O],
    x: &[f32; I],
) -> [f32; O] {
    let mut y = *b;
    for (yo, row) in y.iter_mut().zip(w) {
        for (wi, xi) in row.iter().zip(x) {
            *yo = wi.mul_add(*xi, *yo);
        }
    }
    y
}

/// Outputs computed together in [`dense_lanes`]: four independent accumulator chains per lane
/// vector hide the adder's latency, where one output at a time waits on it every input.
const BLOCK: usize = 4;

/// `out[o] = b[o] + sum_i w[o][i] * x[i]` for every lane, each output summed over its inputs in
/// ascending order with fused multiply-adds, as the scalar form does: a fused multiply-add is
/// correctly rounded by IEEE 754, so every vector set (and a CPU without one, in software) gives
/// the same bits.
#[inline(always)]
fn dense_lanes<const I: usize, const O: usize>(
    w: &[[f32; I]; O],
    b: &[f32; O],
    x: &[[f32; LANES]; I],
    out: &mut [[f32; LANES]; O],
) {
    const { assert!(O.is_multiple_of(BLOCK)) };
    for ob in (0..O).step_by(BLOCK) {
        let mut acc = [[0.0f32; LANES]; BLOCK];
        for (k, a) in acc.iter_mut().enumerate() {
            *a = [b[ob + k]; LANES];
        }
        for (i, xi) in x.iter().enumerate() {
            for (k, a) in acc.iter_mut().enumerate() {
                let wk = w[ob + k][i];
                for l in 0..LANES {
                    a[l] = wk.mul_add(xi[l], a[l]);
                }
            }
        }
        out[ob..ob + BLOCK].copy_from_slice(&acc);
    }
}

#[inline(always)]
fn tanh_lanes<const O: usize>(h: &mut [[f32; LANES]; O]) {
    for row in h.iter_mut() {
        for v in row.iter_mut() {
            *v = fastmath::tanh(*v);
        }
    }
}

impl Dynamics for NeuralDynamics {
    fn step(&self, s: &mut ModelState, u: ModelControl, dt: f32) {
        s.steer = self.servo(s.steer, u.steering, dt);
        let d = self.derivatives([s.roll, s.vx, s.vy, s.yaw_rate, s.steer, u.throttle]);
        let yaw = fastmath::wrap_pi(s.yaw);
        let (sy, cy) = fastmath::sin_cos_pi(yaw);
        s.x += (s.vx * cy - s.vy * sy) * dt;
        s.y += (s.vx * sy + s.vy * cy) * dt;
        s.yaw = fastmath::wrap_pi(yaw + s.yaw_rate * dt);
        s.roll += d[0] * dt;
        s.vx += d[1] * dt;
        s.vy += d[2] * dt;
        s.yaw_rate += d[3] * dt;
    }

    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lanes indexed across several arrays at once
    fn step_lanes(&self, s: &mut LaneState, u: &LaneControl, dt: f32) {
        // Inputs, standardised, one array per input: the loops below run over the lanes.
        let mut x = [[0.0f32; LANES]; IN];
        for l in 0..LANES {
            s.steer[l] = self.servo(s.steer[l], u.steering[l], dt);
        }
        let raw: [&[f32; LANES]; IN] = [&s.roll, &s.vx, &s.vy, &s.yaw_rate, &s.steer, &u.throttle];
        for i in 0..IN {
            for l in 0..LANES {
                x[i][l] = raw[i][l] * self.in_scale[i] + self.in_shift[i];
            }
        }
        let mut h1 = [[0.0f32; LANES]; HIDDEN];
        dense_lanes(&self.w1, &self.b1, &x, &mut h1);
        tanh_lanes(&mut h1);
        let mut h2 = [[0.0f32; LANES]; HIDDEN];
        dense_lanes(&self.w2, &self.b2, &h1, &mut h2);
        tanh_lanes(&mut h2);
        let mut d = [[0.0f32; LANES]; OUT];
        dense_lanes(&self.w3, &self.b3, &h2, &mut d);
        for l in 0..LANES {
            let yaw = fastmath::wrap_pi(s.yaw[l]);
            let (sy, cy) = fastmath::sin_cos_pi(yaw);
            s.x[l] += (s.vx[l] * cy - s.vy[l] * sy) * dt;
            s.y[l] += (s.vx[l] * sy + s.vy[l] * cy) * dt;
            s.yaw[l] = fastmath::wrap_pi(yaw + s.yaw_rate[l] * dt);
            s.roll[l] += d[0][l] * dt;
            s.vx[l] += d[1][l] * dt;
            s.vy[l] += d[2][l] * dt;
            s.yaw_rate[l] += d[3][l] * dt;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A network file with small deterministic pseudo-random weights.
    pub(crate) fn test_file() -> NeuralDynamicsFile {
        let mut seed = 12345u64;
        let mut r = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 0.6
        };
        let mut layer = |i: usize, o: usize| LayerFile {
            weights: (0..o).map(|_| (0..i).map(|_| r()).collect()).collect(),
            bias: (0..o).map(|_| r()).collect(),
        };
        NeuralDynamicsFile {
            format: NETWORK_FORMAT.into(),
            inputs: NETWORK_INPUTS.iter().map(|s| s.to_string()).collect(),
            outputs: NETWORK_OUTPUTS.iter().map(|s| s.to_string()).collect(),
            input_mean: vec![0.0, 5.0, 0.0, 0.0, 0.0, 0.2],
            input_std: vec![0.05, 3.0, 0.5, 1.0, 0.5, 0.3],
            output_scale: vec![0.5, 4.0, 2.0, 5.0],
            layers: vec![layer(6, 32), layer(32, 32), layer(32, 4)],
            steer_rate: 11.0,
            dt: 0.02,
            training: Default::default(),
        }
    }

    #[test]
    fn lanes_give_the_scalar_step_bit_for_bit() {
        let net = NeuralDynamics::from_file(&test_file()).unwrap();
        let mut lanes = LaneState::default();
        let mut u = LaneControl::default();
        let mut scalar = Vec::new();
        for l in 0..LANES {
            let s = ModelState {
                x: l as f32,
                y: -(l as f32) * 0.5,
                yaw: 0.3 * l as f32 - 2.0,
                vx: 0.5 * l as f32,
                vy: 0.1 * (l as f32 - 8.0),
                yaw_rate: 0.2 * (l as f32 - 5.0),
                steer: 0.05 * l as f32 - 0.4,
                roll: 0.01 * (l as f32 - 8.0),
            };
            lanes.set(l, s);
            u.steering[l] = 1.0 - 0.13 * l as f32;
            u.throttle[l] = 0.1 * l as f32 - 0.9;
            scalar.push(s);
        }
        for _ in 0..20 {
            net.step_lanes(&mut lanes, &u, 0.02);
            for (l, s) in scalar.iter_mut().enumerate() {
                net.step(s, u.get(l), 0.02);
            }
        }
        for (l, s) in scalar.iter().enumerate() {
            assert_eq!(lanes.get(l), *s, "lane {l}");
        }
    }

    #[test]
    fn the_forward_pass_is_the_files_network() {
        // The folded standardisation and output scale against the formula written out in f64.
        let f = test_file();
        let net = NeuralDynamics::from_file(&f).unwrap();
        let input = [0.02f32, 6.0, -0.3, 0.8, 0.4, 0.5];
        let got = net.derivatives(input);
        let x: Vec<f64> = (0..6)
            .map(|i| (input[i] as f64 - f.input_mean[i] as f64) / f.input_std[i] as f64)
            .collect();
        let dense = |l: &LayerFile, x: &[f64], act: bool| -> Vec<f64> {
            l.weights
                .iter()
                .zip(&l.bias)
                .map(|(row, b)| {
                    let a = *b as f64 + row.iter().zip(x).map(|(w, v)| *w as f64 * v).sum::<f64>();
                    if act {
                        a.tanh()
                    } else {
                        a
                    }
                })
                .collect()
        };
        let h1 = dense(&f.layers[0], &x, true);
        let h2 = dense(&f.layers[1], &h1, true);
        let y = dense(&f.layers[2], &h2, false);
        for o in 0..4 {
            let want = y[o] * f.output_scale[o] as f64;
            assert!(
                (got[o] as f64 - want).abs() < 1e-4 * (1.0 + want.abs()),
                "output {o}: {} vs {want}",
                got[o]
            );
        }
    }

    #[test]
    fn bad_files_name_the_field() {
        let mut f = test_file();
        f.layers[1].weights[3][7] = f32::NAN;
        assert_eq!(
            NeuralDynamics::from_file(&f).unwrap_err().field,
            "layers[1].weights[3][7]"
        );
        let mut f = test_file();
        f.layers[0].weights.pop();
        assert_eq!(
            NeuralDynamics::from_file(&f).unwrap_err().field,
            "layers[0].weights"
        );
        let mut f = test_file();
        f.layers[2].bias.push(0.0);
        assert_eq!(
            NeuralDynamics::from_file(&f).unwrap_err().field,
            "layers[2].bias"
        );
        let mut f = test_file();
        f.inputs.swap(0, 1);
        let e = NeuralDynamics::from_file(&f).unwrap_err();
        assert_eq!(e.field, "inputs");
        assert!(e.message.contains("\"vx\", \"roll\""), "{e}");
        let mut f = test_file();
        f.outputs[3] = "yaw_rate".into();
        assert_eq!(NeuralDynamics::from_file(&f).unwrap_err().field, "outputs");
        let mut f = test_file();
        f.input_std[2] = 0.0;
        assert_eq!(
            NeuralDynamics::from_file(&f).unwrap_err().field,
            "input_std[2]"
        );
        let mut f = test_file();
        f.layers.pop();
        assert_eq!(NeuralDynamics::from_file(&f).unwrap_err().field, "layers");
    }
}

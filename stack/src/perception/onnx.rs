use msgs::CameraFrame;
use std::path::{Path, PathBuf};

#[cfg(feature = "onnxruntime")]
use super::ort_engine::OrtEngine as Engine;
#[cfg(not(feature = "onnxruntime"))]
use super::tract_engine::TractEngine as Engine;

/// Frame width the networks take, pixels.
pub const FRAME_WIDTH: usize = 160;
/// Frame height the networks take, pixels.
pub const FRAME_HEIGHT: usize = 128;

/// Why a network could not be loaded or run.
#[derive(Debug, thiserror::Error)]
pub enum PerceptionError {
    /// The ONNX runtime could not start.
    #[error("the ONNX runtime could not start: {0}")]
    Runtime(String),
    /// The model file could not be read or is not a valid ONNX model.
    #[error("{path}: not a usable ONNX model: {message}")]
    Load {
        /// The model file.
        path: PathBuf,
        /// What the engine said.
        message: String,
    },
    /// The model's inputs or outputs do not fit.
    #[error("{path}: {message}")]
    Interface {
        /// The model file.
        path: PathBuf,
        /// What does not fit.
        message: String,
    },
    /// Inference failed.
    #[error("{path}: inference failed: {message}")]
    Run {
        /// The model file.
        path: PathBuf,
        /// What the engine said.
        message: String,
    },
    /// A frame of the wrong size.
    #[error("a {width}x{height} frame, the network takes {FRAME_WIDTH}x{FRAME_HEIGHT}")]
    FrameSize {
        /// Width given.
        width: u32,
        /// Height given.
        height: u32,
    },
}

/// The inference backend this build runs networks with: `tract` (pure Rust, called directly;
/// the default) or `onnxruntime` (through ort, the `onnxruntime` feature).
pub const BACKEND: &str = if cfg!(feature = "onnxruntime") {
    "onnxruntime"
} else {
    "tract"
};

/// Each byte value as the network's 0..1 input: `v as f32 * (1.0 / 255.0)`.
const UNIT_OF_BYTE: [f32; 256] = {
    let mut table = [0.0; 256];
    let mut v = 0;
    while v < 256 {
        table[v] = v as f32 * (1.0 / 255.0);
        v += 1;
    }
    table
};

/// Interleaved RGB bytes to the network's planar 0..1 floats (`out` holds the red plane, then
/// the green, then the blue), through [`UNIT_OF_BYTE`]: the same product per byte as computing
/// it, without index arithmetic or a bounds check per store.
fn planar_unit_input(rgb: &[u8], out: &mut [f32]) {
    let plane = out.len() / 3;
    let (red, rest) = out.split_at_mut(plane);
    let (green, blue) = rest.split_at_mut(plane);
    for (((px, r), g), b) in rgb
        .chunks_exact(3)
        .zip(red.iter_mut())
        .zip(green.iter_mut())
        .zip(blue.iter_mut())
    {
        *r = UNIT_OF_BYTE[px[0] as usize];
        *g = UNIT_OF_BYTE[px[1] as usize];
        *b = UNIT_OF_BYTE[px[2] as usize];
    }
}

/// One input or output of a model: its name and dimensions (-1 where free; None when it is not a
/// float tensor).
pub(super) type Port = (String, Option<Vec<i64>>);

/// Whether `got` (with -1 for dynamic dimensions) fits `want`.
fn fits(got: &[i64], want: &[i64]) -> bool {
    got.len() == want.len() && got.iter().zip(want).all(|(g, w)| *g == -1 || g == w)
}

/// A cost-map network: `image` [1, 3, 128, 160] (RGB in 0..1) to `cost` [1, rows, cols] in 0..1;
/// a recurrent one also takes `h_in`, `c_in` and gives `h_out`, `c_out` ([1, hidden] each),
/// carried from frame to frame.
pub struct OnnxPerception {
    path: PathBuf,
    engine: Engine,
    recurrent: bool,
    hidden: usize,
    h: Vec<f32>,
    c: Vec<f32>,
    rows: usize,
    cols: usize,
    input: Vec<f32>,
    /// The model's inputs in its order (`image`, and `h_in`, `c_in` when recurrent).
    input_names: Vec<String>,
}

impl OnnxPerception {
    /// Loads `path` and checks that it maps a 160x128 frame to a `rows` x `cols` cost map.
    pub fn load(path: &Path, rows: usize, cols: usize) -> Result<Self, PerceptionError> {
        let load = |e: &dyn std::fmt::Display| PerceptionError::Load {
            path: path.to_owned(),
            message: e.to_string(),
        };
        let mismatch = |message: String| PerceptionError::Interface {
            path: path.to_owned(),
            message,
        };
        let find =
            |ports: &[Port], name: &str| ports.iter().find(|o| o.0 == name).map(|o| o.1.clone());
        let names = |ports: &[Port]| {
            ports
                .iter()
                .map(|o| o.0.clone())
                .collect::<Vec<_>>()
                .join(", ")
        };
        #[cfg(feature = "onnxruntime")]
        Engine::start().map_err(PerceptionError::Runtime)?;
        #[cfg(feature = "onnxruntime")]
        let (engine, inputs, outputs) = Engine::load(path).map_err(|e| load(&e))?;
        #[cfg(not(feature = "onnxruntime"))]
        let (model, inputs) = Engine::read(path).map_err(|e| load(&e))?;

        let want_image = [1, 3, FRAME_HEIGHT as i64, FRAME_WIDTH as i64];
        match find(&inputs, "image") {
            Some(Some(d)) if fits(&d, &want_image) => {}
            Some(d) => {
                return Err(mismatch(format!(
                    "input `image` is {d:?}, expected a float tensor {want_image:?}"
                )))
            }
            None => {
                return Err(mismatch(format!(
                    "no input `image` (inputs: {})",
                    names(&inputs)
                )))
            }
        }
        let recurrent = find(&inputs, "h_in").is_some();
        let state_dims = |d: &Option<Vec<i64>>| match d {
            Some(d) if d.len() == 2 && d[1] > 0 => Some(d[1] as usize),
            _ => None,
        };
        let missing = |name: &str| {
            mismatch(format!(
                "a recurrent model needs `h_in`, `c_in`, `h_out` and `c_out`; `{name}` is missing"
            ))
        };
        let wrong_state = |name: &str, d: &Option<Vec<i64>>| {
            mismatch(format!(
                "recurrent state `{name}` is {d:?}, expected [1, hidden]"
            ))
        };
        let mut hidden = 0;
        if recurrent {
            for name in ["h_in", "c_in"] {
                let d = find(&inputs, name).ok_or_else(|| missing(name))?;
                hidden = state_dims(&d).ok_or_else(|| wrong_state(name, &d))?;
            }
        }
        if inputs.len() != if recurrent { 3 } else { 1 } {
            return Err(mismatch(format!("unexpected inputs: {}", names(&inputs))));
        }
        #[cfg(not(feature = "onnxruntime"))]
        let (engine, outputs) = {
            let shapes: Vec<Vec<usize>> = inputs
                .iter()
                .map(|(name, _)| {
                    if name == "image" {
                        vec![1, 3, FRAME_HEIGHT, FRAME_WIDTH]
                    } else {
                        vec![1, hidden]
                    }
                })
                .collect();
            Engine::build(model, &shapes).map_err(|e| load(&e))?
        };

        let want_cost = [1, rows as i64, cols as i64];
        match find(&outputs, "cost") {
            Some(Some(d)) if fits(&d, &want_cost) => {}
            Some(d) => return Err(mismatch(format!("output `cost` is {d:?}, expected a float tensor {want_cost:?} (the local map of this scenario)"))),
            None => return Err(mismatch(format!("no output `cost` (outputs: {})", names(&outputs)))),
        }
        if recurrent {
            for name in ["h_out", "c_out"] {
                let d = find(&outputs, name).ok_or_else(|| missing(name))?;
                if state_dims(&d).is_none() {
                    return Err(wrong_state(name, &d));
                }
            }
        }
        let input_names = inputs.iter().map(|(n, _)| n.clone()).collect();
        Ok(OnnxPerception {
            path: path.to_owned(),
            engine,
            input_names,
            recurrent,
            hidden,
            h: vec![0.0; hidden],
            c: vec![0.0; hidden],
            rows,
            cols,
            input: vec![0.0; 3 * FRAME_HEIGHT * FRAME_WIDTH],
        })
    }

    /// Whether the network carries a recurrent state.
    pub fn is_recurrent(&self) -> bool {
        self.recurrent
    }

    /// Clears the recurrent state (a new run).
    pub fn reset(&mut self) {
        self.h.iter_mut().for_each(|v| *v = 0.0);
        self.c.iter_mut().for_each(|v| *v = 0.0);
    }

    /// The cost map of `frame`, rows * cols values, row-major; advances the recurrent state.
    pub fn infer(&mut self, frame: &CameraFrame) -> Result<Vec<f32>, PerceptionError> {
        if frame.width as usize != FRAME_WIDTH || frame.height as usize != FRAME_HEIGHT {
            return Err(PerceptionError::FrameSize {
                width: frame.width,
                height: frame.height,
            });
        }
        planar_unit_input(&frame.rgb, &mut self.input);
        let run = |e: &dyn std::fmt::Display| PerceptionError::Run {
            path: self.path.clone(),
            message: e.to_string(),
        };
        let image_shape = [1usize, 3, FRAME_HEIGHT, FRAME_WIDTH];
        let state_shape = [1usize, self.hidden];
        let inputs: Vec<(&str, &[usize], &[f32])> = self
            .input_names
            .iter()
            .map(|name| match name.as_str() {
                "image" => ("image", &image_shape[..], &self.input[..]),
                "h_in" => ("h_in", &state_shape[..], &self.h[..]),
                // The only other input `load` lets through.
                _ => ("c_in", &state_shape[..], &self.c[..]),
            })
            .collect();
        let mut out = self.engine.run(&inputs).map_err(|e| run(&e))?;
        let mut take = |name: &str| {
            out.iter_mut()
                .find(|(n, _)| n == name)
                .map(|(_, v)| std::mem::take(v))
                .ok_or_else(|| run(&format!("no output `{name}`")))
        };
        let cost = take("cost")?;
        if self.recurrent {
            self.h = take("h_out")?;
            self.c = take("c_out")?;
        }
        if cost.len() != self.rows * self.cols {
            return Err(run(&format!(
                "`cost` has {} values, expected {}",
                cost.len(),
                self.rows * self.cols
            )));
        }
        Ok(cost)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame's input equals, bit for bit, the value-by-value conversion it replaced: value k
    /// of pixel i at `k * plane + i`, `v as f32 * (1.0 / 255.0)` computed at run time. The
    /// frame holds every byte value in every channel, each channel's differently placed, so a
    /// wrong table entry, a channel swapped or a plane misplaced shows.
    #[test]
    fn planar_input_equals_the_value_by_value_conversion() {
        let plane = FRAME_WIDTH * FRAME_HEIGHT;
        let rgb: Vec<u8> = (0..plane)
            .flat_map(|i| [i as u8, (i * 7 + 3) as u8, (i * 13 + 101) as u8])
            .collect();
        let mut input = vec![f32::NAN; 3 * plane];
        planar_unit_input(&rgb, &mut input);
        let unit = std::hint::black_box(1.0f32 / 255.0);
        for (i, px) in rgb.chunks_exact(3).enumerate() {
            for (k, &v) in px.iter().enumerate() {
                let want = std::hint::black_box(v) as f32 * unit;
                let got = input[k * plane + i];
                assert_eq!(got.to_bits(), want.to_bits(), "pixel {i}, channel {k}");
            }
        }
        assert_eq!(UNIT_OF_BYTE[255], 1.0);
    }
}

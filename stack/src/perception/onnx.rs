use msgs::CameraFrame;
use ort::session::builder::GraphOptimizationLevel;
use ort::session::Session;
use ort::value::{Tensor, ValueType};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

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
        /// What ort said.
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
        /// What ort said.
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

/// The inference backend this build runs networks with: `tract` (pure Rust, the default) or
/// `onnxruntime` (the `onnxruntime` feature).
pub const BACKEND: &str = if cfg!(feature = "onnxruntime") {
    "onnxruntime"
} else {
    "tract"
};

fn environment() -> Result<&'static ort::environment::Environment, PerceptionError> {
    static ENV: OnceLock<Result<ort::environment::Environment, String>> = OnceLock::new();
    ENV.get_or_init(|| {
        #[cfg(not(feature = "onnxruntime"))]
        ort::set_api(ort_tract::api());
        #[cfg(feature = "onnxruntime")]
        ort::set_api(onnxruntime_api()?);
        ort::init()
            .with_name("rally")
            .build()
            .map_err(|e| e.to_string())
    })
    .as_ref()
    .map_err(|e| PerceptionError::Runtime(e.clone()))
}

/// The API of the ONNX Runtime library at `ORT_DYLIB_PATH`, loaded once and kept for the
/// process. (ort's own `load-dynamic` is ignored while its `alternative-backend` feature, which
/// the tract backend needs, is on: the library is loaded here instead.)
#[cfg(feature = "onnxruntime")]
fn onnxruntime_api() -> Result<ort::sys::OrtApi, String> {
    let path = std::env::var("ORT_DYLIB_PATH")
        .ok()
        .filter(|p| !p.is_empty())
        .ok_or("the `onnxruntime` feature needs ORT_DYLIB_PATH, the path of libonnxruntime.so")?;
    // SAFETY: loading a shared library runs its initialisers; ONNX Runtime's are sound, and the
    // library is leaked so that the API's function pointers stay valid for the process.
    let lib = unsafe { libloading::Library::new(&path) }
        .map_err(|e| format!("ORT_DYLIB_PATH {path}: {e}"))?;
    let lib: &'static libloading::Library = Box::leak(Box::new(lib));
    // SAFETY: `OrtGetApiBase` has this signature in every ONNX Runtime release.
    let base = unsafe {
        let get: libloading::Symbol<unsafe extern "C" fn() -> *const ort::sys::OrtApiBase> = lib
            .get(b"OrtGetApiBase")
            .map_err(|e| format!("ORT_DYLIB_PATH {path}: no OrtGetApiBase: {e}"))?;
        get()
    };
    if base.is_null() {
        return Err(format!(
            "ORT_DYLIB_PATH {path}: OrtGetApiBase returned null"
        ));
    }
    // SAFETY: `base` is the library's static API base; GetApi returns null for a version the
    // library does not offer.
    let api = unsafe { ((*base).GetApi)(ort::sys::ORT_API_VERSION) };
    if api.is_null() {
        return Err(format!(
            "ORT_DYLIB_PATH {path}: the library does not offer ONNX Runtime API version {}",
            ort::sys::ORT_API_VERSION
        ));
    }
    // SAFETY: a non-null API pointer from GetApi points at the library's static OrtApi table.
    Ok(unsafe { std::ptr::read(api) })
}

/// The dimensions of a tensor outlet, or None when it is not a float tensor.
fn dims(t: &ValueType) -> Option<Vec<i64>> {
    match t {
        ValueType::Tensor { ty, shape, .. } if *ty == ort::value::TensorElementType::Float32 => {
            Some(shape.iter().copied().collect())
        }
        _ => None,
    }
}

/// Whether `got` (with -1 for dynamic dimensions) fits `want`.
fn fits(got: &[i64], want: &[i64]) -> bool {
    got.len() == want.len() && got.iter().zip(want).all(|(g, w)| *g == -1 || g == w)
}

/// A cost-map network: `image` [1, 3, 128, 160] (RGB in 0..1) to `cost` [1, rows, cols] in 0..1;
/// a recurrent one also takes `h_in`, `c_in` and gives `h_out`, `c_out` ([1, hidden] each),
/// carried from frame to frame.
pub struct OnnxPerception {
    path: PathBuf,
    session: Session,
    recurrent: bool,
    hidden: usize,
    h: Vec<f32>,
    c: Vec<f32>,
    rows: usize,
    cols: usize,
    input: Vec<f32>,
}

impl OnnxPerception {
    /// Loads `path` and checks that it maps a 160x128 frame to a `rows` x `cols` cost map.
    pub fn load(path: &Path, rows: usize, cols: usize) -> Result<Self, PerceptionError> {
        let env = environment()?;
        let load = |e: &dyn std::fmt::Display| PerceptionError::Load {
            path: path.to_owned(),
            message: e.to_string(),
        };
        let bytes = std::fs::read(path).map_err(|e| load(&e))?;
        let session = Session::builder(env)
            .map_err(|e| load(&e))?
            .with_optimization_level(GraphOptimizationLevel::Level3)
            .map_err(|e| load(&e))?
            .with_intra_threads(1)
            .map_err(|e| load(&e))?
            .commit_from_memory(&bytes)
            .map_err(|e| load(&e))?;
        let interface = |message: String| PerceptionError::Interface {
            path: path.to_owned(),
            message,
        };
        let find = |outlets: &[ort::value::Outlet], name: &str| {
            outlets
                .iter()
                .find(|o| o.name() == name)
                .map(|o| dims(o.dtype()))
        };
        let names = |outlets: &[ort::value::Outlet]| {
            outlets
                .iter()
                .map(|o| o.name().to_owned())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (inputs, outputs) = (session.inputs(), session.outputs());
        let want_image = [1, 3, FRAME_HEIGHT as i64, FRAME_WIDTH as i64];
        match find(inputs, "image") {
            Some(Some(d)) if fits(&d, &want_image) => {}
            Some(d) => {
                return Err(interface(format!(
                    "input `image` is {d:?}, expected a float tensor {want_image:?}"
                )))
            }
            None => {
                return Err(interface(format!(
                    "no input `image` (inputs: {})",
                    names(inputs)
                )))
            }
        }
        let want_cost = [1, rows as i64, cols as i64];
        match find(outputs, "cost") {
            Some(Some(d)) if fits(&d, &want_cost) => {}
            Some(d) => return Err(interface(format!("output `cost` is {d:?}, expected a float tensor {want_cost:?} (the local map of this scenario)"))),
            None => return Err(interface(format!("no output `cost` (outputs: {})", names(outputs)))),
        }
        let recurrent = find(inputs, "h_in").is_some();
        let mut hidden = 0;
        if recurrent {
            for (set, name) in [
                (inputs, "h_in"),
                (inputs, "c_in"),
                (outputs, "h_out"),
                (outputs, "c_out"),
            ] {
                match find(set, name) {
                    Some(Some(d)) if d.len() == 2 && d[1] > 0 => hidden = d[1] as usize,
                    Some(d) => return Err(interface(format!("recurrent state `{name}` is {d:?}, expected [1, hidden]"))),
                    None => return Err(interface(format!("a recurrent model needs `h_in`, `c_in`, `h_out` and `c_out`; `{name}` is missing"))),
                }
            }
        }
        if inputs.len() != if recurrent { 3 } else { 1 } {
            return Err(interface(format!("unexpected inputs: {}", names(inputs))));
        }
        Ok(OnnxPerception {
            path: path.to_owned(),
            session,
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
        // Interleaved sRGB bytes to planar 0..1 floats.
        let plane = FRAME_WIDTH * FRAME_HEIGHT;
        for (i, px) in frame.rgb.chunks_exact(3).enumerate() {
            for (k, &v) in px.iter().enumerate() {
                self.input[k * plane + i] = v as f32 * (1.0 / 255.0);
            }
        }
        let run = |e: &dyn std::fmt::Display| PerceptionError::Run {
            path: self.path.clone(),
            message: e.to_string(),
        };
        let image =
            Tensor::from_array(([1usize, 3, FRAME_HEIGHT, FRAME_WIDTH], self.input.clone()))
                .map_err(|e| run(&e))?;
        let cost = if self.recurrent {
            let h =
                Tensor::from_array(([1usize, self.hidden], self.h.clone())).map_err(|e| run(&e))?;
            let c =
                Tensor::from_array(([1usize, self.hidden], self.c.clone())).map_err(|e| run(&e))?;
            let out = self
                .session
                .run(ort::inputs!["image" => image, "h_in" => h, "c_in" => c])
                .map_err(|e| run(&e))?;
            let (_, hv) = out["h_out"]
                .try_extract_tensor::<f32>()
                .map_err(|e| run(&e))?;
            let (_, cv) = out["c_out"]
                .try_extract_tensor::<f32>()
                .map_err(|e| run(&e))?;
            let (h, c) = (hv.to_vec(), cv.to_vec());
            let (_, m) = out["cost"]
                .try_extract_tensor::<f32>()
                .map_err(|e| run(&e))?;
            let m = m.to_vec();
            self.h = h;
            self.c = c;
            m
        } else {
            let out = self
                .session
                .run(ort::inputs!["image" => image])
                .map_err(|e| run(&e))?;
            let (_, m) = out["cost"]
                .try_extract_tensor::<f32>()
                .map_err(|e| run(&e))?;
            m.to_vec()
        };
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

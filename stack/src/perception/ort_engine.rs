//! The optional inference engine: the real ONNX Runtime through ort (the `onnxruntime`
//! feature), its library loaded at run time from `ORT_DYLIB_PATH`.

use super::onnx::Port;
use ort::session::builder::GraphOptimizationLevel;
use ort::session::Session;
use ort::value::{Tensor, ValueType};
use std::path::Path;
use std::sync::OnceLock;

fn environment() -> Result<&'static ort::environment::Environment, String> {
    static ENV: OnceLock<Result<ort::environment::Environment, String>> = OnceLock::new();
    ENV.get_or_init(|| {
        ort::set_api(onnxruntime_api()?);
        ort::init()
            .with_name("rally")
            .build()
            .map_err(|e| e.to_string())
    })
    .as_ref()
    .map_err(|e| e.clone())
}

/// The API of the ONNX Runtime library at `ORT_DYLIB_PATH`, loaded once and kept for the
/// process. (ort's `alternative-backend` feature lets the API come from here, so a missing or
/// wrong library is an error that names `ORT_DYLIB_PATH`.)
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

/// A network loaded into ONNX Runtime.
pub(super) struct OrtEngine {
    session: Session,
}

impl OrtEngine {
    /// Starts the runtime (once per process); an error here is the runtime's, not the model's.
    pub(super) fn start() -> Result<(), String> {
        environment().map(|_| ())
    }

    /// Loads the model at `path` (optimised, one thread) and says what it takes and gives.
    pub(super) fn load(path: &Path) -> Result<(OrtEngine, Vec<Port>, Vec<Port>), String> {
        let env = environment()?;
        let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
        let session = Session::builder(env)
            .map_err(|e| e.to_string())?
            .with_optimization_level(GraphOptimizationLevel::Level3)
            .map_err(|e| e.to_string())?
            .with_intra_threads(1)
            .map_err(|e| e.to_string())?
            .commit_from_memory(&bytes)
            .map_err(|e| e.to_string())?;
        let list = |outlets: &[ort::value::Outlet]| {
            outlets
                .iter()
                .map(|o| (o.name().to_owned(), dims(o.dtype())))
                .collect::<Vec<_>>()
        };
        let (inputs, outputs) = (list(session.inputs()), list(session.outputs()));
        Ok((OrtEngine { session }, inputs, outputs))
    }

    /// Runs the network on named inputs (each a shape and its values) and gives each output by
    /// name.
    pub(super) fn run(
        &mut self,
        inputs: &[(&str, &[usize], &[f32])],
    ) -> Result<Vec<(String, Vec<f32>)>, String> {
        let mut values = Vec::with_capacity(inputs.len());
        for (name, shape, data) in inputs {
            let t =
                Tensor::from_array((shape.to_vec(), data.to_vec())).map_err(|e| e.to_string())?;
            values.push((name.to_string(), ort::value::DynValue::from(t)));
        }
        let out = self.session.run(values).map_err(|e| e.to_string())?;
        out.iter()
            .map(|(name, v)| {
                let (_, data) = v.try_extract_tensor::<f32>().map_err(|e| e.to_string())?;
                Ok((name.to_string(), data.to_vec()))
            })
            .collect()
    }
}

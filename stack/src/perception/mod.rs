//! Perception: camera frames to local cost maps with an ONNX network, run with tract (pure
//! Rust, the default) or with the real ONNX Runtime through ort (the `onnxruntime` feature).

mod onnx;
#[cfg(feature = "onnxruntime")]
mod ort_engine;
#[cfg(not(feature = "onnxruntime"))]
mod tract_engine;

pub use onnx::{OnnxPerception, PerceptionError, BACKEND, FRAME_HEIGHT, FRAME_WIDTH};

//! Perception: camera frames to local cost maps with an ONNX network run through ort (the
//! pure-Rust tract backend by default; the real ONNX Runtime with the `onnxruntime` feature).

mod onnx;

pub use onnx::{OnnxPerception, PerceptionError, BACKEND, FRAME_HEIGHT, FRAME_WIDTH};

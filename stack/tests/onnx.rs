//! The shipped networks through the build's engine (tract by default): the same bits as tract's
//! own ONNX translation, interfaces checked at load, recurrent state
//! carried and reset, clear errors for models that do not fit.
use msgs::{CameraFrame, SimTime};
use stack::perception::{OnnxPerception, PerceptionError};
use std::path::PathBuf;

fn model(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../models")
        .join(name)
}

/// A frame with a little structure: a brown lower half, a blue upper half, a gradient.
fn frame(shift: u32) -> CameraFrame {
    let mut f = CameraFrame::black(SimTime(0), 160, 128);
    for y in 0..128u32 {
        for x in 0..160u32 {
            let i = ((y * 160 + x) * 3) as usize;
            let px = if y < 50 {
                [120, 160, 220]
            } else {
                [140, 100, 60 + ((x + shift) % 40) as u8]
            };
            f.rgb[i..i + 3].copy_from_slice(&px);
        }
    }
    f
}

#[test]
fn a_single_frame_network_maps_a_frame_to_a_cost_map() {
    let mut n = OnnxPerception::load(&model("ed-s.onnx"), 56, 40).unwrap();
    assert!(!n.is_recurrent());
    let a = n.infer(&frame(0)).unwrap();
    assert_eq!(a.len(), 56 * 40);
    assert!(a.iter().all(|v| (0.0..=1.0).contains(v)));
    assert_eq!(
        a,
        n.infer(&frame(0)).unwrap(),
        "no state: the same frame, the same map"
    );
    assert_ne!(
        a,
        n.infer(&frame(7)).unwrap(),
        "the output depends on the frame"
    );
}

#[test]
fn a_recurrent_network_carries_its_state_and_resets() {
    let mut n = OnnxPerception::load(&model("ed-r-s.onnx"), 56, 40).unwrap();
    assert!(n.is_recurrent());
    let first = n.infer(&frame(0)).unwrap();
    let second = n.infer(&frame(0)).unwrap();
    assert_ne!(first, second, "the state changed the second output");
    n.reset();
    assert_eq!(
        first,
        n.infer(&frame(0)).unwrap(),
        "after a reset, as from the start"
    );
}

#[test]
fn models_that_do_not_fit_are_clear_errors() {
    match OnnxPerception::load(&model("ed-s.onnx"), 128, 160) {
        Err(e @ PerceptionError::Interface { .. }) => {
            let t = e.to_string();
            assert!(
                t.contains("output `cost`")
                    && t.contains("[1, 128, 160]")
                    && t.contains("ed-s.onnx"),
                "{t}"
            );
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("a 56x40 model accepted as 128x160"),
    }
    let not_onnx = model("README.md");
    match OnnxPerception::load(&not_onnx, 56, 40) {
        Err(e @ PerceptionError::Load { .. }) => assert!(e.to_string().contains("README.md")),
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("a markdown file loaded as a model"),
    }
    let mut n = OnnxPerception::load(&model("ed-s.onnx"), 56, 40).unwrap();
    let small = CameraFrame::black(SimTime(0), 80, 64);
    assert!(matches!(
        n.infer(&small),
        Err(PerceptionError::FrameSize { .. })
    ));
}

/// The default engine's one-pass `Elu` and its long-lived run state change no bit: ten frames
/// through the recurrent network give exactly what tract's stock ONNX translation gives (its
/// five-pass `Elu`, a fresh state per run), map and carried state alike.
#[cfg(not(feature = "onnxruntime"))]
#[test]
fn the_engine_gives_the_bits_of_tracts_own_translation() {
    use tract_onnx::prelude::*;
    let path = model("ed-r-s.onnx");
    let stock = tract_onnx::onnx()
        .model_for_path(&path)
        .unwrap()
        .with_input_fact(0, f32::fact([1, 3, 128, 160]).into())
        .unwrap()
        .with_input_fact(1, f32::fact([1, 256]).into())
        .unwrap()
        .with_input_fact(2, f32::fact([1, 256]).into())
        .unwrap()
        .into_optimized()
        .unwrap()
        .into_runnable()
        .unwrap();
    let mut net = OnnxPerception::load(&path, 56, 40).unwrap();
    let (mut h, mut c) = (vec![0f32; 256], vec![0f32; 256]);
    let plane = 160 * 128;
    let plain = |t: &TValue| {
        t.try_as_plain_ram()
            .unwrap()
            .as_slice::<f32>()
            .unwrap()
            .to_vec()
    };
    for k in 0..10 {
        let f = frame(k * 3);
        let mine = net.infer(&f).unwrap();
        let mut image = vec![0f32; 3 * plane];
        for (i, px) in f.rgb.chunks_exact(3).enumerate() {
            for (ch, &v) in px.iter().enumerate() {
                image[ch * plane + i] = v as f32 * (1.0 / 255.0);
            }
        }
        let out = stock
            .run(tvec!(
                Tensor::from_shape(&[1, 3, 128, 160], &image)
                    .unwrap()
                    .into(),
                Tensor::from_shape(&[1, 256], &h).unwrap().into(),
                Tensor::from_shape(&[1, 256], &c).unwrap().into()
            ))
            .unwrap();
        assert!(
            plain(&out[0]) == mine,
            "frame {k}: the map differs from tract's own translation"
        );
        assert!(
            mine.iter().any(|&v| v < 0.5) && mine.iter().any(|&v| v > 0.5),
            "frame {k}: a map with free and costly cells, not a constant"
        );
        (h, c) = (plain(&out[1]), plain(&out[2]));
    }
}

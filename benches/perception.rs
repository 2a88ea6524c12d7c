//! Network inference per frame, one thread: the shipped ED-S and ED-R-S on a
//! rendered gtarf frame, with the backend of the build in the name (tract by default;
//! `--features stack/onnxruntime` with `ORT_DYLIB_PATH` for ONNX Runtime).
use criterion::{criterion_group, criterion_main, Criterion};
use msgs::SimTime;
use sim::camera::{CameraParams, CameraPose, ChassisPose, Lighting, Renderer, SceneParams};
use stack::perception::{OnnxPerception, BACKEND};
use tracks::Track;

fn bench(c: &mut Criterion) {
    let root = env!("CARGO_MANIFEST_DIR");
    let track = Track::load(format!("{root}/tracks/gtarf.yaml")).unwrap();
    let params = CameraParams::default();
    let cl = track.centreline();
    let p = cl.point_at(30.0);
    let chassis = ChassisPose::resting(&track, p[0], p[1], cl.heading_at(30.0), 0.14);
    let frame = Renderer::new(&track, &SceneParams::default(), &params)
        .unwrap()
        .render(
            &CameraPose::of(&chassis, &params),
            &Lighting::default(),
            SimTime(0),
        )
        .unwrap();
    let mut g = c.benchmark_group("perception");
    for name in ["ed-s", "ed-r-s"] {
        let mut net =
            OnnxPerception::load(format!("{root}/models/{name}.onnx").as_ref(), 56, 40).unwrap();
        g.bench_function(format!("{name}_one_frame_{BACKEND}_one_thread"), |b| {
            b.iter(|| net.infer(&frame).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Camera frame time (render and readback) on gtarf at 160x128 and 320x256, with the adapter
//! the machine offers (Mesa llvmpipe on a machine without a GPU), and a whole camera frame as a
//! run takes it (render, sensor noise and vibration: `capture_160x128`).
use criterion::{criterion_group, criterion_main, Criterion};
use msgs::SimTime;
use sim::camera::{
    Camera, CameraEffects, CameraParams, CameraPose, ChassisPose, Lighting, Renderer, SceneParams,
};
use tracks::Track;

fn bench(c: &mut Criterion) {
    let track = Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/gtarf.yaml")).unwrap();
    let cl = track.centreline();
    let mut g = c.benchmark_group("render");
    for (w, h) in [(160, 128), (320, 256)] {
        let params = CameraParams {
            width: w,
            height: h,
            ..CameraParams::default()
        };
        let mut r = Renderer::new(&track, &SceneParams::default(), &params).unwrap();
        eprintln!("adapter: {}", r.adapter());
        let mut k = 0usize;
        g.bench_function(format!("frame_{w}x{h}"), |b| {
            b.iter(|| {
                // A different pose every frame, around the lap, as in a run.
                k += 1;
                let s = (k as f64 * 0.37) % cl.length();
                let p = cl.point_at(s);
                let chassis = ChassisPose::resting(&track, p[0], p[1], cl.heading_at(s), 0.14);
                r.render(
                    &CameraPose::of(&chassis, &params),
                    &Lighting::default(),
                    SimTime(0),
                )
                .unwrap()
            })
        });
    }
    let params = CameraParams::default();
    let mut camera = Camera::new(
        &track,
        &SceneParams::default(),
        &params,
        Lighting::default(),
        CameraEffects::default(),
        1,
    )
    .unwrap();
    let mut k = 0usize;
    g.bench_function(format!("capture_{}x{}", params.width, params.height), |b| {
        b.iter(|| {
            k += 1;
            let s = (k as f64 * 0.37) % cl.length();
            let p = cl.point_at(s);
            let chassis = ChassisPose::resting(&track, p[0], p[1], cl.heading_at(s), 0.14);
            camera.capture(SimTime(0), &[chassis]).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

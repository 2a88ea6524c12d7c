//! Camera frame time (render and readback) on gtarf at 160x128 and 320x256, with the adapter
//! the machine offers (Mesa llvmpipe on a machine without a GPU), and a whole camera frame as a
//! run takes it (render, sensor noise and vibration: `capture_160x128`). `RALLY_RENDER_FRAMES=N`
//! renders N fixed frames and prints their hash instead (see `fixed_frames`).
use criterion::{criterion_group, criterion_main, Criterion};
use msgs::SimTime;
use sim::camera::{
    Camera, CameraEffects, CameraParams, CameraPose, ChassisPose, Lighting, Renderer, SceneParams,
};
use tracks::Track;

fn bench(c: &mut Criterion) {
    let track = Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/gtarf.yaml")).unwrap();
    let cl = track.centreline();
    if let Ok(n) = std::env::var("RALLY_RENDER_FRAMES") {
        fixed_frames(
            &track,
            n.parse().expect("RALLY_RENDER_FRAMES: a frame count"),
        );
        std::process::exit(0);
    }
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

/// `RALLY_RENDER_FRAMES=N`: renders N frames at fixed poses around gtarf (off the centre line,
/// headings varied) and prints a hash of their bytes, then exits. Two builds hash the same when
/// their frames are bit for bit the same, and the run is a fixed workload for counting the
/// renderer's instructions (valgrind's callgrind, `--toggle-collect='*Renderer*render*'`), which
/// do not move with the machine's load as wall time does. `RALLY_RENDER_DUMP=FILE` also writes
/// the frames' bytes there, one after another (N x 128 x 160 x 3, sRGB, rows top down), to
/// compare two builds' pictures pixel by pixel (`scripts/frame-diff.py`).
fn fixed_frames(track: &Track, n: usize) {
    let params = CameraParams::default();
    let mut r = Renderer::new(track, &SceneParams::default(), &params).unwrap();
    let cl = track.centreline();
    // FNV-1a over every byte of every frame.
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut dump = std::env::var("RALLY_RENDER_DUMP").ok().map(|p| {
        std::fs::File::create(&p).unwrap_or_else(|e| panic!("RALLY_RENDER_DUMP {p}: {e}"))
    });
    for k in 0..n {
        let s = (k as f64 * 0.77) % cl.length();
        let p = cl.point_at(s);
        let heading = cl.heading_at(s) + 0.2 * (k as f64 * 0.3).cos();
        let chassis =
            ChassisPose::resting(track, p[0] + 0.3 * (k as f64).sin(), p[1], heading, 0.14);
        let frame = r
            .render(
                &CameraPose::of(&chassis, &params),
                &Lighting::default(),
                SimTime(0),
            )
            .unwrap();
        for b in &frame.rgb {
            hash = (hash ^ *b as u64).wrapping_mul(0x0100_0000_01b3);
        }
        if let Some(f) = dump.as_mut() {
            std::io::Write::write_all(f, &frame.rgb).expect("RALLY_RENDER_DUMP: writing a frame");
        }
    }
    println!("{n} frames, hash {hash:016x}");
}

criterion_group!(benches, bench);
criterion_main!(benches);

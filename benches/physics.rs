//! Physics steps per second on gtarf (rapier step, four ray-cast wheels with substeps, crash
//! detection), and the closed loop's sense-to-physics tick without the planner.
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use msgs::{Control, Pose2};
use sim::{SimConfig, Simulator, VehicleParams};
use std::sync::Arc;
use tracks::Track;

fn bench(c: &mut Criterion) {
    let track =
        Arc::new(Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/gtarf.yaml")).unwrap());
    let p = track.centreline().point_at(5.0);
    let start = Pose2 {
        x: p[0],
        y: p[1],
        yaw: track.centreline().heading_at(5.0),
    };
    let mut g = c.benchmark_group("physics");
    g.throughput(Throughput::Elements(400));
    g.bench_function("one_simulated_second_400_steps", |b| {
        b.iter_batched(
            || {
                Simulator::new(
                    track.clone(),
                    VehicleParams::default(),
                    SimConfig::default(),
                    start,
                    1,
                )
                .unwrap()
            },
            |mut sim| {
                for k in 0..400 {
                    sim.step(Control {
                        steering: 0.2 * (k as f64 * 0.01).sin(),
                        throttle: 0.3,
                    });
                }
                sim
            },
            criterion::BatchSize::LargeInput,
        )
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! The particle filter at the paper's size (6400 particles): measurement update (each particle
//! compares its slice of the schematic map with the perceived map: all 40 x 56 pixels, and the
//! paper's 35 x 25 crop, the default) and propagation.
use criterion::{criterion_group, criterion_main, Criterion};
use msgs::{ImuSample, SimTime, WheelSpeeds};
use stack::pf::{MapPatch, ParticleFilter, ParticleFilterConfig};
use std::hint::black_box;
use tracks::{GlobalCostMap, LocalMapSpec, Track};

fn bench(c: &mut Criterion) {
    let track = Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/gtarf.yaml")).unwrap();
    let map = GlobalCostMap::from_track(&track);
    let spec = LocalMapSpec::SMALL;
    let p = track.centreline().point_at(20.0);
    let yaw = track.centreline().heading_at(20.0);
    let observed = map.local_slice(&spec, [p[0], p[1], yaw]);
    let config = ParticleFilterConfig::default();
    let window = stack::pf::ImageWindow { rows: 35, cols: 25 }
        .resolve(spec)
        .unwrap();
    let mut crop = ParticleFilter::new(
        config.clone(),
        MapPatch::new(&map, spec).with_window(window),
        &track,
        [p[0], p[1], yaw, 6.0],
        1,
    );
    let mut pf = ParticleFilter::new(
        config,
        MapPatch::new(&map, spec),
        &track,
        [p[0], p[1], yaw, 6.0],
        1,
    );
    let imu = ImuSample {
        stamp: SimTime(0),
        accel: [0.5, 0.2, 9.81],
        gyro: [0.0, 0.0, 0.3],
    };
    let wheels = WheelSpeeds {
        stamp: SimTime(0),
        speeds: [6.0; 4],
    };
    let mut g = c.benchmark_group("particle_filter_6400");
    g.sample_size(30);
    g.bench_function("measurement_update", |b| {
        b.iter(|| {
            pf.update_image(black_box(&observed));
            pf.update_wheels(&wheels);
        })
    });
    g.bench_function("measurement_update_35x25_crop", |b| {
        b.iter(|| {
            crop.update_image(black_box(&observed));
            crop.update_wheels(&wheels);
        })
    });
    g.bench_function("propagation", |b| {
        b.iter(|| pf.propagate(black_box(&imu), 0.005))
    });
    g.bench_function("resample", |b| b.iter(|| pf.resample()));
    g.bench_function("estimate", |b| b.iter(|| black_box(pf.estimate())));
    // One simulated second at the default scenario's rates: IMU propagation at 200 Hz, wheel
    // updates at 70 Hz, image updates at 20 Hz (the 35 x 25 crop and all 40 x 56 pixels),
    // resampling at 5 Hz, the estimate at the controller's 50 Hz. Events in time order.
    let second = |f: &mut ParticleFilter| {
        let tick = |hz: u32, k: u32| (k * hz / 400) != ((k + 1) * hz / 400);
        for k in 0..400u32 {
            if tick(200, k) {
                f.propagate(&imu, 0.005);
            }
            if tick(70, k) {
                f.update_wheels(&wheels);
            }
            if tick(20, k) {
                f.update_image(black_box(&observed));
            }
            if tick(5, k) {
                f.resample();
            }
            if tick(50, k) {
                black_box(f.estimate());
            }
        }
    };
    g.sample_size(10);
    g.bench_function("one_simulated_second_35x25", |b| {
        b.iter(|| second(&mut crop))
    });
    g.bench_function("one_simulated_second_40x56", |b| b.iter(|| second(&mut pf)));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! One MPPI iteration at the paper's size (1920 rollouts x 100 steps) on gtarf, and its parts.
use criterion::{criterion_group, criterion_main, Criterion};
use stack::cost::MapView;
use stack::{
    Cost, CostWeights, Dynamics, GaussianSampler, ModelControl, ModelState, Mppi, MppiConfig,
    PaperCost, PlanningModel, Sampler, SingleTrack, SpeedObjective,
};
use std::hint::black_box;
use tracks::{GlobalCostMap, Track};

fn setup() -> (Track, ModelState) {
    let track = Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/gtarf.yaml")).unwrap();
    let p = track.centreline().point_at(20.0);
    let yaw = track.centreline().heading_at(20.0) as f32;
    (
        track,
        ModelState {
            x: p[0] as f32,
            y: p[1] as f32,
            yaw,
            vx: 6.0,
            ..Default::default()
        },
    )
}

fn model() -> SingleTrack {
    let text = include_str!("../vehicles/autorally-single-track.yaml");
    let v: serde_yaml::Value = serde_yaml::from_str(text).unwrap();
    SingleTrack::new(serde_yaml::from_value(v["params"].clone()).unwrap())
}

/// The learned network shipped in vehicles/ (training/train_dynamics.py).
fn network() -> PlanningModel {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/vehicles/autorally-network.json"
    );
    PlanningModel::Network(Box::new(
        rally::planning_model::load_network(std::path::Path::new(path)).unwrap(),
    ))
}

fn bench(c: &mut Criterion) {
    let (track, x0) = setup();
    let map = MapView::new(&GlobalCostMap::from_track(&track));
    let cfg = MppiConfig::default();
    let cost = PaperCost::new(
        map,
        CostWeights::default(),
        SpeedObjective::Target(6.0),
        cfg.horizon,
    );
    let sampler = GaussianSampler::for_config(&cfg);
    // The controller as the loop builds it: the planning model behind `PlanningModel`.
    let mut mppi = Mppi::new(
        cfg.clone(),
        PlanningModel::SingleTrack(model()),
        cost.clone(),
        sampler.clone(),
        1,
    )
    .unwrap();
    let mut g = c.benchmark_group("mppi");
    g.sample_size(20);
    g.bench_function("iteration_1920x100", |b| {
        b.iter(|| black_box(mppi.compute(&x0)))
    });
    let mut net_mppi = Mppi::new(cfg.clone(), network(), cost.clone(), sampler.clone(), 1).unwrap();
    g.bench_function("iteration_1920x100_network", |b| {
        b.iter(|| black_box(net_mppi.compute(&x0)))
    });
    // The race scenarios' smooth exploration (0.1 s correlation time).
    let smooth_cfg = MppiConfig {
        noise_correlation_s: 0.1,
        ..cfg.clone()
    };
    let smooth = GaussianSampler::for_config(&smooth_cfg);
    let mut smooth_mppi = Mppi::new(smooth_cfg, model(), cost.clone(), smooth, 1).unwrap();
    g.bench_function("iteration_1920x100_correlated_noise", |b| {
        b.iter(|| black_box(smooth_mppi.compute(&x0)))
    });
    g.bench_function("noise_1920x100", |b| {
        let mut buf = vec![0.0f32; 200 * stack::LANES];
        b.iter(|| {
            for k in (0..1920).step_by(stack::LANES) {
                sampler.fill_lanes(1, 2, k, &mut buf);
            }
            black_box(&buf);
        })
    });
    let m = model();
    g.bench_function("dynamics_1920x100", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for k in 0..1920 {
                let mut x = x0;
                let u = ModelControl {
                    steering: (k as f32 * 1e-3).sin(),
                    throttle: 0.3,
                };
                for _ in 0..100 {
                    m.step(&mut x, u, 0.02);
                }
                acc += x.x;
            }
            black_box(acc)
        })
    });
    // The network's lane kernel alone, compiled for the CPU's vector set as the rollouts are.
    struct NetworkRollouts<'a>(&'a PlanningModel, ModelState);
    impl stack::simd::Kernel for NetworkRollouts<'_> {
        type Output = f32;
        #[inline(always)]
        fn run(self) -> f32 {
            let mut acc = 0.0;
            let mut u = stack::LaneControl::default();
            for k in 0..stack::LANES {
                u.steering[k] = (k as f32 * 0.05).sin();
                u.throttle[k] = 0.3;
            }
            for _ in 0..1920 / stack::LANES {
                let mut x = stack::LaneState::splat(&self.1);
                for _ in 0..100 {
                    self.0.step_lanes(&mut x, &u, 0.02);
                }
                acc += x.x[0];
            }
            acc
        }
    }
    let net = network();
    g.bench_function("network_lanes_1920x100_one_thread", |b| {
        b.iter(|| black_box(stack::simd::run(NetworkRollouts(&net, x0))))
    });
    g.bench_function("cost_1920x100", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for k in 0..1920 {
                let x = ModelState {
                    x: x0.x + k as f32 * 1e-3,
                    ..x0
                };
                for t in 0..100 {
                    acc += cost.running(&x, ModelControl::default(), t);
                }
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! The lane kernels against their scalar references, bit for bit, on every vector instruction set
//! this CPU has: the single-track model's step and the paper's running cost (both speed
//! objectives) over LANES states. (The sampler's lane layout is checked in its unit tests.)
use stack::cost::MapView;
use stack::simd::{available, run_on, Kernel};
use stack::{
    AlignObjective, Cost, CostWeights, Dynamics, LaneControl, LaneState, ModelControl, ModelState,
    PaperCost, SingleTrack, SingleTrackParams, SpeedObjective, LANES,
};
use tracks::{GlobalCostMap, Track};

fn model() -> SingleTrack {
    SingleTrack::new(SingleTrackParams::nominal())
}

/// A deterministic spread of states and commands: standstill, reversing, sliding sideways,
/// spinning, full lock, off the map, and groups of LANES wholly at speed.
fn cases(track: &Track) -> Vec<(ModelState, ModelControl)> {
    let c = track.centreline();
    let mut out = Vec::new();
    let mut r = 0x2545_f491u32;
    let mut next = || {
        r ^= r << 13;
        r ^= r >> 17;
        r ^= r << 5;
        r as f32 / u32::MAX as f32
    };
    for k in 0..(12 * LANES) {
        let s = c.length() * k as f64 / (12 * LANES) as f64;
        let p = c.point_at(s);
        let off = if k % 7 == 0 { 50.0 } else { 0.0 };
        // The last third of the groups start wholly at speed, with margin: their lanes take the
        // model's form without the low-speed terms, which is then checked on every vector set.
        // The rest are mixed, most with a lane at walking pace: their lanes take the substeps
        // and the full form, which the scalar step of each of their at-speed states does not
        // (the two forms against each other; the model's unit test compares them on a grid),
        // and their lanes above the one-step speed take both the single step and the substeps,
        // keeping the single step's result (which lane keeps which is checked here).
        let vx = if k >= 8 * LANES {
            5.0 + 9.0 * next()
        } else {
            16.0 * next() - 2.0
        };
        out.push((
            ModelState {
                x: p[0] as f32 + 3.0 * (next() - 0.5) + off,
                y: p[1] as f32 + 3.0 * (next() - 0.5),
                yaw: c.heading_at(s) as f32 + 2.0 * (next() - 0.5),
                vx,
                vy: 6.0 * (next() - 0.5),
                yaw_rate: 8.0 * (next() - 0.5),
                steer: 2.0 * next() - 1.0,
                roll: 0.3 * (next() - 0.5),
            },
            ModelControl {
                steering: 2.0 * next() - 1.0,
                throttle: 2.0 * next() - 1.0,
            },
        ));
    }
    out
}

/// Five steps of LANES states, compiled for the instruction set under test.
struct Rollout<'a> {
    model: &'a SingleTrack,
    cost: &'a PaperCost,
    lanes: &'a mut LaneState,
    u: &'a LaneControl,
    totals: &'a mut [f32; LANES],
}

impl Kernel for Rollout<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        for t in 0..5 {
            self.model.step_lanes(self.lanes, self.u, 0.02);
            self.cost.running_lanes(self.lanes, self.u, t, self.totals);
        }
    }
}

#[test]
fn the_lane_step_and_cost_equal_the_scalar_ones_bit_for_bit() {
    let track = Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../tracks/gtarf.yaml")).unwrap();
    let m = model();
    let map = MapView::new(&GlobalCostMap::from_track(&track));
    let all = cases(&track);
    // On a CPU with the baseline set only, this compares the scalar code with itself.
    eprintln!("vector sets compared: {:?}", available());
    for (objective, isa) in [SpeedObjective::Target(6.0), SpeedObjective::Race(25.0)]
        .into_iter()
        .flat_map(|o| available().into_iter().map(move |isa| (o, isa)))
    {
        // The paper's cost, with the recovery's heading term, and started beyond the crash
        // threshold.
        let plain = PaperCost::new(map.clone(), CostWeights::default(), objective, 100);
        let mut aligned = plain.clone();
        aligned.set_align(Some(AlignObjective {
            heading: 2.0,
            weight: 400.0,
        }));
        let mut started = plain.clone();
        let p = track.centreline().point_at(10.0);
        started.start(&ModelState {
            x: p[0] as f32,
            y: p[1] as f32 + 1.9,
            ..Default::default()
        });
        for (cost, group) in [plain, aligned, started]
            .iter()
            .flat_map(|c| all.chunks_exact(LANES).map(move |g| (c, g)))
        {
            let mut lanes = LaneState::default();
            let mut u = LaneControl::default();
            for (i, (s, c)) in group.iter().enumerate() {
                lanes.set(i, *s);
                u.steering[i] = c.steering;
                u.throttle[i] = c.throttle;
            }
            let mut totals = [0.0f32; LANES];
            run_on(
                isa,
                Rollout {
                    model: &m,
                    cost,
                    lanes: &mut lanes,
                    u: &u,
                    totals: &mut totals,
                },
            );
            for (i, (s0, c)) in group.iter().enumerate() {
                let mut s = *s0;
                let mut total = 0.0f32;
                for t in 0..5 {
                    m.step(&mut s, *c, 0.02);
                    total += cost.running(&s, *c, t);
                }
                let l = lanes.get(i);
                for (a, b) in [
                    (l.x, s.x),
                    (l.y, s.y),
                    (l.yaw, s.yaw),
                    (l.vx, s.vx),
                    (l.vy, s.vy),
                    (l.yaw_rate, s.yaw_rate),
                    (l.steer, s.steer),
                    (l.roll, s.roll),
                ] {
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "{objective:?} {isa:?} lane {i}: {a} vs {b}"
                    );
                }
                assert_eq!(
                    totals[i].to_bits(),
                    total.to_bits(),
                    "{isa:?} cost of lane {i}: {} vs {total}",
                    totals[i]
                );
            }
        }
    }
}

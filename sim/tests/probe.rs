mod common;
use msgs::{Control, Pose2};
use sim::{SimConfig, Simulator, VehicleParams};

#[test]
fn probe() {
    let track = common::circle_track(60.0, 30.0);
    let start = Pose2 { x: 60.0, y: 0.0, yaw: std::f64::consts::FRAC_PI_2 };
    let mut sim = Simulator::new(track, VehicleParams::default(), SimConfig::default(), start, 1).unwrap();
    for k in 0..2400 {
        let c = if k < 400 { Control::default() } else { Control { steering: 0.0, throttle: 1.0 } };
        let ev = sim.step(c);
        if k % 100 == 0 || !ev.is_empty() {
            let t = sim.true_state();
            println!("t={:.2} z={:.3} vx={:.2} vy={:.2} roll={:.3} pitch={:.3} loads={:?} ws={:?} ev={:?}", sim.time().as_secs_f64(), t.z, t.state.vx, t.state.vy, t.state.roll, t.pitch, t.wheel_load.map(|l| l.round()), t.wheel_surface_speed.map(|w| (w*10.0).round()/10.0), ev);
        }
    }
}

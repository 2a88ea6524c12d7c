//! The camera in the closed loop: frames at the camera rate from the physics pose, stamped,
//! identical from run to run, and without any effect on the driving.
use msgs::{CameraFrame, SimTime};
use rally::runner::ClosedLoop;
use std::sync::{Arc, Mutex};

use crate::common;

fn run(save_frames: bool) -> (rally::runner::RunResult, Vec<CameraFrame>) {
    let mut s = common::scenario_on("oval", 2, "duration_s: 2.0\n");
    s.file.output.save_frames = save_frames;
    let frames = Arc::new(Mutex::new(Vec::new()));
    let sink = frames.clone();
    let r = ClosedLoop::new(&s)
        .unwrap()
        .with_frame_sink(Box::new(move |f, _| {
            sink.lock().unwrap().push(f.clone());
            Ok(())
        }))
        .run(|_, _| {})
        .unwrap();
    let frames = frames.lock().unwrap().clone();
    (r, frames)
}

#[test]
fn frames_come_at_the_camera_rate_identically_and_leave_the_run_unchanged() {
    let (with, frames) = run(true);
    // 20 Hz over 2 s, the first at t = 0.
    assert_eq!(frames.len() as u64, with.frames);
    assert!((40..=41).contains(&frames.len()), "{} frames", frames.len());
    for (k, f) in frames.iter().enumerate() {
        assert_eq!(f.stamp, SimTime(k as u64 * 50_000_000), "frame {k} stamp");
        assert_eq!((f.width, f.height), (160, 128));
    }
    // The car moves: the first and last frames differ.
    assert_ne!(frames[0].rgb, frames[frames.len() - 1].rgb);
    let (again, frames2) = run(true);
    assert!(frames == frames2, "frames differ between two runs");
    let (without, none) = run(false);
    assert!(none.is_empty());
    assert_eq!(without.frames, 0);
    let pos = |r: &rally::runner::RunResult| {
        r.trace
            .iter()
            .map(|t| (t.x, t.y, t.yaw))
            .collect::<Vec<_>>()
    };
    assert_eq!(pos(&with), pos(&again));
    assert_eq!(pos(&with), pos(&without), "the camera changed the driving");
}

//! The camera and perception as a stage of the loop: poses in, a frame rendered, a local cost
//! map out.

use super::closed_loop::FrameSink;
use super::pipeline::Task;
use crate::faults::CorruptMode;
use crate::perception::PerceptionSource;
use crate::RallyError;
use msgs::{CameraFrame, SimTime};
use sim::camera::{Camera, CameraFault, ChassisPose};
use sim::TrueState;
use stack::pf::{FramePoses, FrameScore, MapPatch};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// What the camera faults of the moment do to the map that perception hands over (decided
/// when the frame is taken; applied by the loop when the map arrives).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MapFaults {
    /// The camera is blacked out (oracle perception: no map).
    pub blackout: bool,
    /// The camera is frozen (oracle perception: the last map again).
    pub frozen: bool,
    /// Corruptions of the perception output.
    pub corrupt: Vec<(CorruptMode, f64)>,
}

/// A measurement asked of perception: the frame's (or the truth's) map.
pub struct PerceiveJob {
    /// The measurement's number (the filter keeps the particles' poses under it).
    pub id: u64,
    /// The truth at the frame's time (oracle perception reads it).
    pub truth: TrueState,
    /// The faults of the frame's time.
    pub faults: MapFaults,
    /// The particles' poses at the frame's time, when the map is to be scored at them here
    /// (the task has a scorer).
    pub poses: Option<Arc<FramePoses>>,
}

/// One tick's work of the camera and perception.
pub struct VisionJob {
    /// The frame's time.
    pub t: SimTime,
    /// New camera faults, from this frame on.
    pub camera_faults: Option<Vec<CameraFault>>,
    /// A frame to render: the chassis poses over the exposure (oldest first) and the truth (for
    /// the frame sink).
    pub render: Option<(Vec<ChassisPose>, TrueState)>,
    /// A measurement to make (a network reads the newest frame it has not seen).
    pub perceive: Option<PerceiveJob>,
}

/// One measurement's result.
pub struct Measurement {
    /// Its number.
    pub id: u64,
    /// The faults of its frame's time.
    pub faults: MapFaults,
    /// The map perception gave (none: no frame, or the oracle dropped it).
    pub map: Option<Vec<f32>>,
    /// The car's true pose at the frame's time (direct mode plans from it).
    pub pose: msgs::Pose2,
    /// Stamp of the camera frame the network read (none: oracle perception, or no new frame).
    pub frame_stamp: Option<SimTime>,
    /// What the network's frame looked like (none for oracle perception, without a frame, or
    /// when frames are not looked at).
    pub frame: Option<FrameLook>,
    /// The image term's sums of `map` at the job's poses, when the task has a scorer, the job
    /// came with poses, there was a map in the scorer's layout, and the faults of the frame's
    /// time leave the map as perception made it on delivery ([`MapFaults::leave_map_as_made`]).
    pub scored: Option<FrameScore>,
}

/// What a frame shows at a glance: whether it can carry information at all.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameLook {
    /// Mean value, 0 to 1.
    pub mean: f64,
    /// Fraction of values at full scale.
    pub saturated: f64,
    /// The very bytes of the frame before.
    pub frozen: bool,
}

impl FrameLook {
    /// The look of `frame`; `previous` is the frame the network read before it.
    pub fn of(frame: &CameraFrame, previous: Option<&[u8]>) -> FrameLook {
        let n = frame.rgb.len().max(1) as f64;
        let sum: u64 = frame.rgb.iter().map(|&v| v as u64).sum();
        let full = frame.rgb.iter().filter(|&&v| v == 255).count();
        FrameLook {
            mean: sum as f64 / (255.0 * n),
            saturated: full as f64 / n,
            frozen: previous.is_some_and(|p| p == frame.rgb.as_slice()),
        }
    }
}

/// The map of a measurement, or nothing when the job made none.
pub struct VisionOutput {
    /// The frame's time.
    pub t: SimTime,
    /// The measurement, when the job asked for one.
    pub measurement: Option<Measurement>,
    /// Whether the map came from a network (camera faults reach it through the frames).
    pub network: bool,
    /// The frame rendered, when the task keeps frames (a recording writes them).
    pub frame: Option<CameraFrame>,
    /// Wall time of the render, when there was one (measured only).
    pub camera_wall: Option<Duration>,
    /// Wall time of perception, when it ran (measured only).
    pub perceive_wall: Option<Duration>,
    /// Wall time of the image term's sums, when they were computed (the filter's work, done
    /// here; measured only).
    pub score_wall: Option<Duration>,
}

/// What scores a map at the particles' poses of its frame: the filter's schematic map and the
/// pool its image update runs on.
pub struct MapScorer {
    /// The filter's schematic map.
    pub patch: Arc<MapPatch>,
    /// The filter's pool. Scoring on the stage's own thread alone was slower: the stage then
    /// held one core for render, network and sums (0.9 of a core busy) and the loop waited
    /// for its maps.
    pub pool: Arc<rayon::ThreadPool>,
}

/// The camera (when the run has one), the perception source (when an estimator needs maps) and
/// the frame sink. `look`: look at each frame the network reads (the image guard);
/// `keep_frames`: hand each frame rendered back with the output (a recording).
pub struct VisionTask {
    /// The camera.
    camera: Option<Camera>,
    /// The perception source.
    perception: Option<PerceptionSource>,
    /// Where frames go as they are taken.
    sink: Option<FrameSink>,
    /// Frames taken.
    frames: u64,
    /// The scenario (errors name it).
    path: PathBuf,
    latest: Option<CameraFrame>,
    /// The bytes of the frame the network saw last, when frames are looked at.
    seen: Option<Vec<u8>>,
    /// Whether to look at each frame the network reads (for the image guard; the look costs a
    /// pass over the frame and a copy of it, so only when something reads it).
    look: bool,
    /// Whether each frame rendered comes back with the output.
    keep_frames: bool,
    /// What scores each map at its frame's poses, when an estimator's image update reads it.
    scorer: Option<MapScorer>,
}

impl VisionTask {
    /// The stage's parts.
    pub fn new(
        camera: Option<Camera>,
        perception: Option<PerceptionSource>,
        sink: Option<FrameSink>,
        path: PathBuf,
        look: bool,
        keep_frames: bool,
    ) -> Self {
        VisionTask {
            camera,
            perception,
            sink,
            frames: 0,
            path,
            latest: None,
            seen: None,
            look,
            keep_frames,
            scorer: None,
        }
    }

    /// Scores each map with `scorer` at the poses its job brings, as soon as the map exists:
    /// the image update's work is then done on this stage's time, off the loop's.
    pub fn with_scorer(mut self, scorer: MapScorer) -> Self {
        self.scorer = Some(scorer);
        self
    }

    /// Frames taken so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    fn step(&mut self, job: VisionJob) -> Result<VisionOutput, RallyError> {
        let mut out = VisionOutput {
            t: job.t,
            measurement: None,
            network: false,
            frame: None,
            camera_wall: None,
            perceive_wall: None,
            score_wall: None,
        };
        if let (Some(camera), Some(faults)) = (&mut self.camera, &job.camera_faults) {
            camera.set_faults(faults);
        }
        if let (Some(camera), Some((exposure, truth))) = (&mut self.camera, &job.render) {
            let t0 = Instant::now();
            let frame = camera.capture(job.t, exposure);
            out.camera_wall = Some(t0.elapsed());
            let frame = frame.map_err(|error| RallyError::Camera {
                path: self.path.clone(),
                error,
            })?;
            self.frames += 1;
            if let Some(sink) = &mut self.sink {
                sink(&frame, truth)?;
            }
            if self.keep_frames {
                out.frame = Some(frame.clone());
            }
            self.latest = Some(frame);
        }
        if let (Some(source), Some(p)) = (&mut self.perception, job.perceive) {
            let network = source.needs_camera();
            // A network sees each camera frame once.
            let image = if network { self.latest.take() } else { None };
            let look = image
                .as_ref()
                .filter(|_| self.look)
                .map(|f| FrameLook::of(f, self.seen.as_deref()));
            if let (Some(f), true) = (&image, self.look) {
                self.seen = Some(f.rgb.clone());
            }
            let t0 = Instant::now();
            let map = source
                .perceive(p.truth.state.pose, image.as_ref())
                .map_err(|error| RallyError::Perception {
                    path: self.path.clone(),
                    error,
                })?;
            out.perceive_wall = Some(t0.elapsed());
            out.network = network;
            // A map that delivery will change or drop is scored where it is applied instead.
            let scored = match (&self.scorer, p.poses, &map) {
                (Some(scorer), Some(poses), Some(map))
                    if p.faults.leave_map_as_made(network)
                        && map.len() == scorer.patch.spec().rows * scorer.patch.spec().cols =>
                {
                    let t0 = Instant::now();
                    let score = scorer
                        .pool
                        .install(|| FrameScore::of(poses, &scorer.patch, map));
                    out.score_wall = Some(t0.elapsed());
                    Some(score)
                }
                _ => None,
            };
            out.measurement = Some(Measurement {
                id: p.id,
                faults: p.faults,
                map,
                pose: p.truth.state.pose,
                frame_stamp: image.as_ref().map(|f| f.stamp),
                frame: look,
                scored,
            });
        }
        Ok(out)
    }
}

impl Task for VisionTask {
    type Job = VisionJob;
    type Output = Result<VisionOutput, RallyError>;

    fn run(&mut self, job: VisionJob) -> Self::Output {
        self.step(job)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::{OracleFile, OraclePerception};
    use stack::pf::{ParticleFilter, ParticleFilterConfig};
    use tracks::{GlobalCostMap, LocalMapSpec, Track};

    /// The vision stage scores a map at its frame's poses only when delivery will hand it over
    /// as made: a clean map is scored, a corrupted one (or, for oracle perception, one of a
    /// blacked-out or frozen camera) is left to the filter, which scores what it is given.
    #[test]
    fn maps_that_delivery_changes_are_not_scored_on_the_vision_stage() {
        let track = Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/gtarf.yaml")).unwrap();
        let map = GlobalCostMap::from_track(&track);
        let p = track.centreline().point_at(10.0);
        let heading = track.centreline().heading_at(10.0);
        let config = ParticleFilterConfig {
            particles: 64,
            ..Default::default()
        };
        let mut filter = ParticleFilter::new(
            config,
            MapPatch::new(&map, LocalMapSpec::SMALL),
            &track,
            [p[0], p[1], heading, 6.0],
            3,
        );
        let pool = Arc::new(
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .unwrap(),
        );
        let oracle = OraclePerception::new(map, LocalMapSpec::SMALL, OracleFile::default(), 1);
        let mut task = VisionTask::new(
            None,
            Some(PerceptionSource::Oracle(oracle)),
            None,
            PathBuf::from("test.yaml"),
            false,
            false,
        )
        .with_scorer(MapScorer {
            patch: filter.patch().clone(),
            pool,
        });
        let mut truth = TrueState::default();
        truth.state.pose = msgs::Pose2 {
            x: p[0],
            y: p[1],
            yaw: heading,
        };
        let mut measure = |id: u64, faults: MapFaults| {
            let poses = filter.mark_frame(id);
            let out = task
                .step(VisionJob {
                    t: SimTime(id * 50_000_000),
                    camera_faults: None,
                    render: None,
                    perceive: Some(PerceiveJob {
                        id,
                        truth,
                        faults,
                        poses: Some(poses),
                    }),
                })
                .unwrap();
            let m = out.measurement.expect("a measurement was asked for");
            assert!(m.map.is_some(), "the oracle makes a map");
            (m.scored.is_some(), out.score_wall.is_some())
        };
        assert_eq!(
            measure(1, MapFaults::default()),
            (true, true),
            "a clean map"
        );
        let corrupt = MapFaults {
            corrupt: vec![(CorruptMode::Zero, 0.0)],
            ..Default::default()
        };
        assert_eq!(measure(2, corrupt), (false, false), "a corrupted map");
        for faults in [
            MapFaults {
                blackout: true,
                ..Default::default()
            },
            MapFaults {
                frozen: true,
                ..Default::default()
            },
        ] {
            assert_eq!(measure(3, faults.clone()), (false, false), "{faults:?}");
        }
    }
}

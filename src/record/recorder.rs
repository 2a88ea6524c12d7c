//! The MCAP recorder: a run's streams in Foxglove's well-known schemas, stamped with simulated
//! time, written in time order so that the same run gives the same bytes.

use super::topics;
use crate::runner::{EstimatorTick, TraceRow};
use crate::scenario::Scenario;
use crate::RallyError;
use foxglove::messages::log::Level;
use foxglove::messages::{
    packed_element_field::NumericType, CameraCalibration, Color, CompressedImage, FrameTransform,
    FrameTransforms, Grid, LinePrimitive, Log, PackedElementField, Point3, PointCloud, Pose,
    PoseInFrame, Quaternion, SceneEntity, SceneUpdate, Timestamp, Vector2, Vector3,
};
use foxglove::{Channel, Context, McapCompression, McapWriteOptions, RawChannel, Schema};
use msgs::{CameraFrame, ImuSample, Pose2, SimTime, VehicleState, WheelSpeeds};
use stack::pf::ParticleFilter;
use stack::MppiPreview;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use tracks::{LocalMapSpec, Track};

/// Particles written per cloud (evenly spaced over the filter's).
const CLOUD_POINTS: usize = 256;
/// Messages wait this long in simulated time before they are written, so that streams that
/// arrive late (frames and maps after their latency, events known at the end) still go into
/// the file in time order.
const REORDER_NS: u64 = 2_000_000_000;

/// Figures of a finished recording.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct RecordFigures {
    /// Size of the file, bytes.
    pub bytes: u64,
    /// Messages written.
    pub messages: u64,
}

type Write = Box<dyn FnOnce(&Channels) + Send>;

/// One run's MCAP file being written.
pub struct Recorder {
    path: PathBuf,
    partial: PathBuf,
    writer: Option<foxglove::McapWriterHandle<BufWriter<File>>>,
    /// The context the channels log into (they reach the writer only while it lives).
    _context: Arc<Context>,
    channels: Channels,
    pending: Vec<(u64, u64, Write)>,
    seq: u64,
    messages: u64,
    spec: LocalMapSpec,
    mount: sim::camera::CameraMount,
    /// Fault events written: how many starts, which ends.
    faults_started: usize,
    faults_ended: Vec<usize>,
}

struct Channels {
    image: Channel<CompressedImage>,
    calibration: Channel<CameraCalibration>,
    tf: Channel<FrameTransforms>,
    pose_true: Channel<PoseInFrame>,
    pose_estimate: Channel<PoseInFrame>,
    particles: Channel<PointCloud>,
    map_perceived: Channel<Grid>,
    map_true: Channel<Grid>,
    track: Channel<SceneUpdate>,
    mppi: Channel<SceneUpdate>,
    events: Channel<Log>,
    imu: Arc<RawChannel>,
    wheels: Arc<RawChannel>,
    trace: Arc<RawChannel>,
    estimator: Arc<RawChannel>,
}

fn json_channel(
    ctx: &Arc<Context>,
    topic: &str,
    schema: &str,
    json_schema: &'static str,
) -> Result<Arc<RawChannel>, foxglove::FoxgloveError> {
    ctx.channel_builder(topic)
        .message_encoding("json")
        .schema(Schema::new(schema, "jsonschema", json_schema.as_bytes()))
        .build_raw()
}

fn stamp(t: u64) -> Option<Timestamp> {
    Some(Timestamp::new(
        (t / 1_000_000_000) as u32,
        (t % 1_000_000_000) as u32,
    ))
}

fn yaw_quaternion(yaw: f64) -> Quaternion {
    let (s, c) = (0.5 * yaw).sin_cos();
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: s,
        w: c,
    }
}

fn planar(p: Pose2, z: f64) -> Pose {
    Pose {
        position: Some(Vector3 { x: p.x, y: p.y, z }),
        orientation: Some(yaw_quaternion(p.yaw)),
    }
}

fn colour(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

fn line(
    points: impl IntoIterator<Item = [f64; 2]>,
    thickness: f64,
    c: Option<Color>,
) -> LinePrimitive {
    let mut l = LinePrimitive {
        thickness,
        scale_invariant: false,
        points: points
            .into_iter()
            .map(|[x, y]| Point3 { x, y, z: 0.02 })
            .collect(),
        color: c,
        ..Default::default()
    };
    l.set_type(foxglove::messages::line_primitive::Type::LineStrip);
    l
}

impl Recorder {
    /// Starts `path` (written under a temporary name, renamed by [`Recorder::finish`]) for a
    /// run of `scenario`: its metadata, the track's barriers and centreline and the camera's
    /// calibration and mount are written at once.
    pub fn create(path: &Path, scenario: &Scenario) -> Result<Recorder, RallyError> {
        let err = |e: foxglove::FoxgloveError| RallyError::Output {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| RallyError::io(dir, e))?;
        }
        let partial = path.with_extension("mcap.partial");
        let file = File::create(&partial).map_err(|e| RallyError::io(&partial, e))?;
        let ctx = Context::new();
        // LZ4 compresses each chunk on the writing thread: the bytes do not depend on the
        // machine.
        let options = McapWriteOptions::new().compression(Some(McapCompression::Lz4));
        let writer = ctx
            .mcap_writer_with_options(options)
            .create(BufWriter::new(file))
            .map_err(err)?;
        let channels = Channels {
            image: ctx.channel_builder(topics::IMAGE).build(),
            calibration: ctx.channel_builder(topics::CALIBRATION).build(),
            tf: ctx.channel_builder(topics::TF).build(),
            pose_true: ctx.channel_builder(topics::POSE_TRUE).build(),
            pose_estimate: ctx.channel_builder(topics::POSE_ESTIMATE).build(),
            particles: ctx.channel_builder(topics::PARTICLES).build(),
            map_perceived: ctx.channel_builder(topics::MAP_PERCEIVED).build(),
            map_true: ctx.channel_builder(topics::MAP_TRUE).build(),
            track: ctx.channel_builder(topics::TRACK).build(),
            mppi: ctx.channel_builder(topics::MPPI).build(),
            events: ctx.channel_builder(topics::EVENTS).build(),
            imu: json_channel(&ctx, topics::IMU, "rally.ImuSample", topics::IMU_SCHEMA)
                .map_err(err)?,
            wheels: json_channel(
                &ctx,
                topics::WHEELS,
                "rally.WheelSpeeds",
                topics::WHEELS_SCHEMA,
            )
            .map_err(err)?,
            trace: json_channel(&ctx, topics::TRACE, "rally.TraceRow", topics::OBJECT_SCHEMA)
                .map_err(err)?,
            estimator: json_channel(
                &ctx,
                topics::ESTIMATOR,
                "rally.EstimatorTick",
                topics::OBJECT_SCHEMA,
            )
            .map_err(err)?,
        };
        let f = &scenario.file;
        let text = std::fs::read_to_string(&scenario.path).unwrap_or_default();
        let mut meta = BTreeMap::new();
        meta.insert("name".to_string(), scenario.name.clone());
        meta.insert("scenario_path".into(), scenario.path.display().to_string());
        meta.insert("scenario".into(), text);
        meta.insert(
            "scenario_resolved".into(),
            serde_yaml::to_string(f).unwrap_or_default(),
        );
        meta.insert("seed".into(), f.seed.to_string());
        meta.insert("track".into(), scenario.track.name().to_string());
        meta.insert("version".into(), env!("CARGO_PKG_VERSION").to_string());
        writer.write_metadata(topics::METADATA, meta).map_err(err)?;
        let mut r = Recorder {
            path: path.to_path_buf(),
            partial,
            writer: Some(writer),
            _context: ctx,
            channels,
            pending: Vec::new(),
            seq: 0,
            messages: 0,
            spec: LocalMapSpec::SMALL,
            mount: f.camera.params().mount,
            faults_started: 0,
            faults_ended: Vec::new(),
        };
        r.track(&scenario.track);
        r.calibration(&f.camera.params());
        Ok(r)
    }

    fn push(&mut self, t: u64, write: Write) {
        self.pending.push((t, self.seq, write));
        self.seq += 1;
        self.messages += 1;
    }

    fn json(&mut self, t: u64, pick: fn(&Channels) -> &Arc<RawChannel>, bytes: Vec<u8>) {
        self.push(
            t,
            Box::new(move |c| {
                pick(c).log_with_meta(&bytes, foxglove::PartialMetadata::with_log_time(t))
            }),
        );
    }

    fn track(&mut self, track: &Track) {
        let c = track.centreline();
        let n = (c.length() / 0.25).ceil() as usize;
        let b = &track.spec().barrier;
        // A line at `offset(s)` metres left of the centreline (negative: right).
        let beside = |offset: &dyn Fn(f64) -> f64| {
            (0..=n)
                .map(|i| {
                    let s = c.length() * i as f64 / n as f64;
                    let p = c.point_at(s);
                    let t = c.tangent_at(s);
                    let d = offset(s);
                    [p[0] - t[1] * d, p[1] + t[0] * d]
                })
                .collect::<Vec<_>>()
        };
        let ring =
            |side: f64| beside(&|s| side * (0.5 * c.width_at(s) + b.offset + 0.5 * b.thickness));
        let edge = |side: f64| beside(&|s| side * 0.5 * c.width_at(s));
        let centre = beside(&|_| 0.0);
        let entity = SceneEntity {
            timestamp: stamp(0),
            frame_id: "world".into(),
            id: "track".into(),
            lines: vec![
                line(ring(1.0), b.thickness, colour(0.55, 0.35, 0.2, 1.0)),
                line(ring(-1.0), b.thickness, colour(0.55, 0.35, 0.2, 1.0)),
                line(edge(1.0), 0.03, colour(0.9, 0.9, 0.9, 0.8)),
                line(edge(-1.0), 0.03, colour(0.9, 0.9, 0.9, 0.8)),
                line(centre, 0.03, colour(1.0, 0.85, 0.1, 0.8)),
            ],
            ..Default::default()
        };
        let msg = SceneUpdate {
            deletions: vec![],
            entities: vec![entity],
        };
        self.push(0, Box::new(move |c| c.track.log_with_time(&msg, 0u64)));
    }

    fn calibration(&mut self, p: &sim::camera::CameraParams) {
        let (w, h) = (p.width as f64, p.height as f64);
        let fx = 0.5 * w / (0.5 * p.fov_deg.to_radians()).tan();
        let (cx, cy) = (0.5 * w, 0.5 * h);
        let msg = CameraCalibration {
            timestamp: stamp(0),
            frame_id: "camera".into(),
            width: p.width,
            height: p.height,
            distortion_model: "plumb_bob".into(),
            d: vec![0.0; 5],
            k: vec![fx, 0.0, cx, 0.0, fx, cy, 0.0, 0.0, 1.0],
            r: vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            p: vec![fx, 0.0, cx, 0.0, 0.0, fx, cy, 0.0, 0.0, 0.0, 1.0, 0.0],
        };
        self.push(
            0,
            Box::new(move |c| c.calibration.log_with_time(&msg, 0u64)),
        );
    }

    /// A camera frame (PNG: lossless, so replay reads the very pixels perception read).
    pub fn frame(&mut self, frame: &CameraFrame) -> Result<(), RallyError> {
        let t = frame.stamp.0;
        let data = crate::report::frame_png(frame).map_err(|e| RallyError::Output {
            path: self.path.clone(),
            message: e.to_string(),
        })?;
        let msg = CompressedImage {
            timestamp: stamp(t),
            frame_id: "camera".into(),
            data: data.into(),
            format: "png".into(),
        };
        let cal_t = t;
        self.push(t, Box::new(move |c| c.image.log_with_time(&msg, cal_t)));
        Ok(())
    }

    /// The true state: its pose and the frame tree (world, base_link, camera).
    pub fn truth(&mut self, t: SimTime, truth: &sim::TrueState) {
        let t = t.0;
        let p = truth.state.pose;
        let pose = PoseInFrame {
            timestamp: stamp(t),
            frame_id: "world".into(),
            pose: Some(planar(p, 0.0)),
        };
        let m = self.mount;
        // The optical frame: z along the view, x right, y down; pitched down by the mount.
        let pitch = m.pitch_deg.to_radians();
        let (sp, cp) = (0.5 * pitch).sin_cos();
        // base_link (x forward, y left, z up) -> optical: a fixed turn, then the pitch about y.
        let q_pitch = [cp, 0.0, sp, 0.0];
        let q_optical = [0.5, -0.5, 0.5, -0.5];
        let q = quat_mul(q_pitch, q_optical);
        let tf = FrameTransforms {
            transforms: vec![
                FrameTransform {
                    timestamp: stamp(t),
                    parent_frame_id: "world".into(),
                    child_frame_id: "base_link".into(),
                    translation: Some(Vector3 {
                        x: p.x,
                        y: p.y,
                        z: truth.z,
                    }),
                    rotation: Some(yaw_quaternion(p.yaw)),
                },
                FrameTransform {
                    timestamp: stamp(t),
                    parent_frame_id: "base_link".into(),
                    child_frame_id: "camera".into(),
                    translation: Some(Vector3 {
                        x: m.forward_m,
                        y: m.left_m,
                        z: m.height_m,
                    }),
                    rotation: Some(Quaternion {
                        w: q[0],
                        x: q[1],
                        y: q[2],
                        z: q[3],
                    }),
                },
            ],
        };
        self.push(
            t,
            Box::new(move |c| {
                c.pose_true.log_with_time(&pose, t);
                c.tf.log_with_time(&tf, t);
            }),
        );
        self.messages += 1;
    }

    /// The estimate handed to the controller.
    pub fn estimate(&mut self, t: SimTime, e: &VehicleState) {
        let t = t.0;
        let msg = PoseInFrame {
            timestamp: stamp(t),
            frame_id: "world".into(),
            pose: Some(planar(e.pose, 0.0)),
        };
        self.push(t, Box::new(move |c| c.pose_estimate.log_with_time(&msg, t)));
    }

    /// A subsample of the particle cloud with normalised weights (fields x, y, z, weight).
    pub fn particles(&mut self, t: SimTime, filter: &ParticleFilter) {
        let t = t.0;
        let n = filter.len();
        let k = CLOUD_POINTS.min(n);
        let lw = filter.log_weights();
        let max = lw.iter().cloned().fold(f32::NEG_INFINITY, f32::max);
        let total: f64 = lw.iter().map(|&w| ((w - max) as f64).exp()).sum();
        let mut data = Vec::with_capacity(16 * k);
        for i in 0..k {
            let j = i * n / k.max(1);
            let p = filter.particle(j);
            let w = (((lw[j] - max) as f64).exp() / total) as f32;
            for v in [p[0], p[1], 0.05, w] {
                data.extend_from_slice(&v.to_le_bytes());
            }
        }
        let field = |name: &str, offset: u32| {
            let mut f = PackedElementField {
                name: name.into(),
                offset,
                ..Default::default()
            };
            f.set_type(NumericType::Float32);
            f
        };
        let msg = PointCloud {
            timestamp: stamp(t),
            frame_id: "world".into(),
            pose: Some(planar(Pose2::default(), 0.0)),
            point_stride: 16,
            fields: vec![
                field("x", 0),
                field("y", 4),
                field("z", 8),
                field("weight", 12),
            ],
            data: data.into(),
        };
        self.push(t, Box::new(move |c| c.particles.log_with_time(&msg, t)));
    }

    /// A local cost map delivered to the filter at `t`, placed at the car's true pose of its
    /// frame's time, and the true map there.
    pub fn maps(&mut self, t: SimTime, pose: Pose2, perceived: &[f32], truth: &[f32]) {
        let t = t.0;
        let a = self.grid(t, pose, perceived);
        let b = self.grid(t, pose, truth);
        self.push(
            t,
            Box::new(move |c| {
                c.map_perceived.log_with_time(&a, t);
                c.map_true.log_with_time(&b, t);
            }),
        );
        self.messages += 1;
    }

    /// The grid of a local map: grid x forward, grid y left, its corner at the car's rear
    /// right; row 0 of the local map is its far edge and column 0 its left side.
    fn grid(&self, t: u64, pose: Pose2, map: &[f32]) -> Grid {
        let s = self.spec;
        let res = 1.0 / s.px_per_m;
        let half = 0.5 * s.cols as f64 * res;
        let (sin, cos) = pose.yaw.sin_cos();
        let corner = Pose2 {
            x: pose.x + half * sin,
            y: pose.y - half * cos,
            yaw: pose.yaw,
        };
        let mut data = Vec::with_capacity(4 * map.len());
        for j in 0..s.cols {
            for i in 0..s.rows {
                let (r, c) = (s.rows - 1 - i, s.cols - 1 - j);
                data.extend_from_slice(&map[r * s.cols + c].to_le_bytes());
            }
        }
        let mut field = PackedElementField {
            name: "cost".into(),
            offset: 0,
            ..Default::default()
        };
        field.set_type(NumericType::Float32);
        Grid {
            timestamp: stamp(t),
            frame_id: "world".into(),
            pose: Some(planar(corner, 0.01)),
            column_count: s.rows as u32,
            cell_size: Some(Vector2 { x: res, y: res }),
            row_stride: 4 * s.rows as u32,
            cell_stride: 4,
            fields: vec![field],
            data: data.into(),
        }
    }

    /// MPPI's plan and some of its rollouts.
    pub fn plan(&mut self, t: SimTime, preview: &MppiPreview) {
        let t = t.0;
        let to64 = |p: &[[f32; 2]]| {
            p.iter()
                .map(|q| [q[0] as f64, q[1] as f64])
                .collect::<Vec<_>>()
        };
        let mut lines: Vec<LinePrimitive> = preview
            .rollouts
            .iter()
            .map(|r| line(to64(r), 0.02, colour(0.6, 0.6, 0.7, 0.5)))
            .collect();
        lines.push(line(to64(&preview.plan), 0.06, colour(0.1, 0.9, 0.3, 1.0)));
        let msg = SceneUpdate {
            deletions: vec![],
            entities: vec![SceneEntity {
                timestamp: stamp(t),
                frame_id: "world".into(),
                id: "mppi".into(),
                lines,
                ..Default::default()
            }],
        };
        self.push(t, Box::new(move |c| c.mppi.log_with_time(&msg, t)));
    }

    /// The sensor samples the stack received now (after faults).
    pub fn sensors(&mut self, t: SimTime, imu: Option<&ImuSample>, wheels: Option<&WheelSpeeds>) {
        if let Some(s) = imu {
            let bytes = serde_json::to_vec(s).expect("a sample serialises");
            self.json(t.0, |c| &c.imu, bytes);
        }
        if let Some(w) = wheels {
            let bytes = serde_json::to_vec(w).expect("a sample serialises");
            self.json(t.0, |c| &c.wheels, bytes);
        }
    }

    /// The estimator's inputs of one tick (what replay reads).
    pub fn tick(&mut self, tick: &EstimatorTick) {
        let bytes = serde_json::to_vec(tick).expect("a tick serialises");
        self.json(tick.t.0, |c| &c.estimator, bytes);
    }

    /// A row of the trace, every column.
    pub fn trace(&mut self, row: &TraceRow) {
        let t = SimTime::from_secs_f64(row.t).0;
        let bytes = serde_json::to_vec(row).expect("a row serialises");
        self.json(t, |c| &c.trace, bytes);
    }

    /// An event: a fault starting or ending, a crash, a lap.
    pub fn event(&mut self, t: SimTime, level: Level, name: &str, message: String) {
        let t = t.0;
        let mut msg = Log {
            timestamp: stamp(t),
            message,
            name: name.into(),
            ..Default::default()
        };
        msg.set_level(level);
        self.push(t, Box::new(move |c| c.events.log_with_time(&msg, t)));
    }

    /// A crash.
    pub fn crash(&mut self, c: &sim::CrashEvent) {
        let t = SimTime::from_secs_f64(c.time_s);
        self.event(
            t,
            Level::Error,
            "crash",
            format!(
                "{:?} at s = {:.1} m, lateral {:.2} m, ({:.2}, {:.2}), {:.1} m/s",
                c.kind, c.s_m, c.lateral_m, c.x_m, c.y_m, c.speed_mps
            ),
        );
    }

    /// A stall.
    pub fn stall(&mut self, e: &crate::scoring_stall::StallEvent) {
        self.event(
            SimTime::from_secs_f64(e.time_s),
            Level::Error,
            "stall",
            format!(
                "stalled: standing since {:.1} s at s = {:.1} m, lateral {:.2} m, ({:.2}, {:.2}), {:.2} m/s; steering {:.2}, throttle {:.2}",
                e.since_s, e.s_m, e.lateral_m, e.x_m, e.y_m, e.speed_mps, e.steering, e.throttle
            ),
        );
    }

    /// Lap `n` completed.
    pub fn lap(&mut self, t: SimTime, n: usize) {
        self.event(t, Level::Info, "lap", format!("lap {n} completed"));
    }

    /// The faults' starts and ends not written yet, from the timeline's events so far (called
    /// as they change, so that they go into the file in time order).
    pub fn faults(&mut self, events: &[crate::faults::FaultEvent]) {
        for (i, e) in events.iter().enumerate() {
            if i >= self.faults_started {
                self.faults_started = i + 1;
                self.event(
                    SimTime::from_secs_f64(e.start_s),
                    Level::Warning,
                    "fault",
                    format!("fault {} `{}` starts", e.index, e.name),
                );
            }
            if let (Some(end), false) = (e.end_s, self.faults_ended.contains(&i)) {
                self.faults_ended.push(i);
                self.event(
                    SimTime::from_secs_f64(end),
                    Level::Info,
                    "fault",
                    format!("fault {} `{}` ends", e.index, e.name),
                );
            }
        }
    }

    /// Writes every message stamped up to `now` minus the reorder window.
    pub fn advance(&mut self, now: SimTime) {
        if self.pending.len() < 512 {
            return;
        }
        self.flush(now.0.saturating_sub(REORDER_NS));
    }

    fn flush(&mut self, up_to: u64) {
        self.pending.sort_by_key(|(t, seq, _)| (*t, *seq));
        let n = self.pending.partition_point(|(t, _, _)| *t <= up_to);
        for (_, _, write) in self.pending.drain(..n) {
            write(&self.channels);
        }
    }

    /// Writes what is left and the run's figures (metadata `rally.run`: outcome, simulated
    /// and wall time), closes the file and puts it in place.
    pub fn finish(
        mut self,
        outcome: crate::runner::Outcome,
        sim_time_s: f64,
    ) -> Result<RecordFigures, RallyError> {
        self.flush(u64::MAX);
        let err = |e: foxglove::FoxgloveError| RallyError::Output {
            path: self.path.clone(),
            message: e.to_string(),
        };
        let writer = self.writer.take().expect("finished once");
        let mut meta = BTreeMap::new();
        meta.insert(
            "outcome".to_string(),
            serde_json::to_string(&outcome).unwrap_or_default(),
        );
        meta.insert("sim_time_s".into(), format!("{sim_time_s}"));
        // No wall time: it would make the file differ from run to run (the run's summary has
        // it).
        writer
            .write_metadata(topics::RUN_METADATA, meta)
            .map_err(err)?;
        let buffered = writer.close().map_err(err)?;
        drop(buffered);
        std::fs::rename(&self.partial, &self.path).map_err(|e| RallyError::io(&self.path, e))?;
        let bytes = std::fs::metadata(&self.path)
            .map_err(|e| RallyError::io(&self.path, e))?
            .len();
        Ok(RecordFigures {
            bytes,
            messages: self.messages,
        })
    }
}

/// Hamilton product of quaternions (w, x, y, z).
fn quat_mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

//! A recording read back: its metadata, the estimator's inputs and the camera frames.

use super::topics;
use crate::runner::EstimatorTick;
use crate::RallyError;
use msgs::CameraFrame;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What replay needs of a recording.
pub struct Recording {
    /// The file.
    pub path: PathBuf,
    /// The run's name.
    pub name: String,
    /// Where the scenario was read from when the run was recorded.
    pub scenario_path: PathBuf,
    /// The scenario as resolved for the run (YAML).
    pub scenario_resolved: String,
    /// The run's seed.
    pub seed: u64,
    /// The track's name.
    pub track: String,
    /// The estimator's inputs, tick by tick.
    pub ticks: Vec<EstimatorTick>,
    /// The camera frames as PNG, by stamp (ns).
    pub frames: BTreeMap<u64, Vec<u8>>,
    /// Simulated time of the run, s.
    pub sim_time_s: Option<f64>,
}

impl Recording {
    /// Reads `path`: an MCAP file written by `rally run --record`.
    pub fn open(path: &Path) -> Result<Recording, RallyError> {
        let bad = |message: String| RallyError::Recording {
            path: path.to_path_buf(),
            message,
        };
        let bytes = std::fs::read(path).map_err(|e| RallyError::io(path, e))?;
        if !bytes.starts_with(mcap::MAGIC) {
            return Err(bad("not an MCAP file (no MCAP magic at its start)".into()));
        }
        let summary = mcap::Summary::read(&bytes)
            .map_err(|e| bad(format!("not a readable MCAP file: {e}")))?
            .ok_or_else(|| {
                bad("the MCAP file has no summary (was it written to the end?)".into())
            })?;
        let mut meta: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
        for index in &summary.metadata_indexes {
            let m = mcap::read::metadata(&bytes, index)
                .map_err(|e| bad(format!("metadata `{}`: {e}", index.name)))?;
            meta.insert(m.name, m.metadata);
        }
        let rally = meta.get(topics::METADATA).ok_or_else(|| {
            bad(format!(
                "no `{}` metadata: not a recording of `rally run --record`",
                topics::METADATA
            ))
        })?;
        let field = |k: &str| {
            rally
                .get(k)
                .cloned()
                .ok_or_else(|| bad(format!("metadata `{}` has no `{k}`", topics::METADATA)))
        };
        let seed: u64 = field("seed")?
            .parse()
            .map_err(|e| bad(format!("metadata `seed`: {e}")))?;
        let mut ticks = Vec::new();
        let mut frames = BTreeMap::new();
        let stream = mcap::MessageStream::new(&bytes)
            .map_err(|e| bad(format!("cannot read messages: {e}")))?;
        for m in stream {
            let m = m.map_err(|e| bad(format!("cannot read messages: {e}")))?;
            match m.channel.topic.as_str() {
                topics::ESTIMATOR => {
                    let tick: EstimatorTick = serde_json::from_slice(&m.data).map_err(|e| {
                        bad(format!(
                            "{} message at {} ns: {e}",
                            topics::ESTIMATOR,
                            m.log_time
                        ))
                    })?;
                    ticks.push(tick);
                }
                topics::IMAGE => {
                    let image = <foxglove::messages::CompressedImage as foxglove::Decode>::decode(
                        m.data.as_ref(),
                    )
                    .map_err(|e| {
                        bad(format!(
                            "{} message at {} ns: {e}",
                            topics::IMAGE,
                            m.log_time
                        ))
                    })?;
                    if image.format != "png" {
                        return Err(bad(format!(
                            "{} holds `{}` frames; replay needs the lossless PNG frames a recording writes",
                            topics::IMAGE,
                            image.format
                        )));
                    }
                    frames.insert(m.log_time, image.data.to_vec());
                }
                _ => {}
            }
        }
        Ok(Recording {
            path: path.to_path_buf(),
            name: field("name")?,
            scenario_path: PathBuf::from(field("scenario_path")?),
            scenario_resolved: field("scenario_resolved")?,
            seed,
            track: field("track")?,
            ticks,
            frames,
            sim_time_s: meta
                .get(topics::RUN_METADATA)
                .and_then(|m| m.get("sim_time_s"))
                .and_then(|v| v.parse().ok()),
        })
    }

    /// The frame stamped `stamp`, decoded.
    pub fn frame(&self, stamp: msgs::SimTime) -> Result<CameraFrame, RallyError> {
        let bad = |message: String| RallyError::Recording {
            path: self.path.clone(),
            message,
        };
        let png = self.frames.get(&stamp.0).ok_or_else(|| {
            bad(format!(
                "the estimator read a camera frame at {} ns that the recording does not hold",
                stamp.0
            ))
        })?;
        let img = image::load_from_memory_with_format(png, image::ImageFormat::Png)
            .map_err(|e| bad(format!("frame at {} ns: {e}", stamp.0)))?
            .into_rgb8();
        Ok(CameraFrame {
            stamp,
            width: img.width(),
            height: img.height(),
            rgb: img.into_raw(),
        })
    }
}

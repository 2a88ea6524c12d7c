//! System-identification driving: manoeuvres at and past the car's limit on a flat pad, logged
//! at the controller's rate and split by manoeuvre run into train, validation and test runs
//! (`rally sysid collect`), and the planning models' open-loop prediction error on the test runs
//! (`rally sysid evaluate`).
//!
//! A data directory holds `index.json` (a [`SysidIndex`]) and one CSV per run under `runs/`,
//! with the columns of [`CSV_HEADER`].

mod collect;
mod evaluate;
mod manoeuvre;

pub use collect::{collect, SysidPlan};
pub use evaluate::{evaluate, prediction_table, ModelUnderTest, PredictionRow, HORIZONS_S};
pub(crate) use manoeuvre::Ou;
pub use manoeuvre::{Manoeuvre, ManoeuvreKind};

use crate::RallyError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The log rate, Hz: the controller's rate and the planning models' step.
pub const SYSID_RATE_HZ: f64 = 50.0;

/// Columns of a run's CSV.
pub const CSV_HEADER: [&str; 11] = [
    "t",
    "x",
    "y",
    "yaw",
    "vx",
    "vy",
    "yaw_rate",
    "steer",
    "roll",
    "steering_cmd",
    "throttle_cmd",
];

/// Which part of the data a run belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Split {
    /// Fitting.
    Train,
    /// Early stopping and model choice.
    Validation,
    /// The prediction-error tables, never seen in fitting.
    Test,
}

/// One logged sample: the state at `t` and the command applied until the next sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SysidSample {
    /// Time since the run's start, s.
    pub t: f64,
    /// x, y, yaw, v_x, v_y, yaw rate, steering angle (normalised), roll.
    pub state: [f32; 8],
    /// Steering and throttle commands.
    pub control: [f32; 2],
}

impl SysidSample {
    /// The sample of the state `s` at `t` under the command `u`.
    pub fn of(t: f64, s: &msgs::VehicleState, u: msgs::Control) -> SysidSample {
        SysidSample {
            t,
            state: [
                s.pose.x as f32,
                s.pose.y as f32,
                s.pose.yaw as f32,
                s.vx as f32,
                s.vy as f32,
                s.yaw_rate as f32,
                s.steering as f32,
                s.roll as f32,
            ],
            control: [u.steering as f32, u.throttle as f32],
        }
    }

    /// The state as the planning models take it.
    pub fn model_state(&self) -> stack::ModelState {
        stack::ModelState {
            roll: self.state[7],
            ..self.identify_sample().model_state()
        }
    }

    /// The command.
    pub fn model_control(&self) -> stack::ModelControl {
        stack::ModelControl {
            steering: self.control[0],
            throttle: self.control[1],
        }
    }

    /// The sample as the single-track identification takes it (no roll).
    pub fn identify_sample(&self) -> stack::identify::Sample {
        let s = self.state;
        stack::identify::Sample {
            state: [s[0], s[1], s[2], s[3], s[4], s[5], s[6]],
            control: self.control,
        }
    }
}

/// An entry of the index: one manoeuvre run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunEntry {
    /// The run's name (its CSV is `runs/<name>.csv`).
    pub name: String,
    /// The manoeuvre.
    pub manoeuvre: ManoeuvreKind,
    /// +1 for a left (counter-clockwise) manoeuvre, -1 for a right one.
    pub direction: i8,
    /// What the manoeuvre was set to (radius, speed, step), as written by [`Manoeuvre::describe`].
    pub setting: String,
    /// Surface friction.
    pub friction: f64,
    /// Train, validation or test.
    pub split: Split,
    /// Samples logged.
    pub samples: usize,
    /// Why the run ended.
    pub ended: String,
    /// Top speed, m/s.
    pub top_speed_mps: f64,
    /// Largest body slip angle, deg.
    pub max_body_slip_deg: f64,
}

/// `index.json` of a data directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SysidIndex {
    /// The command that wrote the directory.
    pub command: String,
    /// Log rate, Hz.
    pub rate_hz: f64,
    /// The runs, in the order they were driven.
    pub runs: Vec<RunEntry>,
}

/// A data directory read back.
#[derive(Debug, Clone)]
pub struct SysidData {
    /// The directory.
    pub dir: PathBuf,
    /// Its index.
    pub index: SysidIndex,
    /// Each run's samples, in the index's order.
    pub runs: Vec<Vec<SysidSample>>,
}

impl SysidData {
    /// Reads `dir/index.json` and every run's CSV.
    pub fn load(dir: &Path) -> Result<SysidData, RallyError> {
        let index_path = dir.join("index.json");
        let text =
            std::fs::read_to_string(&index_path).map_err(|e| RallyError::io(&index_path, e))?;
        let index: SysidIndex = serde_json::from_str(&text).map_err(|e| {
            RallyError::File(tracks::FileError::Syntax {
                path: index_path.clone(),
                line: e.line(),
                column: e.column(),
                message: e.to_string(),
            })
        })?;
        let runs = index
            .runs
            .iter()
            .map(|r| read_run(&dir.join("runs").join(format!("{}.csv", r.name))))
            .collect::<Result<_, _>>()?;
        Ok(SysidData {
            dir: dir.to_path_buf(),
            index,
            runs,
        })
    }

    /// The runs of one split.
    pub fn split(&self, split: Split) -> impl Iterator<Item = (&RunEntry, &[SysidSample])> {
        self.index
            .runs
            .iter()
            .zip(&self.runs)
            .filter(move |(e, _)| e.split == split)
            .map(|(e, r)| (e, r.as_slice()))
    }
}

/// Writes one run's CSV.
pub fn write_run(path: &Path, samples: &[SysidSample]) -> Result<(), RallyError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let io = |e: csv::Error| RallyError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    w.write_record(CSV_HEADER).map_err(io)?;
    for s in samples {
        let mut row = vec![format!("{:.4}", s.t)];
        row.extend(s.state.iter().chain(&s.control).map(|v| v.to_string()));
        w.write_record(&row).map_err(io)?;
    }
    let bytes = w.into_inner().map_err(|e| RallyError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    crate::report::write_atomic(path, &bytes)
}

/// Reads one run's CSV; a malformed line is an error naming the file and the line.
pub fn read_run(path: &Path) -> Result<Vec<SysidSample>, RallyError> {
    let mut r = csv::Reader::from_path(path).map_err(|e| RallyError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let header: Vec<String> = r
        .headers()
        .map_err(|e| RallyError::Output {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?
        .iter()
        .map(String::from)
        .collect();
    if header != CSV_HEADER {
        return Err(RallyError::Output {
            path: path.to_path_buf(),
            message: format!("the header must be {}", CSV_HEADER.join(",")),
        });
    }
    let mut out = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let line = i + 2;
        let bad = |m: String| RallyError::Output {
            path: path.to_path_buf(),
            message: format!("line {line}: {m}"),
        };
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        let v: Vec<f64> = rec
            .iter()
            .map(|f| f.parse::<f64>().map_err(|e| bad(format!("`{f}`: {e}"))))
            .collect::<Result<_, _>>()?;
        if v.len() != CSV_HEADER.len() || v.iter().any(|x| !x.is_finite()) {
            return Err(bad(format!("needs {} finite numbers", CSV_HEADER.len())));
        }
        let mut state = [0.0f32; 8];
        for k in 0..8 {
            state[k] = v[1 + k] as f32;
        }
        out.push(SysidSample {
            t: v[0],
            state,
            control: [v[9] as f32, v[10] as f32],
        });
    }
    Ok(out)
}

//! What a run writes: `summary.json`, the CSV trace and pictures; every file written whole or
//! not at all (write to a temporary name, then rename).

mod atomic;
mod frames;
mod picture;
mod summary;

pub use atomic::write_atomic;
pub use frames::{contact_sheet, frame_png, write_png, FrameWriter};
pub use picture::{draw_error_plot, draw_track, draw_trajectory, Canvas};
pub use summary::{run_figures, Compute, FaultReport, Summary};

use crate::runner::RunResult;
use crate::scenario::Scenario;
use crate::RallyError;
use std::path::{Path, PathBuf};

/// Writes every output of a run into `dir`; returns the files written.
pub fn write_run(
    dir: &Path,
    scenario: &Scenario,
    result: &RunResult,
    summary: &Summary,
) -> Result<Vec<PathBuf>, RallyError> {
    std::fs::create_dir_all(dir).map_err(|e| RallyError::io(dir, e))?;
    let mut written = Vec::new();
    let out = &scenario.file.output;
    if out.trace {
        let path = dir.join("trace.csv");
        let mut w = csv_writer();
        for row in &result.trace {
            w.serialize(row).map_err(|e| RallyError::Output {
                path: path.clone(),
                message: e.to_string(),
            })?;
        }
        let bytes = w.into_inner().map_err(|e| RallyError::Output {
            path: path.clone(),
            message: e.to_string(),
        })?;
        write_atomic(&path, &bytes)?;
        written.push(path);
    }
    if out.plot {
        let path = dir.join("trajectory.png");
        let img = draw_trajectory(&scenario.track, &result.trace, summary);
        write_atomic(&path, &img.png_bytes())?;
        written.push(path);
        let path = dir.join("position_error.png");
        let img = draw_error_plot(scenario.track.centreline().length(), &result.errors.samples);
        write_atomic(&path, &img.png_bytes())?;
        written.push(path);
    }
    let path = dir.join("summary.json");
    let json = serde_json::to_vec_pretty(summary).map_err(|e| RallyError::Output {
        path: path.clone(),
        message: e.to_string(),
    })?;
    write_atomic(&path, &json)?;
    written.push(path);
    Ok(written)
}

fn csv_writer() -> csv::Writer<Vec<u8>> {
    csv::WriterBuilder::new().from_writer(Vec::new())
}

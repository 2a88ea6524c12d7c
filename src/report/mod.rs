//! What a run writes: `summary.json`, the CSV trace, plots and `report.html`; every file
//! written whole or not at all (write to a temporary name, then rename).

mod atomic;
pub mod font;
mod frames;
pub mod html;
mod picture;
mod run_page;
mod summary;
mod typeset;

pub use atomic::write_atomic;
pub use frames::{contact_sheet, frame_png, write_png, FrameWriter, CONTACT_SHEET};
pub use picture::{draw_error_plot, draw_track, draw_trajectory, Canvas};
pub use run_page::{run_page, PageImage};
pub use summary::{run_figures, Compute, FaultReport, Summary};
pub use typeset::Typeset;

use crate::runner::RunResult;
use crate::scenario::Scenario;
use crate::RallyError;
use std::path::{Path, PathBuf};

/// Writes every output of a run into `dir`; returns the files written. `report.html` embeds the
/// plots and, when the scenario saves frames, the contact sheet `frames.png` already in `dir`
/// (written by the run's `FrameWriter` before this is called).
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
    let mut plots: Vec<(&str, &str, Vec<u8>)> = Vec::new();
    if out.plot {
        let track = &scenario.track;
        plots.push((
            "trajectory.png",
            "The path on the track, coloured by speed; crashes numbered as in the table above.",
            draw_trajectory(track, &result.trace, summary).png_bytes(),
        ));
        plots.push((
            "position_error.png",
            "The estimate's position and heading error against track progress, one colour per lap.",
            draw_error_plot(track, &result.trace, &result.errors.samples).png_bytes(),
        ));
        for (file, _, png) in &plots {
            let path = dir.join(file);
            write_atomic(&path, png)?;
            written.push(path);
        }
    }
    let path = dir.join("summary.json");
    let json = serde_json::to_vec_pretty(summary).map_err(|e| RallyError::Output {
        path: path.clone(),
        message: e.to_string(),
    })?;
    write_atomic(&path, &json)?;
    written.push(path);
    // Only a sheet this run wrote: a stale one from an earlier run with frames is left out.
    let sheet = out
        .save_frames
        .then(|| std::fs::read(dir.join(CONTACT_SHEET)).ok())
        .flatten();
    let mut images: Vec<PageImage> = plots
        .iter()
        .map(|(file, caption, png)| PageImage { file, caption, png })
        .collect();
    if let Some(png) = &sheet {
        images.push(PageImage {
            file: CONTACT_SHEET,
            caption: "Contact sheet: camera frames spread evenly over the run (all of them under frames/).",
            png,
        });
    }
    let mut files: Vec<&str> = vec!["summary.json"];
    if out.trace {
        files.push("trace.csv");
    }
    files.extend(images.iter().map(|i| i.file));
    if sheet.is_some() {
        files.push("frames/");
    }
    // The recording (open it in Foxglove or Lichtblick; `rally replay` reads it).
    if result.record.is_some() {
        files.push("run.mcap");
    }
    let path = dir.join("report.html");
    write_atomic(&path, run_page(summary, &images, &files).as_bytes())?;
    written.push(path);
    Ok(written)
}

fn csv_writer() -> csv::Writer<Vec<u8>> {
    csv::WriterBuilder::new().from_writer(Vec::new())
}

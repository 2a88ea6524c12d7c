//! `rally eval-perception`: the paper's accuracy A_t of networks on a dataset's splits (a table
//! like its Table I), and a picture like its Fig. 3 (input, single-frame output, recurrent
//! output, truth).

use crate::dataset::DatasetIndex;
use crate::RallyError;
use image::{Rgb, RgbImage};
use msgs::{CameraFrame, SimTime};
use stack::perception::{OnnxPerception, FRAME_HEIGHT, FRAME_WIDTH};
use stack::pf::mean_abs_difference;
use std::path::{Path, PathBuf};
use tracks::LocalMapSpec;

/// One run of a dataset, read whole.
pub struct DatasetRun {
    /// Its name.
    pub name: String,
    /// Its split (`train`, `val`, `test`).
    pub split: String,
    /// Frames.
    pub frames: Vec<CameraFrame>,
    /// True small cost maps, 0..1.
    pub maps: Vec<Vec<f32>>,
}

/// Reads the runs of a dataset directory (its `index.json`, as `rally dataset` writes it).
pub fn read_dataset(dir: &Path) -> Result<Vec<DatasetRun>, RallyError> {
    let index_path = dir.join("index.json");
    let text = std::fs::read(&index_path).map_err(|e| RallyError::io(&index_path, e))?;
    let index: DatasetIndex = serde_json::from_slice(&text).map_err(|e| RallyError::Output {
        path: index_path.clone(),
        message: format!("not a dataset index: {e}"),
    })?;
    let small = LocalMapSpec::SMALL;
    let [h, w, channels] = index.frame_shape;
    if [h, w, channels] != [FRAME_HEIGHT, FRAME_WIDTH, 3]
        || index.cost_small_shape != [small.rows, small.cols]
    {
        return Err(RallyError::Output {
            path: index_path,
            message: format!(
                "frames {:?} and small maps {:?}; the networks take [{FRAME_HEIGHT}, {FRAME_WIDTH}, 3] and give [{}, {}]",
                index.frame_shape, index.cost_small_shape, small.rows, small.cols
            ),
        });
    }
    let map_len = small.rows * small.cols;
    let mut out = Vec::new();
    for r in index.runs {
        let n = r.frames;
        let d = dir.join(&r.name);
        let read = |f: &str, size: usize| -> Result<Vec<u8>, RallyError> {
            let p = d.join(f);
            let b = std::fs::read(&p).map_err(|e| RallyError::io(&p, e))?;
            if b.len() != n * size {
                return Err(RallyError::Output {
                    path: p,
                    message: format!("{} bytes, expected {}", b.len(), n * size),
                });
            }
            Ok(b)
        };
        let fb = read("frames.u8", h * w * 3)?;
        let mb = read("cost_small.u8", map_len)?;
        out.push(DatasetRun {
            name: r.name,
            split: r.split,
            frames: fb
                .chunks_exact(h * w * 3)
                .enumerate()
                .map(|(k, c)| CameraFrame {
                    stamp: SimTime(k as u64),
                    width: w as u32,
                    height: h as u32,
                    rgb: c.to_vec(),
                })
                .collect(),
            maps: mb
                .chunks_exact(map_len)
                .map(|c| c.iter().map(|&v| v as f32 / 255.0).collect())
                .collect(),
        });
    }
    Ok(out)
}

/// Loads a network for the small map of the datasets.
pub fn load_model(path: &Path) -> Result<OnnxPerception, RallyError> {
    let small = LocalMapSpec::SMALL;
    OnnxPerception::load(path, small.rows, small.cols).map_err(|error| RallyError::Perception {
        path: path.to_owned(),
        error,
    })
}

/// The markdown table of each model's accuracy (columns, headed by `names`) on the train, test
/// and validation runs and on all of them (rows), like the paper's Table I. The last row serves a
/// dataset that is held out whole (tracks no training run used).
pub fn accuracy_table(
    runs: &[DatasetRun],
    names: &[String],
    models: &mut [OnnxPerception],
) -> Result<String, RallyError> {
    let splits = ["train", "test", "val"];
    let mut md = String::from("| split |");
    for n in names {
        md.push_str(&format!(" {n} |"));
    }
    md.push_str("\n| --- |");
    md.push_str(&" ---: |".repeat(names.len()));
    md.push('\n');
    let subsets: Vec<Vec<&DatasetRun>> = splits
        .iter()
        .map(|split| runs.iter().filter(|r| r.split == *split).collect())
        .collect();
    // Per model, per split: the per-frame scores (each frame is scored once; "all" pools them).
    let mut scores: Vec<Vec<Vec<f64>>> = Vec::new();
    for model in models.iter_mut() {
        let mut per_split = Vec::new();
        for subset in &subsets {
            per_split.push(frame_scores(model, subset)?);
        }
        scores.push(per_split);
    }
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let cell = |a: Option<f64>| {
        a.map(|v| format!(" {v:.2} |"))
            .unwrap_or_else(|| " - |".into())
    };
    for (k, (split, subset)) in splits.iter().zip(&subsets).enumerate() {
        let frames: usize = subset.iter().map(|r| r.frames.len()).sum();
        md.push_str(&format!(
            "| {split} ({} runs, {frames} frames) |",
            subset.len()
        ));
        for per_split in &scores {
            md.push_str(&cell(mean(&per_split[k])));
        }
        md.push('\n');
    }
    let frames: usize = runs.iter().map(|r| r.frames.len()).sum();
    md.push_str(&format!("| all ({} runs, {frames} frames) |", runs.len()));
    for per_split in &scores {
        md.push_str(&cell(mean(&per_split.concat())));
    }
    md.push('\n');
    Ok(md)
}

/// Each frame's 100 x (1 - mean absolute error), the model's state reset at the start of each
/// run and carried through it.
fn frame_scores(model: &mut OnnxPerception, runs: &[&DatasetRun]) -> Result<Vec<f64>, RallyError> {
    let mut scores = Vec::new();
    for r in runs {
        model.reset();
        for (f, truth) in r.frames.iter().zip(&r.maps) {
            let y = model.infer(f).map_err(|error| RallyError::Perception {
                path: PathBuf::from(&r.name),
                error,
            })?;
            scores.push(100.0 * (1.0 - mean_abs_difference(&y, truth) as f64));
        }
    }
    Ok(scores)
}

/// Fig. 3: for each of `frames` of `run`, a row of input frame, the single-frame network's map,
/// the recurrent network's map (state carried from the run's start) and the true map; maps drawn
/// at the frame's height, dark for low cost, bright for high.
pub fn figure(
    run: &DatasetRun,
    frames: &[usize],
    single: &mut OnnxPerception,
    recurrent: &mut OnnxPerception,
) -> Result<RgbImage, RallyError> {
    let (mr, mc) = (LocalMapSpec::SMALL.rows, LocalMapSpec::SMALL.cols);
    let scale = 128 / mr as u32 + 1; // map pixels drawn as squares of this side
    let (mw, mh) = (mc as u32 * scale, mr as u32 * scale);
    let cell_w = [160, mw, mw, mw];
    let width: u32 = cell_w.iter().sum::<u32>() + 5 * 4;
    let row_h = mh.max(128) + 4;
    let mut img =
        RgbImage::from_pixel(width, row_h * frames.len() as u32 + 4, Rgb([255, 255, 255]));
    recurrent.reset();
    let last = frames
        .iter()
        .copied()
        .max()
        .unwrap_or(0)
        .min(run.frames.len().saturating_sub(1));
    let mut rec_out = std::collections::BTreeMap::new();
    for k in 0..=last {
        let y = recurrent
            .infer(&run.frames[k])
            .map_err(|error| RallyError::Perception {
                path: PathBuf::from(&run.name),
                error,
            })?;
        if frames.contains(&k) {
            rec_out.insert(k, y);
        }
    }
    for (row, &k) in frames.iter().enumerate() {
        let k = k.min(last);
        let y0 = 4 + row as u32 * row_h;
        let f = &run.frames[k];
        for y in 0..128 {
            for x in 0..160 {
                img.put_pixel(4 + x, y0 + y, Rgb(f.pixel(x, y)));
            }
        }
        single.reset();
        let s = single.infer(f).map_err(|error| RallyError::Perception {
            path: PathBuf::from(&run.name),
            error,
        })?;
        let maps = [
            s,
            rec_out.get(&k).cloned().unwrap_or_default(),
            run.maps[k].clone(),
        ];
        let mut x0 = 4 + 160 + 4;
        for m in maps {
            for r in 0..mr {
                for c in 0..mc {
                    let v =
                        (m.get(r * mc + c).copied().unwrap_or(0.0).clamp(0.0, 1.0) * 255.0) as u8;
                    for dy in 0..scale {
                        for dx in 0..scale {
                            img.put_pixel(
                                x0 + c as u32 * scale + dx,
                                y0 + r as u32 * scale + dy,
                                Rgb([v, v, v]),
                            );
                        }
                    }
                }
            }
            x0 += mw + 4;
        }
    }
    Ok(img)
}

//! Running a sweep (in parallel, resumable, one shard of it) and merging shards.

use super::file::Sweep;
use super::grid::{GridPoint, Shard};
use super::record::{scenario_hash, sweep_hash, RunMetrics, RunRecord};
use crate::report::{write_atomic, Summary};
use crate::runner::ClosedLoop;
use crate::RallyError;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a sweep did.
#[derive(Debug, Clone, Default)]
pub struct SweepProgress {
    /// Runs in this shard.
    pub in_shard: usize,
    /// Runs skipped because their record was already there.
    pub skipped: usize,
    /// Runs done now.
    pub ran: usize,
}

fn record_path(dir: &Path, index: usize) -> PathBuf {
    dir.join("runs").join(format!("r{index:05}.json"))
}

/// The finished record of `point` in `dir`, if one is there for the same scenario.
fn existing(dir: &Path, point: &GridPoint) -> Option<RunRecord> {
    let text = std::fs::read(record_path(dir, point.index)).ok()?;
    let r: RunRecord = serde_json::from_slice(&text).ok()?;
    (r.scenario_hash == scenario_hash(&point.scenario_yaml)).then_some(r)
}

/// Runs every run of `shard` that has no record yet in `dir`, `jobs` at a time, calling
/// `done(record)` as each finishes (from worker threads). Each record is written whole as soon as
/// its run ends, so a stopped sweep resumes where it was.
pub fn run_sweep(
    sweep: &Sweep,
    dir: &Path,
    shard: Shard,
    jobs: usize,
    done: &(dyn Fn(&RunRecord) + Sync),
) -> Result<SweepProgress, RallyError> {
    let runs_dir = dir.join("runs");
    std::fs::create_dir_all(&runs_dir).map_err(|e| RallyError::io(&runs_dir, e))?;
    let mine: Vec<&GridPoint> = sweep
        .points
        .iter()
        .filter(|p| shard.contains(p.index))
        .collect();
    let fingerprint = sweep_hash(sweep.points.iter().map(|p| p.scenario_yaml.as_str()));
    let mut todo = Vec::new();
    for p in &mine {
        match existing(dir, p) {
            None => todo.push(*p),
            // The same run in an edited sweep (its own scenario unchanged): its result stands,
            // and its record joins the sweep's new version.
            Some(mut r) if r.sweep_hash != fingerprint => {
                r.sweep_hash = fingerprint.clone();
                write_record(dir, &r)?;
            }
            Some(_) => {}
        }
    }
    let progress = SweepProgress {
        in_shard: mine.len(),
        skipped: mine.len() - todo.len(),
        ran: todo.len(),
    };
    crate::jobs::run_parallel(todo.len(), jobs, |i| {
        let point = todo[i];
        let mut record = run_one(sweep, point, jobs)?;
        record.sweep_hash = fingerprint.clone();
        write_record(dir, &record)?;
        done(&record);
        Ok(())
    })?;
    Ok(progress)
}

/// Writes `record` whole to its file under `dir/runs/`.
fn write_record(dir: &Path, record: &RunRecord) -> Result<(), RallyError> {
    let path = record_path(dir, record.index);
    let json = serde_json::to_vec_pretty(record).map_err(|e| RallyError::Output {
        path: path.clone(),
        message: e.to_string(),
    })?;
    write_atomic(&path, &json)
}

fn run_one(sweep: &Sweep, point: &GridPoint, jobs: usize) -> Result<RunRecord, RallyError> {
    let scenario = sweep.scenario(point)?;
    // Runs share the machine `jobs` at a time.
    let result = ClosedLoop::new(&scenario)?
        .sharing_the_machine(jobs)
        .run(|_, _| {})?;
    let summary = Summary::new(&scenario, &result);
    let json = serde_json::to_value(&summary).map_err(|e| RallyError::Output {
        path: scenario.path.clone(),
        message: e.to_string(),
    })?;
    Ok(RunRecord {
        sweep: sweep.name.clone(),
        index: point.index,
        id: format!("r{:05}", point.index),
        grid_size: sweep.points.len(),
        keys: sweep.keys.clone(),
        values: point.values.clone(),
        seed: point.seed,
        scenario_hash: scenario_hash(&point.scenario_yaml),
        sweep_hash: String::new(),
        metrics: RunMetrics::of(&summary, &scenario),
        summary: json,
    })
}

/// Reads every record under `dir/runs/`, in index order.
pub fn load_records(dir: &Path) -> Result<Vec<RunRecord>, RallyError> {
    let runs = dir.join("runs");
    let entries = std::fs::read_dir(&runs).map_err(|e| RallyError::io(&runs, e))?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    paths.sort();
    let mut records = Vec::with_capacity(paths.len());
    for p in paths {
        let bytes = std::fs::read(&p).map_err(|e| RallyError::io(&p, e))?;
        let r: RunRecord = serde_json::from_slice(&bytes).map_err(|e| RallyError::Output {
            path: p.clone(),
            message: format!("not a sweep record: {e}"),
        })?;
        records.push(r);
    }
    records.sort_by_key(|r| r.index);
    Ok(records)
}

/// Combines the records of several shard directories: one record per grid index (the same
/// index twice must be the same scenario), all from one sweep. With `allow_partial` false, every
/// index of the grid must be present.
pub fn merge_records(dirs: &[PathBuf], allow_partial: bool) -> Result<Vec<RunRecord>, RallyError> {
    let mut by_index: BTreeMap<usize, (RunRecord, PathBuf)> = BTreeMap::new();
    for d in dirs {
        for r in load_records(d)? {
            if let Some((first, from)) = by_index.values().next() {
                if first.sweep_hash != r.sweep_hash {
                    return Err(RallyError::Output {
                        path: d.clone(),
                        message: format!(
                            "records of sweep `{}` come from another version of the sweep file than those in {} (the grid's scenarios differ); run every shard of one version, or resume the edited sweep in every shard",
                            r.sweep,
                            from.display()
                        ),
                    });
                }
                if first.sweep != r.sweep || first.grid_size != r.grid_size || first.keys != r.keys
                {
                    return Err(RallyError::Output {
                        path: d.clone(),
                        message: format!(
                            "records of sweep `{}` ({} runs) cannot merge with `{}` ({} runs) from {}",
                            r.sweep, r.grid_size, first.sweep, first.grid_size, from.display()
                        ),
                    });
                }
            }
            if let Some((other, from)) = by_index.get(&r.index) {
                if other.scenario_hash != r.scenario_hash {
                    return Err(RallyError::Output {
                        path: d.clone(),
                        message: format!(
                            "run {} differs from the one in {} (a different scenario)",
                            r.id,
                            from.display()
                        ),
                    });
                }
                continue;
            }
            by_index.insert(r.index, (r, d.clone()));
        }
    }
    let mut per_dir: BTreeMap<&PathBuf, usize> = dirs.iter().map(|d| (d, 0)).collect();
    for (_, d) in by_index.values() {
        *per_dir.entry(d).or_default() += 1;
    }
    let holdings: Vec<String> = dirs
        .iter()
        .map(|d| format!("{}: {}", d.display(), per_dir.get(d).copied().unwrap_or(0)))
        .collect();
    let records: Vec<RunRecord> = by_index.into_values().map(|(r, _)| r).collect();
    if let Some(first) = records.first() {
        if !allow_partial && records.len() < first.grid_size {
            let have: std::collections::BTreeSet<usize> = records.iter().map(|r| r.index).collect();
            let missing: Vec<String> = (0..first.grid_size)
                .filter(|i| !have.contains(i))
                .take(10)
                .map(|i| format!("r{i:05}"))
                .collect();
            // No one directory is at fault: the message says what each one holds.
            return Err(RallyError::Merge(format!(
                "{} of the {} runs of sweep `{}` are missing (first: {}); runs per directory: {}; run the missing shards or pass --allow-partial",
                first.grid_size - records.len(),
                first.grid_size,
                first.sweep,
                missing.join(", "),
                holdings.join(", ")
            )));
        }
    }
    Ok(records)
}

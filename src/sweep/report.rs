//! A sweep's combined outputs: every run as CSV and JSON, a markdown table grouped by the swept
//! values, plots and `report.html`.

use super::file::yaml_scalar;
use super::record::RunRecord;
use crate::report::write_atomic;
use crate::RallyError;
use serde::Serialize;
use serde_yaml::Value;
use std::path::{Path, PathBuf};

/// z of a two-sided 95% interval.
const Z95: f64 = 1.959_963_984_540_054;

/// The figures of one group of runs (same swept values, all seeds).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupRow {
    /// The swept values.
    pub values: Vec<Value>,
    /// Runs in the group.
    pub runs: usize,
    /// Mean over runs of the mean position error, m.
    pub error_mean_m: f64,
    /// Standard deviation over runs of the mean position error, m.
    pub error_mean_sd_m: f64,
    /// Smallest and largest mean position error of a run, m.
    pub error_mean_range_m: [f64; 2],
    /// Mean over runs of the 95th-percentile position error, m.
    pub error_p95_m: f64,
    /// Mean lap time over runs that completed a lap, s.
    pub lap_mean_s: Option<f64>,
    /// Standard deviation of the runs' mean lap times, s.
    pub lap_sd_s: Option<f64>,
    /// Best lap of any run, s.
    pub best_lap_s: Option<f64>,
    /// Top speed of any run, m/s.
    pub top_speed_mps: f64,
    /// Largest body slip of any run, deg.
    pub max_body_slip_deg: f64,
    /// Runs that passed their assertions, over runs.
    pub pass_rate: f64,
    /// Runs with at least one crash, over runs.
    pub crash_rate: f64,
    /// Wilson 95% interval of the crash rate.
    pub crash_rate_ci: [f64; 2],
    /// Runs with a stall, over runs (counted apart from crashes).
    pub stall_rate: f64,
    /// Runs whose estimator failed to initialise or got lost.
    pub filter_failures: usize,
    /// Mean wall-clock ms of perception and estimation per measurement update.
    pub estimator_ms_per_update: f64,
    /// Mean real-time factor.
    pub real_time_factor: f64,
}

/// The Wilson score interval (95%) of `k` successes in `n` trials.
pub fn wilson(k: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let (n, p) = (n as f64, k as f64 / n as f64);
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / (1.0 + z2 / n);
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}

/// The mean (0 for no values).
pub(crate) fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// The sample standard deviation (0 for fewer than two values).
pub(crate) fn sd(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// Groups records by their swept values (in grid order) and aggregates each group.
pub fn aggregate(records: &[RunRecord]) -> Vec<GroupRow> {
    let mut groups: Vec<(Vec<Value>, Vec<&RunRecord>)> = Vec::new();
    let mut sorted: Vec<&RunRecord> = records.iter().collect();
    sorted.sort_by_key(|r| r.index);
    for r in sorted {
        match groups.iter_mut().find(|(v, _)| *v == r.values) {
            Some((_, g)) => g.push(r),
            None => groups.push((r.values.clone(), vec![r])),
        }
    }
    groups
        .into_iter()
        .map(|(values, g)| {
            let m = |f: fn(&RunRecord) -> f64| g.iter().map(|r| f(r)).collect::<Vec<f64>>();
            let err = m(|r| r.metrics.position_error_mean_m);
            let laps: Vec<f64> = g.iter().filter_map(|r| r.metrics.mean_lap_s).collect();
            let crashed = g.iter().filter(|r| r.metrics.crashes > 0).count();
            let stalled = g.iter().filter(|r| r.metrics.stalls > 0).count();
            GroupRow {
                values,
                runs: g.len(),
                error_mean_m: mean(&err),
                error_mean_sd_m: sd(&err),
                error_mean_range_m: [
                    err.iter().copied().fold(f64::INFINITY, f64::min),
                    err.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                ],
                error_p95_m: mean(&m(|r| r.metrics.position_error_p95_m)),
                lap_mean_s: (!laps.is_empty()).then(|| mean(&laps)),
                lap_sd_s: (!laps.is_empty()).then(|| sd(&laps)),
                best_lap_s: g
                    .iter()
                    .filter_map(|r| r.metrics.best_lap_s)
                    .reduce(f64::min),
                top_speed_mps: m(|r| r.metrics.top_speed_mps)
                    .into_iter()
                    .fold(0.0, f64::max),
                max_body_slip_deg: m(|r| r.metrics.max_body_slip_deg)
                    .into_iter()
                    .fold(0.0, f64::max),
                pass_rate: g.iter().filter(|r| r.metrics.passed).count() as f64 / g.len() as f64,
                crash_rate: crashed as f64 / g.len() as f64,
                crash_rate_ci: wilson(crashed, g.len()),
                stall_rate: stalled as f64 / g.len() as f64,
                filter_failures: g.iter().filter(|r| !r.metrics.estimator_tracked).count(),
                estimator_ms_per_update: mean(&m(|r| r.metrics.estimator_ms_per_update)),
                real_time_factor: mean(&m(|r| r.metrics.real_time_factor)),
            }
        })
        .collect()
}

fn output_error(path: &Path, e: impl ToString) -> RallyError {
    RallyError::Output {
        path: path.to_owned(),
        message: e.to_string(),
    }
}

/// The per-run CSV: id, swept values, seed and every metric.
pub fn runs_csv(records: &[RunRecord]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let keys = records.first().map(|r| r.keys.clone()).unwrap_or_default();
    let mut header = vec!["id".to_string()];
    header.extend(keys.iter().cloned());
    header.extend(
        [
            "seed",
            "passed",
            "laps_completed",
            "mean_lap_s",
            "best_lap_s",
            "crashes",
            "stalls",
            "position_error_mean_m",
            "position_error_p95_m",
            "position_error_max_m",
            "estimator_tracked",
            "top_speed_mps",
            "max_body_slip_deg",
            "estimator_ms_per_update",
            "real_time_factor",
            "sim_time_s",
        ]
        .map(String::from),
    );
    w.write_record(&header)?;
    for r in records {
        let m = &r.metrics;
        let opt = |v: Option<f64>| v.map(|x| format!("{x}")).unwrap_or_default();
        let mut row = vec![r.id.clone()];
        row.extend(r.values.iter().map(yaml_scalar));
        row.extend([
            r.seed.to_string(),
            m.passed.to_string(),
            m.laps_completed.to_string(),
            opt(m.mean_lap_s),
            opt(m.best_lap_s),
            m.crashes.to_string(),
            m.stalls.to_string(),
            m.position_error_mean_m.to_string(),
            m.position_error_p95_m.to_string(),
            m.position_error_max_m.to_string(),
            m.estimator_tracked.to_string(),
            m.top_speed_mps.to_string(),
            m.max_body_slip_deg.to_string(),
            m.estimator_ms_per_update.to_string(),
            m.real_time_factor.to_string(),
            m.sim_time_s.to_string(),
        ]);
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// The grouped table as text cells: the header (swept keys, then the figures) and one row per
/// group; `table_markdown` and the sweep's `report.html` both show it.
pub fn table_cells(keys: &[String], rows: &[GroupRow]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut header: Vec<String> = keys.to_vec();
    header.extend(
        [
            "runs",
            "error mean (m)",
            "sd",
            "error p95 (m)",
            "lap (s)",
            "best lap (s)",
            "top speed (m/s)",
            "max slip (deg)",
            "passed",
            "crash rate [95% CI]",
            "stall rate",
            "filter failures",
            "ms / update",
            "RTF",
        ]
        .map(String::from),
    );
    let body = rows
        .iter()
        .map(|r| {
            let mut row: Vec<String> = r.values.iter().map(yaml_scalar).collect();
            let lap = match (r.lap_mean_s, r.lap_sd_s) {
                (Some(m), Some(sd)) => format!("{m:.2} ± {sd:.2}"),
                _ => "-".into(),
            };
            row.extend([
                r.runs.to_string(),
                format!("{:.3}", r.error_mean_m),
                format!("{:.3}", r.error_mean_sd_m),
                format!("{:.3}", r.error_p95_m),
                lap,
                r.best_lap_s
                    .map(|b| format!("{b:.2}"))
                    .unwrap_or_else(|| "-".into()),
                format!("{:.1}", r.top_speed_mps),
                format!("{:.0}", r.max_body_slip_deg),
                format!("{:.2}", r.pass_rate),
                format!(
                    "{:.2} [{:.2}, {:.2}]",
                    r.crash_rate, r.crash_rate_ci[0], r.crash_rate_ci[1]
                ),
                format!("{:.2}", r.stall_rate),
                r.filter_failures.to_string(),
                format!("{:.2}", r.estimator_ms_per_update),
                format!("{:.2}", r.real_time_factor),
            ]);
            row
        })
        .collect();
    (header, body)
}

/// The grouped table in markdown.
pub fn table_markdown(keys: &[String], rows: &[GroupRow]) -> String {
    let (header, body) = table_cells(keys, rows);
    let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
    let mut s = line(&header);
    let align: Vec<String> = header
        .iter()
        .map(|h| {
            if h.starts_with("crash rate") {
                "---"
            } else {
                "---:"
            }
            .to_string()
        })
        .collect();
    s.push_str(&line(&align));
    for row in &body {
        s.push_str(&line(row));
    }
    s
}

/// Writes `results.csv`, `results.json`, `table.md`, the plots and `report.html` into `dir`;
/// returns the files.
pub fn write_reports(dir: &Path, records: &[RunRecord]) -> Result<Vec<PathBuf>, RallyError> {
    std::fs::create_dir_all(dir).map_err(|e| RallyError::io(dir, e))?;
    let mut written = Vec::new();
    let path = dir.join("results.csv");
    write_atomic(
        &path,
        &runs_csv(records).map_err(|e| output_error(&path, e))?,
    )?;
    written.push(path);
    let path = dir.join("results.json");
    let json = serde_json::to_vec_pretty(records).map_err(|e| output_error(&path, e))?;
    write_atomic(&path, &json)?;
    written.push(path);
    let keys = records.first().map(|r| r.keys.clone()).unwrap_or_default();
    let rows = aggregate(records);
    let path = dir.join("table.md");
    let name = records.first().map(|r| r.sweep.clone()).unwrap_or_default();
    let text = format!(
        "# Sweep `{name}`: {} runs\n\n{}",
        records.len(),
        table_markdown(&keys, &rows)
    );
    write_atomic(&path, text.as_bytes())?;
    written.push(path);
    let plots = super::plots::write_plots(dir, &keys, &rows)?;
    let svgs: Vec<(String, &[u8])> = plots
        .iter()
        .map(|(p, svg)| {
            let file = p.file_name().map(|f| f.to_string_lossy().into_owned());
            (file.unwrap_or_default(), svg.as_bytes())
        })
        .collect();
    let page = super::page::sweep_page(&name, &keys, &rows, records, &svgs, dir);
    written.extend(plots.iter().map(|(p, _)| p.clone()));
    let path = dir.join("report.html");
    write_atomic(&path, page.as_bytes())?;
    written.push(path);
    Ok(written)
}

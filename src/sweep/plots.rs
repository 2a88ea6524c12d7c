//! A sweep's plots (SVG): position error, estimator compute and crash rate against the first
//! swept field, one series per combination of the others.

use super::file::yaml_scalar;
use super::report::GroupRow;
use crate::report::write_atomic;
use crate::RallyError;
use plotters::coord::combinators::IntoLogRange;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// One point: x, the value, and the low and high ends of its bar.
type Point = (f64, f64, f64, f64);

/// The series to draw: label and points sorted by x.
fn series(
    rows: &[GroupRow],
    pick: impl Fn(&GroupRow) -> (f64, f64, f64),
) -> Vec<(String, Vec<Point>)> {
    let mut out: Vec<(String, Vec<Point>)> = Vec::new();
    for (k, r) in rows.iter().enumerate() {
        let x = r
            .values
            .first()
            .and_then(|v| v.as_f64())
            .unwrap_or(k as f64);
        let label = r.values[1..]
            .iter()
            .map(yaml_scalar)
            .collect::<Vec<_>>()
            .join(", ");
        let (y, lo, hi) = pick(r);
        match out.iter_mut().find(|(l, _)| *l == label) {
            Some((_, pts)) => pts.push((x, y, lo, hi)),
            None => out.push((label, vec![(x, y, lo, hi)])),
        }
    }
    for (_, pts) in &mut out {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

fn plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    data: &[(String, Vec<Point>)],
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 460)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let xs: Vec<f64> = data
            .iter()
            .flat_map(|(_, p)| p.iter().map(|q| q.0))
            .collect();
        let ys: Vec<f64> = data
            .iter()
            .flat_map(|(_, p)| p.iter().flat_map(|q| [q.1, q.2, q.3]))
            .collect();
        let (x0, x1) = (
            xs.iter().copied().fold(f64::INFINITY, f64::min),
            xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        let y1 = ys.iter().copied().fold(0.0f64, f64::max).max(1e-6) * 1.1;
        let log = x0 > 0.0 && x1 / x0 >= 10.0;
        let mut builder = ChartBuilder::on(&root);
        builder
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(64);
        if log {
            let chart = builder
                .build_cartesian_2d((x0 * 0.8..x1 * 1.25).log_scale(), 0.0..y1)
                .map_err(|e| e.to_string())?;
            draw_series(chart, x_label, y_label, data)?;
        } else {
            let pad = ((x1 - x0) * 0.05).max(0.5);
            let chart = builder
                .build_cartesian_2d(x0 - pad..x1 + pad, 0.0..y1)
                .map_err(|e| e.to_string())?;
            draw_series(chart, x_label, y_label, data)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// Draws the mesh, each series as a line with points and bars, and the legend.
fn draw_series<'a, X>(
    mut chart: ChartContext<
        'a,
        SVGBackend<'a>,
        Cartesian2d<X, plotters::coord::types::RangedCoordf64>,
    >,
    x_label: &str,
    y_label: &str,
    data: &[(String, Vec<Point>)],
) -> Result<(), String>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(err)?;
    for (k, (label, pts)) in data.iter().enumerate() {
        let c = COLOURS[k % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|p| (p.0, p.1)),
                c.stroke_width(2),
            ))
            .map_err(err)?
            .label(if label.is_empty() { "all" } else { label })
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        chart
            .draw_series(pts.iter().map(|p| Circle::new((p.0, p.1), 4, c.filled())))
            .map_err(err)?;
        chart
            .draw_series(
                pts.iter()
                    .map(|p| PathElement::new(vec![(p.0, p.2), (p.0, p.3)], c.stroke_width(1))),
            )
            .map_err(err)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE)
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    Ok(())
}

/// Writes `error.svg`, `compute.svg` and `crash_rate.svg` into `dir`; returns each file with
/// its SVG text.
pub fn write_plots(
    dir: &Path,
    keys: &[String],
    rows: &[GroupRow],
) -> Result<Vec<(PathBuf, String)>, RallyError> {
    if rows.is_empty() {
        return Ok(Vec::new());
    }
    let x = keys.first().cloned().unwrap_or_default();
    let plots = [
        (
            "error.svg",
            "Position error (mean over seeds; bar: best to worst run)",
            "mean position error (m)",
            series(rows, |r| {
                (
                    r.error_mean_m,
                    r.error_mean_range_m[0],
                    r.error_mean_range_m[1],
                )
            }),
        ),
        (
            "compute.svg",
            "Estimator compute per measurement update",
            "ms per update",
            series(rows, |r| {
                (
                    r.estimator_ms_per_update,
                    r.estimator_ms_per_update,
                    r.estimator_ms_per_update,
                )
            }),
        ),
        (
            "crash_rate.svg",
            "Crash rate (bar: Wilson 95% interval)",
            "runs with a crash",
            series(rows, |r| {
                (r.crash_rate, r.crash_rate_ci[0], r.crash_rate_ci[1])
            }),
        ),
    ];
    let mut written = Vec::new();
    for (file, title, y, data) in plots {
        let path = dir.join(file);
        let svg = plot(title, &x, y, &data).map_err(|message| RallyError::Output {
            path: path.clone(),
            message,
        })?;
        write_atomic(&path, svg.as_bytes())?;
        written.push((path, svg));
    }
    Ok(written)
}

//! A sweep's `report.html`: the grouped table (as `table.md` has it), the plots, and every run
//! with its swept values, seed, verdict and failed assertions.

use super::file::yaml_scalar;
use super::record::RunRecord;
use super::report::{table_cells, GroupRow};
use crate::report::html::{num, Cell, Page};
use std::path::Path;

/// The page of sweep `name`: its grouped `rows` over the swept `keys`, the `records` of its
/// runs, and its SVG `plots` (file name, bytes) embedded; the files it links are those of
/// `dir` (the sweep's directory, where the page goes) that are there.
pub fn sweep_page(
    name: &str,
    keys: &[String],
    rows: &[GroupRow],
    records: &[RunRecord],
    plots: &[(String, &[u8])],
    dir: &Path,
) -> String {
    let mut page = Page::new(&format!("Sweep {name}"));
    let failed = records.iter().filter(|r| !r.metrics.passed).count();
    page.subtitle(
        &format!(
            "{} runs over {}; {failed} failed their assertions (failing runs are data in a sweep)",
            records.len(),
            if keys.is_empty() {
                "no field".to_string()
            } else {
                keys.join(", ")
            }
        ),
        None,
    );
    page.heading("Grouped by the swept values");
    let (header, body) = table_cells(keys, rows);
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let body: Vec<Vec<Cell>> = body
        .into_iter()
        .map(|r| r.into_iter().map(Cell::Num).collect())
        .collect();
    page.table(&header, &body);
    if !plots.is_empty() {
        page.heading("Plots");
        for (file, svg) in plots {
            page.image(file, file, "image/svg+xml", svg);
        }
    }
    page.heading("Runs");
    let mut sorted: Vec<&RunRecord> = records.iter().collect();
    sorted.sort_by_key(|r| r.index);
    let mut header: Vec<&str> = vec!["run"];
    header.extend(keys.iter().map(String::as_str));
    header.extend([
        "seed",
        "verdict",
        "laps",
        "mean lap (s)",
        "crashes",
        "error mean (m)",
        "failed assertions",
    ]);
    let body: Vec<Vec<Cell>> = sorted
        .iter()
        .map(|r| {
            let m = &r.metrics;
            let mut row = vec![Cell::text(r.id.clone())];
            row.extend(r.values.iter().map(|v| Cell::num(yaml_scalar(v))));
            row.extend([
                Cell::num(r.seed.to_string()),
                Cell::Verdict(m.passed),
                Cell::num(m.laps_completed.to_string()),
                Cell::num(num(m.mean_lap_s, 2)),
                Cell::num(m.crashes.to_string()),
                Cell::num(format!("{:.3}", m.position_error_mean_m)),
                Cell::text(if m.failed.is_empty() {
                    "-".into()
                } else {
                    m.failed.join("; ")
                }),
            ]);
            row
        })
        .collect();
    page.table(&header, &body);
    let files: Vec<(String, String)> = ["table.md", "results.csv", "results.json"]
        .iter()
        .filter(|f| dir.join(f).is_file())
        .map(|f| (f.to_string(), f.to_string()))
        .collect();
    page.links("Files", &files);
    page.finish()
}

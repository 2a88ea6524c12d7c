//! A suite's `report.html`: one row per run with its outcome, figures and failed assertions,
//! linked to the run's own `report.html`, and each scenario's over-seeds assertions.

use super::run_suite::{run_dir, SuiteReport};
use crate::report::html::{num, serde_name, Cell, Page};
use std::path::Path;

/// The page of `report`, whose runs were written under `out` (the links point only to pages
/// that are there, relative to `out`, where the page goes).
pub fn report_html(report: &SuiteReport, out: &Path) -> String {
    let mut page = Page::new(&format!("Suite {}", report.suite));
    let runs: usize = report.scenarios.iter().map(|s| s.runs.len()).sum();
    let failed = report.scenarios.iter().filter(|s| !s.passed).count();
    page.subtitle(
        &format!(
            "{} scenarios, {runs} runs; {failed} scenarios failed",
            report.scenarios.len()
        ),
        Some(report.passed),
    );
    page.heading("Runs");
    let mut rows = Vec::new();
    for sc in &report.scenarios {
        for r in &sc.runs {
            let rel = run_dir(&sc.scenario, sc.runs.len(), r.seed).join("report.html");
            let rel = rel.to_string_lossy().replace('\\', "/");
            let name = Cell::text(sc.scenario.clone());
            let link = if out.join(&rel).is_file() {
                Cell::Link {
                    href: rel,
                    text: "report".into(),
                }
            } else {
                Cell::text("-")
            };
            let laps: Vec<String> = r.lap_times_s.iter().map(|t| format!("{t:.2}")).collect();
            rows.push(vec![
                name,
                Cell::num(r.seed.to_string()),
                Cell::Verdict(r.passed),
                Cell::num(r.laps_completed.to_string()),
                Cell::num(if laps.is_empty() {
                    "-".into()
                } else {
                    laps.join(", ")
                }),
                Cell::num(r.crashes.to_string()),
                Cell::num(format!("{:.3}", r.position_error_mean_m)),
                Cell::num(format!("{:.3}", r.position_error_p95_m)),
                Cell::text(serde_name(&r.estimator_outcome)),
                Cell::text(if r.failed.is_empty() {
                    "-".into()
                } else {
                    r.failed.join("; ")
                }),
                link,
            ]);
        }
    }
    page.table(
        &[
            "scenario",
            "seed",
            "verdict",
            "laps",
            "lap times (s)",
            "crashes",
            "error mean (m)",
            "error p95 (m)",
            "estimator",
            "failed assertions",
            "page",
        ],
        &rows,
    );
    page.heading("Over seeds");
    let mut rows = Vec::new();
    for sc in &report.scenarios {
        let st = &sc.stats;
        rows.push(vec![
            Cell::text(sc.scenario.clone()),
            Cell::Verdict(sc.passed),
            Cell::num(st.runs.to_string()),
            Cell::num(num(st.lap_time_mean_s, 2)),
            Cell::num(num(st.lap_time_p90_s, 2)),
            Cell::num(format!(
                "{:.2} [{:.2}, {:.2}]",
                st.crash_rate, st.crash_rate_ci[0], st.crash_rate_ci[1]
            )),
            Cell::num(format!("{:.3}", sc.position_error_mean_m)),
            Cell::num(sc.lost_runs.to_string()),
        ]);
    }
    page.table(
        &[
            "scenario",
            "verdict",
            "runs",
            "lap mean (s)",
            "lap p90 (s)",
            "crash rate [95% CI]",
            "error mean (m)",
            "estimator lost",
        ],
        &rows,
    );
    let rows: Vec<Vec<Cell>> = report
        .scenarios
        .iter()
        .flat_map(|sc| {
            sc.assertions.iter().map(|a| {
                vec![
                    Cell::text(sc.scenario.clone()),
                    Cell::text(a.name.clone()),
                    Cell::text(a.bound.clone()),
                    Cell::num(num(a.measured, 3)),
                    Cell::Verdict(a.passed),
                ]
            })
        })
        .collect();
    if !rows.is_empty() {
        page.heading("Assertions over seeds");
        page.table(
            &["scenario", "assertion", "bound", "measured", "verdict"],
            &rows,
        );
    }
    let files: Vec<(String, String)> = ["report.md", "junit.xml", "suite.json"]
        .iter()
        .filter(|f| out.join(f).is_file())
        .map(|f| (f.to_string(), f.to_string()))
        .collect();
    page.links("Files", &files);
    page.finish()
}

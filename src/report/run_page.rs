//! A run's `report.html`: the summary's figures, each assertion with its measured value, the
//! crash and fault events, the plots and the contact sheet of saved frames, in one page.

use super::html::{num, serde_name, Cell, Page};
use super::Summary;

/// A picture the page embeds: the file it also is beside the page, a caption, its PNG bytes.
#[derive(Debug, Clone, Copy)]
pub struct PageImage<'a> {
    /// The file's name in the run's directory (`trajectory.png`).
    pub file: &'a str,
    /// What it shows.
    pub caption: &'a str,
    /// The PNG.
    pub png: &'a [u8],
}

fn stats_row(name: &str, unit: &str, s: &crate::scoring_errors::Stats) -> Vec<Cell> {
    vec![
        Cell::text(format!("{name} ({unit})")),
        Cell::num(format!("{:.3}", s.mean)),
        Cell::num(format!("{:.3}", s.p95)),
        Cell::num(format!("{:.3}", s.max)),
    ]
}

/// The page of a run: `summary` (the same figures as `summary.json`), the `images` embedded,
/// and links to the run's other files (`files`: names in its directory).
pub fn run_page(summary: &Summary, images: &[PageImage<'_>], files: &[&str]) -> String {
    let s = summary;
    let mut page = Page::new(&format!("Run {}", s.scenario));
    page.subtitle(
        &format!(
            "track {}, {}, seed {}; {}; estimation {}, estimator {}",
            s.track,
            serde_name(&s.direction),
            s.seed,
            serde_name(&s.outcome),
            serde_name(&s.estimation),
            serde_name(&s.estimator_outcome)
        ),
        Some(s.passed),
    );
    page.heading("Assertions");
    let rows: Vec<Vec<Cell>> = s
        .assertions
        .iter()
        .map(|a| {
            vec![
                Cell::text(a.name.clone()),
                Cell::text(a.bound.clone()),
                Cell::num(num(a.measured, 3)),
                Cell::Verdict(a.passed),
            ]
        })
        .collect();
    page.table(&["assertion", "bound", "measured", "verdict"], &rows);
    page.heading("Summary");
    let laps: Vec<String> = s.lap_times_s.iter().map(|t| format!("{t:.3}")).collect();
    page.facts(&[
        ("laps completed", s.laps_completed.to_string()),
        (
            "lap times (s)",
            if laps.is_empty() {
                "-".into()
            } else {
                laps.join(", ")
            },
        ),
        ("best lap (s)", num(s.best_lap_s, 3)),
        ("mean lap (s)", num(s.mean_lap_s, 3)),
        ("crashes", s.crashes.len().to_string()),
        ("top speed (m/s)", format!("{:.2}", s.top_speed_mps)),
        ("mean speed (m/s)", format!("{:.2}", s.mean_speed_mps)),
        (
            "largest body slip (deg)",
            format!("{:.1}", s.max_body_slip_deg),
        ),
        ("progress (m)", format!("{:.1}", s.progress_m)),
        ("simulated time (s)", format!("{:.2}", s.sim_time_s)),
        (
            "estimator converged at (s)",
            num(s.estimator_converged_s, 2),
        ),
        ("camera frames", s.camera_frames.to_string()),
    ]);
    page.table(
        &["estimator error", "mean", "p95", "max"],
        &[
            stats_row("position", "m", &s.position_error_m),
            stats_row("heading", "deg", &s.heading_error_deg),
        ],
    );
    page.heading("Crashes");
    if s.crashes.is_empty() {
        page.paragraph("No crash.");
    } else {
        let rows: Vec<Vec<Cell>> = s
            .crashes
            .iter()
            .enumerate()
            .map(|(k, c)| {
                vec![
                    Cell::num((k + 1).to_string()),
                    Cell::text(serde_name(&c.kind)),
                    Cell::num(format!("{:.2}", c.time_s)),
                    Cell::num(format!("{:.1}", c.s_m)),
                    Cell::num(format!("{:.2}", c.lateral_m)),
                    Cell::num(format!("{:.2}, {:.2}", c.x_m, c.y_m)),
                    Cell::num(format!("{:.2}", c.speed_mps)),
                ]
            })
            .collect();
        page.table(
            &[
                "#",
                "kind",
                "time (s)",
                "progress s (m)",
                "lateral (m)",
                "x, y (m)",
                "speed (m/s)",
            ],
            &rows,
        );
    }
    page.heading("Faults");
    if s.faults.is_empty() {
        page.paragraph("No fault scripted.");
    } else {
        let rows: Vec<Vec<Cell>> = s
            .faults
            .iter()
            .map(|f| {
                vec![
                    Cell::text(f.name.clone()),
                    Cell::num(format!("{:.2}", f.start_s)),
                    Cell::num(num(f.end_s, 2)),
                    Cell::num(num(f.recovered_after_s, 2)),
                ]
            })
            .collect();
        page.table(
            &["fault", "start (s)", "end (s)", "recovered after (s)"],
            &rows,
        );
    }
    if !images.is_empty() {
        page.heading("Plots");
        for im in images {
            page.image(im.file, im.caption, "image/png", im.png);
        }
    }
    page.heading("Compute (wall clock: varies from run to run)");
    let c = &s.compute;
    let mut facts = vec![
        ("real-time factor", format!("{:.2}", c.real_time_factor)),
        ("wall time (s)", format!("{:.2}", c.wall_s)),
        ("threads", c.threads.to_string()),
        ("pipelined", c.pipelined.to_string()),
    ];
    if let Some(a) = &c.camera_adapter {
        facts.push(("camera adapter", a.clone()));
    }
    page.facts(&facts);
    let rows: Vec<Vec<Cell>> = c
        .stage_ms
        .iter()
        .map(|(stage, ms)| {
            vec![
                Cell::text(serde_name(stage)),
                Cell::num(format!("{ms:.3}")),
                Cell::num(c.stage_calls.get(stage).copied().unwrap_or(0).to_string()),
            ]
        })
        .collect();
    page.table(&["stage", "ms per call", "calls"], &rows);
    let links: Vec<(String, String)> = files
        .iter()
        .map(|f| (f.to_string(), f.to_string()))
        .collect();
    page.links("Files", &links);
    page.finish()
}

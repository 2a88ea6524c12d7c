//! The pictures and pages a person reads:
//! - the PNG plots are the same bytes every time and carry text (title, tick labels, the colour
//!   bar's m/s scale) in the bundled font;
//! - a run's report.html shows each assertion with its measured value, embeds the plots it
//!   wrote, and escapes what it shows;
//! - a suite's and a sweep's report.html link the files and pages that exist, and only those.
use crate::common;

use image::RgbImage;
use rally::report::{draw_error_plot, draw_track, draw_trajectory, run_page, write_run, Summary};
use rally::scenario::Scenario;
use std::path::{Path, PathBuf};

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rally-pages-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The particle filter on oracle perception for a few seconds on the oval, plots on.
fn short_run() -> Scenario {
    let text = "extends: oval-6ms-pf-oracle.yaml\nlaps: null\nduration_s: 5.0\noutput: { plot: true, trace: true }\nassert:\n  max_position_error_mean_m: 0.75\n  max_crashes: 0\n";
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/pages-test.yaml");
    Scenario::from_yaml_str(text, &path).unwrap()
}

/// Pixels in `x0..x1` x `y0..y1` darker than mid-grey (text and lines are black).
fn dark_pixels(img: &RgbImage, xs: std::ops::Range<u32>, ys: std::ops::Range<u32>) -> usize {
    let mut n = 0;
    for y in ys {
        for x in xs.clone() {
            if img.get_pixel(x, y).0.iter().all(|&c| c < 100) {
                n += 1;
            }
        }
    }
    n
}

/// `page`'s part before the wall-clock section, which differs from run to run.
fn deterministic_part(page: &str) -> &str {
    &page[..page.find("<h2>Compute").expect("a compute section")]
}

#[test]
fn the_track_picture_is_the_same_bytes_every_time_and_has_a_title_and_tick_labels() {
    let track =
        tracks::Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/gtarf.yaml")).unwrap();
    let (a, b) = (draw_track(&track), draw_track(&track));
    assert_eq!(a.png_bytes(), b.png_bytes());
    let img = &a.image;
    let (w, h) = img.dimensions();
    // The title band (its top 30 px) and the y axis' tick labels (the left 50 px, beside the
    // axes) hold text; without a font both would be blank.
    assert!(dark_pixels(img, 0..w, 0..30) > 200, "no title");
    assert!(
        dark_pixels(img, 0..50, 60..h - 60) > 200,
        "no y tick labels"
    );
    assert!(
        dark_pixels(img, 60..w - 30, h - 40..h) > 200,
        "no x tick labels"
    );
}

#[test]
fn a_run_writes_deterministic_plots_and_a_page_with_every_assertion_measured() {
    let scenario = short_run();
    let dirs = [fresh("run-a"), fresh("run-b")];
    let mut pages = Vec::new();
    for dir in &dirs {
        let result = common::run(&scenario);
        let summary = Summary::new(&scenario, &result);
        let written = write_run(dir, &scenario, &result, &summary).unwrap();
        assert!(written.iter().any(|p| p.ends_with("report.html")));
        // The pictures the page is made of, drawn again from the same run, are the same bytes.
        let again = draw_trajectory(&scenario.track, &result.trace, &summary).png_bytes();
        assert_eq!(std::fs::read(dir.join("trajectory.png")).unwrap(), again);
        let again = draw_error_plot(&scenario.track, &result.trace, &result.errors.samples);
        assert_eq!(
            std::fs::read(dir.join("position_error.png")).unwrap(),
            again.png_bytes()
        );
        // The colour bar's labels (m/s) in the right-most columns, the error plot's legend.
        let img = draw_trajectory(&scenario.track, &result.trace, &summary).image;
        let (w, h) = img.dimensions();
        assert!(
            dark_pixels(&img, w - 70..w, 60..h - 60) > 100,
            "no speed scale"
        );
        let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
        assert!(summary.assertions.len() >= 3);
        for a in &summary.assertions {
            let measured = format!("{:.3}", a.measured.unwrap());
            let row = format!(
                "<td>{}</td><td>{}</td><td class=\"num\">{measured}</td>",
                a.name,
                a.bound.replace('<', "&lt;").replace('>', "&gt;")
            );
            assert!(page.contains(&row), "{row} missing");
        }
        assert!(page.contains(&format!("{:.3}", summary.position_error_m.p95)));
        // Both plots embedded, byte for byte the files beside the page.
        for file in ["trajectory.png", "position_error.png"] {
            let bytes = std::fs::read(dir.join(file)).unwrap();
            let uri = rally::report::html::data_uri("image/png", &bytes);
            assert!(
                page.contains(&format!("<img alt=\"{file}\" src=\"{uri}\">")),
                "{file} not embedded"
            );
        }
        // No contact sheet: the scenario saves no frames.
        assert!(!page.contains("frames.png"));
        pages.push(page);
    }
    assert_eq!(deterministic_part(&pages[0]), deterministic_part(&pages[1]));
    for f in ["trajectory.png", "position_error.png"] {
        assert_eq!(
            std::fs::read(dirs[0].join(f)).unwrap(),
            std::fs::read(dirs[1].join(f)).unwrap()
        );
    }
}

#[test]
fn a_run_page_escapes_what_it_shows() {
    let scenario = short_run();
    let result = common::run(&scenario);
    let mut summary = Summary::new(&scenario, &result);
    summary.scenario = "<script>alert(1)</script> & co".into();
    summary.assertions[0].name = "<b>bold</b>".into();
    let page = run_page(&summary, &[], &["summary.json"]);
    assert!(page.contains("<title>Run &lt;script&gt;alert(1)&lt;/script&gt; &amp; co</title>"));
    assert!(page.contains("<td>&lt;b&gt;bold&lt;/b&gt;</td>"));
    assert!(!page.contains("<script>") && !page.contains("<b>"));
}

fn write_scenario(dir: &Path, name: &str, extra: &str) {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/oval-6ms-truth.yaml");
    std::fs::write(
        dir.join(format!("{name}.yaml")),
        format!(
            "extends: {}\nlaps: null\nduration_s: 2.0\noutput: {{ plot: false, trace: false }}\n{extra}",
            base.display()
        ),
    )
    .unwrap();
}

#[test]
fn a_suite_page_links_the_run_pages_that_exist() {
    let d = fresh("suite");
    let (suite, out) = (d.join("suite"), d.join("out"));
    std::fs::create_dir_all(&suite).unwrap();
    write_scenario(&suite, "one", "");
    write_scenario(&suite, "two", "seeds: 2\n");
    let report = rally::suite::run_suite(&suite, &out, 2, &|_| {}, &|| {}).unwrap();
    let page = rally::suite::report_html(&report, &out);
    for link in [
        "one/report.html",
        "two/seed-1/report.html",
        "two/seed-2/report.html",
    ] {
        assert!(out.join(link).is_file(), "{link} not written");
        assert!(page.contains(&format!("<a href=\"{link}\">")), "{link}");
    }
    // A page that is not there is not linked; nor are the suite's files before they exist.
    std::fs::remove_file(out.join("two/seed-2/report.html")).unwrap();
    let page = rally::suite::report_html(&report, &out);
    assert!(!page.contains("two/seed-2/report.html"));
    assert!(page.contains("<a href=\"two/seed-1/report.html\">"));
    assert!(!page.contains("junit.xml"));
    std::fs::write(out.join("junit.xml"), "<testsuites/>").unwrap();
    let page = rally::suite::report_html(&report, &out);
    assert!(page.contains("<a href=\"junit.xml\">junit.xml</a>"));
}

fn record(index: usize, particles: &str, error: f64, passed: bool) -> rally::sweep::RunRecord {
    serde_json::from_value(serde_json::json!({
        "sweep": "pages<test>",
        "index": index,
        "id": format!("r{index:05}"),
        "grid_size": 2,
        "keys": ["estimation.particle_filter.particles"],
        "values": [particles],
        "seed": 1,
        "scenario_hash": "0",
        "metrics": {
            "passed": passed,
            "failed": if passed { vec![] } else { vec!["max_crashes: measured 1.000 (bound <= 0)".to_string()] },
            "laps_completed": 1,
            "mean_lap_s": 12.5,
            "best_lap_s": 12.5,
            "crashes": if passed { 0 } else { 1 },
            "position_error_mean_m": error,
            "position_error_p95_m": 2.0 * error,
            "position_error_max_m": 3.0 * error,
            "estimator_tracked": true,
            "top_speed_mps": 6.0,
            "estimator_ms_per_update": 1.0,
            "real_time_factor": 3.0,
            "sim_time_s": 12.5
        },
        "summary": {}
    }))
    .unwrap()
}

#[test]
fn a_sweep_page_has_the_table_the_plots_and_the_files_that_exist() {
    let dir = fresh("sweep");
    let records = vec![
        record(0, "100", 0.25, true),
        record(1, "<400>", 0.125, false),
    ];
    let written = rally::sweep::write_reports(&dir, &records).unwrap();
    assert!(written.iter().any(|p| p.ends_with("report.html")));
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(page.contains("<title>Sweep pages&lt;test&gt;</title>"));
    assert!(page.contains("<td class=\"num\">&lt;400&gt;</td>") && !page.contains("<400>"));
    // The grouped table as table.md has it: each group's mean error.
    let table = std::fs::read_to_string(dir.join("table.md")).unwrap();
    for cell in ["0.250", "0.125"] {
        assert!(table.contains(&format!("| {cell} |")));
        assert!(
            page.contains(&format!("<td class=\"num\">{cell}</td>")),
            "{cell}"
        );
    }
    assert!(page.contains("max_crashes: measured 1.000 (bound &lt;= 0)"));
    for svg in ["error.svg", "compute.svg", "crash_rate.svg"] {
        let bytes = std::fs::read(dir.join(svg)).unwrap();
        let uri = rally::report::html::data_uri("image/svg+xml", &bytes);
        assert!(
            page.contains(&format!("<img alt=\"{svg}\" src=\"{uri}\">")),
            "{svg}"
        );
    }
    for f in ["table.md", "results.csv", "results.json"] {
        assert!(page.contains(&format!("<a href=\"{f}\">")), "{f}");
    }
    // In a directory without those files the page links none of them.
    let (keys, rows) = (records[0].keys.clone(), rally::sweep::aggregate(&records));
    let bare = rally::sweep::sweep_page("x", &keys, &rows, &records, &[], &fresh("bare"));
    assert!(!bare.contains("<a href="));
}

//! The finding table of the fault library: every fault scenario run on each perception source
//! (oracle, ED-S, ED-R-S, ED-R-S with the image guard), one verdict per cell.

use crate::report::Summary;
use crate::runner::Outcome;
use crate::scenario::Scenario;
use crate::scoring_errors::EstimatorOutcome;
use crate::RallyError;
use std::path::{Path, PathBuf};

/// A perception source the table runs every fault on: a name and the YAML laid over the fault
/// scenario (under its `estimation:`).
#[derive(Debug, Clone)]
pub struct Source {
    /// Column heading.
    pub name: &'static str,
    /// What it sets under `estimation:` (empty: the file as written, oracle perception).
    pub estimation: String,
}

/// The sources of the table, the networks found in `models` (the repository's `models/`).
pub fn sources(models: &Path) -> Vec<Source> {
    let onnx = |file: &str, guard: bool| {
        format!(
            "{{ perception: {{ mode: onnx, onnx: {{ model: {} }} }}, image_guard: {{ enabled: {guard} }} }}",
            models.join(file).display()
        )
    };
    vec![
        Source {
            name: "oracle",
            estimation: String::new(),
        },
        Source {
            name: "ED-S",
            estimation: onnx("ed-s.onnx", false),
        },
        Source {
            name: "ED-R-S",
            estimation: onnx("ed-r-s.onnx", false),
        },
        Source {
            name: "ED-R-S + guard",
            estimation: onnx("ed-r-s.onnx", true),
        },
    ]
}

/// One cell: how the fault went on one source (one seed).
#[derive(Debug, Clone)]
pub struct Cell {
    /// pass, crash, lost, timed out, or fail (an assertion).
    pub verdict: String,
    /// Largest position error, m.
    pub error_max_m: f64,
    /// Slowest recovery after a fault ended, s (None: nothing recovered, or no fault ended).
    pub recovery_s: Option<f64>,
}

impl Cell {
    fn of(summary: &Summary) -> Cell {
        let verdict = if summary.passed {
            "pass"
        } else if !summary.crashes.is_empty() {
            "crash"
        } else if summary.estimator_outcome != EstimatorOutcome::Tracked {
            "lost"
        } else if summary.outcome == Outcome::TimedOut {
            "timed out"
        } else {
            "fail"
        };
        Cell {
            verdict: verdict.into(),
            error_max_m: summary.position_error_m.max,
            recovery_s: summary
                .faults
                .iter()
                .filter_map(|f| f.recovered_after_s)
                .reduce(f64::max),
        }
    }
}

/// Runs every file of `faults` on every source, `jobs` runs at a time; rows in file order.
pub fn run(
    faults: &[PathBuf],
    sources: &[Source],
    jobs: usize,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<(String, Vec<Cell>)>, RallyError> {
    let cells = faults.len() * sources.len();
    let results = crate::jobs::run_parallel(cells, jobs, |i| {
        let (file, source) = (&faults[i / sources.len()], &sources[i % sources.len()]);
        let absolute = std::fs::canonicalize(file).map_err(|e| RallyError::io(file, e))?;
        let mut text = format!(
            "extends: {}\noutput: {{ trace: false, plot: false, save_frames: false }}\n",
            absolute.display()
        );
        if !source.estimation.is_empty() {
            text.push_str(&format!("estimation: {}\n", source.estimation));
        }
        // Read as a file beside the fault's (a scenario may not extend itself).
        let beside = absolute.with_file_name("fault-table.yaml");
        let scenario = Scenario::from_yaml_str(&text, &beside)?;
        let result = crate::runner::ClosedLoop::new(&scenario)?
            .sharing_the_machine(jobs)
            .run(|_, _| {})?;
        done();
        Ok(Cell::of(&Summary::new(&scenario, &result)))
    })?;
    Ok(faults
        .iter()
        .zip(results.chunks(sources.len()))
        .map(|(f, row)| {
            let stem = f
                .file_stem()
                .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
            (stem, row.to_vec())
        })
        .collect())
}

/// The table in markdown: a row per fault, a column per source; each cell the verdict, the
/// largest position error and the slowest recovery.
pub fn markdown(rows: &[(String, Vec<Cell>)], sources: &[Source], command: &str) -> String {
    let mut s = format!(
        "Produced by `{command}` (one seed each, the file's): verdict, largest position error, slowest recovery after a fault ended.\n\n| fault |"
    );
    for src in sources {
        s.push_str(&format!(" {} |", src.name));
    }
    s.push_str("\n| --- |");
    for _ in sources {
        s.push_str(" --- |");
    }
    s.push('\n');
    for (name, cells) in rows {
        s.push_str(&format!("| `{name}` |"));
        for c in cells {
            let rec = c
                .recovery_s
                .map_or_else(|| "-".to_string(), |r| format!("{r:.1} s"));
            s.push_str(&format!(" {}, {:.2} m, {rec} |", c.verdict, c.error_max_m));
        }
        s.push('\n');
    }
    s
}

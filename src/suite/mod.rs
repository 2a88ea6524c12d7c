//! Repetitions over seeds, suites of scenarios, and baselines that catch regressions.

mod baseline;
mod junit;
mod page;
mod repeat;
mod run_suite;

pub use baseline::{check_against, Baseline, BaselineEntry, CheckRow, Verdict};
pub use junit::junit_xml;
pub use page::report_html;
pub use repeat::{record_path, run_seeds, RunBrief, ScenarioReport, SeedRun};
pub use run_suite::{find_scenarios, report_markdown, run_dir, run_suite, SuiteReport};

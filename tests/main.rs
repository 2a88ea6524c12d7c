//! The integration tests, one binary: every file of tests/ is a module here, so that the build
//! links one test executable instead of one a file, and the test harness runs any two tests at
//! once across files (a file with one long test no longer leaves a core idle).
//!
//! Run one file's tests with its module name as the filter, for example
//! `cargo test --release --test integration vision_loop`.

mod bad_input;
mod camera_loop;
mod cli_errors;
mod closed_loop;
mod common;
mod dataset;
mod faults;
mod fuzz_loaders;
mod identify_cli;
mod particle_filter_loop;
mod planning_models;
mod readme_recipes;
mod record_replay;
mod report_pages;
mod scenario_errors;
mod scoring;
mod standstill_recovery;
mod suite;
mod sweep;
mod vision_loop;

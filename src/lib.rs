//! rally: a simulation-in-the-loop test harness for vision-based aggressive driving.
//!
//! This package owns what sees both the simulator and the stack: the scenario schema, the
//! closed-loop runner and its clock, scoring, reports and the `rally` command line.
#![deny(missing_docs)]

pub mod assertions;
pub mod dataset;
pub mod error;
pub mod fault_table;
pub mod faults;
pub mod identify;
pub mod jobs;
pub mod limits;
pub mod perception;
pub mod perception_eval;
pub mod planning_model;
pub mod record;
pub mod render;
pub mod report;
pub mod runner;
pub mod scenario;
pub mod scoring;
pub mod scoring_errors;
pub mod scoring_stall;
pub mod suite;
pub mod sweep;
pub mod sysid;

pub use error::RallyError;

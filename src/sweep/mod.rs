//! Parameter sweeps: a base scenario, a grid over any of its fields, times seeds; run in
//! parallel, resumable, shardable across machines, merged and reported as tables, plots and a
//! page.

mod file;
mod grid;
mod overrides;
mod page;
mod plots;
mod record;
mod report;
mod run;

pub use file::{yaml_scalar, Seeds, Sweep, SweepFile};
pub use grid::{GridPoint, Shard};
pub use overrides::set_field;
pub use page::sweep_page;
pub use record::{RunMetrics, RunRecord};
pub use report::{aggregate, table_cells, table_markdown, wilson, write_reports, GroupRow};
pub(crate) use report::{mean, sd};
pub use run::{load_records, merge_records, run_sweep, SweepProgress};

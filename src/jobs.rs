//! The thread pool that suites and sweeps run their runs in, one run per job.

use crate::RallyError;
use std::path::Path;

/// A pool of `jobs` threads (at least one); a failure to start it is reported against `out`,
/// the directory the runs were to write.
pub fn pool(jobs: usize, out: &Path) -> Result<rayon::ThreadPool, RallyError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| RallyError::Output {
            path: out.to_owned(),
            message: e.to_string(),
        })
}

//! Runs that share the machine: suites, sweeps and the seeds of `rally run`, `jobs` at a time.

use crate::RallyError;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// `work(i)` for every `i` in `0..n`, `jobs` at a time on plain threads; the results in index
/// order. After a failure no new item starts, and the error of the lowest failed index is
/// returned.
///
/// Plain threads, not a rayon pool: a run hands its parallel work to a pool of its own and
/// waits, and a rayon worker that waits runs other pending tasks of its pool meanwhile, so a
/// whole second run could start inside the first one's wait and stall it for the length of a
/// run.
pub fn run_parallel<R: Send>(
    n: usize,
    jobs: usize,
    work: impl Fn(usize) -> Result<R, RallyError> + Sync,
) -> Result<Vec<R>, RallyError> {
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let results: Mutex<Vec<Option<Result<R, RallyError>>>> =
        Mutex::new((0..n).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, n.max(1)) {
            scope.spawn(|| loop {
                if failed.load(Ordering::Relaxed) {
                    break;
                }
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    break;
                }
                let r = work(i);
                if r.is_err() {
                    failed.store(true, Ordering::Relaxed);
                }
                results.lock().expect("no thread panics holding it")[i] = Some(r);
            });
        }
    });
    let mut out = Vec::with_capacity(n);
    for r in results.into_inner().expect("the threads are done") {
        match r {
            Some(Ok(v)) => out.push(v),
            Some(Err(e)) => return Err(e),
            // Not started after a failure: its error is further on.
            None => continue,
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_in_index_order_for_any_job_count() {
        for jobs in [1, 2, 5] {
            let r = run_parallel(7, jobs, |i| Ok(i * i)).unwrap();
            assert_eq!(r, vec![0, 1, 4, 9, 16, 25, 36]);
        }
    }

    #[test]
    fn a_failure_is_returned() {
        let r = run_parallel(5, 2, |i| {
            if i == 3 {
                Err(RallyError::Merge(format!("item {i}")))
            } else {
                Ok(i)
            }
        });
        assert_eq!(r.unwrap_err().to_string(), "item 3");
    }
}

//! A stage of the loop whose output is due some simulated time after its input: its work runs
//! either at once on the loop's thread or on a thread of its own while the simulation advances.

use msgs::SimTime;
use std::collections::VecDeque;
use std::sync::mpsc::{channel, Receiver, Sender};
use std::thread::JoinHandle;

/// A stage's work: it turns each job into an output, in the order the jobs come. All the
/// state it needs lives in the task or comes in the job, so where it runs cannot change what it
/// computes.
pub trait Task: Send + 'static {
    /// One piece of work.
    type Job: Send + 'static;
    /// Its result.
    type Output: Send + 'static;
    /// Does one job.
    fn run(&mut self, job: Self::Job) -> Self::Output;
}

/// Where a stage's task runs.
enum Place<T: Task> {
    /// On the loop's thread, at submission; the outputs wait for their time.
    Inline { task: T, ready: VecDeque<T::Output> },
    /// On its own thread; the loop waits for an output only when it falls due.
    Thread {
        jobs: Option<Sender<T::Job>>,
        outputs: Receiver<T::Output>,
        handle: Option<JoinHandle<T>>,
    },
}

/// A stage whose outputs come out in submission order, each at the simulated time given when
/// its job went in. Inline or on a thread, the loop sees the same outputs at the same ticks.
pub struct PipelinedStage<T: Task> {
    place: Place<T>,
    /// Due times of the jobs submitted and not yet taken, oldest first.
    due: VecDeque<SimTime>,
}

impl<T: Task> PipelinedStage<T> {
    /// A stage running `task`, on a thread named `name` when `threaded`.
    pub fn new(task: T, threaded: bool, name: &str) -> Self {
        let place = if threaded {
            let (job_tx, job_rx) = channel::<T::Job>();
            let (out_tx, out_rx) = channel::<T::Output>();
            let handle = std::thread::Builder::new()
                .name(name.to_string())
                .spawn(move || {
                    let mut task = task;
                    // Ends when the loop drops its sender (the run is over) or stops listening.
                    while let Ok(job) = job_rx.recv() {
                        if out_tx.send(task.run(job)).is_err() {
                            break;
                        }
                    }
                    task
                })
                .expect("the operating system starts a thread");
            Place::Thread {
                jobs: Some(job_tx),
                outputs: out_rx,
                handle: Some(handle),
            }
        } else {
            Place::Inline {
                task,
                ready: VecDeque::new(),
            }
        };
        PipelinedStage {
            place,
            due: VecDeque::new(),
        }
    }

    /// Submits a job whose output is due at `due`. Due times are kept in submission order: an
    /// output never overtakes an earlier one (as a real pipeline's FIFO).
    pub fn submit(&mut self, due: SimTime, job: T::Job) {
        self.due.push_back(due);
        match &mut self.place {
            Place::Inline { task, ready } => ready.push_back(task.run(job)),
            Place::Thread { jobs, .. } => {
                // The thread lives as long as the stage; a send fails only if it panicked, and
                // then `take_due` reports it.
                if let Some(tx) = jobs {
                    let _ = tx.send(job);
                }
            }
        }
    }

    /// Every output due at or before `now`, oldest first (waiting for a thread's work if it is
    /// not done yet).
    pub fn take_due(&mut self, now: SimTime) -> Vec<T::Output> {
        let mut out = Vec::new();
        while self.due.front().is_some_and(|d| *d <= now) {
            self.due.pop_front();
            out.push(match &mut self.place {
                Place::Inline { ready, .. } => ready.pop_front().expect("one output per job"),
                Place::Thread { outputs, .. } => match outputs.recv() {
                    Ok(o) => o,
                    Err(_) => panic!("a pipelined stage's thread panicked"),
                },
            });
        }
        out
    }

    /// Jobs submitted whose outputs have not been taken.
    pub fn in_flight(&self) -> usize {
        self.due.len()
    }

    /// Ends the stage and gives its task back (after the jobs in flight are done).
    pub fn finish(self) -> T {
        match self.place {
            Place::Inline { task, .. } => task,
            Place::Thread {
                mut jobs,
                outputs,
                mut handle,
            } => {
                jobs.take();
                // Outputs nobody took are drained so the thread can finish its last send.
                drop(outputs);
                match handle.take().expect("joined once").join() {
                    Ok(task) => task,
                    Err(_) => panic!("a pipelined stage's thread panicked"),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A task with state: each output depends on every job before it.
    struct Sum(u64);
    impl Task for Sum {
        type Job = u64;
        type Output = u64;
        fn run(&mut self, job: u64) -> u64 {
            self.0 = self.0.wrapping_mul(31).wrapping_add(job);
            self.0
        }
    }

    fn drive(threaded: bool) -> Vec<(u64, Vec<u64>)> {
        let mut stage = PipelinedStage::new(Sum(1), threaded, "test");
        let mut seen = Vec::new();
        for tick in 0..100u64 {
            if tick % 3 == 0 {
                // Due 7 ticks later, then 2 ticks later: a shorter latency waits its turn.
                let lag = if tick < 50 { 7 } else { 2 };
                stage.submit(SimTime(tick + lag), tick);
            }
            let out = stage.take_due(SimTime(tick));
            if !out.is_empty() {
                seen.push((tick, out));
            }
        }
        assert_ne!(stage.finish().0, 0);
        seen
    }

    #[test]
    fn threaded_and_inline_deliver_the_same_outputs_at_the_same_ticks() {
        let inline = drive(false);
        assert!(inline.len() > 20);
        assert_eq!(inline[0], (7, vec![31]));
        assert_eq!(drive(true), inline);
    }

    #[test]
    fn outputs_keep_submission_order() {
        let mut stage = PipelinedStage::new(Sum(0), true, "test");
        stage.submit(SimTime(10), 1);
        stage.submit(SimTime(5), 2);
        assert!(stage.take_due(SimTime(5)).is_empty(), "the later job waits");
        assert_eq!(stage.take_due(SimTime(10)), vec![1, 33]);
        assert_eq!(stage.in_flight(), 0);
    }
}

use msgs::SimTime;
use std::collections::VecDeque;

/// A modelled latency: values pushed at time t come out at t + delay (simulated time).
#[derive(Debug, Clone)]
pub struct DelayLine<T> {
    delay_ns: u64,
    queue: VecDeque<(u64, T)>,
}

impl<T> DelayLine<T> {
    /// A delay of `delay_ms` milliseconds.
    pub fn new(delay_ms: f64) -> Self {
        DelayLine {
            delay_ns: SimTime::ns_of_ms(delay_ms),
            queue: VecDeque::new(),
        }
    }

    /// Changes the delay of values pushed from now on, milliseconds.
    pub fn set_delay_ms(&mut self, delay_ms: f64) {
        self.delay_ns = SimTime::ns_of_ms(delay_ms);
    }

    /// Queues `value`, produced at `now`.
    pub fn push(&mut self, now: SimTime, value: T) {
        self.queue.push_back((now.0 + self.delay_ns, value));
    }

    /// The newest value whose time has come, dropping older ones.
    pub fn pop_latest(&mut self, now: SimTime) -> Option<T> {
        let mut out = None;
        while self.queue.front().is_some_and(|(t, _)| *t <= now.0) {
            out = self.queue.pop_front().map(|(_, v)| v);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_come_out_after_the_delay() {
        let mut d = DelayLine::new(10.0);
        d.push(SimTime(0), 1);
        d.push(SimTime(5_000_000), 2);
        assert_eq!(d.pop_latest(SimTime(9_999_999)), None);
        assert_eq!(d.pop_latest(SimTime(10_000_000)), Some(1));
        assert_eq!(d.pop_latest(SimTime(20_000_000)), Some(2));
        assert_eq!(d.pop_latest(SimTime(30_000_000)), None);
    }
}

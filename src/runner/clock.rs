use msgs::SimTime;

/// An event stream at a fixed rate on the integer clock: the k-th event is due at
/// round(k * 1e9 / hz) ns and fires at the first physics tick at or after that time, so rates
/// that do not divide the physics rate (70 Hz wheel speeds at 400 Hz) stay exact on average and
/// never drift.
#[derive(Debug, Clone)]
pub struct Rate {
    hz: f64,
    next: u64,
}

impl Rate {
    /// Events at `hz`, the first at time zero.
    pub fn new(hz: f64) -> Self {
        Rate { hz, next: 0 }
    }

    fn due(&self, k: u64) -> u64 {
        (k as f64 * SimTime::NANOS_PER_SEC as f64 / self.hz).round() as u64
    }

    /// True (once) when an event is due at or before `now`; catches up at most one event per call.
    pub fn fire(&mut self, now: SimTime) -> bool {
        if self.due(self.next) <= now.0 {
            self.next += 1;
            // Skip events that a slower tick has already passed (no bursts).
            while self.due(self.next) <= now.0 {
                self.next += 1;
            }
            true
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seventy_hz_on_a_400_hz_clock_fires_70_times_a_second() {
        let mut r = Rate::new(70.0);
        let fired = (0..4000)
            .filter(|&t| r.fire(SimTime(t * 2_500_000)))
            .count();
        assert_eq!(fired, 700);
    }

    #[test]
    fn divisor_rates_fire_on_exact_ticks() {
        let mut r = Rate::new(50.0);
        let ticks: Vec<u64> = (0..40)
            .filter(|&t| r.fire(SimTime(t * 2_500_000)))
            .collect();
        assert_eq!(ticks, vec![0, 8, 16, 24, 32]);
    }
}

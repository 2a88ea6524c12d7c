use serde::{Deserialize, Serialize};

/// Simulated time in integer nanoseconds since the start of a run.
///
/// Integer time keeps every rate exact: a 400 Hz physics step is exactly 2 500 000 ns and events
/// at other rates are scheduled by integer arithmetic, never by accumulating floats.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
pub struct SimTime(pub u64);

impl SimTime {
    /// Nanoseconds in one second.
    pub const NANOS_PER_SEC: u64 = 1_000_000_000;

    /// The time `seconds` after the start, rounded to the nearest nanosecond.
    pub fn from_secs_f64(seconds: f64) -> Self {
        SimTime((seconds * Self::NANOS_PER_SEC as f64).round().max(0.0) as u64)
    }

    /// Seconds since the start, as a float (for reporting and physics, never for scheduling).
    pub fn as_secs_f64(self) -> f64 {
        self.0 as f64 / Self::NANOS_PER_SEC as f64
    }

    /// A latency of `ms` milliseconds in whole nanoseconds (rounded to the nearest).
    pub fn ns_of_ms(ms: f64) -> u64 {
        (ms * 1e6).round().max(0.0) as u64
    }

    /// The time `ms` milliseconds after this one.
    pub fn after_ms(self, ms: f64) -> SimTime {
        SimTime(self.0 + Self::ns_of_ms(ms))
    }

    /// The period of an event at `hz`, in nanoseconds (rounded down).
    pub fn period_of_hz(hz: f64) -> u64 {
        (Self::NANOS_PER_SEC as f64 / hz).floor() as u64
    }
}

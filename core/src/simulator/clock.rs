//! A periodic sample clock: instants `start + k period`, k = 0, 1, 2, ...

use serde::{Deserialize, Serialize};

/// Relative tolerance (of the sample period) within which a time counts as a
/// sample instant, so that communication points that are sums of rounded steps
/// neither miss a sample nor create a sliver segment.
pub const SAMPLE_TOLERANCE: f64 = 1e-6;

/// The instants at which a sampled part (the controller, the IMU) runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SampleClock {
    start: f64,
    period: f64,
    /// Index of the next instant.
    next: u64,
}

impl SampleClock {
    /// A clock whose first instant is `start` (s), ticking every `period` (s).
    pub fn new(start: f64, period: f64) -> Self {
        Self {
            start,
            period,
            next: 0,
        }
    }

    /// The period (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The slack (s) within which a time counts as an instant.
    pub fn tolerance(&self) -> f64 {
        SAMPLE_TOLERANCE * self.period
    }

    /// Time of the next instant (s).
    pub fn next_time(&self) -> f64 {
        self.start + self.next as f64 * self.period
    }

    /// Whether the next instant is due at time `t` (s).
    pub fn is_due(&self, t: f64) -> bool {
        self.next_time() <= t + self.tolerance()
    }

    /// The next instant has been served.
    pub fn tick(&mut self) {
        self.next += 1;
    }

    /// Skips the instants before the latest one due at `t` (s), so that an
    /// importer that jumped over many of them gets one sample, at the latest,
    /// rather than all of them at once.
    pub fn catch_up(&mut self, t: f64) {
        let elapsed = ((t - self.start) / self.period).max(0.0);
        let latest = (elapsed + SAMPLE_TOLERANCE).floor();
        self.next = self.next.max(if latest < u64::MAX as f64 {
            latest as u64
        } else {
            u64::MAX - 1
        });
    }

    /// Number of instants in a span of `h` (s), for bounding one call's work.
    pub fn count_in(&self, h: f64) -> f64 {
        h / self.period
    }

    /// Whether, at time `t` (s), the period is below the resolution of f64 time.
    pub fn is_unresolved_at(&self, t: f64) -> bool {
        (t + self.period) - t <= 0.5 * self.period
    }
}

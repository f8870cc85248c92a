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

    /// Brings a clock left more than a period behind `t` (s) to its latest
    /// instant at or before `t`, as [`Self::catch_up`]. No run leaves a clock
    /// so (a step serves every instant in it), but an FMU state crafted from
    /// bytes can, and serving every missed instant would take as long as the
    /// gap: 10^12 samples for a controller clock 10^9 s behind. A clock that
    /// is up to date is left as it is, so a genuine run is unchanged.
    #[inline]
    pub fn skip_missed(&mut self, t: f64) {
        if self.next_time() < t - self.period {
            self.catch_up(t);
        }
    }

    /// Checks a clock decoded from bytes (an FMU state): a finite start, a
    /// finite period of at least `min_period` (s; the smallest its parameter
    /// takes, above 0) and a finite next instant, which every clock a model
    /// builds has; with anything else a step could loop for ever (a start of
    /// -inf never advances), divide by zero or run 10^8 samples.
    pub fn check(&self, name: &str, min_period: f64) -> Result<(), String> {
        if !self.start.is_finite() {
            return Err(format!("the {name} clock's start {} is not finite", self.start));
        }
        if !(self.period.is_finite() && self.period > 0.0 && self.period >= min_period) {
            return Err(format!(
                "the {name} clock's period {} is not finite and >= {min_period:e}",
                self.period
            ));
        }
        if !self.next_time().is_finite() {
            return Err(format!(
                "the {name} clock's next instant (number {}) is not finite",
                self.next
            ));
        }
        Ok(())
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

#[cfg(test)]
mod tests {
    use super::SampleClock;

    #[test]
    fn a_clock_up_to_date_is_not_moved_by_skip_missed() {
        let mut clock = SampleClock::new(0.5, 1e-3);
        // At its first instant, between two instants, at an instant served.
        for t in [0.5, 0.5004, 0.5 + 1e-3] {
            let before = clock;
            clock.skip_missed(t);
            assert_eq!(clock, before, "at t = {t}");
            if clock.is_due(t) {
                clock.tick();
            }
        }
    }

    #[test]
    fn a_clock_left_behind_skips_to_its_latest_instant() {
        // The H4 case: a clock at 0.123 s with the time at 1e9 s.
        let mut clock = SampleClock::new(0.0, 1e-3);
        clock.next = 123;
        clock.skip_missed(1e9);
        assert!(clock.is_due(1e9));
        assert_eq!(clock.next, 1_000_000_000_000);
        clock.tick();
        assert!(!clock.is_due(1e9));
    }

    #[test]
    fn check_refuses_what_no_model_builds() {
        assert!(SampleClock::new(0.0, 1e-3).check("test", 1e-5).is_ok());
        assert!(SampleClock::new(0.0, 1e-300).check("test", 0.0).is_ok());
        for (start, period, why) in [
            (f64::NEG_INFINITY, 1e-3, "start -inf is not finite"),
            (f64::NAN, 1e-3, "start NaN is not finite"),
            (0.0, 0.0, "period 0 is not finite and >= 1e-5"),
            (0.0, -1e-3, "period -0.001 is not finite and >= 1e-5"),
            (0.0, f64::INFINITY, "period inf is not finite and >= 1e-5"),
            (0.0, 1e-6, "period 0.000001 is not finite and >= 1e-5"),
        ] {
            let message = SampleClock::new(start, period).check("test", 1e-5).unwrap_err();
            assert!(
                message.contains("test clock") && message.contains(why),
                "{message}"
            );
        }
        let mut far = SampleClock::new(1e300, 1e300);
        far.next = u64::MAX;
        let message = far.check("test", 1e-5).unwrap_err();
        assert!(message.contains("next instant"), "{message}");
    }
}

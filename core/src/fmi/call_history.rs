//! What FMI 3.0's rule on fmi3SetTime needs remembered of the calls before:
//! how far back in time it may go (3.2.1). FMI 2.0 has no such rule; its
//! instances keep the record too, and never consult it.
//!
//! The record belongs to the instance's state: an FMU state saves it, so a
//! restored instance is bound by the calls before its snapshot.

use serde::{Deserialize, Serialize};

/// The calls an FMI 3.0 rule looks back on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CallHistory {
    /// Time of the last fmi3EnterEventMode (s); -inf before the first.
    last_event: f64,
    /// Times of the last two fmi3CompletedIntegratorStep, the older first
    /// (s); -inf where there was none.
    completed_steps: [f64; 2],
}

impl Default for CallHistory {
    fn default() -> Self {
        Self {
            last_event: f64::NEG_INFINITY,
            completed_steps: [f64::NEG_INFINITY; 2],
        }
    }
}

impl CallHistory {
    /// fmi3EnterEventMode at `time` (s): no going back before it.
    pub fn entered_event_mode(&mut self, time: f64) {
        self.last_event = time;
    }

    /// fmi3CompletedIntegratorStep at `time` (s): the step before it becomes
    /// the one fmi3SetTime may not go back over.
    pub fn completed_integrator_step(&mut self, time: f64) {
        self.completed_steps = [self.completed_steps[1], time];
    }

    /// Why fmi3SetTime may not set `time` (s), if it may not: "time must be
    /// larger or equal to startTime, the time at the second last call to
    /// fmi3CompletedIntegratorStep, the time at the last call to
    /// fmi3EnterEventMode" (FMI 3.0, 3.2.1). Going back within the last
    /// integrator step stays allowed, for output points and event location.
    pub fn why_not_time(&self, time: f64, start_time: f64) -> Option<String> {
        let bounds = [
            (start_time, "startTime"),
            (
                self.completed_steps[0],
                "the second last fmi3CompletedIntegratorStep",
            ),
            (self.last_event, "the last fmi3EnterEventMode"),
        ];
        let (bound, what) = bounds
            .into_iter()
            .fold((f64::NEG_INFINITY, ""), |a, b| if b.0 > a.0 { b } else { a });
        (time < bound)
            .then(|| format!("time = {time} is before {what} (at {bound}): FMI 3.0 allows no earlier time"))
    }

    /// Checks a record decoded from bytes: times are never NaN or +inf.
    pub fn check(&self) -> Result<(), String> {
        let times = [self.last_event, self.completed_steps[0], self.completed_steps[1]];
        match times.iter().find(|t| t.is_nan() || **t == f64::INFINITY) {
            Some(t) => Err(format!("the time {t} of an earlier call is not a time")),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_time_may_go_back_within_the_last_integrator_step_only() {
        let mut h = CallHistory::default();
        assert_eq!(h.why_not_time(0.0, 0.0), None);
        assert!(h.why_not_time(-1e-9, 0.0).unwrap().contains("startTime"));
        h.completed_integrator_step(1.0);
        // Back before the last completed step, not before the second last.
        assert_eq!(h.why_not_time(0.5, 0.0), None);
        h.completed_integrator_step(2.0);
        assert_eq!(h.why_not_time(1.0, 0.0), None);
        let why = h.why_not_time(0.99, 0.0).unwrap();
        assert!(
            why.contains("second last fmi3CompletedIntegratorStep (at 1)"),
            "{why}"
        );
        h.entered_event_mode(1.5);
        assert!(h
            .why_not_time(1.2, 0.0)
            .unwrap()
            .contains("fmi3EnterEventMode (at 1.5)"));
        assert_eq!(h.why_not_time(1.5, 0.0), None);
    }

    #[test]
    fn a_record_with_a_time_that_is_not_one_is_refused() {
        let mut h = CallHistory::default();
        assert!(h.check().is_ok());
        h.entered_event_mode(f64::NAN);
        assert!(h.check().is_err());
        h.entered_event_mode(f64::INFINITY);
        assert!(h.check().is_err());
    }
}

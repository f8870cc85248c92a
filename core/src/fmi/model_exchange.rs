//! The Model Exchange calls of an instance: the importer integrates the
//! continuous states; the instance answers derivatives, event indicators and
//! event iterations.

use super::instance::{error, CallResult, Failure, Instance};
use super::states::{State, Version};
use super::status::Status;
use crate::variables::FmuModel;

/// What an event iteration found (fmi2NewDiscreteStates,
/// fmi3UpdateDiscreteStates). The model never needs a second iteration,
/// never changes its nominals and never asks to terminate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteUpdate {
    /// The continuous states changed at the event.
    pub states_changed: bool,
    /// The time of the next time event (s), if one is scheduled.
    pub next_event_time: Option<f64>,
}

fn check_length(what: &str, given: usize, expected: usize) -> Result<(), Failure> {
    if given == expected {
        Ok(())
    } else {
        Err(error(format!("{what} = {given}, but the model has {expected}")))
    }
}

impl<M: FmuModel> Instance<M> {
    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> CallResult {
        self.history.entered_event_mode(self.model.time());
        self.state = State::EventMode;
        Ok(Status::OK)
    }

    /// fmi2NewDiscreteStates, fmi3UpdateDiscreteStates: one event iteration.
    pub fn update_discrete_states(&mut self) -> Result<DiscreteUpdate, Failure> {
        let (states_changed, next_event_time) = self.model.event_update();
        Ok(DiscreteUpdate {
            states_changed,
            next_event_time,
        })
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> CallResult {
        self.state = State::ContinuousTimeMode;
        Ok(Status::OK)
    }

    /// fmi2CompletedIntegratorStep, fmi3CompletedIntegratorStep: whether to
    /// enter event mode, which is never needed (no step events; nor does the
    /// model ask to terminate).
    pub fn completed_integrator_step(&mut self) -> Result<bool, Failure> {
        self.history.completed_integrator_step(self.model.time());
        Ok(false)
    }

    /// fmi2SetTime, fmi3SetTime; FMI 3.0's time may not go back before
    /// the calls of
    /// [`CallHistory::why_not_time`](super::call_history::CallHistory::why_not_time).
    pub fn set_time(&mut self, time: f64) -> CallResult {
        if !time.is_finite() {
            return Err(error(format!("time = {time} is not finite")));
        }
        if self.version() == Version::Fmi3 {
            if let Some(why) = self.history.why_not_time(time, self.start_time) {
                return Err(error(why));
            }
        }
        self.model.set_time(time);
        Ok(Status::OK)
    }

    /// fmi2SetContinuousStates: refuses non-finite states, storing nothing.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> CallResult {
        check_length("nx", x.len(), M::STATE_COUNT)?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(error(format!("state {} = {} is not finite", i, x[i])));
        }
        self.model.set_continuous_states(x).map_err(error)?;
        Ok(Status::OK)
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> CallResult {
        check_length("nx", dx.len(), M::STATE_COUNT)?;
        self.model.derivatives(dx);
        Ok(Status::OK)
    }

    /// fmi2GetEventIndicators.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> CallResult {
        check_length("ni", z.len(), M::EVENT_INDICATOR_COUNT)?;
        self.model.event_indicators(z);
        Ok(Status::OK)
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> CallResult {
        check_length("nx", x.len(), M::STATE_COUNT)?;
        self.model.continuous_states(x);
        Ok(Status::OK)
    }

    /// fmi2GetNominalsOfContinuousStates.
    pub fn get_nominals(&mut self, x: &mut [f64]) -> CallResult {
        check_length("nx", x.len(), M::STATE_COUNT)?;
        self.model.nominals(x);
        Ok(Status::OK)
    }
}

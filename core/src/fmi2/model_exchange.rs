//! The Model Exchange calls of an instance: the importer integrates the
//! continuous states; the instance answers derivatives, event indicators and
//! event iterations.

use super::instance::{CallResult, Failure, Instance};
use super::states::State;
use super::types::fmi2Status::fmi2OK;
use super::types::{fmi2EventInfo, FMI2_FALSE, FMI2_TRUE};
use crate::variables::FmuModel;

fn error(message: String) -> Failure {
    Failure {
        status: super::types::fmi2Status::fmi2Error,
        message,
    }
}

fn check_length(what: &str, given: usize, expected: usize) -> Result<(), Failure> {
    if given == expected {
        Ok(())
    } else {
        Err(error(format!("{what} = {given}, but the model has {expected}")))
    }
}

fn flag(b: bool) -> i32 {
    if b {
        FMI2_TRUE
    } else {
        FMI2_FALSE
    }
}

impl<M: FmuModel> Instance<M> {
    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> CallResult {
        self.state = State::EventMode;
        Ok(fmi2OK)
    }

    /// fmi2NewDiscreteStates: one event iteration; the model never needs a second.
    pub fn new_discrete_states(&mut self, info: &mut fmi2EventInfo) -> CallResult {
        let (states_changed, next_event) = self.model.event_update();
        *info = fmi2EventInfo {
            newDiscreteStatesNeeded: FMI2_FALSE,
            terminateSimulation: FMI2_FALSE,
            nominalsOfContinuousStatesChanged: FMI2_FALSE,
            valuesOfContinuousStatesChanged: flag(states_changed),
            nextEventTimeDefined: flag(next_event.is_some()),
            nextEventTime: next_event.unwrap_or(0.0),
        };
        Ok(fmi2OK)
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> CallResult {
        self.state = State::ContinuousTimeMode;
        Ok(fmi2OK)
    }

    /// fmi2CompletedIntegratorStep: no step events, nothing to terminate.
    pub fn completed_integrator_step(
        &mut self,
        enter_event_mode: &mut i32,
        terminate: &mut i32,
    ) -> CallResult {
        *enter_event_mode = FMI2_FALSE;
        *terminate = FMI2_FALSE;
        Ok(fmi2OK)
    }

    /// fmi2SetTime.
    pub fn set_time(&mut self, time: f64) -> CallResult {
        if !time.is_finite() {
            return Err(error(format!("time = {time} is not finite")));
        }
        self.model.set_time(time);
        Ok(fmi2OK)
    }

    /// fmi2SetContinuousStates: refuses non-finite states, storing nothing.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> CallResult {
        check_length("nx", x.len(), M::STATE_COUNT)?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(error(format!("state {} = {} is not finite", i, x[i])));
        }
        self.model.set_continuous_states(x).map_err(error)?;
        Ok(fmi2OK)
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> CallResult {
        check_length("nx", dx.len(), M::STATE_COUNT)?;
        self.model.derivatives(dx);
        Ok(fmi2OK)
    }

    /// fmi2GetEventIndicators.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> CallResult {
        check_length("ni", z.len(), M::EVENT_INDICATOR_COUNT)?;
        self.model.event_indicators(z);
        Ok(fmi2OK)
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> CallResult {
        check_length("nx", x.len(), M::STATE_COUNT)?;
        self.model.continuous_states(x);
        Ok(fmi2OK)
    }

    /// fmi2GetNominalsOfContinuousStates.
    pub fn get_nominals(&mut self, x: &mut [f64]) -> CallResult {
        check_length("nx", x.len(), M::STATE_COUNT)?;
        self.model.nominals(x);
        Ok(fmi2OK)
    }
}

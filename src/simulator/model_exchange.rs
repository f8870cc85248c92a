//! The simulator as a Model Exchange model: the importer's integrator owns the
//! 13 continuous states; the controller's samples are time events, and the
//! ground's touchdown and lift-off are state events.

use super::{SimError, Simulator, SAMPLE_TOLERANCE};
use crate::model::{RigidBodyState, STATE_COUNT};

/// Number of event indicators: one, for the ground contact.
pub const EVENT_INDICATOR_COUNT: usize = 1;

/// What an event iteration changed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventUpdate {
    /// The continuous states were changed (touchdown, quaternion renormalized).
    pub states_changed: bool,
    /// Time of the next time event (the next controller sample), if any (s).
    pub next_event_time: Option<f64>,
}

/// Nominal magnitudes of the states, in state order, for the integrator's
/// error weights: metres, m/s, the unit quaternion, rad/s.
const NOMINALS: [f64; STATE_COUNT] = [10.0, 10.0, 10.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];

impl Simulator {
    /// Sets the time (s), as the integrator advances it.
    pub fn set_time(&mut self, time: f64) {
        self.time = time;
    }

    /// The continuous states x, y, z, vx, vy, vz, q0, q1, q2, q3, p, q, r.
    pub fn continuous_states(&self) -> [f64; STATE_COUNT] {
        self.state().to_array()
    }

    /// Sets the continuous states as the integrator computed them. A
    /// quaternion of zero norm is no attitude and is refused.
    pub fn set_continuous_states(&mut self, x: &[f64; STATE_COUNT]) -> Result<(), SimError> {
        let state = RigidBodyState::from_array(x);
        // Refused only when there is no direction: a huge one is normalized at the next event.
        let norm = state.attitude.norm();
        if norm.is_nan() || norm <= 1e-12 {
            return Err(SimError::ZeroQuaternion);
        }
        self.plant.set_state_unnormalized(state);
        Ok(())
    }

    /// Nominal values of the continuous states.
    pub fn nominals_of_continuous_states(&self) -> [f64; STATE_COUNT] {
        NOMINALS
    }

    /// In mode 0 the rotor speeds follow the inputs directly in Model Exchange
    /// (there is no communication step to hold them over).
    pub(super) fn apply_motor_inputs(&mut self) {
        if !self.is_controlled() {
            // Inputs are checked for finiteness when set.
            let _ = self.plant.set_rotor_speeds(&self.inputs.motor_speeds);
        }
    }

    /// Time derivatives of the continuous states under the inputs; zero while
    /// the ground holds the vehicle.
    pub fn derivatives(&mut self) -> [f64; STATE_COUNT] {
        self.apply_motor_inputs();
        self.current_derivatives()
    }

    /// Time derivatives of the continuous states under the rotor speeds last
    /// applied; zero while the ground holds the vehicle.
    pub fn current_derivatives(&self) -> [f64; STATE_COUNT] {
        if self.on_ground {
            [0.0; STATE_COUNT]
        } else {
            self.plant.state_derivative().to_array()
        }
    }

    /// The ground's event indicator: while flying, z (touchdown when it
    /// crosses 0 downward); while held, weight minus vertical thrust (lift-off
    /// when it crosses 0). Constant 1 without ground.
    pub fn event_indicators(&mut self) -> [f64; EVENT_INDICATOR_COUNT] {
        self.apply_motor_inputs();
        let indicator = if !self.params.ground_contact {
            1.0
        } else if self.on_ground {
            self.plant.ground_load()
        } else {
            self.state().position.z
        };
        [indicator]
    }

    /// One event iteration at the current time: the controller samples if one
    /// is due, the ground takes or releases the vehicle, and the quaternion is
    /// renormalized.
    pub fn event_update(&mut self) -> EventUpdate {
        let mut states_changed = false;
        if self.is_controlled() && self.sample_due(self.time) {
            // Normally exactly one sample is due. If the importer jumped over
            // sample instants, the controller runs once, at the latest one.
            let elapsed = ((self.time - self.start_time) / self.params.control_period).max(0.0);
            let latest = (elapsed + SAMPLE_TOLERANCE).floor();
            self.next_sample = self.next_sample.max(if latest < u64::MAX as f64 {
                latest as u64
            } else {
                u64::MAX - 1
            });
            self.sample(0.0);
        }
        self.apply_motor_inputs();
        if self.params.ground_contact {
            // Touchdown: the impact is perfectly inelastic, as in Co-Simulation.
            states_changed |= !self.on_ground && self.plant.touch_down();
            self.on_ground = self.plant.is_held_by_ground();
        }
        let mut state = *self.state();
        if state.attitude.norm() != 1.0 {
            state.normalize_attitude();
            self.plant.set_state_unnormalized(state);
            states_changed = true;
        }
        EventUpdate {
            states_changed,
            next_event_time: self.is_controlled().then(|| self.next_sample_time()),
        }
    }
}

//! The simulator as a Model Exchange model: the importer's integrator owns the
//! 19 continuous states (the rigid body's 13 and the six rotor speeds); the
//! controller's and the sensors' samples are time events, and the ground's
//! touchdown and lift-off are state events.
//!
//! The rotor speeds are states whether or not the motors lag (FMI 2.0 fixes
//! the number of states in the model description). Without motor dynamics
//! they are inert: their derivative is 0, the rotors run at the clamped
//! command, and the states are set to the command at every event iteration
//! (states change only at events).

use super::{SampleClock, SimError, Simulator};
use crate::model::{VehicleState, STATE_COUNT, VEHICLE_STATE_COUNT};

/// Number of event indicators: one, for the ground contact.
pub const EVENT_INDICATOR_COUNT: usize = 1;

/// What an event iteration changed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventUpdate {
    /// The continuous states were changed (touchdown, quaternion renormalized).
    pub states_changed: bool,
    /// Time of the next time event (the next controller or sensor sample), if any (s).
    pub next_event_time: Option<f64>,
}

/// Nominal magnitudes of the rigid-body states, in state order, for the
/// integrator's error weights: metres, m/s, the unit quaternion, rad/s.
const BODY_NOMINALS: [f64; STATE_COUNT] =
    [10.0, 10.0, 10.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];

impl Simulator {
    /// Sets the time (s), as the integrator advances it.
    pub fn set_time(&mut self, time: f64) {
        self.time = time;
    }

    /// The continuous states x, y, z, vx, vy, vz, q0, q1, q2, q3, p, q, r,
    /// w_1 .. w_6.
    pub fn continuous_states(&self) -> [f64; VEHICLE_STATE_COUNT] {
        self.plant.vehicle_state().to_array()
    }

    /// Sets the continuous states as the integrator computed them. A
    /// quaternion of zero norm is no attitude and is refused.
    pub fn set_continuous_states(&mut self, x: &[f64; VEHICLE_STATE_COUNT]) -> Result<(), SimError> {
        let state = VehicleState::from_array(x);
        // Refused only when there is no direction: a huge one is normalized at the next event.
        let norm = state.body.attitude.norm();
        if norm.is_nan() || norm <= 1e-12 {
            return Err(SimError::ZeroQuaternion);
        }
        self.plant.set_state_unnormalized(state.body);
        self.plant.set_rotor_states(&state.rotors);
        Ok(())
    }

    /// Nominal values of the continuous states: the rotor speeds' is the
    /// hover speed.
    pub fn nominals_of_continuous_states(&self) -> [f64; VEHICLE_STATE_COUNT] {
        let hover = self.params.airframe.hover_speed();
        let nominal = if hover.is_finite() && hover > 1.0 {
            hover
        } else {
            1.0
        };
        std::array::from_fn(|k| {
            if k < STATE_COUNT {
                BODY_NOMINALS[k]
            } else {
                nominal
            }
        })
    }

    /// The inputs act on the plant at once in Model Exchange (there is no
    /// communication step to hold them over): in mode 0 the rotor commands,
    /// in every mode the surroundings.
    pub fn apply_inputs(&mut self) {
        if !self.is_controlled() {
            // Inputs are checked for finiteness when set.
            let _ = self.plant.set_rotor_commands(&self.inputs.motor_speeds);
        }
        self.apply_surroundings();
    }

    /// Time derivatives of the continuous states under the inputs; those of
    /// the rigid body are zero while the ground holds the vehicle.
    pub fn derivatives(&mut self) -> [f64; VEHICLE_STATE_COUNT] {
        self.apply_inputs();
        self.current_derivatives()
    }

    /// Time derivatives of the continuous states under the inputs last
    /// applied; those of the rigid body are zero while the ground holds the vehicle.
    pub fn current_derivatives(&self) -> [f64; VEHICLE_STATE_COUNT] {
        let mut d = self.plant.derivative();
        if self.on_ground {
            d.body = crate::model::RigidBodyState::zero();
        }
        d.to_array()
    }

    /// The ground's event indicator: while flying, z (touchdown when it
    /// crosses 0 downward); while held, weight minus vertical thrust (lift-off
    /// when it crosses 0). Constant 1 without ground.
    pub fn event_indicators(&mut self) -> [f64; EVENT_INDICATOR_COUNT] {
        self.apply_inputs();
        self.current_event_indicators()
    }

    /// The event indicators under the inputs last applied (the variable table
    /// reads them through a shared reference, as it reads the derivatives).
    pub fn current_event_indicators(&self) -> [f64; EVENT_INDICATOR_COUNT] {
        let indicator = if !self.params.ground_contact {
            1.0
        } else if self.on_ground {
            self.plant.ground_load()
        } else {
            self.state().position.z
        };
        [indicator]
    }

    /// One event iteration at the current time: the sensors and the
    /// controller sample if due, the ground takes or releases the vehicle,
    /// and the quaternion is renormalized.
    pub fn event_update(&mut self) -> EventUpdate {
        let mut states_changed = false;
        let rotors_before = self.plant.vehicle_state().rotors;
        // Normally exactly one sample is due. If the importer jumped over
        // sample instants, each sampled part runs once, at the latest one.
        // The sensors read before the controller acts, as in Co-Simulation.
        self.apply_inputs();
        self.sample_due_sensors(self.time, true);
        if self.is_controlled() && self.controller_clock.is_due(self.time) {
            self.controller_clock.catch_up(self.time);
            self.sample(0.0);
        }
        self.apply_inputs();
        if !self.plant.vehicle().has_motor_dynamics() {
            let command = *self.plant.rotor_commands();
            self.plant.set_rotor_states(&command);
        }
        states_changed |= self.plant.vehicle_state().rotors != rotors_before;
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
            next_event_time: self
                .clocks(self.is_controlled())
                .map(SampleClock::next_time)
                .reduce(f64::min),
        }
    }
}

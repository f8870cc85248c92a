//! Directional derivatives of the simulator for `fmi2GetDirectionalDerivative`:
//! exact, by the model's forward-mode dual numbers.

use super::Simulator;
use crate::model::jacobian::{self, INPUT_COUNT, OUTPUT_COUNT};
use crate::model::{RigidBodyState, ROTOR_COUNT, VEHICLE_STATE_COUNT};

/// Inputs with directional derivatives, in the order of
/// [`jacobian::INPUT_COUNT`]: `motor_speed_cmd[1..6]`, `wind_x/y/z`,
/// `force_ext_x/y/z`, `torque_ext_x/y/z`, `rotor_health[1..6]`.
pub const LINEARIZED_INPUT_COUNT: usize = INPUT_COUNT;

/// Outputs with directional derivatives: roll, pitch, yaw, thrust, the three
/// torques, the six applied rotor speeds, then the airspeed.
pub const LINEARIZED_OUTPUT_COUNT: usize = OUTPUT_COUNT + ROTOR_COUNT + 1;

/// Tangents of the state derivatives and of the outputs along a seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangents {
    /// d(dx/dt) along the seed, in state order.
    pub derivatives: [f64; VEHICLE_STATE_COUNT],
    /// d(outputs) along the seed, in the order of [`LINEARIZED_OUTPUT_COUNT`].
    pub outputs: [f64; LINEARIZED_OUTPUT_COUNT],
}

impl Simulator {
    /// The tangents along a seed `d_states` of the 19 states and `d_inputs`
    /// of the 21 linearized inputs. The rotor commands act only in mode 0 and
    /// only where the clamp to [0, motor_speed_max] and the bus voltage's
    /// limit are not active; while the
    /// ground holds the vehicle the rigid-body derivatives are zero and so
    /// are their tangents.
    pub fn directional_derivative(
        &mut self,
        d_states: &[f64; VEHICLE_STATE_COUNT],
        d_inputs: &[f64; LINEARIZED_INPUT_COUNT],
    ) -> Tangents {
        self.apply_inputs();
        let limit = self.params.airframe.motor_speed_max;
        let commanded = !self.is_controlled();
        let (command, requested) = (self.plant.rotor_commands(), self.plant.requested_rotor_speeds());
        let mut d_u = *d_inputs;
        for (i, d) in d_u.iter_mut().take(ROTOR_COUNT).enumerate() {
            let w = self.inputs.motor_speeds[i];
            // Held at the speed the bus reaches, the command does not move with the input.
            let bus_limited = command[i] < requested[i];
            if !(commanded && w > 0.0 && w < limit) || bus_limited {
                *d = 0.0;
            }
        }
        let vehicle = jacobian::directional_derivative(&self.plant, d_states, &d_u);
        let mut derivatives = vehicle.derivatives;
        if self.on_ground {
            let body = RigidBodyState::<f64>::zero().to_array();
            derivatives[..body.len()].copy_from_slice(&body);
        }
        let lag = self.plant.vehicle().has_motor_dynamics();
        let d_speed = |i: usize| if lag { d_states[13 + i] } else { d_u[i] };
        // |v - wind|: its tangent along (dv - dwind), zero where the air is still.
        let air = self.state().velocity - self.surroundings.wind;
        let speed = air.norm();
        let d_air = nalgebra::Vector3::new(
            d_states[3] - d_u[ROTOR_COUNT],
            d_states[4] - d_u[ROTOR_COUNT + 1],
            d_states[5] - d_u[ROTOR_COUNT + 2],
        );
        let d_airspeed = if speed > 0.0 { air.dot(&d_air) / speed } else { 0.0 };
        let outputs = std::array::from_fn(|k| match k {
            k if k < OUTPUT_COUNT => vehicle.outputs[k],
            k if k < OUTPUT_COUNT + ROTOR_COUNT => d_speed(k - OUTPUT_COUNT),
            _ => d_airspeed,
        });
        Tangents { derivatives, outputs }
    }
}

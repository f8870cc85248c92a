//! Directional derivatives of the simulator for `fmi2GetDirectionalDerivative`:
//! exact, by the model's forward-mode dual numbers.

use super::Simulator;
use crate::model::jacobian::{self, OUTPUT_COUNT};
use crate::model::{ROTOR_COUNT, STATE_COUNT};

/// Outputs with directional derivatives: roll, pitch, yaw, thrust, the three
/// torques, then the six applied rotor speeds.
pub const LINEARIZED_OUTPUT_COUNT: usize = OUTPUT_COUNT + ROTOR_COUNT;

/// Tangents of the state derivatives and of the outputs along a seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangents {
    /// d(dx/dt) along the seed, in state order.
    pub derivatives: [f64; STATE_COUNT],
    /// d(outputs) along the seed, in the order of [`LINEARIZED_OUTPUT_COUNT`].
    pub outputs: [f64; LINEARIZED_OUTPUT_COUNT],
}

impl Simulator {
    /// The tangents along a seed `d_states` of the 13 states and `d_commands`
    /// of the six rotor speed commands. The commands act only in mode 0 and
    /// only where the clamp to [0, motor_speed_max] is not active; while the
    /// ground holds the vehicle the state derivatives are zero and so are
    /// their tangents.
    pub fn directional_derivative(
        &mut self,
        d_states: &[f64; STATE_COUNT],
        d_commands: &[f64; ROTOR_COUNT],
    ) -> Tangents {
        self.apply_motor_inputs();
        let limit = self.params.airframe.motor_speed_max;
        let commanded = !self.is_controlled();
        let d_w: [f64; ROTOR_COUNT] = std::array::from_fn(|i| {
            let w = self.inputs.motor_speeds[i];
            if commanded && w > 0.0 && w < limit {
                d_commands[i]
            } else {
                0.0
            }
        });
        let derivatives = if self.on_ground {
            [0.0; STATE_COUNT]
        } else {
            jacobian::directional_derivative(&self.plant, d_states, &d_w)
        };
        let wrench_and_angles = jacobian::output_directional_derivative(&self.plant, d_states, &d_w);
        let outputs = std::array::from_fn(|k| {
            if k < OUTPUT_COUNT {
                wrench_and_angles[k]
            } else {
                d_w[k - OUTPUT_COUNT]
            }
        });
        Tangents { derivatives, outputs }
    }
}

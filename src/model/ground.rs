//! Flat ground at z = 0.
//!
//! The contact model is a rigid, perfectly inelastic support with sticking
//! friction, chosen so that resting is exact rather than a stiff spring that
//! jitters at the micrometre level:
//! - The ground *holds* the vehicle when it is on or below z = 0, not moving up,
//!   and the vertical component of the thrust does not exceed the weight. While
//!   held, the vehicle stays where it is: z = 0, velocity and body rates zero,
//!   attitude unchanged (no tipping over is modelled).
//! - It lifts off at the first sub-step whose thrust has an upward component
//!   larger than the weight.
//! - A free step that ends below z = 0 is a touchdown: z is set to 0 and the
//!   velocity and body rates to zero (all impact energy is absorbed).

use serde::{Deserialize, Serialize};

use super::rigid_body::{body_z_in_earth, BodyLoads, MassProperties, RigidBodyState};

/// The ground model; `enabled = false` lets the vehicle fall through z = 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Ground {
    /// Whether the ground exists.
    pub enabled: bool,
}

impl Default for Ground {
    fn default() -> Self {
        Self { enabled: true }
    }
}

impl Ground {
    /// True when the ground carries the vehicle through the coming step.
    pub fn holds(&self, body: &MassProperties, loads: &BodyLoads, s: &RigidBodyState) -> bool {
        let lift = body_z_in_earth(&s.attitude).z * loads.wrench.thrust;
        self.enabled && s.position.z <= 0.0 && s.velocity.z <= 0.0 && lift <= body.mass * body.g
    }

    /// Puts a vehicle that is on or below the ground at rest on it.
    pub fn rest(&self, s: &mut RigidBodyState) {
        s.position.z = 0.0;
        s.velocity.fill(0.0);
        s.rates.fill(0.0);
    }

    /// Applies a touchdown if the vehicle ended a free step below the ground.
    pub fn resolve_penetration(&self, s: &mut RigidBodyState) {
        if self.enabled && s.position.z < 0.0 {
            self.rest(s);
        }
    }
}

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
//! - A free step that ends in contact (below z = 0, or at z = 0 moving down)
//!   is a touchdown: z is set to 0 and the velocity and body rates to zero
//!   (all impact energy is absorbed).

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
    /// Weight minus the upward component of the thrust (N): the ground can hold
    /// the vehicle while this is >= 0. A continuous function of state and
    /// rotor speeds, for an external integrator's event detection.
    pub fn load(body: &MassProperties, loads: &BodyLoads, s: &RigidBodyState) -> f64 {
        let lift = body_z_in_earth(&s.attitude).z * loads.wrench.thrust;
        body.mass * body.g - lift
    }

    /// Whether the vehicle touches the ground: below z = 0, or at z = 0 and not
    /// moving up. The one contact test of both interfaces: a Co-Simulation
    /// sub-step and a Model Exchange event iteration take the same decision.
    pub fn in_contact(&self, s: &RigidBodyState) -> bool {
        let z = s.position.z;
        self.enabled && (z < 0.0 || (z <= 0.0 && s.velocity.z <= 0.0))
    }

    /// True when the ground carries the vehicle through the coming step: in
    /// contact, and the thrust does not lift the weight.
    pub fn holds(&self, body: &MassProperties, loads: &BodyLoads, s: &RigidBodyState) -> bool {
        self.in_contact(s) && Self::load(body, loads, s) >= 0.0
    }

    /// Puts a vehicle that is on or below the ground at rest on it.
    pub fn rest(&self, s: &mut RigidBodyState) {
        s.position.z = 0.0;
        s.velocity.fill(0.0);
        s.rates.fill(0.0);
    }

    /// A touchdown: a vehicle that ended a free step (or an integrator's
    /// interval) in contact is put at rest. Returns whether it was.
    pub fn touch_down(&self, s: &mut RigidBodyState) -> bool {
        let contact = self.in_contact(s);
        if contact {
            self.rest(s);
        }
        contact
    }
}

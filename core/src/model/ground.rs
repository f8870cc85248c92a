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

use super::rigid_body::{body_z_in_earth, rotation_matrix, Loads, MassProperties, RigidBodyState};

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
    /// Weight minus the upward component of every other force (N): the
    /// thrust, and with `loads.extras` drag and the external force. The
    /// ground can hold the vehicle while this is >= 0. A continuous function
    /// of state and inputs, for an external integrator's event detection;
    /// `loads` are those of the vehicle at rest where it is.
    pub fn load(body: &MassProperties, loads: &Loads, s: &RigidBodyState) -> f64 {
        let lift = body_z_in_earth(&s.attitude).z * loads.thrust;
        let load = body.mass * body.g - lift;
        if loads.extras {
            load - (rotation_matrix(&s.attitude) * loads.force_body + loads.force_earth).z
        } else {
            load
        }
    }

    /// Whether the vehicle touches the ground: below z = 0, or at z = 0 and not
    /// moving up. The one contact test of both interfaces: a Co-Simulation
    /// sub-step and a Model Exchange event iteration take the same decision.
    pub fn in_contact(&self, s: &RigidBodyState) -> bool {
        let z = s.position.z;
        self.enabled && (z < 0.0 || (z <= 0.0 && s.velocity.z <= 0.0))
    }

    /// True when the ground carries the vehicle through the coming step: in
    /// contact, and the other forces do not lift the weight (`load`, see
    /// [`Self::load`], is evaluated only in contact).
    pub fn holds(&self, s: &RigidBodyState, load: impl FnOnce() -> f64) -> bool {
        self.in_contact(s) && load() >= 0.0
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

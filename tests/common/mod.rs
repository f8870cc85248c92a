//! Helpers shared by the `physics_*` integration tests.
//!
//! Each test binary uses only part of this module.
#![allow(dead_code)]

use hexacopter::model::{Airframe, EulerAngles, Hexacopter, RigidBodyState, ROTOR_COUNT, STATE_COUNT};
use nalgebra::{Quaternion, Vector3};

/// Knuth's MMIX 64-bit linear congruential generator: small, deterministic,
/// reproducible on every platform. The top 53 bits give a uniform f64.
pub struct Lcg(u64);

impl Lcg {
    /// A generator with the given seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// Six rotor speeds uniform in [lo, hi) (rad/s).
    pub fn rotor_speeds(&mut self, lo: f64, hi: f64) -> [f64; ROTOR_COUNT] {
        std::array::from_fn(|_| self.uniform(lo, hi))
    }
}

/// A validated plant; panics on a parameter error (tests use valid airframes).
pub fn plant(airframe: Airframe, state: RigidBodyState) -> Hexacopter {
    Hexacopter::new(airframe, state).expect("valid airframe").0
}

/// The default airframe (Table 3, g = 9.81) at rest at `(0, 0, z)`, all rotors at hover.
pub fn hovering_plant(z: f64) -> Hexacopter {
    let airframe = Airframe::default();
    let mut p = plant(airframe, RigidBodyState::at_rest(Vector3::new(0.0, 0.0, z)));
    p.set_rotor_speeds(&[airframe.hover_speed(); ROTOR_COUNT])
        .unwrap();
    p
}

/// Unequal rotor speeds (rad/s) near hover that give roll, pitch and yaw
/// torques together and a non-zero rotor angular momentum. The differences are
/// small on purpose: with [`tumbling_state`] the body rates stay below ~3.5 rad/s
/// for seconds (larger imbalances spin the light pitch axis up to tens of rad/s
/// within 1 s).
pub const TUMBLING_SPEEDS: [f64; ROTOR_COUNT] = [281.0, 275.0, 279.0, 276.0, 278.0, 282.0];

/// A tumbling state: tilted attitude, rates about all three axes, moving.
pub fn tumbling_state() -> RigidBodyState {
    RigidBodyState {
        position: Vector3::new(1.0, -2.0, 50.0),
        velocity: Vector3::new(0.5, -0.3, 1.0),
        attitude: EulerAngles {
            roll: 0.3,
            pitch: -0.2,
            yaw: 0.5,
        }
        .to_quaternion(),
        rates: Vector3::new(2.0, -1.5, 1.0),
    }
}

/// The default airframe tumbling in free space (ground off) with [`TUMBLING_SPEEDS`].
pub fn tumbling_plant() -> Hexacopter {
    let mut p = plant(Airframe::default(), tumbling_state());
    p.ground.enabled = false;
    p.set_rotor_speeds(&TUMBLING_SPEEDS).unwrap();
    p
}

/// The 13 states of the plant.
pub fn state_array(p: &Hexacopter) -> [f64; STATE_COUNT] {
    p.state().to_array()
}

/// Largest absolute component difference.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Largest absolute component.
pub fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Unit quaternion from ZYX Euler angles (rad).
pub fn quat(roll: f64, pitch: f64, yaw: f64) -> Quaternion<f64> {
    EulerAngles { roll, pitch, yaw }.to_quaternion()
}

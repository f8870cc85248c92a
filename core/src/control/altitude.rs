//! Altitude control, paper eqs. (32)-(33): a cascade z -> vz -> thrust.
//!
//! - Outer PID on z (eq. 32): `vz_ref = Kp e_z + Ki int(e_z) - Kd vz`, the
//!   derivative taken on the measured vertical velocity (exact, no differencing
//!   noise), bounded to `+-vz_max` so that a far set point means a steady climb
//!   or descent rather than an ever larger thrust.
//! - Inner PI on vz (eq. 33): `a_cmd = Kp e_vz + Ki int(e_vz)`, a vertical
//!   acceleration (m/s^2), bounded to `[-a_max, a_max]`, `a_max <= g` downward
//!   (thrust can't be negative) and `<= T_max / m - g` upward.
//! - Thrust (eq. 24 solved for T): `T = m (g + a_cmd) / (cos roll cos pitch)`;
//!   dividing by the tilt keeps the vertical thrust component right while the
//!   vehicle leans. The cosine product is floored (at `cos 60 deg` by default)
//!   so that a large tilt can't ask for unbounded thrust; T is bounded to
//!   `[0, T_max]`, `T_max = 6 C_T w_max^2`.
//! - Beyond that tilt (`c = cos roll cos pitch` below the floor `c_min`),
//!   compensating makes no sense any more: near 90 deg the thrust no longer
//!   lifts, and upside down more thrust only drives the vehicle into the
//!   ground. What matters there is turning back, and since the allocation
//!   keeps thrust before torque, a thrust near T_max would leave no torque at
//!   all. So from `c = c_min` down to `c = 0` the thrust blends linearly from
//!   the floored value to at most `T_max / 2`, where the rotors have the most
//!   room for torque both ways, and stays there for `c <= 0`. (Measured: from
//!   179 deg roll at 100 m, hover set point, the vehicle is within 20 deg of
//!   level after 2 s, 15 m lower; with the plain floor the thrust stays at
//!   T_max, no torque is left, and it falls the 100 m upside down.)

use serde::{Deserialize, Serialize};

use super::pid::{Pid, PidGains};
use crate::math;

/// Vertical velocity set point and acceleration command of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AltitudeOutput {
    /// Vertical velocity set point of the outer loop (m/s), earth frame, up positive.
    pub vz_ref: f64,
    /// Vertical acceleration command of the inner loop (m/s^2).
    pub accel_cmd: f64,
}

/// Vehicle data the thrust computation needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustModel {
    /// Mass m (kg).
    pub mass: f64,
    /// Gravitational acceleration g (m/s^2).
    pub g: f64,
    /// Largest total thrust T_max (N).
    pub thrust_max: f64,
    /// Floor of `cos roll cos pitch` in the tilt compensation (1).
    pub tilt_cos_min: f64,
}

impl ThrustModel {
    /// `T = m (g + a) / (cos roll cos pitch)` (N), with the floor and the
    /// beyond-the-floor blend toward `T_max / 2` of the module docs; in `[0, T_max]`.
    pub fn thrust(&self, accel_cmd: f64, roll: f64, pitch: f64) -> f64 {
        self.thrust_of_cosines(accel_cmd, math::cos(roll), math::cos(pitch))
    }

    /// [`Self::thrust`] from cos(roll) and cos(pitch).
    pub fn thrust_of_cosines(&self, accel_cmd: f64, cos_roll: f64, cos_pitch: f64) -> f64 {
        let tilt_cos = cos_roll * cos_pitch;
        let floor = self.tilt_cos_min;
        let thrust = if tilt_cos >= floor {
            self.mass * (self.g + accel_cmd) / tilt_cos
        } else {
            let floored = self.mass * (self.g + accel_cmd) / floor;
            let recovery = floored.min(0.5 * self.thrust_max);
            let weight = if floor > 0.0 {
                tilt_cos.max(0.0) / floor
            } else {
                0.0
            };
            floored * weight + recovery * (1.0 - weight)
        };
        if thrust.is_nan() {
            0.0
        } else {
            thrust.clamp(0.0, self.thrust_max)
        }
    }
}

/// The z -> vz cascade.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AltitudeController {
    /// Outer loop on z, output vz_ref (m/s); eq. (32).
    pub z: Pid,
    /// Inner loop on vz, output a_cmd (m/s^2); eq. (33).
    pub vz: Pid,
}

impl AltitudeController {
    /// Outer gains `z` (Kp 1/s, Ki 1/s^2, Kd 1), inner gains `vz` (Kp 1/s,
    /// Ki 1/s^2); `vz_max` (m/s) bounds the velocity set point and
    /// `[accel_min, accel_max]` (m/s^2) the acceleration command.
    pub fn new(z: PidGains, vz: PidGains, vz_max: f64, accel_min: f64, accel_max: f64) -> Self {
        Self {
            z: Pid::new(z, -vz_max, vz_max),
            vz: Pid::new(vz, accel_min, accel_max),
        }
    }

    /// One sample: set point `z_ref` (m), measured `z` (m) and `vz` (m/s),
    /// sample period `dt` (s). The thrust follows from
    /// [`ThrustModel::thrust`] with the returned acceleration command.
    pub fn update(&mut self, z_ref: f64, z: f64, vz: f64, dt: f64) -> AltitudeOutput {
        // (32): derivative on the measurement, whose rate vz is measured.
        let vz_ref = self.z.update(z_ref, z, vz, dt);
        // (33): PI; a D gain, if set, acts on the differenced vz.
        let accel_cmd = self.vz.update_differencing(vz_ref, vz, dt);
        AltitudeOutput { vz_ref, accel_cmd }
    }

    /// Forgets both loops' integrals and history.
    pub fn reset(&mut self) {
        self.z.reset();
        self.vz.reset();
    }
}

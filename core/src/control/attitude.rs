//! Attitude control: one PID per Euler angle, output a body torque (N m).
//!
//! `tau_k = Kp e_k + Ki int(e_k) - Kd d(angle_k)/dt`, k = roll, pitch, yaw,
//! with `e = angle_ref - angle` (yaw error wrapped to (-pi, pi], so that a
//! heading change never goes the long way round; roll likewise, which only
//! matters far beyond any sensible tilt).
//!
//! **The PID output is the torque itself** (Kp in N m/rad, Ki in N m/(rad s),
//! Kd in N m s/rad), as in the paper, where the attitude PIDs feed the
//! allocation directly. The alternative, an angular acceleration multiplied by
//! the inertia, was weighed with the paper's gains on this airframe (linear
//! closed loop `J s^3 + Kd s^2 + Kp s + Ki` against `s^3 + Kd s^2 + Kp s + Ki`,
//! 10 deg steps):
//!
//! | gains | axis | torque: overshoot, 5 % settling | J x acceleration |
//! |---|---|---|---|
//! | Table 2 | roll  | 17.9 %, 7.7 s | 24.2 %, 7.1 s |
//! | Table 2 | pitch | 20.2 %, 7.4 s | 27.5 %, 6.7 s |
//! | Table 2 | yaw   | 19.2 %, 7.9 s | 24.1 %, 7.4 s |
//! | Table 5 | all   | about 6 %, 4.8 s | 11.8 %, 4.4 s |
//!
//! Both meet the project's limits (overshoot < 35 %, within 5 % in ~8 s);
//! torque output has the smaller overshoot, which matters most in position
//! mode, where the tilt set point can sit on its limit and attitude overshoot
//! would be tilt beyond it. Measured in the closed loop of scenario 4.1
//! (Table 2, 1 ms samples): overshoot roll 17.9 %, pitch 20.2 %, yaw 19.1 %;
//! last outside 0.5 deg of the set point 7.7 s, 7.4 s and 9.9 s after the step
//! (for the 45 deg yaw step 0.5 deg is 1.1 %, not 5 %). With these gains and inertias
//! (Kd^2 >> 4 J Kp), the dynamics are dominated by `Kd s^2 + Kp s + Ki`, which
//! is why they hardly depend on J and why the gains work on every axis.
//!
//! The derivative acts on the measurement, as in eq. (32): the Euler angle
//! rates, computed exactly from the measured body rates by the ZYX kinematics
//! rather than differenced. Damping Euler rates instead of body rates keeps
//! the Euler angles themselves still during a yaw manoeuvre while tilted
//! (there, holding roll needs a body roll rate p = -r cos(roll) tan(pitch)).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::pid::{Pid, PidGains};
use crate::math;
use crate::model::euler::wrap_angle;
use crate::model::EulerAngles;

/// |cos pitch| is floored here in the yaw-rate kinematics (a pitch within
/// 0.06 deg of +-90 deg), where the Euler rates are undefined.
const COS_PITCH_MIN: f64 = 1e-3;

/// Sines and cosines of a measured roll, pitch and yaw. The Euler-rate
/// kinematics, the thrust's tilt compensation and the horizontal loops'
/// rotation into the heading all need them: a sample takes them once, from
/// the quaternion's components where it has one ([`Tilt::of_quaternion`]:
/// two square roots and four divisions instead of three `sin_cos`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tilt {
    /// sin(roll), cos(roll).
    pub roll: (f64, f64),
    /// sin(pitch), cos(pitch).
    pub pitch: (f64, f64),
    /// sin(yaw), cos(yaw).
    pub yaw: (f64, f64),
}

impl Tilt {
    /// The sines and cosines of `angles`.
    pub fn of(angles: &EulerAngles) -> Self {
        Self {
            roll: math::sin_cos(angles.roll),
            pitch: math::sin_cos(angles.pitch),
            yaw: math::sin_cos(angles.yaw),
        }
    }

    /// The sines and cosines of the ZYX angles of the unit quaternion `q`,
    /// whose angles are `angles` ([`EulerAngles::from_quaternion`]), from the
    /// same components the angles' `atan2` take: `(a, b) = cos(pitch)
    /// (sin roll, cos roll)`, `(c, d) = cos(pitch) (sin yaw, cos yaw)`, so each
    /// pair divided by its length. Within a few ulp of `sin_cos` of the
    /// angles. At gimbal lock (where [`EulerAngles::from_quaternion`] sets the
    /// roll to 0) the sines of `angles` themselves.
    pub fn of_quaternion(q: &nalgebra::Quaternion<f64>, angles: &EulerAngles) -> Self {
        let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
        let (a, b) = (2.0 * (q0 * q1 + q2 * q3), 1.0 - 2.0 * (q1 * q1 + q2 * q2));
        let (c, d) = (2.0 * (q0 * q3 + q1 * q2), 1.0 - 2.0 * (q2 * q2 + q3 * q3));
        let sin_pitch = 2.0 * (q0 * q2 - q1 * q3);
        let (roll_length, yaw_length) = ((a * a + b * b).sqrt(), (c * c + d * d).sqrt());
        // At gimbal lock the pairs' lengths (cos pitch) vanish; NaN components
        // (a corrupt state) take the same way, and `of` passes them on.
        if !(sin_pitch.abs() < crate::model::euler::GIMBAL_LOCK && roll_length > 0.0 && yaw_length > 0.0) {
            return Self::of(angles);
        }
        Self {
            roll: (a / roll_length, b / roll_length),
            pitch: (sin_pitch, roll_length),
            yaw: (c / yaw_length, d / yaw_length),
        }
    }
}

/// ZYX Euler angle rates (rad/s) from body rates `(p, q, r)` (rad/s).
pub fn euler_rates(angles: &EulerAngles, body_rates: &Vector3<f64>) -> Vector3<f64> {
    euler_rates_of(&Tilt::of(angles), body_rates)
}

/// [`euler_rates`] from the sines and cosines of the angles.
fn euler_rates_of(tilt: &Tilt, body_rates: &Vector3<f64>) -> Vector3<f64> {
    let (sin_roll, cos_roll) = tilt.roll;
    let cos_pitch = tilt.pitch.1.max(COS_PITCH_MIN);
    let tan_pitch = tilt.pitch.0 / cos_pitch;
    let (p, q, r) = (body_rates.x, body_rates.y, body_rates.z);
    let about_z = q * sin_roll + r * cos_roll;
    Vector3::new(
        p + about_z * tan_pitch,
        q * cos_roll - r * sin_roll,
        about_z / cos_pitch,
    )
}

/// The three attitude PIDs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AttitudeController {
    /// Roll loop, output tau_roll (N m).
    pub roll: Pid,
    /// Pitch loop, output tau_pitch (N m).
    pub pitch: Pid,
    /// Yaw loop, output tau_yaw (N m).
    pub yaw: Pid,
}

impl AttitudeController {
    /// Gains per axis (Kp N m/rad, Ki N m/(rad s), Kd N m s/rad); the outputs
    /// are bounded to `+-torque_max` (N m), which is also what the integrators'
    /// anti-windup treats as saturation.
    pub fn new(roll: PidGains, pitch: PidGains, yaw: PidGains, torque_max: [f64; 3]) -> Self {
        let [x, y, z] = torque_max;
        Self {
            roll: Pid::new(roll, -x, x),
            pitch: Pid::new(pitch, -y, y),
            yaw: Pid::new(yaw, -z, z),
        }
    }

    /// Body torques (N m) for set points `reference` (rad) given the measured
    /// angles (rad) and body rates (rad/s); `dt` is the sample period (s).
    pub fn update(
        &mut self,
        reference: &EulerAngles,
        measured: &EulerAngles,
        body_rates: &Vector3<f64>,
        dt: f64,
    ) -> Vector3<f64> {
        self.update_with_tilt(reference, measured, &Tilt::of(measured), body_rates, dt)
    }

    /// [`Self::update`] with the sines and cosines of the measured roll and
    /// pitch already taken.
    pub fn update_with_tilt(
        &mut self,
        reference: &EulerAngles,
        measured: &EulerAngles,
        tilt: &Tilt,
        body_rates: &Vector3<f64>,
        dt: f64,
    ) -> Vector3<f64> {
        let rates = euler_rates_of(tilt, body_rates);
        Vector3::new(
            self.roll
                .update_error(wrap_angle(reference.roll - measured.roll), rates.x, dt),
            self.pitch
                .update_error(reference.pitch - measured.pitch, rates.y, dt),
            self.yaw
                .update_error(wrap_angle(reference.yaw - measured.yaw), rates.z, dt),
        )
    }

    /// Forgets the three integrals.
    pub fn reset(&mut self) {
        self.roll.reset();
        self.pitch.reset();
        self.yaw.reset();
    }
}

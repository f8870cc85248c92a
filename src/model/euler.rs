//! ZYX (aerospace) Euler angles from the attitude quaternion, outputs only.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::Quaternion;

/// Roll, pitch, yaw (rad) with R = Rz(yaw) Ry(pitch) Rx(roll) = Q(q) (eq. 3).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EulerAngles {
    /// Rotation about body x (rad), in (-pi, pi].
    pub roll: f64,
    /// Rotation about the intermediate y axis (rad), in [-pi/2, pi/2].
    pub pitch: f64,
    /// Rotation about earth z (rad), in (-pi, pi].
    pub yaw: f64,
}

/// Closer than this to |sin(pitch)| = 1, roll and yaw are not separable and
/// the angle is attributed to yaw alone (roll = 0).
const GIMBAL_LOCK: f64 = 1.0 - 1e-12;

impl EulerAngles {
    /// Angles of a unit quaternion (scalar first). At pitch = +-90 deg, where
    /// only yaw - roll (or yaw + roll) is defined, roll is 0 and yaw takes it all.
    pub fn from_quaternion(q: &Quaternion<f64>) -> Self {
        let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
        let sin_pitch = 2.0 * (q0 * q2 - q1 * q3);
        if sin_pitch.abs() >= GIMBAL_LOCK {
            return Self {
                roll: 0.0,
                pitch: FRAC_PI_2.copysign(sin_pitch),
                yaw: wrap_angle(2.0 * q3.atan2(q0)),
            };
        }
        Self {
            roll: (2.0 * (q0 * q1 + q2 * q3)).atan2(1.0 - 2.0 * (q1 * q1 + q2 * q2)),
            pitch: sin_pitch.asin(),
            yaw: (2.0 * (q0 * q3 + q1 * q2)).atan2(1.0 - 2.0 * (q2 * q2 + q3 * q3)),
        }
    }

    /// The unit quaternion of these angles, qz(yaw) qy(pitch) qx(roll).
    pub fn to_quaternion(&self) -> Quaternion<f64> {
        let (sr, cr) = (0.5 * self.roll).sin_cos();
        let (sp, cp) = (0.5 * self.pitch).sin_cos();
        let (sy, cy) = (0.5 * self.yaw).sin_cos();
        Quaternion::new(
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        )
    }
}

/// Wraps an angle (rad) to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

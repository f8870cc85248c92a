//! ZYX (aerospace) Euler angles from the attitude quaternion, outputs only.
//!
//! [`EulerAngles::from_quaternion`] is generic over the scalar so that the
//! Jacobians of [`super::jacobian`] can differentiate it with dual numbers; its
//! `f64` instantiation returns the same bits as the plain `f64` formulas.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{convert, convert_unchecked, ComplexField, Quaternion, RealField};
use serde::{Deserialize, Serialize};

use crate::math::{self, InverseTrig};

/// Roll, pitch, yaw (rad) with R = Rz(yaw) Ry(pitch) Rx(roll) = Q(q) (eq. 3),
/// in scalar `T` (`f64` unless differentiating).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EulerAngles<T = f64> {
    /// Rotation about body x (rad), in (-pi, pi].
    pub roll: T,
    /// Rotation about the intermediate y axis (rad), in [-pi/2, pi/2].
    pub pitch: T,
    /// Rotation about earth z (rad), in (-pi, pi].
    pub yaw: T,
}

// Written by hand for f64 only, not derived for every T: with a single impl,
// `EulerAngles::default()` still infers the scalar at call sites that give no
// other hint (a derived generic impl would make them ambiguous).
impl Default for EulerAngles {
    fn default() -> Self {
        Self {
            roll: 0.0,
            pitch: 0.0,
            yaw: 0.0,
        }
    }
}

/// Closer than this to |sin(pitch)| = 1, roll and yaw are not separable and
/// the angle is attributed to yaw alone (roll = 0).
pub(crate) const GIMBAL_LOCK: f64 = 1.0 - 1e-12;

impl<T: InverseTrig> EulerAngles<T> {
    /// Angles of a unit quaternion (scalar first). At pitch = +-90 deg, where
    /// only yaw - roll (or yaw + roll) is defined, roll is 0 and yaw takes it all.
    ///
    /// With dual numbers the tangents are those of these formulas, for the
    /// quaternion as given (an unnormalized q is not rescaled first). Inside
    /// the gimbal-lock band they are the tangents of the band's own formulas
    /// (roll and pitch constant), since the angles are not differentiable there.
    pub fn from_quaternion(q: &Quaternion<T>) -> Self {
        let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
        let one = T::one();
        let two: T = convert(2.0);
        let sin_pitch = two * (q0 * q2 - q1 * q3);
        if ComplexField::abs(sin_pitch) >= convert(GIMBAL_LOCK) {
            // Not T::frac_pi_2(): num-dual 0.11 returns pi/4 from it.
            let pitch: T = convert(FRAC_PI_2);
            return Self {
                roll: T::zero(),
                pitch: pitch.copysign(sin_pitch),
                yaw: wrap_angle_generic(two * atan2(q3, q0)),
            };
        }
        Self {
            roll: atan2(two * (q0 * q1 + q2 * q3), one - two * (q1 * q1 + q2 * q2)),
            pitch: sin_pitch.asin_of(),
            yaw: atan2(two * (q0 * q3 + q1 * q2), one - two * (q2 * q2 + q3 * q3)),
        }
    }
}

impl EulerAngles {
    /// The unit quaternion of these angles, qz(yaw) qy(pitch) qx(roll).
    pub fn to_quaternion(&self) -> Quaternion<f64> {
        let (sr, cr) = math::sin_cos(0.5 * self.roll);
        let (sp, cp) = math::sin_cos(0.5 * self.pitch);
        let (sy, cy) = math::sin_cos(0.5 * self.yaw);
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
    const TAU: f64 = 2.0 * PI;
    // Within one turn a % TAU is a itself, so rem_euclid is at most the one
    // addition it makes for a negative remainder: the same bits without the
    // fmod call (the attitude loop wraps two errors every sample).
    let w = if a.abs() < TAU {
        if a < 0.0 {
            a + TAU
        } else {
            a
        }
    } else {
        a.rem_euclid(TAU)
    };
    if w > PI {
        w - TAU
    } else {
        w
    }
}

/// The real part of `v` as f64: RealField has no such operation, but the
/// unchecked conversion to f64 is one for dual numbers (it drops the dual
/// part) and the identity for f64.
fn real_part<T: RealField>(v: T) -> f64 {
    convert_unchecked(v)
}

/// The value of `value` with the tangent (dual part) of `tangent`.
///
/// For f64 this is `value - (t - t)` = `value - 0.0`, which is `value` bit for
/// bit (also for -0.0) whenever `tangent` is finite.
fn with_tangent_of<T: RealField + Copy>(value: T, tangent: T) -> T {
    let constant = |v: T| -> T { convert(real_part(v)) };
    constant(value) - (constant(tangent) - tangent)
}

/// `y.atan2(x)`, with a tangent that stays finite where x is 0.
///
/// num-dual differentiates atan2 as atan(y / x), which is NaN at x = 0
/// (roll or yaw exactly +-90 deg, e.g. q = (1/2, 1/2, 1/2, 1/2)) and
/// ill-conditioned near it. Where |y| > |x| the same angle is
/// +-pi/2 - atan(x / y), whose tangent is well-conditioned; the value is still
/// `y.atan2(x)`, so f64 results are unchanged.
fn atan2<T: InverseTrig>(y: T, x: T) -> T {
    let angle = T::atan2_of(y, x);
    if ComplexField::abs(x) >= ComplexField::abs(y) {
        return angle;
    }
    with_tangent_of(angle, -(x / y).atan_of())
}

/// [`wrap_angle`] for any scalar: wrapping only adds a multiple of 2 pi, so the
/// tangent passes through unchanged (dual numbers have no `%` to do it directly).
fn wrap_angle_generic<T: RealField + Copy>(a: T) -> T {
    with_tangent_of(convert(wrap_angle(real_part(a))), a)
}

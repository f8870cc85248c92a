//! Horizontal control, paper eqs. (34)-(35): a cascade (x, y) -> (vx, vy) ->
//! (roll, pitch) set points, worked in the earth frame and rotated into the
//! heading by the measured yaw.
//!
//! - Outer PID per axis (eq. 34): `v_ref = Kp e + Ki int(e) - Kd v`, the
//!   derivative on the measured velocity; the horizontal vector `v_ref` is
//!   bounded to `|v_ref| <= v_max`, scaling both components together so the
//!   vehicle flies straight at the set point instead of at 45 deg first. (Each
//!   loop's anti-windup sees only its own +-v_max, so in the band where the
//!   vector is limited but neither component is, a nonzero Ki still
//!   integrates; the integral stays bounded by v_max.)
//! - Inner PD per axis (eq. 35), output a tilt in rad, **taken directly as the
//!   angle set point** (the paper's "desired roll and pitch angles"). Read as
//!   an acceleration instead (angle = atan(a/g)), Table 6's gains would give
//!   a velocity loop with a 5 s time constant, too slow for the paper's "after
//!   10 s the hexacopter almost reached the set point"; as angles, a tilt u
//!   gives an acceleration of about g u, and the loop closes near 1 rad/s.
//! - The inner D acts on the measurement, `-Kd d(v)/dt`, with `dv/dt` the
//!   backward difference of the measured velocity (0 on the first sample),
//!   instead of eq. (35)'s `+Kd d(e)/dt`. The two agree whenever `v_ref` is
//!   constant (e.g. at the velocity limit); where they differ, the set point's
//!   derivative only adds a kick: a step of `x_ref` steps `v_ref`, which eq.
//!   (35) would turn into a one-sample spike of `Kd dv_ref / dt`, pinning the
//!   tilt at its limit for a sample and scaling with the sample rate.
//! - Rotation into the heading frame (conventions.md: positive pitch
//!   accelerates toward body +x, positive roll toward body -y):
//!   `u_fwd = cos(yaw) u_x + sin(yaw) u_y`, `u_left = -sin(yaw) u_x + cos(yaw) u_y`,
//!   `pitch_ref = u_fwd`, `roll_ref = -u_left`.
//! - Tilt limit: each inner loop is bounded to `+-tilt_max`, and the pair
//!   `(roll_ref, pitch_ref)` to `hypot <= tilt_max`, which bounds the true tilt
//!   `acos(cos roll cos pitch)` too (it never exceeds the hypotenuse).

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::pid::{Pid, PidGains};
use crate::math;

/// Scales `(roll, pitch)` (rad) down so that `hypot(roll, pitch) <= tilt_max`;
/// this also bounds the tilt of the thrust axis, `acos(cos roll cos pitch)`.
pub fn limit_tilt(roll: f64, pitch: f64, tilt_max: f64) -> (f64, f64) {
    let tilt_max = tilt_max.max(0.0);
    // Angles are far from hypot's overflow and underflow: the plain root.
    let norm = (roll * roll + pitch * pitch).sqrt();
    if norm > tilt_max {
        let scale = tilt_max / norm;
        (roll * scale, pitch * scale)
    } else {
        (roll, pitch)
    }
}

/// Scales a vector down to a norm of at most `max`.
fn limit_norm(v: Vector2<f64>, max: f64) -> Vector2<f64> {
    let norm = v.norm();
    if norm > max {
        v * (max.max(0.0) / norm)
    } else {
        v
    }
}

/// Set points of one sample of the horizontal cascade.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HorizontalOutput {
    /// Earth-frame velocity set point (vx_ref, vy_ref) of the outer loops (m/s).
    pub velocity_ref: Vector2<f64>,
    /// Roll set point (rad).
    pub roll_ref: f64,
    /// Pitch set point (rad).
    pub pitch_ref: f64,
}

/// The (x, y) -> (vx, vy) -> (roll, pitch) cascade.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HorizontalController {
    /// Outer loop on x, output vx_ref (m/s); eq. (34).
    pub x: Pid,
    /// Outer loop on y, output vy_ref (m/s); eq. (34).
    pub y: Pid,
    /// Inner loop on vx, output a tilt toward +x (rad); eq. (35).
    pub vx: Pid,
    /// Inner loop on vy, output a tilt toward +y (rad); eq. (35).
    pub vy: Pid,
    velocity_max: f64,
    tilt_max: f64,
}

impl HorizontalController {
    /// Outer gains `x`, `y` (Kp 1/s, Ki 1/s^2, Kd 1), inner gains `vx`, `vy`
    /// (Kp rad/(m/s), Ki rad/m, Kd rad/(m/s^2)); `velocity_max` (m/s) bounds
    /// |v_ref| and `tilt_max` (rad) the tilt set point.
    pub fn new(
        x: PidGains,
        y: PidGains,
        vx: PidGains,
        vy: PidGains,
        velocity_max: f64,
        tilt_max: f64,
    ) -> Self {
        let mut controller = Self {
            x: Pid::new(x, 0.0, 0.0),
            y: Pid::new(y, 0.0, 0.0),
            vx: Pid::new(vx, 0.0, 0.0),
            vy: Pid::new(vy, 0.0, 0.0),
            velocity_max: 0.0,
            tilt_max: 0.0,
        };
        controller.set_limits(velocity_max, tilt_max);
        controller
    }

    /// Changes the velocity (m/s) and tilt (rad) limits.
    pub fn set_limits(&mut self, velocity_max: f64, tilt_max: f64) {
        self.velocity_max = velocity_max.abs();
        self.tilt_max = tilt_max.abs();
        for pid in [&mut self.x, &mut self.y] {
            pid.set_limits(-self.velocity_max, self.velocity_max);
        }
        for pid in [&mut self.vx, &mut self.vy] {
            pid.set_limits(-self.tilt_max, self.tilt_max);
        }
    }

    /// One sample: set point `reference` (x_ref, y_ref) (m), measured earth
    /// position (m) and velocity (m/s), measured `yaw` (rad), sample period `dt` (s).
    // Inlined into the cascade, its one caller: returned through memory, the
    // velocity set point's two 8-byte stores were read back as one 16-byte
    // load, a store-forwarding stall at every sample.
    #[inline]
    pub fn update(
        &mut self,
        reference: Vector2<f64>,
        position: Vector2<f64>,
        velocity: Vector2<f64>,
        yaw: f64,
        dt: f64,
    ) -> HorizontalOutput {
        self.update_with_heading(reference, position, velocity, math::sin_cos(yaw), dt)
    }

    /// [`Self::update`] with the heading as `(sin yaw, cos yaw)`.
    pub fn update_with_heading(
        &mut self,
        reference: Vector2<f64>,
        position: Vector2<f64>,
        velocity: Vector2<f64>,
        (sin_yaw, cos_yaw): (f64, f64),
        dt: f64,
    ) -> HorizontalOutput {
        // (34), derivative on the measured velocity. The vector limit acts on
        // the loops' unclamped outputs, so that a far set point is approached
        // in a straight line; each loop's own clamp at +-v_max only serves its
        // anti-windup (and covers infinite outputs, which have no direction).
        let clamped = Vector2::new(
            self.x.update(reference.x, position.x, velocity.x, dt),
            self.y.update(reference.y, position.y, velocity.y, dt),
        );
        let unclamped = Vector2::new(self.x.unsaturated(), self.y.unsaturated());
        let velocity_ref = if unclamped.norm().is_finite() {
            limit_norm(unclamped, self.velocity_max)
        } else {
            limit_norm(clamped, self.velocity_max)
        };
        // (35), derivative on the differenced measured velocity (see module docs).
        let ux = self.vx.update_differencing(velocity_ref.x, velocity.x, dt);
        let uy = self.vy.update_differencing(velocity_ref.y, velocity.y, dt);
        let forward = cos_yaw * ux + sin_yaw * uy;
        let left = -sin_yaw * ux + cos_yaw * uy;
        let (roll_ref, pitch_ref) = limit_tilt(-left, forward, self.tilt_max);
        HorizontalOutput {
            velocity_ref,
            roll_ref,
            pitch_ref,
        }
    }

    /// Forgets all four loops' integrals and history.
    pub fn reset(&mut self) {
        self.x.reset();
        self.y.reset();
        self.vx.reset();
        self.vy.reset();
    }
}

//! The 13-state quaternion Newton-Euler rigid body (paper section 3, with the
//! corrections of conventions.md).
//!
//! The right-hand side is generic over the scalar `T` so that the same code,
//! instantiated with dual numbers, gives the exact Jacobians of
//! [`super::jacobian`]; the plant uses the `f64` instantiation, which is the
//! default type parameter everywhere, so `RigidBodyState` means
//! `RigidBodyState<f64>`.

use nalgebra::{convert, Matrix3, Quaternion, RealField, Scalar, Vector3};
use serde::{Deserialize, Serialize};

use super::integrator::OdeState;

/// Position, velocity, attitude and body rates of the vehicle, in scalar `T`
/// (`f64` for simulation, a dual number for derivatives).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RigidBodyState<T: Scalar = f64> {
    /// Position xi in the earth frame, z up (m).
    pub position: Vector3<T>,
    /// Velocity d(xi)/dt in the earth frame (m/s).
    pub velocity: Vector3<T>,
    /// Unit quaternion body -> earth; nalgebra stores it as (i, j, k, w),
    /// the paper writes (q0, q1, q2, q3) = (w, i, j, k).
    pub attitude: Quaternion<T>,
    /// Body rates nu = (p, q, r) (rad/s).
    pub rates: Vector3<T>,
}

/// Number of scalar states.
pub const STATE_COUNT: usize = 13;

// Kept on the f64 state only: a generic `at_rest(Vector3::zeros())` would leave
// the scalar to inference at every call site.
impl RigidBodyState {
    /// At rest at `position`, level, nose along earth +x.
    pub fn at_rest(position: Vector3<f64>) -> Self {
        Self {
            position,
            velocity: Vector3::zeros(),
            attitude: Quaternion::identity(),
            rates: Vector3::zeros(),
        }
    }

    /// Rescales the quaternion to unit norm (it drifts by the integrator's
    /// error, and an external integrator may hand over any length). A norm that
    /// overflows or underflows is handled by scaling by the largest component
    /// first; the usual case is one division. A zero quaternion stays zero.
    #[inline]
    pub fn normalize_attitude(&mut self) {
        let norm = self.attitude.norm();
        if norm.is_normal() && norm.is_finite() {
            self.attitude /= norm;
        } else {
            self.normalize_attitude_by_largest();
        }
    }

    /// The rare case of [`Self::normalize_attitude`], kept out of line so
    /// that the usual one inlines into the integrator's loop as one division.
    #[cold]
    fn normalize_attitude_by_largest(&mut self) {
        let largest = self.attitude.coords.amax();
        if largest > 0.0 && largest.is_finite() {
            self.attitude /= largest;
            self.attitude /= self.attitude.norm();
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

impl<T: RealField + Copy> RigidBodyState<T> {
    /// Every component zero (a time derivative of nothing moving).
    pub fn zero() -> Self {
        let zero = T::zero();
        Self {
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            attitude: Quaternion::new(zero, zero, zero, zero),
            rates: Vector3::zeros(),
        }
    }

    /// The states in the order x, y, z, vx, vy, vz, q0, q1, q2, q3, p, q, r
    /// (the row and column order of the Jacobians).
    pub fn to_array(&self) -> [T; STATE_COUNT] {
        let (p, v, q, w) = (self.position, self.velocity, self.attitude, self.rates);
        [p.x, p.y, p.z, v.x, v.y, v.z, q.w, q.i, q.j, q.k, w.x, w.y, w.z]
    }

    /// Inverse of [`Self::to_array`].
    pub fn from_array(a: &[T; STATE_COUNT]) -> Self {
        Self {
            position: Vector3::new(a[0], a[1], a[2]),
            velocity: Vector3::new(a[3], a[4], a[5]),
            attitude: Quaternion::new(a[6], a[7], a[8], a[9]),
            rates: Vector3::new(a[10], a[11], a[12]),
        }
    }
}

impl OdeState for RigidBodyState {
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        Self {
            position: self.position + k.position * h,
            velocity: self.velocity + k.velocity * h,
            attitude: self.attitude + k.attitude * h,
            rates: self.rates + k.rates * h,
        }
    }
}

/// Q(q) of eq. (11): maps body vectors to the earth frame. Written out for
/// any quaternion, so an unnormalized q gives the formula's value, not a rotation.
pub fn rotation_matrix<T: RealField + Copy>(q: &Quaternion<T>) -> Matrix3<T> {
    let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
    // For f64 `convert` is the identity, so this is the literal 2.0 and the
    // products round exactly as before the scalar became generic.
    let two: T = convert(2.0);
    Matrix3::new(
        q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3,
        two * (q1 * q2 - q0 * q3),
        two * (q0 * q2 + q1 * q3),
        two * (q1 * q2 + q0 * q3),
        q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3,
        two * (q2 * q3 - q0 * q1),
        two * (q1 * q3 - q0 * q2),
        two * (q0 * q1 + q2 * q3),
        q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3,
    )
}

/// Body +z axis in the earth frame: the third column of Q(q), the thrust
/// direction of eq. (26) (and of eq. (31) with its x-row typo corrected).
pub fn body_z_in_earth<T: RealField + Copy>(q: &Quaternion<T>) -> Vector3<T> {
    let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
    let two: T = convert(2.0);
    Vector3::new(
        two * (q0 * q2 + q1 * q3),
        two * (q2 * q3 - q0 * q1),
        q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3,
    )
}

/// Everything the right-hand side needs besides the state, in scalar `T`
/// (`f64` for simulation, a dual number for derivatives): the rotors' wrench,
/// their angular momentum and its rate, and the forces and torques of the
/// effects beyond the paper (drag, external loads). With `extras` false the
/// last three are absent and [`derivative`] is the paper's model, operation
/// for operation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Loads<T: Scalar = f64> {
    /// Total thrust T along body +z, eq. (17) with rotor health (N).
    pub thrust: T,
    /// Body torque (N m): the rotors' (18), (19), (21), plus with `extras` the
    /// rotor-drag moments and the external torque.
    pub torque: Vector3<T>,
    /// Rotor angular momentum h along body +z, sum_i s_i J_i w_i with each
    /// rotor's inertia J_i after its health; J_r sum_i s_i w_i = -J_r w_r
    /// (eq. 22) with every rotor intact (kg m^2/s).
    pub rotor_momentum: T,
    /// dh/dt = sum_i s_i J_i dw_i/dt along body +z (kg m^2/s^2): non-zero
    /// only with motor dynamics.
    pub rotor_momentum_rate: T,
    /// Force in the body frame besides the thrust: body and rotor drag (N).
    pub force_body: Vector3<T>,
    /// Force in the earth frame besides gravity: the external force (N).
    pub force_earth: Vector3<T>,
    /// Whether the rate, the two forces (and the extra torque) are in use.
    pub extras: bool,
}

impl<T: RealField + Copy> Loads<T> {
    /// The paper's loads: a wrench and a rotor momentum, nothing else.
    pub fn paper(thrust: T, torque: Vector3<T>, rotor_momentum: T) -> Self {
        Self {
            thrust,
            torque,
            rotor_momentum,
            rotor_momentum_rate: T::zero(),
            force_body: Vector3::zeros(),
            force_earth: Vector3::zeros(),
            extras: false,
        }
    }

    /// The force besides gravity in the earth frame (N), at attitude `q`:
    /// thrust, drag and external force.
    pub fn force_in_earth(&self, q: &Quaternion<T>) -> Vector3<T> {
        let thrust = body_z_in_earth(q) * self.thrust;
        if self.extras {
            thrust + rotation_matrix(q) * self.force_body + self.force_earth
        } else {
            thrust
        }
    }
}

impl Default for Loads {
    fn default() -> Self {
        Self::paper(0.0, Vector3::zeros(), 0.0)
    }
}

/// Mass properties and gravity of the rigid body, in scalar `T`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassProperties<T: Scalar = f64> {
    /// Mass m (kg).
    pub mass: T,
    /// Principal moments (Jxx, Jyy, Jzz) (kg m^2).
    pub inertia: Vector3<T>,
    /// Gravitational acceleration (m/s^2) along earth -z.
    pub g: T,
}

impl MassProperties {
    /// The same numbers as constants in scalar `T` (zero tangent: the
    /// Jacobians are with respect to state and rotor speeds, not parameters).
    pub fn cast<T: RealField + Copy>(&self) -> MassProperties<T> {
        MassProperties {
            mass: convert(self.mass),
            inertia: self.inertia.map(convert),
            g: convert(self.g),
        }
    }
}

/// Time derivative of the state: the free-flight equations (no ground contact).
///
/// Generic over the scalar; the `f64` instantiation is the plant's hot path.
/// Without `loads.extras` it does the paper's operations in the paper's order
/// (the constants `T::zero()` and `convert(0.5)` are the literals for `f64`);
/// the extra terms are added only when present, so the paper's model is
/// bit-identical to what it was before they existed. The quaternion is used
/// as given, not renormalized.
pub fn derivative<T: RealField + Copy>(
    body: &MassProperties<T>,
    loads: &Loads<T>,
    s: &RigidBodyState<T>,
) -> RigidBodyState<T> {
    if loads.extras {
        derivative_with::<T, true>(body, loads, s)
    } else {
        derivative_with::<T, false>(body, loads, s)
    }
}

/// [`derivative`] for loads whose `extras` is `EXTRAS`, for a caller that
/// evaluates it several times under the same loads (the RK4 stages of one
/// sub-step): it tests `extras` once for all of them, and without extras
/// the function is the paper's model alone, with nothing of the extra terms
/// left to compute or to keep in registers.
#[inline]
pub fn derivative_with<T: RealField + Copy, const EXTRAS: bool>(
    body: &MassProperties<T>,
    loads: &Loads<T>,
    s: &RigidBodyState<T>,
) -> RigidBodyState<T> {
    debug_assert_eq!(loads.extras, EXTRAS);
    let nu = s.rates;
    let zero = T::zero();
    // (24) with R (not R^T), written in quaternion form as in (26).
    let mut acceleration =
        body_z_in_earth(&s.attitude) * (loads.thrust / body.mass) - Vector3::new(zero, zero, body.g);
    if EXTRAS {
        // m dv/dt = G + Q(q) ([0, 0, T] + F_body) + F_ext.
        // Times 1 / m for the reason given for the inertia below.
        acceleration +=
            (rotation_matrix(&s.attitude) * loads.force_body + loads.force_earth) * (T::one() / body.mass);
    }
    // (12)-(14): dq/dt = 1/2 q (x) (0, nu).
    let attitude_rate = s.attitude * Quaternion::from_imag(nu) * convert::<f64, T>(0.5);
    // (27)-(29) with the derived gyroscopic sign:
    // J dnu/dt = tau - nu x (J nu) - nu x h e3 (- dh/dt e3 with motor dynamics).
    let h = loads.rotor_momentum;
    let j_nu = body.inertia.component_mul(&nu);
    let gyroscopic = Vector3::new(nu.y * h, -nu.x * h, zero);
    let mut net_torque = loads.torque - nu.cross(&j_nu) - gyroscopic;
    if EXTRAS {
        net_torque.z -= loads.rotor_momentum_rate;
    }
    RigidBodyState {
        position: s.velocity,
        velocity: acceleration,
        attitude: attitude_rate,
        // Times the inverse, not divided: the inverse does not depend on the
        // state, so it is ready early, and the product is 4 cycles on the
        // path from one RK4 stage to the next where the quotient was 14.
        rates: net_torque.component_mul(&body.inertia.map(|j| T::one() / j)),
    }
}

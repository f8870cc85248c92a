//! The 13-state quaternion Newton-Euler rigid body (paper section 3, with the
//! corrections of conventions.md).

use nalgebra::{Matrix3, Quaternion, Vector3};

use super::integrator::OdeState;
use super::rotors::Wrench;

/// Position, velocity, attitude and body rates of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyState {
    /// Position xi in the earth frame, z up (m).
    pub position: Vector3<f64>,
    /// Velocity d(xi)/dt in the earth frame (m/s).
    pub velocity: Vector3<f64>,
    /// Unit quaternion body -> earth; nalgebra stores it as (i, j, k, w),
    /// the paper writes (q0, q1, q2, q3) = (w, i, j, k).
    pub attitude: Quaternion<f64>,
    /// Body rates nu = (p, q, r) (rad/s).
    pub rates: Vector3<f64>,
}

/// Number of scalar states.
pub const STATE_COUNT: usize = 13;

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

    /// The states in the order x, y, z, vx, vy, vz, q0, q1, q2, q3, p, q, r.
    pub fn to_array(&self) -> [f64; STATE_COUNT] {
        let (p, v, q, w) = (self.position, self.velocity, self.attitude, self.rates);
        [p.x, p.y, p.z, v.x, v.y, v.z, q.w, q.i, q.j, q.k, w.x, w.y, w.z]
    }

    /// Inverse of [`Self::to_array`].
    pub fn from_array(a: &[f64; STATE_COUNT]) -> Self {
        Self {
            position: Vector3::new(a[0], a[1], a[2]),
            velocity: Vector3::new(a[3], a[4], a[5]),
            attitude: Quaternion::new(a[6], a[7], a[8], a[9]),
            rates: Vector3::new(a[10], a[11], a[12]),
        }
    }

    /// Rescales the quaternion to unit norm (it drifts by the integrator's error).
    pub fn normalize_attitude(&mut self) {
        self.attitude /= self.attitude.norm();
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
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

/// Q(q) of eq. (11): maps body vectors to the earth frame.
pub fn rotation_matrix(q: &Quaternion<f64>) -> Matrix3<f64> {
    let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
    Matrix3::new(
        q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3,
        2.0 * (q1 * q2 - q0 * q3),
        2.0 * (q0 * q2 + q1 * q3),
        2.0 * (q1 * q2 + q0 * q3),
        q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3,
        2.0 * (q2 * q3 - q0 * q1),
        2.0 * (q1 * q3 - q0 * q2),
        2.0 * (q0 * q1 + q2 * q3),
        q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3,
    )
}

/// Body +z axis in the earth frame: the third column of Q(q), the thrust
/// direction of eq. (26) (and of eq. (31) with its x-row typo corrected).
pub fn body_z_in_earth(q: &Quaternion<f64>) -> Vector3<f64> {
    let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
    Vector3::new(
        2.0 * (q0 * q2 + q1 * q3),
        2.0 * (q2 * q3 - q0 * q1),
        q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3,
    )
}

/// Everything the right-hand side needs besides the state, held constant over
/// one integration step (the rotor speeds are a zero-order hold).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyLoads {
    /// Thrust and rotor torques from the allocation.
    pub wrench: Wrench,
    /// Rotor angular momentum h along body +z, J_r sum_i s_i w_i = -J_r w_r (kg m^2/s).
    pub rotor_momentum: f64,
}

/// Mass properties and gravity of the rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass m (kg).
    pub mass: f64,
    /// Principal moments (Jxx, Jyy, Jzz) (kg m^2).
    pub inertia: Vector3<f64>,
    /// Gravitational acceleration (m/s^2) along earth -z.
    pub g: f64,
}

/// Time derivative of the state.
pub fn derivative(body: &MassProperties, loads: &BodyLoads, s: &RigidBodyState) -> RigidBodyState {
    let nu = s.rates;
    // (24) with R (not R^T), written in quaternion form as in (26).
    let acceleration =
        body_z_in_earth(&s.attitude) * (loads.wrench.thrust / body.mass) - Vector3::new(0.0, 0.0, body.g);
    // (12)-(14): dq/dt = 1/2 q (x) (0, nu).
    let attitude_rate = s.attitude * Quaternion::from_imag(nu) * 0.5;
    // (27)-(29) with the derived gyroscopic sign: J dnu/dt = tau - nu x (J nu) - nu x h e3.
    let j_nu = body.inertia.component_mul(&nu);
    let gyroscopic = Vector3::new(nu.y * loads.rotor_momentum, -nu.x * loads.rotor_momentum, 0.0);
    let angular_acceleration =
        (loads.wrench.torque - nu.cross(&j_nu) - gyroscopic).component_div(&body.inertia);
    RigidBodyState {
        position: s.velocity,
        velocity: acceleration,
        attitude: attitude_rate,
        rates: angular_acceleration,
    }
}

//! The error-state extended Kalman filter: a nominal state integrated from
//! the IMU, and the covariance of its error, corrected by GPS, barometer and
//! magnetometer samples (Solà, "Quaternion kinematics for the error-state
//! Kalman filter", 2017, sections 5 and 7, with the local attitude error).
//!
//! Nominal state: position `p` and velocity `v` (earth frame, z up), the
//! body-to-earth attitude `q`, the gyroscope and accelerometer biases `b_g`,
//! `b_a` (body frame) and the barometer's altitude bias `b_b`. Error state,
//! 16 values: `dp`, `dv`, `dtheta` (the attitude error about the body axes,
//! `q_true = q (x) exp(dtheta)`), `db_g`, `db_a`, `db_b`. Beyond the usual 15
//! the barometer's bias: the sensor's pressure bias wanders by about a metre
//! a minute on the preset (PX4 EKF2 estimates it too), and a filter without
//! it trusts a drifting altitude or must be told the barometer is worthless.
//!
//! From one IMU sample to the next, `dt` later, with `f_m` and `w_m` the
//! means of the two samples' specific force and rate: `f = f_m - b_a`,
//! `w = w_m - b_g`, `a = R(q (x) exp(w dt / 2)) f + (0, 0, -g)`;
//! `p += v dt + a dt^2 / 2`, `v += a dt`, `q = q (x) exp(w dt)`. The error
//! propagates with `F = I + A dt`: `dp' = dv`, `dv' = -R [f]x dtheta - R db_a`,
//! `dtheta' = -[w]x dtheta - db_g` (with `I - [w]x dt` replaced by its exact
//! rotation `exp(-[w]x dt)`), and gains `Q = diag(0, s_a^2, s_g^2, B_g^2,
//! B_a^2, B_b^2) dt` from the densities and random walks of [`Tuning`].
//!
//! Each measurement axis is fused as a scalar (their noises are independent),
//! all of one sample at the same linearization point, then the error is
//! injected into the nominal state and reset to zero, the covariance turned
//! by the reset's Jacobian `I - [dtheta / 2]x` on the attitude block.

use nalgebra::{Matrix3, Quaternion, Rotation3, SMatrix, SVector, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::Tuning;
use crate::math;
use crate::model::rigid_body::rotation_matrix;

/// The number of error states.
pub const ERROR_STATES: usize = 16;

/// The error state's covariance.
pub type Covariance = SMatrix<f64, ERROR_STATES, ERROR_STATES>;
type ErrorVector = SVector<f64, ERROR_STATES>;

/// Where each block starts in the error state.
mod at {
    pub const POSITION: usize = 0;
    pub const VELOCITY: usize = 3;
    pub const ATTITUDE: usize = 6;
    pub const GYRO_BIAS: usize = 9;
    pub const ACCEL_BIAS: usize = 12;
    pub const BARO_BIAS: usize = 15;
}

/// The nominal state: the estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NominalState {
    /// Position, earth frame, z up (m).
    pub position: Vector3<f64>,
    /// Velocity, earth frame (m/s).
    pub velocity: Vector3<f64>,
    /// Body-to-earth attitude, unit, scalar first.
    pub attitude: Quaternion<f64>,
    /// Gyroscope bias, body frame (rad/s).
    pub gyro_bias: Vector3<f64>,
    /// Accelerometer bias, body frame (m/s^2).
    pub accel_bias: Vector3<f64>,
    /// Barometer bias: what it reads above the true altitude (m).
    pub baro_bias: f64,
}

impl Default for NominalState {
    fn default() -> Self {
        Self {
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            attitude: Quaternion::identity(),
            gyro_bias: Vector3::zeros(),
            accel_bias: Vector3::zeros(),
            baro_bias: 0.0,
        }
    }
}

/// One IMU sample, body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ImuSample {
    /// Specific force (m/s^2).
    pub specific_force: Vector3<f64>,
    /// Rate (rad/s).
    pub rate: Vector3<f64>,
}

/// Why the first readings cannot start the filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartError {
    /// The specific force is too small to tell up (free fall, or no reading).
    NoGravity,
    /// The magnetic field is zero or along the vertical: no heading.
    NoHeading,
}

impl std::fmt::Display for StartError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::NoGravity => "the accelerometer reads less than g / 2: no vertical to start from",
            Self::NoHeading => "the magnetometer reads no horizontal field: no heading to start from",
        })
    }
}

/// The filter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorStateFilter {
    tuning: Tuning,
    /// Gravity (m/s^2), along -z.
    gravity: f64,
    /// The earth's magnetic field, earth frame (T).
    field: Vector3<f64>,
    state: NominalState,
    covariance: Covariance,
}

/// What one prediction step's covariance propagation takes from its nominal
/// integration.
struct Step {
    /// The bias-corrected specific force, body frame (m/s^2).
    force: Vector3<f64>,
    /// The body-to-earth rotation at the step's midpoint.
    midpoint: Matrix3<f64>,
    /// The step's rotation, `exp(w dt)`.
    turn: Quaternion<f64>,
}

/// `[v]x`, the matrix of `v x`.
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The unit quaternion of the rotation vector `phi` (rad).
fn rotation_vector(phi: &Vector3<f64>) -> Quaternion<f64> {
    let angle = phi.norm();
    // sin(a/2)/a by its series where dividing would lose digits.
    let (half_sin, cos) = if angle < 1e-6 {
        (0.5 - angle * angle / 48.0, 1.0 - angle * angle / 8.0)
    } else {
        let (s, c) = math::sin_cos(0.5 * angle);
        (s / angle, c)
    };
    Quaternion::new(cos, half_sin * phi.x, half_sin * phi.y, half_sin * phi.z)
}

impl ErrorStateFilter {
    /// A filter with `tuning`, gravity `gravity` (m/s^2) and the earth's field
    /// `field` (T, earth frame), not yet started.
    pub fn new(tuning: Tuning, gravity: f64, field: [f64; 3]) -> Self {
        Self {
            tuning,
            gravity,
            field: field.into(),
            state: NominalState::default(),
            covariance: Covariance::identity(),
        }
    }

    /// Starts from one reading of each sensor: the attitude from the
    /// specific force (up) and the magnetic field (north) by TRIAD, the
    /// position and velocity from the GPS, the biases zero; the covariance
    /// from the GPS's and the barometer's noise and the priors.
    pub fn start(
        &mut self,
        specific_force: Vector3<f64>,
        magnetic_field: Vector3<f64>,
        gps_position: Vector3<f64>,
        gps_velocity: Vector3<f64>,
    ) -> Result<(), StartError> {
        if specific_force.norm() < 0.5 * self.gravity {
            return Err(StartError::NoGravity);
        }
        let triad = |up: Vector3<f64>, field: Vector3<f64>| {
            // Up, across the field's horizontal part, along it: one
            // orthonormal triad in each frame.
            let across = up.cross(&field).try_normalize(1e-3 * field.norm() * up.norm())?;
            let up = up.normalize();
            Some((up, across, across.cross(&up)))
        };
        let (Some(body), Some(earth)) = (
            triad(specific_force, magnetic_field),
            triad(Vector3::z(), self.field),
        ) else {
            return Err(StartError::NoHeading);
        };
        let columns =
            |(a, b, c): (Vector3<f64>, Vector3<f64>, Vector3<f64>)| Matrix3::from_columns(&[a, b, c]);
        let (body, earth) = (columns(body), columns(earth));
        let rotation = Rotation3::from_matrix_unchecked(earth * body.transpose());
        self.state = NominalState {
            position: gps_position,
            velocity: gps_velocity,
            attitude: UnitQuaternion::from_rotation_matrix(&rotation).into_inner(),
            ..NominalState::default()
        };
        let t = &self.tuning;
        let variances = [
            (
                at::POSITION,
                t.gps_position_std_horizontal,
                t.gps_position_std_vertical,
            ),
            (
                at::VELOCITY,
                t.gps_velocity_std_horizontal,
                t.gps_velocity_std_vertical,
            ),
            (at::ATTITUDE, t.initial_attitude_std, t.initial_attitude_std),
            (at::GYRO_BIAS, t.gyro_turn_on_bias, t.gyro_turn_on_bias),
            (at::ACCEL_BIAS, t.accel_turn_on_bias, t.accel_turn_on_bias),
        ];
        self.covariance = Covariance::zeros();
        for (block, horizontal, vertical) in variances {
            for (k, std) in [horizontal, horizontal, vertical].into_iter().enumerate() {
                self.covariance[(block + k, block + k)] = std * std;
            }
        }
        self.covariance[(at::BARO_BIAS, at::BARO_BIAS)] = t.initial_baro_bias_std.powi(2);
        Ok(())
    }

    /// The estimate.
    pub fn state(&self) -> &NominalState {
        &self.state
    }

    /// The error's covariance, in the order of the module's documentation.
    pub fn covariance(&self) -> &Covariance {
        &self.covariance
    }

    /// The standard deviations of the position (m), velocity (m/s) and
    /// attitude about the body axes (rad) errors.
    pub fn standard_deviations(&self) -> [[f64; 3]; 3] {
        [at::POSITION, at::VELOCITY, at::ATTITUDE]
            .map(|block| [0, 1, 2].map(|k| self.covariance[(block + k, block + k)].sqrt()))
    }

    /// The standard deviations of the roll, pitch and yaw errors (rad): the
    /// attitude error's covariance about the body axes turned into the
    /// Euler angles' by `W`, the map from body rates to ZYX angle rates at
    /// the estimated attitude (singular at pitch +-90 deg, as the angles are).
    pub fn euler_standard_deviations(&self) -> [f64; 3] {
        let euler = crate::model::EulerAngles::from_quaternion(&self.state.attitude);
        let (sin_roll, cos_roll) = math::sin_cos(euler.roll);
        let (sin_pitch, cos_pitch) = math::sin_cos(euler.pitch);
        let tan_pitch = sin_pitch / cos_pitch;
        let w = Matrix3::new(
            1.0,
            sin_roll * tan_pitch,
            cos_roll * tan_pitch,
            0.0,
            cos_roll,
            -sin_roll,
            0.0,
            sin_roll / cos_pitch,
            cos_roll / cos_pitch,
        );
        let attitude = self.covariance.fixed_view::<3, 3>(at::ATTITUDE, at::ATTITUDE);
        let euler_covariance = w * attitude * w.transpose();
        [0, 1, 2].map(|k| euler_covariance[(k, k)].sqrt())
    }

    /// Integrates the IMU from one sample to the next, `dt` (s) later: the
    /// specific force and rate taken as linear between the two (their
    /// means), the force turned into the earth frame at the interval's
    /// midpoint. Second order in `dt`, where holding the first sample over
    /// the interval would be first order: in a hard manoeuvre the held rate
    /// lags the true one by half its change over the period, an attitude
    /// error that grows with every sample.
    pub fn predict(&mut self, from: &ImuSample, to: &ImuSample, dt: f64) {
        let mean = ImuSample {
            specific_force: (from.specific_force + to.specific_force) * 0.5,
            rate: (from.rate + to.rate) * 0.5,
        };
        let (
            next,
            Step {
                force,
                midpoint: rotation,
                turn,
            },
        ) = self.integrated(&mean, dt);
        self.state = next;

        let mut f = Covariance::identity();
        let identity_dt = Matrix3::identity() * dt;
        f.fixed_view_mut::<3, 3>(at::POSITION, at::VELOCITY)
            .copy_from(&identity_dt);
        f.fixed_view_mut::<3, 3>(at::VELOCITY, at::ATTITUDE)
            .copy_from(&(-rotation * skew(&force) * dt));
        f.fixed_view_mut::<3, 3>(at::VELOCITY, at::ACCEL_BIAS)
            .copy_from(&(-rotation * dt));
        f.fixed_view_mut::<3, 3>(at::ATTITUDE, at::ATTITUDE)
            .copy_from(&rotation_matrix(&turn).transpose());
        f.fixed_view_mut::<3, 3>(at::ATTITUDE, at::GYRO_BIAS)
            .copy_from(&(-identity_dt));
        let mut p = f * self.covariance * f.transpose();
        let t = &self.tuning;
        for (block, density) in [
            (at::VELOCITY, t.accel_noise_density),
            (at::ATTITUDE, t.gyro_noise_density),
            (at::GYRO_BIAS, t.gyro_bias_random_walk),
            (at::ACCEL_BIAS, t.accel_bias_random_walk),
        ] {
            for k in 0..3 {
                p[(block + k, block + k)] += density * density * dt;
            }
        }
        p[(at::BARO_BIAS, at::BARO_BIAS)] += t.baro_altitude_bias_random_walk.powi(2) * dt;
        self.covariance = symmetric(p);
    }

    /// The estimate `dt` (s) on, the IMU's `sample` held over it: the
    /// estimate between two samples, which the next sample makes second order.
    pub fn extrapolated(&self, sample: &ImuSample, dt: f64) -> NominalState {
        self.integrated(sample, dt).0
    }

    /// The nominal state `dt` (s) on with the IMU's mean `sample` over it,
    /// and what the covariance's propagation needs of the step: the
    /// bias-corrected specific force and rate, the body-to-earth rotation at
    /// the midpoint and the step's turn.
    fn integrated(&self, sample: &ImuSample, dt: f64) -> (NominalState, Step) {
        let mut s = self.state;
        let force = sample.specific_force - s.accel_bias;
        let rate = sample.rate - s.gyro_bias;
        let midpoint = rotation_matrix(&(s.attitude * rotation_vector(&(rate * (0.5 * dt)))));
        let acceleration = midpoint * force - Vector3::new(0.0, 0.0, self.gravity);
        s.position += s.velocity * dt + acceleration * (0.5 * dt * dt);
        s.velocity += acceleration * dt;
        let turn = rotation_vector(&(rate * dt));
        s.attitude = (s.attitude * turn).normalize();
        let step = Step {
            force,
            midpoint,
            turn,
        };
        (s, step)
    }

    /// Fuses a GPS sample: position (m) and velocity (m/s), earth frame.
    pub fn fuse_gps(&mut self, position: &Vector3<f64>, velocity: &Vector3<f64>) {
        let t = self.tuning;
        let s = self.state;
        let mut error = ErrorVector::zeros();
        for k in 0..3 {
            let (position_std, velocity_std) = if k < 2 {
                (t.gps_position_std_horizontal, t.gps_velocity_std_horizontal)
            } else {
                (t.gps_position_std_vertical, t.gps_velocity_std_vertical)
            };
            let h = ErrorVector::from_fn(|i, _| f64::from(u8::from(i == at::POSITION + k)));
            self.fuse_scalar(&h, position[k] - s.position[k], position_std, &mut error);
            let h = ErrorVector::from_fn(|i, _| f64::from(u8::from(i == at::VELOCITY + k)));
            self.fuse_scalar(&h, velocity[k] - s.velocity[k], velocity_std, &mut error);
        }
        self.inject(&error);
    }

    /// Fuses a barometer sample: altitude above the ground (m), which reads
    /// `z + b_b`.
    pub fn fuse_baro(&mut self, altitude: f64) {
        let mut h = ErrorVector::zeros();
        h[at::POSITION + 2] = 1.0;
        h[at::BARO_BIAS] = 1.0;
        let predicted = self.state.position.z + self.state.baro_bias;
        let mut error = ErrorVector::zeros();
        let std = self.tuning.baro_altitude_std;
        self.fuse_scalar(&h, altitude - predicted, std, &mut error);
        self.inject(&error);
    }

    /// Fuses a magnetometer sample: the field in the body frame (T), which
    /// reads `R^T B_E`, so that its error is `[R^T B_E]x dtheta`.
    pub fn fuse_mag(&mut self, field: &Vector3<f64>) {
        let predicted = rotation_matrix(&self.state.attitude).transpose() * self.field;
        let jacobian = skew(&predicted);
        let mut error = ErrorVector::zeros();
        for k in 0..3 {
            let mut h = ErrorVector::zeros();
            for j in 0..3 {
                h[at::ATTITUDE + j] = jacobian[(k, j)];
            }
            self.fuse_scalar(&h, field[k] - predicted[k], self.tuning.mag_std, &mut error);
        }
        self.inject(&error);
    }

    /// One scalar measurement of the error, `y = h . dx + noise` with `y` the
    /// `residual` against the nominal state and `std` the noise's standard
    /// deviation: updates `error` and the covariance.
    fn fuse_scalar(&mut self, h: &ErrorVector, residual: f64, std: f64, error: &mut ErrorVector) {
        let ph = self.covariance * h;
        let innovation_variance = h.dot(&ph) + std * std;
        let gain = ph / innovation_variance;
        *error += gain * (residual - h.dot(error));
        // P - K (P h)^T: the optimal gain's update, kept symmetric.
        self.covariance = symmetric(self.covariance - gain * ph.transpose());
    }

    /// Moves the error into the nominal state and resets it to zero.
    fn inject(&mut self, error: &ErrorVector) {
        let block = |start: usize| Vector3::new(error[start], error[start + 1], error[start + 2]);
        let s = &mut self.state;
        s.position += block(at::POSITION);
        s.velocity += block(at::VELOCITY);
        let turn = block(at::ATTITUDE);
        s.attitude = (s.attitude * rotation_vector(&turn)).normalize();
        s.gyro_bias += block(at::GYRO_BIAS);
        s.accel_bias += block(at::ACCEL_BIAS);
        s.baro_bias += error[at::BARO_BIAS];
        let mut reset = Covariance::identity();
        reset
            .fixed_view_mut::<3, 3>(at::ATTITUDE, at::ATTITUDE)
            .copy_from(&(Matrix3::identity() - skew(&(turn * 0.5))));
        self.covariance = symmetric(reset * self.covariance * reset.transpose());
    }

    /// Why a restored filter cannot be: a value not finite, a quaternion not
    /// of unit norm, a covariance not symmetric or with a negative variance.
    pub fn check(&self) -> Result<(), String> {
        let s = &self.state;
        let finite = s
            .position
            .iter()
            .chain(&s.velocity)
            .chain(&s.gyro_bias)
            .chain(&s.accel_bias)
            .chain(s.attitude.coords.iter())
            .all(|x| x.is_finite())
            && s.baro_bias.is_finite();
        if !finite {
            return Err("the estimate is not finite".into());
        }
        if (s.attitude.norm() - 1.0).abs() > 1e-9 {
            return Err(format!(
                "the attitude quaternion's norm {} is not 1",
                s.attitude.norm()
            ));
        }
        let p = &self.covariance;
        if !p.iter().all(|x| x.is_finite()) || *p != p.transpose() {
            return Err("the covariance is not finite and symmetric".into());
        }
        if (0..ERROR_STATES).any(|i| p[(i, i)] < 0.0) {
            return Err("the covariance has a negative variance".into());
        }
        self.tuning.check()
    }
}

/// `(P + P^T) / 2`: rounding keeps a covariance from staying symmetric.
fn symmetric(p: Covariance) -> Covariance {
    (p + p.transpose()) * 0.5
}

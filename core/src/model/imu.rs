//! An inertial measurement unit at the centre of gravity: accelerometer and
//! gyroscope, ideal or with the discrete noise model of Gazebo's IMU plugin.
//!
//! The accelerometer measures the specific force in the body frame,
//! `f = Q(q)^T (dv/dt - G)`: (0, 0, +g) at rest or in hover, 0 in free fall.
//! The gyroscope measures the body rates. At each sample, `dt` after the
//! previous one, for each axis (gyroscope first, then accelerometer, x y z):
//! - the bias takes a random-walk step, `b += B sqrt(dt) n1`;
//! - the reading is `true + b + (N / sqrt(dt)) n2 + b_on`,
//!
//! with `n1`, `n2` standard normal, `N` the noise density (unit/sqrt(Hz)), `B`
//! the bias random-walk density (unit/(s sqrt(Hz))), so that the bias
//! variance grows as `B^2 t`, and `b_on` a constant turn-on bias drawn once
//! per axis from N(0, sigma_on^2) when the IMU is made. This is the pure
//! random walk of Gazebo's model (its bias correlation time taken infinite).
//! With every density and sigma 0 no noise is drawn and the readings are the
//! true values.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::noise::GaussianNoise;

/// Noise parameters of one sensor (three axes alike).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorNoise {
    /// White-noise density N (unit / sqrt(Hz)); the sample's standard
    /// deviation is N / sqrt(dt).
    pub density: f64,
    /// Bias random-walk density B (unit / (s sqrt(Hz))): the bias variance
    /// grows by B^2 dt per sample.
    pub bias_random_walk: f64,
    /// Standard deviation of the constant turn-on bias (unit).
    pub turn_on_bias: f64,
}

impl SensorNoise {
    fn is_ideal(&self) -> bool {
        // Every one +-0 (== 0.0) exactly when their bits, sign bits shifted
        // out, are all zero: one test instead of three branches, on the
        // simulator's every step.
        let bits = self.density.to_bits() | self.bias_random_walk.to_bits() | self.turn_on_bias.to_bits();
        bits << 1 == 0
    }
}

/// IMU parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ImuParams {
    /// Sample period (s); 0 samples at every communication point.
    pub period: f64,
    /// Accelerometer noise (m/s^2 units).
    pub accel: SensorNoise,
    /// Gyroscope noise (rad/s units).
    pub gyro: SensorNoise,
    /// Seed of the noise.
    pub seed: u64,
}

impl ImuParams {
    /// Whether every noise parameter is 0.
    pub fn is_ideal(&self) -> bool {
        self.accel.is_ideal() && self.gyro.is_ideal()
    }
}

/// One IMU reading in the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ImuReading {
    /// Specific force (m/s^2).
    pub accel: Vector3<f64>,
    /// Angular rate (rad/s).
    pub gyro: Vector3<f64>,
}

/// The sensor's state between samples: its biases, its noise generator and
/// its last reading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Imu {
    params: ImuParams,
    noise: GaussianNoise,
    accel_bias: Vector3<f64>,
    gyro_bias: Vector3<f64>,
    accel_turn_on: Vector3<f64>,
    gyro_turn_on: Vector3<f64>,
    reading: ImuReading,
}

impl Imu {
    /// A new IMU: the turn-on biases are drawn here (gyroscope first).
    pub fn new(params: ImuParams) -> Self {
        let mut noise = GaussianNoise::new(params.seed);
        let mut turn_on = |sigma: f64| {
            if params.is_ideal() {
                Vector3::zeros()
            } else {
                Vector3::from(noise.normal3()) * sigma
            }
        };
        let gyro_turn_on = turn_on(params.gyro.turn_on_bias);
        let accel_turn_on = turn_on(params.accel.turn_on_bias);
        Self {
            params,
            noise,
            accel_bias: Vector3::zeros(),
            gyro_bias: Vector3::zeros(),
            accel_turn_on,
            gyro_turn_on,
            reading: ImuReading::default(),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &ImuParams {
        &self.params
    }

    /// The last reading.
    pub fn reading(&self) -> &ImuReading {
        &self.reading
    }

    /// Current bias random walks (accelerometer, gyroscope), without the
    /// turn-on biases.
    pub fn biases(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.accel_bias, self.gyro_bias)
    }

    /// Takes a sample of the true values, `dt` (s) after the previous one.
    pub fn sample(&mut self, truth: &ImuReading, dt: f64) {
        if self.params.is_ideal() {
            self.reading = *truth;
            return;
        }
        let gyro = self.noisy(truth.gyro, dt, Sensor::Gyro);
        let accel = self.noisy(truth.accel, dt, Sensor::Accel);
        self.reading = ImuReading { accel, gyro };
    }

    fn noisy(&mut self, truth: Vector3<f64>, dt: f64, sensor: Sensor) -> Vector3<f64> {
        let (params, bias, turn_on) = match sensor {
            Sensor::Gyro => (self.params.gyro, &mut self.gyro_bias, self.gyro_turn_on),
            Sensor::Accel => (self.params.accel, &mut self.accel_bias, self.accel_turn_on),
        };
        // A zero dt (two samples at one instant) has no white noise of finite
        // variance: the bias does not move and no noise is added.
        let (bias_step, white) = if dt > 0.0 {
            (params.bias_random_walk * dt.sqrt(), params.density / dt.sqrt())
        } else {
            (0.0, 0.0)
        };
        let mut out = truth;
        for k in 0..3 {
            let (n1, n2) = self.noise.normal_pair();
            bias[k] += bias_step * n1;
            out[k] += bias[k] + white * n2 + turn_on[k];
        }
        out
    }
}

#[derive(Clone, Copy)]
enum Sensor {
    Gyro,
    Accel,
}

//! A three-axis magnetometer at the centre of gravity, aligned with the body
//! axes: the earth's magnetic field, constant over the flight, seen from the
//! body, ideal or with white noise.
//!
//! At each sample it reads `m = Q(q)^T B_E + sigma (n1, n2, n3)` (T, body
//! frame), with `B_E` the field in the earth frame (x, y horizontal, z up),
//! `Q(q)` the attitude's body-to-earth rotation and the `n` standard normal
//! deviates. With `sigma` = 0 no noise is drawn and the reading is `Q(q)^T B_E`.
//! Hard- and soft-iron distortion and a bias are not modelled.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::noise::{all_zero, GaussianNoise};

/// The earth's field at Zurich, Irchel Park (47.397742 N, 8.545594 E, 488 m
/// above mean sea level, the default home of PX4's Gazebo simulation), from
/// the World Magnetic Model WMM2025 at 2025.0: 21 520 nT north, 1 287 nT
/// east, 43 242 nT down (declination 3.42 deg, inclination 63.50 deg,
/// 48 318 nT in all), in the earth frame with x north, so y west and z up (T).
pub const ZURICH_FIELD: [f64; 3] = [21_520e-9, -1_287e-9, -43_242e-9];

/// Magnetometer parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MagnetometerParams {
    /// Sample period (s); 0 samples at every communication point.
    pub period: f64,
    /// Standard deviation of the white noise, each axis (T).
    pub noise: f64,
    /// The earth's field in the earth frame, x y horizontal, z up (T).
    pub field: [f64; 3],
}

impl Default for MagnetometerParams {
    /// Ideal, without a period, in the field of [`ZURICH_FIELD`].
    fn default() -> Self {
        Self {
            period: 0.0,
            noise: 0.0,
            field: ZURICH_FIELD,
        }
    }
}

impl MagnetometerParams {
    /// Whether the noise is 0.
    pub fn is_ideal(&self) -> bool {
        all_zero([self.noise])
    }

    /// The field in the body frame for the body-to-earth rotation `rotation` (T).
    pub fn field_in_body(&self, rotation: &Matrix3<f64>) -> Vector3<f64> {
        rotation.transpose() * Vector3::from(self.field)
    }
}

/// The magnetometer's state between samples: its noise generator and its
/// last reading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Magnetometer {
    params: MagnetometerParams,
    noise: GaussianNoise,
    reading: Vector3<f64>,
}

impl Magnetometer {
    /// A new magnetometer drawing from `noise`.
    pub fn new(params: MagnetometerParams, noise: GaussianNoise) -> Self {
        Self {
            params,
            noise,
            reading: Vector3::zeros(),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &MagnetometerParams {
        &self.params
    }

    /// The last reading, body frame (T).
    pub fn reading(&self) -> Vector3<f64> {
        self.reading
    }

    /// Takes a sample with the body-to-earth rotation `rotation`.
    pub fn sample(&mut self, rotation: &Matrix3<f64>) {
        let mut m = self.params.field_in_body(rotation);
        if !self.params.is_ideal() {
            m += Vector3::from(self.noise.normal3()) * self.params.noise;
        }
        self.reading = m;
    }
}

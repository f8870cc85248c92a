//! A GPS receiver at the centre of gravity: position and velocity in the
//! earth frame (z up), ideal or with white noise and a slowly varying
//! position error.
//!
//! At each sample, `dt` after the previous one, for each axis k = x, y, z:
//! - the position error takes an exact step of a first-order Gauss-Markov
//!   process of stationary standard deviation `sigma_b` and correlation
//!   time `tau`: `b <- phi b + sigma_b sqrt(1 - phi^2) n1`, `phi = exp(-dt / tau)`
//!   (with `tau` = 0 the error is white: `phi` = 0);
//! - the position reads `x + b + sigma_p n2`, with `sigma_p` the horizontal
//!   white noise on x and y, the vertical one on z;
//!
//! then the velocity reads `v + sigma_v (n3, n4, n5)`, horizontal and vertical
//! again. The `n` are standard normal deviates, one pair per position axis and
//! three for the velocity. The error `b` starts from its stationary
//! distribution, N(0, sigma_b^2) per axis, drawn when the receiver is made,
//! so its statistics are the same at every sample: its autocorrelation at a
//! lag `s` is `exp(-s / tau)`. With every noise parameter 0 no noise is drawn
//! and the readings are the true values.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::noise::{all_zero, GaussianNoise};
use crate::math;

/// GPS parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct GpsParams {
    /// Sample period (s); 0 samples at every communication point.
    pub period: f64,
    /// Standard deviation of the white position noise on x and y (m).
    pub position_noise_horizontal: f64,
    /// Standard deviation of the white position noise on z (m).
    pub position_noise_vertical: f64,
    /// Standard deviation of the white velocity noise on vx and vy (m/s).
    pub velocity_noise_horizontal: f64,
    /// Standard deviation of the white velocity noise on vz (m/s).
    pub velocity_noise_vertical: f64,
    /// Stationary standard deviation of the Gauss-Markov position error, each axis (m).
    pub bias_std: f64,
    /// Correlation time of the Gauss-Markov position error (s).
    pub bias_correlation_time: f64,
}

impl GpsParams {
    /// Whether every noise parameter is 0.
    pub fn is_ideal(&self) -> bool {
        all_zero([
            self.position_noise_horizontal,
            self.position_noise_vertical,
            self.velocity_noise_horizontal,
            self.velocity_noise_vertical,
            self.bias_std,
        ])
    }
}

/// One GPS reading in the earth frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct GpsReading {
    /// Position (m).
    pub position: Vector3<f64>,
    /// Velocity (m/s).
    pub velocity: Vector3<f64>,
}

/// The receiver's state between samples: its position error, its noise
/// generator and its last reading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gps {
    params: GpsParams,
    noise: GaussianNoise,
    bias: Vector3<f64>,
    reading: GpsReading,
}

impl Gps {
    /// A new receiver drawing from `noise`; its position error starts from
    /// the stationary distribution (drawn here, when there is noise).
    pub fn new(params: GpsParams, mut noise: GaussianNoise) -> Self {
        let bias = if params.is_ideal() {
            Vector3::zeros()
        } else {
            Vector3::from(noise.normal3()) * params.bias_std
        };
        Self {
            params,
            noise,
            bias,
            reading: GpsReading::default(),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &GpsParams {
        &self.params
    }

    /// The last reading.
    pub fn reading(&self) -> &GpsReading {
        &self.reading
    }

    /// The Gauss-Markov position error now (m).
    pub fn bias(&self) -> Vector3<f64> {
        self.bias
    }

    /// Holds `reading` as the last one without a sample (an outage that
    /// begins while the receiver is read on demand).
    pub fn hold(&mut self, reading: GpsReading) {
        self.reading = reading;
    }

    /// Takes a sample of the true values, `dt` (s) after the previous one.
    pub fn sample(&mut self, truth: &GpsReading, dt: f64) {
        if self.params.is_ideal() {
            self.reading = *truth;
            return;
        }
        let p = &self.params;
        let tau = p.bias_correlation_time;
        // phi = exp(-dt/tau) and 1 - phi^2 = -expm1(-2 dt/tau), the latter
        // exact where dt << tau (1 - phi^2 would cancel to a few digits).
        // tau = 0 is the white limit; dt = 0 leaves the error as it is.
        let (phi, drive) = if tau > 0.0 {
            let a = dt / tau;
            (math::exp(-a), p.bias_std * (-math::exp_m1(-2.0 * a)).sqrt())
        } else {
            (0.0, p.bias_std)
        };
        let white = [
            p.position_noise_horizontal,
            p.position_noise_horizontal,
            p.position_noise_vertical,
        ];
        let mut position = truth.position;
        for k in 0..3 {
            let (n1, n2) = self.noise.normal_pair();
            self.bias[k] = phi * self.bias[k] + drive * n1;
            position[k] += self.bias[k] + white[k] * n2;
        }
        let n = self.noise.normal3();
        let sigma_v = [
            p.velocity_noise_horizontal,
            p.velocity_noise_horizontal,
            p.velocity_noise_vertical,
        ];
        let velocity = truth.velocity + Vector3::from(std::array::from_fn(|k| sigma_v[k] * n[k]));
        self.reading = GpsReading { position, velocity };
    }
}

//! What the filter assumes of its sensors: the noise model behind its
//! covariances, and the prior of its first estimate.

use serde::{Deserialize, Serialize};

use crate::model::barometer::{isa_altitude, isa_pressure};
use crate::model::{BarometerParams, GpsParams, ImuParams, MagnetometerParams};

/// The filter's noise model. Densities and random walks are continuous-time
/// (the variance a step of `dt` adds is the square times `dt`), standard
/// deviations are per sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tuning {
    /// Accelerometer white-noise density (m/(s^2 sqrt(Hz))).
    pub accel_noise_density: f64,
    /// Gyroscope white-noise density (rad/(s sqrt(Hz))).
    pub gyro_noise_density: f64,
    /// Accelerometer bias random walk (m/(s^3 sqrt(Hz))).
    pub accel_bias_random_walk: f64,
    /// Gyroscope bias random walk (rad/(s^2 sqrt(Hz))).
    pub gyro_bias_random_walk: f64,
    /// GPS position, x and y: standard deviation of a sample (m).
    pub gps_position_std_horizontal: f64,
    /// GPS position, z (m).
    pub gps_position_std_vertical: f64,
    /// GPS velocity, x and y (m/s).
    pub gps_velocity_std_horizontal: f64,
    /// GPS velocity, z (m/s).
    pub gps_velocity_std_vertical: f64,
    /// Barometric altitude: standard deviation of a sample (m).
    pub baro_altitude_std: f64,
    /// Barometric altitude bias random walk (m/sqrt(s)).
    pub baro_altitude_bias_random_walk: f64,
    /// Magnetometer: standard deviation of a sample, each axis (T).
    pub mag_std: f64,
    /// Prior of the attitude: standard deviation about each axis (rad).
    pub initial_attitude_std: f64,
    /// Prior of each gyroscope bias (rad/s).
    pub gyro_turn_on_bias: f64,
    /// Prior of each accelerometer bias (m/s^2).
    pub accel_turn_on_bias: f64,
    /// Prior of the barometer's bias (m).
    pub initial_baro_bias_std: f64,
}

impl Default for Tuning {
    /// Matched to the sensors of the `typhoon_h480` preset
    /// ([`Tuning::matched`] of its values).
    fn default() -> Self {
        Self {
            accel_noise_density: 4e-3,
            gyro_noise_density: 3.394e-4,
            accel_bias_random_walk: 6e-3,
            gyro_bias_random_walk: 3.8785e-5,
            gps_position_std_horizontal: 0.2015,
            gps_position_std_vertical: 0.5006,
            gps_velocity_std_horizontal: 0.069,
            gps_velocity_std_vertical: 0.158,
            baro_altitude_std: 0.0873,
            baro_altitude_bias_random_walk: 0.130,
            mag_std: 4e-7,
            initial_attitude_std: 0.05,
            gyro_turn_on_bias: 0.0087,
            accel_turn_on_bias: 0.196,
            initial_baro_bias_std: 0.0873,
        }
    }
}

/// The least values [`Tuning::matched`] gives, for ideal sensors: a filter
/// told that a sensor is perfect stops listening to the others and to its
/// own model, whose errors (an IMU sample held over its period) are then
/// never corrected.
pub mod floor {
    /// IMU densities (SI per sqrt(Hz)).
    pub const ACCEL_NOISE_DENSITY: f64 = 1e-3;
    /// See [`ACCEL_NOISE_DENSITY`].
    pub const GYRO_NOISE_DENSITY: f64 = 1e-4;
    /// Bias random walks (SI per sqrt(Hz)).
    pub const BIAS_RANDOM_WALK: f64 = 1e-6;
    /// GPS position (m).
    pub const GPS_POSITION_STD: f64 = 1e-3;
    /// GPS velocity (m/s).
    pub const GPS_VELOCITY_STD: f64 = 1e-3;
    /// Barometric altitude (m).
    pub const BARO_ALTITUDE_STD: f64 = 1e-3;
    /// Magnetometer (T): 0.02 % of the earth's field.
    pub const MAG_STD: f64 = 1e-8;
}

impl Tuning {
    /// The tuning that matches the plant's sensors: the same IMU densities;
    /// the GPS's white and Gauss-Markov position errors as one white error
    /// (the root of the sum of their variances); the barometer's pressure
    /// noise and bias random walk turned into altitude through the ISA's
    /// slope at the ground; the magnetometer's noise; the IMU's turn-on
    /// biases as the priors. Each at least its [`floor`].
    pub fn matched(
        imu: &ImuParams,
        gps: &GpsParams,
        baro: &BarometerParams,
        mag: &MagnetometerParams,
    ) -> Self {
        let metres_per_pascal = {
            let p = isa_pressure(baro.ground_altitude);
            isa_altitude(p - 0.5) - isa_altitude(p + 0.5)
        };
        let position = |white: f64| white.hypot(gps.bias_std).max(floor::GPS_POSITION_STD);
        let baro_std = (baro.noise * metres_per_pascal).max(floor::BARO_ALTITUDE_STD);
        Self {
            accel_noise_density: imu.accel.density.max(floor::ACCEL_NOISE_DENSITY),
            gyro_noise_density: imu.gyro.density.max(floor::GYRO_NOISE_DENSITY),
            accel_bias_random_walk: imu.accel.bias_random_walk.max(floor::BIAS_RANDOM_WALK),
            gyro_bias_random_walk: imu.gyro.bias_random_walk.max(floor::BIAS_RANDOM_WALK),
            gps_position_std_horizontal: position(gps.position_noise_horizontal),
            gps_position_std_vertical: position(gps.position_noise_vertical),
            gps_velocity_std_horizontal: gps.velocity_noise_horizontal.max(floor::GPS_VELOCITY_STD),
            gps_velocity_std_vertical: gps.velocity_noise_vertical.max(floor::GPS_VELOCITY_STD),
            baro_altitude_std: baro_std,
            baro_altitude_bias_random_walk: (baro.bias_random_walk * metres_per_pascal)
                .max(floor::BIAS_RANDOM_WALK),
            mag_std: mag.noise.max(floor::MAG_STD),
            initial_attitude_std: Self::default().initial_attitude_std,
            gyro_turn_on_bias: imu.gyro.turn_on_bias.max(floor::BIAS_RANDOM_WALK),
            accel_turn_on_bias: imu.accel.turn_on_bias.max(floor::BIAS_RANDOM_WALK),
            initial_baro_bias_std: baro_std,
        }
    }

    /// Every value with its parameter's name, for the checks and the tables.
    pub fn named(&self) -> [(&'static str, f64); 15] {
        [
            ("accel_noise_density", self.accel_noise_density),
            ("gyro_noise_density", self.gyro_noise_density),
            ("accel_bias_random_walk", self.accel_bias_random_walk),
            ("gyro_bias_random_walk", self.gyro_bias_random_walk),
            ("gps_position_std_horizontal", self.gps_position_std_horizontal),
            ("gps_position_std_vertical", self.gps_position_std_vertical),
            ("gps_velocity_std_horizontal", self.gps_velocity_std_horizontal),
            ("gps_velocity_std_vertical", self.gps_velocity_std_vertical),
            ("baro_altitude_std", self.baro_altitude_std),
            (
                "baro_altitude_bias_random_walk",
                self.baro_altitude_bias_random_walk,
            ),
            ("mag_std", self.mag_std),
            ("initial_attitude_std", self.initial_attitude_std),
            ("gyro_turn_on_bias", self.gyro_turn_on_bias),
            ("accel_turn_on_bias", self.accel_turn_on_bias),
            ("initial_baro_bias_std", self.initial_baro_bias_std),
        ]
    }

    /// Every value finite and > 0 (a zero would make a covariance singular
    /// or stop the filter listening); the error names the parameter.
    pub fn check(&self) -> Result<(), String> {
        match self
            .named()
            .into_iter()
            .find(|(_, v)| !(v.is_finite() && *v > 0.0))
        {
            Some((name, value)) => Err(format!("parameter {name} = {value} must be finite and > 0")),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::magnetometer::ZURICH_FIELD;
    use crate::model::SensorNoise;

    /// The default is the preset's match, to the rounding of its table.
    #[test]
    fn the_default_matches_the_typhoon_sensors() {
        let noise = |density, bias_random_walk, turn_on_bias| SensorNoise {
            density,
            bias_random_walk,
            turn_on_bias,
        };
        let imu = ImuParams {
            period: 0.004,
            accel: noise(4e-3, 6e-3, 0.196),
            gyro: noise(3.394e-4, 3.8785e-5, 0.0087),
            seed: 0,
        };
        let gps = GpsParams {
            period: 0.125,
            position_noise_horizontal: 0.2,
            position_noise_vertical: 0.5,
            velocity_noise_horizontal: 0.069,
            velocity_noise_vertical: 0.158,
            bias_std: 0.0246,
            bias_correlation_time: 0.455,
        };
        let baro = BarometerParams {
            period: 0.02,
            noise: 1.0,
            bias_random_walk: 1.49,
            ground_altitude: 488.0,
        };
        let mag = MagnetometerParams {
            period: 0.01,
            noise: 4e-7,
            field: ZURICH_FIELD,
        };
        let matched = Tuning::matched(&imu, &gps, &baro, &mag);
        for ((name, a), (_, b)) in matched.named().into_iter().zip(Tuning::default().named()) {
            assert!((a - b).abs() <= 1e-3 * b, "{name}: matched {a}, default {b}");
        }
    }
}

//! A barometric altimeter: the static pressure of the International Standard
//! Atmosphere at the true altitude, with white noise and a drifting bias,
//! turned back into an altitude by the same atmosphere.
//!
//! With `h0` the altitude of the ground (z = 0) above mean sea level, at each
//! sample, `dt` after the previous one:
//! - the bias takes a random-walk step, `b <- b + B sqrt(dt) n1` (Pa), so that
//!   its variance grows as `B^2 t`;
//! - the sensor measures `p = p_ISA(h0 + z) + b + sigma n2` (Pa);
//! - it reads the altitude `h_ISA(p) - h0` (m), a height above the ground like z.
//!
//! The ISA troposphere (ISO 2533, the same as the U.S. Standard Atmosphere
//! 1976 below 11 km), with the altitude taken as geopotential:
//! `p_ISA(h) = p0 (1 - L h / T0)^(g0 M / (R L))` and its inverse
//! `h_ISA(p) = (T0 / L) (1 - (p / p0)^(R L / (g0 M)))`. Above 44.3 km, where the
//! troposphere's temperature would fall below 0 K, the pressure is 0 and the
//! altitude saturates there. With both noise parameters 0 no noise is drawn
//! and the reading is the round trip `h_ISA(p_ISA(h0 + z)) - h0`, z to within
//! the rounding of the two powers.

use serde::{Deserialize, Serialize};

use super::noise::{all_zero, GaussianNoise};
use crate::math;

/// Sea-level pressure of the ISA (Pa).
pub const ISA_PRESSURE: f64 = 101_325.0;
/// Sea-level temperature of the ISA (K).
pub const ISA_TEMPERATURE: f64 = 288.15;
/// Temperature lapse rate of the ISA troposphere (K/m).
pub const ISA_LAPSE_RATE: f64 = 0.0065;
/// Standard gravity (m/s^2), the ISA's (not the airframe's `g`).
const STANDARD_GRAVITY: f64 = 9.806_65;
/// Molar mass of dry air (kg/mol).
const MOLAR_MASS: f64 = 0.028_964_4;
/// Universal gas constant of the U.S. Standard Atmosphere 1976 (J/(mol K)).
const GAS_CONSTANT: f64 = 8.314_32;
/// Exponent of the pressure law, g0 M / (R L) = 5.25588.
const EXPONENT: f64 = STANDARD_GRAVITY * MOLAR_MASS / (GAS_CONSTANT * ISA_LAPSE_RATE);

/// Static pressure of the ISA troposphere at `altitude` (m above mean sea
/// level), in Pa; 0 at and above 44.3 km.
pub fn isa_pressure(altitude: f64) -> f64 {
    let ratio = 1.0 - ISA_LAPSE_RATE * altitude / ISA_TEMPERATURE;
    // `< 0.0` rather than `max`, so that a NaN altitude stays NaN.
    let ratio = if ratio < 0.0 { 0.0 } else { ratio };
    ISA_PRESSURE * math::powf(ratio, EXPONENT)
}

/// Altitude (m above mean sea level) of the static pressure `pressure` (Pa)
/// in the ISA troposphere: the inverse of [`isa_pressure`]; a pressure of 0
/// or below is the top, 44.3 km.
pub fn isa_altitude(pressure: f64) -> f64 {
    let ratio = pressure / ISA_PRESSURE;
    let ratio = if ratio < 0.0 { 0.0 } else { ratio };
    ISA_TEMPERATURE / ISA_LAPSE_RATE * (1.0 - math::powf(ratio, 1.0 / EXPONENT))
}

/// Barometer parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BarometerParams {
    /// Sample period (s); 0 samples at every communication point.
    pub period: f64,
    /// Standard deviation of the white pressure noise (Pa).
    pub noise: f64,
    /// Bias random-walk density B (Pa / sqrt(s)): the bias variance grows as B^2 t.
    pub bias_random_walk: f64,
    /// Altitude of the ground, z = 0, above mean sea level (m).
    pub ground_altitude: f64,
}

impl BarometerParams {
    /// Whether both noise parameters are 0.
    pub fn is_ideal(&self) -> bool {
        all_zero([self.noise, self.bias_random_walk])
    }

    /// What an ideal barometer reads at height `z` (m) above the ground: the
    /// ISA round trip, z to within rounding.
    pub fn ideal_altitude(&self, z: f64) -> f64 {
        let h0 = self.ground_altitude;
        isa_altitude(isa_pressure(h0 + z)) - h0
    }
}

/// The barometer's state between samples: its bias, its noise generator and
/// its last reading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Barometer {
    params: BarometerParams,
    noise: GaussianNoise,
    bias: f64,
    pressure: f64,
    altitude: f64,
}

impl Barometer {
    /// A new barometer drawing from `noise`, its bias 0.
    pub fn new(params: BarometerParams, noise: GaussianNoise) -> Self {
        Self {
            params,
            noise,
            bias: 0.0,
            pressure: ISA_PRESSURE,
            altitude: 0.0,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &BarometerParams {
        &self.params
    }

    /// The altitude last read (m above the ground).
    pub fn altitude(&self) -> f64 {
        self.altitude
    }

    /// The pressure last measured (Pa).
    pub fn pressure(&self) -> f64 {
        self.pressure
    }

    /// The bias random walk now (Pa).
    pub fn bias(&self) -> f64 {
        self.bias
    }

    /// Takes a sample at the true height `z` (m) above the ground, `dt` (s)
    /// after the previous one.
    pub fn sample(&mut self, z: f64, dt: f64) {
        let p = &self.params;
        let h0 = p.ground_altitude;
        let mut pressure = isa_pressure(h0 + z);
        if !p.is_ideal() {
            let (n1, n2) = self.noise.normal_pair();
            // A zero dt (two samples at one instant) moves no bias.
            let step = if dt > 0.0 {
                p.bias_random_walk * dt.sqrt()
            } else {
                0.0
            };
            self.bias += step * n1;
            pressure += self.bias + p.noise * n2;
        }
        self.pressure = pressure;
        self.altitude = isa_altitude(pressure) - h0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_isa_has_its_tabulated_values() {
        // U.S. Standard Atmosphere 1976: 89 874.6 Pa at 1000 m, 54 019.9 Pa at 5000 m.
        assert_eq!(isa_pressure(0.0), ISA_PRESSURE);
        assert!(
            (isa_pressure(1000.0) - 89_874.6).abs() < 0.5,
            "{}",
            isa_pressure(1000.0)
        );
        assert!(
            (isa_pressure(5000.0) - 54_019.9).abs() < 0.5,
            "{}",
            isa_pressure(5000.0)
        );
        assert!((EXPONENT - 5.255_88).abs() < 1e-5, "{EXPONENT}");
    }

    #[test]
    fn altitude_inverts_pressure() {
        for h in [-400.0, 0.0, 0.1, 10.0, 488.0, 3000.0, 11_000.0] {
            let back = isa_altitude(isa_pressure(h));
            assert!((back - h).abs() < 1e-9, "{h}: {back}");
        }
    }

    #[test]
    fn beyond_the_troposphere_the_reading_saturates_without_nan() {
        assert_eq!(isa_pressure(1e6), 0.0);
        let top = ISA_TEMPERATURE / ISA_LAPSE_RATE;
        assert_eq!(isa_altitude(0.0), top);
        assert_eq!(isa_altitude(-5.0), top);
        assert!(isa_altitude(f64::NAN).is_nan());
    }
}

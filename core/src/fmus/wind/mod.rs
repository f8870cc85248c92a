//! The wind FMU: a wind field for the hexacopter's `wind_x`, `wind_y`,
//! `wind_z` inputs (earth frame, z up, m/s), the sum of
//! - a mean wind: `mean_wind_speed`, blowing from `mean_wind_direction`
//!   (the direction it comes from, an angle from earth +x toward +y), the same
//!   at every altitude;
//! - an optional (1 - cos) gust: `gust_amplitude / 2 (1 - cos(2 pi (t - gust_start) / gust_duration))`
//!   for `gust_start <= t <= gust_start + gust_duration`, from `gust_direction`;
//! - Dryden turbulence after MIL-F-8785C, low altitude ([`dryden`]), its
//!   intensities set by `turbulence_w20`, the wind at 6 m (MIL-F-8785C:
//!   light 7.7 m/s, moderate 15.4 m/s, severe 23.2 m/s; 0 is none), its
//!   length scales by the vehicle's altitude (the input `z`), sampled every
//!   `turbulence_period` and seeded by `seed`. The longitudinal component lies
//!   along the mean wind, the lateral one across it, the vertical one up.
//!
//! The Dryden filters turn spatial scales L into time constants L / V with
//! the speed V at which the frozen turbulence passes the vehicle. An aircraft
//! takes its airspeed; a hovering multicopter has none of its own, and the
//! field passes it at the mean wind speed (Taylor's frozen-turbulence
//! hypothesis), so V = max(mean_wind_speed, turbulence_airspeed_min), the
//! floor (default 1 m/s) keeping the time constants finite in calm air.

pub mod dryden;
mod table;

use serde::{Deserialize, Serialize};

use crate::fmi::fmu_state::SerializableModel;
use crate::math;
use crate::simulator::{check_step, SampleClock, SimError};
use crate::variables::{DefaultExperiment, FmuInfo, Interfaces};
use dryden::Dryden;

pub use table::MODEL_IDENTIFIER;

/// What the wind FMU says of itself.
pub const INFO: FmuInfo = FmuInfo {
    model_name: "Wind",
    model_identifier: MODEL_IDENTIFIER,
    description: "A wind field for the hexacopter: mean wind, (1 - cos) gust and Dryden turbulence after \
                  MIL-F-8785C (low altitude), seeded; earth frame, z up",
    interfaces: Interfaces::CoSimulation,
    capabilities: crate::fmus::SAMPLED_CO_SIMULATION,
    default_experiment: DefaultExperiment {
        start: 0.0,
        stop: 30.0,
        step: 0.01,
    },
};

/// The wind field's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindParams {
    /// Mean wind speed (m/s).
    pub mean_speed: f64,
    /// Where the mean wind comes from: angle from earth +x toward +y (rad).
    pub mean_direction: f64,
    /// Peak of the (1 - cos) gust (m/s).
    pub gust_amplitude: f64,
    /// Start of the gust (s).
    pub gust_start: f64,
    /// Duration of the gust (s), > 0.
    pub gust_duration: f64,
    /// Where the gust comes from, as `mean_direction` (rad).
    pub gust_direction: f64,
    /// Wind at 6 m setting the turbulence intensities (m/s); 0: none.
    pub turbulence_w20: f64,
    /// Turbulence sample period (s), > 0.
    pub turbulence_period: f64,
    /// Least speed of the frozen field past the vehicle (m/s), > 0.
    pub turbulence_airspeed_min: f64,
    /// Seed of the turbulence.
    pub seed: u64,
}

impl Default for WindParams {
    fn default() -> Self {
        Self {
            mean_speed: 0.0,
            mean_direction: 0.0,
            gust_amplitude: 0.0,
            gust_start: 0.0,
            gust_duration: 1.0,
            gust_direction: 0.0,
            turbulence_w20: 0.0,
            turbulence_period: 0.01,
            turbulence_airspeed_min: 1.0,
            seed: 0,
        }
    }
}

/// One wind-field instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WindField {
    /// Parameters.
    pub params: WindParams,
    /// The vehicle's position (inputs; the altitude sets the turbulence scales) (m).
    pub position: [f64; 3],
    dryden: Dryden,
    /// The turbulence of the last sample, earth frame (m/s).
    turbulence: [f64; 3],
    clock: SampleClock,
    time: f64,
}

impl Default for WindField {
    fn default() -> Self {
        let params = WindParams::default();
        Self {
            params,
            position: [0.0; 3],
            dryden: Dryden::new(0, [1.0; 3]),
            turbulence: [0.0; 3],
            clock: SampleClock::new(0.0, params.turbulence_period),
            time: 0.0,
        }
    }
}

/// Unit vector toward which a wind from `direction` (rad) blows.
fn blowing(direction: f64) -> [f64; 2] {
    let (sin, cos) = math::sin_cos(direction);
    [-cos, -sin]
}

impl WindField {
    fn check(&self) -> Result<(), String> {
        let p = &self.params;
        for (name, value) in [
            ("mean_wind_speed", p.mean_speed),
            ("mean_wind_direction", p.mean_direction),
            ("gust_amplitude", p.gust_amplitude),
            ("gust_start", p.gust_start),
            ("gust_direction", p.gust_direction),
            ("turbulence_w20", p.turbulence_w20),
        ] {
            if !value.is_finite() {
                return Err(format!("parameter {name} = {value} is not finite"));
            }
        }
        for (name, value) in [
            ("gust_duration", p.gust_duration),
            ("turbulence_period", p.turbulence_period),
            ("turbulence_airspeed_min", p.turbulence_airspeed_min),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!("parameter {name} = {value} must be > 0"));
            }
        }
        Ok(())
    }

    /// Intensities (m/s) and time constants (s) of the turbulence now.
    fn scales(&self) -> ([f64; 3], [f64; 3]) {
        let (sigma, length) = dryden::scales(self.position[2], self.params.turbulence_w20);
        let speed = self
            .params
            .mean_speed
            .abs()
            .max(self.params.turbulence_airspeed_min);
        (sigma, length.map(|l| l / speed))
    }

    /// The turbulence of the filters' state, in the earth frame (m/s).
    fn turbulence_now(&self) -> [f64; 3] {
        if self.params.turbulence_w20 == 0.0 {
            return [0.0; 3];
        }
        let (sigma, tau) = self.scales();
        let [u, v, w] = self.dryden.velocity(sigma, tau);
        let [dx, dy] = blowing(self.params.mean_direction);
        // u along the mean wind, v 90 degrees to its left, w up.
        [u * dx - v * dy, u * dy + v * dx, w]
    }

    /// Starts the field at `start` (s), the turbulence in its stationary state.
    pub fn initialize(&mut self, start: f64) -> Result<(), String> {
        self.check()?;
        let (_, tau) = self.scales();
        self.dryden = Dryden::new(self.params.seed, tau);
        self.clock = SampleClock::new(start, self.params.turbulence_period);
        self.clock.tick();
        self.time = start;
        self.turbulence = self.turbulence_now();
        Ok(())
    }

    /// Advances from `time` by `h` (s): the turbulence samples at its instants
    /// in (time, time + h], with the altitude the importer set for the step.
    pub fn step(&mut self, time: f64, h: f64) -> Result<(), SimError> {
        let end = time + h;
        check_step(h, end, self.clock.count_in(h), std::iter::once(&self.clock))?;
        self.clock.skip_missed(time);
        if self.params.turbulence_w20 != 0.0 {
            let (_, tau) = self.scales();
            while self.clock.is_due(end) {
                self.dryden.step(tau, self.params.turbulence_period);
                self.clock.tick();
            }
            self.turbulence = self.turbulence_now();
        }
        self.time = end;
        Ok(())
    }

    /// The time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The (1 - cos) gust's speed at time `t` (s).
    fn gust(&self, t: f64) -> f64 {
        let p = &self.params;
        let phase = (t - p.gust_start) / p.gust_duration;
        if (0.0..=1.0).contains(&phase) {
            0.5 * p.gust_amplitude * (1.0 - math::cos(2.0 * std::f64::consts::PI * phase))
        } else {
            0.0
        }
    }

    /// The wind now, earth frame (m/s).
    pub fn wind(&self) -> [f64; 3] {
        let [mx, my] = blowing(self.params.mean_direction);
        let [gx, gy] = blowing(self.params.gust_direction);
        let (mean, gust) = (self.params.mean_speed, self.gust(self.time));
        let t = self.turbulence;
        [mean * mx + gust * gx + t[0], mean * my + gust * gy + t[1], t[2]]
    }
}

impl SerializableModel for WindField {
    fn check_restored(&self) -> Result<(), String> {
        if !self.time.is_finite() {
            return Err(format!("time {} is not finite", self.time));
        }
        self.clock.check("turbulence", table::TURBULENCE_PERIOD_MIN)?;
        self.check()
    }
}

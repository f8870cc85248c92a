//! The estimator FMU: the error-state Kalman filter of
//! [`crate::estimation`] as a Co-Simulation FMU of its own. It reads the
//! plant's sensor outputs (named as them), predicts with the IMU every
//! `imu_period` on its own clock, fuses each GPS, barometer and magnetometer
//! sample once, when its sample time is newer than the last one fused, and
//! writes the estimate under the names of the controller's measured-state
//! inputs, with the biases and the standard deviations of its errors.
//!
//! At its first sample it starts from the readings it has (the attitude from
//! the accelerometer and the magnetometer, the position and velocity from the
//! GPS); where they tell no attitude (the accelerometer in free fall, the
//! field zero or vertical) it tries again at each sample, its outputs zero
//! until it has started.

mod table;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::estimation::{ErrorStateFilter, ImuSample, NominalState, Tuning};
use crate::fmi::fmu_state::SerializableModel;
use crate::model::magnetometer::ZURICH_FIELD;
use crate::model::EulerAngles;
use crate::simulator::{check_step, Parameters, SampleClock, SimError};
use crate::variables::{DefaultExperiment, FmuInfo, Interfaces};

pub use table::{MODEL_IDENTIFIER, PERIOD_MIN, SENSOR_INPUTS};

/// What the estimator FMU says of itself.
pub const INFO: FmuInfo = FmuInfo {
    model_name: "HexacopterEstimator",
    model_identifier: MODEL_IDENTIFIER,
    description: "An error-state extended Kalman filter for the hexacopter (16 error states: position, \
                  velocity, attitude, gyroscope and accelerometer biases, barometer bias): IMU, GPS, barometer \
                  and magnetometer samples in, the estimated state out",
    interfaces: Interfaces::CoSimulation,
    capabilities: crate::fmus::SAMPLED_CO_SIMULATION,
    default_experiment: DefaultExperiment {
        start: 0.0,
        stop: 30.0,
        step: 0.001,
    },
};

/// The plant's sensor outputs the estimator reads.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorInputs {
    /// Specific force, body frame (m/s^2).
    pub accel: [f64; 3],
    /// Rate, body frame (rad/s).
    pub gyro: [f64; 3],
    /// GPS position, earth frame (m).
    pub gps_position: [f64; 3],
    /// GPS velocity, earth frame (m/s).
    pub gps_velocity: [f64; 3],
    /// Time of the GPS's latest sample (s).
    pub gps_sample_time: f64,
    /// Barometric altitude above the ground (m).
    pub baro_altitude: f64,
    /// Time of the barometer's latest sample (s).
    pub baro_sample_time: f64,
    /// Magnetic field, body frame (T).
    pub mag: [f64; 3],
    /// Time of the magnetometer's latest sample (s).
    pub mag_sample_time: f64,
}

/// The estimator's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EstimatorParams {
    /// Prediction period, the IMU's sample period (s).
    pub period: f64,
    /// Gravity (m/s^2).
    pub gravity: f64,
    /// The earth's magnetic field, earth frame, z up (T).
    pub field: [f64; 3],
    /// The noise model.
    pub tuning: Tuning,
}

impl Default for EstimatorParams {
    /// The `typhoon_h480` preset's IMU period, gravity, field and sensors.
    fn default() -> Self {
        Self {
            period: 0.004,
            gravity: 9.81,
            field: ZURICH_FIELD,
            tuning: Tuning::default(),
        }
    }
}

impl EstimatorParams {
    /// The estimator matched to a plant's sensors, in a system of
    /// communication step `step` (s): the IMU's period (`step` for an IMU
    /// without one, which samples at every step), gravity and field, and
    /// [`Tuning::matched`] of its sensors' noise.
    pub fn matched(plant: &Parameters, step: f64) -> Self {
        Self {
            period: if plant.imu.period > 0.0 {
                plant.imu.period
            } else {
                step
            },
            gravity: plant.airframe.g,
            field: plant.magnetometer.field,
            tuning: Tuning::matched(&plant.imu, &plant.gps, &plant.barometer, &plant.magnetometer),
        }
    }
}

/// The sample times of the measurements fused last (s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Fused {
    gps: f64,
    baro: f64,
    mag: f64,
}

/// One estimator instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Estimator {
    /// Parameters.
    pub params: EstimatorParams,
    /// The sensor samples (inputs).
    pub inputs: SensorInputs,
    filter: ErrorStateFilter,
    started: bool,
    fused: Fused,
    /// The IMU sample of the last instant, and when that was (s).
    imu: ImuSample,
    sampled_at: f64,
    /// The estimate at the end of the last step: the filter's, carried from
    /// its last instant with the IMU sample held.
    estimate: NominalState,
    clock: SampleClock,
    time: f64,
}

impl Default for Estimator {
    fn default() -> Self {
        let params = EstimatorParams::default();
        Self {
            params,
            inputs: SensorInputs::default(),
            filter: ErrorStateFilter::new(params.tuning, params.gravity, params.field),
            started: false,
            fused: Fused {
                gps: f64::NEG_INFINITY,
                baro: f64::NEG_INFINITY,
                mag: f64::NEG_INFINITY,
            },
            imu: ImuSample::default(),
            sampled_at: 0.0,
            estimate: NominalState::default(),
            clock: SampleClock::new(0.0, params.period),
            time: 0.0,
        }
    }
}

impl Estimator {
    fn check(&self) -> Result<(), String> {
        let p = &self.params;
        if !(p.period.is_finite() && p.period >= PERIOD_MIN) {
            return Err(format!(
                "parameter imu_period = {} must be at least {PERIOD_MIN} s",
                p.period
            ));
        }
        if !(p.gravity.is_finite() && p.gravity > 0.0) {
            return Err(format!("parameter g = {} must be finite and > 0", p.gravity));
        }
        if let Some(k) = (0..3).find(|&k| !p.field[k].is_finite()) {
            return Err(format!(
                "parameter mag_field_{} = {} is not finite",
                ["x", "y", "z"][k],
                p.field[k]
            ));
        }
        p.tuning.check()
    }

    /// Starts the filter's clock at `start` (s), not yet started on readings.
    pub fn initialize(&mut self, start: f64) -> Result<(), String> {
        self.check()?;
        let p = &self.params;
        *self = Self {
            params: *p,
            inputs: self.inputs,
            filter: ErrorStateFilter::new(p.tuning, p.gravity, p.field),
            clock: SampleClock::new(start, p.period),
            time: start,
            ..Self::default()
        };
        Ok(())
    }

    /// Advances from `time` by `h` (s): at each instant of the clock in
    /// [time, time + h) the filter predicts to it from the last instant with
    /// the two IMU samples, then fuses the samples newer than those fused
    /// (GPS, barometer, magnetometer, in that order). The estimate it
    /// outputs is the filter's carried on to `time + h` with the last IMU
    /// sample, so that it is the state at the communication point, as the
    /// plant's outputs are.
    pub fn step(&mut self, time: f64, h: f64) -> Result<(), SimError> {
        let end = time + h;
        check_step(h, end, self.clock.count_in(h), std::iter::once(&self.clock))?;
        self.clock.skip_missed(time);
        while self.clock.next_time() < end - self.clock.tolerance() {
            self.sample(self.clock.next_time());
            self.clock.tick();
        }
        if self.started {
            self.estimate = self.filter.extrapolated(&self.imu, end - self.sampled_at);
        }
        self.time = end;
        Ok(())
    }

    fn sample(&mut self, t: f64) {
        let i = self.inputs;
        let imu = ImuSample {
            specific_force: i.accel.into(),
            rate: i.gyro.into(),
        };
        let newest = Fused {
            gps: i.gps_sample_time,
            baro: i.baro_sample_time,
            mag: i.mag_sample_time,
        };
        if self.started {
            self.filter.predict(&self.imu, &imu, t - self.sampled_at);
            if newest.gps > self.fused.gps {
                self.filter
                    .fuse_gps(&i.gps_position.into(), &i.gps_velocity.into());
            }
            if newest.baro > self.fused.baro {
                self.filter.fuse_baro(i.baro_altitude);
            }
            if newest.mag > self.fused.mag {
                self.filter.fuse_mag(&i.mag.into());
            }
        } else {
            let started = self.filter.start(
                imu.specific_force,
                Vector3::from(i.mag),
                i.gps_position.into(),
                i.gps_velocity.into(),
            );
            if started.is_err() {
                return;
            }
            self.started = true;
        }
        self.fused = newest;
        self.imu = imu;
        self.sampled_at = t;
    }

    /// The time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Whether the filter has started on the readings.
    pub fn started(&self) -> bool {
        self.started
    }

    /// The filter.
    pub fn filter(&self) -> &ErrorStateFilter {
        &self.filter
    }

    /// The estimate at the time (zero until the filter has started).
    pub fn estimate(&self) -> &NominalState {
        &self.estimate
    }

    /// The estimated attitude's angles (rad).
    pub fn euler(&self) -> EulerAngles {
        EulerAngles::from_quaternion(&self.estimate.attitude)
    }

    /// The estimated body rates (rad/s): the last gyroscope sample less the
    /// estimated bias.
    pub fn rates(&self) -> [f64; 3] {
        (self.imu.rate - self.estimate.gyro_bias).into()
    }
}

impl SerializableModel for Estimator {
    fn check_restored(&self) -> Result<(), String> {
        if !self.time.is_finite() {
            return Err(format!("time {} is not finite", self.time));
        }
        self.clock.check("estimator", PERIOD_MIN)?;
        self.check()?;
        self.filter.check()
    }
}

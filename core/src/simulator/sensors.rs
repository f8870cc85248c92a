//! The plant's sampled sensors, IMU, GPS, barometer and magnetometer: what
//! each measures of the plant, when it samples, and what its outputs read.
//!
//! Every sensor samples alike: once at initialization, then with a period of
//! its own at `start + k period` on a [`SampleClock`], or without one at every
//! communication point (Co-Simulation) or event iteration (Model Exchange)
//! when it is noisy; an ideal sensor without a period never samples, its
//! outputs are the true values when read. Between samples the outputs hold.
//! Each draws its noise from a stream of its own of the one `seed` (stream 0,
//! the IMU's, is the one the seed gave before the other sensors existed). The
//! GPS takes no sample while `gps_available` is below 0.5 (an outage): its
//! outputs and sample time hold, and its clock goes on.

use serde::{Deserialize, Serialize};

use super::{Parameters, SampleClock, Simulator};
use crate::model::noise::GaussianNoise;
use crate::model::rigid_body::rotation_matrix;
use crate::model::{Barometer, Gps, GpsReading, Imu, ImuReading, Magnetometer, ParamError};
use nalgebra::Vector3;

/// One of the sampled sensors. At a common instant they read in this order,
/// before the controller acts; their noise streams are independent, so the
/// order changes no value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sensor {
    /// Accelerometer and gyroscope.
    Imu,
    /// Position and velocity in the earth frame.
    Gps,
    /// Barometric altitude.
    Barometer,
    /// The earth's magnetic field in the body frame.
    Magnetometer,
}

impl Sensor {
    /// Every sensor, in the order they read.
    pub const ALL: [Sensor; 4] = [Self::Imu, Self::Gps, Self::Barometer, Self::Magnetometer];

    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Self::Imu => "IMU",
            Self::Gps => "GPS",
            Self::Barometer => "barometer",
            Self::Magnetometer => "magnetometer",
        }
    }
}

impl Parameters {
    /// Whether `sensor` has no noise.
    pub fn is_ideal(&self, sensor: Sensor) -> bool {
        match sensor {
            Sensor::Imu => self.imu.is_ideal(),
            Sensor::Gps => self.gps.is_ideal(),
            Sensor::Barometer => self.barometer.is_ideal(),
            Sensor::Magnetometer => self.magnetometer.is_ideal(),
        }
    }

    fn period(&self, sensor: Sensor) -> f64 {
        match sensor {
            Sensor::Imu => self.imu.period,
            Sensor::Gps => self.gps.period,
            Sensor::Barometer => self.barometer.period,
            Sensor::Magnetometer => self.magnetometer.period,
        }
    }
}

/// A set of sensors, a bit each in the order of [`Sensor::ALL`]; iterating
/// it gives them in that order. An empty set is one comparison, so sensors
/// that are off add almost nothing to a step (measured under callgrind: 7 of
/// about 1200 instructions of a 1 ms step in mode 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
struct SensorSet(u8);

impl SensorSet {
    fn of(sensors: impl Iterator<Item = Sensor>) -> Self {
        Self(sensors.fold(0, |bits, s| bits | 1 << s as u8))
    }

    fn contains(self, sensor: Sensor) -> bool {
        self.0 & 1 << sensor as u8 != 0
    }
}

impl Iterator for SensorSet {
    type Item = Sensor;

    fn next(&mut self) -> Option<Sensor> {
        // Bits beyond the four sensors (a state crafted from bytes) are no sensor.
        self.0 &= 0b1111;
        let first = self.0.trailing_zeros() as usize;
        self.0 &= self.0.wrapping_sub(1);
        Sensor::ALL.get(first).copied()
    }
}

/// When one sensor samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Schedule {
    /// Its instants, when it has a period of its own.
    clock: Option<SampleClock>,
    /// Time of its latest sample (s): the instant's, on a clock, so that it
    /// does not depend on where the communication points fall.
    time: f64,
    /// Instants of its clock passed without a sample since then (an outage).
    missed: u64,
}

impl Schedule {
    /// The time (s) since the latest sample of a sample at `t` (s): on a
    /// clock the period for each instant since, exactly the period without
    /// an outage.
    fn dt(&self, t: f64) -> f64 {
        match self.clock {
            Some(clock) => clock.period() * (self.missed as f64 + 1.0),
            None => t - self.time,
        }
    }
}

/// The sensors, their schedules and the GPS's availability input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct Sensors {
    imu: Imu,
    gps: Gps,
    barometer: Barometer,
    magnetometer: Magnetometer,
    /// In the order of [`Sensor::ALL`].
    schedules: [Schedule; 4],
    /// The sensors with a clock: every use of a clock goes through this set.
    clocked: SensorSet,
    /// The sensors that sample during a run: on a clock, or noisy without
    /// one; the others are read on demand.
    sampled: SensorSet,
    /// The `gps_available` input: a fix at 0.5 and above.
    gps_available: f64,
}

impl Sensors {
    /// The sensors of `params`, their clocks starting at `start` (s); the
    /// first instant, `start` itself, is for the first sample.
    pub(super) fn new(params: &Parameters, start: f64, gps_available: f64) -> Self {
        let seed = params.imu.seed;
        let schedules = Sensor::ALL.map(|sensor| {
            let period = params.period(sensor);
            Schedule {
                clock: (period > 0.0).then(|| SampleClock::new(start, period)),
                time: start,
                missed: 0,
            }
        });
        let clocked = SensorSet::of(Sensor::ALL.into_iter().filter(|&s| params.period(s) > 0.0));
        let noisy = SensorSet::of(Sensor::ALL.into_iter().filter(|&s| !params.is_ideal(s)));
        Self {
            imu: Imu::new(params.imu),
            gps: Gps::new(params.gps, GaussianNoise::stream(seed, Sensor::Gps as u32)),
            barometer: Barometer::new(
                params.barometer,
                GaussianNoise::stream(seed, Sensor::Barometer as u32),
            ),
            magnetometer: Magnetometer::new(
                params.magnetometer,
                GaussianNoise::stream(seed, Sensor::Magnetometer as u32),
            ),
            schedules,
            clocked,
            sampled: SensorSet(clocked.0 | noisy.0),
            gps_available,
        }
    }

    /// The clocks of the sensors that have a period.
    #[inline]
    pub(super) fn clocks(&self) -> impl Iterator<Item = &SampleClock> {
        self.clocked
            .filter_map(|s| self.schedules[s as usize].clock.as_ref())
    }

    /// The first sensor whose clock is due at `t` (s).
    #[inline]
    pub(super) fn due(&self, t: f64) -> Option<Sensor> {
        self.clocked
            .into_iter()
            .find(|&s| self.schedules[s as usize].clock.is_some_and(|c| c.is_due(t)))
    }

    /// Brings every clock left more than a period behind `t` (s) to its
    /// latest instant (see [`SampleClock::skip_missed`]).
    #[inline]
    pub(super) fn skip_missed(&mut self, t: f64) {
        for sensor in self.clocked {
            if let Some(clock) = &mut self.schedules[sensor as usize].clock {
                clock.skip_missed(t);
            }
        }
    }

    /// Checks the clocks of a state decoded from bytes: any period above 0,
    /// as their parameters allow.
    pub(super) fn check_clocks(&self) -> Result<(), String> {
        for sensor in self.clocked {
            if let Some(clock) = self.schedules[sensor as usize].clock {
                clock.check(sensor.name(), 0.0)?;
            }
        }
        Ok(())
    }

    fn has_fix(&self) -> bool {
        self.gps_available >= 0.5
    }
}

/// Refuses a sensor parameter that is not finite, or negative where it may
/// not be, naming it.
pub(super) fn check_sensors(params: &Parameters) -> Result<(), ParamError> {
    let (imu, gps, baro, mag) = (&params.imu, &params.gps, &params.barometer, &params.magnetometer);
    let not_negative = [
        ("imu_period", imu.period),
        ("accel_noise_density", imu.accel.density),
        ("gyro_noise_density", imu.gyro.density),
        ("accel_bias_random_walk", imu.accel.bias_random_walk),
        ("gyro_bias_random_walk", imu.gyro.bias_random_walk),
        ("accel_turn_on_bias", imu.accel.turn_on_bias),
        ("gyro_turn_on_bias", imu.gyro.turn_on_bias),
        ("gps_period", gps.period),
        ("gps_position_noise_horizontal", gps.position_noise_horizontal),
        ("gps_position_noise_vertical", gps.position_noise_vertical),
        ("gps_velocity_noise_horizontal", gps.velocity_noise_horizontal),
        ("gps_velocity_noise_vertical", gps.velocity_noise_vertical),
        ("gps_bias_std", gps.bias_std),
        ("gps_bias_correlation_time", gps.bias_correlation_time),
        ("baro_period", baro.period),
        ("baro_noise", baro.noise),
        ("baro_bias_random_walk", baro.bias_random_walk),
        ("mag_period", mag.period),
        ("mag_noise", mag.noise),
    ];
    let any_sign = [
        ("baro_ground_altitude", baro.ground_altitude),
        ("mag_field_x", mag.field[0]),
        ("mag_field_y", mag.field[1]),
        ("mag_field_z", mag.field[2]),
    ];
    for (name, value) in not_negative {
        if !value.is_finite() {
            return Err(ParamError::NotFinite { name, value });
        }
        if value < 0.0 {
            return Err(ParamError::Negative { name, value });
        }
    }
    match any_sign.into_iter().find(|(_, value)| !value.is_finite()) {
        Some((name, value)) => Err(ParamError::NotFinite { name, value }),
        None => Ok(()),
    }
}

impl Simulator {
    /// Builds the sensors of the parameters at `start` (s) and takes their
    /// first samples there, the GPS's whatever its availability (its first
    /// fix), so that every output has a value from the start.
    pub(super) fn start_sensors(&mut self, start: f64) {
        self.sensors = Sensors::new(&self.params, start, self.sensors.gps_available);
        for sensor in Sensor::ALL {
            self.take_sample(sensor, start);
        }
    }

    /// One sample of `sensor` at time `t` (s), its clock's instant if it has
    /// one; during a GPS outage the GPS's clock moves on without a sample.
    pub(super) fn sample_sensor(&mut self, sensor: Sensor, t: f64) {
        if sensor == Sensor::Gps && !self.sensors.has_fix() {
            let schedule = &mut self.sensors.schedules[sensor as usize];
            if let Some(clock) = &mut schedule.clock {
                clock.tick();
                schedule.missed = schedule.missed.saturating_add(1);
            }
            return;
        }
        self.take_sample(sensor, t);
    }

    fn take_sample(&mut self, sensor: Sensor, t: f64) {
        let schedule = self.sensors.schedules[sensor as usize];
        let dt = schedule.dt(t);
        match sensor {
            Sensor::Imu => {
                let truth = self.imu_truth();
                self.sensors.imu.sample(&truth, dt);
            }
            Sensor::Gps => {
                let truth = self.gps_truth();
                self.sensors.gps.sample(&truth, dt);
            }
            Sensor::Barometer => {
                let z = self.state().position.z;
                self.sensors.barometer.sample(z, dt);
            }
            Sensor::Magnetometer => {
                let rotation = rotation_matrix(&self.state().attitude);
                self.sensors.magnetometer.sample(&rotation);
            }
        }
        let schedule = &mut self.sensors.schedules[sensor as usize];
        schedule.time = schedule.clock.map_or(t, |c| c.next_time());
        schedule.missed = 0;
        if let Some(clock) = &mut schedule.clock {
            clock.tick();
        }
    }

    /// Samples, at `t` (s), every sensor due then: those whose clock is due
    /// (brought first to the latest instant with `catch_up`, for an importer
    /// that jumped over instants), and the noisy ones without a clock.
    #[inline]
    pub(super) fn sample_due_sensors(&mut self, t: f64, catch_up: bool) {
        // Inlined to this test: with every sensor off a step pays no call.
        if self.sensors.sampled != SensorSet::default() {
            self.sample_sensors_due(t, catch_up);
        }
    }

    fn sample_sensors_due(&mut self, t: f64, catch_up: bool) {
        for sensor in self.sensors.sampled {
            let clock = &mut self.sensors.schedules[sensor as usize].clock;
            let due = match clock {
                Some(clock) if clock.is_due(t) => {
                    if catch_up {
                        clock.catch_up(t);
                    }
                    true
                }
                Some(_) => false,
                None => true,
            };
            if due {
                self.sample_sensor(sensor, t);
            }
        }
    }

    /// Whether `sensor`'s outputs are its true values now: an ideal sensor
    /// without a period (the GPS while it has a fix).
    fn reads_now(&self, sensor: Sensor) -> bool {
        !self.sensors.sampled.contains(sensor) && (sensor != Sensor::Gps || self.sensors.has_fix())
    }

    /// What an ideal IMU reads now: the specific force `Q^T (dv/dt - G)` and
    /// the body rates; on the ground that holds the vehicle, dv/dt = 0.
    fn imu_truth(&self) -> ImuReading {
        let s = self.plant.state();
        let g = self.params.airframe.g;
        let held = self.plant.is_held_by_ground();
        let acceleration = if held {
            Vector3::zeros()
        } else {
            self.plant.state_derivative().velocity
        };
        ImuReading {
            accel: rotation_matrix(&s.attitude).transpose() * (acceleration + Vector3::new(0.0, 0.0, g)),
            gyro: s.rates,
        }
    }

    /// What an ideal GPS reads now: the position and velocity.
    fn gps_truth(&self) -> GpsReading {
        let s = self.plant.state();
        GpsReading {
            position: s.position,
            velocity: s.velocity,
        }
    }

    /// The IMU's reading: its last sample, or, ideal and without a period of
    /// its own, the true values now (nothing to draw, so nothing to store).
    pub fn imu_reading(&self) -> ImuReading {
        if self.reads_now(Sensor::Imu) {
            self.imu_truth()
        } else {
            *self.sensors.imu.reading()
        }
    }

    /// The GPS's reading (earth frame): its last sample, or the true position
    /// and velocity now (ideal, without a period, with a fix).
    pub fn gps_reading(&self) -> GpsReading {
        if self.reads_now(Sensor::Gps) {
            self.gps_truth()
        } else {
            *self.sensors.gps.reading()
        }
    }

    /// The barometer's altitude above the ground (m): its last sample, or the
    /// ISA round trip of z now (ideal, without a period).
    pub fn baro_altitude(&self) -> f64 {
        if self.reads_now(Sensor::Barometer) {
            self.params.barometer.ideal_altitude(self.state().position.z)
        } else {
            self.sensors.barometer.altitude()
        }
    }

    /// The magnetometer's reading (T, body frame): its last sample, or
    /// `Q(q)^T B_E` now (ideal, without a period).
    pub fn mag_reading(&self) -> Vector3<f64> {
        if self.reads_now(Sensor::Magnetometer) {
            self.params
                .magnetometer
                .field_in_body(&rotation_matrix(&self.state().attitude))
        } else {
            self.sensors.magnetometer.reading()
        }
    }

    /// Time of `sensor`'s latest sample (s): the current time for a sensor
    /// whose outputs are its true values now.
    pub fn sample_time(&self, sensor: Sensor) -> f64 {
        if self.reads_now(sensor) {
            self.time
        } else {
            self.sensors.schedules[sensor as usize].time
        }
    }

    /// The `gps_available` input (1: a fix, 0: an outage).
    pub fn gps_available(&self) -> f64 {
        self.sensors.gps_available
    }

    /// Sets the `gps_available` input (the caller keeps it in [0, 1]). An
    /// outage that begins while the GPS is read on demand holds what it
    /// reads at that moment, and that moment as its sample time.
    pub fn set_gps_available(&mut self, available: f64) {
        let live = self.reads_now(Sensor::Gps);
        self.sensors.gps_available = available;
        if live && !self.sensors.has_fix() {
            let truth = self.gps_truth();
            self.sensors.gps.hold(truth);
            self.sensors.schedules[Sensor::Gps as usize].time = self.time;
        }
    }

    /// The IMU (its biases and noise state).
    pub fn imu(&self) -> &Imu {
        &self.sensors.imu
    }

    /// The GPS (its position error and noise state).
    pub fn gps(&self) -> &Gps {
        &self.sensors.gps
    }

    /// The barometer (its bias, last pressure and noise state).
    pub fn barometer(&self) -> &Barometer {
        &self.sensors.barometer
    }

    /// The magnetometer (its noise state).
    pub fn magnetometer(&self) -> &Magnetometer {
        &self.sensors.magnetometer
    }
}

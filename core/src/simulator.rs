//! What one FMU instance simulates: the plant, the optional cascaded PID
//! sampled on its own clock, the sensors sampled on theirs, their parameters
//! and inputs, and the time. Knows nothing of FMI.

use std::fmt;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::control::attitude::Tilt;
use crate::control::DEFAULT_SAMPLE_PERIOD;
use crate::control::{CascadedPid, ControlMode, ControlOutput, Gains, Limits, Measurement, Setpoints};
mod clock;
mod linearization;
mod model_exchange;
mod sensors;

pub use clock::{SampleClock, SAMPLE_TOLERANCE};
pub use linearization::{Tangents, LINEARIZED_INPUT_COUNT, LINEARIZED_OUTPUT_COUNT};
pub use model_exchange::{EventUpdate, EVENT_INDICATOR_COUNT};
pub use sensors::Sensor;
use sensors::{check_sensors, Sensors};

use crate::model::{
    integrator::for_each_substep, Airframe, BarometerParams, EulerAngles, GpsParams, Hexacopter, ImuParams,
    MagnetometerParams, ParamError, ParamWarning, RigidBodyState, RotorSpeedError, Surroundings,
    DEFAULT_MAX_STEP, ROTOR_COUNT,
};

/// Parameters, fixed at initialization unless noted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// The airframe (paper Table 3, g = 9.81 by default).
    pub airframe: Airframe,
    /// Initial position (x0, y0, z0) in the earth frame (m).
    pub position0: [f64; 3],
    /// Initial attitude (roll0, pitch0, yaw0), ZYX Euler angles (rad).
    pub attitude0: [f64; 3],
    /// Initial velocity (vx0, vy0, vz0) in the earth frame (m/s).
    pub velocity0: [f64; 3],
    /// Initial body rates (p, q, r) (rad/s).
    pub rates0: [f64; 3],
    /// Initial speed of every rotor (rad/s), with motor dynamics on (without
    /// them the rotors are at their command from the first step).
    pub motor_speed0: f64,
    /// Whether flat ground at z = 0 exists.
    pub ground_contact: bool,
    /// Largest internal RK4 step (s).
    pub max_step: f64,
    /// What the inputs command.
    pub control_mode: ControlMode,
    /// Controller gains (tunable: changes apply at the next sample).
    pub gains: Gains,
    /// Controller limits.
    pub limits: Limits,
    /// Controller sample period (s).
    pub control_period: f64,
    /// Whether the internal controller knows the rotor health (perfect fault
    /// detection) and allocates around a lost rotor.
    pub fault_detection: bool,
    /// The IMU; its `seed` seeds every sensor's noise.
    pub imu: ImuParams,
    /// The GPS.
    pub gps: GpsParams,
    /// The barometer.
    pub barometer: BarometerParams,
    /// The magnetometer.
    pub magnetometer: MagnetometerParams,
}

impl Default for Parameters {
    fn default() -> Self {
        Self {
            airframe: Airframe::default(),
            position0: [0.0; 3],
            attitude0: [0.0; 3],
            velocity0: [0.0; 3],
            rates0: [0.0; 3],
            motor_speed0: 0.0,
            ground_contact: true,
            max_step: DEFAULT_MAX_STEP,
            control_mode: ControlMode::MotorSpeeds,
            gains: Gains::default(),
            limits: Limits::default(),
            control_period: DEFAULT_SAMPLE_PERIOD,
            fault_detection: true,
            imu: ImuParams::default(),
            gps: GpsParams::default(),
            barometer: BarometerParams::default(),
            magnetometer: MagnetometerParams::default(),
        }
    }
}

/// Why the simulator cannot start or go on.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// A parameter is invalid.
    Param(ParamError),
    /// A rotor speed command is not finite.
    Input(RotorSpeedError),
    /// A step would need more internal steps or samples than one call may take.
    StepTooLong {
        /// The step (s).
        h: f64,
        /// Internal steps and controller samples it would need.
        work: f64,
    },
    /// At this time the controller period is below the resolution of f64 time.
    TimeResolution {
        /// The time (s).
        time: f64,
    },
    /// A quaternion of zero norm was given as a state.
    ZeroQuaternion,
}

/// Largest number of RK4 sub-steps plus controller samples one step may take
/// (about ten seconds of CPU): a longer step is refused rather than left to
/// run for hours.
pub const MAX_WORK_PER_STEP: f64 = 1e8;

/// Refuses a step of `h` (s) to `end` (s) that would take `work` internal
/// steps and samples, more than [`MAX_WORK_PER_STEP`], or that runs on a
/// clock whose period the time cannot resolve at `end`: what every model of
/// the workspace checks before it moves.
#[inline(always)]
pub fn check_step<'a>(
    h: f64,
    end: f64,
    work: f64,
    mut clocks: impl Iterator<Item = &'a SampleClock>,
) -> Result<(), SimError> {
    if work.is_nan() || work > MAX_WORK_PER_STEP {
        return Err(SimError::StepTooLong { h, work });
    }
    if clocks.any(|c| c.is_unresolved_at(end)) {
        return Err(SimError::TimeResolution { time: end });
    }
    Ok(())
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Param(e) => e.fmt(f),
            Self::Input(e) => e.fmt(f),
            Self::StepTooLong { h, work } => write!(
                f,
                "a step of {h} s would take {work:.3e} internal steps and samples, more than the {MAX_WORK_PER_STEP:e} \
                 one call may take: use shorter communication steps"
            ),
            Self::TimeResolution { time } => {
                write!(f, "at time {time} s the control_period is below the resolution of the time")
            }
            Self::ZeroQuaternion => write!(f, "the attitude quaternion (q0, q1, q2, q3) has zero norm"),
        }
    }
}

impl From<ParamError> for SimError {
    fn from(e: ParamError) -> Self {
        Self::Param(e)
    }
}

/// The simulated system of one instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Simulator {
    /// Parameters; changes take effect at the next [`Simulator::initialize`]
    /// (gains: at the next controller sample).
    pub params: Parameters,
    /// Current inputs: rotor speed commands (mode 0) and set points (modes 1, 2).
    pub inputs: Setpoints,
    /// Time derivatives of the inputs (unit/s): within a step, each input
    /// follows inputs + slope (t - step start); zero holds them.
    pub input_slopes: Setpoints,
    /// Current inputs acting on the plant: wind, external force and torque,
    /// rotor health (the caller keeps them finite, the health in [0, 1]).
    pub surroundings: Surroundings,
    plant: Hexacopter,
    controller: CascadedPid,
    /// What the controller decided at its last sample.
    control: ControlOutput,
    /// The controller's instants (modes 1, 2).
    controller_clock: SampleClock,
    /// The IMU, GPS, barometer and magnetometer, with their clocks.
    sensors: Sensors,
    time: f64,
    /// Model Exchange: whether the ground holds the vehicle (switched at events).
    on_ground: bool,
}

impl Default for Simulator {
    fn default() -> Self {
        let params = Parameters::default();
        let (plant, controller) = build(&params).expect("default parameters are valid").0;
        Self {
            params,
            inputs: Setpoints::default(),
            input_slopes: Setpoints::default(),
            surroundings: Surroundings::default(),
            plant,
            controller,
            control: ControlOutput::default(),
            controller_clock: SampleClock::new(0.0, params.control_period),
            sensors: Sensors::new(&params, 0.0, 1.0),
            time: 0.0,
            on_ground: false,
        }
    }
}

type Built = ((Hexacopter, CascadedPid), Vec<ParamWarning>);

fn build(params: &Parameters) -> Result<Built, ParamError> {
    let start = params
        .position0
        .iter()
        .chain(&params.attitude0)
        .chain(&params.velocity0)
        .chain(&params.rates0)
        .chain([&params.motor_speed0]);
    let names = [
        "x0",
        "y0",
        "z0",
        "roll0",
        "pitch0",
        "yaw0",
        "vx0",
        "vy0",
        "vz0",
        "p_start",
        "q_start",
        "r_start",
        "motor_speed0",
    ];
    for (name, &value) in names.into_iter().zip(start) {
        if !value.is_finite() {
            return Err(ParamError::NotFinite { name, value });
        }
    }
    if params.ground_contact && params.position0[2] < 0.0 {
        // Starting inside the ground would be silently moved to z = 0.
        return Err(ParamError::Negative {
            name: "z0",
            value: params.position0[2],
        });
    }
    if params.motor_speed0 < 0.0 {
        return Err(ParamError::Negative {
            name: "motor_speed0",
            value: params.motor_speed0,
        });
    }
    for (name, value) in [
        ("control_period", params.control_period),
        ("integrator_max_step", params.max_step),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(ParamError::NotPositive { name, value });
        }
    }
    check_sensors(params)?;
    let [roll, pitch, yaw] = params.attitude0;
    let state = RigidBodyState {
        attitude: EulerAngles { roll, pitch, yaw }.to_quaternion(),
        velocity: Vector3::from(params.velocity0),
        rates: Vector3::from(params.rates0),
        ..RigidBodyState::at_rest(Vector3::from(params.position0))
    };
    let (mut plant, warnings) = Hexacopter::new(params.airframe, state)?;
    plant.set_max_step(params.max_step)?;
    let lag = params.airframe.motor_time_constant;
    for (name, tau) in [
        ("motor_time_constant_up", lag.up),
        ("motor_time_constant_down", lag.down),
    ] {
        if tau > 0.0 && tau < params.max_step {
            // RK4 on dw/dt = (c - w)/tau is unstable beyond h/tau = 2.8 and
            // inaccurate well before.
            return Err(ParamError::BelowStep {
                name,
                value: tau,
                step: params.max_step,
            });
        }
    }
    plant.ground.enabled = params.ground_contact;
    let w0 = params.motor_speed0.min(params.airframe.motor_speed_max);
    plant.set_rotor_states(&[w0; ROTOR_COUNT]);
    let mut controller =
        CascadedPid::with_allocation(&params.airframe, plant.allocation(), params.gains, params.limits);
    controller.set_mode(params.control_mode);
    Ok(((plant, controller), warnings))
}

impl Simulator {
    /// Builds the plant and the controller from the parameters and starts the
    /// clocks at `start_time` (s); returns warnings about implausible
    /// parameters, or the first invalid one.
    pub fn initialize(&mut self, start_time: f64) -> Result<Vec<ParamWarning>, SimError> {
        let ((plant, controller), warnings) = build(&self.params)?;
        self.plant = plant;
        self.controller = controller;
        self.control = ControlOutput::default();
        self.controller_clock = SampleClock::new(start_time, self.params.control_period);
        self.time = start_time;
        // The new controller's health is that of intact rotors, and so is
        // the new plant's: it is told of other surroundings with the plant.
        self.apply_surroundings();
        self.on_ground = self.params.ground_contact && self.plant.is_held_by_ground();
        // The sensors read once at the start; with a period of their own they
        // then sample at start + k period, k >= 1.
        self.start_sensors(start_time);
        Ok(warnings)
    }

    /// Advances from `time` (s), the caller's view of the current time, by `h`
    /// (s). In mode 0 the rotor speed commands are held over the step; in
    /// modes 1 and 2 the controller runs at every sample instant in
    /// [time, time + h) and its rotor speeds are held until the next one, so
    /// the trajectory does not depend on how the caller splits time into
    /// steps. Each sensor samples at its own instants in (time, time + h], or
    /// at the end of the step when it has no period and is noisy. A refused
    /// step changes nothing.
    pub fn step(&mut self, time: f64, h: f64) -> Result<(), SimError> {
        let end = time + h;
        let controlled = self.is_controlled();
        let samples: f64 = self.clocks(controlled).map(|c| c.count_in(h)).sum();
        // The plant's own step, which its sub-steps take, and the ramp's:
        // the same in every run, but not in an FMU state crafted from bytes.
        let work = h / self.params.max_step.min(self.plant.max_step()) + samples;
        check_step(h, end, work, self.clocks(controlled))?;
        // Some slope != 0.0 exactly when their bits, sign bits shifted out,
        // are not all zero: one branch-free test of the six.
        let slopes = self
            .input_slopes
            .motor_speeds
            .iter()
            .fold(0, |bits, v| bits | v.to_bits());
        let ramped = !controlled && slopes << 1 != 0;
        if controlled || ramped {
            if ramped {
                // The ramp is linear, so it is finite all through the step if it is
                // at the end: checked before anything moves.
                let at_end = self.inputs_at(h).motor_speeds;
                if let Some((i, &value)) = at_end.iter().enumerate().find(|(_, w)| !w.is_finite()) {
                    return Err(SimError::Input(RotorSpeedError { motor: i + 1, value }));
                }
            }
            self.apply_surroundings();
        } else {
            // The command and the surroundings held over the step, with one
            // update of the plant's held loads.
            self.plant
                .set_inputs(&self.inputs.motor_speeds, &self.surroundings)
                .map_err(SimError::Input)?;
        }
        if controlled {
            self.controller_clock.skip_missed(time);
        }
        self.sensors.skip_missed(time);
        match self
            .clocks(controlled)
            .map(SampleClock::tolerance)
            .reduce(f64::min)
        {
            None => self.advance(0.0, h, ramped),
            Some(tolerance) => {
                let mut t = time;
                // Instants due in [time, end): one due exactly at `end` runs at
                // the start of the next step, after the importer has set that
                // step's inputs.
                while t < end - tolerance {
                    // At a common instant the sensors read first, the forces
                    // up to the instant, as they do at a step's end.
                    if let Some(sensor) = self.sensors.due(t) {
                        self.sample_sensor(sensor, t);
                        continue;
                    }
                    if controlled && self.controller_clock.is_due(t) {
                        self.sample(t - time);
                        continue;
                    }
                    let target = self
                        .clocks(controlled)
                        .map(|c| (c.next_time(), c.tolerance()))
                        .filter(|&(next, tolerance)| next < end - tolerance)
                        .map(|(next, _)| next)
                        .fold(end, f64::min);
                    self.advance(t - time, target - t, ramped);
                    t = target;
                }
            }
        }
        self.time = end;
        // The sensors' instants at the step's end are served now, from the
        // state they measure (the controller's waits for the next step's inputs).
        self.sample_due_sensors(end, false);
        self.on_ground = self.params.ground_contact && self.plant.is_held_by_ground();
        Ok(())
    }

    /// Advances the plant by `h` (s) from `elapsed` (s) into the current step.
    /// With `ramped` rotor speed inputs (mode 0 with slopes, which the caller
    /// tested once for the step) each RK4 sub-step holds the ramp's value at
    /// its midpoint, second-order accurate like the ramp itself.
    #[inline(always)]
    fn advance(&mut self, elapsed: f64, h: f64, ramped: bool) {
        if !ramped {
            self.plant.advance(h);
            return;
        }
        let mut at = elapsed;
        for_each_substep(h, self.params.max_step, |sub| {
            let speeds = self.inputs_at(at + 0.5 * sub).motor_speeds;
            // Finite: between the checked ends of the ramp.
            let _ = self.plant.set_rotor_speeds(&speeds);
            self.plant.advance(sub);
            at += sub;
        });
    }

    /// Passes the surroundings to the plant and, when they changed and the
    /// controller runs with fault detection, their rotor health to the
    /// controller: the health it reads at its next sample, told now because
    /// the plant's comparison already says whether it changed (the
    /// controller does nothing in between).
    #[inline]
    pub(crate) fn apply_surroundings(&mut self) {
        if self.plant.set_surroundings(&self.surroundings)
            && self.is_controlled()
            && self.params.fault_detection
        {
            self.controller.set_rotor_health(&self.surroundings.health);
        }
    }

    /// The clocks that run: the controller's (when `controlled`) and the
    /// sensors' with a period.
    fn clocks(&self, controlled: bool) -> impl Iterator<Item = &SampleClock> {
        controlled
            .then_some(&self.controller_clock)
            .into_iter()
            .chain(self.sensors.clocks())
    }

    /// Whether the controller runs (modes 1 and 2).
    fn is_controlled(&self) -> bool {
        self.params.control_mode != ControlMode::MotorSpeeds
    }

    /// The inputs `elapsed` seconds after the start of the current step.
    fn inputs_at(&self, elapsed: f64) -> Setpoints {
        let (u, slope) = (&self.inputs, &self.input_slopes);
        let at = |value: f64, rate: f64| value + rate * elapsed;
        Setpoints {
            motor_speeds: std::array::from_fn(|i| at(u.motor_speeds[i], slope.motor_speeds[i])),
            roll: at(u.roll, slope.roll),
            pitch: at(u.pitch, slope.pitch),
            yaw: at(u.yaw, slope.yaw),
            x: at(u.x, slope.x),
            y: at(u.y, slope.y),
            z: at(u.z, slope.z),
        }
    }

    /// One controller sample at the current state, `elapsed` seconds into the
    /// current step (for ramped inputs).
    fn sample(&mut self, elapsed: f64) {
        // The rotor health is already the controller's (`apply_surroundings`).
        let state = self.plant.state();
        let measurement = Measurement::from_state(state);
        let tilt = Tilt::of_quaternion(&state.attitude, &measurement.euler);
        let setpoints = self.inputs_at(elapsed);
        let control =
            self.controller
                .update_with_tilt(&measurement, &tilt, &setpoints, self.params.control_period);
        // The allocation never returns a non-finite speed. The plant reads the
        // speeds before the output is copied into `self.control`: read from
        // the copy, they waited for the copy's wide loads of the fresh
        // output (store forwarding fails there) at every sample.
        let _ = self.plant.set_rotor_speeds(&control.rotor_speeds);
        self.control = control;
        self.controller_clock.tick();
    }

    /// Changes gains (tunable parameters) between samples.
    pub fn set_gains(&mut self, change: impl FnOnce(&mut Gains)) {
        change(&mut self.params.gains);
        self.controller.set_gains(self.params.gains);
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Checks the sample clocks of a simulator decoded from bytes (an FMU
    /// state), the controller's period at least `control_period_min` (s):
    /// see [`SampleClock::check`]. The sensors' may be any above 0, as their
    /// parameters.
    pub fn check_clocks(&self, control_period_min: f64) -> Result<(), String> {
        self.controller_clock.check("controller", control_period_min)?;
        self.sensors.check_clocks()
    }

    /// Checks the controller of a simulator decoded from bytes: see
    /// [`CascadedPid::check_derived`].
    pub fn check_controller(&self) -> Result<(), String> {
        self.controller.check_derived()
    }

    /// The plant.
    pub fn plant(&self) -> &Hexacopter {
        &self.plant
    }

    /// Rigid-body state of the plant.
    pub fn state(&self) -> &RigidBodyState {
        self.plant.state()
    }

    /// ZYX Euler angles of the current attitude (rad).
    pub fn euler_angles(&self) -> EulerAngles {
        self.plant.euler_angles()
    }

    /// What the controller decided at its last sample (zero before the first
    /// sample and in mode 0).
    pub fn control(&self) -> &ControlOutput {
        &self.control
    }

    /// Speed of the air relative to the body, |v - wind| (m/s).
    pub fn airspeed(&self) -> f64 {
        (self.state().velocity - self.surroundings.wind).norm()
    }
}

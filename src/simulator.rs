//! What one FMU instance simulates: the plant, the optional cascaded PID
//! sampled on its own clock, their parameters and inputs, and the time.
//! Knows nothing of FMI.

use std::fmt;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::control::DEFAULT_SAMPLE_PERIOD;
use crate::control::{CascadedPid, ControlMode, ControlOutput, Gains, Limits, Measurement, Setpoints};
mod linearization;
mod model_exchange;

pub use linearization::{Tangents, LINEARIZED_OUTPUT_COUNT};
pub use model_exchange::{EventUpdate, EVENT_INDICATOR_COUNT};

use crate::model::{
    integrator::for_each_substep, Airframe, EulerAngles, Hexacopter, ParamError, ParamWarning,
    RigidBodyState, RotorSpeedError, DEFAULT_MAX_STEP, ROTOR_COUNT,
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
}

impl Default for Parameters {
    fn default() -> Self {
        Self {
            airframe: Airframe::default(),
            position0: [0.0; 3],
            attitude0: [0.0; 3],
            ground_contact: true,
            max_step: DEFAULT_MAX_STEP,
            control_mode: ControlMode::MotorSpeeds,
            gains: Gains::default(),
            limits: Limits::default(),
            control_period: DEFAULT_SAMPLE_PERIOD,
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

/// Relative tolerance (of the sample period) within which a time counts as a
/// sample instant, so that communication points that are sums of rounded steps
/// neither miss a sample nor create a sliver segment.
const SAMPLE_TOLERANCE: f64 = 1e-9;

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
    plant: Hexacopter,
    controller: CascadedPid,
    /// What the controller decided at its last sample.
    control: ControlOutput,
    start_time: f64,
    /// Index of the next controller sample, due at start_time + k * control_period.
    next_sample: u64,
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
            plant,
            controller,
            control: ControlOutput::default(),
            start_time: 0.0,
            next_sample: 0,
            time: 0.0,
            on_ground: false,
        }
    }
}

type Built = ((Hexacopter, CascadedPid), Vec<ParamWarning>);

fn build(params: &Parameters) -> Result<Built, ParamError> {
    let pose = params.position0.iter().chain(&params.attitude0);
    for (name, &value) in ["x0", "y0", "z0", "roll0", "pitch0", "yaw0"]
        .into_iter()
        .zip(pose)
    {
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
    if !(params.control_period.is_finite() && params.control_period > 0.0) {
        return Err(ParamError::NotPositive {
            name: "control_period",
            value: params.control_period,
        });
    }
    let [roll, pitch, yaw] = params.attitude0;
    let state = RigidBodyState {
        attitude: EulerAngles { roll, pitch, yaw }.to_quaternion(),
        ..RigidBodyState::at_rest(Vector3::from(params.position0))
    };
    let (mut plant, warnings) = Hexacopter::new(params.airframe, state)?;
    plant.set_max_step(params.max_step)?;
    plant.ground.enabled = params.ground_contact;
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
        self.start_time = start_time;
        self.next_sample = 0;
        self.time = start_time;
        self.on_ground = self.params.ground_contact && self.plant.is_held_by_ground();
        Ok(warnings)
    }

    /// Advances from `time` (s), the caller's view of the current time, by `h`
    /// (s). In mode 0 the rotor speed commands are held over the step; in
    /// modes 1 and 2 the controller runs at every sample instant in
    /// [time, time + h) and its rotor speeds are held until the next one, so
    /// the trajectory does not depend on how the caller splits time into steps.
    pub fn step(&mut self, time: f64, h: f64) -> Result<(), SimError> {
        let end = time + h;
        let period = self.params.control_period;
        let samples = if self.is_controlled() { h / period } else { 0.0 };
        let work = h / self.params.max_step + samples;
        if work.is_nan() || work > MAX_WORK_PER_STEP {
            return Err(SimError::StepTooLong { h, work });
        }
        if self.is_controlled() && (end + period) - end <= 0.5 * period {
            return Err(SimError::TimeResolution { time: end });
        }
        if !self.is_controlled() && self.input_slopes.motor_speeds == [0.0; ROTOR_COUNT] {
            self.plant
                .set_rotor_speeds(&self.inputs.motor_speeds)
                .map_err(SimError::Input)?;
            self.plant.advance(h);
        } else if !self.is_controlled() {
            // The ramp is linear, so it is finite all through the step if it is
            // at the end: checked before anything moves, so that a refused step
            // leaves the plant and the time as they were.
            if let Some((i, &value)) =
                (self.inputs_at(h).motor_speeds.iter().enumerate()).find(|(_, w)| !w.is_finite())
            {
                return Err(SimError::Input(RotorSpeedError { motor: i + 1, value }));
            }
            // Ramped rotor speeds: each RK4 sub-step holds the ramp's value at
            // its midpoint, second-order accurate like the ramp itself.
            let mut elapsed = 0.0;
            for_each_substep(h, self.params.max_step, |sub| {
                let speeds = self.inputs_at(elapsed + 0.5 * sub).motor_speeds;
                // Finite: between the checked ends of the ramp.
                let _ = self.plant.set_rotor_speeds(&speeds);
                self.plant.advance(sub);
                elapsed += sub;
            });
        } else {
            let tolerance = SAMPLE_TOLERANCE * self.params.control_period;
            let mut t = time;
            // Samples due in [time, end): one due exactly at `end` runs at the
            // start of the next step, after the importer has set that step's inputs.
            while t < end - tolerance {
                if self.sample_due(t) {
                    self.sample(t - time);
                    continue;
                }
                let sample_time = self.next_sample_time();
                let target = if sample_time < end - tolerance {
                    sample_time
                } else {
                    end
                };
                self.plant.advance(target - t);
                t = target;
            }
        }
        self.time = end;
        self.on_ground = self.params.ground_contact && self.plant.is_held_by_ground();
        Ok(())
    }

    /// Time of the next controller sample (s).
    fn next_sample_time(&self) -> f64 {
        self.start_time + self.next_sample as f64 * self.params.control_period
    }

    /// Whether the next controller sample is due at time `t` (s): within a
    /// relative [`SAMPLE_TOLERANCE`] of the period, so that communication points
    /// that are sums of rounded steps neither miss a sample nor make a sliver.
    fn sample_due(&self, t: f64) -> bool {
        self.next_sample_time() <= t + SAMPLE_TOLERANCE * self.params.control_period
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
        let measurement = Measurement::from_state(self.plant.state());
        let setpoints = self.inputs_at(elapsed);
        self.control = self
            .controller
            .update(&measurement, &setpoints, self.params.control_period);
        // The allocation never returns a non-finite speed.
        let _ = self.plant.set_rotor_speeds(&self.control.rotor_speeds);
        self.next_sample += 1;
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
}

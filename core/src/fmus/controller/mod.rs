//! The controller FMU: the hexacopter's cascaded PID (the same
//! [`CascadedPid`] the plant runs internally in modes 1 and 2) as a
//! Co-Simulation FMU of its own. It reads the measured vehicle state (named as
//! the plant's outputs), the set points and the rotor health, samples on its
//! own clock every `control_period`, and writes `motor_speed_cmd[1..6]`.

mod table;

use serde::{Deserialize, Serialize};

use crate::control::{CascadedPid, ControlMode, ControlOutput, Gains, Measurement, Setpoints};
use crate::fmi::fmu_state::SerializableModel;
use crate::model::{Allocation, EulerAngles, ParamError, ParamWarning, HEXA_X, ROTOR_COUNT};
use crate::simulator::{check_step, Parameters, SimError};
use crate::variables::{DefaultExperiment, FmuInfo, Interfaces};

pub use table::MODEL_IDENTIFIER;

/// What the controller FMU says of itself.
pub const INFO: FmuInfo = FmuInfo {
    model_name: "HexacopterController",
    model_identifier: MODEL_IDENTIFIER,
    description: "The hexacopter's cascaded PID controller (Le & Nam 2015, section 4) with its fault-aware \
                  rotor allocation: measured state and set points in, rotor speed commands out",
    interfaces: Interfaces::CoSimulation,
    capabilities: crate::fmus::SAMPLED_CO_SIMULATION,
    default_experiment: DefaultExperiment {
        start: 0.0,
        stop: 30.0,
        step: 0.001,
    },
};

/// The measured vehicle state the controller reads (inputs named as the
/// plant's outputs).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MeasuredState {
    /// x, y, z (m), earth frame, z up.
    pub position: [f64; 3],
    /// vx, vy, vz (m/s), earth frame.
    pub velocity: [f64; 3],
    /// roll, pitch, yaw (rad), ZYX.
    pub attitude: [f64; 3],
    /// p, q, r (rad/s), body frame.
    pub rates: [f64; 3],
}

impl MeasuredState {
    fn measurement(&self) -> Measurement {
        let [roll, pitch, yaw] = self.attitude;
        Measurement {
            position: self.position.into(),
            velocity: self.velocity.into(),
            euler: EulerAngles { roll, pitch, yaw },
            rates: self.rates.into(),
        }
    }
}

/// One controller instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    /// Parameters: the airframe values the allocation needs, the mode (1 or
    /// 2), gains, limits, control_period, fault_detection; the rest unused.
    pub params: Parameters,
    /// The measured state (inputs).
    pub measured: MeasuredState,
    /// The set points (inputs); `motor_speeds` unused.
    pub setpoints: Setpoints,
    /// Rotor health (inputs), in [0, 1].
    pub health: [f64; ROTOR_COUNT],
    pid: CascadedPid,
    output: ControlOutput,
    clock: crate::simulator::SampleClock,
    time: f64,
}

impl Default for Controller {
    fn default() -> Self {
        let params = Parameters {
            control_mode: ControlMode::Position,
            ..Parameters::default()
        };
        let (pid, _) = build(&params).expect("the default parameters are valid");
        Self {
            params,
            measured: MeasuredState::default(),
            setpoints: Setpoints::default(),
            health: [1.0; ROTOR_COUNT],
            pid,
            output: ControlOutput::default(),
            clock: crate::simulator::SampleClock::new(0.0, params.control_period),
            time: 0.0,
        }
    }
}

/// The loops for `params`, and the warnings about an implausible airframe.
fn build(params: &Parameters) -> Result<(CascadedPid, Vec<ParamWarning>), SimError> {
    let warnings = params.airframe.validate()?;
    if !(params.control_period.is_finite() && params.control_period > 0.0) {
        return Err(ParamError::NotPositive {
            name: "control_period",
            value: params.control_period,
        }
        .into());
    }
    let airframe = &params.airframe;
    let allocation = Allocation::new(&HEXA_X, airframe.arm_length, airframe.c_t, airframe.c_tau);
    let mut pid = CascadedPid::with_allocation(airframe, &allocation, params.gains, params.limits);
    pid.set_mode(params.control_mode);
    Ok((pid, warnings))
}

impl Controller {
    /// Builds the loops from the parameters and starts the clock at `start`
    /// (s); returns the warnings about an implausible airframe.
    pub fn initialize(&mut self, start: f64) -> Result<Vec<ParamWarning>, SimError> {
        let (pid, warnings) = build(&self.params)?;
        self.pid = pid;
        self.output = ControlOutput::default();
        self.clock = crate::simulator::SampleClock::new(start, self.params.control_period);
        self.time = start;
        Ok(warnings)
    }

    /// Advances from `time` by `h` (s): a sample at every instant of the
    /// controller's clock in [time, time + h), each reading the inputs as the
    /// importer set them for this step; the commands are held in between.
    pub fn step(&mut self, time: f64, h: f64) -> Result<(), SimError> {
        let end = time + h;
        check_step(h, end, self.clock.count_in(h), std::iter::once(&self.clock))?;
        self.clock.skip_missed(time);
        while self.clock.next_time() < end - self.clock.tolerance() {
            if self.params.fault_detection {
                self.pid.set_rotor_health(&self.health);
            }
            self.output = self.pid.update(
                &self.measured.measurement(),
                &self.setpoints,
                self.params.control_period,
            );
            self.clock.tick();
        }
        self.time = end;
        Ok(())
    }

    /// The time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// What the controller decided at its last sample.
    pub fn output(&self) -> &ControlOutput {
        &self.output
    }

    /// Changes the gains (tunable) between samples.
    pub fn set_gains(&mut self, change: impl FnOnce(&mut Gains)) {
        change(&mut self.params.gains);
        self.pid.set_gains(self.params.gains);
    }
}

impl SerializableModel for Controller {
    fn check_restored(&self) -> Result<(), String> {
        if !self.time.is_finite() {
            return Err(format!("time {} is not finite", self.time));
        }
        self.clock
            .check("controller", crate::fmus::parameters::CONTROL_PERIOD_MIN)?;
        self.pid.check_derived()?;
        self.params
            .airframe
            .validate()
            .map_err(|e| format!("the airframe is invalid: {e}"))?;
        if let Some(w) = self
            .output
            .rotor_speeds
            .iter()
            .find(|w| !(w.is_finite() && **w >= 0.0))
        {
            return Err(format!("rotor speed command {w} is not finite and >= 0"));
        }
        Ok(())
    }
}

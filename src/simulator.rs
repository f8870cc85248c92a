//! What one FMU instance simulates: the plant, its parameters and inputs, and
//! the simulation time. Knows nothing of FMI.

use std::fmt;

use nalgebra::Vector3;

use crate::model::{
    Airframe, EulerAngles, Hexacopter, ParamError, ParamWarning, RigidBodyState, RotorSpeedError,
    DEFAULT_MAX_STEP, ROTOR_COUNT,
};

/// Parameters fixed at initialization.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// 0 = rotor speeds in.
    pub control_mode: i32,
}

impl Default for Parameters {
    fn default() -> Self {
        Self {
            airframe: Airframe::default(),
            position0: [0.0; 3],
            attitude0: [0.0; 3],
            ground_contact: true,
            max_step: DEFAULT_MAX_STEP,
            control_mode: 0,
        }
    }
}

/// Inputs, held constant over a communication step (zero-order hold).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inputs {
    /// Commanded rotor speeds (rad/s), motor 1..6.
    pub motor_speed_cmd: [f64; ROTOR_COUNT],
}

/// Why the simulator cannot start or go on.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// A parameter is invalid.
    Param(ParamError),
    /// A rotor speed command is not finite.
    Input(RotorSpeedError),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Param(e) => e.fmt(f),
            Self::Input(e) => e.fmt(f),
        }
    }
}

impl From<ParamError> for SimError {
    fn from(e: ParamError) -> Self {
        Self::Param(e)
    }
}

/// The simulated system of one instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulator {
    /// Parameters; changes take effect at the next [`Simulator::initialize`].
    pub params: Parameters,
    /// Current inputs.
    pub inputs: Inputs,
    plant: Hexacopter,
    time: f64,
}

impl Default for Simulator {
    fn default() -> Self {
        let params = Parameters::default();
        let plant = build_plant(&params).expect("default parameters are valid").0;
        Self {
            params,
            inputs: Inputs::default(),
            plant,
            time: 0.0,
        }
    }
}

fn build_plant(params: &Parameters) -> Result<(Hexacopter, Vec<ParamWarning>), ParamError> {
    for (name, value) in ["x0", "y0", "z0", "roll0", "pitch0", "yaw0"]
        .into_iter()
        .zip(params.position0.iter().chain(&params.attitude0))
    {
        if !value.is_finite() {
            return Err(ParamError::NotFinite { name, value: *value });
        }
    }
    if params.ground_contact && params.position0[2] < 0.0 {
        // Starting inside the ground would be silently moved to z = 0.
        return Err(ParamError::Negative {
            name: "z0",
            value: params.position0[2],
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
    Ok((plant, warnings))
}

impl Simulator {
    /// Builds the plant from the parameters and sets the clock; returns warnings
    /// about implausible parameters, or the first invalid one.
    pub fn initialize(&mut self, start_time: f64) -> Result<Vec<ParamWarning>, SimError> {
        let (plant, warnings) = build_plant(&self.params)?;
        self.plant = plant;
        self.time = start_time;
        Ok(warnings)
    }

    /// Advances from `time` (s), the caller's view of the current time, by
    /// `h` (s) with the current inputs. Taking the caller's time, rather than
    /// summing steps, keeps the clock free of accumulated round-off.
    pub fn step(&mut self, time: f64, h: f64) -> Result<(), SimError> {
        self.plant
            .set_rotor_speeds(&self.inputs.motor_speed_cmd)
            .map_err(SimError::Input)?;
        self.plant.advance(h);
        self.time = time + h;
        Ok(())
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
}

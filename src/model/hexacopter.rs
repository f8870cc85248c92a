//! The complete plant: airframe, rotors, rigid body, ground, integrator.

use std::fmt;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::euler::EulerAngles;
use super::ground::Ground;
use super::integrator::{for_each_substep, rk4_step};
use super::params::{Airframe, ParamError, ParamWarning};
use super::rigid_body::{derivative, BodyLoads, MassProperties, RigidBodyState};
use super::rotors::{Allocation, Wrench, HEXA_X, ROTOR_COUNT};

/// Default largest internal RK4 step (s): 1 ms keeps the integration error of
/// the paper's manoeuvres far below 1e-9 m (RK4's error scales with h^4) at
/// about a microsecond of CPU per step.
pub const DEFAULT_MAX_STEP: f64 = 1e-3;

/// A rotor speed command that cannot be applied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorSpeedError {
    /// Motor number, 1-based as in the paper.
    pub motor: usize,
    /// The rejected value (rad/s).
    pub value: f64,
}

impl fmt::Display for RotorSpeedError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "rotor speed of motor {} = {} is not finite",
            self.motor, self.value
        )
    }
}

impl std::error::Error for RotorSpeedError {}

/// The hexacopter plant of the paper, with no controller: rotor speeds in, motion out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hexacopter {
    airframe: Airframe,
    body: MassProperties,
    allocation: Allocation,
    /// Ground contact model.
    pub ground: Ground,
    /// Largest internal integration step (s).
    max_step: f64,
    state: RigidBodyState,
    rotor_speeds: [f64; ROTOR_COUNT],
    loads: BodyLoads,
}

impl Hexacopter {
    /// A validated plant with rotors stopped; the warnings list implausible parameters.
    pub fn new(airframe: Airframe, state: RigidBodyState) -> Result<(Self, Vec<ParamWarning>), ParamError> {
        let warnings = airframe.validate()?;
        let plant = Self {
            airframe,
            body: MassProperties {
                mass: airframe.mass,
                inertia: Vector3::from(airframe.inertia),
                g: airframe.g,
            },
            allocation: Allocation::new(&HEXA_X, airframe.arm_length, airframe.c_t, airframe.c_tau),
            ground: Ground::default(),
            max_step: DEFAULT_MAX_STEP,
            state,
            rotor_speeds: [0.0; ROTOR_COUNT],
            loads: BodyLoads {
                wrench: Wrench::default(),
                rotor_momentum: 0.0,
            },
        };
        Ok((plant, warnings))
    }

    /// Sets the largest internal step (s); must be finite and positive.
    pub fn set_max_step(&mut self, max_step: f64) -> Result<(), ParamError> {
        if !max_step.is_finite() {
            return Err(ParamError::NotFinite {
                name: "max_step",
                value: max_step,
            });
        }
        if max_step <= 0.0 {
            return Err(ParamError::NotPositive {
                name: "max_step",
                value: max_step,
            });
        }
        self.max_step = max_step;
        Ok(())
    }

    /// Commands the rotor speeds (rad/s), held until the next command. Each is
    /// clamped to [0, motor_speed_max]; a non-finite one rejects the whole
    /// command and keeps the previous speeds.
    pub fn set_rotor_speeds(&mut self, command: &[f64; ROTOR_COUNT]) -> Result<(), RotorSpeedError> {
        if let Some((i, &value)) = command.iter().enumerate().find(|(_, w)| !w.is_finite()) {
            return Err(RotorSpeedError { motor: i + 1, value });
        }
        let limit = self.airframe.motor_speed_max;
        self.rotor_speeds = command.map(|w| w.clamp(0.0, limit));
        self.loads = BodyLoads {
            wrench: self.allocation.wrench(&self.rotor_speeds),
            rotor_momentum: self.airframe.rotor_inertia * self.allocation.spin_sum(&self.rotor_speeds),
        };
        Ok(())
    }

    /// Integrates over `duration` (s) with RK4 sub-steps of at most the maximum step.
    pub fn advance(&mut self, duration: f64) {
        let Self {
            body,
            loads,
            ground,
            state,
            ..
        } = self;
        for_each_substep(duration, self.max_step, |h| {
            if ground.holds(body, loads, state) {
                ground.rest(state);
                return;
            }
            *state = rk4_step(state, h, |s| derivative(body, loads, s));
            state.normalize_attitude();
            ground.touch_down(state);
        });
    }

    /// Time derivative of the current state under the current rotor speeds,
    /// ignoring the ground.
    pub fn state_derivative(&self) -> RigidBodyState {
        derivative(&self.body, &self.loads, &self.state)
    }

    /// Whether the ground carries the vehicle in its current state (see [`Ground`]).
    pub fn is_held_by_ground(&self) -> bool {
        self.ground.holds(&self.body, &self.loads, &self.state)
    }

    /// Weight minus the upward component of the thrust (N): the ground can hold
    /// the vehicle while this is >= 0. A continuous function of state and
    /// rotor speeds, for an external integrator's event detection.
    pub fn ground_load(&self) -> f64 {
        Ground::load(&self.body, &self.loads, &self.state)
    }

    /// A touchdown if the vehicle is in contact with the ground (see
    /// [`Ground::touch_down`]); returns whether it was.
    pub fn touch_down(&mut self) -> bool {
        self.ground.touch_down(&mut self.state)
    }

    /// Replaces the state exactly as given, for an external integrator that
    /// owns it (Model Exchange); see [`Self::set_state`] for the normalizing one.
    pub fn set_state_unnormalized(&mut self, state: RigidBodyState) {
        self.state = state;
    }

    /// The airframe parameters.
    pub fn airframe(&self) -> &Airframe {
        &self.airframe
    }

    /// The allocation matrix built from the rotor table.
    pub fn allocation(&self) -> &Allocation {
        &self.allocation
    }

    /// Current state.
    pub fn state(&self) -> &RigidBodyState {
        &self.state
    }

    /// Replaces the state (the quaternion is normalized).
    pub fn set_state(&mut self, mut state: RigidBodyState) {
        state.normalize_attitude();
        self.state = state;
    }

    /// Rotor speeds actually applied, after clamping (rad/s).
    pub fn rotor_speeds(&self) -> &[f64; ROTOR_COUNT] {
        &self.rotor_speeds
    }

    /// Thrust and torques of the applied rotor speeds, eqs. (17)-(21).
    pub fn wrench(&self) -> Wrench {
        self.loads.wrench
    }

    /// Rotor angular momentum along body +z (kg m^2/s).
    pub fn rotor_momentum(&self) -> f64 {
        self.loads.rotor_momentum
    }

    /// ZYX Euler angles of the current attitude.
    pub fn euler_angles(&self) -> EulerAngles {
        EulerAngles::from_quaternion(&self.state.attitude)
    }

    /// Largest internal step (s).
    pub fn max_step(&self) -> f64 {
        self.max_step
    }
}

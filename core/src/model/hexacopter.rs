//! The complete plant: the vehicle's ODE, its state and inputs, the ground and
//! the integrator.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::electrics::MotorDraw;
use super::euler::EulerAngles;
use super::ground::Ground;
use super::integrator::{for_each_substep, rk4_step};
use super::params::{Airframe, ParamError, ParamWarning};
use super::rigid_body::{derivative_with, Loads, RigidBodyState};
use super::rotors::{Allocation, Wrench, HEXA_X, ROTOR_COUNT};
use super::vehicle::{differing_bits, Surroundings, Vehicle, VehicleState};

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

/// The right-hand side [`Hexacopter::advance`] integrates.
#[derive(Clone, Copy)]
enum Rhs {
    /// Loads that vary with the state, evaluated at every stage.
    Varying,
    /// The held loads, with extra terms (external loads).
    HeldWithExtras,
    /// The held loads of the paper's model.
    Held,
}

/// The hexacopter plant, with no controller: rotor speed commands and
/// surroundings in, motion out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hexacopter {
    airframe: Airframe,
    vehicle: Vehicle,
    /// Ground contact model.
    pub ground: Ground,
    /// Largest internal integration step (s).
    max_step: f64,
    state: VehicleState,
    /// Rotor speed commands after clamping to [0, motor_speed_max] (rad/s).
    requested: [f64; ROTOR_COUNT],
    /// The commands the rotors follow (rad/s): the requested ones, limited
    /// with the electrics on to the speeds the bus voltage reaches.
    command: [f64; ROTOR_COUNT],
    surroundings: Surroundings,
    /// The loads while they do not depend on the state (no motor dynamics,
    /// no drag): computed once per command, as the paper's zero-order hold.
    held_loads: Loads,
}

impl Hexacopter {
    /// A validated plant with rotors stopped; the warnings list implausible parameters.
    pub fn new(airframe: Airframe, state: RigidBodyState) -> Result<(Self, Vec<ParamWarning>), ParamError> {
        let warnings = airframe.validate()?;
        let mut plant = Self {
            airframe,
            vehicle: Vehicle::new(&airframe, &HEXA_X),
            ground: Ground::default(),
            max_step: DEFAULT_MAX_STEP,
            state: VehicleState {
                body: state,
                rotors: [0.0; ROTOR_COUNT],
            },
            requested: [0.0; ROTOR_COUNT],
            command: [0.0; ROTOR_COUNT],
            surroundings: Surroundings::default(),
            held_loads: Loads::default(),
        };
        plant.update_held_loads();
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
    /// command and keeps the previous one. Without motor dynamics the rotors
    /// take the commanded speeds at once; with them, the speeds follow.
    pub fn set_rotor_speeds(&mut self, command: &[f64; ROTOR_COUNT]) -> Result<(), RotorSpeedError> {
        self.set_rotor_commands(command)?;
        self.rotors_follow_command();
        Ok(())
    }

    /// [`Self::set_rotor_speeds`] without touching the rotor states, for an
    /// external integrator that owns them (Model Exchange), where states may
    /// change only at events: without motor dynamics the rotors run at the
    /// command all the same, and the states are inert.
    pub fn set_rotor_commands(&mut self, command: &[f64; ROTOR_COUNT]) -> Result<(), RotorSpeedError> {
        self.store_command(command)?;
        self.update_held_loads();
        Ok(())
    }

    /// [`Self::set_rotor_speeds`] and [`Self::set_surroundings`] at once, with
    /// one update of the held loads: a communication step's inputs. A
    /// rejected command changes neither.
    pub fn set_inputs(
        &mut self,
        command: &[f64; ROTOR_COUNT],
        surroundings: &Surroundings,
    ) -> Result<(), RotorSpeedError> {
        let held = self.command;
        self.store_command(command)?;
        let same_surroundings = surroundings.same_bits(&self.surroundings);
        if !same_surroundings {
            self.surroundings = *surroundings;
            self.limit_command();
        }
        // An importer that holds its inputs sets the same ones every step:
        // the same clamped command and surroundings, bit for bit, keep the
        // held loads computed from them.
        let same_command = differing_bits(&held, &self.command) == 0;
        if !(same_command && same_surroundings) {
            self.update_held_loads();
        }
        self.rotors_follow_command();
        Ok(())
    }

    /// Checks and clamps a command and keeps it, without updating the held loads.
    #[inline]
    fn store_command(&mut self, command: &[f64; ROTOR_COUNT]) -> Result<(), RotorSpeedError> {
        // w * 0 is +-0 for a finite w and NaN otherwise, so the bits of all
        // six, sign bits shifted out, are zero exactly when all are finite:
        // one branch-free test, and only a command that fails it looks for
        // the culprit.
        if command.iter().fold(0, |bits, w| bits | (w * 0.0).to_bits()) << 1 != 0 {
            if let Some((i, &value)) = command.iter().enumerate().find(|(_, w)| !w.is_finite()) {
                return Err(RotorSpeedError { motor: i + 1, value });
            }
        }
        let limit = self.airframe.motor_speed_max;
        self.requested = command.map(|w| w.clamp(0.0, limit));
        self.limit_command();
        Ok(())
    }

    /// The command from the requested speeds: with the electrics on, each
    /// limited to the speed its motor reaches on the bus voltage.
    #[inline]
    fn limit_command(&mut self) {
        let electrics = &self.vehicle.electrics;
        if !electrics.is_on() {
            self.command = self.requested;
            return;
        }
        let bus = self.surroundings.bus_voltage;
        for i in 0..ROTOR_COUNT {
            let (drag, _) = self.vehicle.rotor_load(i, &self.surroundings);
            self.command[i] = self.requested[i].min(electrics.reachable_speed(bus, drag));
        }
    }

    /// Without motor dynamics the rotors are at the command.
    fn rotors_follow_command(&mut self) {
        if !self.vehicle.has_motor_dynamics() {
            self.state.rotors = self.command;
        }
    }

    /// Sets wind, external force and torque and rotor health, held until the
    /// next call. The caller checks them (finite, health in [0, 1]). The
    /// same surroundings again, bit for bit, change nothing and cost no
    /// update of the held loads (the simulator passes them on every step).
    /// Returns whether they changed.
    pub fn set_surroundings(&mut self, surroundings: &Surroundings) -> bool {
        if surroundings.same_bits(&self.surroundings) {
            return false;
        }
        self.surroundings = *surroundings;
        self.limit_command();
        self.update_held_loads();
        true
    }

    /// What acts on the vehicle from outside.
    pub fn surroundings(&self) -> &Surroundings {
        &self.surroundings
    }

    /// The held loads depend on the command and the surroundings only. With
    /// loads that vary with the state they are never used ([`Self::advance`]
    /// and [`Self::ground_load`] evaluate the loads where they need them), so
    /// they are not computed and keep their last value.
    fn update_held_loads(&mut self) {
        if !self.vehicle.loads_vary_with_state() {
            self.held_loads = self.vehicle.held_loads(&self.command, &self.surroundings);
        }
    }

    /// The loads at state `s` under the current command and surroundings.
    fn loads_at(&self, s: &VehicleState) -> Loads {
        let (w, w_rate) = self
            .vehicle
            .rotor_speeds_and_rates(&s.rotors, &self.command, &self.surroundings);
        self.vehicle
            .loads(&s.body, &w, &w_rate, &self.surroundings, false)
    }

    /// Integrates over `duration` (s) with RK4 sub-steps of at most the maximum step.
    #[inline]
    pub fn advance(&mut self, duration: f64) {
        // The right-hand side is the same for every sub-step: chosen once,
        // and held loads tested for extra terms once, not at each of the four
        // evaluations of a step.
        let rhs = if self.vehicle.loads_vary_with_state() {
            Rhs::Varying
        } else if self.held_loads.extras {
            Rhs::HeldWithExtras
        } else {
            Rhs::Held
        };
        for_each_substep(duration, self.max_step, move |h| {
            if self.ground.holds(&self.state.body, || self.ground_load()) {
                self.ground.rest(&mut self.state.body);
                if self.vehicle.has_motor_dynamics() {
                    // The rotors spin up or down on the ground as well.
                    let (vehicle, command) = (&self.vehicle, &self.command);
                    let surroundings = &self.surroundings;
                    self.state = rk4_step(&self.state, h, |s| VehicleState {
                        body: RigidBodyState::zero(),
                        ..vehicle.derivative(s, command, surroundings, false)
                    });
                }
                return;
            }
            let (body, loads) = (&self.vehicle.body, &self.held_loads);
            match rhs {
                Rhs::Varying => {
                    let (vehicle, command, surroundings) = (&self.vehicle, &self.command, &self.surroundings);
                    self.state = rk4_step(&self.state, h, |s| {
                        vehicle.derivative(s, command, surroundings, false)
                    });
                    // A motor spinning down to a command >= 0 never reverses, but
                    // RK4 overshoots the lag's exponential once h > 1.6 tau (its
                    // amplification factor turns negative): keep the speed at the
                    // physical bound, as the attitude is kept on the unit sphere.
                    for w in &mut self.state.rotors {
                        if *w < 0.0 {
                            *w = 0.0;
                        }
                    }
                }
                Rhs::HeldWithExtras => {
                    self.state.body = rk4_step(&self.state.body, h, |s| {
                        derivative_with::<_, true>(body, loads, s)
                    });
                }
                Rhs::Held => {
                    self.state.body = rk4_step(&self.state.body, h, |s| {
                        derivative_with::<_, false>(body, loads, s)
                    });
                }
            }
            self.state.body.normalize_attitude();
            self.ground.touch_down(&mut self.state.body);
        });
    }

    /// Time derivative of the whole state under the current command and
    /// surroundings, ignoring the ground.
    pub fn derivative(&self) -> VehicleState {
        self.vehicle
            .derivative(&self.state, &self.command, &self.surroundings, false)
    }

    /// Time derivative of the rigid-body state, ignoring the ground.
    pub fn state_derivative(&self) -> RigidBodyState {
        self.derivative().body
    }

    /// Whether the ground carries the vehicle in its current state (see [`Ground`]).
    pub fn is_held_by_ground(&self) -> bool {
        self.ground.holds(&self.state.body, || self.ground_load())
    }

    /// Weight minus the upward component of the other forces on the vehicle
    /// at rest where it is (N): the ground can hold it while this is >= 0. A
    /// continuous function of state and inputs, for an external integrator's
    /// event detection.
    pub fn ground_load(&self) -> f64 {
        let loads = if self.vehicle.loads_vary_with_state() {
            let mut rest = self.state;
            rest.body.velocity.fill(0.0);
            rest.body.rates.fill(0.0);
            self.loads_at(&rest)
        } else {
            self.held_loads
        };
        Ground::load(&self.vehicle.body, &loads, &self.state.body)
    }

    /// A touchdown if the vehicle is in contact with the ground (see
    /// [`Ground::touch_down`]); returns whether it was.
    pub fn touch_down(&mut self) -> bool {
        self.ground.touch_down(&mut self.state.body)
    }

    /// Replaces the rigid-body state exactly as given, for an external
    /// integrator that owns it (Model Exchange); see [`Self::set_state`] for
    /// the normalizing one.
    pub fn set_state_unnormalized(&mut self, state: RigidBodyState) {
        // Held loads do not depend on the state (see `update_held_loads`).
        self.state.body = state;
    }

    /// Replaces the rotor speed states (rad/s), as an external integrator
    /// computed them. Without motor dynamics they are not used.
    pub fn set_rotor_states(&mut self, rotors: &[f64; ROTOR_COUNT]) {
        // Held loads do not depend on the state (see `update_held_loads`).
        self.state.rotors = *rotors;
    }

    /// The airframe parameters.
    pub fn airframe(&self) -> &Airframe {
        &self.airframe
    }

    /// The vehicle's ODE.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// The allocation matrix built from the rotor table.
    pub fn allocation(&self) -> &Allocation {
        &self.vehicle.allocation
    }

    /// Current rigid-body state.
    pub fn state(&self) -> &RigidBodyState {
        &self.state.body
    }

    /// Current state, rotor speeds included.
    pub fn vehicle_state(&self) -> &VehicleState {
        &self.state
    }

    /// Replaces the rigid-body state (the quaternion is normalized).
    pub fn set_state(&mut self, mut state: RigidBodyState) {
        state.normalize_attitude();
        self.set_state_unnormalized(state);
    }

    /// Rotor speeds that act (rad/s): the rotor states with motor dynamics,
    /// otherwise the clamped commands.
    pub fn rotor_speeds(&self) -> &[f64; ROTOR_COUNT] {
        if self.vehicle.has_motor_dynamics() {
            &self.state.rotors
        } else {
            &self.command
        }
    }

    /// Rotor speed commands the rotors follow (rad/s): clamped to [0,
    /// motor_speed_max] and, with the electrics on, to the speeds the bus
    /// reaches.
    pub fn rotor_commands(&self) -> &[f64; ROTOR_COUNT] {
        &self.command
    }

    /// Rotor speed commands after clamping to [0, motor_speed_max] (rad/s),
    /// before the bus limits them.
    pub fn requested_rotor_speeds(&self) -> &[f64; ROTOR_COUNT] {
        &self.requested
    }

    /// What each motor draws now (A, V): zeros with an ideal supply. The
    /// shaft torque takes the rotor's rate at the current state, the lag's
    /// (bounded by the bus) with motor dynamics, 0 without.
    pub fn motor_draws(&self) -> [MotorDraw; ROTOR_COUNT] {
        let electrics = &self.vehicle.electrics;
        if !electrics.is_on() {
            return [MotorDraw::default(); ROTOR_COUNT];
        }
        let (w, rates) =
            self.vehicle
                .rotor_speeds_and_rates(&self.state.rotors, &self.command, &self.surroundings);
        std::array::from_fn(|i| {
            let (drag, inertia) = self.vehicle.rotor_load(i, &self.surroundings);
            electrics.draw(w[i], rates[i], drag, inertia)
        })
    }

    /// The power the bus delivers to the ESCs (W); 0 with an ideal supply.
    pub fn electrical_power(&self) -> f64 {
        if !self.vehicle.electrics.is_on() {
            return 0.0;
        }
        self.vehicle
            .electrics
            .bus_power(self.motor_draws().iter().map(MotorDraw::power))
    }

    /// The current the bus delivers (A): the ESCs' power over the bus
    /// voltage; 0 with an ideal supply or a dead bus.
    pub fn bus_current(&self) -> f64 {
        let bus = self.surroundings.bus_voltage;
        if bus > 0.0 {
            self.electrical_power() / bus
        } else {
            0.0
        }
    }

    /// Whether the bus voltage limits some rotor now: its command held below
    /// the requested speed, or (with motor dynamics) its acceleration below
    /// the lag's. Never with an ideal supply.
    pub fn is_voltage_limited(&self) -> bool {
        if !self.vehicle.electrics.is_on() {
            return false;
        }
        if differing_bits(&self.command, &self.requested) != 0 {
            return true;
        }
        if !self.vehicle.has_motor_dynamics() {
            return false;
        }
        let rotors = &self.state.rotors;
        let lag = self.vehicle.lag_rates(rotors, &self.command);
        let (_, rates) = self
            .vehicle
            .rotor_speeds_and_rates(rotors, &self.command, &self.surroundings);
        lag.iter().zip(&rates).any(|(lag, rate)| rate < lag)
    }

    /// The thrust the rotors can give now (N): each at its top speed, the
    /// smaller of motor_speed_max and what the bus voltage reaches, times its
    /// health, `sum_i eta_i C_T w_top,i^2`.
    pub fn thrust_available(&self) -> f64 {
        let electrics = &self.vehicle.electrics;
        let (max, bus) = (self.airframe.motor_speed_max, self.surroundings.bus_voltage);
        (0..ROTOR_COUNT)
            .map(|i| {
                let top = if electrics.is_on() {
                    max.min(electrics.reachable_speed(bus, self.vehicle.rotor_load(i, &self.surroundings).0))
                } else {
                    max
                };
                self.surroundings.health[i] * self.airframe.c_t * top * top
            })
            .sum()
    }

    /// Thrust and torques of the rotors at their current speeds and health,
    /// eqs. (17)-(21) (drag moments and external torque not included).
    pub fn wrench(&self) -> Wrench {
        let (thrust, torque) = self
            .vehicle
            .rotor_wrench(self.rotor_speeds(), &self.surroundings.health);
        Wrench { thrust, torque }
    }

    /// Rotor angular momentum along body +z at the current speeds and
    /// health (kg m^2/s); see [`Vehicle::rotor_momentum`].
    pub fn rotor_momentum(&self) -> f64 {
        self.vehicle
            .rotor_momentum(self.rotor_speeds(), &self.surroundings.health)
    }

    /// ZYX Euler angles of the current attitude.
    pub fn euler_angles(&self) -> EulerAngles {
        EulerAngles::from_quaternion(&self.state.body.attitude)
    }

    /// Largest internal step (s).
    pub fn max_step(&self) -> f64 {
        self.max_step
    }
}

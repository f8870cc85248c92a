//! Exact Jacobians of the vehicle model, for `fmi2GetDirectionalDerivative`.
//!
//! The model is `dx/dt = f(x, u)`: the 19 states `x` in the order of
//! [`VehicleState::to_array`] (x, y, z, vx, vy, vz, q0, q1, q2, q3, p, q, r,
//! w_1 .. w_6), and the inputs `u` in the order of [`INPUT_COUNT`]: the six
//! clamped rotor speed commands (rad/s), the wind (3, m/s), the external force
//! (3, N), the external torque (3, N m) and the six rotor healths; `f` is
//! [`super::vehicle::Vehicle::derivative`]. The outputs are `y = (roll, pitch, yaw, T,
//! tau_roll, tau_pitch, tau_yaw)`: the Euler angles of the quaternion and the
//! rotors' wrench. [`FreeFlight`] is the paper's model alone (13 states, the
//! rotor speeds as inputs), the view the paper's linearization takes.
//!
//! Every derivative here is forward-mode automatic differentiation: one
//! evaluation of the same generic code on [`Dual64`] numbers whose dual parts
//! are the seed direction gives `J_x dx + J_u du` exactly (to rounding, with
//! no step-size error as in finite differences). A full Jacobian is one such
//! pass per column.
//!
//! What is differentiated, and what is not:
//! - The free-flight equations only. The ground contact is a constraint that
//!   the integrator applies between steps (it freezes or resets the state), not
//!   part of `f`; on the ground these are still the free-flight Jacobians.
//! - The quaternion as it enters `f`: not renormalized, so a seed along q
//!   itself (off the unit sphere's tangent space) gets the derivative of the
//!   formulas as written. The renormalization after each step is not part of `f`.
//! - The rotor commands as clamped: the clamp to [0, motor_speed_max] comes
//!   before `u` (an FMU input at a clamp limit has a zero derivative outward).
//! - The motor lag's time constant switches where the command equals the
//!   speed; there the derivative is the one of the side taken (`tau_down`).
//! - With the motors' electrics on, the bus voltage is a constant, and so is
//!   the command where the bus limits it (its dependence on the health
//!   through the reachable speed is left out); the bound on the rotors'
//!   acceleration is differentiated like the lag, on the side taken.
//! - Constants have zero tangents: no derivatives with respect to parameters.

use nalgebra::{convert, Quaternion, RealField, SMatrix, SVector, Vector3};
use num_dual::Dual64;

use super::euler::EulerAngles;
use super::hexacopter::Hexacopter;
use super::params::Airframe;
use super::rigid_body::{self, Loads, MassProperties, RigidBodyState, STATE_COUNT};
use super::rotors::{Allocation, ROTOR_COUNT};
use super::vehicle::{Surroundings, VehicleState, VEHICLE_STATE_COUNT};
use crate::math::InverseTrig;

/// Number of inputs of the vehicle's linearization: six rotor commands, wind
/// (3), external force (3), external torque (3), six rotor healths.
pub const INPUT_COUNT: usize = 2 * ROTOR_COUNT + 9;

/// Number of outputs with directional derivatives: roll, pitch, yaw (rad),
/// thrust (N), tau_roll, tau_pitch, tau_yaw (N m).
pub const OUTPUT_COUNT: usize = 7;

/// The constant data of `f(x, w)`: what the plant holds besides its state and
/// rotor speeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeFlight {
    /// Mass, principal inertia and gravity.
    pub body: MassProperties,
    /// The 4x6 map from squared rotor speeds to the wrench, and the spins.
    pub allocation: Allocation,
    /// Rotor inertia J_r (kg m^2).
    pub rotor_inertia: f64,
}

impl FreeFlight {
    /// From an airframe and the allocation built for it (the plant's is
    /// [`Hexacopter::allocation`]).
    pub fn new(airframe: &Airframe, allocation: &Allocation) -> Self {
        Self {
            body: MassProperties {
                mass: airframe.mass,
                inertia: airframe.inertia.into(),
                g: airframe.g,
            },
            allocation: *allocation,
            rotor_inertia: airframe.rotor_inertia,
        }
    }

    /// The data of a plant, with the allocation it actually uses.
    pub fn of(plant: &Hexacopter) -> Self {
        Self::new(plant.airframe(), plant.allocation())
    }

    /// Thrust and torques `A (w_i^2)` of eqs. (17)-(21) and the rotor momentum
    /// `J_r sum_i s_i w_i`, in any scalar: [`Allocation::wrench`] and
    /// [`Allocation::spin_sum`] are f64 only, and the input Jacobian needs the
    /// loads as functions of `w`.
    pub fn loads<T: RealField + Copy>(&self, w: &[T; ROTOR_COUNT]) -> Loads<T> {
        let matrix = self.allocation.matrix.map(convert::<f64, T>);
        let w_sq = SVector::<T, ROTOR_COUNT>::from_fn(|i, _| w[i] * w[i]);
        let u = matrix * w_sq;
        let spin_sum = (0..ROTOR_COUNT).fold(T::zero(), |sum, i| {
            sum + convert::<f64, T>(self.allocation.spins[i]) * w[i]
        });
        Loads::paper(
            u[0],
            Vector3::new(u[1], u[2], u[3]),
            convert::<f64, T>(self.rotor_inertia) * spin_sum,
        )
    }

    /// `f(x, w)` in any scalar: the free-flight derivative of `state` under
    /// rotor speeds `w`.
    pub fn derivative<T: RealField + Copy>(
        &self,
        state: &RigidBodyState<T>,
        w: &[T; ROTOR_COUNT],
    ) -> RigidBodyState<T> {
        rigid_body::derivative(&self.body.cast(), &self.loads(w), state)
    }

    /// The outputs `y(x, w)` = (roll, pitch, yaw, T, tau_roll, tau_pitch,
    /// tau_yaw) in any scalar.
    pub fn outputs<T: InverseTrig>(
        &self,
        state: &RigidBodyState<T>,
        w: &[T; ROTOR_COUNT],
    ) -> [T; OUTPUT_COUNT] {
        let e = EulerAngles::from_quaternion(&state.attitude);
        let loads = self.loads(w);
        let tau = loads.torque;
        [e.roll, e.pitch, e.yaw, loads.thrust, tau.x, tau.y, tau.z]
    }

    /// `J_x d_state + J_w d_w` of the state derivative at (`state`, `w`): one
    /// dual pass. This is one call of `fmi2GetDirectionalDerivative` for the
    /// derivatives as unknowns, with the seed split into states and inputs.
    pub fn directional_derivative(
        &self,
        state: &RigidBodyState,
        w: &[f64; ROTOR_COUNT],
        d_state: &[f64; STATE_COUNT],
        d_w: &[f64; ROTOR_COUNT],
    ) -> [f64; STATE_COUNT] {
        let (x, w) = seed(state, w, d_state, d_w);
        tangents(&self.derivative(&x, &w).to_array())
    }

    /// `dy = Y_x d_state + Y_w d_w` of the outputs (roll, pitch, yaw, T,
    /// tau_roll, tau_pitch, tau_yaw) at (`state`, `w`): one dual pass. Only the
    /// quaternion part of `d_state` matters (the angles depend on q alone, the
    /// wrench on `w` alone).
    pub fn output_directional_derivative(
        &self,
        state: &RigidBodyState,
        w: &[f64; ROTOR_COUNT],
        d_state: &[f64; STATE_COUNT],
        d_w: &[f64; ROTOR_COUNT],
    ) -> [f64; OUTPUT_COUNT] {
        let (x, w) = seed(state, w, d_state, d_w);
        tangents(&self.outputs(&x, &w))
    }

    /// d(dx/dt)/dx (13 x 13), rows and columns in the order of
    /// [`RigidBodyState::to_array`]: one dual pass per column.
    pub fn state_jacobian(&self, state: &RigidBodyState, w: &[f64; ROTOR_COUNT]) -> SMatrix<f64, 13, 13> {
        SMatrix::from_columns(&std::array::from_fn::<_, STATE_COUNT, _>(|j| {
            self.directional_derivative(state, w, &unit(j), &[0.0; ROTOR_COUNT])
                .into()
        }))
    }

    /// d(dx/dt)/dw (13 x 6), column i for motor i + 1: one dual pass per column.
    pub fn input_jacobian(&self, state: &RigidBodyState, w: &[f64; ROTOR_COUNT]) -> SMatrix<f64, 13, 6> {
        SMatrix::from_columns(&std::array::from_fn::<_, ROTOR_COUNT, _>(|i| {
            self.directional_derivative(state, w, &[0.0; STATE_COUNT], &unit(i))
                .into()
        }))
    }

    /// d(T, tau_roll, tau_pitch, tau_yaw)/dw (4 x 6): one dual pass per
    /// column. Analytically `2 A diag(w)`.
    pub fn wrench_jacobian(&self, w: &[f64; ROTOR_COUNT]) -> SMatrix<f64, 4, 6> {
        SMatrix::from_columns(&std::array::from_fn::<_, ROTOR_COUNT, _>(|i| {
            let w = dual_array(w, &unit(i));
            let loads = self.loads(&w);
            let u = [loads.thrust, loads.torque.x, loads.torque.y, loads.torque.z];
            tangents(&u).into()
        }))
    }
}

/// d(roll, pitch, yaw)/d(q0, q1, q2, q3) (3 x 4) of
/// [`EulerAngles::from_quaternion`] at `q`, taken as given (not normalized):
/// one dual pass per column. Unbounded toward gimbal lock (d pitch ~
/// 1/cos(pitch)); inside the lock band it is that of the band's formulas.
pub fn euler_jacobian(q: &Quaternion<f64>) -> SMatrix<f64, 3, 4> {
    let q = [q.w, q.i, q.j, q.k];
    SMatrix::from_columns(&std::array::from_fn::<_, 4, _>(|j| {
        let d = dual_array(&q, &unit(j));
        let e = EulerAngles::from_quaternion(&Quaternion::new(d[0], d[1], d[2], d[3]));
        tangents(&[e.roll, e.pitch, e.yaw]).into()
    }))
}

/// d(dx/dt)/dx of the paper's model at the plant's current state and
/// applied rotor speeds; see [`FreeFlight::state_jacobian`].
pub fn state_jacobian(plant: &Hexacopter) -> SMatrix<f64, 13, 13> {
    FreeFlight::of(plant).state_jacobian(plant.state(), plant.rotor_speeds())
}

/// d(dx/dt)/dw of the paper's model at the plant's current state and
/// applied rotor speeds; see [`FreeFlight::input_jacobian`].
pub fn input_jacobian(plant: &Hexacopter) -> SMatrix<f64, 13, 6> {
    FreeFlight::of(plant).input_jacobian(plant.state(), plant.rotor_speeds())
}

/// Tangents of the whole vehicle model at a point: of the 19 state
/// derivatives and of the outputs (roll, pitch, yaw, T, tau_roll,
/// tau_pitch, tau_yaw).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleTangents {
    /// d(dx/dt) in the order of [`VehicleState::to_array`].
    pub derivatives: [f64; VEHICLE_STATE_COUNT],
    /// d(roll, pitch, yaw, T, tau_roll, tau_pitch, tau_yaw).
    pub outputs: [f64; OUTPUT_COUNT],
}

/// `J_x d_state + J_u d_inputs` of the plant's state derivative and outputs
/// at its current state, command and surroundings: one dual pass. `d_inputs`
/// in the order of [`INPUT_COUNT`]; the command's part is along the clamped
/// command (the caller zeroes it where the clamp binds).
pub fn directional_derivative(
    plant: &Hexacopter,
    d_state: &[f64; VEHICLE_STATE_COUNT],
    d_inputs: &[f64; INPUT_COUNT],
) -> VehicleTangents {
    let vehicle = plant.vehicle();
    let x = VehicleState::from_array(&dual_array(&plant.vehicle_state().to_array(), d_state));
    let u = input_array(plant.rotor_commands(), plant.surroundings());
    let u = dual_array(&u, d_inputs);
    let command: [Dual64; ROTOR_COUNT] = std::array::from_fn(|i| u[i]);
    let part = |k: usize| Vector3::new(u[k], u[k + 1], u[k + 2]);
    let surroundings = Surroundings {
        wind: part(ROTOR_COUNT),
        force: part(ROTOR_COUNT + 3),
        torque: part(ROTOR_COUNT + 6),
        health: std::array::from_fn(|i| u[ROTOR_COUNT + 9 + i]),
        // Not a linearized input: a constant here.
        bus_voltage: Dual64::from(plant.surroundings().bus_voltage),
    };
    let derivatives = tangents(&vehicle.derivative(&x, &command, &surroundings, true).to_array());
    let (w, _) = vehicle.rotor_speeds_and_rates(&x.rotors, &command, &surroundings);
    let (thrust, torque) = vehicle.rotor_wrench(&w, &surroundings.health);
    let e = EulerAngles::from_quaternion(&x.body.attitude);
    let outputs = tangents(&[e.roll, e.pitch, e.yaw, thrust, torque.x, torque.y, torque.z]);
    VehicleTangents { derivatives, outputs }
}

/// The inputs of the linearization in the order of [`INPUT_COUNT`].
fn input_array(command: &[f64; ROTOR_COUNT], s: &Surroundings) -> [f64; INPUT_COUNT] {
    let mut u = [0.0; INPUT_COUNT];
    u[..ROTOR_COUNT].copy_from_slice(command);
    for (k, v) in [s.wind, s.force, s.torque].iter().enumerate() {
        u[ROTOR_COUNT + 3 * k..ROTOR_COUNT + 3 * k + 3].copy_from_slice(v.as_slice());
    }
    u[ROTOR_COUNT + 9..].copy_from_slice(&s.health);
    u
}

/// State and rotor speeds as dual numbers whose dual parts are the seed.
fn seed(
    state: &RigidBodyState,
    w: &[f64; ROTOR_COUNT],
    d_state: &[f64; STATE_COUNT],
    d_w: &[f64; ROTOR_COUNT],
) -> (RigidBodyState<Dual64>, [Dual64; ROTOR_COUNT]) {
    let x = RigidBodyState::from_array(&dual_array(&state.to_array(), d_state));
    (x, dual_array(w, d_w))
}

/// Pairs values with tangents.
fn dual_array<const N: usize>(re: &[f64; N], eps: &[f64; N]) -> [Dual64; N] {
    std::array::from_fn(|k| Dual64::new(re[k], eps[k]))
}

/// The tangents (dual parts).
fn tangents<const N: usize>(d: &[Dual64; N]) -> [f64; N] {
    d.map(|v| v.eps)
}

/// The k-th unit seed.
fn unit<const N: usize>(k: usize) -> [f64; N] {
    std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 })
}

//! Exact Jacobians of the free-flight model, for `fmi2GetDirectionalDerivative`.
//!
//! The model is `dx/dt = f(x, w)`: the 13 states `x` in the order of
//! [`RigidBodyState::to_array`] (x, y, z, vx, vy, vz, q0, q1, q2, q3, p, q, r),
//! the six applied rotor speeds `w = (w_1, ..., w_6)` (rad/s), and `f` the
//! right-hand side [`rigid_body::derivative`] with the loads of eqs. (17)-(22)
//! computed from `w` (thrust and torques `A (w_i^2)`, rotor momentum
//! `J_r sum_i s_i w_i`). The outputs are `y = (roll, pitch, yaw, T, tau_roll,
//! tau_pitch, tau_yaw)`: the Euler angles of the quaternion and the wrench.
//!
//! Every derivative here is forward-mode automatic differentiation: one
//! evaluation of the same generic code on [`Dual64`] numbers whose dual parts
//! are the seed direction gives `J_x dx + J_w dw` exactly (to rounding, with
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
//! - The rotor speeds as applied: the clamp of the command to
//!   [0, motor_speed_max] in [`Hexacopter::set_rotor_speeds`] comes before `w`.
//!   (An FMU input at a clamp limit has a zero derivative outward.)
//! - Constants have zero tangents: no derivatives with respect to parameters.

use nalgebra::{convert, Quaternion, RealField, SMatrix, SVector, Vector3};
use num_dual::Dual64;

use super::euler::EulerAngles;
use super::hexacopter::Hexacopter;
use super::params::Airframe;
use super::rigid_body::{self, GenericLoads, MassProperties, RigidBodyState, STATE_COUNT};
use super::rotors::{Allocation, ROTOR_COUNT};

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
    pub fn loads<T: RealField + Copy>(&self, w: &[T; ROTOR_COUNT]) -> GenericLoads<T> {
        let matrix = self.allocation.matrix.map(convert::<f64, T>);
        let w_sq = SVector::<T, ROTOR_COUNT>::from_fn(|i, _| w[i] * w[i]);
        let u = matrix * w_sq;
        let spin_sum = (0..ROTOR_COUNT).fold(T::zero(), |sum, i| {
            sum + convert::<f64, T>(self.allocation.spins[i]) * w[i]
        });
        GenericLoads {
            thrust: u[0],
            torque: Vector3::new(u[1], u[2], u[3]),
            rotor_momentum: convert::<f64, T>(self.rotor_inertia) * spin_sum,
        }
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
    pub fn outputs<T: RealField + Copy>(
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

/// d(dx/dt)/dx of the plant at its current state and applied rotor speeds;
/// see [`FreeFlight::state_jacobian`].
pub fn state_jacobian(plant: &Hexacopter) -> SMatrix<f64, 13, 13> {
    FreeFlight::of(plant).state_jacobian(plant.state(), plant.rotor_speeds())
}

/// d(dx/dt)/dw of the plant at its current state and applied rotor speeds;
/// see [`FreeFlight::input_jacobian`].
pub fn input_jacobian(plant: &Hexacopter) -> SMatrix<f64, 13, 6> {
    FreeFlight::of(plant).input_jacobian(plant.state(), plant.rotor_speeds())
}

/// `J_x d_state + J_w d_w` of the plant's state derivative at its current
/// point; see [`FreeFlight::directional_derivative`].
pub fn directional_derivative(
    plant: &Hexacopter,
    d_state: &[f64; STATE_COUNT],
    d_w: &[f64; ROTOR_COUNT],
) -> [f64; STATE_COUNT] {
    FreeFlight::of(plant).directional_derivative(plant.state(), plant.rotor_speeds(), d_state, d_w)
}

/// Tangents of the plant's outputs (roll, pitch, yaw, T, tau_roll,
/// tau_pitch, tau_yaw) for a seed; see [`FreeFlight::output_directional_derivative`].
pub fn output_directional_derivative(
    plant: &Hexacopter,
    d_state: &[f64; STATE_COUNT],
    d_w: &[f64; ROTOR_COUNT],
) -> [f64; OUTPUT_COUNT] {
    FreeFlight::of(plant).output_directional_derivative(plant.state(), plant.rotor_speeds(), d_state, d_w)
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

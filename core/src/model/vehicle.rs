//! The whole vehicle as one ODE: the rigid body of the paper, the motors'
//! lag, rotor health, drag in the wind and external loads (the effects beyond
//! the paper, each off by default).
//!
//! The state has 19 components: the 13 of [`RigidBodyState`] and the six
//! rotor speeds. Everything is generic over the scalar, so that the same code
//! gives the plant's `f64` trajectory and, on dual numbers, the exact
//! Jacobians of [`super::jacobian`].
//!
//! Equations (the paper's, plus):
//! - motors: `dw_i/dt = (c_i - w_i) / tau`, `tau = tau_up` where `c_i > w_i`,
//!   else `tau_down`; without motor dynamics `w_i = c_i` and `dw_i/dt = 0`;
//! - rotor i with health `eta_i`, the fraction of its propeller still there:
//!   thrust `eta_i C_T w_i^2`, drag torque `-s_i eta_i C_tau w_i^2` (so the
//!   wrench is `A (eta_i w_i^2)`, eqs. 17-21), and inertia
//!   `J_i = J_m + eta_i J_p` (motor `J_m = f_m J_r`, propeller
//!   `J_p = (1 - f_m) J_r`): a lost propeller takes its share of the angular
//!   momentum with it;
//! - rotor angular momentum `h = sum_i s_i J_i w_i` along body z (the
//!   paper's `-J_r w_r` of eq. 22 when every rotor is intact) and the
//!   reaction of the motors' torque `dh/dt = sum_i s_i J_i dw_i/dt`: a
//!   propeller that leaves carries its momentum away and pushes nothing on
//!   the body, so a change of health has no `d(eta)/dt` term;
//! - air velocity in body axes `v_a = Q(q)^T (v - wind)`; body drag
//!   `-|v_a| diag(Cd) v_a`; rotor drag at hub `r_i`:
//!   `F_i = -k_d eta_i w_i (v_i,x, v_i,y, 0)` with `v_i = v_a + nu x r_i`, and
//!   its moment `r_i x F_i`;
//! - `m dv/dt = G + Q(q) ([0, 0, T] + F_body + sum F_i) + F_ext`;
//!   `J dnu/dt = tau + sum r_i x F_i + tau_ext - nu x (J nu) - nu x h - dh/dt`.

use nalgebra::{convert, RealField, SMatrix, Scalar, Vector3};
use serde::{Deserialize, Serialize};

use super::electrics::{MotorElectrics, DEFAULT_BUS_VOLTAGE};
use super::integrator::OdeState;
use super::params::{Airframe, MotorLag};
use super::rigid_body::{self, rotation_matrix, Loads, MassProperties, RigidBodyState};
use super::rotors::{Allocation, Rotor, ROTOR_COUNT};
use crate::math;

/// Number of scalar states of the vehicle: 13 rigid-body states and six rotor speeds.
pub const VEHICLE_STATE_COUNT: usize = 13 + ROTOR_COUNT;

/// The vehicle's continuous state in scalar `T`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VehicleState<T: Scalar = f64> {
    /// Position, velocity, attitude, body rates.
    pub body: RigidBodyState<T>,
    /// Rotor speeds w_i (rad/s), motor i + 1 at index i. Without motor
    /// dynamics they are the clamped commands.
    pub rotors: [T; ROTOR_COUNT],
}

impl<T: RealField + Copy> VehicleState<T> {
    /// The states in the order x, y, z, vx, vy, vz, q0, q1, q2, q3, p, q, r,
    /// w_1 .. w_6 (the row and column order of the Jacobians).
    pub fn to_array(&self) -> [T; VEHICLE_STATE_COUNT] {
        let body = self.body.to_array();
        std::array::from_fn(|k| if k < 13 { body[k] } else { self.rotors[k - 13] })
    }

    /// Inverse of [`Self::to_array`].
    pub fn from_array(a: &[T; VEHICLE_STATE_COUNT]) -> Self {
        Self {
            body: RigidBodyState::from_array(&std::array::from_fn(|k| a[k])),
            rotors: std::array::from_fn(|i| a[13 + i]),
        }
    }
}

impl OdeState for VehicleState {
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        Self {
            body: self.body.add_scaled(&k.body, h),
            rotors: std::array::from_fn(|i| self.rotors[i] + k.rotors[i] * h),
        }
    }
}

/// What acts on the vehicle from outside, in scalar `T`: the inputs of the
/// plant besides the rotor commands.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Surroundings<T: Scalar = f64> {
    /// Wind velocity in the earth frame (m/s). Acts only through drag.
    pub wind: Vector3<T>,
    /// External force at the centre of gravity, earth frame (N).
    pub force: Vector3<T>,
    /// External torque, body frame (N m).
    pub torque: Vector3<T>,
    /// Rotor health eta_i in [0, 1]: the fraction of its propeller that rotor
    /// i + 1 still has, which scales its thrust, drag torque, H-force and the
    /// propeller's share of its inertia (1: intact, 0: propeller lost, the
    /// motor still turning).
    pub health: [T; ROTOR_COUNT],
    /// Voltage of the bus that feeds the ESCs (V), >= 0. Acts only with the
    /// motors' electrics on.
    pub bus_voltage: T,
}

/// The bits in which `a` and `b` differ, element by element, or-ed
/// together: 0 exactly when they hold the same numbers bit for bit. Branch
/// free, for the comparisons the step makes every time.
pub(crate) fn differing_bits(a: &[f64], b: &[f64]) -> u64 {
    a.iter()
        .zip(b)
        .fold(0, |d, (x, y)| d | (x.to_bits() ^ y.to_bits()))
}

impl Default for Surroundings {
    fn default() -> Self {
        Self {
            wind: Vector3::zeros(),
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            health: [1.0; ROTOR_COUNT],
            bus_voltage: DEFAULT_BUS_VOLTAGE,
        }
    }
}

impl Surroundings {
    /// Whether the external force or torque is non-zero (the wind acts only
    /// with drag, the health through the wrench).
    pub fn has_external_loads(&self) -> bool {
        // Some component != 0.0 exactly when the bits of all six, sign bits
        // shifted out, are not all zero: one branch-free test.
        let bits = self
            .force
            .iter()
            .chain(&self.torque)
            .fold(0, |bits, v| bits | v.to_bits());
        bits << 1 != 0
    }

    /// Whether `other` holds the same numbers bit for bit (0.0 and -0.0
    /// differ, a NaN equals itself): whether anything computed from them can
    /// differ, which `==` on the values does not say.
    pub fn same_bits(&self, other: &Self) -> bool {
        let wind = differing_bits(self.wind.as_slice(), other.wind.as_slice());
        let force = differing_bits(self.force.as_slice(), other.force.as_slice());
        let torque = differing_bits(self.torque.as_slice(), other.torque.as_slice());
        let health = differing_bits(&self.health, &other.health);
        let bus = self.bus_voltage.to_bits() ^ other.bus_voltage.to_bits();
        (wind | force | torque | health | bus) == 0
    }

    /// The same numbers in scalar `T`, with zero tangents.
    pub fn cast<T: RealField + Copy>(&self) -> Surroundings<T> {
        Surroundings {
            wind: self.wind.map(convert),
            force: self.force.map(convert),
            torque: self.torque.map(convert),
            health: self.health.map(convert),
            bus_voltage: convert(self.bus_voltage),
        }
    }
}

/// The constant data of the vehicle's ODE: mass properties, rotor geometry,
/// coefficients. Built once from an [`Airframe`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// Mass, principal inertia and gravity.
    pub body: MassProperties,
    /// The 4x6 map from squared rotor speeds to the wrench, and the spins.
    pub allocation: Allocation,
    /// Rotor hub positions r_i in the body frame (m), one column per rotor.
    pub hubs: SMatrix<f64, 3, ROTOR_COUNT>,
    /// Rotor inertia J_r, motor and propeller (kg m^2).
    pub rotor_inertia: f64,
    /// The propeller's share J_p = (1 - f_m) J_r of the rotor inertia, which
    /// the health scales (kg m^2).
    pub propeller_inertia: f64,
    /// Motor time constants (s).
    pub lag: MotorLag,
    /// Body drag coefficients (Cd_x, Cd_y, Cd_z), N/(m/s)^2.
    pub body_drag: Vector3<f64>,
    /// Rotor drag coefficient k_d (kg/rad).
    pub rotor_drag: f64,
    /// Rotor drag-torque coefficient C_tau of eq. (20), N m/(rad/s)^2: the
    /// motors' load.
    pub c_tau: f64,
    /// The motors' electrics.
    pub electrics: MotorElectrics,
}

impl Vehicle {
    /// The vehicle of `airframe` with the rotor layout `rotors`.
    pub fn new(airframe: &Airframe, rotors: &[Rotor; ROTOR_COUNT]) -> Self {
        let hubs = SMatrix::<f64, 3, ROTOR_COUNT>::from_fn(|row, i| {
            let (sin_a, cos_a) = math::sin_cos(rotors[i].azimuth_deg.to_radians());
            // In the rotor plane: z is 0 whatever the arm length
            // (`Self::h_forces` sums on that).
            [airframe.arm_length * cos_a, airframe.arm_length * sin_a, 0.0][row]
        });
        Self {
            body: MassProperties {
                mass: airframe.mass,
                inertia: Vector3::from(airframe.inertia),
                g: airframe.g,
            },
            allocation: Allocation::new(rotors, airframe.arm_length, airframe.c_t, airframe.c_tau),
            hubs,
            rotor_inertia: airframe.rotor_inertia,
            propeller_inertia: (1.0 - airframe.motor_inertia_fraction) * airframe.rotor_inertia,
            lag: airframe.motor_time_constant,
            body_drag: Vector3::from(airframe.body_drag),
            rotor_drag: airframe.rotor_drag,
            c_tau: airframe.c_tau,
            electrics: airframe.motor_electrics,
        }
    }

    /// Whether the rotor speeds lag behind the commands (six more states).
    pub fn has_motor_dynamics(&self) -> bool {
        self.lag.is_on()
    }

    /// Whether the air acts on the vehicle.
    pub fn has_drag(&self) -> bool {
        // Some coefficient != 0.0 exactly when the bits of all four, sign
        // bits shifted out, are not all zero: one test instead of four
        // branches, asked several times a step.
        let d = &self.body_drag;
        let bits = d.x.to_bits() | d.y.to_bits() | d.z.to_bits() | self.rotor_drag.to_bits();
        bits << 1 != 0
    }

    /// Whether the loads depend on the state within a step (drag, or rotor
    /// speeds that are states): then they are computed at every evaluation,
    /// otherwise once per command.
    pub fn loads_vary_with_state(&self) -> bool {
        self.has_motor_dynamics() || self.has_drag()
    }

    /// The rotor speeds that act and their rates: with motor dynamics the
    /// states and the lag, each rate bounded by what the bus can drive when
    /// the electrics are on; without, the commands and zero.
    pub fn rotor_speeds_and_rates<T: RealField + Copy>(
        &self,
        rotors: &[T; ROTOR_COUNT],
        command: &[T; ROTOR_COUNT],
        surroundings: &Surroundings<T>,
    ) -> ([T; ROTOR_COUNT], [T; ROTOR_COUNT]) {
        if !self.has_motor_dynamics() {
            return (*command, [T::zero(); ROTOR_COUNT]);
        }
        let mut rates = self.lag_rates(rotors, command);
        if self.electrics.is_on() {
            for (i, rate) in rates.iter_mut().enumerate() {
                let (drag, inertia) = self.rotor_load(i, surroundings);
                if let Some(limit) =
                    self.electrics
                        .rate_limit(rotors[i], surroundings.bus_voltage, drag, inertia)
                {
                    if limit < *rate {
                        *rate = limit;
                    }
                }
            }
        }
        (*rotors, rates)
    }

    /// The motor lag's rates `(c_i - w_i) / tau` (rad/s^2), with motor dynamics.
    pub fn lag_rates<T: RealField + Copy>(
        &self,
        rotors: &[T; ROTOR_COUNT],
        command: &[T; ROTOR_COUNT],
    ) -> [T; ROTOR_COUNT] {
        // Times the inverse time constants: they do not depend on the state,
        // so the two divisions are off the path from one RK4 stage to the
        // next, where six were.
        let (up, down): (T, T) = (convert(1.0 / self.lag.up), convert(1.0 / self.lag.down));
        std::array::from_fn(|i| {
            let (c, w) = (command[i], rotors[i]);
            (c - w) * if c > w { up } else { down }
        })
    }

    /// What motor `i + 1` turns in `surroundings`: its rotor's drag-torque
    /// coefficient `eta_i C_tau` (N m/(rad/s)^2) and inertia `J_i = J_r - (1
    /// - eta_i) J_p` (kg m^2).
    pub fn rotor_load<T: RealField + Copy>(&self, i: usize, surroundings: &Surroundings<T>) -> (T, T) {
        let eta = surroundings.health[i];
        let (c_tau, j_r, j_p): (T, T, T) = (
            convert(self.c_tau),
            convert(self.rotor_inertia),
            convert(self.propeller_inertia),
        );
        (eta * c_tau, j_r - (T::one() - eta) * j_p)
    }

    /// Thrust (N) and torques (N m) of the rotors at speeds `w` (rad/s) with
    /// health `eta`: `A (eta_i w_i^2)`, eqs. (17)-(21). For f64, `convert`
    /// is the identity and 1.0 * w^2 = w^2, so intact rotors give the
    /// paper's bits.
    #[inline]
    pub fn rotor_wrench<T: RealField + Copy>(
        &self,
        w: &[T; ROTOR_COUNT],
        eta: &[T; ROTOR_COUNT],
    ) -> (T, Vector3<T>) {
        let u = self
            .allocation
            .times(&std::array::from_fn(|i| eta[i] * (w[i] * w[i])));
        (u[0], Vector3::new(u[1], u[2], u[3]))
    }

    /// The rotors' angular momentum along body +z at speeds `w` (rad/s) with
    /// health `eta` (kg m^2/s): `h = sum_i s_i J_i w_i`, each rotor's inertia
    /// `J_i = J_r - (1 - eta_i) J_p` (= `J_m + eta_i J_p`), the motor's share
    /// kept and the propeller's scaled by what is left of it. At the rates
    /// `dw/dt` (rad/s^2) it is the momentum's rate `dh/dt` (N m) that the
    /// motors' torque puts into the rotors: the health is constant while the
    /// propeller is on, and a propeller that comes off takes its momentum
    /// away without a torque on the body. The gyroscopic term of eqs.
    /// (28)-(29) is `-nu x (0, 0, h)` (conventions.md's sign).
    ///
    /// Written as the paper's `J_r sum_i s_i w_i` (eq. 22, `= -J_r w_r`) less
    /// the missing propellers' part, so that with every rotor intact the
    /// correction is an exact 0 and the paper's bits are kept, while a dual
    /// health still carries its tangent, `dh/d eta_i = s_i J_p w_i`.
    #[inline]
    pub fn rotor_momentum<T: RealField + Copy>(&self, w: &[T; ROTOR_COUNT], eta: &[T; ROTOR_COUNT]) -> T {
        let (j_r, j_p): (T, T) = (convert(self.rotor_inertia), convert(self.propeller_inertia));
        let missing = std::array::from_fn(|i| (T::one() - eta[i]) * w[i]);
        j_r * self.allocation.spin_sum(w) - j_p * self.allocation.spin_sum(&missing)
    }

    /// Everything that acts on the body at rigid-body state `s` with rotor
    /// speeds `w` (rad/s) changing at `w_rate` (rad/s^2), in `surroundings`.
    /// The terms beyond the paper are left out where they are zero, so that
    /// the paper's model is computed as the paper's, unless `all_terms`: a
    /// derivative along an external force needs the term even where the
    /// force is zero (dual numbers compare by value).
    pub fn loads<T: RealField + Copy>(
        &self,
        s: &RigidBodyState<T>,
        w: &[T; ROTOR_COUNT],
        w_rate: &[T; ROTOR_COUNT],
        surroundings: &Surroundings<T>,
        all_terms: bool,
    ) -> Loads<T> {
        let external = surroundings.force != Vector3::zeros() || surroundings.torque != Vector3::zeros();
        let extras = all_terms || self.loads_vary_with_state() || external;
        let mut loads = self.loads_without_drag(w, w_rate, surroundings, extras);
        if !(loads.extras && self.has_drag()) {
            return loads;
        }
        let eta = &surroundings.health;
        let air = rotation_matrix(&s.attitude).transpose() * (s.velocity - surroundings.wind);
        let cd = self.body_drag.map(convert::<f64, T>);
        // |v_a| v_a is differentiable at v_a = 0 (with derivative 0), but
        // |v_a| alone is not: still air gets the limit, not 0/0.
        let speed = air.norm();
        let mut force = if speed > T::zero() {
            -air.component_mul(&cd) * speed
        } else {
            Vector3::zeros()
        };
        if self.rotor_drag != 0.0 {
            let (force_xy, torque_z) = self.h_forces(&air, &s.rates, w, eta);
            force.x += force_xy.0;
            force.y += force_xy.1;
            loads.torque.z += torque_z;
        }
        loads.force_body = force;
        loads
    }

    /// The rotors' H-forces in the air `air` (body frame, m/s) at body rates
    /// `rates` (rad/s): rotor i at hub `r_i` meets the air at `v_i = air +
    /// rates x r_i` and feels `-k_d eta_i w_i` times its in-plane part; their
    /// sum (N) along body x and y and their moment about the centre, which
    /// for hubs in the rotor plane (z = 0, as [`Self::new`] puts them; the
    /// hubs' z is not read) is along z only (N m). Summed over the rotors in closed form, with
    /// `s_i = -k_d eta_i w_i`: `F_x = S air_x - r (sum s_i y_i)`, `F_y = S
    /// air_y + r (sum s_i x_i)`, `tau_z = air_y (sum s_i x_i) - air_x (sum s_i
    /// y_i) + r (sum s_i |r_i|^2)`, `S = sum s_i`: four sums instead of a
    /// cross product and a moment per rotor.
    fn h_forces<T: RealField + Copy>(
        &self,
        air: &Vector3<T>,
        rates: &Vector3<T>,
        w: &[T; ROTOR_COUNT],
        eta: &[T; ROTOR_COUNT],
    ) -> ((T, T), T) {
        let k_d: T = convert(self.rotor_drag);
        let zero = T::zero();
        let (mut sum, mut sum_x, mut sum_y, mut sum_r2) = (zero, zero, zero, zero);
        for i in 0..ROTOR_COUNT {
            let s_i = -k_d * eta[i] * w[i];
            let (x, y): (T, T) = (convert(self.hubs[(0, i)]), convert(self.hubs[(1, i)]));
            sum += s_i;
            sum_x += s_i * x;
            sum_y += s_i * y;
            sum_r2 += s_i * (x * x + y * y);
        }
        let r = rates.z;
        (
            (sum * air.x - r * sum_y, sum * air.y + r * sum_x),
            air.y * sum_x - air.x * sum_y + r * sum_r2,
        )
    }

    /// The loads without drag, which need no state: the rotors' wrench and
    /// angular momentum, and with `extras` also the momentum's rate and the
    /// external loads (the caller decides: an external force or torque
    /// needs them).
    #[inline(always)]
    fn loads_without_drag<T: RealField + Copy>(
        &self,
        w: &[T; ROTOR_COUNT],
        w_rate: &[T; ROTOR_COUNT],
        surroundings: &Surroundings<T>,
        extras: bool,
    ) -> Loads<T> {
        let eta = &surroundings.health;
        let (thrust, torque) = self.rotor_wrench(w, eta);
        let mut loads = Loads::paper(thrust, torque, self.rotor_momentum(w, eta));
        if !extras {
            return loads;
        }
        loads.extras = true;
        loads.rotor_momentum_rate = self.rotor_momentum(w_rate, eta);
        loads.force_earth = surroundings.force;
        loads.torque += surroundings.torque;
        loads
    }

    /// The loads of a vehicle whose loads do not vary with the state (see
    /// [`Self::loads_vary_with_state`]) under the clamped rotor commands
    /// `command` (rad/s): [`Self::loads`] at any state, without the work of
    /// the drag and lag terms that are zero. What the plant holds between inputs.
    // Inlined so that the plant writes the loads into its field directly:
    // returned through a temporary, the two 8-byte stores of the momentum and
    // its rate were read back as one 16-byte load, a store-forwarding stall
    // that cost about 14 ns a step (more than the rest of the update).
    #[inline(always)]
    pub fn held_loads(&self, command: &[f64; ROTOR_COUNT], surroundings: &Surroundings) -> Loads {
        debug_assert!(!self.loads_vary_with_state());
        self.loads_without_drag(
            command,
            &[0.0; ROTOR_COUNT],
            surroundings,
            surroundings.has_external_loads(),
        )
    }

    /// The time derivative of the whole state under the clamped rotor
    /// commands `command` (rad/s), ignoring the ground; `all_terms` as for
    /// [`Self::loads`].
    pub fn derivative<T: RealField + Copy>(
        &self,
        s: &VehicleState<T>,
        command: &[T; ROTOR_COUNT],
        surroundings: &Surroundings<T>,
        all_terms: bool,
    ) -> VehicleState<T> {
        let (w, w_rate) = self.rotor_speeds_and_rates(&s.rotors, command, surroundings);
        let loads = self.loads(&s.body, &w, &w_rate, surroundings, all_terms);
        VehicleState {
            body: rigid_body::derivative(&self.body.cast(), &loads, &s.body),
            rotors: w_rate,
        }
    }
}

//! The complete cascaded PID controller of paper section 4 (Figures 4 and 10):
//! position -> velocity -> attitude -> wrench -> rotor speeds.

use std::fmt;

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::allocation::{Allocated, ControlAllocator};
use super::altitude::{AltitudeController, ThrustModel};
use super::attitude::{AttitudeController, Tilt};
use super::horizontal::{limit_tilt, HorizontalController};
use super::pid::PidGains;
use crate::math;
use crate::model::{Airframe, Allocation, EulerAngles, RigidBodyState, Wrench, HEXA_X, ROTOR_COUNT};

/// What the controller takes as its set points (the FMU parameter `control_mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum ControlMode {
    /// The rotor speed commands are passed through (clamped to `[0, w_max]`); no loop runs.
    #[default]
    MotorSpeeds = 0,
    /// Roll, pitch, yaw and altitude set points (paper section 4.1).
    Attitude = 1,
    /// x, y, z and yaw set points (paper section 4.2).
    Position = 2,
}

impl ControlMode {
    /// The integer of the FMU interface: 0, 1 or 2.
    pub fn as_i32(self) -> i32 {
        self as i32
    }
}

/// An integer that is not a [`ControlMode`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InvalidControlMode(pub i32);

impl fmt::Display for InvalidControlMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "control_mode = {} is not one of 0 (motor speeds), 1 (attitude), 2 (position)",
            self.0
        )
    }
}

impl std::error::Error for InvalidControlMode {}

impl TryFrom<i32> for ControlMode {
    type Error = InvalidControlMode;

    fn try_from(value: i32) -> Result<Self, Self::Error> {
        match value {
            0 => Ok(Self::MotorSpeeds),
            1 => Ok(Self::Attitude),
            2 => Ok(Self::Position),
            other => Err(InvalidControlMode(other)),
        }
    }
}

/// Gains of every loop. Units: the loop's output unit per error unit for Kp,
/// per (error unit s) for Ki, times s per error unit for Kd.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// Roll PID: torque (N m) per rad; Ki N m/(rad s), Kd N m s/rad.
    pub roll: PidGains,
    /// Pitch PID, units as roll.
    pub pitch: PidGains,
    /// Yaw PID, units as roll.
    pub yaw: PidGains,
    /// Altitude PID, eq. (32): vz_ref (m/s) per m; Ki 1/s^2, Kd 1 (per m/s of vz).
    pub z: PidGains,
    /// Vertical velocity PI, eq. (33): acceleration (m/s^2) per m/s; Ki 1/s^2.
    pub vz: PidGains,
    /// x position PID, eq. (34): vx_ref (m/s) per m; Ki 1/s^2, Kd 1.
    pub x: PidGains,
    /// y position PID, units as x.
    pub y: PidGains,
    /// x velocity PD, eq. (35): tilt (rad) per m/s; Kd rad per m/s^2.
    pub vx: PidGains,
    /// y velocity PD, units as vx.
    pub vy: PidGains,
}

impl Gains {
    /// Vertical velocity PI (not in the paper): 5 /s puts the inner loop's
    /// bandwidth about ten times above the altitude loop's (~0.5 rad/s with
    /// Tables 2 and 5), so the cascade behaves as the paper's z loop alone; the
    /// small Ki (zero at -0.2 rad/s) only trims a thrust model error and has no
    /// work to do on the paper's exact airframe.
    pub const VZ: PidGains = PidGains::pi(5.0, 1.0);

    /// Outer x-y position gains (not in the paper): Kp 0.6 /s, Ki 0, Kd 0.3.
    /// Kp sets the outer bandwidth at about a third of the inner velocity
    /// loop's (Table 6 with Table 5's attitude loop closes near 1.8 rad/s on
    /// this airframe): fast enough that the 11.2 m leg of scenario 4.2, flown
    /// at the 3 m/s limit for its first seconds, is within 1 cm horizontally at
    /// 10 s. Kd is the `-Kd v` term of eq. (34): because the inner loop is only
    /// three times faster, it is real damping, not a rescaled Kp; 0.3 cuts the
    /// x overshoot from 0.5 m (Kd = 0) to 4 mm. No Ki: x integrates v, and
    /// without drag or wind P alone leaves no steady error; an integral would
    /// only add overshoot after the velocity-limited leg.
    pub const XY: PidGains = PidGains::new(0.6, 0.0, 0.3);

    /// Paper Table 2 (section 4.1): roll 3/1/3.3, pitch 3/1.2/3.5, yaw 3/1/3.5,
    /// z 3/1/3.3 (Kp/Ki/Kd); the loops the paper doesn't give as in [`Gains::default`].
    pub fn paper_table2() -> Self {
        Self {
            roll: PidGains::new(3.0, 1.0, 3.3),
            pitch: PidGains::new(3.0, 1.2, 3.5),
            yaw: PidGains::new(3.0, 1.0, 3.5),
            z: PidGains::new(3.0, 1.0, 3.3),
            ..Self::default()
        }
    }

    /// Every gain zero.
    pub fn zero() -> Self {
        Self {
            roll: PidGains::ZERO,
            pitch: PidGains::ZERO,
            yaw: PidGains::ZERO,
            z: PidGains::ZERO,
            vz: PidGains::ZERO,
            x: PidGains::ZERO,
            y: PidGains::ZERO,
            vx: PidGains::ZERO,
            vy: PidGains::ZERO,
        }
    }
}

impl Default for Gains {
    /// Paper Tables 5 and 6 (section 4.2) with the corrected labels of
    /// conventions.md: roll, pitch, yaw 6/0.8/3.5; z 4.8/1.4/4.3; vx PD 0.2/0.1,
    /// vy PD 0.3/0.2; plus [`Gains::VZ`] and [`Gains::XY`].
    fn default() -> Self {
        let attitude = PidGains::new(6.0, 0.8, 3.5);
        Self {
            roll: attitude,
            pitch: attitude,
            yaw: attitude,
            z: PidGains::new(4.8, 1.4, 4.3),
            vz: Self::VZ,
            x: Self::XY,
            y: Self::XY,
            vx: PidGains::pd(0.2, 0.1),
            vy: PidGains::pd(0.3, 0.2),
        }
    }
}

/// Bounds on the intermediate set points (none of them is in the paper).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// Largest |vz_ref| (m/s) of the altitude loop. Default 3 m/s, a common
    /// climb-rate limit of multicopters of this size.
    pub vz_max: f64,
    /// Largest |a_cmd| (m/s^2) of the vertical velocity loop. Default 5 m/s^2:
    /// thrust at most m (g + 5) ~ 96 N, 60 % of T_max (160 N with the default
    /// w_max), so that a full climb still leaves the rotors room for the
    /// roll/pitch torques that the allocation would otherwise have to cut.
    pub accel_z_max: f64,
    /// Largest |(vx_ref, vy_ref)| (m/s) of the position loop. Default 3 m/s.
    pub velocity_xy_max: f64,
    /// Largest tilt set point (rad), bounding hypot(roll_ref, pitch_ref) in
    /// both attitude and position mode. Default 20 deg: about 3.6 m/s^2 of
    /// horizontal acceleration, with the thrust for it (m g / cos 20 deg = 68 N)
    /// far from T_max.
    pub tilt_max: f64,
    /// Tilt (rad) beyond which the thrust's tilt compensation 1/(cos roll cos
    /// pitch) stops growing. Default 60 deg (factor at most 2); beyond it the
    /// thrust blends toward T_max / 2 to keep torque for recovery (see
    /// [`super::altitude`]).
    pub tilt_compensation_max: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            vz_max: 3.0,
            accel_z_max: 5.0,
            velocity_xy_max: 3.0,
            tilt_max: 20f64.to_radians(),
            tilt_compensation_max: 60f64.to_radians(),
        }
    }
}

/// What the controller measures (here: the plant's true state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Position (x, y, z) in the earth frame, z up (m).
    pub position: Vector3<f64>,
    /// Velocity (vx, vy, vz) in the earth frame (m/s).
    pub velocity: Vector3<f64>,
    /// ZYX Euler angles (rad).
    pub euler: EulerAngles,
    /// Body rates (p, q, r) (rad/s).
    pub rates: Vector3<f64>,
}

impl Measurement {
    /// The exact measurement of a plant state.
    pub fn from_state(state: &RigidBodyState) -> Self {
        Self {
            position: state.position,
            velocity: state.velocity,
            euler: EulerAngles::from_quaternion(&state.attitude),
            rates: state.rates,
        }
    }
}

/// Set points of one sample; which ones are used depends on the [`ControlMode`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Setpoints {
    /// Rotor speed commands (rad/s), mode [`ControlMode::MotorSpeeds`].
    pub motor_speeds: [f64; ROTOR_COUNT],
    /// Roll set point (rad), mode [`ControlMode::Attitude`].
    pub roll: f64,
    /// Pitch set point (rad), mode [`ControlMode::Attitude`].
    pub pitch: f64,
    /// Yaw set point (rad), modes [`ControlMode::Attitude`] and [`ControlMode::Position`].
    pub yaw: f64,
    /// x set point (m), earth frame, mode [`ControlMode::Position`].
    pub x: f64,
    /// y set point (m), earth frame, mode [`ControlMode::Position`].
    pub y: f64,
    /// z set point (m), earth frame (up), modes [`ControlMode::Attitude`] and [`ControlMode::Position`].
    pub z: f64,
}

/// Everything one sample of the controller decides.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ControlOutput {
    /// The wrench the loops ask for: thrust (N) and body torques (N m).
    pub wrench: Wrench,
    /// The wrench the rotor speed commands produce (differs where limits bind).
    pub allocated: Wrench,
    /// Attitude set points actually used (rad), after the tilt limit; in
    /// motor-speed mode the measured attitude.
    pub attitude_ref: EulerAngles,
    /// Earth-frame velocity set points (m/s) of the outer loops: vx, vy in
    /// position mode, vz in attitude and position mode, else 0.
    pub velocity_ref: Vector3<f64>,
    /// Rotor speed commands (rad/s), in `[0, w_max]`.
    pub rotor_speeds: [f64; ROTOR_COUNT],
}

/// The cascaded PID controller with its allocation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CascadedPid {
    mode: ControlMode,
    gains: Gains,
    limits: Limits,
    altitude: AltitudeController,
    attitude: AttitudeController,
    horizontal: HorizontalController,
    allocator: ControlAllocator,
    /// The intact rotors' allocation and speed limit, for rebuilding the
    /// allocator around a lost rotor.
    allocation: Allocation,
    speed_max: f64,
    /// The rotor health the allocator is built for.
    health: [f64; ROTOR_COUNT],
    mass: f64,
    g: f64,
    /// cos(tilt_compensation_max), floored at 0: the tilt compensation's
    /// floor, taken once per change of the limits rather than at every sample.
    tilt_cos_min: f64,
}

impl CascadedPid {
    /// A controller for `airframe` with the paper's rotor layout [`HEXA_X`],
    /// in [`ControlMode::MotorSpeeds`].
    pub fn new(airframe: &Airframe, gains: Gains, limits: Limits) -> Self {
        let allocation = Allocation::new(&HEXA_X, airframe.arm_length, airframe.c_t, airframe.c_tau);
        Self::with_allocation(airframe, &allocation, gains, limits)
    }

    /// A controller for any rotor layout; `allocation` must belong to `airframe`.
    pub fn with_allocation(
        airframe: &Airframe,
        allocation: &Allocation,
        gains: Gains,
        limits: Limits,
    ) -> Self {
        let allocator = ControlAllocator::new(allocation, airframe.motor_speed_max);
        let mut controller = Self {
            mode: ControlMode::MotorSpeeds,
            gains,
            limits,
            altitude: AltitudeController::new(gains.z, gains.vz, 0.0, 0.0, 0.0),
            attitude: AttitudeController::new(gains.roll, gains.pitch, gains.yaw, [0.0; 3]),
            horizontal: HorizontalController::new(gains.x, gains.y, gains.vx, gains.vy, 0.0, 0.0),
            allocator,
            allocation: *allocation,
            speed_max: airframe.motor_speed_max,
            health: [1.0; ROTOR_COUNT],
            mass: airframe.mass,
            g: airframe.g,
            tilt_cos_min: 0.0,
        };
        controller.set_limits(limits);
        controller
    }

    /// The active mode.
    pub fn mode(&self) -> ControlMode {
        self.mode
    }

    /// Selects the mode; a change resets every loop, so no integral or
    /// differencing history from another mode leaks into the new one.
    pub fn set_mode(&mut self, mode: ControlMode) {
        if mode != self.mode {
            self.reset();
            self.mode = mode;
        }
    }

    /// The gains in use.
    pub fn gains(&self) -> &Gains {
        &self.gains
    }

    /// Replaces the gains between samples; integrals are kept (they are stored
    /// as output-unit terms, so the output does not jump).
    pub fn set_gains(&mut self, gains: Gains) {
        self.gains = gains;
        self.attitude.roll.gains = gains.roll;
        self.attitude.pitch.gains = gains.pitch;
        self.attitude.yaw.gains = gains.yaw;
        self.altitude.z.gains = gains.z;
        self.altitude.vz.gains = gains.vz;
        self.horizontal.x.gains = gains.x;
        self.horizontal.y.gains = gains.y;
        self.horizontal.vx.gains = gains.vx;
        self.horizontal.vy.gains = gains.vy;
    }

    /// Checks what the controller derives from its limits against them (for
    /// a controller decoded from bytes, an FMU state): the tilt
    /// compensation's floor must be cos(tilt_compensation_max), floored at 0.
    pub fn check_derived(&self) -> Result<(), String> {
        let floor = math::cos(self.limits.tilt_compensation_max).max(0.0);
        if self.tilt_cos_min.to_bits() != floor.to_bits() {
            return Err(format!(
                "the controller's tilt-compensation floor {} is not cos(tilt_compensation_max) = {floor}",
                self.tilt_cos_min
            ));
        }
        Ok(())
    }

    /// The limits in use.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Replaces the limits (negative values count by magnitude).
    pub fn set_limits(&mut self, limits: Limits) {
        self.limits = limits;
        self.tilt_cos_min = math::cos(limits.tilt_compensation_max).max(0.0);
        let vz_max = limits.vz_max.abs();
        self.altitude.z.set_limits(-vz_max, vz_max);
        // Thrust can't pull down (a >= -g) nor exceed T_max (a <= T_max/m - g).
        let accel_max = limits.accel_z_max.abs();
        let down = accel_max.min(self.g);
        let up = accel_max
            .min(self.allocator.thrust_max() / self.mass - self.g)
            .max(-down);
        self.altitude.vz.set_limits(-down, up);
        self.horizontal
            .set_limits(limits.velocity_xy_max, limits.tilt_max);
        // The attitude loops saturate where the rotors do around hover thrust
        // (half of T_max if the vehicle can't hover), so that their anti-windup
        // sees the real limit.
        let reference_thrust = (self.mass * self.g).min(0.5 * self.allocator.thrust_max());
        let [x, y, z] = self.allocator.torque_authority(reference_thrust);
        self.attitude.roll.set_limits(-x, x);
        self.attitude.pitch.set_limits(-y, y);
        self.attitude.yaw.set_limits(-z, z);
    }

    /// Tells the controller the rotors' health eta_i in [0, 1] (perfect fault
    /// detection). The allocation is rebuilt for the rotors as they are
    /// (`A diag(eta)`) whenever the health changes, and the loops' limits with
    /// it; its priorities (thrust, then roll and pitch, then yaw) then give up
    /// yaw first when a rotor is lost (see [`super::allocation`]).
    pub fn set_rotor_health(&mut self, health: &[f64; ROTOR_COUNT]) {
        if *health == self.health {
            return;
        }
        self.health = *health;
        self.allocator = ControlAllocator::with_health(&self.allocation, self.speed_max, health);
        self.set_limits(self.limits);
    }

    /// The rotor health the allocation is built for.
    pub fn rotor_health(&self) -> &[f64; ROTOR_COUNT] {
        &self.health
    }

    /// The allocation stage.
    pub fn allocator(&self) -> &ControlAllocator {
        &self.allocator
    }

    /// Forgets every integral and differencing history.
    pub fn reset(&mut self) {
        self.altitude.reset();
        self.attitude.reset();
        self.horizontal.reset();
    }

    /// One controller sample: `measurement` at the sample instant, set points,
    /// sample period `dt` (s). The caller holds the returned rotor speeds until
    /// the next sample.
    pub fn update(&mut self, measurement: &Measurement, setpoints: &Setpoints, dt: f64) -> ControlOutput {
        self.update_with_tilt(measurement, &Tilt::of(&measurement.euler), setpoints, dt)
    }

    /// [`Self::update`] with the sines and cosines of the measured angles
    /// already taken (by the plant, from its quaternion: [`Tilt::of_quaternion`]).
    pub fn update_with_tilt(
        &mut self,
        measurement: &Measurement,
        tilt: &Tilt,
        setpoints: &Setpoints,
        dt: f64,
    ) -> ControlOutput {
        let m = measurement;
        let (attitude_ref, velocity_xy_ref) = match self.mode {
            ControlMode::MotorSpeeds => return self.pass_through(m, setpoints),
            ControlMode::Attitude => {
                let (roll, pitch) = limit_tilt(setpoints.roll, setpoints.pitch, self.limits.tilt_max);
                (
                    EulerAngles {
                        roll,
                        pitch,
                        yaw: setpoints.yaw,
                    },
                    Vector2::zeros(),
                )
            }
            ControlMode::Position => {
                let h = self.horizontal.update_with_heading(
                    Vector2::new(setpoints.x, setpoints.y),
                    m.position.xy(),
                    m.velocity.xy(),
                    tilt.yaw,
                    dt,
                );
                (
                    EulerAngles {
                        roll: h.roll_ref,
                        pitch: h.pitch_ref,
                        yaw: setpoints.yaw,
                    },
                    h.velocity_ref,
                )
            }
        };
        let vertical = self.altitude.update(setpoints.z, m.position.z, m.velocity.z, dt);
        let thrust_model = ThrustModel {
            mass: self.mass,
            g: self.g,
            thrust_max: self.allocator.thrust_max(),
            tilt_cos_min: self.tilt_cos_min,
        };
        let wrench = Wrench {
            thrust: thrust_model.thrust_of_cosines(vertical.accel_cmd, tilt.roll.1, tilt.pitch.1),
            torque: self
                .attitude
                .update_with_tilt(&attitude_ref, &m.euler, tilt, &m.rates, dt),
        };
        let Allocated {
            rotor_speeds,
            wrench: allocated,
            ..
        } = self.allocator.allocate(&wrench);
        ControlOutput {
            wrench,
            allocated,
            attitude_ref,
            velocity_ref: Vector3::new(velocity_xy_ref.x, velocity_xy_ref.y, vertical.vz_ref),
            rotor_speeds,
        }
    }

    fn pass_through(&self, m: &Measurement, setpoints: &Setpoints) -> ControlOutput {
        let w_max = self.allocator.speed_max();
        let rotor_speeds = setpoints
            .motor_speeds
            .map(|w| if w.is_nan() { 0.0 } else { w.clamp(0.0, w_max) });
        let allocated = self.allocator.wrench_of(&rotor_speeds);
        ControlOutput {
            wrench: allocated,
            allocated,
            attitude_ref: m.euler,
            velocity_ref: Vector3::zeros(),
            rotor_speeds,
        }
    }
}

//! Parameters that more than one FMU has, under the same names, value
//! references and units: the airframe data the allocation needs, the
//! controller's mode, period, limits and gains, and the set-point inputs. The hexacopter (its internal
//! controller) and the controller FMU both hold them in a
//! [`crate::simulator::Parameters`].

use crate::control::{ControlMode, Gains, Setpoints};
use crate::simulator::Parameters;
use crate::variables::Variable;

/// The shortest controller sample period (s) the FMUs accept.
pub const CONTROL_PERIOD_MIN: f64 = 1e-5;

/// A model whose parameters are a [`Parameters`].
pub trait Configured: Sized + 'static {
    /// The parameters.
    fn params(&self) -> &Parameters;
    /// The parameters, to change them before initialization.
    fn params_mut(&mut self) -> &mut Parameters;
    /// Changes the gains (tunable: they apply at the next controller sample).
    fn set_gains(&mut self, change: impl FnOnce(&mut Gains));
    /// The set points the controller follows.
    fn setpoints(&self) -> &Setpoints;
    /// The set points, to change them (inputs).
    fn setpoints_mut(&mut self) -> &mut Setpoints;
}

/// A set-point input at `setpoints.$field`.
macro_rules! set_point {
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $field:ident) => {
        Variable::input(
            $name,
            $vr,
            $unit,
            $desc,
            |s: &M| s.setpoints().$field,
            |s: &mut M, x| s.setpoints_mut().$field = x,
        )
    };
}

/// The set points of control modes 1 and 2 (attitude and altitude; position
/// and yaw), in the order roll, pitch, yaw, x, y, z.
pub fn set_point_inputs<M: Configured>() -> Vec<Variable<M>> {
    vec![
        set_point!("roll_ref", 106, "rad", "Roll set point (control_mode 1)", roll).display("deg"),
        set_point!("pitch_ref", 107, "rad", "Pitch set point (control_mode 1)", pitch).display("deg"),
        set_point!("yaw_ref", 108, "rad", "Yaw set point (control_modes 1, 2)", yaw).display("deg"),
        set_point!(
            "x_ref",
            109,
            "m",
            "Position x set point, earth frame (control_mode 2)",
            x
        ),
        set_point!(
            "y_ref",
            110,
            "m",
            "Position y set point, earth frame (control_mode 2)",
            y
        ),
        set_point!(
            "z_ref",
            111,
            "m",
            "Altitude set point, earth frame (control_modes 1, 2)",
            z
        ),
    ]
}

/// A Real parameter at `params.$path`.
macro_rules! param {
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $($path:tt)+) => {
        Variable::parameter(
            $name,
            $vr,
            $unit,
            $desc,
            |s: &M| s.params().$($path)+,
            |s: &mut M, x| s.params_mut().$($path)+ = x,
        )
    };
}

/// A tunable controller gain at `params.gains.$field`.
macro_rules! gain {
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $($field:ident).+) => {
        Variable::parameter(
            $name,
            $vr,
            $unit,
            $desc,
            |s: &M| s.params().gains.$($field).+,
            |s: &mut M, x| s.set_gains(|g| g.$($field).+ = x),
        )
        .at_least(0.0)
        .tunable()
    };
}

/// Mass, gravity, arm length, rotor coefficients and speed limit: what the
/// plant's physics and the controller's allocation both need.
pub fn allocation_parameters<M: Configured>() -> Vec<Variable<M>> {
    vec![
        param!("mass", 200, "kg", "Total mass m (Table 3)", airframe.mass),
        param!(
            "g",
            201,
            "m/s2",
            "Gravitational acceleration (the paper's Table 3 prints 9.98)",
            airframe.g
        ),
        param!(
            "arm_length",
            202,
            "m",
            "Arm length l, centre to rotor hub",
            airframe.arm_length
        ),
        param!(
            "C_T",
            203,
            "N.s2/rad2",
            "Thrust coefficient, T_i = C_T w_i^2",
            airframe.c_t
        )
        .display("N/rpm2"),
        param!(
            "C_tau",
            204,
            "N.m.s2/rad2",
            "Rotor drag torque coefficient, tau_i = C_tau w_i^2",
            airframe.c_tau
        )
        .display("N.m/rpm2"),
        param!(
            "motor_speed_max",
            209,
            "rad/s",
            "Rotor speed limit (default: thrust-to-weight 2.56)",
            airframe.motor_speed_max
        )
        .display("rpm"),
    ]
}

/// The controller's mode (from `lowest_mode`: 0 for the hexacopter, whose
/// mode 0 passes rotor commands through; 1 for the controller FMU), fault
/// detection, sample period, limits and gains.
pub fn controller_parameters<M: Configured>(
    lowest_mode: ControlMode,
    mode_description: &'static str,
) -> Vec<Variable<M>> {
    let lowest_mode = lowest_mode.as_i32();
    vec![
        Variable::integer_parameter(
            "control_mode",
            0,
            mode_description,
            |s: &M| s.params().control_mode.as_i32(),
            |s: &mut M, m| s.params_mut().control_mode = ControlMode::try_from(m).unwrap_or_default(),
        )
        .range(lowest_mode as f64, 2.0),
        Variable::boolean_parameter(
            "fault_detection",
            1,
            "The controller knows rotor_health (perfect fault detection) and allocates around a lost rotor",
            |s: &M| s.params().fault_detection,
            |s: &mut M, b| s.params_mut().fault_detection = b,
        ),
        param!(
            "control_period",
            217,
            "s",
            "Controller sample period",
            control_period
        )
        .range(CONTROL_PERIOD_MIN, 1.0)
        .display("ms"),
        param!(
            "tilt_max",
            218,
            "rad",
            "Largest tilt set point, hypot(roll_cmd, pitch_cmd)",
            limits.tilt_max
        )
        .range(0.0, 1.4)
        .display("deg"),
        param!(
            "vz_max",
            219,
            "m/s",
            "Largest climb or sink rate set point of the altitude loop",
            limits.vz_max
        )
        .at_least(0.0),
        param!(
            "v_xy_max",
            220,
            "m/s",
            "Largest horizontal speed set point of the position loop",
            limits.velocity_xy_max
        )
        .at_least(0.0),
        param!(
            "az_max",
            221,
            "m/s2",
            "Largest vertical acceleration command of the vz loop",
            limits.accel_z_max
        )
        .at_least(0.0),
        gain!(
            "Kp_roll",
            300,
            "N.m/rad",
            "Roll PID proportional gain (torque per rad)",
            roll.kp
        ),
        gain!("Ki_roll", 301, "N.m/(rad.s)", "Roll PID integral gain", roll.ki),
        gain!(
            "Kd_roll",
            302,
            "N.m.s/rad",
            "Roll PID derivative gain (on the measured rate)",
            roll.kd
        ),
        gain!(
            "Kp_pitch",
            303,
            "N.m/rad",
            "Pitch PID proportional gain (torque per rad)",
            pitch.kp
        ),
        gain!(
            "Ki_pitch",
            304,
            "N.m/(rad.s)",
            "Pitch PID integral gain",
            pitch.ki
        ),
        gain!(
            "Kd_pitch",
            305,
            "N.m.s/rad",
            "Pitch PID derivative gain (on the measured rate)",
            pitch.kd
        ),
        gain!(
            "Kp_yaw",
            306,
            "N.m/rad",
            "Yaw PID proportional gain (torque per rad)",
            yaw.kp
        ),
        gain!("Ki_yaw", 307, "N.m/(rad.s)", "Yaw PID integral gain", yaw.ki),
        gain!(
            "Kd_yaw",
            308,
            "N.m.s/rad",
            "Yaw PID derivative gain (on the measured rate)",
            yaw.kd
        ),
        gain!(
            "Kp_z",
            309,
            "1/s",
            "Altitude PID, eq. (32): vz set point per m of error",
            z.kp
        ),
        gain!("Ki_z", 310, "1/s2", "Altitude PID integral gain, eq. (32)", z.ki),
        gain!(
            "Kd_z",
            311,
            "1",
            "Altitude PID derivative gain on measured vz, eq. (32)",
            z.kd
        ),
        gain!(
            "Kp_vz",
            312,
            "1/s",
            "Vertical velocity PI, eq. (33): acceleration per m/s (not in the paper)",
            vz.kp
        ),
        gain!(
            "Ki_vz",
            313,
            "1/s2",
            "Vertical velocity PI integral gain, eq. (33) (not in the paper)",
            vz.ki
        ),
        gain!(
            "Kp_x",
            314,
            "1/s",
            "x position PID, eq. (34): vx set point per m (not in the paper)",
            x.kp
        ),
        gain!(
            "Ki_x",
            315,
            "1/s2",
            "x position PID integral gain, eq. (34) (not in the paper)",
            x.ki
        ),
        gain!(
            "Kd_x",
            316,
            "1",
            "x position PID derivative gain on measured vx, eq. (34) (not in the paper)",
            x.kd
        ),
        gain!(
            "Kp_y",
            317,
            "1/s",
            "y position PID, eq. (34): vy set point per m (not in the paper)",
            y.kp
        ),
        gain!(
            "Ki_y",
            318,
            "1/s2",
            "y position PID integral gain, eq. (34) (not in the paper)",
            y.ki
        ),
        gain!(
            "Kd_y",
            319,
            "1",
            "y position PID derivative gain on measured vy, eq. (34) (not in the paper)",
            y.kd
        ),
        gain!(
            "Kp_vx",
            320,
            "rad.s/m",
            "x velocity PD, eq. (35): tilt per m/s of error (Table 6)",
            vx.kp
        ),
        gain!(
            "Kd_vx",
            321,
            "rad.s2/m",
            "x velocity PD derivative gain, eq. (35) (Table 6)",
            vx.kd
        ),
        gain!(
            "Kp_vy",
            322,
            "rad.s/m",
            "y velocity PD, eq. (35): tilt per m/s of error (Table 6)",
            vy.kp
        ),
        gain!(
            "Kd_vy",
            323,
            "rad.s2/m",
            "y velocity PD derivative gain, eq. (35) (Table 6)",
            vy.kd
        ),
        gain!(
            "Ki_vx",
            324,
            "rad/m",
            "x velocity loop integral gain (not in the paper; 0: the paper's PD)",
            vx.ki
        ),
        gain!(
            "Ki_vy",
            325,
            "rad/m",
            "y velocity loop integral gain (not in the paper; 0: the paper's PD)",
            vy.ki
        ),
    ]
}

//! The hexacopter's variable table (names fixed by docs/interface.md).

use super::{Access, Causality, FmuModel, Variability, Variable};
use crate::simulator::Simulator;

/// The FMU's modelIdentifier: the name of its shared library.
pub const MODEL_IDENTIFIER: &str = "Hexacopter";

type S = Simulator;

fn variable(
    name: impl Into<std::borrow::Cow<'static, str>>,
    value_reference: u32,
    causality: Causality,
    variability: Variability,
    unit: &'static str,
    display_unit: Option<&'static str>,
    description: impl Into<std::borrow::Cow<'static, str>>,
    access: Access<S>,
) -> Variable<S> {
    Variable {
        name: name.into(),
        value_reference,
        description: description.into(),
        causality,
        variability,
        unit,
        display_unit,
        min: None,
        max: None,
        access,
    }
}

fn output(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    display: Option<&'static str>,
    description: &'static str,
    get: fn(&S) -> f64,
) -> Variable<S> {
    let access = Access::Real { get, set: None };
    variable(
        name,
        vr,
        Causality::Output,
        Variability::Continuous,
        unit,
        display,
        description,
        access,
    )
}

fn parameter(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    display: Option<&'static str>,
    description: &'static str,
    get: fn(&S) -> f64,
    set: fn(&mut S, f64),
) -> Variable<S> {
    let access = Access::Real { get, set: Some(set) };
    variable(
        name,
        vr,
        Causality::Parameter,
        Variability::Fixed,
        unit,
        display,
        description,
        access,
    )
}

/// Six variables `name[1]`..`name[6]`, one per motor, from per-index accessors.
macro_rules! per_motor {
    ($name:literal, $vr:expr, $causality:expr, $unit:literal, $display:expr, $desc:literal,
     |$s:ident, $i:ident| $get:expr, $set:expr) => {{
        macro_rules! at {
            ($k:literal) => {{
                const $i: usize = $k;
                variable(
                    format!("{}[{}]", $name, $k + 1),
                    $vr + $k as u32,
                    $causality,
                    Variability::Continuous,
                    $unit,
                    $display,
                    format!("{}, motor {}", $desc, $k + 1),
                    Access::Real {
                        get: |$s: &S| $get,
                        set: $set,
                    },
                )
            }};
        }
        [at!(0), at!(1), at!(2), at!(3), at!(4), at!(5)]
    }};
}

impl FmuModel for Simulator {
    fn variables() -> Vec<Variable<S>> {
        use Causality::*;
        // No `time` variable: FMI Library (libcosim's loader) rejects an
        // independent variable without a start value, which FMI 2.0 requires.
        let mut v = Vec::new();
        v.extend([
            output("x", 1, "m", None, "Position x, earth frame (z up)", |s| {
                s.state().position.x
            }),
            output("y", 2, "m", None, "Position y, earth frame (z up)", |s| {
                s.state().position.y
            }),
            output("z", 3, "m", None, "Altitude z, earth frame (z up)", |s| {
                s.state().position.z
            }),
            output("vx", 4, "m/s", None, "Velocity x, earth frame", |s| {
                s.state().velocity.x
            }),
            output("vy", 5, "m/s", None, "Velocity y, earth frame", |s| {
                s.state().velocity.y
            }),
            output("vz", 6, "m/s", None, "Velocity z, earth frame", |s| {
                s.state().velocity.z
            }),
            output(
                "q0",
                7,
                "1",
                None,
                "Attitude quaternion body->earth, scalar part",
                |s| s.state().attitude.w,
            ),
            output(
                "q1",
                8,
                "1",
                None,
                "Attitude quaternion body->earth, x part",
                |s| s.state().attitude.i,
            ),
            output(
                "q2",
                9,
                "1",
                None,
                "Attitude quaternion body->earth, y part",
                |s| s.state().attitude.j,
            ),
            output(
                "q3",
                10,
                "1",
                None,
                "Attitude quaternion body->earth, z part",
                |s| s.state().attitude.k,
            ),
            output("roll", 11, "rad", Some("deg"), "Roll angle, ZYX Euler", |s| {
                s.euler_angles().roll
            }),
            output("pitch", 12, "rad", Some("deg"), "Pitch angle, ZYX Euler", |s| {
                s.euler_angles().pitch
            }),
            output("yaw", 13, "rad", Some("deg"), "Yaw angle, ZYX Euler", |s| {
                s.euler_angles().yaw
            }),
            output("p", 14, "rad/s", Some("deg/s"), "Roll rate, body x", |s| {
                s.state().rates.x
            }),
            output("q", 15, "rad/s", Some("deg/s"), "Pitch rate, body y", |s| {
                s.state().rates.y
            }),
            output("r", 16, "rad/s", Some("deg/s"), "Yaw rate, body z", |s| {
                s.state().rates.z
            }),
        ]);
        v.extend(per_motor!(
            "motor_speed",
            17,
            Output,
            "rad/s",
            Some("rpm"),
            "Rotor speed applied (after clamping)",
            |s, I| s.plant().rotor_speeds()[I],
            None
        ));
        v.extend([
            output(
                "thrust",
                23,
                "N",
                None,
                "Total thrust along body z, eq. (17)",
                |s| s.plant().wrench().thrust,
            ),
            output(
                "torque_roll",
                24,
                "N.m",
                None,
                "Roll torque, body x, eq. (18)",
                |s| s.plant().wrench().torque.x,
            ),
            output(
                "torque_pitch",
                25,
                "N.m",
                None,
                "Pitch torque, body y, eq. (19)",
                |s| s.plant().wrench().torque.y,
            ),
            output(
                "torque_yaw",
                26,
                "N.m",
                None,
                "Yaw torque, body z, eq. (21)",
                |s| s.plant().wrench().torque.z,
            ),
        ]);
        v.extend(per_motor!(
            "motor_speed_cmd",
            100,
            Input,
            "rad/s",
            Some("rpm"),
            "Commanded rotor speed (control_mode 0), clamped to [0, motor_speed_max]",
            |s, I| s.inputs.motor_speed_cmd[I],
            Some(|s: &mut S, w| s.inputs.motor_speed_cmd[I] = w)
        ));
        v.extend([
            parameter(
                "mass",
                200,
                "kg",
                None,
                "Total mass m (Table 3)",
                |s| s.params.airframe.mass,
                |s, x| s.params.airframe.mass = x,
            ),
            parameter(
                "g",
                201,
                "m/s2",
                None,
                "Gravitational acceleration (paper's Table 3: 9.98)",
                |s| s.params.airframe.g,
                |s, x| s.params.airframe.g = x,
            ),
            parameter(
                "arm_length",
                202,
                "m",
                None,
                "Arm length l, centre to rotor hub",
                |s| s.params.airframe.arm_length,
                |s, x| s.params.airframe.arm_length = x,
            ),
            parameter(
                "C_T",
                203,
                "N.s2/rad2",
                Some("N/rpm2"),
                "Thrust coefficient, T_i = C_T w_i^2",
                |s| s.params.airframe.c_t,
                |s, x| s.params.airframe.c_t = x,
            ),
            parameter(
                "C_tau",
                204,
                "N.m.s2/rad2",
                Some("N.m/rpm2"),
                "Rotor drag torque coefficient",
                |s| s.params.airframe.c_tau,
                |s, x| s.params.airframe.c_tau = x,
            ),
            parameter(
                "Jxx",
                205,
                "kg.m2",
                None,
                "Moment of inertia about body x",
                |s| s.params.airframe.inertia[0],
                |s, x| s.params.airframe.inertia[0] = x,
            ),
            parameter(
                "Jyy",
                206,
                "kg.m2",
                None,
                "Moment of inertia about body y",
                |s| s.params.airframe.inertia[1],
                |s, x| s.params.airframe.inertia[1] = x,
            ),
            parameter(
                "Jzz",
                207,
                "kg.m2",
                None,
                "Moment of inertia about body z",
                |s| s.params.airframe.inertia[2],
                |s, x| s.params.airframe.inertia[2] = x,
            ),
            parameter(
                "J_r",
                208,
                "kg.m2",
                None,
                "Rotational inertia of one rotor",
                |s| s.params.airframe.rotor_inertia,
                |s, x| s.params.airframe.rotor_inertia = x,
            ),
            parameter(
                "motor_speed_max",
                209,
                "rad/s",
                Some("rpm"),
                "Rotor speed limit",
                |s| s.params.airframe.motor_speed_max,
                |s, x| s.params.airframe.motor_speed_max = x,
            ),
            parameter(
                "x0",
                210,
                "m",
                None,
                "Initial position x",
                |s| s.params.position0[0],
                |s, x| s.params.position0[0] = x,
            ),
            parameter(
                "y0",
                211,
                "m",
                None,
                "Initial position y",
                |s| s.params.position0[1],
                |s, x| s.params.position0[1] = x,
            ),
            parameter(
                "z0",
                212,
                "m",
                None,
                "Initial altitude z (>= 0 with ground contact)",
                |s| s.params.position0[2],
                |s, x| s.params.position0[2] = x,
            ),
            parameter(
                "roll0",
                213,
                "rad",
                Some("deg"),
                "Initial roll angle",
                |s| s.params.attitude0[0],
                |s, x| s.params.attitude0[0] = x,
            ),
            parameter(
                "pitch0",
                214,
                "rad",
                Some("deg"),
                "Initial pitch angle",
                |s| s.params.attitude0[1],
                |s, x| s.params.attitude0[1] = x,
            ),
            parameter(
                "yaw0",
                215,
                "rad",
                Some("deg"),
                "Initial yaw angle",
                |s| s.params.attitude0[2],
                |s, x| s.params.attitude0[2] = x,
            ),
            parameter(
                "integrator_max_step",
                216,
                "s",
                Some("ms"),
                "Largest internal RK4 step; steps are split into sub-steps no longer than this",
                |s| s.params.max_step,
                |s, x| s.params.max_step = x,
            ),
        ]);
        v.push(Variable {
            min: Some(0.0),
            max: Some(0.0),
            ..variable(
                "control_mode",
                0,
                Parameter,
                Variability::Fixed,
                "1",
                None,
                "0 = motor speeds in (motor_speed_cmd)",
                Access::Integer {
                    get: |s| s.params.control_mode,
                    set: Some(|s, m| s.params.control_mode = m),
                },
            )
        });
        v.push(variable(
            "ground_contact",
            0,
            Parameter,
            Variability::Fixed,
            "1",
            None,
            "Flat ground at z = 0 that the vehicle can rest on and lift off from",
            Access::Boolean {
                get: |s| s.params.ground_contact,
                set: Some(|s, b| s.params.ground_contact = b),
            },
        ));
        v
    }

    fn initialize(&mut self, start_time: f64) -> Result<Vec<String>, String> {
        Simulator::initialize(self, start_time)
            .map(|warnings| warnings.iter().map(ToString::to_string).collect())
            .map_err(|e| e.to_string())
    }

    fn step(&mut self, time: f64, h: f64) -> Result<(), String> {
        Simulator::step(self, time, h).map_err(|e| e.to_string())
    }

    fn time(&self) -> f64 {
        Simulator::time(self)
    }
}

//! The hexacopter's variable table. Its names are a contract with users, listed
//! in docs/interface.md, whose variable tables are generated from this one.

use crate::control::ControlMode;
use crate::fmus::parameters::{allocation_parameters, controller_parameters, set_point_inputs, Configured};
use crate::model::{ROTOR_COUNT, VEHICLE_STATE_COUNT};
use crate::simulator::{Simulator, EVENT_INDICATOR_COUNT, LINEARIZED_INPUT_COUNT, LINEARIZED_OUTPUT_COUNT};
use crate::variables::{FmuInfo, FmuModel, Notice, Slot, Variable};

/// The FMU's modelIdentifier: the name of its shared library.
pub const MODEL_IDENTIFIER: &str = "Hexacopter";

/// The shortest internal RK4 step (s) the FMU accepts.
pub const INTEGRATOR_STEP_MIN: f64 = 1e-6;

type S = Simulator;
type V = Variable<S>;

/// Six variables `name[1]`..`name[6]`, one per motor. `$i` names the 0-based
/// motor index inside the accessor expressions.
macro_rules! per_motor {
    ($constructor:ident, $name:literal, $vr:expr, $unit:literal, $desc:literal, |$s:ident, $i:ident| $get:expr
     $(, |$t:ident, $x:ident| $set:expr, |$u:ident, $r:ident| $slope:expr)?) => {{
        macro_rules! at {
            ($k:literal) => {{
                const $i: usize = $k;
                V::$constructor(
                    format!("{}[{}]", $name, $k + 1),
                    $vr + $k as u32,
                    $unit,
                    format!("{}, motor {}", $desc, $k + 1),
                    |$s: &S| $get,
                    $(|$t: &mut S, $x: f64| $set,)?
                )
                $(.with_slope(|$u: &mut S, $r: f64| $slope))?
                .display("rpm")
            }};
        }
        [at!(0), at!(1), at!(2), at!(3), at!(4), at!(5)]
    }};
}

/// A Real parameter stored at `params.$path`: `param!(name, vr, unit, description, path)`.
macro_rules! param {
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $($path:tt)+) => {
        V::parameter($name, $vr, $unit, $desc, |s| s.params.$($path)+, |s, x| s.params.$($path)+ = x)
    };
}

fn outputs() -> Vec<V> {
    let mut v = vec![
        V::output("x", 1, "m", "Position x, earth frame (z up)", |s| {
            s.state().position.x
        }),
        V::output("y", 2, "m", "Position y, earth frame (z up)", |s| {
            s.state().position.y
        }),
        V::output("z", 3, "m", "Altitude z, earth frame (z up)", |s| {
            s.state().position.z
        }),
        V::output("vx", 4, "m/s", "Velocity x, earth frame", |s| {
            s.state().velocity.x
        })
        .derivative_of("x"),
        V::output("vy", 5, "m/s", "Velocity y, earth frame", |s| {
            s.state().velocity.y
        })
        .derivative_of("y"),
        V::output("vz", 6, "m/s", "Velocity z, earth frame", |s| {
            s.state().velocity.z
        })
        .derivative_of("z"),
        V::output(
            "q0",
            7,
            "1",
            "Attitude quaternion body->earth, scalar part",
            |s| s.state().attitude.w,
        ),
        V::output("q1", 8, "1", "Attitude quaternion body->earth, x part", |s| {
            s.state().attitude.i
        }),
        V::output("q2", 9, "1", "Attitude quaternion body->earth, y part", |s| {
            s.state().attitude.j
        }),
        V::output("q3", 10, "1", "Attitude quaternion body->earth, z part", |s| {
            s.state().attitude.k
        }),
        V::output("roll", 11, "rad", "Roll angle, ZYX Euler", |s| {
            s.euler_angles().roll
        })
        .display("deg"),
        V::output("pitch", 12, "rad", "Pitch angle, ZYX Euler", |s| {
            s.euler_angles().pitch
        })
        .display("deg"),
        V::output("yaw", 13, "rad", "Yaw angle, ZYX Euler", |s| s.euler_angles().yaw).display("deg"),
        V::output("p", 14, "rad/s", "Roll rate, body x", |s| s.state().rates.x).display("deg/s"),
        V::output("q", 15, "rad/s", "Pitch rate, body y", |s| s.state().rates.y).display("deg/s"),
        V::output("r", 16, "rad/s", "Yaw rate, body z", |s| s.state().rates.z).display("deg/s"),
    ];
    v.extend(per_motor!(
        output,
        "motor_speed",
        17,
        "rad/s",
        "Rotor speed applied (after clamping)",
        |s, I| { s.plant().rotor_speeds()[I] }
    ));
    v.extend([
        V::output("thrust", 23, "N", "Total thrust along body z, eq. (17)", |s| {
            s.plant().wrench().thrust
        }),
        V::output(
            "torque_roll",
            24,
            "N.m",
            "Roll torque about body x, eq. (18)",
            |s| s.plant().wrench().torque.x,
        ),
        V::output(
            "torque_pitch",
            25,
            "N.m",
            "Pitch torque about body y, eq. (19)",
            |s| s.plant().wrench().torque.y,
        ),
        V::output(
            "torque_yaw",
            26,
            "N.m",
            "Yaw torque about body z, eq. (21)",
            |s| s.plant().wrench().torque.z,
        ),
        V::output(
            "thrust_cmd",
            27,
            "N",
            "Thrust the controller asks for, before allocation (modes 1, 2)",
            |s| s.control().wrench.thrust,
        ),
        V::output(
            "torque_roll_cmd",
            28,
            "N.m",
            "Roll torque the controller asks for (modes 1, 2)",
            |s| s.control().wrench.torque.x,
        ),
        V::output(
            "torque_pitch_cmd",
            29,
            "N.m",
            "Pitch torque the controller asks for (modes 1, 2)",
            |s| s.control().wrench.torque.y,
        ),
        V::output(
            "torque_yaw_cmd",
            30,
            "N.m",
            "Yaw torque the controller asks for (modes 1, 2)",
            |s| s.control().wrench.torque.z,
        ),
        V::output(
            "roll_cmd",
            31,
            "rad",
            "Roll set point used, after the tilt limit (modes 1, 2)",
            |s| s.control().attitude_ref.roll,
        )
        .display("deg"),
        V::output(
            "pitch_cmd",
            32,
            "rad",
            "Pitch set point used, after the tilt limit (modes 1, 2)",
            |s| s.control().attitude_ref.pitch,
        )
        .display("deg"),
        V::output("yaw_cmd", 33, "rad", "Yaw set point used (modes 1, 2)", |s| {
            s.control().attitude_ref.yaw
        })
        .display("deg"),
        V::output(
            "vx_cmd",
            34,
            "m/s",
            "Velocity x set point of the position loop (mode 2)",
            |s| s.control().velocity_ref.x,
        ),
        V::output(
            "vy_cmd",
            35,
            "m/s",
            "Velocity y set point of the position loop (mode 2)",
            |s| s.control().velocity_ref.y,
        ),
        V::output(
            "vz_cmd",
            36,
            "m/s",
            "Velocity z set point of the altitude loop (modes 1, 2)",
            |s| s.control().velocity_ref.z,
        ),
        V::output("x_error", 37, "m", "Tracking error x_ref - x", |s| {
            s.inputs.x - s.state().position.x
        }),
        V::output("y_error", 38, "m", "Tracking error y_ref - y", |s| {
            s.inputs.y - s.state().position.y
        }),
        V::output("z_error", 39, "m", "Tracking error z_ref - z", |s| {
            s.inputs.z - s.state().position.z
        }),
    ]);
    v.extend(imu_outputs());
    v.extend(sensor_outputs());
    v.push(V::output(
        "airspeed",
        66,
        "m/s",
        "Speed of the air relative to the vehicle, |v - wind|",
        |s| s.airspeed(),
    ));
    v
}

/// The IMU's readings, body frame, held between its samples.
fn imu_outputs() -> Vec<V> {
    macro_rules! imu {
        ($name:literal, $vr:expr, $unit:literal, $desc:literal, $sensor:ident, $axis:ident) => {
            V::output($name, $vr, $unit, $desc, |s| s.imu_reading().$sensor.$axis).discrete()
        };
    }
    vec![
        imu!(
            "accel_x",
            60,
            "m/s2",
            "Accelerometer: specific force along body x (IMU sample)",
            accel,
            x
        ),
        imu!(
            "accel_y",
            61,
            "m/s2",
            "Accelerometer: specific force along body y (IMU sample)",
            accel,
            y
        ),
        imu!(
            "accel_z",
            62,
            "m/s2",
            "Accelerometer: specific force along body z, +g at rest (IMU sample)",
            accel,
            z
        ),
        imu!(
            "gyro_x",
            63,
            "rad/s",
            "Gyroscope: rate about body x (IMU sample)",
            gyro,
            x
        )
        .display("deg/s"),
        imu!(
            "gyro_y",
            64,
            "rad/s",
            "Gyroscope: rate about body y (IMU sample)",
            gyro,
            y
        )
        .display("deg/s"),
        imu!(
            "gyro_z",
            65,
            "rad/s",
            "Gyroscope: rate about body z (IMU sample)",
            gyro,
            z
        )
        .display("deg/s"),
    ]
}

/// The GPS's, barometer's and magnetometer's readings and the times of their
/// samples, held between samples.
fn sensor_outputs() -> Vec<V> {
    use crate::simulator::Sensor;
    /// The outputs of a vector's components (`name offset axis`, the
    /// offset added to the value reference `$vr`).
    macro_rules! axes {
        ([$($name:literal $k:literal $axis:ident),+], $vr:expr, $unit:literal, $what:literal, $frame:expr,
         |$s:ident| $v:expr) => {
            [$(V::output(
                $name,
                $vr + $k,
                $unit,
                format!("{} {}, {}", $what, stringify!($axis), $frame),
                |$s: &S| $v.$axis,
            )),+]
        };
    }
    let mut v: Vec<V> = Vec::new();
    let gps = "earth frame, z up (GPS sample)";
    v.extend(
        axes! {["gps_x" 0 x, "gps_y" 1 y, "gps_z" 2 z], 82, "m", "GPS: position", gps,
        |s| s.gps_reading().position},
    );
    v.extend(
        axes! {["gps_vx" 0 x, "gps_vy" 1 y, "gps_vz" 2 z], 85, "m/s", "GPS: velocity", gps,
        |s| s.gps_reading().velocity},
    );
    /// The time of a sensor's latest sample.
    macro_rules! sample_time {
        ($name:literal, $vr:expr, $sensor:ident, $desc:literal) => {
            V::output($name, $vr, "s", $desc, |s| s.sample_time(Sensor::$sensor))
        };
    }
    v.push(sample_time!(
        "gps_sample_time",
        88,
        Gps,
        "Time of the GPS's latest sample (held through an outage, gps_available < 0.5)"
    ));
    v.extend([
        V::output(
            "baro_altitude",
            89,
            "m",
            "Barometer: altitude above the ground (z = 0) from the ISA pressure it measures (barometer sample)",
            |s| s.baro_altitude(),
        ),
        sample_time!("baro_sample_time", 90, Barometer, "Time of the barometer's latest sample"),
    ]);
    let mag = axes! {["mag_x" 0 x, "mag_y" 1 y, "mag_z" 2 z], 91, "T", "Magnetometer: field",
    "body frame (magnetometer sample)", |s| s.mag_reading()};
    v.extend(mag.map(|v| v.display("uT")));
    v.push(sample_time!(
        "mag_sample_time",
        94,
        Magnetometer,
        "Time of the magnetometer's latest sample"
    ));
    v.into_iter().map(V::discrete).collect()
}

/// The rotor speeds as continuous states (Model Exchange) and their derivatives.
fn motor_states() -> Vec<V> {
    let mut v: Vec<V> = per_motor!(
        local,
        "motor_state",
        70,
        "rad/s",
        "Rotor speed as a continuous state: motor_speed with motor dynamics on, inert (derivative 0) without",
        |s, I| s.plant().vehicle_state().rotors[I]
    )
    .into();
    macro_rules! der_motor {
        ($k:literal) => {
            V::local(
                concat!("der(motor_state[", $k, "])"),
                75 + $k,
                "rad/s2",
                concat!("Rotor acceleration, motor ", $k, " (first-order motor lag)"),
                |s| s.current_derivatives()[12 + $k],
            )
            .derivative_of(concat!("motor_state[", $k, "]"))
        };
    }
    v.extend([
        der_motor!(1),
        der_motor!(2),
        der_motor!(3),
        der_motor!(4),
        der_motor!(5),
        der_motor!(6),
    ]);
    v
}

/// The motors' electrics, all 0 with an ideal supply (`motor_kv = 0`).
fn electrics_outputs() -> Vec<V> {
    macro_rules! current {
        ($k:literal) => {
            V::output(
                concat!("motor_current[", $k, "]"),
                129 + $k,
                "A",
                concat!(
                    "Current of motor ",
                    $k,
                    ": its shaft torque (drag torque and the rotor's acceleration) times K_v, plus the no-load \
                     current; 0 with an ideal supply"
                ),
                |s| s.plant().motor_draws()[$k - 1].current,
            )
        };
    }
    let mut v = vec![
        current!(1),
        current!(2),
        current!(3),
        current!(4),
        current!(5),
        current!(6),
    ];
    v.extend([
        V::output(
            "bus_current",
            136,
            "A",
            "Current the bus delivers to the ESCs: electrical_power / bus_voltage; 0 with an ideal supply",
            |s| s.plant().bus_current(),
        ),
        V::output(
            "electrical_power",
            137,
            "W",
            "Power the bus delivers to the ESCs: the motors' V I over esc_efficiency; 0 with an ideal supply",
            |s| s.plant().electrical_power(),
        ),
        V::output(
            "motor_voltage_limited",
            138,
            "1",
            "1 while the bus voltage limits some rotor (its speed or its acceleration below what is asked), else 0",
            |s| f64::from(u8::from(s.plant().is_voltage_limited())),
        ),
        V::output(
            "thrust_available",
            139,
            "N",
            "Thrust of every rotor at its top speed (motor_speed_max, or less where the bus voltage cannot reach \
             it), times its health",
            |s| s.plant().thrust_available(),
        ),
    ]);
    v
}

/// The Model Exchange event indicator as a variable, which FMI 3.0's
/// `ModelStructure` refers to (FMI 2.0 only counts it).
fn event_indicators() -> Vec<V> {
    vec![V::local(
        "ground_event_indicator",
        50,
        "1",
        "Event indicator of the ground contact (Model Exchange): z in m while flying (touchdown when it \
         crosses 0 downward), the weight minus the vertical thrust in N while the ground holds the vehicle \
         (lift-off when it crosses 0), 1 without ground_contact; of mixed units, hence unit 1",
        |s| s.current_event_indicators()[0],
    )
    .event_indicator()]
}

/// The derivatives of the states that are not themselves states (Model
/// Exchange): accelerations, quaternion rates, angular accelerations.
fn state_derivatives() -> Vec<V> {
    macro_rules! der {
        ($name:literal, $vr:expr, $state:literal, $unit:literal, $desc:literal, $k:expr) => {
            V::local($name, $vr, $unit, $desc, |s| s.current_derivatives()[$k]).derivative_of($state)
        };
    }
    vec![
        der!("der(vx)", 40, "vx", "m/s2", "Acceleration x, earth frame", 3),
        der!("der(vy)", 41, "vy", "m/s2", "Acceleration y, earth frame", 4),
        der!("der(vz)", 42, "vz", "m/s2", "Acceleration z, earth frame", 5),
        der!("der(q0)", 43, "q0", "1/s", "Quaternion rate, eq. (12)", 6),
        der!("der(q1)", 44, "q1", "1/s", "Quaternion rate, eq. (12)", 7),
        der!("der(q2)", 45, "q2", "1/s", "Quaternion rate, eq. (12)", 8),
        der!("der(q3)", 46, "q3", "1/s", "Quaternion rate, eq. (12)", 9),
        der!(
            "der(p)",
            47,
            "p",
            "rad/s2",
            "Angular acceleration about body x",
            10
        ),
        der!(
            "der(q)",
            48,
            "q",
            "rad/s2",
            "Angular acceleration about body y",
            11
        ),
        der!(
            "der(r)",
            49,
            "r",
            "rad/s2",
            "Angular acceleration about body z",
            12
        ),
    ]
}

fn inputs() -> Vec<V> {
    let mut v: Vec<V> = per_motor!(
        input,
        "motor_speed_cmd",
        100,
        "rad/s",
        "Commanded rotor speed (control_mode 0), clamped to [0, motor_speed_max]",
        |s, I| s.inputs.motor_speeds[I],
        |s, w| s.inputs.motor_speeds[I] = w,
        |s, rate| s.input_slopes.motor_speeds[I] = rate
    )
    .into();
    v.extend(surroundings());
    // The set points ramp over a step with fmi2SetRealInputDerivatives.
    let slopes: [fn(&mut Simulator, f64); 6] = [
        |s, rate| s.input_slopes.roll = rate,
        |s, rate| s.input_slopes.pitch = rate,
        |s, rate| s.input_slopes.yaw = rate,
        |s, rate| s.input_slopes.x = rate,
        |s, rate| s.input_slopes.y = rate,
        |s, rate| s.input_slopes.z = rate,
    ];
    v.extend(
        set_point_inputs()
            .into_iter()
            .zip(slopes)
            .map(|(v, slope)| v.with_slope(slope)),
    );
    v
}

/// An input of the plant's surroundings, `surroundings.$field.$axis`.
macro_rules! surrounding {
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $field:ident . $axis:ident) => {
        V::input(
            $name,
            $vr,
            $unit,
            $desc,
            |s| s.surroundings.$field.$axis,
            |s, x| s.surroundings.$field.$axis = x,
        )
    };
}

fn surroundings() -> Vec<V> {
    let mut v = vec![
        surrounding!(
            "wind_x",
            112,
            "m/s",
            "Wind velocity x, earth frame (acts only through drag)",
            wind.x
        ),
        surrounding!(
            "wind_y",
            113,
            "m/s",
            "Wind velocity y, earth frame (acts only through drag)",
            wind.y
        ),
        surrounding!(
            "wind_z",
            114,
            "m/s",
            "Wind velocity z (up), earth frame (acts only through drag)",
            wind.z
        ),
        surrounding!(
            "force_ext_x",
            115,
            "N",
            "External force x at the centre of gravity, earth frame",
            force.x
        ),
        surrounding!(
            "force_ext_y",
            116,
            "N",
            "External force y at the centre of gravity, earth frame",
            force.y
        ),
        surrounding!(
            "force_ext_z",
            117,
            "N",
            "External force z (up) at the centre of gravity, earth frame",
            force.z
        ),
        surrounding!(
            "torque_ext_x",
            118,
            "N.m",
            "External torque about body x",
            torque.x
        ),
        surrounding!(
            "torque_ext_y",
            119,
            "N.m",
            "External torque about body y",
            torque.y
        ),
        surrounding!(
            "torque_ext_z",
            120,
            "N.m",
            "External torque about body z",
            torque.z
        ),
    ];
    macro_rules! health {
        ($k:literal) => {
            V::input(
                concat!("rotor_health[", $k, "]"),
                120 + $k,
                "1",
                concat!(
                    "Health of rotor ",
                    $k,
                    ": fraction of its propeller left, scaling its thrust, drag torque, H-force and the \
                     propeller's share of its angular momentum (1 intact, 0 propeller lost, motor turning)"
                ),
                |s| s.surroundings.health[$k - 1],
                |s, x| s.surroundings.health[$k - 1] = x,
            )
            .range(0.0, 1.0)
        };
    }
    v.extend([
        health!(1),
        health!(2),
        health!(3),
        health!(4),
        health!(5),
        health!(6),
    ]);
    v.push(
        V::input(
            "bus_voltage",
            128,
            "V",
            "Voltage of the bus that feeds the ESCs (a battery's terminal voltage); acts only with motor_kv > 0",
            |s| s.surroundings.bus_voltage,
            |s, x| s.surroundings.bus_voltage = x,
        )
        .at_least(0.0),
    );
    v.push(
        V::input(
            "gps_available",
            127,
            "1",
            "GPS fix: 1 a fix, 0 an outage (below 0.5 the GPS takes no samples and its outputs hold)",
            |s| s.gps_available(),
            |s, x| s.set_gps_available(x),
        )
        .range(0.0, 1.0),
    );
    v
}

fn airframe_parameters() -> Vec<V> {
    vec![
        param!(
            "Jxx",
            205,
            "kg.m2",
            "Moment of inertia about body x",
            airframe.inertia[0]
        ),
        param!(
            "Jyy",
            206,
            "kg.m2",
            "Moment of inertia about body y",
            airframe.inertia[1]
        ),
        param!(
            "Jzz",
            207,
            "kg.m2",
            "Moment of inertia about body z",
            airframe.inertia[2]
        ),
        param!(
            "J_r",
            208,
            "kg.m2",
            "Rotational inertia of one rotor with its propeller",
            airframe.rotor_inertia
        ),
        param!(
            "J_r_motor_fraction",
            242,
            "1",
            "Fraction of J_r in the motor's own spinning parts (bell, magnets, shaft), which keep turning when the \
             propeller is lost (0: all of J_r is the propeller's)",
            airframe.motor_inertia_fraction
        )
        .range(0.0, 1.0),
        param!(
            "motor_time_constant_up",
            222,
            "s",
            "Motor lag time constant while spinning up (0 with motor_time_constant_down = 0: no motor dynamics)",
            airframe.motor_time_constant.up
        )
        .at_least(0.0)
        .display("ms"),
        param!(
            "motor_time_constant_down",
            223,
            "s",
            "Motor lag time constant while spinning down (0 with motor_time_constant_up = 0: no motor dynamics)",
            airframe.motor_time_constant.down
        )
        .at_least(0.0)
        .display("ms"),
        param!("Cd_x", 224, "N.s2/m2", "Quadratic body drag along body x, F = -|v_a| Cd v_a", airframe.body_drag[0])
            .at_least(0.0),
        param!("Cd_y", 225, "N.s2/m2", "Quadratic body drag along body y", airframe.body_drag[1]).at_least(0.0),
        param!("Cd_z", 226, "N.s2/m2", "Quadratic body drag along body z", airframe.body_drag[2]).at_least(0.0),
        param!(
            "rotor_drag_coefficient",
            227,
            "kg/rad",
            "Rotor drag (H-force) k_d: F_i = -k_d w_i times the in-plane air velocity at hub i",
            airframe.rotor_drag
        )
        .at_least(0.0),
        param!(
            "motor_kv",
            259,
            "rad/(s.V)",
            "Motor speed constant K_v (torque constant 1/K_v); 0: an ideal supply, no motor electrics",
            airframe.motor_electrics.kv
        )
        .at_least(0.0)
        .display("rpm/V"),
        param!(
            "motor_resistance",
            260,
            "Ohm",
            "Motor winding resistance R (with the ESC's on-resistance)",
            airframe.motor_electrics.resistance
        )
        .at_least(0.0)
        .display("mOhm"),
        param!(
            "motor_no_load_current",
            261,
            "A",
            "Motor no-load current I_0",
            airframe.motor_electrics.no_load_current
        )
        .at_least(0.0),
        param!(
            "esc_efficiency",
            262,
            "1",
            "ESC efficiency: the bus delivers the motors' power over it",
            airframe.motor_electrics.esc_efficiency
        )
        .range(1e-3, 1.0),
        param!(
            "esc_current_max",
            263,
            "A",
            "Most current an ESC gives its motor (it lowers the voltage to hold it); 0: no limit",
            airframe.motor_electrics.esc_current_max
        )
        .at_least(0.0),
    ]
}

fn initial_pose_and_solver() -> Vec<V> {
    vec![
        param!("x0", 210, "m", "Initial position x", position0[0]),
        param!("y0", 211, "m", "Initial position y", position0[1]),
        param!(
            "z0",
            212,
            "m",
            "Initial altitude z (>= 0 with ground contact)",
            position0[2]
        ),
        param!("roll0", 213, "rad", "Initial roll angle", attitude0[0]).display("deg"),
        param!("pitch0", 214, "rad", "Initial pitch angle", attitude0[1]).display("deg"),
        param!("yaw0", 215, "rad", "Initial yaw angle", attitude0[2]).display("deg"),
        param!("vx0", 228, "m/s", "Initial velocity x, earth frame", velocity0[0]),
        param!("vy0", 229, "m/s", "Initial velocity y, earth frame", velocity0[1]),
        param!(
            "vz0",
            230,
            "m/s",
            "Initial velocity z (up), earth frame",
            velocity0[2]
        ),
        param!("p_start", 231, "rad/s", "Initial roll rate p, body x", rates0[0]).display("deg/s"),
        param!("q_start", 232, "rad/s", "Initial pitch rate q, body y", rates0[1]).display("deg/s"),
        param!("r_start", 233, "rad/s", "Initial yaw rate r, body z", rates0[2]).display("deg/s"),
        param!(
            "motor_speed0",
            234,
            "rad/s",
            "Initial speed of every rotor, with motor dynamics on (clamped to motor_speed_max)",
            motor_speed0
        )
        .at_least(0.0)
        .display("rpm"),
        param!(
            "integrator_max_step",
            216,
            "s",
            "Largest internal RK4 step; communication steps are split into sub-steps no longer than this",
            max_step
        )
        .range(INTEGRATOR_STEP_MIN, 0.1)
        .display("ms"),
        V::boolean_parameter(
            "ground_contact",
            0,
            "Flat ground at z = 0 that the vehicle rests on and lifts off from",
            |s| s.params.ground_contact,
            |s, b| s.params.ground_contact = b,
        ),
    ]
}

fn imu_parameters() -> Vec<V> {
    vec![
        param!(
            "imu_period",
            235,
            "s",
            "IMU sample period; 0: sampled at every communication point (Co-Simulation) or event (Model Exchange)",
            imu.period
        )
        .range(0.0, 1.0)
        .display("ms"),
        param!(
            "accel_noise_density",
            236,
            "m/(s2.Hz0.5)",
            "Accelerometer white-noise density N (sample sigma N / sqrt(imu_period))",
            imu.accel.density
        )
        .at_least(0.0),
        param!(
            "gyro_noise_density",
            237,
            "rad/(s.Hz0.5)",
            "Gyroscope white-noise density N (sample sigma N / sqrt(imu_period))",
            imu.gyro.density
        )
        .at_least(0.0),
        param!(
            "accel_bias_random_walk",
            238,
            "m/(s3.Hz0.5)",
            "Accelerometer bias random walk B: the bias variance grows as B^2 t",
            imu.accel.bias_random_walk
        )
        .at_least(0.0),
        param!(
            "gyro_bias_random_walk",
            239,
            "rad/(s2.Hz0.5)",
            "Gyroscope bias random walk B: the bias variance grows as B^2 t",
            imu.gyro.bias_random_walk
        )
        .at_least(0.0),
        param!(
            "accel_turn_on_bias",
            240,
            "m/s2",
            "Standard deviation of the accelerometer's constant turn-on bias, drawn per axis at initialization",
            imu.accel.turn_on_bias
        )
        .at_least(0.0),
        param!(
            "gyro_turn_on_bias",
            241,
            "rad/s",
            "Standard deviation of the gyroscope's constant turn-on bias, drawn per axis at initialization",
            imu.gyro.turn_on_bias
        )
        .at_least(0.0),
        V::integer_parameter(
            "seed",
            1,
            "Seed of the sensors' noise (IMU, GPS, barometer, magnetometer, each a stream of its own): the same \
             seed gives the same noise, bit for bit",
            |s| s.params.imu.seed as u32 as i32,
            |s, k| s.params.imu.seed = k as u32 as u64,
        ),
    ]
}

fn gps_parameters() -> Vec<V> {
    vec![
        param!(
            "gps_period",
            243,
            "s",
            "GPS sample period; 0: sampled at every communication point (Co-Simulation) or event (Model Exchange)",
            gps.period
        )
        .range(0.0, 10.0)
        .display("ms"),
        param!(
            "gps_position_noise_horizontal",
            244,
            "m",
            "GPS white position noise on x and y: standard deviation of each sample",
            gps.position_noise_horizontal
        )
        .at_least(0.0),
        param!(
            "gps_position_noise_vertical",
            245,
            "m",
            "GPS white position noise on z: standard deviation of each sample",
            gps.position_noise_vertical
        )
        .at_least(0.0),
        param!(
            "gps_velocity_noise_horizontal",
            246,
            "m/s",
            "GPS white velocity noise on vx and vy: standard deviation of each sample",
            gps.velocity_noise_horizontal
        )
        .at_least(0.0),
        param!(
            "gps_velocity_noise_vertical",
            247,
            "m/s",
            "GPS white velocity noise on vz: standard deviation of each sample",
            gps.velocity_noise_vertical
        )
        .at_least(0.0),
        param!(
            "gps_bias_std",
            248,
            "m",
            "Stationary standard deviation of the GPS's slowly varying position error (first-order Gauss-Markov), \
             each axis",
            gps.bias_std
        )
        .at_least(0.0),
        param!(
            "gps_bias_correlation_time",
            249,
            "s",
            "Correlation time of the GPS's position error: its autocorrelation at a lag s is exp(-s / this)",
            gps.bias_correlation_time
        )
        .at_least(0.0),
    ]
}

fn baro_and_mag_parameters() -> Vec<V> {
    vec![
        param!(
            "baro_period",
            250,
            "s",
            "Barometer sample period; 0: sampled at every communication point (Co-Simulation) or event (Model \
             Exchange)",
            barometer.period
        )
        .range(0.0, 1.0)
        .display("ms"),
        param!(
            "baro_noise",
            251,
            "Pa",
            "Barometer white pressure noise: standard deviation of each sample",
            barometer.noise
        )
        .at_least(0.0),
        param!(
            "baro_bias_random_walk",
            252,
            "Pa/(s.Hz0.5)",
            "Barometer pressure bias random walk B: the bias variance grows as B^2 t",
            barometer.bias_random_walk
        )
        .at_least(0.0),
        param!(
            "baro_ground_altitude",
            253,
            "m",
            "Altitude of the ground (z = 0) above mean sea level, where the barometer's ISA pressure is taken",
            barometer.ground_altitude
        ),
        param!(
            "mag_period",
            254,
            "s",
            "Magnetometer sample period; 0: sampled at every communication point (Co-Simulation) or event (Model \
             Exchange)",
            magnetometer.period
        )
        .range(0.0, 1.0)
        .display("ms"),
        param!(
            "mag_noise",
            255,
            "T",
            "Magnetometer white noise: standard deviation of each sample, each axis",
            magnetometer.noise
        )
        .at_least(0.0)
        .display("uT"),
        param!(
            "mag_field_x",
            256,
            "T",
            "Earth's magnetic field x (north), earth frame (default: WMM2025 at Zurich)",
            magnetometer.field[0]
        )
        .display("uT"),
        param!(
            "mag_field_y",
            257,
            "T",
            "Earth's magnetic field y (west), earth frame (default: WMM2025 at Zurich)",
            magnetometer.field[1]
        )
        .display("uT"),
        param!(
            "mag_field_z",
            258,
            "T",
            "Earth's magnetic field z (up), earth frame (default: WMM2025 at Zurich)",
            magnetometer.field[2]
        )
        .display("uT"),
    ]
}

/// The continuous states by name, in the order of `VehicleState::to_array`.
const STATES: [&str; VEHICLE_STATE_COUNT] = [
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "q0",
    "q1",
    "q2",
    "q3",
    "p",
    "q",
    "r",
    "motor_state[1]",
    "motor_state[2]",
    "motor_state[3]",
    "motor_state[4]",
    "motor_state[5]",
    "motor_state[6]",
];

/// The linearized inputs besides the rotor commands, in the order of
/// `Simulator::directional_derivative`.
const LINEARIZED_SURROUNDINGS: [&str; 15] = [
    "wind_x",
    "wind_y",
    "wind_z",
    "force_ext_x",
    "force_ext_y",
    "force_ext_z",
    "torque_ext_x",
    "torque_ext_y",
    "torque_ext_z",
    "rotor_health[1]",
    "rotor_health[2]",
    "rotor_health[3]",
    "rotor_health[4]",
    "rotor_health[5]",
    "rotor_health[6]",
];

/// The linearized outputs by name, in the order of `Simulator::directional_derivative`.
const LINEARIZED_OUTPUTS: [&str; 7] = [
    "roll",
    "pitch",
    "yaw",
    "thrust",
    "torque_roll",
    "torque_pitch",
    "torque_yaw",
];

/// The names of the six rotor speed commands, rotor 1 first.
pub const ROTOR_COMMANDS: [&str; ROTOR_COUNT] = [
    "motor_speed_cmd[1]",
    "motor_speed_cmd[2]",
    "motor_speed_cmd[3]",
    "motor_speed_cmd[4]",
    "motor_speed_cmd[5]",
    "motor_speed_cmd[6]",
];

const ROTOR_HEALTH: [&str; ROTOR_COUNT] = [
    "rotor_health[1]",
    "rotor_health[2]",
    "rotor_health[3]",
    "rotor_health[4]",
    "rotor_health[5]",
    "rotor_health[6]",
];

/// The inputs the electrics outputs depend on directly.
const ELECTRICS_INPUTS: [&str; 2 * ROTOR_COUNT + 1] = [
    "motor_speed_cmd[1]",
    "motor_speed_cmd[2]",
    "motor_speed_cmd[3]",
    "motor_speed_cmd[4]",
    "motor_speed_cmd[5]",
    "motor_speed_cmd[6]",
    "rotor_health[1]",
    "rotor_health[2]",
    "rotor_health[3]",
    "rotor_health[4]",
    "rotor_health[5]",
    "rotor_health[6]",
    "bus_voltage",
];

/// The inputs each output depends on directly (at the same instant, not
/// through a state). In mode 0 without motor dynamics the rotors run at their
/// command at once, so the wrench and the applied speeds follow the commands
/// (and the health) algebraically; the tracking errors follow the set
/// points, the airspeed the wind. Every other output is a function of the
/// states or is sampled: a master may feed the vehicle's state back into its
/// commands without an algebraic loop.
fn feedthrough_of(name: &str) -> Vec<&'static str> {
    match name {
        "thrust" | "torque_roll" | "torque_pitch" | "torque_yaw" => {
            ROTOR_COMMANDS.iter().chain(&ROTOR_HEALTH).copied().collect()
        }
        "x_error" => vec!["x_ref"],
        "y_error" => vec!["y_ref"],
        "z_error" => vec!["z_ref"],
        "airspeed" => vec!["wind_x", "wind_y", "wind_z"],
        // The rotors' speeds (without lag) and rates follow the commands,
        // their loads the health, the bus current the bus voltage.
        "bus_current" | "electrical_power" | "motor_voltage_limited" | "thrust_available" => {
            ELECTRICS_INPUTS.to_vec()
        }
        _ if name.starts_with("motor_current[") => ELECTRICS_INPUTS.to_vec(),
        _ => ROTOR_COMMANDS
            .iter()
            .position(|c| name.strip_prefix("motor_speed") == c.strip_prefix("motor_speed_cmd"))
            .map_or_else(Vec::new, |i| vec![ROTOR_COMMANDS[i]]),
    }
}

/// Each variable's place in the linearization, found by its name.
fn slot_of(name: &str) -> Option<Slot> {
    let motor = |prefix: &str| {
        let index = name
            .strip_prefix(prefix)?
            .strip_suffix(']')?
            .parse::<usize>()
            .ok()?;
        (1..=ROTOR_COUNT).contains(&index).then(|| index - 1)
    };
    if let Some(k) = STATES.iter().position(|s| *s == name) {
        return Some(Slot::State(k));
    }
    if let Some(k) = STATES
        .iter()
        .position(|s| name.strip_prefix("der(").and_then(|n| n.strip_suffix(')')) == Some(s))
    {
        return Some(Slot::Derivative(k));
    }
    if let Some(k) = LINEARIZED_OUTPUTS.iter().position(|s| *s == name) {
        return Some(Slot::Output(k));
    }
    if name == "airspeed" {
        return Some(Slot::Output(LINEARIZED_OUTPUTS.len() + ROTOR_COUNT));
    }
    if let Some(k) = LINEARIZED_SURROUNDINGS.iter().position(|s| *s == name) {
        return Some(Slot::Input(ROTOR_COUNT + k));
    }
    motor("motor_speed[")
        .map(|i| Slot::Output(LINEARIZED_OUTPUTS.len() + i))
        .or_else(|| motor("motor_speed_cmd[").map(Slot::Input))
}

impl Configured for Simulator {
    fn params(&self) -> &crate::simulator::Parameters {
        &self.params
    }

    fn params_mut(&mut self) -> &mut crate::simulator::Parameters {
        &mut self.params
    }

    fn set_gains(&mut self, change: impl FnOnce(&mut crate::control::Gains)) {
        Simulator::set_gains(self, change)
    }

    fn setpoints(&self) -> &crate::control::Setpoints {
        &self.inputs
    }

    fn setpoints_mut(&mut self) -> &mut crate::control::Setpoints {
        &mut self.inputs
    }
}

impl FmuModel for Simulator {
    const INFO: FmuInfo = super::INFO;

    fn variables() -> Vec<V> {
        [
            vec![V::time(0)],
            outputs(),
            state_derivatives(),
            motor_states(),
            electrics_outputs(),
            event_indicators(),
            inputs(),
            allocation_parameters(),
            airframe_parameters(),
            initial_pose_and_solver(),
            imu_parameters(),
            gps_parameters(),
            baro_and_mag_parameters(),
            controller_parameters(
                ControlMode::MotorSpeeds,
                "0 = motor speeds in (motor_speed_cmd), 1 = attitude + altitude set points (roll_ref, pitch_ref, \
                 yaw_ref, z_ref; paper 4.1), 2 = position set points (x_ref, y_ref, z_ref, yaw_ref; paper 4.2)",
            ),
        ]
        .into_iter()
        .flatten()
        .map(|v| Variable {
            slot: slot_of(&v.name),
            feedthrough: if v.causality == crate::variables::Causality::Output {
                feedthrough_of(&v.name)
            } else {
                Vec::new()
            },
            ..v
        })
        .collect()
    }

    fn initialize(&mut self, start_time: f64) -> Result<Vec<Notice>, String> {
        let warnings = Simulator::initialize(self, start_time).map_err(|e| e.to_string())?;
        Ok(warnings.iter().map(Notice::of).collect())
    }

    fn step(&mut self, time: f64, h: f64) -> Result<(), String> {
        Simulator::step(self, time, h).map_err(|e| e.to_string())
    }

    fn time(&self) -> f64 {
        Simulator::time(self)
    }

    const STATE_COUNT: usize = VEHICLE_STATE_COUNT;
    const EVENT_INDICATOR_COUNT: usize = EVENT_INDICATOR_COUNT;

    fn set_time(&mut self, time: f64) {
        Simulator::set_time(self, time)
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&Simulator::continuous_states(self));
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        let x: &[f64; VEHICLE_STATE_COUNT] = x.try_into().expect("the boundary checks the length");
        Simulator::set_continuous_states(self, x).map_err(|e| e.to_string())
    }

    fn derivatives(&mut self, dx: &mut [f64]) {
        dx.copy_from_slice(&Simulator::derivatives(self));
    }

    fn apply_inputs(&mut self) {
        Simulator::apply_inputs(self);
    }

    fn nominals(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.nominals_of_continuous_states());
    }

    fn event_indicators(&mut self, z: &mut [f64]) {
        z.copy_from_slice(&Simulator::event_indicators(self));
    }

    const LINEARIZED_INPUT_COUNT: usize = LINEARIZED_INPUT_COUNT;
    const LINEARIZED_OUTPUT_COUNT: usize = LINEARIZED_OUTPUT_COUNT;

    fn directional_derivative(
        &mut self,
        d_states: &[f64],
        d_inputs: &[f64],
        d_derivatives: &mut [f64],
        d_outputs: &mut [f64],
    ) {
        let d_states = d_states.try_into().expect("the boundary sizes the seeds");
        let d_inputs = d_inputs.try_into().expect("the boundary sizes the seeds");
        let tangents = Simulator::directional_derivative(self, d_states, d_inputs);
        d_derivatives.copy_from_slice(&tangents.derivatives);
        d_outputs.copy_from_slice(&tangents.outputs);
    }

    fn event_update(&mut self) -> (bool, Option<f64>) {
        let update = Simulator::event_update(self);
        (update.states_changed, update.next_event_time)
    }
}

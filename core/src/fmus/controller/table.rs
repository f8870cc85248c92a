//! The controller FMU's variable table. Inputs carry the names of the
//! hexacopter's outputs they are wired to (and their value references),
//! outputs the names of the hexacopter's inputs; the parameters are the
//! hexacopter's, shared through [`crate::fmus::parameters`].

use super::Controller;
use crate::control::ControlMode;
use crate::fmus::parameters::{allocation_parameters, controller_parameters, set_point_inputs, Configured};
use crate::model::ROTOR_COUNT;
use crate::simulator::{Parameters, SimError};
use crate::variables::{FmuInfo, FmuModel, Notice, Variable};

/// The controller FMU's modelIdentifier: the name of its shared library.
pub const MODEL_IDENTIFIER: &str = "HexacopterController";

type C = Controller;
type V = Variable<C>;

/// A measured-state input at `measured.$field[$k]`.
macro_rules! measured {
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $field:ident[$k:literal]) => {
        V::input(
            $name,
            $vr,
            $unit,
            $desc,
            |c| c.measured.$field[$k],
            |c, x| c.measured.$field[$k] = x,
        )
    };
}

/// A diagnostic output of the last sample.
macro_rules! decided {
    ($name:expr, $vr:expr, $unit:literal, $desc:expr, |$o:ident| $get:expr) => {
        V::output($name, $vr, $unit, $desc, |c| {
            let $o = c.output();
            $get
        })
        .discrete()
    };
}

fn inputs() -> Vec<V> {
    let mut v = vec![
        measured!(
            "x",
            1,
            "m",
            "Measured position x, earth frame (z up)",
            position[0]
        ),
        measured!("y", 2, "m", "Measured position y, earth frame", position[1]),
        measured!("z", 3, "m", "Measured altitude z, earth frame", position[2]),
        measured!("vx", 4, "m/s", "Measured velocity x, earth frame", velocity[0]),
        measured!("vy", 5, "m/s", "Measured velocity y, earth frame", velocity[1]),
        measured!("vz", 6, "m/s", "Measured velocity z, earth frame", velocity[2]),
        measured!("roll", 11, "rad", "Measured roll angle, ZYX Euler", attitude[0]).display("deg"),
        measured!("pitch", 12, "rad", "Measured pitch angle, ZYX Euler", attitude[1]).display("deg"),
        measured!("yaw", 13, "rad", "Measured yaw angle, ZYX Euler", attitude[2]).display("deg"),
        measured!("p", 14, "rad/s", "Measured roll rate, body x", rates[0]).display("deg/s"),
        measured!("q", 15, "rad/s", "Measured pitch rate, body y", rates[1]).display("deg/s"),
        measured!("r", 16, "rad/s", "Measured yaw rate, body z", rates[2]).display("deg/s"),
    ];
    v.extend(set_point_inputs());
    macro_rules! health {
        ($k:literal) => {
            V::input(
                concat!("rotor_health[", $k, "]"),
                120 + $k,
                "1",
                concat!(
                    "Health of rotor ",
                    $k,
                    " as the controller knows it (1 intact, 0 lost)"
                ),
                |c| c.health[$k - 1],
                |c, x| c.health[$k - 1] = x,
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
    v
}

fn outputs() -> Vec<V> {
    macro_rules! command {
        ($k:literal) => {
            decided!(
                concat!("motor_speed_cmd[", $k, "]"),
                99 + $k,
                "rad/s",
                concat!(
                    "Rotor speed command, motor ",
                    $k,
                    ", in [0, motor_speed_max]"
                ),
                |o| o.rotor_speeds[$k - 1]
            )
            .display("rpm")
        };
    }
    let mut v = vec![
        command!(1),
        command!(2),
        command!(3),
        command!(4),
        command!(5),
        command!(6),
    ];
    v.extend([
        decided!(
            "thrust_cmd",
            27,
            "N",
            "Thrust asked for, before allocation",
            |o| o.wrench.thrust
        ),
        decided!("torque_roll_cmd", 28, "N.m", "Roll torque asked for", |o| o
            .wrench
            .torque
            .x),
        decided!("torque_pitch_cmd", 29, "N.m", "Pitch torque asked for", |o| o
            .wrench
            .torque
            .y),
        decided!("torque_yaw_cmd", 30, "N.m", "Yaw torque asked for", |o| o
            .wrench
            .torque
            .z),
        decided!(
            "roll_cmd",
            31,
            "rad",
            "Roll set point used, after the tilt limit",
            |o| o.attitude_ref.roll
        )
        .display("deg"),
        decided!(
            "pitch_cmd",
            32,
            "rad",
            "Pitch set point used, after the tilt limit",
            |o| o.attitude_ref.pitch
        )
        .display("deg"),
        decided!("yaw_cmd", 33, "rad", "Yaw set point used", |o| o.attitude_ref.yaw).display("deg"),
        decided!(
            "vx_cmd",
            34,
            "m/s",
            "Velocity x set point of the position loop (mode 2)",
            |o| o.velocity_ref.x
        ),
        decided!(
            "vy_cmd",
            35,
            "m/s",
            "Velocity y set point of the position loop (mode 2)",
            |o| o.velocity_ref.y
        ),
        decided!(
            "vz_cmd",
            36,
            "m/s",
            "Velocity z set point of the altitude loop",
            |o| o.velocity_ref.z
        ),
    ]);
    v
}

impl Configured for Controller {
    fn params(&self) -> &Parameters {
        &self.params
    }

    fn params_mut(&mut self) -> &mut Parameters {
        &mut self.params
    }

    fn set_gains(&mut self, change: impl FnOnce(&mut crate::control::Gains)) {
        Controller::set_gains(self, change)
    }

    fn setpoints(&self) -> &crate::control::Setpoints {
        &self.setpoints
    }

    fn setpoints_mut(&mut self) -> &mut crate::control::Setpoints {
        &mut self.setpoints
    }
}

impl FmuModel for Controller {
    const INFO: FmuInfo = super::INFO;

    fn variables() -> Vec<V> {
        [
            vec![V::time(0)],
            outputs(),
            inputs(),
            allocation_parameters(),
            controller_parameters(
                ControlMode::Attitude,
                "1 = attitude + altitude set points (roll_ref, pitch_ref, yaw_ref, z_ref; paper 4.1), 2 = position \
                 set points (x_ref, y_ref, z_ref, yaw_ref; paper 4.2)",
            ),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    fn initialize(&mut self, start_time: f64) -> Result<Vec<Notice>, String> {
        let warnings = Controller::initialize(self, start_time).map_err(|e: SimError| e.to_string())?;
        Ok(warnings.iter().map(Notice::of).collect())
    }

    fn step(&mut self, time: f64, h: f64) -> Result<(), String> {
        Controller::step(self, time, h).map_err(|e| e.to_string())
    }

    fn time(&self) -> f64 {
        Controller::time(self)
    }
}

const _: () = assert!(ROTOR_COUNT == 6, "the table names six motors");

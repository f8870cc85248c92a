//! The estimator FMU's variable table. Inputs carry the names (and value
//! references) of the hexacopter's sensor outputs they are wired to, the
//! estimate those of its state outputs, which the controller reads; the
//! parameters the plant has too (the IMU's, `g`, the field) its names.

use super::Estimator;
use crate::variables::{FmuInfo, FmuModel, Notice, Variable};

/// The estimator FMU's modelIdentifier: the name of its shared library.
pub const MODEL_IDENTIFIER: &str = "HexacopterEstimator";

/// The shortest prediction period (s) the FMU accepts.
pub const PERIOD_MIN: f64 = 1e-5;

type E = Estimator;
type V = Variable<E>;

/// The plant's sensor outputs the estimator reads, its inputs in the
/// table's order (a system wires each to the input of the same name).
pub const SENSOR_INPUTS: [&str; 19] = [
    "accel_x",
    "accel_y",
    "accel_z",
    "gyro_x",
    "gyro_y",
    "gyro_z",
    "gps_x",
    "gps_y",
    "gps_z",
    "gps_vx",
    "gps_vy",
    "gps_vz",
    "gps_sample_time",
    "baro_altitude",
    "baro_sample_time",
    "mag_x",
    "mag_y",
    "mag_z",
    "mag_sample_time",
];

/// A sensor input at `inputs.$field[$k]` (or `inputs.$field`).
macro_rules! sensor {
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $field:ident[$k:literal]) => {
        V::input(
            $name,
            $vr,
            $unit,
            $desc,
            |e| e.inputs.$field[$k],
            |e, x| e.inputs.$field[$k] = x,
        )
    };
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $field:ident) => {
        V::input(
            $name,
            $vr,
            $unit,
            $desc,
            |e| e.inputs.$field,
            |e, x| e.inputs.$field = x,
        )
    };
}

/// An output of the estimate, `|$e| $get` of the estimator: at each
/// communication point the estimate of the state then.
macro_rules! estimate {
    ($name:expr, $vr:expr, $unit:literal, $desc:expr, |$e:ident| $get:expr) => {
        V::output($name, $vr, $unit, $desc, |$e| $get)
    };
}

/// A Real parameter of the tuning at `params.tuning.$field`.
macro_rules! tuning {
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $field:ident) => {
        V::parameter(
            $name,
            $vr,
            $unit,
            $desc,
            |e| e.params.tuning.$field,
            |e, x| e.params.tuning.$field = x,
        )
        .at_least(0.0)
    };
}

fn inputs() -> Vec<V> {
    vec![
        sensor!(
            "accel_x",
            60,
            "m/s2",
            "Accelerometer: specific force along body x",
            accel[0]
        ),
        sensor!(
            "accel_y",
            61,
            "m/s2",
            "Accelerometer: specific force along body y",
            accel[1]
        ),
        sensor!(
            "accel_z",
            62,
            "m/s2",
            "Accelerometer: specific force along body z",
            accel[2]
        ),
        sensor!("gyro_x", 63, "rad/s", "Gyroscope: rate about body x", gyro[0]).display("deg/s"),
        sensor!("gyro_y", 64, "rad/s", "Gyroscope: rate about body y", gyro[1]).display("deg/s"),
        sensor!("gyro_z", 65, "rad/s", "Gyroscope: rate about body z", gyro[2]).display("deg/s"),
        sensor!(
            "gps_x",
            82,
            "m",
            "GPS: position x, earth frame, z up",
            gps_position[0]
        ),
        sensor!("gps_y", 83, "m", "GPS: position y, earth frame", gps_position[1]),
        sensor!("gps_z", 84, "m", "GPS: position z, earth frame", gps_position[2]),
        sensor!(
            "gps_vx",
            85,
            "m/s",
            "GPS: velocity x, earth frame",
            gps_velocity[0]
        ),
        sensor!(
            "gps_vy",
            86,
            "m/s",
            "GPS: velocity y, earth frame",
            gps_velocity[1]
        ),
        sensor!(
            "gps_vz",
            87,
            "m/s",
            "GPS: velocity z, earth frame",
            gps_velocity[2]
        ),
        sensor!(
            "gps_sample_time",
            88,
            "s",
            "Time of the GPS's latest sample: a sample is fused once, when this is newer than the last fused",
            gps_sample_time
        ),
        sensor!(
            "baro_altitude",
            89,
            "m",
            "Barometer: altitude above the ground",
            baro_altitude
        ),
        sensor!(
            "baro_sample_time",
            90,
            "s",
            "Time of the barometer's latest sample (fused when newer than the last fused)",
            baro_sample_time
        ),
        sensor!("mag_x", 91, "T", "Magnetometer: field x, body frame", mag[0]).display("uT"),
        sensor!("mag_y", 92, "T", "Magnetometer: field y, body frame", mag[1]).display("uT"),
        sensor!("mag_z", 93, "T", "Magnetometer: field z, body frame", mag[2]).display("uT"),
        sensor!(
            "mag_sample_time",
            94,
            "s",
            "Time of the magnetometer's latest sample (fused when newer than the last fused)",
            mag_sample_time
        ),
    ]
}

fn outputs() -> Vec<V> {
    let mut v = vec![
        estimate!("x", 1, "m", "Estimated position x, earth frame (z up)", |e| e
            .estimate()
            .position
            .x),
        estimate!("y", 2, "m", "Estimated position y, earth frame", |e| e
            .estimate()
            .position
            .y),
        estimate!("z", 3, "m", "Estimated altitude z, earth frame", |e| e
            .estimate()
            .position
            .z),
        estimate!("vx", 4, "m/s", "Estimated velocity x, earth frame", |e| e
            .estimate()
            .velocity
            .x),
        estimate!("vy", 5, "m/s", "Estimated velocity y, earth frame", |e| e
            .estimate()
            .velocity
            .y),
        estimate!("vz", 6, "m/s", "Estimated velocity z, earth frame", |e| e
            .estimate()
            .velocity
            .z),
        estimate!(
            "q0",
            7,
            "1",
            "Estimated attitude quaternion body->earth, scalar part",
            |e| e.estimate().attitude.w
        ),
        estimate!("q1", 8, "1", "Estimated attitude quaternion, x part", |e| e
            .estimate()
            .attitude
            .i),
        estimate!("q2", 9, "1", "Estimated attitude quaternion, y part", |e| e
            .estimate()
            .attitude
            .j),
        estimate!("q3", 10, "1", "Estimated attitude quaternion, z part", |e| e
            .estimate()
            .attitude
            .k),
        estimate!("roll", 11, "rad", "Estimated roll angle, ZYX Euler", |e| e
            .euler()
            .roll)
        .display("deg"),
        estimate!("pitch", 12, "rad", "Estimated pitch angle, ZYX Euler", |e| e
            .euler()
            .pitch)
        .display("deg"),
        estimate!("yaw", 13, "rad", "Estimated yaw angle, ZYX Euler", |e| e
            .euler()
            .yaw)
        .display("deg"),
        estimate!(
            "p",
            14,
            "rad/s",
            "Estimated roll rate: gyro_x less its estimated bias",
            |e| e.rates()[0]
        )
        .display("deg/s"),
        estimate!(
            "q",
            15,
            "rad/s",
            "Estimated pitch rate: gyro_y less its estimated bias",
            |e| e.rates()[1]
        )
        .display("deg/s"),
        estimate!(
            "r",
            16,
            "rad/s",
            "Estimated yaw rate: gyro_z less its estimated bias",
            |e| e.rates()[2]
        )
        .display("deg/s"),
    ];
    // The estimated biases and the filter's standard deviation of each
    // estimated state output, each held from the last sample:
    // (name, value reference, unit, description, value).
    type Diagnostic = (&'static str, u32, &'static str, &'static str, fn(&E) -> f64);
    const GYRO_BIAS: &str = "Estimated gyroscope bias, body axis";
    const ACCEL_BIAS: &str = "Estimated accelerometer bias, body axis";
    let biases: [Diagnostic; 6] = [
        ("gyro_bias_x", 600, "rad/s", GYRO_BIAS, |e| {
            e.estimate().gyro_bias[0]
        }),
        ("gyro_bias_y", 601, "rad/s", GYRO_BIAS, |e| {
            e.estimate().gyro_bias[1]
        }),
        ("gyro_bias_z", 602, "rad/s", GYRO_BIAS, |e| {
            e.estimate().gyro_bias[2]
        }),
        ("accel_bias_x", 603, "m/s2", ACCEL_BIAS, |e| {
            e.estimate().accel_bias[0]
        }),
        ("accel_bias_y", 604, "m/s2", ACCEL_BIAS, |e| {
            e.estimate().accel_bias[1]
        }),
        ("accel_bias_z", 605, "m/s2", ACCEL_BIAS, |e| {
            e.estimate().accel_bias[2]
        }),
    ];
    fn deviation(e: &E, block: usize, k: usize) -> f64 {
        e.filter().standard_deviations()[block][k]
    }
    const STD: &str = "Standard deviation of the estimate's";
    let deviations: [Diagnostic; 9] = [
        ("x_std", 607, "m", "position x", |e| deviation(e, 0, 0)),
        ("y_std", 608, "m", "position y", |e| deviation(e, 0, 1)),
        ("z_std", 609, "m", "altitude z", |e| deviation(e, 0, 2)),
        ("vx_std", 610, "m/s", "velocity x", |e| deviation(e, 1, 0)),
        ("vy_std", 611, "m/s", "velocity y", |e| deviation(e, 1, 1)),
        ("vz_std", 612, "m/s", "velocity z", |e| deviation(e, 1, 2)),
        ("roll_std", 613, "rad", "roll angle", |e| {
            e.filter().euler_standard_deviations()[0]
        }),
        ("pitch_std", 614, "rad", "pitch angle", |e| {
            e.filter().euler_standard_deviations()[1]
        }),
        ("yaw_std", 615, "rad", "yaw angle", |e| {
            e.filter().euler_standard_deviations()[2]
        }),
    ];
    // `text` is the whole description, composed from the row's.
    let diagnostic = |(name, vr, unit, _, get): Diagnostic, text: String| {
        let output = V::output(name, vr, unit, text, get).discrete();
        if unit == "rad" {
            output.display("deg")
        } else {
            output
        }
    };
    // The axis is the name's last letter.
    v.extend(biases.map(|row| diagnostic(row, format!("{}, {}", row.3, &row.0[row.0.len() - 1..]))));
    v.push(estimate!(
        "baro_bias",
        606,
        "m",
        "Estimated barometer bias: what it reads above the true altitude",
        |e| e.estimate().baro_bias
    ));
    v.extend(
        deviations.map(|row| diagnostic(row, format!("{STD} {} error (the filter's covariance)", row.3))),
    );
    v.push(
        V::output(
            "estimator_started",
            616,
            "1",
            "1 once the filter has started on the readings (the estimate is 0 until then), else 0",
            |e| f64::from(u8::from(e.started())),
        )
        .discrete(),
    );
    v
}

fn parameters() -> Vec<V> {
    let mut v = vec![
        V::parameter(
            "imu_period",
            235,
            "s",
            "Prediction period: the IMU's sample period",
            |e| e.params.period,
            |e, x| e.params.period = x,
        )
        .range(PERIOD_MIN, 1.0)
        .display("ms"),
        V::parameter(
            "g",
            201,
            "m/s2",
            "Gravitational acceleration",
            |e| e.params.gravity,
            |e, x| e.params.gravity = x,
        )
        .at_least(1e-3),
    ];
    macro_rules! field {
        ($name:literal, $vr:expr, $k:literal, $axis:literal) => {
            V::parameter(
                $name,
                $vr,
                "T",
                concat!(
                    "Earth's magnetic field ",
                    $axis,
                    ", earth frame (default: WMM2025 at Zurich)"
                ),
                |e| e.params.field[$k],
                |e, x| e.params.field[$k] = x,
            )
            .display("uT")
        };
    }
    v.extend([
        field!("mag_field_x", 256, 0, "x (north)"),
        field!("mag_field_y", 257, 1, "y (west)"),
        field!("mag_field_z", 258, 2, "z (up)"),
        tuning!(
            "accel_noise_density",
            236,
            "m/(s2.Hz0.5)",
            "Accelerometer white-noise density the filter assumes",
            accel_noise_density
        ),
        tuning!(
            "gyro_noise_density",
            237,
            "rad/(s.Hz0.5)",
            "Gyroscope white-noise density the filter assumes",
            gyro_noise_density
        ),
        tuning!(
            "accel_bias_random_walk",
            238,
            "m/(s3.Hz0.5)",
            "Accelerometer bias random walk the filter assumes",
            accel_bias_random_walk
        ),
        tuning!(
            "gyro_bias_random_walk",
            239,
            "rad/(s2.Hz0.5)",
            "Gyroscope bias random walk the filter assumes",
            gyro_bias_random_walk
        ),
        tuning!(
            "accel_turn_on_bias",
            240,
            "m/s2",
            "Prior standard deviation of each accelerometer bias",
            accel_turn_on_bias
        ),
        tuning!(
            "gyro_turn_on_bias",
            241,
            "rad/s",
            "Prior standard deviation of each gyroscope bias",
            gyro_turn_on_bias
        ),
        tuning!(
            "gps_position_std_horizontal",
            620,
            "m",
            "GPS position error on x and y the filter assumes, per sample (white and slowly varying parts together)",
            gps_position_std_horizontal
        ),
        tuning!(
            "gps_position_std_vertical",
            621,
            "m",
            "GPS position error on z the filter assumes, per sample",
            gps_position_std_vertical
        ),
        tuning!(
            "gps_velocity_std_horizontal",
            622,
            "m/s",
            "GPS velocity error on vx and vy the filter assumes, per sample",
            gps_velocity_std_horizontal
        ),
        tuning!(
            "gps_velocity_std_vertical",
            623,
            "m/s",
            "GPS velocity error on vz the filter assumes, per sample",
            gps_velocity_std_vertical
        ),
        tuning!(
            "baro_altitude_std",
            624,
            "m",
            "Barometric altitude noise the filter assumes, per sample",
            baro_altitude_std
        ),
        tuning!(
            "baro_altitude_bias_random_walk",
            625,
            "m/(s.Hz0.5)",
            "Random walk of the barometer's altitude bias the filter assumes",
            baro_altitude_bias_random_walk
        ),
        tuning!(
            "mag_std",
            626,
            "T",
            "Magnetometer noise the filter assumes, per sample and axis",
            mag_std
        )
        .display("uT"),
        tuning!(
            "initial_attitude_std",
            627,
            "rad",
            "Prior standard deviation of the starting attitude, about each axis",
            initial_attitude_std
        )
        .display("deg"),
        tuning!(
            "initial_baro_bias_std",
            628,
            "m",
            "Prior standard deviation of the barometer's bias",
            initial_baro_bias_std
        ),
    ]);
    v
}

impl FmuModel for Estimator {
    const INFO: FmuInfo = super::INFO;

    fn variables() -> Vec<V> {
        let mut v = vec![V::time(0)];
        v.extend(outputs());
        v.extend(inputs());
        v.extend(parameters());
        v
    }

    fn initialize(&mut self, start_time: f64) -> Result<Vec<Notice>, String> {
        Estimator::initialize(self, start_time)?;
        Ok(Vec::new())
    }

    fn step(&mut self, time: f64, h: f64) -> Result<(), String> {
        Estimator::step(self, time, h).map_err(|e| e.to_string())
    }

    fn time(&self) -> f64 {
        Estimator::time(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inputs_are_the_sensor_list() {
        let inputs: Vec<String> = inputs().into_iter().map(|v| v.name.to_string()).collect();
        assert_eq!(inputs, SENSOR_INPUTS);
    }
}

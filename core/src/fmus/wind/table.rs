//! The wind FMU's variable table: outputs named as the hexacopter's wind
//! inputs (and with their value references), inputs named as its position
//! outputs.

use super::WindField;
use crate::variables::{FmuInfo, FmuModel, Notice, Variable};

/// The wind FMU's modelIdentifier: the name of its shared library.
pub const MODEL_IDENTIFIER: &str = "Wind";

/// The shortest turbulence sample period (s) the FMU accepts.
pub const TURBULENCE_PERIOD_MIN: f64 = 1e-5;

type W = WindField;
type V = Variable<W>;

/// A Real parameter at `params.$field`.
macro_rules! param {
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $field:ident) => {
        V::parameter(
            $name,
            $vr,
            $unit,
            $desc,
            |w| w.params.$field,
            |w, x| w.params.$field = x,
        )
    };
}

fn variables() -> Vec<V> {
    let component = |name: &'static str, vr: u32, k: usize| -> V {
        let get: fn(&W) -> f64 = match k {
            0 => |w| w.wind()[0],
            1 => |w| w.wind()[1],
            _ => |w| w.wind()[2],
        };
        V::output(
            name,
            vr,
            "m/s",
            format!(
                "Wind velocity {}, earth frame (z up): mean + gust + turbulence",
                ["x", "y", "z"][k]
            ),
            get,
        )
    };
    vec![
        V::time(0),
        component("wind_x", 112, 0),
        component("wind_y", 113, 1),
        component("wind_z", 114, 2),
        V::input("x", 1, "m", "The vehicle's position x (not used: the field is uniform)", |w| w.position[0], |w, x| {
            w.position[0] = x
        }),
        V::input("y", 2, "m", "The vehicle's position y (not used: the field is uniform)", |w| w.position[1], |w, x| {
            w.position[1] = x
        }),
        V::input(
            "z",
            3,
            "m",
            "The vehicle's altitude: sets the turbulence's length scales and intensities (taken in 3-300 m)",
            |w| w.position[2],
            |w, x| w.position[2] = x,
        ),
        param!("mean_wind_speed", 400, "m/s", "Mean wind speed, the same at every altitude", mean_speed).at_least(0.0),
        param!(
            "mean_wind_direction",
            401,
            "rad",
            "Where the mean wind comes from: angle from earth +x toward +y (0: it blows toward -x)",
            mean_direction
        )
        .display("deg"),
        param!("gust_amplitude", 402, "m/s", "Peak speed of the (1 - cos) gust; 0: no gust", gust_amplitude),
        param!("gust_start", 403, "s", "Time the gust starts", gust_start),
        param!("gust_duration", 404, "s", "Duration of the gust, > 0", gust_duration).range(1e-6, 1e9),
        param!(
            "gust_direction",
            405,
            "rad",
            "Where the gust comes from: angle from earth +x toward +y",
            gust_direction
        )
        .display("deg"),
        param!(
            "turbulence_w20",
            406,
            "m/s",
            "Wind speed at 6 m that sets the Dryden intensities (MIL-F-8785C: light 7.7, moderate 15.4, severe \
             23.2 m/s); 0: no turbulence",
            turbulence_w20
        )
        .at_least(0.0),
        param!("turbulence_period", 407, "s", "Sample period of the turbulence", turbulence_period)
            .range(TURBULENCE_PERIOD_MIN, 1.0)
            .display("ms"),
        param!(
            "turbulence_airspeed_min",
            408,
            "m/s",
            "Least speed at which the frozen turbulence passes the vehicle (the filters' V is the mean wind speed, \
             at least this)",
            turbulence_airspeed_min
        )
        .at_least(1e-3),
        V::integer_parameter(
            "seed",
            1,
            "Seed of the turbulence: the same seed gives the same wind, bit for bit",
            |w| w.params.seed as u32 as i32,
            |w, k| w.params.seed = k as u32 as u64,
        ),
    ]
}

impl FmuModel for WindField {
    const INFO: FmuInfo = super::INFO;

    fn variables() -> Vec<V> {
        variables()
    }

    fn initialize(&mut self, start_time: f64) -> Result<Vec<Notice>, String> {
        WindField::initialize(self, start_time)?;
        Ok(Vec::new())
    }

    fn step(&mut self, time: f64, h: f64) -> Result<(), String> {
        WindField::step(self, time, h).map_err(|e| e.to_string())
    }

    fn time(&self) -> f64 {
        WindField::time(self)
    }
}

//! Airframe parameters (paper Table 3, converted to SI) and their validation.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::electrics::MotorElectrics;

/// rad/s per rpm: the paper's coefficients are per rpm^2, ours per (rad/s)^2.
const RAD_S_PER_RPM: f64 = std::f64::consts::PI / 30.0;

/// Physical parameters of the airframe, SI units throughout.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Airframe {
    /// Total mass m (kg).
    pub mass: f64,
    /// Gravitational acceleration g (m/s^2), acting along earth -z.
    pub g: f64,
    /// Distance l from the centre of gravity to each rotor hub (m).
    pub arm_length: f64,
    /// Thrust coefficient C_T of eq. (16), N/(rad/s)^2.
    pub c_t: f64,
    /// Rotor drag-torque coefficient C_tau of eq. (20), N m/(rad/s)^2.
    pub c_tau: f64,
    /// Principal moments of inertia (Jxx, Jyy, Jzz) of eq. (15), kg m^2.
    pub inertia: [f64; 3],
    /// Rotational inertia J_r of one rotor with its propeller (kg m^2).
    pub rotor_inertia: f64,
    /// Fraction f_m in [0, 1] of J_r in the motor's own spinning parts
    /// (bell, magnets, shaft): `J_m = f_m J_r` stays when the propeller is
    /// lost, the propeller's `J_p = (1 - f_m) J_r` goes with it. 0 (the
    /// default; the paper gives no split): all of J_r is the propeller's.
    pub motor_inertia_fraction: f64,
    /// Upper limit of every rotor speed (rad/s); commands are clamped to [0, limit].
    pub motor_speed_max: f64,
    /// Motor time constants (s) of the first-order lag from the command to the
    /// rotor speed: `up` where the command is above the speed, `down` below.
    /// Both 0 (the paper): the speeds follow the command at once.
    pub motor_time_constant: MotorLag,
    /// Quadratic body drag coefficients (Cd_x, Cd_y, Cd_z) along the body axes,
    /// N/(m/s)^2: F = -|v_a| diag(Cd) v_a at the centre of gravity. 0: none.
    pub body_drag: [f64; 3],
    /// Rotor drag (H-force) coefficient k_d (N s/(m rad) = kg/rad): each rotor
    /// feels -k_d w_i times the in-plane air velocity at its hub. 0: none.
    pub rotor_drag: f64,
    /// The motors' electrics and their ESCs (see [`super::electrics`]);
    /// the default is an ideal supply.
    pub motor_electrics: MotorElectrics,
}

/// Time constants of the motors' first-order lag (s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MotorLag {
    /// While spinning up (command above the speed).
    pub up: f64,
    /// While spinning down.
    pub down: f64,
}

impl MotorLag {
    /// Whether the rotor speeds are states of their own (both constants > 0).
    pub fn is_on(&self) -> bool {
        self.up > 0.0 && self.down > 0.0
    }
}

impl Airframe {
    /// The paper's Table 3 exactly as printed, including g = 9.98 m/s^2.
    pub fn paper_table3() -> Self {
        Self {
            mass: 6.38,
            g: 9.98,
            arm_length: 0.3,
            c_t: 1.4865e-6 / (RAD_S_PER_RPM * RAD_S_PER_RPM),
            c_tau: 2.925e-7 / (RAD_S_PER_RPM * RAD_S_PER_RPM),
            inertia: [0.14822, 0.053208, 0.29239],
            rotor_inertia: 3.357e-5,
            motor_inertia_fraction: 0.0,
            motor_speed_max: DEFAULT_MOTOR_SPEED_MAX,
            motor_time_constant: MotorLag::default(),
            body_drag: [0.0; 3],
            rotor_drag: 0.0,
            motor_electrics: MotorElectrics::default(),
        }
    }

    /// Whether any effect beyond the paper is on: motor dynamics or drag.
    pub fn has_extras(&self) -> bool {
        self.motor_time_constant.is_on() || self.has_drag()
    }

    /// Whether the air acts on the vehicle (body or rotor drag): only then
    /// does the wind matter.
    pub fn has_drag(&self) -> bool {
        self.body_drag.iter().any(|&c| c != 0.0) || self.rotor_drag != 0.0
    }

    /// Rotor speed (rad/s) at which six equal rotors carry the weight: sqrt(m g / (6 C_T)).
    pub fn hover_speed(&self) -> f64 {
        (self.mass * self.g / (6.0 * self.c_t)).sqrt()
    }

    /// Checks every parameter. Errors make the model unusable; warnings describe
    /// values that are usable but physically implausible.
    pub fn validate(&self) -> Result<Vec<ParamWarning>, ParamError> {
        use ParamError::*;
        let named = [
            ("mass", self.mass),
            ("g", self.g),
            ("arm_length", self.arm_length),
            ("C_T", self.c_t),
            ("C_tau", self.c_tau),
            ("Jxx", self.inertia[0]),
            ("Jyy", self.inertia[1]),
            ("Jzz", self.inertia[2]),
            ("J_r", self.rotor_inertia),
            ("motor_speed_max", self.motor_speed_max),
            ("motor_time_constant_up", self.motor_time_constant.up),
            ("motor_time_constant_down", self.motor_time_constant.down),
            ("Cd_x", self.body_drag[0]),
            ("Cd_y", self.body_drag[1]),
            ("Cd_z", self.body_drag[2]),
            ("rotor_drag_coefficient", self.rotor_drag),
            ("J_r_motor_fraction", self.motor_inertia_fraction),
        ];
        if let Some(&(name, value)) = named.iter().find(|(_, v)| !v.is_finite()) {
            return Err(NotFinite { name, value });
        }
        // Products of a few parameters (C_T l, C_T w_max^2, ...) must stay finite.
        if let Some(&(name, value)) = named.iter().find(|(_, v)| v.abs() > MAGNITUDE_MAX) {
            return Err(TooLarge { name, value });
        }
        let positive = |name: &'static str, value: f64| {
            if value > 0.0 {
                Ok(())
            } else {
                Err(NotPositive { name, value })
            }
        };
        positive("mass", self.mass)?;
        positive("Jxx", self.inertia[0])?;
        positive("Jyy", self.inertia[1])?;
        positive("Jzz", self.inertia[2])?;
        positive("arm_length", self.arm_length)?;
        positive("C_T", self.c_t)?;
        positive("motor_speed_max", self.motor_speed_max)?;
        let non_negative = |name: &'static str, value: f64| {
            if value >= 0.0 {
                Ok(())
            } else {
                Err(Negative { name, value })
            }
        };
        non_negative("C_tau", self.c_tau)?;
        non_negative("g", self.g)?;
        non_negative("J_r", self.rotor_inertia)?;
        for (name, value) in &named[10..] {
            non_negative(name, *value)?;
        }
        self.motor_electrics.validate()?;
        if self.motor_inertia_fraction > 1.0 {
            return Err(AboveLimit {
                name: "J_r_motor_fraction",
                value: self.motor_inertia_fraction,
                limit: 1.0,
            });
        }
        let lag = self.motor_time_constant;
        if (lag.up > 0.0) != (lag.down > 0.0) {
            // One zero constant would make the speed jump one way and lag the
            // other: not a first-order lag, and no ODE for the integrator.
            let (name, value) = if lag.up > 0.0 {
                ("motor_time_constant_down", lag.down)
            } else {
                ("motor_time_constant_up", lag.up)
            };
            return Err(BothOrNeither {
                name,
                value,
                other: if lag.up > 0.0 {
                    "motor_time_constant_up"
                } else {
                    "motor_time_constant_down"
                },
            });
        }

        let mut warnings = Vec::new();
        let [a, b, c] = self.inertia;
        for (name, big, s1, s2) in [("Jxx", a, b, c), ("Jyy", b, a, c), ("Jzz", c, a, b)] {
            if big > s1 + s2 {
                warnings.push(ParamWarning::InertiaTriangle {
                    name,
                    value: big,
                    sum_of_others: s1 + s2,
                });
            }
        }
        if self.motor_speed_max <= self.hover_speed() {
            warnings.push(ParamWarning::CannotHover {
                motor_speed_max: self.motor_speed_max,
                hover_speed: self.hover_speed(),
            });
        }
        Ok(warnings)
    }
}

/// Largest admissible magnitude of any airframe parameter, far above any
/// physical value, so that the products the model forms cannot overflow.
pub const MAGNITUDE_MAX: f64 = 1e50;

/// Default rotor speed limit (rad/s): 1.6 x the hover speed of the paper's airframe
/// (g = 9.81), i.e. a thrust-to-weight ratio of 1.6^2 = 2.56, typical of a
/// hexacopter of this class. 1.6 x 277.4 rad/s = 443.9 rad/s, rounded to 444 (4240 rpm).
pub const DEFAULT_MOTOR_SPEED_MAX: f64 = 444.0;

impl Default for Airframe {
    /// Table 3 with standard gravity g = 9.81 m/s^2 (the paper's 9.98 is likely a typo).
    fn default() -> Self {
        Self {
            g: 9.81,
            ..Self::paper_table3()
        }
    }
}

/// A parameter value that makes the model unusable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamError {
    /// The value is NaN or infinite.
    NotFinite {
        /// Parameter name as in the FMU interface.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The value must be strictly positive.
    NotPositive {
        /// Parameter name as in the FMU interface.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The value's magnitude exceeds [`MAGNITUDE_MAX`].
    TooLarge {
        /// Parameter name as in the FMU interface.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The value must not be negative.
    Negative {
        /// Parameter name as in the FMU interface.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A time constant is positive but shorter than the integrator's step.
    BelowStep {
        /// Parameter name as in the FMU interface.
        name: &'static str,
        /// The rejected value (s).
        value: f64,
        /// The largest integrator step (s).
        step: f64,
    },
    /// The value is 0 while its partner `other` is positive (or the reverse):
    /// the two must be set together.
    BothOrNeither {
        /// Parameter name as in the FMU interface.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The parameter it goes with.
        other: &'static str,
    },
    /// The value exceeds its upper limit (a fraction above 1).
    AboveLimit {
        /// Parameter name as in the FMU interface.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The largest value admitted.
        limit: f64,
    },
}

impl ParamError {
    /// Name of the offending parameter.
    pub fn name(&self) -> &'static str {
        match *self {
            Self::NotFinite { name, .. }
            | Self::NotPositive { name, .. }
            | Self::TooLarge { name, .. }
            | Self::Negative { name, .. }
            | Self::BelowStep { name, .. }
            | Self::BothOrNeither { name, .. }
            | Self::AboveLimit { name, .. } => name,
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite { name, value } => write!(f, "parameter {name} = {value} is not finite"),
            Self::NotPositive { name, value } => write!(f, "parameter {name} = {value} must be > 0"),
            Self::Negative { name, value } => write!(f, "parameter {name} = {value} must be >= 0"),
            Self::BelowStep { name, value, step } => write!(
                f,
                "parameter {name} = {value} s is shorter than integrator_max_step = {step} s: RK4 cannot follow \
                 it; use 0 (no motor dynamics), a longer time constant or a shorter integrator_max_step"
            ),
            Self::BothOrNeither { name, value, other } => write!(
                f,
                "parameter {name} = {value}: {other} and {name} must both be 0 (no motor dynamics) or both > 0"
            ),
            Self::AboveLimit { name, value, limit } => write!(f, "parameter {name} = {value} must be <= {limit}"),
            Self::TooLarge { name, value } => {
                write!(
                    f,
                    "parameter {name} = {value} exceeds {MAGNITUDE_MAX:e} in magnitude"
                )
            }
        }
    }
}

impl std::error::Error for ParamError {}

/// A usable but physically implausible parameter set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamWarning {
    /// One principal moment exceeds the sum of the other two, which no real mass
    /// distribution can produce (the paper's Table 3 does this: Jzz > Jxx + Jyy).
    InertiaTriangle {
        /// The moment that is too large.
        name: &'static str,
        /// Its value (kg m^2).
        value: f64,
        /// Sum of the other two moments (kg m^2).
        sum_of_others: f64,
    },
    /// The rotor speed limit is too low to carry the weight.
    CannotHover {
        /// The limit (rad/s).
        motor_speed_max: f64,
        /// Speed needed to hover (rad/s).
        hover_speed: f64,
    },
}

/// How loudly a [`ParamWarning`] should be reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// Worth a note for who looks (the paper's own airframe): not a problem
    /// that should stop a strict importer.
    Note,
    /// Probably a mistake in the parameters.
    Warning,
}

impl ParamWarning {
    /// The paper's Table 3 is physically impossible (Jzz = 1.45 (Jxx + Jyy))
    /// yet it is the airframe the paper flies and this model's default, so an
    /// inertia no more impossible than that is a [`Severity::Note`]; a larger
    /// excess, and a vehicle that cannot hover, are warnings.
    pub fn severity(&self) -> Severity {
        match *self {
            Self::InertiaTriangle {
                value, sum_of_others, ..
            } if value <= PAPER_INERTIA_EXCESS * sum_of_others => Severity::Note,
            _ => Severity::Warning,
        }
    }
}

/// Largest principal moment over the sum of the other two in the paper's
/// Table 3, 0.29239 / (0.14822 + 0.053208) = 1.4516, with room for the
/// rounding of a user who types the table's numbers in another order.
const PAPER_INERTIA_EXCESS: f64 = 1.4516;

impl fmt::Display for ParamWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::InertiaTriangle {
                name,
                value,
                sum_of_others,
            } => write!(
                f,
                "parameter {name} = {value} kg.m2 exceeds the sum of the other two principal moments \
                 ({sum_of_others} kg.m2): physically impossible, simulated as given"
            ),
            Self::CannotHover {
                motor_speed_max,
                hover_speed,
            } => write!(
                f,
                "parameter motor_speed_max = {motor_speed_max} rad/s is below the hover speed \
                 {hover_speed} rad/s: the vehicle cannot lift its weight"
            ),
        }
    }
}

//! The motors' electrics: a DC motor per rotor behind an ESC on a common
//! bus, off by default (an ideal supply that gives any speed up to
//! `motor_speed_max` for free).
//!
//! Motor i turns at `w_i` (rad/s) and carries the shaft torque of its rotor,
//! the drag torque plus what its inertia takes to change speed,
//! `tau_i = eta_i C_tau w_i^2 + J_i dw_i/dt` (N m, `J_i` the rotor's inertia
//! with what is left of its propeller, as in [`super::vehicle`]). With the
//! speed constant `K_v` (rad/s per V), the torque constant `K_t = 1 / K_v`
//! (N m/A), the winding resistance `R` (ohm) and the no-load current `I_0`
//! (A):
//!
//! - the current `I_i = tau_i / K_t + I_0`;
//! - the voltage the speed needs, `V_i = I_i R + w_i / K_v`;
//! - the ESC turns the bus voltage `V_bus` into `V_i <= V_bus` with the
//!   efficiency `esc_efficiency`: the bus delivers `P_i / esc_efficiency`
//!   for a motor that draws `P_i = V_i I_i > 0`, and takes back
//!   `esc_efficiency P_i` from one that brakes (`P_i < 0`);
//! - the bus current `I_bus = sum_i (that) / V_bus`.
//!
//! What the bus limits: a speed that needs more than `V_bus` cannot be held.
//! The steady speed at which `V_i = V_bus` is the rotor's reachable speed,
//! the root of `R K_v eta_i C_tau w^2 + w / K_v - (V_bus - R I_0) = 0`; with
//! an ESC current limit `I_max`, the speed that takes `I_max` if that is
//! lower. The rotor's command is limited to it. While a motor with lag
//! accelerates, the most current it can take, the bus's `(V_bus - w_i /
//! K_v) / R` or `I_max` if lower (the ESC's limit keeps a spin-up from
//! drawing the stall current `V_bus / R`), bounds its torque and so its
//! acceleration, `dw_i/dt <= (K_t (I_most - I_0) - eta_i C_tau w_i^2) /
//! J_i`; the lag's rate is taken where it is lower. The bounds are the same
//! conditions, `V_i <= V_bus` and `I_i <= I_max`, at rest and in motion.

use nalgebra::{convert, RealField};
use serde::{Deserialize, Serialize};

/// The bus voltage of a plant that no battery feeds (V): a four-cell
/// lithium-polymer pack's nominal 4 x 3.7 V.
pub const DEFAULT_BUS_VOLTAGE: f64 = 14.8;

/// The motors' and ESCs' electrical parameters, the same for every rotor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotorElectrics {
    /// Speed constant K_v (rad/s per V); 0: an ideal supply, no electrics.
    pub kv: f64,
    /// Winding resistance R (ohm).
    pub resistance: f64,
    /// No-load current I_0 (A).
    pub no_load_current: f64,
    /// ESC efficiency, in (0, 1].
    pub esc_efficiency: f64,
    /// The most current an ESC gives its motor (A); 0: no limit.
    pub esc_current_max: f64,
}

impl Default for MotorElectrics {
    /// An ideal supply.
    fn default() -> Self {
        Self {
            kv: 0.0,
            resistance: 0.0,
            no_load_current: 0.0,
            esc_efficiency: 1.0,
            esc_current_max: 0.0,
        }
    }
}

/// What one motor draws (A, V).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorDraw {
    /// Current I_i (A).
    pub current: f64,
    /// Voltage V_i across the motor (V).
    pub voltage: f64,
}

impl MotorDraw {
    /// Electrical power V_i I_i the motor takes (W); negative while it brakes.
    pub fn power(&self) -> f64 {
        self.voltage * self.current
    }
}

impl MotorElectrics {
    /// Whether the motors' electrics are modelled (K_v > 0).
    pub fn is_on(&self) -> bool {
        self.kv > 0.0
    }

    /// The top steady speed (rad/s) of a rotor of drag-torque coefficient
    /// `drag` (`eta_i C_tau`, N m/(rad/s)^2) on `bus_voltage` (V): where it
    /// needs the whole bus, the positive root of `R K_v drag w^2 + w / K_v -
    /// (V_bus - R I_0) = 0` in the form without cancellation (0 when the bus
    /// does not cover the no-load loss), or, if lower, where it needs the
    /// ESC's largest current, `drag w^2 K_v + I_0 = I_max`.
    pub fn reachable_speed(&self, bus_voltage: f64, drag: f64) -> f64 {
        let headroom = bus_voltage - self.resistance * self.no_load_current;
        if headroom.is_nan() || headroom <= 0.0 {
            return 0.0;
        }
        let b = 1.0 / self.kv;
        let a = self.resistance * self.kv * drag;
        let by_voltage = 2.0 * headroom / (b + (b * b + 4.0 * a * headroom).sqrt());
        if self.esc_current_max > 0.0 && drag > 0.0 {
            let torque = ((self.esc_current_max - self.no_load_current) / self.kv).max(0.0);
            by_voltage.min((torque / drag).sqrt())
        } else {
            by_voltage
        }
    }

    /// The largest rate (rad/s^2) at which the rotor at speed `w` (rad/s),
    /// of drag-torque coefficient `drag` and inertia `inertia` (kg m^2),
    /// can speed up on `bus_voltage` (V): with the most current the motor
    /// takes, the bus's `(V_bus - w / K_v) / R` or the ESC's limit, if
    /// lower. None when nothing bounds it (no resistance and no ESC limit,
    /// or no inertia: the speed then jumps and only the reachable speed
    /// limits it).
    pub fn rate_limit<T: RealField + Copy>(&self, w: T, bus_voltage: T, drag: T, inertia: T) -> Option<T> {
        let limited_current = self.esc_current_max > 0.0;
        if (self.resistance == 0.0 && !limited_current) || inertia == T::zero() {
            return None;
        }
        let kv: T = convert(self.kv);
        let esc: T = convert(self.esc_current_max);
        let current = if self.resistance == 0.0 {
            esc
        } else {
            let by_voltage = (bus_voltage - w / kv) / convert(self.resistance);
            if limited_current && esc < by_voltage {
                esc
            } else {
                by_voltage
            }
        };
        let torque = (current - convert(self.no_load_current)) / kv;
        Some((torque - drag * w * w) / inertia)
    }

    /// What a motor at speed `w` (rad/s) changing at `rate` (rad/s^2) draws,
    /// with the rotor's drag-torque coefficient `drag` and inertia `inertia`.
    pub fn draw(&self, w: f64, rate: f64, drag: f64, inertia: f64) -> MotorDraw {
        let torque = drag * w * w + inertia * rate;
        let current = torque * self.kv + self.no_load_current;
        MotorDraw {
            current,
            voltage: current * self.resistance + w / self.kv,
        }
    }

    /// The power the bus delivers to the ESCs of motors that take `power`
    /// (W each): a motor's draw over the ESC's efficiency, a braking motor's
    /// return times it.
    pub fn bus_power(&self, power: impl IntoIterator<Item = f64>) -> f64 {
        let eta = self.esc_efficiency;
        power
            .into_iter()
            .map(|p| if p >= 0.0 { p / eta } else { p * eta })
            .sum()
    }

    /// The first parameter out of range, named as in the FMU, with why.
    pub fn validate(&self) -> Result<(), super::ParamError> {
        use super::ParamError::*;
        let named = [
            ("motor_kv", self.kv),
            ("motor_resistance", self.resistance),
            ("motor_no_load_current", self.no_load_current),
            ("esc_efficiency", self.esc_efficiency),
            ("esc_current_max", self.esc_current_max),
        ];
        if let Some(&(name, value)) = named.iter().find(|(_, v)| !v.is_finite()) {
            return Err(NotFinite { name, value });
        }
        if let Some(&(name, value)) = named.iter().find(|(_, v)| v.abs() > super::params::MAGNITUDE_MAX) {
            return Err(TooLarge { name, value });
        }
        if let Some(&(name, value)) = named.iter().find(|(_, v)| *v < 0.0) {
            return Err(Negative { name, value });
        }
        if self.esc_efficiency <= 0.0 {
            return Err(NotPositive {
                name: "esc_efficiency",
                value: self.esc_efficiency,
            });
        }
        if self.esc_efficiency > 1.0 {
            return Err(AboveLimit {
                name: "esc_efficiency",
                value: self.esc_efficiency,
                limit: 1.0,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motor() -> MotorElectrics {
        MotorElectrics {
            kv: 100.0,
            resistance: 0.1,
            no_load_current: 0.5,
            esc_efficiency: 0.95,
            esc_current_max: 0.0,
        }
    }

    #[test]
    fn at_the_reachable_speed_the_motor_needs_the_whole_bus() {
        let m = motor();
        for drag in [0.0, 1e-7, 5e-7] {
            for bus in [0.2, 7.0, 14.8, 16.8] {
                let w = m.reachable_speed(bus, drag);
                let need = m.draw(w, 0.0, drag, 6e-5).voltage;
                assert!((need - bus).abs() <= 1e-12 * bus, "{drag} {bus}: {need}");
                let rate = m.rate_limit(w, bus, drag, 6e-5).unwrap();
                assert!(rate.abs() < 1e-6, "{rate}");
            }
        }
        assert_eq!(m.reachable_speed(0.05, 1e-7), 0.0);
    }

    #[test]
    fn at_the_rate_limit_the_motor_needs_the_whole_bus() {
        let m = motor();
        let (w, bus, drag, inertia) = (600.0, 14.8, 1.4e-7, 6e-5);
        let rate = m.rate_limit(w, bus, drag, inertia).unwrap();
        let need = m.draw(w, rate, drag, inertia).voltage;
        assert!((need - bus).abs() < 1e-12 * bus, "{need}");
    }
}

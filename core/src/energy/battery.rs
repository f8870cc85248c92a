//! A battery pack as a Thevenin equivalent circuit: `cells` identical cells
//! in series, each an open-circuit voltage that depends on the state of
//! charge, behind the pack's series resistance and one RC pair (the
//! polarization that makes the voltage sag under load and recover after).
//!
//! With the current `I` (A, positive discharging) and the state of charge `s`
//! (1 full, 0 empty):
//!
//! - `ds/dt = -I / (3600 Q)`, `Q` the capacity (Ah);
//! - `dv/dt = I / C_1 - v / (R_1 C_1)`, `v` the voltage over the RC pair (V);
//! - the terminal voltage `V = n E(s) - I R_0 - v` (V), `E` the open-circuit
//!   voltage of one cell, piecewise linear in `s` through a table at
//!   `s = 0, 0.1, ..., 1` and constant beyond its ends;
//! - the energy drawn `dW/dt = V I` (J).
//!
//! Temperature is left out: resistance and capacity are those of one
//! temperature. A step holds the current over its length (the
//! Co-Simulation step's input), and for a held current all three are
//! integrated exactly: `s` is linear in time, `v` an exponential, and the
//! energy the integral of a piecewise-linear `E` and that exponential, split
//! at the table's points. So the battery's state after a step does not
//! depend on how a span of constant current is divided into steps, but
//! through round-off.

use serde::{Deserialize, Serialize};

use crate::math;

/// Points of the open-circuit voltage table, at state of charge k / 10.
pub const OCV_POINTS: usize = 11;

/// Seconds per hour: the capacity is in Ah, the current in A.
const SECONDS_PER_HOUR: f64 = 3600.0;

/// The pack's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BatteryParams {
    /// Cells in series.
    pub cells: u32,
    /// Capacity Q (Ah).
    pub capacity: f64,
    /// Open-circuit voltage of one cell at state of charge 0, 0.1, ..., 1
    /// (V): strictly rising.
    pub open_circuit_voltage: [f64; OCV_POINTS],
    /// The pack's series resistance R_0 (ohm).
    pub series_resistance: f64,
    /// The pack's polarization resistance R_1 (ohm); 0 for no RC pair.
    pub rc_resistance: f64,
    /// The pack's polarization capacitance C_1 (F).
    pub rc_capacitance: f64,
    /// The terminal voltage per cell below which the pack counts as empty
    /// (V): the battery then reports that it is cut off; it goes on
    /// delivering what is drawn, the model does not disconnect the load.
    pub cutoff_voltage: f64,
    /// State of charge at the start, in [0, 1].
    pub initial_state_of_charge: f64,
}

/// What a step refuses: a current that is not finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentError(pub f64);

impl std::fmt::Display for CurrentError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "current = {} A is not finite", self.0)
    }
}

impl BatteryParams {
    /// The first parameter that is out of range, named, with why.
    pub fn validate(&self) -> Result<(), String> {
        self.validate_naming_the_table("open_circuit_voltage")
    }

    /// [`Self::validate`], naming the open-circuit voltage table's points
    /// `table[1]` .. `table[11]` (the Battery FMU's parameters have another
    /// name than this struct's field).
    pub fn validate_naming_the_table(&self, table: &str) -> Result<(), String> {
        if self.cells == 0 {
            return Err("cells = 0: a pack has at least one cell".into());
        }
        let positive = |name: &str, value: f64, unit: &str| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} = {value} {unit} is not finite and > 0"))
            }
        };
        let not_negative = |name: &str, value: f64, unit: &str| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(format!("{name} = {value} {unit} is not finite and >= 0"))
            }
        };
        positive("capacity", self.capacity, "Ah")?;
        for (k, &e) in self.open_circuit_voltage.iter().enumerate() {
            positive(&format!("{table}[{}]", k + 1), e, "V")?;
            if k > 0 && e <= self.open_circuit_voltage[k - 1] {
                return Err(format!(
                    "{table}[{}] = {e} V is not above {table}[{k}] = {} V: the table must rise with the state of \
                     charge",
                    k + 1,
                    self.open_circuit_voltage[k - 1]
                ));
            }
        }
        not_negative("series_resistance", self.series_resistance, "ohm")?;
        not_negative("rc_resistance", self.rc_resistance, "ohm")?;
        positive("rc_capacitance", self.rc_capacitance, "F")?;
        not_negative("cutoff_voltage", self.cutoff_voltage, "V")?;
        let s = self.initial_state_of_charge;
        if !(0.0..=1.0).contains(&s) {
            return Err(format!("initial_state_of_charge = {s} is not in [0, 1]"));
        }
        Ok(())
    }

    /// The open-circuit voltage of one cell at state of charge `s` (V):
    /// the table's line through its two points around `s`, its end values
    /// beyond its ends.
    pub fn cell_voltage(&self, s: f64) -> f64 {
        let table = &self.open_circuit_voltage;
        let last = (OCV_POINTS - 1) as f64;
        let at = s * last;
        if at <= 0.0 {
            return table[0];
        }
        if at >= last {
            return table[OCV_POINTS - 1];
        }
        // In [0, 9]: the segment [k, k + 1].
        let k = (at as usize).min(OCV_POINTS - 2);
        let fraction = at - k as f64;
        table[k] + (table[k + 1] - table[k]) * fraction
    }

    /// The time integral of [`Self::cell_voltage`] along a state of charge
    /// that goes linearly from `from` to `to` in `duration` seconds (V s):
    /// exact, the trapezoid of each piece between the table's points.
    fn cell_voltage_integral(&self, from: f64, to: f64, duration: f64) -> f64 {
        if from == to {
            return self.cell_voltage(from) * duration;
        }
        let (low, high) = if from < to { (from, to) } else { (to, from) };
        let seconds_per_unit = duration / (high - low);
        // The table's points strictly inside (low, high), then the ends.
        let last = (OCV_POINTS - 1) as f64;
        let mut sum = 0.0;
        let mut a = low;
        for k in 0..OCV_POINTS {
            let point = k as f64 / last;
            if point > low && point < high {
                sum += (self.cell_voltage(a) + self.cell_voltage(point)) * 0.5 * (point - a);
                a = point;
            }
        }
        sum += (self.cell_voltage(a) + self.cell_voltage(high)) * 0.5 * (high - a);
        sum * seconds_per_unit
    }
}

/// The pack's state and what it has delivered.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Battery {
    /// Its parameters.
    pub params: BatteryParams,
    /// State of charge s (1 full; below 0 once more than the capacity is
    /// drawn, where the open-circuit voltage stays at the table's first).
    pub state_of_charge: f64,
    /// Voltage over the RC pair v (V).
    pub rc_voltage: f64,
    /// Energy drawn since the start, the integral of V I (J).
    pub energy_used: f64,
    /// The current of the last step (A).
    pub current: f64,
}

impl Battery {
    /// A pack at its initial state of charge, at rest (no polarization).
    pub fn new(params: BatteryParams) -> Self {
        Self {
            params,
            state_of_charge: params.initial_state_of_charge,
            rc_voltage: 0.0,
            energy_used: 0.0,
            current: 0.0,
        }
    }

    /// The open-circuit voltage of the pack (V).
    pub fn open_circuit_voltage(&self) -> f64 {
        f64::from(self.params.cells) * self.params.cell_voltage(self.state_of_charge)
    }

    /// The terminal voltage at the current of the last step (V).
    pub fn voltage(&self) -> f64 {
        self.open_circuit_voltage() - self.current * self.params.series_resistance - self.rc_voltage
    }

    /// Whether the terminal voltage is below the cut-off.
    pub fn is_cut_off(&self) -> bool {
        self.voltage() < f64::from(self.params.cells) * self.params.cutoff_voltage
    }

    /// Delivers `current` (A, positive discharging) for `duration` (s),
    /// exactly for a held current. A current that is not finite changes
    /// nothing.
    pub fn step(&mut self, current: f64, duration: f64) -> Result<(), CurrentError> {
        if !current.is_finite() {
            return Err(CurrentError(current));
        }
        let p = &self.params;
        let (from, v0) = (self.state_of_charge, self.rc_voltage);
        let to = from - current * duration / (SECONDS_PER_HOUR * p.capacity);
        // v(t) = v_inf + (v0 - v_inf) e^(-t / tau); with no RC pair, v = 0.
        let (v1, rc_integral) = if p.rc_resistance > 0.0 {
            let tau = p.rc_resistance * p.rc_capacitance;
            let v_inf = current * p.rc_resistance;
            // 1 - e^(-h / tau), accurate for h << tau.
            let settled = -math::exp_m1(-duration / tau);
            (
                v_inf + (v0 - v_inf) * (1.0 - settled),
                v_inf * duration + (v0 - v_inf) * tau * settled,
            )
        } else {
            (0.0, 0.0)
        };
        let open_circuit = f64::from(p.cells) * p.cell_voltage_integral(from, to, duration);
        let voltage_integral = open_circuit - current * p.series_resistance * duration - rc_integral;
        self.energy_used += current * voltage_integral;
        self.state_of_charge = to;
        self.rc_voltage = v1;
        self.current = current;
        Ok(())
    }
}

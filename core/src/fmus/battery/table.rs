//! The battery FMU's variable table. The input `current` is what a system
//! wires the plant's bus current to; `voltage` goes back to the plant's bus
//! voltage. The open-circuit voltage table is eleven parameters,
//! `open_circuit_voltage_cell[k]` the cell's voltage at state of charge
//! `(k - 1) / 10`.

use super::BatteryPack;
use crate::energy::OCV_POINTS;
use crate::variables::{FmuInfo, FmuModel, Notice, Variable};

/// The battery FMU's modelIdentifier: the name of its shared library.
pub const MODEL_IDENTIFIER: &str = "Battery";

/// The name of the open-circuit voltage table's parameters,
/// `open_circuit_voltage_cell[1]` .. `[11]`.
pub const OCV_TABLE: &str = "open_circuit_voltage_cell";

type B = BatteryPack;
type V = Variable<B>;

/// A Real parameter at `params.$field`.
macro_rules! param {
    ($name:literal, $vr:expr, $unit:literal, $desc:literal, $field:ident) => {
        V::parameter(
            $name,
            $vr,
            $unit,
            $desc,
            |b| b.params.$field,
            |b, x| b.params.$field = x,
        )
    };
}

/// The open-circuit voltage table's point `$k` (0-based), named `[$k + 1]`
/// (`$index`), at state of charge `$soc`.
macro_rules! ocv {
    ($k:literal, $index:literal, $soc:literal, $vr:expr) => {
        V::parameter(
            concat!("open_circuit_voltage_cell[", $index, "]"),
            $vr,
            "V",
            concat!(
                "Open-circuit voltage of one cell at state of charge ",
                $soc,
                " (the table rises strictly; linear between its points, its end values beyond them)"
            ),
            |b| b.params.open_circuit_voltage[$k],
            |b, x| b.params.open_circuit_voltage[$k] = x,
        )
        .at_least(0.0)
    };
}

fn variables() -> Vec<V> {
    let mut v = vec![
        V::time(0),
        V::input(
            "current",
            1,
            "A",
            "Current drawn from the pack, positive discharging (held over a step); the plant's bus current",
            |b| b.current,
            |b, x| b.current = x,
        ),
        V::output(
            "voltage",
            100,
            "V",
            "Terminal voltage: cells * E(state_of_charge) - current * series_resistance - rc_voltage, at the \
             current input",
            |b| b.voltage(),
        )
        .feeds_through(["current"]),
        V::output(
            "state_of_charge",
            101,
            "1",
            "State of charge: 1 full, 0 when capacity has been drawn (below 0 if more is drawn)",
            |b| b.battery().state_of_charge,
        ),
        V::output(
            "energy_used",
            102,
            "J",
            "Energy delivered since the start: the integral of voltage * current",
            |b| b.battery().energy_used,
        )
        .display("Wh"),
        V::output(
            "open_circuit_voltage",
            103,
            "V",
            "Open-circuit voltage of the pack: cells * E(state_of_charge)",
            |b| b.battery().open_circuit_voltage(),
        ),
        V::output(
            "rc_voltage",
            104,
            "V",
            "Voltage over the RC pair (the polarization): rises toward current * rc_resistance with the time \
             constant rc_resistance * rc_capacitance",
            |b| b.battery().rc_voltage,
        ),
        V::output(
            "cut_off",
            105,
            "1",
            "1 once the terminal voltage per cell, at the current of each step just made, has stayed below \
             cutoff_voltage for cutoff_time (latched), else 0; the load is not disconnected",
            |b| f64::from(u8::from(b.is_cut_off())),
        )
        .discrete(),
        V::integer_parameter(
            "cells",
            1,
            "Cells in series",
            |b| i32::try_from(b.params.cells).unwrap_or(i32::MAX),
            // The declared range keeps k in [1, 1000].
            |b, k| b.params.cells = u32::try_from(k).unwrap_or(0),
        )
        .range(1.0, 1000.0),
        param!("capacity", 200, "Ah", "Capacity of the pack (of each cell), > 0", capacity).at_least(0.0),
        param!(
            "series_resistance",
            201,
            "Ohm",
            "Series resistance R_0 of the pack",
            series_resistance
        )
        .at_least(0.0),
        param!(
            "rc_resistance",
            202,
            "Ohm",
            "Resistance R_1 of the pack's RC pair; 0: no RC pair",
            rc_resistance
        )
        .at_least(0.0),
        param!(
            "rc_capacitance",
            203,
            "F",
            "Capacitance C_1 of the pack's RC pair, > 0",
            rc_capacitance
        )
        .at_least(0.0),
        param!(
            "cutoff_voltage",
            204,
            "V",
            "Terminal voltage per cell below which the pack counts as empty (cut_off)",
            cutoff_voltage
        )
        .at_least(0.0),
        V::parameter(
            "cutoff_time",
            206,
            "s",
            "How long the terminal voltage must stay below cutoff_voltage before cut_off (ArduPilot's \
             BATT_LOW_TIMER); 0: at once",
            |b| b.cutoff_time,
            |b, x| b.cutoff_time = x,
        )
        .at_least(0.0),
        param!(
            "initial_state_of_charge",
            205,
            "1",
            "State of charge at the start",
            initial_state_of_charge
        )
        .range(0.0, 1.0),
    ];
    v.extend([
        ocv!(0, "1", "0", 210),
        ocv!(1, "2", "0.1", 211),
        ocv!(2, "3", "0.2", 212),
        ocv!(3, "4", "0.3", 213),
        ocv!(4, "5", "0.4", 214),
        ocv!(5, "6", "0.5", 215),
        ocv!(6, "7", "0.6", 216),
        ocv!(7, "8", "0.7", 217),
        ocv!(8, "9", "0.8", 218),
        ocv!(9, "10", "0.9", 219),
        ocv!(10, "11", "1", 220),
    ]);
    debug_assert_eq!(v.len(), 16 + OCV_POINTS);
    v
}

impl FmuModel for BatteryPack {
    const INFO: FmuInfo = super::INFO;

    fn variables() -> Vec<V> {
        variables()
    }

    fn initialize(&mut self, start_time: f64) -> Result<Vec<Notice>, String> {
        BatteryPack::initialize(self, start_time)?;
        Ok(Vec::new())
    }

    fn step(&mut self, time: f64, h: f64) -> Result<(), String> {
        BatteryPack::step(self, time, h)
    }

    fn time(&self) -> f64 {
        BatteryPack::time(self)
    }
}

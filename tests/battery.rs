//! The battery's equivalent circuit against its closed forms: a constant
//! current discharges it linearly, the RC pair's voltage follows its step
//! response, the energy drawn is the integral of V I, and how a span of
//! held current is cut into steps changes nothing but round-off. Each
//! tolerance is that of the round-off of the quantities compared, as stated.

use hexacopter::energy::{Battery, BatteryParams, OCV_POINTS};

const CELLS: u32 = 4;
const CAPACITY: f64 = 5.4; // Ah
const R0: f64 = 0.02; // ohm
const R1: f64 = 0.015; // ohm
const C1: f64 = 2000.0; // F: tau = 30 s
const TAU: f64 = R1 * C1;

/// A pack whose cell voltage is the line E(s) = 3.5 + 0.7 s (V), so that the
/// closed forms have E in them, not the table.
fn linear_pack() -> BatteryParams {
    BatteryParams {
        cells: CELLS,
        capacity: CAPACITY,
        open_circuit_voltage: std::array::from_fn(|k| 3.5 + 0.07 * k as f64),
        series_resistance: R0,
        rc_resistance: R1,
        rc_capacitance: C1,
        cutoff_voltage: 3.3,
        initial_state_of_charge: 1.0,
    }
}

fn cell_line(s: f64) -> f64 {
    3.5 + 0.7 * s.clamp(0.0, 1.0)
}

/// A curved table (a LiPo's shape: steep at both ends).
fn curved_pack() -> BatteryParams {
    BatteryParams {
        open_circuit_voltage: [3.27, 3.61, 3.69, 3.73, 3.77, 3.79, 3.82, 3.87, 3.92, 3.97, 4.2],
        ..linear_pack()
    }
}

#[test]
fn a_constant_current_discharges_linearly_and_sags_as_the_rc_step_response() {
    let current = 20.0;
    let mut battery = Battery::new(linear_pack());
    battery.params.validate().unwrap();
    for k in 1..=600 {
        battery.step(current, 1.0).unwrap();
        let t = k as f64;
        let s = 1.0 - current * t / (3600.0 * CAPACITY);
        // s: a sum of 600 equal decrements of 1e-3, round-off 600 ulp of 1.
        assert!(
            (battery.state_of_charge - s).abs() <= 1e-13,
            "t = {t}: {}",
            battery.state_of_charge
        );
        let v = current * R1 * (1.0 - (-t / TAU).exp());
        // The exponential's recursion rounds once a step: 600 ulp of 0.3 V.
        assert!(
            (battery.rc_voltage - v).abs() <= 1e-13,
            "t = {t}: {} vs {v}",
            battery.rc_voltage
        );
        let voltage = CELLS as f64 * cell_line(s) - current * R0 - v;
        assert!(
            (battery.voltage() - voltage).abs() <= 1e-12,
            "t = {t}: {} vs {voltage}",
            battery.voltage()
        );
    }
}

#[test]
fn the_energy_drawn_is_the_integral_of_voltage_times_current() {
    // W(t) = I (n (3.5 t + 0.7 (s0 t - I t^2 / (2 3600 Q))) - I R0 t - I R1 (t - tau (1 - e^(-t/tau)))).
    let (current, t) = (15.0, 900.0);
    let mut battery = Battery::new(linear_pack());
    for _ in 0..900 {
        battery.step(current, 1.0).unwrap();
    }
    let n = CELLS as f64;
    let charge = current * t * t / (2.0 * 3600.0 * CAPACITY);
    let expected = current
        * (n * (3.5 * t + 0.7 * (t - charge))
            - current * R0 * t
            - current * R1 * (t - TAU * (1.0 - (-t / TAU).exp())));
    // A sum of 900 terms of about 800 J: round-off of about 1e-12 relative.
    assert!(
        (battery.energy_used - expected).abs() <= 1e-11 * expected,
        "{} vs {expected} J",
        battery.energy_used
    );
}

#[test]
fn on_a_curved_table_the_energy_is_the_quadrature_of_v_i_in_the_limit() {
    // The trapezoid rule on V I sampled every h has error O(h^2): at 1 ms
    // over 300 s, the curvature's term (the RC's e^(-t/tau) / tau^2 times V
    // I h^2 t / 12) is about 1e-9 J of 40 kJ; the table's corners add h^2
    // terms of the same size. The closed-form step must agree to 1e-9 relative.
    let (current, steps, h) = (30.0, 300_000, 1e-3);
    let mut exact = Battery::new(curved_pack());
    exact.step(current, 300.0).unwrap();
    let mut sampled = Battery::new(curved_pack());
    let mut quadrature = 0.0;
    let mut before = sampled.open_circuit_voltage() - current * R0;
    for _ in 0..steps {
        sampled.step(current, h).unwrap();
        let after = sampled.voltage();
        quadrature += 0.5 * (before + after) * current * h;
        before = after;
    }
    assert!(
        (exact.energy_used - quadrature).abs() <= 1e-9 * quadrature,
        "{} vs {quadrature} J",
        exact.energy_used
    );
    assert!((exact.energy_used - sampled.energy_used).abs() <= 1e-11 * quadrature);
}

#[test]
fn how_a_held_current_is_cut_into_steps_changes_only_round_off() {
    let mut one = Battery::new(curved_pack());
    one.step(40.0, 250.0).unwrap();
    let mut many = Battery::new(curved_pack());
    for _ in 0..1000 {
        many.step(40.0, 0.25).unwrap();
    }
    assert!((one.state_of_charge - many.state_of_charge).abs() <= 1e-13);
    assert!((one.rc_voltage - many.rc_voltage).abs() <= 1e-13);
    assert!((one.energy_used - many.energy_used).abs() <= 1e-11 * one.energy_used);
}

#[test]
fn the_voltage_recovers_as_the_rc_pair_relaxes_when_the_load_stops() {
    let mut battery = Battery::new(linear_pack());
    battery.step(20.0, 60.0).unwrap();
    let (v0, s) = (battery.rc_voltage, battery.state_of_charge);
    for k in 1..=120 {
        battery.step(0.0, 1.0).unwrap();
        let v = v0 * (-(k as f64) / TAU).exp();
        assert!(
            (battery.rc_voltage - v).abs() <= 1e-14,
            "{} vs {v}",
            battery.rc_voltage
        );
        assert_eq!(battery.state_of_charge, s);
        assert!((battery.voltage() - (CELLS as f64 * cell_line(s) - v)).abs() <= 1e-12);
    }
}

#[test]
fn below_the_cut_off_the_pack_says_so_and_beyond_empty_holds_the_first_voltage() {
    // A cut-off of 3.4 V per cell, 13.6 V for the pack.
    let mut battery = Battery::new(BatteryParams {
        cutoff_voltage: 3.4,
        ..linear_pack()
    });
    assert!(!battery.is_cut_off());
    // Half drawn at 20 A: 4 E = 15.4 V less the sag of 0.4 V (R0) and under
    // 0.3 V (the RC pair): above the cut-off.
    battery.step(20.0, 0.5 * 3600.0 * CAPACITY / 20.0).unwrap();
    assert!(!battery.is_cut_off(), "{} V", battery.voltage());
    // At 1 %: 4 E = 14.03 V less 0.7 V, below it.
    battery.step(20.0, 0.49 * 3600.0 * CAPACITY / 20.0).unwrap();
    assert!(battery.is_cut_off(), "{} V", battery.voltage());
    battery.step(20.0, 3600.0).unwrap();
    assert!(battery.state_of_charge < 0.0);
    assert_eq!(battery.open_circuit_voltage(), CELLS as f64 * 3.5);
}

#[test]
fn bad_parameters_and_currents_are_refused_naming_them() {
    let refused = |change: fn(&mut BatteryParams), why: &str| {
        let mut p = linear_pack();
        change(&mut p);
        let message = p.validate().unwrap_err();
        assert!(message.contains(why), "{message}");
    };
    refused(|p| p.capacity = -1.0, "capacity = -1 Ah is not finite and > 0");
    refused(|p| p.capacity = f64::NAN, "capacity = NaN Ah");
    refused(|p| p.cells = 0, "cells = 0");
    refused(
        |p| p.open_circuit_voltage[4] = 3.0,
        "open_circuit_voltage[5] = 3 V is not above open_circuit_voltage[4] = 3.71 V",
    );
    refused(
        |p| p.open_circuit_voltage[0] = -3.5,
        "open_circuit_voltage[1] = -3.5 V",
    );
    refused(
        |p| p.series_resistance = f64::INFINITY,
        "series_resistance = inf ohm",
    );
    refused(|p| p.rc_capacitance = 0.0, "rc_capacitance = 0 F");
    refused(
        |p| p.initial_state_of_charge = 1.5,
        "initial_state_of_charge = 1.5 is not in [0, 1]",
    );
    assert_eq!(OCV_POINTS, linear_pack().open_circuit_voltage.len());

    let mut battery = Battery::new(linear_pack());
    battery.step(10.0, 1.0).unwrap();
    let before = battery;
    for bad in [f64::NAN, f64::INFINITY] {
        let error = battery.step(bad, 1.0).unwrap_err();
        assert!(error.to_string().starts_with("current = "), "{error}");
        assert_eq!(battery, before, "a refused current changes nothing");
    }
}

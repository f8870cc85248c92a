//! The battery FMU (docs/battery.md) through the FMI instance the exported
//! functions drive: a constant-current discharge of the preset pack against
//! the closed forms (state of charge linear, the RC pair's step response,
//! the terminal voltage, the energy), the cut-off, the refusals naming the
//! variable, and the FMU state.

use hexacopter::fmi2::instance::Instance;
use hexacopter::fmi2::logger::Logger;
use hexacopter::fmi2::states::Interface;
use hexacopter::fmus::battery::{BatteryPack, TYPHOON_H_4S};
use hexacopter::variables::{Access, BaseType, Causality, FmuModel};
use std::ptr::null_mut;

const CAPACITY: f64 = 5.4; // Ah
const CELLS: f64 = 4.0;
const R0: f64 = TYPHOON_H_4S.series_resistance; // ohm
const R1: f64 = TYPHOON_H_4S.rc_resistance; // ohm
const C1: f64 = TYPHOON_H_4S.rc_capacitance; // F
const TAU: f64 = R1 * C1;

fn instance() -> Instance<BatteryPack> {
    let mut inst = Instance::new(
        Interface::CoSimulation,
        Logger::new(None, null_mut(), "test", false),
    );
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst
}

fn vr(name: &str) -> u32 {
    BatteryPack::variables()
        .into_iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn set(inst: &mut Instance<BatteryPack>, name: &str, value: f64) -> Result<(), String> {
    inst.set(
        BaseType::Real,
        &[vr(name)],
        &[value],
        |x: f64| x,
        Access::set_real,
    )
    .map(|_| ())
    .map_err(|e| e.message)
}

fn set_integer(inst: &mut Instance<BatteryPack>, name: &str, value: i32) -> Result<(), String> {
    inst.set(
        BaseType::Integer,
        &[vr(name)],
        &[value],
        |x: i32| x,
        Access::set_integer,
    )
    .map(|_| ())
    .map_err(|e| e.message)
}

fn get(inst: &Instance<BatteryPack>, name: &str) -> f64 {
    let v = BatteryPack::variables()
        .into_iter()
        .find(|v| v.name == name)
        .unwrap();
    v.access.real(&inst.model).unwrap()
}

fn initialized() -> Instance<BatteryPack> {
    let mut inst = instance();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// The preset's cell voltage, piecewise linear through its table.
fn cell_voltage(s: f64) -> f64 {
    let table = TYPHOON_H_4S.open_circuit_voltage;
    let at = (s * 10.0).clamp(0.0, 10.0);
    let k = (at as usize).min(9);
    table[k] + (table[k + 1] - table[k]) * (at - k as f64)
}

/// The integral of [`cell_voltage`] over s from `a` to `b` (V), exact: the
/// trapezoid of each piece of the table within [a, b].
fn cell_voltage_integral(a: f64, b: f64) -> f64 {
    (0..10)
        .map(|k| {
            let (lo, hi) = ((k as f64 / 10.0).max(a), ((k + 1) as f64 / 10.0).min(b));
            if hi > lo {
                0.5 * (cell_voltage(lo) + cell_voltage(hi)) * (hi - lo)
            } else {
                0.0
            }
        })
        .sum()
}

#[test]
fn the_preset_is_chen_and_rincon_moras_cell_on_a_healthy_typhoon_h_pack() {
    let p = TYPHOON_H_4S;
    p.validate().unwrap();
    for (k, &e) in p.open_circuit_voltage.iter().enumerate() {
        let s = k as f64 / 10.0;
        let fit = -1.031 * (-35.0 * s).exp() + 3.685 + 0.2156 * s - 0.1178 * s * s + 0.3201 * s * s * s;
        // Rounded to 0.1 mV.
        assert!((e - fit).abs() <= 0.5e-4, "s = {s}: {e} against {fit}");
    }
    // 5 mOhm a cell, four in series; the RC pair in Chen and Rincon-Mora's
    // proportion to it and with their time constant, to the rounding of
    // the values given.
    assert_eq!(p.series_resistance, 4.0 * 0.005);
    let r1 = p.series_resistance * 0.04669 / 0.07446;
    assert!((p.rc_resistance - r1).abs() < 0.5e-4, "{r1}");
    let tau = 0.04669 * 703.6;
    assert!(
        (p.rc_resistance * p.rc_capacitance / tau - 1.0).abs() < 1e-3,
        "{tau}"
    );
    assert_eq!((p.cells, p.capacity, p.cutoff_voltage), (4, 5.4, 3.3));
    // The energy of a full slow discharge, n Q times the mean of E: 81.6 Wh
    // against Yuneec's 79.9 Wh (14.8 V x 5.4 Ah), within 3 %.
    let mean: f64 = (0..10)
        .map(|k| 0.5 * (p.open_circuit_voltage[k] + p.open_circuit_voltage[k + 1]))
        .sum::<f64>()
        / 10.0;
    let energy = CELLS * CAPACITY * mean;
    println!("full slow discharge: {energy:.2} Wh");
    assert!((energy / 79.9 - 1.0).abs() < 0.03);
}

/// 10 A from full, 1 s communication steps for 600 s: the outputs at every
/// communication point against the closed forms.
#[test]
fn a_constant_current_discharge_matches_the_closed_form() {
    let mut inst = initialized();
    let current = 10.0;
    set(&mut inst, "current", current).unwrap();
    // The voltage feeds through: the drop over R0 shows before any step.
    assert!((get(&inst, "voltage") - (CELLS * 4.1029 - current * R0)).abs() < 1e-12);
    let (mut worst_s, mut worst_v, mut worst_rc, mut worst_w) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let h = 1.0;
    for k in 1..=600 {
        let t0 = (k - 1) as f64 * h;
        inst.do_step(t0, h).unwrap();
        let t = k as f64 * h;
        let s = 1.0 - current * t / (3600.0 * CAPACITY);
        let v = current * R1 * (1.0 - (-t / TAU).exp());
        let terminal = CELLS * cell_voltage(s) - current * R0 - v;
        worst_s = worst_s.max((get(&inst, "state_of_charge") - s).abs());
        worst_rc = worst_rc.max((get(&inst, "rc_voltage") - v).abs());
        worst_v = worst_v.max((get(&inst, "voltage") - terminal).abs());
        // The energy: I times the integral of the terminal voltage; the
        // open-circuit part, with s linear in t, is (dt/ds) times the
        // integral of the piecewise-linear E from s to 1.
        let open = CELLS * cell_voltage_integral(s, 1.0) * 3600.0 * CAPACITY / current;
        let rc = current * R1 * (t - TAU * (1.0 - (-t / TAU).exp()));
        let w = current * (open - current * R0 * t - rc);
        worst_w = worst_w.max((get(&inst, "energy_used") - w).abs() / w);
        assert_eq!(get(&inst, "cut_off"), 0.0);
        assert_eq!(inst.time(), t);
    }
    println!(
        "600 steps of 1 s at 10 A: state of charge within {worst_s:.1e}, RC voltage {worst_rc:.1e} V, \
         terminal voltage {worst_v:.1e} V, energy {worst_w:.1e} relative"
    );
    assert!(worst_s <= 1e-13);
    assert!(worst_rc <= 1e-13);
    assert!(worst_v <= 1e-12);
    assert!(worst_w <= 1e-12);
    // 600 s at 10 A: 1/6 h, 1.667 Ah of the 5.4 Ah.
    assert!((get(&inst, "state_of_charge") - (1.0 - 10.0 / 6.0 / 5.4)).abs() < 1e-13);
}

/// How the span is cut into communication steps changes nothing but round-off.
#[test]
fn the_state_does_not_depend_on_the_communication_step() {
    let run = |h: f64, n: usize| {
        let mut inst = initialized();
        set(&mut inst, "current", 25.0).unwrap();
        for k in 0..n {
            inst.do_step(k as f64 * h, h).unwrap();
        }
        ["state_of_charge", "rc_voltage", "energy_used", "voltage"].map(|name| get(&inst, name))
    };
    let coarse = run(10.0, 30);
    let fine = run(0.01, 30_000);
    for (a, b) in coarse.iter().zip(fine) {
        assert!((a - b).abs() <= 1e-9 * a.abs(), "{a} against {b}");
    }
}

/// At 10 A the preset reaches 3.3 V per cell at s = 0.082, after 1784.6 s;
/// the flag rises `cutoff_time` (10 s) later and then stays 1 with the load
/// gone.
#[test]
fn the_cut_off_latches_at_the_closed_form_time() {
    let mut inst = initialized();
    set(&mut inst, "current", 10.0).unwrap();
    let h = 0.01;
    let mut k = 0u32;
    while get(&inst, "cut_off") == 0.0 {
        inst.do_step(f64::from(k) * h, h).unwrap();
        k += 1;
        assert!(k < 300_000, "no cut-off");
    }
    let t = f64::from(k) * h;
    // The closed form: 4 E(s(t)) - I R0 - v(t) = 4 x 3.3, on E's first
    // segment; solved by bisection.
    let terminal = |t: f64| {
        let s = 1.0 - 10.0 * t / (3600.0 * CAPACITY);
        CELLS * cell_voltage(s) - 10.0 * R0 - 10.0 * R1 * (1.0 - (-t / TAU).exp())
    };
    let (mut lo, mut hi) = (1000.0, 1940.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if terminal(mid) < CELLS * 3.3 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    println!(
        "cut off at {t:.2} s (closed form {lo:.4} s), state of charge {:.4}",
        get(&inst, "state_of_charge")
    );
    let delay = hexacopter::fmus::battery::DEFAULT_CUTOFF_TIME;
    assert!(
        t >= lo + delay && t - (lo + delay) <= h + 1e-9,
        "{t} against {lo} + {delay}"
    );
    // The load gone, the voltage recovers above the cut-off, the flag stays.
    set(&mut inst, "current", 0.0).unwrap();
    for j in 0..1000 {
        inst.do_step(t + f64::from(j), 1.0).unwrap();
    }
    assert!(get(&inst, "voltage") > CELLS * 3.3, "{}", get(&inst, "voltage"));
    assert_eq!(get(&inst, "cut_off"), 1.0);
}

#[test]
fn a_pack_started_empty_is_cut_off_from_the_start() {
    let mut inst = instance();
    inst.enter_initialization_mode().unwrap();
    set(&mut inst, "initial_state_of_charge", 0.0).unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(get(&inst, "cut_off"), 1.0);
    assert_eq!(get(&inst, "voltage"), CELLS * 2.654);
}

#[test]
fn bad_parameters_are_refused_at_initialization_naming_them() {
    for (name, value, why) in [
        ("capacity", 0.0, "capacity = 0 Ah is not finite and > 0"),
        ("rc_capacitance", 0.0, "rc_capacitance = 0 F"),
        (
            "open_circuit_voltage_cell[5]",
            3.0,
            "open_circuit_voltage_cell[5] = 3 V is not above open_circuit_voltage_cell[4] = 3.7477 V",
        ),
        (
            "open_circuit_voltage_cell[11]",
            4.0170,
            "open_circuit_voltage_cell[11] = 4.017 V is not above open_circuit_voltage_cell[10]",
        ),
    ] {
        let mut inst = instance();
        inst.enter_initialization_mode().unwrap();
        set(&mut inst, name, value).unwrap();
        let error = inst.exit_initialization_mode().unwrap_err().message;
        println!("{name} = {value}: {error}");
        assert!(error.contains(why), "{name} = {value}: {error}");
    }
}

#[test]
fn bad_values_are_refused_when_set_naming_the_variable() {
    for (name, value) in [
        ("capacity", -1.0),
        ("initial_state_of_charge", 1.5),
        ("initial_state_of_charge", -0.1),
        ("series_resistance", -0.01),
        ("capacity", f64::NAN),
    ] {
        let mut inst = instance();
        inst.enter_initialization_mode().unwrap();
        let error = set(&mut inst, name, value).unwrap_err();
        println!("{name} = {value}: {error}");
        assert!(error.contains(name), "{name}: {error}");
    }
    for cells in [0, -1] {
        let mut inst = instance();
        inst.enter_initialization_mode().unwrap();
        let error = set_integer(&mut inst, "cells", cells).unwrap_err();
        assert!(error.contains("cells"), "{error}");
    }
    // A current that is not finite, refused by fmi2SetReal, changing nothing.
    let mut inst = initialized();
    set(&mut inst, "current", 5.0).unwrap();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let error = set(&mut inst, "current", bad).unwrap_err();
        assert!(
            error.contains("current") && error.contains("not a finite number"),
            "{error}"
        );
        assert_eq!(inst.model.current, 5.0);
    }
}

/// Reached without fmi2SetReal (a model set directly, as a crafted state
/// would), the step refuses the current naming it and changes nothing.
#[test]
fn the_step_refuses_a_current_that_is_not_finite() {
    let mut pack = BatteryPack::default();
    FmuModel::initialize(&mut pack, 0.0).unwrap();
    FmuModel::step(&mut pack, 0.0, 1.0).unwrap();
    let before = pack.clone();
    pack.current = f64::NAN;
    let error = FmuModel::step(&mut pack, 1.0, 1.0).unwrap_err();
    assert_eq!(error, "input current = NaN A is not finite");
    pack.current = before.current;
    assert_eq!(pack, before);
}

#[test]
fn a_rollback_replays_the_discharge_bit_for_bit() {
    let mut inst = initialized();
    set(&mut inst, "current", 30.0).unwrap();
    for k in 0..50 {
        inst.do_step(f64::from(k) * 0.1, 0.1).unwrap();
    }
    let saved = inst.get_fmu_state();
    let mut bytes = vec![0; inst.serialized_fmu_state_size(&saved).unwrap()];
    inst.serialize_fmu_state(&saved, &mut bytes).unwrap();
    let run = |inst: &mut Instance<BatteryPack>| {
        for k in 50..100 {
            inst.do_step(f64::from(k) * 0.1, 0.1).unwrap();
        }
        [
            "voltage",
            "state_of_charge",
            "energy_used",
            "rc_voltage",
            "open_circuit_voltage",
            "cut_off",
        ]
        .map(|name| get(inst, name).to_bits())
    };
    let original = run(&mut inst);
    let mut fresh = instance();
    let state = fresh.deserialize_fmu_state(&bytes).unwrap();
    fresh.set_fmu_state(&state).unwrap();
    assert_eq!(run(&mut fresh), original);
    assert_eq!(fresh.model, inst.model);
}

/// A state crafted with values no run gives is refused, naming the value.
#[test]
fn a_crafted_state_is_refused() {
    use hexacopter::fmi2::fmu_state::SerializableModel;
    let mut pack = BatteryPack::default();
    FmuModel::initialize(&mut pack, 0.0).unwrap();
    pack.check_restored().unwrap();
    // The pack's state is private: craft it through its serde form.
    let bytes = postcard::to_allocvec(&pack).unwrap();
    let soc = pack.battery().state_of_charge;
    let craft = |change: &dyn Fn(&mut BatteryPack)| {
        let mut p: BatteryPack = postcard::from_bytes(&bytes).unwrap();
        change(&mut p);
        p.check_restored()
    };
    assert_eq!(soc, 1.0);
    let error = craft(&|p| p.params.capacity = -1.0).unwrap_err();
    assert!(error.contains("capacity"), "{error}");
    let error = craft(&|p| p.params.open_circuit_voltage[3] = 5.0).unwrap_err();
    assert!(error.contains("open_circuit_voltage_cell[5]"), "{error}");
    // The pack's own state, reached through the encoding: the state of
    // charge is the first f64 after the parameters.
    let mut crafted: BatteryPack = postcard::from_bytes(&bytes).unwrap();
    let mut raw = postcard::to_allocvec(&crafted).unwrap();
    let one = 1.0f64.to_le_bytes();
    // The parameters hold 1.0 as initial_state_of_charge; the pack's state
    // of charge is the next 1.0 after the pack's own copy of them.
    let positions: Vec<usize> = (0..raw.len() - 8).filter(|&i| raw[i..i + 8] == one).collect();
    let last = *positions.last().expect("the state of charge 1.0 is in the bytes");
    raw[last..last + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    crafted = postcard::from_bytes(&raw).unwrap();
    assert!(crafted.battery().state_of_charge.is_nan());
    let error = crafted.check_restored().unwrap_err();
    assert_eq!(error, "state_of_charge = NaN is not finite");
}

#[test]
fn the_table_has_one_input_and_the_voltage_feeds_through_from_it() {
    let variables = BatteryPack::variables();
    let inputs: Vec<_> = variables
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .collect();
    assert_eq!(inputs.len(), 1);
    assert_eq!(inputs[0].name, "current");
    for v in variables.iter().filter(|v| v.causality == Causality::Output) {
        let expected: &[&str] = if v.name == "voltage" { &["current"] } else { &[] };
        assert_eq!(v.feedthrough, expected, "{}", v.name);
    }
    assert_eq!(BatteryPack::INFO.model_identifier, "Battery");
}

/// A sag shorter than `cutoff_time` under a peak load (150 A for 5 s drops
/// a full pack to 16.4 - 150 x 0.020 - v = 13.1 V and below, under 13.2 V)
/// is not a cut-off; the same load held past it is.
#[test]
fn a_short_sag_under_a_peak_load_is_no_cut_off() {
    let mut inst = initialized();
    let h = 0.01;
    let mut t = 0.0;
    let run = |inst: &mut _, current: f64, seconds: f64, t: &mut f64| {
        set(inst, "current", current).unwrap();
        for _ in 0..(seconds / h).round() as u32 {
            inst.do_step(*t, h).unwrap();
            *t += h;
        }
    };
    run(&mut inst, 150.0, 5.0, &mut t);
    assert!(get(&inst, "voltage") < CELLS * 3.3, "{}", get(&inst, "voltage"));
    run(&mut inst, 10.0, 60.0, &mut t);
    assert_eq!(get(&inst, "cut_off"), 0.0);
    run(&mut inst, 150.0, 9.9, &mut t);
    assert_eq!(get(&inst, "cut_off"), 0.0);
    run(&mut inst, 150.0, 0.2, &mut t);
    assert_eq!(get(&inst, "cut_off"), 1.0);
}

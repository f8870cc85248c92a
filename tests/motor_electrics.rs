//! The motors' electrics against their closed forms (docs/conventions.md,
//! "Motor electrics"): per motor the shaft torque `tau = eta C_tau w^2 + J
//! dw/dt`, the current `I = tau K_v + I_0`, the voltage `V = I R + w / K_v`,
//! and on the bus `I_bus = sum V I / (eta_esc V_bus)`. The expected values
//! are written out here from those formulas, not through the model's code.
//! Tolerances: rounding, a relative 1e-12 (a few dozen roundings of 1.1e-16
//! in sums of terms of one sign), unless said.

use hexacopter::model::{Airframe, MotorElectrics, MotorLag, ROTOR_COUNT};
use hexacopter::simulator::Simulator;

const KV: f64 = 100.0;
const R: f64 = 0.1;
const I0: f64 = 0.5;
const ESC: f64 = 0.95;
const BUS: f64 = 15.2;
const H: f64 = 1e-3;

fn electrics() -> MotorElectrics {
    MotorElectrics {
        kv: KV,
        resistance: R,
        no_load_current: I0,
        esc_efficiency: ESC,
        esc_current_max: 0.0,
    }
}

/// A 2.2 kg hexacopter with 9-inch propellers (the typhoon_h480 preset's
/// mass, geometry and thrust coefficient, the drag-torque coefficient of
/// docs/airframes.md's endurance system), the electrics and, optionally,
/// motor lag.
fn airframe(lag: bool) -> Airframe {
    Airframe {
        mass: 2.2,
        arm_length: 0.243,
        c_t: 8.54858e-6,
        c_tau: 0.016 * 8.54858e-6,
        inertia: [0.011, 0.015, 0.021],
        rotor_inertia: 6e-5,
        motor_speed_max: 1500.0,
        motor_electrics: electrics(),
        motor_time_constant: if lag {
            MotorLag {
                up: 0.0125,
                down: 0.025,
            }
        } else {
            MotorLag::default()
        },
        ..Airframe::default()
    }
}

/// A plant in mode 0 hovering at `speed` (rad/s) on rotor commands `speed`,
/// in the air without ground, on a bus of `BUS` V.
fn hovering(airframe: Airframe, speed: f64) -> Simulator {
    let mut sim = Simulator::default();
    sim.params.airframe = airframe;
    sim.params.ground_contact = false;
    sim.params.position0 = [0.0, 0.0, 10.0];
    sim.params.motor_speed0 = speed;
    sim.initialize(0.0).unwrap();
    sim.inputs.motor_speeds = [speed; ROTOR_COUNT];
    sim.surroundings.bus_voltage = BUS;
    sim
}

fn close(actual: f64, expected: f64, relative: f64) -> bool {
    (actual - expected).abs() <= relative * expected.abs().max(1e-300)
}

/// The positive root of `R K_v c w^2 + w / K_v - (V - R I_0) = 0`, the
/// steady speed at which a motor of drag-torque coefficient `c` needs `V`.
fn reachable(v: f64, c: f64) -> f64 {
    let (a, b, minus_c) = (R * KV * c, 1.0 / KV, v - R * I0);
    (-b + (b * b + 4.0 * a * minus_c).sqrt()) / (2.0 * a)
}

#[test]
fn the_hover_current_is_c_tau_w_squared_over_k_t_plus_the_no_load_current() {
    for lag in [false, true] {
        let a = airframe(lag);
        let w_h = a.hover_speed();
        let mut sim = hovering(a, w_h);
        for k in 0..100 {
            sim.step(k as f64 * H, H).unwrap();
        }
        let plant = sim.plant();
        // K_t = 1 / K_v, and in a steady hover dw/dt = 0.
        let current = a.c_tau * w_h * w_h * KV + I0;
        let voltage = current * R + w_h / KV;
        for (i, draw) in plant.motor_draws().iter().enumerate() {
            assert!(
                close(draw.current, current, 1e-12),
                "lag {lag}, motor {}: {}",
                i + 1,
                draw.current
            );
            assert!(close(draw.voltage, voltage, 1e-12), "{}", draw.voltage);
        }
        let power = 6.0 * voltage * current / ESC;
        assert!(
            close(plant.electrical_power(), power, 1e-12),
            "{}",
            plant.electrical_power()
        );
        assert!(close(plant.bus_current(), power / BUS, 1e-12));
        assert!(!plant.is_voltage_limited());
    }
}

#[test]
fn the_motors_power_is_the_shaft_power_and_the_losses() {
    // V I = I^2 R + w I / K_v = I^2 R + tau w + I_0 w / K_v: copper loss,
    // shaft power, no-load loss; here while the rotors spin up under lag.
    let a = airframe(true);
    let mut sim = hovering(a, 300.0);
    sim.inputs.motor_speeds = [500.0, 520.0, 540.0, 560.0, 580.0, 600.0];
    for k in 0..20 {
        sim.step(k as f64 * H, H).unwrap();
        let plant = sim.plant();
        let w = *plant.rotor_speeds();
        let rates = plant.derivative().rotors;
        for (i, draw) in plant.motor_draws().iter().enumerate() {
            let torque = a.c_tau * w[i] * w[i] + a.rotor_inertia * rates[i];
            let losses = draw.current * draw.current * R + I0 * w[i] / KV;
            assert!(rates[i] > 0.0);
            assert!(
                close(draw.power(), torque * w[i] + losses, 1e-12),
                "motor {}: {} against {}",
                i + 1,
                draw.power(),
                torque * w[i] + losses
            );
        }
    }
}

#[test]
fn a_speed_the_bus_cannot_give_is_limited_to_the_one_it_reaches() {
    // Without lag the rotor takes the command at once, up to the speed at
    // which it needs the whole bus.
    let a = airframe(false);
    let mut sim = hovering(a, 400.0);
    sim.inputs.motor_speeds = [1500.0, 400.0, 1500.0, 400.0, 1500.0, 400.0];
    sim.surroundings.health[2] = 0.5;
    sim.step(0.0, H).unwrap();
    let plant = sim.plant();
    let top = reachable(BUS, a.c_tau);
    let top_half = reachable(BUS, 0.5 * a.c_tau);
    let speeds = plant.rotor_speeds();
    assert!(close(speeds[0], top, 1e-12), "{} against {top}", speeds[0]);
    assert!(
        close(speeds[2], top_half, 1e-12),
        "{} against {top_half}",
        speeds[2]
    );
    assert_eq!(speeds[1], 400.0);
    assert!(plant.is_voltage_limited());
    let draw = plant.motor_draws()[0];
    assert!(close(draw.voltage, BUS, 1e-12), "{}", draw.voltage);
    // Every rotor at its top speed: the thrust available.
    let available: f64 = [1.0, 1.0, 0.5, 1.0, 1.0, 1.0]
        .iter()
        .map(|eta| eta * a.c_t * reachable(BUS, eta * a.c_tau).powi(2))
        .sum();
    assert!(close(plant.thrust_available(), available, 1e-12));
}

#[test]
fn a_motor_with_lag_never_needs_more_than_the_bus() {
    // Spinning up from 300 rad/s toward a command above what the bus gives:
    // the lag asks for more current than the bus drives at first, and the
    // speed creeps to the reachable one; the voltage the motor needs stays
    // at most the bus's all along (to RK4's error in the rate, which the
    // voltage carries through J R K_v).
    let a = airframe(true);
    let mut sim = hovering(a, 300.0);
    sim.inputs.motor_speeds = [1500.0; ROTOR_COUNT];
    let top = reachable(BUS, a.c_tau);
    let mut limited_steps = 0;
    for k in 0..1000 {
        sim.step(k as f64 * H, H).unwrap();
        let plant = sim.plant();
        let draw = plant.motor_draws()[0];
        assert!(
            draw.voltage <= BUS * (1.0 + 1e-12),
            "step {k}: {} V",
            draw.voltage
        );
        assert!(plant.rotor_speeds()[0] <= top * (1.0 + 1e-12));
        limited_steps += usize::from(plant.is_voltage_limited());
    }
    assert_eq!(limited_steps, 1000);
    // After 1 s (80 time constants of the lag) the speed is the reachable one.
    let w = sim.plant().rotor_speeds()[0];
    assert!(close(w, top, 1e-9), "{w} against {top}");
}

#[test]
fn with_an_ideal_supply_the_bus_changes_nothing() {
    // motor_kv = 0: the other electrical parameters and the bus voltage are
    // read by nothing; the flight is the same bit for bit, the outputs 0.
    let fly = |electrics: MotorElectrics, bus: f64| {
        let a = Airframe {
            motor_electrics: electrics,
            ..airframe(false)
        };
        let mut sim = hovering(a, a.hover_speed());
        sim.surroundings.bus_voltage = bus;
        sim.inputs.motor_speeds = [600.0, 680.0, 690.0, 610.0, 670.0, 1500.0];
        for k in 0..500 {
            sim.step(k as f64 * H, H).unwrap();
        }
        assert_eq!(sim.plant().bus_current(), 0.0);
        assert_eq!(sim.plant().electrical_power(), 0.0);
        assert!(!sim.plant().is_voltage_limited());
        sim.plant().vehicle_state().to_array().map(f64::to_bits)
    };
    let ideal = fly(MotorElectrics::default(), 14.8);
    let unused = MotorElectrics {
        kv: 0.0,
        ..electrics()
    };
    assert_eq!(fly(unused, 0.0), ideal);
    assert_eq!(fly(MotorElectrics::default(), 3.0), ideal);
}

#[test]
fn bad_electrical_parameters_are_refused_by_name() {
    for (change, name) in [
        (
            MotorElectrics {
                kv: -1.0,
                ..electrics()
            },
            "motor_kv",
        ),
        (
            MotorElectrics {
                resistance: f64::NAN,
                ..electrics()
            },
            "motor_resistance",
        ),
        (
            MotorElectrics {
                no_load_current: -0.1,
                ..electrics()
            },
            "motor_no_load_current",
        ),
        (
            MotorElectrics {
                esc_efficiency: 0.0,
                ..electrics()
            },
            "esc_efficiency",
        ),
        (
            MotorElectrics {
                esc_efficiency: 1.5,
                ..electrics()
            },
            "esc_efficiency",
        ),
    ] {
        let mut sim = Simulator::default();
        sim.params.airframe.motor_electrics = change;
        let message = sim.initialize(0.0).unwrap_err().to_string();
        assert!(message.contains(name), "{message}");
    }
}

#[test]
fn an_esc_current_limit_bounds_the_spin_up_and_the_top_speed() {
    // With I_max = 20 A: from rest toward a command above what the bus
    // gives, each motor takes at most 20 A (where the bus alone would let
    // the stall current V_bus / R = 152 A through), and the speed settles
    // where the drag torque takes 20 A, sqrt((I_max - I_0) / (K_v C_tau)),
    // below the voltage's reachable speed.
    let i_max = 20.0;
    let a = Airframe {
        motor_electrics: MotorElectrics {
            esc_current_max: i_max,
            ..electrics()
        },
        ..airframe(true)
    };
    let mut sim = hovering(a, 0.0);
    sim.inputs.motor_speeds = [1500.0; ROTOR_COUNT];
    let top = ((i_max - I0) / (KV * a.c_tau)).sqrt();
    assert!(top < reachable(BUS, a.c_tau));
    // Near the top the torque to spare, C_tau (top^2 - w^2) ~ 2 C_tau top (top - w),
    // sets a time constant J_r / (2 C_tau top) = 0.18 s: 3 s leave 1e-7 of it.
    for k in 0..3000 {
        sim.step(k as f64 * H, H).unwrap();
        let draw = sim.plant().motor_draws()[0];
        assert!(
            draw.current <= i_max * (1.0 + 1e-12),
            "step {k}: {} A",
            draw.current
        );
        assert!(
            draw.voltage <= BUS * (1.0 + 1e-12),
            "step {k}: {} V",
            draw.voltage
        );
    }
    let w = sim.plant().rotor_speeds()[0];
    assert!(close(w, top, 1e-6), "{w} against {top}");
    assert!(sim.plant().is_voltage_limited());
}

//! A lost (or partly lost) propeller against closed forms: `rotor_health[i]`
//! = eta_i is the fraction of propeller i left, so it scales the thrust, the
//! drag torque and the propeller's share `J_p = J_r - J_m` of the rotor's
//! inertia, while the motor's own spinning parts (`J_m`) keep turning at the
//! commanded speed: `J_m = f_m J_r` with `f_m` = `J_r_motor_fraction`. Each
//! rotor's inertia is `J_i = J_m + eta_i J_p`, and
//!
//! `J dnu/dt = tau - nu x (J nu) - nu x (0, 0, h) - (0, 0, dh/dt)`,
//! `h = sum_i s_i J_i w_i`, `dh/dt = sum_i s_i J_i dw_i/dt`
//!
//! (docs/conventions.md; the paper's eqs. 27-29 with its gyroscopic sign
//! corrected). The expected values here are written out by hand from
//! conventions.md's eqs. (18), (19), (21) and Euler's equations, not through
//! the model's code. Tolerances: rounding (a relative 1e-14 of the largest
//! term, a dozen roundings of 1.1e-16 with margin) or RK4's error, derived
//! where used.

mod common;

use hexacopter::model::jacobian::{self, INPUT_COUNT};
use hexacopter::model::rigid_body::rotation_matrix;
use hexacopter::model::{Airframe, Hexacopter, MotorLag, RigidBodyState, ROTOR_COUNT, VEHICLE_STATE_COUNT};
use hexacopter::simulator::Simulator;
use nalgebra::Vector3;

const TAU_UP: f64 = 0.0125;
const TAU_DOWN: f64 = 0.025;
const H: f64 = 1e-3;
/// Spins s_i of conventions.md: motors 1, 3, 5 counter-clockwise (+1).
const SPINS: [f64; ROTOR_COUNT] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
const SPEEDS: [f64; ROTOR_COUNT] = [300.0, 250.0, 280.0, 310.0, 260.0, 290.0];
const RATES: [f64; 3] = [0.7, -0.4, 0.2];

/// The default airframe with the fraction `motor_share` of J_r in the motor
/// (the tests use 0.4, so that both shares show, and 0), optionally with
/// motor lag.
fn airframe(motor_share: f64, lag: bool) -> Airframe {
    let a = Airframe::default();
    Airframe {
        motor_inertia_fraction: motor_share,
        motor_time_constant: if lag {
            MotorLag {
                up: TAU_UP,
                down: TAU_DOWN,
            }
        } else {
            MotorLag::default()
        },
        ..a
    }
}

/// Rotor i's inertia with health eta_i: the motor's part and what is left of
/// the propeller's (kg m^2).
fn rotor_inertia(a: &Airframe, eta: f64) -> f64 {
    let f = a.motor_inertia_fraction;
    f * a.rotor_inertia + eta * (1.0 - f) * a.rotor_inertia
}

/// tau_roll, tau_pitch, tau_yaw of eqs. (18), (19), (21) with each squared
/// speed weighted by its health, written out as conventions.md prints them.
fn rotor_torques(a: &Airframe, w: &[f64; ROTOR_COUNT], eta: &[f64; ROTOR_COUNT]) -> Vector3<f64> {
    let u: [f64; ROTOR_COUNT] = std::array::from_fn(|i| eta[i] * w[i] * w[i]);
    let (l, c_t, c_tau) = (a.arm_length, a.c_t, a.c_tau);
    Vector3::new(
        l * c_t * (-u[1] + u[4] + (-u[0] - u[2] + u[3] + u[5]) / 2.0),
        l * c_t * (3.0f64.sqrt() / 2.0) * (-u[0] + u[2] + u[3] - u[5]),
        c_tau * (-u[0] + u[1] - u[2] + u[3] - u[4] + u[5]),
    )
}

/// Euler's equations solved for dnu/dt, term by term, with the rotor
/// momentum `h` and its rate `h_rate` along body z, and the bound on the
/// rounding of each component: 1e-14 of the sum of the terms' magnitudes.
fn body_acceleration(
    a: &Airframe,
    tau: Vector3<f64>,
    nu: [f64; 3],
    h: f64,
    h_rate: f64,
) -> ([f64; 3], [f64; 3]) {
    let [jx, jy, jz] = a.inertia;
    let [p, q, r] = nu;
    let terms = [
        [tau.x, -(jz - jy) * q * r, -q * h, 0.0],
        [tau.y, -(jx - jz) * r * p, p * h, 0.0],
        [tau.z, -(jy - jx) * p * q, 0.0, -h_rate],
    ];
    let j = [jx, jy, jz];
    let value = std::array::from_fn(|k| terms[k].iter().sum::<f64>() / j[k]);
    let bound = std::array::from_fn(|k| 1e-14 * terms[k].iter().map(|t| t.abs()).sum::<f64>() / j[k]);
    (value, bound)
}

/// A Model Exchange simulator (mode 0, no ground) at a tilted attitude with
/// body rates `RATES`, the rotor states at `rotors` and the commands `command`,
/// health `eta`: its state derivatives, as `fmi2GetDerivatives` returns them.
fn model_exchange_derivatives(
    a: Airframe,
    rotors: &[f64; ROTOR_COUNT],
    command: &[f64; ROTOR_COUNT],
    eta: &[f64; ROTOR_COUNT],
) -> [f64; VEHICLE_STATE_COUNT] {
    let mut sim = Simulator::default();
    sim.params.airframe = a;
    sim.params.ground_contact = false;
    sim.params.position0 = [0.0, 0.0, 50.0];
    sim.initialize(0.0).unwrap();
    let q = common::quat(0.3, -0.2, 0.5);
    let body = RigidBodyState {
        position: Vector3::new(0.0, 0.0, 50.0),
        velocity: Vector3::new(0.5, -0.3, 1.0),
        attitude: q,
        rates: Vector3::from(RATES),
    };
    let mut x = [0.0; VEHICLE_STATE_COUNT];
    x[..13].copy_from_slice(&body.to_array());
    x[13..].copy_from_slice(rotors);
    sim.set_continuous_states(&x).unwrap();
    sim.inputs.motor_speeds = *command;
    sim.surroundings.health = *eta;
    sim.derivatives()
}

fn assert_rates_match(got: &[f64], want: [f64; 3], bound: [f64; 3], what: &str) {
    for k in 0..3 {
        assert!(
            (got[k] - want[k]).abs() <= bound[k],
            "{what}: d{}/dt = {}, expected {} (bound {:e})",
            ["p", "q", "r"][k],
            got[k],
            want[k],
            bound[k]
        );
    }
}

#[test]
fn euler_equation_with_a_lost_propeller_matches_the_hand_computed_rates() {
    // Without motor lag (dh/dt = 0): the lost propeller takes its thrust, its
    // drag torque and its share of h. Without that share the gyroscopic term
    // differs by nu x (0, 0, J_p w_1), here ~0.13 rad/s^2 on q: eleven
    // orders above the bound.
    for motor_share in [0.0, 0.4] {
        let a = airframe(motor_share, false);
        for eta in [[0.0, 1.0, 1.0, 1.0, 1.0, 1.0], [1.0, 1.0, 0.5, 1.0, 0.25, 0.0]] {
            let d = model_exchange_derivatives(a, &SPEEDS, &SPEEDS, &eta);
            let h: f64 = (0..ROTOR_COUNT)
                .map(|i| SPINS[i] * rotor_inertia(&a, eta[i]) * SPEEDS[i])
                .sum();
            let (want, bound) = body_acceleration(&a, rotor_torques(&a, &SPEEDS, &eta), RATES, h, 0.0);
            assert_rates_match(
                &d[10..13],
                want,
                bound,
                &format!("J_m = {motor_share} J_r, eta {eta:?}"),
            );
        }
    }
}

#[test]
fn the_reaction_of_a_motor_without_propeller_is_its_own_inertia_times_its_acceleration() {
    // Motor lag on, rotor states away from their commands (some speeding up,
    // some slowing down): dh/dt = sum_i s_i J_i (c_i - w_i) / tau_i, with
    // rotor 1's J_1 = J_m alone.
    let a = airframe(0.4, true);
    let command = [350.0, 200.0, 330.0, 260.0, 300.0, 240.0];
    for eta in [[0.0, 1.0, 1.0, 1.0, 1.0, 1.0], [0.5, 1.0, 1.0, 0.0, 1.0, 1.0]] {
        let d = model_exchange_derivatives(a, &SPEEDS, &command, &eta);
        let rate = |i: usize| {
            let tau = if command[i] > SPEEDS[i] { TAU_UP } else { TAU_DOWN };
            (command[i] - SPEEDS[i]) / tau
        };
        let h: f64 = (0..ROTOR_COUNT)
            .map(|i| SPINS[i] * rotor_inertia(&a, eta[i]) * SPEEDS[i])
            .sum();
        let h_rate: f64 = (0..ROTOR_COUNT)
            .map(|i| SPINS[i] * rotor_inertia(&a, eta[i]) * rate(i))
            .sum();
        let (want, bound) = body_acceleration(&a, rotor_torques(&a, &SPEEDS, &eta), RATES, h, h_rate);
        assert_rates_match(&d[10..13], want, bound, &format!("eta {eta:?}"));
        for i in 0..ROTOR_COUNT {
            assert!(
                (d[13 + i] - rate(i)).abs() <= 1e-12 * rate(i).abs(),
                "rotor {}",
                i + 1
            );
        }
    }
}

/// Earth-frame angular momentum Q(q) (J nu + (0, 0, h)) of body and rotors.
fn angular_momentum(plant: &Hexacopter) -> Vector3<f64> {
    let s = plant.state();
    let j_nu = Vector3::from(plant.airframe().inertia).component_mul(&s.rates);
    rotation_matrix(&s.attitude) * (j_nu + Vector3::new(0.0, 0.0, plant.rotor_momentum()))
}

/// A plant high up, ground off, no gravity and no drag torque, motor lag on,
/// tumbling, the rotors at `w0`.
fn tumbling_without_torques(w0: f64) -> Hexacopter {
    tumbling(
        Airframe {
            g: 0.0,
            c_tau: 0.0,
            ..airframe(0.4, true)
        },
        w0,
    )
}

/// A plant of airframe `a` high up, ground off, tumbling, the rotors at `w0`.
fn tumbling(a: Airframe, w0: f64) -> Hexacopter {
    let mut plant = common::plant(a, RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 100.0)));
    plant.ground.enabled = false;
    plant.set_rotor_states(&[w0; ROTOR_COUNT]);
    plant.set_state(RigidBodyState {
        rates: Vector3::new(0.8, -0.5, 0.3),
        attitude: common::quat(0.4, -0.3, 1.2),
        ..*plant.state()
    });
    plant
}

#[test]
fn propellers_that_come_off_take_their_momentum_and_the_rest_is_conserved() {
    // No gravity, no drag torque; the counter-clockwise rotors 1, 3, 5 all
    // lose the same fraction of their propellers, so their thrust moments
    // still cancel (as do those of 2, 4, 6): nothing external acts, before
    // or after. At the loss the body's rates do not jump (the propellers fly
    // off with their own momentum and push nothing on the body), so the
    // total momentum Q(q) (J nu + h) drops by exactly what they carried away,
    // Q(q) (0, 0, (1 - eta) J_p (w_1 + w_3 + w_5)); after it, with the motors
    // still spinning up and down, it is conserved again, which needs the
    // motors' reaction dh/dt to use the same inertias as h.
    for eta in [0.0, 0.5] {
        let mut plant = tumbling_without_torques(250.0);
        plant
            .set_rotor_speeds(&[400.0, 100.0, 400.0, 100.0, 400.0, 100.0])
            .unwrap();
        let l0 = angular_momentum(&plant);
        let mut worst: f64 = 0.0;
        for _ in 0..500 {
            plant.advance(H);
            worst = worst.max((angular_momentum(&plant) - l0).norm() / l0.norm());
        }
        let rates = plant.state().rates;
        let w = *plant.rotor_speeds();
        let before = angular_momentum(&plant);
        let mut surroundings = *plant.surroundings();
        surroundings.health = [eta, 1.0, eta, 1.0, eta, 1.0];
        plant.set_surroundings(&surroundings);
        let a = plant.airframe();
        let carried = (1.0 - eta) * (1.0 - a.motor_inertia_fraction) * a.rotor_inertia * (w[0] + w[2] + w[4]);
        let expected = before - rotation_matrix(&plant.state().attitude) * Vector3::new(0.0, 0.0, carried);
        let after = angular_momentum(&plant);
        assert_eq!(plant.state().rates, rates, "the body's rates do not jump");
        // A few roundings of terms of |L| ~ 0.2 kg m^2/s.
        assert!(
            (after - expected).norm() <= 1e-14 * l0.norm(),
            "eta {eta}: L after the loss {after:?}, expected {expected:?}"
        );
        plant
            .set_rotor_speeds(&[150.0, 350.0, 150.0, 350.0, 150.0, 350.0])
            .unwrap();
        for _ in 0..1500 {
            plant.advance(H);
            worst = worst.max((angular_momentum(&plant) - after).norm() / after.norm());
        }
        // As in vehicle_closed_forms.rs: RK4's local error with rates ~1 rad/s
        // and time constants of 12.5-25 ms is ~(h / tau)^5 / 120 ~ 3e-8 of the
        // rotor transient's share of L, decaying with it; 1e-7 for margin.
        println!("eta {eta}: L drops by {carried:e} kg m^2/s at the loss; worst drift otherwise {worst:e} (tol 1e-7)");
        assert!(worst < 1e-7, "eta {eta}: angular momentum drift {worst:e}");
    }
}

#[test]
fn a_motor_without_its_propeller_turns_the_body_by_its_own_inertia_alone() {
    // Level, at rest, no gravity, no drag torque; rotors 1, 3, 5 have lost
    // (part of) their propellers and spin up from 0 to 300 rad/s, 2, 4, 6
    // stay stopped; the thrusts of 1, 3, 5 are equal and their moments
    // cancel. Only the motors' reaction acts: Jz r = -3 J_i w(t), with J_i
    // = J_m + eta J_p and w(t) = 300 (1 - e^(-t / tau_up)).
    for eta in [0.0, 0.5] {
        let mut plant = tumbling_without_torques(0.0);
        plant.set_state(RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 100.0)));
        let mut surroundings = *plant.surroundings();
        surroundings.health = [eta, 1.0, eta, 1.0, eta, 1.0];
        plant.set_surroundings(&surroundings);
        plant
            .set_rotor_speeds(&[300.0, 0.0, 300.0, 0.0, 300.0, 0.0])
            .unwrap();
        let a = *plant.airframe();
        let j_i = rotor_inertia(&a, eta);
        let mut worst: f64 = 0.0;
        for k in 1..=100 {
            plant.advance(H);
            let t = k as f64 * H;
            let w = 300.0 * (1.0 - (-t / TAU_UP).exp());
            let expected = -3.0 * j_i * w / a.inertia[2];
            // r + h / Jz is a linear invariant of the ODE, which RK4 keeps to
            // rounding; what is left is RK4's error in w, whose relative
            // error for the lag after t is 2 (t / tau) (h / tau)^4 / 120 of
            // the transient 300 e^(-t / tau) (vehicle_closed_forms.rs).
            let x = H / TAU_UP;
            let w_error = 300.0 * (-t / TAU_UP).exp() * 2.0 * (t / TAU_UP) * x.powi(4) / 120.0;
            let bound = 3.0 * j_i * w_error / a.inertia[2] + 1e-12 * expected.abs();
            let r = plant.state().rates.z;
            assert!(
                (r - expected).abs() <= bound,
                "eta {eta}, t = {t}: r {r}, expected {expected}"
            );
            worst = worst.max((r - expected).abs());
        }
        println!(
            "eta {eta}: r at 0.1 s {:e} rad/s, worst |r - closed form| {worst:e}",
            plant.state().rates.z
        );
    }
}

#[test]
fn the_tangents_along_the_health_match_central_differences() {
    // Motor lag on, tumbling, rotors away from their commands: the health
    // enters the thrust, the torques, h (gyroscopic term) and dh/dt, all
    // linearly, so central differences have no truncation error and only
    // rounding is left: ~1e-16 |f| / step ~ 1e-10 of the column's norm.
    let mut plant = tumbling(airframe(0.4, true), 280.0);
    plant.set_rotor_speeds(&SPEEDS).unwrap();
    let base = [0.5, 0.9, 0.3, 0.95, 0.7, 0.6];
    let derivative = |plant: &mut Hexacopter, eta: [f64; ROTOR_COUNT]| {
        let mut s = *plant.surroundings();
        s.health = eta;
        plant.set_surroundings(&s);
        plant.derivative().to_array()
    };
    let step = 1e-4;
    for i in 0..ROTOR_COUNT {
        let (mut up, mut down) = (base, base);
        up[i] += step;
        down[i] -= step;
        let (fp, fm) = (derivative(&mut plant, up), derivative(&mut plant, down));
        let fd: Vec<f64> = fp.iter().zip(&fm).map(|(p, m)| (p - m) / (2.0 * step)).collect();
        derivative(&mut plant, base);
        let mut seed = [0.0; INPUT_COUNT];
        seed[INPUT_COUNT - ROTOR_COUNT + i] = 1.0;
        let exact = jacobian::directional_derivative(&plant, &[0.0; VEHICLE_STATE_COUNT], &seed).derivatives;
        let norm = exact.iter().map(|v| v * v).sum::<f64>().sqrt();
        let error = common::max_abs_diff(&exact, &fd);
        assert!(
            error <= 1e-8 * norm.max(1.0),
            "rotor_health[{}]: error {error:e}, norm {norm:e}",
            i + 1
        );
        // The body rates' rows carry the gyroscopic and reaction terms.
        assert!(exact[10..13].iter().any(|v| *v != 0.0), "rotor_health[{}]", i + 1);
    }
}

#[test]
fn a_motor_fraction_outside_0_to_1_is_refused() {
    for (motor_inertia_fraction, ok) in [(0.0, true), (1.0, true), (1.5, false), (-0.1, false)] {
        let result = Airframe {
            motor_inertia_fraction,
            ..Airframe::default()
        }
        .validate();
        assert_eq!(
            result.is_ok(),
            ok,
            "J_r_motor_fraction = {motor_inertia_fraction}"
        );
        if let Err(e) = result {
            assert_eq!(e.name(), "J_r_motor_fraction");
        }
    }
}

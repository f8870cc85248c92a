//! The effects beyond the paper against their closed forms: motor lag, the
//! rotor angular-momentum rate, body drag, external force, rotor health, and
//! the ideal IMU. Each tolerance is derived from the integrator (RK4, 1 ms)
//! or from rounding, as stated where it is used.

mod common;

use hexacopter::control::ControlMode;
use hexacopter::model::rigid_body::rotation_matrix;
use hexacopter::model::{Airframe, Hexacopter, MotorLag, RigidBodyState, Surroundings, ROTOR_COUNT};
use hexacopter::simulator::Simulator;
use nalgebra::Vector3;

const TAU_UP: f64 = 0.0125;
const TAU_DOWN: f64 = 0.025;
const H: f64 = 1e-3;

fn with_lag() -> Airframe {
    Airframe {
        motor_time_constant: MotorLag {
            up: TAU_UP,
            down: TAU_DOWN,
        },
        ..Airframe::default()
    }
}

/// A plant high up, ground off, rotors at `w0`.
fn flying(airframe: Airframe, w0: f64) -> Hexacopter {
    let mut plant = common::plant(airframe, RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 100.0)));
    plant.ground.enabled = false;
    plant.set_rotor_states(&[w0; ROTOR_COUNT]);
    plant
}

/// Bound on RK4's global relative error for dy/dt = -y / tau after time t
/// with step h: its amplification per step is e^-x (1 + x^5/120 + O(x^6)),
/// x = h / tau, so after t / h steps the relative error is t/tau x^4 / 120;
/// twice that covers the O(x^6) terms at x <= 0.08.
fn rk4_lag_error(t: f64, tau: f64) -> f64 {
    let x = H / tau;
    2.0 * (t / tau) * x.powi(4) / 120.0
}

#[test]
fn motor_step_response_follows_the_first_order_lag_up_and_down() {
    for (w0, c, tau) in [(200.0, 400.0, TAU_UP), (400.0, 100.0, TAU_DOWN)] {
        let mut plant = flying(with_lag(), w0);
        plant.set_rotor_speeds(&[c; ROTOR_COUNT]).unwrap();
        let mut worst: f64 = 0.0;
        for k in 1..=200 {
            plant.advance(H);
            let t = k as f64 * H;
            let expected = c + (w0 - c) * (-t / tau).exp();
            let tolerance = (w0 - c).abs() * (-t / tau).exp() * rk4_lag_error(t, tau) + 1e-12 * c;
            for &w in plant.rotor_speeds() {
                assert!(
                    (w - expected).abs() <= tolerance,
                    "t = {t}: w = {w}, expected {expected}"
                );
                worst = worst.max((w - expected).abs());
            }
        }
        println!("step {w0} -> {c} rad/s, tau {tau} s: worst |w - closed form| {worst:e} rad/s");
    }
}

#[test]
fn without_motor_dynamics_the_rotors_take_the_command_at_once() {
    let mut plant = flying(Airframe::default(), 0.0);
    plant.set_rotor_speeds(&[300.0; ROTOR_COUNT]).unwrap();
    assert_eq!(plant.rotor_speeds(), &[300.0; ROTOR_COUNT]);
    assert_eq!(plant.vehicle_state().rotors, [300.0; ROTOR_COUNT]);
}

/// Earth-frame angular momentum Q(q) (J nu + h e3) of body and rotors.
fn angular_momentum(plant: &Hexacopter) -> Vector3<f64> {
    let s = plant.state();
    let j_nu = Vector3::from(plant.airframe().inertia).component_mul(&s.rates);
    rotation_matrix(&s.attitude) * (j_nu + Vector3::new(0.0, 0.0, plant.rotor_momentum()))
}

#[test]
fn angular_momentum_is_conserved_while_the_rotors_spin_up_unequally() {
    // g = 0 and C_tau = 0, odd rotors (CCW) and even rotors (CW) commanded to
    // different speeds: at every instant w1 = w3 = w5 and w2 = w4 = w6, so the
    // thrust torques cancel and there is no drag torque; what changes h is the
    // motors' own torque, whose reaction -dh/dt acts on the body.
    let airframe = Airframe {
        g: 0.0,
        c_tau: 0.0,
        ..with_lag()
    };
    let mut plant = flying(airframe, 250.0);
    plant.set_state(RigidBodyState {
        rates: Vector3::new(0.8, -0.5, 0.3),
        attitude: common::quat(0.4, -0.3, 1.2),
        ..*plant.state()
    });
    let l0 = angular_momentum(&plant);
    plant
        .set_rotor_speeds(&[400.0, 100.0, 400.0, 100.0, 400.0, 100.0])
        .unwrap();
    let h0 = plant.rotor_momentum();
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        plant.advance(H);
        worst = worst.max((angular_momentum(&plant) - l0).norm() / l0.norm());
    }
    let h = plant.rotor_momentum();
    // h went from 0 to 3 J_r (400 - 100) = 0.03 kg m^2/s, comparable to |L|.
    assert!(
        (h - h0 - 900.0 * airframe.rotor_inertia).abs() < 1e-9,
        "h {h0} -> {h}"
    );
    // RK4's local error for rates ~1 rad/s and rotor time constants 12.5-25
    // ms is ~(h / tau)^5 / 120 ~ 3e-8 of the rotor transient's share of L in
    // its first steps, decaying with it: ~1e-8 of |L| at most; 1e-7 for margin.
    println!("spin-up 250 -> 400/100 rad/s: worst relative drift of |L| {worst:e} (tol 1e-7)");
    assert!(worst < 1e-7, "angular momentum drift {worst:e}");
}

#[test]
fn spinning_the_rotors_up_turns_the_body_the_other_way() {
    // Level, at rest, only CCW rotors (s = +1) spun up, thrust torques
    // balanced by symmetry: the yaw rate is r = -(h - h0) / Jzz exactly.
    let airframe = Airframe {
        g: 0.0,
        c_tau: 0.0,
        ..with_lag()
    };
    let mut plant = flying(airframe, 0.0);
    plant
        .set_rotor_speeds(&[300.0, 0.0, 300.0, 0.0, 300.0, 0.0])
        .unwrap();
    for k in 1..=100 {
        plant.advance(H);
        let h = plant.rotor_momentum();
        let r = plant.state().rates.z;
        let expected = -h / airframe.inertia[2];
        assert!(
            (r - expected).abs() <= 1e-12 * expected.abs().max(1e-6),
            "t = {} ms: r {r}, expected {expected}",
            k
        );
    }
    assert!(plant.state().rates.z < -0.05, "the body turned clockwise");
}

#[test]
fn a_falling_vehicle_with_body_drag_follows_the_tanh_law_to_its_terminal_speed() {
    // Level, rotors stopped, Cd_z: m dv/dt = -m g + Cd_z v^2 (falling), so
    // v(t) = -v_t tanh(g t / v_t) with v_t = sqrt(m g / Cd_z).
    let airframe = Airframe {
        body_drag: [0.3, 0.3, 0.5],
        ..Airframe::default()
    };
    let (m, g) = (airframe.mass, airframe.g);
    let v_t = (m * g / 0.5).sqrt();
    let mut plant = flying(airframe, 0.0);
    let mut worst: f64 = 0.0;
    for k in 1..=10_000 {
        plant.advance(H);
        let t = k as f64 * H;
        let expected = -v_t * (g * t / v_t).tanh();
        worst = worst.max((plant.state().velocity.z - expected).abs());
    }
    // RK4 on a smooth scalar ODE with time scale v_t / g = 1.1 s at h = 1 ms:
    // global error ~ (h g / v_t)^4 v_t ~ 1e-11 m/s; rounding over 1e4 steps ~1e-12.
    println!("terminal speed {v_t} m/s: worst |vz - closed form| {worst:e} m/s");
    assert!(worst < 1e-9, "worst {worst:e}");
    assert!((plant.state().velocity.z + v_t).abs() < 1e-6 * v_t);
}

#[test]
fn an_external_force_of_m_g_holds_a_vehicle_with_stopped_rotors() {
    let airframe = Airframe::default();
    let mut plant = flying(airframe, 0.0);
    plant.set_surroundings(&Surroundings {
        force: Vector3::new(0.0, 0.0, airframe.mass * airframe.g),
        ..Surroundings::default()
    });
    plant.advance(10.0);
    // The acceleration is -g + (m g) / m: zero to one rounding, ~2e-15 m/s^2,
    // which 10 s turn into at most 1e-13 m.
    let s = plant.state();
    assert!((s.position.z - 100.0).abs() < 1e-12, "z = {}", s.position.z);
    assert!(s.velocity.norm() < 1e-13, "v = {}", s.velocity.norm());
}

#[test]
fn half_health_halves_thrust_and_drag_torque() {
    let airframe = Airframe::default();
    let mut plant = flying(airframe, 0.0);
    let speeds = [300.0, 250.0, 280.0, 310.0, 260.0, 290.0];
    plant.set_rotor_speeds(&speeds).unwrap();
    let full = plant.wrench();
    plant.set_surroundings(&Surroundings {
        health: [0.5; ROTOR_COUNT],
        ..Surroundings::default()
    });
    let half = plant.wrench();
    // Halving is exact in binary floating point, term by term and in the sums.
    assert_eq!(half.thrust, 0.5 * full.thrust);
    assert_eq!(half.torque, 0.5 * full.torque);
    // With J_m = 0 (the default) all of J_r is the propeller's, so half a
    // propeller also halves the rotors' angular momentum (tests/lost_propeller.rs
    // has the motor's share).
    let h: f64 = airframe.rotor_inertia * (300.0 - 250.0 + 280.0 - 310.0 + 260.0 - 290.0);
    assert!((plant.rotor_momentum() - 0.5 * h).abs() < 1e-15);
}

#[test]
fn a_lost_rotor_gives_no_thrust_and_half_health_halves_the_climb() {
    let airframe = Airframe::default();
    let w = 1.2 * airframe.hover_speed();
    for eta in [0.5, 0.0] {
        let mut plant = flying(airframe, 0.0);
        plant.set_rotor_speeds(&[w; ROTOR_COUNT]).unwrap();
        plant.set_surroundings(&Surroundings {
            health: [eta; ROTOR_COUNT],
            ..Surroundings::default()
        });
        plant.advance(1.0);
        // Level, equal rotors: a = eta 6 C_T w^2 / m - g, constant.
        let a = eta * 6.0 * airframe.c_t * w * w / airframe.mass - airframe.g;
        let z = plant.state().position.z;
        assert!((z - (100.0 + 0.5 * a)).abs() < 1e-10, "eta {eta}: z {z}");
    }
}

/// A simulator at rest on the ground or in the air, mode 0.
fn simulator(z0: f64, configure: impl FnOnce(&mut Simulator)) -> Simulator {
    let mut sim = Simulator::default();
    sim.params.position0 = [0.0, 0.0, z0];
    configure(&mut sim);
    sim.initialize(0.0).unwrap();
    sim
}

fn assert_close(a: Vector3<f64>, b: Vector3<f64>, tolerance: f64, what: &str) {
    assert!((a - b).norm() <= tolerance, "{what}: {a:?} vs {b:?}");
}

#[test]
fn the_ideal_imu_reads_g_at_rest_and_in_hover_and_nothing_in_free_fall() {
    let g = Airframe::default().g;
    let up = Vector3::new(0.0, 0.0, g);
    // At rest on the ground, rotors stopped.
    let mut sim = simulator(0.0, |_| {});
    sim.step(0.0, 0.1).unwrap();
    assert_eq!(sim.imu_reading().accel, up);
    assert_eq!(sim.imu_reading().gyro, Vector3::zeros());
    // Hovering: thrust = weight, to rounding.
    let mut sim = simulator(10.0, |_| {});
    sim.inputs.motor_speeds = [Airframe::default().hover_speed(); ROTOR_COUNT];
    sim.step(0.0, 0.1).unwrap();
    assert_close(sim.imu_reading().accel, up, 1e-12, "hover");
    // Free fall: rotors stopped in the air.
    let mut sim = simulator(100.0, |_| {});
    sim.step(0.0, 0.5).unwrap();
    assert_close(sim.imu_reading().accel, Vector3::zeros(), 1e-12, "free fall");
    assert!(sim.state().velocity.z < -4.0);
}

#[test]
fn the_ideal_imu_reads_thrust_over_mass_in_a_straight_climb() {
    let airframe = Airframe::default();
    let w = 1.1 * airframe.hover_speed();
    let mut sim = simulator(0.0, |_| {});
    sim.inputs.motor_speeds = [w; ROTOR_COUNT];
    for k in 0..100 {
        sim.step(k as f64 * 0.01, 0.01).unwrap();
    }
    assert!(sim.state().position.z > 0.05, "it climbs");
    let thrust_per_mass = 6.0 * airframe.c_t * w * w / airframe.mass;
    assert_close(
        sim.imu_reading().accel,
        Vector3::new(0.0, 0.0, thrust_per_mass),
        1e-12,
        "climb",
    );
}

#[test]
fn the_gyro_reads_the_body_rates_in_a_tumble() {
    let mut sim = simulator(100.0, |s| {
        s.params.ground_contact = false;
        s.params.rates0 = [0.7, -0.4, 0.2];
        s.params.attitude0 = [0.3, -0.2, 0.5];
    });
    sim.inputs.motor_speeds = common::TUMBLING_SPEEDS;
    for k in 0..50 {
        sim.step(k as f64 * 0.01, 0.01).unwrap();
        assert_eq!(sim.imu_reading().gyro, sim.state().rates);
        // The specific force is the non-gravitational acceleration in body axes.
        let s = sim.state();
        let accel_earth = rotation_matrix(&s.attitude) * sim.imu_reading().accel;
        let d = sim.plant().state_derivative();
        assert_close(
            accel_earth,
            d.velocity + Vector3::new(0.0, 0.0, sim.params.airframe.g),
            1e-12,
            "specific force",
        );
    }
}

#[test]
fn a_vehicle_started_in_flight_leaves_the_ground_behind() {
    // At z = 0 but climbing at 2 m/s with rotors stopped: the ground lets it
    // go, and it follows the ballistic parabola until it lands again.
    let mut sim = simulator(0.0, |s| s.params.velocity0 = [1.0, 0.0, 2.0]);
    sim.step(0.0, 0.2).unwrap();
    let g = sim.params.airframe.g;
    let z = 2.0 * 0.2 - 0.5 * g * 0.04;
    assert!(
        (sim.state().position.z - z).abs() < 1e-12,
        "z {}",
        sim.state().position.z
    );
    assert!((sim.state().position.x - 0.2).abs() < 1e-12);
}

#[test]
fn steady_wind_with_drag_tilts_a_position_holding_vehicle_to_balance_it() {
    // Isotropic body drag, no rotor drag: at rest in a wind w the drag is
    // Cd |w| w in any attitude, so the thrust balances it when
    // tan(tilt) = Cd w^2 / (m g), leaning into the wind (negative pitch for a
    // wind along +x, positive roll for one along +y).
    for (wind, cd) in [
        (Vector3::new(5.0, 0.0, 0.0), 0.5),
        (Vector3::new(0.0, -4.0, 0.0), 0.8),
    ] {
        let mut sim = Simulator::default();
        sim.params.control_mode = ControlMode::Position;
        sim.params.airframe.body_drag = [cd; 3];
        sim.params.position0 = [0.0, 0.0, 5.0];
        sim.params.motor_speed0 = 0.0;
        sim.initialize(0.0).unwrap();
        sim.inputs.z = 5.0;
        sim.surroundings.wind = wind;
        for k in 0..120_000 {
            sim.step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        let a = sim.params.airframe;
        let tilt = (cd * wind.norm_squared() / (a.mass * a.g)).atan();
        let e = sim.euler_angles();
        let (expected_pitch, expected_roll) = if wind.x != 0.0 {
            (-tilt, 0.0)
        } else {
            (0.0, tilt * wind.y.signum())
        };
        // The slowest closed-loop pole (the position loop, slowed by the drag's
        // damping) is near -0.13 rad/s: the transient halves every ~5 s. After
        // 120 s it has decayed by e^-16 from ~0.2 rad, far below 1e-6 rad.
        println!(
            "wind {wind:?}, Cd {cd}: tilt {:.6} deg, expected {:.6} deg",
            e.pitch.hypot(e.roll).to_degrees(),
            tilt.to_degrees()
        );
        assert!(
            (e.pitch - expected_pitch).abs() < 1e-6,
            "pitch {} vs {expected_pitch}",
            e.pitch
        );
        assert!(
            (e.roll - expected_roll).abs() < 1e-6,
            "roll {} vs {expected_roll}",
            e.roll
        );
        assert!(sim.state().velocity.norm() < 1e-6);
    }
}

/// A small deterministic generator of numbers in [-1, 1) for the property
/// checks below (a 64-bit LCG's top 53 bits).
fn uniform(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

/// The rotors' H-forces, which the vehicle sums over the rotors in closed
/// form, against their definition rotor by rotor: rotor i at hub r_i meets
/// the air at v_i = R^T (v - wind) + nu x r_i and feels -k_d eta_i w_i times
/// v_i's in-plane part, at r_i. The vehicle without rotor drag gives the rest
/// of the loads; the difference must be the sum of those forces and their
/// moments, to rounding: a few ulp of the largest term, k_d w |v_i| ~ 0.5 N.
#[test]
fn the_h_forces_are_each_rotors_summed() {
    use hexacopter::model::vehicle::Vehicle;
    use hexacopter::model::{VehicleState, HEXA_X};
    let airframe = Airframe {
        rotor_drag: 8.06428e-5,
        body_drag: [0.05, 0.05, 0.1],
        ..Airframe::default()
    };
    let vehicle = Vehicle::new(&airframe, &HEXA_X);
    let without = Vehicle::new(
        &Airframe {
            rotor_drag: 0.0,
            ..airframe
        },
        &HEXA_X,
    );
    let mut seed = 20261218u64;
    for _ in 0..1000 {
        let mut u = || uniform(&mut seed);
        let attitude = nalgebra::Quaternion::new(u(), u(), u(), u()).normalize();
        let body = RigidBodyState {
            position: Vector3::new(0.0, 0.0, 10.0),
            velocity: Vector3::new(8.0 * u(), 8.0 * u(), 3.0 * u()),
            attitude,
            rates: Vector3::new(3.0 * u(), 3.0 * u(), 3.0 * u()),
        };
        let command: [f64; ROTOR_COUNT] = std::array::from_fn(|_| 300.0 + 200.0 * u());
        let surroundings = Surroundings {
            wind: Vector3::new(5.0 * u(), 5.0 * u(), u()),
            health: std::array::from_fn(|_| 0.75 + 0.25 * u()),
            ..Surroundings::default()
        };
        let state = VehicleState {
            body,
            rotors: command,
        };
        let (w, rates) = vehicle.rotor_speeds_and_rates(&state.rotors, &command, &surroundings);
        let with_h = vehicle.loads(&body, &w, &rates, &surroundings, false);
        let rest = without.loads(&body, &w, &rates, &surroundings, false);
        let air = rotation_matrix(&body.attitude).transpose() * (body.velocity - surroundings.wind);
        let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
        for (i, (w_i, eta_i)) in w.iter().zip(&surroundings.health).enumerate() {
            let hub = vehicle.hubs.column(i).into_owned();
            let local = air + body.rates.cross(&hub);
            let scale = -airframe.rotor_drag * eta_i * w_i;
            let h_force = Vector3::new(local.x * scale, local.y * scale, 0.0);
            force += h_force;
            torque += hub.cross(&h_force);
        }
        assert_close(with_h.force_body - rest.force_body, force, 1e-14, "H-force");
        assert_close(with_h.torque - rest.torque, torque, 1e-14, "H-force moment");
    }
}

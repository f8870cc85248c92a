//! Extreme and degenerate inputs through the closed loop, flown by the FMU's
//! own simulator (`Simulator::step`): nothing becomes NaN, the attitude stays
//! under control, and zero gains do nothing harmful. Only
//! `non_finite_measurements_give_safe_commands` drives the controller alone:
//! a plant never measures NaN, so no flight can test it.

mod control_common;

use control_common::design::{check_axis_against_design, Axis, AxisDesign, ANGLE_ROUND_OFF};
use control_common::{max_over, Flight, Sample};
use hexacopter::control::{
    CascadedPid, ControlMode, Gains, Limits, Measurement, Setpoints, DEFAULT_SAMPLE_PERIOD,
};
use hexacopter::model::{Airframe, EulerAngles, RigidBodyState};
use nalgebra::Vector3;

const DT: f64 = DEFAULT_SAMPLE_PERIOD;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// Nothing became NaN or infinite: the final state, every rotor command and
/// every position on the way. (That the commands lie in [0, w_max] needs no
/// check: the allocation clamps them to that range by construction, and a
/// clamp passes only NaN through.)
fn assert_sane(flight: &Flight, log: &[Sample]) {
    assert!(flight.state().is_finite(), "{:?}", flight.state());
    for s in log {
        assert!(s.output.rotor_speeds.iter().all(|w| w.is_finite()), "{s:?}");
        assert!(s.position.iter().all(|p| p.is_finite()));
    }
}

/// Start at rest at height z (m) with the given attitude.
struct Start(f64, EulerAngles);

fn start_at(z: f64, euler: EulerAngles) -> Start {
    Start(z, euler)
}

fn closed_loop(gains: Gains, mode: ControlMode, start: Start) -> Flight {
    Flight::with(
        Airframe::paper_table3(),
        gains,
        Limits::default(),
        mode,
        DT,
        [0.0, 0.0, start.0],
        start.1,
    )
}

#[test]
fn far_altitude_set_point_climbs_at_the_velocity_limit() {
    let mut cl = closed_loop(
        Gains::paper_table2(),
        ControlMode::Attitude,
        start_at(0.0, EulerAngles::default()),
    );
    let log = cl.run(30.0, |_| Setpoints {
        z: 1e6,
        ..Setpoints::default()
    });
    assert_sane(&cl, &log);
    let vz = cl.state().velocity.z;
    println!(
        "z_ref = 1e6 m: after 30 s z = {:.2} m, vz = {vz:.4} m/s",
        cl.state().position.z
    );
    assert!((vz - 3.0).abs() < 0.01, "vz {vz}");
    let a = Airframe::paper_table3();
    let thrust = max_over(&log, 0.0, 30.0, |s| s.output.wrench.thrust);
    assert!(
        thrust <= a.mass * (a.g + Limits::default().accel_z_max) + 1e-9,
        "{thrust}"
    );
}

#[test]
fn far_negative_altitude_set_point_lands_and_stays() {
    let mut cl = closed_loop(
        Gains::default(),
        ControlMode::Attitude,
        start_at(3.0, EulerAngles::default()),
    );
    let log = cl.run(20.0, |_| Setpoints {
        z: -1e6,
        ..Setpoints::default()
    });
    assert_sane(&cl, &log);
    assert_eq!(cl.state().position.z, 0.0);
}

#[test]
fn far_position_set_point_flies_at_the_limits() {
    let mut cl = closed_loop(
        Gains::default(),
        ControlMode::Position,
        start_at(0.0, EulerAngles::default()),
    );
    let log = cl.run(30.0, |_| Setpoints {
        x: 1e6,
        y: -1e6,
        z: 1e6,
        yaw: 1e6,
        ..Setpoints::default()
    });
    assert_sane(&cl, &log);
    let tilt = max_over(&log, 0.0, 30.0, Sample::tilt);
    let v = cl.state().velocity;
    println!(
        "far position: max tilt {:.2} deg, final horizontal speed {:.3} m/s",
        tilt / DEG,
        v.xy().norm()
    );
    assert!(tilt <= Limits::default().tilt_max);
    assert!((v.xy().norm() - 3.0).abs() < 0.05, "{v}");
    // Straight at the target.
    assert!((v.y / v.x + 1.0).abs() < 1e-3, "{v}");
}

#[test]
fn non_finite_set_points_are_harmless() {
    for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e308] {
        for mode in [ControlMode::Attitude, ControlMode::Position] {
            let mut cl = closed_loop(Gains::default(), mode, start_at(5.0, EulerAngles::default()));
            let log = cl.run(2.0, |_| Setpoints {
                x: value,
                y: value,
                z: value,
                roll: value,
                pitch: value,
                yaw: value,
                motor_speeds: [value; 6],
            });
            assert_sane(&cl, &log);
        }
    }
}

#[test]
fn non_finite_measurements_give_safe_commands() {
    let airframe = Airframe::paper_table3();
    let mut c = CascadedPid::new(&airframe, Gains::default(), Limits::default());
    c.set_mode(ControlMode::Position);
    let bad = Measurement {
        position: Vector3::new(f64::NAN, 1.0, f64::INFINITY),
        velocity: Vector3::new(0.0, f64::NAN, 0.0),
        euler: EulerAngles {
            roll: f64::NAN,
            pitch: 0.0,
            yaw: f64::INFINITY,
        },
        rates: Vector3::new(f64::NAN, 0.0, f64::NEG_INFINITY),
    };
    let sp = Setpoints {
        x: 1.0,
        z: 2.0,
        ..Setpoints::default()
    };
    for dt in [DT, 0.0, -1.0, f64::NAN] {
        let out = c.update(&bad, &sp, dt);
        assert!(
            out.rotor_speeds
                .iter()
                .all(|w| w.is_finite() && (0.0..=airframe.motor_speed_max).contains(w)),
            "{out:?}"
        );
    }
    // And the loops are not poisoned: a good measurement gives a good command.
    let good = Measurement::from_state(&RigidBodyState::at_rest(Vector3::new(1.0, 0.0, 2.0)));
    let out = c.update(&good, &sp, DT);
    assert!(
        out.wrench.thrust.is_finite() && out.wrench.torque.iter().all(|t| t.is_finite()),
        "{out:?}"
    );
}

#[test]
fn zero_gains_on_the_ground_stay_on_the_ground() {
    for mode in [ControlMode::Attitude, ControlMode::Position] {
        let mut cl = closed_loop(Gains::zero(), mode, start_at(0.0, EulerAngles::default()));
        let log = cl.run(10.0, |_| Setpoints {
            x: 3.0,
            z: 5.0,
            roll: 0.1,
            ..Setpoints::default()
        });
        assert_sane(&cl, &log);
        // Hover thrust on the ground: it may lift off by round-off, no more.
        assert!(cl.state().position.norm() < 1e-6, "{:?}", cl.state());
    }
}

#[test]
fn zero_gains_in_the_air_hover_in_place() {
    for mode in [ControlMode::Attitude, ControlMode::Position] {
        let mut cl = closed_loop(Gains::zero(), mode, start_at(10.0, EulerAngles::default()));
        let log = cl.run(10.0, |_| Setpoints {
            x: 3.0,
            z: 5.0,
            roll: 0.1,
            ..Setpoints::default()
        });
        assert_sane(&cl, &log);
        let s = cl.state();
        assert!((s.position - Vector3::new(0.0, 0.0, 10.0)).norm() < 1e-6, "{s:?}");
        assert!(
            s.rates.norm() < 1e-9 && (s.attitude.w - 1.0).abs() < 1e-12,
            "{s:?}"
        );
    }
}

/// Set points jumping every 0.5 s (tilt up to 90 deg asked, yaw anywhere in
/// +-2 turns, positions +-50 m): the vehicle stays under control. "Under
/// control" is checked, not assumed: roll and pitch each stay within the
/// coupling bound of their loop's design response (control_common::design) at
/// every 10 ms, whatever the yaw loop does, and so the tilt stays within what
/// the tilt limit allows the design: the set points are limited to
/// hypot(roll_ref, pitch_ref) <= tilt_max, and the design turns any such
/// sequence into angles with |(roll, pitch)| <= L tilt_max, L = sum_m
/// max(|h_roll[m]|, |h_pitch[m]|) over the designs' unit-reference responses;
/// the body adds at most hypot(bound_roll, bound_pitch), and the tilt
/// acos(cos roll cos pitch) is at most hypot(roll, pitch).
#[test]
fn wild_set_point_sequences_stay_sane() {
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut random = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let table: Vec<Setpoints> = (0..40)
        .map(|_| Setpoints {
            x: 50.0 * random(),
            y: 50.0 * random(),
            z: 20.0 + 20.0 * random(),
            roll: 90.0 * DEG * random(),
            pitch: 90.0 * DEG * random(),
            yaw: 4.0 * std::f64::consts::PI * random(),
            ..Setpoints::default()
        })
        .collect();
    let (airframe, gains) = (Airframe::paper_table3(), Gains::default());
    let tilt_max = Limits::default().tilt_max;
    for mode in [ControlMode::Attitude, ControlMode::Position] {
        let mut cl = closed_loop(gains, mode, start_at(0.0, EulerAngles::default()));
        let log = cl.run(20.0, |t| table[((t / 0.5) as usize).min(table.len() - 1)]);
        assert_sane(&cl, &log);
        println!("{mode:?}, set points changing every 0.5 s:");
        let (_, roll_bounds) = check_axis_against_design("roll", Axis::Roll, &airframe, &gains, DT, &log);
        let (_, pitch_bounds) = check_axis_against_design("pitch", Axis::Pitch, &airframe, &gains, DT, &log);
        let tilt_ref = max_over(&log, 0.0, 20.0, |s| {
            s.output.attitude_ref.roll.hypot(s.output.attitude_ref.pitch)
        });
        assert!(
            tilt_ref <= tilt_max * (1.0 + 1e-12),
            "tilt set point {tilt_ref} rad"
        );
        let [h_roll, h_pitch] = [Axis::Roll, Axis::Pitch]
            .map(|axis| AxisDesign::new(axis, &airframe, &gains, DT).reference_response(log.len()));
        let l: f64 = h_roll
            .iter()
            .zip(&h_pitch)
            .map(|(r, p)| r.abs().max(p.abs()))
            .sum();
        let coupling = roll_bounds
            .iter()
            .zip(&pitch_bounds)
            .map(|((_, r), (_, p))| r.hypot(*p))
            .fold(0.0, f64::max);
        let allowed = l * tilt_max + coupling + ANGLE_ROUND_OFF;
        let tilt = max_over(&log, 0.0, 20.0, Sample::tilt);
        println!(
            "  max tilt {:.2} deg, allowed {:.2} deg (L = {l:.4} times the {:.0} deg limit, coupling {:.2} deg)",
            tilt / DEG,
            allowed / DEG,
            tilt_max / DEG,
            coupling / DEG
        );
        assert!(tilt <= allowed, "tilt {tilt} rad above {allowed} rad");
    }
}

#[test]
fn upside_down_start_recovers() {
    let flipped = EulerAngles {
        roll: 179.0 * DEG,
        pitch: 0.0,
        yaw: 0.0,
    };
    let mut cl = closed_loop(Gains::default(), ControlMode::Attitude, start_at(100.0, flipped));
    let log = cl.run(20.0, |_| Setpoints {
        z: 100.0,
        ..Setpoints::default()
    });
    assert_sane(&cl, &log);
    let e = EulerAngles::from_quaternion(&cl.state().attitude);
    println!(
        "upside-down start: after 20 s roll {:.3} deg, z {:.2} m, lowest z {:.2} m",
        e.roll / DEG,
        cl.state().position.z,
        log.iter().map(|s| s.position.z).fold(f64::INFINITY, f64::min)
    );
    assert!(e.roll.abs() < 1.0 * DEG, "{e:?}");
    assert!((cl.state().position.z - 100.0).abs() < 0.1);
}

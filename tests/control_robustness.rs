//! Extreme and degenerate inputs through the closed loop: nothing becomes
//! NaN, rotor speeds stay in [0, w_max], and zero gains do nothing harmful.

mod control_common;

use control_common::{max_over, ClosedLoop, Sample};
use hexacopter::control::{
    CascadedPid, ControlMode, Gains, Limits, Measurement, Setpoints, DEFAULT_SAMPLE_PERIOD,
};
use hexacopter::model::{Airframe, EulerAngles, RigidBodyState};
use nalgebra::Vector3;

const DT: f64 = DEFAULT_SAMPLE_PERIOD;
const DEG: f64 = std::f64::consts::PI / 180.0;

fn assert_sane(closed_loop: &ClosedLoop, log: &[Sample]) {
    let w_max = Airframe::paper_table3().motor_speed_max;
    assert!(
        closed_loop.plant.state().is_finite(),
        "{:?}",
        closed_loop.plant.state()
    );
    for s in log {
        assert!(
            s.output
                .rotor_speeds
                .iter()
                .all(|w| w.is_finite() && (0.0..=w_max).contains(w)),
            "{s:?}"
        );
        assert!(s.position.iter().all(|p| p.is_finite()));
    }
}

fn start_at(z: f64, euler: EulerAngles) -> RigidBodyState {
    RigidBodyState {
        attitude: euler.to_quaternion(),
        ..RigidBodyState::at_rest(Vector3::new(0.0, 0.0, z))
    }
}

fn closed_loop(gains: Gains, mode: ControlMode, state: RigidBodyState) -> ClosedLoop {
    ClosedLoop::with(
        Airframe::paper_table3(),
        gains,
        Limits::default(),
        mode,
        DT,
        state,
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
    let vz = cl.plant.state().velocity.z;
    println!(
        "z_ref = 1e6 m: after 30 s z = {:.2} m, vz = {vz:.4} m/s",
        cl.plant.state().position.z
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
    assert_eq!(cl.plant.state().position.z, 0.0);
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
    let v = cl.plant.state().velocity;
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
        assert!(cl.plant.state().position.norm() < 1e-6, "{:?}", cl.plant.state());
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
        let s = cl.plant.state();
        assert!((s.position - Vector3::new(0.0, 0.0, 10.0)).norm() < 1e-6, "{s:?}");
        assert!(
            s.rates.norm() < 1e-9 && (s.attitude.w - 1.0).abs() < 1e-12,
            "{s:?}"
        );
    }
}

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
    for mode in [ControlMode::Attitude, ControlMode::Position] {
        let mut cl = closed_loop(Gains::default(), mode, start_at(0.0, EulerAngles::default()));
        let log = cl.run(20.0, |t| table[((t / 0.5) as usize).min(table.len() - 1)]);
        assert_sane(&cl, &log);
        let tilt = max_over(&log, 0.0, 20.0, Sample::tilt);
        println!(
            "{mode:?}, set points changing every 0.5 s: max tilt {:.2} deg",
            tilt / DEG
        );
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
    let e = EulerAngles::from_quaternion(&cl.plant.state().attitude);
    println!(
        "upside-down start: after 20 s roll {:.3} deg, z {:.2} m, lowest z {:.2} m",
        e.roll / DEG,
        cl.plant.state().position.z,
        log.iter().map(|s| s.position.z).fold(f64::INFINITY, f64::min)
    );
    assert!(e.roll.abs() < 1.0 * DEG, "{e:?}");
    assert!((cl.plant.state().position.z - 100.0).abs() < 0.1);
}

//! The loops one by one: signs against conventions.md, the tilt and velocity
//! limits, the thrust formula, Euler rates, yaw wrapping, the cascade's modes.

use approx::assert_relative_eq;
use hexacopter::control::altitude::ThrustModel;
use hexacopter::control::attitude::{euler_rates, AttitudeController};
use hexacopter::control::horizontal::{limit_tilt, HorizontalController};
use hexacopter::control::{
    CascadedPid, ControlMode, Gains, InvalidControlMode, Limits, Measurement, PidGains, Setpoints,
};
use hexacopter::model::{Airframe, EulerAngles, RigidBodyState};
use nalgebra::{Quaternion, Vector2, Vector3};

const DEG: f64 = std::f64::consts::PI / 180.0;
const DT: f64 = 0.001;

fn horizontal() -> HorizontalController {
    let g = Gains::default();
    HorizontalController::new(g.x, g.y, g.vx, g.vy, 3.0, 20.0 * DEG)
}

/// Tilt set points for a target `to` from rest at the origin with heading `yaw`.
fn tilt_toward(to: Vector2<f64>, yaw: f64) -> (f64, f64) {
    let out = horizontal().update(to, Vector2::zeros(), Vector2::zeros(), yaw, DT);
    (out.roll_ref, out.pitch_ref)
}

#[test]
fn horizontal_signs_follow_conventions() {
    // Positive pitch accelerates toward body +x, positive roll toward body -y.
    let (roll, pitch) = tilt_toward(Vector2::new(1.0, 0.0), 0.0);
    assert!(pitch > 0.0 && roll.abs() < 1e-15, "{roll} {pitch}");
    let (roll, pitch) = tilt_toward(Vector2::new(0.0, 1.0), 0.0);
    assert!(roll < 0.0 && pitch.abs() < 1e-15, "{roll} {pitch}");
    // Nose along earth +y: earth +y is body forward, earth +x is body right (-y).
    let (roll, pitch) = tilt_toward(Vector2::new(0.0, 1.0), 90.0 * DEG);
    assert!(pitch > 0.0 && roll.abs() < 1e-12, "{roll} {pitch}");
    let (roll, pitch) = tilt_toward(Vector2::new(1.0, 0.0), 90.0 * DEG);
    assert!(roll > 0.0 && pitch.abs() < 1e-12, "{roll} {pitch}");
    // Nose backward: earth +x is body -x.
    let (roll, pitch) = tilt_toward(Vector2::new(1.0, 0.0), 180.0 * DEG);
    assert!(pitch < 0.0 && roll.abs() < 1e-12, "{roll} {pitch}");
}

#[test]
fn horizontal_set_points_respect_velocity_and_tilt_limits() {
    let mut h = horizontal();
    let out = h.update(
        Vector2::new(1e6, -2e6),
        Vector2::zeros(),
        Vector2::zeros(),
        0.3,
        DT,
    );
    assert_relative_eq!(out.velocity_ref.norm(), 3.0, max_relative = 1e-12);
    // Pointing at the target.
    assert_relative_eq!(out.velocity_ref.y / out.velocity_ref.x, -2.0, max_relative = 1e-9);
    assert!(out.roll_ref.hypot(out.pitch_ref) <= 20.0 * DEG + 1e-15);
    let (r, p) = limit_tilt(1.0, 1.0, 0.1);
    assert_relative_eq!(r.hypot(p), 0.1, max_relative = 1e-12);
    assert_eq!(limit_tilt(0.01, -0.02, 0.1), (0.01, -0.02));
}

#[test]
fn inner_velocity_loop_damps_with_the_differenced_velocity() {
    // Same velocity error, but velocity rising: the D term (on -dv/dt) lowers the tilt.
    let g = Gains::default();
    let mut h = HorizontalController::new(PidGains::ZERO, PidGains::ZERO, g.vx, g.vy, 3.0, 1.0);
    let target = Vector2::zeros();
    let first = h.update(target, Vector2::zeros(), Vector2::new(-1.0, 0.0), 0.0, DT);
    // First sample: no derivative yet, pitch = Kp * e = 0.2 * 1.
    assert_relative_eq!(first.pitch_ref, 0.2, max_relative = 1e-12);
    let second = h.update(target, Vector2::zeros(), Vector2::new(-0.999, 0.0), 0.0, DT);
    // dv/dt = 1 m/s^2 -> -Kd * 1 = -0.1 rad.
    assert_relative_eq!(second.pitch_ref, 0.2 * 0.999 - 0.1, max_relative = 1e-9);
}

#[test]
fn thrust_compensates_tilt_up_to_the_floor_and_limits() {
    let model = ThrustModel {
        mass: 6.38,
        g: 9.98,
        thrust_max: 160.0,
        tilt_cos_min: 0.5,
    };
    let weight = 6.38 * 9.98;
    assert_relative_eq!(model.thrust(0.0, 0.0, 0.0), weight, max_relative = 1e-15);
    assert_relative_eq!(
        model.thrust(0.0, 20.0 * DEG, -10.0 * DEG),
        weight / (20f64.to_radians().cos() * 10f64.to_radians().cos()),
        max_relative = 1e-12
    );
    // At the floor (60 deg): the floored value, 2 m g.
    assert_relative_eq!(
        model.thrust(0.0, 60.0 * DEG, 0.0),
        2.0 * weight,
        max_relative = 1e-9
    );
    // Beyond it, blending to at most T_max / 2 = 80 N at 90 deg and beyond.
    let c = 75f64.to_radians().cos();
    assert_relative_eq!(
        model.thrust(0.0, 75.0 * DEG, 0.0),
        2.0 * weight * c / 0.5 + 80.0 * (1.0 - c / 0.5),
        max_relative = 1e-9
    );
    assert_relative_eq!(model.thrust(0.0, 90.0 * DEG, 0.0), 80.0, max_relative = 1e-9);
    assert_relative_eq!(model.thrust(0.0, 180.0 * DEG, 0.0), 80.0, max_relative = 1e-12);
    assert_relative_eq!(
        model.thrust(-9.0, 180.0 * DEG, 0.0),
        2.0 * 6.38 * 0.98,
        max_relative = 1e-12
    );
    assert_eq!(model.thrust(100.0, 0.0, 0.0), 160.0);
    assert_eq!(model.thrust(-20.0, 0.0, 0.0), 0.0);
    assert_eq!(model.thrust(f64::NAN, 0.0, 0.0), 0.0);
}

#[test]
fn euler_rates_match_the_differentiated_quaternion() {
    let angles = EulerAngles {
        roll: -10.0 * DEG,
        pitch: 10.0 * DEG,
        yaw: 30.0 * DEG,
    };
    let rates = Vector3::new(0.3, -0.2, 0.5);
    let q = angles.to_quaternion();
    let h = 1e-6;
    let advance = |sign: f64| {
        let q: Quaternion<f64> = q + q * Quaternion::from_imag(rates) * (0.5 * sign * h);
        EulerAngles::from_quaternion(&(q / q.norm()))
    };
    let (plus, minus) = (advance(1.0), advance(-1.0));
    let numeric = Vector3::new(
        plus.roll - minus.roll,
        plus.pitch - minus.pitch,
        plus.yaw - minus.yaw,
    ) / (2.0 * h);
    let exact = euler_rates(&angles, &rates);
    assert!((numeric - exact).amax() < 1e-6, "{numeric} vs {exact}");
    assert_eq!(euler_rates(&EulerAngles::default(), &rates), rates);
}

#[test]
fn attitude_torque_signs_and_yaw_wrapping() {
    let g = Gains::paper_table2();
    let mut att = AttitudeController::new(g.roll, g.pitch, g.yaw, [10.0; 3]);
    let level = EulerAngles::default();
    let target = EulerAngles {
        roll: -10.0 * DEG,
        pitch: 10.0 * DEG,
        yaw: 45.0 * DEG,
    };
    let tau = att.update(&target, &level, &Vector3::zeros(), DT);
    assert!(tau.x < 0.0 && tau.y > 0.0 && tau.z > 0.0, "{tau}");
    // Proportional part exactly Kp * error (plus one integral step).
    assert_relative_eq!(tau.x, -(3.0 + 1.0 * DT) * 10.0 * DEG, max_relative = 1e-12);
    // From -179 deg to +179 deg is -2 deg, not +358 deg.
    att.reset();
    let near_pi = EulerAngles {
        yaw: 179.0 * DEG,
        ..level
    };
    let here = EulerAngles {
        yaw: -179.0 * DEG,
        ..level
    };
    let tau = att.update(&near_pi, &here, &Vector3::zeros(), DT);
    assert_relative_eq!(tau.z, -(3.0 + 1.0 * DT) * 2.0 * DEG, max_relative = 1e-9);
    // The D term opposes the measured rate.
    att.reset();
    let tau = att.update(&level, &level, &Vector3::new(0.1, 0.1, 0.1), DT);
    assert!(tau.x < 0.0 && tau.y < 0.0 && tau.z < 0.0, "{tau}");
}

fn controller(mode: ControlMode) -> CascadedPid {
    let mut c = CascadedPid::new(&Airframe::paper_table3(), Gains::default(), Limits::default());
    c.set_mode(mode);
    c
}

fn at_rest() -> Measurement {
    Measurement::from_state(&RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 5.0)))
}

#[test]
fn motor_speed_mode_passes_commands_through_clamped() {
    let mut c = controller(ControlMode::MotorSpeeds);
    let sp = Setpoints {
        motor_speeds: [100.0, -5.0, 1e9, f64::NAN, 300.0, 444.0],
        z: 100.0,
        ..Setpoints::default()
    };
    let out = c.update(&at_rest(), &sp, DT);
    assert_eq!(out.rotor_speeds, [100.0, 0.0, 444.0, 0.0, 300.0, 444.0]);
    assert_eq!(out.wrench, out.allocated);
}

#[test]
fn attitude_mode_hovers_at_the_set_point_with_hover_thrust() {
    let mut c = controller(ControlMode::Attitude);
    let sp = Setpoints {
        z: 5.0,
        ..Setpoints::default()
    };
    let out = c.update(&at_rest(), &sp, DT);
    let a = Airframe::paper_table3();
    assert_relative_eq!(out.wrench.thrust, a.mass * a.g, max_relative = 1e-12);
    for w in out.rotor_speeds {
        assert_relative_eq!(w, a.hover_speed(), max_relative = 1e-12);
    }
}

#[test]
fn attitude_mode_bounds_the_tilt_set_point() {
    let mut c = controller(ControlMode::Attitude);
    let sp = Setpoints {
        roll: 40.0 * DEG,
        pitch: -30.0 * DEG,
        z: 5.0,
        ..Setpoints::default()
    };
    let r = c.update(&at_rest(), &sp, DT).attitude_ref;
    assert_relative_eq!(r.roll.hypot(r.pitch), 20.0 * DEG, max_relative = 1e-12);
    assert_relative_eq!(r.roll / r.pitch, -4.0 / 3.0, max_relative = 1e-12);
}

#[test]
fn mode_change_resets_the_loops() {
    let mut c = controller(ControlMode::Attitude);
    let sp = Setpoints {
        z: 5.01,
        ..Setpoints::default()
    };
    for _ in 0..100 {
        c.update(&at_rest(), &sp, DT);
    }
    let wound = c.update(&at_rest(), &sp, DT);
    c.set_mode(ControlMode::Position);
    c.set_mode(ControlMode::Attitude);
    let fresh = c.update(&at_rest(), &sp, DT);
    assert!(fresh.wrench.thrust < wound.wrench.thrust, "{fresh:?} {wound:?}");
    // Setting the same mode again keeps the state.
    let before = c;
    c.set_mode(ControlMode::Attitude);
    assert_eq!(c, before);
}

#[test]
fn control_mode_integers() {
    for mode in [
        ControlMode::MotorSpeeds,
        ControlMode::Attitude,
        ControlMode::Position,
    ] {
        assert_eq!(ControlMode::try_from(mode.as_i32()), Ok(mode));
    }
    assert_eq!(ControlMode::try_from(3), Err(InvalidControlMode(3)));
    assert_eq!(ControlMode::try_from(-1), Err(InvalidControlMode(-1)));
}

#[test]
fn gain_presets_are_the_papers_tables() {
    let t2 = Gains::paper_table2();
    assert_eq!(t2.roll, PidGains::new(3.0, 1.0, 3.3));
    assert_eq!(t2.pitch, PidGains::new(3.0, 1.2, 3.5));
    assert_eq!(t2.yaw, PidGains::new(3.0, 1.0, 3.5));
    assert_eq!(t2.z, PidGains::new(3.0, 1.0, 3.3));
    let t5 = Gains::default();
    for g in [t5.roll, t5.pitch, t5.yaw] {
        assert_eq!(g, PidGains::new(6.0, 0.8, 3.5));
    }
    assert_eq!(t5.z, PidGains::new(4.8, 1.4, 4.3));
    assert_eq!(t5.vx, PidGains::pd(0.2, 0.1));
    assert_eq!(t5.vy, PidGains::pd(0.3, 0.2));
}

/// The controller's sines and cosines taken from the quaternion's components
/// (`Tilt::of_quaternion`, what the plant's internal controller uses) against
/// the sines and cosines of the Euler angles of the same quaternion (what
/// the controller FMU, which is given the angles, uses), over attitudes of
/// every orientation, near gimbal lock included; at gimbal lock the same
/// bits. Both sides round a few times, about 1e-16 each, but the cosine of
/// pitch is the length of a pair of components, whose square is |q|^4 -
/// sin^2(pitch): it takes the norm's error whole (a normalized quaternion is
/// of norm 1 to a few ulp, 4e-16 of |q|^4) and divides it by 2 cos(pitch).
/// Roll's and yaw's pairs are divided by such lengths: the same bound,
/// 1e-15 (1 + 1 / cos(pitch)).
#[test]
fn the_sines_from_the_quaternion_are_those_of_its_angles() {
    use hexacopter::control::attitude::Tilt;
    let mut seed = 20261218u64;
    let mut uniform = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let near_lock = |pitch: f64, yaw: f64| {
        EulerAngles {
            roll: 0.3,
            pitch,
            yaw,
        }
        .to_quaternion()
    };
    let mut quaternions: Vec<Quaternion<f64>> = (0..20_000)
        .map(|_| Quaternion::new(uniform(), uniform(), uniform(), uniform()).normalize())
        .collect();
    let half_pi = std::f64::consts::FRAC_PI_2;
    quaternions.extend([1.5, half_pi - 1e-3, half_pi - 1e-4, 1e-4 - half_pi].map(|p| near_lock(p, 2.0)));
    for q in quaternions {
        let angles = EulerAngles::from_quaternion(&q);
        let (ours, theirs) = (Tilt::of_quaternion(&q, &angles), Tilt::of(&angles));
        let tolerance = 1e-15 * (1.0 + 1.0 / theirs.pitch.1.abs());
        for (a, b) in
            [ours.roll, ours.pitch, ours.yaw]
                .into_iter()
                .zip([theirs.roll, theirs.pitch, theirs.yaw])
        {
            assert!(
                (a.0 - b.0).abs() <= tolerance && (a.1 - b.1).abs() <= tolerance,
                "{q:?}: {a:?} vs {b:?}"
            );
        }
    }
    let locked = near_lock(std::f64::consts::FRAC_PI_2, 2.0);
    let angles = EulerAngles::from_quaternion(&locked);
    assert_eq!(Tilt::of_quaternion(&locked, &angles), Tilt::of(&angles));
}

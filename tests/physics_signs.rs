//! Signs as the paper states them (section 2.4 and conventions.md "Frames").

mod common;

use hexacopter::model::{Airframe, RigidBodyState, ROTOR_COUNT};
use nalgebra::Vector3;

/// Speed change (rad/s) applied around the hover speed.
const DELTA: f64 = 10.0;

/// Body angular acceleration from hover (at rest, level, in the air) with
/// motors in `down` slowed by DELTA and motors in `up` sped up by DELTA
/// (1-based motor numbers).
fn angular_acceleration(down: &[usize], up: &[usize]) -> Vector3<f64> {
    let mut plant = common::hovering_plant(10.0);
    let w_h = plant.airframe().hover_speed();
    let mut w = [w_h; ROTOR_COUNT];
    for &m in down {
        w[m - 1] -= DELTA;
    }
    for &m in up {
        w[m - 1] += DELTA;
    }
    plant.set_rotor_speeds(&w).unwrap();
    plant.state_derivative().rates
}

/// At rest there is no gyroscopic or Euler term, so dnu/dt = tau / J with the
/// torques of eqs. (18)-(21). With w = w_h +- d, w_up^2 - w_down^2 = 4 w_h d exactly;
/// the code computes it as a difference of O(w_h^2) terms, so the relative
/// rounding is ~eps w_h / d ~ 1e-14: tolerance 1e-12. The cross-axis components
/// are the same cancellation, so their scale is eps l C_T w_h^2 / J ~ 1e-14 rad/s^2.
const REL_TOL: f64 = 1e-12;
const CROSS_TOL: f64 = 1e-12;

#[test]
fn roll_pitch_yaw_torque_signs_and_magnitudes() {
    let a = Airframe::default();
    let [jxx, jyy, jzz] = a.inertia;
    let (l, c_t, c_tau) = (a.arm_length, a.c_t, a.c_tau);
    let wd = 4.0 * a.hover_speed() * DELTA; // w_up^2 - w_down^2

    // Decrease 1, 2, 3, increase 4, 5, 6: positive roll moment (18) =
    // l C_T (wd + wd/2 + wd/2) = 2 l C_T wd, plus a yaw moment C_tau wd (21).
    let roll = angular_acceleration(&[1, 2, 3], &[4, 5, 6]);
    let want = Vector3::new(2.0 * l * c_t * wd / jxx, 0.0, c_tau * wd / jzz);
    println!("roll: dnu/dt = {roll:?}, expected {want:?}");
    assert!(roll.x > 0.0);
    assert!((roll.x - want.x).abs() <= REL_TOL * want.x);
    assert!(roll.y.abs() <= CROSS_TOL);
    assert!((roll.z - want.z).abs() <= REL_TOL * want.z);

    // Decrease 1, 6, increase 3, 4: positive pitch moment (19) = l C_T (sqrt3/2) 2 wd.
    let pitch = angular_acceleration(&[1, 6], &[3, 4]);
    let want_q = l * c_t * 3f64.sqrt() * wd / jyy;
    println!("pitch: dnu/dt = {pitch:?}, expected q' = {want_q}");
    assert!(pitch.y > 0.0);
    assert!((pitch.y - want_q).abs() <= REL_TOL * want_q);
    assert!(pitch.x.abs() <= CROSS_TOL && pitch.z.abs() <= CROSS_TOL);

    // Decrease 1, 3, 5, increase 2, 4, 6: positive yaw moment (21) = 3 C_tau wd.
    let yaw = angular_acceleration(&[1, 3, 5], &[2, 4, 6]);
    let want_r = 3.0 * c_tau * wd / jzz;
    println!("yaw: dnu/dt = {yaw:?}, expected r' = {want_r}");
    assert!(yaw.z > 0.0);
    assert!((yaw.z - want_r).abs() <= REL_TOL * want_r);
    assert!(yaw.x.abs() <= CROSS_TOL && yaw.y.abs() <= CROSS_TOL);
}

/// Velocity after 1 s from rest at a fixed tilt with hover rotor speeds.
fn velocity_after_1_s(roll: f64, pitch: f64) -> Vector3<f64> {
    let airframe = Airframe::default();
    let mut state = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 10.0));
    state.attitude = common::quat(roll, pitch, 0.0);
    let mut plant = common::plant(airframe, state);
    plant
        .set_rotor_speeds(&[airframe.hover_speed(); ROTOR_COUNT])
        .unwrap();
    plant.advance(1.0);
    assert!(plant.state().position.z > 9.0, "stayed in the air");
    plant.state().velocity
}

#[test]
fn tilted_hover_thrust_accelerates_the_documented_way() {
    let g = Airframe::default().g;
    let angle = 10f64.to_radians();
    // At hover speed T = m g, so a_horizontal = g sin(angle) along +x for a
    // positive pitch and along -y for a positive roll (eq. 25 with psi = 0).
    // The attitude stays fixed (zero torque up to ~1e-16 N m rounding, i.e.
    // ~1e-14 rad after 1 s), and RK4 integrates a constant acceleration exactly,
    // so v(1 s) = g sin(angle) to ~1e-14 relative: tolerance 1e-10.
    let want = g * angle.sin();

    let v = velocity_after_1_s(0.0, angle);
    println!("pitch +10 deg: v(1 s) = {v:?}, expected vx = {want}");
    assert!(v.x > 0.0, "positive pitch accelerates toward +x");
    assert!((v.x - want).abs() <= 1e-10 * want);
    assert!(v.y.abs() <= 1e-10 * want);

    let v = velocity_after_1_s(angle, 0.0);
    println!("roll +10 deg: v(1 s) = {v:?}, expected vy = {}", -want);
    assert!(v.y < 0.0, "positive roll accelerates toward -y");
    assert!((v.y + want).abs() <= 1e-10 * want);
    assert!(v.x.abs() <= 1e-10 * want);
}

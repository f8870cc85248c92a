//! Ground contact: exact rest, and immediate lift-off above hover thrust.

mod common;

use hexacopter::model::{Airframe, RigidBodyState, ROTOR_COUNT};
use nalgebra::Vector3;

/// 10 s in 1 ms calls on the ground with all rotors at `factor` x hover;
/// checks the state is exactly the initial rest state after every call.
fn stays_exactly_at_rest(factor: f64) {
    let airframe = Airframe::default();
    let start = RigidBodyState::at_rest(Vector3::new(1.5, -2.0, 0.0));
    let mut plant = common::plant(airframe, start);
    plant
        .set_rotor_speeds(&[factor * airframe.hover_speed(); ROTOR_COUNT])
        .unwrap();
    for _ in 0..10_000 {
        plant.advance(1e-3);
        let s = plant.state();
        // The ground holds the vehicle: nothing is integrated, so equality is exact.
        assert_eq!(s.position.z, 0.0);
        assert_eq!(s.velocity, Vector3::zeros());
        assert_eq!(s.rates, Vector3::zeros());
        assert_eq!(*s, start);
    }
}

#[test]
fn rests_exactly_on_the_ground_with_rotors_stopped() {
    stays_exactly_at_rest(0.0);
}

#[test]
fn rests_exactly_on_the_ground_below_hover_thrust() {
    // 0.99 x hover: thrust 0.98 m g, still carried by the ground.
    stays_exactly_at_rest(0.99);
}

#[test]
fn lifts_off_immediately_above_hover_and_climbs_on_the_parabola() {
    let airframe = Airframe::default();
    let mut plant = common::plant(airframe, RigidBodyState::at_rest(Vector3::zeros()));
    plant
        .set_rotor_speeds(&[1.01 * airframe.hover_speed(); ROTOR_COUNT])
        .unwrap();
    // T = 6 C_T (1.01 w_h)^2 = 1.0201 m g, so a = T/m - g = 0.0201 g.
    let a = 0.0201 * airframe.g;
    let mut z_prev = 0.0;
    let mut worst: f64 = 0.0;
    for n in 1..=2000 {
        plant.advance(1e-3);
        let t = n as f64 * 1e-3;
        let z = plant.state().position.z;
        assert!(z > z_prev, "climbing at t = {t}: z = {z}, before {z_prev}");
        z_prev = z;
        worst = worst.max((z - 0.5 * a * t * t).abs() / (0.5 * a * t * t));
    }
    // Lift-off happens in the first sub-step, and from then on RK4 integrates the
    // constant acceleration exactly. The error budget is the cancellation in
    // T/m - g (~eps g / a = 1e-14 relative to a), the rounding of the 2000 steps
    // (<= ~N eps = 4e-13, see physics_free_fall) and the attitude drift of the
    // ~1e-16 N m rounding torques (~1e-13 rad, second order in z): tolerance 1e-9.
    println!("lift-off: worst relative error of z(t) vs (T/m - g) t^2/2 over 2 s {worst:e} (tol 1e-9)");
    assert!(worst < 1e-9, "relative error {worst:e}");
    assert!(plant.state().velocity.z > 0.0);
}

#[test]
fn touchdown_puts_the_vehicle_at_rest_on_the_ground() {
    // Falling from 1 m with rotors stopped: touches down after sqrt(2/g) = 0.45 s,
    // then stays exactly at z = 0 with zero velocity and rates.
    let mut plant = common::plant(
        Airframe::default(),
        RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0)),
    );
    plant.advance(0.5);
    let s = plant.state();
    assert_eq!(s.position.z, 0.0);
    assert_eq!(s.velocity, Vector3::zeros());
    plant.advance(1.0);
    assert_eq!(plant.state().position.z, 0.0);
}

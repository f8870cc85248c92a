//! Hover: six rotors at sqrt(m g / (6 C_T)) hold the vehicle still in the air.

mod common;

use hexacopter::model::Airframe;
use nalgebra::Vector3;

#[test]
fn hover_speed_holds_position_and_attitude_for_10_s() {
    let z0 = 10.0;
    let mut plant = common::hovering_plant(z0);
    let w_h = Airframe::default().hover_speed();
    // 279.8 rad/s at g = 9.98 (conventions.md), so 277.4 rad/s at g = 9.81.
    assert!((w_h - 277.4).abs() < 0.05, "hover speed {w_h}");

    plant.advance(10.0);
    let s = plant.state();
    let position_error = (s.position - Vector3::new(0.0, 0.0, z0)).norm();
    let rate = s.rates.norm();
    println!(
        "hover 10 s: position error {position_error:e} m (tol 1e-9), |rates| {rate:e} rad/s (tol 1e-12)"
    );
    // T - m g is zero up to the rounding of C_T w_h^2 (~1e-16 relative, i.e.
    // ~1e-15 m/s^2): over 10 s that is ~1e-13 m. The torques are zero up to the
    // rounding of sin/cos of the arm azimuths (~1e-16 x l C_T w_h^2 ~ 1e-16 N m,
    // / Jyy ~ 1e-15 rad/s^2): ~1e-14 rad/s after 10 s. The tolerances keep
    // 100x margin over those and are far below any real imbalance (one motor
    // off by 1e-9 rad/s already gives ~1e-8 m).
    assert!(position_error < 1e-9, "position error {position_error:e} m");
    assert!(rate < 1e-12, "body rates {rate:e} rad/s");
    assert!(s.velocity.norm() < 1e-10, "velocity {}", s.velocity);
}

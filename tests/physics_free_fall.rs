//! Free fall with the rotors stopped and the ground removed.

mod common;

use hexacopter::model::{Airframe, RigidBodyState};
use nalgebra::Vector3;

#[test]
fn free_fall_is_the_exact_parabola() {
    let airframe = Airframe::default();
    let g = airframe.g;
    let z0 = 0.0;
    let mut plant = common::plant(airframe, RigidBodyState::at_rest(Vector3::new(0.0, 0.0, z0)));
    plant.ground.enabled = false;
    let q_start = plant.state().attitude;

    // RK4 integrates z'' = -g exactly (the solution is a quadratic), so the only
    // error is rounding: four additions of 1/2 ulp per RK4 step into z and vz,
    // over N = 10 000 steps, bounded by ~N eps = 2e-12 relative (linear worst
    // case; a random walk would give ~1e-14). The sum of a constant increment
    // is biased, so the measured error sits in between (~1e-13 for z, ~4e-13 for
    // vz, bit-reproducible). 1e-12 is the brief's bound; any modelling error (a
    // wrong g, a thrust leak, a sub-step miscount) is many orders larger.
    // Relative to |z| = g t^2 / 2 (z0 = 0, so no zero crossing).
    let tol = 1e-12;
    let (mut worst_z, mut worst_v): (f64, f64) = (0.0, 0.0);
    for n in 1..=10_000 {
        plant.advance(1e-3);
        let t = n as f64 * 1e-3;
        let s = plant.state();
        let z = z0 - 0.5 * g * t * t;
        let vz = -g * t;
        worst_z = worst_z.max(((s.position.z - z) / z).abs());
        worst_v = worst_v.max(((s.velocity.z - vz) / vz).abs());
        // No force or torque other than gravity: the rest is exact.
        assert_eq!((s.position.x, s.position.y), (0.0, 0.0));
        assert_eq!((s.velocity.x, s.velocity.y), (0.0, 0.0));
        assert_eq!(s.rates, Vector3::zeros());
        assert_eq!(s.attitude, q_start);
    }
    println!("free fall 10 s: worst relative error z {worst_z:e}, vz {worst_v:e} (tol {tol:e})");
    assert!(worst_z < tol, "z relative error {worst_z:e}");
    assert!(worst_v < tol, "vz relative error {worst_v:e}");
    // 10 s of free fall: 490.5 m.
    assert!((plant.state().position.z + 490.5).abs() < 1e-9);
}

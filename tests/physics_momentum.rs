//! Torque-free tumbling conserves the total angular momentum in the earth
//! frame and the rotational kinetic energy (conventions.md, gyroscopic sign).

mod common;

use hexacopter::model::rigid_body::rotation_matrix;
use hexacopter::model::{Airframe, Hexacopter, RigidBodyState};
use nalgebra::Vector3;

/// Earth-frame angular momentum Q(q) (J nu + h e3) and energy 1/2 nu . J nu.
fn momentum_and_energy(plant: &Hexacopter) -> (Vector3<f64>, f64) {
    let s = plant.state();
    let j = Vector3::from(plant.airframe().inertia);
    let j_nu = j.component_mul(&s.rates);
    let body = j_nu + Vector3::new(0.0, 0.0, plant.rotor_momentum());
    (rotation_matrix(&s.attitude) * body, 0.5 * s.rates.dot(&j_nu))
}

#[test]
fn angular_momentum_and_energy_are_conserved_without_external_torque() {
    // g = 0 and C_tau = 0 with w1 = w3 = w5 != w2 = w4 = w6: the thrust torques
    // of (18), (19) cancel exactly, there is no drag torque, and the rotors'
    // angular momentum h = J_r (sum s_i w_i) = 3 J_r (300 - 200) != 0, so only
    // the Euler and gyroscopic terms act.
    let airframe = Airframe {
        g: 0.0,
        c_tau: 0.0,
        ..Airframe::default()
    };
    let state = RigidBodyState {
        rates: Vector3::new(1.0, -0.7, 0.4),
        attitude: common::quat(0.4, -0.3, 1.2),
        ..RigidBodyState::at_rest(Vector3::zeros())
    };
    let mut plant = common::plant(airframe, state);
    plant.ground.enabled = false;
    plant
        .set_rotor_speeds(&[300.0, 200.0, 300.0, 200.0, 300.0, 200.0])
        .unwrap();
    let h = plant.rotor_momentum();
    assert!((h - 300.0 * airframe.rotor_inertia).abs() < 1e-15, "h = {h}");
    assert_eq!(plant.wrench().torque.z, 0.0);

    let (l0, e0) = momentum_and_energy(&plant);
    let (mut worst_l, mut worst_e): (f64, f64) = (0.0, 0.0);
    for _ in 0..1000 {
        plant.advance(0.01);
        let (l, e) = momentum_and_energy(&plant);
        worst_l = worst_l.max((l - l0).norm() / l0.norm());
        worst_e = worst_e.max((e - e0).abs() / e0);
    }
    // RK4 at h = 1 ms with |nu| ~ 1.3 rad/s: local error ~ (|nu| h)^5 / 120 ~ 1e-17,
    // so ~1e-13 over 10 000 steps, plus the rounding of the per-step
    // renormalisation and of the cancelled thrust torques (~1e-16 N m x 10 s /
    // |L| ~ 0.15 kg m^2/s: ~1e-14). 1e-10 leaves > 100x margin. The paper's sign
    // of the gyroscopic term drifts |L| by ~7 % in 10 s (conventions.md).
    println!("10 s torque-free: worst relative drift |L| {worst_l:e}, E {worst_e:e} (tol 1e-10)");
    assert!(worst_l < 1e-10, "angular momentum drift {worst_l:e}");
    assert!(worst_e < 1e-10, "energy drift {worst_e:e}");
}

//! Property tests: any rotor command and any initial state give a finite state
//! with a unit quaternion after 1 s.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use hexacopter::model::{Airframe, RigidBodyState};
use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn initial_state() -> impl Strategy<Value = RigidBodyState> {
    (
        0.0..20.0f64,
        prop::array::uniform3(-10.0..10.0f64),
        (-PI..PI, -FRAC_PI_2..FRAC_PI_2, -PI..PI),
        prop::array::uniform3(-5.0..5.0f64),
    )
        .prop_map(|(z, v, (roll, pitch, yaw), rates)| RigidBodyState {
            position: Vector3::new(0.0, 0.0, z),
            velocity: Vector3::from(v),
            attitude: common::quat(roll, pitch, yaw),
            rates: Vector3::from(rates),
        })
}

proptest! {
    // Fixed seed: the same 256 cases on every run, like the hand-seeded LCGs of
    // the other tests; a failure prints its minimal input, so no regression
    // file is written into the source tree.
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: RngSeed::Fixed(0x4e7a_c0de),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn one_second_from_any_state_is_finite_and_unit(
        speeds in prop::array::uniform6(0.0..=500.0f64),
        start in initial_state(),
        ground in any::<bool>(),
    ) {
        let mut plant = common::plant(Airframe::default(), start);
        plant.ground.enabled = ground;
        plant.set_rotor_speeds(&speeds).unwrap();
        // Speeds above motor_speed_max (444 rad/s) are clamped, never rejected;
        // the others are taken as given.
        prop_assert_eq!(*plant.rotor_speeds(), speeds.map(|w| w.min(444.0)));
        plant.advance(1.0);
        let s = plant.state();
        prop_assert!(s.is_finite(), "{:?}", s);
        // Renormalised after each step: a few ulp from 1.
        let norm_error = (s.attitude.norm() - 1.0).abs();
        prop_assert!(norm_error < 1e-12, "| |q| - 1 | = {:e}", norm_error);
        if ground {
            // The ground never lets the vehicle end a step below z = 0.
            prop_assert!(s.position.z >= 0.0, "z = {}", s.position.z);
        }
    }
}

//! Control allocation: the pseudo-inverse, exactness where feasible, the
//! thrust > roll/pitch > yaw priority where not, and safety for any input.

use approx::assert_relative_eq;
use hexacopter::control::ControlAllocator;
use hexacopter::model::{Airframe, Allocation, Wrench, HEXA_X, ROTOR_COUNT};
use nalgebra::{Matrix4, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestCaseError};

fn airframe() -> Airframe {
    Airframe::paper_table3()
}

fn allocation(a: &Airframe) -> Allocation {
    Allocation::new(&HEXA_X, a.arm_length, a.c_t, a.c_tau)
}

fn allocator() -> ControlAllocator {
    let a = airframe();
    ControlAllocator::new(&allocation(&a), a.motor_speed_max)
}

fn hover_thrust() -> f64 {
    airframe().mass * airframe().g
}

/// Per-component scale of the wrench: the largest magnitude the rotors can reach.
fn scale() -> [f64; 4] {
    let a = airframe();
    let m = allocation(&a).matrix;
    let w2 = a.motor_speed_max.powi(2);
    [0, 1, 2, 3].map(|r| m.row(r).iter().map(|x| x.abs()).sum::<f64>() * w2)
}

fn components(w: &Wrench) -> [f64; 4] {
    [w.thrust, w.torque.x, w.torque.y, w.torque.z]
}

fn assert_speeds_valid(speeds: &[f64; ROTOR_COUNT]) {
    let w_max = airframe().motor_speed_max;
    assert!(
        speeds.iter().all(|w| w.is_finite() && (0.0..=w_max).contains(w)),
        "{speeds:?}"
    );
}

#[test]
fn pseudo_inverse_is_the_right_inverse_a_t_inverse_of_a_a_t() {
    let a = allocation(&airframe()).matrix;
    let explicit = a.transpose() * (a * a.transpose()).try_inverse().expect("full row rank");
    let pinv = *allocator().pseudo_inverse();
    for (x, y) in pinv.iter().zip(explicit.iter()) {
        assert_relative_eq!(*x, *y, max_relative = 1e-9, epsilon = 1e-9 * explicit.amax());
    }
    let identity = a * pinv;
    assert!((identity - Matrix4::identity()).amax() < 1e-12, "{identity}");
}

#[test]
fn hover_gives_six_equal_hover_speeds() {
    let out = allocator().allocate(&Wrench {
        thrust: hover_thrust(),
        torque: Vector3::zeros(),
    });
    for w in out.rotor_speeds {
        assert_relative_eq!(w, airframe().hover_speed(), max_relative = 1e-12);
    }
    assert_eq!((out.roll_pitch_scale, out.yaw_scale), (1.0, 1.0));
}

#[test]
fn thrust_is_clamped_to_zero_and_to_six_rotors_at_full_speed() {
    let alloc = allocator();
    let a = airframe();
    assert_relative_eq!(
        alloc.thrust_max(),
        6.0 * a.c_t * a.motor_speed_max.powi(2),
        max_relative = 1e-12
    );
    let full = alloc.allocate(&Wrench {
        thrust: 1e9,
        torque: Vector3::new(1.0, 1.0, 1.0),
    });
    for w in full.rotor_speeds {
        assert_relative_eq!(w, a.motor_speed_max, max_relative = 1e-12);
    }
    assert!(full.roll_pitch_scale < 1e-9, "{full:?}");
    let none = alloc.allocate(&Wrench {
        thrust: -50.0,
        torque: Vector3::new(1.0, -1.0, 1.0),
    });
    assert_eq!(none.rotor_speeds, [0.0; ROTOR_COUNT]);
}

#[test]
fn torque_authority_at_hover_matches_the_closed_forms() {
    let a = airframe();
    let w_h2 = a.hover_speed().powi(2);
    let [roll, pitch, yaw] = allocator().torque_authority(hover_thrust());
    // The most loaded rotor goes to zero first (w_max^2 - w_h^2 > w_h^2 here).
    assert_relative_eq!(roll, 3.0 * a.arm_length * a.c_t * w_h2, max_relative = 1e-9);
    assert_relative_eq!(
        pitch,
        2.0 * 3f64.sqrt() * a.arm_length * a.c_t * w_h2,
        max_relative = 1e-9
    );
    assert_relative_eq!(yaw, 6.0 * a.c_tau * w_h2, max_relative = 1e-9);
    println!("torque authority at hover (N m): roll {roll:.3}, pitch {pitch:.3}, yaw {yaw:.3}");
}

#[test]
fn yaw_gives_way_first_and_keeps_its_sign() {
    let alloc = allocator();
    let request = Wrench {
        thrust: hover_thrust(),
        torque: Vector3::new(1.5, -2.0, 40.0),
    };
    let out = alloc.allocate(&request);
    assert_speeds_valid(&out.rotor_speeds);
    assert_relative_eq!(out.wrench.thrust, request.thrust, max_relative = 1e-9);
    assert_relative_eq!(out.wrench.torque.x, 1.5, max_relative = 1e-9);
    assert_relative_eq!(out.wrench.torque.y, -2.0, max_relative = 1e-9);
    assert_eq!(out.roll_pitch_scale, 1.0);
    assert!(out.yaw_scale < 1.0 && out.yaw_scale > 0.0, "{out:?}");
    assert_relative_eq!(out.wrench.torque.z, 40.0 * out.yaw_scale, max_relative = 1e-9);
    // As much yaw as fits: some rotor sits on a limit.
    let w_max = airframe().motor_speed_max;
    assert!(
        out.rotor_speeds.iter().any(|&w| w < 1e-6 || w > w_max - 1e-6),
        "{out:?}"
    );
}

#[test]
fn roll_and_pitch_scale_together_around_the_thrust_when_they_alone_do_not_fit() {
    let alloc = allocator();
    let request = Wrench {
        thrust: hover_thrust(),
        torque: Vector3::new(30.0, 20.0, 5.0),
    };
    let out = alloc.allocate(&request);
    assert_speeds_valid(&out.rotor_speeds);
    assert_relative_eq!(out.wrench.thrust, request.thrust, max_relative = 1e-9);
    assert!(out.roll_pitch_scale < 1.0 && out.roll_pitch_scale > 0.0);
    // Direction of the roll/pitch torque kept.
    assert_relative_eq!(
        out.wrench.torque.x / out.wrench.torque.y,
        1.5,
        max_relative = 1e-9
    );
    assert_relative_eq!(
        out.wrench.torque.x,
        30.0 * out.roll_pitch_scale,
        max_relative = 1e-9
    );
    assert!(out.yaw_scale < 1.0);
}

#[test]
fn a_zero_yaw_row_is_handled_by_the_svd() {
    let a = Airframe {
        c_tau: 0.0,
        ..airframe()
    };
    let alloc = ControlAllocator::new(&allocation(&a), a.motor_speed_max);
    let out = alloc.allocate(&Wrench {
        thrust: hover_thrust(),
        torque: Vector3::new(0.5, -0.5, 3.0),
    });
    assert_speeds_valid(&out.rotor_speeds);
    assert_relative_eq!(out.wrench.thrust, hover_thrust(), max_relative = 1e-9);
    assert_relative_eq!(out.wrench.torque.x, 0.5, max_relative = 1e-9);
    assert_relative_eq!(out.wrench.torque.y, -0.5, max_relative = 1e-9);
    assert_eq!(out.wrench.torque.z, 0.0);
}

#[test]
fn non_finite_requests_are_safe() {
    let alloc = allocator();
    for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, -f64::MAX] {
        for k in 0..4 {
            let mut u = [hover_thrust(), 0.1, -0.1, 0.05];
            u[k] = v;
            let out = alloc.allocate(&Wrench {
                thrust: u[0],
                torque: Vector3::new(u[1], u[2], u[3]),
            });
            assert_speeds_valid(&out.rotor_speeds);
            assert!(out.roll_pitch_scale.is_finite() && out.yaw_scale.is_finite());
        }
    }
}

/// Wrenches built from rotor speeds inside the limits are feasible by
/// construction and come back exactly.
fn check_feasible_wrench_is_reproduced(speeds: [f64; ROTOR_COUNT]) -> Result<(), TestCaseError> {
    let a = airframe();
    let alloc = allocator();
    let request = allocation(&a).wrench(&speeds);
    let out = alloc.allocate(&request);
    // A^+ u may leave the box (about 40 % of such wrenches do); the
    // null-space redistribution must still find speeds that produce u.
    prop_assert!(
        out.roll_pitch_scale > 1.0 - 1e-9 && out.yaw_scale > 1.0 - 1e-9,
        "{:?}",
        out
    );
    for ((got, want), s) in components(&out.wrench)
        .iter()
        .zip(components(&request))
        .zip(scale())
    {
        prop_assert!((got - want).abs() <= 1e-9 * s, "{} vs {}", got, want);
    }
    assert_speeds_valid(&out.rotor_speeds);
    Ok(())
}

/// Around hover, moderate torques are always feasible: exact to 1e-9 relative.
fn check_moderate_wrench_around_hover_is_exact(
    thrust: f64,
    roll: f64,
    pitch: f64,
    yaw: f64,
) -> Result<(), TestCaseError> {
    let request = Wrench {
        thrust,
        torque: Vector3::new(roll, pitch, yaw),
    };
    let out = allocator().allocate(&request);
    prop_assert_eq!((out.roll_pitch_scale, out.yaw_scale), (1.0, 1.0));
    for (got, want) in components(&out.wrench).iter().zip(components(&request)) {
        prop_assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1e-3),
            "{} vs {}",
            got,
            want
        );
    }
    Ok(())
}

/// Any request, however wild: finite speeds in [0, w_max]; thrust kept
/// whenever it is feasible on its own; roll/pitch kept before yaw.
fn check_any_request_is_safe_and_prioritized(
    thrust: f64,
    roll: f64,
    pitch: f64,
    yaw: f64,
) -> Result<(), TestCaseError> {
    let alloc = allocator();
    let out = alloc.allocate(&Wrench {
        thrust,
        torque: Vector3::new(roll, pitch, yaw),
    });
    assert_speeds_valid(&out.rotor_speeds);
    let expected_thrust = thrust.clamp(0.0, alloc.thrust_max());
    prop_assert!((out.wrench.thrust - expected_thrust).abs() <= 1e-9 * alloc.thrust_max());
    // Yaw never takes room from roll/pitch: asking for yaw as well never
    // leaves less roll/pitch than asking for none (it may leave more, where
    // the requested yaw happens to make room).
    let without_yaw = alloc.allocate(&Wrench {
        thrust,
        torque: Vector3::new(roll, pitch, 0.0),
    });
    prop_assert!(
        out.roll_pitch_scale >= without_yaw.roll_pitch_scale - 1e-9,
        "{:?} vs {:?}",
        out,
        without_yaw
    );
    for (got, want, s) in [
        (out.wrench.torque.x, roll, out.roll_pitch_scale),
        (out.wrench.torque.y, pitch, out.roll_pitch_scale),
        (out.wrench.torque.z, yaw, out.yaw_scale),
    ] {
        prop_assert!(
            (got - want * s).abs() <= 1e-9 * want.abs().max(1.0),
            "{} vs {} * {}",
            got,
            want,
            s
        );
    }
    prop_assert!((0.0..=1.0).contains(&out.roll_pitch_scale) && (0.0..=1.0).contains(&out.yaw_scale));
    Ok(())
}

// The two cases proptest once shrank failures to (formerly replayed from
// tests/control_allocation.proptest-regressions), checked on every run.

#[test]
fn feasible_wrench_of_one_slow_rotor_is_reproduced() {
    check_feasible_wrench_is_reproduced([0.0, 0.0, 0.0, 0.0, 0.0, 9.835042003028471]).unwrap();
}

#[test]
fn a_huge_roll_request_at_moderate_thrust_is_safe_and_prioritized() {
    check_any_request_is_safe_and_prioritized(87.09317849708074, -673520.6031691995, 0.0, 0.0).unwrap();
}

proptest! {
    // Fixed seed, no regression file, as in the other property tests: the
    // same 256 cases of each property on every run (a failure prints its
    // minimal input).
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: RngSeed::Fixed(0xa110_ca7e),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn feasible_wrenches_are_reproduced(speeds in proptest::array::uniform6(0.0..444.0f64)) {
        check_feasible_wrench_is_reproduced(speeds)?;
    }

    #[test]
    fn moderate_wrenches_around_hover_are_exact(
        thrust in 40.0..100.0f64,
        roll in -3.0..3.0f64,
        pitch in -3.0..3.0f64,
        yaw in -3.0..3.0f64,
    ) {
        check_moderate_wrench_around_hover_is_exact(thrust, roll, pitch, yaw)?;
    }

    #[test]
    fn any_request_is_safe_and_prioritized(
        thrust in prop_oneof![-1e6..1e6f64, -200.0..200.0f64, 0.0..160.0f64],
        roll in prop_oneof![-1e6..1e6f64, -20.0..20.0f64],
        pitch in prop_oneof![-1e6..1e6f64, -20.0..20.0f64],
        yaw in prop_oneof![-1e6..1e6f64, -20.0..20.0f64],
    ) {
        check_any_request_is_safe_and_prioritized(thrust, roll, pitch, yaw)?;
    }
}

//! ZYX Euler angles <-> quaternion.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use common::Lcg;
use hexacopter::model::euler::wrap_angle;
use hexacopter::model::rigid_body::rotation_matrix;
use hexacopter::model::EulerAngles;
use nalgebra::Matrix3;

/// Rz(yaw) Ry(pitch) Rx(roll), eq. (3), built from elementary rotations.
fn zyx_matrix(e: &EulerAngles) -> Matrix3<f64> {
    let (sr, cr) = e.roll.sin_cos();
    let (sp, cp) = e.pitch.sin_cos();
    let (sy, cy) = e.yaw.sin_cos();
    let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    rz * ry * rx
}

#[test]
fn round_trip_away_from_gimbal_lock() {
    let mut rng = Lcg::new(0xe01e5);
    let max_pitch = 89f64.to_radians();
    let (mut worst_angle, mut worst_matrix): (f64, f64) = (0.0, 0.0);
    for _ in 0..20_000 {
        let e = EulerAngles {
            roll: rng.uniform(-PI, PI),
            pitch: rng.uniform(-max_pitch, max_pitch),
            yaw: rng.uniform(-PI, PI),
        };
        let q = e.to_quaternion();
        assert!((q.norm() - 1.0).abs() < 1e-15);
        // Q(q) of eq. (11) is eq. (3) for these angles.
        worst_matrix = worst_matrix.max((rotation_matrix(&q) - zyx_matrix(&e)).abs().max());
        let back = EulerAngles::from_quaternion(&q);
        for (a, b) in [(back.roll, e.roll), (back.pitch, e.pitch), (back.yaw, e.yaw)] {
            // Compare on the circle: roll = pi and -pi are the same angle.
            worst_angle = worst_angle.max(wrap_angle(a - b).abs());
        }
    }
    // atan2/asin of arguments rounded to ~1e-16, amplified near |pitch| = 89 deg by
    // 1/cos(pitch) = 57 (the arguments scale with cos pitch): ~1e-14 at worst.
    println!("Euler round trip: worst angle error {worst_angle:e} rad (tol 1e-12), Q(q) vs eq. (3) {worst_matrix:e}");
    assert!(worst_angle < 1e-12, "angle error {worst_angle:e}");
    assert!(worst_matrix < 1e-14, "Q(q) vs Rz Ry Rx {worst_matrix:e}");
}

#[test]
fn gimbal_lock_is_finite_and_represents_the_same_rotation() {
    let mut rng = Lcg::new(0x10c4);
    let mut worst: f64 = 0.0;
    for pitch in [FRAC_PI_2, -FRAC_PI_2] {
        for _ in 0..5000 {
            let e = EulerAngles {
                roll: rng.uniform(-PI, PI),
                pitch,
                yaw: rng.uniform(-PI, PI),
            };
            let q = e.to_quaternion();
            for q in [q, -q] {
                // -q is the same rotation.
                let back = EulerAngles::from_quaternion(&q);
                assert!(
                    back.roll.is_finite() && back.pitch.is_finite() && back.yaw.is_finite(),
                    "{back:?}"
                );
                assert_eq!(back.pitch, pitch);
                let err = (rotation_matrix(&back.to_quaternion()) - rotation_matrix(&q))
                    .abs()
                    .max();
                worst = worst.max(err);
            }
        }
    }
    // Only yaw -+ roll is defined there; the code puts it all in yaw. The rebuilt
    // rotation differs by the rounding of 2 atan2(q3, q0) and of sin/cos (~1e-16),
    // far below the 1e-9 tolerance. A wrong sign of the yaw -+ roll combination
    // would give an O(1) error.
    println!("gimbal lock: worst rotation-matrix error {worst:e} (tol 1e-9)");
    assert!(worst < 1e-9, "rotation error {worst:e}");
}

#[test]
fn angle_conventions_match_the_paper() {
    // Positive pitch tilts the nose (body +x) down: its earth z component is -sin(pitch).
    let q = common::quat(0.0, 0.2, 0.0);
    let nose = rotation_matrix(&q).column(0).into_owned();
    assert!((nose.z + 0.2f64.sin()).abs() < 1e-15);
    // Positive roll tilts body +y (left) up.
    let q = common::quat(0.2, 0.0, 0.0);
    let left = rotation_matrix(&q).column(1).into_owned();
    assert!((left.z - 0.2f64.sin()).abs() < 1e-15);
    // Positive yaw turns the nose from +x toward +y.
    let q = common::quat(0.0, 0.0, 0.2);
    let nose = rotation_matrix(&q).column(0).into_owned();
    assert!((nose.y - 0.2f64.sin()).abs() < 1e-15);
}

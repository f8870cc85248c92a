//! The allocation matrix built from the rotor table reproduces eqs. (17), (18),
//! (19), (21) of conventions.md written out literally.

mod common;

use common::Lcg;
use hexacopter::model::{Airframe, Allocation, HEXA_X};

/// Relative tolerance on each wrench component. Both sides are sums of six
/// products, each rounded to 1/2 ulp, plus the rounding of sin/cos of the
/// azimuths (sin(-30 deg) is not exactly -1/2): a few 1e-16 of the sum of the
/// absolute terms. 1e-12 leaves > 1000x margin while still catching any wrong
/// coefficient, sign or motor swap (those are O(1) relative errors).
const REL_TOL: f64 = 1e-12;

/// Compares `got` with `want`, relative to `scale`, the sum of the absolute
/// values of the terms (the torques can cancel to ~0, so |want| is not a scale).
/// Returns the relative error.
fn check(what: &str, got: f64, want: f64, scale: f64) -> f64 {
    let rel = (got - want).abs() / scale;
    assert!(
        rel <= REL_TOL,
        "{what}: got {got}, eq. gives {want}, relative error {rel:e}"
    );
    rel
}

#[test]
fn allocation_reproduces_eqs_17_18_19_21_for_random_speeds() {
    let paper = Airframe::default();
    let mut rng = Lcg::new(0x5eed_a110c);
    let mut worst: f64 = 0.0;
    for case in 0..2000 {
        // The paper's coefficients first, then random geometry and coefficients,
        // so that l, C_T and C_tau each enter the right rows.
        let (l, c_t, c_tau) = if case < 1000 {
            (paper.arm_length, paper.c_t, paper.c_tau)
        } else {
            (
                rng.uniform(0.1, 2.0),
                rng.uniform(1e-6, 1e-3),
                rng.uniform(0.0, 1e-4),
            )
        };
        let alloc = Allocation::new(&HEXA_X, l, c_t, c_tau);
        let w = rng.rotor_speeds(0.0, 500.0);
        let [w1, w2, w3, w4, w5, w6] = w.map(|x| x * x);

        // Literally as in conventions.md.
        let thrust = c_t * (w1 + w2 + w3 + w4 + w5 + w6); // (17)
        let roll = l * c_t * (-w2 + w5 + (-w1 - w3 + w4 + w6) / 2.0); // (18)
        let pitch = l * c_t * (3f64.sqrt() / 2.0) * (-w1 + w3 + w4 - w6); // (19)
        let yaw = c_tau * (-w1 + w2 - w3 + w4 - w5 + w6); // (21)
        let sum_sq = w1 + w2 + w3 + w4 + w5 + w6;

        let got = alloc.wrench(&w);
        worst = worst.max(check("thrust (17)", got.thrust, thrust, thrust));
        worst = worst.max(check("roll (18)", got.torque.x, roll, l * c_t * sum_sq));
        worst = worst.max(check("pitch (19)", got.torque.y, pitch, l * c_t * sum_sq));
        if c_tau > 0.0 {
            worst = worst.max(check("yaw (21)", got.torque.z, yaw, c_tau * sum_sq));
        } else {
            assert_eq!(got.torque.z, 0.0);
        }

        // Rotor angular momentum sign: sum s_i w_i = -w_r with
        // w_r = -w1 + w2 - w3 + w4 - w5 + w6 of eq. (22).
        let w_r = -w[0] + w[1] - w[2] + w[3] - w[4] + w[5];
        let scale: f64 = w.iter().sum();
        worst = worst.max(check("spin sum = -w_r", alloc.spin_sum(&w), -w_r, scale));
    }
    println!("allocation: worst relative error {worst:e} (tolerance {REL_TOL:e})");
}

#[test]
fn allocation_matrix_columns_match_the_geometry_table() {
    // One motor at a time, unit coefficients: column i is (1, sin a_i, -cos a_i, -s_i)
    // with the azimuths and spins of conventions.md. Exact values up to sin/cos rounding.
    let alloc = Allocation::new(&HEXA_X, 1.0, 1.0, 1.0);
    let h = 3f64.sqrt() / 2.0;
    // (thrust, roll, pitch, yaw) per motor.
    let expected = [
        [1.0, -0.5, -h, -1.0], // 1 front-right, CCW
        [1.0, -1.0, 0.0, 1.0], // 2 right, CW
        [1.0, -0.5, h, -1.0],  // 3 rear-right, CCW
        [1.0, 0.5, h, 1.0],    // 4 rear-left, CW
        [1.0, 1.0, 0.0, -1.0], // 5 left, CCW
        [1.0, 0.5, -h, 1.0],   // 6 front-left, CW
    ];
    for (i, col) in expected.iter().enumerate() {
        let mut w = [0.0; 6];
        w[i] = 1.0;
        let u = alloc.wrench(&w);
        let got = [u.thrust, u.torque.x, u.torque.y, u.torque.z];
        for k in 0..4 {
            // sin/cos of degrees converted to radians are within a few ulp.
            assert!(
                (got[k] - col[k]).abs() <= 1e-15,
                "motor {} row {k}: {} vs {}",
                i + 1,
                got[k],
                col[k]
            );
        }
    }
}

//! Rotor geometry and the 4x6 allocation from squared rotor speeds to
//! thrust and body torques (paper eqs. 16-21).

use nalgebra::{convert, RealField, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::math;

/// Number of rotors of a hexacopter.
pub const ROTOR_COUNT: usize = 6;

/// Where one rotor sits and which way it turns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotor {
    /// Azimuth a_i of the arm from body +x toward body +y (deg).
    pub azimuth_deg: f64,
    /// Spin s_i: +1 counter-clockwise seen from above (angular momentum along
    /// body +z), -1 clockwise.
    pub spin: f64,
}

/// The paper's layout (conventions.md): motors numbered clockwise seen from
/// above, starting front-right; the only layout that satisfies eqs. (18), (19)
/// and (21) together.
pub const HEXA_X: [Rotor; ROTOR_COUNT] = [
    Rotor {
        azimuth_deg: -30.0,
        spin: 1.0,
    },
    Rotor {
        azimuth_deg: -90.0,
        spin: -1.0,
    },
    Rotor {
        azimuth_deg: -150.0,
        spin: 1.0,
    },
    Rotor {
        azimuth_deg: 150.0,
        spin: -1.0,
    },
    Rotor {
        azimuth_deg: 90.0,
        spin: 1.0,
    },
    Rotor {
        azimuth_deg: 30.0,
        spin: -1.0,
    },
];

/// Thrust along body +z (N) and torques about the body axes (N m).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Wrench {
    /// Total thrust T of eq. (17) (N).
    pub thrust: f64,
    /// (tau_roll, tau_pitch, tau_yaw) of eqs. (18), (19), (21) (N m).
    pub torque: Vector3<f64>,
}

/// The linear map from squared rotor speeds to the wrench: rows T, tau_roll,
/// tau_pitch, tau_yaw; column i belongs to motor i + 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Allocation {
    /// The 4x6 matrix: (N, N m, N m, N m) per (rad/s)^2.
    pub matrix: SMatrix<f64, 4, ROTOR_COUNT>,
    /// Spin s_i of each rotor, for the rotor angular momentum.
    pub spins: SVector<f64, ROTOR_COUNT>,
}

impl Allocation {
    /// Builds the matrix from a rotor table: rotor i at r_i = l (cos a_i, sin a_i, 0)
    /// with thrust C_T w_i^2 e3 puts r_i x T_i e3 = C_T w_i^2 l (sin a_i, -cos a_i, 0)
    /// on the body, and its drag torque -s_i C_tau w_i^2 e3.
    pub fn new(rotors: &[Rotor; ROTOR_COUNT], arm_length: f64, c_t: f64, c_tau: f64) -> Self {
        let mut matrix = SMatrix::<f64, 4, ROTOR_COUNT>::zeros();
        let mut spins = SVector::<f64, ROTOR_COUNT>::zeros();
        for (i, rotor) in rotors.iter().enumerate() {
            let (sin_a, cos_a) = math::sin_cos(rotor.azimuth_deg.to_radians());
            matrix[(0, i)] = c_t;
            matrix[(1, i)] = c_t * arm_length * sin_a;
            matrix[(2, i)] = -c_t * arm_length * cos_a;
            matrix[(3, i)] = -rotor.spin * c_tau;
            spins[i] = rotor.spin;
        }
        Self { matrix, spins }
    }

    /// Wrench produced by rotor speeds `w` (rad/s).
    pub fn wrench(&self, w: &[f64; ROTOR_COUNT]) -> Wrench {
        let w_sq = SVector::<f64, ROTOR_COUNT>::from_fn(|i, _| w[i] * w[i]);
        let u = self.matrix * w_sq;
        Wrench {
            thrust: u[0],
            torque: Vector3::new(u[1], u[2], u[3]),
        }
    }

    /// The allocation matrix times `squares` (per rotor, (rad/s)^2): thrust
    /// (N) and torques (N m), eqs. (17)-(21). In any scalar and without a copy
    /// of the matrix converted into it, summed over the rotors in nalgebra's
    /// order of `matrix * squares` (column 0 scaled, then each next column
    /// added), so that the f64 bits are that product's.
    pub fn times<T: RealField + Copy>(&self, squares: &[T; ROTOR_COUNT]) -> [T; 4] {
        let column = |j: usize| -> [T; 4] {
            std::array::from_fn(|i| convert::<f64, T>(self.matrix[(i, j)]) * squares[j])
        };
        (1..ROTOR_COUNT).fold(column(0), |sum, j| {
            let c = column(j);
            std::array::from_fn(|i| c[i] + sum[i])
        })
    }

    /// Signed rotor speed sum sum_i s_i w_i (rad/s) = -w_r of eq. (22); times
    /// J_r it is the rotors' angular momentum along body +z. In any scalar, so
    /// that the plant, its held loads and the Jacobians sum in one order.
    pub fn spin_sum<T: RealField + Copy>(&self, w: &[T; ROTOR_COUNT]) -> T {
        (0..ROTOR_COUNT).fold(T::zero(), |sum, i| sum + convert::<f64, T>(self.spins[i]) * w[i])
    }
}

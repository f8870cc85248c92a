//! Control allocation: from the commanded thrust and torques to six rotor
//! speeds, inverting eqs. (17)-(21) with the minimum-norm (Moore-Penrose)
//! inverse and a priority scheme where the rotor limits bind.
//!
//! Unknowns are the squared speeds `w^2`, which the allocation matrix `A` (4x6,
//! [`crate::model::Allocation`]) maps linearly to `u = (T, tau_roll,
//! tau_pitch, tau_yaw)`. Of the solutions of `A w^2 = u`, `A^+ u` is the one of
//! least `|w^2|`: it spreads the effort evenly over the rotors. `A^+` (and a
//! basis `N` of the null space of `A`, two-dimensional for six rotors) is
//! computed once, at construction. Every other solution is `A^+ u + N z`.
//!
//! Where `A^+ u` leaves `[0, w_max^2]` for some rotor:
//! - If some `z` brings `A^+ u + N z` back inside, `u` is still produced
//!   exactly, with the `z` of least norm (closest to the even spread, and
//!   continuous with the unsaturated solution).
//! - Otherwise not all of `u` can be had. Priorities, highest first, and why:
//!   1. thrust, clamped to what six rotors can give (`[0, 6 C_T w_max^2]` for
//!      the paper's layout): losing altitude control is the worst failure;
//!   2. roll and pitch torque, scaled down by one factor (so the torque keeps
//!      its direction), the largest that fits around that thrust: the tilt
//!      steers the vehicle;
//!   3. yaw torque, scaled down to the largest that fits in the room left: the
//!      rotors' drag torque is weak (C_tau << l C_T), and a slow heading is harmless.
//!
//! "Largest that fits" is lexicographic: roll/pitch get the largest factor
//! for which *some* cut of the yaw (toward 0, never reversed) and some
//! null-space offset fit; yaw then gets the largest factor with that. Each is
//! a small linear program (unknowns: the factors and z; 16 or 14
//! constraints), solved exactly by a tableau simplex on the stack (about 1 us);
//! the unit tests check it against brute-force vertex enumeration. It runs
//! only when `A^+ u` is out of range, so the usual path is one 6x4 product. Without a two-dimensional null space (e.g. `C_tau = 0`,
//! a zero yaw row), the factors are found in closed form along `A^+ u` alone.

use nalgebra::{SMatrix, SVector, Vector2, Vector3, SVD};
use serde::{Deserialize, Serialize};

use crate::model::{Allocation, Wrench, ROTOR_COUNT};

type Squares = SVector<f64, ROTOR_COUNT>;
type NullBasis = SMatrix<f64, ROTOR_COUNT, 2>;

/// Constraint violations below this fraction of w_max^2 count as satisfied.
const FEASIBILITY_TOLERANCE: f64 = 1e-10;

/// Iterations the allocation's SVD may take before it gives up, far more
/// than the 4 x 6 matrix of an ordinary airframe needs.
const SVD_MAX_ITERATIONS: usize = 10_000;

/// Result of one allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocated {
    /// Rotor speed commands (rad/s), each in `[0, w_max]`, motor i + 1 at index i.
    pub rotor_speeds: [f64; ROTOR_COUNT],
    /// The wrench these speeds produce, `A w^2` (N, N m).
    pub wrench: Wrench,
    /// Factor in [0, 1] by which the produced roll and pitch torques are the
    /// requested ones (1: exact; 0 for an infinite request).
    pub roll_pitch_scale: f64,
    /// Factor by which the produced yaw torque is the requested one: in
    /// [0, 1], except in a degraded allocation (a lost rotor), where yaw is
    /// free and may even have the other sign.
    pub yaw_scale: f64,
}

/// Minimum-norm allocation with thrust > roll/pitch > yaw priority.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControlAllocator {
    matrix: SMatrix<f64, 4, ROTOR_COUNT>,
    /// Moore-Penrose inverse of `matrix`, (rad/s)^2 per (N, N m, N m, N m).
    pinv: SMatrix<f64, ROTOR_COUNT, 4>,
    /// Orthonormal basis of the null space of `matrix`, when it is two-dimensional.
    null: Option<NullBasis>,
    speed_max: f64,
    square_max: f64,
    thrust_max: f64,
    /// Largest |torque| (N m) any rotor speeds can produce, per axis; requests
    /// are first brought inside it so that infinities cannot create NaN.
    torque_bound: [f64; 3],
    /// Built for rotors of which one or more is not intact: yaw is then free
    /// (see [`ControlAllocator::with_health`]).
    degraded: bool,
}

impl ControlAllocator {
    /// Precomputes `A^+` and the null space for the matrix of `allocation`
    /// and the rotor speed limit `speed_max` (rad/s). `A^+` comes from an SVD,
    /// which also covers a rank-deficient `A` (e.g. `C_tau = 0`, where `A A^T`
    /// is singular): the missing component is then never produced.
    pub fn new(allocation: &Allocation, speed_max: f64) -> Self {
        Self::for_matrix(allocation.matrix, speed_max, false)
    }

    /// The allocator for rotors of health `eta_i` in [0, 1]: the matrix
    /// `A diag(eta)`, whose column of a lost rotor is zero, so that the
    /// minimum-norm solution never commands it and the priorities work with
    /// the rotors that remain.
    ///
    /// With any rotor below full health the allocation is *degraded*: yaw is
    /// given up. On the paper's PNPNPN layout one lost rotor leaves hover
    /// possible only with the opposite rotor at zero, and around that point
    /// roll and yaw torques come coupled; so thrust keeps its priority, roll
    /// and pitch are produced with the yaw torque free (of either sign), and
    /// only then is the yaw torque brought as close to the request as the
    /// remaining room allows. The thrust-only point, the largest thrust and
    /// the loops' torque limits use the null space (the freedom among the
    /// remaining rotors), not the minimum-norm direction alone.
    pub fn with_health(allocation: &Allocation, speed_max: f64, health: &[f64; ROTOR_COUNT]) -> Self {
        let mut matrix = allocation.matrix;
        for (i, &eta) in health.iter().enumerate() {
            matrix.column_mut(i).scale_mut(eta);
        }
        Self::for_matrix(matrix, speed_max, health.iter().any(|&eta| eta < 1.0))
    }

    fn for_matrix(matrix: SMatrix<f64, 4, ROTOR_COUNT>, speed_max: f64, degraded: bool) -> Self {
        let largest = matrix.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
        // nalgebra's `pseudo_inverse` iterates its SVD until it converges,
        // which on some finite but extreme matrices (entries spanning the
        // whole range of f64) is never: the FMU call would hang. The same SVD
        // (its default tolerance, so the same result wherever it converges)
        // with a bounded number of iterations gives up instead, and the
        // allocation then commands nothing.
        let mut pinv = SVD::try_new_unordered(matrix, true, true, 5.0 * f64::EPSILON, SVD_MAX_ITERATIONS)
            .and_then(|svd| svd.pseudo_inverse(largest * 1e-12).ok())
            .unwrap_or_else(SMatrix::<f64, ROTOR_COUNT, 4>::zeros);
        if degraded {
            // A lost rotor makes exact zeros (the lost rotor, often the one
            // opposite) that the SVD returns as round-off of either sign; left
            // so, they would put the thrust-only point outside the box and
            // steer the simplex through a degenerate vertex.
            flush_round_off(&mut pinv);
        }
        let speed_max = if speed_max.is_finite() {
            speed_max.max(0.0)
        } else {
            0.0
        };
        let square_max = speed_max * speed_max;
        let thrust_column: Squares = pinv.column(0).into_owned();
        let thrust_max = max_scale_along(&Squares::zeros(), &thrust_column, f64::INFINITY, square_max);
        let torque_bound =
            [1, 2, 3].map(|row| matrix.row(row).iter().map(|a| a.abs()).sum::<f64>() * square_max);
        let mut null = null_basis(&matrix, &pinv);
        if let (true, Some(basis)) = (degraded, &mut null) {
            flush_round_off(basis);
        }
        let mut allocator = Self {
            matrix,
            pinv,
            null,
            speed_max,
            square_max,
            thrust_max: if thrust_max.is_finite() { thrust_max } else { 0.0 },
            torque_bound,
            degraded,
        };
        if let (true, Some(null)) = (degraded, allocator.null) {
            // The largest thrust with zero torques, over the null space too:
            // an LP in (T, z) from T = 0, z = 0.
            let (n0, n1): (Squares, Squares) = (null.column(0).into_owned(), null.column(1).into_owned());
            let bound = matrix.row(0).iter().map(|a| a.abs()).sum::<f64>() * square_max;
            let rows = box_rows::<3, { 2 * ROTOR_COUNT + 2 }>(
                &Squares::zeros(),
                [&thrust_column, &n0, &n1],
                &[(0.0, bound)],
                square_max,
            );
            let best = simplex_max_first(&rows).map_or(0.0, |x| x[0].clamp(0.0, bound));
            allocator.thrust_max = allocator.thrust_max.max(best);
        }
        allocator
    }

    /// The feasible thrust-only point for `thrust` (N, within [0, thrust_max]):
    /// `A^+ (T, 0, 0, 0)`, moved by the least null-space offset when a lost
    /// rotor puts it outside the box.
    #[inline]
    fn thrust_only(&self, thrust: f64) -> Squares {
        let base: Squares = self.pinv.column(0) * thrust;
        if self.degraded {
            self.thrust_only_degraded(base)
        } else {
            base
        }
    }

    /// [`Self::thrust_only`] of a degraded allocator, out of line: the
    /// intact rotors' allocation, every sample, is only the product above.
    fn thrust_only_degraded(&self, base: Squares) -> Squares {
        let tolerance = FEASIBILITY_TOLERANCE * self.square_max;
        match &self.null {
            Some(null) if !in_box(&base, self.square_max, tolerance) => {
                let z = nearest_null_offset(&base, null, self.square_max).unwrap_or_else(Vector2::zeros);
                base + null * z
            }
            _ => base,
        }
    }

    /// Whether the allocation is degraded (a rotor below full health): yaw
    /// is then free, see [`Self::with_health`].
    pub fn is_degraded(&self) -> bool {
        self.degraded
    }

    /// Largest total thrust the rotors can give (N): `6 C_T w_max^2` for the paper's layout.
    pub fn thrust_max(&self) -> f64 {
        self.thrust_max
    }

    /// Rotor speed limit w_max (rad/s).
    pub fn speed_max(&self) -> f64 {
        self.speed_max
    }

    /// The pseudo-inverse `A^+` (6x4), (rad/s)^2 per (N, N m, N m, N m).
    pub fn pseudo_inverse(&self) -> &SMatrix<f64, ROTOR_COUNT, 4> {
        &self.pinv
    }

    /// Largest torque (N m) about each body axis, in either direction, that
    /// the minimum-norm solution can add to `thrust` (N) with the other two
    /// torques zero. The controller uses it as the attitude loops' output limit.
    pub fn torque_authority(&self, thrust: f64) -> [f64; 3] {
        let thrust = sanitize(thrust).clamp(0.0, self.thrust_max);
        if let (true, Some(null)) = (self.degraded, &self.null) {
            return self.degraded_torque_authority(null, &self.thrust_only(thrust));
        }
        let base = self.pinv.column(0) * thrust;
        [1, 2, 3].map(|k| {
            let column: Squares = self.pinv.column(k).into_owned();
            let up = max_scale_along(&base, &column, f64::INFINITY, self.square_max);
            let down = max_scale_along(&base, &(-column), f64::INFINITY, self.square_max);
            let authority = up.min(down);
            if authority.is_finite() {
                authority
            } else {
                0.0
            }
        })
    }

    /// [`Self::torque_authority`] when degraded: roll (pitch) torque with the
    /// pitch (roll) torque zero and the yaw free, the least of the two
    /// directions; yaw with roll and pitch zero, the larger of the two, so
    /// that the yaw loop keeps pushing where the rotors still can.
    fn degraded_torque_authority(&self, null: &NullBasis, base: &Squares) -> [f64; 3] {
        let (n0, n1): (Squares, Squares) = (null.column(0).into_owned(), null.column(1).into_owned());
        let m = self.square_max;
        let yaw: Squares = self.pinv.column(3).into_owned();
        let reach = |dir: &Squares, bound: f64, yaw_free: bool| -> f64 {
            let x = if yaw_free {
                let yaw_bound = self.torque_bound[2];
                let rows = box_rows::<4, { 2 * ROTOR_COUNT + 4 }>(
                    base,
                    [dir, &yaw, &n0, &n1],
                    &[(0.0, bound), (-yaw_bound, yaw_bound)],
                    m,
                );
                simplex_max_first(&rows).map(|x| x[0])
            } else {
                let rows = box_rows::<3, { 2 * ROTOR_COUNT + 2 }>(base, [dir, &n0, &n1], &[(0.0, bound)], m);
                simplex_max_first(&rows).map(|x| x[0])
            };
            x.map_or(0.0, |v| v.clamp(0.0, bound))
        };
        [1, 2, 3].map(|k| {
            let column: Squares = self.pinv.column(k).into_owned();
            let bound = self.torque_bound[k - 1];
            let (up, down) = (reach(&column, bound, k != 3), reach(&(-column), bound, k != 3));
            if k == 3 {
                up.max(down)
            } else {
                up.min(down)
            }
        })
    }

    /// Rotor speeds for the requested wrench; see the module docs for what
    /// gives way where the limits bind. NaN components count as 0. The speeds
    /// are always finite and in `[0, w_max]`.
    pub fn allocate(&self, request: &Wrench) -> Allocated {
        let thrust = sanitize(request.thrust).clamp(0.0, self.thrust_max);
        let [bx, by, bz] = self.torque_bound;
        // Requests beyond what any rotor speeds reach are first brought into
        // range, roll and pitch by one common factor so the direction is kept.
        let (roll, pitch, roll_pitch_bound) = bound_pair(request.torque.x, request.torque.y, bx, by);
        let (yaw, _, yaw_bound) = bound_pair(request.torque.z, 0.0, bz, 0.0);

        // Thrust alone is feasible by construction of thrust_max.
        let base = self.thrust_only(thrust);
        let roll_pitch: Squares = self.pinv.column(1) * roll + self.pinv.column(2) * pitch;
        let yaw_part: Squares = self.pinv.column(3) * yaw;
        let full = base + roll_pitch + yaw_part;
        let tolerance = FEASIBILITY_TOLERANCE * self.square_max;
        let (squares, roll_pitch_scale, yaw_scale) = if in_box(&full, self.square_max, tolerance) {
            (full, 1.0, 1.0)
        } else {
            self.saturated(&base, &roll_pitch, &yaw_part, yaw)
        };

        let rotor_speeds: [f64; ROTOR_COUNT] = std::array::from_fn(|i| {
            // The clamp only removes round-off; sqrt of the clamped value can't be NaN.
            let square = squares[i].clamp(0.0, self.square_max);
            square.sqrt().min(self.speed_max)
        });
        Allocated {
            rotor_speeds,
            wrench: self.wrench_of(&rotor_speeds),
            roll_pitch_scale: roll_pitch_scale * roll_pitch_bound,
            yaw_scale: yaw_scale * yaw_bound,
        }
    }

    /// Where `A^+ u` is out of range: the priorities of the module docs.
    /// Kept out of line and marked cold: most samples are in range, and with
    /// this inlined [`Self::allocate`] kept a frame of 2 kB and the vectors
    /// it needs in memory on every sample.
    #[cold]
    #[inline(never)]
    fn saturated(
        &self,
        base: &Squares,
        roll_pitch: &Squares,
        yaw_part: &Squares,
        yaw: f64,
    ) -> (Squares, f64, f64) {
        if let (true, Some(null)) = (self.degraded, &self.null) {
            self.redistribute_without_yaw(null, base, roll_pitch, yaw)
        } else if let Some(null) = &self.null {
            self.redistribute(null, base, roll_pitch, yaw_part)
        } else {
            let roll_pitch_scale = max_scale_along(base, roll_pitch, 1.0, self.square_max);
            let base = base + roll_pitch * roll_pitch_scale;
            let yaw_scale = max_scale_along(&base, yaw_part, 1.0, self.square_max);
            (base + yaw_part * yaw_scale, roll_pitch_scale, yaw_scale)
        }
    }

    /// The case where `A^+ u` is out of range and a null space exists.
    /// 1. If some null-space offset makes `u` feasible, use the least one: exact.
    /// 2. Else the largest roll/pitch factor s for which *some* yaw factor
    ///    t in [0, 1] and offset z fit (yaw may be cut to make room, never the
    ///    other way round): an LP in (s, t, z).
    /// 3. Then the largest yaw factor t with that s: an LP in (t, z).
    /// 4. Then the least offset z that realizes both.
    fn redistribute(
        &self,
        null: &NullBasis,
        base: &Squares,
        roll_pitch: &Squares,
        yaw_part: &Squares,
    ) -> (Squares, f64, f64) {
        let m = self.square_max;
        let full = base + roll_pitch + yaw_part;
        if let Some(z) = nearest_null_offset(&full, null, m) {
            return (full + null * z, 1.0, 1.0);
        }
        let (n0, n1): (Squares, Squares) = (null.column(0).into_owned(), null.column(1).into_owned());
        // Largest yaw factor for the roll/pitch part in `base`, given a feasible
        // start: yaw factor `t0` and offset `z0` (the simplex starts from a
        // feasible point); an LP in (t - t0, z - z0).
        let yaw_lp = |base: &Squares, t0: f64, z0: Vector2<f64>| -> f64 {
            if yaw_part.iter().all(|&d| d == 0.0) {
                return 1.0;
            }
            let start = base + yaw_part * t0 + null * z0;
            let rows =
                box_rows::<3, { 2 * ROTOR_COUNT + 2 }>(&start, [yaw_part, &n0, &n1], &[(-t0, 1.0 - t0)], m);
            simplex_max_first(&rows).map_or(t0, |x| (t0 + x[0]).clamp(0.0, 1.0))
        };
        let finish = |centre: Squares, roll_pitch_scale: f64, yaw_scale: f64| {
            // Only round-off can leave no offset or centre + N z outside the
            // box; the final clamp in `allocate` removes it.
            let z = nearest_null_offset(&centre, null, m).unwrap_or_else(Vector2::zeros);
            (centre + null * z, roll_pitch_scale, yaw_scale)
        };
        // Usually the full roll/pitch fits with the yaw cut to 0: then only yaw is cut.
        let full_roll_pitch = base + roll_pitch;
        if let Some(z0) = nearest_null_offset(&full_roll_pitch, null, m) {
            let yaw_scale = yaw_lp(&full_roll_pitch, 0.0, z0);
            return finish(full_roll_pitch + yaw_part * yaw_scale, 1.0, yaw_scale);
        }
        // Largest roll/pitch factor with any yaw factor in [0, 1]: an LP in
        // (s, t, z) from the feasible thrust-only point s = t = 0, z = 0.
        let rows = box_rows::<4, { 2 * ROTOR_COUNT + 4 }>(
            base,
            [roll_pitch, yaw_part, &n0, &n1],
            &[(0.0, 1.0), (0.0, 1.0)],
            m,
        );
        let Some(x) = simplex_max_first(&rows) else {
            return finish(*base, 0.0, 0.0);
        };
        let roll_pitch_scale = x[0].clamp(0.0, 1.0);
        let base = base + roll_pitch * roll_pitch_scale;
        let yaw_scale = yaw_lp(&base, x[1].clamp(0.0, 1.0), Vector2::new(x[2], x[3]));
        finish(base + yaw_part * yaw_scale, roll_pitch_scale, yaw_scale)
    }

    /// [`Self::redistribute`] when degraded: yaw is free.
    /// 1. If some null-space offset makes the request feasible, the least one.
    /// 2. Else the largest roll/pitch factor s for which *some* yaw torque y
    ///    (either sign, within what rotors reach) and offset z fit: an LP in
    ///    (s, y, z) from the thrust-only point.
    /// 3. Then the yaw torque closest to the request with that s, moving from
    ///    the y of step 2 toward it: an LP in (y, z).
    /// 4. The least offset z that realizes both.
    fn redistribute_without_yaw(
        &self,
        null: &NullBasis,
        base: &Squares,
        roll_pitch: &Squares,
        yaw_request: f64,
    ) -> (Squares, f64, f64) {
        let m = self.square_max;
        let yaw: Squares = self.pinv.column(3).into_owned();
        let full = base + roll_pitch + yaw * yaw_request;
        if let Some(z) = nearest_null_offset(&full, null, m) {
            return (full + null * z, 1.0, 1.0);
        }
        let (n0, n1): (Squares, Squares) = (null.column(0).into_owned(), null.column(1).into_owned());
        let yaw_bound = self.torque_bound[2];
        let rows = box_rows::<4, { 2 * ROTOR_COUNT + 4 }>(
            base,
            [roll_pitch, &yaw, &n0, &n1],
            &[(0.0, 1.0), (-yaw_bound, yaw_bound)],
            m,
        );
        let (scale, y0, z0) = simplex_max_first(&rows).map_or((0.0, 0.0, Vector2::zeros()), |x| {
            (x[0].clamp(0.0, 1.0), x[1], Vector2::new(x[2], x[3]))
        });
        let centre = base + roll_pitch * scale;
        // Toward the request from y0: maximize u = sign (y - y0) <= |request - y0|.
        let sign = if yaw_request >= y0 { 1.0 } else { -1.0 };
        let start = centre + yaw * y0 + null * z0;
        let rows = box_rows::<3, { 2 * ROTOR_COUNT + 2 }>(
            &start,
            [&(yaw * sign), &n0, &n1],
            &[(-2.0 * yaw_bound, (yaw_request - y0).abs())],
            m,
        );
        let y = y0 + sign * simplex_max_first(&rows).map_or(0.0, |x| x[0].max(0.0));
        let centre = centre + yaw * y;
        let z = nearest_null_offset(&centre, null, m).unwrap_or(z0);
        let yaw_scale = if yaw_request != 0.0 { y / yaw_request } else { 1.0 };
        (centre + null * z, scale, yaw_scale)
    }

    /// The wrench `A w^2` that rotor speeds `w` (rad/s) produce (N, N m).
    pub fn wrench_of(&self, rotor_speeds: &[f64; ROTOR_COUNT]) -> Wrench {
        let squares = Squares::from_fn(|i, _| rotor_speeds[i] * rotor_speeds[i]);
        let u = self.matrix * squares;
        Wrench {
            thrust: u[0],
            torque: Vector3::new(u[1], u[2], u[3]),
        }
    }
}

/// Orthonormal basis of the null space of `a` from the projector `I - A^+ A`,
/// if that space is two-dimensional (full row rank 4).
fn null_basis(a: &SMatrix<f64, 4, ROTOR_COUNT>, pinv: &SMatrix<f64, ROTOR_COUNT, 4>) -> Option<NullBasis> {
    let projector = SMatrix::<f64, ROTOR_COUNT, ROTOR_COUNT>::identity() - pinv * a;
    let eigen = projector.symmetric_eigen();
    // A projector's eigenvalues are 0 or 1; the null space is the eigenspace of 1.
    let mut ones = (0..ROTOR_COUNT).filter(|&i| eigen.eigenvalues[i] > 0.5);
    match (ones.next(), ones.next(), ones.next()) {
        (Some(i), Some(j), None) => Some(NullBasis::from_columns(&[
            eigen.eigenvectors.column(i).into_owned(),
            eigen.eigenvectors.column(j).into_owned(),
        ])),
        _ => None,
    }
}

/// Sets the entries of each column below 1e-9 of its largest to zero.
fn flush_round_off<const C: usize>(m: &mut SMatrix<f64, ROTOR_COUNT, C>) {
    for mut column in m.column_iter_mut() {
        let largest = column.amax();
        column.iter_mut().for_each(|x| {
            if x.abs() < 1e-9 * largest {
                *x = 0.0;
            }
        });
    }
}

/// True when every component is in [0, square_max] within `tolerance`.
fn in_box(squares: &Squares, square_max: f64, tolerance: f64) -> bool {
    squares
        .iter()
        .all(|&w2| w2 >= -tolerance && w2 <= square_max + tolerance)
}

/// Brings `(a, b)` inside `|a| <= bound_a`, `|b| <= bound_b` by one common
/// factor, returned third (relative to the request; 0 for an infinite one,
/// whose direction is kept). NaN counts as 0.
#[inline]
fn bound_pair(a: f64, b: f64, bound_a: f64, bound_b: f64) -> (f64, f64, f64) {
    let (a, b) = (sanitize(a), sanitize(b));
    if a.is_infinite() || b.is_infinite() {
        return bound_infinite_pair(a, b, bound_a, bound_b);
    }
    bound_finite_pair(a, b, bound_a, bound_b)
}

/// [`bound_pair`] of an infinite request: its direction, at the bounds.
/// Out of line, so that the recursion does not keep `bound_pair` from
/// inlining into every sample's allocation.
#[cold]
#[inline(never)]
fn bound_infinite_pair(a: f64, b: f64, bound_a: f64, bound_b: f64) -> (f64, f64, f64) {
    let unit = |v: f64| if v.is_infinite() { v.signum() } else { 0.0 };
    let (a, b, _) = bound_pair(unit(a) * bound_a, unit(b) * bound_b, bound_a, bound_b);
    (a, b, 0.0)
}

/// [`bound_pair`] of finite `a`, `b` (NaN already 0).
#[inline]
fn bound_finite_pair(a: f64, b: f64, bound_a: f64, bound_b: f64) -> (f64, f64, f64) {
    let mut factor = 1.0_f64;
    if a.abs() > bound_a {
        factor = factor.min(bound_a / a.abs());
    }
    if b.abs() > bound_b {
        factor = factor.min(bound_b / b.abs());
    }
    (a * factor, b * factor, factor)
}

/// NaN -> 0, everything else unchanged.
fn sanitize(v: f64) -> f64 {
    if v.is_nan() {
        0.0
    } else {
        v
    }
}

/// Largest s in [0, cap] with `base + s dir` inside [0, square_max] for every
/// rotor, given `base` inside (round-off outside counts as on the bound).
fn max_scale_along(base: &Squares, dir: &Squares, cap: f64, square_max: f64) -> f64 {
    let mut scale = cap;
    for (b, d) in base.iter().zip(dir.iter()) {
        if *d > 0.0 {
            scale = scale.min((square_max - b) / d);
        } else if *d < 0.0 {
            scale = scale.min(b / -d);
        }
    }
    if scale.is_nan() {
        0.0
    } else {
        scale.max(0.0)
    }
}

/// Largest number of unknowns and of constraint rows [`simplex_max_first`] takes.
const LP_MAX_UNKNOWNS: usize = 4;
const LP_MAX_ROWS: usize = 2 * ROTOR_COUNT + 4;
/// Tableau columns: each unknown split into a positive and a negative part,
/// one slack per row, the right-hand side last.
const LP_COLUMNS: usize = 2 * LP_MAX_UNKNOWNS + LP_MAX_ROWS + 1;

/// The point of largest first coordinate `x_0` in `{x in R^D : a_r . x <= b_r}`,
/// a bounded polytope that contains `x = 0` (every `b_r >= 0`; round-off below
/// 0 counts as 0), by the tableau simplex method with Bland's rule (which
/// cannot cycle). `None` if `x = 0` is not feasible, or if the problem turns
/// out unbounded or hits the iteration cap, which a boxed allocation problem can't.
fn simplex_max_first<const D: usize, const R: usize>(
    rows: &[(SVector<f64, D>, f64); R],
) -> Option<SVector<f64, D>> {
    if D > LP_MAX_UNKNOWNS || R > LP_MAX_ROWS {
        return None;
    }
    const EPS: f64 = 1e-12;
    const RHS: usize = LP_COLUMNS - 1;
    let slack = 2 * LP_MAX_UNKNOWNS;
    let mut t = [[0.0; LP_COLUMNS]; LP_MAX_ROWS + 1];
    let mut basis = [0usize; LP_MAX_ROWS];
    for (r, (a, b)) in rows.iter().enumerate() {
        // Unit rows keep the pivots comparable.
        let norm = a.norm();
        let scale = if norm > 0.0 && norm.is_finite() {
            1.0 / norm
        } else {
            0.0
        };
        for k in 0..D {
            t[r][2 * k] = a[k] * scale;
            t[r][2 * k + 1] = -a[k] * scale;
        }
        t[r][slack + r] = 1.0;
        let rhs = if scale > 0.0 { b * scale } else { b.max(0.0) };
        if rhs < -1e-6 {
            // x = 0 is not feasible: the caller broke the precondition.
            return None;
        }
        t[r][RHS] = rhs.max(0.0);
        basis[r] = slack + r;
    }
    // Objective row: maximize x_0 = y_0 - y_1, kept as z - c.y = 0.
    let objective = R;
    t[objective][0] = -1.0;
    t[objective][1] = 1.0;
    for _ in 0..200 {
        let Some(enter) = (0..RHS).find(|&j| t[objective][j] < -EPS) else {
            let mut x = SVector::<f64, D>::zeros();
            for (r, &var) in basis.iter().enumerate().take(R) {
                if var < 2 * D {
                    let sign = if var % 2 == 0 { 1.0 } else { -1.0 };
                    x[var / 2] += sign * t[r][RHS];
                }
            }
            return Some(x);
        };
        let mut leave: Option<usize> = None;
        for r in 0..R {
            if t[r][enter] > EPS {
                let ratio = t[r][RHS] / t[r][enter];
                let better = match leave {
                    None => true,
                    Some(l) => {
                        let best = t[l][RHS] / t[l][enter];
                        ratio < best - EPS || (ratio <= best + EPS && basis[r] < basis[l])
                    }
                };
                if better {
                    leave = Some(r);
                }
            }
        }
        let l = leave?;
        let pivot = t[l][enter];
        for value in t[l].iter_mut() {
            *value /= pivot;
        }
        let pivot_row = t[l];
        for (r, row) in t.iter_mut().enumerate().take(R + 1) {
            if r != l && row[enter] != 0.0 {
                let f = row[enter];
                for (value, p) in row.iter_mut().zip(pivot_row.iter()) {
                    *value -= f * p;
                }
            }
        }
        basis[l] = enter;
    }
    None
}

/// Rows of an LP in x: `0 <= base + K x <= square_max` per rotor, with `K`
/// given column by column, then `lo_k <= x_k <= hi_k` for the first
/// `bounds.len()` unknowns.
fn box_rows<const D: usize, const R: usize>(
    base: &Squares,
    columns: [&Squares; D],
    bounds: &[(f64, f64)],
    square_max: f64,
) -> [(SVector<f64, D>, f64); R] {
    let mut rows = [(SVector::<f64, D>::zeros(), 0.0); R];
    for i in 0..ROTOR_COUNT {
        let a = SVector::<f64, D>::from_fn(|k, _| columns[k][i]);
        rows[2 * i] = (a, square_max - base[i]);
        rows[2 * i + 1] = (-a, base[i]);
    }
    for (k, &(lo, hi)) in bounds.iter().enumerate() {
        let unit = SVector::<f64, D>::from_fn(|r, _| if r == k { 1.0 } else { 0.0 });
        rows[2 * ROTOR_COUNT + 2 * k] = (unit, hi);
        rows[2 * ROTOR_COUNT + 2 * k + 1] = (-unit, -lo);
    }
    rows
}

/// The z of least norm that puts `centre + N z` inside [0, square_max]:
/// 0 if that works, else the nearest point of the feasible polygon, which
/// lies at the foot of the perpendicular onto one of its edges or at a vertex.
fn nearest_null_offset(centre: &Squares, null: &NullBasis, square_max: f64) -> Option<Vector2<f64>> {
    let mut rows = [(Vector2::zeros(), 0.0); 2 * ROTOR_COUNT];
    for i in 0..ROTOR_COUNT {
        let g = Vector2::new(null[(i, 0)], null[(i, 1)]);
        rows[2 * i] = (g, square_max - centre[i]);
        rows[2 * i + 1] = (-g, centre[i]);
    }
    let tolerance = FEASIBILITY_TOLERANCE * square_max;
    let feasible = |z: &Vector2<f64>| rows.iter().all(|(g, h)| g.dot(z) <= h + tolerance);
    let origin = Vector2::zeros();
    if feasible(&origin) {
        return Some(origin);
    }
    let mut best: Option<Vector2<f64>> = None;
    let mut consider = |z: Vector2<f64>| {
        if best.map_or(true, |b| z.norm_squared() < b.norm_squared()) && feasible(&z) {
            best = Some(z);
        }
    };
    for (g, h) in &rows {
        let g2 = g.norm_squared();
        if g2 > 0.0 {
            consider(g * (h / g2));
        }
    }
    for i in 0..rows.len() {
        for j in i + 1..rows.len() {
            let (gi, gj) = (rows[i].0, rows[j].0);
            let det = gi.x * gj.y - gi.y * gj.x;
            if det.abs() <= 1e-12 * gi.norm() * gj.norm() {
                continue;
            }
            let (hi, hj) = (rows[i].1, rows[j].1);
            consider(Vector2::new(
                (hi * gj.y - hj * gi.y) / det,
                (gi.x * hj - gj.x * hi) / det,
            ));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    //! The simplex against brute-force vertex enumeration on the allocation's own LPs.

    use super::*;
    use crate::model::{Airframe, HEXA_X};

    /// The simplex's optimum of `rows` (a box of `m` plus the LP's own
    /// rows) equals the vertex enumeration's.
    pub(super) fn assert_simplex_agrees<const D: usize, const R: usize>(
        rows: &[(SVector<f64, D>, f64); R],
        m: f64,
    ) {
        let tolerance: [f64; R] = std::array::from_fn(|r| {
            if r < 2 * ROTOR_COUNT {
                FEASIBILITY_TOLERANCE * m
            } else {
                1e-12
            }
        });
        let reference = lp_max_first(rows, &tolerance).expect("x = 0 is feasible");
        let simplex = simplex_max_first(rows).expect("bounded")[0];
        assert!((reference - simplex).abs() < 1e-9, "{reference} vs {simplex}");
    }

    /// Largest first coordinate over the bounded polytope `{x : a . x <= b + tol}`
    /// of dimension `D`, by enumerating its vertices (`D` active rows at a time);
    /// `None` if no vertex is feasible. `tolerance[r]` is the slack allowed on row r.
    pub(super) fn lp_max_first<const D: usize, const R: usize>(
        rows: &[(SVector<f64, D>, f64); R],
        tolerance: &[f64; R],
    ) -> Option<f64> {
        // Unit-normalized copies for the vertex solves (the check uses the originals).
        // A zero row stays zero and makes every solve that picks it singular.
        let unit = rows.map(|(a, b)| {
            let norm = a.norm();
            if norm > 0.0 && norm.is_finite() {
                (a / norm, b / norm)
            } else {
                (SVector::<f64, D>::zeros(), 0.0)
            }
        });
        let mut best: Option<f64> = None;
        let mut pick: [usize; D] = std::array::from_fn(|i| i);
        loop {
            if let Some(x) = solve(pick.map(|r| unit[r])) {
                let better = best.map_or(true, |b| x[0] > b);
                if better
                    && rows
                        .iter()
                        .zip(tolerance)
                        .all(|((a, b), tol)| a.dot(&x) <= b + tol)
                {
                    best = Some(x[0]);
                }
            }
            // Next D-combination of 0..R in lexicographic order.
            let Some(i) = (0..D).rev().find(|&i| pick[i] < R - D + i) else {
                return best;
            };
            pick[i] += 1;
            for j in i + 1..D {
                pick[j] = pick[j - 1] + 1;
            }
        }
    }

    /// Solves `a_r . x = b_r` for D unit-norm rows by Gaussian elimination with
    /// partial pivoting; `None` when (nearly) singular, i.e. when the rows don't
    /// meet in one point.
    fn solve<const D: usize>(rows: [(SVector<f64, D>, f64); D]) -> Option<SVector<f64, D>> {
        let mut m = [[0.0; D]; D];
        let mut rhs = [0.0; D];
        for (r, (a, b)) in rows.iter().enumerate() {
            for (dst, src) in m[r].iter_mut().zip(a.iter()) {
                *dst = *src;
            }
            rhs[r] = *b;
        }
        for col in 0..D {
            let pivot = (col..D).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
            if m[pivot][col].abs() < 1e-9 {
                return None;
            }
            m.swap(col, pivot);
            rhs.swap(col, pivot);
            let pivot_row = m[col];
            for r in col + 1..D {
                let f = m[r][col] / pivot_row[col];
                for (value, p) in m[r][col..].iter_mut().zip(&pivot_row[col..]) {
                    *value -= f * p;
                }
                rhs[r] -= f * rhs[col];
            }
        }
        let mut x = SVector::<f64, D>::zeros();
        for r in (0..D).rev() {
            let tail: f64 = (r + 1..D).map(|c| m[r][c] * x[c]).sum();
            x[r] = (rhs[r] - tail) / m[r][r];
        }
        Some(x)
    }

    #[test]
    fn simplex_matches_vertex_enumeration() {
        let a = Airframe::paper_table3();
        let allocation = Allocation::new(&HEXA_X, a.arm_length, a.c_t, a.c_tau);
        let alloc = ControlAllocator::new(&allocation, a.motor_speed_max);
        let null = alloc.null.expect("two-dimensional null space");
        let (n0, n1): (Squares, Squares) = (null.column(0).into_owned(), null.column(1).into_owned());
        let m = alloc.square_max;
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut random = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..300 {
            let thrust = (random() * 0.5 + 0.5) * alloc.thrust_max;
            let base: Squares = alloc.pinv.column(0) * thrust;
            let roll_pitch: Squares =
                alloc.pinv.column(1) * (40.0 * random()) + alloc.pinv.column(2) * (40.0 * random());
            let yaw: Squares = alloc.pinv.column(3) * (40.0 * random());
            let rows = box_rows::<4, { 2 * ROTOR_COUNT + 4 }>(
                &base,
                [&roll_pitch, &yaw, &n0, &n1],
                &[(0.0, 1.0), (0.0, 1.0)],
                m,
            );
            assert_simplex_agrees(&rows, m);
            let rows = box_rows::<3, { 2 * ROTOR_COUNT + 2 }>(&base, [&yaw, &n0, &n1], &[(0.0, 1.0)], m);
            assert_simplex_agrees(&rows, m);
        }
    }
}

#[cfg(test)]
mod degraded_tests {
    //! The allocation with a lost rotor: its LPs against vertex enumeration,
    //! and the hover that is left.

    use super::tests::lp_max_first;
    use super::*;
    use crate::model::{Airframe, HEXA_X};

    fn allocator_without(lost: usize) -> ControlAllocator {
        let a = Airframe::default();
        let allocation = Allocation::new(&HEXA_X, a.arm_length, a.c_t, a.c_tau);
        let mut health = [1.0; ROTOR_COUNT];
        health[lost] = 0.0;
        ControlAllocator::with_health(&allocation, a.motor_speed_max, &health)
    }

    #[test]
    fn without_one_rotor_the_thrust_left_is_four_rotors_at_full_speed() {
        let a = Airframe::default();
        for lost in 0..ROTOR_COUNT {
            let c = allocator_without(lost);
            // Zero torques need the opposite rotor at zero: four rotors remain.
            let expected = 4.0 * a.c_t * a.motor_speed_max.powi(2);
            assert!(
                (c.thrust_max() - expected).abs() < 1e-9 * expected,
                "lost {}",
                lost + 1
            );
            let hover = c.allocate(&Wrench {
                thrust: a.mass * a.g,
                torque: Vector3::zeros(),
            });
            let opposite = (lost + 3) % ROTOR_COUNT;
            assert_eq!(hover.rotor_speeds[lost], 0.0);
            assert!(hover.rotor_speeds[opposite] < 1e-3, "{:?}", hover.rotor_speeds);
            assert!((hover.wrench.thrust - a.mass * a.g).abs() < 1e-9);
            assert!(hover.wrench.torque.norm() < 1e-9);
        }
    }

    #[test]
    fn the_yaw_free_lps_match_vertex_enumeration() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut random = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for lost in 0..ROTOR_COUNT {
            let c = allocator_without(lost);
            let null = c.null.expect("two-dimensional null space");
            let (n0, n1): (Squares, Squares) = (null.column(0).into_owned(), null.column(1).into_owned());
            let m = c.square_max;
            let yaw: Squares = c.pinv.column(3).into_owned();
            let yaw_bound = c.torque_bound[2];
            for _ in 0..100 {
                let base = c.thrust_only((random() * 0.4 + 0.5) * c.thrust_max);
                assert!(in_box(&base, m, FEASIBILITY_TOLERANCE * m));
                let roll_pitch: Squares =
                    c.pinv.column(1) * (20.0 * random()) + c.pinv.column(2) * (20.0 * random());
                let rows = box_rows::<4, { 2 * ROTOR_COUNT + 4 }>(
                    &base,
                    [&roll_pitch, &yaw, &n0, &n1],
                    &[(0.0, 1.0), (-yaw_bound, yaw_bound)],
                    m,
                );
                let tolerance: [f64; 2 * ROTOR_COUNT + 4] = std::array::from_fn(|r| {
                    if r < 2 * ROTOR_COUNT {
                        FEASIBILITY_TOLERANCE * m
                    } else {
                        1e-12
                    }
                });
                let reference = lp_max_first(&rows, &tolerance).expect("x = 0 is feasible");
                let simplex = simplex_max_first(&rows).expect("bounded")[0];
                assert!(
                    (reference - simplex).abs() < 1e-9,
                    "lost {}: {reference} vs {simplex}",
                    lost + 1
                );
            }
        }
    }
}

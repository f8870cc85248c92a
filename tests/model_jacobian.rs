//! The dual-number Jacobians of `model::jacobian` against central finite
//! differences, against the structure the equations give at hover, and
//! against themselves (a directional derivative is the Jacobian times the seed).
//!
//! Run with `--nocapture` to see the measured margins.

mod common;

use common::Lcg;
use hexacopter::model::jacobian::{self, euler_jacobian, FreeFlight, INPUT_COUNT, OUTPUT_COUNT};
use hexacopter::model::{
    Airframe, EulerAngles, Hexacopter, RigidBodyState, ROTOR_COUNT, STATE_COUNT, VEHICLE_STATE_COUNT,
};
use nalgebra::{DMatrix, Matrix4x3, Quaternion, SMatrix, Vector3};

/// Random points per test.
const POINTS: usize = 200;

/// Relative step of the central differences. Their error is a truncation
/// part h^2 |f'''| / 6 plus a rounding part ~ eps |f| / h; h = 1e-6 times the
/// variable's scale keeps both far below the 1e-6 tolerance (rounding
/// ~1e-10 |f| / scale, truncation ~1e-12 scale^2 |f'''|) without sitting at the
/// optimum h ~ eps^(1/3) ~ 6e-6, which would need f''' estimates. The state and
/// input maps are polynomials of degree 2 in each variable, so for them the
/// truncation part is exactly zero and only rounding remains; the Euler angles
/// are transcendental and have both.
const FD_STEP: f64 = 1e-6;

/// Agreement with finite differences, relative to the column norm.
const FD_TOLERANCE: f64 = 1e-6;

fn airframe() -> Airframe {
    Airframe::paper_table3()
}

fn model() -> FreeFlight {
    let (plant, _) = Hexacopter::new(airframe(), RigidBodyState::at_rest(Vector3::zeros())).unwrap();
    FreeFlight::of(&plant)
}

/// Uniform on the unit sphere S^3: a uniform point of the 4-ball, normalized.
fn unit_quaternion(rng: &mut Lcg) -> Quaternion<f64> {
    loop {
        let q = Quaternion::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let n = q.norm();
        if n > 0.1 && n <= 1.0 {
            return q / n;
        }
    }
}

/// A random flight state (unit quaternion, rates up to 3 rad/s about each
/// axis) and random rotor speeds in 100..400 rad/s.
fn random_point(rng: &mut Lcg) -> (RigidBodyState, [f64; ROTOR_COUNT]) {
    let mut v3 = |r: f64| Vector3::new(rng.uniform(-r, r), rng.uniform(-r, r), rng.uniform(-r, r));
    let position = v3(100.0);
    let velocity = v3(10.0);
    let rates = v3(3.0);
    let state = RigidBodyState {
        position,
        velocity,
        attitude: unit_quaternion(rng),
        rates,
    };
    (state, rng.rotor_speeds(100.0, 400.0))
}

/// Central difference of `f` along coordinate `j` of `x`, step scaled by |x_j|.
fn central_difference<const N: usize, const M: usize>(
    f: impl Fn(&[f64; N]) -> [f64; M],
    x: &[f64; N],
    j: usize,
) -> [f64; M] {
    let h = FD_STEP * x[j].abs().max(1.0);
    let (mut plus, mut minus) = (*x, *x);
    plus[j] += h;
    minus[j] -= h;
    // The step actually taken, after rounding x_j +- h.
    let taken = plus[j] - minus[j];
    let (fp, fm) = (f(&plus), f(&minus));
    std::array::from_fn(|i| (fp[i] - fm[i]) / taken)
}

/// Largest over the columns of |J_col - FD_col| / |J_col|, after asserting it
/// within tolerance. A zero column must be matched exactly.
fn check_columns(name: &str, exact: &DMatrix<f64>, fd: &DMatrix<f64>, worst: &mut f64) {
    for j in 0..exact.ncols() {
        let (e, d) = (exact.column(j), fd.column(j));
        let err = (e - d).norm();
        let norm = e.norm();
        assert!(
            err <= FD_TOLERANCE * norm,
            "{name} column {j}: |exact - fd| = {err:e}, |exact| = {norm:e}\nexact {e}\nfd {d}"
        );
        if norm > 0.0 {
            *worst = worst.max(err / norm);
        }
    }
}

#[test]
fn state_and_input_jacobians_match_central_differences() {
    let m = model();
    let mut rng = Lcg::new(0x5eed_0001);
    let (mut worst_x, mut worst_w) = (0.0_f64, 0.0_f64);
    for _ in 0..POINTS {
        let (state, w) = random_point(&mut rng);
        let x = state.to_array();

        let jx = m.state_jacobian(&state, &w);
        let f_of_x = |x: &[f64; STATE_COUNT]| m.derivative(&RigidBodyState::from_array(x), &w).to_array();
        let fd_x = DMatrix::from_fn(STATE_COUNT, STATE_COUNT, |i, j| {
            central_difference(f_of_x, &x, j)[i]
        });
        check_columns(
            "d f / d x",
            &DMatrix::from_column_slice(13, 13, jx.as_slice()),
            &fd_x,
            &mut worst_x,
        );

        let jw = m.input_jacobian(&state, &w);
        let f_of_w = |w: &[f64; ROTOR_COUNT]| m.derivative(&state, w).to_array();
        let fd_w = DMatrix::from_fn(STATE_COUNT, ROTOR_COUNT, |i, j| {
            central_difference(f_of_w, &w, j)[i]
        });
        check_columns(
            "d f / d w",
            &DMatrix::from_column_slice(13, 6, jw.as_slice()),
            &fd_w,
            &mut worst_w,
        );
    }
    eprintln!(
        "worst |J - FD| / |J| per column: state {worst_x:e}, input {worst_w:e} (tolerance {FD_TOLERANCE:e})"
    );
}

/// |sin(pitch)| above this is too close to gimbal lock for a fixed FD step.
const NEAR_LOCK: f64 = 0.99;

/// Roll or yaw within this of +-pi: a +-h step could cross the branch cut.
const NEAR_CUT: f64 = 1e-3;

#[test]
fn euler_jacobian_matches_central_differences() {
    let mut rng = Lcg::new(0x5eed_0002);
    let angles = |q: &[f64; 4]| {
        let e = EulerAngles::from_quaternion(&Quaternion::new(q[0], q[1], q[2], q[3]));
        [e.roll, e.pitch, e.yaw]
    };
    let (mut worst, mut tested) = (0.0_f64, 0);
    // q = (1/2, 1/2, 1/2, 1/2): roll = yaw = 90 deg exactly, where atan2's
    // second argument is exactly 0 and num-dual's own atan2 tangent is NaN.
    let mut quaternions = vec![
        Quaternion::new(0.5, 0.5, 0.5, 0.5),
        Quaternion::new(0.5, -0.5, 0.5, -0.5),
    ];
    quaternions.extend((0..5 * POINTS).map(|_| unit_quaternion(&mut rng)));
    for q in quaternions {
        let e = EulerAngles::from_quaternion(&q);
        if e.pitch.sin().abs() > NEAR_LOCK
            || std::f64::consts::PI - e.roll.abs() < NEAR_CUT
            || std::f64::consts::PI - e.yaw.abs() < NEAR_CUT
        {
            continue;
        }
        tested += 1;
        let x = [q.w, q.i, q.j, q.k];
        let exact = euler_jacobian(&q);
        assert!(
            exact.iter().all(|v| v.is_finite()),
            "non-finite at {q:?}: {exact}"
        );
        let fd = DMatrix::from_fn(3, 4, |i, j| central_difference(angles, &x, j)[i]);
        check_columns(
            "d euler / d q",
            &DMatrix::from_column_slice(3, 4, exact.as_slice()),
            &fd,
            &mut worst,
        );
    }
    assert!(tested > 4 * POINTS, "only {tested} quaternions tested");
    eprintln!("worst |J - FD| / |J| per column: euler {worst:e} over {tested} quaternions");
}

#[test]
fn wrench_jacobian_is_twice_the_allocation_times_the_speeds() {
    let m = model();
    let mut rng = Lcg::new(0x5eed_0003);
    for _ in 0..POINTS {
        let w = rng.rotor_speeds(100.0, 400.0);
        let exact = m.wrench_jacobian(&w);
        let expected = SMatrix::<f64, 4, 6>::from_fn(|r, i| 2.0 * w[i] * m.allocation.matrix[(r, i)]);
        let err = (exact - expected).abs().max();
        assert!(err <= 1e-15 * expected.abs().max(), "{exact} vs {expected}");
    }
}

/// The plant's own state derivative: `FreeFlight` differentiates this function.
#[test]
fn free_flight_is_the_plants_right_hand_side() {
    let mut rng = Lcg::new(0x5eed_0004);
    for _ in 0..POINTS {
        let (state, w) = random_point(&mut rng);
        let (mut plant, _) = Hexacopter::new(airframe(), state).unwrap();
        plant.set_rotor_speeds(&w).unwrap();
        let ours = FreeFlight::of(&plant)
            .derivative(plant.state(), plant.rotor_speeds())
            .to_array();
        let plants = plant.state_derivative().to_array();
        for (a, b) in ours.iter().zip(&plants) {
            // Only the summation order of the allocation product may differ.
            assert!((a - b).abs() <= 1e-14 * b.abs().max(1.0), "{ours:?}\n{plants:?}");
        }
    }
}

/// S(q) of eq. (13): dq/dt = S(q) nu.
fn s_matrix(q: &Quaternion<f64>) -> Matrix4x3<f64> {
    let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
    0.5 * Matrix4x3::new(-q1, -q2, -q3, q0, -q3, q2, q3, q0, -q1, -q2, q1, q0)
}

/// Relative agreement for values the Jacobian gives up to rounding; returns
/// the relative error.
fn assert_close(name: &str, got: f64, want: f64, rel: f64) -> f64 {
    let err = ((got - want) / want).abs();
    assert!(err <= rel, "{name}: {got:e}, expected {want:e} (rel err {err:e})");
    err
}

const TIGHT: f64 = 1e-12;

#[test]
fn hover_jacobians_have_the_known_structure() {
    let a = airframe();
    let (mut plant, _) = Hexacopter::new(a, RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 10.0))).unwrap();
    let w_h = a.hover_speed();
    plant.set_rotor_speeds(&[w_h; ROTOR_COUNT]).unwrap();
    let jx = jacobian::state_jacobian(&plant);
    let jw = jacobian::input_jacobian(&plant);
    let g = a.g;
    // T/m = g at hover (to rounding), which the entries below rely on.
    assert_close("T / m", plant.wrench().thrust / a.mass, g, 1e-15);
    let mut worst = 0.0_f64;

    // Kinematics: d(xi_dot)/dv = I, and nothing else in those rows.
    for i in 0..3 {
        for j in 0..STATE_COUNT {
            assert_eq!(
                jx[(i, j)],
                if j == i + 3 { 1.0 } else { 0.0 },
                "d xi_dot_{i} / d x_{j}"
            );
        }
    }
    // Tilt: a small pitch theta is dq2 = theta / 2, so d(ax)/dq2 = 2 T/m = 2 g
    // (d ax / d pitch = g); a small roll phi is dq1 = phi / 2 and
    // d(ay)/dq1 = -2 g (d ay / d roll = -g), the signs of conventions.md.
    worst = worst.max(assert_close("d ax / d q2", jx[(3, 8)], 2.0 * g, TIGHT));
    worst = worst.max(assert_close("d ay / d q1", jx[(4, 7)], -2.0 * g, TIGHT));
    // The unnormalized quaternion scales the thrust direction: d(az)/dq0 = 2 g.
    worst = worst.max(assert_close("d az / d q0", jx[(5, 6)], 2.0 * g, TIGHT));
    for (i, j) in [
        (3, 6),
        (3, 7),
        (3, 9),
        (4, 6),
        (4, 8),
        (4, 9),
        (5, 7),
        (5, 8),
        (5, 9),
    ] {
        assert_eq!(jx[(i, j)], 0.0, "d a_{} / d q_{}", i - 3, j - 6);
    }
    // dq/dt = S(q) nu: S(q) in the rate columns, and 1/2 Omega(nu) = 0 in the
    // quaternion columns at nu = 0.
    let s = s_matrix(&plant.state().attitude);
    assert_eq!(jx.fixed_view::<4, 3>(6, 10).into_owned(), s);
    assert_eq!(s[(1, 0)], 0.5);
    assert!(jx.fixed_view::<4, 4>(6, 6).iter().all(|&v| v == 0.0));
    // Equal speeds: zero rotor momentum, and nu = 0: no gyroscopic or
    // nu x J nu coupling, so d(nu_dot)/d(nu) = 0.
    assert!(jx.fixed_view::<3, 3>(10, 10).iter().all(|&v| v == 0.0));

    let c = plant.allocation().matrix;
    let inertia = a.inertia;
    for i in 0..ROTOR_COUNT {
        // d(vz_dot)/dw_i = 2 C_T w_h / m (level: thrust along earth z only).
        worst = worst.max(assert_close(
            "d az / d w_i",
            jw[(5, i)],
            2.0 * a.c_t * w_h / a.mass,
            TIGHT,
        ));
        assert_eq!(jw[(3, i)], 0.0);
        assert_eq!(jw[(4, i)], 0.0);
        // d(nu_dot)/dw_i = 2 w_h A[1..4, i] / J (the rotor momentum term is
        // multiplied by nu = 0).
        for axis in 0..3 {
            let want = 2.0 * w_h * c[(1 + axis, i)] / inertia[axis];
            worst = worst.max(assert_close("d nu_dot / d w_i", jw[(10 + axis, i)], want, TIGHT));
        }
    }
    // Position and quaternion derivatives do not depend on the rotor speeds.
    for r in (0..3).chain(6..10) {
        assert!(jw.row(r).iter().all(|&v| v == 0.0), "row {r} of d f / d w");
    }
    eprintln!("hover: worst relative error of the known entries {worst:e} (tolerance {TIGHT:e})");
}

/// Zeros and exact blocks that hold at every point, not just at hover.
#[test]
fn structure_holds_at_random_points() {
    let m = model();
    let mut rng = Lcg::new(0x5eed_0005);
    let j_diag = m.body.inertia;
    let mut worst = 0.0_f64;
    for _ in 0..POINTS {
        let (state, w) = random_point(&mut rng);
        let jx = m.state_jacobian(&state, &w);
        let jw = m.input_jacobian(&state, &w);
        let zero = |r: std::ops::Range<usize>, c: std::ops::Range<usize>| {
            r.clone().all(|i| c.clone().all(|j| jx[(i, j)] == 0.0))
        };
        // Nothing depends on the position; the acceleration and the angular
        // acceleration do not depend on the velocity; the attitude only enters
        // the acceleration and the quaternion rate.
        assert!(zero(0..13, 0..3), "position columns");
        assert!(zero(3..13, 3..6), "velocity columns below the kinematics");
        assert!(zero(0..3, 6..13) && zero(10..13, 6..10), "attitude columns");
        assert!(zero(3..6, 10..13), "acceleration does not depend on the rates");
        assert_eq!(
            jx.fixed_view::<4, 3>(6, 10).into_owned(),
            s_matrix(&state.attitude)
        );
        // Euler's equations: d(nu_dot)/d(nu) = J^-1 ([J nu]x - [nu]x J - H),
        // H the Jacobian of the gyroscopic term (q h, -p h, 0).
        let nu = state.rates;
        let jnu = j_diag.component_mul(&nu);
        let h = m.rotor_inertia * m.allocation.spins.iter().zip(&w).map(|(s, w)| s * w).sum::<f64>();
        let gyro = nalgebra::Matrix3::new(0.0, h, 0.0, -h, 0.0, 0.0, 0.0, 0.0, 0.0);
        let want = nalgebra::Matrix3::from_diagonal(&j_diag.map(|v| 1.0 / v))
            * (jnu.cross_matrix() - nu.cross_matrix() * nalgebra::Matrix3::from_diagonal(&j_diag) - gyro);
        let got = jx.fixed_view::<3, 3>(10, 10).into_owned();
        let err = (got - want).abs().max() / want.abs().max();
        assert!(err <= TIGHT, "{got}\n{want}");
        worst = worst.max(err);
        for r in (0..3).chain(6..10) {
            assert!(jw.row(r).iter().all(|&v| v == 0.0), "row {r} of d f / d w");
        }
    }
    eprintln!("d nu_dot / d nu against Euler's equations: worst relative error {worst:e}");
}

/// Random seed of length N, components in [-1, 1].
fn random_seed<const N: usize>(rng: &mut Lcg) -> [f64; N] {
    std::array::from_fn(|_| rng.uniform(-1.0, 1.0))
}

/// |got_i - want_i| within TIGHT of the row's sum of |terms|, the scale of the
/// rounding of a dot product (a relative bound on want_i itself would fail
/// where the terms cancel).
/// Returns the largest |got_i - want_i| / scale_i.
fn assert_matches_product(name: &str, got: &[f64], blocks: &[(DMatrix<f64>, Vec<f64>)]) -> f64 {
    let mut worst = 0.0_f64;
    for (i, g) in got.iter().enumerate() {
        let (mut want, mut scale) = (0.0, 0.0);
        for (matrix, seed) in blocks {
            for (j, s) in seed.iter().enumerate() {
                want += matrix[(i, j)] * s;
                scale += (matrix[(i, j)] * s).abs();
            }
        }
        assert!(
            (g - want).abs() <= TIGHT * scale,
            "{name} row {i}: {g:e} vs {want:e}"
        );
        if scale > 0.0 {
            worst = worst.max((g - want).abs() / scale);
        }
    }
    worst
}

#[test]
fn directional_derivatives_are_the_jacobians_times_the_seed() {
    let m = model();
    let mut rng = Lcg::new(0x5eed_0006);
    let (mut worst_f, mut worst_y) = (0.0_f64, 0.0_f64);
    for _ in 0..POINTS {
        let (state, w) = random_point(&mut rng);
        let d_state: [f64; STATE_COUNT] = random_seed(&mut rng);
        let d_w: [f64; ROTOR_COUNT] = random_seed(&mut rng);
        let dyn_of = |m: &[f64], r, c| DMatrix::from_column_slice(r, c, m);

        let dd = m.directional_derivative(&state, &w, &d_state, &d_w);
        let jx = m.state_jacobian(&state, &w);
        let jw = m.input_jacobian(&state, &w);
        let blocks = [
            (dyn_of(jx.as_slice(), 13, 13), d_state.to_vec()),
            (dyn_of(jw.as_slice(), 13, 6), d_w.to_vec()),
        ];
        worst_f = worst_f.max(assert_matches_product("d f", &dd, &blocks));

        // Outputs: the angles through q only, the wrench through w only.
        let dy = m.output_directional_derivative(&state, &w, &d_state, &d_w);
        let mut yx = DMatrix::zeros(OUTPUT_COUNT, STATE_COUNT);
        yx.view_mut((0, 6), (3, 4))
            .copy_from(&euler_jacobian(&state.attitude));
        let mut yw = DMatrix::zeros(OUTPUT_COUNT, ROTOR_COUNT);
        yw.view_mut((3, 0), (4, 6)).copy_from(&m.wrench_jacobian(&w));
        let output_blocks = [(yx, d_state.to_vec()), (yw, d_w.to_vec())];
        worst_y = worst_y.max(assert_matches_product("d y", &dy, &output_blocks));
    }
    eprintln!("seed vs J * seed: worst error / row scale: state derivative {worst_f:e}, outputs {worst_y:e}");
}

#[test]
fn plant_functions_use_the_plants_current_point() {
    let mut rng = Lcg::new(0x5eed_0007);
    let (state, w) = random_point(&mut rng);
    let (mut plant, _) = Hexacopter::new(airframe(), state).unwrap();
    plant.set_rotor_speeds(&w).unwrap();
    let m = FreeFlight::of(&plant);
    let (x, u) = (plant.state(), plant.rotor_speeds());
    let d_state: [f64; STATE_COUNT] = random_seed(&mut rng);
    let d_w: [f64; ROTOR_COUNT] = random_seed(&mut rng);
    assert_eq!(jacobian::state_jacobian(&plant), m.state_jacobian(x, u));
    assert_eq!(jacobian::input_jacobian(&plant), m.input_jacobian(x, u));
    // The whole vehicle's linearization, on the paper's airframe (no motor
    // dynamics, no drag, intact rotors), is the paper's along the same seed:
    // the rotor states and the other inputs have zero seeds.
    let mut d_vehicle = [0.0; VEHICLE_STATE_COUNT];
    d_vehicle[..STATE_COUNT].copy_from_slice(&d_state);
    let mut d_inputs = [0.0; INPUT_COUNT];
    d_inputs[..ROTOR_COUNT].copy_from_slice(&d_w);
    let vehicle = jacobian::directional_derivative(&plant, &d_vehicle, &d_inputs);
    assert_eq!(
        vehicle.derivatives[..STATE_COUNT],
        m.directional_derivative(x, u, &d_state, &d_w)
    );
    assert_eq!(vehicle.derivatives[STATE_COUNT..], [0.0; ROTOR_COUNT]);
    assert_eq!(
        vehicle.outputs,
        m.output_directional_derivative(x, u, &d_state, &d_w)
    );
}

/// The vehicle's tangents where the extra terms vanish: no external force
/// or torque, still air. They must still be the derivatives (1/m along a
/// force, 1/J along a torque, finite with drag at zero airspeed).
#[test]
fn the_vehicle_tangents_are_right_where_the_extra_terms_are_zero() {
    use hexacopter::model::{MotorLag, Surroundings};
    for drag in [false, true] {
        let airframe = Airframe {
            body_drag: if drag { [0.3, 0.3, 0.5] } else { [0.0; 3] },
            rotor_drag: if drag { 8e-4 } else { 0.0 },
            motor_time_constant: MotorLag::default(),
            ..Airframe::default()
        };
        let (mut plant, _) =
            Hexacopter::new(airframe, RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 10.0))).unwrap();
        plant
            .set_rotor_speeds(&[airframe.hover_speed(); ROTOR_COUNT])
            .unwrap();
        plant.set_surroundings(&Surroundings::default());
        let zero_state = [0.0; VEHICLE_STATE_COUNT];
        let along = |k: usize| {
            let mut d = [0.0; INPUT_COUNT];
            d[k] = 1.0;
            jacobian::directional_derivative(&plant, &zero_state, &d)
        };
        // force_ext_z is input 6 + 3 + 2, torque_ext_x input 6 + 6.
        let dz = along(ROTOR_COUNT + 5).derivatives;
        assert!(
            (dz[5] - 1.0 / airframe.mass).abs() < 1e-15,
            "drag {drag}: d(az)/dFz = {}",
            dz[5]
        );
        let dp = along(ROTOR_COUNT + 6).derivatives;
        assert!(
            (dp[10] - 1.0 / airframe.inertia[0]).abs() < 1e-12,
            "drag {drag}: d(p')/dtau_x = {}",
            dp[10]
        );
        for k in 0..INPUT_COUNT {
            assert!(
                along(k).derivatives.iter().all(|d| d.is_finite()),
                "drag {drag}: input {k}"
            );
        }
        for j in 0..VEHICLE_STATE_COUNT {
            let mut d = [0.0; VEHICLE_STATE_COUNT];
            d[j] = 1.0;
            let t = jacobian::directional_derivative(&plant, &d, &[0.0; INPUT_COUNT]);
            assert!(
                t.derivatives.iter().all(|d| d.is_finite()),
                "drag {drag}: state {j}"
            );
        }
    }
}

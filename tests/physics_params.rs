//! Parameter validation, its typed errors and warnings, and rotor commands.

mod common;

use hexacopter::model::{
    Airframe, Hexacopter, ParamError, ParamWarning, RigidBodyState, RotorSpeedError, Severity, ROTOR_COUNT,
};
use nalgebra::Vector3;

/// Sets one parameter of an airframe.
type Setter = fn(&mut Airframe, f64);

/// Every parameter by its interface name, with a setter.
const PARAMS: [(&str, Setter); 10] = [
    ("mass", |a, v| a.mass = v),
    ("g", |a, v| a.g = v),
    ("arm_length", |a, v| a.arm_length = v),
    ("C_T", |a, v| a.c_t = v),
    ("C_tau", |a, v| a.c_tau = v),
    ("Jxx", |a, v| a.inertia[0] = v),
    ("Jyy", |a, v| a.inertia[1] = v),
    ("Jzz", |a, v| a.inertia[2] = v),
    ("J_r", |a, v| a.rotor_inertia = v),
    ("motor_speed_max", |a, v| a.motor_speed_max = v),
];

fn with(name: &str, value: f64) -> Airframe {
    let mut a = Airframe::default();
    let (_, set) = PARAMS.iter().find(|(n, _)| *n == name).expect("known parameter");
    set(&mut a, value);
    a
}

/// The error of `validate`, also checked to be what `Hexacopter::new` returns.
fn error_of(a: Airframe) -> ParamError {
    let err = a.validate().expect_err("invalid airframe accepted");
    let from_new =
        Hexacopter::new(a, RigidBodyState::at_rest(Vector3::zeros())).expect_err("new accepted it");
    // Compare through Debug: a NaN payload makes PartialEq false.
    assert_eq!(format!("{err:?}"), format!("{from_new:?}"));
    err
}

#[test]
fn non_finite_parameters_are_rejected_by_name() {
    for (name, _) in PARAMS {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            match error_of(with(name, bad)) {
                ParamError::NotFinite { name: n, value } => {
                    assert_eq!(n, name);
                    assert!(value.is_nan() == bad.is_nan() && (bad.is_nan() || value == bad));
                }
                other => panic!("{name} = {bad}: {other:?}"),
            }
        }
    }
}

#[test]
fn non_positive_parameters_are_rejected_by_name() {
    for name in [
        "mass",
        "Jxx",
        "Jyy",
        "Jzz",
        "arm_length",
        "C_T",
        "motor_speed_max",
    ] {
        for bad in [0.0, -0.0, -1e-300, -1.0] {
            let err = error_of(with(name, bad));
            assert_eq!(
                err,
                ParamError::NotPositive { name, value: bad },
                "{name} = {bad}"
            );
            assert_eq!(err.name(), name);
        }
    }
}

#[test]
fn negative_parameters_are_rejected_by_name() {
    for name in ["C_tau", "g", "J_r"] {
        let err = error_of(with(name, -1e-9));
        assert_eq!(err, ParamError::Negative { name, value: -1e-9 });
        // Zero is allowed for these (no drag torque, no gravity, massless rotors).
        assert!(with(name, 0.0).validate().is_ok(), "{name} = 0 rejected");
    }
}

#[test]
fn an_inertia_more_impossible_than_the_papers_is_a_warning() {
    let with_jzz = |jzz| Airframe {
        inertia: [0.14822, 0.053208, jzz],
        ..Airframe::default()
    };
    // 0.30 / 0.201428 = 1.489 > the paper's 1.4516.
    let warnings = with_jzz(0.30).validate().unwrap();
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0].severity(), Severity::Warning);
    // A real body: no warning at all.
    assert!(with_jzz(0.2).validate().unwrap().is_empty());
    // A vehicle that cannot hover is always a warning.
    let weak = Airframe {
        motor_speed_max: 100.0,
        ..Airframe::default()
    };
    let warnings = weak.validate().unwrap();
    assert!(warnings
        .iter()
        .any(|w| matches!(w, ParamWarning::CannotHover { .. }) && w.severity() == Severity::Warning));
}

#[test]
fn paper_airframe_warns_about_the_inertia_triangle_only() {
    // Table 3: Jzz = 0.29239 > Jxx + Jyy = 0.201428: impossible but kept.
    for a in [Airframe::paper_table3(), Airframe::default()] {
        let warnings = a.validate().expect("the paper's airframe is usable");
        assert_eq!(
            warnings,
            vec![ParamWarning::InertiaTriangle {
                name: "Jzz",
                value: 0.29239,
                sum_of_others: 0.14822 + 0.053208,
            }]
        );
        let (_, from_new) = Hexacopter::new(a, RigidBodyState::at_rest(Vector3::zeros())).unwrap();
        assert_eq!(from_new, warnings);
        // The paper's own airframe is only worth a note.
        assert_eq!(warnings[0].severity(), Severity::Note);
    }
    assert_eq!(Airframe::paper_table3().g, 9.98);
    assert_eq!(Airframe::default().g, 9.81);
}

#[test]
fn paper_coefficients_are_converted_to_si() {
    // conventions.md: C_T = 1.355525e-4, C_tau = 2.667280e-5 (7 digits printed).
    let a = Airframe::paper_table3();
    assert!((a.c_t / 1.355525e-4 - 1.0).abs() < 5e-7, "C_T = {}", a.c_t);
    assert!((a.c_tau / 2.667280e-5 - 1.0).abs() < 5e-7, "C_tau = {}", a.c_tau);
    // Hover 279.8 rad/s = 2672 rpm with g = 9.98.
    assert!((a.hover_speed() - 279.8).abs() < 0.05);
}

#[test]
fn non_finite_rotor_speed_is_rejected_by_motor_and_keeps_the_previous_speeds() {
    let mut plant = common::hovering_plant(10.0);
    let before = *plant.rotor_speeds();
    let wrench = plant.wrench();
    let momentum = plant.rotor_momentum();
    for motor in 1..=ROTOR_COUNT {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut cmd = [300.0; ROTOR_COUNT];
            cmd[motor - 1] = bad;
            let err: RotorSpeedError = plant
                .set_rotor_speeds(&cmd)
                .expect_err("accepted a non-finite speed");
            assert_eq!(err.motor, motor);
            assert!(err.value.is_nan() == bad.is_nan() && (bad.is_nan() || err.value == bad));
            assert_eq!(*plant.rotor_speeds(), before);
            assert_eq!(plant.wrench(), wrench);
            assert_eq!(plant.rotor_momentum(), momentum);
        }
    }
    // The first bad motor is the one named.
    let err = plant
        .set_rotor_speeds(&[1.0, 2.0, f64::NAN, 4.0, f64::NAN, 6.0])
        .unwrap_err();
    assert_eq!(err.motor, 3);
}

#[test]
fn rotor_commands_are_clamped_to_zero_and_the_speed_limit() {
    let mut plant = common::hovering_plant(10.0);
    let max = plant.airframe().motor_speed_max;
    assert_eq!(max, 444.0);
    plant
        .set_rotor_speeds(&[-5.0, 0.0, 100.0, 444.0, 1000.0, f64::MAX])
        .unwrap();
    assert_eq!(*plant.rotor_speeds(), [0.0, 0.0, 100.0, max, max, max]);
    // The loads follow the clamped speeds, not the command.
    let applied = plant.allocation().wrench(&[0.0, 0.0, 100.0, max, max, max]);
    assert_eq!(plant.wrench(), applied);
}

#[test]
fn max_step_must_be_finite_and_positive() {
    let mut plant = common::hovering_plant(10.0);
    assert!(matches!(
        plant.set_max_step(0.0),
        Err(ParamError::NotPositive { name: "max_step", .. })
    ));
    assert!(matches!(
        plant.set_max_step(-1e-3),
        Err(ParamError::NotPositive { name: "max_step", .. })
    ));
    assert!(matches!(
        plant.set_max_step(f64::NAN),
        Err(ParamError::NotFinite { name: "max_step", .. })
    ));
    assert_eq!(plant.max_step(), 1e-3);
    plant.set_max_step(2e-3).unwrap();
    assert_eq!(plant.max_step(), 2e-3);
}

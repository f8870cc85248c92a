//! The estimator (docs/estimator.md): the closed loop of the sensor system
//! (plant in mode 0, estimator, controller, wind) flown in Rust through the
//! four models' variable tables, wired by name as the SSP file wires them,
//! each stepped with the others' outputs at the step's start, as the
//! masters do. Against the true state: ideal sensors, the preset's noise,
//! the filter's consistency over seeds, a GPS outage; then bad input and
//! the FMU state.

use hexacopter::fmi2::instance::Instance;
use hexacopter::fmi2::logger::Logger;
use hexacopter::fmi2::states::Interface;
use hexacopter::fmus::controller::Controller;
use hexacopter::fmus::estimator::{Estimator, EstimatorParams, SENSOR_INPUTS as SENSORS};
use hexacopter::fmus::wind::WindField;
use hexacopter::model::rigid_body::rotation_matrix;
use hexacopter::simulator::Simulator;
use hexacopter::variables::{Access, BaseType, Causality, FmuModel};
use nalgebra::{Matrix3, Quaternion, Vector3};
use std::ptr::null_mut;

/// The communication step of the systems (s).
const STEP: f64 = 1e-3;

/// The plant's state the controller reads, by name.
const STATE: [&str; 12] = [
    "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "p", "q", "r",
];

/// A Real variable's reader and, for one that can be set, its writer.
type RealAccess<M> = (fn(&M) -> f64, Option<fn(&mut M, f64)>);

fn real<M: FmuModel>(name: &str) -> RealAccess<M> {
    match M::variables()
        .into_iter()
        .find(|v| v.name == name)
        .map(|v| v.access)
    {
        Some(Access::Real { get, set }) => (get, set),
        _ => panic!("{}: no Real {name}", M::INFO.model_name),
    }
}

fn get<M: FmuModel>(m: &M, name: &str) -> f64 {
    real::<M>(name).0(m)
}

/// Sets every parameter of `values` that `M` has (as the SSP generator
/// binds a preset), Integer ones rounded.
fn bind<M: FmuModel>(m: &mut M, values: &[(String, f64)]) {
    for variable in M::variables() {
        let Some((_, value)) = values.iter().find(|(n, _)| *n == variable.name) else {
            continue;
        };
        if variable.causality != Causality::Parameter {
            continue;
        }
        match variable.access {
            Access::Real { set: Some(set), .. } => set(m, *value),
            Access::Integer { set: Some(set), .. } => set(m, *value as i32),
            Access::Boolean { set: Some(set), .. } => set(m, *value != 0.0),
            _ => {}
        }
    }
}

/// The `[parameters]` of `airframes/<name>.toml` (numbers and booleans).
fn preset(name: &str) -> Vec<(String, f64)> {
    let path = format!("{}/airframes/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("the preset");
    let section = text.split("[parameters]").nth(1).expect("a [parameters] table");
    section
        .lines()
        .map(|l| l.split('#').next().unwrap().trim())
        .take_while(|l| !l.starts_with('['))
        .filter_map(|l| l.split_once('='))
        .map(|(k, v)| {
            let v = v.trim();
            let value = match v {
                "true" => 1.0,
                "false" => 0.0,
                _ => v.parse().unwrap_or_else(|_| panic!("{k} = {v}")),
            };
            (k.trim().to_string(), value)
        })
        .collect()
}

/// The sensor noise of the preset switched off (the periods kept).
fn without_noise(values: &mut [(String, f64)]) {
    for (name, value) in values.iter_mut() {
        if ["noise", "random_walk", "turn_on_bias", "bias_std"]
            .iter()
            .any(|s| name.contains(s))
        {
            *value = 0.0;
        }
    }
}

/// How the estimate is had.
#[derive(Clone, Copy, PartialEq)]
enum Feedback {
    /// The controller reads the plant's true state (`closed_loop_windy`).
    TrueState,
    /// It reads the estimator's (`closed_loop_sensors`).
    Estimate,
}

/// A wind for [`System::new`].
const CALM: &[(&str, f64)] = &[];
/// `closed_loop_sensors_windy`'s: 5 m/s, moderate turbulence.
const WINDY: &[(&str, f64)] = &[
    ("mean_wind_speed", 5.0),
    ("mean_wind_direction", 2.0),
    ("turbulence_w20", 15.4),
    ("seed", 7.0),
];

/// A connection from an output of model `A` to an input of model `B`.
type Wire<A, B> = (fn(&A) -> f64, fn(&mut B, f64));

/// The connections of the sensor system, looked up by name once.
#[derive(Clone)]
struct Wiring {
    sensors: Vec<Wire<Simulator, Estimator>>,
    estimate: Vec<Wire<Estimator, Controller>>,
    truth: Vec<Wire<Simulator, Controller>>,
    commands: Vec<Wire<Controller, Simulator>>,
    wind: Vec<Wire<WindField, Simulator>>,
    position: Vec<Wire<Simulator, WindField>>,
}

fn wires<A: FmuModel, B: FmuModel>(names: &[(&str, &str)]) -> Vec<Wire<A, B>> {
    names
        .iter()
        .map(|(from, to)| (real::<A>(from).0, real::<B>(to).1.expect("an input")))
        .collect()
}

fn same(names: &[&'static str]) -> Vec<(&'static str, &'static str)> {
    names.iter().map(|n| (*n, *n)).collect()
}

impl Wiring {
    fn new() -> Self {
        let commands: Vec<String> = (1..=6).map(|k| format!("motor_speed_cmd[{k}]")).collect();
        let commands: Vec<(&str, &str)> = commands.iter().map(|c| (c.as_str(), c.as_str())).collect();
        Self {
            sensors: wires(&same(&SENSORS)),
            estimate: wires(&same(&STATE)),
            truth: wires(&same(&STATE)),
            commands: wires(&commands),
            wind: wires(&same(&["wind_x", "wind_y", "wind_z"])),
            position: wires(&same(&["x", "y", "z"])),
        }
    }
}

/// Each wire's value from `from` into `to`.
fn transfer<A, B>(wires: &[Wire<A, B>], from: &A, to: &mut B) {
    for (get, set) in wires {
        set(to, get(from));
    }
}

/// The four models of the sensor system, wired by name.
#[derive(Clone)]
struct System {
    plant: Simulator,
    estimator: Estimator,
    controller: Controller,
    wind: WindField,
    feedback: Feedback,
    wiring: Wiring,
    time: f64,
}

impl System {
    /// The `typhoon_h480` preset with every sensor on, `configure`d, the
    /// estimator matched to its sensors, the section 4.2 set points.
    fn new(
        feedback: Feedback,
        wind: &[(&str, f64)],
        configure: impl FnOnce(&mut Vec<(String, f64)>),
    ) -> Self {
        let mut values = preset("typhoon_h480");
        configure(&mut values);
        let mut plant = Simulator::default();
        bind(&mut plant, &values);
        bind(&mut plant, &[("control_mode".into(), 0.0)]);
        let mut controller = Controller::default();
        bind(&mut controller, &values);
        let setpoints = [
            ("control_mode", 2.0),
            ("x_ref", 10.0),
            ("y_ref", 5.0),
            ("z_ref", 5.0),
        ];
        for (name, value) in setpoints {
            match Controller::variables()
                .into_iter()
                .find(|v| v.name == name)
                .unwrap()
                .access
            {
                Access::Real { set: Some(set), .. } => set(&mut controller, value),
                Access::Integer { set: Some(set), .. } => set(&mut controller, value as i32),
                _ => unreachable!(),
            }
        }
        let mut estimator = Estimator::default();
        estimator.params = EstimatorParams::matched(&plant.params, STEP);
        let mut field = WindField::default();
        let wind: Vec<(String, f64)> = wind.iter().map(|(n, v)| (n.to_string(), *v)).collect();
        bind(&mut field, &wind);
        plant.initialize(0.0).expect("the plant starts");
        FmuModel::initialize(&mut estimator, 0.0).expect("the estimator starts");
        controller.initialize(0.0).expect("the controller starts");
        FmuModel::initialize(&mut field, 0.0).expect("the wind starts");
        Self {
            plant,
            estimator,
            controller,
            wind: field,
            feedback,
            wiring: Wiring::new(),
            time: 0.0,
        }
    }

    /// One communication step: every model's inputs from the others'
    /// outputs now, then each steps.
    fn step(&mut self) {
        let w = &self.wiring;
        transfer(&w.sensors, &self.plant, &mut self.estimator);
        match self.feedback {
            Feedback::TrueState => transfer(&w.truth, &self.plant, &mut self.controller),
            Feedback::Estimate => transfer(&w.estimate, &self.estimator, &mut self.controller),
        }
        transfer(&w.commands, &self.controller, &mut self.plant);
        transfer(&w.wind, &self.wind, &mut self.plant);
        transfer(&w.position, &self.plant, &mut self.wind);
        let t = self.time;
        self.plant.step(t, STEP).expect("the plant steps");
        self.estimator.step(t, STEP).expect("the estimator steps");
        self.controller.step(t, STEP).expect("the controller steps");
        self.wind.step(t, STEP).expect("the wind steps");
        self.time = t + STEP;
    }

    /// The estimation error now: position (m), velocity (m/s) and attitude
    /// about the body axes (rad), true minus estimated.
    fn error(&self) -> [Vector3<f64>; 3] {
        let truth = self.plant.state();
        let estimate = self.estimator.estimate();
        // q_true = q_est (x) exp(dtheta): dtheta from q_est^-1 q_true.
        let dq: Quaternion<f64> = estimate.attitude.conjugate() * truth.attitude;
        let dq = if dq.w < 0.0 { -dq } else { dq };
        [
            truth.position - estimate.position,
            truth.velocity - estimate.velocity,
            dq.imag() * 2.0,
        ]
    }
}

/// The largest norm of each error block over the samples from `from` (s) to
/// `to` (s), sampled every step, and the RMS of each.
fn errors(system: &mut System, from: f64, to: f64) -> ([f64; 3], [f64; 3]) {
    let (mut max, mut sum, mut n) = ([0.0_f64; 3], [0.0_f64; 3], 0.0);
    while system.time < to - STEP / 2.0 {
        system.step();
        if system.time >= from - STEP / 2.0 {
            for (k, e) in system.error().iter().enumerate() {
                max[k] = max[k].max(e.norm());
                sum[k] += e.norm_squared();
            }
            n += 1.0;
        }
    }
    (max, sum.map(|s| (s / n).sqrt()))
}

/// The trajectory's position every 10 ms from `from` to `to` (s).
fn track(system: &mut System, from: f64, to: f64) -> Vec<Vector3<f64>> {
    let mut positions = Vec::new();
    while system.time < to - STEP / 2.0 {
        system.step();
        let k = (system.time / STEP).round() as u64;
        if system.time >= from - STEP / 2.0 && k % 10 == 0 {
            positions.push(system.plant.state().position);
        }
    }
    positions
}

/// Ideal sensors, the IMU at every step: once the filter has converged its
/// error is what its model leaves, the IMU's sample held over a step.
fn ideal(values: &mut Vec<(String, f64)>) {
    without_noise(values);
    values.push(("imu_period".into(), STEP));
}

#[test]
fn with_ideal_sensors_the_estimate_is_the_true_state() {
    let mut system = System::new(Feedback::TrueState, CALM, ideal);
    errors(&mut system, 0.0, 10.0);
    let (max, _) = errors(&mut system, 10.0, 30.0);
    println!(
        "ideal sensors, from 10 s: position {:.2e} m, velocity {:.2e} m/s, attitude {:.2e} rad",
        max[0], max[1], max[2]
    );
    assert!(max[0] < 1e-3, "position error {} m", max[0]);
    assert!(max[2] < 1e-3, "attitude error {} rad", max[2]);
}

#[test]
fn with_ideal_sensors_the_flight_on_estimates_is_the_true_state_flight() {
    let mut on_truth = System::new(Feedback::TrueState, CALM, ideal);
    let mut on_estimates = System::new(Feedback::Estimate, CALM, ideal);
    let a = track(&mut on_truth, 0.0, 30.0);
    let b = track(&mut on_estimates, 0.0, 30.0);
    let worst = a.iter().zip(&b).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    println!("ideal sensors: the flight on estimates within {worst:.2e} m of the flight on the true state");
    assert!(worst < 0.01, "{worst} m");
    assert!((b.last().unwrap() - Vector3::new(10.0, 5.0, 5.0)).norm() < 0.05);
}

/// The error RMS (position, velocity, attitude) from 5 s and the flight's
/// largest distance from the set point from 20 s, flying on estimates.
fn noisy_flight(wind: &[(&str, f64)]) -> ([f64; 3], f64) {
    let mut system = System::new(Feedback::Estimate, wind, |v| v.push(("seed".into(), 3.0)));
    errors(&mut system, 0.0, 5.0);
    let (_, rms) = errors(&mut system, 5.0, 20.0);
    let target = Vector3::new(10.0, 5.0, 5.0);
    let worst = track(&mut system, 20.0, 40.0)
        .iter()
        .map(|p| (p - target).norm())
        .fold(0.0, f64::max);
    (rms, worst)
}

#[test]
fn with_the_preset_noise_the_flight_on_estimates_holds_its_set_point() {
    for (name, wind) in [("still air", CALM), ("5 m/s wind, moderate turbulence", WINDY)] {
        let (rms, worst) = noisy_flight(wind);
        println!(
            "{name}: error RMS 5-20 s: position {:.3} m, velocity {:.3} m/s, attitude {:.3} deg; \
             from 20 s within {worst:.2} m of the set point",
            rms[0],
            rms[1],
            rms[2].to_degrees()
        );
        assert!(worst < 0.5, "{name}: {worst} m from the set point");
        // The GPS's position noise sets the scale: the fused error is below it.
        assert!(rms[0] < 0.5, "{name}: position RMS {}", rms[0]);
    }
}

/// The normalized estimation error squared of one block, `e^T P^-1 e`.
fn nees(error: &Vector3<f64>, covariance: Matrix3<f64>) -> f64 {
    (error.transpose() * covariance.try_inverse().expect("a positive covariance") * error)[(0, 0)]
}

/// The two-sided 95 % band of the mean of `runs` chi-square values of `dof`
/// degrees of freedom (Wilson-Hilferty's approximation of the quantiles).
fn chi_square_band(dof: f64, runs: f64) -> (f64, f64) {
    let k = dof * runs;
    let quantile = |z: f64| k * (1.0 - 2.0 / (9.0 * k) + z * (2.0 / (9.0 * k)).sqrt()).powi(3);
    (quantile(-1.959_964) / runs, quantile(1.959_964) / runs)
}

#[test]
fn the_filter_is_consistent_over_fifty_seeds() {
    const RUNS: u64 = 50;
    let times = [10.0, 20.0, 30.0];
    let mut sums = vec![[0.0; 3]; times.len()];
    for seed in 0..RUNS {
        let mut system = System::new(Feedback::TrueState, CALM, |v| {
            v.push(("seed".into(), seed as f64))
        });
        for (i, t) in times.iter().enumerate() {
            while system.time < t - STEP / 2.0 {
                system.step();
            }
            let p = system.estimator.filter().covariance();
            for (k, e) in system.error().iter().enumerate() {
                sums[i][k] += nees(e, p.fixed_view::<3, 3>(3 * k, 3 * k).into_owned());
            }
        }
    }
    let (low, high) = chi_square_band(3.0, RUNS as f64);
    for (t, sum) in times.iter().zip(&sums) {
        let mean = sum.map(|s| s / RUNS as f64);
        println!(
            "NEES at {t} s over {RUNS} seeds: position {:.2}, velocity {:.2}, attitude {:.2}; 95 % band [{low:.2}, {high:.2}]",
            mean[0], mean[1], mean[2]
        );
        for (k, name) in ["position", "velocity", "attitude"].iter().enumerate() {
            assert!(
                (low..=high).contains(&mean[k]),
                "{name} at {t} s: NEES {}",
                mean[k]
            );
        }
    }
}

#[test]
fn in_a_gps_outage_the_estimate_drifts_within_its_own_uncertainty() {
    let mut system = System::new(Feedback::TrueState, CALM, |v| v.push(("seed".into(), 5.0)));
    errors(&mut system, 0.0, 20.0);
    let before = system.error()[0].norm();
    real::<Simulator>("gps_available").1.unwrap()(&mut system.plant, 0.0);
    let (max, _) = errors(&mut system, 20.0, 30.0);
    let [sx, sy, sz] = system.estimator.filter().standard_deviations()[0];
    let std = (sx * sx + sy * sy + sz * sz).sqrt();
    let after = system.error()[0].norm();
    println!(
        "GPS outage 20-30 s: position error {before:.3} m before, {after:.3} m after (largest {:.3} m), \
         the filter's own standard deviation {std:.3} m",
        max[0]
    );
    assert!(after < 3.0 * std, "the drift {after} m beyond 3 sigma ({std} m)");
    real::<Simulator>("gps_available").1.unwrap()(&mut system.plant, 1.0);
    errors(&mut system, 30.0, 35.0);
    let recovered = system.error()[0].norm();
    println!("5 s after the GPS is back: {recovered:.3} m");
    assert!(recovered < 0.5, "{recovered} m after the GPS came back");
}

#[test]
fn the_estimator_waits_for_readings_that_tell_up_and_north() {
    let mut estimator = Estimator::default();
    FmuModel::initialize(&mut estimator, 0.0).unwrap();
    // Free fall: no specific force.
    estimator.inputs.mag = [2e-5, 0.0, -4e-5];
    estimator.step(0.0, 0.004).unwrap();
    assert!(!estimator.started());
    assert_eq!(get(&estimator, "estimator_started"), 0.0);
    // A vertical field gives no heading.
    estimator.inputs.accel = [0.0, 0.0, 9.81];
    estimator.inputs.mag = [0.0, 0.0, -4e-5];
    estimator.step(0.004, 0.004).unwrap();
    assert!(!estimator.started());
    estimator.inputs.mag = [2e-5, 0.0, -4e-5];
    estimator.step(0.008, 0.004).unwrap();
    assert!(estimator.started());
    assert_eq!(get(&estimator, "estimator_started"), 1.0);
}

/// The start's attitude is the one of the readings (TRIAD), to rounding.
#[test]
fn the_start_reads_the_attitude_from_gravity_and_the_field() {
    let q = Quaternion::new(0.9, 0.1, -0.2, 0.3).normalize();
    let r = rotation_matrix(&q);
    let mut estimator = Estimator::default();
    FmuModel::initialize(&mut estimator, 0.0).unwrap();
    let field = Vector3::from(estimator.params.field);
    estimator.inputs.accel = (r.transpose() * Vector3::new(0.0, 0.0, 9.81)).into();
    estimator.inputs.mag = (r.transpose() * field).into();
    estimator.inputs.gps_position = [1.0, 2.0, 3.0];
    estimator.step(0.0, 0.004).unwrap();
    let estimate = estimator.estimate();
    let dq = estimate.attitude.conjugate() * q;
    assert!(dq.imag().norm() < 1e-12, "{:?}", dq);
    // One IMU period at rest later, the position stays.
    assert!((estimate.position - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-12);
}

// ------------------------------------------------------------ through FMI

fn instance() -> Instance<Estimator> {
    let mut inst = Instance::new(
        Interface::CoSimulation,
        Logger::new(None, null_mut(), "test", false),
    );
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst
}

fn set(inst: &mut Instance<Estimator>, name: &str, value: f64) -> Result<(), String> {
    let vr = Estimator::variables()
        .into_iter()
        .find(|v| v.name == name)
        .unwrap()
        .value_reference;
    inst.set(BaseType::Real, &[vr], &[value], |x: f64| x, Access::set_real)
        .map(|_| ())
        .map_err(|e| e.message)
}

#[test]
fn bad_input_is_refused_naming_the_variable() {
    for (name, value) in [
        ("gyro_x", f64::NAN),
        ("gps_z", f64::INFINITY),
        ("mag_sample_time", f64::NEG_INFINITY),
    ] {
        let mut inst = instance();
        let error = set(&mut inst, name, value).unwrap_err();
        assert!(error.contains(name), "{name}: {error}");
    }
    for (name, value) in [
        ("baro_altitude_std", -1.0),
        ("mag_std", 0.0),
        ("imu_period", 0.0),
        ("gyro_noise_density", -1e-3),
        ("initial_attitude_std", f64::NAN),
    ] {
        let mut inst = instance();
        inst.enter_initialization_mode().unwrap();
        let refused = set(&mut inst, name, value)
            .and_then(|_| inst.exit_initialization_mode().map(|_| ()).map_err(|e| e.message));
        let error = refused.unwrap_err();
        println!("{name} = {value}: {error}");
        assert!(error.contains(name), "{name} = {value}: {error}");
    }
}

/// A saved and serialized estimator, restored in a fresh instance, goes on
/// bit for bit as the original.
#[test]
fn a_rollback_replays_the_estimate_bit_for_bit() {
    let mut system = System::new(Feedback::Estimate, WINDY, |v| v.push(("seed".into(), 11.0)));
    errors(&mut system, 0.0, 2.0);
    let mut inst = instance();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.model = system.estimator.clone();
    let saved = inst.get_fmu_state();
    let mut bytes = vec![0; inst.serialized_fmu_state_size(&saved).unwrap()];
    inst.serialize_fmu_state(&saved, &mut bytes).unwrap();
    let mut replay = system.clone();
    errors(&mut system, 2.0, 4.0);

    let mut fresh = instance();
    let state = fresh.deserialize_fmu_state(&bytes).unwrap();
    fresh.set_fmu_state(&state).unwrap();
    replay.estimator = fresh.model.clone();
    errors(&mut replay, 2.0, 4.0);
    for name in STATE {
        assert_eq!(
            get(&system.estimator, name).to_bits(),
            get(&replay.estimator, name).to_bits(),
            "{name}"
        );
    }
    assert_eq!(system.plant.state(), replay.plant.state());
}

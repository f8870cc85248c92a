//! The GPS, barometer and magnetometer (docs/conventions.md, "GPS, barometer
//! and magnetometer"): their noise against its closed forms, ideal sensors
//! against the true state, their sampling, the GPS outage, the FMU state,
//! and the refusal of bad parameters.

use std::ptr::null_mut;

use hexacopter::control::ControlMode;
use hexacopter::fmi2::instance::Instance;
use hexacopter::fmi2::logger::Logger;
use hexacopter::fmi2::states::Interface;
use hexacopter::model::barometer::{isa_altitude, isa_pressure, ISA_LAPSE_RATE, ISA_TEMPERATURE};
use hexacopter::model::noise::GaussianNoise;
use hexacopter::model::rigid_body::rotation_matrix;
use hexacopter::model::{
    Barometer, BarometerParams, Gps, GpsParams, GpsReading, Magnetometer, MagnetometerParams,
};
use hexacopter::simulator::{Sensor, SimError, Simulator};
use hexacopter::variables::{Access, BaseType, Causality, FmuModel};
use nalgebra::{Matrix3, Vector3};

fn mean_and_variance(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    (
        mean,
        xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0),
    )
}

/// Asserts that `xs` have a standard deviation within 5 % of `sigma` and a
/// mean within 5 standard errors of 0.
fn assert_white(name: &str, xs: &[f64], sigma: f64) {
    let (mean, variance) = mean_and_variance(xs);
    println!(
        "{name}: std {:e}, expected {sigma:e}, mean {mean:e}",
        variance.sqrt()
    );
    assert!(
        (variance.sqrt() / sigma - 1.0).abs() < 0.05,
        "{name}: std {}",
        variance.sqrt()
    );
    assert!(
        mean.abs() < 5.0 * sigma / (xs.len() as f64).sqrt(),
        "{name}: mean {mean}"
    );
}

// ---------------------------------------------------------------- the GPS

fn gps(params: GpsParams, seed: u64) -> Gps {
    Gps::new(params, GaussianNoise::stream(seed, 1))
}

#[test]
fn gps_white_noise_has_its_standard_deviations() {
    let params = GpsParams {
        period: 0.125,
        position_noise_horizontal: 0.2,
        position_noise_vertical: 0.5,
        velocity_noise_horizontal: 0.077,
        velocity_noise_vertical: 0.158,
        ..GpsParams::default()
    };
    let mut sensor = gps(params, 21);
    let truth = GpsReading {
        position: Vector3::new(10.0, -5.0, 3.0),
        velocity: Vector3::new(1.0, 0.5, -0.2),
    };
    let mut errors = vec![Vec::new(); 6];
    // 10^4 samples per axis: the sample standard deviation's relative
    // standard error is 1/sqrt(2 n) = 0.7 %, so 5 % is 7 of them.
    for _ in 0..10_000 {
        sensor.sample(&truth, params.period);
        let r = sensor.reading();
        for k in 0..3 {
            errors[k].push(r.position[k] - truth.position[k]);
            errors[3 + k].push(r.velocity[k] - truth.velocity[k]);
        }
    }
    let sigmas = [0.2, 0.2, 0.5, 0.077, 0.077, 0.158];
    let names = ["x", "y", "z", "vx", "vy", "vz"];
    for k in 0..6 {
        assert_white(names[k], &errors[k], sigmas[k]);
    }
}

/// A GPS with only its Gauss-Markov position error.
fn markov(std: f64, tau: f64) -> GpsParams {
    GpsParams {
        bias_std: std,
        bias_correlation_time: tau,
        ..GpsParams::default()
    }
}

#[test]
fn the_gps_position_error_is_gauss_markov_with_its_std_and_correlation_time() {
    let (sigma, tau, dt): (f64, f64, f64) = (1.5, 2.0, 0.1);
    let lag = (tau / dt).round() as usize;
    let mut sensor = gps(markov(sigma, tau), 5);
    let truth = GpsReading::default();
    let n = 200_000;
    let mut axes = vec![Vec::new(); 3];
    for _ in 0..n {
        sensor.sample(&truth, dt);
        for (k, axis) in axes.iter_mut().enumerate() {
            // No white noise: the reading is the error itself.
            axis.push(sensor.reading().position[k]);
            assert_eq!(sensor.reading().position[k], sensor.bias()[k]);
        }
    }
    // The stationary standard deviation: for a first-order process of
    // coefficient phi the variance of the sample variance is about
    // 2 sigma^4 (1 + phi^2) / ((1 - phi^2) n), here a relative standard
    // error of the std of 0.4 % over the 6e5 values; 5 % is beyond 10 of them.
    let all: Vec<f64> = axes.concat();
    let (_, variance) = mean_and_variance(&all);
    println!("stationary std {}, expected {sigma}", variance.sqrt());
    assert!(
        (variance.sqrt() / sigma - 1.0).abs() < 0.05,
        "std {}",
        variance.sqrt()
    );
    // The autocorrelation at a lag of tau is e^-1. Bartlett's formula for a
    // first-order process gives the variance of the estimate at lag k:
    // ((1 + phi^2)(1 - phi^(2k)) / (1 - phi^2) - 2 k phi^(2k)) / n.
    let phi = (-dt / tau).exp();
    let p2k = phi.powi(2 * lag as i32);
    let total = 3.0 * (n - lag) as f64;
    let bartlett = ((1.0 + phi * phi) * (1.0 - p2k) / (1.0 - phi * phi) - 2.0 * lag as f64 * p2k) / total;
    let tolerance = 5.0 * bartlett.sqrt();
    let mut products = 0.0;
    let mut squares = 0.0;
    for axis in &axes {
        let (mean, _) = mean_and_variance(axis);
        products += axis
            .windows(lag + 1)
            .map(|w| (w[0] - mean) * (w[lag] - mean))
            .sum::<f64>();
        squares += axis.iter().map(|x| (x - mean).powi(2)).sum::<f64>();
    }
    let rho = products / squares;
    println!(
        "autocorrelation at tau {rho}, e^-1 {}, tolerance {tolerance}",
        (-1f64).exp()
    );
    assert!((rho - (-1f64).exp()).abs() < tolerance, "{rho}");
    // One step of dt: phi itself.
    let lag1: f64 = axes
        .iter()
        .map(|a| a.windows(2).map(|w| w[0] * w[1]).sum::<f64>())
        .sum::<f64>()
        / squares;
    assert!((lag1 - phi).abs() < 0.01, "{lag1} vs {phi}");
}

#[test]
fn the_gps_error_starts_stationary() {
    // The first reading of 3000 receivers: the error is drawn from its
    // stationary distribution when the receiver is made (9000 values, a
    // relative standard error of the std of 0.75 %).
    let sigma = 2.0;
    let first: Vec<f64> = (0..3000)
        .flat_map(|seed| {
            let mut sensor = gps(markov(sigma, 60.0), seed);
            sensor.sample(&GpsReading::default(), 0.125);
            sensor.reading().position.iter().copied().collect::<Vec<_>>()
        })
        .collect();
    assert_white("first error", &first, sigma);
}

#[test]
fn without_a_correlation_time_the_gps_error_is_white() {
    let mut sensor = gps(markov(0.5, 0.0), 9);
    let xs: Vec<f64> = (0..10_000)
        .map(|_| {
            sensor.sample(&GpsReading::default(), 0.1);
            sensor.reading().position.x
        })
        .collect();
    assert_white("white error", &xs, 0.5);
    let (mean, variance) = mean_and_variance(&xs);
    let lag1 = xs.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>()
        / ((xs.len() - 1) as f64 * variance);
    assert!(lag1.abs() < 4.0 / (xs.len() as f64).sqrt(), "{lag1}");
}

// ---------------------------------------------------------------- the barometer

#[test]
fn the_barometer_noise_is_white_in_pressure() {
    let params = BarometerParams {
        period: 0.02,
        noise: 1.0,
        bias_random_walk: 0.0,
        ground_altitude: 488.0,
    };
    let mut sensor = Barometer::new(params, GaussianNoise::stream(3, 2));
    let z = 12.0;
    let p_true = isa_pressure(488.0 + z);
    let (mut pressure, mut altitude) = (Vec::new(), Vec::new());
    for _ in 0..10_000 {
        sensor.sample(z, params.period);
        pressure.push(sensor.pressure() - p_true);
        altitude.push(sensor.altitude() - z);
    }
    assert_white("pressure", &pressure, 1.0);
    // In altitude the noise is the pressure's over dp/dh = -rho g there.
    let dh_dp = (isa_altitude(p_true + 1.0) - isa_altitude(p_true - 1.0)) / 2.0;
    println!("{} m per Pa at 500 m", -dh_dp);
    assert!(
        (-1.0 / dh_dp - 1.163 * 9.80665).abs() < 0.2,
        "rho g {}",
        -1.0 / dh_dp
    );
    assert_white("altitude", &altitude, -dh_dp);
}

#[test]
fn the_barometer_bias_variance_grows_as_b_squared_t() {
    let (b, dt) = (2.0, 0.05);
    let params = BarometerParams {
        period: dt,
        bias_random_walk: b,
        ..BarometerParams::default()
    };
    let checkpoints = [25, 100, 400];
    let mut biases = vec![Vec::new(); checkpoints.len()];
    for seed in 0..6000 {
        let mut sensor = Barometer::new(params, GaussianNoise::stream(seed, 2));
        let mut k = 0;
        for (c, &steps) in checkpoints.iter().enumerate() {
            while k < steps {
                sensor.sample(0.0, dt);
                k += 1;
            }
            // No white noise: the pressure is the truth plus the bias.
            assert_eq!(sensor.pressure(), isa_pressure(0.0) + sensor.bias());
            biases[c].push(sensor.bias());
        }
    }
    // 6000 values per checkpoint: the variance's relative standard error is
    // sqrt(2 / 6000) = 1.8 %, so 10 % is beyond 5 of them.
    for (c, &steps) in checkpoints.iter().enumerate() {
        let t = steps as f64 * dt;
        let (mean, variance) = mean_and_variance(&biases[c]);
        println!("bias at t = {t} s: variance {variance}, B^2 t = {}", b * b * t);
        assert!((variance / (b * b * t) - 1.0).abs() < 0.10, "at {t} s");
        assert!(
            mean.abs() < 5.0 * (b * b * t / 6000.0).sqrt(),
            "mean {mean} at {t} s"
        );
    }
}

// ---------------------------------------------------------------- the magnetometer

#[test]
fn the_magnetometer_noise_has_its_standard_deviation() {
    let params = MagnetometerParams {
        period: 0.01,
        noise: 4e-7,
        ..MagnetometerParams::default()
    };
    let mut sensor = Magnetometer::new(params, GaussianNoise::stream(4, 3));
    let rotation = rotation_matrix(&nalgebra::Quaternion::new(0.9, 0.1, -0.2, 0.3).normalize());
    let truth = params.field_in_body(&rotation);
    let mut errors = Vec::new();
    for _ in 0..10_000 {
        sensor.sample(&rotation);
        errors.extend((sensor.reading() - truth).iter());
    }
    assert_white("magnetometer", &errors, 4e-7);
}

// ---------------------------------------------------------------- in the simulator

/// A simulator in mode 2 flying from the origin to (3, -2, 4) with a yaw
/// set point, the sensors configured by `configure`.
fn flying(configure: impl FnOnce(&mut Simulator)) -> Simulator {
    let mut sim = Simulator::default();
    sim.params.control_mode = ControlMode::Position;
    sim.params.barometer.ground_altitude = 488.0;
    configure(&mut sim);
    sim.initialize(0.0).unwrap();
    (sim.inputs.x, sim.inputs.y, sim.inputs.z, sim.inputs.yaw) = (3.0, -2.0, 4.0, 0.7);
    sim
}

fn noisy(sim: &mut Simulator) {
    sim.params.imu.seed = 17;
    sim.params.gps = GpsParams {
        period: 0.1,
        position_noise_horizontal: 0.2,
        position_noise_vertical: 0.5,
        velocity_noise_horizontal: 0.077,
        velocity_noise_vertical: 0.158,
        bias_std: 1.0,
        bias_correlation_time: 30.0,
    };
    sim.params.barometer.period = 0.02;
    sim.params.barometer.noise = 1.0;
    sim.params.barometer.bias_random_walk = 1.56;
    sim.params.magnetometer.period = 0.01;
    sim.params.magnetometer.noise = 4e-7;
}

/// Everything the three sensors output, as read through the table.
fn sensor_outputs(sim: &Simulator) -> Vec<f64> {
    Simulator::variables()
        .into_iter()
        .filter(|v| ["gps_", "baro_", "mag_"].iter().any(|p| v.name.starts_with(p)))
        .filter(|v| v.causality == Causality::Output)
        .map(|v| match v.access {
            Access::Real { get, .. } => get(sim),
            _ => unreachable!(),
        })
        .collect()
}

/// The largest error of an ideal barometer: the ISA round trip, a few
/// rounding errors of the powers times T0 / L.
const BARO_ROUND_TRIP: f64 = 8.0 * ISA_TEMPERATURE / ISA_LAPSE_RATE * f64::EPSILON;

fn assert_ideal(sim: &Simulator, when: &str) {
    let s = *sim.state();
    let gps = sim.gps_reading();
    assert_eq!(gps.position, s.position, "{when}");
    assert_eq!(gps.velocity, s.velocity, "{when}");
    let baro = sim.baro_altitude();
    assert!(
        (baro - s.position.z).abs() <= BARO_ROUND_TRIP,
        "{when}: {baro} vs {}",
        s.position.z
    );
    let field = Vector3::from(sim.params.magnetometer.field);
    let expected: Vector3<f64> = rotation_matrix(&s.attitude).transpose() * field;
    assert!(
        (sim.mag_reading() - expected).norm() <= 1e-15 * field.norm(),
        "{when}: {} vs {expected}",
        sim.mag_reading()
    );
}

#[test]
fn ideal_sensors_read_the_true_state() {
    // Read on demand (no period, the defaults) and sampled every 20 ms,
    // read every 20 ms at the end of a step, where each samples.
    for period in [0.0, 0.02] {
        let mut sim = flying(|sim| {
            sim.params.gps.period = period;
            sim.params.barometer.period = period;
            sim.params.magnetometer.period = period;
        });
        for k in 0..400 {
            sim.step(k as f64 * 0.01, 0.01).unwrap();
            if k % 2 == 1 {
                assert_ideal(&sim, &format!("period {period}, t = {}", sim.time()));
            }
        }
        assert!(
            sim.state().position.z > 1.0 && sim.euler_angles().yaw > 0.1,
            "it flew"
        );
    }
}

#[test]
fn the_ideal_barometer_round_trip_is_within_a_few_ulp() {
    let params = BarometerParams::default();
    let worst = (0..20_000)
        .map(|k| k as f64 * 0.05 - 10.0)
        .map(|z| (params.ideal_altitude(z) - z).abs())
        .fold(0.0, f64::max);
    println!("worst round trip {worst:e} m, bound {BARO_ROUND_TRIP:e} m");
    assert!(worst <= BARO_ROUND_TRIP);
}

#[test]
fn by_default_every_sensor_is_off_and_reads_the_true_state() {
    let mut sim = flying(|_| {});
    assert_eq!(sim.params.gps, GpsParams::default());
    assert!(sim.params.is_ideal(Sensor::Gps) && sim.params.is_ideal(Sensor::Barometer));
    assert!(sim.params.is_ideal(Sensor::Magnetometer));
    for k in 0..100 {
        sim.step(k as f64 * 0.01, 0.01).unwrap();
        assert_ideal(&sim, "defaults");
        for sensor in Sensor::ALL {
            assert_eq!(sim.sample_time(sensor), sim.time());
        }
    }
    // No clock of a sensor: Model Exchange in mode 0 has no time event.
    let mut sim = Simulator::default();
    sim.initialize(0.0).unwrap();
    assert_eq!(sim.event_update().next_event_time, None);
}

#[test]
fn readings_hold_between_samples_and_carry_their_sample_times() {
    let mut sim = flying(noisy);
    let periods = [
        (Sensor::Gps, 0.1),
        (Sensor::Barometer, 0.02),
        (Sensor::Magnetometer, 0.01),
    ];
    let mut before = sensor_outputs(&sim);
    let mut last_times = periods.map(|(s, _)| sim.sample_time(s));
    assert_eq!(last_times, [0.0; 3]);
    // Steps of 5 ms: every other step is an instant of the magnetometer.
    for k in 0..600 {
        sim.step(k as f64 * 0.005, 0.005).unwrap();
        let now = sim.time();
        let after = sensor_outputs(&sim);
        for (i, (sensor, period)) in periods.into_iter().enumerate() {
            let sampled = sim.sample_time(sensor);
            // The latest instant start + j period at or before now.
            let j = (now / period + 1e-6).floor();
            assert_eq!(sampled, j * period, "{sensor:?} at {now}");
            if sampled == last_times[i] {
                // No new sample: the readings hold.
                let same = match sensor {
                    Sensor::Gps => 0..7,
                    Sensor::Barometer => 7..9,
                    _ => 9..13,
                };
                assert_eq!(after[same.clone()], before[same], "{sensor:?} at {now}");
            } else {
                assert!(
                    (sampled - last_times[i] - period).abs() < 1e-12,
                    "{sensor:?} at {now}"
                );
            }
            last_times[i] = sampled;
        }
        before = after;
    }
}

#[test]
fn a_gps_outage_holds_its_outputs_and_sample_time() {
    let mut sim = flying(noisy);
    let h = 0.01;
    let mut k = 0;
    let mut step = |sim: &mut Simulator, until: f64| {
        while (k as f64) * h < until - 1e-9 {
            sim.step(k as f64 * h, h).unwrap();
            k += 1;
        }
    };
    step(&mut sim, 1.0);
    let (held, held_time) = (sim.gps_reading(), sim.sample_time(Sensor::Gps));
    assert!((held_time - 1.0).abs() < 1e-12);
    let baro_time = sim.sample_time(Sensor::Barometer);
    let at_outage = *sim.gps();
    sim.set_gps_available(0.0);
    step(&mut sim, 2.05);
    assert_eq!(sim.gps_reading(), held);
    assert_eq!(sim.sample_time(Sensor::Gps), held_time);
    assert_eq!(*sim.gps(), at_outage, "the outage drew nothing");
    assert!(
        sim.sample_time(Sensor::Barometer) > baro_time + 1.0,
        "the others go on"
    );
    // Back at 2.05 s: the next instant of the GPS's clock, 2.1 s, samples,
    // its position error stepped over the whole 1.1 s since the last sample
    // (the ten instants missed and this one), exactly as a receiver in the
    // state of the outage's start stepped once by 1.1 s.
    sim.set_gps_available(1.0);
    step(&mut sim, 2.1);
    assert!((sim.sample_time(Sensor::Gps) - 2.1).abs() < 1e-12);
    assert_ne!(sim.gps_reading(), held);
    let mut replay = at_outage;
    let truth = GpsReading {
        position: sim.state().position,
        velocity: sim.state().velocity,
    };
    replay.sample(&truth, 0.1 * 11.0);
    assert_eq!(replay, *sim.gps());

    // An ideal GPS read on demand: the outage holds what it read when it began.
    let mut sim = flying(|_| {});
    for k in 0..50 {
        sim.step(k as f64 * h, h).unwrap();
    }
    let at = (sim.gps_reading(), sim.time());
    sim.set_gps_available(0.4);
    for k in 50..100 {
        sim.step(k as f64 * h, h).unwrap();
        assert_eq!((sim.gps_reading(), sim.sample_time(Sensor::Gps)), at);
    }
    assert_ne!(sim.state().position, at.0.position, "it moved meanwhile");
    sim.set_gps_available(1.0);
    assert_eq!(sim.gps_reading().position, sim.state().position);
    assert_eq!(sim.sample_time(Sensor::Gps), sim.time());
}

#[test]
fn the_readings_do_not_depend_on_the_communication_step() {
    let run = |h: f64, steps: usize| {
        let mut sim = flying(noisy);
        let mut out = Vec::new();
        for k in 0..steps {
            sim.step(k as f64 * h, h).unwrap();
            let tenths = (k + 1) as f64 * h / 0.1;
            if (tenths - tenths.round()).abs() < 1e-9 {
                out.push(sensor_outputs(&sim));
            }
        }
        out
    };
    let fine = run(1e-3, 3000);
    let coarse = run(2.5e-2, 120);
    assert_eq!(fine.len(), coarse.len());
    for (a, b) in fine.iter().zip(&coarse) {
        for k in 0..a.len() {
            assert!((a[k] - b[k]).abs() < 1e-9, "{k}: {a:?} vs {b:?}");
        }
        // The sample times, on their clocks, to the bit.
        assert_eq!([a[6], a[8], a[12]], [b[6], b[8], b[12]]);
    }
}

#[test]
fn the_imu_noise_is_the_same_with_the_other_sensors_on() {
    // Every instant at a step's end (IMU 4 ms, the others multiples of it,
    // steps of 4 ms): the other sensors split no integration step, so the
    // trajectory and the IMU's readings are those without them, bit for bit.
    let run = |others: bool| {
        let mut sim = Simulator::default();
        sim.params.position0 = [0.0, 0.0, 10.0];
        sim.params.imu.period = 0.004;
        sim.params.imu.seed = 5;
        sim.params.imu.accel.density = 4e-3;
        sim.params.imu.gyro.density = 3.4e-4;
        sim.params.imu.gyro.bias_random_walk = 4e-5;
        if others {
            noisy(&mut sim);
            sim.params.imu.seed = 5;
            sim.params.gps.period = 0.2;
            sim.params.barometer.period = 0.02;
            sim.params.magnetometer.period = 0.008;
        }
        sim.initialize(0.0).unwrap();
        sim.inputs.motor_speeds = [sim.params.airframe.hover_speed() * 1.01; 6];
        (0..500)
            .map(|k| {
                sim.step(k as f64 * 0.004, 0.004).unwrap();
                let r = sim.imu_reading();
                [r.accel, r.gyro, sim.state().position]
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(run(true), run(false));
}

#[test]
fn model_exchange_samples_at_time_events() {
    let mut sim = Simulator::default();
    sim.params.position0 = [0.0, 0.0, 10.0];
    sim.params.ground_contact = false;
    noisy(&mut sim);
    sim.params.gps.period = 0.25;
    sim.initialize(0.0).unwrap();
    // The first event iteration: the earliest instant of the three clocks.
    assert_eq!(sim.event_update().next_event_time, Some(0.01));
    for (t, next) in [(0.01, 0.02), (0.02, 0.03), (0.25, 0.26)] {
        sim.set_time(t);
        assert_eq!(sim.event_update().next_event_time, Some(next));
    }
    // The importer jumped to 0.25 s: each sensor sampled once, at its latest instant.
    assert_eq!(sim.sample_time(Sensor::Gps), 0.25);
    assert!((sim.sample_time(Sensor::Barometer) - 0.24).abs() < 1e-12);
    assert!((sim.sample_time(Sensor::Magnetometer) - 0.25).abs() < 1e-12);
    // Without periods, noisy sensors sample at every event iteration.
    sim.params.gps.period = 0.0;
    sim.params.barometer.period = 0.0;
    sim.params.magnetometer.period = 0.0;
    sim.initialize(0.0).unwrap();
    assert_eq!(sim.event_update().next_event_time, None);
    let before = sensor_outputs(&sim);
    sim.set_time(0.5);
    sim.event_update();
    let after = sensor_outputs(&sim);
    assert!(
        before.iter().zip(&after).all(|(a, b)| a != b),
        "{before:?} {after:?}"
    );
    assert_eq!(sim.sample_time(Sensor::Gps), 0.5);
}

#[test]
fn a_sensor_clock_counts_in_the_work_of_a_step() {
    let mut sim = flying(|sim| sim.params.gps.period = 1e-9);
    match sim.step(0.0, 0.5) {
        Err(SimError::StepTooLong { work, .. }) => assert!(work > 5e8, "{work}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(sim.time(), 0.0, "a refused step changes nothing");
}

#[test]
fn a_clock_left_behind_does_not_hang_a_step() {
    // A step from 1e6 s with clocks started at 0 (as an FMU state crafted
    // from bytes may have them): each sensor skips to its latest instant.
    let mut sim = flying(noisy);
    sim.step(1e6, 0.01).unwrap();
    assert!((sim.sample_time(Sensor::Gps) - 1e6).abs() < 0.2);
    assert!((sim.sample_time(Sensor::Magnetometer) - (1e6 + 0.01)).abs() < 1e-6);
}

// ---------------------------------------------------------------- through the FMI layer

fn instance() -> Instance<Simulator> {
    Instance::new(
        Interface::CoSimulation,
        Logger::new(None, null_mut(), "test", false),
    )
}

fn set_by_name(inst: &mut Instance<Simulator>, name: &str, value: f64) -> Result<(), String> {
    let vr = Simulator::variables()
        .into_iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name}"))
        .value_reference;
    inst.set(BaseType::Real, &[vr], &[value], |x: f64| x, Access::set_real)
        .map(|_| ())
        .map_err(|e| e.message)
}

/// The sensor outputs after each of `n` steps of 10 ms, as bits.
fn fly(inst: &mut Instance<Simulator>, n: usize) -> Vec<Vec<u64>> {
    (0..n)
        .map(|_| {
            let t = inst.time();
            inst.do_step(t, 0.01).unwrap();
            sensor_outputs(&inst.model).iter().map(|x| x.to_bits()).collect()
        })
        .collect()
}

#[test]
fn a_rollback_replays_the_sensor_noise_bit_for_bit() {
    let mut inst = instance();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.model.params.control_mode = ControlMode::Position;
    noisy(&mut inst.model);
    // The periodless, noisy barometer samples at every step.
    inst.model.params.barometer.period = 0.0;
    inst.exit_initialization_mode().unwrap();
    (inst.model.inputs.x, inst.model.inputs.z) = (2.0, 3.0);
    fly(&mut inst, 100);
    let saved = inst.get_fmu_state();
    let mut bytes = vec![0; inst.serialized_fmu_state_size(&saved).unwrap()];
    inst.serialize_fmu_state(&saved, &mut bytes).unwrap();
    set_by_name(&mut inst, "gps_available", 0.0).unwrap();
    let first = fly(&mut inst, 50);
    set_by_name(&mut inst, "gps_available", 1.0).unwrap();
    let first_after = fly(&mut inst, 100);
    assert!(first.windows(2).any(|w| w[0] != w[1]), "the noise moves");

    inst.set_fmu_state(&saved).unwrap();
    set_by_name(&mut inst, "gps_available", 0.0).unwrap();
    assert_eq!(fly(&mut inst, 50), first);
    set_by_name(&mut inst, "gps_available", 1.0).unwrap();
    assert_eq!(fly(&mut inst, 100), first_after);

    let mut fresh = instance();
    let state = fresh.deserialize_fmu_state(&bytes).unwrap();
    fresh.set_fmu_state(&state).unwrap();
    set_by_name(&mut fresh, "gps_available", 0.0).unwrap();
    assert_eq!(fly(&mut fresh, 50), first);
    set_by_name(&mut fresh, "gps_available", 1.0).unwrap();
    assert_eq!(fly(&mut fresh, 100), first_after);
}

#[test]
fn bad_sensor_values_are_refused_naming_the_variable() {
    let mut inst = instance();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    for (name, value, why) in [
        ("gps_period", -0.1, "outside [0, 10]"),
        ("baro_period", -1.0, "outside [0, 1]"),
        ("mag_period", 2.0, "outside [0, 1]"),
        ("gps_position_noise_horizontal", -0.2, "outside [0, inf]"),
        ("gps_velocity_noise_vertical", -1e-3, "outside [0, inf]"),
        ("gps_bias_std", -1.0, "outside [0, inf]"),
        ("gps_bias_correlation_time", -60.0, "outside [0, inf]"),
        ("baro_noise", -1.0, "outside [0, inf]"),
        ("baro_bias_random_walk", -1.0, "outside [0, inf]"),
        ("mag_noise", -4e-7, "outside [0, inf]"),
        ("gps_available", 1.5, "outside [0, 1]"),
        ("gps_available", -0.5, "outside [0, 1]"),
        ("mag_field_x", f64::NAN, "not a finite number"),
        ("baro_ground_altitude", f64::INFINITY, "not a finite number"),
        ("gps_bias_std", f64::NAN, "not a finite number"),
        ("gps_available", f64::NAN, "not a finite number"),
    ] {
        let before = inst.model.params;
        let message = set_by_name(&mut inst, name, value).unwrap_err();
        assert!(
            message.contains(&format!("cannot set {name} to {value}")) && message.contains(why),
            "{message}"
        );
        assert_eq!(inst.model.params, before, "{name}: nothing stored");
    }
    // Set directly (the Rust API), the simulator refuses them when it starts.
    type Spoil = fn(&mut Simulator);
    let refusals: [(Spoil, &str); 5] = [
        (
            |s| s.params.gps.period = -1.0,
            "parameter gps_period = -1 must be >= 0",
        ),
        (
            |s| s.params.barometer.noise = -1.0,
            "parameter baro_noise = -1 must be >= 0",
        ),
        (
            |s| s.params.gps.bias_std = f64::NAN,
            "parameter gps_bias_std = NaN is not finite",
        ),
        (
            |s| s.params.magnetometer.field[1] = f64::INFINITY,
            "parameter mag_field_y = inf is not finite",
        ),
        (
            |s| s.params.magnetometer.noise = -2.0,
            "parameter mag_noise = -2 must be >= 0",
        ),
    ];
    for (spoil, message) in refusals {
        let mut sim = Simulator::default();
        spoil(&mut sim);
        let e = sim.initialize(0.0).unwrap_err();
        assert_eq!(e.to_string(), message);
        // And at fmi2ExitInitializationMode, as an error naming it.
        let mut inst = instance();
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        spoil(&mut inst.model);
        let e = inst.exit_initialization_mode().unwrap_err();
        assert!(e.message.contains(message), "{}", e.message);
    }
}

#[test]
fn a_crafted_sensor_clock_is_refused_when_an_fmu_state_loads() {
    let mut sim = flying(|sim| sim.params.gps.period = 0.125);
    sim.initialize(2.5).unwrap();
    let bytes = postcard::to_allocvec(&sim).unwrap();
    // SampleClock { start, period, next }: the GPS's is the only one at 2.5 s with 0.125 s.
    let pattern = [2.5f64.to_le_bytes(), 0.125f64.to_le_bytes()].concat();
    let at = (0..bytes.len() - 16)
        .find(|&i| bytes[i..i + 16] == pattern[..])
        .expect("the GPS clock is in the state");
    for (offset, value, why) in [
        (0, f64::NEG_INFINITY, "the GPS clock's start -inf is not finite"),
        (8, 0.0, "the GPS clock's period 0 is not finite and >= 0e0"),
        (
            8,
            -0.125,
            "the GPS clock's period -0.125 is not finite and >= 0e0",
        ),
        (8, f64::NAN, "the GPS clock's period NaN is not finite"),
    ] {
        let mut crafted = bytes.clone();
        crafted[at + offset..at + offset + 8].copy_from_slice(&value.to_le_bytes());
        let restored: Simulator = postcard::from_bytes(&crafted).unwrap();
        let message = restored.check_clocks(1e-5).unwrap_err();
        assert!(message.contains(why), "{message}");
    }
    let restored: Simulator = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(restored.check_clocks(1e-5), Ok(()));
}

#[test]
fn the_field_defaults_to_the_wmm_at_zurich() {
    let field = Vector3::from(MagnetometerParams::default().field);
    // WMM2025 at 2025.0: 48 318 nT in all, inclination 63.50 deg down, declination 3.42 deg east.
    assert!((field.norm() - 48_318e-9).abs() < 1e-9, "{}", field.norm());
    let inclination = (-field.z / field.xy().norm()).atan().to_degrees();
    assert!((inclination - 63.50).abs() < 0.01, "{inclination}");
    // x north and y west: a declination east is a negative y.
    let declination = (-field.y).atan2(field.x).to_degrees();
    assert!((declination - 3.42).abs() < 0.01, "{declination}");
    // Level with the nose north the magnetometer reads the field itself.
    let level = MagnetometerParams::default().field_in_body(&Matrix3::identity());
    assert_eq!(level, field);
}

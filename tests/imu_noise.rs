//! The IMU's noise model (Gazebo's discrete one): white noise of standard
//! deviation N / sqrt(dt), a bias random walk whose variance grows as B^2 t,
//! a turn-on bias; seeded, reproducible, independent across seeds, and part
//! of the saved state.

use hexacopter::model::{Imu, ImuParams, ImuReading, SensorNoise};
use hexacopter::simulator::Simulator;
use nalgebra::Vector3;

const DT: f64 = 0.004;

fn imu(seed: u64, accel: SensorNoise, gyro: SensorNoise) -> Imu {
    Imu::new(ImuParams {
        period: DT,
        accel,
        gyro,
        seed,
    })
}

fn white(density: f64) -> SensorNoise {
    SensorNoise {
        density,
        ..SensorNoise::default()
    }
}

fn mean_and_variance(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    (
        mean,
        xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0),
    )
}

#[test]
fn white_noise_has_the_standard_deviation_n_over_sqrt_dt() {
    let (n_accel, n_gyro) = (4e-3, 3.4e-4);
    let mut sensor = imu(11, white(n_accel), white(n_gyro));
    let truth = ImuReading {
        accel: Vector3::new(0.1, -0.2, 9.81),
        gyro: Vector3::new(0.01, 0.02, -0.03),
    };
    let (mut accel, mut gyro) = (Vec::new(), Vec::new());
    for _ in 0..20_000 {
        sensor.sample(&truth, DT);
        let r = sensor.reading();
        accel.extend((r.accel - truth.accel).iter());
        gyro.extend((r.gyro - truth.gyro).iter());
    }
    // 60 000 samples per sensor: the sample standard deviation's relative
    // standard error is 1/sqrt(2 n) = 0.3 %, so 5 % is beyond 15 of them.
    for (name, xs, density) in [("accel", &accel, n_accel), ("gyro", &gyro, n_gyro)] {
        let (mean, variance) = mean_and_variance(xs);
        let sigma = density / DT.sqrt();
        println!(
            "{name}: std {:e}, expected {sigma:e}, mean {mean:e}",
            variance.sqrt()
        );
        assert!((variance.sqrt() / sigma - 1.0).abs() < 0.05, "{name}");
        assert!(
            mean.abs() < 5.0 * sigma / (xs.len() as f64).sqrt(),
            "{name} mean {mean}"
        );
    }
}

#[test]
fn the_bias_random_walk_variance_grows_as_b_squared_t() {
    let (b_accel, b_gyro) = (2e-3, 4e-5);
    let walk = |b: f64| SensorNoise {
        bias_random_walk: b,
        ..SensorNoise::default()
    };
    let realizations = 2000;
    let checkpoints = [25, 100, 250];
    // Biases at each checkpoint, per sensor, over realizations and axes.
    let mut accel = vec![Vec::new(); checkpoints.len()];
    let mut gyro = vec![Vec::new(); checkpoints.len()];
    let truth = ImuReading::default();
    for seed in 0..realizations {
        let mut sensor = imu(1000 + seed, walk(b_accel), walk(b_gyro));
        let mut k = 0;
        for (c, &steps) in checkpoints.iter().enumerate() {
            while k < steps {
                sensor.sample(&truth, DT);
                k += 1;
            }
            // No white noise: the reading is the bias itself.
            accel[c].extend(sensor.reading().accel.iter());
            gyro[c].extend(sensor.reading().gyro.iter());
        }
    }
    // 6000 values per checkpoint: the variance's relative standard error is
    // sqrt(2 / 6000) = 1.8 %, so 10 % is beyond 5 of them.
    for (c, &steps) in checkpoints.iter().enumerate() {
        let t = steps as f64 * DT;
        for (name, xs, b) in [("accel", &accel[c], b_accel), ("gyro", &gyro[c], b_gyro)] {
            let (_, variance) = mean_and_variance(xs);
            let expected = b * b * t;
            println!("{name} bias at t = {t} s: variance {variance:e}, B^2 t = {expected:e}");
            assert!((variance / expected - 1.0).abs() < 0.10, "{name} at {t} s");
        }
    }
}

#[test]
fn the_turn_on_bias_is_constant_with_the_given_spread() {
    let on = SensorNoise {
        turn_on_bias: 0.05,
        ..SensorNoise::default()
    };
    let truth = ImuReading::default();
    let mut first = Vec::new();
    for seed in 0..3000 {
        let mut sensor = imu(seed, on, SensorNoise::default());
        sensor.sample(&truth, DT);
        let a = sensor.reading().accel;
        for _ in 0..10 {
            sensor.sample(&truth, DT);
        }
        assert_eq!(sensor.reading().accel, a, "constant over the run");
        first.extend(a.iter());
    }
    // 9000 values: relative standard error of the variance 1.5 %.
    let (_, variance) = mean_and_variance(&first);
    assert!(
        (variance.sqrt() / 0.05 - 1.0).abs() < 0.05,
        "std {}",
        variance.sqrt()
    );
}

fn noisy_simulator(seed: i32, period: f64) -> Simulator {
    let mut sim = Simulator::default();
    sim.params.position0 = [0.0, 0.0, 10.0];
    sim.params.imu = ImuParams {
        period,
        accel: SensorNoise {
            density: 4e-3,
            bias_random_walk: 1e-3,
            turn_on_bias: 0.02,
        },
        gyro: SensorNoise {
            density: 3.4e-4,
            bias_random_walk: 4e-5,
            turn_on_bias: 0.002,
        },
        seed: seed as u32 as u64,
    };
    sim.initialize(0.0).unwrap();
    sim.inputs.motor_speeds = [sim.params.airframe.hover_speed(); 6];
    sim
}

fn readings(sim: &mut Simulator, from: usize, steps: usize) -> Vec<[f64; 6]> {
    (from..from + steps)
        .map(|k| {
            sim.step(k as f64 * 0.01, 0.01).unwrap();
            let r = sim.imu_reading();
            [r.accel.x, r.accel.y, r.accel.z, r.gyro.x, r.gyro.y, r.gyro.z]
        })
        .collect()
}

#[test]
fn the_same_seed_gives_bit_identical_readings_and_other_seeds_independent_ones() {
    let a = readings(&mut noisy_simulator(7, 0.004), 0, 500);
    let b = readings(&mut noisy_simulator(7, 0.004), 0, 500);
    assert_eq!(a, b);
    let c = readings(&mut noisy_simulator(8, 0.004), 0, 500);
    // The white parts of two seeds' readings are uncorrelated: their sample
    // correlation is within 4 / sqrt(n) of 0 (n = 500 per axis).
    for axis in 0..6 {
        let (xa, xc): (Vec<f64>, Vec<f64>) = a.iter().zip(&c).map(|(p, q)| (p[axis], q[axis])).unzip();
        let diff = |x: &[f64]| x.windows(2).map(|w| w[1] - w[0]).collect::<Vec<_>>();
        let (da, dc) = (diff(&xa), diff(&xc));
        let (ma, va) = mean_and_variance(&da);
        let (mc, vc) = mean_and_variance(&dc);
        let cov = da.iter().zip(&dc).map(|(p, q)| (p - ma) * (q - mc)).sum::<f64>() / (da.len() - 1) as f64;
        let correlation = cov / (va * vc).sqrt();
        assert!(
            correlation.abs() < 4.0 / (da.len() as f64).sqrt(),
            "axis {axis}: {correlation}"
        );
    }
}

#[test]
fn a_rollback_replays_the_noise_bit_for_bit() {
    let mut sim = noisy_simulator(3, 0.004);
    readings(&mut sim, 0, 100);
    let saved = sim.clone();
    let first = readings(&mut sim, 100, 200);
    let mut restored = saved;
    assert_eq!(readings(&mut restored, 100, 200), first);
}

#[test]
fn without_a_period_the_imu_samples_at_every_communication_point() {
    let mut sim = noisy_simulator(5, 0.0);
    let r = readings(&mut sim, 0, 50);
    // A new draw at each step: no two consecutive readings are equal.
    assert!(r.windows(2).all(|w| w[0] != w[1]));
    // With a period of its own, readings are held between its samples: a
    // 25 ms period read every 10 ms repeats some readings.
    let mut sim = noisy_simulator(5, 0.025);
    let r = readings(&mut sim, 0, 50);
    assert!(r.windows(2).any(|w| w[0] == w[1]));
}

#[test]
fn with_every_noise_parameter_zero_the_imu_is_ideal() {
    let mut sim = Simulator::default();
    sim.params.position0 = [0.0, 0.0, 10.0];
    sim.params.imu.period = 0.004;
    sim.params.imu.seed = 99;
    sim.initialize(0.0).unwrap();
    sim.inputs.motor_speeds = [sim.params.airframe.hover_speed(); 6];
    for k in 0..10 {
        sim.step(k as f64 * 0.004, 0.004).unwrap();
        let r = sim.imu_reading();
        assert!((r.accel - Vector3::new(0.0, 0.0, sim.params.airframe.g)).norm() < 1e-12);
        assert_eq!(r.gyro, sim.state().rates);
    }
}

#[test]
fn the_readings_do_not_depend_on_the_communication_step() {
    // Closed loop (mode 2) with an IMU at 250 Hz and noise: a controller
    // sample and an IMU instant fall together every 4 ms, inside a 10 ms step
    // or at the end of a 1 ms one. The IMU reads first in both.
    let run = |h: f64, steps: usize| {
        let mut sim = noisy_simulator(11, 0.004);
        sim.params.control_mode = hexacopter::control::ControlMode::Position;
        sim.initialize(0.0).unwrap();
        sim.inputs.x = 2.0;
        sim.inputs.z = 3.0;
        let mut out = Vec::new();
        for k in 0..steps {
            sim.step(k as f64 * h, h).unwrap();
            if ((k + 1) as f64 * h / 0.02).fract().abs() < 1e-9 {
                let r = sim.imu_reading();
                out.push([r.accel.x, r.accel.y, r.accel.z, r.gyro.x, r.gyro.y, r.gyro.z]);
            }
        }
        out
    };
    let fine = run(1e-3, 2000);
    let coarse = run(1e-2, 200);
    assert_eq!(fine.len(), coarse.len());
    for (a, b) in fine.iter().zip(&coarse) {
        for k in 0..6 {
            assert!((a[k] - b[k]).abs() < 1e-9, "{a:?} vs {b:?}");
        }
    }
}

//! Closed-loop harness shared by the `control_*` tests: the model's plant,
//! sampled by the controller with a zero-order hold on the rotor speeds.

#![allow(dead_code)]

use hexacopter::control::{CascadedPid, ControlMode, ControlOutput, Gains, Limits, Measurement, Setpoints};
use hexacopter::model::{Airframe, EulerAngles, Hexacopter, RigidBodyState, ROTOR_COUNT};
use nalgebra::Vector3;

/// One recorded controller sample (state at the sample instant, before the command).
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    pub t: f64,
    pub position: Vector3<f64>,
    pub euler: EulerAngles,
    pub output: ControlOutput,
}

impl Sample {
    /// Tilt of the body z axis from the vertical (rad).
    pub fn tilt(&self) -> f64 {
        (self.euler.roll.cos() * self.euler.pitch.cos())
            .clamp(-1.0, 1.0)
            .acos()
    }
}

pub struct ClosedLoop {
    pub plant: Hexacopter,
    pub controller: CascadedPid,
    pub dt: f64,
    pub k: u64,
}

impl ClosedLoop {
    pub fn new(gains: Gains, mode: ControlMode, dt: f64) -> Self {
        Self::with(
            Airframe::paper_table3(),
            gains,
            Limits::default(),
            mode,
            dt,
            RigidBodyState::at_rest(Vector3::zeros()),
        )
    }

    pub fn with(
        airframe: Airframe,
        gains: Gains,
        limits: Limits,
        mode: ControlMode,
        dt: f64,
        state: RigidBodyState,
    ) -> Self {
        let (plant, _warnings) = Hexacopter::new(airframe, state).expect("valid airframe");
        let mut controller = CascadedPid::new(&airframe, gains, limits);
        controller.set_mode(mode);
        Self {
            plant,
            controller,
            dt,
            k: 0,
        }
    }

    pub fn time(&self) -> f64 {
        self.k as f64 * self.dt
    }

    /// One sample: measure, command, advance by dt.
    pub fn step(&mut self, setpoints: &Setpoints) -> Sample {
        let state = *self.plant.state();
        let measurement = Measurement::from_state(&state);
        let output = self.controller.update(&measurement, setpoints, self.dt);
        self.plant
            .set_rotor_speeds(&output.rotor_speeds)
            .expect("finite rotor speeds");
        let sample = Sample {
            t: self.time(),
            position: state.position,
            euler: measurement.euler,
            output,
        };
        self.plant.advance(self.dt);
        self.k += 1;
        sample
    }

    /// Runs until `t_end` (s) with set points as a function of time.
    pub fn run(&mut self, t_end: f64, setpoints: impl Fn(f64) -> Setpoints) -> Vec<Sample> {
        let n = (t_end / self.dt).round() as u64;
        let mut log = Vec::with_capacity(n as usize + 1);
        while self.k <= n {
            let sp = setpoints(self.time());
            log.push(self.step(&sp));
        }
        log
    }
}

/// Rotor speeds of the sample nearest to time `t`.
pub fn speeds_at(log: &[Sample], t: f64) -> [f64; ROTOR_COUNT] {
    nearest(log, t).output.rotor_speeds
}

pub fn nearest(log: &[Sample], t: f64) -> &Sample {
    log.iter()
        .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
        .expect("non-empty log")
}

/// Largest |f(sample)| over samples with t in [from, to].
pub fn max_over(log: &[Sample], from: f64, to: f64, f: impl Fn(&Sample) -> f64) -> f64 {
    log.iter()
        .filter(|s| s.t >= from - 1e-9 && s.t <= to + 1e-9)
        .map(|s| f(s).abs())
        .fold(0.0, f64::max)
}

/// Step time `t_step` (s) in samples: a set point that switches at `t_step`
/// is on from the first sample at or after it.
pub fn after(t: f64, t_step: f64) -> bool {
    t >= t_step - 1e-9
}

//! Closed-loop flights shared by the `control_*` tests, driven through the
//! FMU's own simulator: `hexacopter::simulator::Simulator::step` samples the
//! cascaded PID on its clock and holds its rotor speeds between samples, as
//! every FMI importer runs it. No test-side copy of that loop.

#![allow(dead_code)]

pub mod design;

use hexacopter::control::{ControlMode, ControlOutput, Gains, Limits, Setpoints};
use hexacopter::model::{Airframe, EulerAngles, RigidBodyState, ROTOR_COUNT};
use hexacopter::simulator::{Parameters, Simulator};
use nalgebra::Vector3;

/// One recorded controller sample: the state at the sample instant (before
/// the command) and what the controller decided from it.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    pub t: f64,
    pub position: Vector3<f64>,
    pub euler: EulerAngles,
    /// Body rates (p, q, r) (rad/s).
    pub rates: Vector3<f64>,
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

/// A `Simulator` initialized at t = 0 and stepped one controller period at a
/// time, so that each step runs exactly one sample (at its start).
pub struct Flight {
    pub sim: Simulator,
    /// Controller period and communication step (s).
    pub dt: f64,
    k: u64,
}

impl Flight {
    /// The paper's airframe (Table 3, g = 9.98) at rest on the ground at the origin.
    pub fn new(gains: Gains, mode: ControlMode, dt: f64) -> Self {
        Self::with(
            Airframe::paper_table3(),
            gains,
            Limits::default(),
            mode,
            dt,
            [0.0; 3],
            EulerAngles::default(),
        )
    }

    /// Any airframe, gains, limits, mode, controller period `dt` (s), start
    /// position (m) and attitude.
    pub fn with(
        airframe: Airframe,
        gains: Gains,
        limits: Limits,
        mode: ControlMode,
        dt: f64,
        position0: [f64; 3],
        attitude0: EulerAngles,
    ) -> Self {
        let mut sim = Simulator::default();
        sim.params = Parameters {
            airframe,
            position0,
            attitude0: [attitude0.roll, attitude0.pitch, attitude0.yaw],
            control_mode: mode,
            gains,
            limits,
            control_period: dt,
            ..Parameters::default()
        };
        sim.initialize(0.0).expect("valid parameters");
        Self { sim, dt, k: 0 }
    }

    /// Time of the next step (s): k dt, not a running sum.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.dt
    }

    /// The plant's state now.
    pub fn state(&self) -> &RigidBodyState {
        self.sim.state()
    }

    /// One communication step of dt with these set points: the simulator
    /// samples the controller at its start and advances the plant.
    pub fn step(&mut self, setpoints: &Setpoints) -> Sample {
        let t = self.time();
        self.sim.inputs = *setpoints;
        let (position, rates) = (self.sim.state().position, self.sim.state().rates);
        let euler = self.sim.euler_angles();
        self.sim.step(t, self.dt).expect("a step the simulator accepts");
        self.k += 1;
        Sample {
            t,
            position,
            euler,
            rates,
            output: *self.sim.control(),
        }
    }

    /// Runs until `t_end` (s) with set points as a function of time; the log
    /// has one sample per controller period, t = 0 to t_end inclusive.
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

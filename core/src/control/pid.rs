//! One discrete PID loop: derivative on the measurement, conditional-integration
//! anti-windup, output limits. The building block of every loop of paper section 4.

use serde::{Deserialize, Serialize};

/// Proportional, integral and derivative gains of one loop.
///
/// Units are those of the loop: output unit per error unit (`kp`), per error
/// unit and second (`ki`), per error unit per second (`kd`, i.e. output unit
/// times seconds per error unit). A PI loop has `kd = 0`, a PD loop `ki = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PidGains {
    /// Proportional gain K_P.
    pub kp: f64,
    /// Integral gain K_I (1/s times the unit of `kp`).
    pub ki: f64,
    /// Derivative gain K_D (s times the unit of `kp`).
    pub kd: f64,
}

impl PidGains {
    /// All three gains zero: the loop outputs 0 (clamped into its limits).
    pub const ZERO: Self = Self::new(0.0, 0.0, 0.0);

    /// A full PID.
    pub const fn new(kp: f64, ki: f64, kd: f64) -> Self {
        Self { kp, ki, kd }
    }

    /// A PI loop (`kd = 0`), e.g. the altitude-velocity loop of eq. (33).
    pub const fn pi(kp: f64, ki: f64) -> Self {
        Self::new(kp, ki, 0.0)
    }

    /// A PD loop (`ki = 0`), e.g. the horizontal velocity loop of eq. (35).
    pub const fn pd(kp: f64, kd: f64) -> Self {
        Self::new(kp, 0.0, kd)
    }
}

/// A discrete PID controller
///
/// `u = kp e + ki sum(e dt) - kd d(measurement)/dt`, clamped to `[min, max]`.
///
/// - The derivative acts on the measurement, not on the error (the `-K_d d/dt z`
///   of eqs. 32 and 34), so a step of the set point gives no derivative kick.
///   [`Pid::update`] takes the measured rate from the caller (exact when the
///   plant measures it, e.g. vz for z); [`Pid::update_differencing`] forms it as
///   the backward difference of the measurement over the sample period.
/// - The integral is stored as the integral *term* `ki sum(e dt)` (output
///   units), so retuning `ki` in flight does not make the output jump.
/// - Anti-windup by conditional integration: a sample does not integrate when
///   the output would be beyond a limit and the error pushes further that way.
///   The integral term is also bounded to `[min, max]` on its own.
/// - Non-finite inputs never poison the state: a sample whose error or rate is
///   NaN outputs the value closest to 0 within the limits and leaves the state
///   unchanged; an infinite error saturates the output without integrating.
///
/// No allocation, no global state; `Copy` so that a whole cascade can be
/// saved and restored (FMI get/set state) by value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pid {
    /// The gains; may be changed between samples.
    pub gains: PidGains,
    min: f64,
    max: f64,
    /// Integral term ki * sum(e dt), output units.
    integral: f64,
    /// Measurement of the previous sample, for the backward difference.
    previous: Option<f64>,
    /// Output of the last sample before clamping to the limits.
    unsaturated: f64,
}

impl Pid {
    /// A loop with output limits `[min, max]` (use infinities for none). The
    /// limits are ordered if given reversed; a NaN limit means unbounded.
    pub fn new(gains: PidGains, min: f64, max: f64) -> Self {
        let mut pid = Self {
            gains,
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            integral: 0.0,
            previous: None,
            unsaturated: 0.0,
        };
        pid.set_limits(min, max);
        pid
    }

    /// Changes the output limits (same rules as [`Pid::new`]) and re-bounds the integral term.
    pub fn set_limits(&mut self, min: f64, max: f64) {
        let min = if min.is_nan() { f64::NEG_INFINITY } else { min };
        let max = if max.is_nan() { f64::INFINITY } else { max };
        let (min, max) = if min <= max { (min, max) } else { (max, min) };
        self.min = min;
        self.max = max;
        self.integral = self.integral.clamp(min, max);
    }

    /// Output limits `(min, max)`.
    pub fn limits(&self) -> (f64, f64) {
        (self.min, self.max)
    }

    /// Integral term ki * sum(e dt) accumulated so far (output units).
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The last sample's output before clamping to the limits (0 after a NaN
    /// sample or a reset); may be infinite.
    pub fn unsaturated(&self) -> f64 {
        self.unsaturated
    }

    /// Forgets the integral and the previous measurement.
    pub fn reset(&mut self) {
        self.integral = 0.0;
        self.previous = None;
        self.unsaturated = 0.0;
    }

    /// One sample with the measured rate supplied by the caller:
    /// `kp (setpoint - measurement) + ki sum(e dt) - kd measured_rate`.
    /// `dt` is the sample period (s); `dt <= 0` (or NaN) does not integrate.
    pub fn update(&mut self, setpoint: f64, measurement: f64, measured_rate: f64, dt: f64) -> f64 {
        if measurement.is_finite() {
            self.previous = Some(measurement);
        }
        self.update_error(setpoint - measurement, measured_rate, dt)
    }

    /// One sample with the rate of the measurement formed as its backward
    /// difference over `dt`; 0 on the first sample after construction or
    /// [`Pid::reset`], and whenever `dt` is not positive.
    pub fn update_differencing(&mut self, setpoint: f64, measurement: f64, dt: f64) -> f64 {
        let rate = match self.previous {
            Some(previous) if dt > 0.0 => (measurement - previous) / dt,
            _ => 0.0,
        };
        let rate = if rate.is_finite() { rate } else { 0.0 };
        if measurement.is_finite() {
            self.previous = Some(measurement);
        }
        self.update_error(setpoint - measurement, rate, dt)
    }

    /// One sample from an error the caller has already formed (e.g. a yaw
    /// error wrapped to (-pi, pi]) and the measured rate. Does not touch the
    /// stored previous measurement.
    pub fn update_error(&mut self, error: f64, measured_rate: f64, dt: f64) -> f64 {
        let PidGains { kp, ki, kd } = self.gains;
        let proportional = kp * error;
        let derivative = if kd == 0.0 { 0.0 } else { -kd * measured_rate };
        let unsaturated_without_step = proportional + self.integral + derivative;
        if unsaturated_without_step.is_nan() {
            self.unsaturated = 0.0;
            return 0.0_f64.clamp(self.min, self.max);
        }
        let step = if dt > 0.0 { ki * error * dt } else { 0.0 };
        // `step * 0.0 == 0.0` is `step.is_finite()` (an infinity or a NaN
        // times zero is NaN) in two instructions rather than the bit tests
        // `is_finite` compiles to, in every loop at every sample.
        if step != 0.0 && step * 0.0 == 0.0 {
            let candidate = self.integral + step;
            let unsaturated = proportional + candidate + derivative;
            // Conditional integration: integrating while the output is pinned at
            // a limit, and the error keeps pushing it there, only stores windup
            // that later has to be unwound as overshoot.
            let winds_up = (unsaturated > self.max && step > 0.0) || (unsaturated < self.min && step < 0.0);
            if !winds_up {
                self.integral = candidate.clamp(self.min, self.max);
            }
        }
        let output = proportional + self.integral + derivative;
        if output.is_nan() {
            // inf - inf between the P and D terms: no meaningful direction.
            self.unsaturated = 0.0;
            0.0_f64.clamp(self.min, self.max)
        } else {
            self.unsaturated = output;
            output.clamp(self.min, self.max)
        }
    }
}

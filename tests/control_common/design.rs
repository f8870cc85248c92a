//! The paper's design of each attitude loop, and how far the rigid body may
//! be from it.
//!
//! Each attitude angle is checked against the paper's design of its loop
//! ([`AxisDesign`]): one axis, `J dnu/dt = tau`, `d(angle)/dt = nu`, under its
//! PID sampled every `dt`. The rigid body differs from that design only by the
//! couplings the design leaves out ([`Axis::couplings`]), and those are bounded
//! from the logged state ([`coupling_bound`]); so each angle must stay within
//! that bound of its design response, at every instant of a flight.

use hexacopter::control::{Gains, PidGains};
use hexacopter::model::{Airframe, ROTOR_COUNT};

use super::Sample;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Round-off of the angles themselves (rad): the Euler extraction from the
/// quaternion and its renormalization after every RK4 step are a few ulp of
/// angles below pi (~1e-15 rad), and the RK4 error of the attitude with body
/// rates below 1 rad/s is (|nu| h)^5 / 120 ~ 1e-17 per 1 ms step. 1e-12 keeps
/// a 1000x margin and is below any physical coupling (the smallest one in the
/// paper's runs, into pitch during the roll step of 4.1, is ~2e-11 rad).
pub const ANGLE_ROUND_OFF: f64 = 1e-12;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Axis {
    Roll,
    Pitch,
    Yaw,
}

impl Axis {
    pub fn index(self) -> usize {
        self as usize
    }

    pub fn angle(self, s: &Sample) -> f64 {
        match self {
            Axis::Roll => s.euler.roll,
            Axis::Pitch => s.euler.pitch,
            Axis::Yaw => s.euler.yaw,
        }
    }

    pub fn reference(self, s: &Sample) -> f64 {
        let r = s.output.attitude_ref;
        match self {
            Axis::Roll => r.roll,
            Axis::Pitch => r.pitch,
            Axis::Yaw => r.yaw,
        }
    }

    pub fn gains(self, g: &Gains) -> PidGains {
        match self {
            Axis::Roll => g.roll,
            Axis::Pitch => g.pitch,
            Axis::Yaw => g.yaw,
        }
    }

    /// What the one-axis design leaves out, at one sample (conventions.md):
    /// - `w`, the kinematic coupling: the ZYX Euler rate minus the body rate
    ///   of this axis (roll rate = p + (q sin roll + r cos roll) tan pitch,
    ///   pitch rate = q cos roll - r sin roll, yaw rate = (q sin roll + r cos
    ///   roll) / cos pitch), in rad/s;
    /// - `d`, the torque coupling of `J dnu/dt = tau - nu x (J nu) - nu x h`,
    ///   `h = J_r (sum_i s_i w_i) e3`, spins s = (+, -, +, -, +, -): this
    ///   axis' component of `-nu x (J nu) - nu x h`, in N m.
    pub fn couplings(self, s: &Sample, airframe: &Airframe) -> (f64, f64) {
        let (sr, cr) = s.euler.roll.sin_cos();
        let (sp, cp) = s.euler.pitch.sin_cos();
        let (p, q, r) = (s.rates.x, s.rates.y, s.rates.z);
        let [jxx, jyy, jzz] = airframe.inertia;
        let spins = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
        let w = s.output.rotor_speeds;
        let h: f64 = airframe.rotor_inertia * (0..ROTOR_COUNT).map(|i| spins[i] * w[i]).sum::<f64>();
        match self {
            Axis::Roll => ((q * sr + r * cr) * sp / cp, q * r * (jyy - jzz) - q * h),
            Axis::Pitch => (q * (cr - 1.0) - r * sr, p * r * (jzz - jxx) + p * h),
            Axis::Yaw => ((q * sr + r * cr) / cp - r, p * q * (jxx - jyy)),
        }
    }
}

/// The paper's design of one attitude loop, written here from the textbook
/// and not from src/control: `J dnu/dt = tau`, `d(angle)/dt = nu`, with the
/// PID of eq. (32) (derivative on the measured rate) sampled every `dt` and
/// held: `I_k = I_(k-1) + Ki e_k dt`, `tau_k = Kp e_k + I_k - Kd nu_k`. The
/// torque is constant between samples, so the plant step is exact.
#[derive(Debug, Clone, Copy)]
pub struct AxisDesign {
    pub j: f64,
    pub gains: PidGains,
    pub dt: f64,
}

impl AxisDesign {
    pub fn new(axis: Axis, airframe: &Airframe, gains: &Gains, dt: f64) -> Self {
        Self {
            j: airframe.inertia[axis.index()],
            gains: axis.gains(gains),
            dt,
        }
    }

    /// The angle at each of `n` samples (before that sample's command) for
    /// the references `reference(k)`, from angle0 and rate0 with no integral.
    pub fn run(&self, n: usize, reference: impl Fn(usize) -> f64, angle0: f64, rate0: f64) -> Vec<f64> {
        let PidGains { kp, ki, kd } = self.gains;
        let (j, dt) = (self.j, self.dt);
        let (mut angle, mut rate, mut integral) = (angle0, rate0, 0.0);
        (0..n)
            .map(|k| {
                let now = angle;
                let e = reference(k) - angle;
                integral += ki * e * dt;
                let tau = kp * e + integral - kd * rate;
                angle += rate * dt + tau * dt * dt / (2.0 * j);
                rate += tau * dt / j;
                now
            })
            .collect()
    }

    /// The design's response h[m] to a unit reference at one sample: the angle
    /// for any references r_k is sum_k h[n - k] r_k, so references bounded by R
    /// keep it within R sum_m |h[m]|.
    pub fn reference_response(&self, n: usize) -> Vec<f64> {
        self.run(n, |k| if k == 0 { 1.0 } else { 0.0 }, 0.0, 0.0)
    }
}

/// Largest |f(k)| over the samples with t in [from, to].
pub fn max_between(log: &[Sample], from: f64, to: f64, f: impl Fn(usize) -> f64) -> f64 {
    (0..log.len())
        .filter(|&k| log[k].t >= from - 1e-9 && log[k].t <= to + 1e-9)
        .map(|k| f(k).abs())
        .fold(0.0, f64::max)
}

/// A bound, at every `stride`-th sample n, on how far the rigid body's angle
/// can be from the design's: the superposition of the design loop's responses
/// to what it leaves out, each bounded by the triangle inequality.
///
/// Over the sample interval [t_k, t_(k+1)) the body obeys the design's
/// equations plus: `d(angle)/dt = nu + w`, `J dnu/dt = tau + d`, and a torque
/// `tau_k = PID - Kd w_k + a_k`, since the PID's derivative acts on the Euler
/// rate (`nu_k + w_k`) and the rotors deliver the allocated torque (`a_k`
/// = allocated - asked, zero unless a rotor limit binds). The loop being
/// linear, the difference at t_n is exactly the sum over k < n of the design's
/// responses, m = n - k - 1 samples later, to the state changes these cause
/// at t_(k+1): with `g_a[m]`, `g_r[m]` the design's angle after a unit angle
/// or unit rate at a sample and none else,
/// - w_k held (D term and drift): `w_k (dt g_a - Kd dt/J (g_r + dt/2 g_a))`,
/// - a_k and d_k held: `(a_k + d_k) dt/J (g_r + dt/2 g_a)`,
/// - w and d varying within the interval, by at most |w_(k+1) - w_k| and
///   |d_(k+1) - d_k| (monotone over 1 to 5 ms): at most `|dw| dt |g_a|` and
///   `|dd| dt/J (|g_r| + dt/2 |g_a|)`.
///
/// The bound is the sum of their magnitudes. It takes no fitted constant: it
/// follows from the logged state and the design loop alone.
pub fn coupling_bound(
    design: &AxisDesign,
    axis: Axis,
    airframe: &Airframe,
    log: &[Sample],
    stride: usize,
) -> Vec<(usize, f64)> {
    let n = log.len();
    let (dt, j, kd) = (design.dt, design.j, design.gains.kd);
    let g_a = design.run(n, |_| 0.0, 1.0, 0.0);
    let g_r = design.run(n, |_| 0.0, 0.0, 1.0);
    let held_w: Vec<f64> = (0..n)
        .map(|m| (dt * g_a[m] - kd * dt / j * (g_r[m] + 0.5 * dt * g_a[m])).abs())
        .collect();
    let held_d: Vec<f64> = (0..n)
        .map(|m| (dt / j * (g_r[m] + 0.5 * dt * g_a[m])).abs())
        .collect();
    let varying_w: Vec<f64> = g_a.iter().map(|g| dt * g.abs()).collect();
    let varying_d: Vec<f64> = (0..n)
        .map(|m| dt / j * (g_r[m].abs() + 0.5 * dt * g_a[m].abs()))
        .collect();
    let k_axis = axis.index();
    let inputs: Vec<(f64, f64, f64)> = log
        .iter()
        .map(|s| {
            let (w, d) = axis.couplings(s, airframe);
            let a = s.output.allocated.torque[k_axis] - s.output.wrench.torque[k_axis];
            (w, d, a)
        })
        .collect();
    // Per interval k: |w_k|, |a_k + d_k|, |w_(k+1) - w_k|, |d_(k+1) - d_k|.
    let per_interval: Vec<[f64; 4]> = (0..n.saturating_sub(1))
        .map(|k| {
            let ((w0, d0, a0), (w1, d1, _)) = (inputs[k], inputs[k + 1]);
            [w0.abs(), (a0 + d0).abs(), (w1 - w0).abs(), (d1 - d0).abs()]
        })
        .collect();
    (0..n)
        .step_by(stride)
        .map(|sample| {
            let bound = (0..sample)
                .map(|k| {
                    let m = sample - k - 1;
                    let [w, ad, dw, dd] = per_interval[k];
                    held_w[m] * w + held_d[m] * ad + varying_w[m] * dw + varying_d[m] * dd
                })
                .sum::<f64>();
            (sample, bound)
        })
        .collect()
}

/// Checks one axis against its design over the whole log: at every 10 ms,
/// |angle - design| <= coupling bound + round-off. Returns the design response
/// and the bounds, for the caller's own windows.
pub fn check_axis_against_design(
    name: &str,
    axis: Axis,
    airframe: &Airframe,
    gains: &Gains,
    dt: f64,
    log: &[Sample],
) -> (Vec<f64>, Vec<(usize, f64)>) {
    let design = AxisDesign::new(axis, airframe, gains, dt);
    let response = design.run(log.len(), |k| axis.reference(&log[k]), 0.0, 0.0);
    let stride = ((0.01 / dt).round() as usize).max(1);
    let bounds = coupling_bound(&design, axis, airframe, log, stride);
    let (mut worst_ratio, mut worst_at) = (0.0_f64, 0.0);
    for &(k, bound) in &bounds {
        let deviation = (axis.angle(&log[k]) - response[k]).abs();
        assert!(
            deviation <= bound + ANGLE_ROUND_OFF,
            "{name}, t = {}: {} deg from the design ({} deg), bound {:e} rad",
            log[k].t,
            deviation / DEG,
            response[k] / DEG,
            bound
        );
        if deviation / (bound + ANGLE_ROUND_OFF) > worst_ratio {
            (worst_ratio, worst_at) = (deviation / (bound + ANGLE_ROUND_OFF), log[k].t);
        }
    }
    let largest_bound = bounds.iter().map(|b| b.1).fold(0.0, f64::max);
    println!(
        "  {name}: within its design everywhere; largest coupling bound {:.4} deg; \
         deviation at most {:.1} % of bound + round-off (t = {worst_at:.3} s)",
        largest_bound / DEG,
        100.0 * worst_ratio
    );
    (response, bounds)
}

/// Largest bound over the samples with t in [from, to].
pub fn bound_between(log: &[Sample], bounds: &[(usize, f64)], from: f64, to: f64) -> f64 {
    bounds
        .iter()
        .filter(|(k, _)| log[*k].t >= from - 1e-9 && log[*k].t <= to + 1e-9)
        .map(|b| b.1)
        .fold(0.0, f64::max)
}

//! Dryden turbulence after MIL-F-8785C, low altitude (10 to 1000 ft), as
//! exactly discretized shaping filters of white noise.
//!
//! With h the altitude in feet and W20 the wind speed at 20 ft (6 m):
//! - intensities `sigma_w = 0.1 W20`, `sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4`;
//! - length scales `L_w = h`, `L_u = L_v = h / (0.177 + 0.000823 h)^1.2` (ft);
//! - filters, with `tau = L / V` for an airspeed V through the frozen field:
//!   `H_u = sigma_u sqrt(2 tau) / (1 + tau s)`,
//!   `H_v = sigma_v sqrt(tau) (1 + sqrt(3) tau s) / (1 + tau s)^2` (and `H_w`
//!   alike), driven by unit white noise, so that each component's variance is
//!   exactly sigma^2.
//!
//! Each filter is stepped with its exact discrete form (transition matrix and
//! noise covariance over the sample period), so the statistics do not depend
//! on the period. The filter states are kept normalized (unit intensity), so
//! that a change of altitude rescales the output without a jump of the state.

use serde::{Deserialize, Serialize};

use crate::math;
use crate::model::noise::GaussianNoise;

const FEET: f64 = 0.3048;

/// Intensities (m/s) and length scales (m) of the three components at an
/// altitude (m), for a wind of `w20` (m/s) at 6 m. The altitude is taken
/// within the model's range, 10 to 1000 ft.
pub fn scales(altitude: f64, w20: f64) -> ([f64; 3], [f64; 3]) {
    let h = (altitude / FEET).clamp(10.0, 1000.0);
    let base = 0.177 + 0.000823 * h;
    let sigma_w = 0.1 * w20;
    let sigma_uv = sigma_w / math::powf(base, 0.4);
    let l_uv = h / math::powf(base, 1.2) * FEET;
    ([sigma_uv, sigma_uv, sigma_w], [l_uv, l_uv, h * FEET])
}

/// The filters' normalized states and their noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Dryden {
    /// Longitudinal filter state (unit variance).
    u: f64,
    /// Lateral and vertical filter states (two each, unit input intensity).
    v: [f64; 2],
    w: [f64; 2],
    noise: GaussianNoise,
}

/// Exact discrete step of the second-order filter x1' = (n - x1) / tau,
/// x2' = (x1 - x2) / tau over `dt`: transition, then the Cholesky factor of
/// the noise covariance.
fn second_order(tau: f64, dt: f64) -> ([[f64; 2]; 2], [f64; 3]) {
    let a = dt / tau;
    let e = math::exp(-a);
    let phi = [[e, 0.0], [a * e, e]];
    let r = 2.0 / tau;
    let rd = r * dt;
    let e2 = math::exp(-rd);
    let i0 = -math::exp_m1(-rd) / r;
    let i1 = (1.0 - e2 * (1.0 + rd)) / (r * r);
    let i2 = (2.0 - e2 * (rd * rd + 2.0 * rd + 2.0)) / (r * r * r);
    let (q11, q12, q22) = (i0 / tau.powi(2), i1 / tau.powi(3), i2 / tau.powi(4));
    let l11 = q11.sqrt();
    let l21 = if l11 > 0.0 { q12 / l11 } else { 0.0 };
    let l22 = (q22 - l21 * l21).max(0.0).sqrt();
    (phi, [l11, l21, l22])
}

/// Output of a second-order filter state of unit input intensity, with
/// time constant `tau`: `sqrt(tau) (sqrt(3) x1 + (1 - sqrt(3)) x2)`, of unit
/// variance in the stationary state.
fn second_order_output(x: &[f64; 2], tau: f64) -> f64 {
    let s3 = 3f64.sqrt();
    tau.sqrt() * (s3 * x[0] + (1.0 - s3) * x[1])
}

impl Dryden {
    /// Filters in their stationary state for time constants `tau` (s), drawn
    /// from `seed`.
    pub fn new(seed: u64, tau: [f64; 3]) -> Self {
        let mut noise = GaussianNoise::new(seed);
        let (n0, n1) = noise.normal_pair();
        let (n2, n3) = noise.normal_pair();
        let (n4, _) = noise.normal_pair();
        // Stationary covariance of the second-order state: [[1, 1/2], [1/2, 1/2]] / (2 tau).
        let stationary = |tau: f64, a: f64, b: f64| {
            let s = (1.0 / (2.0 * tau)).sqrt();
            [s * a, s * (0.5 * a + 0.5 * b)]
        };
        Self {
            u: n0,
            v: stationary(tau[1], n1, n2),
            w: stationary(tau[2], n3, n4),
            noise,
        }
    }

    /// One sample period `dt` (s) later, with time constants `tau` (s).
    pub fn step(&mut self, tau: [f64; 3], dt: f64) {
        let e = math::exp(-dt / tau[0]);
        let (n0, n1) = self.noise.normal_pair();
        let (n2, n3) = self.noise.normal_pair();
        let (n4, _) = self.noise.normal_pair();
        self.u = e * self.u + (1.0 - e * e).max(0.0).sqrt() * n0;
        for (x, tau, (a, b)) in [(&mut self.v, tau[1], (n1, n2)), (&mut self.w, tau[2], (n3, n4))] {
            let (phi, l) = second_order(tau, dt);
            let next = [
                phi[0][0] * x[0] + l[0] * a,
                phi[1][0] * x[0] + phi[1][1] * x[1] + l[1] * a + l[2] * b,
            ];
            *x = next;
        }
    }

    /// The gusts (u, v, w) (m/s) for intensities `sigma` and time constants `tau`.
    pub fn velocity(&self, sigma: [f64; 3], tau: [f64; 3]) -> [f64; 3] {
        [
            sigma[0] * self.u,
            sigma[1] * second_order_output(&self.v, tau[1]),
            sigma[2] * second_order_output(&self.w, tau[2]),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mil_spec_scales_at_50_ft() {
        // h = 50 ft: base = 0.21815; sigma_u / sigma_w = 1 / base^0.4 = 1.838;
        // L_u = 50 / base^1.2 = 311.1 ft; L_w = 50 ft.
        let (sigma, length) = scales(50.0 * FEET, 15.0);
        assert!((sigma[2] - 1.5).abs() < 1e-12);
        assert!((sigma[0] / sigma[2] - 0.21815f64.powf(-0.4)).abs() < 1e-12);
        assert!((length[0] / FEET - 50.0 / 0.21815f64.powf(1.2)).abs() < 1e-9);
        assert!((length[2] / FEET - 50.0).abs() < 1e-12);
    }

    #[test]
    fn each_component_has_the_intensity_it_is_given() {
        // Stationary from the start: the sample variance over 2e5 samples
        // (correlated over tau / dt = 100 samples: ~2000 independent ones,
        // relative standard error of the variance ~ sqrt(2 / 2000) = 3 %).
        let (tau, dt) = ([1.0, 1.0, 1.0], 0.01);
        let mut d = Dryden::new(3, tau);
        let n = 200_000;
        let mut sums = [0.0; 3];
        for _ in 0..n {
            d.step(tau, dt);
            let v = d.velocity([1.0; 3], tau);
            for k in 0..3 {
                sums[k] += v[k] * v[k];
            }
        }
        for (k, s) in sums.iter().enumerate() {
            let variance = s / n as f64;
            assert!(
                (variance - 1.0).abs() < 0.15,
                "component {k}: variance {variance}"
            );
        }
    }

    #[test]
    fn the_longitudinal_autocorrelation_is_the_filters() {
        // A first-order process sampled every dt has lag-one correlation
        // e^(-dt / tau) exactly.
        let (tau, dt) = ([0.5, 1.0, 1.0], 0.05);
        let mut d = Dryden::new(9, tau);
        let (mut prev, mut num, mut den) = (d.velocity([1.0; 3], tau)[0], 0.0, 0.0);
        for _ in 0..200_000 {
            d.step(tau, dt);
            let u = d.velocity([1.0; 3], tau)[0];
            num += u * prev;
            den += prev * prev;
            prev = u;
        }
        let rho = num / den;
        assert!(
            (rho - (-dt / tau[0]).exp()).abs() < 0.01,
            "lag-one correlation {rho}"
        );
    }
}

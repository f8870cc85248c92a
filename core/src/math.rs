//! The elementary functions of the model, the controller, the IMU and the
//! wind, from the pure-Rust `libm` crate instead of the platform's C library.
//!
//! Rust's `f64::sin`, `atan2`, `exp` and the like call the C library of the
//! target (glibc, and even glibc picks an FMA variant on CPUs that have FMA;
//! MinGW's on Windows; Apple's on macOS), whose results differ in the last bit
//! now and then. A flight feeds those bits back through its controller, so
//! the same FMU flew the same scenario to slightly different trajectories on
//! each platform (positions 1e-13 m apart on win64). These functions compute
//! the same bits on every platform: the crate is plain Rust, and Rust never
//! contracts or reorders floating-point arithmetic. Square roots need no such
//! care: `f64::sqrt` is correctly rounded everywhere.
//!
//! Measured against glibc's, per 1 ms step: docs/platforms.md.

use nalgebra::RealField;
use num_dual::{Dual64, DualNum};

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// The angle of (x, y) in (-pi, pi] (rad).
///
/// For x > 0 and |y / x| < 2^60, libm's `atan2` is `atan(y / x)` (its
/// `atan(|y / x|)` with the sign of y, and `atan` is odd bit for bit), after
/// some 80 instructions of tests for the special cases; that case, the
/// Euler angles' of every attitude within 90 deg of level, goes straight to
/// `atan`, the same bits. Every other argument takes libm's `atan2`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    const RATIO_MAX: f64 = 1152921504606846976.0; // 2^60
    let ratio = y / x;
    if x > 0.0 && ratio.abs() < RATIO_MAX {
        libm::atan(ratio)
    } else {
        libm::atan2(y, x)
    }
}

/// arcsin x (rad).
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// arctan x (rad).
#[inline]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

/// sqrt(x^2 + y^2) without undue overflow or underflow.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// e^x.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// e^x - 1, accurate near x = 0.
#[inline]
pub fn exp_m1(x: f64) -> f64 {
    libm::expm1(x)
}

/// The natural logarithm of x.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// x^y.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// The inverse trigonometric functions of the Euler angles, for each scalar
/// they are evaluated in: `f64`, and the dual numbers of the Jacobians, whose
/// value is then the `f64` function's (the same bits) and whose tangent is
/// num-dual's.
pub trait InverseTrig: RealField + Copy {
    /// The angle of (x, y) (rad).
    fn atan2_of(y: Self, x: Self) -> Self;
    /// arcsin (rad).
    fn asin_of(self) -> Self;
    /// arctan (rad).
    fn atan_of(self) -> Self;
}

impl InverseTrig for f64 {
    fn atan2_of(y: f64, x: f64) -> f64 {
        atan2(y, x)
    }
    fn asin_of(self) -> f64 {
        asin(self)
    }
    fn atan_of(self) -> f64 {
        atan(self)
    }
}

impl InverseTrig for Dual64 {
    fn atan2_of(y: Dual64, x: Dual64) -> Dual64 {
        Dual64::new(atan2(y.re, x.re), RealField::atan2(y, x).eps)
    }
    fn asin_of(self) -> Dual64 {
        Dual64::new(asin(self.re), DualNum::asin(&self).eps)
    }
    fn atan_of(self) -> Dual64 {
        Dual64::new(atan(self.re), DualNum::atan(&self).eps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The distance of `a` from `b` in units in the last place of `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (b.abs().max(f64::MIN_POSITIVE) * f64::EPSILON)
    }

    #[test]
    fn each_function_is_the_c_librarys_within_an_ulp() {
        // Both are within an ulp of the exact value, so of each other within two.
        for k in -200..=200 {
            let x = k as f64 * 0.0157;
            let y = 0.5 - k as f64 * 0.0031;
            let (s, c) = sin_cos(x);
            let pairs = [
                (s, x.sin()),
                (c, x.cos()),
                (cos(x), x.cos()),
                (atan2(y, x), y.atan2(x)),
                (atan(x), x.atan()),
                (hypot(x, y), x.hypot(y)),
                (exp(x), x.exp()),
                (exp_m1(x), x.exp_m1()),
                (powf(x.abs() + 0.1, y), (x.abs() + 0.1).powf(y)),
            ];
            for (ours, theirs) in pairs {
                assert!(
                    ulps(ours, theirs) <= 2.0,
                    "x = {x}, y = {y}: {ours} against {theirs}"
                );
            }
            if x.abs() <= 1.0 {
                assert!(ulps(asin(x), x.asin()) <= 2.0);
            }
            if x > 0.0 {
                assert!(ulps(ln(x), x.ln()) <= 2.0);
            }
        }
    }

    #[test]
    fn atan2_is_libms_bit_for_bit() {
        let values = [
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            1e-20,
            0.3,
            -0.7,
            1.0,
            -1.0,
            2.5,
            1e18,
            1e20,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
            5e-324,
        ];
        for &y in &values {
            for &x in &values {
                let (ours, libm) = (atan2(y, x), libm::atan2(y, x));
                assert!(
                    ours.to_bits() == libm.to_bits() || (ours.is_nan() && libm.is_nan()),
                    "atan2({y}, {x})"
                );
            }
        }
        for k in 0..20_000 {
            let (y, x) = (
                (k as f64 * 0.618_034).sin() * 3.0,
                (k as f64 * 0.414_214).cos() * 2.0,
            );
            assert_eq!(
                atan2(y, x).to_bits(),
                libm::atan2(y, x).to_bits(),
                "atan2({y}, {x})"
            );
        }
    }

    #[test]
    fn a_dual_number_has_the_f64_value_and_the_derivative_as_tangent() {
        for x in [-0.9, -0.3, 0.0, 0.4, 0.8] {
            let d = Dual64::new(x, 1.0);
            let asin_d = d.asin_of();
            assert_eq!(asin_d.re, asin(x));
            assert!((asin_d.eps - 1.0 / (1.0 - x * x).sqrt()).abs() < 1e-15 / (1.0 - x * x));
            let atan_d = d.atan_of();
            assert_eq!(atan_d.re, atan(x));
            assert!((atan_d.eps - 1.0 / (1.0 + x * x)).abs() < 1e-15);
            // d/dy atan2(y, c) = c / (c^2 + y^2), d/dx atan2(c, x) = -c / (x^2 + c^2).
            let c = 0.7;
            let by_y = Dual64::atan2_of(d, Dual64::from(c));
            assert_eq!(by_y.re, atan2(x, c));
            assert!((by_y.eps - c / (c * c + x * x)).abs() < 1e-15);
            let by_x = Dual64::atan2_of(Dual64::from(c), d);
            assert_eq!(by_x.re, atan2(c, x));
            // num-dual's tangent of atan2 is that of atan(y / x): not finite
            // at x = 0, which model/euler.rs's atan2 steers around.
            if x != 0.0 {
                assert!((by_x.eps + c / (x * x + c * c)).abs() < 1e-15);
            }
        }
    }
}

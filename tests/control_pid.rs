//! The PID building block: terms, derivative on measurement, anti-windup,
//! limits, reset, robustness to non-finite inputs.

use approx::assert_relative_eq;
use hexacopter::control::{Pid, PidGains};

const DT: f64 = 0.01;

#[test]
fn proportional_only_is_kp_times_error_within_limits() {
    let mut pid = Pid::new(PidGains::new(2.0, 0.0, 0.0), -5.0, 5.0);
    assert_eq!(pid.update(1.0, 0.25, 0.0, DT), 1.5);
    assert_eq!(pid.update(10.0, 0.0, 0.0, DT), 5.0);
    assert_eq!(pid.update(-10.0, 0.0, 0.0, DT), -5.0);
}

#[test]
fn integral_accumulates_ki_error_dt() {
    let mut pid = Pid::new(PidGains::pi(0.0, 0.5), f64::NEG_INFINITY, f64::INFINITY);
    let mut out = 0.0;
    for _ in 0..100 {
        out = pid.update(1.0, 0.0, 0.0, DT);
    }
    // 100 samples of e = 1 over 0.01 s: integral 1 s, times ki = 0.5.
    assert_relative_eq!(out, 0.5, max_relative = 1e-12);
    assert_relative_eq!(pid.integral(), 0.5, max_relative = 1e-12);
}

#[test]
fn derivative_acts_on_the_measured_rate_so_set_point_steps_do_not_kick() {
    let mut pid = Pid::new(PidGains::pd(1.0, 3.0), f64::NEG_INFINITY, f64::INFINITY);
    assert_eq!(pid.update(0.0, 0.0, 0.5, DT), -1.5);
    // A set point step changes the output by kp * step only.
    assert_eq!(pid.update(2.0, 0.0, 0.5, DT), 2.0 - 1.5);
}

#[test]
fn differencing_starts_at_zero_then_takes_the_backward_difference() {
    let mut pid = Pid::new(PidGains::pd(0.0, 2.0), f64::NEG_INFINITY, f64::INFINITY);
    assert_eq!(pid.update_differencing(0.0, 1.0, DT), 0.0);
    // Rate (1.1 - 1.0) / 0.01 = 10 -> -kd * 10.
    assert_relative_eq!(pid.update_differencing(0.0, 1.1, DT), -20.0, max_relative = 1e-9);
    pid.reset();
    assert_eq!(pid.update_differencing(0.0, 5.0, DT), 0.0);
}

#[test]
fn conditional_integration_stops_windup_while_saturated() {
    let mut pid = Pid::new(PidGains::new(1.0, 1.0, 0.0), -1.0, 1.0);
    for _ in 0..1000 {
        assert_eq!(pid.update(10.0, 0.0, 0.0, DT), 1.0);
    }
    // 10 s of a large error pinned at the limit has not stored anything ...
    assert_eq!(pid.integral(), 0.0);
    // ... so the output follows an error reversal at once.
    assert_relative_eq!(pid.update(0.0, 0.5, 0.0, DT), -0.5 - 0.005, max_relative = 1e-12);
}

#[test]
fn integral_is_bounded_by_the_output_limits() {
    let mut pid = Pid::new(PidGains::pi(0.0, 1.0), -1.0, 2.0);
    for _ in 0..10_000 {
        pid.update(1.0, 0.0, 0.0, DT);
    }
    assert!(
        pid.integral() <= 2.0 && pid.integral() > 1.9,
        "{}",
        pid.integral()
    );
    for _ in 0..10_000 {
        pid.update(-1.0, 0.0, 0.0, DT);
    }
    assert!(
        pid.integral() >= -1.0 && pid.integral() < -0.9,
        "{}",
        pid.integral()
    );
}

#[test]
fn integrates_when_the_error_pulls_out_of_saturation() {
    // Output pinned at the upper limit by a large derivative term, error negative:
    // integrating moves away from the limit, so it is allowed.
    let mut pid = Pid::new(PidGains::new(0.0, 1.0, 1.0), -1.0, 1.0);
    pid.update(-1.0, 0.0, -100.0, DT);
    assert_relative_eq!(pid.integral(), -0.01, max_relative = 1e-12);
}

#[test]
fn reset_forgets_integral_and_history() {
    let mut pid = Pid::new(PidGains::new(1.0, 1.0, 1.0), -10.0, 10.0);
    for k in 0..10 {
        pid.update_differencing(1.0, k as f64 * 0.01, DT);
    }
    assert!(pid.integral() != 0.0);
    pid.reset();
    assert_eq!(pid.integral(), 0.0);
    // P -3, a fresh integral step -0.03, and no derivative on the first sample.
    assert_relative_eq!(pid.update_differencing(0.0, 3.0, DT), -3.03, max_relative = 1e-12);
}

#[test]
fn non_positive_sample_period_does_not_integrate_or_differentiate() {
    let mut pid = Pid::new(PidGains::new(1.0, 1.0, 1.0), -10.0, 10.0);
    pid.update_differencing(1.0, 0.0, DT);
    let integral = pid.integral();
    assert_eq!(pid.update_differencing(1.0, 0.5, 0.0), 0.5 + integral);
    assert_eq!(pid.update(1.0, 0.5, 0.0, -1.0), 0.5 + integral);
    assert_eq!(pid.update(1.0, 0.5, 0.0, f64::NAN), 0.5 + integral);
    assert_eq!(pid.integral(), integral);
}

#[test]
fn nan_inputs_give_the_value_nearest_zero_and_keep_the_state() {
    let mut pid = Pid::new(PidGains::new(1.0, 1.0, 1.0), -2.0, 2.0);
    pid.update(1.0, 0.0, 0.0, DT);
    let integral = pid.integral();
    assert_eq!(pid.update(f64::NAN, 0.0, 0.0, DT), 0.0);
    assert_eq!(pid.update(0.0, f64::NAN, 0.0, DT), 0.0);
    assert_eq!(pid.update(0.0, 0.0, f64::NAN, DT), 0.0);
    assert_eq!(pid.integral(), integral);
    let mut above = Pid::new(PidGains::new(1.0, 0.0, 0.0), 1.0, 2.0);
    assert_eq!(above.update(f64::NAN, 0.0, 0.0, DT), 1.0);
}

#[test]
fn infinite_error_saturates_without_poisoning_the_integral() {
    let mut pid = Pid::new(PidGains::new(1.0, 1.0, 0.0), -3.0, 3.0);
    assert_eq!(pid.update(f64::INFINITY, 0.0, 0.0, DT), 3.0);
    assert_eq!(pid.update(f64::NEG_INFINITY, 0.0, 0.0, DT), -3.0);
    assert_eq!(pid.integral(), 0.0);
    assert_eq!(pid.update(1.0, 0.0, 0.0, DT), 1.0 + 0.01);
}

#[test]
fn limits_are_ordered_and_nan_means_unbounded() {
    let pid = Pid::new(PidGains::ZERO, 4.0, -4.0);
    assert_eq!(pid.limits(), (-4.0, 4.0));
    let mut open = Pid::new(PidGains::new(1.0, 0.0, 0.0), f64::NAN, f64::NAN);
    assert_eq!(open.limits(), (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!(open.update(1e300, 0.0, 0.0, DT), 1e300);
}

#[test]
fn retuning_ki_does_not_make_the_output_jump() {
    let mut pid = Pid::new(PidGains::pi(1.0, 2.0), -10.0, 10.0);
    for _ in 0..50 {
        pid.update(1.0, 0.0, 0.0, DT);
    }
    let before = pid.update(0.0, 0.0, 0.0, DT);
    pid.gains.ki = 20.0;
    assert_eq!(pid.update(0.0, 0.0, 0.0, DT), before);
}

#[test]
fn zero_gains_output_zero() {
    let mut pid = Pid::new(PidGains::ZERO, -1.0, 1.0);
    for k in 0..100 {
        assert_eq!(pid.update_differencing(5.0, k as f64, DT), 0.0);
    }
}

#[test]
fn pi_and_pd_constructors() {
    assert_eq!(PidGains::pi(1.0, 2.0), PidGains::new(1.0, 2.0, 0.0));
    assert_eq!(PidGains::pd(1.0, 3.0), PidGains::new(1.0, 0.0, 3.0));
}

#[test]
fn unsaturated_output_is_reported() {
    let mut pid = Pid::new(PidGains::new(2.0, 0.0, 0.0), -1.0, 1.0);
    assert_eq!(pid.update(3.0, 0.0, 0.0, DT), 1.0);
    assert_eq!(pid.unsaturated(), 6.0);
    pid.reset();
    assert_eq!(pid.unsaturated(), 0.0);
}

//! The paper's two closed-loop simulations (sections 4.1 and 4.2) through the
//! model's plant (airframe Table 3, g = 9.98), with the project's acceptance
//! criteria. Run with `-- --nocapture` to see the measured numbers.

mod control_common;

use control_common::{after, max_over, nearest, ClosedLoop, Sample};
use hexacopter::control::{ControlMode, Gains, Limits, Setpoints, DEFAULT_SAMPLE_PERIOD};
use hexacopter::model::Airframe;
use nalgebra::Vector3;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Table 1: roll -10 deg at 10 s, pitch 10 deg at 20 s, yaw 45 deg at 30 s, z 8 m from 0 s.
fn scenario_41_setpoints(t: f64) -> Setpoints {
    Setpoints {
        roll: if after(t, 10.0) { -10.0 * DEG } else { 0.0 },
        pitch: if after(t, 20.0) { 10.0 * DEG } else { 0.0 },
        yaw: if after(t, 30.0) { 45.0 * DEG } else { 0.0 },
        z: 8.0,
        ..Setpoints::default()
    }
}

/// Table 4: (x, y, z) = (10, 5, 5) m from 0 s, yaw 0.
fn scenario_42_setpoints(_t: f64) -> Setpoints {
    Setpoints {
        x: 10.0,
        y: 5.0,
        z: 5.0,
        ..Setpoints::default()
    }
}

fn run_41(dt: f64) -> Vec<Sample> {
    ClosedLoop::new(Gains::paper_table2(), ControlMode::Attitude, dt).run(60.0, scenario_41_setpoints)
}

/// Overshoot beyond `to` of a step from `from` to `to`, as a fraction of the
/// step, over the samples in [t_step, t_end].
fn overshoot(
    log: &[Sample],
    t_step: f64,
    t_end: f64,
    from: f64,
    to: f64,
    angle: impl Fn(&Sample) -> f64,
) -> f64 {
    let direction = (to - from).signum();
    log.iter()
        .filter(|s| s.t >= t_step && s.t <= t_end)
        .map(|s| (angle(s) - to) * direction)
        .fold(0.0, f64::max)
        / (to - from).abs()
}

/// Checks scenario 4.1 at sample period `dt` and prints the numbers.
fn check_41(dt: f64) {
    let log = run_41(dt);
    let z_error = |s: &Sample| s.position.z - 8.0;
    let z_10 = max_over(&log, 10.0, 60.0, z_error);
    let z_20 = max_over(&log, 20.0, 60.0, z_error);
    println!("4.1, dt = {dt} s: max |z - 8| for t >= 10 s: {z_10:.4} m, for t >= 20 s: {z_20:.4} m");
    assert!(z_10 < 0.25, "z error after 10 s: {z_10} m");
    assert!(z_20 < 0.05, "z error after 20 s: {z_20} m");

    type Angle = fn(&Sample) -> f64;
    let steps: [(&str, Angle, f64, f64, f64); 3] = [
        ("roll", |s| s.euler.roll, 10.0, 20.0, -10.0 * DEG),
        ("pitch", |s| s.euler.pitch, 20.0, 30.0, 10.0 * DEG),
        ("yaw", |s| s.euler.yaw, 30.0, 60.0, 45.0 * DEG),
    ];
    for (name, angle, t_step, t_next, target) in steps {
        let over = overshoot(&log, t_step, t_next, 0.0, target, angle);
        let error = |from: f64, to: f64| max_over(&log, from, to, |s| angle(s) - target) / DEG;
        let (e_8_10, e_10, e_45) = (
            error(t_step + 8.0, t_step + 10.0),
            error(t_step + 10.0, t_next.min(45.0).max(t_step + 10.0)),
            error(45.0, 60.0),
        );
        println!(
            "  {name}: overshoot {:.1} %, max error over [+8, +10] s {e_8_10:.3} deg, \
             from +10 s {e_10:.3} deg, for t >= 45 s {e_45:.3} deg",
            100.0 * over
        );
        assert!(over < 0.35, "{name} overshoot {over}");
        assert!(e_45 < 1.0, "{name} error after 45 s: {e_45} deg");
        if name == "yaw" {
            // A 45 deg step: 0.5 deg is 1.1 % of it, which the paper's yaw gains
            // reach only 9.9 s after the step (the linear closed loop does the
            // same); 8 s after it the error is 2.1 deg, 4.6 % of the step.
            assert!(e_10 < 0.5, "yaw error from 10 s after its step: {e_10} deg");
            assert!(
                e_8_10 < 0.05 * 45.0,
                "yaw error 8-10 s after its step: {e_8_10} deg"
            );
        } else {
            assert!(e_8_10 < 0.5, "{name} error 8-10 s after its step: {e_8_10} deg");
        }
    }

    // Paper Figures 7-9: the motors' reaction right after each step, over the
    // first 10 ms (the pitch reaction fades within ~30 ms: with Jyy = 0.053 the
    // fast pole is at -Kd/Jyy = -66 rad/s).
    let window = |t_step: f64| {
        log.iter()
            .filter(move |s| s.t >= t_step - 1e-9 && s.t <= t_step + 0.010)
    };
    for s in window(10.0) {
        let w = s.output.rotor_speeds;
        assert!(
            w[0].min(w[1]).min(w[2]) > w[3].max(w[4]).max(w[5]),
            "t = {}: {w:?}",
            s.t
        );
    }
    for s in window(20.0) {
        let w = s.output.rotor_speeds;
        assert!(w[2].min(w[3]) > w[0].max(w[5]), "t = {}: {w:?}", s.t);
    }
    for s in window(30.0) {
        let w = s.output.rotor_speeds;
        assert!(
            w[1].min(w[3]).min(w[5]) > w[0].max(w[2]).max(w[4]),
            "t = {}: {w:?}",
            s.t
        );
    }
    for t in [10.0, 20.0, 30.0] {
        println!(
            "  rotor speeds at {t} s (rad/s): {:.1?}",
            nearest(&log, t).output.rotor_speeds
        );
    }
    assert_speeds_in_range(&log);
}

/// Checks scenario 4.2 at sample period `dt`, heading `yaw_ref`, and prints the numbers.
fn check_42(dt: f64, yaw_ref: f64) {
    let mut closed_loop = ClosedLoop::new(Gains::default(), ControlMode::Position, dt);
    let log = closed_loop.run(30.0, |t| Setpoints {
        yaw: yaw_ref,
        ..scenario_42_setpoints(t)
    });
    let target = Vector3::new(10.0, 5.0, 5.0);
    let distance = |s: &Sample| (s.position - target).norm();
    let (d_10, d_20) = (
        distance(nearest(&log, 10.0)),
        max_over(&log, 20.0, 30.0, distance),
    );
    let tilt_max = Limits::default().tilt_max;
    let tilt = max_over(&log, 0.0, 30.0, Sample::tilt);
    let tilt_ref = max_over(&log, 0.0, 30.0, |s| {
        let r = s.output.attitude_ref;
        (r.roll.cos() * r.pitch.cos()).acos()
    });
    let overshoot_x = max_over(&log, 0.0, 30.0, |s| (s.position.x - 10.0).max(0.0));
    println!(
        "4.2, dt = {dt} s, yaw {:.0} deg: distance at 10 s {d_10:.4} m, max for t >= 20 s {d_20:.5} m, \
         max tilt {:.2} deg (set point {:.2} deg, limit {:.0} deg), x overshoot {overshoot_x:.3} m",
        yaw_ref / DEG,
        tilt / DEG,
        tilt_ref / DEG,
        tilt_max / DEG
    );
    assert!(d_10 < 0.25, "distance at 10 s: {d_10} m");
    assert!(d_20 < 0.02, "distance after 20 s: {d_20} m");
    assert!(tilt <= tilt_max, "tilt {tilt} rad above the limit");
    assert!(
        tilt_ref <= tilt_max + 1e-12,
        "tilt set point {tilt_ref} rad above the limit"
    );
    assert_speeds_in_range(&log);
}

fn assert_speeds_in_range(log: &[Sample]) {
    let w_max = Airframe::paper_table3().motor_speed_max;
    for s in log {
        assert!(
            s.output.rotor_speeds.iter().all(|w| (0.0..=w_max).contains(w)),
            "{s:?}"
        );
    }
}

#[test]
fn scenario_41_attitude_and_altitude_at_default_sample_period() {
    check_41(DEFAULT_SAMPLE_PERIOD);
}

#[test]
fn scenario_41_at_5_ms() {
    check_41(0.005);
}

#[test]
fn scenario_42_position_at_default_sample_period() {
    check_42(DEFAULT_SAMPLE_PERIOD, 0.0);
}

#[test]
fn scenario_42_at_5_ms() {
    check_42(0.005, 0.0);
}

/// The earth-to-heading rotation of the tilt set points: the same set point
/// is reached with the nose pointing elsewhere.
#[test]
fn scenario_42_with_other_headings() {
    for yaw in [90.0 * DEG, -135.0 * DEG, 180.0 * DEG] {
        check_42(DEFAULT_SAMPLE_PERIOD, yaw);
    }
}

//! The paper's two closed-loop simulations (sections 4.1 and 4.2) through the
//! FMU's own simulator (`Simulator::step`: the controller sampled on its clock,
//! rotor speeds held between samples), airframe Table 3 with g = 9.98, with the
//! project's acceptance criteria. Run with `-- --nocapture` to see the
//! measured numbers.
//!
//! The attitude angles are checked against the paper's own design of each
//! loop (`control_common::design`): one axis, `J dnu/dt = tau`,
//! `d(angle)/dt = nu`, under its PID sampled every `dt`. The rigid body differs
//! from that design only by the couplings the design leaves out, and those are
//! bounded from the logged state; so each angle must stay within that bound of
//! its design response, at every instant of the run. That is what "an angle
//! stays at 0 before its own step" and "a step settles" mean here.

mod control_common;

use control_common::design::{bound_between, check_axis_against_design, max_between, Axis, ANGLE_ROUND_OFF};
use control_common::{after, max_over, nearest, Flight, Sample};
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
    Flight::new(Gains::paper_table2(), ControlMode::Attitude, dt).run(60.0, scenario_41_setpoints)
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

    // Each angle against its design, at every instant (module doc).
    let gains = Gains::paper_table2();
    type Angle = fn(&Sample) -> f64;
    let steps: [(&str, Axis, Angle, f64, f64, f64); 3] = [
        ("roll", Axis::Roll, |s| s.euler.roll, 10.0, 20.0, -10.0 * DEG),
        ("pitch", Axis::Pitch, |s| s.euler.pitch, 20.0, 30.0, 10.0 * DEG),
        ("yaw", Axis::Yaw, |s| s.euler.yaw, 30.0, 60.0, 45.0 * DEG),
    ];
    for (name, axis, angle, t_step, t_next, target) in steps {
        let (design, bounds) =
            check_axis_against_design(name, axis, &Airframe::paper_table3(), &gains, dt, &log);

        // Before its own step the angle's set point is 0 and its design stays
        // exactly at 0; the rigid body moves it only through the couplings.
        // Before 10 s nothing but round-off couples (all set points 0, equal
        // rotor speeds, no body rate): exactly 0 up to round-off.
        let before_10 = max_over(&log, 0.0, 10.0 - dt, angle);
        assert!(
            before_10 <= ANGLE_ROUND_OFF,
            "{name} before 10 s: {before_10:e} rad"
        );
        let before = max_over(&log, 0.0, t_step - dt, angle);
        let allowed = bound_between(&log, &bounds, 0.0, t_step - dt) + ANGLE_ROUND_OFF;
        println!(
            "  {name} before its step at {t_step} s: at most {before:.3e} rad (before 10 s {before_10:.1e}; \
             coupling bound + round-off {allowed:.3e})"
        );
        assert!(
            before <= allowed,
            "{name} before {t_step} s: {before:e} rad, allowed {allowed:e}"
        );

        // The project's acceptance of a step: overshoot below 35 %. Its
        // settling is the design's, computed here, not measured: from 10 s
        // after the step (the spacing of Table 1's steps) the error is at most
        // the design's there (Table 2 gains: roll 0.099 deg, pitch 0.024 deg,
        // yaw 0.447 deg of the 45 deg step, which the paper's yaw loop enters
        // 0.5 deg of only 9.9 s after the step) plus the coupling bound there
        // (below 0.01 deg); implied by the check at every sample above, and
        // stated here as the band it gives.
        let over = overshoot(&log, t_step, t_next, 0.0, target, angle);
        let settled_at = t_step + 10.0;
        let e_design = max_between(&log, settled_at, t_next, |k| design[k] - target) / DEG;
        let e_bound = bound_between(&log, &bounds, settled_at, t_next) / DEG;
        let e_10 = max_over(&log, settled_at, t_next, |s| angle(s) - target) / DEG;
        let e_45 = max_over(&log, 45.0, 60.0, |s| angle(s) - target) / DEG;
        println!(
            "  {name}: overshoot {:.1} %, from +10 s error {e_10:.3} deg (design {e_design:.3} deg, \
             coupling bound {e_bound:.4} deg), for t >= 45 s {e_45:.3} deg",
            100.0 * over
        );
        assert!(over < 0.35, "{name} overshoot {over}");
        assert!(
            e_10 <= e_design + e_bound + ANGLE_ROUND_OFF / DEG,
            "{name} error from 10 s after its step: {e_10} deg, band {e_design} + {e_bound} deg"
        );
        assert!(e_45 < 1.0, "{name} error after 45 s: {e_45} deg");
        if axis != Axis::Yaw {
            // Within 5 % of the 10 deg step over [+8, +10] s, before the next
            // step disturbs it (the design is within 5 % from 7.7 s and 7.4 s).
            let e_8_10 = max_over(&log, t_step + 8.0, t_step + 10.0, |s| angle(s) - target) / DEG;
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
    assert_rotor_limits(&log, true);
}

/// Checks scenario 4.2 at sample period `dt`, heading `yaw_ref`, and prints the numbers.
fn check_42(dt: f64, yaw_ref: f64) {
    let gains = Gains::default();
    let mut flight = Flight::new(gains, ControlMode::Position, dt);
    let log = flight.run(30.0, |t| Setpoints {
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
    // Overshoot of each coordinate beyond its set point (m), from the start at 0.
    let past = |f: fn(&Sample) -> f64, set: f64| max_over(&log, 0.0, 30.0, |s| (f(s) - set).max(0.0));
    let overshoot = [
        past(|s| s.position.x, 10.0),
        past(|s| s.position.y, 5.0),
        past(|s| s.position.z, 5.0),
    ];
    println!(
        "4.2, dt = {dt} s, yaw {:.0} deg: distance at 10 s {d_10:.4} m, max for t >= 20 s {d_20:.5} m, \
         max tilt {:.2} deg (set point {:.2} deg, limit {:.0} deg), overshoot x, y, z {:.4?} m",
        yaw_ref / DEG,
        tilt / DEG,
        tilt_ref / DEG,
        tilt_max / DEG,
        overshoot
    );
    assert!(d_10 < 0.25, "distance at 10 s: {d_10} m");
    assert!(d_20 < 0.02, "distance after 20 s: {d_20} m");
    assert!(tilt <= tilt_max, "tilt {tilt} rad above the limit");
    assert!(
        tilt_ref <= tilt_max + 1e-12,
        "tilt set point {tilt_ref} rad above the limit"
    );
    // Requirements on flying past the set point:
    // - x and y: by no more than the 2 cm the scenario allows at its end (the
    //   distance criterion after 20 s), so the approach needs no swing back
    //   from beyond its final tolerance. This is what the outer loop's Kd
    //   (Gains::XY) is for: with Kd = 0, x overshoots by about 0.5 m.
    // - z: below 35 % of the 5 m step, the project's criterion for every step
    //   (as for the attitude steps of 4.1). The altitude loop is the paper's
    //   z PID (Table 5) on the vz PI, whose zero at -Ki/Kp = -0.29 rad/s gives
    //   an overshoot even without the 3 m/s climb limit (16 % for a small step).
    for (name, over, allowed) in [
        ("x", overshoot[0], 0.02),
        ("y", overshoot[1], 0.02),
        ("z", overshoot[2], 0.35 * 5.0),
    ] {
        assert!(over <= allowed, "{name} overshoot {over} m, allowed {allowed} m");
    }
    if yaw_ref == 0.0 {
        // Yaw's set point is 0 throughout and its design stays exactly at 0,
        // so the heading may move only by what the roll and pitch manoeuvres
        // couple into it (kinematics while tilted, (Jxx - Jyy) p q).
        let (_, bounds) =
            check_axis_against_design("yaw", Axis::Yaw, &Airframe::paper_table3(), &gains, dt, &log);
        let yaw = max_over(&log, 0.0, 30.0, |s| s.euler.yaw);
        let allowed = bound_between(&log, &bounds, 0.0, 30.0) + ANGLE_ROUND_OFF;
        println!(
            "  yaw stays at 0 within {:.4} deg (coupling bound + round-off {:.4} deg)",
            yaw / DEG,
            allowed / DEG
        );
        assert!(yaw <= allowed, "yaw {yaw} rad, allowed {allowed}");
    }
    assert_rotor_limits(&log, yaw_ref == 0.0);
}

/// The rotors deliver the asked wrench, up to the allocation's round-off (a
/// few ulp of the largest wrench component, ~1e-13 N or N m; 1e-9 leaves a
/// margin): the attitude PIDs are bounded by the torque authority, so the
/// allocation never has to cut. And in the paper's own runs (`paper`: 4.1,
/// and 4.2 with yaw 0) the rotor limits this project adds (0 and w_max; the
/// paper's model has none) must not even be reached, or these would not be
/// the paper's runs: every commanded speed strictly inside (0, w_max). (A
/// check of [0, w_max] alone could not fail: the allocation clamps its speeds
/// to that range by construction.) A 90-180 deg heading change at t = 0 uses
/// the full yaw authority, with one rotor at w_max.
fn assert_rotor_limits(log: &[Sample], paper: bool) {
    let w_max = Airframe::paper_table3().motor_speed_max;
    let (mut lowest, mut highest, mut cut) = (f64::INFINITY, 0.0_f64, 0.0_f64);
    for s in log {
        for &w in &s.output.rotor_speeds {
            assert!(w.is_finite(), "{s:?}");
            (lowest, highest) = (lowest.min(w), highest.max(w));
        }
        let (asked, given) = (s.output.wrench, s.output.allocated);
        let cut_here = (asked.torque - given.torque)
            .amax()
            .max((asked.thrust - given.thrust).abs());
        cut = cut.max(cut_here);
    }
    println!("  rotor speeds within [{lowest:.1}, {highest:.1}] rad/s, largest wrench cut {cut:.2e}");
    assert!(cut < 1e-9, "the allocation cut the asked wrench by {cut}");
    if paper {
        assert!(
            lowest > 0.0 && highest < w_max,
            "rotor speeds [{lowest}, {highest}], limits 0 and {w_max}"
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

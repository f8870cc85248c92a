//! A step the simulator refuses changes nothing: not the plant, not the time.

use hexacopter::simulator::{SimError, Simulator};

fn hovering() -> Simulator {
    let mut sim = Simulator::default();
    sim.params.position0 = [0.0, 0.0, 10.0];
    sim.initialize(0.0).unwrap();
    let w = sim.params.airframe.hover_speed();
    sim.inputs.motor_speeds = [w; 6];
    sim.step(0.0, 0.1).unwrap();
    sim
}

#[test]
fn a_ramp_that_overflows_within_the_step_is_refused_before_anything_moves() {
    let mut sim = hovering();
    let before = sim.clone();
    // Finite command and slope, but at the step's end the ramp is
    // 300 + 1e308 * 10 = inf: refused for the motor it concerns.
    sim.input_slopes.motor_speeds[2] = 1e308;
    let result = sim.step(0.1, 10.0);
    assert!(
        matches!(result, Err(SimError::Input(ref e)) if e.motor == 3 && e.value.is_infinite()),
        "{result:?}"
    );
    assert_eq!(sim.time(), before.time());
    assert_eq!(sim.state(), before.state());
    assert_eq!(sim.plant(), before.plant());
}

#[test]
fn a_step_too_long_to_compute_is_refused_before_anything_moves() {
    let mut sim = hovering();
    let before = sim.clone();
    let result = sim.step(0.1, 1e6);
    assert!(matches!(result, Err(SimError::StepTooLong { .. })), "{result:?}");
    assert_eq!(sim, before);
}

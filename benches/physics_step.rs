//! One RK4 physics step of 1 ms at hover, the paper's Table 3 airframe with
//! g = 9.98, set up like the C baseline benches/c/rigid_body_rk4.c (at rest
//! at the origin, level, ground disabled as the C code has none).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use hexacopter::model::{Airframe, Hexacopter, RigidBodyState, ROTOR_COUNT};
use nalgebra::Vector3;

fn physics_step(c: &mut Criterion) {
    let airframe = Airframe::paper_table3();
    let (mut plant, _warnings) =
        Hexacopter::new(airframe, RigidBodyState::at_rest(Vector3::zeros())).expect("Table 3 is valid");
    plant.ground.enabled = false;
    plant.set_max_step(1e-3).expect("valid step");
    plant
        .set_rotor_speeds(&[airframe.hover_speed(); ROTOR_COUNT])
        .expect("finite speeds");

    c.bench_function("rk4_step_1ms_hover", |b| {
        b.iter(|| {
            plant.advance(black_box(1e-3));
            black_box(plant.state());
        })
    });
    assert!(plant.state().is_finite());

    // The FMU's doStep: a new rotor command (allocation and rotor momentum
    // recomputed, once per command) followed by one step. The C baseline
    // recomputes the allocation in each of its four derivative evaluations.
    let command = [airframe.hover_speed(); ROTOR_COUNT];
    c.bench_function("rotor_command_and_rk4_step_1ms_hover", |b| {
        b.iter(|| {
            plant
                .set_rotor_speeds(black_box(&command))
                .expect("finite speeds");
            plant.advance(black_box(1e-3));
            black_box(plant.state());
        })
    });
    assert!(plant.state().is_finite());
}

criterion_group!(benches, physics_step);
criterion_main!(benches);

//! The result of advancing does not depend on how the time is cut into
//! communication steps (the FMU's doStep sizes).

mod common;

use hexacopter::model::{Hexacopter, DEFAULT_MAX_STEP};

fn bits(p: &Hexacopter) -> Vec<u64> {
    common::state_array(p).iter().map(|v| v.to_bits()).collect()
}

/// 1 s in one call vs 1000 calls of 1 ms: with a 1 ms maximum step both run the
/// same 1000 full sub-steps (for_each_substep snaps the rounded remainder of
/// 1 - 999 x 0.001 to a full step), so the states must be identical bit for bit.
fn check_one_call_equals_1000_calls(make: fn() -> Hexacopter) {
    let mut one = make();
    let mut many = make();
    assert_eq!(one.max_step(), DEFAULT_MAX_STEP);
    assert_eq!(DEFAULT_MAX_STEP, 1e-3);
    one.advance(1.0);
    for _ in 0..1000 {
        many.advance(1e-3);
    }
    assert_eq!(bits(&one), bits(&many), "\n{:?}\n{:?}", one.state(), many.state());
}

#[test]
fn one_second_at_once_is_bit_identical_to_1000_steps_hover() {
    check_one_call_equals_1000_calls(|| common::hovering_plant(10.0));
}

#[test]
fn one_second_at_once_is_bit_identical_to_1000_steps_tumbling() {
    check_one_call_equals_1000_calls(common::tumbling_plant);
}

/// 1 s in one call vs 3 calls of 1/3 s: each third is 333 full 1 ms steps and
/// one 1/3 ms step, a different partition of the same interval, so the states
/// differ by the difference of two RK4 global errors, each O(h^4): from
/// physics_rk4_order, e(5 ms) = 4e-10 on the tumbling case, so e(1 ms) ~
/// 4e-10 / 5^4 ~ 7e-13 absolute on states of size ~50, ~1e-14 relative; plus the
/// rounding of 3 x (1/3) = 1 (1 ulp of time). Relative to the largest state
/// component; tolerance 1e-12.
fn check_thirds(make: fn() -> Hexacopter) -> f64 {
    let mut one = make();
    let mut thirds = make();
    one.advance(1.0);
    for _ in 0..3 {
        thirds.advance(1.0 / 3.0);
    }
    let (a, b) = (common::state_array(&one), common::state_array(&thirds));
    let rel = common::max_abs_diff(&a, &b) / common::max_abs(&a);
    assert!(rel <= 1e-12, "relative difference {rel:e}");
    rel
}

#[test]
fn one_second_at_once_matches_three_thirds() {
    let hover = check_thirds(|| common::hovering_plant(10.0));
    let tumbling = check_thirds(common::tumbling_plant);
    println!("1 s vs 3 x 1/3 s: relative difference hover {hover:e}, tumbling {tumbling:e} (tol 1e-12)");
}

#[test]
fn long_calls_are_cut_into_exact_full_steps() {
    use hexacopter::model::integrator::for_each_substep;
    // 1000 s at 1 ms: exactly 1e6 full steps, no sliver step. (Counting the
    // steps by repeated subtraction accumulated ~N^2 ulp of round-off and
    // produced 1 000 001 steps, the last one 1.7e-8 s.)
    let (mut n, mut other) = (0u64, Vec::new());
    for_each_substep(1000.0, 1e-3, |h| {
        if h == 1e-3 {
            n += 1;
        } else {
            other.push(h);
        }
    });
    assert_eq!((n, other), (1_000_000, vec![]));

    // 1/3 s: 333 full steps and the remainder 1/3 - 0.333 s (to 1 ulp of 1/3 s).
    let mut steps = Vec::new();
    for_each_substep(1.0 / 3.0, 1e-3, |h| steps.push(h));
    assert_eq!(steps.len(), 334);
    assert!(steps[..333].iter().all(|&h| h == 1e-3));
    assert!((steps[333] - (1.0 / 3.0 - 0.333)).abs() < 1e-16, "{}", steps[333]);

    // Within 1e-9 of a whole number of steps: snapped, no sliver either way.
    for d in [1.0 + 1e-13, 1.0 - 1e-13] {
        let mut n = 0;
        for_each_substep(d, 1e-3, |h| {
            assert_eq!(h, 1e-3);
            n += 1;
        });
        assert_eq!(n, 1000);
    }
    // Nothing to do for zero, negative or NaN durations.
    for d in [0.0, -1.0, f64::NAN] {
        for_each_substep(d, 1e-3, |_| panic!("stepped for duration {d}"));
    }
}

#[test]
fn one_hundred_seconds_at_once_is_bit_identical_to_1e5_steps() {
    let mut one = common::tumbling_plant();
    let mut many = common::tumbling_plant();
    one.advance(100.0);
    for _ in 0..100_000 {
        many.advance(1e-3);
    }
    assert_eq!(bits(&one), bits(&many), "\n{:?}\n{:?}", one.state(), many.state());
}

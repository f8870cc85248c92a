//! The integrator is fourth order on a tumbling trajectory.

mod common;

use hexacopter::model::STATE_COUNT;

/// State after 1 s of tumbling with internal step `h`.
fn state_after_1_s(h: f64) -> [f64; STATE_COUNT] {
    let mut plant = common::tumbling_plant();
    plant.set_max_step(h).unwrap();
    plant.advance(1.0);
    common::state_array(&plant)
}

#[test]
fn rk4_global_error_scales_as_h_to_the_4() {
    // h = 0.02 s: |nu| <= 3.2 rad/s on this trajectory, so |nu| h <= 0.06, inside
    // the asymptotic range, and the errors (~1e-7 .. 4e-10) stay far above
    // round-off (~1e-14 on states of size ~50). The reference,
    // h/64, has an error 64^4 = 1.7e7 times smaller than e_h, i.e. 6e-5 of e_h/4:
    // negligible against the +-0.2 band on the order (a 15 % change of the ratio).
    let h = 0.02;
    let reference = state_after_1_s(h / 64.0);
    let errors: Vec<f64> = [h, h / 2.0, h / 4.0]
        .iter()
        .map(|&step| common::max_abs_diff(&state_after_1_s(step), &reference))
        .collect();
    let orders = [(errors[0] / errors[1]).log2(), (errors[1] / errors[2]).log2()];
    println!("RK4 errors e_h, e_h/2, e_h/4 = {errors:?}; measured orders {orders:?} (band 3.8..4.2)");
    for p in orders {
        assert!((3.8..=4.2).contains(&p), "measured order {p}");
    }
}

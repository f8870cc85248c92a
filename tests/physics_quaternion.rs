//! The attitude quaternion stays a unit quaternion.

mod common;

#[test]
fn quaternion_norm_stays_one_over_1e5_steps_of_tumbling() {
    let mut plant = common::tumbling_plant();
    let mut worst: f64 = 0.0;
    for _ in 0..100_000 {
        plant.advance(1e-3); // one 1 ms RK4 step
        worst = worst.max((plant.state().attitude.norm() - 1.0).abs());
    }
    // Renormalised after every step: the only deviation is the rounding of q / |q|
    // and of the norm itself, a few ulp (~2e-16 measured). RK4 alone does not
    // preserve |q| (its error is O(h^5) per step in any direction), so a missing
    // renormalisation would accumulate over the 1e5 steps.
    println!("quaternion: worst | |q| - 1 | over 1e5 steps {worst:e} (tol 1e-12)");
    assert!(worst < 1e-12, "| |q| - 1 | = {worst:e}");
    assert!(plant.state().is_finite());
}

//! Classical fixed-step fourth-order Runge-Kutta.

/// A state that can be combined linearly, as an explicit integrator needs.
pub trait OdeState: Sized {
    /// `self + h * k`.
    fn add_scaled(&self, k: &Self, h: f64) -> Self;
}

/// One RK4 step of size `h` for the autonomous system ds/dt = f(s).
pub fn rk4_step<S: OdeState>(s: &S, h: f64, f: impl Fn(&S) -> S) -> S {
    let k1 = f(s);
    let k2 = f(&s.add_scaled(&k1, 0.5 * h));
    let k3 = f(&s.add_scaled(&k2, 0.5 * h));
    let k4 = f(&s.add_scaled(&k3, h));
    s.add_scaled(&k1, h / 6.0)
        .add_scaled(&k2, h / 3.0)
        .add_scaled(&k3, h / 3.0)
        .add_scaled(&k4, h / 6.0)
}

/// Splits `duration` into sub-steps of `max_step`, only the last one shorter,
/// and calls `step(h)` for each. A remainder within a relative 1e-9 of
/// `max_step` is taken as a full step, and one within 1e-9 of zero is dropped,
/// so that sums of rounded communication steps don't create sliver steps and
/// advancing 1 s at once is bit-identical to 1000 advances of 1 ms.
///
/// The number of full steps comes from one division rather than from repeated
/// subtraction, whose round-off grows with the number of steps (on a 100 s call
/// with 1 ms steps it shortened the last step by 1e-10 s, and on 1000 s it
/// added a 1.7e-8 s sliver step).
#[inline]
pub fn for_each_substep(duration: f64, max_step: f64, mut step: impl FnMut(f64)) {
    const SNAP: f64 = 1e-9;
    // Below 2^52 the cast truncates, which for a positive ratio is the floor;
    // from there on every f64 is an integer. Cheaper than floor(), which
    // is a library call on x86-64 without SSE4.1.
    const INTEGERS_FROM: f64 = 4503599627370496.0;
    let ratio = duration / max_step;
    if ratio >= 1.0 - SNAP && ratio - 1.0 <= SNAP {
        // The usual case, a duration of one step up to the snap (a
        // communication step, or a span between controller samples, of the
        // step's length up to round-off): one full step, as the general case
        // below gives, without its work.
        step(max_step);
        return;
    }
    if ratio.is_nan() || ratio <= SNAP {
        return;
    }
    let mut full = if ratio < INTEGERS_FROM {
        (ratio as u64) as f64
    } else {
        ratio
    };
    // Remaining fraction of a step, in [0, 1).
    let mut rest = ratio - full;
    if rest >= 1.0 - SNAP {
        full += 1.0;
        rest = 0.0;
    }
    for _ in 0..full as u64 {
        step(max_step);
    }
    if rest > SNAP {
        step(duration - full * max_step);
    }
}

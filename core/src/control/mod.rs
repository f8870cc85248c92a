//! The cascaded PID controller of paper section 4: no FMI, no physics
//! internals; it sees the vehicle only through a [`Measurement`] and acts
//! only through rotor speed commands.
//!
//! ```text
//! x_ref, y_ref -> [horizontal, eqs. 34-35] -> roll_ref, pitch_ref --+
//!                                       yaw_ref ------------------> [attitude PIDs] -> torques --+
//! z_ref -> [altitude, eqs. 32-33] -> a_cmd -> thrust (tilt-compensated) ----------------------> [allocation] -> w_1..w_6
//! ```
//!
//! - [`pid`]: the PID loop (derivative on measurement, anti-windup, limits).
//! - [`altitude`]: z -> vz -> thrust, eqs. (32)-(33).
//! - [`attitude`]: Euler angle PIDs -> body torques.
//! - [`horizontal`]: x, y -> vx, vy -> roll, pitch set points, eqs. (34)-(35).
//! - [`allocation`]: thrust and torques -> rotor speeds, minimum-norm inverse of
//!   eqs. (17)-(21) with thrust > roll/pitch > yaw priority at the limits.
//! - [`cascade`]: [`CascadedPid`], all of the above behind one `update` per sample.
//!
//! The controller is sampled: the caller (the simulator) chooses the sample
//! period and passes it as `dt` to every update, holding the rotor speeds in
//! between. [`DEFAULT_SAMPLE_PERIOD`] is the recommended value. The update path
//! allocates nothing and keeps no global state.

pub mod allocation;
pub mod altitude;
pub mod attitude;
pub mod cascade;
pub mod horizontal;
pub mod pid;

pub use allocation::{Allocated, ControlAllocator};
pub use cascade::{
    CascadedPid, ControlMode, ControlOutput, Gains, InvalidControlMode, Limits, Measurement, Setpoints,
};
pub use pid::{Pid, PidGains};

/// Recommended controller sample period (s): 1 kHz, the rate of a real
/// autopilot's attitude loop and the plant's largest RK4 step. The fastest
/// closed-loop pole (pitch with Table 2/5 gains, about -Kd/Jyy = -66 rad/s)
/// then sits at 0.066 per sample, where the discrete loop behaves like the
/// continuous one; the paper's scenarios also pass at 5 ms.
pub const DEFAULT_SAMPLE_PERIOD: f64 = 1e-3;

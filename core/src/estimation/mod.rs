//! State estimation: what a flight controller knows of its vehicle, fused
//! from the plant's sensors (IMU, GPS, barometer, magnetometer) by an
//! error-state extended Kalman filter ([`eskf`]) with the noise model of
//! [`tuning`]. Sees the vehicle through `model`'s types only; no FMI.

pub mod eskf;
pub mod tuning;

pub use eskf::{ErrorStateFilter, ImuSample, NominalState, StartError, ERROR_STATES};
pub use tuning::Tuning;

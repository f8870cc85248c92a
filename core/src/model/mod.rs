//! Flight dynamics of the hexacopter (paper sections 2-3): no controller, no FMI.

pub mod barometer;
pub mod electrics;
pub mod euler;
pub mod gps;
pub mod ground;
pub mod hexacopter;
pub mod imu;
pub mod integrator;
pub mod jacobian;
pub mod magnetometer;
pub mod noise;
pub mod params;
pub mod rigid_body;
pub mod rotors;
pub mod vehicle;

pub use barometer::{Barometer, BarometerParams};
pub use electrics::{MotorDraw, MotorElectrics};
pub use euler::EulerAngles;
pub use gps::{Gps, GpsParams, GpsReading};
pub use ground::Ground;
pub use hexacopter::{Hexacopter, RotorSpeedError, DEFAULT_MAX_STEP};
pub use imu::{Imu, ImuParams, ImuReading, SensorNoise};
pub use jacobian::FreeFlight;
pub use magnetometer::{Magnetometer, MagnetometerParams};
pub use params::{Airframe, MotorLag, ParamError, ParamWarning, Severity, DEFAULT_MOTOR_SPEED_MAX};
pub use rigid_body::{RigidBodyState, STATE_COUNT};
pub use rotors::{Allocation, Rotor, Wrench, HEXA_X, ROTOR_COUNT};
pub use vehicle::{Surroundings, Vehicle, VehicleState, VEHICLE_STATE_COUNT};

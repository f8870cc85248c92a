//! Where the vehicle's energy comes from: the battery pack as an equivalent
//! circuit. No FMI here, like `control/` and `estimation/`: the battery FMU
//! will be a table over it in `fmus/`.

pub mod battery;

pub use battery::{Battery, BatteryParams, CurrentError, OCV_POINTS};

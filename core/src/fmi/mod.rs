//! The boundary's version-neutral core, under both C layers (`fmi2`,
//! `fmi3`): one instance type with the standard's checks, its logger, FMU
//! state and derivatives, and the guard every exported function runs its
//! body in. The two layers only translate C arguments and name their calls.

pub mod c_args;
pub mod c_calls;
pub mod call_history;
pub mod directional;
pub mod fmu_state;
pub mod guard;
pub mod instance;
pub mod io_derivatives;
pub mod logger;
pub mod model_exchange;
pub mod shared;
pub mod states;
pub mod status;

//! What both versions' state machines share: the interface kinds, the
//! states an instance can be in, and what a version's table of calls tells
//! the instance (`fmi2::states`, `fmi3::states`: each standard's table, as
//! data, in one place).

use serde::{Deserialize, Serialize};

use crate::variables::BaseType;

/// Declares a version's `Call`, every function that takes an instance, its
/// names (`prefix` and the call) from one list, and its [`CallTable`] from
/// the `legal_states` mask and `interface_of` the version writes.
macro_rules! calls {
    ($version:expr, $prefix:literal, $($call:ident),* $(,)?) => {
        /// Every FMI function that takes an instance.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        #[allow(missing_docs)]
        pub enum Call {
            $($call),*
        }

        impl CallTable for Call {
            const VERSION: Version = $version;

            fn name(self) -> &'static str {
                match self {
                    $(Self::$call => concat!($prefix, stringify!($call)),)*
                }
            }

            #[inline(always)]
            fn interface(self) -> Option<Interface> {
                self.interface_of()
            }

            // Always inlined, so that a call known where it is checked (each
            // exported function's own) tests a constant mask.
            #[inline(always)]
            fn is_legal_in(self, state: State) -> bool {
                self.legal_states() & state.bit() != 0
            }
        }
    };
}
pub(crate) use calls;

/// The FMI interface kind an instance was created for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interface {
    /// Model Exchange.
    ModelExchange,
    /// Co-Simulation.
    CoSimulation,
}

/// States of an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Model Exchange: event mode.
    EventMode,
    /// Model Exchange: continuous-time mode.
    ContinuousTimeMode,
    /// Co-Simulation: ready for the next step.
    StepComplete,
    /// Co-Simulation: after a step returned fmi2Discard.
    StepFailed,
    /// Co-Simulation: after fmi2CancelStep.
    StepCanceled,
    /// After fmi2Terminate.
    Terminated,
    /// After a call returned fmi2Error that left the instance unusable.
    Error,
    /// After fmi2Fatal: nothing but freeing is allowed (and even that is not).
    Fatal,
}

impl State {
    /// The state's name as the standard writes it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "Instantiated",
            Self::InitializationMode => "InitializationMode",
            Self::EventMode => "EventMode",
            Self::ContinuousTimeMode => "ContinuousTimeMode",
            Self::StepComplete => "StepComplete",
            Self::StepFailed => "StepFailed",
            Self::StepCanceled => "StepCanceled",
            Self::Terminated => "Terminated",
            Self::Error => "Error",
            Self::Fatal => "Fatal",
        }
    }

    /// The state's bit in a call's mask of legal states.
    pub const fn bit(self) -> u16 {
        1 << self as u16
    }
}

/// The FMI version an instance was created through; it names the functions
/// and states in messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

impl Version {
    /// The exported name of `call` (written as in FMI 3.0) in this version:
    /// FMI 2.0 spells FMU state "FMUstate" and deserialization "DeSerialize".
    pub fn function(self, call: &str) -> String {
        match self {
            Self::Fmi2 => format!(
                "fmi2{}",
                call.replace("FMUState", "FMUstate")
                    .replace("Deserialize", "DeSerialize")
            ),
            Self::Fmi3 => format!("fmi3{call}"),
        }
    }

    /// The name of the variable type `base` in this version (FMI 3.0's
    /// Float64 and Int32 are FMI 2.0's Real and Integer).
    pub fn type_name(self, base: BaseType) -> &'static str {
        match (self, base) {
            (Self::Fmi2, BaseType::Real) => "Real",
            (Self::Fmi2, BaseType::Integer) => "Integer",
            (Self::Fmi3, BaseType::Real) => "Float64",
            (Self::Fmi3, BaseType::Integer) => "Int32",
            (_, BaseType::Boolean) => "Boolean",
        }
    }

    /// The standard's name of `state` in this version (FMI 3.0 calls
    /// StepComplete StepMode).
    pub fn state_name(self, state: State) -> &'static str {
        match (self, state) {
            (Self::Fmi3, State::StepComplete) => "StepMode",
            _ => state.name(),
        }
    }
}

/// A version's table of calls: what the instance asks of a call before
/// running it.
pub trait CallTable: Copy {
    /// The version whose calls these are.
    const VERSION: Version;
    /// The exported function's name, for messages.
    fn name(self) -> &'static str;
    /// The interface a call belongs to; None for the common functions.
    fn interface(self) -> Option<Interface>;
    /// Whether the call is legal in `state`.
    fn is_legal_in(self, state: State) -> bool;
}

/// The mask of `states`, for a table's legal states.
pub const fn mask(states: &[State]) -> u16 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

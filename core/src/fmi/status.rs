//! The status of a call, as both versions' C enums number it: fmi2Status and
//! fmi3Status agree on these five values (FMI 2.0's sixth, fmi2Pending, is
//! never returned: no step is asynchronous).

/// What a call returns.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// All well.
    OK = 0,
    /// Things are not quite right, but the computation can continue.
    Warning = 1,
    /// The step could not be completed; the importer may retry.
    Discard = 2,
    /// The call failed; the instance is left as it was where the log says so.
    Error = 3,
    /// The instance is unusable.
    Fatal = 4,
}

//! The log categories the model description declares and the logger filters by.

/// Log categories, as declared in the model description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Life-cycle calls and events.
    Events,
    /// Messages with status fmi2Warning.
    StatusWarning,
    /// Messages with status fmi2Discard.
    StatusDiscard,
    /// Messages with status fmi2Error.
    StatusError,
    /// Messages with status fmi2Fatal.
    StatusFatal,
    /// Everything.
    All,
}

impl Category {
    /// All categories, in model-description order.
    pub const ALL: [Category; 6] = [
        Self::Events,
        Self::StatusWarning,
        Self::StatusDiscard,
        Self::StatusError,
        Self::StatusFatal,
        Self::All,
    ];

    /// The name used in the model description and in fmi2SetDebugLogging.
    pub fn name(self) -> &'static str {
        match self {
            Self::Events => "logEvents",
            Self::StatusWarning => "logStatusWarning",
            Self::StatusDiscard => "logStatusDiscard",
            Self::StatusError => "logStatusError",
            Self::StatusFatal => "logStatusFatal",
            Self::All => "logAll",
        }
    }

    /// What the category holds, for the model description.
    pub fn description(self) -> &'static str {
        match self {
            Self::Events => "Life-cycle calls: initialization, termination, reset",
            Self::StatusWarning => "Warnings, e.g. physically implausible parameters",
            Self::StatusDiscard => "Calls that returned fmi2Discard",
            Self::StatusError => "Calls that returned fmi2Error, with the reason",
            Self::StatusFatal => "Calls that returned fmi2Fatal, e.g. a caught panic",
            Self::All => "All messages",
        }
    }

    /// The category by name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }
}

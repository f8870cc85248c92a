//! The capability flags of `ModelExchange` and `CoSimulation` (FMI 2.0 and
//! FMI 3.0) by their schema names, so that an FMU can declare its flags from one
//! list of facts and document them from the same list, instead of setting struct
//! fields in one place and describing them in another; and what each FMI 2.0 flag
//! became in FMI 3.0 ([`fmi3_counterpart`]).
//!
//! ```
//! use model_description::{CoSimulation, FlagValue};
//!
//! let mut cs = CoSimulation::new("demo");
//! cs.set_flag("canHandleVariableCommunicationStepSize", FlagValue::Bool(true)).unwrap();
//! cs.set_flag("maxOutputDerivativeOrder", FlagValue::Count(1)).unwrap();
//! assert!(cs.set_flag("canFly", FlagValue::Bool(true)).is_err());
//! assert_eq!(cs.flags()[1], ("maxOutputDerivativeOrder", FlagValue::Count(1)));
//! ```

use std::fmt;

use crate::{CoSimulation, FmiVersion, ModelExchange};

/// The value of one capability flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlagValue {
    /// An `xs:boolean` flag such as `canGetAndSetFMUstate`.
    Bool(bool),
    /// An `xs:unsignedInt` count: `maxOutputDerivativeOrder`.
    Count(u32),
}

impl fmt::Display for FlagValue {
    /// The value as the attribute's text in `modelDescription.xml`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Bool(b) => write!(f, "{b}"),
            Self::Count(n) => write!(f, "{n}"),
        }
    }
}

/// A flag that the element does not have, or a value of the wrong kind for it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FlagError {
    /// `"ModelExchange"` or `"CoSimulation"`.
    pub element: &'static str,
    /// The flag name that was given.
    pub name: String,
    /// What is wrong with it.
    pub reason: &'static str,
}

impl fmt::Display for FlagError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} flag {}: {}", self.element, self.name, self.reason)
    }
}

impl std::error::Error for FlagError {}

/// A mutable view of one optional flag field.
pub(crate) enum Slot<'a> {
    Bool(&'a mut Option<bool>),
    Count(&'a mut Option<u32>),
}

impl Slot<'_> {
    fn value(&self) -> Option<FlagValue> {
        match self {
            Self::Bool(b) => b.map(FlagValue::Bool),
            Self::Count(n) => n.map(FlagValue::Count),
        }
    }
}

/// Sets the flag `name` of the element whose `slots` are given.
pub(crate) fn set<'a>(
    element: &'static str,
    version: FmiVersion,
    slots: impl IntoIterator<Item = (&'static str, Slot<'a>)>,
    name: &str,
    value: FlagValue,
) -> Result<(), FlagError> {
    let error = |reason| FlagError {
        element,
        name: name.to_string(),
        reason,
    };
    let (_, slot) = slots.into_iter().find(|(n, _)| *n == name).ok_or_else(|| {
        error(match version {
            FmiVersion::V2_0 => "no such flag in FMI 2.0",
            FmiVersion::V3_0 => "no such flag in FMI 3.0",
        })
    })?;
    match (slot, value) {
        (Slot::Bool(field), FlagValue::Bool(b)) => *field = Some(b),
        (Slot::Count(field), FlagValue::Count(n)) => *field = Some(n),
        (Slot::Bool(_), _) => return Err(error("is a boolean")),
        (Slot::Count(_), _) => return Err(error("is a count")),
    }
    Ok(())
}

/// The flags of `slots` that are set, in order.
pub(crate) fn list<'a>(
    slots: impl IntoIterator<Item = (&'static str, Slot<'a>)>,
) -> Vec<(&'static str, FlagValue)> {
    slots
        .into_iter()
        .filter_map(|(name, slot)| slot.value().map(|v| (name, v)))
        .collect()
}

/// The methods by flag name of an interface element with a `slots` method:
/// `flag_element!(Type, "ElementName", FmiVersion::V2_0)`.
macro_rules! flag_element {
    ($element:ty, $name:literal, $version:expr) => {
        impl $element {
            /// The names of every flag this element can carry, in serialization order.
            pub fn flag_names() -> Vec<&'static str> {
                Self::default()
                    .slots()
                    .into_iter()
                    .map(|(name, _)| name)
                    .collect()
            }

            /// The flags that are set (omitted ones are absent), in serialization order.
            pub fn flags(&self) -> Vec<(&'static str, $crate::FlagValue)> {
                $crate::capabilities::list(self.clone().slots())
            }

            /// Sets the flag with the schema name `name`.
            pub fn set_flag(
                &mut self,
                name: &str,
                value: $crate::FlagValue,
            ) -> Result<(), $crate::FlagError> {
                $crate::capabilities::set($name, $version, self.slots(), name, value)
            }
        }
    };
}
pub(crate) use flag_element;

flag_element!(ModelExchange, "ModelExchange", FmiVersion::V2_0);
flag_element!(CoSimulation, "CoSimulation", FmiVersion::V2_0);

impl ModelExchange {
    /// Every flag field with its attribute name, in the order the element
    /// serializes them. The destructuring is exhaustive, so a field added to
    /// the struct does not compile until it is named here too.
    fn slots(&mut self) -> Vec<(&'static str, Slot<'_>)> {
        let Self {
            model_identifier: _,
            needs_execution_tool,
            completed_integrator_step_not_needed,
            can_be_instantiated_only_once_per_process,
            can_not_use_memory_management_functions,
            can_get_and_set_fmu_state,
            can_serialize_fmu_state,
            provides_directional_derivative,
        } = self;
        [
            ("needsExecutionTool", Slot::Bool(needs_execution_tool)),
            (
                "completedIntegratorStepNotNeeded",
                Slot::Bool(completed_integrator_step_not_needed),
            ),
            (
                "canBeInstantiatedOnlyOncePerProcess",
                Slot::Bool(can_be_instantiated_only_once_per_process),
            ),
            (
                "canNotUseMemoryManagementFunctions",
                Slot::Bool(can_not_use_memory_management_functions),
            ),
            ("canGetAndSetFMUstate", Slot::Bool(can_get_and_set_fmu_state)),
            ("canSerializeFMUstate", Slot::Bool(can_serialize_fmu_state)),
            (
                "providesDirectionalDerivative",
                Slot::Bool(provides_directional_derivative),
            ),
        ]
        .into()
    }
}

impl CoSimulation {
    /// Every flag field with its attribute name, in the order the element
    /// serializes them; exhaustive like `ModelExchange`'s.
    fn slots(&mut self) -> Vec<(&'static str, Slot<'_>)> {
        let Self {
            model_identifier: _,
            needs_execution_tool,
            can_handle_variable_communication_step_size,
            can_interpolate_inputs,
            max_output_derivative_order,
            can_run_asynchronuously,
            can_be_instantiated_only_once_per_process,
            can_not_use_memory_management_functions,
            can_get_and_set_fmu_state,
            can_serialize_fmu_state,
            provides_directional_derivative,
        } = self;
        [
            ("needsExecutionTool", Slot::Bool(needs_execution_tool)),
            (
                "canHandleVariableCommunicationStepSize",
                Slot::Bool(can_handle_variable_communication_step_size),
            ),
            ("canInterpolateInputs", Slot::Bool(can_interpolate_inputs)),
            (
                "maxOutputDerivativeOrder",
                Slot::Count(max_output_derivative_order),
            ),
            ("canRunAsynchronuously", Slot::Bool(can_run_asynchronuously)),
            (
                "canBeInstantiatedOnlyOncePerProcess",
                Slot::Bool(can_be_instantiated_only_once_per_process),
            ),
            (
                "canNotUseMemoryManagementFunctions",
                Slot::Bool(can_not_use_memory_management_functions),
            ),
            ("canGetAndSetFMUstate", Slot::Bool(can_get_and_set_fmu_state)),
            ("canSerializeFMUstate", Slot::Bool(can_serialize_fmu_state)),
            (
                "providesDirectionalDerivative",
                Slot::Bool(provides_directional_derivative),
            ),
        ]
        .into()
    }
}

/// What an FMI 2.0 capability flag became in FMI 3.0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Counterpart {
    /// The FMI 3.0 flag of this name says the same.
    Same(&'static str),
    /// The FMI 3.0 flag of this name says the opposite.
    Negated(&'static str),
}

impl Counterpart {
    /// The FMI 3.0 flag's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Same(name) | Self::Negated(name) => name,
        }
    }

    /// The FMI 3.0 value that says what `fmi2` says for the FMI 2.0 flag.
    pub fn value(self, fmi2: FlagValue) -> FlagValue {
        match (self, fmi2) {
            (Self::Negated(_), FlagValue::Bool(b)) => FlagValue::Bool(!b),
            _ => fmi2,
        }
    }
}

/// The FMI 3.0 flag that carries what the FMI 2.0 flag `fmi2_flag` says, by the
/// standard's renamings (`canGetAndSetFMUstate` is `canGetAndSetFMUState`,
/// `providesDirectionalDerivative` is `providesDirectionalDerivatives`,
/// `completedIntegratorStepNotNeeded` is not `needsCompletedIntegratorStep`).
/// None for the flags FMI 3.0 dropped: `canNotUseMemoryManagementFunctions` (it has
/// no memory callbacks), `canInterpolateInputs` (no input derivatives),
/// `canRunAsynchronuously`; and for a name that is no FMI 2.0 flag.
///
/// ```
/// use model_description::{fmi3_counterpart, Counterpart, FlagValue};
///
/// let c = fmi3_counterpart("completedIntegratorStepNotNeeded").unwrap();
/// assert_eq!(c, Counterpart::Negated("needsCompletedIntegratorStep"));
/// assert_eq!(c.value(FlagValue::Bool(true)), FlagValue::Bool(false));
/// assert_eq!(fmi3_counterpart("canInterpolateInputs"), None);
/// ```
pub fn fmi3_counterpart(fmi2_flag: &str) -> Option<Counterpart> {
    Some(match fmi2_flag {
        "needsExecutionTool" => Counterpart::Same("needsExecutionTool"),
        "canBeInstantiatedOnlyOncePerProcess" => Counterpart::Same("canBeInstantiatedOnlyOncePerProcess"),
        "canGetAndSetFMUstate" => Counterpart::Same("canGetAndSetFMUState"),
        "canSerializeFMUstate" => Counterpart::Same("canSerializeFMUState"),
        "providesDirectionalDerivative" => Counterpart::Same("providesDirectionalDerivatives"),
        "completedIntegratorStepNotNeeded" => Counterpart::Negated("needsCompletedIntegratorStep"),
        "canHandleVariableCommunicationStepSize" => {
            Counterpart::Same("canHandleVariableCommunicationStepSize")
        }
        "maxOutputDerivativeOrder" => Counterpart::Same("maxOutputDerivativeOrder"),
        _ => return None,
    })
}

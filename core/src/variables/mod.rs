//! The FMU's variables, declared once: the table that the FMI boundary
//! dispatches `fmi2Get*`/`fmi2Set*` through and that `modelDescription.xml` is
//! generated from, so the two can never disagree.

mod capabilities;
mod description;
mod guid;
mod log_categories;
mod units;
mod value_reference;

pub use capabilities::{
    declared, flag, max_output_derivative_order, Capability, Declared, Interfaces, Versions,
};
pub use description::{model_description, model_description_xml, model_description_xml_fmi3};
pub use guid::{guid, guid_of};
pub use log_categories::Category;
pub use units::{UnitDef, UNITS};
pub use value_reference::{fmi2_value_reference, FMI3_BLOCK};

use std::borrow::Cow;

/// FMI causality of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    /// Set by the user before initialization (or tunable during the run).
    Parameter,
    /// Set by the importer at every communication point.
    Input,
    /// Computed by the model.
    Output,
    /// Computed by the model, not meant for connections (state derivatives),
    /// and the independent variable, time (see [`Variable::independent`]).
    Local,
}

/// FMI variability of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// May change between communication steps.
    Tunable,
    /// Changes only at discrete instants.
    Discrete,
    /// May change continuously in time.
    Continuous,
}

/// How a variable's value is read and written on a model `M`.
pub enum Access<M> {
    /// A Real variable.
    Real {
        /// Reads the value.
        get: fn(&M) -> f64,
        /// Writes the value; None for outputs.
        set: Option<fn(&mut M, f64)>,
    },
    /// An Integer variable.
    Integer {
        /// Reads the value.
        get: fn(&M) -> i32,
        /// Writes the value; None for outputs.
        set: Option<fn(&mut M, i32)>,
    },
    /// A Boolean variable.
    Boolean {
        /// Reads the value.
        get: fn(&M) -> bool,
        /// Writes the value; None for outputs.
        set: Option<fn(&mut M, bool)>,
    },
}

impl<M> Access<M> {
    /// The value of a Real variable; None for another type.
    pub fn real(&self, model: &M) -> Option<f64> {
        match self {
            Self::Real { get, .. } => Some(get(model)),
            _ => None,
        }
    }

    /// The value of an Integer variable; None for another type.
    pub fn integer(&self, model: &M) -> Option<i32> {
        match self {
            Self::Integer { get, .. } => Some(get(model)),
            _ => None,
        }
    }

    /// The value of a Boolean variable; None for another type.
    pub fn boolean(&self, model: &M) -> Option<bool> {
        match self {
            Self::Boolean { get, .. } => Some(get(model)),
            _ => None,
        }
    }

    /// Writes a writable Real variable; nothing for any other.
    pub fn set_real(&self, model: &mut M, x: f64) {
        if let Self::Real { set: Some(set), .. } = self {
            set(model, x)
        }
    }

    /// Writes a writable Integer variable; nothing for any other.
    pub fn set_integer(&self, model: &mut M, x: i32) {
        if let Self::Integer { set: Some(set), .. } = self {
            set(model, x)
        }
    }

    /// Writes a writable Boolean variable; nothing for any other.
    pub fn set_boolean(&self, model: &mut M, x: bool) {
        if let Self::Boolean { set: Some(set), .. } = self {
            set(model, x)
        }
    }
}

/// Where a variable sits in the model's linearization
/// ([`FmuModel::directional_derivative`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// The k-th continuous state (a seed, and its own tangent as an unknown).
    State(usize),
    /// The derivative of the k-th continuous state (an unknown).
    Derivative(usize),
    /// The k-th linearized input (a seed).
    Input(usize),
    /// The k-th linearized output (an unknown).
    Output(usize),
}

/// FMI base type of a variable: value references are unique per base type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
}

/// One FMI variable of a model `M`.
pub struct Variable<M> {
    /// Name, following `variableNamingConvention="structured"`.
    pub name: Cow<'static, str>,
    /// Value reference, unique within its base type.
    pub value_reference: u32,
    /// What the variable means, with its unit in words where helpful.
    pub description: Cow<'static, str>,
    /// FMI causality.
    pub causality: Causality,
    /// FMI variability.
    pub variability: Variability,
    /// Unit name from [`UNITS`] (Real variables; "1" for dimensionless).
    pub unit: &'static str,
    /// Display unit name defined under `unit` in [`UNITS`], if any.
    pub display_unit: Option<&'static str>,
    /// Smallest admissible value, checked on every set.
    pub min: Option<f64>,
    /// Largest admissible value, checked on every set.
    pub max: Option<f64>,
    /// For a state derivative: the name of the state it is the derivative of.
    pub derivative_of: Option<&'static str>,
    /// For a Real input: writes its time derivative (fmi2SetRealInputDerivatives).
    pub set_slope: Option<fn(&mut M, f64)>,
    /// Its place in the linearization, if it has one.
    pub slot: Option<Slot>,
    /// For an output: the inputs it depends on directly, at the same instant
    /// (direct feedthrough). Its dependencies in the model description are
    /// these and the continuous states.
    pub feedthrough: Vec<&'static str>,
    /// The independent variable, time: a local to the FMI boundary, which never
    /// lets it be set, and `causality="independent"` in the model description.
    pub independent: bool,
    /// One of the event indicators ([`FmuModel::event_indicators`]), which FMI 3.0
    /// lists in `ModelStructure` (in table order, the order of `event_indicators`).
    pub event_indicator: bool,
    /// How to read and write it.
    pub access: Access<M>,
}

impl<M> Variable<M> {
    /// The variable's base type.
    pub fn base_type(&self) -> BaseType {
        match self.access {
            Access::Real { .. } => BaseType::Real,
            Access::Integer { .. } => BaseType::Integer,
            Access::Boolean { .. } => BaseType::Boolean,
        }
    }

    /// Whether an importer may write it at all.
    pub fn is_settable(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }
}

/// Something initialization reports about parameters it accepted.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Notice {
    /// A warning (the call returns fmi2Warning); otherwise a note, logged at
    /// fmi2OK in logEvents, for who asks for debug messages.
    pub warning: bool,
    /// What it is about, naming the parameter.
    pub message: String,
}

/// The default experiment of a model description (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time (s).
    pub start: f64,
    /// Stop time (s).
    pub stop: f64,
    /// Communication step (s).
    pub step: f64,
}

/// What an FMU says of itself besides its variables.
#[derive(Debug, Clone, Copy)]
pub struct FmuInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`: the name of its shared library.
    pub model_identifier: &'static str,
    /// `description`.
    pub description: &'static str,
    /// The interfaces it offers.
    pub interfaces: Interfaces,
    /// Its capability flags, with what each means for it.
    pub capabilities: &'static [Capability],
    /// The default experiment.
    pub default_experiment: DefaultExperiment,
}

/// What the FMI boundary needs from a model: its variable table and its life cycle.
/// Nothing here is FMI-typed; the boundary is generic over it.
pub trait FmuModel: Clone + Default + 'static {
    /// Its name, library, interfaces and capabilities.
    const INFO: FmuInfo;

    /// The table of variables, in the order they appear in the model description.
    fn variables() -> Vec<Variable<Self>>;

    /// Prepares the model from its parameters for a run starting at `start_time` (s).
    /// Returns what to report about the accepted parameters, or an error
    /// naming the offending parameter.
    fn initialize(&mut self, start_time: f64) -> Result<Vec<Notice>, String>;

    /// Advances from `time` by `h` (s). An error names the cause.
    fn step(&mut self, time: f64, h: f64) -> Result<(), String>;

    /// The model's time (s).
    fn time(&self) -> f64;

    // Model Exchange and directional derivatives. The defaults are those of
    // a Co-Simulation FMU without states or linearization: the boundary
    // refuses Model Exchange at instantiation for it, and a directional
    // derivative of a variable without a slot, so they are never called.

    /// Number of continuous states (Model Exchange).
    const STATE_COUNT: usize = 0;

    /// Number of event indicators (Model Exchange).
    const EVENT_INDICATOR_COUNT: usize = 0;

    /// Number of inputs with [`Slot::Input`].
    const LINEARIZED_INPUT_COUNT: usize = 0;

    /// Number of outputs with [`Slot::Output`].
    const LINEARIZED_OUTPUT_COUNT: usize = 0;

    /// Model Exchange: sets the time (s).
    fn set_time(&mut self, _time: f64) {}

    /// Model Exchange: writes the continuous states into `x` (STATE_COUNT long).
    fn continuous_states(&self, _x: &mut [f64]) {}

    /// Model Exchange: takes the continuous states from `x` (STATE_COUNT long,
    /// finite); an error names a state the model cannot take.
    fn set_continuous_states(&mut self, _x: &[f64]) -> Result<(), String> {
        Ok(())
    }

    /// Model Exchange: writes the states' time derivatives into `dx`.
    fn derivatives(&mut self, _dx: &mut [f64]) {}

    /// Model Exchange: acts on the inputs set since the last evaluation, so
    /// that what follows them algebraically (the outputs they feed through
    /// to) is consistent with them when it is read: FMI 2.0 and 3.0 let an
    /// importer read outputs right after setting inputs, with no other call
    /// between. The same as the derivatives' evaluation does first, so the
    /// trajectory does not depend on it.
    fn apply_inputs(&mut self) {}

    /// Model Exchange: writes the states' nominal magnitudes into `x`.
    fn nominals(&self, _x: &mut [f64]) {}

    /// Model Exchange: writes the event indicators into `z` (EVENT_INDICATOR_COUNT long).
    fn event_indicators(&mut self, _z: &mut [f64]) {}

    /// Tangents along a seed of states (STATE_COUNT) and inputs
    /// (LINEARIZED_INPUT_COUNT): writes those of the state derivatives
    /// (STATE_COUNT) and of the outputs (LINEARIZED_OUTPUT_COUNT). Exact.
    fn directional_derivative(
        &mut self,
        _d_states: &[f64],
        _d_inputs: &[f64],
        _d_derivatives: &mut [f64],
        _d_outputs: &mut [f64],
    ) {
    }

    /// Model Exchange: one event iteration at the current time. Returns
    /// whether the continuous states changed and the next time event, if any.
    fn event_update(&mut self) -> (bool, Option<f64>) {
        (false, None)
    }
}

impl<M> Variable<M> {
    fn new(
        name: impl Into<Cow<'static, str>>,
        value_reference: u32,
        causality: Causality,
        variability: Variability,
        description: impl Into<Cow<'static, str>>,
        access: Access<M>,
    ) -> Self {
        Self {
            name: name.into(),
            value_reference,
            description: description.into(),
            causality,
            variability,
            unit: "1",
            display_unit: None,
            min: None,
            max: None,
            derivative_of: None,
            set_slope: None,
            slot: None,
            feedthrough: Vec::new(),
            independent: false,
            event_indicator: false,
            access,
        }
    }

    /// A continuous Real output.
    pub fn output(
        name: impl Into<Cow<'static, str>>,
        value_reference: u32,
        unit: &'static str,
        description: impl Into<Cow<'static, str>>,
        get: fn(&M) -> f64,
    ) -> Self {
        let access = Access::Real { get, set: None };
        Self {
            unit,
            ..Self::new(
                name,
                value_reference,
                Causality::Output,
                Variability::Continuous,
                description,
                access,
            )
        }
    }

    /// A continuous Real local variable (a state derivative not otherwise an output).
    pub fn local(
        name: impl Into<Cow<'static, str>>,
        value_reference: u32,
        unit: &'static str,
        description: impl Into<Cow<'static, str>>,
        get: fn(&M) -> f64,
    ) -> Self {
        let access = Access::Real { get, set: None };
        Self {
            unit,
            ..Self::new(
                name,
                value_reference,
                Causality::Local,
                Variability::Continuous,
                description,
                access,
            )
        }
    }

    /// A continuous Real input.
    pub fn input(
        name: impl Into<Cow<'static, str>>,
        value_reference: u32,
        unit: &'static str,
        description: impl Into<Cow<'static, str>>,
        get: fn(&M) -> f64,
        set: fn(&mut M, f64),
    ) -> Self {
        let access = Access::Real { get, set: Some(set) };
        Self {
            unit,
            ..Self::new(
                name,
                value_reference,
                Causality::Input,
                Variability::Continuous,
                description,
                access,
            )
        }
    }

    /// A fixed Real parameter (see [`Variable::tunable`]).
    pub fn parameter(
        name: &'static str,
        value_reference: u32,
        unit: &'static str,
        description: &'static str,
        get: fn(&M) -> f64,
        set: fn(&mut M, f64),
    ) -> Self {
        let access = Access::Real { get, set: Some(set) };
        Self {
            unit,
            ..Self::fixed_parameter(name, value_reference, description, access)
        }
    }

    fn fixed_parameter(
        name: &'static str,
        value_reference: u32,
        description: &'static str,
        access: Access<M>,
    ) -> Self {
        Self::new(
            name,
            value_reference,
            Causality::Parameter,
            Variability::Fixed,
            description,
            access,
        )
    }

    /// A fixed Integer parameter.
    pub fn integer_parameter(
        name: &'static str,
        value_reference: u32,
        description: &'static str,
        get: fn(&M) -> i32,
        set: fn(&mut M, i32),
    ) -> Self {
        Self::fixed_parameter(
            name,
            value_reference,
            description,
            Access::Integer { get, set: Some(set) },
        )
    }

    /// A fixed Boolean parameter.
    pub fn boolean_parameter(
        name: &'static str,
        value_reference: u32,
        description: &'static str,
        get: fn(&M) -> bool,
        set: fn(&mut M, bool),
    ) -> Self {
        Self::fixed_parameter(
            name,
            value_reference,
            description,
            Access::Boolean { get, set: Some(set) },
        )
    }

    /// With a display unit.
    pub fn display(self, display_unit: &'static str) -> Self {
        Self {
            display_unit: Some(display_unit),
            ..self
        }
    }

    /// With admissible values [min, max], checked on every set.
    pub fn range(self, min: f64, max: f64) -> Self {
        Self {
            min: Some(min),
            max: Some(max),
            ..self
        }
    }

    /// With a lower bound, checked on every set.
    pub fn at_least(self, min: f64) -> Self {
        Self {
            min: Some(min),
            ..self
        }
    }

    /// For an input: accepts a first-order time derivative through `set_slope`.
    pub fn with_slope(self, set_slope: fn(&mut M, f64)) -> Self {
        Self {
            set_slope: Some(set_slope),
            ..self
        }
    }

    /// For an output: depends directly on these inputs (names).
    pub fn feeds_through(self, inputs: impl IntoIterator<Item = &'static str>) -> Self {
        Self {
            feedthrough: inputs.into_iter().collect(),
            ..self
        }
    }

    /// With a place in the linearization.
    pub fn slot(self, slot: Slot) -> Self {
        Self {
            slot: Some(slot),
            ..self
        }
    }

    /// Declares it the time derivative of the continuous state named `state`.
    pub fn derivative_of(self, state: &'static str) -> Self {
        Self {
            derivative_of: Some(state),
            ..self
        }
    }

    /// One of the event indicators (a continuous local).
    pub fn event_indicator(self) -> Self {
        Self {
            event_indicator: true,
            ..self
        }
    }

    /// Changes only at sample instants (a sampled output such as the IMU's).
    pub fn discrete(self) -> Self {
        Self {
            variability: Variability::Discrete,
            ..self
        }
    }

    /// Changeable during the simulation, between steps.
    pub fn tunable(self) -> Self {
        Self {
            variability: Variability::Tunable,
            ..self
        }
    }
}

impl<M: FmuModel> Variable<M> {
    /// The independent variable `time` (s), read from the model's clock
    /// ([`FmuModel::time`]). FMI 3.0 requires one; the importer advances it
    /// (fmi2SetTime, fmi2DoStep), so it is never set through the table.
    pub fn time(value_reference: u32) -> Self {
        let access = Access::Real {
            get: M::time,
            set: None,
        };
        Self {
            unit: "s",
            independent: true,
            ..Self::new(
                "time",
                value_reference,
                Causality::Local,
                Variability::Continuous,
                "Simulation time",
                access,
            )
        }
    }
}

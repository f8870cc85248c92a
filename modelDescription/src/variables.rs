//! `ModelVariables`: scalar variables and their typed attributes.

use serde::{Serialize, Serializer};

use crate::lexical::opt_f64;

/// `ModelVariables` element.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct ModelVariables {
    /// The `ScalarVariable` children (the schema requires at least one). A variable's
    /// 1-based position in this list is its index in `ModelStructure`.
    #[serde(rename = "ScalarVariable")]
    pub variables: Vec<ScalarVariable>,
}

impl ModelVariables {
    /// The 1-based index (as used by `ModelStructure` and `derivative`) of the
    /// variable called `name`.
    pub fn index_of(&self, name: &str) -> Option<u32> {
        let position = self.variables.iter().position(|v| v.name == name)?;
        u32::try_from(position + 1).ok()
    }
}

/// A `ScalarVariable`.
///
/// ```
/// use model_description::*;
///
/// let mass = ScalarVariable::new(
///     "mass",
///     1,
///     RealVariable { unit: Some("kg".into()), start: Some(1.5), ..Default::default() },
/// )
/// .with_description("Total mass")
/// .with_causality(Causality::Parameter)
/// .with_variability(Variability::Fixed)
/// .with_initial(Initial::Exact);
/// # assert_eq!(mass.causality, Some(Causality::Parameter));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScalarVariable {
    /// `name` (unique).
    pub name: String,
    /// `valueReference`: in FMI 2.0 unique per base type (Real, Integer, Boolean, String).
    pub value_reference: u32,
    /// The value reference FMI 3.0 writes, where it is not `value_reference`: FMI 3.0
    /// wants value references unique across all types, so variables of different
    /// types that share an FMI 2.0 value reference need their own there.
    pub fmi3_value_reference: Option<u32>,
    /// `description`.
    pub description: Option<String>,
    /// `causality` (schema default: local).
    pub causality: Option<Causality>,
    /// `variability` (schema default: continuous, which Integer/Boolean/String must not use).
    pub variability: Option<Variability>,
    /// `initial` (default depends on causality and variability; never on inputs).
    pub initial: Option<Initial>,
    /// `canHandleMultipleSetPerTimeInstant` (Model Exchange inputs only).
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// The type child element (`Real`, `Integer`, ...) of FMI 2.0; in FMI 3.0 the
    /// element itself (`Float64`, `Int32`, ...), its attributes beside the ones above.
    pub kind: VariableType,
}

/// The attributes of a variable that both versions write, with its value reference
/// in the version being written.
#[derive(Serialize)]
pub(crate) struct Attributes<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    description: Option<&'a String>,
    #[serde(rename = "@causality", skip_serializing_if = "Option::is_none")]
    causality: Option<Causality>,
    #[serde(rename = "@variability", skip_serializing_if = "Option::is_none")]
    variability: Option<Variability>,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<Initial>,
    #[serde(
        rename = "@canHandleMultipleSetPerTimeInstant",
        skip_serializing_if = "Option::is_none"
    )]
    can_handle_multiple_set_per_time_instant: Option<bool>,
}

impl<'a> Attributes<'a> {
    /// The attributes of `v`, with `value_reference` as its value reference.
    pub(crate) fn of(v: &'a ScalarVariable, value_reference: u32) -> Self {
        Self {
            name: &v.name,
            value_reference,
            description: v.description.as_ref(),
            causality: v.causality,
            variability: v.variability,
            initial: v.initial,
            can_handle_multiple_set_per_time_instant: v.can_handle_multiple_set_per_time_instant,
        }
    }
}

/// The FMI 2.0 `ScalarVariable`: the attributes, then the type child.
impl Serialize for ScalarVariable {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Fmi2<'a> {
            #[serde(flatten)]
            attributes: Attributes<'a>,
            #[serde(rename = "$value")]
            kind: &'a VariableType,
        }
        Fmi2 {
            attributes: Attributes::of(self, self.value_reference),
            kind: &self.kind,
        }
        .serialize(serializer)
    }
}

impl ScalarVariable {
    /// A variable with only name, value reference and type set; `kind` may be any of
    /// the `*Variable` structs, e.g. `RealVariable::default()`.
    pub fn new(name: impl Into<String>, value_reference: u32, kind: impl Into<VariableType>) -> Self {
        Self {
            name: name.into(),
            value_reference,
            kind: kind.into(),
            ..Self::default()
        }
    }

    /// Sets `description` (builder style).
    pub fn with_description(mut self, description: impl Into<String>) -> Self {
        self.description = Some(description.into());
        self
    }

    /// Sets `causality` (builder style).
    pub fn with_causality(mut self, causality: Causality) -> Self {
        self.causality = Some(causality);
        self
    }

    /// Sets `variability` (builder style).
    pub fn with_variability(mut self, variability: Variability) -> Self {
        self.variability = Some(variability);
        self
    }

    /// Sets `initial` (builder style).
    pub fn with_initial(mut self, initial: Initial) -> Self {
        self.initial = Some(initial);
        self
    }
}

/// `causality` of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    /// `"parameter"`: independent parameter, set by the environment.
    Parameter,
    /// `"calculatedParameter"`: computed from parameters during initialization.
    CalculatedParameter,
    /// `"input"`.
    Input,
    /// `"output"`.
    Output,
    /// `"local"`.
    Local,
    /// `"independent"`: the independent variable (time); at most one, Real, no start.
    Independent,
}

/// `variability` of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Variability {
    /// `"constant"`.
    Constant,
    /// `"fixed"`: constant after initialization.
    Fixed,
    /// `"tunable"`: changes only at event instants (parameters).
    Tunable,
    /// `"discrete"`: changes only at event instants.
    Discrete,
    /// `"continuous"`: Real only.
    Continuous,
}

/// `initial` of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Initial {
    /// `"exact"`: initialized with the start value.
    Exact,
    /// `"approx"`: start value is an iteration guess.
    Approx,
    /// `"calculated"`: computed; no start value allowed.
    Calculated,
}

/// The type child of a [`ScalarVariable`]; the variant name is the element name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum VariableType {
    /// `<Real .../>`.
    Real(RealVariable),
    /// `<Integer .../>`.
    Integer(IntegerVariable),
    /// `<Boolean .../>`.
    Boolean(BooleanVariable),
    /// `<String .../>`.
    String(StringVariable),
    /// `<Enumeration .../>`.
    Enumeration(EnumerationVariable),
}

impl Default for VariableType {
    fn default() -> Self {
        Self::Real(RealVariable::default())
    }
}

/// Attributes of a Real variable.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct RealVariable {
    /// `declaredType`, a `SimpleType` name.
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    /// `quantity`.
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `unit`, defined in `UnitDefinitions`.
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// `displayUnit`, a display unit of `unit`.
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<String>,
    /// `relativeQuantity`.
    #[serde(rename = "@relativeQuantity", skip_serializing_if = "Option::is_none")]
    pub relative_quantity: Option<bool>,
    /// `min`.
    #[serde(
        rename = "@min",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub min: Option<f64>,
    /// `max` (>= min).
    #[serde(
        rename = "@max",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub max: Option<f64>,
    /// `nominal` (> 0).
    #[serde(
        rename = "@nominal",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub nominal: Option<f64>,
    /// `unbounded`.
    #[serde(rename = "@unbounded", skip_serializing_if = "Option::is_none")]
    pub unbounded: Option<bool>,
    /// `start`.
    #[serde(
        rename = "@start",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub start: Option<f64>,
    /// `derivative`: 1-based index of the state this variable is the derivative of
    /// (FMI 3.0 writes the state's value reference instead).
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    pub derivative: Option<u32>,
    /// `reinit` (Model Exchange states only).
    #[serde(rename = "@reinit", skip_serializing_if = "Option::is_none")]
    pub reinit: Option<bool>,
}

/// Attributes of an Integer variable.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct IntegerVariable {
    /// `declaredType`, a `SimpleType` name.
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    /// `quantity`.
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max` (>= min).
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// `start`.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// Attributes of a Boolean variable.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct BooleanVariable {
    /// `declaredType`, a `SimpleType` name.
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

/// Attributes of a String variable.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct StringVariable {
    /// `declaredType`, a `SimpleType` name.
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

/// Attributes of an Enumeration variable.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct EnumerationVariable {
    /// `declaredType` (required): the `SimpleType` holding the items.
    #[serde(rename = "@declaredType")]
    pub declared_type: String,
    /// `quantity`.
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max` (>= min).
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// `start`, an item value.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

macro_rules! into_variable_type {
    ($($variant:ident($ty:ty)),*) => {$(
        impl From<$ty> for VariableType {
            fn from(value: $ty) -> Self {
                Self::$variant(value)
            }
        }
    )*};
}

into_variable_type!(
    Real(RealVariable),
    Integer(IntegerVariable),
    Boolean(BooleanVariable),
    String(StringVariable),
    Enumeration(EnumerationVariable)
);

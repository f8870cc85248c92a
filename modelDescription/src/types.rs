//! `TypeDefinitions`: simple types that variables reference by `declaredType`.

use serde::Serialize;

use crate::lexical::opt_f64;

/// `TypeDefinitions` element.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct TypeDefinitions {
    /// The `SimpleType` children (the schema requires at least one).
    #[serde(rename = "SimpleType")]
    pub simple_types: Vec<SimpleType>,
}

/// A `SimpleType`: a named type with exactly one base-type child.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimpleType {
    /// `name`, referenced by variables' `declaredType`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `description`.
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The base-type child element.
    #[serde(rename = "$value")]
    pub kind: SimpleTypeKind,
}

/// The base-type child of a [`SimpleType`]; the variant name is the element name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum SimpleTypeKind {
    /// `<Real .../>`.
    Real(RealType),
    /// `<Integer .../>`.
    Integer(IntegerType),
    /// `<Boolean/>`.
    Boolean,
    /// `<String/>`.
    String,
    /// `<Enumeration ...>` with its items.
    Enumeration(EnumerationType),
}

/// Attributes of a Real simple type (`fmi2RealAttributes`).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct RealType {
    /// `quantity`, e.g. `"Angle"`.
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
}

/// Attributes of an Integer simple type.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct IntegerType {
    /// `quantity`.
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max` (>= min).
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
}

/// An Enumeration simple type: its items.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct EnumerationType {
    /// `quantity`.
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// The `Item` children (the schema requires at least one).
    #[serde(rename = "Item")]
    pub items: Vec<Item>,
}

/// An enumeration `Item`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct Item {
    /// `name`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `value` (unique within the enumeration).
    #[serde(rename = "@value")]
    pub value: i32,
    /// `description`.
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

impl Item {
    /// An item with a description.
    pub fn new(name: impl Into<String>, value: i32, description: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            value,
            description: Some(description.into()),
        }
    }
}

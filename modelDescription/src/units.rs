//! `UnitDefinitions`: units, their SI base-unit exponents and display units.

use serde::Serialize;

use crate::lexical::{is_zero, opt_f64};

/// `UnitDefinitions` element.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct UnitDefinitions {
    /// The `Unit` children (the schema requires at least one).
    #[serde(rename = "Unit")]
    pub units: Vec<Unit>,
}

/// A `Unit`, e.g. `"rad/s"`, optionally with its base-unit definition and display units.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Unit {
    /// `name`, the unit string used by variables' `unit` attributes.
    #[serde(rename = "@name")]
    pub name: String,
    /// `BaseUnit`: value in SI base units = `factor` * value + `offset`.
    #[serde(rename = "BaseUnit", skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
    /// `DisplayUnit` children, usable as `displayUnit` of variables in this unit.
    #[serde(rename = "DisplayUnit", skip_serializing_if = "Vec::is_empty")]
    pub display_units: Vec<DisplayUnit>,
}

impl Unit {
    /// A unit with a base-unit definition and no display units.
    pub fn new(name: impl Into<String>, base_unit: BaseUnit) -> Self {
        Self {
            name: name.into(),
            base_unit: Some(base_unit),
            display_units: Vec::new(),
        }
    }

    /// Adds a display unit (builder style).
    pub fn with_display_unit(mut self, display_unit: DisplayUnit) -> Self {
        self.display_units.push(display_unit);
        self
    }
}

/// `BaseUnit`: exponents of the SI base units (zero exponents are omitted), plus
/// `factor` and `offset` (omitted when `None`; the schema defaults are 1 and 0).
///
/// For example N = kg m s^-2 is `BaseUnit { kg: 1, m: 1, s: -2, ..Default::default() }`.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct BaseUnit {
    /// Exponent of kilogram.
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    pub kg: i32,
    /// Exponent of metre.
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    pub m: i32,
    /// Exponent of second.
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    pub s: i32,
    /// Exponent of ampere.
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    pub a: i32,
    /// Exponent of kelvin.
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    pub k: i32,
    /// Exponent of mole.
    #[serde(rename = "@mol", skip_serializing_if = "is_zero")]
    pub mol: i32,
    /// Exponent of candela.
    #[serde(rename = "@cd", skip_serializing_if = "is_zero")]
    pub cd: i32,
    /// Exponent of radian.
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    pub rad: i32,
    /// `factor`.
    #[serde(
        rename = "@factor",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub factor: Option<f64>,
    /// `offset`.
    #[serde(
        rename = "@offset",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub offset: Option<f64>,
}

/// A `DisplayUnit`: value in display unit = `factor` * value in unit + `offset`.
///
/// E.g. `"deg"` for unit `"rad"` has factor `180/pi = 57.29577951308232`.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct DisplayUnit {
    /// `name`, e.g. `"deg"`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `factor` (schema default 1).
    #[serde(
        rename = "@factor",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub factor: Option<f64>,
    /// `offset` (schema default 0).
    #[serde(
        rename = "@offset",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub offset: Option<f64>,
}

impl DisplayUnit {
    /// A display unit with the given factor and no offset.
    pub fn new(name: impl Into<String>, factor: f64) -> Self {
        Self {
            name: name.into(),
            factor: Some(factor),
            offset: None,
        }
    }
}

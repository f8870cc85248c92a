//! FMI 3.0 `ModelVariables`: one element per variable, named after its type, with
//! the shared attributes and its type's attributes inline.

use std::collections::HashMap;

use serde::Serialize;

use crate::variables::Attributes;
use crate::{BooleanVariable, Error, IntegerVariable, ModelVariables, RealVariable, VariableType};

/// The FMI 3.0 value reference of every variable, by its 1-based index, checked
/// unique across all types as FMI 3.0 requires.
pub(crate) struct ValueReferences(Vec<u32>);

impl ValueReferences {
    pub(crate) fn of(variables: &ModelVariables) -> Result<Self, Error> {
        let mut seen = HashMap::new();
        let mut references = Vec::with_capacity(variables.variables.len());
        for v in &variables.variables {
            let vr = v.fmi3_value_reference.unwrap_or(v.value_reference);
            if let Some(other) = seen.insert(vr, &v.name) {
                return Err(Error::model(format!(
                    "{} and {other} have the same FMI 3.0 value reference {vr}: FMI 3.0 wants them unique \
                     across all types (set fmi3_value_reference)",
                    v.name
                )));
            }
            references.push(vr);
        }
        Ok(Self(references))
    }

    /// The value reference of the variable with the 1-based `index`.
    pub(crate) fn at(&self, index: u32) -> Result<u32, Error> {
        let position = (index as usize).checked_sub(1);
        position
            .and_then(|p| self.0.get(p))
            .copied()
            .ok_or_else(|| Error::model(format!("index {index} names no variable")))
    }
}

/// One variable: the shared attributes and those of its type.
#[derive(Serialize)]
pub(crate) struct Typed<'a, T> {
    #[serde(flatten)]
    attributes: Attributes<'a>,
    #[serde(flatten)]
    kind: T,
}

/// A variable of FMI 3.0; the variant name is the element name.
#[derive(Serialize)]
pub(crate) enum Variable<'a> {
    Float64(Typed<'a, RealVariable>),
    Int32(Typed<'a, &'a IntegerVariable>),
    Boolean(Typed<'a, &'a BooleanVariable>),
}

/// `ModelVariables` of FMI 3.0.
#[derive(Serialize)]
pub(crate) struct Variables<'a> {
    #[serde(rename = "$value")]
    variables: Vec<Variable<'a>>,
}

impl<'a> Variables<'a> {
    pub(crate) fn of(model: &'a ModelVariables, references: &ValueReferences) -> Result<Self, Error> {
        let variables = model
            .variables
            .iter()
            .zip(&references.0)
            .map(|(v, &vr)| {
                let attributes = Attributes::of(v, vr);
                Ok(match &v.kind {
                    // `derivative` names the state by its value reference here.
                    VariableType::Real(real) => Variable::Float64(Typed {
                        attributes,
                        kind: RealVariable {
                            derivative: real.derivative.map(|i| references.at(i)).transpose()?,
                            ..real.clone()
                        },
                    }),
                    VariableType::Integer(integer) => Variable::Int32(Typed {
                        attributes,
                        kind: integer,
                    }),
                    VariableType::Boolean(boolean) => Variable::Boolean(Typed {
                        attributes,
                        kind: boolean,
                    }),
                    VariableType::String(_) | VariableType::Enumeration(_) => {
                        return Err(Error::model(format!(
                            "{}: the FMI 3.0 rendering has no String or Enumeration variables",
                            v.name
                        )))
                    }
                })
            })
            .collect::<Result<_, Error>>()?;
        Ok(Self { variables })
    }
}

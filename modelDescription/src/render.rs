//! Rendering to XML, plus the serde helpers the types use for FMI's lexical forms.

use std::fmt;

use serde::{Serialize, Serializer};

use crate::FmiModelDescription;

/// Error returned by [`to_xml`] and [`to_xml_fmi3`]: quick-xml cannot serialize the
/// model description, or the model holds something the version cannot express.
#[derive(Debug)]
pub struct Error(Cause);

#[derive(Debug)]
enum Cause {
    Xml(quick_xml::SeError),
    Model(String),
}

impl Error {
    /// A model that the version being rendered cannot express, with the reason.
    pub(crate) fn model(reason: impl Into<String>) -> Self {
        Self(Cause::Model(reason.into()))
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Cause::Xml(e) => write!(f, "cannot render modelDescription.xml: {e}"),
            Cause::Model(reason) => write!(f, "cannot render modelDescription.xml: {reason}"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.0 {
            Cause::Xml(e) => Some(e),
            Cause::Model(_) => None,
        }
    }
}

/// Renders `md` as a complete FMI 2.0 `modelDescription.xml`: the XML declaration,
/// then the `fmiModelDescription` element indented by two spaces, ending with a newline.
///
/// The output depends only on `md` (same input, same bytes). Attribute values are
/// escaped (`&`, `<`, `>`, `"`); note that XML parsers normalize a line break inside
/// an attribute value to a space. The FMI 3.0 parts of the model
/// (`fmi3_model_exchange`, `fmi3_co_simulation`, `ModelStructure::event_indicators`,
/// `ScalarVariable::fmi3_value_reference`) are not written.
pub fn to_xml(md: &FmiModelDescription) -> Result<String, Error> {
    write(md)
}

/// Renders `md` as an FMI 3.0 `modelDescription.xml`, laid out as [`to_xml`] lays
/// out FMI 2.0, from the same model: `guid` becomes `instantiationToken`, each
/// variable an element of its type (`Float64`, `Int32`, `Boolean`) with the
/// attributes inline, `derivative` and `ModelStructure` refer to value references
/// instead of indices, the interface elements are `fmi3_model_exchange` and
/// `fmi3_co_simulation`, and `ModelStructure` lists the event indicators.
///
/// Fails if two variables share a value reference (FMI 3.0 wants them unique across
/// all types; see `ScalarVariable::fmi3_value_reference`), or the model has what
/// this rendering does not support: `TypeDefinitions`, String and Enumeration variables.
pub fn to_xml_fmi3(md: &FmiModelDescription) -> Result<String, Error> {
    write(&crate::fmi3::document(md)?)
}

/// The XML declaration and `document` as the `fmiModelDescription` element.
fn write(document: &impl Serialize) -> Result<String, Error> {
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    // The root name is given here: a document with flattened attributes serializes as a map.
    let mut ser = quick_xml::se::Serializer::with_root(&mut xml, Some("fmiModelDescription"))
        .map_err(|e| Error(Cause::Xml(e)))?;
    ser.indent(' ', 2);
    document.serialize(ser).map_err(|e| Error(Cause::Xml(e)))?;
    xml.push('\n');
    Ok(xml)
}

/// Formats an `f64` as an `xs:double` that parses back to exactly the same value.
///
/// Uses Rust's shortest round-trip representation: positional (`6.38`, `0.0001355525`)
/// for magnitudes in `[1e-5, 1e15)` and zero, scientific (`1e-300`, `6.02e23`)
/// otherwise; non-finite values become `NaN`, `INF` and `-INF`.
pub fn format_f64(value: f64) -> String {
    if value.is_nan() {
        "NaN".to_owned()
    } else if value.is_infinite() {
        if value > 0.0 { "INF" } else { "-INF" }.to_owned()
    } else if value == 0.0 || (1e-5..1e15).contains(&value.abs()) {
        value.to_string()
    } else {
        format!("{value:e}")
    }
}

/// Serializes an optional `f64` attribute with [`format_f64`].
pub(crate) fn opt_f64<S: Serializer>(value: &Option<f64>, serializer: S) -> Result<S::Ok, S::Error> {
    match value {
        Some(v) => serializer.serialize_str(&format_f64(*v)),
        None => serializer.serialize_none(),
    }
}

/// Serializes an optional list attribute as space-separated items (`xs:list`);
/// `Some(vec![])` becomes the empty string.
pub(crate) fn opt_list<T: fmt::Display, S: Serializer>(
    value: &Option<Vec<T>>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    match value {
        Some(items) => {
            let items: Vec<String> = items.iter().map(T::to_string).collect();
            serializer.serialize_str(&items.join(" "))
        }
        None => serializer.serialize_none(),
    }
}

/// `skip_serializing_if` predicate for exponents that default to zero.
pub(crate) fn is_zero(value: &i32) -> bool {
    *value == 0
}

#[cfg(test)]
mod tests {
    use super::format_f64;

    #[test]
    fn doubles_are_shortest_and_exact() {
        for (value, text) in [
            (1.355525e-4, "0.0001355525"),
            (0.1 + 0.2, "0.30000000000000004"),
            (1e-300, "1e-300"),
            (6.02e23, "6.02e23"),
            (6.38, "6.38"),
            (1.0, "1"),
            (-2.5e-7, "-2.5e-7"),
            (0.0, "0"),
            (-0.0, "-0"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (5e-324, "5e-324"),
            (57.29577951308232, "57.29577951308232"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "INF"),
            (f64::NEG_INFINITY, "-INF"),
        ] {
            assert_eq!(format_f64(value), text);
            if value.is_finite() {
                assert_eq!(text.parse::<f64>().unwrap().to_bits(), value.to_bits(), "{text}");
            }
        }
    }
}

//! Rendering a model description to XML, as FMI 2.0 and as FMI 3.0.

use serde::Serialize;

use crate::error::Error;
use crate::FmiModelDescription;

/// Renders `md` as a complete FMI 2.0 `modelDescription.xml`: the XML declaration,
/// then the `fmiModelDescription` element indented by two spaces, ending with a newline.
///
/// The independent variable is left implicit, as FMI 2.0 allows, where it is
/// what the implicit one would be (`time`, in s) and nothing refers to it: see
/// [`crate::fmi2`]. The output depends only on `md` (same input, same bytes). Attribute values are
/// escaped (`&`, `<`, `>`, `"`); note that XML parsers normalize a line break inside
/// an attribute value to a space. The FMI 3.0 parts of the model
/// (`fmi3_model_exchange`, `fmi3_co_simulation`, `ModelStructure::event_indicators`,
/// `ScalarVariable::fmi3_value_reference`) are not written.
pub fn to_xml(md: &FmiModelDescription) -> Result<String, Error> {
    write(&*crate::fmi2::with_implicit_time(md))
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
    let mut ser =
        quick_xml::se::Serializer::with_root(&mut xml, Some("fmiModelDescription")).map_err(Error::xml)?;
    ser.indent(' ', 2);
    document.serialize(ser).map_err(Error::xml)?;
    xml.push('\n');
    Ok(xml)
}

//! The error of rendering a model description.

use std::fmt;

/// Error returned by [`to_xml`](crate::to_xml) and [`to_xml_fmi3`](crate::to_xml_fmi3):
/// quick-xml cannot serialize the model description, or the model holds something
/// the version cannot express.
#[derive(Debug)]
pub struct Error(Cause);

#[derive(Debug)]
enum Cause {
    Xml(quick_xml::SeError),
    Model(String),
}

impl Error {
    /// quick-xml could not serialize the document.
    pub(crate) fn xml(e: quick_xml::SeError) -> Self {
        Self(Cause::Xml(e))
    }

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

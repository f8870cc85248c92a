//! The importer's logger callback of either version, the log categories,
//! and FMI 2.0's `"%s"` formatting.

use std::ffi::{CStr, CString};

use super::states::Version;
use super::status::Status;
pub use crate::variables::Category;

/// The category a message of `status` belongs to.
fn category_of(status: Status) -> Category {
    match status {
        Status::Warning => Category::StatusWarning,
        Status::Discard => Category::StatusDiscard,
        Status::Error => Category::StatusError,
        Status::Fatal => Category::StatusFatal,
        _ => Category::Events,
    }
}

/// Sends messages to the importer's callback, filtered by category.
///
/// Problems (warning, discard, error, fatal) are always reported unless the
/// importer switched their category off with fmi2SetDebugLogging; logEvents
/// and logAll follow `loggingOn` of fmi2Instantiate.
#[derive(Debug)]
pub struct Logger {
    sink: Box<dyn LogSink>,
    version: Version,
    enabled: [bool; Category::ALL.len()],
}

/// Where a logger's messages go: the importer's callback, whose signature is
/// its FMI version's, wrapped by that version's C layer (`fmi2::log_sink`,
/// `fmi3::log_sink`), so that this module names neither.
pub trait LogSink: std::fmt::Debug {
    /// Sends one message to the importer (both strings NUL-terminated).
    fn send(&self, status: Status, category: &CStr, message: &CStr);
}

impl Logger {
    /// A logger of an instance created through `version`, sending to `sink`,
    /// with logEvents and logAll as `logging_on` says.
    pub fn with_sink(sink: Box<dyn LogSink>, version: Version, logging_on: bool) -> Self {
        let mut logger = Self {
            sink,
            version,
            enabled: [true; Category::ALL.len()],
        };
        logger.set_debug_logging(logging_on);
        logger
    }

    /// The FMI version whose callback this logger calls.
    #[inline]
    pub fn version(&self) -> Version {
        self.version
    }

    /// fmi2SetDebugLogging / fmi3SetDebugLogging with no categories (and
    /// `loggingOn` of instantiation): every category on, or off. Off, FMI
    /// 2.0 still reports warnings and discards (its categories can be
    /// switched off by name); FMI 3.0 only errors and fatal errors (2.2.3:
    /// "If loggingOn is false ... the FMU must not call logMessage, except
    /// for fmi3Error and fmi3Fatal").
    pub fn set_debug_logging(&mut self, on: bool) {
        let version = self.version;
        for (enabled, category) in self.enabled.iter_mut().zip(Category::ALL) {
            *enabled = on
                || match category {
                    Category::Events | Category::All => false,
                    Category::StatusWarning | Category::StatusDiscard => version == Version::Fmi2,
                    Category::StatusError | Category::StatusFatal => true,
                };
        }
    }

    /// fmi2SetDebugLogging with named categories.
    pub fn set_category(&mut self, category: Category, on: bool) {
        self.enabled[category as usize] = on;
    }

    /// Whether messages of `category` reach the callback.
    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category as usize] || self.enabled[Category::All as usize]
    }

    /// Logs `message` with `status`, in the category of the status.
    pub fn log(&self, status: Status, message: &str) {
        self.log_in(category_of(status), status, message);
    }

    /// Logs `message` in `category`, if enabled.
    pub fn log_in(&self, category: Category, status: Status, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let category = to_c_string(category.name());
        let message = to_c_string(message);
        self.sink.send(status, &category, &message);
    }
}

/// `text` as a C string, NULs written as `\0`.
pub fn to_c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).expect("NULs were replaced")
}

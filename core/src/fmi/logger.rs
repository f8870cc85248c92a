//! The importer's logger callback of either version, the log categories,
//! and FMI 2.0's `"%s"` formatting.

use std::ffi::{c_char, CString};

use super::states::Version;
use super::status::Status;
use crate::fmi2::types::{fmi2CallbackLogger, fmi2ComponentEnvironment};
use crate::fmi3::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback};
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
    sink: Sink,
    enabled: [bool; Category::ALL.len()],
}

/// Where messages go: each version's callback has its own signature.
#[derive(Debug)]
enum Sink {
    /// printf-style, with the instance's name.
    Fmi2 {
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
    },
    /// The message as it is; the environment identifies the instance.
    Fmi3 {
        callback: fmi3LogMessageCallback,
        environment: fmi3InstanceEnvironment,
    },
}

impl Logger {
    /// A logger for one FMI 2.0 instance.
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let sink = Sink::Fmi2 {
            callback,
            environment,
            instance_name: to_c_string(instance_name),
        };
        Self::with_sink(sink, logging_on)
    }

    /// A logger for one FMI 3.0 instance; the callback may be NULL.
    pub fn fmi3(
        callback: fmi3LogMessageCallback,
        environment: fmi3InstanceEnvironment,
        logging_on: bool,
    ) -> Self {
        Self::with_sink(
            Sink::Fmi3 {
                callback,
                environment,
            },
            logging_on,
        )
    }

    fn with_sink(sink: Sink, logging_on: bool) -> Self {
        let mut logger = Self {
            sink,
            enabled: [true; Category::ALL.len()],
        };
        logger.set_debug_logging(logging_on);
        logger
    }

    /// The FMI version whose callback this logger calls.
    #[inline]
    pub fn version(&self) -> Version {
        match self.sink {
            Sink::Fmi2 { .. } => Version::Fmi2,
            Sink::Fmi3 { .. } => Version::Fmi3,
        }
    }

    /// fmi2SetDebugLogging with no categories: debug messages on or off;
    /// problems stay reported.
    pub fn set_debug_logging(&mut self, on: bool) {
        for (enabled, category) in self.enabled.iter_mut().zip(Category::ALL) {
            *enabled = on || !matches!(category, Category::Events | Category::All);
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
        match &self.sink {
            Sink::Fmi2 {
                callback: Some(callback),
                environment,
                instance_name,
            } => {
                // SAFETY: the callback was supplied by the importer for
                // exactly this use; every string is NUL-terminated and
                // outlives the call, and the message goes in as an argument
                // to "%s", never as the format.
                unsafe {
                    callback(
                        *environment,
                        instance_name.as_ptr(),
                        status.into(),
                        category.as_ptr(),
                        c"%s".as_ptr() as *const c_char,
                        message.as_ptr(),
                    );
                }
            }
            Sink::Fmi3 {
                callback: Some(callback),
                environment,
            } => {
                // SAFETY: as above; FMI 3.0 takes the message as it is.
                unsafe { callback(*environment, status, category.as_ptr(), message.as_ptr()) }
            }
            _ => {}
        }
    }
}

fn to_c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).expect("NULs were replaced")
}

//! The importer's logger callback, the log categories, and `"%s"` formatting.

use std::ffi::{c_char, CString};

use super::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};
pub use crate::variables::Category;

/// The category a message of `status` belongs to.
fn category_of(status: fmi2Status) -> Category {
    match status {
        fmi2Status::fmi2Warning => Category::StatusWarning,
        fmi2Status::fmi2Discard => Category::StatusDiscard,
        fmi2Status::fmi2Error => Category::StatusError,
        fmi2Status::fmi2Fatal => Category::StatusFatal,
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
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    /// A logger for one instance.
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let mut logger = Self {
            callback,
            environment,
            instance_name: to_c_string(instance_name),
            enabled: [true; Category::ALL.len()],
        };
        logger.set_debug_logging(logging_on);
        logger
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
    pub fn log(&self, status: fmi2Status, message: &str) {
        self.log_in(category_of(status), status, message);
    }

    /// Logs `message` in `category`, if enabled.
    pub fn log_in(&self, category: Category, status: fmi2Status, message: &str) {
        let Some(callback) = self.callback else { return };
        if !self.is_enabled(category) {
            return;
        }
        let category = to_c_string(category.name());
        let message = to_c_string(message);
        // SAFETY: the callback was supplied by the importer for exactly this
        // use; every string is NUL-terminated and outlives the call, and the
        // message goes in as an argument to "%s", never as the format.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr() as *const c_char,
                message.as_ptr(),
            );
        }
    }
}

fn to_c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).expect("NULs were replaced")
}

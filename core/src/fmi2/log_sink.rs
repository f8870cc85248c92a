//! The FMI 2.0 logger callback as a [`LogSink`]: printf-style, with the
//! instance's name.

use std::ffi::{c_char, CStr, CString};

use crate::fmi::logger::{to_c_string, LogSink, Logger};
use crate::fmi::states::Version;
use crate::fmi::status::Status;
use crate::fmi2::types::{fmi2CallbackLogger, fmi2ComponentEnvironment};

/// The importer's `fmi2CallbackFunctions.logger`, its environment and the
/// instance's name; no callback: messages are dropped.
#[derive(Debug)]
struct Fmi2Sink {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
}

impl LogSink for Fmi2Sink {
    fn send(&self, status: Status, category: &CStr, message: &CStr) {
        let Some(callback) = self.callback else {
            return;
        };
        // SAFETY: the callback was supplied by the importer for exactly this
        // use; every string is NUL-terminated and outlives the call, and the
        // message goes in as an argument to "%s", never as the format.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status.into(),
                category.as_ptr(),
                c"%s".as_ptr() as *const c_char,
                message.as_ptr(),
            );
        }
    }
}

impl Logger {
    /// A logger for one FMI 2.0 instance.
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let sink = Fmi2Sink {
            callback,
            environment,
            instance_name: to_c_string(instance_name),
        };
        Self::with_sink(Box::new(sink), Version::Fmi2, logging_on)
    }
}

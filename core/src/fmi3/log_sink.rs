//! The FMI 3.0 logger callback as a [`LogSink`]: the message as it is; the
//! environment identifies the instance.

use std::ffi::CStr;

use crate::fmi::logger::{LogSink, Logger};
use crate::fmi::states::Version;
use crate::fmi::status::Status;
use crate::fmi3::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback};

/// The importer's `logMessage` callback and its environment; NULL: messages
/// are dropped.
#[derive(Debug)]
struct Fmi3Sink {
    callback: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
}

impl LogSink for Fmi3Sink {
    fn send(&self, status: Status, category: &CStr, message: &CStr) {
        if let Some(callback) = self.callback {
            // SAFETY: the callback was supplied by the importer for exactly
            // this use; both strings are NUL-terminated and outlive the call.
            unsafe { callback(self.environment, status, category.as_ptr(), message.as_ptr()) }
        }
    }
}

impl Logger {
    /// A logger for one FMI 3.0 instance; the callback may be NULL.
    pub fn fmi3(
        callback: fmi3LogMessageCallback,
        environment: fmi3InstanceEnvironment,
        logging_on: bool,
    ) -> Self {
        let sink = Fmi3Sink {
            callback,
            environment,
        };
        Self::with_sink(Box::new(sink), Version::Fmi3, logging_on)
    }
}

//! For the FMI 3.0 tests: a log message callback for the exported `fmi3*`
//! functions that records every message (FMI 3.0's callback has no varargs:
//! `fmi3LogMessageCallback(instanceEnvironment, status, category, message)`),
//! and, in `fuzz`, what the FMI 2.0 and 3.0 fuzz drivers share.

#![allow(dead_code)]

pub mod fuzz;

use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr};

use hexacopter::fmi3::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status, fmi3String};

/// One message the FMU logged.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Msg3 {
    /// The status passed.
    pub status: fmi3Status,
    /// The category passed ("<NULL>" for a NULL pointer).
    pub category: String,
    /// The message.
    pub text: String,
}

/// What an instance's callback received; the instance environment points here.
#[derive(Debug, Default)]
pub struct Log3 {
    /// Every message, in order.
    pub messages: RefCell<Vec<Msg3>>,
}

impl Log3 {
    /// Removes and returns everything logged so far.
    pub fn take(&self) -> Vec<Msg3> {
        std::mem::take(&mut *self.messages.borrow_mut())
    }

    /// The instance environment that makes the callback record here.
    pub fn environment(&self) -> fmi3InstanceEnvironment {
        self as *const Log3 as *mut c_void
    }
}

fn text(p: *const c_char) -> String {
    if p.is_null() {
        return "<NULL>".into();
    }
    // SAFETY: the FMU passes NUL-terminated strings that live for the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The callback. Never panics (a panic must not unwind into the FMU's frame).
///
/// # Safety
/// Called only by the FMU: `env` is NULL or a live `Log3`, the strings are
/// NULL or NUL-terminated.
unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the `&Log3` given as instance environment; the Log3
    // outlives the instance (its owner frees the instance first).
    let log = unsafe { &*(env as *const Log3) };
    let msg = Msg3 {
        status,
        category: text(category),
        text: text(message),
    };
    if let Ok(mut messages) = log.messages.try_borrow_mut() {
        messages.push(msg);
    }
}

/// The recording callback, to pass as `logMessage` with
/// [`Log3::environment`] as `instanceEnvironment`.
pub fn log_message() -> fmi3LogMessageCallback {
    Some(record)
}

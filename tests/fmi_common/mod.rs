//! Shared by `tests/fmi_fuzz.rs` and `tests/threads.rs`: a logger callback for
//! the exported `fmi2*` functions that records every message, and the
//! callback table that hands it to `fmi2Instantiate`.
//!
//! `fmi2CallbackLogger` is C-variadic, and stable Rust cannot define a
//! variadic function. The FMU always calls the logger with the format `"%s"`
//! and exactly one variadic argument, the message (a `char *`). On x86-64
//! System V a variadic pointer argument is passed exactly like a sixth fixed
//! pointer parameter (in `%r9`), so a function with the message as a sixth
//! fixed parameter, transmuted to the variadic type, reads it correctly. The
//! logger checks that the format really is `"%s"`.

#![allow(dead_code)]

use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_void, CStr};

use hexacopter::fmi2::types::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2String,
};

#[cfg(not(all(target_arch = "x86_64", unix)))]
compile_error!("the logger reads the variadic message as a sixth fixed parameter: x86-64 System V only");

/// One message the FMU logged.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Msg {
    /// The fmi2Status passed, as its C int.
    pub status: c_int,
    /// The instance name passed.
    pub instance: String,
    /// The category passed.
    pub category: String,
    /// The format passed (always "%s").
    pub format: String,
    /// The message: the one variadic argument.
    pub text: String,
}

/// What an instance's logger received; the component environment points here.
#[derive(Debug, Default)]
pub struct Log {
    /// Every message, in order.
    pub messages: RefCell<Vec<Msg>>,
}

impl Log {
    /// Removes and returns everything logged so far.
    pub fn take(&self) -> Vec<Msg> {
        std::mem::take(&mut *self.messages.borrow_mut())
    }
}

fn text(p: *const c_char) -> String {
    if p.is_null() {
        return "<NULL>".into();
    }
    // SAFETY: the FMU passes NUL-terminated strings that live for the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The logger, with the variadic message read as a sixth fixed parameter.
/// Never panics (a panic must not unwind into the FMU's C frame).
///
/// # Safety
/// Called only by the FMU: `env` is NULL or the `Log` of [`callbacks`], the
/// strings are NULL or NUL-terminated, and `message` is there when the format is "%s".
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: c_int,
    category: fmi2String,
    format: fmi2String,
    message: fmi2String,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the `&Log` that `callbacks` put into the callback
    // table; the Log outlives the instance (its owner frees the instance first).
    let log = unsafe { &*(env as *const Log) };
    let msg = Msg {
        status,
        instance: text(instance),
        category: text(category),
        format: text(format),
        // Read only when the format says there is one string argument.
        text: if text(format) == "%s" {
            text(message)
        } else {
            "<format is not %s: message not read>".into()
        },
    };
    if let Ok(mut messages) = log.messages.try_borrow_mut() {
        messages.push(msg);
    }
}

type FixedLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, c_int, fmi2String, fmi2String, fmi2String);
type VariadicLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

/// The recording logger as the FMU's logger type.
pub fn logger() -> fmi2CallbackLogger {
    // SAFETY: see the module documentation: on x86-64 SysV the FMU's call
    // `logger(env, name, status, category, "%s", message)` passes `message`
    // where `record` reads its sixth parameter; fmi2Status is a C int enum.
    Some(unsafe { std::mem::transmute::<FixedLogger, VariadicLogger>(record) })
}

/// Callbacks whose logger records into `log`; no memory callbacks
/// (`canNotUseMemoryManagementFunctions="true"`).
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: logger(),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

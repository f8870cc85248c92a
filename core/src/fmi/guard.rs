//! The frame of every exported function: the instance behind the C
//! pointer, the state check, the failure logged as "fmiXxx: reason", and a
//! panic turned into Fatal before it can cross the C boundary.

use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::instance::{CallResult, Instance};
use super::states::{CallTable, State};
use super::status::Status;
use crate::variables::FmuModel;

/// Runs `body` on the instance behind `c` if `call` is legal in its state,
/// logs a failure as "fmiXxx: reason", and turns a panic into Fatal (the
/// instance is left in state Fatal).
///
/// # Safety
/// `c` must be NULL or an instance that this library's fmi2Instantiate or
/// fmi3Instantiate* returned for model `M` and that has not been freed, used
/// by one thread at a time (the standard's contract for every function
/// taking an instance).
#[inline]
pub unsafe fn guard<M: FmuModel, C: CallTable>(
    c: *mut c_void,
    call: C,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> Status {
    let p = c as *mut Instance<M>;
    if p.is_null() {
        return Status::Error;
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a non-null component is one this library returned from
        // an instantiate function and has not freed (the caller's contract).
        let instance = unsafe { &mut *p };
        instance.check_state(call)?;
        body(instance)
    }));
    // SAFETY: as above; the closure's borrow has ended, also after a panic.
    let instance = &mut *p;
    match outcome {
        Ok(Ok(status)) => status,
        Ok(Err(failure)) => {
            instance
                .logger
                .log(failure.status, &format!("{}: {}", call.name(), failure.message));
            failure.status
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            instance.state = State::Fatal;
            instance.logger.log(
                Status::Fatal,
                &format!("{}: internal error (panic: {what})", call.name()),
            );
            Status::Fatal
        }
    }
}

//! The parts of the exported functions that are the same in FMI 2.0 and 3.0
//! once the version's C types are gone: creating and freeing an instance,
//! debug-logging categories, and FMU-state snapshots behind C pointers.
//! Each version's `ffi` calls these inside its guard.

use std::ffi::{c_char, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::c_args::{out, slice, slice_mut, string};
use super::fmu_state::{FmuState, SerializableModel};
use super::instance::{error, CallResult, Failure, Instance};
use super::logger::{Category, Logger};
use super::shared::SharedTable;
use super::states::Interface;
use super::status::Status;
use crate::variables::FmuModel;

/// A new instance of `M` for `interface`, or NULL with the reason logged
/// as "`function`: reason" when the name is empty, the FMU does not offer
/// the interface, or the argument `token` (its C name `token_name`: the
/// GUID or the instantiation token) is not this binary's GUID. Never unwinds.
///
/// # Safety
/// `name` and `token` must be NULL or NUL-terminated strings.
pub unsafe fn instantiate<M: FmuModel>(
    function: &str,
    name: *const c_char,
    interface: Interface,
    (token, token_name): (*const c_char, &str),
    logger: impl FnOnce(&str) -> Logger,
) -> *mut c_void {
    let built = catch_unwind(AssertUnwindSafe(|| {
        let name = string(name, "instanceName").unwrap_or("");
        let logger = logger(name);
        let fail = |reason: String| {
            logger.log(Status::Error, &format!("{function}: {reason}"));
            None
        };
        // "at least one character that is not a white space" (both standards).
        if name.trim().is_empty() {
            return fail("instanceName is NULL, empty or white space only".into());
        }
        let offered = M::INFO.interfaces;
        let offers = match interface {
            Interface::CoSimulation => offered.co_simulation(),
            Interface::ModelExchange => offered.model_exchange(),
        };
        if !offers {
            return fail(format!(
                "{interface:?} is not offered: this FMU offers {} only",
                if offered.co_simulation() {
                    "Co-Simulation"
                } else {
                    "Model Exchange"
                }
            ));
        }
        let table = SharedTable::<M>::acquire();
        let expected = &table.guid;
        match string(token, token_name) {
            Ok(given) if given == expected => {}
            Ok(given) => {
                return fail(format!(
                    "{token_name} {given} does not match this binary's {expected}"
                ))
            }
            Err(e) => return fail(e.message),
        }
        let instance = Box::new(Instance::<M>::with_table(interface, logger, table));
        instance.logger.log_in(
            Category::Events,
            Status::OK,
            &format!("{function}: instantiated {name}"),
        );
        Some(instance)
    }));
    match built {
        Ok(Some(instance)) => Box::into_raw(instance) as *mut c_void,
        _ => std::ptr::null_mut(),
    }
}

/// Frees an instance, also one in state Fatal: its memory is intact (a
/// panic unwinds cleanly), and refusing would leak it.
///
/// # Safety
/// `c` must be NULL or an instance of `M` from this library, not yet freed.
pub unsafe fn free_instance<M: FmuModel>(c: *mut c_void) {
    if !c.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(c as *mut Instance<M>))));
    }
}

/// SetDebugLogging: with no categories, switches debug messages (logEvents,
/// logAll) on or off; otherwise sets each named category, all or none.
///
/// # Safety
/// `categories` must be NULL or point to `n` strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    inst: &mut Instance<M>,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> CallResult {
    if n == 0 {
        inst.logger.set_debug_logging(on);
        return Ok(Status::OK);
    }
    let names = slice(categories, n, "categories")?;
    let mut found = Vec::with_capacity(names.len());
    for &name in names {
        let name = string(name, "category name")?;
        let category = Category::from_name(name).ok_or_else(|| {
            let known: Vec<_> = Category::ALL.iter().map(|c| c.name()).collect();
            error(format!(
                "unknown log category '{name}' (known: {})",
                known.join(", ")
            ))
        })?;
        found.push(category);
    }
    for category in found {
        inst.logger.set_category(category, on);
    }
    Ok(Status::OK)
}

/// The snapshot behind an FMU-state pointer; NULL is an error.
///
/// # Safety
/// A non-null `state` must come from this library's Get or Deserialize FMU
/// state function and not have been freed (the standard's contract).
unsafe fn saved<'a, M: SerializableModel>(state: *mut c_void) -> Result<&'a FmuState<M>, Failure> {
    (state as *const FmuState<M>)
        .as_ref()
        .ok_or_else(|| error("FMUstate is NULL"))
}

/// The snapshot already in an out-argument, to be overwritten in place; None if NULL.
///
/// # Safety
/// As for [`saved`].
unsafe fn existing<'a, M: SerializableModel>(state: *mut c_void) -> Option<&'a mut FmuState<M>> {
    (state as *mut FmuState<M>).as_mut()
}

/// GetFMUState: saves everything that changes during a run. If `*slot` is
/// a snapshot already, it is overwritten in place (the same pointer comes
/// back); if NULL, new memory is allocated.
///
/// # Safety
/// `slot` must be NULL or valid for reads and writes, and `*slot` NULL or a
/// snapshot of this library not yet freed.
pub unsafe fn get_fmu_state<M: SerializableModel>(
    inst: &mut Instance<M>,
    slot: *mut *mut c_void,
) -> CallResult {
    let slot = out(slot, "FMUstate")?;
    match existing(*slot) {
        Some(target) => inst.get_fmu_state_into(target),
        None => *slot = Box::into_raw(inst.get_fmu_state()) as *mut c_void,
    }
    Ok(Status::OK)
}

/// SetFMUState: restores a snapshot of this instance or of another
/// instance of this FMU with the same interface kind.
///
/// # Safety
/// `state` must be NULL or a snapshot of this library not yet freed.
pub unsafe fn set_fmu_state<M: SerializableModel>(inst: &mut Instance<M>, state: *mut c_void) -> CallResult {
    let status = inst.set_fmu_state(saved(state)?)?;
    inst.logger.log_in(
        Category::Events,
        Status::OK,
        &format!("{}: state restored", inst.version().function("SetFMUState")),
    );
    Ok(status)
}

/// FreeFMUState: releases a snapshot and writes NULL back; a NULL `*slot`
/// is accepted and does nothing.
///
/// # Safety
/// `slot` must be NULL or valid for reads and writes, and `*slot` NULL or a
/// snapshot of this library not yet freed.
pub unsafe fn free_fmu_state<M: SerializableModel>(
    inst: &mut Instance<M>,
    slot: *mut *mut c_void,
) -> CallResult {
    let slot = out(slot, "FMUstate")?;
    if slot.is_null() {
        return Ok(Status::OK);
    }
    let snapshot = Box::from_raw(*slot as *mut FmuState<M>);
    *slot = std::ptr::null_mut();
    inst.free_fmu_state(snapshot)
}

/// SerializedFMUStateSize: the exact size of the serialized snapshot.
///
/// # Safety
/// `state` must be NULL or a snapshot of this library not yet freed; `size`
/// NULL or valid for writes.
pub unsafe fn serialized_fmu_state_size<M: SerializableModel>(
    inst: &mut Instance<M>,
    state: *mut c_void,
    size: *mut usize,
) -> CallResult {
    let snapshot = saved(state)?;
    let size = out(size, "size")?;
    *size = inst.serialized_fmu_state_size(snapshot)?;
    Ok(Status::OK)
}

/// SerializeFMUState: writes the snapshot in the format of
/// [`super::fmu_state`]; `size` must be at least its serialized size.
///
/// # Safety
/// `state` must be NULL or a snapshot of this library not yet freed;
/// `bytes` NULL or valid for `size` bytes of writes.
pub unsafe fn serialize_fmu_state<M: SerializableModel>(
    inst: &mut Instance<M>,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> CallResult {
    let snapshot = saved(state)?;
    let bytes = slice_mut(bytes, size, "serializedState")?;
    inst.serialize_fmu_state(snapshot, bytes)
}

/// DeserializeFMUState: reads a serialized snapshot of this FMU (any
/// instance), checking format, checksum, GUID and values; on success stores
/// it like GetFMUState does (in place if `*slot` is a snapshot, else in new
/// memory), on failure leaves `*slot` as it was.
///
/// # Safety
/// `bytes` must be NULL or valid for `size` bytes of reads; `slot` NULL or
/// valid for reads and writes, and `*slot` NULL or a snapshot of this
/// library not yet freed.
pub unsafe fn deserialize_fmu_state<M: SerializableModel>(
    inst: &mut Instance<M>,
    bytes: *const u8,
    size: usize,
    slot: *mut *mut c_void,
) -> CallResult {
    let bytes = slice(bytes, size, "serializedState")?;
    let slot = out(slot, "FMUstate")?;
    let decoded = inst.deserialize_fmu_state(bytes)?;
    match existing(*slot) {
        Some(target) => *target = *decoded,
        None => *slot = Box::into_raw(decoded) as *mut c_void,
    }
    Ok(Status::OK)
}

//! C arguments as safe Rust values: arrays as slices, strings, out-pointers;
//! NULL where the standard does not allow it is a failure naming the argument.

use std::ffi::{c_char, CStr};

use super::instance::{error, Failure};

/// A C array argument as a slice; NULL is accepted only for an empty array.
///
/// # Safety
/// A non-null `ptr` must point to `n` valid elements.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(error(format!("{what} is NULL but its length is {n}")));
    }
    Ok(std::slice::from_raw_parts(ptr, n))
}

/// Mutable counterpart of [`slice()`].
///
/// # Safety
/// A non-null `ptr` must point to `n` valid, writable elements.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(error(format!("{what} is NULL but its length is {n}")));
    }
    Ok(std::slice::from_raw_parts_mut(ptr, n))
}

/// A C string argument; NULL is an error.
///
/// # Safety
/// A non-null `ptr` must point to a NUL-terminated string.
pub unsafe fn string<'a>(ptr: *const c_char, what: &str) -> Result<&'a str, Failure> {
    if ptr.is_null() {
        return Err(error(format!("{what} is NULL")));
    }
    CStr::from_ptr(ptr)
        .to_str()
        .map_err(|_| error(format!("{what} is not valid UTF-8")))
}

/// A non-null out-pointer.
///
/// # Safety
/// A non-null `ptr` must be valid for writes.
pub unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, Failure> {
    ptr.as_mut().ok_or_else(|| error(format!("{what} is NULL")))
}

//! Turning C arguments into Rust values, with the NULL checks FMI importers get wrong.

use std::ffi::{c_char, CStr};

use crate::instance::{error, Res};

/// A NUL-terminated UTF-8 string, or `None` for NULL.
///
/// # Safety
/// `p` must be NULL or point to a NUL-terminated string that lives for `'a`.
pub unsafe fn opt_str<'a>(p: *const c_char, what: &str) -> Res<Option<&'a str>> {
    if p.is_null() {
        return Ok(None);
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's guarantee.
    match unsafe { CStr::from_ptr(p) }.to_str() {
        Ok(s) => Ok(Some(s)),
        Err(_) => error(format!("{what} is not valid UTF-8")),
    }
}

/// `n` elements at `p`; NULL is accepted only for `n == 0`.
///
/// # Safety
/// `p` must be NULL or valid for reading `n` elements during `'a`.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Res<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return error(format!("{what} is NULL but {n} elements were announced"));
    }
    // SAFETY: non-NULL and valid for `n` elements by the caller's guarantee.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// `n` writable elements at `p`; NULL is accepted only for `n == 0`.
///
/// # Safety
/// `p` must be NULL or valid for writing `n` elements during `'a`, unaliased.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Res<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return error(format!("{what} is NULL but {n} elements were announced"));
    }
    // SAFETY: as above.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A writable out-parameter.
///
/// # Safety
/// `p` must be NULL or valid for writing one `T` during `'a`.
pub unsafe fn out<'a, T>(p: *mut T, what: &str) -> Res<&'a mut T> {
    if p.is_null() {
        return error(format!("{what} is NULL"));
    }
    // SAFETY: non-NULL and writable by the caller's guarantee.
    Ok(unsafe { &mut *p })
}

/// Error for a getter/setter of a type this FMU has no variables of: fine for zero value
/// references, an unknown-reference error otherwise.
pub fn no_variables_of_type(vrs: &[u32], type_name: &str) -> Res {
    match vrs.first() {
        None => Ok(()),
        Some(r) => error(format!(
            "unknown value reference {r} (this FMU has no {type_name} variables)"
        )),
    }
}

//! Status codes returned by every entry point, and their messages.
//!
//! Codes are plain `int32_t` constants rather than a C enum on the Rust side: a function that
//! takes a code from C ([`hialpha_status_message`]) must accept any integer, and a Rust enum
//! holding a value outside its variants would be undefined behaviour.

use core::ffi::c_char;

/// Result of a call: `HIALPHA_OK` (0) or one of the `HIALPHA_ERR_*` codes (all positive).
/// Turn one into text with `hialpha_status_message`.
pub type HialphaStatus = i32;

/// The call succeeded.
pub const HIALPHA_OK: HialphaStatus = 0;
/// A pointer argument was NULL. Nothing was changed.
pub const HIALPHA_ERR_NULL_POINTER: HialphaStatus = 1;
/// An input (angle, rate, airspeed, deflection) was NaN or infinite. The model state and the
/// last outputs are exactly as they were before the call.
pub const HIALPHA_ERR_NON_FINITE_INPUT: HialphaStatus = 2;
/// The step size `dt_s` was not a finite number greater than zero. The model state and the
/// last outputs are exactly as they were before the call.
pub const HIALPHA_ERR_INVALID_STEP_SIZE: HialphaStatus = 3;
/// The model kind is not one of the `HIALPHA_MODEL_*` values (for an aircraft: the
/// aerodynamic mode is not one of the `HIALPHA_AIRCRAFT_AERO_*` values).
pub const HIALPHA_ERR_INVALID_MODEL_KIND: HialphaStatus = 4;
/// The model kind is valid but the model set built into this library does not provide it.
pub const HIALPHA_ERR_MODEL_UNAVAILABLE: HialphaStatus = 5;
/// A parameter was out of range: the reference length must be finite and > 0, tau1 finite
/// and >= 0, tau2 finite. The parameter keeps its previous value.
pub const HIALPHA_ERR_INVALID_PARAMETER: HialphaStatus = 6;
/// The model has no such parameter: tau1/tau2 were queried on a kind without
/// separation-lag dynamics that has no value set for them.
pub const HIALPHA_ERR_NO_SUCH_PARAMETER: HialphaStatus = 7;
/// The caller-provided storage is smaller than the size query returned.
pub const HIALPHA_ERR_STORAGE_TOO_SMALL: HialphaStatus = 8;
/// The caller-provided storage is not aligned to the alignment query's value.
pub const HIALPHA_ERR_STORAGE_MISALIGNED: HialphaStatus = 9;
/// The handle is not a live model of this family: never initialised, already destroyed or
/// de-initialised, or a double-precision handle passed to a single-precision function (or the
/// reverse). This check is best effort: a dangling pointer into freed memory cannot always be
/// recognised.
pub const HIALPHA_ERR_INVALID_HANDLE: HialphaStatus = 10;
/// `hialpha_aero_step` or an output query was called before the first `hialpha_aero_reset`:
/// the model has no initial condition yet.
pub const HIALPHA_ERR_NOT_RESET: HialphaStatus = 11;
/// A snapshot buffer has the wrong size, was not written by a model of the same precision and
/// kind with the same state format version, or holds an out-of-range field. The model is
/// unchanged.
pub const HIALPHA_ERR_INVALID_SNAPSHOT: HialphaStatus = 12;
/// The handle was made with the other allocation scheme: `destroy` on a handle from `init`
/// (caller storage) or `deinit` on one from `create` (heap). Nothing was freed.
pub const HIALPHA_ERR_WRONG_ALLOCATION: HialphaStatus = 13;
/// The heap allocation in `create` failed.
pub const HIALPHA_ERR_OUT_OF_MEMORY: HialphaStatus = 14;
/// An internal error (a Rust panic) was caught at the boundary. This is a bug in hialpha;
/// the handle involved should be destroyed.
pub const HIALPHA_ERR_INTERNAL: HialphaStatus = 15;
/// Aircraft trim: no steady flight was found at the requested condition within the control
/// limits (too slow to fly, too fast for the engine, or a turn too tight). The aircraft is
/// unchanged.
pub const HIALPHA_ERR_TRIM_FAILED: HialphaStatus = 16;
/// Aircraft: a store mask names a store station the aircraft does not have (bit i set with
/// i >= the count `hialpha_aircraft_store_count` gives). Nothing was changed.
pub const HIALPHA_ERR_INVALID_STORES: HialphaStatus = 17;
/// The largest status code this library defines (codes are 0 ..= HIALPHA_STATUS_MAX).
pub const HIALPHA_STATUS_MAX: HialphaStatus = HIALPHA_ERR_INVALID_STORES;

/// Internal form of the error codes, so Rust code returns `Result<T, Error>`.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Error {
    NullPointer,
    NonFiniteInput,
    InvalidStepSize,
    InvalidModelKind,
    ModelUnavailable,
    InvalidParameter,
    NoSuchParameter,
    StorageTooSmall,
    StorageMisaligned,
    InvalidHandle,
    NotReset,
    InvalidSnapshot,
    WrongAllocation,
    #[cfg_attr(not(feature = "std"), allow(dead_code))]
    OutOfMemory,
    Internal,
    TrimFailed,
    InvalidStores,
}

impl Error {
    pub(crate) const fn code(self) -> HialphaStatus {
        match self {
            Error::NullPointer => HIALPHA_ERR_NULL_POINTER,
            Error::NonFiniteInput => HIALPHA_ERR_NON_FINITE_INPUT,
            Error::InvalidStepSize => HIALPHA_ERR_INVALID_STEP_SIZE,
            Error::InvalidModelKind => HIALPHA_ERR_INVALID_MODEL_KIND,
            Error::ModelUnavailable => HIALPHA_ERR_MODEL_UNAVAILABLE,
            Error::InvalidParameter => HIALPHA_ERR_INVALID_PARAMETER,
            Error::NoSuchParameter => HIALPHA_ERR_NO_SUCH_PARAMETER,
            Error::StorageTooSmall => HIALPHA_ERR_STORAGE_TOO_SMALL,
            Error::StorageMisaligned => HIALPHA_ERR_STORAGE_MISALIGNED,
            Error::InvalidHandle => HIALPHA_ERR_INVALID_HANDLE,
            Error::NotReset => HIALPHA_ERR_NOT_RESET,
            Error::InvalidSnapshot => HIALPHA_ERR_INVALID_SNAPSHOT,
            Error::WrongAllocation => HIALPHA_ERR_WRONG_ALLOCATION,
            Error::OutOfMemory => HIALPHA_ERR_OUT_OF_MEMORY,
            Error::Internal => HIALPHA_ERR_INTERNAL,
            Error::TrimFailed => HIALPHA_ERR_TRIM_FAILED,
            Error::InvalidStores => HIALPHA_ERR_INVALID_STORES,
        }
    }
}

impl From<hialpha_core::StepError> for Error {
    fn from(e: hialpha_core::StepError) -> Self {
        match e {
            hialpha_core::StepError::NonFiniteInput => Error::NonFiniteInput,
            hialpha_core::StepError::InvalidStepSize => Error::InvalidStepSize,
            hialpha_core::StepError::InvalidParameter => Error::InvalidParameter,
        }
    }
}

/// Collapse an internal result into the C status code.
#[inline]
pub(crate) fn to_status(r: Result<(), Error>) -> HialphaStatus {
    match r {
        Ok(()) => HIALPHA_OK,
        Err(e) => e.code(),
    }
}

/// The message of a status code, NUL-terminated, static (never free it).
fn message(status: HialphaStatus) -> &'static [u8] {
    match status {
        HIALPHA_OK => b"ok\0",
        HIALPHA_ERR_NULL_POINTER => b"a pointer argument is NULL\0",
        HIALPHA_ERR_NON_FINITE_INPUT => {
            b"an input is NaN or infinite; the model state was left unchanged\0"
        }
        HIALPHA_ERR_INVALID_STEP_SIZE => {
            b"the step size dt_s is not finite and greater than zero; the model state was left unchanged\0"
        }
        HIALPHA_ERR_INVALID_MODEL_KIND => {
            b"the model kind is not one of HIALPHA_MODEL_* (aircraft: the aerodynamic mode is not one of HIALPHA_AIRCRAFT_AERO_*)\0"
        }
        HIALPHA_ERR_MODEL_UNAVAILABLE => {
            b"this library's model set does not provide this model kind\0"
        }
        HIALPHA_ERR_INVALID_PARAMETER => {
            b"parameter out of range (reference length finite and > 0, tau1 finite and >= 0, tau2 finite); it keeps its previous value\0"
        }
        HIALPHA_ERR_NO_SUCH_PARAMETER => {
            b"this model kind has no separation-lag dynamics and no tau1/tau2 value was set\0"
        }
        HIALPHA_ERR_STORAGE_TOO_SMALL => {
            b"the caller-provided storage is smaller than the storage size query returned\0"
        }
        HIALPHA_ERR_STORAGE_MISALIGNED => {
            b"the caller-provided storage is not aligned to the storage alignment query's value\0"
        }
        HIALPHA_ERR_INVALID_HANDLE => {
            b"the handle is not a live model of this precision (uninitialised, destroyed, or the other precision)\0"
        }
        HIALPHA_ERR_NOT_RESET => {
            b"the model has no initial condition yet: call the reset function before stepping or reading outputs\0"
        }
        HIALPHA_ERR_INVALID_SNAPSHOT => {
            b"the snapshot has the wrong size, another precision, kind or format version, or a corrupted field\0"
        }
        HIALPHA_ERR_WRONG_ALLOCATION => {
            b"destroy was called on a caller-storage handle, or deinit on a heap handle\0"
        }
        HIALPHA_ERR_OUT_OF_MEMORY => b"the heap allocation failed\0",
        HIALPHA_ERR_INTERNAL => {
            b"internal error (a Rust panic was caught at the C boundary); please report it\0"
        }
        HIALPHA_ERR_TRIM_FAILED => {
            b"no steady flight found at this condition within the control limits; the aircraft is unchanged\0"
        }
        HIALPHA_ERR_INVALID_STORES => {
            b"the store mask names a store station the aircraft does not have\0"
        }
        _ => b"unknown status code\0",
    }
}

/// The English message of a status code: a static NUL-terminated string, never NULL, never to
/// be freed. Any integer is accepted; codes this library does not define give
/// "unknown status code". Thread-safe.
#[no_mangle]
pub extern "C" fn hialpha_status_message(status: HialphaStatus) -> *const c_char {
    message(status).as_ptr().cast()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_code_has_a_distinct_terminated_message() {
        let mut seen = std::collections::HashSet::new();
        for code in HIALPHA_OK..=HIALPHA_STATUS_MAX {
            let m = message(code);
            assert_eq!(m.last(), Some(&0), "code {code}");
            assert_eq!(m.iter().filter(|&&b| b == 0).count(), 1, "code {code}");
            assert!(seen.insert(m), "code {code} repeats a message");
            assert_ne!(m, message(-1), "code {code} is reported unknown");
        }
        assert_eq!(message(HIALPHA_STATUS_MAX + 1), b"unknown status code\0");
    }
}

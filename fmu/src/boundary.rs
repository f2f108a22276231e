//! The single panic boundary. Every exported function runs its body through [`call`] (for
//! functions on an instance) or [`guard`] (instantiate and free), so that a panic -- which
//! would be undefined behaviour if it unwound into the importer's C frames -- is caught here,
//! logged through the instance's logger, and turned into fmiFatal (or NULL).
//!
//! Refused calls ([`Failure`]) are logged here too, with the function's name, so every error
//! status an importer sees comes with a message saying why.

use std::any::Any;
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::instance::{Failure, Mode};

type Instance = crate::instance::Instance<crate::Selected>;
use crate::logger::{Category, Status};

/// Text of a panic payload.
pub fn panic_message(p: &(dyn Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_owned()
    }
}

/// Run `f` on the instance behind `c`. NULL or foreign pointers give `Error` (there is no
/// logger to tell); a `Failure` is logged and its status returned; a panic is logged, puts the
/// instance into [`Mode::Failed`] and gives `Fatal`.
///
/// # Safety
/// `c` must be NULL or a live instance pointer returned by instantiate.
pub unsafe fn call(
    c: *mut c_void,
    fname: &str,
    f: impl FnOnce(&mut Instance) -> Result<(), Failure>,
) -> Status {
    // SAFETY: forwarded from the caller.
    let Some(inst) = (unsafe { Instance::from_ptr(c) }) else {
        return Status::Error;
    };
    if inst.v.mode == Mode::Failed {
        inst.logger.log(
            Status::Error,
            Category::Error,
            &format!("{fname}: the instance had a fatal error; only freeInstance is allowed"),
        );
        return Status::Error;
    }
    match catch_unwind(AssertUnwindSafe(|| f(&mut *inst))) {
        Ok(Ok(())) => Status::Ok,
        Ok(Err(fail)) => {
            let cat = if fail.status >= Status::Fatal {
                Category::Fatal
            } else {
                Category::Error
            };
            if fail.status >= Status::Fatal {
                inst.v.mode = Mode::Failed;
            }
            inst.logger
                .log(fail.status, cat, &format!("{fname}: {}", fail.message));
            fail.status
        }
        Err(payload) => {
            inst.v.mode = Mode::Failed;
            let msg = panic_message(payload.as_ref());
            // The logger itself could be what panicked; never let a second panic escape.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.logger.log(
                    Status::Fatal,
                    Category::Fatal,
                    &format!("{fname}: internal error ({msg}); the instance can only be freed"),
                )
            }));
            Status::Fatal
        }
    }
}

/// Run `f`; on a panic return `fallback` (for functions without an instance to log through).
pub fn guard<T>(fallback: T, f: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(fallback)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::{error, Version};
    use crate::logger::{Logger, Sink};
    use crate::resource::ResourceLocation;

    fn boxed() -> *mut c_void {
        let i = Instance::new(
            Version::Fmi2,
            Logger::new(Sink::None, "t", false),
            ResourceLocation::Absent,
        )
        .unwrap();
        Box::into_raw(Box::new(i)) as *mut c_void
    }

    /// Frees what [`boxed`] made, as freeInstance does (the boundary stands below the FMI
    /// functions and does not call them).
    ///
    /// # Safety
    /// `c` must come from [`boxed`] and not be freed yet.
    unsafe fn free(c: *mut c_void) {
        // SAFETY: forwarded from the caller.
        if let Some(inst) = unsafe { Instance::from_ptr(c) } {
            inst.invalidate();
            // SAFETY: `c` came from Box::into_raw in `boxed`.
            drop(unsafe { Box::from_raw(c as *mut Instance) });
        }
    }

    #[test]
    fn a_panic_becomes_fatal_and_only_free_remains() {
        let c = boxed();
        // SAFETY: `c` is a live instance from `boxed`.
        unsafe {
            assert_eq!(call(c, "t", |_| panic!("boom")), Status::Fatal);
            assert_eq!(Instance::from_ptr(c).unwrap().v.mode, Mode::Failed);
            assert_eq!(call(c, "t", |_| Ok(())), Status::Error);
            free(c);
        }
    }

    #[test]
    fn failures_map_to_their_status_and_null_is_an_error() {
        let c = boxed();
        // SAFETY: `c` is a live instance; NULL is handled.
        unsafe {
            assert_eq!(call(c, "t", |_| error("no")), Status::Error);
            assert_eq!(call(c, "t", |_| Ok(())), Status::Ok);
            assert_eq!(call(std::ptr::null_mut(), "t", |_| Ok(())), Status::Error);
            free(c);
        }
        assert_eq!(guard(7, || panic!("x")), 7);
        assert_eq!(panic_message(&"m"), "m");
    }
}

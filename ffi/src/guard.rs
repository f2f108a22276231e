//! The one panic boundary every fallible entry point goes through.
//!
//! On hosted builds (`std` feature) the body runs under `catch_unwind`, so a panic — which
//! would be a bug, the models never panic by contract — becomes `HIALPHA_ERR_INTERNAL`
//! instead of unwinding into C (undefined behaviour before Rust 1.81, an abort after).
//! Without `std` (the thumbv7em static library) panics abort (`panic = "abort"` is that
//! target's only strategy) and the step path is written so that it cannot panic: no indexing
//! that can fail, no unwrap, no arithmetic that traps (release floats never trap).

/// Evaluate `$body` (an expression of type [`crate::status::HialphaStatus`]) so that no panic
/// crosses the C boundary.
macro_rules! ffi_guard {
    ($body:expr) => {{
        #[cfg(feature = "std")]
        {
            match ::std::panic::catch_unwind(::std::panic::AssertUnwindSafe(|| $body)) {
                Ok(status) => status,
                Err(_) => $crate::status::HIALPHA_ERR_INTERNAL,
            }
        }
        #[cfg(not(feature = "std"))]
        {
            $body
        }
    }};
}

pub(crate) use ffi_guard;

#[cfg(all(test, feature = "std"))]
mod tests {
    use crate::status::{HialphaStatus, HIALPHA_ERR_INTERNAL, HIALPHA_OK};

    fn may_panic(panic: bool) -> HialphaStatus {
        ffi_guard!({
            if panic {
                panic!("deliberate test panic");
            }
            HIALPHA_OK
        })
    }

    #[test]
    fn a_panic_becomes_the_internal_error_code() {
        assert_eq!(may_panic(false), HIALPHA_OK);
        assert_eq!(may_panic(true), HIALPHA_ERR_INTERNAL);
    }
}

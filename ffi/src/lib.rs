//! hialpha-ffi: the C ABI of hialpha's aerodynamic models and of its six-degree-of-freedom
//! aircraft.
//!
//! The header `include/hialpha.h` is generated from this crate by cbindgen (see
//! `cbindgen.toml`) and committed; `tests/header_drift.rs` fails when it is stale. The text of
//! the header comes from the doc comments here, so they are written for a C user.
//!
//! Builds: on hosts (feature `std`, default) a static library, a shared library and an rlib;
//! without `std` (`--no-default-features`, for `thumbv7em-none-eabihf`) a static library with
//! no heap functions and its own `#[panic_handler]` (so this no-std rlib cannot be linked into
//! another no-std Rust binary that has one: use hialpha-core directly there).
//!
//! Safety model: every pointer argument is checked for NULL, every handle for its magic word,
//! every entry point with a fallible body runs inside [`guard::ffi_guard`].
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

// Declaration order is the order of the generated header (cbindgen follows it): the general
// items first, then the double-precision API, then its single-precision twin, then the
// aircraft. The blank lines
// keep rustfmt from sorting the groups.
mod version;

mod status;

mod kinds;

mod limits;

mod aero_f64;

mod aero_f32;

mod aircraft;

mod aero_handle;
mod aircraft_handle;
mod aircraft_snapshot;
mod guard;
mod handle;

pub use aero_f32::*;
pub use aero_f64::*;
pub use aircraft::*;
pub use kinds::*;
pub use limits::*;
pub use status::*;
pub use version::*;

/// Reached only through a bug (the step path has no panicking operation). Without unwinding
/// there is nothing to return to, so stop in a permanently undefined instruction: the
/// firmware's HardFault handler then sees a precise fault at this address.
#[cfg(not(feature = "std"))]
#[panic_handler]
fn panic(_info: &core::panic::PanicInfo<'_>) -> ! {
    loop {
        #[cfg(target_arch = "arm")]
        // SAFETY: `udf` only raises the UsageFault/HardFault exception.
        unsafe {
            core::arch::asm!("udf #0");
        }
    }
}

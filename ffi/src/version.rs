//! Library and ABI version.

use core::ffi::c_char;

/// Major version of the library (semantic versioning).
pub const HIALPHA_VERSION_MAJOR: u32 = 0;
/// Minor version of the library.
pub const HIALPHA_VERSION_MINOR: u32 = 1;
/// Patch version of the library.
pub const HIALPHA_VERSION_PATCH: u32 = 0;
/// Version of the binary interface this header describes. It changes whenever a function
/// signature, a struct layout, a constant's value or the snapshot format changes; compare it
/// with `hialpha_abi_version()` at start-up to catch a header/library mismatch.
pub const HIALPHA_ABI_VERSION: u32 = 2;

/// NUL-terminated "MAJOR.MINOR.PATCH", taken from the crate version at build time.
const VERSION_Z: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");

/// The library version as a static NUL-terminated string "MAJOR.MINOR.PATCH" (for example
/// "0.1.0"); never NULL, never to be freed. Thread-safe.
#[no_mangle]
pub extern "C" fn hialpha_version() -> *const c_char {
    VERSION_Z.as_ptr().cast()
}

/// The ABI version the library was built with; equals `HIALPHA_ABI_VERSION` when header and
/// library match. Thread-safe.
#[no_mangle]
pub extern "C" fn hialpha_abi_version() -> u32 {
    HIALPHA_ABI_VERSION
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_follow_the_crate_version() {
        let v = format!("{HIALPHA_VERSION_MAJOR}.{HIALPHA_VERSION_MINOR}.{HIALPHA_VERSION_PATCH}");
        assert_eq!(v, env!("CARGO_PKG_VERSION"));
        // SAFETY: the pointer is to a static NUL-terminated string.
        let s = unsafe { core::ffi::CStr::from_ptr(hialpha_version()) };
        assert_eq!(s.to_str().unwrap(), v);
    }
}

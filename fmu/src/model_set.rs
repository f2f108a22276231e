//! Which model set is compiled in: the core's shipped default, or the user's `model.rs`
//! (`HIALPHA_FMU_MODEL_RS`, see `build.rs`), which `hialpha identify` writes in the same form
//! as the core's `default_model.rs`. The build script copies it to OUT_DIR with two textual
//! changes only -- `//!` header lines become `//` (`include!` takes no inner doc comments) and
//! `crate::` paths become `hialpha_core::` -- so its tables are compiled in unchanged.

use hialpha_core::aero::AeroModelSet;

/// The user's model set.
#[cfg(hialpha_user_model)]
#[rustfmt::skip]
#[allow(dead_code, clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
pub mod user_model {
    include!(concat!(env!("OUT_DIR"), "/user_model.rs"));
}

/// The f64 model set every instance runs from.
#[cfg(hialpha_user_model)]
pub fn aero_set() -> &'static AeroModelSet<'static, f64> {
    user_model::aero_set_f64()
}

/// The f64 model set every instance runs from.
#[cfg(not(hialpha_user_model))]
pub fn aero_set() -> &'static AeroModelSet<'static, f64> {
    hialpha_core::default_model::aero_set_f64()
}

//! The FMU's GUID (FMI 2.0) / instantiationToken (FMI 3.0), derived by the build script from
//! the variable table and the compiled-in model (see `build.rs`).

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`, the first 128 bits of a SHA-256.
pub const TOKEN: &str = env!("HIALPHA_FMU_TOKEN");

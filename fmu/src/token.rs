//! The FMUs' GUIDs (FMI 2.0) / instantiationTokens (FMI 3.0), derived by the build script
//! from each FMU's variable table, plant code and model data (see `build.rs`).

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` of `hialpha_aero`, the first 128 bits of a SHA-256.
pub const TOKEN: &str = env!("HIALPHA_FMU_TOKEN");

/// The same for `hialpha_aircraft`.
pub const AIRCRAFT_TOKEN: &str = env!("HIALPHA_AIRCRAFT_FMU_TOKEN");

//! Sizes a C caller can use at compile time. Each handle's module checks its real sizes
//! against these when the crate is built (for every target it is built for), so this module
//! depends on no other.

/// Storage that fits a model of either precision on every supported target: a static or
/// stack buffer of this many bytes, aligned to `HIALPHA_AERO_STORAGE_MAX_ALIGN`, can always be
/// passed to `hialpha_aero_init` / `hialpha_aero_f32_init`. The exact need of this build is
/// returned by `hialpha_aero_storage_size()` / `hialpha_aero_f32_storage_size()`.
pub const HIALPHA_AERO_STORAGE_MAX_SIZE: usize = 4096;
/// Alignment that satisfies every model handle on every supported target (bytes).
pub const HIALPHA_AERO_STORAGE_MAX_ALIGN: usize = 16;
/// Size in bytes of a double-precision state snapshot (`hialpha_aero_get_snapshot`).
pub const HIALPHA_AERO_SNAPSHOT_SIZE: usize = 3859;
/// Size in bytes of a single-precision state snapshot (`hialpha_aero_f32_get_snapshot`).
pub const HIALPHA_AERO_F32_SNAPSHOT_SIZE: usize = 1947;

/// Storage that fits an aircraft (`hialpha_aircraft_init`) on every supported target: a
/// static buffer of this many bytes aligned to `HIALPHA_AIRCRAFT_STORAGE_MAX_ALIGN`. The exact
/// need of this build is `hialpha_aircraft_storage_size()`.
pub const HIALPHA_AIRCRAFT_STORAGE_MAX_SIZE: usize = 16384;
/// Alignment that satisfies an aircraft handle on every supported target (bytes).
pub const HIALPHA_AIRCRAFT_STORAGE_MAX_ALIGN: usize = 16;
/// Size in bytes of an aircraft snapshot (`hialpha_aircraft_get_snapshot`).
pub const HIALPHA_AIRCRAFT_SNAPSHOT_SIZE: usize = 1768;

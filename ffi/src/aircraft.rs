//! The six-degree-of-freedom aircraft API (`hialpha_aircraft_*`, double precision): the
//! core's generic agile fighter flown by fixed RK4 steps, as `hialpha simulate` and the
//! `hialpha_aircraft` FMU fly it.

use crate::aircraft_handle::{AircraftInstance, DegControls, DegInitialCondition};
use crate::aircraft_snapshot;
use crate::guard::ffi_guard;
use crate::handle::{self, read, with_mut, Instance, Opaque};
use crate::status::{Error, HialphaStatus};
use core::ffi::c_void;

/// Aerodynamic model of the aircraft's strips: one of the `HIALPHA_AIRCRAFT_AERO_*` values.
pub type HialphaAircraftAeroMode = i32;

/// Quasi-steady strips: every wing, tail and fin strip follows its static polar at once
/// (separation x = x0(local angle of attack)).
pub const HIALPHA_AIRCRAFT_AERO_QUASI_STEADY: HialphaAircraftAeroMode = 0;
/// Unsteady strips: each strip's separation point follows the Goman-Khrabrov lag
/// tau1 dx/dt + x = x0(alpha - tau2 dalpha/dt) (the model that matters in the Cobra or a spin).
pub const HIALPHA_AIRCRAFT_AERO_UNSTEADY: HialphaAircraftAeroMode = 1;

/// Largest accepted step of `hialpha_aircraft_step` (s).
pub const HIALPHA_AIRCRAFT_MAX_STEP_S: f64 = 0.05;

/// Output flag of the aircraft: a guard limited the state (speed above 3000 m/s, a body rate
/// above 50 rad/s, the attitude quaternion re-normalised, or the spool speed outside
/// [0, 1.2]). The flight goes on, bounded, but is no longer physical.
pub const HIALPHA_FLAG_STATE_LIMITED: u32 = 1 << 16;

const _: () = {
    assert!(HIALPHA_FLAG_STATE_LIMITED == hialpha_core::aircraft::STATE_LIMITED.0);
    assert!(HIALPHA_AIRCRAFT_AERO_QUASI_STEADY == aircraft_snapshot::MODE_QUASI_STEADY);
    assert!(HIALPHA_AIRCRAFT_AERO_UNSTEADY == aircraft_snapshot::MODE_UNSTEADY);
    assert!(HIALPHA_AIRCRAFT_MAX_STEP_S == hialpha_core::aircraft::MAX_STEP_S);
};

/// A flying aircraft: the built-in generic agile fighter (a MiG-29-class twin-engine fighter
/// with four wing store stations; data and sources in hialpha-core's `aircraft/data.rs`), its
/// flight state and the controls it holds. Opaque: create it with `hialpha_aircraft_create`
/// (heap) or `hialpha_aircraft_init` (your storage), end it with `hialpha_aircraft_destroy`
/// or `hialpha_aircraft_deinit`.
#[derive(Debug)]
pub struct HialphaAircraft {
    _opaque: [u8; 0],
}

/// The pilot's controls. Deflections in degrees; they are limited to their travel when
/// applied (elevator -35 .. +15, aileron and rudder -25 .. +25), the throttle to 0 .. 1.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HialphaAircraftControls {
    /// Elevator (stabilator) deflection (deg), positive trailing edge down (pitches nose down).
    pub elevator_deg: f64,
    /// Aileron deflection (deg), positive rolls right.
    pub aileron_deg: f64,
    /// Rudder deflection (deg), positive yaws the nose right.
    pub rudder_deg: f64,
    /// Power lever: 0 idle .. 1 full afterburner (dimensionless).
    pub throttle: f64,
}

/// A flight condition to start from (`hialpha_aircraft_reset`). Axes: body x forward, y right,
/// z down; earth axes north, east, down (altitude = -down).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HialphaAircraftInitialCondition {
    /// True airspeed (m/s, >= 0).
    pub airspeed_m_s: f64,
    /// Angle of attack (deg, positive nose up relative to the airspeed).
    pub alpha_deg: f64,
    /// Sideslip (deg, positive wind from the right).
    pub beta_deg: f64,
    /// Body roll rate (deg/s, positive right wing down).
    pub p_deg_s: f64,
    /// Body pitch rate (deg/s, positive nose up).
    pub q_deg_s: f64,
    /// Body yaw rate (deg/s, positive nose right).
    pub r_deg_s: f64,
    /// Bank angle (deg).
    pub phi_deg: f64,
    /// Pitch attitude (deg).
    pub theta_deg: f64,
    /// Heading (deg, 0 north, 90 east).
    pub psi_deg: f64,
    /// Position north (m).
    pub north_m: f64,
    /// Position east (m).
    pub east_m: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// Stores attached: bit i set = store station i carries its store (0 = clean). Stations:
    /// 0 left outer, 1 left inner, 2 right outer, 3 right inner (500 kg each).
    pub stores_attached: u32,
}

/// What the aircraft reports at the current state: the columns of `hialpha simulate`'s
/// trajectory.csv, in that order.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HialphaAircraftOutput {
    /// Time since the trim or reset (s).
    pub t_s: f64,
    /// True airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Angle of attack (deg, -180 .. 180).
    pub alpha_deg: f64,
    /// Sideslip (deg, -90 .. 90).
    pub beta_deg: f64,
    /// Body roll rate (deg/s).
    pub p_deg_s: f64,
    /// Body pitch rate (deg/s).
    pub q_deg_s: f64,
    /// Body yaw rate (deg/s).
    pub r_deg_s: f64,
    /// Bank (deg).
    pub phi_deg: f64,
    /// Pitch attitude (deg).
    pub theta_deg: f64,
    /// Heading (deg).
    pub psi_deg: f64,
    /// Position north (m).
    pub north_m: f64,
    /// Position east (m).
    pub east_m: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// Normal load factor (g): -(aerodynamic + thrust force along body z) / (m g); 1 in level
    /// flight at small alpha, positive pulling up.
    pub nz: f64,
    /// Elevator applied (deg, after its limits).
    pub elevator_deg: f64,
    /// Aileron applied (deg, after its limits).
    pub aileron_deg: f64,
    /// Rudder applied (deg, after its limits).
    pub rudder_deg: f64,
    /// Throttle applied (0 .. 1).
    pub throttle: f64,
    /// Thrust of the engines (N).
    pub thrust_n: f64,
    /// Relative spool speed of the engines (1 = full).
    pub spool: f64,
    /// Fuel flow commanded by the throttle now (kg/s); the engine sees it 0.1 s later.
    pub fuel_flow_kg_s: f64,
    /// Mach number.
    pub mach: f64,
    /// Mass with the stores attached (kg).
    pub mass_kg: f64,
    /// Mean separation variable of the wing strips: 1 attached flow .. 0 fully separated.
    pub wing_separation: f64,
    /// Bitwise OR of `HIALPHA_FLAG_*` of the last step and of this evaluation (0 = nothing
    /// to report).
    pub flags: u32,
}

type I = AircraftInstance;

impl Opaque for HialphaAircraft {
    type Instance = I;
}

/// Size in bytes of the storage `hialpha_aircraft_init` needs. Fixed for a given library
/// build and target; at most `HIALPHA_AIRCRAFT_STORAGE_MAX_SIZE`.
#[no_mangle]
pub extern "C" fn hialpha_aircraft_storage_size() -> usize {
    I::HANDLE_SIZE
}

/// Alignment in bytes the storage given to `hialpha_aircraft_init` must have (a power of two,
/// at most `HIALPHA_AIRCRAFT_STORAGE_MAX_ALIGN`).
#[no_mangle]
pub extern "C" fn hialpha_aircraft_storage_align() -> usize {
    I::HANDLE_ALIGN
}

/// Build an aircraft with strips of `aero_mode` (a `HIALPHA_AIRCRAFT_AERO_*` value) in
/// storage you provide: no heap is used. `storage` must hold at least
/// `hialpha_aircraft_storage_size()` bytes (`storage_size` says how many it holds) aligned to
/// `hialpha_aircraft_storage_align()`; a static buffer of `HIALPHA_AIRCRAFT_STORAGE_MAX_SIZE`
/// bytes aligned to `HIALPHA_AIRCRAFT_STORAGE_MAX_ALIGN` always fits. On success
/// `*out_aircraft` points into `storage` (keep it alive and unmoved; end with
/// `hialpha_aircraft_deinit`). The aircraft has no flight state yet: trim it
/// (`hialpha_aircraft_trim_level`/`_trim_turn`) or reset it before anything else.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER` (storage or out_aircraft NULL),
/// `HIALPHA_ERR_STORAGE_TOO_SMALL`, `HIALPHA_ERR_STORAGE_MISALIGNED`,
/// `HIALPHA_ERR_INVALID_MODEL_KIND` (aero_mode not a `HIALPHA_AIRCRAFT_AERO_*` value). On
/// error `*out_aircraft` is set to NULL (if out_aircraft is not NULL) and the storage is not
/// written.
///
/// # Safety
/// `storage` must be valid for writes of `storage_size` bytes; `out_aircraft` for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_init(
    aero_mode: HialphaAircraftAeroMode,
    storage: *mut c_void,
    storage_size: usize,
    out_aircraft: *mut *mut HialphaAircraft,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::init(aero_mode, storage, storage_size, out_aircraft) })
}

/// End an aircraft made by `hialpha_aircraft_init`: the handle becomes invalid (later calls
/// return `HIALPHA_ERR_INVALID_HANDLE` as long as the storage is not reused) and the storage
/// is yours again.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_WRONG_ALLOCATION` (it came from `hialpha_aircraft_create`: use
/// `hialpha_aircraft_destroy`).
///
/// # Safety
/// `aircraft` must be NULL or a pointer from `hialpha_aircraft_init`/`_create`.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_deinit(aircraft: *mut HialphaAircraft) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::deinit(aircraft) })
}

/// Allocate an aircraft with strips of `aero_mode` (a `HIALPHA_AIRCRAFT_AERO_*` value) on the
/// heap. It has no flight state yet: trim or reset it first; free it with
/// `hialpha_aircraft_destroy`. Hosted builds only (the thumbv7em library has no heap: use
/// `hialpha_aircraft_init`).
///
/// Errors: `HIALPHA_ERR_NULL_POINTER` (out_aircraft NULL), `HIALPHA_ERR_INVALID_MODEL_KIND`,
/// `HIALPHA_ERR_OUT_OF_MEMORY`. On error `*out_aircraft` is set to NULL (if not NULL).
///
/// # Safety
/// `out_aircraft` must be NULL or valid for a write.
#[cfg(feature = "std")]
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_create(
    aero_mode: HialphaAircraftAeroMode,
    out_aircraft: *mut *mut HialphaAircraft,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::create(aero_mode, out_aircraft) })
}

/// Free an aircraft made by `hialpha_aircraft_create`. The pointer is invalid afterwards.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_WRONG_ALLOCATION` (it lives in your storage: use `hialpha_aircraft_deinit`).
/// Hosted builds only.
///
/// # Safety
/// `aircraft` must be NULL or a pointer from `hialpha_aircraft_create`/`_init` that was not
/// destroyed yet.
#[cfg(feature = "std")]
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_destroy(aircraft: *mut HialphaAircraft) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::destroy(aircraft) })
}

/// Write the aircraft's aerodynamic mode (a `HIALPHA_AIRCRAFT_AERO_*` value) to `*out_mode`.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`.
///
/// # Safety
/// `aircraft` NULL or a live handle; `out_mode` NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_aero_mode(
    aircraft: *const HialphaAircraft,
    out_mode: *mut HialphaAircraftAeroMode,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { read(aircraft, out_mode, |h| Ok(h.aero_mode())) })
}

/// Write the number of store stations (4 for the built-in fighter) to `*out_count`: store
/// masks may use bits 0 .. count - 1.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`.
///
/// # Safety
/// `aircraft` NULL or a live handle; `out_count` NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_store_count(
    aircraft: *const HialphaAircraft,
    out_count: *mut u32,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { read(aircraft, out_count, |h| Ok(h.store_count())) })
}

/// Trim the aircraft in steady wings-level flight (flight-path angle 0, no sideslip) at
/// `airspeed_m_s` (m/s), `altitude_m` (m), heading `heading_deg` (deg, 0 north), with the
/// stores of `stores_attached` (bit i = station i, see `HialphaAircraftInitialCondition`):
/// solves for alpha, elevator and throttle (Newton's method on the equilibrium). The flight
/// starts there at t = 0, position north = east = 0, every strip's separation and the engine
/// in equilibrium, and the trim controls become the held controls (read them with
/// `hialpha_aircraft_get_controls`). The built-in fighter trims at 3000 m from about 70 m/s
/// upwards.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_NON_FINITE_INPUT`, `HIALPHA_ERR_INVALID_STORES`, `HIALPHA_ERR_TRIM_FAILED`
/// (no trim there). On any error the aircraft is unchanged.
///
/// # Safety
/// `aircraft` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_trim_level(
    aircraft: *mut HialphaAircraft,
    airspeed_m_s: f64,
    altitude_m: f64,
    heading_deg: f64,
    stores_attached: u32,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe {
        with_mut(aircraft, |h| {
            h.trim_level(airspeed_m_s, altitude_m, heading_deg, stores_attached)
        })
    })
}

/// Trim the aircraft in a steady coordinated level turn at `turn_rate_deg_s` (deg/s,
/// positive to the right), zero sideslip, heading 0 at the start: solves for alpha, bank and
/// all four controls. Otherwise as `hialpha_aircraft_trim_level`.
///
/// # Safety
/// `aircraft` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_trim_turn(
    aircraft: *mut HialphaAircraft,
    airspeed_m_s: f64,
    altitude_m: f64,
    turn_rate_deg_s: f64,
    stores_attached: u32,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe {
        with_mut(aircraft, |h| {
            h.trim_turn(airspeed_m_s, altitude_m, turn_rate_deg_s, stores_attached)
        })
    })
}

/// Start the flight at `*initial` (any attitude and rates; not necessarily in equilibrium)
/// with `*controls` held: every strip's separation and the engine start in equilibrium for
/// that flow and throttle, the time at 0.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_NON_FINITE_INPUT` (a NaN or infinite field), `HIALPHA_ERR_INVALID_STORES`.
/// On any error the aircraft is unchanged.
///
/// # Safety
/// `aircraft` NULL or a live handle; `initial` and `controls` NULL or valid for a read.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_reset(
    aircraft: *mut HialphaAircraft,
    initial: *const HialphaAircraftInitialCondition,
    controls: *const HialphaAircraftControls,
) -> HialphaStatus {
    ffi_guard!({
        if initial.is_null() || controls.is_null() {
            return Error::NullPointer.code();
        }
        // SAFETY: checked non-null; validity is the caller's contract.
        let (ic, c) = unsafe { (initial.read(), controls.read()) };
        let ic = DegInitialCondition {
            airspeed_m_s: ic.airspeed_m_s,
            alpha_deg: ic.alpha_deg,
            beta_deg: ic.beta_deg,
            rates_deg_s: [ic.p_deg_s, ic.q_deg_s, ic.r_deg_s],
            euler_deg: [ic.phi_deg, ic.theta_deg, ic.psi_deg],
            position_m: [ic.north_m, ic.east_m, ic.altitude_m],
            stores_attached: ic.stores_attached,
        };
        let c = DegControls {
            elevator_deg: c.elevator_deg,
            aileron_deg: c.aileron_deg,
            rudder_deg: c.rudder_deg,
            throttle: c.throttle,
        };
        // SAFETY: forwarded contract.
        unsafe { with_mut(aircraft, |h| h.reset(&ic, c)) }
    })
}

/// Set the controls the aircraft holds from the next step on (until set again): elevator,
/// aileron and rudder in degrees, throttle 0 .. 1 (signs and limits as
/// `HialphaAircraftControls`; values beyond the travel are limited when applied).
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`, `HIALPHA_ERR_NOT_RESET`
/// (no trim or reset yet: trimming sets the controls), `HIALPHA_ERR_NON_FINITE_INPUT` (the
/// held controls are unchanged).
///
/// # Safety
/// `aircraft` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_set_controls(
    aircraft: *mut HialphaAircraft,
    elevator_deg: f64,
    aileron_deg: f64,
    rudder_deg: f64,
    throttle: f64,
) -> HialphaStatus {
    let c = DegControls {
        elevator_deg,
        aileron_deg,
        rudder_deg,
        throttle,
    };
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { with_mut(aircraft, |h| h.set_controls(c)) })
}

/// Copy the held controls, as commanded (before the limits; degrees converted back from the
/// radians held inside, so equal to what was set to within one rounding), to `*out`. After a
/// trim these are the trim controls.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`, `HIALPHA_ERR_NOT_RESET`.
///
/// # Safety
/// `aircraft` NULL or a live handle; `out` NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_get_controls(
    aircraft: *const HialphaAircraft,
    out: *mut HialphaAircraftControls,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe {
        read(aircraft, out, |h| {
            h.controls().map(|c| HialphaAircraftControls {
                elevator_deg: c.elevator_deg,
                aileron_deg: c.aileron_deg,
                rudder_deg: c.rudder_deg,
                throttle: c.throttle,
            })
        })
    })
}

/// Advance the flight by one classical RK4 step of `dt_s` seconds with the held controls
/// (rigid body and engine by RK4, each strip's separation by its exact exponential update).
/// `dt_s` must be finite, > 0 and <= `HIALPHA_AIRCRAFT_MAX_STEP_S`; keep it constant in a
/// flight and >= 1.6 ms (the engine's 0.1 s fuel transport delay is a line of 64 steps; a
/// shorter step sets `HIALPHA_FLAG_DELAY_HISTORY_SHORT`). 5 ms is the step of the README's
/// scenarios. Read the new state with `hialpha_aircraft_get_output`.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`, `HIALPHA_ERR_NOT_RESET`,
/// `HIALPHA_ERR_INVALID_STEP_SIZE`, `HIALPHA_ERR_NON_FINITE_INPUT` (the step would leave a
/// non-finite state). On any error the state is exactly as before the call.
///
/// # Safety
/// `aircraft` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_step(
    aircraft: *mut HialphaAircraft,
    dt_s: f64,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { with_mut(aircraft, |h| h.step(dt_s)) })
}

/// Release the stores of `mask` (bit i = station i; stores already gone are ignored): the
/// mass, centre of gravity and inertia jump to those of the remaining aircraft, whose motion
/// continues without a jump (its velocity and position are those of its own centre of
/// gravity). An asymmetric release leaves a rolling moment.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`, `HIALPHA_ERR_NOT_RESET`,
/// `HIALPHA_ERR_INVALID_STORES` (nothing released).
///
/// # Safety
/// `aircraft` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_release_stores(
    aircraft: *mut HialphaAircraft,
    mask: u32,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { with_mut(aircraft, |h| h.release_stores(mask)) })
}

/// Copy the outputs of the current state (after the last trim, reset, step, release or
/// snapshot restore) with the held controls to `*out`. Computed on demand (one force
/// evaluation, for the load factor), so reading costs nothing when you do not read.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`, `HIALPHA_ERR_NOT_RESET`.
///
/// # Safety
/// `aircraft` NULL or a live handle; `out` NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_get_output(
    aircraft: *const HialphaAircraft,
    out: *mut HialphaAircraftOutput,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe {
        read(aircraft, out, |h| {
            h.output().map(|(o, c)| {
                let d = f64::to_degrees;
                HialphaAircraftOutput {
                    t_s: o.time_s,
                    airspeed_m_s: o.airspeed_m_s,
                    alpha_deg: d(o.alpha_rad),
                    beta_deg: d(o.beta_rad),
                    p_deg_s: d(o.p_rad_s),
                    q_deg_s: d(o.q_rad_s),
                    r_deg_s: d(o.r_rad_s),
                    phi_deg: d(o.phi_rad),
                    theta_deg: d(o.theta_rad),
                    psi_deg: d(o.psi_rad),
                    north_m: o.north_m,
                    east_m: o.east_m,
                    altitude_m: o.altitude_m,
                    nz: o.nz,
                    elevator_deg: d(c.elevator_rad),
                    aileron_deg: d(c.aileron_rad),
                    rudder_deg: d(c.rudder_rad),
                    throttle: c.throttle,
                    thrust_n: o.thrust_n,
                    spool: o.spool,
                    fuel_flow_kg_s: o.fuel_flow_kg_s,
                    mach: o.mach,
                    mass_kg: o.mass_kg,
                    wing_separation: o.wing_separation,
                    flags: o.flags.0,
                }
            })
        })
    })
}

/// Size in bytes of an aircraft snapshot (equal to `HIALPHA_AIRCRAFT_SNAPSHOT_SIZE`, the same
/// on every target).
#[no_mangle]
pub extern "C" fn hialpha_aircraft_snapshot_size() -> usize {
    aircraft_snapshot::LEN
}

/// Save the flight (state, held controls, last step's flags) into `buf` (`buf_size` must
/// equal `HIALPHA_AIRCRAFT_SNAPSHOT_SIZE`). Plain little-endian bytes without pointers: they
/// can be stored and restored into any aircraft of the same aerodynamic mode, also in another
/// process or on another machine; restoring and stepping repeats the flight bit for bit.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`, `HIALPHA_ERR_NOT_RESET`,
/// `HIALPHA_ERR_INVALID_SNAPSHOT` (wrong buf_size).
///
/// # Safety
/// `aircraft` NULL or a live handle; `buf` NULL or valid for writes of `buf_size` bytes.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_get_snapshot(
    aircraft: *const HialphaAircraft,
    buf: *mut u8,
    buf_size: usize,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::get_snapshot(aircraft, buf, buf_size) })
}

/// Restore a flight from a snapshot made by `hialpha_aircraft_get_snapshot` of an aircraft of
/// the same aerodynamic mode. The snapshot is fully validated first (size, format, mode,
/// stores, every number finite, canonical form); if it is rejected the aircraft is unchanged.
/// A restored aircraft counts as reset.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_INVALID_SNAPSHOT`.
///
/// # Safety
/// `aircraft` NULL or a live handle; `buf` NULL or valid for reads of `buf_size` bytes.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aircraft_set_snapshot(
    aircraft: *mut HialphaAircraft,
    buf: *const u8,
    buf_size: usize,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::set_snapshot(aircraft, buf, buf_size) })
}

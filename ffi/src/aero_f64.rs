//! The double-precision aerodynamic-model API (`hialpha_aero_*`), for hosts and simulators.
//!
//! Its single-precision twin `aero_f32.rs` runs the same code: the bodies are generic over the
//! float type (`aero_handle.rs`, `handle.rs`), and the two files hold only the C items with
//! their one-line bodies. Those items are written out in both (not made by a macro) because
//! cbindgen reads the source as it stands; their names and docs are the C API and header.

use crate::aero_handle::{output_from_core, AeroInstance, DegInput};
use crate::guard::ffi_guard;
use crate::handle::{self, read, with_mut, Instance, Opaque};
use crate::kinds::HialphaModelKind;
use crate::status::HialphaStatus;
use core::ffi::c_void;

/// An aerodynamic model instance in double precision: parameters, state and last outputs.
/// Opaque: create it with `hialpha_aero_create` (heap) or `hialpha_aero_init` (your storage),
/// use it through its pointer only, end it with `hialpha_aero_destroy` or
/// `hialpha_aero_deinit`.
#[derive(Debug)]
pub struct HialphaAeroModel {
    _opaque: [u8; 0],
}

/// Outputs of the last step (or of the steady state set by a reset).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HialphaAeroOutput {
    /// Lift coefficient (dimensionless, positive up, normal to the airspeed).
    pub cl: f64,
    /// Drag coefficient (dimensionless, positive along the airspeed, backwards).
    pub cd: f64,
    /// Pitching-moment coefficient about the reference point (dimensionless, positive
    /// nose-up), referred to the reference length.
    pub cm: f64,
    /// Flow-separation point, 1 = attached flow, 0 = fully separated: the separation-lag state
    /// x of the state-space kind; for kinds without that state the quasi-steady separation
    /// point x0(alpha) where the model has a table for it, else 1.
    pub x_sep: f64,
    /// Bitwise OR of `HIALPHA_FLAG_*`: the result is valid but degraded. 0 = nothing to report.
    pub flags: u32,
}

type I = AeroInstance<f64>;

impl Opaque for HialphaAeroModel {
    type Instance = I;
}

output_from_core!(HialphaAeroOutput, f64);

/// Size in bytes of the storage `hialpha_aero_init` needs for one model. Fixed for a given
/// library build and target; at most `HIALPHA_AERO_STORAGE_MAX_SIZE`.
#[no_mangle]
pub extern "C" fn hialpha_aero_storage_size() -> usize {
    I::HANDLE_SIZE
}

/// Alignment in bytes the storage given to `hialpha_aero_init` must have (a power of two, at
/// most `HIALPHA_AERO_STORAGE_MAX_ALIGN`).
#[no_mangle]
pub extern "C" fn hialpha_aero_storage_align() -> usize {
    I::HANDLE_ALIGN
}

/// Build a model of `kind` (a `HIALPHA_MODEL_*` value) in storage you provide: no heap is
/// used. `storage` must hold at least `hialpha_aero_storage_size()` bytes (`storage_size`
/// says how many it holds) aligned to `hialpha_aero_storage_align()`; a static or stack
/// buffer of `HIALPHA_AERO_STORAGE_MAX_SIZE` bytes aligned to `HIALPHA_AERO_STORAGE_MAX_ALIGN`
/// always fits. On success `*out_model` points into `storage` (keep the storage alive and
/// unmoved while the model is used; end it with `hialpha_aero_deinit`). The model starts with
/// the shipped default parameters and needs `hialpha_aero_reset` before the first step.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER` (storage or out_model NULL),
/// `HIALPHA_ERR_STORAGE_TOO_SMALL`, `HIALPHA_ERR_STORAGE_MISALIGNED`,
/// `HIALPHA_ERR_INVALID_MODEL_KIND`, `HIALPHA_ERR_MODEL_UNAVAILABLE` (the built-in model set
/// lacks this kind). On error `*out_model` is set to NULL (if out_model is not
/// NULL) and the storage is not written.
///
/// # Safety
/// `storage` must be valid for writes of `storage_size` bytes; `out_model` valid for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_init(
    kind: HialphaModelKind,
    storage: *mut c_void,
    storage_size: usize,
    out_model: *mut *mut HialphaAeroModel,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::init(kind, storage, storage_size, out_model) })
}

/// End a model made by `hialpha_aero_init`: the handle becomes invalid (later calls with it
/// return `HIALPHA_ERR_INVALID_HANDLE` as long as the storage is not reused) and the storage
/// is yours again. Nothing is freed.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_WRONG_ALLOCATION` (the model came from `hialpha_aero_create`: use
/// `hialpha_aero_destroy`).
///
/// # Safety
/// `model` must be NULL or a pointer from `hialpha_aero_init`/`hialpha_aero_create`.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_deinit(model: *mut HialphaAeroModel) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::deinit(model) })
}

/// Allocate a model of `kind` (a `HIALPHA_MODEL_*` value) on the heap, with the shipped
/// default parameters. It needs `hialpha_aero_reset` before the first step; free it with
/// `hialpha_aero_destroy`. Hosted builds only: the embedded (thumbv7em) library has no heap
/// and does not contain this function; use `hialpha_aero_init` there.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER` (out_model NULL), `HIALPHA_ERR_INVALID_MODEL_KIND`,
/// `HIALPHA_ERR_MODEL_UNAVAILABLE` (the built-in model set lacks this kind),
/// `HIALPHA_ERR_OUT_OF_MEMORY`. On error `*out_model` is set to NULL (if out_model is not NULL).
///
/// # Safety
/// `out_model` must be NULL or valid for a write.
#[cfg(feature = "std")]
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_create(
    kind: HialphaModelKind,
    out_model: *mut *mut HialphaAeroModel,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::create(kind, out_model) })
}

/// Free a model made by `hialpha_aero_create`. The pointer is invalid afterwards.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_WRONG_ALLOCATION` (the model lives in your storage, from `hialpha_aero_init`:
/// use `hialpha_aero_deinit`). Hosted builds only.
///
/// # Safety
/// `model` must be NULL or a pointer from `hialpha_aero_create`/`hialpha_aero_init` that was
/// not destroyed yet.
#[cfg(feature = "std")]
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_destroy(model: *mut HialphaAeroModel) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::destroy(model) })
}

/// Write the model's kind (a `HIALPHA_MODEL_*` value) to `*out_kind`.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`.
///
/// # Safety
/// `model` as for every function taking a model; `out_kind` NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_kind(
    model: *const HialphaAeroModel,
    out_kind: *mut HialphaModelKind,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { read(model, out_kind, |h| Ok(h.kind())) })
}

/// Override the separation-point time constant tau1 (units of c/V, the time the flow takes
/// to travel one reference length: tau1 in seconds = tau1_c_over_v * c / V). It must be
/// finite and >= 0 (0: the separation point follows its quasi-steady value at once). Takes
/// effect from the next step; the state is kept. Only the state-space kind's outputs depend
/// on it; the other kinds store the value and ignore it.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_INVALID_PARAMETER` (the old value is kept).
///
/// # Safety
/// `model` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_set_tau1(
    model: *mut HialphaAeroModel,
    tau1_c_over_v: f64,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { with_mut(model, |h| h.set_tau1(tau1_c_over_v)) })
}

/// Override the time delay tau2 of the separation point's quasi-steady input,
/// x0(alpha - tau2 dalpha/dt) (units of c/V; any finite value). Otherwise as
/// `hialpha_aero_set_tau1`.
///
/// # Safety
/// `model` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_set_tau2(
    model: *mut HialphaAeroModel,
    tau2_c_over_v: f64,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { with_mut(model, |h| h.set_tau2(tau2_c_over_v)) })
}

/// Set the reference length c (m, finite and > 0; the mean aerodynamic chord) used for the
/// reduced rates q_hat = q c / (2 V), alphadot_hat = alphadot c / (2 V) and the time unit
/// c/V of tau1 and tau2. Takes effect from the next step; the state is kept.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_INVALID_PARAMETER` (the old value is kept).
///
/// # Safety
/// `model` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_set_reference_length_m(
    model: *mut HialphaAeroModel,
    reference_length_m: f64,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { with_mut(model, |h| h.set_reference_length_m(reference_length_m)) })
}

/// Write tau1 (units of c/V) in effect to `*out_tau1_c_over_v`: the value set with
/// `hialpha_aero_set_tau1`, else the model's own.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_NO_SUCH_PARAMETER` (a kind without separation-lag dynamics, nothing set).
///
/// # Safety
/// `model` NULL or a live handle; the out pointer NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_get_tau1(
    model: *const HialphaAeroModel,
    out_tau1_c_over_v: *mut f64,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { read(model, out_tau1_c_over_v, |h| h.tau1()) })
}

/// Write tau2 (units of c/V) in effect to `*out_tau2_c_over_v`. As `hialpha_aero_get_tau1`.
///
/// # Safety
/// `model` NULL or a live handle; the out pointer NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_get_tau2(
    model: *const HialphaAeroModel,
    out_tau2_c_over_v: *mut f64,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { read(model, out_tau2_c_over_v, |h| h.tau2()) })
}

/// Write the reference length c (m) to `*out_reference_length_m`.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`.
///
/// # Safety
/// `model` NULL or a live handle; the out pointer NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_get_reference_length_m(
    model: *const HialphaAeroModel,
    out_reference_length_m: *mut f64,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe {
        read(
            model,
            out_reference_length_m,
            |h| Ok(h.reference_length_m()),
        )
    })
}

/// Put the model in the steady state of this flow (dalpha/dt = 0, every lag settled) and make
/// the outputs those of that state. Needed once before the first step; call it again to
/// restart. Angles in degrees: `alpha_deg` angle of attack (positive nose-up), `q_deg_s`
/// pitch rate (deg/s, positive nose-up), `airspeed_m_s` airspeed (m/s), `canard_deg` canard
/// deflection (positive trailing edge down).
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_NON_FINITE_INPUT` (state and outputs unchanged).
///
/// # Safety
/// `model` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_reset(
    model: *mut HialphaAeroModel,
    alpha_deg: f64,
    q_deg_s: f64,
    airspeed_m_s: f64,
    canard_deg: f64,
) -> HialphaStatus {
    let input = DegInput::new(alpha_deg, q_deg_s, airspeed_m_s, canard_deg);
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { with_mut(model, |h| h.reset(input)) })
}

/// `hialpha_aero_reset` with the static hysteresis of the model (a diagnosis's
/// `static_hysteresis` block compiled in) on a chosen branch: `separated` nonzero starts it
/// separated, zero attached, wherever alpha lies inside the band between `alpha_down` and
/// `alpha_up` (outside the band there is one branch, which is taken). `hialpha_aero_reset`
/// starts it attached inside the band. A model without hysteresis resets exactly as
/// `hialpha_aero_reset`. Units as there.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_NON_FINITE_INPUT` (state and outputs unchanged).
///
/// # Safety
/// `model` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_reset_on_branch(
    model: *mut HialphaAeroModel,
    alpha_deg: f64,
    q_deg_s: f64,
    airspeed_m_s: f64,
    canard_deg: f64,
    separated: core::ffi::c_int,
) -> HialphaStatus {
    let input = DegInput::new(alpha_deg, q_deg_s, airspeed_m_s, canard_deg);
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { with_mut(model, |h| h.reset_on_branch(input, separated != 0)) })
}

/// Advance the model by `dt_s` seconds to the flow given (the flow at the END of the step;
/// dalpha/dt over the step is the secant from the previous alpha). Units as
/// `hialpha_aero_reset`. Read the new outputs with `hialpha_aero_get_output`.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`, `HIALPHA_ERR_NOT_RESET`,
/// `HIALPHA_ERR_NON_FINITE_INPUT`, `HIALPHA_ERR_INVALID_STEP_SIZE` (dt_s not finite and > 0).
/// On any error the state and the last outputs are exactly as before the call.
///
/// # Safety
/// `model` NULL or a live handle from create/init.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_step(
    model: *mut HialphaAeroModel,
    dt_s: f64,
    alpha_deg: f64,
    q_deg_s: f64,
    airspeed_m_s: f64,
    canard_deg: f64,
) -> HialphaStatus {
    let input = DegInput::new(alpha_deg, q_deg_s, airspeed_m_s, canard_deg);
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { with_mut(model, |h| h.step(dt_s, input)) })
}

/// Copy the outputs of the model's current state (after the last successful step, reset or
/// snapshot restore) to `*out`.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`, `HIALPHA_ERR_NOT_RESET`.
///
/// # Safety
/// `model` NULL or a live handle; `out` NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_get_output(
    model: *const HialphaAeroModel,
    out: *mut HialphaAeroOutput,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { read(model, out, |h| h.output().map(Into::into)) })
}

/// Size in bytes of a state snapshot of a double-precision model (equal to
/// `HIALPHA_AERO_SNAPSHOT_SIZE`, the same on every target).
#[no_mangle]
pub extern "C" fn hialpha_aero_snapshot_size() -> usize {
    I::SNAPSHOT_SIZE
}

/// Save the model's dynamic state into `buf` (`buf_size` must equal
/// `HIALPHA_AERO_SNAPSHOT_SIZE`); the outputs follow from the state. The bytes hold no
/// pointers and are little-endian on every target: they can be stored, copied, and restored
/// into any double-precision model of the same kind, also in another process or on another
/// machine. Parameters (tau1, tau2, reference length) are not part of the snapshot.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`, `HIALPHA_ERR_NOT_RESET`,
/// `HIALPHA_ERR_INVALID_SNAPSHOT` (wrong buf_size).
///
/// # Safety
/// `model` NULL or a live handle; `buf` NULL or valid for writes of `buf_size` bytes.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_get_snapshot(
    model: *const HialphaAeroModel,
    buf: *mut u8,
    buf_size: usize,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::get_snapshot(model, buf, buf_size) })
}

/// Restore the state (and so the outputs) from a snapshot made by `hialpha_aero_get_snapshot`
/// of a model of the same kind. The snapshot is fully validated first; if it is rejected the
/// model is unchanged. A restored model counts as reset.
///
/// Errors: `HIALPHA_ERR_NULL_POINTER`, `HIALPHA_ERR_INVALID_HANDLE`,
/// `HIALPHA_ERR_INVALID_SNAPSHOT` (wrong size, other precision, kind or format version, or a
/// non-finite or out-of-range field).
///
/// # Safety
/// `model` NULL or a live handle; `buf` NULL or valid for reads of `buf_size` bytes.
#[no_mangle]
pub unsafe extern "C" fn hialpha_aero_set_snapshot(
    model: *mut HialphaAeroModel,
    buf: *const u8,
    buf_size: usize,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    ffi_guard!(unsafe { handle::set_snapshot(model, buf, buf_size) })
}

//! Model kinds and output flags as C constants.

use core::ffi::c_char;
use hialpha_core::Flags;

/// Which aerodynamic model a handle runs: one of the `HIALPHA_MODEL_*` values.
pub type HialphaModelKind = i32;

/// Quasi-steady derivative model: C = C_static(alpha) + C_q(alpha) q_hat +
/// C_alphadot(alpha) alphadot_hat, with q_hat = q c / (2 V) (no internal lag state).
pub const HIALPHA_MODEL_QUASI_STEADY: HialphaModelKind = 0;
/// Goman-Khrabrov state-space (separation-lag) model: the flow-separation point x (0 = fully
/// separated, 1 = attached) follows tau1 dx/dt + x = x0(alpha - tau2 dalpha/dt), with tau1,
/// tau2 in units of c/V. The only kind whose outputs depend on tau1 and tau2.
pub const HIALPHA_MODEL_STATE_SPACE: HialphaModelKind = 1;
/// Feed-forward neural network over [alpha, alphadot_hat, q_hat, canard].
pub const HIALPHA_MODEL_FEED_FORWARD: HialphaModelKind = 2;
/// Recurrent (NARX) neural network: tapped delay lines of its inputs and fed-back outputs at a
/// fixed internal sample period.
pub const HIALPHA_MODEL_RECURRENT: HialphaModelKind = 3;
/// ONERA dynamic-stall model: linear part plus a second-order stall part in reduced time.
pub const HIALPHA_MODEL_ONERA: HialphaModelKind = 4;
/// Number of model kinds: valid kinds are 0 .. HIALPHA_MODEL_KIND_COUNT - 1.
pub const HIALPHA_MODEL_KIND_COUNT: HialphaModelKind = 5;

/// Output flag: an input lay outside a table's range; the table was evaluated at its nearest
/// end. The outputs are valid but extrapolated.
pub const HIALPHA_FLAG_TABLE_CLAMPED: u32 = 1;
/// Output flag: the airspeed was below the model's minimum (0.5 m/s); reduced rates were
/// computed at that minimum.
pub const HIALPHA_FLAG_LOW_AIRSPEED: u32 = 2;
/// Output flag: a time delay needed history older than its buffer holds; the oldest sample
/// was used.
pub const HIALPHA_FLAG_DELAY_HISTORY_SHORT: u32 = 4;
/// Output flag: a network input lay outside the range seen in training.
pub const HIALPHA_FLAG_NETWORK_EXTRAPOLATED: u32 = 8;
/// Output flag: a reduced rate (q c / (2 V) or alphadot c / (2 V)) was beyond the core's
/// limit in magnitude and was limited to it; no physical motion comes near it, it keeps every
/// model finite for any finite input.
pub const HIALPHA_FLAG_RATE_LIMITED: u32 = 16;

const _: () = {
    assert!(HIALPHA_FLAG_TABLE_CLAMPED == Flags::TABLE_CLAMPED.0);
    assert!(HIALPHA_FLAG_LOW_AIRSPEED == Flags::LOW_AIRSPEED.0);
    assert!(HIALPHA_FLAG_DELAY_HISTORY_SHORT == Flags::DELAY_HISTORY_SHORT.0);
    assert!(HIALPHA_FLAG_NETWORK_EXTRAPOLATED == Flags::NETWORK_EXTRAPOLATED.0);
    assert!(HIALPHA_FLAG_RATE_LIMITED == Flags::RATE_LIMITED.0);
};

/// A short lower-case name of a model kind ("quasi-steady", "state-space", "feed-forward",
/// "recurrent", "onera"), or "unknown" for any other value: a static NUL-terminated string,
/// never NULL, never to be freed. Thread-safe.
#[no_mangle]
pub extern "C" fn hialpha_model_kind_name(kind: HialphaModelKind) -> *const c_char {
    let s: &'static [u8] = match kind {
        HIALPHA_MODEL_QUASI_STEADY => b"quasi-steady\0",
        HIALPHA_MODEL_STATE_SPACE => b"state-space\0",
        HIALPHA_MODEL_FEED_FORWARD => b"feed-forward\0",
        HIALPHA_MODEL_RECURRENT => b"recurrent\0",
        HIALPHA_MODEL_ONERA => b"onera\0",
        _ => b"unknown\0",
    };
    s.as_ptr().cast()
}

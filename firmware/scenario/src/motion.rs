//! The flow the sequence drives every model with: a pitch oscillation through stall on a
//! pure-pitch rig, computed in `f32` from the step number alone (no accumulated time), so that
//! each side computes the same samples from the same operations.
//!
//! `alpha(t) = ALPHA_MEAN + ALPHA_AMP sin(omega t)`, `alpha_dot = q = ALPHA_AMP omega cos(omega
//! t)`, `t = i DT_S`; airspeed `V(t) = V_MEAN + V_AMP sin(omega_v t)`. The range of alpha,
//! -4 deg .. 34 deg, reaches past the tables' upper end (so the clamped path runs too), and
//! over the last [`LOW_SPEED_STEPS`] steps the airspeed drops to 0.2 m/s (below the core's
//! minimum airspeed, so the low-airspeed path runs too).
//!
//! Transcendentals are called as `Real::sin(x)`, never `x.sin()`: on a host with `std` the
//! inherent `f32::sin` would win method resolution and the two sides would use different code.

use hialpha_core::{FlowSample, Real};

/// Steps each model runs for.
pub const STEPS: u32 = 3000;
/// Sample period (s): 500 Hz, a flight-control rate.
pub const DT_S: f32 = 0.002;
/// Mean angle of attack (rad): 15 deg.
pub const ALPHA_MEAN_RAD: f32 = 0.261_799_4;
/// Amplitude of the pitch oscillation (rad): 19 deg.
pub const ALPHA_AMP_RAD: f32 = 0.331_612_56;
/// Pitch oscillation frequency (rad/s): 0.8 Hz.
pub const OMEGA_RAD_S: f32 = 5.026_548;
/// Mean airspeed (m/s).
pub const V_MEAN_M_S: f32 = 25.0;
/// Airspeed variation amplitude (m/s).
pub const V_AMP_M_S: f32 = 3.0;
/// Airspeed variation frequency (rad/s).
pub const OMEGA_V_RAD_S: f32 = 0.7;
/// Number of final steps flown at [`LOW_SPEED_M_S`].
pub const LOW_SPEED_STEPS: u32 = 40;
/// Airspeed of the final steps (m/s), below `hialpha_core::flow::MIN_AIRSPEED_M_S`.
pub const LOW_SPEED_M_S: f32 = 0.2;

/// The flow at the end of step `i` (step 0 is the initial sample).
pub fn sample(i: u32) -> FlowSample<f32> {
    let t = i as f32 * DT_S;
    let phase = OMEGA_RAD_S * t;
    let alpha = ALPHA_MEAN_RAD + ALPHA_AMP_RAD * Real::sin(phase);
    let alpha_dot = ALPHA_AMP_RAD * OMEGA_RAD_S * Real::cos(phase);
    let airspeed = if i + LOW_SPEED_STEPS >= STEPS {
        LOW_SPEED_M_S
    } else {
        V_MEAN_M_S + V_AMP_M_S * Real::sin(OMEGA_V_RAD_S * t)
    };
    FlowSample::pitch(alpha, alpha_dot, airspeed)
}

//! The feature vector every network sees, and the traits through which a
//! [`crate::model::CoefficientModel`] runs a network (as `&'a dyn` references: no allocation,
//! and one `static` network can drive any number of states).
//!
//! ## Feature vector (the project's convention)
//! `[alpha_rad, alpha_dot_hat, q_hat, controls_rad[0], .., controls_rad[MAX_CONTROLS - 1]]`,
//! with `alpha_dot_hat = alphadot c / 2V` and `q_hat = q c / 2V` (see [`crate::flow`]); a network
//! with `IN` inputs uses the first `IN` of them (for a NARX: the first `n_features` at each
//! tap). For [`crate::aero::AeroModel`] `controls_rad[0]` is the canard deflection.

use super::narx::NarxState;
use crate::flow::{FlowSample, Reduced, MAX_CONTROLS};
use crate::real::Real;

/// Length of the feature vector.
pub const N_FEATURES: usize = 3 + MAX_CONTROLS;

/// The feature vector.
pub type Features<F> = [F; N_FEATURES];

/// Builds the feature vector of a sample.
#[inline]
pub fn features<F: Real>(sample: &FlowSample<F>, r: &Reduced<F>) -> Features<F> {
    let mut f = [F::ZERO; N_FEATURES];
    let head = [sample.alpha_rad, r.alpha_dot_hat, r.q_hat];
    for (dst, src) in f
        .iter_mut()
        .zip(head.iter().chain(sample.controls_rad.iter()))
    {
        *dst = *src;
    }
    f
}

/// A stateless network mapping the feature vector to one coefficient.
pub trait FeedForwardNet<F>: Sync + core::fmt::Debug {
    /// The coefficient and whether an input lay outside its training range (its scaled value
    /// beyond [-1, 1]).
    fn eval(&self, features: &Features<F>) -> (F, bool);
    /// True when the network's shape is usable (it needs at most [`N_FEATURES`] inputs).
    fn is_valid(&self) -> bool;
}

/// A network with memory (NARX): its state lives in [`NarxState`].
pub trait RecurrentNet<F>: Sync + core::fmt::Debug {
    /// Puts `st` in the steady state for constant `features`; returns the output and the
    /// extrapolation flag.
    fn settle(&self, st: &mut NarxState<F>, features: &Features<F>) -> (F, bool);
    /// Advances `st` by `dt_s` (> 0) seconds to `features` (the features at the end of the
    /// step); returns the output and the extrapolation flag.
    fn advance(&self, st: &mut NarxState<F>, features: &Features<F>, dt_s: F) -> (F, bool);
    /// True when the network's shape and sample period are usable.
    fn is_valid(&self) -> bool;
}

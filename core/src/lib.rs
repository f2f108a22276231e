//! hialpha-core: every model that runs in a simulation, `no_std` and allocation-free.
//!
//! Models are generic over the float type ([`real::Real`]: `f32` for a Cortex-M4F, `f64` for
//! hosts); their parameters (borrowed `const` tables) are kept apart from their state, so one
//! parameter set drives any number of states. Nothing here knows about files, FMI or C.
#![cfg_attr(not(any(test, feature = "std")), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod aero;
pub mod aircraft;
pub mod blocks;
// Generated form (see its header): kept byte for byte, numbers exactly as written.
#[rustfmt::skip]
#[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
pub mod default_model;
#[cfg(test)]
mod default_model_gen;
#[cfg(test)]
mod default_model_tests;
pub mod flow;
pub mod model;
pub mod nn;
pub mod onera;
pub mod quasi_steady;
pub mod real;
#[cfg(test)]
mod robustness_tests;
pub mod second_order;
pub mod separation_lag;
pub mod serial;
pub mod status;
pub mod table;

pub use flow::{FlowSample, Reduced};
pub use real::Real;
pub use status::{Flags, StepError};

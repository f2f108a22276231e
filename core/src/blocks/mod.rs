//! Blocks that a diagnosis adds to a coefficient model (see `shared/diagnosis-report.md`):
//! a pure time delay, static hysteresis, control-surface increments and a second-order
//! measurement filter. Each has parameters (borrowed, `const`-constructible) and, where it
//! has memory, a fixed-size `Copy` state. [`crate::model::CoefficientModel`] composes them.

pub mod control;
pub mod delay;
pub mod filter;
pub mod hysteresis;

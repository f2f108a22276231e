//! A fourth virtual lab (DOC PLACEHOLDER)

pub mod campaign;
pub mod contract;
mod lsq;
pub mod matrix;
pub mod noise;
pub mod rng;
pub mod sweep;
pub mod truth;
pub mod validity;

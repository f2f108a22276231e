//! Neural-network training for the first seed's two networks: Levenberg-Marquardt with
//! Bayesian regularization and per-experiment noise precisions (see [`lm`] for the
//! equations and conventions).
//!
//! API for the identification tool (in progress, see the end of this file's docs).

mod accumulate;
pub mod fast_tanh;
pub mod ff;
pub mod linalg;
pub mod lm;
pub mod mlp;
pub mod narx;
pub mod rng;
pub mod synthetic;

pub use ff::{train_mlp, train_mlp_from_weights, train_mlp_observed, TrainedMlp, TrainingSet};
pub use lm::{
    EpochRecord, GroupReport, LmConfig, Regularization, StopReason, TrainingReport,
};
pub use mlp::{MlpWeights, OutputScaling, Scaling};
pub use narx::{train_narx, train_narx_observed, NarxConfig, NarxSpec, Sequence, TrainedNarx};

/// What can go wrong in training; every message names the sample, run or setting.
#[derive(Debug, thiserror::Error)]
pub enum NnError {
    /// No data to train on.
    #[error("no training data: {0}")]
    EmptyData(String),
    /// Inconsistent sizes.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// NaN or infinity in the data or the network output.
    #[error("non-finite value: {0}")]
    NonFinite(String),
    /// An invalid setting.
    #[error("invalid training configuration: {0}")]
    BadConfig(String),
}

//! Neural-network training for Ignatyev & Khrabrov's two networks (feed-forward and recurrent
//! NARX): Levenberg-Marquardt with Bayesian regularization and one noise precision per
//! experiment group. Equations, the E_D / E_W convention (sums of squares, not halved, so
//! the implied noise is sigma_g = 1/sqrt(2 beta_g)) and the gamma apportioning are in [`lm`];
//! the network formula and parameter layout in [`mlp`]; the NARX regressor in [`narx`].
//!
//! # API for the identification tool
//!
//! Feed-forward (`ff`):
//! ```no_run
//! use hialpha_train::nn::{train_mlp, LmConfig, Regularization, TrainingSet};
//! // One row per sample: features [alpha_rad, alpha_dot_hat, q_hat, controls_rad...]
//! // (first n_inputs), one coefficient, and the sample's experiment group.
//! let mut set = TrainingSet::new(3, vec!["static".into(), "small".into(), "large".into()]);
//! set.push(&[0.1, 0.0, 0.0], 0.42, 0)?;
//! // ... more samples ...
//! let cfg = LmConfig { hidden: 10, seed: 1, regularization: Regularization::PerGroup,
//!                      ..LmConfig::default() };
//! let net = train_mlp(&set, &cfg)?;            // or train_mlp_observed(.., &mut |epoch| ..)
//! let y = net.predict(&[0.2, 0.01, 0.0]);      // the core's formula, same bits
//! let report = &net.report;                    // alpha, gamma, per-group beta/sigma/gamma,
//!                                              // per-epoch history, stop reason
//! # Ok::<(), hialpha_train::nn::NnError>(())
//! ```
//! `net.weights` ([`MlpWeights`]) holds w1 (H x IN row-major), b1, w2, b2 and the input /
//! output scalings (computed from the training data: each column's range maps to [-1, 1]);
//! `to_core_mlp::<IN, H>()` gives the core's `Mlp<f64, IN, H, 1>` and checks the sizes.
//!
//! Recurrent (`rnn`): resample every run at one sample period T, then
//! ```no_run
//! use hialpha_train::nn::{train_narx, LmConfig, NarxConfig, NarxSpec, Sequence};
//! let runs: Vec<Sequence> = vec![/* name, inputs (n_features per sample), outputs, group */];
//! let spec = NarxSpec { n_features: 3, input_taps: 2, output_taps: 2, sample_period_s: 0.01 };
//! let cfg = NarxConfig { spec, lm: LmConfig { hidden: 8, ..LmConfig::default() },
//!                        closed_loop_epochs: 50 };
//! let groups = vec!["small".to_string(), "large".to_string()];
//! let net = train_narx(&runs, &groups, &cfg)?;
//! // Closed-loop simulation of a run (the warm-up takes the measured outputs):
//! // let y = net.simulate(&run.inputs, &run.outputs)?;
//! // net.open_loop / net.closed_loop: the two phases' reports.
//! # Ok::<(), hialpha_train::nn::NnError>(())
//! ```
//! The regressor layout is the core's (`[u(k), .., u(k-nu+1), y(k-1), .., y(k-ny)]`), so
//! `to_core_narx::<IN, H>()` is a field copy.
//!
//! Determinism: the same data, config and seed give the same bits on any thread count (fixed
//! chunking, chunk results reduced in order; no fused multiply-add). Time figures in the
//! history (`elapsed_s`) are the only non-deterministic fields.
//!
//! Conventional single-beta training for the seed's comparison: `Regularization::Conventional`.

mod accumulate;
mod core_conv;
pub mod ff;
pub mod linalg;
pub mod lm;
pub mod mlp;
pub mod narx;
pub mod rng;
pub mod synthetic;

pub use ff::{train_mlp, train_mlp_from_weights, train_mlp_observed, TrainedMlp, TrainingSet};
pub use lm::{EpochRecord, GroupReport, LmConfig, Regularization, StopReason, TrainingReport};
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

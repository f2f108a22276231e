//! Neural networks evaluated from `const` weight tables: a feed-forward [`mlp::Mlp`] and a
//! recurrent NARX network [`narx::Narx`], both with the [`activation::tanh_approx`] hidden
//! layer. [`network`] defines the feature vector and the traits through which
//! [`crate::model::Dynamics`] runs them (`&'a dyn` references, no allocation).

pub mod activation;
pub mod mlp;
pub mod narx;
pub mod network;

//! Campaigns in the `campaign/1` format: reading (with errors that name file, line and column
//! or key) and writing (temporary file, then rename).

mod types;
pub use types::*;

//! Campaigns in the `campaign/1` format: reading (with errors that name file, line and column
//! or key) and writing (temporary folder, then rename). The format is documented in
//! docs/campaign-format.md.

mod aircraft;
mod csv;
mod error;
mod manifest;
mod read;
mod types;
mod write;

pub use aircraft::{AircraftSpec, Inertia, ThrustSource, FIGHTER_CONTROLS, GENERIC_FIGHTER};
pub use csv::derivative;
pub use error::CampaignError;
pub use manifest::FORMAT;
pub use read::{read_campaign, read_flight_campaign};
pub use types::*;
pub use write::{write_campaign, write_campaign_with, write_flight_campaign};

//! hialpha-train: the std tool around the core — campaigns, the virtual wind tunnel,
//! identification and network training, the seed's comparison, diagnosis, flight simulation,
//! the virtual flight test and the flight-path reconstruction.
//! Training never runs in a simulation: it writes constants (`model.rs`) that the core compiles in.

pub mod campaign;
pub mod compare;
pub mod diagnose;
pub mod emit;
pub mod faults;
pub mod flight;
pub mod generate;
pub mod identify;
pub mod nn;
pub mod simulate;

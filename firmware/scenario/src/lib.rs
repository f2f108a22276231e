//! The model sequence that the Cortex-M4F firmware and the host reference both run, printed
//! as the bit patterns of every `f32` output (see [`record`] for the line format).
//!
//! One crate, two builds: `hialpha-firmware` runs [`run`] on QEMU's mps2-an386 (Cortex-M4F,
//! hardware single precision), `hialpha-tests`' binary `embedded-reference` runs it on the host
//! (x86-64 SSE). IEEE-754 `+ - * /` and `sqrt` round exactly on both, Rust never fuses or
//! reorders float operations, and every transcendental goes through the pure-Rust `libm`
//! (`hialpha_core::Real`), so the two outputs must be equal bit for bit; any difference is a
//! portability bug in the core (a `std` float call, a platform intrinsic, an uninitialised
//! value), which is exactly what scripts/test.d/10-embedded.sh looks for.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

use core::fmt::{self, Write};

use hialpha_core::aero::ModelKind;
use hialpha_core::table::TableError;
use hialpha_core::StepError;

pub mod aero_runs;
pub mod block_runs;
pub mod foundations;
pub mod motion;
pub mod network_runs;
pub mod networks;
pub mod record;

pub use record::Recorder;

/// What went wrong in a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Failure {
    /// A table of the run could not be built.
    Table(TableError),
    /// A step was refused although its input was valid.
    Step(StepError),
    /// The sink refused the output.
    Output,
    /// A check of the sequence failed (what was expected).
    Check(&'static str),
}

/// A failed run: which model, at which step, and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScenarioError {
    /// Tag of the run (first field of its lines).
    pub run: &'static str,
    /// Step at which it failed.
    pub step: u32,
    /// Why.
    pub what: Failure,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "run `{}`, step {}: ", self.run, self.step)?;
        match self.what {
            Failure::Table(e) => write!(f, "table rejected: {e:?}"),
            Failure::Step(e) => write!(f, "step refused: {e}"),
            Failure::Output => f.write_str("could not write the output"),
            Failure::Check(what) => write!(f, "check failed: {what}"),
        }
    }
}

/// What a complete sequence printed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Summary {
    /// Lines of model output (the checksum lines not counted).
    pub lines: u32,
    /// The overall FNV-1a checksum (the `total` line).
    pub checksum: u64,
}

/// Runs every model of the sequence in order, printing to `out`.
pub fn run<W: Write>(out: &mut W) -> Result<Summary, ScenarioError> {
    let mut rec = Recorder::new(out);
    foundations::run(&mut rec)?;
    aero_runs::run(&mut rec, "qs", ModelKind::QuasiSteady)?;
    aero_runs::run(&mut rec, "sl", ModelKind::StateSpace)?;
    network_runs::run(&mut rec)?;
    block_runs::run(&mut rec)?;
    let (lines, checksum) = rec.finish().map_err(|_| ScenarioError {
        run: "total",
        step: 0,
        what: Failure::Output,
    })?;
    Ok(Summary { lines, checksum })
}

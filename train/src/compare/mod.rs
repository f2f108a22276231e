//! `hialpha compare` (in progress).

/// Arguments of `hialpha compare`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `hialpha compare`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("hialpha compare: not built yet")
}

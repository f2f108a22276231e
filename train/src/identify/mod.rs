//! `hialpha identify` (in progress).

/// Arguments of `hialpha identify`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `hialpha identify`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("hialpha identify: not built yet")
}

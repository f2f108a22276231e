//! `hialpha generate` (in progress).

/// Arguments of `hialpha generate`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `hialpha generate`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("hialpha generate: not built yet")
}

//! `hialpha diagnose` (in progress).

/// Arguments of `hialpha diagnose`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `hialpha diagnose`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("hialpha diagnose: not built yet")
}

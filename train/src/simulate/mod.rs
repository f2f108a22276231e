//! `hialpha simulate` (in progress).

/// Arguments of `hialpha simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `hialpha simulate`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("hialpha simulate: not built yet")
}

//! `poresph info`.

use super::Global;

/// Arguments of `poresph info`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `poresph info`.
pub fn run(_args: Args, _global: &Global) -> anyhow::Result<()> {
    anyhow::bail!("'poresph info' is not built yet")
}

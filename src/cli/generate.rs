//! `poresph generate`.

use super::Global;

/// Arguments of `poresph generate`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `poresph generate`.
pub fn run(_args: Args, _global: &Global) -> anyhow::Result<()> {
    anyhow::bail!("'poresph generate' is not built yet")
}

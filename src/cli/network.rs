//! `poresph network`.

use super::Global;

/// Arguments of `poresph network`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `poresph network`.
pub fn run(_args: Args, _global: &Global) -> anyhow::Result<()> {
    anyhow::bail!("'poresph network' is not built yet")
}

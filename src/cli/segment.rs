//! `poresph segment`.

use super::Global;

/// Arguments of `poresph segment`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `poresph segment`.
pub fn run(_args: Args, _global: &Global) -> anyhow::Result<()> {
    anyhow::bail!("'poresph segment' is not built yet")
}

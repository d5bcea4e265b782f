//! `poresph sph`.

use super::Global;

/// Arguments of `poresph sph`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `poresph sph`.
pub fn run(_args: Args, _global: &Global) -> anyhow::Result<()> {
    anyhow::bail!("'poresph sph' is not built yet")
}

//! `poresph pores`.

use super::Global;

/// Arguments of `poresph pores`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `poresph pores`.
pub fn run(_args: Args, _global: &Global) -> anyhow::Result<()> {
    anyhow::bail!("'poresph pores' is not built yet")
}

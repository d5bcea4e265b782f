//! Command-line interface: turns arguments into library calls and results into text, JSON or
//! files. No physics here.

mod common;
mod compare;
mod format;
mod generate;
mod info;
mod lbm;
mod network;
mod pores;
mod progress;
mod segment;
mod solute_args;
mod sph;
mod sph_image;
mod sph_solid;
mod transport;

use clap::{Parser, Subcommand};
pub use common::Global;

/// Flow and solute transport in the pore space of micro-CT images.
#[derive(Parser, Debug)]
#[command(name = "poresph", version, about, propagate_version = true)]
struct Cli {
    #[command(flatten)]
    global: Global,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Dims, dtype, voxel size, intensity histogram and porosity of a volume.
    Info(info::Args),
    /// Segment a grayscale volume into pore (1) and solid (0).
    Segment(segment::Args),
    /// Label pore components (6/18/26-connected) and classify them.
    Pores(pores::Args),
    /// Write synthetic samples with analytic permeability in the sidecar.
    Generate(generate::Args),
    /// Extract a pore network and solve for permeability.
    Network(network::Args),
    /// SPH particle simulations.
    Sph(sph::Args),
    /// A tracer through the pore network: steady Darcy flow, then advection–diffusion between
    /// pores; breakthrough curve, mean arrival time and dispersion.
    Transport(transport::Args),
    /// Permeability by a direct lattice Boltzmann Stokes solve on the voxels (reference).
    Lbm(lbm::Args),
    /// The pore network against the direct lattice Boltzmann solve on the same image: k, run
    /// time, and throat-by-throat conductances.
    Compare(compare::Args),
}

/// Parses `std::env::args` and runs the chosen subcommand.
pub fn run() -> anyhow::Result<()> {
    let cli = parse_args()?;
    cli.global.install_thread_pool()?;
    match cli.command {
        Command::Info(a) => info::run(a, &cli.global),
        Command::Segment(a) => segment::run(a, &cli.global),
        Command::Pores(a) => pores::run(a, &cli.global),
        Command::Generate(a) => generate::run(a, &cli.global),
        Command::Network(a) => network::run(a, &cli.global),
        Command::Sph(a) => sph::run(a, &cli.global),
        Command::Transport(a) => transport::run(a, &cli.global),
        Command::Lbm(a) => lbm::run(a, &cli.global),
        Command::Compare(a) => compare::run(a, &cli.global),
    }
}

/// Parses the command line. `--help` and `--version` print and exit 0 as clap does; any other
/// flag error becomes this program's one-line error (clap's first paragraph; `--help` has the
/// rest).
fn parse_args() -> anyhow::Result<Cli> {
    use clap::error::ErrorKind;
    match Cli::try_parse() {
        Ok(cli) => Ok(cli),
        Err(e)
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) =>
        {
            e.exit()
        }
        Err(e) => {
            let text = e.render().to_string();
            // The first paragraph, on one line.
            let words: Vec<&str> =
                text.lines().map(str::trim).skip_while(|l| l.is_empty()).take_while(|l| !l.is_empty()).collect();
            anyhow::bail!("{} (see --help)", words.join(" ").trim_start_matches("error: "))
        }
    }
}

//! Options shared by every subcommand and the volume-input flags.

use crate::io::alpha_table::read_alpha_table;
use anyhow::Context;
use clap::Args as ClapArgs;
use poresph_network::conductance::{ConductanceModel, SeedAlpha};
use poresph_network::grid::{Axis, Grid};
use std::path::Path;
use std::sync::Arc;

/// Largest `--threads`: more than the cores of any machine this runs on, and far beyond it a
/// pool only costs start-up time (4000 threads took 27 s to run `info` on a 1 kB file, 100 000
/// did not finish).
pub const MAX_THREADS: usize = 1024;

/// Global flags.
#[derive(ClapArgs, Debug, Clone)]
pub struct Global {
    /// Print nothing but errors: no progress, summaries, tables or warnings (data asked for
    /// on stdout with `--json -` is still written).
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// Worker threads, 1 to 1024 (default: all cores). Results are deterministic for a given count.
    #[arg(long, global = true)]
    pub threads: Option<usize>,
}

impl Global {
    /// Sets up the rayon pool once.
    pub fn install_thread_pool(&self) -> anyhow::Result<()> {
        if let Some(n) = self.threads {
            anyhow::ensure!((1..=MAX_THREADS).contains(&n), "--threads must be between 1 and {MAX_THREADS}, got {n}");
            rayon::ThreadPoolBuilder::new().num_threads(n).build_global().context("setting up the thread pool")?;
        }
        Ok(())
    }

    /// Prints `text` (a summary, table or "wrote" line) to stdout unless `--quiet`.
    pub fn print(&self, text: &str) {
        if !self.quiet {
            print!("{text}");
        }
    }

    /// Prints a warning line to stderr unless `--quiet`.
    pub fn warn(&self, text: &str) {
        if !self.quiet {
            eprintln!("warning: {text}");
        }
    }
}

/// Checks the value of a `--voxel-size` flag: a positive length in metres.
pub fn check_voxel_size_flag(v: f64) -> anyhow::Result<()> {
    let (lo, hi) = crate::io::VOXEL_SIZE_RANGE_M;
    anyhow::ensure!(
        crate::io::is_voxel_size(v),
        "--voxel-size must be a positive length in metres, from {lo:e} to {hi:e} m, got {v:e}"
    );
    Ok(())
}

/// Checks that an output path ends in one of `endings` (case-insensitive, e.g. `".raw.gz"`);
/// the error names the path and says what is written there.
pub fn check_output_ending(path: &Path, endings: &[&str], what: &str) -> anyhow::Result<()> {
    let name = path.to_string_lossy().to_ascii_lowercase();
    anyhow::ensure!(
        endings.iter().any(|e| name.ends_with(e)),
        "{}: {what} is written here, so the path must end in {}",
        path.display(),
        endings.join(", ")
    );
    Ok(())
}

/// Flags that say how to read an input volume; each overrides the sidecar or file tags.
#[derive(ClapArgs, Debug, Clone, Default)]
pub struct InputArgs {
    /// Raw volume shape as NZ,NY,NX (voxels; x varies fastest on disk).
    #[arg(long, value_delimiter = ',', value_name = "NZ,NY,NX")]
    pub dims: Option<Vec<usize>>,
    /// Raw element type: uint8, uint16 or float32.
    #[arg(long)]
    pub dtype: Option<String>,
    /// Voxel edge length in metres (e.g. 2.25e-6).
    #[arg(allow_hyphen_values = true, long)]
    pub voxel_size: Option<f64>,
    /// Sample value that marks pore voxels in a binary image.
    #[arg(allow_hyphen_values = true, long)]
    pub pore_value: Option<f64>,
}

impl InputArgs {
    /// Reads `path` with these overrides.
    pub fn read(&self, path: &Path) -> anyhow::Result<crate::volume::Volume> {
        if let Some(v) = self.voxel_size {
            check_voxel_size_flag(v)?;
        }
        if let Some(v) = self.pore_value {
            anyhow::ensure!(v.is_finite(), "--pore-value must be a finite sample value, got {v}");
        }
        if let Some(d) = &self.dims {
            anyhow::ensure!(d.len() == 3, "--dims needs three extents NZ,NY,NX, got {}", d.len());
        }
        let opts = crate::io::ReadOptions {
            dims: self.dims.as_ref().map(|d| [d[0], d[1], d[2]]),
            dtype: self.dtype.clone(),
            voxel_size_m: self.voxel_size,
            pore_value: self.pore_value,
        };
        Ok(crate::io::read_volume(path, &opts)?)
    }

    /// Reads a segmented image for a flow solve: its pore mask and voxel edge (m). Refuses a
    /// missing voxel size (k scales with its square, so none is assumed) and a grayscale image.
    pub fn read_pore_image(&self, path: &Path) -> anyhow::Result<(Grid<bool>, f64)> {
        // Read errors name the file themselves; flag errors are about the flag.
        let volume = self.read(path)?;
        let Some(h) = volume.voxel_size_m else {
            let missing = match crate::io::Format::of(path) {
                Ok(crate::io::Format::TiffStack | crate::io::Format::TiffSlices) => {
                    "the TIFF has no XResolution with a ResolutionUnit of inch or cm, nor an ImageJ unit"
                }
                _ => "the sidecar's voxel_size_m is missing or null",
            };
            anyhow::bail!(
                "{}: no voxel size ({missing}); pass --voxel-size in metres, e.g. --voxel-size 2.25e-6. \
                 poresph does not assume 1 m: permeability scales with its square",
                path.display()
            );
        };
        let Some(mask) = volume.pore_mask() else {
            anyhow::bail!(
                "{}: grayscale image without pore_value; segment it first (poresph segment) or pass --pore-value",
                path.display()
            );
        };
        Ok((mask, h))
    }
}

/// The input of a flow solve: a segmented image and the axes to solve along.
#[derive(ClapArgs, Debug, Clone)]
pub struct FlowImageArgs {
    /// Segmented image (raw + JSON sidecar, or as the input flags describe).
    pub image: std::path::PathBuf,
    #[command(flatten)]
    pub input: InputArgs,
    /// Flow axis: x, y, z, a comma-separated list, or all.
    #[arg(long, value_enum, ignore_case = true, value_delimiter = ',', default_value = "all")]
    pub axis: Vec<AxisChoice>,
}

/// The input of a single-axis run: a segmented image and the flow axis.
#[derive(ClapArgs, Debug, Clone)]
pub struct AxisImageArgs {
    /// Segmented image (raw + JSON sidecar, TIFF, or as the input flags describe).
    pub image: std::path::PathBuf,
    #[command(flatten)]
    pub input: InputArgs,
    /// Flow axis: x, y or z.
    #[arg(long, default_value = "x")]
    pub axis: Axis,
}

/// `--conductance`: the network's conduit model.
#[derive(ClapArgs, Debug, Clone)]
pub struct ConductanceArgs {
    /// Conduit model (the formulas: docs of poresph_network::conductance). seed:ALPHA sets the
    /// seed model's α; seed-table:FILE reads α(ξ) from a CSV of 'xi,alpha' lines (ξ =
    /// θ^(1/3)/γ^(1/2), θ the section's convexity and γ its elongation, see
    /// poresph_network::extract::section_shape).
    #[arg(long, value_parser = ConductanceParser, default_value_t = ConductanceModel::default())]
    pub conductance: ConductanceModel,
}

/// One value of a `--axis` list.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum AxisChoice {
    /// Along x.
    X,
    /// Along y.
    Y,
    /// Along z.
    Z,
    /// x, y and z.
    All,
}

impl FlowImageArgs {
    /// The requested axes in the order given, each once (`all` is x, y, z).
    pub fn axes(&self) -> Vec<Axis> {
        let mut axes = Vec::new();
        for choice in &self.axis {
            let add: &[Axis] = match choice {
                AxisChoice::X => &[Axis::X],
                AxisChoice::Y => &[Axis::Y],
                AxisChoice::Z => &[Axis::Z],
                AxisChoice::All => &Axis::ALL,
            };
            for a in add {
                if !axes.contains(a) {
                    axes.push(*a);
                }
            }
        }
        axes
    }

    /// The pore mask and voxel edge (m), see [`InputArgs::read_pore_image`].
    pub fn read(&self) -> anyhow::Result<(Grid<bool>, f64)> {
        self.input.read_pore_image(&self.image)
    }
}

/// `--refine N`: how many lattice nodes per voxel edge a direct solve runs on.
#[derive(ClapArgs, Debug, Clone)]
pub struct RefineArgs {
    /// Direct solve on N lattice nodes per voxel edge: the same staircase solved N times
    /// finer, to check that k has converged where throats are one or two voxels wide (the
    /// node average overestimates a channel N nodes wide by about 1/N²). Memory grows as N³,
    /// time as about N⁵. A comma-separated list of increasing N (e.g. 1,2,3) is a convergence
    /// study: k on each lattice and, from the three finest, the observed order, the
    /// extrapolated k and the finest k's uncertainty (`compare` checks the network conduit by
    /// conduit against the finest and gives its error against the extrapolated k too).
    #[arg(long, value_delimiter = ',', default_value = "1", value_parser = clap::value_parser!(u16).range(1..=8))]
    pub refine: Vec<u16>,
}

impl RefineArgs {
    /// The levels N (1 ..= 8 each), strictly increasing.
    pub fn levels(&self) -> anyhow::Result<Vec<usize>> {
        let n: Vec<usize> = self.refine.iter().map(|&n| n as usize).collect();
        if n.windows(2).any(|w| w[1] <= w[0]) {
            anyhow::bail!("--refine {}: the levels of a convergence study must increase strictly", self.list());
        }
        Ok(n)
    }

    fn list(&self) -> String {
        self.refine.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(",")
    }
}

/// The named conduit models of `--conductance` (with `seed:ALPHA` and `seed-table:FILE`
/// besides, which carry a parameter).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum ModelName {
    /// The default: series model, narrowing conduits capped at their layers' floor times the
    /// neck penalty, open conduits charged by their own layers.
    VoxelStokesLayers,
    /// The same with open conduits in series too.
    VoxelStokesFloor,
    /// The series model of exact voxel-section Stokes conductances, uncapped.
    VoxelStokes,
    /// Hagen–Poiseuille on the circle of equal area.
    HagenPoiseuille,
    /// Patzek / Valvatne–Blunt shape factor.
    ShapeFactor,
    /// The seed's Γ = 4απ r_eff² r_h² with α = 1.
    Seed,
}

/// The typed value of `--conductance`: a [`ModelName`], `seed:ALPHA`, or `seed-table:FILE`
/// (whose α(ξ) table is read here). Its default is [`ConductanceModel::default`], written once.
#[derive(Clone, Copy, Debug)]
pub struct ConductanceParser;

impl clap::builder::TypedValueParser for ConductanceParser {
    type Value = ConductanceModel;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<ConductanceModel, clap::Error> {
        let s = value.to_string_lossy();
        parse_model(&s).map_err(|e| {
            let flag = arg.map_or("--conductance".to_string(), |a| a.to_string());
            clap::Error::raw(clap::error::ErrorKind::InvalidValue, format!("{flag}: {e:#}\n")).with_cmd(cmd)
        })
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        use clap::ValueEnum;
        let named = ModelName::value_variants().iter().filter_map(|m| m.to_possible_value());
        let parametric = ["seed:ALPHA", "seed-table:FILE"].into_iter().map(clap::builder::PossibleValue::new);
        Some(Box::new(named.chain(parametric)))
    }
}

/// `--conductance`: a model name, or `seed-table:FILE` whose α(ξ) table is read here.
fn parse_model(s: &str) -> anyhow::Result<ConductanceModel> {
    if let Some(file) = s.strip_prefix("seed-table:") {
        let table = read_alpha_table(Path::new(file)).map_err(anyhow::Error::msg)?;
        return Ok(ConductanceModel::Seed { alpha: SeedAlpha::Table(Arc::new(table)) });
    }
    use clap::ValueEnum;
    if let Ok(name) = ModelName::from_str(s, false) {
        return Ok(match name {
            ModelName::VoxelStokesLayers => ConductanceModel::VoxelStokesLayers,
            ModelName::VoxelStokesFloor => ConductanceModel::VoxelStokesFloor,
            ModelName::VoxelStokes => ConductanceModel::VoxelStokes,
            ModelName::HagenPoiseuille => ConductanceModel::HagenPoiseuille,
            ModelName::ShapeFactor => ConductanceModel::ShapeFactor,
            ModelName::Seed => ConductanceModel::Seed { alpha: SeedAlpha::Constant(1.0) },
        });
    }
    s.parse().map_err(anyhow::Error::msg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Flow {
        #[command(flatten)]
        flow: FlowImageArgs,
    }

    fn axes(list: &str) -> Result<Vec<Axis>, clap::Error> {
        Flow::try_parse_from(["t", "img.raw", "--axis", list]).map(|f| f.flow.axes())
    }

    #[test]
    fn axis_lists_keep_their_order_once_each_and_refuse_unknown_axes() {
        assert_eq!(axes("y").unwrap(), [Axis::Y]);
        assert_eq!(axes("Z,x").unwrap(), [Axis::Z, Axis::X]);
        assert_eq!(axes("y,all,y").unwrap(), [Axis::Y, Axis::X, Axis::Z]);
        assert_eq!(Flow::try_parse_from(["t", "img.raw"]).unwrap().flow.axes(), Axis::ALL);
        assert!(axes("w").is_err());
    }
}

//! `poresph pores`: label the pore (and solid) phase and classify the components.

use super::common::{check_output_ending, InputArgs};
use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use crate::io::tiff::{write_stack, WriteOptions};
use crate::report::pores::PoresReport;
use anyhow::Context;
use poresph_network::classify::classify_runs;
use poresph_network::labeling::{label_phase_runs, label_runs, Connectivity, RunLabels};
use std::path::{Path, PathBuf};

/// Arguments of `poresph pores`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Segmented image (raw + JSON sidecar); pore voxels are those equal to the pore value.
    pub image: PathBuf,
    #[command(flatten)]
    pub input: InputArgs,
    /// Voxel neighbourhood: 6 (faces), 18 (+ edges) or 26 (+ corners).
    #[arg(long, default_value = "26", value_parser = parse_connectivity)]
    pub connectivity: Connectivity,
    /// Which phase to label: pore, solid (floating grains) or both.
    #[arg(long, value_enum, default_value_t = Phase::Both)]
    pub phase: Phase,
    /// Write the report as JSON to PATH ('-' = stdout, then no table is printed).
    #[arg(long, value_name = "PATH")]
    pub json: Option<PathBuf>,
    /// Write the label volume as a uint32 TIFF stack (page = z; 0 = other phase, ids 1..=count in
    /// C order of first voxel), with the voxel size. Pore labels unless --phase solid.
    #[arg(long, value_name = "OUT.tif")]
    pub labels: Option<PathBuf>,
}

/// Phase selection of `poresph pores`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Pore phase only.
    Pore,
    /// Solid phase only.
    Solid,
    /// Both phases.
    Both,
}

/// Runs `poresph pores`.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    let connectivity = args.connectivity;
    if let Some(out) = &args.labels {
        check_output_ending(out, &[".tif", ".tiff"], "the --labels volume (a uint32 TIFF stack)")?;
    }
    let spinner = Spinner::start(global, format!("reading {}", args.image.display()));
    let volume = args.input.read(&args.image)?;
    let voxel_size_m = volume.voxel_size_m;
    let mask = volume.pore_mask().with_context(|| {
        format!(
            "{}: no pore value known for this image: run `poresph segment` first, or pass --pore-value if it is already binary",
            args.image.display()
        )
    })?;
    drop(volume);
    let pore_voxels = mask.count_true();
    if args.phase != Phase::Solid && pore_voxels == 0 {
        anyhow::bail!(
            "{}: all-solid image: no voxel equals the pore value, nothing to label (check --pore-value or the segmentation)",
            args.image.display()
        );
    }
    if args.phase == Phase::Solid && pore_voxels == mask.dims().len() {
        anyhow::bail!("{}: all-pore image: no solid voxels to label", args.image.display());
    }

    // Labels are kept as x-runs: the label volume is only written out, never needed whole.
    let labels_out = args.labels.as_deref();
    let pore = (args.phase != Phase::Solid).then(|| {
        spinner.stage("labeling the pore phase");
        let labels = label_runs(&mask, connectivity);
        spinner.stage("classifying pore components");
        (classify_runs(&labels, connectivity), labels)
    });
    if let (Some((_, labels)), Some(out)) = (&pore, labels_out) {
        spinner.stage(format!("writing {}", out.display()));
        write_labels(out, labels, voxel_size_m)?;
    }
    let pore = pore.map(|(c, _)| c);
    let solid = (args.phase != Phase::Pore).then(|| {
        spinner.stage("labeling the solid phase");
        let labels = label_phase_runs(&mask, false, connectivity);
        (classify_runs(&labels, connectivity), labels)
    });
    if let (Some((_, labels)), Some(out), Phase::Solid) = (&solid, labels_out, args.phase) {
        write_labels(out, labels, voxel_size_m)?;
    }
    let solid = solid.map(|(c, _)| c);
    drop(spinner);

    // Count pore voxels from the classification when there is one: saves a pass over the mask.
    let porosity = match (&pore, &solid) {
        (Some(p), _) => p.phase.fraction,
        (None, Some(s)) => (s.dims.len() as u64 - s.phase.voxels) as f64 / s.dims.len() as f64,
        (None, None) => mask.fraction_true(),
    };
    let report = PoresReport::new(&args.image, voxel_size_m, porosity, pore.as_ref(), solid.as_ref());
    if let Some(p) = args.json.as_deref() {
        write_json(p, &report)?;
    }
    if args.json.as_deref() != Some(Path::new("-")) {
        global.print(&report.table());
    }
    Ok(())
}

/// Parses `6`, `18` or `26`.
pub fn parse_connectivity(s: &str) -> Result<Connectivity, String> {
    s.parse::<u32>().ok().and_then(Connectivity::from_count).ok_or_else(|| format!("'{s}' is not 6, 18 or 26"))
}

/// Writes the `--labels` volume, a uint32 TIFF stack with the voxel size when known (its file
/// ending is checked before any work is done).
fn write_labels(out: &Path, labels: &RunLabels, voxel_size_m: Option<f64>) -> anyhow::Result<()> {
    write_stack(out, &labels.to_labels().grid, &WriteOptions { voxel_size_m, ..Default::default() })?;
    Ok(())
}

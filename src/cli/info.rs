//! `poresph info`: what a volume is (shape, type, voxel size, intensities, porosity).

use super::common::InputArgs;
use super::format::{length, write_json};
use super::progress::Spinner;
use super::Global;
use crate::segment::inspect::{inspect, VolumeInfo};
use anyhow::Context;
use std::path::PathBuf;

/// Arguments of `poresph info`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Volume: .tif/.tiff stack, a directory of 2-D TIFF slices, .raw or .raw.gz (shape from the
    /// <stem>.json sidecar or --dims).
    pub image: PathBuf,
    #[command(flatten)]
    pub input: InputArgs,
    /// Write the report as JSON to PATH; "-" prints JSON to stdout instead of the text.
    #[arg(long, value_name = "PATH|-")]
    pub json: Option<PathBuf>,
}

/// Runs `poresph info`.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    let spinner = Spinner::start(global, format!("reading {}", args.image.display()));
    let volume = args.input.read(&args.image)?;
    spinner.stage("histogram");
    let info = inspect(&volume);
    drop(spinner);
    let to_stdout = args.json.as_ref().is_some_and(|p| p.as_os_str() == "-");
    if !to_stdout {
        global.print(&text(&info));
    }
    if let Some(path) = &args.json {
        write_json(path, &info).with_context(|| format!("{}", args.image.display()))?;
    }
    Ok(())
}

/// The human-readable report.
fn text(i: &VolumeInfo) -> String {
    let [nz, ny, nx] = i.dims;
    let mut s = format!("file         {}\n", i.source);
    s += &format!("dims         {nz} x {ny} x {nx} (z, y, x) = {} voxels\n", i.voxels);
    s += &format!("dtype        {}\n", i.dtype);
    s += &match (i.voxel_size_m, i.extent_m) {
        (Some(v), Some([ez, ey, ex])) => {
            format!("voxel size   {} ({v:e} m); extent {} x {} x {}\n", length(v), length(ez), length(ey), length(ex))
        }
        _ => "voxel size   unknown (give --voxel-size in metres)\n".to_string(),
    };
    let q = &i.intensity;
    s += &format!(
        "intensity    min {}, max {}, mean {:.3}, std {:.3} (file intensity units)\n",
        q.min, q.max, q.mean, q.std
    );
    let pct: Vec<String> = q.percentiles.iter().map(|p| format!("p{} {}", p.p, p.value)).collect();
    let res = if q.bin_width == 1.0 { "exact".to_string() } else { format!("to a bin width of {:.4e}", q.bin_width) };
    s += &format!("percentiles  {} ({res})\n", pct.join(", "));
    s += &match (i.otsu_threshold, i.otsu_dark_fraction) {
        (Some(t), Some(f)) => {
            format!("otsu         {t} (value <= {t}: fraction {f:.6}; the porosity if pores are dark)\n")
        }
        _ => "otsu         undefined: the image is constant\n".to_string(),
    };
    if let (Some(pv), Some(n), Some(phi)) = (i.pore_value, i.pore_voxels, i.porosity) {
        let note = match n {
            0 => " (all solid: no pore space)".to_string(),
            n if n == i.voxels => " (all pore: no solid)".to_string(),
            _ => String::new(),
        };
        s += &format!("porosity     {phi:.6} ({n} pore voxels with value {pv}){note}\n");
    }
    s
}

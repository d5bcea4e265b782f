//! `poresph segment`: grayscale → binary (1 = pore), optionally with Deriche pore walls.

use super::common::{check_output_ending, InputArgs};
use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use crate::io::sidecar::{write_sidecar, Sidecar};
use crate::io::tiff::{write_stack, Compression, WriteOptions};
use crate::segment::denoise::{Denoise, DEFAULT_SIGMA};
use crate::segment::edges::EdgeParams;
use crate::segment::pipeline::{segment, Method, Params};
use crate::segment::PoreIs;
use anyhow::Context;
use poresph_network::grid::Grid;
use std::path::{Path, PathBuf};

/// Threshold method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Otsu's automatic threshold.
    Otsu,
    /// The value given by --threshold.
    Threshold,
}

/// Denoising filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum DenoiseArg {
    /// No filter.
    None,
    /// 3×3×3 median.
    Median,
    /// Separable Gaussian of --sigma voxels.
    Gaussian,
}

/// Arguments of `poresph segment`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Grayscale volume: .tif/.tiff stack, a directory of 2-D TIFF slices, .raw or .raw.gz.
    pub image: PathBuf,
    #[command(flatten)]
    pub input: InputArgs,
    /// Output segmentation (u8, 1 = pore, 0 = solid): .tif/.tiff stack, or .raw/.raw.gz with a
    /// <stem>.json sidecar (dims, dtype, voxel_size_m, pore_value = 1, porosity, threshold).
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// How to choose the threshold.
    #[arg(long, value_enum, default_value_t = MethodArg::Otsu)]
    pub method: MethodArg,
    /// Threshold in input intensity units (implies --method threshold); pore = value <= T when
    /// pores are dark, value > T when bright.
    #[arg(allow_hyphen_values = true, long, value_name = "T")]
    pub threshold: Option<f64>,
    /// Which phase is pore (in X-ray CT, air-filled pores are dark).
    #[arg(long, value_enum, default_value_t = Params::default().pore_is)]
    pub pore_is: PoreIs,
    /// Filter applied before thresholding and edge detection.
    #[arg(long, value_enum, default_value_t = DenoiseArg::None)]
    pub denoise: DenoiseArg,
    /// Gaussian standard deviation in voxels (with --denoise gaussian).
    #[arg(allow_hyphen_values = true, long, default_value_t = DEFAULT_SIGMA, value_name = "VOXELS")]
    pub sigma: f64,
    /// Detect pore walls with the Deriche edge detector and report their agreement with the
    /// threshold interface (precision/recall/F1 within --tolerance voxels).
    #[arg(long)]
    pub edges: bool,
    /// Deriche α in 1/voxel (smaller = more smoothing; filter width ≈ 2/α voxels).
    #[arg(allow_hyphen_values = true, long, default_value_t = EdgeParams::default().alpha, value_name = "PER_VOXEL")]
    pub alpha: f64,
    /// Upper hysteresis threshold on |∇I| in intensity units per voxel (default: automatic, Otsu
    /// of the gradient maxima).
    #[arg(allow_hyphen_values = true, long, value_name = "GRAD")]
    pub edge_high: Option<f64>,
    /// Lower hysteresis threshold in intensity units per voxel (default: half the upper).
    #[arg(allow_hyphen_values = true, long, value_name = "GRAD")]
    pub edge_low: Option<f64>,
    /// Agreement tolerance in voxels (Chebyshev distance).
    #[arg(long, default_value_t = Params::default().tolerance_voxels, value_name = "VOXELS")]
    pub tolerance: usize,
    /// Write the wall voxels (u8, 1 = wall) as a TIFF stack; implies --edges.
    #[arg(long, value_name = "WALLS.tif")]
    pub edges_out: Option<PathBuf>,
    /// TIFF compression of the written stacks.
    #[arg(long, value_enum, default_value_t = Compression::Deflate)]
    pub compression: Compression,
    /// Write the report as JSON to PATH ("-" = stdout instead of the text).
    #[arg(long, value_name = "PATH|-")]
    pub json: Option<PathBuf>,
}

/// Runs `poresph segment`.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    let method = match (args.method, args.threshold) {
        (_, Some(t)) => Method::Fixed(t),
        (MethodArg::Otsu, None) => Method::Otsu,
        (MethodArg::Threshold, None) => anyhow::bail!("--method threshold needs --threshold T"),
    };
    let denoise = match args.denoise {
        DenoiseArg::None => Denoise::None,
        DenoiseArg::Median => Denoise::Median,
        DenoiseArg::Gaussian => Denoise::Gaussian { sigma: args.sigma },
    };
    let edges = (args.edges || args.edges_out.is_some()).then_some(EdgeParams {
        alpha: args.alpha,
        high: args.edge_high,
        low: args.edge_low,
        pore_is: args.pore_is,
    });
    check_output_ending(
        &args.output,
        &[".tif", ".tiff", ".raw", ".raw.gz"],
        "the segmentation (a TIFF stack or raw + sidecar)",
    )?;
    let spinner = Spinner::start(global, format!("reading {}", args.image.display()));
    let volume = args.input.read(&args.image)?;
    spinner.stage(if edges.is_some() { "segmenting and detecting walls" } else { "segmenting" });
    let params = Params { method, pore_is: args.pore_is, denoise, edges, tolerance_voxels: args.tolerance };
    let outcome = segment(&volume.samples, &params).with_context(|| format!("{}", args.image.display()))?;
    let summary = outcome.summary();
    spinner.stage(format!("writing {}", args.output.display()));
    let tiff_opts = WriteOptions { compression: args.compression, voxel_size_m: volume.voxel_size_m };
    write_mask(&args.output, &outcome.segmentation.mask, &tiff_opts, &summary, &args.image)?;
    if let (Some(path), Some(walls)) = (&args.edges_out, &outcome.walls) {
        write_stack(path, &walls.walls.map(|&w| w as u8), &tiff_opts)?;
    }
    drop(spinner);
    if args.json.as_ref().is_some_and(|p| p.as_os_str() == "-") {
        return write_json(Path::new("-"), &summary);
    }
    let t = summary.threshold;
    let rule = match summary.pore_is {
        PoreIs::Dark => format!("pore = value <= {t}"),
        PoreIs::Bright => format!("pore = value > {t}"),
    };
    let mut text = format!("threshold    {t} (file intensity units; {rule})\n");
    text += &format!(
        "porosity     {:.6} ({} pore voxels of {})\n",
        summary.porosity,
        summary.pore_voxels,
        volume.dims().len()
    );
    if let (Some(w), Some(a)) = (&summary.walls, &summary.agreement) {
        text += &format!(
            "walls        {} wall voxels from {} Deriche edge voxels (alpha {} /voxel, hysteresis {:.3} / {:.3} intensity/voxel)\n",
            w.wall_voxels, w.edge_voxels, w.alpha, w.high, w.low
        );
        text += &format!(
            "agreement    within {} voxel of the {} threshold-interface voxels: precision {:.3}, recall {:.3}, F1 {:.3}\n",
            a.tolerance_voxels, a.reference_voxels, a.precision, a.recall, a.f1
        );
    }
    text += &format!("wrote        {}\n", args.output.display());
    if let Some(p) = &args.edges_out {
        text += &format!("wrote        {}\n", p.display());
    }
    global.print(&text);
    if let Some(p) = &args.json {
        write_json(p, &summary)?;
    }
    Ok(())
}

fn write_mask(
    out: &Path,
    mask: &Grid<u8>,
    tiff_opts: &WriteOptions,
    summary: &crate::segment::pipeline::Summary,
    source: &Path,
) -> anyhow::Result<()> {
    let name = out.to_string_lossy().to_ascii_lowercase();
    if name.ends_with(".tif") || name.ends_with(".tiff") {
        write_stack(out, mask, tiff_opts)?;
        return Ok(());
    }
    crate::io::raw::write_raw_u8(out, mask)?;
    let mut extra = serde_json::Map::new();
    extra.insert("porosity".into(), summary.porosity.into());
    extra.insert("threshold".into(), summary.threshold.into());
    extra.insert("pore_is".into(), serde_json::to_value(summary.pore_is)?);
    extra.insert("segmented_from".into(), source.display().to_string().into());
    let sidecar = Sidecar {
        dims: Some(mask.dims().zyx()),
        dtype: Some("uint8".into()),
        voxel_size_m: tiff_opts.voxel_size_m,
        pore_value: Some(1.0),
        default_crop: None,
        extra,
    };
    write_sidecar(out, &sidecar)?;
    Ok(())
}

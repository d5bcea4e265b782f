//! `poresph lbm`: the permeability of a segmented image by a direct lattice Boltzmann Stokes
//! solve, the reference a pore network is checked against where no exact answer exists.

use super::common::{refined_lattice, FlowImageArgs, RefineArgs};
use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use crate::export::vtk::{DataArray, ImageData};
use crate::report::lbm::{LbmAxis, LbmConvergence, LbmImage, LbmLevel, LbmReport};
use anyhow::Context;
use poresph_lbm::{permeability, Inlet, Lateral, LbmParams, Stop};
use poresph_network::grid::Axis;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `poresph lbm`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub flow: FlowImageArgs,
    /// Fluid layers before and after the image along the flow axis, in voxels (0: treat the
    /// image as one period of a periodic medium).
    #[arg(long, default_value_t = LbmParams::default().buffer)]
    pub buffer: usize,
    /// Faces normal to the flow: buffer (`--buffer` reservoirs) or mirror (the image and its
    /// mirror image along the flow axis as one period: exactly uniform pressure and normal
    /// flow on both faces, the network's isobaric faces; twice the nodes, no buffer).
    #[arg(long, default_value = "buffer")]
    pub inlet: Inlet,
    #[command(flatten)]
    pub refine: RefineArgs,
    /// Faces parallel to the flow: mirror (free slip, as `poresph network`) or wall (no slip).
    #[arg(long, default_value = "mirror")]
    pub lateral: String,
    /// Symmetric relaxation time τ⁺ in (0.5, 1000] (k does not depend on it, convergence speed does).
    #[arg(allow_hyphen_values = true, long, default_value_t = LbmParams::default().tau)]
    pub tau: f64,
    /// Stop when k changes by less than this (relative) over two successive check intervals.
    #[arg(allow_hyphen_values = true, long, default_value_t = LbmParams::default().tolerance)]
    pub tolerance: f64,
    /// Convergence rule: change (k itself changes by less than --tolerance) or aitken (the
    /// same test on the Aitken Δ² extrapolation of the last three checks, which is reported:
    /// stops earlier at the same accuracy once one slow mode is left).
    #[arg(long, default_value = "change")]
    pub stop: Stop,
    /// Give up after this many time steps (the result is then marked not converged).
    #[arg(long, default_value_t = LbmParams::default().max_steps)]
    pub max_steps: usize,
    /// Write the JSON report here ('-' = stdout instead of the text summary).
    #[arg(long)]
    pub json: Option<String>,
    /// Write the flow field of each axis (of the finest `--refine` level, on its lattice) as
    /// VTK ImageData PREFIX_x.vti … for ParaView:
    /// `darcy_field_m2` = μ u / (pressure gradient), whose flow-axis mean over the image is k.
    #[arg(long, value_name = "PREFIX")]
    pub vtk: Option<PathBuf>,
}

/// Runs `poresph lbm`: every axis on every `--refine` level, coarsest first; the report's
/// `permeability` is the finest level's.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    let axes = args.flow.axes()?;
    let levels = args.refine.levels()?;
    let lateral: Lateral = args.lateral.parse().map_err(anyhow::Error::msg).context("--lateral")?;
    let path = &args.flow.image;
    let mut timing = BTreeMap::new();
    let t0 = Instant::now();
    let (image, h_image) = args.flow.read()?;
    timing.insert("load".to_string(), t0.elapsed().as_secs_f64());
    let finest = *levels.last().expect("clap gives --refine at least one value");
    let params = |n: usize| LbmParams {
        tau: args.tau,
        buffer: args.buffer * n,
        lateral,
        inlet: args.inlet,
        stop: args.stop,
        tolerance: args.tolerance,
        max_steps: args.max_steps,
        field: args.vtk.is_some() && n == finest,
        ..LbmParams::default()
    };

    let progress = Spinner::start(global, "building the lattice");
    let mut perm = BTreeMap::new();
    let mut studies: BTreeMap<Axis, Vec<LbmLevel>> = BTreeMap::new();
    for &n in &levels {
        let refined = refined_lattice(&image, n, path)?;
        let mask = refined.as_ref().unwrap_or(&image);
        // Lattice spacing (m) and lattice shape.
        let h = h_image / n as f64;
        let dims = mask.dims().zyx();
        let on = if levels.len() > 1 { format!(" on {n} nodes per voxel edge") } else { String::new() };
        for &axis in &axes {
            let t = Instant::now();
            progress.stage(format!("lattice Boltzmann along {axis}{on}: building the lattice"));
            let mut run = permeability(mask, axis, &params(n), &mut |p| {
                progress.stage(format!(
                    "lattice Boltzmann along {axis}{on}: step {}, k = {:.4e} m², change {:.1e}",
                    p.step,
                    p.k_voxel2 * h * h,
                    p.change
                ));
            })
            .with_context(|| format!("{}: flow along {axis}{on}", path.display()))?;
            let secs = t.elapsed().as_secs_f64();
            *timing.entry(format!("solve_{axis}")).or_insert(0.0) += secs;
            if !run.converged {
                global.warn(&format!(
                    "{}: flow along {axis}{on} not converged after {} steps (last change {:.1e}); raise --max-steps",
                    path.display(),
                    run.steps,
                    run.change
                ));
            }
            if let (Some(prefix), Some(field)) = (&args.vtk, run.field.take()) {
                let path = PathBuf::from(format!("{}_{axis}.vti", prefix.display()));
                flow_field_image(&field, dims, h)
                    .write(&path)
                    .with_context(|| format!("writing {}", path.display()))?;
            }
            let entry = LbmAxis::new(run, h, dims, secs);
            studies.entry(axis).or_default().push(LbmLevel::new(n, entry.m2, &entry.run, secs));
            perm.insert(axis, entry);
        }
    }
    drop(progress);
    timing.insert("total".to_string(), t0.elapsed().as_secs_f64());
    let convergence = if levels.len() > 1 {
        studies.into_iter().map(|(axis, l)| (axis, LbmConvergence::new(l))).collect()
    } else {
        BTreeMap::new()
    };
    let report = LbmReport {
        version: env!("CARGO_PKG_VERSION").to_string(),
        image: LbmImage {
            path: path.display().to_string(),
            dims: image.dims().zyx(),
            voxel_size_m: h_image,
            refine: finest,
            porosity: image.fraction_true(),
        },
        lattice: params(finest),
        permeability: perm,
        convergence,
        timing_s: timing,
    };
    if let Some(p) = args.json.as_deref() {
        write_json(Path::new(p), &report)?;
    }
    if args.json.as_deref() != Some("-") {
        global.print(&report.summary_text());
    }
    Ok(())
}

/// The flow field (voxel², see `LbmResult::field`) as VTK cells in m².
fn flow_field_image(field: &[[f32; 3]], dims: [usize; 3], h: f64) -> ImageData {
    let h2 = h * h;
    let vectors: Vec<[f64; 3]> = field.iter().map(|v| v.map(|c| c as f64 * h2)).collect();
    let magnitude = vectors.iter().map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()).collect();
    ImageData {
        cells: [dims[2], dims[1], dims[0]],
        spacing_m: h,
        cell_data: vec![
            DataArray::vector("darcy_field_m2", &vectors),
            DataArray::scalar("darcy_field_magnitude_m2", magnitude),
        ],
    }
}

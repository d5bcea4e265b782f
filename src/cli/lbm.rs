//! `poresph lbm`: the permeability of a segmented image by a direct lattice Boltzmann Stokes
//! solve, the reference a pore network is checked against where no exact answer exists.

use super::common::{FlowImageArgs, RefineArgs};
use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use crate::export::vtk::{DataArray, ImageData};
use crate::report::lbm::{LbmAxis, LbmConvergence, LbmImage, LbmReport};
use anyhow::Context;
use poresph_lbm::study::level_params;
use poresph_lbm::{refinement_study, Inlet, Lateral, LbmError, LbmParams, Stop, StudyEvent};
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

/// Runs `poresph lbm`: the library's refinement study ([`refinement_study`]) over every axis
/// and `--refine` level; the report's `permeability` is the finest level's.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    let axes = args.flow.axes();
    let levels = args.refine.levels()?;
    let lateral: Lateral = args.lateral.parse().map_err(anyhow::Error::msg).context("--lateral")?;
    let path = &args.flow.image;
    let mut timing = BTreeMap::new();
    let t0 = Instant::now();
    let (image, h_image) = args.flow.read()?;
    timing.insert("load".to_string(), t0.elapsed().as_secs_f64());
    let finest = *levels.last().expect("clap gives --refine at least one value");
    let params = LbmParams {
        tau: args.tau,
        buffer: args.buffer,
        lateral,
        inlet: args.inlet,
        stop: args.stop,
        tolerance: args.tolerance,
        max_steps: args.max_steps,
        field: args.vtk.is_some(),
        ..LbmParams::default()
    };

    let progress = Spinner::start(global, "building the lattice");
    let on = |n: usize| if levels.len() > 1 { format!(" on {n} nodes per voxel edge") } else { String::new() };
    // The solve under way, for the message of an error.
    let mut at = None;
    let studied = refinement_study(&image, &axes, &levels, &params, &mut |event| match event {
        StudyEvent::Start { axis, nodes_per_voxel: n } => {
            at = Some((axis, n));
            progress.stage(format!("lattice Boltzmann along {axis}{}: building the lattice", on(n)));
        }
        StudyEvent::Check { axis, nodes_per_voxel: n, progress: p } => {
            let h = h_image / n as f64;
            progress.stage(format!(
                "lattice Boltzmann along {axis}{}: step {}, k = {:.4e} m², change {:.1e}",
                on(n),
                p.step,
                p.k_voxel2 * h * h,
                p.change
            ));
        }
        StudyEvent::Done { axis, level } if !level.result.converged => global.warn(&format!(
            "{}: flow along {axis}{} not converged after {} steps (last change {:.1e}); raise --max-steps",
            path.display(),
            on(level.nodes_per_voxel),
            level.result.steps,
            level.result.change
        )),
        StudyEvent::Done { .. } => {}
    });
    let studies = studied.map_err(|err| {
        let what = match (&err, at) {
            (LbmError::RefinedTooLarge { nodes_per_voxel: n, .. }, _) => format!("--refine {n}"),
            (_, Some((axis, n))) => format!("flow along {axis}{}", on(n)),
            (_, None) => "lattice Boltzmann".to_string(),
        };
        anyhow::Error::new(err).context(format!("{}: {what}", path.display()))
    })?;
    drop(progress);

    let h = h_image / finest as f64;
    let dims = image.dims().zyx().map(|d| d * finest);
    let mut perm = BTreeMap::new();
    let mut convergence = BTreeMap::new();
    for mut study in studies {
        let axis = study.axis;
        let secs: f64 = study.levels.iter().map(|l| l.time_s).sum();
        timing.insert(format!("solve_{axis}"), secs);
        if levels.len() > 1 {
            convergence.insert(axis, LbmConvergence::of_study(&study, h_image));
        }
        let mut finest = study.levels.pop().expect("a study has every level asked for");
        if let (Some(prefix), Some(field)) = (&args.vtk, finest.result.field.take()) {
            let path = PathBuf::from(format!("{}_{axis}.vti", prefix.display()));
            flow_field_image(&field, dims, h).write(&path).with_context(|| format!("writing {}", path.display()))?;
        }
        perm.insert(axis, LbmAxis::new(finest.result, h, dims, finest.time_s));
    }
    timing.insert("total".to_string(), t0.elapsed().as_secs_f64());
    let report = LbmReport {
        version: env!("CARGO_PKG_VERSION").to_string(),
        image: LbmImage {
            path: path.display().to_string(),
            dims: image.dims().zyx(),
            voxel_size_m: h_image,
            refine: finest,
            porosity: image.fraction_true(),
        },
        lattice: level_params(&params, finest, finest),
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

//! `poresph compare`: any subset of the pore network, SPH and the lattice Boltzmann solve on
//! one image under one set of boundary conditions ([`crate::comparison`]): per axis k, run
//! time, error against the best reference and each direct model's throat-by-throat check of
//! the network. Parses, calls the library, prints and writes files.

use super::common::{ConductanceArgs, FlowImageArgs, RefineArgs};
use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use crate::comparison::axis::{compare_axis, ComparisonEvent, ComparisonParams, ThroatTable};
use crate::comparison::reference::analytic_per_axis;
use crate::comparison::solute::{SoluteParams, SoluteProgress};
use crate::comparison::Model;
use crate::hybrid::crop::{Crop, CropSource};
use crate::hybrid::scene::BOUNDARY;
use crate::hybrid::{ImageRunParams, Progress};
use crate::report::compare::{conductance_png, write_throat_table, CompareImage, CompareReport};
use anyhow::Context;
use poresph_lbm::LbmParams;
use poresph_network::grid::Axis;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Arguments of `poresph compare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub flow: FlowImageArgs,
    /// Sub-volume Z0:Z1,Y0:Y1,X0:X1 (half-open voxel ranges). Default: the sidecar's
    /// `default_crop` if it has one (the shipped Leopard sample: 40:60,40:60,60:80), else the
    /// whole image; `--whole` runs the whole image regardless.
    #[arg(long, conflicts_with = "whole")]
    pub crop: Option<Crop>,
    /// Run on the whole image even when its sidecar names a default crop.
    #[arg(long)]
    pub whole: bool,
    /// Models to run, comma-separated: network, sph, lbm.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "network,sph")]
    pub models: Vec<Model>,
    /// SPH particles per voxel edge K, one or more increasing (three or more: extrapolation).
    /// Default 1: the shipped sample's default run within minutes on 2 cores (the resolution
    /// advisor warns of the thin throats); `--sph-per-voxel 2` is the K within 10 % of the
    /// lattice Boltzmann solve on the Leopard crop.
    #[arg(long, value_delimiter = ',', default_value = "1")]
    pub sph_per_voxel: Vec<usize>,
    /// SPH steady-state tolerance (relative change of the mean velocity per window, now and
    /// extrapolated).
    #[arg(allow_hyphen_values = true, long, default_value_t = ImageRunParams::default().steady_tolerance)]
    pub sph_tolerance: f64,
    /// SPH: also steady when the mean velocity moved by less than this fraction between the
    /// third and the fourth quarter of the run, at two standard errors of its own scatter.
    #[arg(allow_hyphen_values = true, long, default_value_t = ImageRunParams::default().steady_drift)]
    pub sph_drift_tolerance: f64,
    /// SPH step limit.
    #[arg(long, default_value_t = ImageRunParams::default().max_steps)]
    pub sph_max_steps: u64,
    // The lattice Boltzmann levels.
    #[command(flatten)]
    pub refine: RefineArgs,
    /// Lattice Boltzmann: stop when k changes by less than this (relative) over two checks.
    #[arg(allow_hyphen_values = true, long, default_value_t = 1e-5)]
    pub tolerance: f64,
    /// Lattice Boltzmann step limit (the result is then marked not converged).
    #[arg(long, default_value_t = LbmParams::default().max_steps)]
    pub max_steps: usize,
    #[command(flatten)]
    pub model: ConductanceArgs,
    /// Write the JSON report here ('-' = stdout instead of the text summary).
    #[arg(long)]
    pub json: Option<String>,
    /// Write each direct model's throat-by-throat table as PREFIX_<axis>_<model>_throats.csv.
    #[arg(long, value_name = "PREFIX")]
    pub csv: Option<PathBuf>,
    /// Write a Markdown report with PNG plots next to it (error against run time; conductance
    /// ratio against the size ratio; with --solute the breakthrough curves).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Also a step of solute of molecular diffusivity D_M (m²/s, > 0) through the network and,
    /// when sph is among the models, SPH at the first --sph-per-voxel; needs --peclet.
    #[arg(allow_hyphen_values = true, long, value_name = "D_M")]
    pub solute: Option<f64>,
    /// Péclet number U ℓ / D_m of the solute runs (ℓ the network's throat spacing).
    #[arg(allow_hyphen_values = true, long, value_name = "PE")]
    pub peclet: Option<f64>,
    /// Peak Reynolds number of the solute's SPH run (a similar flow: its D_m is set for --peclet).
    #[arg(allow_hyphen_values = true, long, value_name = "RE", default_value_t = SoluteParams::new(1.0, 1.0).sph_reynolds)]
    pub solute_reynolds: f64,
    /// Length of the SPH solute stage in pore volumes V/Q (the network runs until 1e-5 of the
    /// tracer is left): the tail beyond it is missing from SPH's mean arrival and variance.
    #[arg(allow_hyphen_values = true, long, value_name = "PV", default_value_t = SoluteParams::new(1.0, 1.0).sph_pore_volumes)]
    pub solute_pore_volumes: f64,
}

impl Args {
    /// The solute request, `None` without --solute; Err names the flag.
    fn solute(&self) -> anyhow::Result<Option<SoluteParams>> {
        let (d, pe) = match (self.solute, self.peclet) {
            (None, None) => return Ok(None),
            (Some(d), Some(pe)) => (d, pe),
            _ => anyhow::bail!("--solute D_M and --peclet PE go together"),
        };
        anyhow::ensure!(d.is_finite() && d > 0.0, "--solute must be a molecular diffusivity > 0 in m²/s, got {d}");
        anyhow::ensure!(pe.is_finite() && pe > 0.0, "--peclet must be a positive number, got {pe}");
        let re = self.solute_reynolds;
        anyhow::ensure!(re.is_finite() && re > 0.0, "--solute-reynolds must be a positive number, got {re}");
        let pv = self.solute_pore_volumes;
        anyhow::ensure!(pv.is_finite() && pv > 0.0, "--solute-pore-volumes must be a positive number, got {pv}");
        Ok(Some(SoluteParams { sph_reynolds: re, sph_pore_volumes: pv, ..SoluteParams::new(d, pe) }))
    }
}

/// Runs `poresph compare`.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    let axes = args.flow.axes();
    let solute = args.solute()?;
    let refine = args.refine.levels()?;
    let per_voxel = &args.sph_per_voxel;
    anyhow::ensure!(
        !per_voxel.is_empty() && per_voxel[0] >= 1 && per_voxel.windows(2).all(|w| w[1] > w[0]),
        "--sph-per-voxel: give one or more strictly increasing K ≥ 1"
    );
    let mut models = args.models.clone();
    models.sort();
    models.dedup();
    let path = &args.flow.image;
    let progress = Spinner::start(global, "reading image");
    let (image, h) = args.flow.read()?;
    let sidecar = crate::io::sidecar::read_sidecar(path).ok().flatten();
    let crop = chosen_crop(&args, path, sidecar.as_ref())?;
    let pore = match &crop {
        Some((c, from)) => c.apply(&image).with_context(|| format!("{}: {from}", path.display()))?,
        None => image,
    };
    // The sidecar's analytic value is for the whole generated image.
    let analytic = match (&crop, &sidecar) {
        (None, Some(sidecar)) => analytic_per_axis(sidecar),
        _ => BTreeMap::new(),
    };
    let sph_params = ImageRunParams {
        steady_tolerance: args.sph_tolerance,
        steady_drift: args.sph_drift_tolerance,
        max_steps: args.sph_max_steps,
        ..ImageRunParams::default()
    };
    let lbm_params = LbmParams { tolerance: args.tolerance, max_steps: args.max_steps, ..LbmParams::default() };
    let params = ComparisonParams {
        models: models.clone(),
        conductance: args.model.conductance.clone(),
        sph_per_voxel: per_voxel.clone(),
        sph: sph_params,
        refine,
        lbm: lbm_params,
        solute,
    };
    let mut report_axes = BTreeMap::new();
    let mut caveats: Vec<String> = Vec::new();
    let mut tables = Vec::new();
    for &axis in &axes {
        let compared = compare_axis(&pore, h, axis, &params, analytic.get(&axis), &mut |event| match event {
            ComparisonEvent::Network => progress.stage(format!("network along {axis}")),
            ComparisonEvent::Sph { per_voxel: k, progress: Progress::Stage(s) } => {
                progress.stage(format!("SPH along {axis}, K = {k}: {s}"))
            }
            ComparisonEvent::Sph { per_voxel: k, progress: Progress::Step(st) } if st.step % 50 == 0 => {
                progress.stage(format!("SPH along {axis}, K = {k}: step {}, Mach {:.1e}", st.step, st.mach))
            }
            ComparisonEvent::Sph { .. } => {}
            ComparisonEvent::Solute { progress: SoluteProgress::Flow(Progress::Stage(s)) } => {
                progress.stage(format!("solute along {axis}: SPH flow: {s}"))
            }
            ComparisonEvent::Solute { progress: SoluteProgress::Flow(Progress::Step(st)) } if st.step % 50 == 0 => {
                progress.stage(format!(
                    "solute along {axis}: SPH flow: step {}, ū = {:.4e} m/s",
                    st.step,
                    st.mean_velocity[axis.xyz_index()]
                ))
            }
            ComparisonEvent::Solute { progress: SoluteProgress::Stage(p) } if p.steps % 50 == 0 => {
                progress.stage(format!("solute along {axis}: SPH {p}"))
            }
            ComparisonEvent::Solute { .. } => {}
            ComparisonEvent::Lbm { nodes_per_voxel: n, step, m2, change } => progress.stage(format!(
                "lattice Boltzmann along {axis}, N = {n}: step {step}, k = {m2:.4e} m², change {change:.1e}"
            )),
        })
        .with_context(|| path.display().to_string())?;
        for c in compared.caveats {
            if !caveats.contains(&c) {
                caveats.push(c);
            }
        }
        tables.extend(compared.tables);
        report_axes.insert(axis, compared.axis);
    }
    drop(progress);
    let report = CompareReport {
        version: env!("CARGO_PKG_VERSION").to_string(),
        image: CompareImage {
            path: path.display().to_string(),
            crop: crop.as_ref().map(|(c, _)| c.to_string()),
            crop_from: crop.as_ref().map(|&(_, from)| from),
            dims: pore.dims().zyx(),
            voxel_size_m: h,
            porosity: pore.fraction_true(),
        },
        boundary: BOUNDARY,
        models,
        axes: report_axes,
        caveats,
    };
    if let Some(prefix) = &args.csv {
        for t in &tables {
            let (axis, m) = (t.axis, t.model);
            let p = PathBuf::from(format!("{}_{axis}_{m}_throats.csv", prefix.display()));
            let len = pore.dims().extent(axis) as f64;
            let k_network = network_k(&report, axis);
            write_throat_table(&p, &t.conduits, h, len, pore.dims().len() as f64 / len, k_network, t.k_direct_m2)
                .with_context(|| format!("writing {}", p.display()))?;
        }
    }
    if let Some(p) = &args.report {
        write_markdown(p, &report, &tables)?;
    }
    if let Some(p) = args.json.as_deref() {
        write_json(Path::new(p), &report)?;
    }
    if args.json.as_deref() != Some("-") && !global.quiet {
        print!("{}", report.summary_text());
    }
    Ok(())
}

/// The crop to run on: `--crop`, else (without `--whole`) the sidecar's `default_crop`, else
/// none. A `default_crop` that does not parse is an error naming the sidecar.
fn chosen_crop(
    args: &Args,
    image: &Path,
    sidecar: Option<&crate::io::sidecar::Sidecar>,
) -> anyhow::Result<Option<(Crop, CropSource)>> {
    if let Some(c) = &args.crop {
        return Ok(Some((c.clone(), CropSource::Flag)));
    }
    match sidecar.and_then(|s| s.default_crop.as_deref()) {
        Some(text) if !args.whole => {
            let file = crate::io::sidecar::sidecar_path(image);
            let c = text.parse::<Crop>().with_context(|| format!("{}: default_crop", file.display()))?;
            Ok(Some((c, CropSource::Sidecar)))
        }
        _ => Ok(None),
    }
}

/// The network's k on `axis` in `report` (from the SPH or LBM throat tables' own network when
/// the network is not among the models: the same solve).
fn network_k(report: &CompareReport, axis: Axis) -> f64 {
    report.axes[&axis].models.network.as_ref().map_or(f64::NAN, |n| n.m2)
}

/// The Markdown page and its plots per axis.
fn write_markdown(path: &Path, report: &CompareReport, tables: &[ThroatTable]) -> anyhow::Result<()> {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "compare".into());
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let mut plots = Vec::new();
    for (axis, a) in &report.axes {
        if !a.percolating {
            continue;
        }
        let file = format!("{stem}_{axis}_error_vs_time.png");
        report.error_vs_time_png(*axis, &dir.join(&file))?;
        plots.push((format!("error against run time, {axis}"), file));
    }
    for t in tables {
        let (axis, m) = (t.axis, t.model);
        let file = format!("{stem}_{axis}_{m}_throat_conductance.png");
        conductance_png(
            &dir.join(&file),
            &format!("Throat conductance, network over {m}, flow along {axis}"),
            &t.conduits,
        )?;
        plots.push((format!("throat conductance ratio against {m}, {axis}"), file));
    }
    let mut solute_plots = BTreeMap::new();
    for (axis, a) in &report.axes {
        if let Some(s) = &a.solute {
            let file = format!("{stem}_{axis}_breakthrough.png");
            s.png(*axis, &dir.join(&file)).with_context(|| format!("writing {file}"))?;
            solute_plots.insert(*axis, file);
        }
    }
    std::fs::write(path, report.markdown(&plots, &solute_plots)).with_context(|| format!("writing {}", path.display()))
}

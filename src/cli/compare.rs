//! `poresph compare`: any subset of the pore network, SPH and the lattice Boltzmann solve on
//! one image under one set of boundary conditions ([`crate::comparison`]): per axis k, run
//! time, error against the best reference and each direct model's throat-by-throat check of
//! the network. Parses, calls the library, prints and writes files.

use super::common::{ConductanceParser, FlowImageArgs, RefineArgs};
use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use crate::comparison::lbm_run::lbm_run;
use crate::comparison::network_run::network_run;
use crate::comparison::reference::{best, Candidate, ReferenceSource};
use crate::comparison::sph_run::sph_run;
use crate::comparison::Model;
use crate::hybrid::advisor::advise;
use crate::hybrid::crop::Crop;
use crate::hybrid::scene::BOUNDARY;
use crate::hybrid::{ImageRunParams, Progress};
use crate::report::compare::{
    conductance_png, write_throat_table, CompareAxis, CompareImage, CompareReport, ModelsOnAxis,
};
use anyhow::Context;
use poresph_lbm::LbmParams;
use poresph_network::conductance::ConductanceModel;
use poresph_network::grid::Axis;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Arguments of `poresph compare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub flow: FlowImageArgs,
    /// Sub-volume Z0:Z1,Y0:Y1,X0:X1 (half-open voxel ranges).
    #[arg(long)]
    pub crop: Option<Crop>,
    /// Models to run, comma-separated: network, sph, lbm.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "network,sph")]
    pub models: Vec<Model>,
    /// SPH particles per voxel edge K, one or more increasing (three or more: extrapolation).
    #[arg(long, value_delimiter = ',', default_value = "2")]
    pub sph_per_voxel: Vec<usize>,
    /// SPH steady-state tolerance (relative change of the mean velocity per window, now and
    /// extrapolated).
    #[arg(allow_hyphen_values = true, long, default_value_t = ImageRunParams::default().steady_tolerance)]
    pub sph_tolerance: f64,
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
    /// The network's conduit model, as for `poresph network --conductance`.
    #[arg(long, value_parser = ConductanceParser, default_value_t = ConductanceModel::default())]
    pub conductance: ConductanceModel,
    /// Write the JSON report here ('-' = stdout instead of the text summary).
    #[arg(long)]
    pub json: Option<String>,
    /// Write each direct model's throat-by-throat table as PREFIX_<axis>_<model>_throats.csv.
    #[arg(long, value_name = "PREFIX")]
    pub csv: Option<PathBuf>,
    /// Write a Markdown report with PNG plots next to it (error against run time; conductance
    /// ratio against the size ratio).
    #[arg(long)]
    pub report: Option<PathBuf>,
}

/// Runs `poresph compare`.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    let axes = args.flow.axes()?;
    let model = args.conductance.clone();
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
    let pore = match &args.crop {
        Some(c) => c.apply(&image).with_context(|| format!("{}: --crop", path.display()))?,
        None => image,
    };
    // The sidecar's analytic value is for the whole generated image.
    let analytic = if args.crop.is_none() { analytic_per_axis(path) } else { BTreeMap::new() };
    let sph_params = ImageRunParams {
        steady_tolerance: args.sph_tolerance,
        max_steps: args.sph_max_steps,
        ..ImageRunParams::default()
    };
    let lbm_params = LbmParams { tolerance: args.tolerance, max_steps: args.max_steps, ..LbmParams::default() };
    let mu = sph_params.viscosity;
    let mut report_axes = BTreeMap::new();
    let mut caveats = Vec::new();
    let mut tables = Vec::new();
    for &axis in &axes {
        progress.stage(format!("network along {axis}"));
        let (net_result, network) = network_run(&pore, h, axis, mu, model.clone())
            .with_context(|| format!("{}: network along {axis}", path.display()))?;
        if !network.result.percolating {
            let reason = network.result.reason.clone();
            report_axes.insert(
                axis,
                CompareAxis { percolating: false, reason, reference: None, models: ModelsOnAxis::default() },
            );
            continue;
        }
        for c in poresph_network::validity::caveats(pore.fraction_true(), &network.network.throats.area) {
            if !caveats.contains(&c) {
                caveats.push(c);
            }
        }
        let mut on_axis = ModelsOnAxis::default();
        if models.contains(&Model::Network) {
            on_axis.network = Some(net_result);
        }
        if models.contains(&Model::Sph) {
            let (mut r, check) = sph_run(&pore, h, axis, per_voxel, &sph_params, &mut |k, p| match p {
                Progress::Stage(s) => progress.stage(format!("SPH along {axis}, K = {k}: {s}")),
                Progress::Step(st) if st.step % 50 == 0 => {
                    progress.stage(format!("SPH along {axis}, K = {k}: step {}, Mach {:.1e}", st.step, st.mach))
                }
                Progress::Step(_) => {}
            })
            .with_context(|| format!("{}: SPH along {axis}", path.display()))?;
            if let Some(c) = &check {
                tables.push((axis, Model::Sph, c.conduits.clone(), r.m2));
            }
            r.throats = check;
            on_axis.sph = Some(r);
        }
        if models.contains(&Model::Lbm) {
            let (mut r, check, history) =
                lbm_run(&pore, h, axis, &refine, &lbm_params, Some(&network), &mut |n, step, k, change| {
                    progress.stage(format!(
                        "lattice Boltzmann along {axis}, N = {n}: step {step}, k = {k:.4e} m², change {change:.1e}"
                    ))
                })
                .with_context(|| format!("{}: lattice Boltzmann along {axis}", path.display()))?;
            if let Some(c) = &check {
                tables.push((axis, Model::Lbm, c.conduits.clone(), r.m2));
            }
            r.throats = check;
            r.history = history;
            on_axis.lbm = Some(r);
        }
        let reference = best(candidates(&on_axis, analytic.get(&axis)));
        if let Some(r) = &reference {
            on_axis.present_mut().for_each(|m| m.score(r.m2));
            if matches!(r.source, ReferenceSource::LbmFinest | ReferenceSource::SphFinest) {
                caveats.push(format!(
                    "{axis}: the reference is the finest direct solve, not shown converged; run three or more resolutions (--refine 1,2,3 or --sph-per-voxel 1,2,3) for an extrapolated reference"
                ));
            }
        }
        // Is the finest direct solve fine enough for the throats that carry the flow?
        let throats = network.flowing_conduits();
        for (m, n) in [(Model::Lbm, refine.last()), (Model::Sph, per_voxel.last())] {
            let Some(&n) = n.filter(|_| models.contains(&m)) else { continue };
            let a = advise(&throats, n, 0, None);
            if a.warn {
                caveats.push(format!(
                    "{axis}: {:.0} % of the network's flow runs through throats fewer than 8 {} across at {} = {n}; {m} is not resolved there{}",
                    a.unresolved_flow_share * 100.0,
                    if m == Model::Lbm { "lattice nodes" } else { "particles" },
                    if m == Model::Lbm { "N" } else { "K" },
                    a.suggested_per_voxel.map(|k| format!(" (resolution {k} would be)")).unwrap_or_default()
                ));
            }
        }
        report_axes.insert(axis, CompareAxis { percolating: true, reason: None, reference, models: on_axis });
    }
    drop(progress);
    let report = CompareReport {
        version: env!("CARGO_PKG_VERSION").to_string(),
        image: CompareImage {
            path: path.display().to_string(),
            crop: args.crop.as_ref().map(|c| c.to_string()),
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
        for (axis, m, checks, k_direct) in &tables {
            let p = PathBuf::from(format!("{}_{axis}_{m}_throats.csv", prefix.display()));
            let len = pore.dims().extent(*axis) as f64;
            let k_network = network_k(&report, *axis);
            write_throat_table(&p, checks, h, len, pore.dims().len() as f64 / len, k_network, *k_direct)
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

/// The network's k on `axis` in `report` (from the SPH or LBM throat tables' own network when
/// the network is not among the models: the same solve).
fn network_k(report: &CompareReport, axis: Axis) -> f64 {
    report.axes[&axis].models.network.as_ref().map_or(f64::NAN, |n| n.m2)
}

/// Reference candidates of one axis: the analytic value, and each direct model's extrapolated
/// and finest k.
fn candidates(models: &ModelsOnAxis, analytic: Option<&(f64, String)>) -> Vec<Candidate> {
    let mut c = Vec::new();
    if let Some((m2, formula)) = analytic {
        c.push(Candidate { m2: *m2, source: ReferenceSource::Analytic, detail: formula.clone(), uncertainty: None });
    }
    for (r, extrapolated, finest, name) in [
        (&models.lbm, ReferenceSource::LbmExtrapolated, ReferenceSource::LbmFinest, "N"),
        (&models.sph, ReferenceSource::SphExtrapolated, ReferenceSource::SphFinest, "K"),
    ] {
        let Some(r) = r else { continue };
        let list = r.levels.iter().map(|l| l.resolution.to_string()).collect::<Vec<_>>().join(", ");
        if let Some(e) = &r.extrapolated {
            c.push(Candidate {
                m2: e.m2,
                source: extrapolated,
                detail: format!("{name} = {list}, order {:.2}", e.order),
                uncertainty: Some(e.gci),
            });
        }
        if let Some(l) = r.levels.last().filter(|l| l.converged) {
            c.push(Candidate {
                m2: l.m2,
                source: finest,
                detail: format!("{name} = {}", l.resolution),
                uncertainty: None,
            });
        }
    }
    c
}

/// The sidecar's `analytic.per_axis_m2` with its formula, per axis.
fn analytic_per_axis(path: &Path) -> BTreeMap<Axis, (f64, String)> {
    let Ok(Some(sidecar)) = crate::io::sidecar::read_sidecar(path) else { return BTreeMap::new() };
    let Some(a) = sidecar.extra.get("analytic").filter(|a| !a.is_null()) else { return BTreeMap::new() };
    let formula = a["formula"].as_str().unwrap_or("analytic").to_string();
    Axis::ALL
        .iter()
        .filter_map(|&axis| a["per_axis_m2"][axis.name()].as_f64().map(|k| (axis, (k, formula.clone()))))
        .collect()
}

/// The Markdown page and its plots per axis.
fn write_markdown(
    path: &Path,
    report: &CompareReport,
    tables: &[(Axis, Model, Vec<poresph_network::direct_check::ConduitCheck>, f64)],
) -> anyhow::Result<()> {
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
    for (axis, m, checks, _) in tables {
        let file = format!("{stem}_{axis}_{m}_throat_conductance.png");
        conductance_png(&dir.join(&file), &format!("Throat conductance, network over {m}, flow along {axis}"), checks)?;
        plots.push((format!("throat conductance ratio against {m}, {axis}"), file));
    }
    std::fs::write(path, report.markdown(&plots)).with_context(|| format!("writing {}", path.display()))
}

//! `poresph network`: extract a pore network from a segmented image and solve for
//! permeability along the requested axes; print a summary, write JSON / Markdown / exports.

use super::common::{ConductanceArgs, FlowImageArgs};
use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use crate::export::{csv, network_vtk, statoil};
use crate::report::network::{ElectricalCheck, ImageSummary, NetworkReport, NetworkSummary, NetworkTiming, BOUNDARY};
use crate::report::plots::histogram_png;
use anyhow::Context;
use poresph_network::conductance::{floor_capped, open_conduits, ConductanceModel, SeedAlpha};
use poresph_network::direct_check::{check_electrical, summarise, NetworkPressures};
use poresph_network::extract::Network;
use poresph_network::grid::Grid;
use poresph_network::permeability::{permeability, AxisResult, FlowParams};
use poresph_network::pipeline::{extract_network_and_regions, LayerResistances};
use poresph_network::solve::SolveParams;
use poresph_network::validity::caveats;
use poresph_network::voxel_conduction;
use poresph_network::watershed::Regions;
use poresph_network::watershed::WatershedParams;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `poresph network`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub flow: FlowImageArgs,
    /// Dynamic viscosity in Pa·s (k does not depend on it; Q does). Default: water, 1.0e-3.
    #[arg(allow_hyphen_values = true, long, default_value_t = 1.0e-3)]
    pub viscosity: f64,
    #[command(flatten)]
    pub model: ConductanceArgs,
    /// Write the JSON report here ('-' = stdout instead of the text summary).
    #[arg(long)]
    pub json: Option<String>,
    /// Write the network as VTK PolyData (.vtp) for ParaView.
    #[arg(long)]
    pub vtk: Option<PathBuf>,
    /// Write the Statoil/pnflow files PREFIX_node1.dat … PREFIX_link2.dat.
    #[arg(long)]
    pub statoil: Option<PathBuf>,
    /// Write PREFIX_pores.csv and PREFIX_throats.csv.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write a Markdown report (with PNG histograms next to it).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Check every conduit's electrical conductance against a direct solve of the image's
    /// voxels (current per throat and face contact over the pores' mean potentials); writes
    /// PREFIX_<axis>_electrical.csv and summarises by size ratio.
    #[arg(long, value_name = "PREFIX")]
    pub electrical_check: Option<PathBuf>,
}

/// Runs `poresph network`.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    let axes = args.flow.axes();
    let model = args.model.conductance.clone();
    anyhow::ensure!(
        args.viscosity.is_finite() && args.viscosity > 0.0,
        "--viscosity must be a positive value in Pa·s, got {}",
        args.viscosity
    );
    let path = &args.flow.image;
    let progress = Spinner::start(global, "reading image");
    let t0 = Instant::now();
    let (mask, h) = args.flow.read()?;
    let mut timing = NetworkTiming { load: t0.elapsed().as_secs_f64(), ..Default::default() };

    let layers = LayerResistances::needed_by(&model);
    progress.stage(match layers {
        LayerResistances::Add => "labels, distance transform, watershed, extraction, layer resistances",
        LayerResistances::Skip => "labels, distance transform, watershed, extraction",
    });
    let (ex, regions) = extract_network_and_regions(&mask, &WatershedParams::default(), layers)
        .with_context(|| format!("{}", path.display()))?;
    timing.stages = ex.timing_s;
    let net = &ex.network;
    if let ConductanceModel::Seed { alpha: SeedAlpha::Table(table) } = &model {
        let xis = net.throats.xi.iter().copied().chain(net.contacts.iter().map(|c| c.xi));
        let outside = table.outside(xis);
        if outside > 0 {
            global.warn(&format!(
                "{outside} sections have ξ outside the range of {}; α is held at the end value there",
                table.source
            ));
        }
    }

    let params = FlowParams {
        voxel_size_m: h,
        viscosity_pa_s: args.viscosity,
        model: model.clone(),
        solve: SolveParams::default(),
    };
    let mut perm = BTreeMap::new();
    let mut trimmed = BTreeMap::new();
    for &axis in &axes {
        progress.stage(format!("solving flow along {axis}"));
        let t = Instant::now();
        let r = permeability(net, axis, &params).with_context(|| format!("{}", path.display()))?;
        timing.solve.insert(axis, t.elapsed().as_secs_f64());
        trimmed.insert(axis, r.trimmed.clone());
        perm.insert(axis, r);
    }
    let mut electrical_checks = BTreeMap::new();
    if let Some(prefix) = &args.electrical_check {
        for (&axis, r) in perm.iter().filter(|(_, r)| r.percolating) {
            progress.stage(format!("electrical check along {axis}: direct voxel solve"));
            let e = electrical_check(&mask, &regions, net, r, &model, h, prefix)
                .with_context(|| format!("{}: electrical check along {axis}", path.display()))?;
            electrical_checks.insert(axis, e);
        }
    }
    let d = mask.dims();
    let porosity = mask.fraction_true();
    let report = NetworkReport {
        version: env!("CARGO_PKG_VERSION").to_string(),
        image: ImageSummary {
            path: path.display().to_string(),
            dims: d.zyx(),
            voxel_size_m: h,
            porosity,
            pore_components: ex.components,
        },
        network: NetworkSummary {
            pores: net.pores.len(),
            throats: net.throats.len(),
            conductance: model.name(),
            floor_capped: model.needs_layer_resistances().then(|| floor_capped(net, &model)),
            open_conduits: (model == ConductanceModel::VoxelStokesLayers).then(|| open_conduits(net)),
            boundary: BOUNDARY.to_string(),
        },
        viscosity_pa_s: args.viscosity,
        trimmed,
        permeability: perm,
        caveats: caveats(porosity, &net.throats.area),
        timing_s: timing,
        electrical_check: electrical_checks,
    };

    progress.stage("writing outputs");
    write_outputs(&args, &report, net, h)?;
    let mut report = report;
    report.timing_s.total = t0.elapsed().as_secs_f64();
    drop(progress);

    if let Some(p) = args.json.as_deref() {
        write_json(Path::new(p), &report)?;
    }
    if args.json.as_deref() != Some("-") {
        global.print(&report.summary_text());
    }
    Ok(())
}

/// The network's electrical conduits on `r`'s axis against a direct solve of `mask`'s voxels:
/// the CSV PREFIX_<axis>_electrical.csv and the summary.
fn electrical_check(
    mask: &Grid<bool>,
    regions: &Regions,
    net: &Network,
    r: &AxisResult,
    model: &ConductanceModel,
    h: f64,
    prefix: &Path,
) -> anyhow::Result<ElectricalCheck> {
    let direct = voxel_conduction::solve(mask, r.axis)?;
    let pores = NetworkPressures { pores: &r.pore_potential, faces: [1.0, 0.0] };
    let rows = check_electrical(net, regions, &direct, &pores, model);
    let d = mask.dims();
    let network_f = r.formation_factor.unwrap_or(f64::INFINITY);
    // The network's current for the unit drop, voxel units: A / (F L).
    let section = (d.len() / d.extent(r.axis)) as f64;
    let network_current = section / (network_f * d.extent(r.axis) as f64);
    let p = csv::with_suffix(prefix, &format!("_{}_electrical.csv", r.axis));
    csv::write_electrical_check(&p, &rows, h, [network_current, direct.current])
        .with_context(|| format!("writing {}", p.display()))?;
    Ok(ElectricalCheck {
        direct_formation_factor: direct.formation_factor,
        network_formation_factor: network_f,
        conduits: rows.len(),
        classes: summarise(&rows),
    })
}

fn write_outputs(args: &Args, report: &NetworkReport, net: &Network, h: f64) -> anyhow::Result<()> {
    if let Some(p) = &args.vtk {
        network_vtk::network_polydata(net, h).write(p).with_context(|| format!("writing {}", p.display()))?;
    }
    if let Some(p) = &args.statoil {
        statoil::write_statoil(p, net, h).with_context(|| format!("writing Statoil files {}_*.dat", p.display()))?;
    }
    if let Some(p) = &args.csv {
        csv::write_tables(p, net, h).with_context(|| format!("writing CSV tables {}_*.csv", p.display()))?;
    }
    if let Some(p) = &args.report {
        let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "report".into());
        let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let pore_png = format!("{stem}_pore_radius.png");
        let throat_png = format!("{stem}_throat_radius.png");
        let um = |v: &[f64]| v.iter().map(|r| r * h * 1e6).collect::<Vec<_>>();
        histogram_png(
            &dir.join(&pore_png),
            "Pore inscribed radius",
            "radius (µm)",
            "number of pores",
            &um(&net.pores.inscribed_radius),
            30,
        )?;
        histogram_png(
            &dir.join(&throat_png),
            "Throat inscribed radius",
            "radius (µm)",
            "number of throats",
            &um(&net.throats.inscribed_radius),
            30,
        )?;
        let md = report.markdown(&[("pore radius histogram", pore_png), ("throat radius histogram", throat_png)]);
        std::fs::write(p, md).with_context(|| format!("writing {}", p.display()))?;
    }
    Ok(())
}

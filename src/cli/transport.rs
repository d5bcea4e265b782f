//! `poresph transport`: steady flow through the pore network (as `poresph network` solves
//! it), then a tracer's advection–diffusion between pores and its breakthrough at the outlet
//! face; print a summary, write JSON / CSV / PNG / Markdown.

use super::common::{check_output_ending, AxisImageArgs, ConductanceArgs};
use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use crate::breakthrough::{DispersionRelation, Injection};
use crate::report::breakthrough::{breakthrough_png, write_csv, TimeAxis};
use crate::report::network::ImageSummary;
use crate::report::transport::{TransportContext, TransportReport};
use anyhow::Context;
use poresph_network::grid::Axis;
use poresph_network::permeability::{permeability, FlowParams};
use poresph_network::pipeline::{extract_network, LayerResistances};
use poresph_network::solve::SolveParams;
use poresph_network::transport::{transport, Boundary, Drive, Scheme, TransportParams, WalkParams};
use poresph_network::watershed::WatershedParams;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Conduit flux scheme.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum SchemeArg {
    /// Exact for a 1-D conduit (Scharfetter–Gummel): B(±Pe) weights.
    Exponential,
    /// Diffusion plus upstream advection.
    Upwind,
}

/// Which network method(s) to run.
#[derive(Clone, Copy, Debug, PartialEq, clap::ValueEnum)]
pub enum MethodArg {
    /// Advection–diffusion between pores, implicit in time.
    Ade,
    /// Flux-weighted random walk of particles on the same transfers.
    Walk,
    /// Both, compared.
    Both,
}

/// Inlet face.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum InletArg {
    /// Tracer enters with the flow only, Q C0 (closed vessel: mean arrival = V/Q exactly).
    Flux,
    /// The face is a reservoir at C0 that also diffuses in (Ogata–Banks' fixed inlet).
    Reservoir,
}

/// Arguments of `poresph transport`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub sample: AxisImageArgs,
    /// Molecular diffusivity D_m in m²/s (≥ 0; 0 is pure advection). Water solutes: ~1e-9.
    #[arg(allow_hyphen_values = true, long, value_name = "D_M")]
    pub diffusivity: f64,
    /// Péclet number U l / D_m to drive the flow at (U = Q L / V, l = the network's throat
    /// spacing); give this or --pressure-drop.
    #[arg(allow_hyphen_values = true, long, value_name = "PE")]
    pub peclet: Option<f64>,
    /// Pressure drop across the sample in Pa; give this or --peclet.
    #[arg(allow_hyphen_values = true, long, value_name = "PA")]
    pub pressure_drop: Option<f64>,
    /// Injection at the inlet face: step, or pulse:SECONDS.
    #[arg(long, default_value = "step", value_name = "step|pulse:SECONDS")]
    pub inject: Injection,
    /// Conduit flux scheme.
    #[arg(long, value_enum, default_value = "exponential")]
    pub scheme: SchemeArg,
    /// Method: ade, walk, or both (compared).
    #[arg(long, value_enum, default_value = "ade")]
    pub method: MethodArg,
    /// Inlet face: flux (advection only) or reservoir (also diffusion).
    #[arg(long, value_enum, default_value = "flux")]
    pub inlet: InletArg,
    /// Moment relation for D_L.
    #[arg(long, value_enum, default_value = "closed-vessel")]
    pub relation: DispersionRelation,
    /// Time steps per pore volume V/Q (the ADE's Δt and the walk's curve grid).
    #[arg(long, default_value_t = 400)]
    pub steps_per_pore_volume: usize,
    /// Longest run in pore volumes V/Q (the tail's steps grow, so a long tail costs little).
    #[arg(long, default_value_t = 1e4)]
    pub max_pore_volumes: f64,
    /// Walk particles.
    #[arg(long, default_value_t = 100_000)]
    pub particles: usize,
    /// Walk seed.
    #[arg(long, default_value_t = 23)]
    pub seed: u64,
    /// Dynamic viscosity in Pa·s (sets Q for a pressure drop; not the Péclet number's flow).
    #[arg(allow_hyphen_values = true, long, default_value_t = 1.0e-3)]
    pub viscosity: f64,
    #[command(flatten)]
    pub model: ConductanceArgs,
    /// Write the JSON report here ('-' = stdout instead of the text summary).
    #[arg(long)]
    pub json: Option<String>,
    /// Write PREFIX_ade.csv / PREFIX_walk.csv (t_s,c_over_c0).
    #[arg(long, value_name = "PREFIX")]
    pub csv: Option<PathBuf>,
    /// Write the breakthrough plot (PNG).
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Write a Markdown report (with its PNG next to it).
    #[arg(long)]
    pub report: Option<PathBuf>,
}

impl Args {
    /// Checks the flags that need no file; Err names the flag.
    fn check(&self) -> anyhow::Result<(Axis, Injection, Drive)> {
        let (axis, injection) = (self.sample.axis, self.inject);
        if let Some(p) = &self.png {
            check_output_ending(p, &[".png"], "the --png breakthrough plot")?;
        }
        anyhow::ensure!(
            self.diffusivity.is_finite() && self.diffusivity >= 0.0,
            "--diffusivity must be a molecular diffusivity ≥ 0 in m²/s, got {}",
            self.diffusivity
        );
        anyhow::ensure!(
            self.viscosity.is_finite() && self.viscosity > 0.0,
            "--viscosity must be a positive value in Pa·s, got {}",
            self.viscosity
        );
        let drive = match (self.peclet, self.pressure_drop) {
            (Some(_), Some(_)) => anyhow::bail!("give one of --peclet and --pressure-drop, not both"),
            (None, None) => anyhow::bail!("give --peclet PE or --pressure-drop PA to set the flow"),
            (Some(pe), None) => {
                anyhow::ensure!(pe.is_finite() && pe > 0.0, "--peclet must be a positive number, got {pe}");
                anyhow::ensure!(
                    self.diffusivity > 0.0,
                    "--peclet needs --diffusivity > 0 (Pe = U l / D_m); for D_m = 0 give --pressure-drop"
                );
                Drive::Peclet(pe)
            }
            (None, Some(dp)) => {
                anyhow::ensure!(dp.is_finite() && dp > 0.0, "--pressure-drop must be a positive value in Pa, got {dp}");
                Drive::PressureDrop(dp)
            }
        };
        anyhow::ensure!(self.steps_per_pore_volume >= 1, "--steps-per-pore-volume must be at least 1");
        anyhow::ensure!(
            self.max_pore_volumes.is_finite() && self.max_pore_volumes > 0.0,
            "--max-pore-volumes must be positive, got {}",
            self.max_pore_volumes
        );
        anyhow::ensure!(self.particles >= 1 || self.method == MethodArg::Ade, "--particles must be at least 1");
        Ok((axis, injection, drive))
    }
}

/// Runs `poresph transport`.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    let (axis, injection, drive) = args.check()?;
    let model = args.model.conductance.clone();
    let path = &args.sample.image;
    let progress = Spinner::start(global, "reading image");
    let mut timing = BTreeMap::new();
    let t0 = Instant::now();
    let t = Instant::now();
    let (mask, h) = args.sample.input.read_pore_image(path)?;
    timing.insert("load".to_string(), t.elapsed().as_secs_f64());

    progress.stage("extracting the pore network");
    let ex = extract_network(&mask, &WatershedParams::default(), LayerResistances::needed_by(&model))
        .with_context(|| format!("{}", path.display()))?;
    for (k, v) in &ex.timing_s {
        timing.insert(k.to_string(), *v);
    }
    let net = &ex.network;
    let flow_params = FlowParams {
        voxel_size_m: h,
        viscosity_pa_s: args.viscosity,
        model: model.clone(),
        solve: SolveParams::default(),
    };
    progress.stage(format!("solving flow along {axis}"));
    let t = Instant::now();
    let flow = permeability(net, axis, &flow_params).with_context(|| format!("{}", path.display()))?;
    timing.insert(format!("solve_{axis}"), t.elapsed().as_secs_f64());

    progress.stage("tracer transport");
    let (ade, walk) = match args.method {
        MethodArg::Ade => (true, false),
        MethodArg::Walk => (false, true),
        MethodArg::Both => (true, true),
    };
    let params = TransportParams {
        diffusivity_m2_s: args.diffusivity,
        scheme: match args.scheme {
            SchemeArg::Exponential => Scheme::Exponential,
            SchemeArg::Upwind => Scheme::Upwind,
        },
        inlet: match args.inlet {
            InletArg::Flux => Boundary::Advective,
            InletArg::Reservoir => Boundary::Reservoir,
        },
        outlet: Boundary::Advective,
        steps_per_pore_volume: args.steps_per_pore_volume,
        max_pore_volumes: args.max_pore_volumes,
        pulse_s: injection.pulse_s(),
        ade,
        walk: walk.then(|| WalkParams { particles: args.particles, seed: args.seed, ..Default::default() }),
        ..Default::default()
    };
    let run =
        transport(net, axis, &flow_params, &flow, drive, &params).with_context(|| format!("{}", path.display()))?;
    let ctx = TransportContext {
        image: ImageSummary {
            path: path.display().to_string(),
            dims: mask.dims().zyx(),
            voxel_size_m: h,
            porosity: mask.fraction_true(),
            pore_components: ex.components,
        },
        axis,
        network_size: (net.pores.len(), net.throats.len()),
        conductance: model.name(),
        permeability_m2: flow.m2,
        diffusivity_m2_s: args.diffusivity,
        injection,
        scheme: params.scheme,
        inlet: params.inlet,
        outlet: params.outlet,
        relation: args.relation,
        seed: args.seed,
        timing_s: timing,
    };
    let mut report =
        TransportReport::new(&run, ctx).with_context(|| format!("{}: breakthrough analysis", path.display()))?;

    progress.stage("writing outputs");
    write_outputs(&args, &report)?;
    report.timing_s.insert("total".to_string(), t0.elapsed().as_secs_f64());
    drop(progress);
    if let Some(p) = args.json.as_deref() {
        write_json(Path::new(p), &report)?;
    }
    if args.json.as_deref() != Some("-") && !global.quiet {
        print!("{}", report.summary_text());
    }
    Ok(())
}

fn write_outputs(args: &Args, report: &TransportReport) -> anyhow::Result<()> {
    let curves = report.curves();
    let title = format!("Breakthrough at the {}+ face", report.axis);
    if let Some(prefix) = &args.csv {
        for (label, b) in &curves {
            let p = PathBuf::from(format!("{}_{label}.csv", prefix.display()));
            write_csv(&p, b).with_context(|| format!("writing {}", p.display()))?;
        }
    }
    if let Some(p) = &args.png {
        breakthrough_png(p, &title, &curves, TimeAxis::Seconds)?;
    }
    if let Some(p) = &args.report {
        let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "report".into());
        let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let png = format!("{stem}_breakthrough.png");
        breakthrough_png(&dir.join(&png), &title, &curves, TimeAxis::Seconds)?;
        std::fs::write(p, report.markdown(Some(&png))).with_context(|| format!("writing {}", p.display()))?;
    }
    Ok(())
}

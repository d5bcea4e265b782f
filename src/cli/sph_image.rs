//! `poresph sph image IMAGE`: the particle model on a segmented image, prepared and checked by
//! the pore network ([`crate::hybrid`]). Parses, calls the library, prints and writes files.

use super::common::{AxisImageArgs, InputArgs};
use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use crate::breakthrough::LengthScale;
use crate::export::vtk::{DataArray, ImageData};
use crate::hybrid::crop::Crop;
use crate::hybrid::fluid::DeadEnds;
use crate::hybrid::solid::SolidParams;
use crate::hybrid::{run_image, ImageRun, ImageRunOutput, ImageRunParams, Progress, Seed, WallModel};
use crate::segment::calibration::DensityCalibration;
use crate::sph_io::solute_run::{run_solute_stage, SphSolute};
use crate::sph_io::{density_field, particles_polydata, GreyDensity, ParticleView};
use anyhow::Context;
use poresph_sph::solid::{ElasticMaterial, ModelRequest};
use poresph_sph::SteadyCriterion;
use std::path::{Path, PathBuf};

/// Arguments of `poresph sph image`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub sample: AxisImageArgs,
    /// Particles per voxel edge K (K³ per voxel).
    #[arg(long, default_value_t = ImageRunParams::default().per_voxel)]
    pub per_voxel: usize,
    /// Sub-volume Z0:Z1,Y0:Y1,X0:X1 (half-open voxel ranges).
    #[arg(long)]
    pub crop: Option<Crop>,
    /// Initial velocity field: the network's flow mapped onto the particles, rest, or the
    /// ladder (a coarse stage at K/2 seeded by the network, run to steady, interpolated).
    #[arg(long, value_enum, default_value_t = Seed::Network)]
    pub seed: Seed,
    /// Also run the same set-up from rest and report both step and particle-step counts.
    #[arg(long)]
    pub rest_baseline: bool,
    /// Keep dead-end pores (touching a face, not spanning the axis) as stagnant fluid.
    #[arg(long)]
    pub keep_blind: bool,
    /// Wall treatment of the viscous term: Morris's mirror at the voxel faces, or Adami's
    /// extrapolated wall velocity.
    #[arg(long, value_enum, default_value_t = WallModel::Morris)]
    pub walls: WallModel,
    /// Steady when the mean velocity changes by less than this per window, now and by
    /// extrapolation.
    #[arg(allow_hyphen_values = true, long, default_value_t = ImageRunParams::default().steady_tolerance)]
    pub tolerance: f64,
    /// Also steady when the mean velocity moved by less than this fraction between the third
    /// and the fourth quarter of the run, at two standard errors of its own scatter (flows at
    /// Re ≈ 1, whose ū keeps a noise).
    #[arg(allow_hyphen_values = true, long, default_value_t = ImageRunParams::default().steady_drift)]
    pub drift_tolerance: f64,
    /// Step limit.
    #[arg(long, default_value_t = ImageRunParams::default().max_steps)]
    pub max_steps: u64,
    /// Pressure drop across the sample along the axis (Pa): drives the run and is the pore
    /// pressure the solid choice weighs [default: the network's creeping-flow driving].
    #[arg(long, value_name = "PA")]
    pub pressure_drop: Option<f64>,
    /// Solid model: rigid walls, an elastic SPH solid coupled to the fluid, or auto (rigid where
    /// the expected strain Δp/E is below 1e-6).
    #[arg(long, value_enum, default_value_t = SolidArg::Auto)]
    pub solid: SolidArg,
    /// Grain Young's modulus E (Pa) [default: quartz, 94.5e9].
    #[arg(long, value_name = "PA")]
    pub grain_modulus: Option<f64>,
    /// Grain Poisson's ratio ν [default: quartz, 0.0742].
    #[arg(allow_hyphen_values = true, long, value_name = "NU")]
    pub grain_poisson: Option<f64>,
    /// Grain density (kg/m³) [default: quartz, 2650].
    #[arg(long, value_name = "KG_PER_M3", conflicts_with = "grey")]
    pub grain_density: Option<f64>,
    /// With an elastic solid: measure the change of k with its deformation, by two more fluid
    /// runs of the same steps against the solid frozen at its reference and at its final
    /// positions (Δk/k and its resolution in the report).
    #[arg(long)]
    pub permeability_check: bool,
    /// Grey volume of the same scan (same dims as IMAGE, read with its sidecar): grain
    /// densities per voxel through --density-calibration.
    #[arg(long, value_name = "PATH", requires = "density_calibration")]
    pub grey: Option<PathBuf>,
    /// Intensity → density line through two points: pore intensity, its density (kg/m³),
    /// mineral intensity, its density (kg/m³).
    #[arg(long, value_delimiter = ',', num_args = 4, value_name = "IP,RHO_P,IM,RHO_M", requires = "grey")]
    pub density_calibration: Option<Vec<f64>>,
    /// Peak Reynolds number of the driving (creeping flow by default; ≈ 1 makes a --solute
    /// stage affordable: its steps per pore volume grow as 1/Re).
    #[arg(allow_hyphen_values = true, long, default_value_t = ImageRunParams::default().reynolds)]
    pub reynolds: f64,
    /// Write the JSON report to PATH, or to stdout with `-`.
    #[arg(long, value_name = "PATH|-")]
    pub json: Option<String>,
    /// Write DIR/particles.vtp (final particles) and DIR/flow.vti (the steady window's voxel
    /// field) for ParaView.
    #[arg(long, value_name = "DIR")]
    pub vtk: Option<PathBuf>,
    #[command(flatten)]
    pub solute: super::solute_args::SoluteArgs,
}

/// `--solid`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SolidArg {
    /// Rigid where the expected strain is below 1e-6, elastic above.
    Auto,
    /// Fixed walls.
    Rigid,
    /// An elastic solid whatever the strain.
    Elastic,
}

impl From<SolidArg> for ModelRequest {
    fn from(a: SolidArg) -> Self {
        match a {
            SolidArg::Auto => ModelRequest::Auto,
            SolidArg::Rigid => ModelRequest::Rigid,
            SolidArg::Elastic => ModelRequest::Elastic,
        }
    }
}

/// The solid flags, checked.
fn solid_params(args: &Args) -> anyhow::Result<SolidParams> {
    let d = SolidParams::default();
    let material = ElasticMaterial::new(
        args.grain_modulus.unwrap_or(d.material.youngs_modulus),
        args.grain_poisson.unwrap_or(d.material.poisson_ratio),
    )
    .context("--grain-modulus / --grain-poisson")?;
    let density = args.grain_density.unwrap_or(d.density);
    anyhow::ensure!(density.is_finite() && density > 0.0, "--grain-density must be a finite number > 0, got {density}");
    Ok(SolidParams {
        request: args.solid.into(),
        material,
        density,
        density_field: None,
        permeability_check: args.permeability_check,
    })
}

/// Runs `poresph sph image`.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    if let Some(dp) = args.pressure_drop {
        anyhow::ensure!(dp.is_finite() && dp > 0.0, "--pressure-drop must be a finite number > 0 Pa, got {dp}");
    }
    let solid = solid_params(&args)?;
    let params = ImageRunParams {
        axis: args.sample.axis,
        per_voxel: args.per_voxel,
        seed: args.seed,
        dead_ends: if args.keep_blind { DeadEnds::Keep } else { DeadEnds::Drop },
        walls: args.walls,
        steady_tolerance: args.tolerance,
        steady_drift: args.drift_tolerance,
        max_steps: args.max_steps,
        pressure_drop: args.pressure_drop,
        solid,
        reynolds: args.reynolds,
        rest_baseline: args.rest_baseline,
        ..ImageRunParams::default()
    };
    let grey = match (args.grey, args.density_calibration.as_deref()) {
        (Some(grey), Some(&[ip, rp, im, rm])) => Some(GreyDensity {
            grey,
            calibration: DensityCalibration::new(ip, rp, im, rm).context("--density-calibration")?,
        }),
        _ => None,
    };
    let outputs = Outputs { json: args.json, vtk: args.vtk, solute: args.solute };
    run_on(&args.sample.image, &args.sample.input, args.crop.as_ref(), &params, grey.as_ref(), &outputs, global)
}

/// Where an image run's report and fields go.
pub struct Outputs {
    /// JSON report path, `-` for stdout.
    pub json: Option<String>,
    /// VTK folder.
    pub vtk: Option<PathBuf>,
    /// The solute stage after the steady flow, and its files.
    pub solute: super::solute_args::SoluteArgs,
}

/// Runs `params` on the image at `path` (read with `input`, cut to `crop`; grain densities
/// from `grey` when given), prints the summary and writes `outputs`; `poresph sph run` calls it
/// for an image scene file.
pub fn run_on(
    path: &Path,
    input: &InputArgs,
    crop: Option<&Crop>,
    params: &ImageRunParams,
    grey: Option<&GreyDensity>,
    outputs: &Outputs,
    global: &Global,
) -> anyhow::Result<()> {
    anyhow::ensure!(
        params.steady_tolerance.is_finite() && params.steady_tolerance > 0.0,
        "--tolerance must be a finite number > 0, got {}",
        params.steady_tolerance
    );
    anyhow::ensure!(
        params.steady_drift.is_finite() && params.steady_drift > 0.0,
        "--drift-tolerance must be a finite number > 0, got {}",
        params.steady_drift
    );
    let (image, h) = input.read_pore_image(path)?;
    let pore = match crop {
        Some(c) => c.apply(&image).with_context(|| format!("{}: --crop", path.display()))?,
        None => image,
    };
    let solute = outputs.solute.spec()?;
    let mut params = params.clone();
    if let Some(g) = grey {
        let field = density_field(g, crop, pore.dims()).context("--grey")?;
        params.solid.density_field = Some(std::sync::Arc::new(field));
    }
    let axis = params.axis;
    let bar = Spinner::start(global, "starting");
    let mut out = run_image(&pore, h, &params, &mut |p| match p {
        Progress::Stage(s) => bar.stage(s),
        Progress::Step(st) if st.step % 50 == 0 => bar.stage(format!(
            "step {} t = {:.4e} s, ū = {:.4e} m/s, Mach {:.1e}",
            st.step,
            st.time,
            st.mean_velocity[axis.xyz_index()],
            st.mach
        )),
        Progress::Step(_) => {}
    })
    .with_context(|| format!("{}", path.display()))?;
    let origin = path.display().to_string();
    let solute = match &solute {
        Some(request) => {
            let scale = LengthScale {
                value_m: out.report.driving.reference_length_m,
                definition: "twice the largest pore radius of the network (the driving's reference length)".into(),
            };
            let s = run_solute_stage(&mut out.simulation, request, axis.xyz_index(), scale, |p| {
                if p.steps % 50 == 0 {
                    bar.stage(p.to_string());
                }
            })
            .with_context(|| format!("{origin}: solute stage"))?;
            outputs.solute.write_outputs(&s, outputs.vtk.as_deref(), &origin)?;
            Some(s.report)
        }
        None => None,
    };
    drop(bar);
    if let Some(dir) = &outputs.vtk {
        write_vtk(dir, &out, h, [pore.dims().nx, pore.dims().ny, pore.dims().nz])
            .with_context(|| format!("writing VTK into {}", dir.display()))?;
    }
    let crop = crop.map(|c| c.to_string());
    let report = Report { image: origin, crop, voxel_size_m: h, dims: pore.dims().zyx(), run: &out.report, solute };
    if outputs.json.as_deref() != Some("-") && !global.quiet {
        print_run(&report);
    }
    if let Some(target) = &outputs.json {
        write_json(Path::new(target), &report)?;
    }
    Ok(())
}

/// The JSON document: the input, then the run's report flat.
#[derive(serde::Serialize)]
struct Report<'a> {
    image: String,
    crop: Option<String>,
    voxel_size_m: f64,
    /// `[nz, ny, nx]` of the (cropped) image.
    dims: [usize; 3],
    #[serde(flatten)]
    run: &'a ImageRun,
    /// The solute stage after the steady flow (`--solute`).
    #[serde(skip_serializing_if = "Option::is_none")]
    solute: Option<SphSolute>,
}

fn write_vtk(dir: &Path, out: &ImageRunOutput, h: f64, cells: [usize; 3]) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    let sim = &out.simulation;
    let view = ParticleView::of(sim, None);
    particles_polydata(&view).write(&dir.join("particles.vtp"))?;
    if let Some((velocity, pressure)) = &out.voxel_field {
        let r = &out.report;
        // Per unit driving back to SI for the run's gradient: u = v G h² / μ, P = p̂ G h.
        let (g, mu) = (r.driving.gradient_pa_per_m, r.viscosity_pa_s);
        let vel: Vec<[f64; 3]> = velocity.iter().map(|v| v.map(|c| c as f64 * g * h * h / mu)).collect();
        let p: Vec<f64> = pressure.iter().map(|&p| p as f64 * g * h).collect();
        ImageData {
            cells,
            spacing_m: h,
            cell_data: vec![
                DataArray::vector("superficial_velocity_m_per_s", &vel),
                DataArray::scalar("driving_pressure_pa", p),
            ],
        }
        .write(&dir.join("flow.vti"))?;
    }
    Ok(())
}

fn print_run(r: &Report) {
    let o = r.run;
    print_flow(r, o);
    if let Some(s) = &r.solute {
        print!("{}", super::solute_args::summary_text(s));
    }
}

fn print_flow(r: &Report, o: &ImageRun) {
    let [nz, ny, nx] = r.dims;
    println!(
        "{}: {nz}x{ny}x{nx} voxels (z,y,x){}, voxel {:.4e} m, flow along {}",
        r.image,
        r.crop.as_ref().map(|c| format!(" (crop {c})")).unwrap_or_default(),
        r.voxel_size_m,
        o.axis
    );
    let f = &o.fluid_selection;
    println!(
        "  fluid: {} of {} pore voxels (dropped: {} closed, {} dead-end; kept dead-end {})",
        f.fluid_voxels, f.pore_voxels, f.dropped_isolated, f.dropped_dead_end, f.kept_dead_end
    );
    println!(
        "  particles: {} fluid + {} wall ({} mirror), {} per voxel edge (spacing {:.4e} m)",
        o.particles.fluid, o.particles.wall, o.particles.mirror, o.per_voxel, o.particles.spacing_m
    );
    println!("  boundary: flow axis {}; lateral {}", o.boundary.flow_axis, o.boundary.lateral);
    let d = &o.driving;
    println!(
        "  driving ({}): G = {:.4e} Pa/m (f = {:.4e} m/s²), peak velocity {:.4e} m/s, L = {:.4e} m, Re {:.1e}",
        o.pressure_drop_pa.map_or("from the network".into(), |p| format!("pressure drop {p:.4e} Pa")),
        d.gradient_pa_per_m,
        d.body_force_m_per_s2,
        d.peak_velocity_m_per_s,
        d.reference_length_m,
        d.reynolds
    );
    println!(
        "  {} steps to t = {:.4e} s ({}; seed {}), dt {:.4e} s, sound speed {:.4e} m/s ({}), max density deviation {:.2e}",
        o.steps,
        o.t_final_s,
        SteadyCriterion::ending(o.steady_by),
        o.seed,
        o.dt_s,
        o.sound_speed.m_per_s,
        o.sound_speed.limit,
        o.max_density_deviation
    );
    print_scatter(o);
    print_seed_cost(&o.seed_cost);
    print_solid(&o.solid, o.steady);
    println!(
        "  wall time {:.2} s (+ {:.2} s set-up), {:.3e} particle-steps/s",
        o.wall_s, o.setup_s, o.particle_steps_per_s
    );
    println!(
        "  k_{} = {:.4e} m² = {:.4} mD (SPH); network {:.4e} m² = {:.4} mD ({:+.1} %)",
        o.axis,
        o.permeability.m2,
        o.permeability.md,
        o.network.m2,
        o.network.md,
        o.network_difference * 100.0
    );
    if let Some(t) = &o.throats {
        if let Some(all) = t.flow_classes.last() {
            println!(
                "  throats: {} compared, network / SPH flow {:.3} (flow-weighted geometric mean), conductance {:.3}",
                t.compared,
                all.conductance_ratio,
                t.conductance_classes.last().map_or(f64::NAN, |c| c.conductance_ratio)
            );
        }
        let m = &t.mass_balance;
        let span = o.flow_span.map_or(String::new(), |s| {
            format!(" (flows over the last {} steps, mean travel {:.2} particle spacings)", s.steps, s.travel_spacings)
        });
        let storage = m.max_storage.zip(m.mean_storage).map_or(String::new(), |(max, mean)| {
            format!("; the fluid's compression (∂ρ/∂t) max {:.2} %, mean {:.2} %", max * 100.0, mean * 100.0)
        });
        println!(
            "  mass balance: {} pores, max |ΣQ| {:.2} % of throughput, mean {:.2} %, {} at or above 1 %{storage}{span}",
            m.pores,
            m.max_imbalance * 100.0,
            m.mean_imbalance * 100.0,
            m.pores_above_1_percent
        );
    }
    let a = &o.advice;
    if a.warn {
        let at = match (a.suggested_per_voxel, a.suggested_particles, a.suggested_wall_s) {
            (Some(k), Some(p), Some(s)) => {
                format!("--per-voxel {k} would resolve them ({p} particles, about {s:.0} s)")
            }
            _ => "no K up to 16 resolves them".into(),
        };
        eprintln!(
            "warning: {:.0} % of the flow runs through throats fewer than 8 particles across at K = {}; {at}",
            a.unresolved_flow_share * 100.0,
            a.per_voxel
        );
    }
}

fn print_seed_cost(c: &crate::hybrid::seed_cost::SeedCost) {
    let stage = |name: &str, s: &crate::hybrid::seed_cost::StageCost| {
        println!(
            "  {name}: K = {}, seed {}, {} steps × {} particles = {:.4e} particle-steps, k {:.4} mD (initial field {:.4} mD){}",
            s.per_voxel,
            s.seed,
            s.steps,
            s.particles,
            s.particle_steps,
            s.permeability.md,
            s.initial_permeability.md,
            if s.steady { "" } else { ", not steady" }
        )
    };
    if let Some(coarse) = &c.coarse {
        stage("ladder coarse stage", coarse);
        if let Some(f) = &c.ladder_flux {
            println!(
                "  ladder flux: coarse k × lattice-Darcy ratio {:.4} = {:.4} mD for the fine seed",
                f.lattice_ratio,
                poresph_network::permeability::millidarcy(f.target_m2)
            );
        }
        stage("ladder fine stage", &c.run);
    }
    if let (Some(rest), Some(steps), Some(ps), Some(dk)) = (&c.rest, c.step_gain, c.particle_step_gain, c.k_difference)
    {
        stage("from rest", rest);
        println!(
            "  seed gain: {steps:.2}× fewer steps, {ps:.2}× fewer particle-steps (all stages), k {:+.3} % of the run from rest",
            dk * 100.0
        );
    }
}

/// The drift test's last look at ū, when it had one.
fn print_scatter(o: &ImageRun) {
    if let Some(s) = &o.steady_scatter {
        println!(
            "  ū over the last {:.3e} s: scatter {:.2} % per step, its mean ±{:.2} %, drift {:+.2} % (bound {:.2} %), \
             correlation time {:.2e} s",
            s.span_s[1] - s.span_s[0],
            100.0 * s.sample_scatter,
            100.0 * s.mean_standard_error,
            100.0 * s.drift,
            100.0 * s.drift_bound,
            s.correlation_time_s
        );
    }
}

fn print_solid(s: &crate::hybrid::solid::SolidRun, steady: bool) {
    println!("  {}", s.choice.explain());
    let [lo, mean, hi] = s.density_kg_per_m3;
    println!(
        "  grains: E {:.4e} Pa, ν {:.4}, density {mean:.1} kg/m³ ({}; {lo:.1} to {hi:.1} kg/m³)",
        s.youngs_modulus_pa,
        s.poisson_ratio,
        match s.density_source {
            crate::hybrid::solid::DensitySource::Uniform => "uniform",
            crate::hybrid::solid::DensitySource::CtCalibration => "per voxel from the grey scan",
        }
    );
    if let Some(e) = &s.elastic {
        let c = &e.counts;
        println!(
            "  elastic solid: {} particles in {} grains ({} floating), {} clamped, {} slipping on symmetry planes, {} left out; c_p {:.4e} m/s, {} sub-steps per fluid step",
            c.particles,
            c.grains,
            c.floating_grains,
            c.clamped,
            c.on_symmetry_plane,
            c.left_out,
            e.wave_speed_m_per_s,
            e.substeps_per_fluid_step
        );
        let stress = match (e.mean_effective_stress_pa, e.effective_stress_spread_pa) {
            (Some(m), Some(s)) => format!(
                "{m:.4e} Pa (± {s:.2e} Pa over {} samples of the second half{})",
                e.effective_stress_samples,
                if steady { "" } else { "; the run is not steady: a start-up value, not the static σ'" }
            ),
            _ => "- (no wetted grain)".into(),
        };
        println!("  grains: largest displacement {:.4e} m, mean effective stress {stress}", e.max_displacement_m);
        if let Some(c) = &e.permeability_change {
            println!(
                "  k with deformation: {:.4e} m² against the solid frozen at its reference, {:.4e} m² at its final positions: Δk/k {:+.2e} ± {:.2e} ({}; coupled run {:+.2e})",
                c.reference_m2,
                c.deformed_m2,
                c.dk_over_k,
                c.uncertainty,
                if c.resolved { "resolved" } else { "not resolved" },
                c.coupled_dk_over_k
            );
        }
    }
}

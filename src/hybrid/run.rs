//! One particle run on an image, prepared and checked by the pore network: fluid selection →
//! network flow → driving → particle scene → initial field → run to steady state → the
//! run's permeability, its throat-by-throat check and the resolution advice.

use super::advisor::{advise, Advice};
use super::deformation_k::FrozenRuns;
use super::driving::{choose, Driving};
use super::fluid::{select_fluid, DeadEnds, FluidCounts};
use super::initial_density::{largest_pressure_deviation, seed_positions};
use super::initial_field::{FaceFluxes, FieldError};
use super::ladder::CoarseField;
use super::network_flow::NetworkFlow;
use super::particle_flux::{FlowSpan, ParticleFluxes};
use super::scene::{Boundary, ImageScene, BOUNDARY};
use super::seed_cost::{SeedCost, StageCost};
use super::solid::choose as choose_solid;
use super::solid::{elastic_setup, SolidParams, SolidRun, StressSamples};
use super::throat_check::{check, ThroatCheck};
use super::voxel_field::VoxelSampler;
use poresph_network::conductance::ConductanceModel;
use poresph_network::error::{NetworkError, NoFlowPath};
use poresph_network::grid::{Axis, Grid};
use poresph_network::permeability::millidarcy;
use poresph_network::weak_flux::RegionIndicators;
use poresph_sph::scene::bench::process_cpu_seconds;
use poresph_sph::scene::SeedError;
use poresph_sph::solid::SolidModel;
use poresph_sph::sound_speed::{self, Limit};
use poresph_sph::wall_surface::WallSurface;
use poresph_sph::{
    Kernel, Scatter, SimConfig, Simulation, SoundSpeed, SphError, StatisticalRule, SteadyCriterion, SteadyRule,
    StepStats, StopRule, WallParticles,
};
use serde::Serialize;
use std::ops::ControlFlow;
use std::time::Instant;

/// How the run's particles start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Seed {
    /// The network's flow mapped onto the particles ([`super::initial_field`]), and the voxel
    /// graph's pressure put into their density by moving them ([`super::initial_density`]).
    #[default]
    Network,
    /// At rest.
    Rest,
    /// A coarse stage at ⌊K/2⌋ particles per voxel edge seeded by the network, run to steady,
    /// its particle field interpolated onto this run's particles ([`super::ladder`]).
    Ladder,
}

impl std::fmt::Display for Seed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Seed::Network => "network",
            Seed::Rest => "rest",
            Seed::Ladder => "ladder",
        })
    }
}

/// How the viscous term treats the solid walls.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum WallModel {
    /// Morris's mirror at the voxel faces each pair's line crosses (second order at a flat wall,
    /// and the staircase where the image has it).
    #[default]
    Morris,
    /// Adami 2012's Shepard-extrapolated wall velocity (first order; the analytic scenes' model).
    Adami,
}

/// Parameters of an image run (SI).
#[derive(Clone, Debug)]
pub struct ImageRunParams {
    /// Flow axis.
    pub axis: Axis,
    /// Particles per voxel edge K.
    pub per_voxel: usize,
    /// Initial field.
    pub seed: Seed,
    /// Dead-end pores: dropped or kept as stagnant fluid.
    pub dead_ends: DeadEnds,
    /// Wall treatment of the viscous term.
    pub walls: WallModel,
    /// Relative change of the mean velocity per steady window, also for the change still to
    /// come ([`SteadyRule::extrapolate`]). Default 1e-3.
    pub steady_tolerance: f64,
    /// The drift test's tolerance ([`StatisticalRule::tolerance`]): also steady when the mean
    /// velocity moved by less than this fraction between the third and the fourth quarter of
    /// the run at two standard errors of its own scatter. Default 1e-2.
    pub steady_drift: f64,
    /// Step limit (default 200 000).
    pub max_steps: u64,
    /// Fluid density ρ0 (kg/m³); default 1000.
    pub density: f64,
    /// Dynamic viscosity μ (Pa·s); default 1.0e-3, the network's.
    pub viscosity: f64,
    /// Pressure drop across the sample along the axis (Pa): drives the run (G = Δp / L) and is
    /// the pore pressure the solid choice weighs. `None` (default): the network's creeping-flow
    /// driving ([`super::driving`]).
    pub pressure_drop: Option<f64>,
    /// Rigid or elastic solid, and the grains' material.
    pub solid: SolidParams,
    /// Peak Reynolds number of the driving ([`super::driving`]); default
    /// [`super::driving::TARGET_REYNOLDS`] (creeping flow). Larger runs a pore volume in
    /// fewer steps (a solute stage), with inertia growing as Re.
    pub reynolds: f64,
    /// Also run the same set-up from rest and report both costs ([`SeedCost`]).
    pub rest_baseline: bool,
}

impl Default for ImageRunParams {
    fn default() -> Self {
        ImageRunParams {
            axis: Axis::X,
            per_voxel: 2,
            seed: Seed::Network,
            dead_ends: DeadEnds::Drop,
            walls: WallModel::Morris,
            steady_tolerance: 1e-3,
            steady_drift: StatisticalRule::default().tolerance,
            max_steps: 200_000,
            density: 1000.0,
            viscosity: 1.0e-3,
            pressure_drop: None,
            solid: SolidParams::default(),
            reynolds: super::driving::TARGET_REYNOLDS,
            rest_baseline: false,
        }
    }
}

/// Why an image could not be run.
#[derive(Debug, thiserror::Error)]
pub enum ImageRunError {
    /// No pore path joins the two faces normal to the axis.
    #[error("no pore path joins the two {axis} faces ({reason}): nothing flows, no particle run")]
    NoPath {
        /// Flow axis.
        axis: Axis,
        /// What the classification or the network found.
        reason: NoFlowPath,
    },
    /// `per_voxel` is 0.
    #[error("--per-voxel must be at least 1, got {0}")]
    PerVoxel(usize),
    /// The ladder has no coarser stage below one particle per voxel edge.
    #[error("--seed ladder needs --per-voxel at least 2 (its coarse stage runs at K/2), got {0}")]
    LadderPerVoxel(usize),
    /// The per-voxel grain densities do not cover the image.
    #[error("the grain density field is {field:?} voxels (z, y, x), the image {image:?}")]
    DensityField {
        /// The field's `[nz, ny, nx]`.
        field: [usize; 3],
        /// The image's.
        image: [usize; 3],
    },
    /// The peak Reynolds number is not a finite number > 0.
    #[error("--reynolds must be a finite peak Reynolds number > 0, got {0}")]
    Reynolds(f64),
    /// The network failed.
    #[error(transparent)]
    Network(#[from] NetworkError),
    /// The particle lattice could not be seeded.
    #[error(transparent)]
    Seed(#[from] SeedError),
    /// The initial field could not be built.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// The solver refused the set-up or blew up.
    #[error(transparent)]
    Solver(#[from] SphError),
}

/// Particle counts of a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Particles {
    /// Fluid particles.
    pub fluid: usize,
    /// Wall particles (solid and mirror; with an elastic solid, its particles and the fixed
    /// walls left beyond the lateral planes).
    pub wall: usize,
    /// Of the wall particles, mirror particles beyond the lateral symmetry planes.
    pub mirror: usize,
    /// Particle spacing Δx = h / K (m).
    pub spacing_m: f64,
}

/// A permeability in both units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Permeability {
    /// k (m²).
    pub m2: f64,
    /// k (mD).
    #[serde(rename = "mD")]
    pub md: f64,
}

impl Permeability {
    /// `m2` in both units.
    pub fn new(m2: f64) -> Self {
        Permeability { m2, md: millidarcy(m2) }
    }
}

/// The network's side of a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct NetworkSide {
    /// k (m²) for the same crop, axis and boundary conditions.
    pub m2: f64,
    /// k (mD).
    #[serde(rename = "mD")]
    pub md: f64,
    /// Extraction and solve wall time (s).
    pub wall_s: f64,
}

/// What a run did and found (the JSON keys are the field names).
#[derive(Clone, Debug, Serialize)]
pub struct ImageRun {
    /// Flow axis.
    pub axis: Axis,
    /// Particles per voxel edge.
    pub per_voxel: usize,
    /// Initial field.
    pub seed: Seed,
    /// Wall treatment of the viscous term.
    pub walls: WallModel,
    /// Boundary conditions.
    pub boundary: Boundary,
    /// Fluid density ρ0 (kg/m³).
    pub density_kg_per_m3: f64,
    /// Dynamic viscosity μ (Pa·s).
    pub viscosity_pa_s: f64,
    /// How the pore voxels were decided.
    pub fluid_selection: FluidCounts,
    /// Particle counts.
    pub particles: Particles,
    /// The pressure drop the run was given (Pa); `None`: the network's driving.
    pub pressure_drop_pa: Option<f64>,
    /// Driving and scales from the network (at the given pressure drop, when there is one).
    pub driving: Driving,
    /// The largest deviation of the voxel graph's steady pressure from the linear drop, as a
    /// fraction of the drop G L ([`super::initial_density::largest_pressure_deviation`]): what
    /// the sound-speed floor weighs.
    pub pressure_deviation: f64,
    /// Sound speed and the bound that set it: the solver's automatic choice (Morris's bounds or
    /// the viscous-free value) or the driving's floor ([`Driving::sound_speed_floor`]).
    pub sound_speed: sound_speed::Choice,
    /// First time step (s).
    pub dt_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub t_final_s: f64,
    /// Wall time of the time loop (s).
    pub wall_s: f64,
    /// Process CPU time of the time loop (s), where the platform reports it.
    pub cpu_s: Option<f64>,
    /// Wall time of fluid selection, network, seeding and solver set-up (s).
    pub setup_s: f64,
    /// (fluid + wall particles) × steps / wall_s.
    pub particle_steps_per_s: f64,
    /// Whether the steady rule fired (else the step limit ended the run).
    pub steady: bool,
    /// Which of its tests fired: `relative-change` (ū per window) or `drift` (against its own
    /// scatter); `None`: not steady.
    pub steady_by: Option<SteadyCriterion>,
    /// The drift test's last evaluation: the scatter of ū over the run's second half, its
    /// standard error and drift (fractions of ū), its correlation time (s).
    pub steady_scatter: Option<Scatter>,
    /// Largest |ρ − ρ0|/ρ0 seen.
    pub max_density_deviation: f64,
    /// The particles' permeability k = μ q / (ρ0 f) along the axis.
    pub permeability: Permeability,
    /// The network's.
    pub network: NetworkSide,
    /// k_particles / k_network − 1.
    pub network_difference: f64,
    /// The throat-by-throat check: flows over the run's second half, pore pressures over the
    /// last steady window (None if it saw no sample).
    pub throats: Option<ThroatCheck>,
    /// The span the throat check's flows are averaged over, with the particles' mean travel.
    pub flow_span: Option<FlowSpan>,
    /// Resolution advice after the run.
    pub advice: Advice,
    /// The solid: rigid or elastic, why, and the elastic solid's displacement and stresses.
    pub solid: SolidRun,
    /// Steps and particle-steps of every stage, and of the same run from rest when asked.
    pub seed_cost: SeedCost,
}

/// A finished run: its report, the solver at its final state (particles for VTK), and the
/// steady window's voxel field (per unit driving: velocity in voxel², pressure in voxel).
pub struct ImageRunOutput {
    /// The report.
    pub report: ImageRun,
    /// The solver after the last step.
    pub simulation: Simulation<3>,
    /// The averaged voxel field of the last window, when it holds a sample.
    pub voxel_field: Option<(Vec<[f32; 3]>, Vec<f32>)>,
}

/// Progress of a run, for display.
pub enum Progress<'a> {
    /// A stage begins.
    Stage(&'a str),
    /// A time step finished.
    Step(&'a StepStats<3>),
}

/// Runs the particle model on `pore` (`true` = pore; a crop of an image) of voxel edge `h` (m):
/// with [`Seed::Ladder`] its coarse stage first, and with `rest_baseline` the same run from rest
/// after it ([`SeedCost`]).
pub fn run_image(
    pore: &Grid<bool>,
    h: f64,
    params: &ImageRunParams,
    progress: &mut (dyn FnMut(Progress) + Send),
) -> Result<ImageRunOutput, ImageRunError> {
    let coarse = match params.seed {
        Seed::Ladder if params.per_voxel < 2 => return Err(ImageRunError::LadderPerVoxel(params.per_voxel)),
        Seed::Ladder => {
            let k = params.per_voxel / 2;
            progress(Progress::Stage(&format!("ladder: coarse stage at K = {k}, seeded by the network")));
            let solid = SolidParams { permeability_check: false, ..params.solid.clone() };
            let coarse = ImageRunParams { per_voxel: k, seed: Seed::Network, solid, ..params.clone() };
            Some(run_stage(pore, h, &coarse, Start::Network, progress)?)
        }
        Seed::Network | Seed::Rest => None,
    };
    let start = match (&coarse, params.seed) {
        (Some(c), _) => Start::Coarse(c),
        (None, Seed::Rest) => Start::Rest,
        (None, _) => Start::Network,
    };
    let mut out = run_stage(pore, h, params, start, progress)?;
    let rest = if params.rest_baseline && params.seed != Seed::Rest {
        progress(Progress::Stage("the same run from rest, for its cost"));
        let solid = SolidParams { permeability_check: false, ..params.solid.clone() };
        Some(run_stage(pore, h, &ImageRunParams { seed: Seed::Rest, solid, ..params.clone() }, Start::Rest, progress)?)
    } else {
        None
    };
    let own = &out.report.seed_cost;
    out.report.seed_cost = SeedCost::new(
        coarse.map(|c| c.report.seed_cost.run),
        own.ladder_flux,
        own.run,
        rest.map(|r| r.report.seed_cost.run),
    );
    Ok(out)
}

/// Where a stage's particles start.
enum Start<'a> {
    /// At rest.
    Rest,
    /// The network's flow ([`super::initial_field`]).
    Network,
    /// The finished coarse stage of a ladder ([`super::ladder`]).
    Coarse(&'a ImageRunOutput),
}

/// One stage of [`run_image`], its particles starting from `start`.
fn run_stage(
    pore: &Grid<bool>,
    h: f64,
    params: &ImageRunParams,
    start: Start,
    progress: &mut (dyn FnMut(Progress) + Send),
) -> Result<ImageRunOutput, ImageRunError> {
    let setup = Instant::now();
    let axis = params.axis;
    if params.per_voxel == 0 {
        return Err(ImageRunError::PerVoxel(0));
    }
    if let Some(f) = params.solid.density_field.as_ref().filter(|f| f.dims() != pore.dims()) {
        return Err(ImageRunError::DensityField { field: f.dims().zyx(), image: pore.dims().zyx() });
    }
    if !(params.reynolds.is_finite() && params.reynolds > 0.0) {
        return Err(ImageRunError::Reynolds(params.reynolds));
    }
    progress(Progress::Stage("selecting the fluid: 26-connected pore components"));
    let selection = select_fluid(pore, axis, params.dead_ends);
    if selection.counts.fluid_voxels == 0 {
        return Err(ImageRunError::NoPath {
            axis,
            reason: NoFlowPath::NoSpanningComponent { axis, pore_voxels: selection.counts.pore_voxels },
        });
    }
    progress(Progress::Stage("pore network: extraction and flow"));
    let network = NetworkFlow::solve(pore, h, axis, params.viscosity, ConductanceModel::default())?;
    if !network.result.percolating {
        return Err(ImageRunError::NoPath {
            axis,
            reason: network
                .result
                .reason
                .unwrap_or(NoFlowPath::NoSpanningCluster { axis, clusters: network.result.trimmed.clusters }),
        });
    }
    let porosity = selection.counts.fluid_voxels as f64 / pore.dims().len() as f64;
    let driving = choose(&network, h, porosity, (params.density, params.viscosity), params.reynolds);
    let length = pore.dims().extent(axis) as f64 * h;
    let driving = match params.pressure_drop {
        Some(dp) => driving.at_gradient(dp / length, params.density),
        None => driving,
    };
    let choice = choose_solid(&params.solid, driving.gradient_pa_per_m, length);
    progress(Progress::Stage(&choice.explain()));
    progress(Progress::Stage("seeding particles"));
    // The solver's default kernel (quintic spline, h = Δx: 1 % at 20 particles across a channel).
    let support = poresph_sph::config::DEFAULT_KERNEL.support_radius(poresph_sph::config::DEFAULT_H_OVER_DX);
    let scene = ImageScene::new(selection.fluid, h, axis, params.per_voxel, support)?;
    let mut ladder_flux = None;
    let mut network_field = None;
    let (velocities, initial_m2) = match start {
        Start::Rest => (vec![[0.0; 3]; scene.seeding.fluid.len()], 0.0),
        Start::Coarse(coarse) => {
            progress(Progress::Stage("initial field from the coarse stage"));
            let c = &coarse.simulation;
            let field = CoarseField::new(
                &scene.fluid,
                h,
                axis,
                coarse.report.per_voxel,
                c.fluid_positions(),
                c.fluid_velocities(),
            )?;
            let (v, flux) = field.seed(&scene, coarse.report.permeability.m2)?;
            ladder_flux = Some(flux);
            (scaled_to(v, &scene, flux.target_m2 * driving.gradient_pa_per_m / params.viscosity), flux.target_m2)
        }
        Start::Network => {
            progress(Progress::Stage("initial field from the network"));
            // On the particle lattice itself (the fluid image refined K times): every particle
            // sits at a cell centre, and a channel gets its Poiseuille profile at particle spacing.
            let k = params.per_voxel;
            let lattice = scene.fluid.refined(k).ok_or(FieldError::Memory { cells: scene.fluid.dims().len(), k })?;
            let faces = FaceFluxes::new(&lattice, axis, h / k as f64, driving.network_flow_rate_m3_per_s)?;
            let field = faces.cells();
            let v = scene.seeding.fluid.iter().map(|&p| field.velocity(&lattice, p)).collect();
            network_field = Some((lattice, faces));
            // The particles carry the network's k.
            (scaled_to(v, &scene, network.k_m2() * driving.gradient_pa_per_m / params.viscosity), network.k_m2())
        }
    };
    let a = axis.xyz_index();
    let mut body_force = vec![0.0; 3];
    body_force[a] = driving.body_force_m_per_s2;
    let nu = params.viscosity / params.density;
    // A fifth of the scenes' window (0.05 L²/ν): the extrapolated test does not need long
    // windows, and shorter ones stop closer to where the tail falls below the tolerance.
    let window = 0.01 * driving.reference_length_m.powi(2) / nu;
    let config = SimConfig {
        density: params.density,
        viscosity: params.viscosity,
        body_force: Some(body_force),
        dx: scene.spacing(),
        domain: Some(scene.domain.clone()),
        sound_speed: SoundSpeed::Auto {
            reference_length: Some(driving.reference_length_m),
            reference_velocity: Some(driving.peak_velocity_m_per_s),
        },
        ..Default::default()
    };
    // The solver's automatic choice, raised to the driving's floor and then fixed, so that the
    // density seed below and the solver use the same c.
    let kernel = Kernel::new(config.kernel, config.h_over_dx * config.dx, 3).map_err(SphError::from)?;
    let extent = (0..3).map(|d| scene.domain.max[d] - scene.domain.min[d]).fold(f64::INFINITY, f64::min);
    let fastest = velocities.iter().map(|v| v.iter().map(|c| c * c).sum::<f64>().sqrt()).fold(0.0, f64::max);
    let voxel_graph = FaceFluxes::new(&scene.fluid, axis, h, 1.0)?;
    let deviation = largest_pressure_deviation(scene.fluid.dims(), axis, voxel_graph.unit_pressure());
    let floor = driving.sound_speed_floor(length, deviation, params.density, params.steady_tolerance);
    let sound = sound_speed::choose(&config, extent, fastest, kernel.width())?.0.at_least(floor, Limit::PressureDrop);
    let config = SimConfig { sound_speed: SoundSpeed::Fixed(sound.m_per_s), ..config };
    // The network seed also moves the particles so that their density carries the voxel graph's
    // pressure.
    let positions = match &network_field {
        Some((lattice, faces)) => {
            let drop_over_rho_c2 = driving.gradient_pa_per_m * length / (params.density * sound.m_per_s.powi(2));
            seed_positions(&scene.seeding.fluid, lattice, faces, &kernel, drop_over_rho_c2)?
        }
        None => scene.seeding.fluid.clone(),
    };
    let walls = scene.seeding.walls.clone().map(|positions| WallParticles {
        positions,
        velocities: None,
        mirror: scene.seeding.wall_mirror.clone(),
    });
    let mut particles = Particles {
        fluid: scene.seeding.fluid.len(),
        wall: scene.seeding.walls.as_ref().map_or(0, Vec::len),
        mirror: scene.mirror_particles(),
        spacing_m: scene.spacing(),
    };
    let surface: Option<std::sync::Arc<dyn WallSurface<3>>> =
        (params.walls == WallModel::Morris).then(|| std::sync::Arc::new(scene.surface()) as _);
    let mut frozen = None;
    let (mut sim, counts) = if choice.model == SolidModel::Elastic {
        progress(Progress::Stage("elastic solid: grains, clamps and reference bonds"));
        let elastic = elastic_setup(&scene, &params.solid, driving.gradient_pa_per_m, length)?;
        if params.solid.permeability_check {
            frozen = Some(FrozenRuns {
                config: config.clone(),
                positions: positions.clone(),
                velocities: velocities.clone(),
                fixed_walls: elastic.fixed_walls.clone(),
                setup: elastic.setup.clone(),
                surface: surface.clone(),
            });
        }
        let sim = Simulation::<3>::with_solid(config, positions, velocities, elastic.fixed_walls, elastic.setup)?;
        particles.wall = elastic.counts.fixed_walls + elastic.counts.particles;
        (sim, Some(elastic.counts))
    } else {
        (Simulation::<3>::with_velocities(config, positions, velocities, walls)?, None)
    };
    if let Some(surface) = &surface {
        sim = sim.with_wall_surface(surface.clone());
    }
    let dt = sim.time_step_limits().dt();
    let setup_s = setup.elapsed().as_secs_f64();

    progress(Progress::Stage("running to steady state"));
    let stop = StopRule {
        end_time: None,
        max_steps: Some(params.max_steps),
        steady: Some(SteadyRule {
            tolerance: params.steady_tolerance,
            window: Some(window),
            extrapolate: true,
            statistical: Some(StatisticalRule { tolerance: params.steady_drift, ..StatisticalRule::default() }),
        }),
    };
    // The sampler follows the steady detector's windows: a window's samples are dropped when
    // the next window's first sample comes, so at the end it holds the last (steady) window.
    let mut sampler =
        VoxelSampler::new(pore.dims(), axis, h, scene.spacing(), params.density, driving.gradient_pa_per_m);
    let indicators = RegionIndicators::new(&network.regions.grid, network.network.pores.len(), axis);
    let regions = &network.regions.grid;
    let scales = (h, scene.spacing(), params.density);
    let mut fluxes = ParticleFluxes::new(regions, network.network.pores.len(), &indicators, axis, scales);
    let mut stress = StressSamples::default();
    let every = ((window / dt) / 16.0).max(1.0) as u64;
    let (mut window_start, mut pending_clear) = (None::<f64>, false);
    let (clock, cpu0) = (Instant::now(), process_cpu_seconds());
    let summary = sim.run_observed(stop, |sim, st| {
        progress(Progress::Step(st));
        let start = *window_start.get_or_insert(st.time);
        let boundary = st.time - start >= window;
        // The flows are integrated over every step; the check takes the run's second half (the
        // balance of a pore is then its content's change over it, [`super::particle_flux`]).
        fluxes.add(sim.fluid_positions(), sim.fluid_velocities(), sim.fluid_densities(), st.dt);
        if st.step % every == 0 || boundary {
            if pending_clear {
                sampler.clear();
                pending_clear = false;
            }
            sampler.add(sim.fluid_positions(), sim.fluid_velocities(), sim.fluid_densities(), sim.fluid_pressures());
            stress.add(sim);
        }
        if boundary {
            window_start = Some(st.time);
            pending_clear = true;
        }
        ControlFlow::Continue(())
    })?;
    let wall_s = clock.elapsed().as_secs_f64();
    let cpu_s = cpu0.zip(process_cpu_seconds()).map(|(a, b)| b - a);
    let k = summary.permeability.unwrap_or(0.0);
    let permeability_change = match (&frozen, sim.solid()) {
        (Some(f), Some(solid)) => {
            progress(Progress::Stage("k against the solid frozen at its reference and deformed positions"));
            Some(f.measure(k, solid.positions(), stop)?)
        }
        _ => None,
    };
    progress(Progress::Stage("checking against the network, throat by throat"));
    let voxel_field = sampler.field(params.viscosity);
    let flows =
        fluxes.fluxes(params.viscosity, driving.gradient_pa_per_m, sim.fluid_positions(), sim.fluid_densities());
    let flow_span = flows.as_ref().map(|f| f.span);
    let throats = voxel_field.as_ref().zip(flows).map(|((_, p), f)| check(&network, axis, f.fluxes, f.storage, p));
    let total = (particles.fluid + particles.wall) as u64;
    let rate = total as f64 * summary.steps as f64 / wall_s.max(1e-12);
    let advice = advise(&network.flowing_conduits(), params.per_voxel, total, Some((summary.steps, rate)));
    let stage = StageCost {
        per_voxel: params.per_voxel,
        seed: params.seed,
        particles: total as usize,
        steps: summary.steps,
        particle_steps: total as f64 * summary.steps as f64,
        steady: summary.steady,
        initial_permeability: Permeability::new(initial_m2),
        permeability: Permeability::new(k),
        wall_s,
        cpu_s,
    };
    let report = ImageRun {
        axis,
        per_voxel: params.per_voxel,
        seed: params.seed,
        walls: params.walls,
        boundary: BOUNDARY,
        density_kg_per_m3: params.density,
        viscosity_pa_s: params.viscosity,
        fluid_selection: selection.counts,
        particles,
        pressure_drop_pa: params.pressure_drop,
        driving,
        pressure_deviation: deviation,
        sound_speed: sound,
        dt_s: dt,
        steps: summary.steps,
        t_final_s: summary.time,
        wall_s,
        cpu_s,
        setup_s,
        particle_steps_per_s: rate,
        steady: summary.steady,
        steady_by: summary.steady_by,
        steady_scatter: summary.scatter,
        max_density_deviation: summary.max_density_deviation,
        permeability: Permeability::new(k),
        network: NetworkSide { m2: network.k_m2(), md: millidarcy(network.k_m2()), wall_s: network.time_s },
        network_difference: k / network.k_m2() - 1.0,
        throats,
        flow_span,
        advice,
        solid: SolidRun::new(choice, &params.solid, pore, counts, &sim, &stress, permeability_change),
        seed_cost: SeedCost::new(None, ladder_flux, stage, None),
    };
    Ok(ImageRunOutput { report, simulation: sim, voxel_field })
}

/// `v` scaled so the fluid particles of `scene` carry the superficial velocity `q` (m/s):
/// q = Σ Δx³ v / V_box along the flow axis (= k G / μ). A field without flow stays at rest.
fn scaled_to(mut v: Vec<[f64; 3]>, scene: &ImageScene, q: f64) -> Vec<[f64; 3]> {
    let a = scene.axis.xyz_index();
    let now: f64 = v.iter().map(|u| u[a]).sum::<f64>() * scene.spacing().powi(3) / scene.domain.volume();
    let scale = if now > 0.0 { q / now } else { 0.0 };
    v.iter_mut().for_each(|u| *u = u.map(|c| c * scale));
    v
}

//! The image's solid: rigid or elastic (which, and why), the elastic solid's particles on the
//! scene's lattice, and its read-out after the run.
//!
//! - **Choice** ([`choose`]): `auto` compares the expected strain p/E with 1e-6
//!   ([`poresph_sph::solid::choice`]), p the pressure drop across the sample along the flow
//!   axis, G L (G the run's mean gradient, L the crop's length). Rigid: no solid array exists.
//! - **Particles** ([`elastic_setup`]): [`seed_solid`] on the scene's lattice (frame grains
//!   clamped behind their elastic skin, floating grains free, deep solid left out; the solid
//!   beyond the lateral symmetry planes stays fixed wall), one density for every grain.
//! - **Loads**: the body force stands for the mean pressure gradient G, which acts on every
//!   volume of the sample, so the solid gets the same force per unit volume (G/ρ_s per unit
//!   mass) besides the fluid's pressure and viscous traction. The solid is relaxed towards its
//!   static state by a mass-proportional damping γ = π c_p / L, twice the angular frequency
//!   of the slowest longitudinal mode a body of the sample's length could have, so every mode
//!   decays at least at the rate π c_p /(2L), far faster than the flow settles.

use super::scene::ImageScene;
use poresph_sph::scene::{seed_solid, PoreSpace, SeedError, SolidCounts};
use poresph_sph::solid::choice::{pore_pressure_scale, DEFAULT_STRAIN_TOLERANCE};
use poresph_sph::solid::{
    choose_model, ElasticMaterial, GrainReport, ModelChoice, ModelRequest, SolidConfig, SolidSetup, QUARTZ,
    QUARTZ_DENSITY,
};
use poresph_sph::{Simulation, WallParticles};
use serde::Serialize;

/// What the user says about the solid (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidParams {
    /// Rigid, elastic, or `auto` (default): rigid where the expected strain is below 1e-6.
    pub request: ModelRequest,
    /// Young's modulus and Poisson's ratio of the grains (default [`QUARTZ`]).
    pub material: ElasticMaterial,
    /// Grain density ρ_s (kg/m³; default 2650, quartz).
    pub density: f64,
}

impl Default for SolidParams {
    fn default() -> Self {
        SolidParams { request: ModelRequest::Auto, material: QUARTZ, density: QUARTZ_DENSITY }
    }
}

/// The model for a sample of length `length` (m) along the flow driven by a mean gradient
/// `gradient` (Pa/m): the pressure drop G L against E.
pub fn choose(params: &SolidParams, gradient: f64, length: f64) -> ModelChoice {
    let p = pore_pressure_scale(1.0, gradient, length);
    choose_model(params.request, &params.material, p, DEFAULT_STRAIN_TOLERANCE)
}

/// An elastic solid ready for [`Simulation::with_solid`]: the set-up, the fixed walls left
/// and the counts.
pub struct ElasticScene {
    /// Particles, material and solver parameters.
    pub setup: SolidSetup<3>,
    /// The fixed walls beyond the lateral symmetry planes.
    pub fixed_walls: Option<WallParticles<3>>,
    /// Grains, clamps, left-out nodes.
    pub counts: SolidCounts,
}

/// The elastic solid of `scene` for `params`, loaded by the mean gradient `gradient` (Pa/m)
/// along the scene's axis, damped for a sample of length `length` (m) (module docs).
pub fn elastic_setup(
    scene: &ImageScene,
    params: &SolidParams,
    gradient: f64,
    length: f64,
) -> Result<ElasticScene, SeedError> {
    let space = PoreSpace::new(scene.domain.clone(), &scene.mask).with_mirror_faces(scene.mirror);
    let rho = params.density;
    let seeded = seed_solid(&space, &scene.seeding, &|_| rho)?;
    let mut body = vec![0.0; 3];
    body[scene.axis.xyz_index()] = gradient / rho;
    let config = SolidConfig {
        dx: scene.spacing(),
        damping: std::f64::consts::PI * params.material.p_wave_speed(rho) / length,
        body_force: Some(body),
        ..SolidConfig::default()
    };
    let setup = SolidSetup { particles: seeded.particles, material: params.material, config };
    Ok(ElasticScene { setup, fixed_walls: seeded.fixed_walls, counts: seeded.counts })
}

/// The solid's side of an image run's report.
#[derive(Clone, Debug, Serialize)]
pub struct SolidRun {
    /// Rigid or elastic, why, and the strain estimate behind it.
    pub choice: ModelChoice,
    /// Grain Young's modulus E (Pa).
    pub youngs_modulus_pa: f64,
    /// Grain Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// Grain density ρ_s (kg/m³).
    pub density_kg_per_m3: f64,
    /// The elastic solid's numbers; `None` when rigid.
    pub elastic: Option<ElasticRun>,
}

/// What an elastic solid did in a run.
#[derive(Clone, Debug, Serialize)]
pub struct ElasticRun {
    /// Grains, clamps, left-out nodes.
    pub counts: SolidCounts,
    /// P-wave speed c_p (m/s).
    pub wave_speed_m_per_s: f64,
    /// Mass-proportional damping γ (1/s).
    pub damping_per_s: f64,
    /// Solid sub-steps in the last fluid step.
    pub substeps_per_fluid_step: u64,
    /// Solid sub-steps in the run.
    pub substeps: u64,
    /// Largest particle displacement |x − X| (m).
    pub max_displacement_m: f64,
    /// Volume-weighted mean of the grains' effective mean stress σ' = σ_m − p over the wetted
    /// grains (Pa, compression positive); `None` when no grain is wetted.
    pub mean_effective_stress_pa: Option<f64>,
    /// Per grain: displacement, fluid force, mean stress, pore pressure, effective stress.
    pub grains: Vec<GrainReport>,
}

impl SolidRun {
    /// The report of `choice` for `params`, with the elastic solid of `sim` when there is one.
    pub fn new(choice: ModelChoice, params: &SolidParams, counts: Option<SolidCounts>, sim: &Simulation<3>) -> Self {
        let elastic = sim.solid().zip(sim.grain_report()).zip(counts).map(|((s, grains), counts)| {
            let wetted: Vec<&GrainReport> = grains.iter().filter(|g| g.effective_stress_pa.is_some()).collect();
            let vol: f64 = wetted.iter().map(|g| g.volume_m3).sum();
            let sigma = wetted.iter().map(|g| g.volume_m3 * g.effective_stress_pa.unwrap_or(0.0)).sum::<f64>();
            ElasticRun {
                counts,
                wave_speed_m_per_s: s.wave_speed(),
                damping_per_s: s.config().damping,
                substeps_per_fluid_step: sim.solid_substeps_last_step().unwrap_or(0),
                substeps: s.substeps(),
                max_displacement_m: grains.iter().map(|g| g.max_displacement_m).fold(0.0, f64::max),
                mean_effective_stress_pa: (vol > 0.0).then(|| sigma / vol),
                grains,
            }
        });
        SolidRun {
            choice,
            youngs_modulus_pa: params.material.youngs_modulus,
            poisson_ratio: params.material.poisson_ratio,
            density_kg_per_m3: params.density,
            elastic,
        }
    }
}

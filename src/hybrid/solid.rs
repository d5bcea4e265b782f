//! The image's solid: rigid or elastic (which, and why), the elastic solid's particles on the
//! scene's lattice, and its read-out after the run.
//!
//! - **Choice** ([`choose`]): `auto` compares the expected strain p/E with 1e-6
//!   ([`poresph_sph::solid::choice`]), p the pressure drop across the sample along the flow
//!   axis, G L (G the run's mean gradient, L the crop's length). Rigid: no solid array exists.
//! - **Particles** ([`elastic_setup`]): [`seed_solid`] on the scene's lattice (frame grains
//!   clamped behind their elastic skin, floating grains free, deep solid left out; the solid
//!   beyond the lateral symmetry planes stays fixed wall), each particle with the density of
//!   its voxel where the scene has a per-voxel density (the CT calibration,
//!   [`crate::sph_io::grain_density`]), else one density for every grain.
//! - **Loads**: the body force stands for the mean pressure gradient G, which acts on every
//!   volume of the sample, so the solid gets the same force per unit volume (G/ρ_s per unit
//!   mass) besides the fluid's pressure and viscous traction. The solid is relaxed towards its
//!   static state by a mass-proportional damping γ = π c_p / L, twice the angular frequency
//!   of the slowest longitudinal mode a body of the sample's length could have, so every mode
//!   decays at least at the rate π c_p /(2L), far faster than the flow settles.

use super::deformation_k::PermeabilityChange;
use super::scene::ImageScene;
use poresph_network::grid::Grid;
use poresph_sph::scene::{seed_solid, PoreSpace, SeedError, SolidCounts};
use poresph_sph::solid::choice::{pore_pressure_scale, DEFAULT_STRAIN_TOLERANCE};
use poresph_sph::solid::{
    choose_model, ElasticMaterial, GrainReport, ModelChoice, ModelRequest, SolidConfig, SolidSetup, QUARTZ,
    QUARTZ_DENSITY,
};
use poresph_sph::{Simulation, WallParticles};
use serde::Serialize;
use std::sync::Arc;

/// What the user says about the solid (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct SolidParams {
    /// Rigid, elastic, or `auto` (default): rigid where the expected strain is below 1e-6.
    pub request: ModelRequest,
    /// Young's modulus and Poisson's ratio of the grains (default [`QUARTZ`]).
    pub material: ElasticMaterial,
    /// Grain density ρ_s (kg/m³; default 2650, quartz) where there is no `density_field`.
    pub density: f64,
    /// Density of every voxel of the crop (kg/m³, the crop's dims), from the CT intensity →
    /// density calibration; `None`: `density` everywhere.
    pub density_field: Option<Arc<Grid<f64>>>,
    /// With an elastic solid, measure the change of k with its deformation: two more fluid
    /// runs against the solid frozen ([`super::deformation_k`]). Default false.
    pub permeability_check: bool,
}

impl Default for SolidParams {
    fn default() -> Self {
        SolidParams {
            request: ModelRequest::Auto,
            material: QUARTZ,
            density: QUARTZ_DENSITY,
            density_field: None,
            permeability_check: false,
        }
    }
}

impl SolidParams {
    /// Smallest, volume-mean and largest grain density over the solid voxels of `pore`
    /// (`true` = pore) (kg/m³).
    pub fn density_range(&self, pore: &Grid<bool>) -> [f64; 3] {
        let Some(field) = &self.density_field else { return [self.density; 3] };
        let solid = field.as_slice().iter().zip(pore.as_slice()).filter(|(_, &p)| !p).map(|(r, _)| *r);
        let (mut lo, mut hi, mut sum, mut n) = (f64::INFINITY, 0.0f64, 0.0, 0usize);
        for r in solid {
            (lo, hi, sum, n) = (lo.min(r), hi.max(r), sum + r, n + 1);
        }
        if n == 0 {
            return [self.density; 3];
        }
        [lo, sum / n as f64, hi]
    }
}

/// Where the grain densities came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DensitySource {
    /// One density for every grain.
    Uniform,
    /// Per voxel, from the CT intensity → density calibration.
    CtCalibration,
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
    let seeded = match &params.density_field {
        Some(field) => seed_solid(&space, &scene.seeding, &|p| voxel_density(scene, field, p))?,
        None => seed_solid(&space, &scene.seeding, &|_| params.density)?,
    };
    let particles = seeded.particles;
    // The driving gradient acts per unit volume: a constant load G V on every particle
    // (whatever its density), not a body force per unit mass.
    let axis = scene.axis.xyz_index();
    let volume = scene.spacing().powi(3);
    let rho_min = particles.density.iter().copied().fold(f64::INFINITY, f64::min);
    let config = SolidConfig {
        dx: scene.spacing(),
        damping: std::f64::consts::PI * params.material.p_wave_speed(rho_min) / length,
        ..SolidConfig::default()
    };
    let mut per_particle = [0.0; 3];
    per_particle[axis] = gradient * volume;
    let load = vec![per_particle; particles.len()];
    let setup = SolidSetup { particles, material: params.material, config, load: Some(load) };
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
    /// Where the grain densities come from.
    pub density_source: DensitySource,
    /// Smallest, mean and largest grain density over the crop's solid voxels (kg/m³).
    pub density_kg_per_m3: [f64; 3],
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
    /// grains (Pa, compression positive), averaged over the run's second half
    /// ([`StressSamples`]); the static σ' only when the run is steady (before, the fluid's
    /// start-up transient moves the pore pressure and σ' with it); `None` when no grain is
    /// wetted.
    pub mean_effective_stress_pa: Option<f64>,
    /// Standard deviation of that mean over its samples (Pa): what the solid's and the fluid's
    /// oscillations about the static state leave in one sample.
    pub effective_stress_spread_pa: Option<f64>,
    /// Samples in the second half.
    pub effective_stress_samples: usize,
    /// Every sample of the run: (time (s), mean σ' (Pa)); the second half's mean is only the
    /// static σ' when these oscillate about it over several periods.
    pub effective_stress_series: Vec<[f64; 2]>,
    /// The change of k with the deformation against the solid frozen, with its resolution
    /// ([`super::deformation_k`]); `None` unless asked for.
    pub permeability_change: Option<PermeabilityChange>,
    /// Per grain at the end of the run: displacement, fluid force, mean stress, pore pressure,
    /// effective stress ([`poresph_sph::solid::grains`]).
    pub grains: Vec<GrainReport>,
}

/// Volume-weighted mean effective stress σ' over the grains that have one (Pa); `None` when
/// none has.
pub fn mean_effective_stress(grains: &[GrainReport]) -> Option<f64> {
    let with: Vec<(f64, f64)> = grains.iter().filter_map(|g| g.effective_stress_pa.map(|s| (g.volume_m3, s))).collect();
    let vol: f64 = with.iter().map(|(v, _)| v).sum();
    (vol > 0.0).then(|| with.iter().map(|(v, s)| v * s).sum::<f64>() / vol)
}

/// Samples of the grains' mean effective stress through a run: its static value is the mean
/// over the run's second half, not one instant of the oscillations the fluid's pressure waves
/// and the solid's own modes leave (the steady detector's windows are set by the fluid's
/// viscous time and may hold a single step on a small crop).
#[derive(Clone, Debug, Default)]
pub struct StressSamples {
    /// (time (s), mean σ' (Pa)).
    samples: Vec<(f64, f64)>,
}

impl StressSamples {
    /// Adds the mean σ' of `sim`'s grains now, if it has an elastic solid with wetted grains.
    pub fn add(&mut self, sim: &Simulation<3>) {
        if let Some(s) = sim.grain_report().as_deref().and_then(mean_effective_stress) {
            self.samples.push((sim.time(), s));
        }
    }

    /// Mean and standard deviation (Pa) of the samples taken in the second half of the time
    /// up to `end` (s), and their number; `None` without such samples.
    pub fn second_half(&self, end: f64) -> Option<(f64, f64, usize)> {
        let late: Vec<f64> = self.samples.iter().filter(|(t, _)| *t >= 0.5 * end).map(|(_, s)| *s).collect();
        let n = late.len();
        (n > 0).then(|| {
            let mean = late.iter().sum::<f64>() / n as f64;
            let var = late.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / n as f64;
            (mean, var.sqrt(), n)
        })
    }
}

impl SolidRun {
    /// The report of `choice` for `params` on `pore`, with the elastic solid of `sim` and the
    /// effective stress from `stress` and the change of k `permeability_change` when there are.
    pub fn new(
        choice: ModelChoice,
        params: &SolidParams,
        pore: &Grid<bool>,
        counts: Option<SolidCounts>,
        sim: &Simulation<3>,
        stress: &StressSamples,
        permeability_change: Option<PermeabilityChange>,
    ) -> Self {
        let samples = stress;
        let elastic = sim.solid().zip(sim.grain_report()).zip(counts).map(|((s, grains), counts)| {
            let stress = samples.second_half(sim.time());
            ElasticRun {
                counts,
                wave_speed_m_per_s: s.wave_speed(),
                damping_per_s: s.config().damping,
                substeps_per_fluid_step: sim.solid_substeps_last_step().unwrap_or(0),
                substeps: s.substeps(),
                max_displacement_m: grains.iter().map(|g| g.max_displacement_m).fold(0.0, f64::max),
                mean_effective_stress_pa: stress.map(|(m, _, _)| m),
                effective_stress_spread_pa: stress.map(|(_, s, _)| s),
                effective_stress_samples: stress.map_or(0, |(_, _, n)| n),
                effective_stress_series: samples.samples.iter().map(|&(t, s)| [t, s]).collect(),
                permeability_change,
                grains,
            }
        });
        SolidRun {
            choice,
            youngs_modulus_pa: params.material.youngs_modulus,
            poisson_ratio: params.material.poisson_ratio,
            density_source: match params.density_field {
                Some(_) => DensitySource::CtCalibration,
                None => DensitySource::Uniform,
            },
            density_kg_per_m3: params.density_range(pore),
            elastic,
        }
    }
}

/// The density of the voxel holding `p` (m, SPH axes x, y, z) in the scene's mirror-doubled box:
/// along the flow axis the second copy folds back onto the image.
fn voxel_density(scene: &ImageScene, field: &Grid<f64>, p: [f64; 3]) -> f64 {
    let d = field.dims();
    let n = [d.nx, d.ny, d.nz];
    let a = scene.axis.xyz_index();
    let c: [usize; 3] = std::array::from_fn(|k| {
        let extent = if k == a { 2 * n[k] } else { n[k] };
        let i = ((p[k] / scene.voxel_size_m).floor().max(0.0) as usize).min(extent - 1);
        if k == a && i >= n[k] {
            2 * n[k] - 1 - i
        } else {
            i
        }
    });
    *field.get(c[2], c[1], c[0])
}

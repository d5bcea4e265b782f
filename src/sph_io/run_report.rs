//! The report of one `poresph sph run`: the scene, its particles, the run (steps, time, steady
//! or not, cost) and the permeability against its reference, as one typed value that the CLI
//! serialises to JSON and prints as text, so both read the same fields.

use poresph_sph::scene::{Layout, RunOutcome, SceneSpec};
use poresph_sph::RunSummary;
use serde::Serialize;

/// One millidarcy in m², from the network crate's darcy so the two reports agree.
pub const M2_PER_MILLIDARCY: f64 = poresph_network::permeability::DARCY_M2 * 1e-3;

/// Summary of a scene run (SI units; the JSON keys are the field names).
#[derive(Clone, Debug, Serialize)]
pub struct RunReport {
    /// Where the scene came from (the file as given).
    pub scene: String,
    /// The scene's `name`.
    pub name: Option<String>,
    /// Spatial dimension.
    pub dimension: usize,
    /// Particles across the characteristic length.
    pub resolution: f64,
    /// Particle spacing Δx (m).
    pub spacing_m: f64,
    /// Particles, steps, steady or not, permeability and its reference (flat in the JSON).
    #[serde(flatten)]
    pub outcome: RunOutcome,
    /// Wall-clock time of the time loop, snapshots written during it included (s).
    pub wall_s: f64,
    /// Wall-clock time of seeding and solver set-up (s).
    pub setup_s: f64,
    /// Mean fluid velocity at the end (m/s), one entry per axis.
    pub mean_velocity_m_per_s: Vec<f64>,
    /// Superficial (Darcy) velocity at the end (m/s), one entry per axis.
    pub superficial_velocity_m_per_s: Option<Vec<f64>>,
    /// The permeability in millidarcy.
    #[serde(rename = "permeability_mD")]
    pub permeability_md: Option<f64>,
    /// Particle snapshots written.
    pub snapshots: usize,
    /// (fluid + wall particles) × steps / wall_s.
    pub particle_steps_per_s: f64,
    /// The solute stage after the flow (`--solute`); absent without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solute: Option<crate::sph_io::solute_run::SphSolute>,
}

/// Wall-clock cost of a run (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunTiming {
    /// Seeding and solver set-up (s).
    pub setup_s: f64,
    /// The time loop (s).
    pub wall_s: f64,
}

impl RunReport {
    /// The report of `spec` (read from `scene`) laid out as `layout` and run to `summary`.
    pub fn new<const D: usize>(
        scene: &str,
        spec: &SceneSpec,
        layout: &Layout<D>,
        summary: &RunSummary<D>,
        timing: RunTiming,
        snapshots: usize,
    ) -> Self {
        let outcome = RunOutcome::new(layout, summary);
        RunReport {
            scene: scene.to_string(),
            name: spec.name.clone(),
            dimension: D,
            resolution: spec.resolution,
            spacing_m: layout.seeding.spacing,
            wall_s: timing.wall_s,
            setup_s: timing.setup_s,
            mean_velocity_m_per_s: summary.mean_velocity.to_vec(),
            superficial_velocity_m_per_s: summary.superficial_velocity.map(|q| q.to_vec()),
            permeability_md: outcome.permeability_m2.map(|k| k / M2_PER_MILLIDARCY),
            snapshots,
            particle_steps_per_s: outcome.particle_steps_per(timing.wall_s),
            outcome,
            solute: None,
        }
    }
}

//! What a seed cost and saved: the steps and particle-steps of each stage of a run (the
//! ladder's coarse stage, the run itself) and, when asked, of the same run from rest.
//!
//! A seed pays when the stages it needs take fewer steps than the run from rest, counted in
//! particle-steps as well: the ladder's coarse stage at K/2 has about an eighth of the
//! particles, but its steps are not free.

use super::ladder::LadderFlux;
use super::run::{Permeability, Seed};
use serde::Serialize;

/// One stage's cost.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StageCost {
    /// Particles per voxel edge.
    pub per_voxel: usize,
    /// Its initial field.
    pub seed: Seed,
    /// Fluid + wall particles.
    pub particles: usize,
    /// Steps to steady (or to the step limit).
    pub steps: u64,
    /// particles × steps.
    pub particle_steps: f64,
    /// Whether the steady rule fired.
    pub steady: bool,
    /// The k its initial field carries (0 from rest).
    pub initial_permeability: Permeability,
    /// Its steady k.
    pub permeability: Permeability,
    /// Wall time of its time loop (s).
    pub wall_s: f64,
    /// Process CPU time of its time loop (s), where the platform reports it.
    pub cpu_s: Option<f64>,
}

/// The stages of a run and, when asked, the run from rest beside them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SeedCost {
    /// The ladder's coarse stage (`--seed ladder` only).
    pub coarse: Option<StageCost>,
    /// How the ladder set the fine seed's flux (`--seed ladder` only).
    pub ladder_flux: Option<LadderFlux>,
    /// The run itself (the ladder's fine stage).
    pub run: StageCost,
    /// The same run from rest (`--rest-baseline`).
    pub rest: Option<StageCost>,
    /// Steps from rest over the run's own steps.
    pub step_gain: Option<f64>,
    /// Particle-steps from rest over those of every stage of the seeded run (coarse included).
    pub particle_step_gain: Option<f64>,
    /// The run's k over the k from rest, − 1 (both stop within the steady tolerance).
    pub k_difference: Option<f64>,
}

impl SeedCost {
    /// The costs of `run`, after the ladder's `coarse` stage (with its `ladder_flux`), beside
    /// `rest` when it was run.
    pub fn new(
        coarse: Option<StageCost>,
        ladder_flux: Option<LadderFlux>,
        run: StageCost,
        rest: Option<StageCost>,
    ) -> Self {
        let spent = run.particle_steps + coarse.map_or(0.0, |c| c.particle_steps);
        SeedCost {
            coarse,
            ladder_flux,
            run,
            rest,
            step_gain: rest.map(|r| r.steps as f64 / run.steps.max(1) as f64),
            particle_step_gain: rest.map(|r| r.particle_steps / spent.max(1.0)),
            k_difference: rest.map(|r| run.permeability.m2 / r.permeability.m2 - 1.0),
        }
    }
}

//! What a run of a laid-out scene produced: particles, steps, steady or not, and the
//! permeability against the scene's reference. Both the bench report and the `sph run` report
//! carry it (serialised flat into theirs, so the JSON keys are these field names).

use super::layout::Layout;
use crate::sound_speed::Choice;
use crate::RunSummary;
use serde::Serialize;

/// The outcome of one run (SI units).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunOutcome {
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Wall particles.
    pub wall_particles: usize,
    /// Fraction of in-box lattice nodes seeded as fluid.
    pub lattice_porosity: f64,
    /// Time steps taken.
    pub steps: u64,
    /// Simulated time at the end (s).
    pub t_final_s: f64,
    /// Whether the steady-state rule fired (else a step or time limit ended the run).
    pub steady: bool,
    /// Sound speed used and the bound that set it (JSON `sound_speed` {`m_per_s`, `limit`}, as
    /// in `sph image`).
    pub sound_speed: Choice,
    /// Largest |ρ − ρ0|/ρ0 during the run.
    pub max_density_deviation: f64,
    /// SPH permeability k = μ q/(ρ0 f) along x (m²); `None` without a body force.
    pub permeability_m2: Option<f64>,
    /// Reference permeability (m²), where the geometry has one.
    pub reference_m2: Option<f64>,
    /// Where the reference comes from.
    pub reference_source: Option<&'static str>,
    /// k / k_ref − 1; `None` where either is undefined.
    pub rel_error: Option<f64>,
}

impl RunOutcome {
    /// The outcome of the scene laid out as `layout` and run to `summary`.
    pub fn new<const D: usize>(layout: &Layout<D>, summary: &RunSummary<D>) -> Self {
        let seeding = &layout.seeding;
        let reference = layout.reference;
        RunOutcome {
            fluid_particles: seeding.fluid.len(),
            wall_particles: seeding.walls.as_ref().map_or(0, Vec::len),
            lattice_porosity: seeding.porosity(),
            steps: summary.steps,
            t_final_s: summary.time,
            steady: summary.steady,
            sound_speed: summary.sound_speed,
            max_density_deviation: summary.max_density_deviation,
            permeability_m2: summary.permeability,
            reference_m2: reference.map(|r| r.permeability_m2),
            reference_source: reference.map(|r| r.source),
            rel_error: summary.permeability.zip(reference).map(|(k, r)| k / r.permeability_m2 - 1.0),
        }
    }

    /// Fluid + wall particles.
    pub fn particles(&self) -> usize {
        self.fluid_particles + self.wall_particles
    }

    /// Particles × steps per second of `seconds` (wall-clock or CPU).
    pub fn particle_steps_per(&self, seconds: f64) -> f64 {
        self.particles() as f64 * self.steps as f64 / seconds.max(1e-12)
    }
}

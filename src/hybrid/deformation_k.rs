//! The change of k with the elastic solid's deformation, measured by two fluid-only re-runs:
//! the same fluid start, driving and steps as the coupled run, against the solid frozen (every
//! particle held, so it is a fixed Adami wall exactly as the coupled run's solid particles are)
//! once at its reference positions and once at the positions the coupled run ended with.
//!
//! - Δk/k = k(deformed) / k(reference) − 1: the deformation's effect alone, both walls at rest;
//! - the coupled run's own k / k(reference) − 1 holds the same geometry change plus what the
//!   solid's motion during the run did to the flow;
//! - the uncertainty |k(coupled) − k(deformed)| / k(reference) is what the coupled run and the
//!   frozen one disagree by for one final geometry: the run's resolution for Δk/k. Below it,
//!   the change of k with deformation is not resolved by this run.
//!
//! On the mirror-periodic crop (`super::scene`) the sample and its mirror image are loaded by
//! the same drag in opposite senses relative to their geometry, so at linear order the
//! displacement field of one half is the mirror of minus the other's: k(S + u) = k(S − u), and
//! Δk/k is even in u, of order (u / w)² for a displacement u of walls a gap w apart.

use poresph_sph::solid::SolidSetup;
use poresph_sph::wall_surface::WallSurface;
use poresph_sph::{SimConfig, Simulation, SphError, StopRule, WallParticles};
use serde::Serialize;
use std::sync::Arc;

/// What the frozen re-runs need: the coupled run's inputs before its first step.
#[derive(Clone)]
pub struct FrozenRuns {
    /// The fluid's configuration (driving, sound speed, box).
    pub config: SimConfig,
    /// Fluid start positions (m).
    pub positions: Vec<[f64; 3]>,
    /// Fluid start velocities (m/s).
    pub velocities: Vec<[f64; 3]>,
    /// The fixed walls before the solid's particles.
    pub fixed_walls: Option<WallParticles<3>>,
    /// The elastic solid as the coupled run got it.
    pub setup: SolidSetup<3>,
    /// Morris's wall surface when the run uses it (it covers the fixed walls only).
    pub surface: Option<Arc<dyn WallSurface<3>>>,
}

/// The measured change of k with deformation (m², dimensionless ratios).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PermeabilityChange {
    /// k with the solid frozen at its reference positions (m²).
    pub reference_m2: f64,
    /// k with the solid frozen where the coupled run left it (m²).
    pub deformed_m2: f64,
    /// The coupled run's k (m²).
    pub coupled_m2: f64,
    /// k(deformed) / k(reference) − 1.
    pub dk_over_k: f64,
    /// k(coupled) / k(reference) − 1.
    pub coupled_dk_over_k: f64,
    /// |k(coupled) − k(deformed)| / k(reference): the resolution of `dk_over_k`.
    pub uncertainty: f64,
    /// Whether |dk_over_k| exceeds `uncertainty`.
    pub resolved: bool,
}

impl FrozenRuns {
    /// k of the fluid against the solid frozen at `positions` (m, one per solid particle), run
    /// by `stop` from the stored start.
    fn permeability(&self, positions: &[[f64; 3]], stop: StopRule) -> Result<f64, SphError> {
        let mut setup = self.setup.clone();
        let n = setup.particles.len();
        setup.particles.positions = positions.to_vec();
        setup.particles.velocities = None;
        setup.particles.clamped = vec![true; n];
        setup.load = None;
        let mut sim = Simulation::<3>::with_solid(
            self.config.clone(),
            self.positions.clone(),
            self.velocities.clone(),
            self.fixed_walls.clone(),
            setup,
        )?;
        if let Some(surface) = &self.surface {
            sim = sim.with_wall_surface(surface.clone());
        }
        let summary = sim.run(stop, |_| {})?;
        Ok(summary.permeability.unwrap_or(0.0))
    }

    /// The change of k from the coupled run's k `coupled` (m²) and its solid's final positions
    /// `deformed` (m), each frozen run stopped by `stop` (the coupled run's rule) (module docs).
    pub fn measure(&self, coupled: f64, deformed: &[[f64; 3]], stop: StopRule) -> Result<PermeabilityChange, SphError> {
        let reference = self.permeability(&self.setup.particles.positions, stop)?;
        let frozen = self.permeability(deformed, stop)?;
        let dk_over_k = frozen / reference - 1.0;
        let uncertainty = (coupled - frozen).abs() / reference;
        Ok(PermeabilityChange {
            reference_m2: reference,
            deformed_m2: frozen,
            coupled_m2: coupled,
            dk_over_k,
            coupled_dk_over_k: coupled / reference - 1.0,
            uncertainty,
            resolved: dk_over_k.abs() > uncertainty,
        })
    }
}

//! The elastic-solid stage of the fluid step: present only when a scene has an elastic solid
//! ([`Simulation::with_solid`]); a rigid scene has no [`SolidStage`] and pays nothing.
//!
//! The solid's particles are appended to the wall set (after any fixed walls), so the fluid
//! sees them as Adami walls whose surface velocity is the solid's velocity and whose
//! acceleration enters the wall pressure. Within one fluid step of length dt:
//! 1. kick: v_s ← v_s + dt/2 · F_fs/m_s, F_fs the fluid's force on the solid at the step's start;
//! 2. the solid's own dynamics (elasticity, body force) sub-cycled over dt ([`ElasticSolid::advance`]);
//! 3. its positions, predicted end-of-step velocities v_s + dt/2 · F_fs/m_s and mean
//!    accelerations copied into the walls; the fluid drifts and is evaluated against them;
//! 4. F_fs at the new state: the reaction of every fluid–wall pair term
//!    (`forces::wall_reactions`), so the exchange is pairwise;
//! 5. kick: v_s ← v_s + dt/2 · F_fs/m_s.
//!
//! The fluid receives dt/2·(a_old + a_new) from the solid and the solid the opposite
//! dt/2·(F_old + F_new), so fluid + solid momentum is conserved (to round-off, without damping
//! or clamps) whatever the number of sub-steps.

use super::Simulation;
use crate::config::SimConfig;
use crate::error::SphError;
use crate::forces::{wall_reactions, ForceParams};
use crate::particles::WallParticles;
use crate::solid::grains::{grain_report, FluidLoad, GrainReport};
use crate::solid::{ElasticSolid, SolidSetup};
use crate::space::norm2;

/// The elastic solid inside a fluid simulation.
pub(super) struct SolidStage<const D: usize> {
    pub solid: ElasticSolid<D>,
    /// Wall slot of solid particle 0 (fixed walls come first).
    pub first: usize,
    /// The fluid's force on each solid particle (N; N/m in 2-D) at the last evaluation.
    pub fluid_force: Vec<[f64; D]>,
    /// Solid positions at the last neighbour-list build.
    pub list_pos: Vec<[f64; D]>,
    /// Velocities at the start of the current step (for the mean acceleration).
    vel_start: Vec<[f64; D]>,
    /// Sub-steps of the last fluid step.
    pub last_substeps: u64,
}

impl<const D: usize> Simulation<D> {
    /// As [`Simulation::with_velocities`], with an elastic solid coupled to the fluid, built in
    /// the fluid's box (same periodic axes). The solid's particles become wall particles after
    /// `walls` (which stay fixed).
    ///
    /// Errors: those of [`Simulation::with_velocities`] and of [`ElasticSolid::new`]
    /// ([`SphError::Solid`]); from a step, [`crate::solid::SolidError::TooManySubsteps`] when the
    /// solid needs more sub-steps than its `max_substeps`.
    pub fn with_solid(
        config: SimConfig,
        fluid_positions: Vec<[f64; D]>,
        fluid_velocities: Vec<[f64; D]>,
        walls: Option<WallParticles<D>>,
        solid: SolidSetup<D>,
    ) -> Result<Self, SphError> {
        solid.particles.validate()?;
        let (mut positions, mut velocities, mut mirror) = match walls {
            Some(w) => {
                let n = w.positions.len();
                (w.positions, w.velocities.unwrap_or_else(|| vec![[0.0; D]; n]), w.mirror)
            }
            None => (Vec::new(), Vec::new(), None),
        };
        let first = positions.len();
        let n = solid.particles.len();
        positions.extend_from_slice(&solid.particles.positions);
        match &solid.particles.velocities {
            Some(v) => velocities.extend_from_slice(v),
            None => velocities.resize(first + n, [0.0; D]),
        }
        // Solid particles are never mirror particles.
        if let Some(m) = mirror.as_mut() {
            m.resize(first + n, 0);
        }
        let walls = WallParticles { positions, velocities: Some(velocities), mirror };
        let mut sim = Simulation::with_velocities(config, fluid_positions, fluid_velocities, Some(walls))?;
        let solid = solid.build(sim.space)?;
        if let Some(ws) = sim.walls.as_mut() {
            ws.walls.acc = Some(vec![[0.0; D]; ws.walls.pos.len()]);
            if let Some(v) = ws.walls.surface_vel.as_mut() {
                v[first..].copy_from_slice(solid.velocities());
            }
        }
        sim.solid = Some(SolidStage {
            vel_start: solid.velocities().to_vec(),
            solid,
            first,
            fluid_force: vec![[0.0; D]; n],
            list_pos: Vec::new(),
            last_substeps: 0,
        });
        // Lists again with the solid's wall cells, and the fluid's force on the solid.
        sim.list_pos.clear();
        sim.evaluate();
        Ok(sim)
    }

    /// Stages 1–3 of the module docs for a fluid step of `dt` (s).
    pub(super) fn solid_begin_step(&mut self, dt: f64) -> Result<(), SphError> {
        let (Some(st), Some(ws)) = (self.solid.as_mut(), self.walls.as_mut()) else {
            return Ok(());
        };
        let half = 0.5 * dt;
        st.vel_start.copy_from_slice(st.solid.velocities());
        st.solid.kick(&st.fluid_force, half);
        st.last_substeps = st.solid.advance(dt)?;
        let s = &st.solid;
        let surface = ws.walls.surface_vel.as_mut().expect("solid walls carry velocities");
        let acc = ws.walls.acc.as_mut().expect("solid walls carry accelerations");
        for i in 0..s.len() {
            let w = st.first + i;
            ws.walls.pos[w] = s.positions()[i];
            let (v, m) = (s.velocities()[i], s.masses()[i]);
            let held = s.held()[i];
            for k in 0..D {
                let kick = if held[k] { 0.0 } else { half * st.fluid_force[i][k] / m };
                surface[w][k] = v[k] + kick;
                acc[w][k] = (v[k] + kick - st.vel_start[i][k]) / dt;
            }
        }
        Ok(())
    }

    /// Stage 4: the fluid's force on the solid from the packed states of this evaluation.
    pub(super) fn solid_reactions(&mut self) {
        let Some(mut force) = self.solid.as_mut().map(|st| std::mem::take(&mut st.fluid_force)) else {
            return;
        };
        self.fluid_on_solid(&mut force, &self.forces);
        if let Some(st) = self.solid.as_mut() {
            st.fluid_force = force;
        }
    }

    /// The reactions of the fluid–solid pair terms with the constants `prm`
    /// ([`wall_reactions`]) into `out`, one per solid particle (N; N/m in 2-D).
    fn fluid_on_solid(&self, out: &mut [[f64; D]], prm: &ForceParams<D>) {
        if let (Some(st), Some(ws)) = (self.solid.as_ref(), self.walls.as_ref()) {
            wall_reactions(out, st.first, &self.fluid_pack, &ws.pack, &ws.nwf, &self.kernel, &self.space, prm);
        }
    }

    /// Stage 5 for a fluid step of `dt` (s).
    pub(super) fn solid_end_step(&mut self, dt: f64) {
        if let Some(st) = self.solid.as_mut() {
            st.solid.kick(&st.fluid_force, 0.5 * dt);
        }
    }

    /// True when some solid particle has moved at least `limit` (m) since the last list build.
    pub(super) fn solid_moved(&self, limit: f64) -> bool {
        self.solid.as_ref().is_some_and(|st| {
            st.list_pos.len() != st.solid.len()
                || st
                    .solid
                    .positions()
                    .iter()
                    .zip(&st.list_pos)
                    .any(|(x, x0)| norm2(&self.space.delta(x, x0)) >= limit * limit)
        })
    }

    /// At a list rebuild: the wall cells over the moved solid, and the solid's list positions.
    pub(super) fn solid_rebuild_cells(&mut self, radius: f64) {
        if let (Some(st), Some(ws)) = (self.solid.as_mut(), self.walls.as_mut()) {
            ws.cells.build(&ws.walls.pos, radius, &self.space);
            st.list_pos.clone_from(&st.solid.positions().to_vec());
        }
    }

    /// The coupled elastic solid; `None` for a rigid scene.
    pub fn solid(&self) -> Option<&ElasticSolid<D>> {
        self.solid.as_ref().map(|s| &s.solid)
    }

    /// The fluid's force on each solid particle at the last evaluation (N; N/m in 2-D).
    pub fn solid_fluid_forces(&self) -> Option<&[[f64; D]]> {
        self.solid.as_ref().map(|s| &s.fluid_force[..])
    }

    /// Solid sub-steps taken in the last fluid step.
    pub fn solid_substeps_last_step(&self) -> Option<u64> {
        self.solid.as_ref().map(|s| s.last_substeps)
    }

    /// Per-grain displacement, fluid force, mean stress, pore pressure and effective stress
    /// ([`crate::solid::grains`]); `None` for a rigid scene. Allocates, and evaluates the
    /// pressure part of the fluid–solid pair terms once (a read-out, not for every step).
    pub fn grain_report(&self) -> Option<Vec<GrainReport>> {
        let st = self.solid.as_ref()?;
        let ws = self.walls.as_ref()?;
        let range = st.first..st.first + st.solid.len();
        let wetted: Vec<bool> = range.clone().map(|w| !ws.nwf.of(w).is_empty()).collect();
        // The pressure part of the fluid's force: the same pair terms without viscosity.
        let mut pressure_force = vec![[0.0; D]; st.solid.len()];
        self.fluid_on_solid(&mut pressure_force, &ForceParams { mu: 0.0, ..self.forces });
        let load = FluidLoad {
            force: &st.fluid_force,
            pressure_force: &pressure_force,
            pressure: &ws.walls.p[range],
            wetted: &wetted,
        };
        Some(grain_report(&st.solid, Some(load)))
    }

    /// Total momentum of fluid and solid Σ m v (kg·m/s).
    pub fn total_momentum(&self) -> [f64; D] {
        let mut p = self.fluid_momentum();
        if let Some(s) = self.solid() {
            let ps = s.momentum();
            for k in 0..D {
                p[k] += ps[k];
            }
        }
        p
    }
}

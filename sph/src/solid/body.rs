//! An elastic SPH solid: its arrays, one evaluation (deformation → stress → forces), the
//! velocity-Verlet sub-step and the sub-cycled advance over a longer (fluid) step.
//!
//! Time stepping: kick–drift–kick like the fluid, v ← v + dt/2·a, x ← x + dt·v, evaluate,
//! v ← v + dt/2·a, with dt ≤ cfl·h/(c_p + |v|max) (c_p the P-wave speed; Monaghan's acoustic
//! limit with the solid's fastest wave). [`ElasticSolid::advance`] covers a longer step Δt in
//! n = ⌈Δt/dt⌉ equal sub-steps: the solid's step is far below a fluid step for any real mineral,
//! so the fluid is stepped once while the solid is sub-cycled (the multi-time-step scheme of
//! Zhang, Rezavand & Hu 2021, JCP 429). Clamped particles keep their reference position and zero
//! velocity; a particle held on some axes (a symmetry plane) keeps them on those axes. Loads (constant applied forces) and the body force enter every sub-step.

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use super::config::SolidConfig;
use super::deformation::deformation;
use super::error::SolidError;
use super::forces::ForceInput;
use super::material::{cauchy_stress, ElasticMaterial, Lame};
use super::particles::SolidParticles;
use super::reference::Reference;
use crate::kernel::Kernel;
use crate::problem::Requirement;
use crate::space::Space;

/// What an elastic solid is built from, before it knows its space: the particles, the material
/// and the solver parameters ([`crate::Simulation::with_solid`] builds it in the fluid's box).
#[derive(Clone, Debug, PartialEq)]
pub struct SolidSetup<const D: usize> {
    /// Reference positions by grain, densities, volumes, clamps.
    pub particles: SolidParticles<D>,
    /// E and ν.
    pub material: ElasticMaterial,
    /// Kernel, hourglass, time step, damping, body force, sub-step budget.
    pub config: SolidConfig,
    /// Constant applied forces, one per particle (N; N/m in 2-D; [`ElasticSolid::set_load`]);
    /// `None`: none.
    pub load: Option<Vec<[f64; D]>>,
}

impl<const D: usize> SolidSetup<D> {
    /// The solid in `space` ([`ElasticSolid::new`]) with its loads.
    pub fn build(self, space: Space<D>) -> Result<ElasticSolid<D>, SolidError> {
        let mut solid = ElasticSolid::new(self.particles, self.material, self.config, space)?;
        if let Some(load) = self.load {
            solid.set_load(load)?;
        }
        Ok(solid)
    }
}

/// An elastic solid in D = 2 or 3 dimensions (total-Lagrangian SPH, St Venant–Kirchhoff).
#[derive(Clone, Debug)]
pub struct ElasticSolid<const D: usize> {
    material: ElasticMaterial,
    lame: Lame,
    config: SolidConfig,
    kernel: Kernel,
    space: Space<D>,
    reference: Reference<D>,
    /// Reference positions X (m).
    x0: Vec<[f64; D]>,
    pos: Vec<[f64; D]>,
    vel: Vec<[f64; D]>,
    /// Acceleration from internal forces, loads, body force and damping (m/s²).
    acc: Vec<[f64; D]>,
    /// Constant applied forces (N; N/m in 2-D); `None`: none.
    load: Option<Vec<[f64; D]>>,
    mass: Vec<f64>,
    vol: Vec<f64>,
    grain: Vec<u32>,
    clamped: Vec<bool>,
    /// Axes held at the reference position with zero velocity: every axis of a clamped
    /// particle, the normal of a symmetry plane.
    held: Vec<[bool; D]>,
    def_grad: Vec<SMatrix<f64, D, D>>,
    pl: Vec<SMatrix<f64, D, D>>,
    /// Force buffer of the last evaluation (N).
    force: Vec<[f64; D]>,
    body: [f64; D],
    /// Fastest P-wave speed over the particles (m/s), at the smallest density.
    wave_speed: f64,
    time: f64,
    substeps: u64,
}

impl<const D: usize> ElasticSolid<D> {
    /// Builds the solid in `space` (periodic axes as the fluid's), computes the reference bonds
    /// and corrections once, and evaluates the (stress-free) initial state.
    ///
    /// Errors: a bad material, config or particle array (named), D ∉ {2, 3}, coincident
    /// particles, a grain too thin to define a deformation gradient
    /// ([`SolidError::ThinGrain`]).
    pub fn new(
        particles: SolidParticles<D>,
        material: ElasticMaterial,
        config: SolidConfig,
        space: Space<D>,
    ) -> Result<Self, SolidError> {
        material.validate()?;
        config.validate(D)?;
        particles.validate()?;
        let kernel = Kernel::new(config.kernel, config.h_over_dx * config.dx, D)?;
        let reference = Reference::build(&particles, &kernel, &space, config.bonds)?;
        let n = particles.len();
        let mass: Vec<f64> = particles.density.iter().zip(&particles.volume).map(|(r, v)| r * v).collect();
        let min_density = particles.density.iter().copied().fold(f64::INFINITY, f64::min);
        let mut body = [0.0; D];
        if let Some(g) = &config.body_force {
            body.copy_from_slice(g);
        }
        let held: Vec<[bool; D]> = particles
            .clamped
            .iter()
            .zip(&particles.held_axes)
            .map(|(&c, axes)| std::array::from_fn(|k| c || axes[k]))
            .collect();
        let mut pos = particles.positions.clone();
        for x in pos.iter_mut() {
            space.wrap(x);
        }
        let mut solid = ElasticSolid {
            lame: material.lame(),
            wave_speed: material.p_wave_speed(min_density),
            material,
            kernel,
            space,
            reference,
            x0: particles.positions,
            pos,
            vel: particles.velocities.unwrap_or_else(|| vec![[0.0; D]; n]),
            acc: vec![[0.0; D]; n],
            load: None,
            mass,
            vol: particles.volume,
            grain: particles.grain,
            clamped: particles.clamped,
            held,
            def_grad: vec![SMatrix::identity(); n],
            pl: vec![SMatrix::zeros(); n],
            force: vec![[0.0; D]; n],
            body,
            config,
            time: 0.0,
            substeps: 0,
        };
        for (v, held) in solid.vel.iter_mut().zip(&solid.held) {
            for k in 0..D {
                if held[k] {
                    v[k] = 0.0;
                }
            }
        }
        solid.evaluate()?;
        Ok(solid)
    }

    /// Sets constant applied forces, one per particle (N; N/m in 2-D), from the next
    /// evaluation on (e.g. a pressure on a surface, end loads).
    pub fn set_load(&mut self, load: Vec<[f64; D]>) -> Result<(), SolidError> {
        if load.len() != self.len() {
            return Err(SolidError::Lengths { what: "load", values: load.len(), particles: self.len() });
        }
        if let Some(particle) = load.iter().position(|f| f.iter().any(|a| !a.is_finite())) {
            let value = load[particle].to_vec();
            return Err(SolidError::BadValue { what: "load (N)", particle, value, must: Requirement::Finite });
        }
        self.load = Some(load);
        self.evaluate()
    }

    /// Deformation, stress and forces at the current positions; accelerations
    /// a = (f + load)/m + g − γ v (0 on held axes).
    fn evaluate(&mut self) -> Result<(), SolidError> {
        let image = self.space.min_image();
        if let Some((i, det)) =
            deformation(&self.reference, &self.pos, &image, self.lame, &mut self.def_grad, &mut self.pl)
        {
            return Err(SolidError::BlowUp { time: self.time, particle: i, what: "det F", value: det });
        }
        let input = ForceInput {
            reference: &self.reference,
            pos: &self.pos,
            vol: &self.vol,
            def_grad: &self.def_grad,
            pl: &self.pl,
            image,
            hourglass: 0.5 * self.config.hourglass * self.material.youngs_modulus,
        };
        input.all(&mut self.force);
        let (body, gamma, load) = (self.body, self.config.damping, self.load.as_deref());
        let (force, mass, vel, held) = (&self.force, &self.mass, &self.vel, &self.held);
        self.acc.par_iter_mut().enumerate().for_each(|(i, a)| {
            let l = load.map_or([0.0; D], |l| l[i]);
            for k in 0..D {
                a[k] = if held[i][k] { 0.0 } else { (force[i][k] + l[k]) / mass[i] + body[k] - gamma * vel[i][k] };
            }
        });
        Ok(())
    }

    /// Stable sub-step cfl·h/(c_p + |v|max) (s).
    pub fn stable_dt(&self) -> f64 {
        let vmax = self.vel.iter().map(|v| v.iter().map(|a| a * a).sum::<f64>()).fold(0.0, f64::max).sqrt();
        self.config.cfl * self.kernel.h() / (self.wave_speed + vmax)
    }

    /// Sub-steps [`ElasticSolid::advance`] would take over `dt` (s), or
    /// [`SolidError::TooManySubsteps`] beyond [`SolidConfig::max_substeps`].
    pub fn substeps_for(&self, dt: f64) -> Result<u64, SolidError> {
        let solid_dt = self.stable_dt();
        let needed = (dt / solid_dt).ceil().max(1.0);
        if needed > self.config.max_substeps as f64 {
            return Err(SolidError::TooManySubsteps {
                needed: needed.min(u64::MAX as f64) as u64,
                limit: self.config.max_substeps,
                solid_dt,
                fluid_dt: dt,
                wave_speed: self.wave_speed,
            });
        }
        Ok(needed as u64)
    }

    /// One kick–drift–kick sub-step of `dt` (s).
    pub fn substep(&mut self, dt: f64) -> Result<(), SolidError> {
        let half = 0.5 * dt;
        let space = self.space;
        // Held axes have a = 0 and v = 0, so they do not move.
        self.vel.par_iter_mut().zip(self.pos.par_iter_mut()).zip(self.acc.par_iter()).for_each(|((v, x), a)| {
            for k in 0..D {
                v[k] += half * a[k];
                x[k] += dt * v[k];
            }
            space.wrap(x);
        });
        self.time += dt;
        self.substeps += 1;
        self.evaluate()?;
        self.vel.par_iter_mut().zip(self.acc.par_iter()).for_each(|(v, a)| {
            for k in 0..D {
                v[k] += half * a[k];
            }
        });
        self.check_finite()
    }

    /// Advances `dt` (s) in ⌈dt / stable_dt⌉ equal sub-steps; returns their number. The
    /// sub-steps run on a rayon pool thread (see `Simulation::run_observed` for why: called
    /// from outside the pool, each of the few parallel loops of a sub-step would cost a
    /// wake-up round trip).
    pub fn advance(&mut self, dt: f64) -> Result<u64, SolidError> {
        let n = self.substeps_for(dt)?;
        let h = dt / n as f64;
        rayon::scope(|_| (0..n).try_for_each(|_| self.substep(h)))?;
        Ok(n)
    }

    /// Adds `dt`·f/m to the velocities on the free axes, f the given forces (N): the kicks by
    /// which the fluid's force enters (see `Simulation`'s step).
    pub fn kick(&mut self, forces: &[[f64; D]], dt: f64) {
        let (mass, held) = (&self.mass, &self.held);
        self.vel.par_iter_mut().zip(forces.par_iter()).enumerate().for_each(|(i, (v, f))| {
            for k in 0..D {
                if !held[i][k] {
                    v[k] += dt * f[k] / mass[i];
                }
            }
        });
    }

    fn check_finite(&self) -> Result<(), SolidError> {
        let bad = |v: &[[f64; D]]| v.iter().position(|x| x.iter().any(|a| !a.is_finite()));
        for (what, v) in [("position (m)", &self.pos), ("velocity (m/s)", &self.vel)] {
            if let Some(i) = bad(v) {
                let value = v[i].iter().copied().find(|a| !a.is_finite()).unwrap_or(f64::NAN);
                return Err(SolidError::BlowUp { time: self.time, particle: i, what, value });
            }
        }
        Ok(())
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    /// True without particles (never, once built).
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
    /// The material.
    pub fn material(&self) -> &ElasticMaterial {
        &self.material
    }
    /// The configuration.
    pub fn config(&self) -> &SolidConfig {
        &self.config
    }
    /// The solid's kernel.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }
    /// Fastest P-wave speed c_p = √((λ + 2μ)/ρ_min) (m/s).
    pub fn wave_speed(&self) -> f64 {
        self.wave_speed
    }
    /// Time advanced so far (s).
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Sub-steps taken so far.
    pub fn substeps(&self) -> u64 {
        self.substeps
    }
    /// Bonded (directed) pairs.
    pub fn bonds(&self) -> usize {
        self.reference.bonds.len()
    }
    /// Reference positions X (m), input order (the solid is never re-sorted).
    pub fn reference_positions(&self) -> &[[f64; D]] {
        &self.x0
    }
    /// Current positions x (m).
    pub fn positions(&self) -> &[[f64; D]] {
        &self.pos
    }
    /// Velocities (m/s).
    pub fn velocities(&self) -> &[[f64; D]] {
        &self.vel
    }
    /// Accelerations of the last evaluation (m/s²; internal, loads, body force, damping).
    pub fn accelerations(&self) -> &[[f64; D]] {
        &self.acc
    }
    /// Masses ρV (kg; kg/m in 2-D).
    pub fn masses(&self) -> &[f64] {
        &self.mass
    }
    /// Reference volumes V (m³; m² in 2-D).
    pub fn volumes(&self) -> &[f64] {
        &self.vol
    }
    /// Grain of each particle.
    pub fn grains(&self) -> &[u32] {
        &self.grain
    }
    /// Clamped flags.
    pub fn clamped(&self) -> &[bool] {
        &self.clamped
    }
    /// Held axes of each particle (every axis of a clamped one).
    pub fn held(&self) -> &[[bool; D]] {
        &self.held
    }
    /// Deformation gradients F of the last evaluation.
    pub fn deformation_gradients(&self) -> &[SMatrix<f64, D, D>] {
        &self.def_grad
    }
    /// Elastic + hourglass forces of the last evaluation (N; N/m in 2-D), loads excluded.
    pub fn internal_forces(&self) -> &[[f64; D]] {
        &self.force
    }

    /// The reference bonds and corrections.
    pub(crate) fn reference(&self) -> &Reference<D> {
        &self.reference
    }

    /// Displacement x − X (m) of particle i, minimum image on periodic axes.
    pub fn displacement(&self, i: usize) -> [f64; D] {
        self.space.delta(&self.pos[i], &self.x0[i])
    }

    /// Cauchy stress σ (Pa, tension positive) of particle i.
    pub fn cauchy_stress(&self, i: usize) -> SMatrix<f64, D, D> {
        let f = &self.def_grad[i];
        cauchy_stress(&self.lame.first_piola(f), f)
    }

    /// Strain energy U = Σ V Ψ(F) (J; J/m in 2-D) at the last evaluation.
    pub fn strain_energy(&self) -> f64 {
        self.def_grad.iter().zip(&self.vol).map(|(f, v)| v * self.lame.energy_density(&Lame::green_strain(f))).sum()
    }

    /// Kinetic energy ½ Σ m|v|² (J; J/m in 2-D).
    pub fn kinetic_energy(&self) -> f64 {
        self.vel.iter().zip(&self.mass).map(|(v, m)| 0.5 * m * v.iter().map(|a| a * a).sum::<f64>()).sum()
    }

    /// Momentum Σ m v (kg·m/s), in input order.
    pub fn momentum(&self) -> [f64; D] {
        let mut p = SVector::<f64, D>::zeros();
        for (v, m) in self.vel.iter().zip(&self.mass) {
            p += SVector::<f64, D>::from(*v) * *m;
        }
        p.into()
    }

    /// Mutable positions for the tests of the force/energy consistency (no re-evaluation).
    #[cfg(test)]
    pub(crate) fn positions_mut(&mut self) -> &mut [[f64; D]] {
        &mut self.pos
    }

    /// Re-evaluates at the current positions (tests).
    #[cfg(test)]
    pub(crate) fn reevaluate(&mut self) -> Result<(), SolidError> {
        self.evaluate()
    }
}

//! The solid particles a scene hands over: reference positions grouped by grain, with a density
//! and a volume per particle and the particles held by the frame.
//!
//! An image scene builds this from the labelled solid: one grain id per connected solid region
//! (`pores`), densities from the CT intensity → density calibration, `clamped` for solid that
//! is part of the frame (far from any pore, or connected to the box faces). Grains with no
//! clamped particle are free bodies: nothing holds them but the fluid.

use super::error::SolidError;
use crate::problem::Requirement;

/// Solid particles in their reference (stress-free) configuration.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolidParticles<const D: usize> {
    /// Reference positions X (m); the solid starts here, unstressed.
    pub positions: Vec<[f64; D]>,
    /// Initial velocities (m/s); `None`: at rest.
    pub velocities: Option<Vec<[f64; D]>>,
    /// Reference density ρ of each particle (kg/m³); mass m = ρ V.
    pub density: Vec<f64>,
    /// Reference volume V of each particle (m³; m² in 2-D): Δx^D on a lattice.
    pub volume: Vec<f64>,
    /// Grain of each particle. Particles of different grains are not bonded (no contact model:
    /// grains interact only through the fluid), unless the solid is built with
    /// [`super::Bonds::Continuum`].
    pub grain: Vec<u32>,
    /// Particles held at their reference position with zero velocity (the frame, a clamp).
    pub clamped: Vec<bool>,
    /// Axes along which a particle's displacement and velocity are held at 0 while the others
    /// stay free: a particle on a symmetry plane keeps only its displacement normal to the
    /// plane (it slips along it). All `false` for a free particle; a clamped particle is held
    /// on every axis whatever this says.
    pub held_axes: Vec<[bool; D]>,
}

impl<const D: usize> SolidParticles<D> {
    /// One grain of uniform density on a lattice of spacing `dx` (volume Δx^D each), at rest,
    /// nothing clamped.
    pub fn uniform(positions: Vec<[f64; D]>, dx: f64, density: f64) -> Self {
        let n = positions.len();
        SolidParticles {
            positions,
            velocities: None,
            density: vec![density; n],
            volume: vec![dx.powi(D as i32); n],
            grain: vec![0; n],
            clamped: vec![false; n],
            held_axes: vec![[false; D]; n],
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True without particles.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Checks lengths, finiteness and positivity; names the first bad particle.
    pub fn validate(&self) -> Result<(), SolidError> {
        let n = self.len();
        if n == 0 {
            return Err(SolidError::NoParticles);
        }
        let lens = [
            ("density", self.density.len()),
            ("volume", self.volume.len()),
            ("grain", self.grain.len()),
            ("clamped", self.clamped.len()),
            ("held_axes", self.held_axes.len()),
            ("velocities", self.velocities.as_ref().map_or(n, Vec::len)),
        ];
        if let Some(&(what, values)) = lens.iter().find(|(_, l)| *l != n) {
            return Err(SolidError::Lengths { what, values, particles: n });
        }
        let vectors = [("position (m)", Some(&self.positions)), ("velocity (m/s)", self.velocities.as_ref())];
        for (what, v) in vectors.into_iter().filter_map(|(w, v)| Some((w, v?))) {
            if let Some(particle) = v.iter().position(|x| x.iter().any(|a| !a.is_finite())) {
                let value = v[particle].to_vec();
                return Err(SolidError::BadValue { what, particle, value, must: Requirement::Finite });
            }
        }
        for (what, v) in [("density (kg/m³)", &self.density), ("volume (m³)", &self.volume)] {
            if let Some(particle) = v.iter().position(|&x| !Requirement::Positive.holds(x)) {
                let value = vec![v[particle]];
                return Err(SolidError::BadValue { what, particle, value, must: Requirement::Positive });
            }
        }
        Ok(())
    }
}

//! Particle sets in structure-of-arrays form: the fluid (moving) and the walls (fixed).
//!
//! Indices are permuted by the Morton re-sort; `id` maps the current slot back to the caller's
//! input order. Arrays a scene does not need (walls, transport-velocity shift) are not
//! allocated.

/// Wall (boundary) particles as given by the caller: fixed positions on the same lattice
/// spacing Δx as the fluid, enough layers to fill the kernel support behind the wall
/// (⌈support/Δx⌉ layers), and optionally the velocity of the wall surface at each particle.
///
/// Wall particles are never advected; a velocity here is the no-slip velocity of the wall
/// (Adami 2012 eq. 22), which is exact for walls sliding in their own plane (Couette plates,
/// a cylinder spinning about its axis). Wall normals are not needed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WallParticles<const D: usize> {
    /// Positions (m).
    pub positions: Vec<[f64; D]>,
    /// Wall surface velocity at each particle (m/s); `None`: walls at rest.
    pub velocities: Option<Vec<[f64; D]>>,
    /// Mirror particles: per particle, the bit mask of the axes across whose symmetry plane it
    /// stands for the reflected fluid (bit k: axis k; 0: a solid wall particle). `None`: every
    /// particle is solid wall. A mirror particle takes the reflected extrapolated velocity (free
    /// slip, no flow through the plane) instead of the no-slip one; see [`crate::walls`].
    pub mirror: Option<Vec<u8>>,
}

/// Fluid particle arrays.
#[derive(Clone, Debug, Default)]
pub(crate) struct Fluid<const D: usize> {
    pub pos: Vec<[f64; D]>,
    pub vel: Vec<[f64; D]>,
    /// Velocity estimate at the force evaluation time (kick–drift–kick predictor).
    pub vel_eval: Vec<[f64; D]>,
    pub acc: Vec<[f64; D]>,
    pub rho: Vec<f64>,
    pub p: Vec<f64>,
    /// Input-order index of the particle in each slot.
    pub id: Vec<u32>,
    /// Transport-velocity shifting acceleration a_b (Adami 2013); only when enabled.
    pub shift: Option<Vec<[f64; D]>>,
}

fn permute<T: Copy>(v: &mut Vec<T>, order: &[u32], scratch: &mut Vec<T>) {
    scratch.clear();
    scratch.extend(order.iter().map(|&o| v[o as usize]));
    std::mem::swap(v, scratch);
}

impl<const D: usize> Fluid<D> {
    pub fn new(pos: Vec<[f64; D]>, vel: Vec<[f64; D]>, rho0: f64, shift: bool) -> Self {
        let n = pos.len();
        Fluid {
            pos,
            vel_eval: vel.clone(),
            vel,
            acc: vec![[0.0; D]; n],
            rho: vec![rho0; n],
            p: vec![0.0; n],
            id: (0..n as u32).collect(),
            shift: shift.then(|| vec![[0.0; D]; n]),
        }
    }

    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Reorders every array: slot k receives the particle from slot `order[k]`.
    pub fn permute(&mut self, order: &[u32]) {
        let mut sv: Vec<[f64; D]> = Vec::with_capacity(self.len());
        let mut ss: Vec<f64> = Vec::with_capacity(self.len());
        let mut si: Vec<u32> = Vec::with_capacity(self.len());
        permute(&mut self.pos, order, &mut sv);
        permute(&mut self.vel, order, &mut sv);
        permute(&mut self.vel_eval, order, &mut sv);
        permute(&mut self.acc, order, &mut sv);
        if let Some(s) = self.shift.as_mut() {
            permute(s, order, &mut sv);
        }
        permute(&mut self.rho, order, &mut ss);
        permute(&mut self.p, order, &mut ss);
        permute(&mut self.id, order, &mut si);
    }
}

/// Wall particle arrays plus their derived (Adami-extrapolated) fields.
#[derive(Clone, Debug)]
pub(crate) struct Walls<const D: usize> {
    pub pos: Vec<[f64; D]>,
    /// Wall surface velocity; `None`: at rest.
    pub surface_vel: Option<Vec<[f64; D]>>,
    /// Mirror axes per particle (see [`WallParticles::mirror`]); `None`: all solid.
    pub mirror: Option<Vec<u8>>,
    /// With `mirror`: per particle the fluid slot it mirrors (`u32::MAX` for solid particles or
    /// none found), found at every neighbour-list build.
    pub partner: Option<Vec<u32>>,
    /// Wall acceleration a_w in the Adami pressure (m/s²); `None`: fixed walls (a_w = 0). Set
    /// for the particles of an elastic solid.
    pub acc: Option<Vec<[f64; D]>>,
    /// Extrapolated velocity used in the viscous term: 2·u_wall − ũ (Adami 2012 eq. 23).
    pub vel: Vec<[f64; D]>,
    pub rho: Vec<f64>,
    pub p: Vec<f64>,
}

impl<const D: usize> Walls<D> {
    pub fn new(w: WallParticles<D>, rho0: f64) -> Self {
        let n = w.positions.len();
        Walls {
            pos: w.positions,
            surface_vel: w.velocities,
            mirror: w.mirror,
            partner: None,
            acc: None,
            vel: vec![[0.0; D]; n],
            rho: vec![rho0; n],
            p: vec![0.0; n],
        }
    }
}

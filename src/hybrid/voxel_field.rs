//! The particles' flow brought onto the image's voxels, time-averaged, in the units of
//! [`poresph_network::direct_check`] (per unit driving: mean pressure gradient 1 and μ = 1, so
//! velocities in voxel² and pressures in voxel): the pores' mean pressures of the
//! throat-by-throat check (its flows come from the particles themselves,
//! [`super::particle_flux`]) and the field `--vtk` writes.
//!
//! Per voxel of one copy of the image: the superficial velocity Σ V_i v_i / h³ over the
//! particles in the voxel (V_i = Δx³ ρ0/ρ_i), and the mean driving pressure
//! P = p − G x (G = ρ0 f the mean gradient the body force stands for, x along the flow axis).
//! The mirrored copy is folded back: flow-axis velocity as it is, lateral components reversed,
//! and P(x) = 2 P_L − P(2L − x) with P_L the mean P on the mirror plane x = L (the pressure is
//! uniform there, [`super::scene`]). Pressures are reported relative to P_L, so the outlet face
//! is at 0 and the inlet face at n (the image length in voxels), as the network's faces.

use poresph_network::grid::{Axis, Dims};

/// Running sums of particle samples per voxel.
#[derive(Clone, Debug)]
pub struct VoxelSampler {
    dims: Dims,
    axis: Axis,
    /// Voxel edge (m).
    h: f64,
    /// Reference particle volume Δx³ (m³).
    vol0: f64,
    rho0: f64,
    /// G = ρ0 f (Pa/m).
    gradient: f64,
    /// Per voxel: Σ V v (3 components) over samples (m⁴/s).
    flux: Vec<[f64; 3]>,
    /// Per voxel: Σ P and count, first copy.
    first: Vec<(f64, u32)>,
    /// Per voxel: Σ P(x') and count, mirrored copy (unfolded values).
    second: Vec<(f64, u32)>,
    /// Σ P and count of particles within half a spacing of the mirror plane x = L.
    plane: (f64, u64),
    samples: u32,
}

impl VoxelSampler {
    /// Sums for an image of shape `dims` (one copy), flow along `axis`, voxel edge `h` (m),
    /// particle spacing `dx` (m), fluid density ρ0 and driving gradient G (Pa/m).
    pub fn new(dims: Dims, axis: Axis, h: f64, dx: f64, rho0: f64, gradient: f64) -> Self {
        VoxelSampler {
            dims,
            axis,
            h,
            vol0: dx * dx * dx,
            rho0,
            gradient,
            flux: vec![[0.0; 3]; dims.len()],
            first: vec![(0.0, 0); dims.len()],
            second: vec![(0.0, 0); dims.len()],
            plane: (0.0, 0),
            samples: 0,
        }
    }

    /// Forgets every sample.
    pub fn clear(&mut self) {
        self.flux.iter_mut().for_each(|f| *f = [0.0; 3]);
        self.first.iter_mut().for_each(|f| *f = (0.0, 0));
        self.second.iter_mut().for_each(|f| *f = (0.0, 0));
        self.plane = (0.0, 0);
        self.samples = 0;
    }

    /// Samples taken since the last [`VoxelSampler::clear`].
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Adds one sample of the particles' positions (m), velocities (m/s), densities (kg/m³)
    /// and pressures (Pa).
    pub fn add(&mut self, pos: &[[f64; 3]], vel: &[[f64; 3]], rho: &[f64], p: &[f64]) {
        let a = self.axis.xyz_index();
        let n = self.dims.extent(self.axis);
        let len = n as f64 * self.h;
        let dx = self.vol0.cbrt();
        let ext = [self.dims.nx, self.dims.ny, self.dims.nz];
        for i in 0..pos.len() {
            let drive = p[i] - self.gradient * pos[i][a];
            if (pos[i][a] - len).abs() < 0.5 * dx {
                self.plane.0 += drive;
                self.plane.1 += 1;
            }
            let (x, u, folded) = fold(pos[i], vel[i], a, len);
            let c: [usize; 3] = std::array::from_fn(|d| ((x[d] / self.h).floor().max(0.0) as usize).min(ext[d] - 1));
            let v = self.dims.index(c[2], c[1], c[0]);
            let vol = self.vol0 * self.rho0 / rho[i];
            for (f, u) in self.flux[v].iter_mut().zip(u) {
                *f += vol * u;
            }
            let slot = if folded { &mut self.second[v] } else { &mut self.first[v] };
            slot.0 += drive;
            slot.1 += 1;
        }
        self.samples += 1;
    }

    /// The averaged field per unit driving for viscosity `mu` (Pa·s): velocity (voxel²) and
    /// pressure (voxel) per voxel, C order. None before any sample or without a plane sample.
    pub fn field(&self, mu: f64) -> Option<(Vec<[f32; 3]>, Vec<f32>)> {
        if self.samples == 0 || self.plane.1 == 0 {
            return None;
        }
        let p_l = self.plane.0 / self.plane.1 as f64;
        let h3 = self.h * self.h * self.h;
        // Both copies fall into each voxel: superficial velocity u = Σ V v / (2 h³ samples); per
        // unit driving u μ / (G h²).
        let vscale = mu / (self.gradient * self.h * self.h) / (2.0 * h3 * self.samples as f64);
        let velocity = self.flux.iter().map(|f| f.map(|c| (c * vscale) as f32)).collect();
        let pressure = self
            .first
            .iter()
            .zip(&self.second)
            .map(|(&(s1, n1), &(s2, n2))| {
                let n = n1 + n2;
                if n == 0 {
                    return 0.0;
                }
                let sum = s1 + 2.0 * p_l * n2 as f64 - s2;
                ((sum / n as f64 - p_l) / (self.gradient * self.h)) as f32
            })
            .collect();
        Some((velocity, pressure))
    }
}

/// A particle at `x` (m) moving at `v` (m/s) in the doubled period [0, 2L) along axis `a`
/// (index x, y, z), as seen in the first copy of the image (`len` = L, m): in the mirrored copy
/// the position is reflected, x' → 2L − x', and the lateral velocity reversed (module docs). The
/// flag says whether it was in the mirrored copy.
pub(super) fn fold(x: [f64; 3], v: [f64; 3], a: usize, len: f64) -> ([f64; 3], [f64; 3], bool) {
    if x[a] < len {
        return (x, v, false);
    }
    let (mut xf, mut vf) = (x, v);
    xf[a] = 2.0 * len - x[a];
    for (d, c) in vf.iter_mut().enumerate() {
        if d != a {
            *c = -*c;
        }
    }
    (xf, vf, true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_the_mirror_copy_and_scales_to_unit_driving() {
        // One row of 2 voxels along x (h = 1), mirrored to 4; particles at the voxel centres
        // and on the mirror plane, uniform velocity (1, 0.5, 0), P = p − G x linear.
        let dims = Dims::new(1, 1, 2).unwrap();
        let (g, mu) = (2.0, 1.0);
        let mut s = VoxelSampler::new(dims, Axis::X, 1.0, 1.0, 1.0, g);
        let xs = [0.5, 1.5, 2.5, 3.5, 2.0];
        let pos: Vec<[f64; 3]> = xs.iter().map(|&x| [x, 0.5, 0.5]).collect();
        // Lateral velocity reverses in the mirror copy. A straight channel has a uniform p and
        // the linear drop P(x) = G (L − x), continued as P(x') = −G (x' − L) in the copy.
        let vel: Vec<[f64; 3]> = xs.iter().map(|&x| [1.0, if x < 2.0 { 0.5 } else { -0.5 }, 0.0]).collect();
        let p = vec![g * 2.0; 5];
        s.add(&pos, &vel, &[1.0; 5], &p);
        let (v, pr) = s.field(mu).unwrap();
        // Each voxel holds one particle of volume 1 per copy (the plane particle counts in the
        // second voxel too): superficial u = 1, per unit driving u μ / G = 0.5 (the plane
        // particle adds half a particle's worth in voxel 1).
        assert_eq!(v[0], [0.5, 0.25, 0.0]);
        assert_eq!(v[1], [0.75, 0.375, 0.0]);
        // Per unit driving the first voxel centre is 1.5 voxels from the outlet plane.
        assert!((pr[0] - 1.5).abs() < 1e-6, "{pr:?}");
    }
}

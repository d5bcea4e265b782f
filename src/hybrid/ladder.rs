//! The K → 2K ladder seed: a run at K particles per voxel edge seeded from the steady particle
//! field of a coarse stage at ⌊K/2⌋ ([`super::run::run_image`] runs the coarse stage first).
//!
//! Shape. The coarse stage's final particle velocities are brought onto its own lattice (cell
//! edge h/K_c, one copy of the image: a particle in the mirrored copy is folded back with its
//! lateral velocity reversed, as [`super::voxel_field`] folds it), one mean per cell; at creeping
//! flow the particles drift a small part of a cell over the run, so each cell holds its own
//! lattice particles. The fine particles sample this field by trilinear interpolation between
//! the coarse cell centres with no slip on solid faces ([`super::cell_velocity`]): the coarse
//! field's profile across every channel, which is SPH's own flow at half the resolution
//! rather than a model of it (the network seed's voxel-Darcy field is tens of per cent off on
//! rock). A cell the coarse particles left empty starts at rest.
//!
//! Magnitude. A transient decays at the slowest viscous rate whatever the seed, so the steps
//! to steady grow with the logarithm of the seed's distance from the fine steady field, and
//! the coarse stage's flux is itself off: at K_c a throat one voxel wide has K_c particles
//! across and conducts too much. The fine seed's flux is therefore the coarse run's k times
//! the ratio of the lattice-Darcy conductances of the image at the two spacings
//! ([`super::initial_field::FaceFluxes::lattice_conductance_m3`]). That model places the no-slip
//! wall on the voxel faces and resolves a channel n cells across with n nodes, as the particle
//! lattice does, and overestimates a slot n cells across by 2/n² (one cell across: 3×
//! Poiseuille's mean, [`super::initial_field`]'s test), so its change from K_c to K stands for the change of
//! the particle run's resolution error in the narrow throats; the report states the target k
//! so the prediction can be checked against the fine run's own k.

use super::cell_velocity::CellVelocities;
use super::initial_field::{FaceFluxes, FieldError};
use super::scene::ImageScene;
use super::voxel_field::fold;
use poresph_network::grid::{Axis, Grid};
use serde::Serialize;

/// How the ladder set the fine seed's flux.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LadderFlux {
    /// Particles per voxel edge of the coarse stage.
    pub coarse_per_voxel: usize,
    /// The coarse stage's permeability (m²).
    pub coarse_m2: f64,
    /// Lattice-Darcy conductance at the fine spacing over that at the coarse spacing.
    pub lattice_ratio: f64,
    /// The k the fine seed carries: `coarse_m2 × lattice_ratio` (m²).
    pub target_m2: f64,
}

/// The coarse stage's steady particle field on its lattice.
pub struct CoarseField {
    /// The coarse lattice's fluid cells (one copy of the image).
    lattice: Grid<bool>,
    /// Its centre velocities.
    cells: CellVelocities,
    /// Particles per voxel edge K_c.
    per_voxel: usize,
    /// Cell edge h / K_c (m).
    spacing: f64,
}

impl CoarseField {
    /// The mean velocity (m/s) of the particles at `positions` (m) moving at `velocities` (m/s)
    /// in each cell of the lattice of `per_voxel` cells per voxel edge over `fluid` (one copy of
    /// the image, voxel edge `h` m), flow along `axis`.
    pub fn new(
        fluid: &Grid<bool>,
        h: f64,
        axis: Axis,
        per_voxel: usize,
        positions: &[[f64; 3]],
        velocities: &[[f64; 3]],
    ) -> Result<Self, FieldError> {
        let lattice = fluid.refined(per_voxel).ok_or(FieldError::Memory { cells: fluid.dims().len(), k: per_voxel })?;
        let dims = lattice.dims();
        let spacing = h / per_voxel as f64;
        let a = axis.xyz_index();
        let len = dims.extent(axis) as f64 * spacing;
        let ext = [dims.nx, dims.ny, dims.nz];
        let mut sum = vec![([0.0; 3], 0u32); dims.len()];
        for (&p, &v) in positions.iter().zip(velocities) {
            let (x, u, _) = fold(p, v, a, len);
            let c: [usize; 3] = std::array::from_fn(|d| ((x[d] / spacing).floor().max(0.0) as usize).min(ext[d] - 1));
            let cell = &mut sum[dims.index(c[2], c[1], c[0])];
            for (s, u) in cell.0.iter_mut().zip(u) {
                *s += u;
            }
            cell.1 += 1;
        }
        let centre = sum.iter().map(|&(s, n)| if n == 0 { [0.0; 3] } else { s.map(|c| c / n as f64) }).collect();
        let cells = CellVelocities::new(dims, axis, spacing, centre);
        Ok(CoarseField { lattice, cells, per_voxel, spacing })
    }

    /// The fine run's initial velocities (m/s) at the fluid particles of `scene`, before the
    /// flux scaling, and the flux the ladder sets for them from the coarse run's k (m²).
    pub fn seed(&self, scene: &ImageScene, coarse_m2: f64) -> Result<(Vec<[f64; 3]>, LadderFlux), FieldError> {
        let v = scene.seeding.fluid.iter().map(|&p| self.cells.velocity(&self.lattice, p)).collect();
        let k = scene.per_voxel;
        let fine = scene.fluid.refined(k).ok_or(FieldError::Memory { cells: scene.fluid.dims().len(), k })?;
        // The conductances do not depend on the flow rate asked for; 1 m³/s is as good as any.
        let g_fine = FaceFluxes::new(&fine, scene.axis, scene.spacing(), 1.0)?.lattice_conductance_m3();
        let g_coarse = FaceFluxes::new(&self.lattice, scene.axis, self.spacing, 1.0)?.lattice_conductance_m3();
        let lattice_ratio = g_fine / g_coarse;
        let flux = LadderFlux {
            coarse_per_voxel: self.per_voxel,
            coarse_m2,
            lattice_ratio,
            target_m2: coarse_m2 * lattice_ratio,
        };
        Ok((v, flux))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use poresph_network::grid::Dims;

    #[test]
    fn bins_both_copies_onto_the_coarse_lattice() {
        // One voxel row of 2 along x, K_c = 1 (cells = voxels, h = 1), mirrored to 4 along x.
        let fluid = Grid::from_fn(Dims::new(1, 1, 2).unwrap(), |_, _, _| true);
        let pos = [[0.5, 0.5, 0.5], [1.5, 0.5, 0.5], [2.5, 0.5, 0.5], [3.5, 0.5, 0.5]];
        // The mirrored copy's lateral velocity is reversed: folded, it agrees with the first.
        let vel = [[1.0, 0.2, 0.0], [3.0, 0.0, 0.0], [3.0, 0.0, 0.0], [2.0, -0.4, 0.0]];
        let f = CoarseField::new(&fluid, 1.0, Axis::X, 1, &pos, &vel).unwrap();
        // Cell 0 holds the particles at 0.5 and 3.5 (folded to 0.5): mean (1.5, 0.3, 0).
        let at = f.cells.velocity(&f.lattice, [0.5, 0.5, 0.5]);
        assert!((at[0] - 1.5).abs() < 1e-12 && (at[1] - 0.3).abs() < 1e-12, "{at:?}");
        assert_eq!(f.cells.velocity(&f.lattice, [1.5, 0.5, 0.5]), [3.0, 0.0, 0.0]);
    }
}

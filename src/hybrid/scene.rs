//! The particle scene of an image for flow along one axis, with the boundary conditions every
//! model of `poresph compare` shares.
//!
//! Boundary conditions:
//! - **flow axis: mirror-periodic.** The fluid image is followed by its mirror image along the
//!   flow axis and the doubled box is periodic. By the reversibility of Stokes flow, the plane
//!   between an image and its mirror carries a uniform pressure and purely normal flow, so one
//!   copy sees exactly what the pore network and `poresph lbm --inlet mirror` assume: isobaric
//!   inlet and outlet faces. The body force f along the axis stands for a mean pressure
//!   gradient ρ0 f.
//! - **lateral faces: symmetry planes** (free slip, no flow through them), as the network's
//!   no-flux faces and the lattice Boltzmann solve's `--lateral mirror`: the seeding continues the
//!   lattice beyond them, and a node there is a wall particle where its reflection is solid and a
//!   mirror particle (reflected velocity) where it is fluid.
//!
//! Particles sit on a K × K × K sub-lattice of every voxel (spacing Δx = h / K at voxel edge h);
//! wall particles fill the solid voxels within the kernel support of a fluid particle, nothing
//! deeper.

use poresph_network::grid::{Axis, Grid};
use poresph_sph::scene::geometry::{VoxelMask, VoxelSurface};
use poresph_sph::scene::{seed, PoreSpace, SeedError, Seeding};
use poresph_sph::Domain;
use serde::Serialize;

/// The boundary conditions of an image run, as reported.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Boundary {
    /// Along the flow axis.
    pub flow_axis: &'static str,
    /// On the four faces parallel to the flow.
    pub lateral: &'static str,
}

/// The boundary conditions every image run uses.
pub const BOUNDARY: Boundary = Boundary {
    flow_axis:
        "mirror-periodic (the image and its mirror image along the axis, periodic: isobaric inlet and outlet faces)",
    lateral: "symmetry planes (free slip, no flow through the faces)",
};

/// `grid` followed by its mirror image along `axis` (twice the extent along it).
pub fn mirrored<T: Clone>(grid: &Grid<T>, axis: Axis) -> Grid<T> {
    let d = grid.dims();
    let n = d.extent(axis);
    let [nz, ny, nx] = d.zyx();
    let mut shape = [nz, ny, nx];
    shape[axis.dims_index()] = 2 * n;
    let dims = poresph_network::grid::Dims::new(shape[0], shape[1], shape[2]).expect("doubling a valid shape");
    let fold = |i: usize| if i < n { i } else { 2 * n - 1 - i };
    Grid::from_fn(dims, |z, y, x| {
        let mut c = [z, y, x];
        c[axis.dims_index()] = fold(c[axis.dims_index()]);
        grid.get(c[0], c[1], c[2]).clone()
    })
}

/// An image laid out for the particle solver.
#[derive(Clone, Debug)]
pub struct ImageScene {
    /// Flow axis.
    pub axis: Axis,
    /// Voxel edge h (m).
    pub voxel_size_m: f64,
    /// Particles per voxel edge K.
    pub per_voxel: usize,
    /// The fluid voxels of the image (one copy, before mirroring).
    pub fluid: Grid<bool>,
    /// The simulated box (the mirror-doubled image), SPH axis order x, y, z.
    pub domain: Domain,
    /// The mirror-doubled fluid image as the solver's occupancy.
    pub mask: VoxelMask<3>,
    /// Which box faces are symmetry planes (the lateral ones).
    pub mirror: [bool; 3],
    /// Fluid, wall and mirror particles.
    pub seeding: Seeding<3>,
}

impl ImageScene {
    /// Lays out `fluid` (`true` = fluid voxel) of voxel edge `h` (m) for flow along `axis` with
    /// `per_voxel` particles per voxel edge, walls `ceil(support / Δx)` layers deep for a kernel
    /// support of `support_in_spacings` particle spacings.
    pub fn new(
        fluid: Grid<bool>,
        h: f64,
        axis: Axis,
        per_voxel: usize,
        support_in_spacings: f64,
    ) -> Result<Self, SeedError> {
        let doubled = mirrored(&fluid, axis);
        let [nz, ny, nx] = doubled.dims().zyx();
        // VoxelMask indexes x fastest, the Grid's own memory order.
        let mask =
            VoxelMask::new([nx, ny, nz], h, doubled.into_vec()).expect("dims and voxel size checked by the reader");
        let size = [nx as f64 * h, ny as f64 * h, nz as f64 * h];
        let a = axis.xyz_index();
        let periodic = std::array::from_fn(|k| k == a);
        let domain = Domain::new(size, periodic).expect("a non-empty image of positive voxel size");
        let mirror = std::array::from_fn(|k| k != a);
        let space = PoreSpace::new(domain.clone(), &mask).with_mirror_faces(mirror);
        let spacing = h / per_voxel as f64;
        let seeding = seed(&space, spacing, support_in_spacings * spacing)?;
        Ok(ImageScene { axis, voxel_size_m: h, per_voxel, fluid, domain, mask, mirror, seeding })
    }

    /// The solid surface of the box, for Morris's no-slip mirror at the voxel faces.
    pub fn surface(&self) -> VoxelSurface<3> {
        let periodic = std::array::from_fn(|k| self.domain.periodic[k]);
        VoxelSurface::new(self.mask.clone(), periodic, self.mirror)
    }

    /// Particle spacing Δx = h / K (m).
    pub fn spacing(&self) -> f64 {
        self.voxel_size_m / self.per_voxel as f64
    }

    /// Wall particles standing for solid (not mirror particles).
    pub fn solid_wall_particles(&self) -> usize {
        let walls = self.seeding.walls.as_ref().map_or(0, Vec::len);
        walls - self.mirror_particles()
    }

    /// Mirror particles beyond the lateral symmetry planes.
    pub fn mirror_particles(&self) -> usize {
        self.seeding.wall_mirror.as_ref().map_or(0, |m| m.iter().filter(|&&m| m != 0).count())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use poresph_network::grid::Dims;

    #[test]
    fn mirror_doubles_along_the_axis_only() {
        let g = Grid::from_fn(Dims::new(1, 2, 3).unwrap(), |_, y, x| 10 * y + x);
        let m = mirrored(&g, Axis::X);
        assert_eq!(m.dims().zyx(), [1, 2, 6]);
        assert_eq!(m.as_slice(), &[0, 1, 2, 2, 1, 0, 10, 11, 12, 12, 11, 10]);
        let m = mirrored(&g, Axis::Y);
        assert_eq!(m.as_slice(), &[0, 1, 2, 10, 11, 12, 10, 11, 12, 0, 1, 2]);
    }

    #[test]
    fn a_duct_gets_fluid_walls_and_mirror_particles() {
        // A 2 x 2 voxel duct along x in a 4 x 4 section, 3 voxels long, K = 2, support 3 Δx.
        let dims = Dims::new(4, 4, 3).unwrap();
        let fluid = Grid::from_fn(dims, |z, y, _| (1..3).contains(&z) && (1..3).contains(&y));
        let s = ImageScene::new(fluid, 1e-6, Axis::X, 2, 3.0).unwrap();
        // 2 x 2 voxels, 6 long once mirrored, 8 particles each.
        assert_eq!(s.seeding.fluid.len(), 2 * 2 * 6 * 8);
        assert!(s.domain.periodic[0] && !s.domain.periodic[1] && !s.domain.periodic[2]);
        assert_eq!(s.domain.max, [6e-6, 4e-6, 4e-6]);
        // The duct's walls are one voxel (2 layers) thick inside the box; the third layer lies
        // beyond the lateral faces where the mirror image of the solid frame is solid again.
        assert!(s.solid_wall_particles() > 0);
        assert_eq!(s.mirror_particles(), 0, "the duct does not touch the lateral faces");
        // A slit open to the lateral y faces: its fluid reaches the mirror planes.
        let slit = Grid::from_fn(dims, |z, _, _| (1..3).contains(&z));
        let s = ImageScene::new(slit, 1e-6, Axis::X, 2, 3.0).unwrap();
        assert!(s.mirror_particles() > 0);
    }
}

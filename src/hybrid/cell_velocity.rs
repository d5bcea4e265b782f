//! A velocity field given at the cell centres of a lattice over one copy of the image, sampled
//! anywhere in the mirror-doubled box of the particle run.
//!
//! At a point the velocity is interpolated trilinearly between the centre velocities of its
//! cell and the neighbours towards it, a solid neighbour standing in with the opposite of the
//! cell's own velocity, so the field vanishes on the faces of solid cells (no slip) and
//! follows a channel's profile inside a cell. Beyond the lattice the image's mirror faces (the
//! flow-axis ends and the lateral planes) reflect. The field lives on one copy of the image;
//! [`CellVelocities::velocity`] folds positions in the mirrored copy back onto it (flow-axis
//! velocity kept, lateral components reversed, the exact symmetry of Stokes flow through a
//! mirrored medium, [`super::scene`]).

use super::voxel_field::fold;
use poresph_network::grid::{Axis, Dims, Grid};

/// Centre velocities (m/s) of the cells of a lattice of spacing `h` over one copy of the image.
#[derive(Clone, Debug)]
pub struct CellVelocities {
    dims: Dims,
    axis: Axis,
    /// Cell edge (m).
    h: f64,
    /// Per cell (linear index of `dims`), its centre velocity (m/s, x, y, z); 0 in solid cells.
    centre: Vec<[f64; 3]>,
}

impl CellVelocities {
    /// The field of centre velocities `centre` (m/s, one per cell of `dims`, C order) on a
    /// lattice of cell edge `h` (m), flow along `axis`.
    pub fn new(dims: Dims, axis: Axis, h: f64, centre: Vec<[f64; 3]>) -> Self {
        assert_eq!(centre.len(), dims.len(), "one centre velocity per cell");
        CellVelocities { dims, axis, h, centre }
    }

    /// Velocity (m/s) at `p` (m, SPH axis order x, y, z) in the mirror-doubled box whose first
    /// copy along the flow axis is this lattice, `fluid` (same dims) telling fluid cells from
    /// solid ones (module docs: trilinear between centres, no slip on solid faces).
    pub fn velocity(&self, fluid: &Grid<bool>, p: [f64; 3]) -> [f64; 3] {
        let a = self.axis.xyz_index();
        let len = self.dims.extent(self.axis) as f64 * self.h;
        let (q, _, folded) = fold(p, [0.0; 3], a, len);
        let extents = [self.dims.nx, self.dims.ny, self.dims.nz];
        let mut c = [0usize; 3];
        let mut t = [0.0; 3];
        let mut side = [0i64; 3];
        for d in 0..3 {
            let s = (q[d] / self.h).clamp(0.0, extents[d] as f64 - 1e-9);
            c[d] = s.floor() as usize;
            let f = s - c[d] as f64;
            // Towards the nearer neighbour centre: weight |f − ½| on it.
            side[d] = if f >= 0.5 { 1 } else { -1 };
            t[d] = (f - 0.5).abs();
        }
        let own = self.centre[self.dims.index(c[2], c[1], c[0])];
        let mut u = [0.0; 3];
        for corner in 0..8u8 {
            let mut w = 1.0;
            let mut n = [c[0] as i64, c[1] as i64, c[2] as i64];
            for d in 0..3 {
                if corner & (1 << d) != 0 {
                    w *= t[d];
                    n[d] += side[d];
                } else {
                    w *= 1.0 - t[d];
                }
            }
            if w == 0.0 {
                continue;
            }
            // Beyond the lattice: the mirror faces (flow-axis ends and lateral planes) reflect.
            let m: [usize; 3] = std::array::from_fn(|d| {
                let e = extents[d] as i64;
                (if n[d] < 0 {
                    -1 - n[d]
                } else if n[d] >= e {
                    2 * e - 1 - n[d]
                } else {
                    n[d]
                }) as usize
            });
            let j = self.dims.index(m[2], m[1], m[0]);
            let v = if *fluid.as_slice().get(j).unwrap_or(&false) { self.centre[j] } else { own.map(|x| -x) };
            for d in 0..3 {
                u[d] += w * v[d];
            }
        }
        if folded {
            for (d, x) in u.iter_mut().enumerate() {
                if d != a {
                    *x = -*x;
                }
            }
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_between_centres_and_vanishes_on_solid_faces() {
        // One row of three fluid cells along x between solid rows (y), h = 1, flow along x.
        let dims = Dims::new(1, 3, 3).unwrap();
        let fluid = Grid::from_fn(dims, |_, y, _| y == 1);
        let centre = (0..dims.len()).map(|i| if fluid.as_slice()[i] { [2.0, 1.0, 0.0] } else { [0.0; 3] }).collect();
        let f = CellVelocities::new(dims, Axis::X, 1.0, centre);
        assert_eq!(f.velocity(&fluid, [1.5, 1.5, 0.5]), [2.0, 1.0, 0.0]);
        // A quarter cell from the solid face: half the centre value; on the face: 0.
        let near = f.velocity(&fluid, [1.5, 1.25, 0.5]);
        assert!((near[0] - 1.0).abs() < 1e-12, "{near:?}");
        assert!(f.velocity(&fluid, [1.5, 1.0, 0.5])[0].abs() < 1e-12);
        // The mirrored copy (x in [3, 6)) keeps the flow-axis component, reverses the lateral.
        assert_eq!(f.velocity(&fluid, [4.5, 1.5, 0.5]), [2.0, -1.0, 0.0]);
    }
}

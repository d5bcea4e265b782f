//! Electrical conduction through the pore voxels themselves, solved directly: the reference
//! that a network's formation factor and its conduits' electrical conductances
//! ([`direct_check::check_electrical`](crate::direct_check::check_electrical)) are checked
//! against.
//!
//! Finite volumes on the voxels, unit fluid conductivity, insulating solid: conductance 1
//! between two pore voxels that share a face, and 2 from a voxel of a face layer normal to the
//! flow axis to its isobaric face half a voxel beyond, at potential 1 (low face) or 0 (high
//! face). The four lateral faces are insulating. This is the network's own boundary convention
//! ([`permeability`](crate::permeability)): the same box, faces and solid. Voxels
//! face-connected to neither flow face carry no current and are not solved.
//!
//! F = A / (I L) with I the current for the unit drop, A the box's section and L its length
//! (voxels), as the network's. On a straight duct of a voxels' section, F = A / a exactly.
//!
//! Solved with [`solve_graph`](crate::solve::solve_graph): sparse Cholesky up to
//! [`DIRECT_MAX`] unknowns, Jacobi-PCG to a relative residual of 1e-12 above.

use crate::grid::{Axis, Grid};
use crate::solve::{solve_graph, SolveFailure, SolveMethod, SolveParams};

/// Largest system solved by Cholesky here: a 3-D voxel lattice fills in far more than a
/// network does; the PCG needs a few hundred iterations on 10⁵–10⁶ voxels.
pub const DIRECT_MAX: usize = 60_000;

/// The solved potential of a pore image for a unit drop along one axis.
#[derive(Clone, Debug)]
pub struct VoxelConduction {
    /// Flow axis.
    pub axis: Axis,
    /// Potential per voxel in image order (1 at the low face, 0 at the high face); NaN in
    /// solid and in voxels connected to neither flow face.
    pub potential: Vec<f64>,
    /// Current through the image for the unit drop (voxel units, unit conductivity).
    pub current: f64,
    /// Formation factor A / (I L); infinite where no path joins the faces.
    pub formation_factor: f64,
    /// The linear solver used.
    pub method: SolveMethod,
}

/// Solves the conduction of `mask`'s pore voxels (`true` = pore) along `axis` (module docs).
pub fn solve(mask: &Grid<bool>, axis: Axis) -> Result<VoxelConduction, SolveFailure> {
    let d = mask.dims();
    let m = mask.as_slice();
    let a = axis.xyz_index();
    let n_axis = d.extent(axis);
    let ext = [d.nx, d.ny, d.nz];
    let stride = [1, d.nx, d.slice_len()];
    let layer = |i: usize| {
        let (z, y, x) = d.coords(i);
        [x, y, z][a]
    };
    // Voxels face-connected to a flow face.
    let mut id = vec![u32::MAX; m.len()];
    let mut order: Vec<usize> = (0..m.len()).filter(|&i| m[i] && (layer(i) == 0 || layer(i) == n_axis - 1)).collect();
    for &i in &order {
        id[i] = 0;
    }
    let mut head = 0;
    while head < order.len() {
        let i = order[head];
        head += 1;
        let (z, y, x) = d.coords(i);
        let c = [x, y, z];
        for k in 0..3 {
            for j in
                [(c[k] > 0).then(|| i - stride[k]), (c[k] + 1 < ext[k]).then(|| i + stride[k])].into_iter().flatten()
            {
                if m[j] && id[j] == u32::MAX {
                    id[j] = 0;
                    order.push(j);
                }
            }
        }
    }
    order.sort_unstable();
    for (n, &i) in order.iter().enumerate() {
        id[i] = n as u32;
    }
    let n = order.len();
    let mut edges = Vec::new();
    let (mut extra, mut rhs) = (vec![0.0; n], vec![0.0; n]);
    for (u, &i) in order.iter().enumerate() {
        let (z, y, x) = d.coords(i);
        let c = [x, y, z];
        for k in 0..3 {
            if c[k] + 1 < ext[k] && id[i + stride[k]] != u32::MAX {
                edges.push((u as u32, id[i + stride[k]], 1.0));
            }
        }
        if c[a] == 0 {
            extra[u] += 2.0;
            rhs[u] += 2.0;
        }
        if c[a] == n_axis - 1 {
            extra[u] += 2.0;
        }
    }
    let params = SolveParams { direct_max: DIRECT_MAX, ..SolveParams::default() };
    let (phi, method) =
        if n == 0 { (Vec::new(), SolveMethod::None) } else { solve_graph(n, &edges, &extra, &rhs, &params)? };
    let mut potential = vec![f64::NAN; m.len()];
    let mut current = 0.0;
    for (u, &i) in order.iter().enumerate() {
        potential[i] = phi[u];
        if layer(i) == 0 {
            current += 2.0 * (1.0 - phi[u]);
        }
    }
    let section = (d.len() / n_axis) as f64;
    let formation_factor = if current > 0.0 { section / (current * n_axis as f64) } else { f64::INFINITY };
    Ok(VoxelConduction { axis, potential, current, formation_factor, method })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Dims;

    #[test]
    fn a_straight_duct_has_the_formation_factor_of_its_section() {
        // A 3 × 2 duct along x in a 7 × 6 section, with a dead-end pocket (no current) and an
        // island touching neither face (not solved).
        let d = Dims::new(7, 6, 10).unwrap();
        let mask = Grid::from_fn(d, |z, y, x| {
            let duct = (2..5).contains(&z) && (1..3).contains(&y);
            let pocket = z == 3 && x == 4 && (3..5).contains(&y);
            let island = z == 6 && y == 5 && (3..6).contains(&x);
            duct || pocket || island
        });
        let c = solve(&mask, Axis::X).unwrap();
        assert!((c.formation_factor / (42.0 / 6.0) - 1.0).abs() < 1e-12, "{}", c.formation_factor);
        // The potential falls linearly from 1 − 1/20 to 1/20 along the duct.
        let phi = c.potential[d.index(3, 1, 4)];
        assert!((phi - (1.0 - 4.5 / 10.0)).abs() < 1e-12, "{phi}");
        assert!(c.potential[d.index(6, 5, 4)].is_nan() && c.potential[0].is_nan());
        // Across the duct nothing percolates.
        assert_eq!(solve(&mask, Axis::Y).unwrap().formation_factor, f64::INFINITY);
    }
}

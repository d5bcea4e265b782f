//! An initial velocity field for a particle run, from a voxel-scale Darcy flow scaled to the
//! pore network's flow rate.
//!
//! Each fluid voxel is a node of a voxel graph with a local conductivity κ = w, the solution of
//! ∇²w = −1 on the fluid voxels with w = 0 on the faces of solid voxels (mirror faces of the
//! image: no condition): the Poiseuille profile of the voxel section wherever the pore space is
//! a straight channel, a lubrication picture elsewhere. The face between two fluid voxels
//! conducts their harmonic mean, and a voxel on the inlet or outlet face conducts 2κ to its
//! reservoir half a voxel away; the lateral faces carry nothing. Solved for an inlet at Δp = 1
//! and the outlet at 0 ([`poresph_network::solve`], the network's own solver), the face fluxes
//! are scaled so the total equals the flow rate the network predicts. Flow concentrates in the
//! centres of wide channels, avoids narrow gaps, and is divergence-free voxel by voxel.
//!
//! At a particle the velocity is interpolated trilinearly between the centre velocities of the
//! voxels (the mean of each voxel's two face velocities along each axis, [`FaceFluxes::cells`];
//! the interpolation, no slip on solid faces and the fold of the mirrored copy:
//! [`super::cell_velocity`]).
//!
//! Only the 6-connected fluid clusters that reach the inlet or the outlet face get a flow; the
//! rest starts at rest.

use super::cell_velocity::CellVelocities;
use poresph_network::grid::{Axis, Dims, Grid};
use poresph_network::labeling::{label, Connectivity};
use poresph_network::solve::{solve_flow, solve_graph, SolveParams};

/// Volume fluxes (m³/s) through the voxel faces of one copy of the image.
#[derive(Clone, Debug)]
pub struct FaceFluxes {
    dims: Dims,
    axis: Axis,
    /// Voxel edge (m).
    h: f64,
    /// Per axis d (x, y, z), the flux through the low face of every voxel along +d; the faces
    /// at the high end of the image along d follow in `outlet` (flow axis) or carry 0 (lateral).
    low: Vec<[f64; 3]>,
    /// Flux through the high face of every voxel in the last layer along the flow axis, indexed
    /// by the voxel's linear index (0 elsewhere).
    outlet: Vec<f64>,
    /// Q μ / Δp of the unscaled voxel graph (m³).
    lattice_conductance_m3: f64,
    /// Per voxel, the voxel graph's pressure for a unit drop (1 at the inlet reservoir, 0 at
    /// the outlet); `None` outside the clusters that carry flow.
    unit_pressure: Vec<Option<f64>>,
}

/// Why no initial field could be built.
#[derive(Debug, thiserror::Error)]
pub enum FieldError {
    /// No fluid cluster reaches a flow face.
    #[error("no 6-connected fluid path reaches the {0} faces")]
    NoPath(Axis),
    /// The voxel-graph solve failed.
    /// The failure is in the message, not also the `source` (a chain names it once).
    #[error("voxel-scale flow solve failed: {0}")]
    Solve(poresph_network::solve::SolveFailure),
    /// The particle lattice does not fit in memory.
    #[error("the initial field's lattice of {cells} voxels × {k}³ does not fit in memory; use --seed rest")]
    Memory {
        /// Voxels of the image.
        cells: usize,
        /// Particles per voxel edge.
        k: usize,
    },
}

impl From<poresph_network::solve::SolveFailure> for FieldError {
    fn from(e: poresph_network::solve::SolveFailure) -> Self {
        FieldError::Solve(e)
    }
}

/// How a seed's voxel-lattice graphs are solved (here and in [`super::initial_density`]):
/// Cholesky up to 60 000 unknowns, above it Jacobi-PCG (a 3-D voxel Laplacian fills in far more
/// than a pore network: 6.4e4 unknowns factor in ~2 s, 3.4e5 take a minute,
/// shared/reference/rust-deps.md); a seed needs no round-off accuracy, so CG to 1e-8.
pub(super) fn lattice_solve_params() -> SolveParams {
    SolveParams { direct_max: 60_000, cg_tol: 1e-8, ..SolveParams::default() }
}

impl FaceFluxes {
    /// The scaled voxel-Darcy flow of `fluid` along `axis` (voxel edge `h`, m) carrying
    /// `flow_rate` (m³/s) from the low face to the high face.
    pub fn new(fluid: &Grid<bool>, axis: Axis, h: f64, flow_rate: f64) -> Result<Self, FieldError> {
        let dims = fluid.dims();
        let a = axis.xyz_index();
        let last = dims.extent(axis) - 1;
        // 6-connected clusters touching a flow face carry flow.
        let labels = label(fluid, Connectivity::Six);
        let mut reaches = vec![false; labels.count as usize + 1];
        for (i, &id) in labels.grid.as_slice().iter().enumerate() {
            let (z, y, x) = dims.coords(i);
            let s = [x, y, z][a];
            if id != 0 && (s == 0 || s == last) {
                reaches[id as usize] = true;
            }
        }
        let mut unknown = vec![u32::MAX; dims.len()];
        let mut n = 0u32;
        for (i, &id) in labels.grid.as_slice().iter().enumerate() {
            if id != 0 && reaches[id as usize] {
                unknown[i] = n;
                n += 1;
            }
        }
        if n == 0 {
            return Err(FieldError::NoPath(axis));
        }
        let strides = [1, dims.nx, dims.slice_len()];
        let extents = [dims.nx, dims.ny, dims.nz];
        let params = lattice_solve_params();
        let w = poiseuille_profile(fluid, &unknown, n as usize, &params)?;
        let kappa = |i: usize| w[unknown[i] as usize];
        let harmonic = |i: usize, j: usize| 2.0 * kappa(i) * kappa(j) / (kappa(i) + kappa(j));
        // Faces between fluid voxels: (i, j = i + stride along d, d), and the graph's edges.
        let mut faces = Vec::new();
        let mut edges = Vec::new();
        let (mut g_in, mut g_out) = (vec![0.0; n as usize], vec![0.0; n as usize]);
        for (i, u, c) in unknowns(dims, &unknown) {
            for d in 0..3 {
                if c[d] + 1 < extents[d] {
                    let j = i + strides[d];
                    if unknown[j] != u32::MAX {
                        faces.push((i, j, d));
                        edges.push((u, unknown[j], harmonic(i, j)));
                    }
                }
            }
            if c[a] == 0 {
                g_in[u as usize] = 2.0 * kappa(i);
            }
            if c[a] == last {
                g_out[u as usize] = 2.0 * kappa(i);
            }
        }
        let sol = solve_flow(n as usize, &edges, &g_in, &g_out, 1.0, &params)?;
        let scale = flow_rate / sol.q;
        let p = |i: usize| sol.pressure[unknown[i] as usize];
        let mut low = vec![[0.0; 3]; dims.len()];
        let mut outlet = vec![0.0; dims.len()];
        for &(i, j, d) in &faces {
            low[j][d] = scale * harmonic(i, j) * (p(i) - p(j));
        }
        for i in (0..dims.len()).filter(|&i| unknown[i] != u32::MAX) {
            let (z, y, x) = dims.coords(i);
            let s = [x, y, z][a];
            if s == 0 {
                low[i][a] = scale * 2.0 * kappa(i) * (1.0 - p(i));
            }
            if s == last {
                outlet[i] = scale * 2.0 * kappa(i) * p(i);
            }
        }
        // The graph solves in voxel units (κ in voxel², unit pressure drop): a face of
        // conductance g carries g Δp h³ / μ (m³/s) at pressure difference Δp (Pa).
        let lattice_conductance_m3 = sol.q * h.powi(3);
        let unit_pressure = unknown.iter().map(|&u| (u != u32::MAX).then(|| sol.pressure[u as usize])).collect();
        Ok(FaceFluxes { dims, axis, h, low, outlet, lattice_conductance_m3, unit_pressure })
    }

    /// The centre velocity of every voxel (m/s): the mean of its two face velocities per axis,
    /// interpolated between the centres by [`CellVelocities::velocity`].
    pub fn cells(&self) -> CellVelocities {
        let a = self.axis.xyz_index();
        let strides = [1, self.dims.nx, self.dims.slice_len()];
        let extents = [self.dims.nx, self.dims.ny, self.dims.nz];
        let centre = (0..self.dims.len())
            .map(|i| {
                let (z, y, x) = self.dims.coords(i);
                let c = [x, y, z];
                std::array::from_fn(|d| {
                    let hi = if c[d] + 1 < extents[d] {
                        self.low[i + strides[d]][d]
                    } else if d == a {
                        self.outlet[i]
                    } else {
                        0.0
                    };
                    0.5 * (self.low[i][d] + hi) / (self.h * self.h)
                })
            })
            .collect();
        CellVelocities::new(self.dims, self.axis, self.h, centre)
    }

    /// Total flux through the inlet face (m³/s).
    pub fn inlet_flow(&self) -> f64 {
        let a = self.axis.xyz_index();
        (0..self.dims.len())
            .filter(|&i| {
                let (z, y, x) = self.dims.coords(i);
                [x, y, z][a] == 0
            })
            .map(|i| self.low[i][a])
            .sum()
    }

    /// The voxel graph's own flow rate per unit pressure drop and viscosity, Q μ / Δp (m³),
    /// before the scaling to the requested flow rate: the lattice-Darcy conductance of the
    /// image at this voxel edge.
    pub fn lattice_conductance_m3(&self) -> f64 {
        self.lattice_conductance_m3
    }

    /// The flow axis.
    pub fn axis(&self) -> Axis {
        self.axis
    }

    /// The voxel edge of the graph (m).
    pub fn cell_edge_m(&self) -> f64 {
        self.h
    }

    /// Per voxel (linear index), the voxel graph's pressure for a unit drop across the image
    /// (1 at the inlet reservoir, 0 at the outlet); `None` outside the clusters that carry flow.
    pub fn unit_pressure(&self) -> &[Option<f64>] {
        &self.unit_pressure
    }
}

/// The fluid voxels that are unknowns of the voxel graph (`unknown[i] != u32::MAX`), in index
/// order: (linear index, unknown, [x, y, z]).
fn unknowns(dims: Dims, unknown: &[u32]) -> impl Iterator<Item = (usize, u32, [usize; 3])> + '_ {
    unknown.iter().enumerate().filter(|&(_, &u)| u != u32::MAX).map(move |(i, &u)| {
        let (z, y, x) = dims.coords(i);
        (i, u, [x, y, z])
    })
}

/// w of ∇²w = −1 (voxel units) on the fluid voxels numbered by `unknown` (`n` of them), w = 0 on
/// the faces of solid voxels, nothing across the image faces (mirror planes). A cluster that
/// touches no solid has no finite w; a weak absorption (1e-9 per voxel) keeps it finite and
/// very conductive, which is what such an open cluster is.
fn poiseuille_profile(
    fluid: &Grid<bool>,
    unknown: &[u32],
    n: usize,
    params: &SolveParams,
) -> Result<Vec<f64>, FieldError> {
    let dims = fluid.dims();
    let strides = [1, dims.nx, dims.slice_len()];
    let extents = [dims.nx, dims.ny, dims.nz];
    let mut edges = Vec::new();
    let mut extra = vec![1e-9; n];
    for (i, u, c) in unknowns(dims, unknown) {
        for d in 0..3 {
            for up in [false, true] {
                let inside = if up { c[d] + 1 < extents[d] } else { c[d] > 0 };
                if !inside {
                    continue;
                }
                let j = if up { i + strides[d] } else { i - strides[d] };
                if !fluid.as_slice()[j] {
                    // The solid face half a voxel away: w = 0 there.
                    extra[u as usize] += 2.0;
                } else if up && unknown[j] != u32::MAX {
                    edges.push((u, unknown[j], 1.0));
                }
            }
        }
    }
    let (w, _) = solve_graph(n, &edges, &extra, &vec![1.0; n], params)?;
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_channel_carries_the_flow_rate_without_divergence() {
        // A 3 x 3 voxel channel along x through a 5 x 5 section, 4 voxels long.
        let dims = Dims::new(5, 5, 4).unwrap();
        let fluid = Grid::from_fn(dims, |z, y, _| (1..4).contains(&z) && (1..4).contains(&y));
        let h = 1e-6;
        let f = FaceFluxes::new(&fluid, Axis::X, h, 3e-12).unwrap();
        let cells = f.cells();
        assert!((f.inlet_flow() / 3e-12 - 1.0).abs() < 1e-12);
        // Uniform along x, fastest in the centre and zero across; zero on the solid faces.
        let centre = cells.velocity(&fluid, [1.5 * h, 2.5 * h, 2.5 * h]);
        let side = cells.velocity(&fluid, [1.5 * h, 1.5 * h, 2.5 * h]);
        assert!(centre[0] > side[0] && side[0] > 0.0);
        assert!(centre[1].abs() < 1e-9 * centre[0] && centre[2].abs() < 1e-9 * centre[0]);
        let wall = cells.velocity(&fluid, [1.5 * h, 1.0 * h, 2.5 * h]);
        assert!(wall[0].abs() < 1e-12 * centre[0], "{wall:?}");
        // The mirrored copy carries the same flow along x.
        let mirrored = cells.velocity(&fluid, [6.5 * h, 2.5 * h, 2.5 * h]);
        assert!((mirrored[0] / centre[0] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_one_voxel_slot_conducts_the_lattice_value() {
        // A slot one voxel thick (z = 1 between solid layers), 3 wide (y, mirror faces) and 4
        // long: ∇²w = −1 with w = 0 half a voxel each side gives w = 1/4 voxel² (−4 w = −1;
        // Poiseuille's mean is 1/12), and each of the 3 columns conducts w / 4 per voxel edge.
        let dims = Dims::new(3, 3, 4).unwrap();
        let fluid = Grid::from_fn(dims, |z, _, _| z == 1);
        let h = 2e-6;
        let f = FaceFluxes::new(&fluid, Axis::X, h, 1e-12).unwrap();
        let expected = 3.0 * 0.25 / 4.0 * h.powi(3);
        assert!((f.lattice_conductance_m3() / expected - 1.0).abs() < 1e-9, "{}", f.lattice_conductance_m3());
    }

    #[test]
    fn flow_is_conserved_through_a_bend() {
        // An L-shaped path: in along x at y = 1, up along y at x = 3, out along x at y = 3.
        let dims = Dims::new(1, 5, 6).unwrap();
        let fluid =
            Grid::from_fn(dims, |_, y, x| (y == 1 && x <= 3) || (x == 3 && (1..=3).contains(&y)) || (y == 3 && x >= 3));
        let f = FaceFluxes::new(&fluid, Axis::X, 1.0, 1.0).unwrap();
        // Every voxel balances: in through its low faces, out through its high faces.
        for i in 0..dims.len() {
            if !fluid.as_slice()[i] {
                continue;
            }
            let (_, y, x) = dims.coords(i);
            let out_x = if x + 1 < 6 { f.low[i + 1][0] } else { f.outlet[i] };
            let out_y = if y + 1 < 5 { f.low[i + 6][1] } else { 0.0 };
            let div = out_x + out_y - f.low[i][0] - f.low[i][1];
            assert!(div.abs() < 1e-12, "voxel {i}: divergence {div}");
        }
        assert!((f.inlet_flow() - 1.0).abs() < 1e-12);
    }
}

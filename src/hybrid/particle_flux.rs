//! The particles' flows between the network's regions, integrated over the steps of a window
//! at the particles' own positions ([`poresph_network::point_flux`]), in the units of
//! [`poresph_network::direct_check`] (per unit driving: mean pressure gradient 1 and μ = 1).
//!
//! Every step adds every particle, as seen in the first copy of the image
//! (`voxel_field::fold`), with its volume m/ρ0 = Δx³: the volume flux is the mass flux
//! over ρ0, so that a pore's balance is the change of its particle content over the window.
//! Both copies of the image fall on one, so each counts half.

use super::voxel_field::fold;
use poresph_network::grid::Axis;
use poresph_network::point_flux::PointFluxes;
use poresph_network::weak_flux::{PairFluxes, RegionIndicators};

/// Running flows of the particles between regions.
pub struct ParticleFluxes {
    points: PointFluxes,
    /// Flow axis as an x, y, z index.
    axis: usize,
    /// Voxel edge (m) and the image's length along the axis (m).
    h: f64,
    length: f64,
    /// Particle volume Δx³ (m³).
    vol0: f64,
    steps: u64,
}

impl ParticleFluxes {
    /// Empty sums over the regions of `indicators` on an image of `extent` voxels of edge `h`
    /// (m) along the flow `axis`, particle spacing `dx` (m).
    pub fn new(indicators: &RegionIndicators, axis: Axis, extent: usize, h: f64, dx: f64) -> Self {
        ParticleFluxes {
            points: PointFluxes::new(indicators),
            axis: axis.xyz_index(),
            h,
            length: extent as f64 * h,
            vol0: dx * dx * dx,
            steps: 0,
        }
    }

    /// Forgets every step.
    pub fn clear(&mut self) {
        self.points.clear();
        self.steps = 0;
    }

    /// Adds one step's particle positions (m) and velocities (m/s).
    pub fn add(&mut self, pos: &[[f64; 3]], vel: &[[f64; 3]]) {
        let (a, len, h) = (self.axis, self.length, self.h);
        // Volume in voxels; both copies of the image count half.
        let weight = 0.5 * self.vol0 / (h * h * h);
        self.points.add(pos.len(), weight, |i| {
            let (x, u, _) = fold(pos[i], vel[i], a, len);
            (x.map(|c| c / h), u)
        });
        self.steps += 1;
    }

    /// The mean flows over the steps added, per unit driving for viscosity `mu` (Pa·s) and the
    /// driving gradient `gradient` (Pa/m): voxel³. None before any step.
    pub fn fluxes(&self, mu: f64, gradient: f64) -> Option<PairFluxes> {
        // A velocity u (m/s) is u μ / (G h²) per unit driving (voxel²).
        (self.steps > 0).then(|| self.points.fluxes(mu / (gradient * self.h * self.h) / self.steps as f64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use poresph_network::grid::{Dims, Grid};
    use poresph_network::weak_flux::Region;

    /// A straight channel of 1 × 1 voxels, 8 long along x, split into pores 1 and 2 at x = 4
    /// (their bands do not overlap), with particles on a 2³ sub-lattice of every voxel of both
    /// copies of the period (16 voxels) moving at u: the flow through each interface is the
    /// section's, u μ / (G h²) per unit driving, from the mirrored copy as from the first. (The
    /// sub-lattice keeps the points off the voxel centres, where the trilinear indicators have
    /// their kinks and a rounding would move a point into the next cell.)
    #[test]
    fn both_copies_carry_the_section_flux_per_unit_driving() {
        let dims = Dims::new(1, 1, 8).unwrap();
        let regions = Grid::from_fn(dims, |_, _, x| if x < 4 { 1 } else { 2 });
        let indicators = RegionIndicators::new(&regions, 2, Axis::X);
        let (h, u, mu, g) = (2.0e-6, 3.0e-4, 1.0e-3, 50.0);
        let per_unit = u * mu / (g * h * h);
        let c = |j: usize| (j as f64 + 0.5) * 0.5 * h;
        for copies in [&[0usize][..], &[1], &[0, 1]] {
            let mut f = ParticleFluxes::new(&indicators, Axis::X, 8, h, 0.5 * h);
            let pos: Vec<[f64; 3]> = copies
                .iter()
                .flat_map(|&copy| {
                    (0..16 * 4).map(move |i| [16.0 * copy as f64 * 0.5 * h + c(i % 16), c((i / 16) % 2), c(i / 32)])
                })
                .collect();
            let vel = vec![[u, 0.0, 0.0]; pos.len()];
            f.add(&pos, &vel);
            f.add(&pos, &vel);
            let q = f.fluxes(mu, g).unwrap();
            // One copy alone carries half the flow: the other copy's particles are missing.
            let expected = 0.5 * copies.len() as f64 * per_unit;
            let (p1, p2) = (Region::Pore(1), Region::Pore(2));
            for (got, name) in [
                (q.flow(Region::Inlet, p1), "inlet"),
                (q.flow(p1, p2), "1 → 2"),
                (q.flow(p2, Region::Outlet), "outlet"),
            ] {
                assert!((got / expected - 1.0).abs() < 1e-12, "copies {copies:?}, {name}: {got} against {expected}");
            }
        }
    }
}

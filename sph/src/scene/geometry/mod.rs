//! Solid/fluid occupancy of the pore space as functions of position.
//!
//! A geometry answers [`Occupancy::is_solid`] for a point inside the box; [`PoreSpace`] adds the
//! box itself (solid beyond walled axes, wrapping along periodic axes), so seeding asks one
//! question per lattice node. Shapes: channels ([`Plates`], [`Tube`], [`Duct`]), periodic
//! arrays ([`SphereArray`], [`CylinderArray`]) and a [`VoxelMask`] for segmented images.

mod arrays;
mod channels;
mod voxel_mask;

pub use arrays::{volume_matched_radius, CubicLattice, CylinderArray, CylinderLattice, SphereArray};
pub use channels::{Duct, Plates, Tube};
pub use voxel_mask::{VoxelMask, VoxelSurface};

use crate::Domain;

/// Where the solid is. Implementations are pure functions of position (metres), evaluated for
/// points inside the box `[min, max)` of the [`Domain`] they were built for.
pub trait Occupancy<const D: usize>: Send + Sync {
    /// `true` if `p` lies in solid.
    fn is_solid(&self, p: [f64; D]) -> bool;
}

/// A geometry placed in a box: the question seeding asks for every lattice node.
pub struct PoreSpace<'a, const D: usize> {
    /// The box.
    pub domain: Domain,
    /// The solid inside it.
    pub geometry: &'a dyn Occupancy<D>,
    /// Non-periodic axes whose two faces are symmetry (mirror) planes instead of walls: beyond
    /// such a face lies the mirror image of the box, so the flow there is the reflection of
    /// the flow inside (free slip and no flow through the plane). Ignored on periodic axes.
    pub mirror: [bool; D],
}

impl<'a, const D: usize> PoreSpace<'a, D> {
    /// `geometry` in `domain`, every non-periodic face a wall.
    pub fn new(domain: Domain, geometry: &'a dyn Occupancy<D>) -> Self {
        PoreSpace { domain, geometry, mirror: [false; D] }
    }

    /// The same, with the faces of the `mirror` axes symmetry planes.
    pub fn with_mirror_faces(self, mirror: [bool; D]) -> Self {
        PoreSpace { mirror, ..self }
    }

    /// `p` reflected into the box across the mirror faces it lies beyond, and the bit mask of
    /// the axes it was reflected on (bit k for axis k; 0: `p` is not beyond a mirror face).
    pub fn reflect(&self, mut p: [f64; D]) -> ([f64; D], u8) {
        let mut mask = 0u8;
        for k in 0..D {
            if !self.mirror[k] || self.domain.periodic[k] {
                continue;
            }
            let (lo, hi) = (self.domain.min[k], self.domain.max[k]);
            if p[k] < lo {
                p[k] = 2.0 * lo - p[k];
                mask |= 1 << k;
            } else if p[k] > hi {
                p[k] = 2.0 * hi - p[k];
                mask |= 1 << k;
            }
        }
        (p, mask)
    }

    /// `true` if `p` is solid: beyond a walled face, or solid in the geometry after wrapping
    /// periodic axes into the box and reflecting across mirror faces.
    pub fn is_solid(&self, p: [f64; D]) -> bool {
        let (p, _) = self.reflect(p);
        self.domain.beyond_walls(p) || self.geometry.is_solid(self.domain.wrap(p))
    }
}

/// No solid inside the box (walls, if any, come from walled axes only).
#[derive(Clone, Copy, Debug, Default)]
pub struct Empty;

impl<const D: usize> Occupancy<D> for Empty {
    fn is_solid(&self, _p: [f64; D]) -> bool {
        false
    }
}

/// Squared distance from `x` to `c` along one periodic axis of length `period` (minimum image).
fn periodic_sq(x: f64, c: f64, period: f64) -> f64 {
    let d = (x - c).rem_euclid(period);
    let d = d.min(period - d);
    d * d
}

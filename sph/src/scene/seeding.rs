//! Initial particles on a regular lattice: fluid where the pore space is fluid, wall (dummy)
//! particles where it is solid *and* within reach of the fluid, nothing elsewhere.
//!
//! Lattice nodes sit at `(j + ½) Δx` along every axis, so a flat wall on a box face lies midway
//! between the last fluid and the first wall layer. Along walled axes the lattice extends
//! `layers = ceil(support / Δx)` nodes beyond the box; a solid node becomes a wall particle when
//! some fluid node lies within `layers · Δx` of it (Euclidean, minimum image on periodic axes),
//! i.e. within the kernel support rounded up to whole layers. Solid deeper than that gets no
//! particles, and a scene whose pore space touches no solid gets `walls: None`.
//!
//! Beyond a mirror face ([`PoreSpace::mirror`]) the lattice continues the same way, and a node
//! there stands for its reflection: a wall particle where the reflection is solid, a *mirror*
//! particle where it is fluid (`wall_mirror` holds the axes it mirrors, for the free-slip rule of
//! the solver's wall treatment). No fluid particle is seeded beyond a face.

use super::geometry::PoreSpace;
use rayon::prelude::*;

/// Particle positions produced by [`seed`].
#[derive(Clone, Debug)]
pub struct Seeding<const D: usize> {
    /// Lattice spacing Δx (m); every particle stands for a volume Δx^D.
    pub spacing: f64,
    /// Number of wall layers the support needs: `ceil(support / Δx)`.
    pub wall_layers: usize,
    /// Fluid particle positions (m), in lattice order (first axis fastest).
    pub fluid: Vec<[f64; D]>,
    /// Wall particle positions (m); `None` when no solid is within reach of the fluid.
    pub walls: Option<Vec<[f64; D]>>,
    /// Per wall particle, the bit mask of the mirror axes across which it stands for fluid
    /// (bit k: axis k; 0: a solid wall particle); `None` when every wall particle is solid.
    pub wall_mirror: Option<Vec<u8>>,
    /// Lattice nodes inside the box (fluid + solid), for the lattice porosity.
    pub box_nodes: usize,
}

impl<const D: usize> Seeding<D> {
    /// Fraction of in-box lattice nodes that are fluid: the porosity the particles represent.
    pub fn porosity(&self) -> f64 {
        self.fluid.len() as f64 / self.box_nodes as f64
    }
}

/// Why a lattice could not be seeded.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SeedError {
    /// Spacing or support is not a finite positive length.
    #[error("particle spacing {spacing} m and kernel support {support} m must be positive and finite")]
    Spacing {
        /// Δx (m).
        spacing: f64,
        /// Kernel support radius (m).
        support: f64,
    },
    /// A box edge is not a whole number of particle spacings (the lattice would not tile it).
    #[error("domain size along axis {axis} ({size} m) is not a whole number of particle spacings ({spacing} m): {ratio:.4} spacings")]
    NotWhole {
        /// Axis index (0 = x).
        axis: usize,
        /// Box edge (m).
        size: f64,
        /// Δx (m).
        spacing: f64,
        /// size / Δx.
        ratio: f64,
    },
    /// The lattice would hold more nodes than `max_nodes`.
    #[error("the particle lattice would have {nodes} nodes, more than the limit of {limit}; lower the resolution")]
    TooMany {
        /// Nodes requested.
        nodes: u128,
        /// Limit.
        limit: usize,
    },
    /// No solid lattice node lies within reach of the fluid (an elastic solid needs one).
    #[error("no solid particle within reach of the fluid at spacing {spacing} m: nothing to make elastic")]
    NoSolid {
        /// Δx (m).
        spacing: f64,
    },
    /// No lattice node lies in fluid.
    #[error("no fluid particle: the pore space is empty at spacing {spacing} m")]
    NoFluid {
        /// Δx (m).
        spacing: f64,
    },
}

/// Largest lattice [`seed`] accepts (nodes including the wall margin).
pub const MAX_NODES: usize = 200_000_000;

/// Seeds fluid and wall particles at spacing `spacing` (m) for a kernel of support radius
/// `support` (m). Cost O(nodes · layers^D), parallel over nodes, deterministic order.
pub fn seed<const D: usize>(space: &PoreSpace<'_, D>, spacing: f64, support: f64) -> Result<Seeding<D>, SeedError> {
    if !(spacing.is_finite() && spacing > 0.0 && support.is_finite() && support > 0.0) {
        return Err(SeedError::Spacing { spacing, support });
    }
    let layers = (support / spacing - 1e-9).ceil().max(1.0) as usize;
    let domain = &space.domain;
    let mut inner = [0usize; D];
    for axis in 0..D {
        let ratio = domain.size(axis) / spacing;
        let n = ratio.round();
        if n < 1.0 || (ratio - n).abs() > 1e-6 {
            return Err(SeedError::NotWhole { axis, size: domain.size(axis), spacing, ratio });
        }
        inner[axis] = n as usize;
    }
    let pad: [usize; D] = std::array::from_fn(|i| if domain.periodic[i] { 0 } else { layers });
    let dims: [usize; D] = std::array::from_fn(|i| inner[i] + 2 * pad[i]);
    let nodes: u128 = dims.iter().map(|&n| n as u128).product();
    if nodes > MAX_NODES as u128 {
        return Err(SeedError::TooMany { nodes, limit: MAX_NODES });
    }
    let nodes = nodes as usize;
    let coords = |mut index: usize| -> [usize; D] {
        std::array::from_fn(|i| {
            let c = index % dims[i];
            index /= dims[i];
            c
        })
    };
    let position = |c: [usize; D]| -> [f64; D] {
        std::array::from_fn(|i| domain.min[i] + (c[i] as f64 - pad[i] as f64 + 0.5) * spacing)
    };
    // Per node: fluid inside the box, a node beyond mirror faces whose reflection is fluid, or
    // solid.
    let kind: Vec<NodeKind> = (0..nodes)
        .into_par_iter()
        .map(|k| {
            let p = position(coords(k));
            match (space.is_solid(p), space.reflect(p).1) {
                (true, _) => NodeKind::Solid,
                (false, 0) => NodeKind::Fluid,
                (false, mask) => NodeKind::Mirror(mask),
            }
        })
        .collect();
    let fluid: Vec<[f64; D]> =
        (0..nodes).into_par_iter().filter(|&k| kind[k] == NodeKind::Fluid).map(|k| position(coords(k))).collect();
    if fluid.is_empty() {
        return Err(SeedError::NoFluid { spacing });
    }

    let stencil = stencil::<D>(layers);
    let strides: [usize; D] = std::array::from_fn(|i| dims[..i].iter().product());
    let touches_fluid = |k: usize| {
        let c = coords(k);
        stencil.iter().any(|off| {
            let mut index = 0usize;
            for i in 0..D {
                let mut x = c[i] as isize + off[i];
                if domain.periodic[i] {
                    x = x.rem_euclid(dims[i] as isize);
                } else if x < 0 || x >= dims[i] as isize {
                    return false;
                }
                index += x as usize * strides[i];
            }
            kind[index] == NodeKind::Fluid
        })
    };
    let (walls, mirror): (Vec<[f64; D]>, Vec<u8>) = (0..nodes)
        .into_par_iter()
        .filter(|&k| kind[k] != NodeKind::Fluid && touches_fluid(k))
        .map(|k| (position(coords(k)), if let NodeKind::Mirror(m) = kind[k] { m } else { 0 }))
        .unzip();
    let any_mirror = mirror.iter().any(|&m| m != 0);
    Ok(Seeding {
        spacing,
        wall_layers: layers,
        fluid,
        wall_mirror: any_mirror.then_some(mirror),
        walls: (!walls.is_empty()).then_some(walls),
        box_nodes: inner.iter().product(),
    })
}

/// What a lattice node is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum NodeKind {
    Fluid,
    Solid,
    /// Beyond the mirror faces of the axes in the mask, standing for fluid.
    Mirror(u8),
}

/// Non-zero integer offsets with |o| <= layers.
fn stencil<const D: usize>(layers: usize) -> Vec<[isize; D]> {
    let l = layers as isize;
    let side = (2 * l + 1) as usize;
    (0..side.pow(D as u32))
        .map(|mut k| {
            std::array::from_fn(|_| {
                let o = (k % side) as isize - l;
                k /= side;
                o
            })
        })
        .filter(|o: &[isize; D]| {
            let r2: isize = o.iter().map(|x| x * x).sum();
            r2 > 0 && r2 <= l * l
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::geometry::{
        CubicLattice, CylinderArray, CylinderLattice, Empty, Occupancy, Plates, SphereArray, Tube,
    };
    use crate::Domain;

    fn space<'a, const D: usize>(size: [f64; D], periodic: [bool; D], g: &'a dyn Occupancy<D>) -> PoreSpace<'a, D> {
        PoreSpace::new(Domain::new(size, periodic).unwrap(), g)
    }

    #[test]
    fn wall_free_periodic_box_has_no_walls() {
        let s = seed(&space([1.0, 0.5, 0.25], [true; 3], &Empty), 0.05, 0.15).unwrap();
        assert!(s.walls.is_none());
        assert_eq!(s.fluid.len(), 20 * 10 * 5);
        assert_eq!(s.porosity(), 1.0);
    }

    #[test]
    fn plates_get_exactly_the_support_layers() {
        // Walled y: 3 layers for support 3Δx (quintic, h = Δx), 3 for 2.4Δx (rounded up).
        for (support, layers) in [(0.3, 3), (0.24, 3), (0.2, 2)] {
            let s = seed(&space([0.4, 1.0], [true, false], &Empty), 0.1, support).unwrap();
            assert_eq!(s.wall_layers, layers);
            assert_eq!(s.fluid.len(), 4 * 10);
            let walls = s.walls.unwrap();
            assert_eq!(walls.len(), 2 * layers * 4);
            let deepest = walls.iter().map(|p| (-p[1]).max(p[1] - 1.0)).fold(0.0, f64::max);
            assert!((deepest - (layers as f64 - 0.5) * 0.1).abs() < 1e-12);
        }
    }

    #[test]
    fn interior_solid_far_from_fluid_gets_no_particles() {
        // Tube of radius 0.3 in a 2 x 2 cross-section: the corners are deeper than the support.
        let tube = Tube { axis: 0, centre: [0.0, 1.0, 1.0], radius: 0.3 };
        let dx = 0.05;
        let support = 0.15;
        let s = seed(&space([0.4, 2.0, 2.0], [true; 3], &tube), dx, support).unwrap();
        let walls = s.walls.unwrap();
        for w in &walls {
            let r = ((w[1] - 1.0).powi(2) + (w[2] - 1.0).powi(2)).sqrt();
            assert!(r > 0.3 && r <= 0.3 + support + dx, "wall particle at r = {r}");
        }
        // Fluid area of the disk on the lattice within 2 % of π R² (lattice staircase).
        let per_slice = s.fluid.len() as f64 / 8.0;
        let exact = std::f64::consts::PI * 0.09 / (dx * dx);
        assert!((per_slice / exact - 1.0).abs() < 0.02, "{per_slice} vs {exact}");
    }

    #[test]
    fn array_porosity_matches_solid_fraction() {
        // Lattice porosity converges to 1 - c; at 40 (2-D) / 24 (3-D) nodes per cell the staircase
        // error is below 1 % (area/volume of boundary cells ~ perimeter · Δx / 2 is unbiased on average).
        let cyl = CylinderArray::with_solid_fraction(CylinderLattice::Square, [1.0, 1.0], 0.4).unwrap();
        let s = seed(&space([1.0, 1.0], [true; 2], &cyl), 1.0 / 40.0, 3.0 / 40.0).unwrap();
        assert!((s.porosity() - 0.6).abs() < 0.01, "{}", s.porosity());
        let sph = SphereArray::with_solid_fraction(CubicLattice::Sc, 1.0, 0.216).unwrap();
        let s = seed(&space([1.0; 3], [true; 3], &sph), 1.0 / 24.0, 3.0 / 24.0).unwrap();
        assert!((s.porosity() - 0.784).abs() < 0.01, "{}", s.porosity());
        assert!(s.walls.as_ref().unwrap().len() < s.box_nodes - s.fluid.len());
    }

    #[test]
    fn bad_boxes_are_rejected() {
        let sp = space([1.05, 1.0], [true, true], &Empty);
        assert!(matches!(seed(&sp, 0.1, 0.3), Err(SeedError::NotWhole { axis: 0, .. })));
        let full = Plates { normal: 1, lo: 2.0, hi: 3.0 };
        assert!(matches!(seed(&space([1.0, 1.0], [true, true], &full), 0.1, 0.3), Err(SeedError::NoFluid { .. })));
        assert!(matches!(
            seed(&space([1.0, 1.0], [true, true], &Empty), f64::NAN, 0.3),
            Err(SeedError::Spacing { .. })
        ));
    }
}

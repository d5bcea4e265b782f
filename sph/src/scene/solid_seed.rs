//! The elastic solid of a scene on the fluid's lattice: which solid nodes become elastic SPH
//! particles, their grains, which of them the frame holds, and which stay fixed walls.
//!
//! Input: the pore space and the fluid's seeding ([`super::seed`]; `L` = its `wall_layers`,
//! the kernel support in whole layers). On the same lattice nodes (j + ½) Δx, extended L + 1
//! nodes beyond walled faces:
//! - **depth** of a solid node: its chessboard distance, in nodes, to the nearest fluid node
//!   (minimum image on periodic axes). Every node the fluid's kernel reaches has depth ≤ L.
//! - **grains**: the connected components of the solid nodes over the 3^D − 1 lattice
//!   neighbours (the solid's bonds at h = Δx), deep solid included, so two grains joined only
//!   behind the surface are one.
//! - a grain that reaches beyond the box (a walled or a mirror face) is part of the **frame**:
//!   the rock around the sample holds it. Its nodes at depth ≤ L are free elastic particles,
//!   those at depth L + 1 are clamped (they tie the elastic skin to the frame), deeper ones are
//!   left out (no particle: they would carry no load the fluid sees). Its in-box nodes next to a
//!   mirror face hold only their displacement normal to the face: a symmetry plane lets the
//!   solid slip along it (`SolidParticles::held_axes`).
//! - a frame must be **held against rigid-body motion**. Its planes hold its translation
//!   normal to them; along an axis that none of its planes holds (on an image crop the flow
//!   axis, periodic and tangent to every lateral plane: the direction of the drag) only the
//!   clamps hold it. They hold it as the rock does when they are at least the frame's mean
//!   cross-section normal to that axis, in nodes: n_clamped · n_a ≥ n_frame (n_a the
//!   lattice's nodes along the axis, n_frame the grain's nodes, left-out ones included).
//!   With fewer, the load the frame carries along the axis (the fluid's whole drag on it plus
//!   the driving gradient on its volume) reaches the clamps at a mean stress above the frame's
//!   own (load / cross-section): the translation is held by the few deep nodes the crop
//!   happens to contain, a mode softer than the frame itself, and the damping relaxes such a
//!   slow mode only at ω²/γ (overdamped), so the frame creeps down the flow as a whole and the
//!   fluid sees its walls move. Damping it at its own slowest mode would not help: the static
//!   state it relaxes to still hangs the frame on those nodes. So such a frame (and one with no
//!   clamp at all, which holds neither its translations nor its rotations) is held on its
//!   planes instead: its nodes on them are clamped, bonded to the rock beyond the plane, which
//!   stands still (the fixed walls the fluid sees there).
//! - every other grain **floats**: a free body, all its nodes elastic, nothing clamped (never
//!   glued to the frame).
//! - nodes beyond a mirror face stand for the reflection of the sample's solid and fluid: they
//!   stay the fixed wall (and mirror) particles of the seeding.
//!
//! Cost O(nodes · 3^D · (L + 2)), memory a few bytes per node; deterministic (lattice order).

use super::geometry::PoreSpace;
use super::seeding::{SeedError, Seeding, MAX_NODES};
use crate::solid::SolidParticles;
use crate::WallParticles;
use rayon::prelude::*;
use serde::Serialize;

/// What [`seed_solid`] made of the scene's solid.
#[derive(Clone, Debug)]
pub struct SolidSeeding<const D: usize> {
    /// The elastic particles (lattice order): grain, clamp, density ρ(x), volume Δx^D.
    pub particles: SolidParticles<D>,
    /// The fixed walls that remain: the seeding's particles beyond mirror faces (`None`: none).
    pub fixed_walls: Option<WallParticles<D>>,
    /// Counts for the report.
    pub counts: SolidCounts,
}

/// Counts of a [`SolidSeeding`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct SolidCounts {
    /// Grains with at least one elastic particle.
    pub grains: usize,
    /// Of which floating (free bodies).
    pub floating_grains: usize,
    /// Elastic particles.
    pub particles: usize,
    /// Of which clamped to the frame.
    pub clamped: usize,
    /// Elastic particles on a symmetry plane (mirror face), held along its normal only.
    pub on_symmetry_plane: usize,
    /// Frame solid deeper than L + 1 nodes: left out.
    pub left_out: usize,
    /// Fixed wall particles kept beyond mirror faces.
    pub fixed_walls: usize,
}

/// The padded lattice: index ↔ node, neighbours with periodic wrap.
struct Lattice<const D: usize> {
    dims: [usize; D],
    pad: [usize; D],
    strides: [usize; D],
    periodic: [bool; D],
}

impl<const D: usize> Lattice<D> {
    fn coords(&self, mut index: usize) -> [usize; D] {
        std::array::from_fn(|i| {
            let c = index % self.dims[i];
            index /= self.dims[i];
            c
        })
    }

    /// Index of the node at `c + off`, wrapped on periodic axes; `None` off the lattice.
    fn offset(&self, c: &[usize; D], off: &[isize; D]) -> Option<usize> {
        let mut index = 0;
        for i in 0..D {
            let mut x = c[i] as isize + off[i];
            if self.periodic[i] {
                x = x.rem_euclid(self.dims[i] as isize);
            } else if x < 0 || x >= self.dims[i] as isize {
                return None;
            }
            index += x as usize * self.strides[i];
        }
        Some(index)
    }

    /// Whether the node lies beyond the box on some walled or mirror axis.
    fn outside(&self, c: &[usize; D]) -> bool {
        (0..D).any(|i| c[i] < self.pad[i] || c[i] >= self.dims[i] - self.pad[i])
    }
}

/// The 3^D − 1 neighbour offsets.
fn neighbours<const D: usize>() -> Vec<[isize; D]> {
    (0..3usize.pow(D as u32))
        .map(|mut k| {
            std::array::from_fn(|_| {
                let o = (k % 3) as isize - 1;
                k /= 3;
                o
            })
        })
        .filter(|o: &[isize; D]| o.iter().any(|&x| x != 0))
        .collect()
}

/// How a grain is held: its clamped and total nodes and the axes of its symmetry planes.
#[derive(Clone, Copy)]
struct FrameHold<const D: usize> {
    clamps: usize,
    /// Elastic and left-out nodes.
    nodes: usize,
    /// Axes normal to a symmetry plane the grain has particles on.
    planes: [bool; D],
}

impl<const D: usize> Default for FrameHold<D> {
    fn default() -> Self {
        FrameHold { clamps: 0, nodes: 0, planes: [false; D] }
    }
}

impl<const D: usize> FrameHold<D> {
    /// Whether the clamps hold the grain against rigid-body motion (module docs): some clamp,
    /// and along every axis none of its planes holds at least its mean cross-section normal to
    /// the axis in clamped nodes, `clamps · dims[a] ≥ nodes` (`dims` the lattice's nodes per
    /// axis). A floating grain has no clamp but no node on a plane either: nothing changes.
    fn clamps_hold(&self, dims: &[usize; D]) -> bool {
        self.clamps > 0 && (0..D).filter(|&a| !self.planes[a]).all(|a| self.clamps * dims[a] >= self.nodes)
    }
}

/// Union–find root with path halving.
fn root(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        parent[i as usize] = parent[parent[i as usize] as usize];
        i = parent[i as usize];
    }
    i
}

/// The elastic solid of `space` seeded as `seeding` (module docs), with density `density(x)`
/// (kg/m³) at each particle's reference position x (m).
///
/// Errors: [`SeedError::TooMany`] for a lattice past [`MAX_NODES`]; [`SeedError::NoSolid`]
/// when no solid node lies within L + 1 nodes of the fluid.
pub fn seed_solid<const D: usize>(
    space: &PoreSpace<'_, D>,
    seeding: &Seeding<D>,
    density: &(dyn Fn([f64; D]) -> f64 + Sync),
) -> Result<SolidSeeding<D>, SeedError> {
    let (dx, layers) = (seeding.spacing, seeding.wall_layers);
    let domain = &space.domain;
    let reach = layers + 1;
    let periodic: [bool; D] = std::array::from_fn(|i| domain.periodic[i]);
    let pad: [usize; D] = std::array::from_fn(|i| if periodic[i] { 0 } else { reach });
    let dims: [usize; D] = std::array::from_fn(|i| (domain.size(i) / dx).round() as usize + 2 * pad[i]);
    let nodes: u128 = dims.iter().map(|&n| n as u128).product();
    if nodes > MAX_NODES as u128 {
        return Err(SeedError::TooMany { nodes, limit: MAX_NODES });
    }
    let nodes = nodes as usize;
    let strides = std::array::from_fn(|i| dims[..i].iter().product());
    let lattice = Lattice { dims, pad, strides, periodic };
    let position = |c: [usize; D]| -> [f64; D] {
        std::array::from_fn(|i| domain.min[i] + (c[i] as f64 - pad[i] as f64 + 0.5) * dx)
    };
    let solid: Vec<bool> = (0..nodes).into_par_iter().map(|k| space.is_solid(position(lattice.coords(k)))).collect();
    let stencil = neighbours::<D>();

    // Depth by levels: a node gets level d when a neighbour has d − 1 (fluid: 0).
    const DEEP: u8 = u8::MAX;
    let mut depth: Vec<u8> = (0..nodes)
        .into_par_iter()
        .map(|k| {
            let c = lattice.coords(k);
            if !solid[k] && !lattice.outside(&c) {
                0
            } else {
                DEEP
            }
        })
        .collect();
    for level in 1..=reach as u8 {
        let next: Vec<u8> = (0..nodes)
            .into_par_iter()
            .map(|k| {
                if depth[k] != DEEP || !solid[k] {
                    return depth[k];
                }
                let c = lattice.coords(k);
                let near = stencil.iter().any(|o| lattice.offset(&c, o).is_some_and(|j| depth[j] == level - 1));
                if near {
                    level
                } else {
                    DEEP
                }
            })
            .collect();
        depth = next;
    }

    // Grains: components of the solid nodes (forward half of the stencil suffices).
    let mut parent: Vec<u32> = (0..nodes as u32).collect();
    let forward: Vec<[isize; D]> =
        stencil.iter().copied().filter(|o| o.iter().rev().find(|&&x| x != 0).is_some_and(|&x| x > 0)).collect();
    for k in 0..nodes {
        if !solid[k] {
            continue;
        }
        let c = lattice.coords(k);
        for o in &forward {
            if let Some(j) = lattice.offset(&c, o).filter(|&j| solid[j]) {
                let (a, b) = (root(&mut parent, k as u32), root(&mut parent, j as u32));
                if a != b {
                    parent[a.max(b) as usize] = a.min(b);
                }
            }
        }
    }
    let mut frame = vec![false; nodes];
    for k in 0..nodes {
        if solid[k] && lattice.outside(&lattice.coords(k)) {
            let r = root(&mut parent, k as u32) as usize;
            frame[r] = true;
        }
    }

    // The particles, in lattice order; grain ids compacted in order of first appearance.
    let beyond_mirror = |p: [f64; D]| space.reflect(p).1 != 0;
    let next_to_mirror = |c: &[usize; D]| -> [bool; D] {
        std::array::from_fn(|i| space.mirror[i] && !periodic[i] && (c[i] == pad[i] || c[i] + 1 == dims[i] - pad[i]))
    };
    let mut grain_id = std::collections::HashMap::<u32, (u32, bool)>::new();
    let mut particles = SolidParticles::<D>::default();
    let mut left_out_of = std::collections::HashMap::<u32, usize>::new();
    let volume = dx.powi(D as i32);
    for k in 0..nodes {
        if !solid[k] {
            continue;
        }
        let c = lattice.coords(k);
        let p = position(c);
        if beyond_mirror(p) {
            continue;
        }
        let r = root(&mut parent, k as u32);
        let is_frame = frame[r as usize];
        let d = depth[k];
        if is_frame && d as usize > reach {
            *left_out_of.entry(r).or_insert(0) += 1;
            continue;
        }
        let n = grain_id.len() as u32;
        let (g, _) = *grain_id.entry(r).or_insert((n, is_frame));
        particles.positions.push(p);
        particles.density.push(density(p));
        particles.volume.push(volume);
        particles.grain.push(g);
        particles.clamped.push(is_frame && d as usize == reach);
        particles.held_axes.push(if is_frame { next_to_mirror(&c) } else { [false; D] });
    }
    if particles.is_empty() {
        return Err(SeedError::NoSolid { spacing: dx });
    }
    let mut holds = vec![FrameHold::<D>::default(); grain_id.len()];
    for i in 0..particles.len() {
        let h = &mut holds[particles.grain[i] as usize];
        h.clamps += particles.clamped[i] as usize;
        h.nodes += 1;
        for (plane, &held) in h.planes.iter_mut().zip(&particles.held_axes[i]) {
            *plane |= held;
        }
    }
    for (r, &n) in &left_out_of {
        if let Some(&(g, _)) = grain_id.get(r) {
            holds[g as usize].nodes += n;
        }
    }
    let held_on_planes: Vec<bool> = holds.iter().map(|h| !h.clamps_hold(&dims)).collect();
    for i in 0..particles.len() {
        if held_on_planes[particles.grain[i] as usize] && particles.held_axes[i].iter().any(|&h| h) {
            particles.clamped[i] = true;
        }
    }
    let left_out = left_out_of.values().sum();
    let floating_grains = grain_id.values().filter(|(_, f)| !f).count();
    let fixed_walls = seeding.walls.as_ref().and_then(|w| {
        let keep: Vec<usize> = (0..w.len()).filter(|&i| beyond_mirror(w[i])).collect();
        (!keep.is_empty()).then(|| WallParticles {
            positions: keep.iter().map(|&i| w[i]).collect(),
            velocities: None,
            mirror: seeding.wall_mirror.as_ref().map(|m| keep.iter().map(|&i| m[i]).collect()),
        })
    });
    let counts = SolidCounts {
        grains: grain_id.len(),
        floating_grains,
        particles: particles.len(),
        clamped: particles.clamped.iter().filter(|&&c| c).count(),
        on_symmetry_plane: particles
            .held_axes
            .iter()
            .zip(&particles.clamped)
            .filter(|(h, &c)| !c && h.iter().any(|&x| x))
            .count(),
        left_out,
        fixed_walls: fixed_walls.as_ref().map_or(0, |w| w.positions.len()),
    };
    Ok(SolidSeeding { particles, fixed_walls, counts })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::geometry::Occupancy;
    use crate::scene::seed;
    use crate::Domain;

    /// Solid below `floor` (m) and inside a disk of `radius` at `centre` (m).
    struct FloorAndDisk {
        floor: f64,
        centre: [f64; 2],
        radius: f64,
    }

    impl Occupancy<2> for FloorAndDisk {
        fn is_solid(&self, p: [f64; 2]) -> bool {
            let r2 = (p[0] - self.centre[0]).powi(2) + (p[1] - self.centre[1]).powi(2);
            p[1] < self.floor || r2 < self.radius * self.radius
        }
    }

    fn solid_of(g: &FloorAndDisk) -> SolidSeeding<2> {
        // 1 m × 1 m, periodic in x, walled in y; Δx = 0.1 m, support 0.3 m: L = 3 layers.
        let space = PoreSpace::new(Domain::new([1.0, 1.0], [true, false]).unwrap(), g);
        let seeding = seed(&space, 0.1, 0.3).unwrap();
        assert_eq!(seeding.wall_layers, 3);
        seed_solid(&space, &seeding, &|p| 2000.0 + p[1]).unwrap()
    }

    #[test]
    fn walls_are_clamped_at_depth_l_plus_1_and_a_disk_floats_whole() {
        // Disk of radius 0.2 m at the centre: the nodes (i + ½) 0.1 within it, all kept.
        let g = FloorAndDisk { floor: 0.0, centre: [0.5, 0.5], radius: 0.2 };
        let s = solid_of(&g);
        let disk =
            (0..100).filter(|k| g.is_solid([(k % 10) as f64 * 0.1 + 0.05, (k / 10) as f64 * 0.1 + 0.05])).count();
        assert_eq!(disk, 12);
        // Two walls of 4 rows × 10 columns beyond the faces (depths 1–4), the 4th row clamped.
        assert_eq!(
            s.counts,
            SolidCounts {
                grains: 3,
                floating_grains: 1,
                particles: 80 + disk,
                clamped: 20,
                on_symmetry_plane: 0,
                left_out: 0,
                fixed_walls: 0
            }
        );
        let p = &s.particles;
        let in_disk: Vec<usize> = (0..p.len()).filter(|&i| (0.0..1.0).contains(&p.positions[i][1])).collect();
        assert_eq!(in_disk.len(), disk);
        let g0 = p.grain[in_disk[0]];
        assert!(in_disk.iter().all(|&i| p.grain[i] == g0 && !p.clamped[i]), "the disk is one free grain");
        for i in 0..p.len() {
            let y = p.positions[i][1];
            let deepest = !(-0.3..=1.3).contains(&y);
            assert_eq!(p.clamped[i], deepest, "particle at y = {y}");
            assert!((p.density[i] - (2000.0 + y)).abs() < 1e-12 && (p.volume[i] - 0.01).abs() < 1e-15);
        }
    }

    #[test]
    fn frame_on_a_symmetry_plane_holds_only_its_normal_displacement() {
        // x periodic, mirror faces at y = 0 and 1. A slab x < 0.8 meets both planes; its
        // reflection continues it, so it is frame. Depths from the fluid (x = 0.85, 0.95, and
        // across x = 0): 1 2 3 4 4 3 2 1 by column, so the columns x = 0.35, 0.45 (depth L + 1 = 4)
        // are clamped and the rest elastic; on the planes (rows y = 0.05, 0.95) they hold y only.
        struct Slab;
        impl Occupancy<2> for Slab {
            fn is_solid(&self, p: [f64; 2]) -> bool {
                p[0] < 0.8
            }
        }
        let domain = Domain::new([1.0, 1.0], [true, false]).unwrap();
        let space = PoreSpace::new(domain.clone(), &Slab).with_mirror_faces([false, true]);
        let s = seed_solid(&space, &seed(&space, 0.1, 0.3).unwrap(), &|_| 2000.0).unwrap();
        let c = s.counts;
        assert_eq!((c.grains, c.floating_grains, c.particles, c.clamped, c.on_symmetry_plane), (1, 0, 80, 20, 12));
        assert!(c.fixed_walls > 0, "the reflected solid stays fixed wall");
        let p = &s.particles;
        for i in 0..p.len() {
            let [x, y] = p.positions[i];
            assert_eq!(p.clamped[i], (0.3..0.5).contains(&x), "particle at {x}, {y}");
            assert_eq!(p.held_axes[i], [false, !(0.1..0.9).contains(&y)], "particle at {x}, {y}");
        }
        // A floor y < 0.2 on the plane y = 0 has no depth-4 node: slipping it would slide
        // freely, so its row on the plane is clamped.
        let floor = FloorAndDisk { floor: 0.2, centre: [0.5, 0.5], radius: 0.0 };
        let space = PoreSpace::new(domain, &floor).with_mirror_faces([false, true]);
        let s = seed_solid(&space, &seed(&space, 0.1, 0.3).unwrap(), &|_| 2000.0).unwrap();
        let c = s.counts;
        assert_eq!((c.grains, c.particles, c.clamped, c.on_symmetry_plane), (1, 20, 10, 0));
        assert!(s.particles.clamped.iter().zip(&s.particles.positions).all(|(&cl, x)| cl == (x[1] < 0.1)));
    }

    #[test]
    fn a_frame_its_clamps_hold_thinly_is_held_on_its_planes() {
        // 2 m × 1 m, x periodic (20 nodes), mirror faces at y = 0 and 1: a floor y < 0.2 with a
        // block 0.6 ≤ x < 1.3, y < 0.5 on it. Only the block's nodes (0.95, 0.05) and (0.95,
        // 0.15) lie 4 nodes (L + 1) from the fluid: 2 clamps against the frame's mean
        // cross-section normal to x, 61 nodes / 20 = 3.05. Its translation along x (no plane
        // holds it) would hang on them, so its 20 nodes on the plane y = 0 are clamped.
        struct FloorAndBlock;
        impl Occupancy<2> for FloorAndBlock {
            fn is_solid(&self, p: [f64; 2]) -> bool {
                p[1] < 0.2 || ((0.6..1.3).contains(&p[0]) && p[1] < 0.5)
            }
        }
        let space = PoreSpace::new(Domain::new([2.0, 1.0], [true, false]).unwrap(), &FloorAndBlock)
            .with_mirror_faces([false, true]);
        let s = seed_solid(&space, &seed(&space, 0.1, 0.3).unwrap(), &|_| 2000.0).unwrap();
        let c = s.counts;
        assert_eq!((c.grains, c.particles, c.left_out, c.on_symmetry_plane), (1, 61, 0, 0));
        let p = &s.particles;
        let deep = |x: &[f64; 2]| (x[0] - 0.95).abs() < 1e-9 && x[1] < 0.2;
        assert!((0..p.len()).all(|i| p.clamped[i] == (p.positions[i][1] < 0.1 || deep(&p.positions[i]))));
        assert_eq!(c.clamped, 21, "the 20 plane nodes and the deep node above the plane");
    }

    #[test]
    fn thick_frame_solid_is_left_out_beyond_l_plus_1() {
        // Solid below y = 0.5 joins the bottom wall: depths 1–4 kept (4th clamped), the 5th
        // in-box row and the 4 rows beyond the face left out.
        let s = solid_of(&FloorAndDisk { floor: 0.5, centre: [0.5, 0.5], radius: 0.0 });
        assert_eq!(
            s.counts,
            SolidCounts {
                grains: 2,
                floating_grains: 0,
                particles: 80,
                clamped: 20,
                on_symmetry_plane: 0,
                left_out: 50,
                fixed_walls: 0
            }
        );
    }
}

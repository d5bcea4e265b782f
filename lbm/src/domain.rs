//! The lattice a permeability run works on: the image's pore voxels (one lattice node each)
//! plus `buffer` all-fluid layers before and after the image along the flow axis, periodic
//! along that axis, and for every node and direction the link its population arrives by
//! ([`Domain::link`], the table the in-place AA streaming of the `stream` module follows).
//!
//! Boundaries are encoded in that link table, so the time loop has no special cases:
//! - a solid voxel (or a pore voxel in a cluster cut off from the flow, see below) next to a
//!   node gives halfway bounce-back: the population returns reversed to the node it left;
//! - so does a diagonal link between two pore voxels that share only an edge, both voxels
//!   beside that edge being solid: voxels are cubes, and two that meet at an edge have no open
//!   area between them (the network's throats are face interfaces for the same reason).
//!   Without this, D3Q19 streamed through such edges: a staircase of 2 × 2 bars joined only at
//!   edges came out at k = 3.8 mD (1 µm voxels) and a 4³ checkerboard of pore voxels at 45 mD,
//!   where the voxel image's Stokes flow is zero;
//! - the lateral faces of the image are mirror planes ([`Lateral::Mirror`], free slip: the
//!   sample continues as its mirror image, the convention of `poresph network`) or no-slip walls
//!   ([`Lateral::Wall`], bounce-back);
//! - along the flow axis the lattice wraps around, so the outlet buffer feeds the inlet
//!   buffer. With `buffer = 0` the image itself is taken as one period (exact for periodic
//!   samples such as sphere lattices of whole cells);
//! - the solid parts of the two end faces are free-slip for the buffer fluid (specular
//!   reflection on oblique links, [`Layout::face_mirror_source`]), so the buffers are
//!   reservoirs of nearly uniform pressure, the face condition of `poresph network`. (No-slip
//!   end faces would make the wrapped buffer a slab between two walls that every sideways
//!   move from outlet to inlet must cross, and k would depend on the buffer's length.)
//!
//! Pore voxels not reachable from the first lattice layer through D3Q19 links (isolated pores)
//! carry no flow and are dropped: they are treated as solid.

use crate::error::LbmError;
use crate::lattice::{opposite, reflected, C, Q};
use poresph_network::grid::{Axis, Grid};
use std::collections::VecDeque;

/// What the lateral faces of the image (those parallel to the flow axis) are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Lateral {
    /// Free-slip mirror planes (specular reflection). Default.
    Mirror,
    /// No-slip walls (halfway bounce-back).
    Wall,
}

impl std::str::FromStr for Lateral {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "mirror" => Ok(Lateral::Mirror),
            "wall" => Ok(Lateral::Wall),
            other => Err(format!("unknown lateral boundary '{other}' (expected mirror or wall)")),
        }
    }
}

/// The fluid nodes of the extended lattice and their streaming table.
pub struct Domain {
    /// Number of fluid nodes N.
    pub nodes: usize,
    /// `link[n·Q + i]`: the population that arrives at node `n` in direction `i` leaves node
    /// `m` in direction `j` (`m = n` and `j = opposite(i)` for bounce-back; `j` the mirror
    /// image of `i` at a mirror plane); the entry is the slot `m·Q + opposite(j)`, where the
    /// AA pattern keeps that population between an even and an odd step (see the `stream`
    /// module). Plain bulk link: `m = n − cᵢ`, slot `m·Q + opposite(i)`;
    /// bounce-back: slot `n·Q + i`.
    ///
    /// Invariant (checked when built, relied on by the in-place update): the table is an
    /// involution of `0 … N·Q − 1`, `link[link[s]] = s`, because every link is reversible
    /// (the reversed population runs the same link backwards: bounce-back, mirrors and
    /// periodic wrap all are). Hence the 19 slots a node touches in an odd step,
    /// `link[n·Q .. n·Q + Q]`, are touched by no other node.
    pub link: Vec<u32>,
    /// Layer of each node along the flow axis, 0 … `buffer + len + buffer − 1`.
    pub layer: Vec<u32>,
    /// Linear index (C order, x fastest) of each node's image voxel; `u32::MAX` for buffer
    /// nodes.
    pub voxel: Vec<u32>,
    /// Flow axis.
    pub axis: Axis,
    /// Buffer layers on each side of the image.
    pub buffer: usize,
    /// Image extent along the flow axis (voxels).
    pub len: usize,
    /// Image cross-section normal to the flow axis (voxels²), solid included.
    pub area: usize,
    /// Pore voxels of the image dropped because no D3Q19 path (solid edges blocked, module docs) links them to the flow.
    pub dropped: usize,
    /// Whether a D3Q19 path through the image links its inlet face to its outlet face.
    pub percolating: bool,
}

/// The extended box (image plus buffers) before fluid nodes are numbered.
struct Layout {
    /// Extents `[nx, ny, nz]` including the buffers.
    ext: [usize; 3],
    /// Flow axis as an `[x, y, z]` position.
    a: usize,
    lateral: Lateral,
    /// Buffer layers on each side; the image occupies layers `buffer … buffer + len − 1`.
    buffer: usize,
    len: usize,
    /// Pore voxel or buffer, by linear index (x fastest).
    fluid: Vec<bool>,
}

impl Layout {
    fn total(&self) -> usize {
        self.ext.iter().product()
    }

    fn lin(&self, p: [usize; 3]) -> usize {
        (p[2] * self.ext[1] + p[1]) * self.ext[0] + p[0]
    }

    fn coords(&self, i: usize) -> [usize; 3] {
        [i % self.ext[0], (i / self.ext[0]) % self.ext[1], i / (self.ext[0] * self.ext[1])]
    }

    /// Where the population arriving at `p` in direction `i` was before streaming: the node
    /// and the direction it had there; `None` means bounce-back at `p`.
    fn source(&self, p: [usize; 3], i: usize) -> Option<([usize; 3], usize)> {
        let (s, flip) = self.straight_source(p, i)?;
        if self.fluid[self.lin(s)] {
            return (!self.crosses_solid_edge(p, i)).then(|| (s, reflected(i, flip)));
        }
        self.face_mirror_source(p, i, s, flip)
    }

    /// True when the diagonal link `i` into `p` runs along an edge between two solid voxels:
    /// both nodes the link's two axis-aligned parts lead to from `p` are solid (module docs).
    /// The reversed link has the same two flanking voxels, so the choice keeps the link table
    /// an involution.
    fn crosses_solid_edge(&self, p: [usize; 3], i: usize) -> bool {
        if C[i].iter().filter(|&&v| v != 0).count() != 2 {
            return false;
        }
        (0..3).filter(|&k| C[i][k] != 0).all(|k| {
            let mut c = [0; 3];
            c[k] = C[i][k];
            let j = (1..Q).find(|&j| C[j] == c).expect("D3Q19 holds every axis direction");
            self.straight_source(p, j).is_some_and(|(f, _)| !self.fluid[self.lin(f)])
        })
    }

    /// The node `p − cᵢ` (wrapped along the flow axis, mirrored at lateral mirror faces) and
    /// which components of the direction the mirrors flipped; `None` past a lateral wall.
    fn straight_source(&self, p: [usize; 3], i: usize) -> Option<([usize; 3], [bool; 3])> {
        let mut s = [0usize; 3];
        let mut flip = [false; 3];
        for k in 0..3 {
            let v = p[k] as i64 - C[i][k] as i64;
            let n = self.ext[k] as i64;
            s[k] = if k == self.a {
                v.rem_euclid(n) as usize
            } else if v < 0 || v >= n {
                if self.lateral == Lateral::Wall {
                    return None;
                }
                flip[k] = true;
                // Mirror plane half a voxel outside the face: −1 ↦ 0, n ↦ n − 1.
                (if v < 0 { -1 - v } else { 2 * n - 1 - v }) as usize
            } else {
                v as usize
            };
        }
        Some((s, flip))
    }

    /// The end faces of the image are free-slip for the buffer (module docs): a population
    /// that reaches a buffer node `p` next to an end face on an oblique link out of a solid
    /// face voxel `s` is the mirror image, across the face plane, of one that left the buffer
    /// node beside `p` towards the face — when the face voxel under `p` is solid as well, so
    /// that the link crosses the face plane on solid both sides and the reversed link makes
    /// the same choice (the link table stays an involution). Anything else is bounce-back.
    fn face_mirror_source(
        &self,
        p: [usize; 3],
        i: usize,
        s: [usize; 3],
        flip: [bool; 3],
    ) -> Option<([usize; 3], usize)> {
        let a = self.a;
        let (first, last) = (self.buffer, self.buffer + self.len - 1);
        let leaves_face = (p[a] + 1 == first && s[a] == first) || (p[a] == last + 1 && s[a] == last);
        let oblique = (0..3).any(|k| k != a && C[i][k] != 0);
        if self.buffer == 0 || !leaves_face || !oblique {
            return None;
        }
        let mut under = p;
        under[a] = s[a];
        if self.fluid[self.lin(under)] {
            return None;
        }
        let mut m = s;
        m[a] = p[a];
        let mut flip = flip;
        flip[a] = true;
        Some((m, reflected(i, flip)))
    }

    /// Breadth-first search over D3Q19 links from the fluid nodes `start` selects, following
    /// the links `step(from, to)` admits; returns the visited set.
    fn reach(&self, start: impl Fn([usize; 3]) -> bool, step: impl Fn([usize; 3], [usize; 3]) -> bool) -> Vec<bool> {
        let mut seen = vec![false; self.total()];
        let mut queue: VecDeque<usize> =
            (0..self.total()).filter(|&i| self.fluid[i] && start(self.coords(i))).collect();
        for &i in &queue {
            seen[i] = true;
        }
        while let Some(i) = queue.pop_front() {
            let p = self.coords(i);
            for dir in 1..Q {
                if let Some((s, _)) = self.source(p, dir) {
                    let j = self.lin(s);
                    if !seen[j] && step(p, s) {
                        seen[j] = true;
                        queue.push_back(j);
                    }
                }
            }
        }
        seen
    }
}

impl Domain {
    /// Builds the lattice for flow along `axis`. `mask` is `true` on pore voxels.
    /// Err if the lattice has more populations than a `u32` streaming index can address
    /// (about 226 million fluid nodes), checked for the buffer layers before anything is
    /// allocated.
    pub fn new(mask: &Grid<bool>, axis: Axis, buffer: usize, lateral: Lateral) -> Result<Domain, LbmError> {
        let d = mask.dims();
        let a = axis.xyz_index();
        let img = [d.nx, d.ny, d.nz];
        let len = img[a];
        let area = img.iter().product::<usize>() / len;
        // The buffer layers are all fluid: refuse too many before allocating the box for them.
        let buffer_nodes = buffer.checked_mul(2).and_then(|b| b.checked_mul(area)).unwrap_or(usize::MAX);
        if buffer_nodes.checked_mul(Q).is_none_or(|n| n > u32::MAX as usize) {
            return Err(LbmError::TooLarge { nodes: buffer_nodes });
        }
        let mut ext = img;
        ext[a] += 2 * buffer;
        let mut lay = Layout { ext, a, lateral, buffer, len, fluid: Vec::new() };
        lay.fluid = (0..lay.total())
            .map(|i| {
                let mut p = lay.coords(i);
                if p[a] < buffer || p[a] >= buffer + len {
                    return true;
                }
                p[a] -= buffer;
                *mask.get(p[2], p[1], p[0])
            })
            .collect();

        // Keep what the first lattice layer reaches; with a buffer that is everything linked
        // to either face.
        let keep = lay.reach(|p| p[a] == 0, |_, _| true);
        let dropped = (0..lay.total()).filter(|&i| lay.fluid[i] && !keep[i]).count();
        // Inlet face to outlet face inside the image: no wrap-around step, no buffer node.
        let inside = |p: [usize; 3]| p[a] >= buffer && p[a] < buffer + len;
        let through = lay.reach(|p| p[a] == buffer, |p, s| inside(s) && (p[a] as i64 - s[a] as i64).abs() <= 1);
        let percolating = (0..lay.total()).any(|i| through[i] && lay.coords(i)[a] == buffer + len - 1);

        let mut id = vec![u32::MAX; lay.total()];
        let mut nodes = 0usize;
        for (i, k) in keep.iter().enumerate() {
            if *k {
                id[i] = nodes as u32;
                nodes += 1;
            }
        }
        if nodes.checked_mul(Q).is_none_or(|n| n > u32::MAX as usize) {
            return Err(LbmError::TooLarge { nodes });
        }
        let mut link = Vec::with_capacity(nodes * Q);
        let mut layer = Vec::with_capacity(nodes);
        let mut voxel = Vec::with_capacity(nodes);
        for i in (0..lay.total()).filter(|&i| keep[i]) {
            let p = lay.coords(i);
            let n = id[i] as usize;
            layer.push(p[a] as u32);
            voxel.push(if p[a] < buffer || p[a] >= buffer + len {
                u32::MAX
            } else {
                let mut q = p;
                q[a] -= buffer;
                ((q[2] * img[1] + q[1]) * img[0] + q[0]) as u32
            });
            for dir in 0..Q {
                let slot = match lay.source(p, dir) {
                    Some((s, j)) if keep[lay.lin(s)] => id[lay.lin(s)] as usize * Q + opposite(j),
                    _ => n * Q + dir,
                };
                link.push(slot as u32);
            }
        }
        // The in-place update's freedom from data races rests on this; a failure is a bug in
        // `source`, not bad input.
        assert!(
            link.iter().enumerate().all(|(s, &t)| link[t as usize] as usize == s),
            "lattice link table is not an involution"
        );
        Ok(Domain { nodes, link, layer, voxel, axis, buffer, len, area, dropped, percolating })
    }
}

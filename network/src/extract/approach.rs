//! The approach to a throat inside each of its pores: the pore region cut by the level sets
//! of a distance from the window.
//!
//! For each throat and each of its two pores (and for each face contact, from the pore's
//! voxels in the face layer), the voxels of the pore's region are levelled by their graph
//! distance inside the region from the pore's voxels on the interface (the face layer, level
//! 0): a breadth-first search over the voxels' faces, the only way between voxels that current
//! and flow take. The cut between levels k and k + 1 is a set of open voxel faces, F_k of them
//! (voxel²): the area of the approach at distance k + ½ from the window. The cuts follow the
//! approach itself: from a small window the pore space opens as fast as the walls beside the
//! window let it, which a cone from the window to the pore's mean section does not see.
//!
//! What the cuts bound (Nash-Williams 1959): on the voxels' face network (unit conductance per
//! open face, the direct electrical solve's), the cuts are disjoint sets of edges that each
//! separate the face layer from the levels beyond, so the resistance from the face layer to
//! level n is at least Σ_{k<n} 1/F_k. [`conductance`](crate::conductance) charges each pore side of a
//! conduit at least that out to the side's length.
//!
//! Graph distance on the faces is integer and exact, so the cuts are invariant under the
//! lattice's rotations and reflections. Only faces between voxels of the same region count:
//! the approach is the pore's own.
//!
//! Cost: one search per conduit side over the pore's bounding box, out to the side's length;
//! pores in parallel.

use super::throats::FacePair;
use super::{FaceContact, Pores, Throats};
use crate::grid::Grid;
use crate::watershed::Regions;
use rayon::prelude::*;

/// One cut of an approach (module docs): the open faces between two levels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cut {
    /// Number of faces, F (voxel²).
    pub area: f64,
    /// Its wetted perimeter (voxels): each face's edges along a solid voxel, half an edge for
    /// each of the two voxels beside it (a duct's cut has its section's perimeter).
    pub perimeter: f64,
}

/// Cuts of every conduit side out to its length (module docs): `F_k` (voxel²) between
/// levels k and k + 1 for k = 0, 1, … while k < the side's length, shorter where the region
/// ends nearer. `throats`: `[pore1 side, pore2 side]` per throat (lengths
/// `conduit_lengths[t][0 | 2]`); `contacts`: one per face contact (length to the face layer,
/// [`FaceContact::length`] − ½). `pairs` are the regions' sorted interface faces, those
/// `throats` were measured from ([`face_pairs`](super::throats::face_pairs)).
pub(super) fn cuts(
    mask: &Grid<bool>,
    regions: &Regions,
    pairs: &[FacePair],
    pores: &Pores,
    throats: &Throats,
    contacts: &[FaceContact],
) -> Approaches {
    let (seeds, windows) = interface_voxels(mask, regions, pairs, throats);
    // Each pore's conduit sides.
    let mut by_pore: Vec<Vec<Side>> = vec![Vec::new(); pores.len()];
    for (t, [p1, p2]) in throats.conns.iter().enumerate() {
        by_pore[*p1 as usize].push(Side::Throat(t, 0));
        by_pore[*p2 as usize].push(Side::Throat(t, 1));
    }
    for (c, contact) in contacts.iter().enumerate() {
        by_pore[contact.pore as usize].push(Side::Contact(c));
    }
    let per_pore: Vec<Vec<SideCuts>> = by_pore
        .par_iter()
        .enumerate()
        .map(|(p, sides)| {
            if sides.is_empty() {
                return Vec::new();
            }
            let mut b = PoreBox::new(mask, regions, pores, p);
            let mut level = vec![u32::MAX; b.len()];
            sides
                .iter()
                .map(|&side| match side {
                    Side::Throat(t, k) => {
                        let seeds: Vec<u32> = seeds[t][k].iter().filter_map(|&i| b.local(i)).collect();
                        (side, b.cuts(&seeds, throats.conduit_lengths[t][2 * k].ceil() as u32, &mut level), None)
                    }
                    Side::Contact(c) => {
                        let layer = b.face_layer(contacts[c].face);
                        let k = contacts[c].face.axis.xyz_index();
                        let perimeter: usize = layer.iter().map(|&i| b.walls_at(i as usize, k)).sum();
                        let window = Cut { area: layer.len() as f64, perimeter: perimeter as f64 };
                        let n = (contacts[c].length - 0.5).max(0.0).ceil() as u32;
                        (side, b.cuts(&layer, n, &mut level), Some(window))
                    }
                })
                .collect()
        })
        .collect();
    let mut at_throats = vec![[Vec::new(), Vec::new()]; throats.len()];
    let mut at_contacts = vec![Vec::new(); contacts.len()];
    let mut contact_windows = vec![Cut { area: 0.0, perimeter: 0.0 }; contacts.len()];
    for (side, f, window) in per_pore.into_iter().flatten() {
        match side {
            Side::Throat(t, k) => at_throats[t][k] = f,
            Side::Contact(c) => {
                at_contacts[c] = f;
                contact_windows[c] = window.expect("a contact side carries its window");
            }
        }
    }
    Approaches { throats: at_throats, throat_windows: windows, contacts: at_contacts, contact_windows }
}

/// What [`cuts`] finds, in [`Throats`] and [`FaceContact`] order.
pub(super) struct Approaches {
    /// Each throat's `[pore1 side, pore2 side]` cuts.
    pub throats: Vec<[Vec<Cut>; 2]>,
    /// Each throat's interface as a cut.
    pub throat_windows: Vec<Cut>,
    /// Each face contact's pore-side cuts.
    pub contacts: Vec<Vec<Cut>>,
    /// Each face contact's face-layer voxels as a cut: their count and the walls beside
    /// them, whole edges (the voxel beyond the face is outside the image).
    pub contact_windows: Vec<Cut>,
}

/// A conduit side's cuts, and for a face contact its window too (from the same face layer).
type SideCuts = (Side, Vec<Cut>, Option<Cut>);

/// A conduit side: a throat's (throat, 0 | 1 for its first or second pore) or a face contact's.
#[derive(Clone, Copy)]
enum Side {
    Throat(usize, usize),
    Contact(usize),
}

/// The voxels (global linear index) of each throat's pores across its interface faces,
/// `[pore1's, pore2's]`, sorted and deduplicated, and the interface itself as a cut (its
/// faces, their wetted perimeter as [`Cut::perimeter`] counts it), from the sorted `pairs`,
/// one run of them per throat. (The window's sums are of halves of small integers, exact in
/// any order.)
fn interface_voxels(
    mask: &Grid<bool>,
    regions: &Regions,
    pairs: &[FacePair],
    throats: &Throats,
) -> (Vec<[Vec<usize>; 2]>, Vec<Cut>) {
    let d = regions.grid.dims();
    let [_, ny, nx] = d.zyx();
    let reg = regions.grid.as_slice();
    let stride = [1usize, nx, nx * ny];
    let groups: Vec<&[FacePair]> = pairs.chunk_by(|a, b| a.key == b.key).collect();
    assert_eq!(groups.len(), throats.len(), "one run of interface faces per throat");
    groups
        .par_iter()
        .map(|g| {
            let (mut lo, mut hi) = (Vec::with_capacity(g.len()), Vec::with_capacity(g.len()));
            let mut window = Cut { area: 0.0, perimeter: 0.0 };
            for f in g.iter() {
                let (k, i) = (f.axis as usize, f.i);
                let j = i + stride[k];
                let (vlo, vhi) = if reg[i] < reg[j] { (i, j) } else { (j, i) };
                let (z, y, x) = d.coords(i);
                let at = [x as i64, y as i64, z as i64];
                let mut next_to = at;
                next_to[k] += 1;
                lo.push(vlo);
                hi.push(vhi);
                window.area += 1.0;
                window.perimeter += (walls_beside(mask, at, k) + walls_beside(mask, next_to, k)) as f64 / 2.0;
            }
            for s in [&mut lo, &mut hi] {
                s.sort_unstable();
                s.dedup();
            }
            ([lo, hi], window)
        })
        .unzip()
}

/// Solid voxels among the four in-plane neighbours of voxel `at` ([x, y, z], image
/// coordinates, inside the image) in the plane normal to `axis`: the walls along the edges of
/// its face normal to `axis`. Voxels outside the image are not solid (the image faces are
/// free-slip).
fn walls_beside(mask: &Grid<bool>, at: [i64; 3], axis: usize) -> usize {
    let d = mask.dims();
    let n = [d.nx, d.ny, d.nz];
    let at = at.map(|c| c as usize);
    debug_assert!((0..3).all(|k| at[k] < n[k]), "{at:?} outside the image");
    let stride = [1, n[0], n[0] * n[1]];
    let i = at[0] + at[1] * stride[1] + at[2] * stride[2];
    let data = mask.as_slice();
    let mut count = 0;
    for b in (0..3).filter(|&b| b != axis) {
        count += (at[b] > 0 && !data[i - stride[b]]) as usize;
        count += (at[b] + 1 < n[b] && !data[i + stride[b]]) as usize;
    }
    count
}

/// A pore's bounding box, padded by one voxel on every side, with its region's voxels marked
/// (never the padding's): every box voxel's six neighbours lie at fixed offsets inside the
/// padded box, so a search needs neither a voxel's coordinates nor bounds checks. Local
/// indices are C order in the padded box.
struct PoreBox<'a> {
    mask: &'a Grid<bool>,
    /// Image coordinates `[x, y, z]` of the (unpadded) box's lowest voxel.
    lower: [usize; 3],
    /// Extent `[x, y, z]` of the unpadded box.
    ext: [usize; 3],
    grid_dims: [usize; 3],
    /// Local index steps `[x, y, z]` of the padded box.
    step: [usize; 3],
    inside: Vec<bool>,
    /// [`walls_beside`] of each box voxel per axis, filled on first use (`u8::MAX` until
    /// then): the searches of a pore's sides cross the same faces again and again.
    walls: Vec<[u8; 3]>,
}

impl<'a> PoreBox<'a> {
    fn new(mask: &'a Grid<bool>, regions: &Regions, pores: &Pores, p: usize) -> Self {
        let lower = pores.lower[p];
        let ext = pores.extent[p].map(|e| e as usize);
        let step = [1, ext[0] + 2, (ext[0] + 2) * (ext[1] + 2)];
        let d = regions.grid.dims();
        let reg = regions.grid.as_slice();
        let mut inside = vec![false; step[2] * (ext[2] + 2)];
        for z in 0..ext[2] {
            for y in 0..ext[1] {
                let row = d.index(lower[2] + z, lower[1] + y, lower[0]);
                let out = (z + 1) * step[2] + (y + 1) * step[1] + 1;
                for (o, &r) in inside[out..out + ext[0]].iter_mut().zip(&reg[row..row + ext[0]]) {
                    *o = r == p as u32 + 1;
                }
            }
        }
        let [nz, ny, nx] = d.zyx();
        let walls = vec![[u8::MAX; 3]; inside.len()];
        PoreBox { mask, lower, ext, grid_dims: [nx, ny, nz], step, inside, walls }
    }

    /// Local index of the voxel at unpadded box coordinates `c` (`[x, y, z]`).
    fn at(&self, c: [usize; 3]) -> usize {
        (c[2] + 1) * self.step[2] + (c[1] + 1) * self.step[1] + c[0] + 1
    }

    /// [`walls_beside`] of local voxel `i` normal to `axis`, remembered.
    fn walls_at(&mut self, i: usize, axis: usize) -> usize {
        if self.walls[i][axis] == u8::MAX {
            self.walls[i][axis] = walls_beside(self.mask, self.global(i), axis) as u8;
        }
        self.walls[i][axis] as usize
    }

    fn len(&self) -> usize {
        self.inside.len()
    }

    /// Image coordinates [x, y, z] of local voxel `i` (inside the unpadded box).
    fn global(&self, i: usize) -> [i64; 3] {
        let c = [i % self.step[1], (i % self.step[2]) / self.step[1], i / self.step[2]];
        [0, 1, 2].map(|k| (self.lower[k] + c[k] - 1) as i64)
    }

    /// Local index of global voxel `i`, if it lies in the box.
    fn local(&self, i: usize) -> Option<u32> {
        let [nx, ny, _] = self.grid_dims;
        let c = [i % nx, (i / nx) % ny, i / (nx * ny)];
        let mut l = [0usize; 3];
        for k in 0..3 {
            l[k] = c[k].checked_sub(self.lower[k]).filter(|&v| v < self.ext[k])?;
        }
        Some(self.at(l) as u32)
    }

    /// Local indices of the box's region voxels in the image's face layer `face`.
    fn face_layer(&self, face: super::Face) -> Vec<u32> {
        let k = face.axis.xyz_index();
        let at = if face.high { self.grid_dims[k] - 1 } else { 0 };
        let Some(local) = at.checked_sub(self.lower[k]).filter(|&v| v < self.ext[k]) else {
            return Vec::new();
        };
        let [ex, ey, ez] = self.ext;
        (0..ez)
            .flat_map(|z| (0..ey).flat_map(move |y| (0..ex).map(move |x| [x, y, z])))
            .filter(|c| c[k] == local)
            .map(|c| self.at(c))
            .filter(|&i| self.inside[i])
            .map(|i| i as u32)
            .collect()
    }

    /// Cut areas F_0 … F_{n−1} between the levels from `seeds` (local indices, level 0),
    /// module docs; fewer where the region ends. `level` (all `u32::MAX`, box-sized) is a
    /// workspace, left as found.
    fn cuts(&mut self, seeds: &[u32], n: u32, level: &mut [u32]) -> Vec<Cut> {
        let step = self.step;
        let mut visited: Vec<u32> = Vec::new();
        let mut front: Vec<u32> = Vec::new();
        for &s in seeds {
            if level[s as usize] != 0 {
                level[s as usize] = 0;
                visited.push(s);
                front.push(s);
            }
        }
        let mut cuts = Vec::new();
        let mut next = Vec::new();
        for k in 0..n {
            let (mut faces, mut walls) = (0usize, 0usize);
            for &i in &front {
                let i = i as usize;
                for axis in 0..3 {
                    // The padding keeps both neighbours in the box, and outside the region.
                    for q in [i - step[axis], i + step[axis]] {
                        if !self.inside[q] {
                            continue;
                        }
                        if level[q] == u32::MAX {
                            level[q] = k + 1;
                            visited.push(q as u32);
                            next.push(q as u32);
                        }
                        if level[q] == k + 1 {
                            faces += 1;
                            walls += self.walls_at(i, axis) + self.walls_at(q, axis);
                        }
                    }
                }
            }
            if faces == 0 {
                break;
            }
            cuts.push(Cut { area: faces as f64, perimeter: walls as f64 / 2.0 });
            std::mem::swap(&mut front, &mut next);
            next.clear();
        }
        for i in visited {
            level[i as usize] = u32::MAX;
        }
        cuts
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Dims, Grid};

    fn regions_of(d: Dims, f: impl FnMut(usize, usize, usize) -> u32) -> Regions {
        let grid = Grid::from_fn(d, f);
        let count = *grid.as_slice().iter().max().unwrap();
        Regions { grid, count }
    }

    #[test]
    fn a_straight_channel_is_cut_at_its_own_section() {
        // A 3 × 4 duct along x between solid walls, 20 long, cut into two regions at x = 10.
        let d = Dims::new(6, 5, 20).unwrap();
        let pore = |z: usize, y: usize| (1..5).contains(&z) && (1..4).contains(&y);
        let regions = regions_of(d, |z, y, x| {
            if !pore(z, y) {
                0
            } else if x < 10 {
                1
            } else {
                2
            }
        });
        let mask = Grid::from_fn(d, |z, y, _| pore(z, y));
        let dt = crate::distance_transform::distance_transform(&mask);
        let net = super::super::extract(&mask, &dt, &regions);
        // Side length: centroid (x = 4.5) to the interface (9.5), minus the half voxel: 4.5,
        // so five cuts.
        assert_eq!(net.throats.conduit_lengths[0][0], 4.5);
        // Each cut is the duct's section, its perimeter the section's 2 (3 + 4).
        let duct = Cut { area: 12.0, perimeter: 14.0 };
        assert_eq!(net.throats.window[0], duct);
        for side in &net.throats.approach[0] {
            assert_eq!(side, &vec![duct; 5]);
        }
        // The face contacts: x− from pore 1's centroid, 5 − ½ = 4.5 to its face layer.
        let c = net.contacts.iter().find(|c| c.face.axis == crate::grid::Axis::X && !c.face.high).unwrap();
        assert_eq!((&c.approach, c.window), (&vec![duct; 5], duct));
    }

    #[test]
    fn cuts_open_from_a_window_into_a_wide_pore() {
        // A one-voxel window at x = 0 into a 41 × 41 half-space box: the cut at distance
        // k + ½ grows as the hemisphere's 2π (k + ½)² (the levels are half octahedra, crossed
        // by faces of all three directions: 6k² + 10k + 5 faces), far faster than the
        // window's own face.
        let d = Dims::new(41, 41, 14).unwrap();
        let regions = regions_of(d, |z, y, x| match (x, z == 20 && y == 20) {
            (0, true) => 2,
            (0, false) => 0,
            _ => 1,
        });
        let p = Pores {
            volume: vec![0.0; 2],
            centroid: vec![[0.0; 3]; 2],
            inscribed_radius: vec![0.0; 2],
            equivalent_radius: vec![0.0; 2],
            surface_area: vec![0.0; 2],
            faces: vec![0; 2],
            extent: vec![[13.0, 41.0, 41.0], [1.0, 1.0, 1.0]],
            lower: vec![[1, 0, 0], [0, 20, 20]],
            through_faces: vec![[0.0; 3]; 2],
        };
        let t = Throats { conns: vec![[0, 1]], conduit_lengths: vec![[10.0, 1.0, 0.0]], ..Default::default() };
        let mask = Grid::from_fn(d, |_, _, _| true);
        let found = cuts(&mask, &regions, &super::super::throats::face_pairs(&regions), &p, &t, &[]);
        let f: Vec<f64> = found.throats[0][0].iter().map(|c| c.area).collect();
        assert_eq!(f.len(), 10);
        assert_eq!(f[0], 5.0, "the seed's five faces into the pore");
        for (k, &fk) in f.iter().enumerate() {
            assert_eq!(fk, (6 * k * k + 10 * k + 5) as f64, "k = {k}");
            let hemisphere = 2.0 * std::f64::consts::PI * (k as f64 + 0.5).powi(2);
            assert!(k < 4 || (0.95..1.11).contains(&(fk / hemisphere)), "k = {k}: {fk} against {hemisphere}");
        }
    }
}

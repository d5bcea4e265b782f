//! Lubrication floor of every conduit (throats and face contacts) from the exact sections
//! of its pores' voxel layers.
//!
//! A conduit pore₁ → interface → pore₂ is cut, normal to the throat's axis, into the voxel
//! layers of each pore's region, from the pore centroid's plane to the interface's (a face
//! contact: to the image face). Each layer is solved as a section
//! ([`Section::layer_conductance`]: walls where the voxel across is solid, free-slip where it
//! is pore of another region or outside the image), and R = Σ Δx / S over both sides, Δx the
//! part of each one-voxel layer between the two planes.
//! For a channel carrying its flux Q through every layer, dropping the velocity's axial
//! derivatives and transverse components only lowers the dissipation, and the least
//! dissipation of a slice at flux Q is Q²/S: so Q² R is a lower bound on the dissipation and
//! R on the channel's resistance. Uniform channels lie on it; a pore side charged less than
//! its own layers allow is over-conductive (the series model's cone neck is too short for a
//! gap that opens parabolically, BENCHMARKS.md, "Cylinder arrays").
//! [`ConductanceModel::VoxelStokesFloor`](crate::conductance::ConductanceModel::VoxelStokesFloor)
//! caps the conduits at 1/R.
//!
//! A layer with a wall-free piece (open pore space cut across) resists nothing; R = 0 when
//! every layer is such, and then there is no cap. To keep the cost within the extraction's,
//! layers wider than 4 × the conduit's end section and sides that barely narrow
//! (size ratio ≥ 0.75) are left out; leaving layers out only lowers R.

use super::section::Section;
use super::{from_plane, to_plane, FaceContact, Pores, Throats};
use crate::grid::{Axis, Grid};
use crate::watershed::Regions;
use rayon::prelude::*;

/// Layers wider than `WIDE` × the conduit's end section (throat or face contact) are left out
/// of its sum. Leaving layers out only lowers R, so it stays a floor; a layer of k× the end's
/// area and the same shape adds 1/k² of the end layer's resistance (S ∝ A²), 1/16 here, and
/// the wide layers near a large pore's centre are the costly ones to solve (O(A^1.5)).
const WIDE: f64 = 4.0;

/// Area and 1/S per layer of one pore normal to one axis, for the layers `first ..` in order
/// (1/S is NaN for a layer too wide for every conduit that spans it, not solved).
struct LayerStack {
    first: usize,
    area: Vec<f64>,
    inverse: Vec<f64>,
}

impl LayerStack {
    /// ∫ dx / S between the planes at coordinates `a` and `b` (voxel centres at integers,
    /// layer j spans j ± ½) over the layers of area ≤ `widest`.
    fn resistance(&self, a: f64, b: f64, widest: f64) -> f64 {
        let (lo, hi) = (a.min(b), a.max(b));
        (0..self.inverse.len())
            .map(|k| {
                let j = (self.first + k) as f64;
                let overlap = ((j + 0.5).min(hi) - (j - 0.5).max(lo)).max(0.0);
                if overlap > 0.0 && self.area[k] <= widest {
                    overlap * self.inverse[k]
                } else {
                    0.0
                }
            })
            .sum()
    }
}

/// Layer range `[first, last]` (inclusive) that the planes at `a` and `b` span.
fn span(a: f64, b: f64) -> (usize, usize) {
    let (lo, hi) = (a.min(b), a.max(b));
    ((lo + 0.5).floor().max(0.0) as usize, (hi + 0.5).ceil().max(1.0) as usize - 1)
}

/// Sides whose end section is at least `NARROW`² of the pore's mean section (size ratio
/// ρ = √(A_end / A_pore) ≥ 0.75) get no floor: they have no neck to overcharge. Against the
/// direct solve the series model's conduits at ρ ≥ 0.7 are at or below their resolved
/// conductance on every sample measured (0.61…0.99, BENCHMARKS.md, "Throat by throat"); the
/// overcharged ones (×1.14…2.05) lie below ρ = 0.7. Leaving the wide sides out (again only lowering R)
/// halves the layer solves on blobs 256³ and Ketton 256³ and changes k by < 0.4 % there
/// (BENCHMARKS.md, "The layer floor").
const NARROW: f64 = 0.75;

/// What one pore needs along one axis: the layer range its conduits span and the widest
/// layer any of them counts.
#[derive(Clone, Copy)]
struct Need {
    first: usize,
    last: usize,
    widest: f64,
}

/// One conduit side: the pore, the axis index, the plane the side ends at and the area of the
/// section there (throat or face contact).
#[derive(Clone, Copy)]
struct Side {
    pore: usize,
    axis: usize,
    end: f64,
    end_area: f64,
}

impl Side {
    /// True when the side narrows enough to get a floor (see [`NARROW`]).
    fn narrow(&self, pores: &Pores) -> bool {
        self.end_area < NARROW * NARROW * pores.mean_section(self.pore, Axis::ALL[self.axis])
    }
}

/// R (voxel⁻³, μ = 1) of every throat's conduit and of every face contact's (pore centroid →
/// image face), see module docs.
pub(super) fn conduit_resistances(mask: &Grid<bool>, regions: &Regions, pores: &Pores, throats: &Throats, contacts: &[FaceContact]) -> (Vec<f64>, Vec<f64>) {
    let d = mask.dims();
    let throat_sides = |t: usize| {
        let axis = throats.axis[t].xyz_index();
        throats.conns[t].map(|p| Side { pore: p as usize, axis, end: throats.centroid[t][axis], end_area: throats.area[t] })
    };
    let contact_side = |c: &FaceContact| {
        let end = if c.face.high { d.extent(c.face.axis) as f64 - 0.5 } else { -0.5 };
        Side { pore: c.pore as usize, axis: c.face.axis.xyz_index(), end, end_area: c.area }
    };
    let mut need: Vec<[Option<Need>; 3]> = vec![[None; 3]; pores.len()];
    let sides = (0..throats.len()).flat_map(throat_sides).chain(contacts.iter().map(contact_side));
    for sd in sides.filter(|sd| sd.narrow(pores)) {
        let (first, last) = span(pores.centroid[sd.pore][sd.axis], sd.end);
        let widest = WIDE * sd.end_area;
        let n = &mut need[sd.pore][sd.axis];
        *n = Some(n.map_or(Need { first, last, widest }, |n| Need { first: n.first.min(first), last: n.last.max(last), widest: n.widest.max(widest) }));
    }
    let stacks: Vec<[Option<LayerStack>; 3]> =
        need.par_iter().enumerate().map(|(p, needs)| pore_layers(mask, regions, pores, p, needs)).collect();
    let floor = |sd: Side| match &stacks[sd.pore][sd.axis] {
        Some(s) if sd.narrow(pores) => s.resistance(pores.centroid[sd.pore][sd.axis], sd.end, WIDE * sd.end_area),
        _ => 0.0,
    };
    let throat_r = (0..throats.len()).map(|t| throat_sides(t).into_iter().map(floor).sum()).collect();
    let contact_r = contacts.iter().map(|c| floor(contact_side(c))).collect();
    (throat_r, contact_r)
}

/// The layer stacks of pore `p` for its `needs` (per axis x, y, z), from one scan of its
/// bounding box.
fn pore_layers(mask: &Grid<bool>, regions: &Regions, pores: &Pores, p: usize, needs: &[Option<Need>; 3]) -> [Option<LayerStack>; 3] {
    if needs.iter().all(Option::is_none) {
        return [None, None, None];
    }
    let d = mask.dims();
    let reg = regions.grid.as_slice();
    let (lo, ext) = (pores.lower[p], pores.extent[p].map(|e| e as usize));
    let id = p as u32 + 1;
    let mut voxels: Vec<[usize; 3]> = Vec::new();
    for z in lo[2]..lo[2] + ext[2] {
        for y in lo[1]..lo[1] + ext[1] {
            for x in lo[0]..lo[0] + ext[0] {
                if reg[d.index(z, y, x)] == id {
                    voxels.push([x, y, z]);
                }
            }
        }
    }
    Axis::ALL.map(|axis| {
        let k = axis.xyz_index();
        let need = needs[k]?;
        let mut by_layer: Vec<Vec<[usize; 3]>> = vec![Vec::new(); need.last + 1 - need.first];
        for &c in &voxels {
            if (need.first..=need.last).contains(&c[k]) {
                by_layer[c[k] - need.first].push(c);
            }
        }
        let area: Vec<f64> = by_layer.iter().map(|l| l.len() as f64).collect();
        let inverse = by_layer
            .par_iter()
            .map(|layer| {
                if layer.is_empty() {
                    0.0
                } else if layer.len() as f64 > need.widest {
                    f64::NAN
                } else {
                    1.0 / layer_section(mask, axis, layer).layer_conductance()
                }
            })
            .collect();
        Some(LayerStack { first: need.first, area, inverse })
    })
}

/// The section of one layer of a region, `voxels` its voxels `[x, y, z]`: a wall where the
/// in-plane neighbour is solid inside the image; elsewhere an edge is open or interior (the
/// layer solve does not tell them apart: both are free of walls).
fn layer_section(mask: &Grid<bool>, axis: Axis, voxels: &[[usize; 3]]) -> Section {
    let d = mask.dims();
    let m = mask.as_slice();
    let [nz, ny, nx] = d.zyx().map(|n| n as i32);
    let mut sec = Section::default();
    for &[x, y, z] in voxels {
        let (u, v, w) = to_plane(axis, z, y, x);
        sec.cells.push((u, v));
        sec.walls.push([(u - 1, v), (u + 1, v), (u, v - 1), (u, v + 1)].map(|(a, b)| {
            let (z, y, x) = from_plane(axis, a, b, w);
            let inside = (0..nz).contains(&z) && (0..ny).contains(&y) && (0..nx).contains(&x);
            inside && !m[d.index(z as usize, y as usize, x as usize)]
        }));
    }
    sec
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn span_covers_the_layers_between_two_planes() {
        assert_eq!(span(3.0, 7.5), (3, 7));
        assert_eq!(span(7.5, 3.0), (3, 7));
        assert_eq!(span(2.6, 2.9), (3, 3));
        assert_eq!(span(-0.2, 0.5), (0, 0));
    }

    #[test]
    fn stack_weights_each_layer_by_its_overlap() {
        let s = LayerStack { first: 3, area: vec![9.0, 9.0, 9.0, 20.0, 9.0], inverse: vec![1.0, 2.0, 4.0, f64::NAN, 16.0] };
        // Planes at 3 and 7.5: half of layer 3, layers 4…6 whole, all of layer 7 (6.5…7.5);
        // layer 6 is wider than counted (and not solved).
        assert_eq!(s.resistance(3.0, 7.5, 10.0), 0.5 + 2.0 + 4.0 + 16.0);
        assert_eq!(s.resistance(7.5, 3.0, 10.0), s.resistance(3.0, 7.5, 10.0));
        assert_eq!(s.resistance(4.0, 4.25, 10.0), 0.25 * 2.0);
    }
}


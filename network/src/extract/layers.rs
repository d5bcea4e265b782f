//! Lubrication floor of every conduit (throats and face contacts) from the exact sections
//! of its pores' voxel layers, and the lubrication of the open conduits, which
//! [`ConductanceModel::VoxelStokesLayers`](crate::conductance::ConductanceModel::VoxelStokesLayers)
//! charges by their layers instead of the series model.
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
//! gap that opens parabolically, bench/archive/2026-12-17-cylinder-arrays.md).
//! [`ConductanceModel::VoxelStokesFloor`](crate::conductance::ConductanceModel::VoxelStokesFloor)
//! caps the conduits at 1/R, `VoxelStokesLayers` at 1/(R F) with F the neck penalty of the
//! conduit's walls ([`neck`](super::neck)), which may cap more of them: the bounds below are
//! taken times F.
//!
//! An open conduit, one whose sides do not narrow (see `NARROW`), is not a channel whose
//! walls the series model gets wrong by too short a neck but a passage between two wide pores:
//! the series model charges it as a duct with walls where the pores have none. Its
//! lubrication is the sum over all its layers from the centroids to the throat, each layer
//! wider than its pore's mean section taken as shrunk to it (the pore's other throats share
//! its wide layers), solved converged near the throat (`CONVERGED`). Each of those layers is
//! charged half at the section of each of its two face planes (`face_section`): flow along
//! the axis enters a one-voxel layer only through the faces it shares with the layer before
//! and leaves only through those it shares with the layer after. A step of a staircase wall
//! (a voxel whose neighbour along the axis is solid) is open pore space in the layer, but its
//! face across the flow is a no-slip wall: over the half-layer on that side it is closed (a
//! wall to its neighbours in the section), over the other half open. Charged at the whole
//! layer section over the whole voxel, the open conduits were too conductive by those closed
//! faces, the more the coarser the staircase: Finney 40³ (spheres 5 voxels in radius) −15 %
//! in k by this, Ketton 48³ −0.3 … −4 %, SC c = 0.45 at 24 voxels per cell from +18 % to
//! +6 … +7 % of the converged direct solve of its voxels
//! (bench/archive/2026-12-24-network-shared-sections.md). The floor keeps the layers' whole
//! sections: every plane inside a layer crosses all of it, which is what makes it a lower
//! bound; the face-plane halves are an estimate, not a bound.
//!
//! A layer with a wall-free piece (open pore space cut across) resists nothing; R = 0 when
//! every layer is such, and then there is no cap. An open face contact whose layers all
//! resist nothing is wall-free ([`ConduitLayers::open`] `Some(0)`): the box cut the pore in
//! its open middle, and [`conductance`](crate::conductance) ("Wall-free face contacts")
//! charges it its face layer's half voxel alone. To keep the cost within the extraction's,
//! layers wider than 4 × the conduit's end section and sides that barely narrow
//! (size ratio ≥ 0.75) are left out; leaving layers out only lowers R.
//!
//! Most conduits are not capped: their series resistance 1/g already exceeds R. Each layer
//! first gets a solve-free lower bound on S
//! ([`Section::layer_conductance_lower_bound`], O(A)), hence an upper bound on R; a conduit
//! whose upper bound stays ≤ 1/g gets R = 0 (no cap) and only the layers of the others are
//! solved. On blobs 256³ the bound settled 1772 of 1911 conduits, and 1288 of 19286 layers
//! (2 % of their area) were solved (before the open conduits and the neck penalty). The caps, and so k, are those of solving every layer.
//!
//! The pore bodies of the narrowing throats (both sides) are charged by their own layers
//! ([`ConduitLayers::body`]; why: [`conductance`](crate::conductance), "Pore bodies"): the
//! layers from each pore's centroid plane towards the window, as far as its inscribed radius
//! reaches, each at the floor's own solve-free lower bound on S (whole section), those wider
//! than `WIDE` × the window left out as the floor leaves them. A body's layers are its pore's
//! widest, where a solve costs most (O(A^1.5)) and where the bound is tightest (0.85–0.96 of
//! the layer solve on sections at least three voxels across, tests of
//! [`Section::layer_conductance_lower_bound`]); the floor has computed most of those bounds
//! already. Only a layer on which the bound's trial fields vanish (nowhere two voxels
//! across) is solved, at one level. Solving the bodies' layers instead (at their face planes'
//! sections, every width) cost +29.5 % of a blobs 128³ run's instructions for the same
//! effect on Leopard 50³ x (bench/archive/2026-12-25-network-body-layers.md). A throat's
//! series with those bodies may exceed its magnified-window series, so each cap is decided
//! against the larger of the two.

use super::leaf_memo::SectionWorkspaces;
use super::section::Section;
use super::{to_plane, Network, Pores};
use crate::grid::{Axis, Grid};
use crate::watershed::Regions;
use rayon::prelude::*;

/// Layers wider than `WIDE` × the conduit's end section (throat or face contact) are left out
/// of its sum. Leaving layers out only lowers R, so it stays a floor; a layer of k× the end's
/// area and the same shape adds 1/k² of the end layer's resistance (S ∝ A²), 1/16 here, and
/// the wide layers near a large pore's centre are the costly ones to solve (O(A^1.5)).
const WIDE: f64 = 4.0;

/// Area, 1/S bound and 1/S per layer of one pore normal to one axis, for the layers
/// `first ..` in order. `bound` is 1 / [`Section::layer_conductance_lower_bound`], an upper
/// bound on 1/S from no solve; `exact` is 1 / [`Section::layer_conductance`] for the layers
/// some floor needs exactly, NaN elsewhere (both NaN for a layer too wide for every
/// conduit that spans it); `open` is 1 / [`Section::layer_conductance_converged`] (converged, not
/// a bound) for the layers of open conduits, NaN elsewhere; `body` is 1/S of the layers some
/// narrowing throat's pore body spans (no wider than its `WIDE` × window), S the lower bound
/// or, where that is 0, [`Section::layer_conductance`]; NaN elsewhere.
struct LayerStack {
    first: usize,
    area: Vec<f64>,
    bound: Vec<f64>,
    exact: Vec<f64>,
    open: Vec<f64>,
    body: Vec<f64>,
}

/// What a layer is solved for (bits of the `wanted` flags): a floor (one level, a bound), an
/// open conduit (one level), an open conduit near its end (converged, see [`CONVERGED`]).
const FOR_FLOOR: u8 = 1;
const FOR_OPEN: u8 = 2;
const FOR_OPEN_CONVERGED: u8 = 4;

/// An open conduit's layers no wider than `CONVERGED` × its end section are solved converged
/// ([`Section::layer_conductance_converged`]), the wider ones at one level
/// ([`Section::layer_conductance`], a few per cent above the converged S: +4 % on the SC
/// window layers, +9 % on a staircase disc of radius 6). The narrow layers near the end
/// carry most of the resistance (1/S ∝ 1/A² at a shape), and the converged solve costs
/// about 9× the one-level one. On blobs 256³ this solves 2660 layers converged instead of
/// 8788 (1.2 s instead of 3.4 s) for k within 1 % of converging every layer up to 2 × the end
/// section, and SC c = 0.125 by 3.3 points (bench/archive/2026-12-18-wide-open-conduits.md).
const CONVERGED: f64 = 1.0;

impl LayerStack {
    /// Indices (into the stack) of the layers between the planes at coordinates `a` and `b`
    /// (voxel centres at integers, layer j spans j ± ½) of area ≤ `widest`, with the part of
    /// each that lies between the planes.
    fn between(&self, a: f64, b: f64, widest: f64) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (lo, hi) = (a.min(b), a.max(b));
        (0..self.area.len()).filter_map(move |k| {
            let j = (self.first + k) as f64;
            let overlap = ((j + 0.5).min(hi) - (j - 0.5).max(lo)).max(0.0);
            (overlap > 0.0 && self.area[k] <= widest).then_some((k, overlap))
        })
    }

    /// ∫ dx / S between the planes at `a` and `b` over the layers of area ≤ `widest`, with
    /// 1/S from `inverse` (`bound` or `exact`).
    fn resistance(&self, a: f64, b: f64, widest: f64, inverse: &[f64]) -> f64 {
        self.between(a, b, widest).map(|(k, overlap)| overlap * inverse[k]).sum()
    }
}

/// Layer range `[first, last]` (inclusive) that the planes at `a` and `b` span.
fn span(a: f64, b: f64) -> (usize, usize) {
    let (lo, hi) = (a.min(b), a.max(b));
    ((lo + 0.5).floor().max(0.0) as usize, (hi + 0.5).ceil().max(1.0) as usize - 1)
}

/// Sides whose end section is at least `NARROW`² of the pore's mean section (size ratio
/// ρ = √(A_end / A_pore) ≥ 0.75) get no floor: they have no neck to overcharge; a conduit with
/// no other sides is open (module docs). Against the
/// direct solve the series model's conduits at ρ ≥ 0.7 are at or below their resolved
/// conductance on every sample measured (0.61…0.99, bench/archive/2026-12-17-layer-floor.md); the
/// overcharged ones (×1.14…2.05) lie below ρ = 0.7. Leaving the wide sides out (again only lowering R)
/// halves the layer solves on blobs 256³ and Ketton 256³ and changes k by < 0.4 % there
/// (bench/archive/2026-12-17-layer-floor.md).
const NARROW: f64 = 0.75;

/// What one pore needs along one axis: the layer range its conduits span, the widest
/// layer a narrowing one counts for its floor (layers wider get no bound; open conduits read
/// none) and the layer range its narrowing throats' pore bodies span (see [`body_planes`]).
#[derive(Clone, Copy)]
struct Need {
    first: usize,
    last: usize,
    widest: f64,
    body: Option<(usize, usize)>,
}

impl Need {
    /// The need of both `self` and `other`.
    fn union(self, other: Need) -> Need {
        let body = match (self.body, other.body) {
            (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.max(b.1))),
            (a, b) => a.or(b),
        };
        Need {
            first: self.first.min(other.first),
            last: self.last.max(other.last),
            widest: self.widest.max(other.widest),
            body,
        }
    }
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

    /// The side's layer stack among `stacks` and the two planes [`LayerStack::between`] takes
    /// (pore centroid, end).
    fn in_stack<'s>(&self, pores: &Pores, stacks: &'s [[Option<LayerStack>; 3]]) -> (&'s LayerStack, f64, f64) {
        let s = stacks[self.pore][self.axis].as_ref().expect("every side counted has its stack");
        (s, pores.centroid[self.pore][self.axis], self.end)
    }
}

/// What the layers give each conduit (throats', then contacts', voxel⁻³ with μ = 1).
pub(super) struct ConduitLayers {
    /// The floor R (module docs) where it may cap the series model, 0 where it cannot and
    /// for open conduits.
    pub floor: Vec<f64>,
    /// For an open conduit (no side narrows, see [`NARROW`]): the lubrication Σ Δx / S of
    /// every layer of its sides from the pore centroid to the end, each layer wider than the
    /// pore's mean section A_p charged as shrunk to it (S (A_p/A)², its shape kept): 0 where
    /// every layer resists nothing (each has a wall-free piece); `None` for the others.
    pub open: Vec<Option<f64>>,
    /// Per throat that narrows, `[pore1 side, pore2 side]`: the mean 1/S (voxel⁻⁴) over the
    /// pore body's layers ([`body_planes`]; `LayerStack::body`, the layers wider than `WIDE`
    /// × the window counted at 0); 0 for open throats and bodies of no length.
    pub body: Vec<[f64; 2]>,
}

/// The planes a throat side's pore body spans (see [`LayerStack::between`]): from the pore
/// centroid's towards the side's end, min(|end − centroid|, r_p) along the axis, r_p the
/// pore's inscribed radius: the body of the series model ([`conductance`](crate::conductance),
/// a pore side's first min(l, r_p)), where the pore is its own section, not yet its neck.
fn body_planes(sd: &Side, pores: &Pores) -> (f64, f64) {
    let c = pores.centroid[sd.pore][sd.axis];
    let reach = (sd.end - c).abs().min(pores.inscribed_radius[sd.pore]);
    (c, if sd.end > c { c + reach } else { c - reach })
}

/// The layer resistances of every throat's conduit and every face contact's (pore centroid →
/// image face), see module docs and [`ConduitLayers`]. `series` holds the uncapped
/// conductances (voxel³) of the throats' and the contacts' conduits, in the conduits' order;
/// `with_bodies` gives the throats' uncapped conductances with their bodies charged at the
/// [`ConduitLayers::body`] it is given, and each throat's cap is decided against the larger
/// of its two conductances (so a floor settled as not capping caps neither series).
/// A cap is charged at a factor F ≥ 1 ([`neck`](super::neck)), of which `(penalty_max,
/// penalty)`: the first holds an upper bound per conduit and the second gives the value for the conduits flagged in its
/// argument (any value elsewhere; it is not read there). A narrowing conduit whose R,
/// summed with the solve-free upper bounds on each layer's 1/S and times its bound on F,
/// stays ≤ 1/g cannot be capped: it needs neither F nor a layer solve and gets 0. The
/// others' F is asked for and decides the same way; those still above get the exact sum.
/// Only the layers of those and of the open conduits are solved. Returns the layers and F.
pub(super) fn conduit_resistances(
    mask: &Grid<bool>,
    regions: &Regions,
    net: &Network,
    series: (&[f64], &[f64]),
    with_bodies: impl FnOnce(&[[f64; 2]]) -> Vec<f64>,
    (penalty_max, penalty): (&[f64], impl FnOnce(&[bool]) -> Vec<f64>),
    ws: &SectionWorkspaces,
) -> (ConduitLayers, Vec<f64>) {
    let (pores, throats, contacts) = (&net.pores, &net.throats, &net.contacts);
    let d = mask.dims();
    let throat_sides: Vec<[Option<Side>; 2]> = (0..throats.len())
        .map(|t| {
            let axis = throats.axis[t].xyz_index();
            throats.conns[t].map(|p| {
                Some(Side { pore: p as usize, axis, end: throats.centroid[t][axis], end_area: throats.area[t] })
            })
        })
        .collect();
    let contact_sides = contacts.iter().map(|c| {
        let end = if c.face.high { d.extent(c.face.axis) as f64 - 0.5 } else { -0.5 };
        [Some(Side { pore: c.pore as usize, axis: c.face.axis.xyz_index(), end, end_area: c.area }), None]
    });
    // Conduits: the throats', then the contacts', each with its sides, its g and whether it
    // may be open (no side narrows); a narrowing conduit keeps only its narrow sides for the
    // floor.
    let conduits: Vec<([Option<Side>; 2], f64, bool)> = throat_sides
        .iter()
        .copied()
        .chain(contact_sides)
        .zip(series.0.iter().chain(series.1).copied())
        .map(|(sides, g)| {
            let open = sides.iter().flatten().all(|sd| !sd.narrow(pores));
            (if open { sides } else { sides.map(|sd| sd.filter(|sd| sd.narrow(pores))) }, g, open)
        })
        .collect();
    // The narrowing throats' pore bodies, both sides (an open throat is its layers already).
    let body_sides: Vec<[Option<Side>; 2]> = throat_sides
        .iter()
        .zip(&conduits)
        .map(|(sides, (_, _, open))| if *open { [None; 2] } else { *sides })
        .collect();
    let widest = |sd: &Side, open: bool| if open { f64::INFINITY } else { WIDE * sd.end_area };
    let mut need: Vec<[Option<Need>; 3]> = vec![[None; 3]; pores.len()];
    for (sides, _, open) in &conduits {
        for sd in sides.iter().flatten() {
            let (first, last) = span(pores.centroid[sd.pore][sd.axis], sd.end);
            // Open sides read no bound: they leave `widest` to the narrowing ones.
            let widest = if *open { 0.0 } else { widest(sd, false) };
            let n = &mut need[sd.pore][sd.axis];
            let this = Need { first, last, widest, body: None };
            *n = Some(n.map_or(this, |n| n.union(this)));
        }
    }
    for sd in body_sides.iter().flatten().flatten() {
        let (a, b) = body_planes(sd, pores);
        let (first, last) = span(a, b);
        let n = &mut need[sd.pore][sd.axis];
        let this = Need { first, last, widest: widest(sd, false), body: Some((first, last)) };
        *n = Some(n.map_or(this, |n| n.union(this)));
    }
    let mut stacks: Vec<[Option<LayerStack>; 3]> = need
        .par_iter()
        .with_max_len(1)
        .enumerate()
        .map(|(p, needs)| bounded_layers(mask, regions, pores, p, needs, ws))
        .collect();
    let side_layers = |sd: &Side, stacks: &[[Option<LayerStack>; 3]], inverse: fn(&LayerStack) -> &[f64]| -> f64 {
        let (s, a, b) = sd.in_stack(pores, stacks);
        s.resistance(a, b, widest(sd, false), inverse(s))
    };
    let body: Vec<[f64; 2]> = body_sides
        .iter()
        .map(|sides| {
            sides.map(|sd| {
                let Some(sd) = sd else { return 0.0 };
                let (a, b) = body_planes(&sd, pores);
                let s = stacks[sd.pore][sd.axis].as_ref().expect("every body has its stack");
                let wide = widest(&sd, false);
                let (sum, length) = s.between(a, b, f64::INFINITY).fold((0.0, 0.0), |(r, l), (k, o)| {
                    let inv = if s.area[k] <= wide { s.body[k] } else { 0.0 };
                    (r + o * inv, l + o)
                });
                if length > 0.0 {
                    sum / length
                } else {
                    0.0
                }
            })
        })
        .collect();
    let throat_g: Vec<f64> = with_bodies(&body).iter().zip(series.0).map(|(a, b)| a.max(*b)).collect();
    // Narrowing conduits the floor may cap (decided by the bounds), and the open ones: first
    // with the bound on F, then with F itself, which only those need.
    let bound: Vec<f64> = conduits
        .iter()
        .zip(throat_g.iter().chain(series.1))
        .map(|((sides, _, open), g)| {
            if *open {
                0.0
            } else {
                *g * sides.iter().flatten().map(|sd| side_layers(sd, &stacks, |s| &s.bound)).sum::<f64>()
            }
        })
        .collect();
    let may_cap = |f: &[f64]| -> Vec<bool> {
        conduits.iter().zip(&bound).zip(f).map(|(((_, _, open), b), f)| *open || b * f > 1.0).collect()
    };
    let penalty = penalty(&may_cap(penalty_max));
    let solved = may_cap(&penalty);
    let mut wanted: Vec<[Vec<u8>; 3]> =
        stacks.iter().map(|ax| ax.each_ref().map(|s| vec![0; s.as_ref().map_or(0, |s| s.area.len())])).collect();
    for ((sides, _, open), _) in conduits.iter().zip(&solved).filter(|(_, &u)| u) {
        for sd in sides.iter().flatten() {
            let (s, a, b) = sd.in_stack(pores, &stacks);
            for (k, _) in s.between(a, b, widest(sd, *open)) {
                wanted[sd.pore][sd.axis][k] |= match *open {
                    true if s.area[k] <= CONVERGED * sd.end_area => FOR_OPEN_CONVERGED,
                    true => FOR_OPEN,
                    false => FOR_FLOOR,
                };
            }
        }
    }
    // The pores with layers to solve, the costliest first and each its own task, so that
    // no core waits at the end on a run of pores another holds (the values do not depend
    // on the order).
    let cost: Vec<f64> = stacks.iter().zip(&wanted).map(|(stack, wanted)| solve_cost(stack, wanted)).collect();
    let mut jobs: Vec<_> = stacks.iter_mut().zip(&wanted).enumerate().filter(|(p, _)| cost[*p] > 0.0).collect();
    jobs.sort_by(|(a, _), (b, _)| cost[*b].total_cmp(&cost[*a]));
    jobs.into_par_iter()
        .with_max_len(1)
        .for_each(|(p, (stack, wanted))| solve_wanted(mask, regions, pores, p, (stack, wanted), ws));
    // An open side's lubrication, each layer capped at the pore's mean section.
    let open_side = |sd: &Side| -> f64 {
        let (s, a, b) = sd.in_stack(pores, &stacks);
        let ap = pores.mean_section(sd.pore, Axis::ALL[sd.axis]);
        s.between(a, b, f64::INFINITY)
            .map(|(k, overlap)| overlap * s.open[k] * (s.area[k] / ap).max(1.0).powi(2))
            .sum::<f64>()
    };
    let (floor, open) = conduits
        .iter()
        .zip(&solved)
        .map(|((sides, _, open), &u)| match (*open, u) {
            (true, _) => (0.0, Some(sides.iter().flatten().map(open_side).sum())),
            (false, true) => (sides.iter().flatten().map(|sd| side_layers(sd, &stacks, |s| &s.exact)).sum(), None),
            (false, false) => (0.0, None),
        })
        .unzip();
    (ConduitLayers { floor, open, body }, penalty)
}

/// A voxel of a layer: its coordinates `[x, y, z]` and which of its six neighbours are solid
/// voxels inside the image, bits −x, +x, −y, +y, −z, +z (bit 0 … 5).
#[derive(Clone, Copy)]
struct LayerVoxel {
    xyz: [usize; 3],
    solid: u8,
}

/// The voxels of pore `p`'s layers normal to each axis over the inclusive layer ranges
/// `ranges` (x, y, z), from one scan of its bounding box. The neighbours are read in the
/// scan's own order (three consecutive slices), not per layer across the image.
fn pore_layers(
    mask: &Grid<bool>,
    regions: &Regions,
    pores: &Pores,
    p: usize,
    ranges: [Option<(usize, usize)>; 3],
) -> [Vec<Vec<LayerVoxel>>; 3] {
    let d = mask.dims();
    let (reg, m) = (regions.grid.as_slice(), mask.as_slice());
    let [nx, ny, nz] = [d.extent(Axis::X), d.extent(Axis::Y), d.extent(Axis::Z)];
    let (lo, ext) = (pores.lower[p], pores.extent[p].map(|e| e as usize));
    let id = p as u32 + 1;
    let (sy, sz) = (nx, nx * ny);
    let solid_at = |inside: bool, j: usize| inside && !m[j];
    // The voxels per layer first, so that each layer's list is made at its size (this count
    // costs about what growing the lists push by push does: instruction-neutral on blobs 128³).
    let mut counts = ranges.map(|r| r.map_or(Vec::new(), |(first, last)| vec![0usize; last + 1 - first]));
    for z in lo[2]..lo[2] + ext[2] {
        for y in lo[1]..lo[1] + ext[1] {
            for x in lo[0]..lo[0] + ext[0] {
                if reg[d.index(z, y, x)] == id {
                    for (k, range) in ranges.iter().enumerate() {
                        if let Some((first, last)) = *range {
                            let c = [x, y, z][k];
                            if (first..=last).contains(&c) {
                                counts[k][c - first] += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    let mut layers = counts.map(|c| c.iter().map(|&n| Vec::with_capacity(n)).collect::<Vec<_>>());
    for z in lo[2]..lo[2] + ext[2] {
        for y in lo[1]..lo[1] + ext[1] {
            for x in lo[0]..lo[0] + ext[0] {
                let i = d.index(z, y, x);
                if reg[i] != id {
                    continue;
                }
                let solid = [
                    solid_at(x > 0, i.wrapping_sub(1)),
                    solid_at(x + 1 < nx, i + 1),
                    solid_at(y > 0, i.wrapping_sub(sy)),
                    solid_at(y + 1 < ny, i + sy),
                    solid_at(z > 0, i.wrapping_sub(sz)),
                    solid_at(z + 1 < nz, i + sz),
                ]
                .iter()
                .enumerate()
                .fold(0u8, |bits, (b, &s)| bits | (s as u8) << b);
                let v = LayerVoxel { xyz: [x, y, z], solid };
                for (k, range) in ranges.iter().enumerate() {
                    if let Some((first, last)) = *range {
                        if (first..=last).contains(&v.xyz[k]) {
                            layers[k][v.xyz[k] - first].push(v);
                        }
                    }
                }
            }
        }
    }
    layers
}

/// Pore `p`'s layer stacks for its `needs` (per axis x, y, z) with areas, bounds and the
/// pore bodies' 1/S (`LayerStack::body`: solved only where the bound is 0), no other layer
/// solved yet.
fn bounded_layers(
    mask: &Grid<bool>,
    regions: &Regions,
    pores: &Pores,
    p: usize,
    needs: &[Option<Need>; 3],
    ws: &SectionWorkspaces,
) -> [Option<LayerStack>; 3] {
    if needs.iter().all(Option::is_none) {
        return [None, None, None];
    }
    let layers = pore_layers(mask, regions, pores, p, needs.map(|n| n.map(|n| (n.first, n.last))));
    std::array::from_fn(|k| {
        let (axis, by_layer, need) = (Axis::ALL[k], &layers[k], needs[k]?);
        let area: Vec<f64> = by_layer.iter().map(|l| l.len() as f64).collect();
        let bound: Vec<f64> = by_layer
            .par_iter()
            .map(|layer| {
                if layer.is_empty() {
                    0.0
                } else if layer.len() as f64 > need.widest {
                    f64::NAN
                } else {
                    1.0 / face_section(axis, layer, 0).layer_conductance_lower_bound()
                }
            })
            .collect();
        let in_body = |j: usize| need.body.is_some_and(|(a, b)| (a..=b).contains(&(need.first + j)));
        let body = by_layer
            .par_iter()
            .enumerate()
            .map(|(j, layer)| match (in_body(j) && layer.len() as f64 <= need.widest, bound[j]) {
                (false, _) => f64::NAN,
                (true, b) if b.is_finite() => b,
                (true, _) => 1.0 / face_section(axis, layer, 0).layer_conductance_in(ws),
            })
            .collect();
        Some(LayerStack {
            first: need.first,
            exact: vec![f64::NAN; area.len()],
            open: vec![f64::NAN; area.len()],
            area,
            bound,
            body,
        })
    })
}

/// An estimate of what solving the `wanted` layers of a pore's `stacks` costs, in voxel³
/// (0: nothing wanted): a layer of area A costs ∝ A^1.5 (a nested-dissection solve), a
/// converged one about 9 × a one-level one ([`CONVERGED`]).
fn solve_cost(stacks: &[Option<LayerStack>; 3], wanted: &[Vec<u8>; 3]) -> f64 {
    let layer = |(&a, &w): (&f64, &u8)| match w {
        0 => 0.0,
        w if w & FOR_OPEN_CONVERGED != 0 => 9.0 * a.max(1.0).powf(1.5),
        _ => a.max(1.0).powf(1.5),
    };
    stacks.iter().zip(wanted).filter_map(|(s, w)| Some(s.as_ref()?.area.iter().zip(w).map(layer).sum::<f64>())).sum()
}

/// Solves the `wanted` layers of pore `p`'s stacks (per axis, flags [`FOR_FLOOR`],
/// [`FOR_OPEN`] and [`FOR_OPEN_CONVERGED`]; none wanted: nothing done).
fn solve_wanted(
    mask: &Grid<bool>,
    regions: &Regions,
    pores: &Pores,
    p: usize,
    (stacks, wanted): (&mut [Option<LayerStack>; 3], &[Vec<u8>; 3]),
    ws: &SectionWorkspaces,
) {
    let range = |k: usize| {
        let s = stacks[k].as_ref()?;
        let first = wanted[k].iter().position(|&w| w != 0)?;
        let last = wanted[k].iter().rposition(|&w| w != 0)?;
        Some((s.first + first, s.first + last))
    };
    let ranges = [range(0), range(1), range(2)];
    if ranges.iter().all(Option::is_none) {
        return;
    }
    let layers = pore_layers(mask, regions, pores, p, ranges);
    for (k, stack) in stacks.iter_mut().enumerate() {
        let (Some(stack), Some((first, _))) = (stack.as_mut(), ranges[k]) else { continue };
        let axis = Axis::ALL[k];
        let solved: Vec<(usize, f64, f64)> = layers[k]
            .par_iter()
            .enumerate()
            .filter_map(|(j, layer)| {
                let idx = first + j - stack.first;
                let w = wanted[k][idx];
                (w != 0).then(|| {
                    // A floor is a bound: the layer's whole section. An open conduit's layers
                    // are its resistance: each at its face planes' sections, converged where
                    // any conduit wants it so.
                    let (floor, converged) = (w & FOR_FLOOR != 0, w & FOR_OPEN_CONVERGED != 0);
                    let solve_open: Option<fn(&Section, &SectionWorkspaces) -> f64> =
                        match (converged, w & FOR_OPEN != 0) {
                            (true, _) => Some(Section::layer_conductance_converged_in),
                            (false, true) => Some(Section::layer_conductance_in),
                            (false, false) => None,
                        };
                    let exact = match floor {
                        false => f64::NAN,
                        true if layer.is_empty() => 0.0,
                        true => 1.0 / face_section(axis, layer, 0).layer_conductance_in(ws),
                    };
                    let open = match solve_open {
                        None => f64::NAN,
                        Some(_) if layer.is_empty() => 0.0,
                        Some(solve) => layer_inverse(axis, layer, |sec| solve(sec, ws)),
                    };
                    (idx, exact, open)
                })
            })
            .collect();
        for (idx, exact, open) in solved {
            stack.exact[idx] = exact;
            stack.open[idx] = open;
        }
    }
}

/// 1/S of one layer of a region, S from `solve`: the mean of 1/S over the layer's two
/// halves, each charged at the section of its own face plane ([`face_section`]; module docs).
/// Where neither face is closed anywhere the two sections are the layer's and it is solved once.
fn layer_inverse(axis: Axis, voxels: &[LayerVoxel], solve: impl Fn(&Section) -> f64) -> f64 {
    let k = axis.xyz_index();
    let (below, above) = (1u8 << (2 * k), 1u8 << (2 * k + 1));
    if voxels.iter().all(|v| (v.solid & below != 0) == (v.solid & above != 0)) {
        1.0 / solve(&face_section(axis, voxels, below | above))
    } else {
        0.5 / solve(&face_section(axis, voxels, below)) + 0.5 / solve(&face_section(axis, voxels, above))
    }
}

/// The section a layer of a region offers at one of its face planes: its voxels whose
/// neighbour across that face is not solid (`closed`: the neighbour bits of
/// [`LayerVoxel::solid`] along the axis that close a voxel), a wall where the in-plane
/// neighbour is solid inside the image or a closed voxel of the layer; elsewhere an edge is open
/// or interior (the layer solve does not tell them apart: both are free of walls). A closed
/// voxel, a step of a staircase wall, is open pore space in the layer but the flow along the
/// axis cannot cross its closed face. A layer closed everywhere (reached only sideways) keeps
/// all its voxels.
fn face_section(axis: Axis, voxels: &[LayerVoxel], closed: u8) -> Section {
    // Section edges −u, +u, −v, +v as neighbour bits of [`LayerVoxel::solid`], following
    // `to_plane`: x-normal (u, v) = (z, y), y-normal (z, x), z-normal (y, x).
    let bits = match axis {
        Axis::X => [4, 5, 2, 3],
        Axis::Y => [4, 5, 0, 1],
        Axis::Z => [2, 3, 0, 1],
    };
    let plane = |v: &LayerVoxel| {
        let [x, y, z] = v.xyz;
        let (u, w, _) = to_plane(axis, z, y, x);
        (u, w)
    };
    let closed_cells: Vec<(i32, i32)> = voxels.iter().filter(|v| v.solid & closed != 0).map(plane).collect();
    let shut = (!closed_cells.is_empty() && closed_cells.len() < voxels.len()).then(|| PlaneMarks::of(&closed_cells));
    let is_shut = |c: (i32, i32)| shut.as_ref().is_some_and(|m| m.contains(c));
    let mut sec = Section::default();
    for v in voxels {
        let (u, w) = plane(v);
        if is_shut((u, w)) {
            continue;
        }
        let beside = [(u - 1, w), (u + 1, w), (u, w - 1), (u, w + 1)];
        sec.cells.push((u, w));
        sec.walls.push(std::array::from_fn(|e| v.solid & (1 << bits[e]) != 0 || is_shut(beside[e])));
    }
    sec
}

/// A set of cells of a plane, as marks over their bounding rectangle.
struct PlaneMarks {
    lower: (i32, i32),
    size: (i32, i32),
    marks: Vec<bool>,
}

impl PlaneMarks {
    /// The set of `cells` (at least one).
    fn of(cells: &[(i32, i32)]) -> Self {
        let (mut lo, mut hi) = ((i32::MAX, i32::MAX), (i32::MIN, i32::MIN));
        for &(u, w) in cells {
            lo = (lo.0.min(u), lo.1.min(w));
            hi = (hi.0.max(u), hi.1.max(w));
        }
        let size = (hi.0 - lo.0 + 1, hi.1 - lo.1 + 1);
        let mut marks = vec![false; (size.0 * size.1) as usize];
        for &(u, w) in cells {
            marks[((u - lo.0) * size.1 + (w - lo.1)) as usize] = true;
        }
        PlaneMarks { lower: lo, size, marks }
    }

    fn contains(&self, (u, w): (i32, i32)) -> bool {
        let (a, b) = (u - self.lower.0, w - self.lower.1);
        (0..self.size.0).contains(&a) && (0..self.size.1).contains(&b) && self.marks[(a * self.size.1 + b) as usize]
    }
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
        let inverse = vec![1.0, 2.0, 4.0, f64::NAN, 16.0];
        let s = LayerStack {
            first: 3,
            area: vec![9.0, 9.0, 9.0, 20.0, 9.0],
            bound: inverse.clone(),
            exact: vec![f64::NAN; 5],
            open: vec![f64::NAN; 5],
            body: vec![f64::NAN; 5],
        };
        // Planes at 3 and 7.5: half of layer 3, layers 4…6 whole, all of layer 7 (6.5…7.5);
        // layer 6 is wider than counted (and not solved).
        assert_eq!(s.resistance(3.0, 7.5, 10.0, &inverse), 0.5 + 2.0 + 4.0 + 16.0);
        assert_eq!(s.resistance(7.5, 3.0, 10.0, &inverse), s.resistance(3.0, 7.5, 10.0, &inverse));
        assert_eq!(s.resistance(4.0, 4.25, 10.0, &inverse), 0.25 * 2.0);
        let between: Vec<usize> = s.between(3.0, 7.5, 10.0).map(|(k, _)| k).collect();
        assert_eq!(between, [0, 1, 2, 4]);
    }

    /// A 3 × 3 layer normal to x walled all round, at x = 5.
    fn square_layer() -> Vec<LayerVoxel> {
        let mut layer = Vec::new();
        for z in 0..3 {
            for y in 0..3 {
                // Solid across the square's outline (bits −y, +y, −z, +z).
                let solid = [(y == 0, 4u8), (y == 2, 8), (z == 0, 16), (z == 2, 32)]
                    .iter()
                    .fold(0, |bits, &(wall, bit)| if wall { bits | bit } else { bits });
                layer.push(LayerVoxel { xyz: [5, y + 1, z + 1], solid });
            }
        }
        layer
    }

    #[test]
    fn a_layer_with_no_closed_face_is_its_whole_section() {
        // A straight duct's layers: neither face plane closes a voxel, so 1/S is the whole
        // section's (straight channels keep their exact conductance).
        let layer = square_layer();
        let whole = face_section(Axis::X, &layer, 0).layer_conductance();
        assert_eq!(layer_inverse(Axis::X, &layer, Section::layer_conductance), 1.0 / whole);
    }

    #[test]
    fn a_step_voxel_is_charged_closed_over_the_half_layer_at_its_closed_face() {
        // The corner voxel has solid behind it along x (−x, bit 0): a step of a staircase wall.
        // The half-layer towards −x sees the other 8 voxels, walled where they meet the step;
        // the half towards +x the whole square.
        let mut layer = square_layer();
        layer[0].solid |= 1;
        let lower = face_section(Axis::X, &layer, 1);
        assert_eq!(lower.cells.len(), 8);
        let walls: usize = lower.walls.iter().map(|w| w.iter().filter(|&&b| b).count()).sum();
        assert_eq!(walls, 12, "the 8-voxel L's outline is walled all round");
        let (s_lower, s_whole) = (lower.layer_conductance(), face_section(Axis::X, &layer, 0).layer_conductance());
        assert!(s_lower < s_whole);
        let inv = layer_inverse(Axis::X, &layer, Section::layer_conductance);
        assert!((inv - (0.5 / s_lower + 0.5 / s_whole)).abs() < 1e-12 * inv);
        // Closed on both faces (a pocket): out of both halves.
        layer[0].solid |= 2;
        let both = face_section(Axis::X, &layer, 1 | 2).layer_conductance();
        assert_eq!(layer_inverse(Axis::X, &layer, Section::layer_conductance), 1.0 / both);
        assert_eq!(both, s_lower);
    }
}

//! Pore-network extraction: watershed regions → pores (nodes) and throats (edges) with their
//! geometry, in compact arrays (structure of arrays) indexed by pore and throat id.
//!
//! Units: everything here is in voxels (lengths in voxel edges, areas in voxel², volumes in
//! voxel³, section conductances in voxel⁴); the solve turns them into SI with the voxel size.
//! Coordinates are `[x, y, z]` with voxel centres at integers, so the image box spans
//! −0.5 … n − 0.5 along each axis.
//!
//! Throats are region interfaces across voxel *faces* (6-connectivity): Stokes flow in the
//! voxelised pore space passes through faces only; two regions meeting at an edge or a corner
//! share no open area and carry no flow. (The watershed floods 26-connected voxels, as the
//! labeling does, so such a pair can be one component yet two unconnected pores; trimming then
//! treats them as separate clusters, which is what the flow sees. For the same reason a region
//! is split where its own voxels meet only at edges or corners,
//! [`face_split`](crate::face_split), before it becomes a pore.)

pub mod approach;
pub mod layers;
mod leaf_memo;
pub mod neck;
mod pores;
pub mod section;
mod section_memo;
pub mod section_shape;
mod section_solve;
mod throats;
pub mod wall_curvature;

pub use leaf_memo::SectionWorkspaces;
pub use wall_curvature::SolidDistance;

use crate::grid::{Axis, Dims, Grid};
use crate::watershed::Regions;
use section::Section;

/// A face of the image box.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Face {
    /// Axis normal to the face.
    pub axis: Axis,
    /// `false` = the low face (coordinate −0.5), `true` = the high face (n − 0.5).
    pub high: bool,
}

impl Face {
    /// Bit of this face in [`Pores::faces`]: x−, x+, y−, y+, z−, z+ = bits 0..6.
    pub fn bit(self) -> u8 {
        1 << (2 * self.axis.xyz_index() as u8 + self.high as u8)
    }

    /// Name such as `x-` or `z+`.
    pub fn name(self) -> String {
        format!("{}{}", self.axis, if self.high { '+' } else { '-' })
    }
}

/// Per-pore properties (index = region id − 1).
#[derive(Clone, Debug, Default)]
pub struct Pores {
    /// Voxel count (voxel³).
    pub volume: Vec<f64>,
    /// Centroid `[x, y, z]` (voxels).
    pub centroid: Vec<[f64; 3]>,
    /// Largest distance-map value in the pore (voxels): radius of the largest inscribed sphere.
    pub inscribed_radius: Vec<f64>,
    /// Radius of the sphere of equal volume, (3V/4π)^(1/3) (voxels).
    pub equivalent_radius: Vec<f64>,
    /// Pore–solid voxel faces (voxel²); face counting overestimates smooth surfaces by ~3/2.
    pub surface_area: Vec<f64>,
    /// Image faces touched, bit set of [`Face::bit`].
    pub faces: Vec<u8>,
    /// Extent `[x, y, z]` of the pore's bounding box (voxels).
    pub extent: Vec<[f64; 3]>,
    /// Lowest voxel coordinate `[x, y, z]` of the pore's bounding box.
    pub lower: Vec<[usize; 3]>,
    /// Faces normal to each axis `[x, y, z]` between two voxels of the pore (voxel²): the
    /// planes between the pore's voxel layers as flow along that axis crosses them.
    pub through_faces: Vec<[f64; 3]>,
}

impl Pores {
    /// Number of pores.
    pub fn len(&self) -> usize {
        self.volume.len()
    }
    /// True when there are no pores.
    pub fn is_empty(&self) -> bool {
        self.volume.is_empty()
    }
    /// Mean cross-section of pore `p` normal to `axis` (voxel²): its faces normal to `axis`
    /// over the planes between its layers, [`Pores::through_faces`] / (extent − 1), the
    /// section flow along `axis` crosses between one voxel layer and the next. A voxel whose
    /// neighbour along the axis is solid (a step of a staircase wall) adds volume but no such
    /// face: the no-slip face across the flow closes it, and the flow and current pass from
    /// layer to layer only through the faces two layers share, as through a throat's section.
    /// On a straight channel this is its section; volume / extent for a pore one layer thick
    /// along `axis` or without such faces.
    pub fn mean_section(&self, p: usize, axis: Axis) -> f64 {
        let k = axis.xyz_index();
        let (extent, faces) = (self.extent[p][k], self.through_faces.get(p).map_or(0.0, |f| f[k]));
        if extent > 1.0 && faces > 0.0 {
            faces / (extent - 1.0)
        } else {
            self.volume[p] / extent
        }
    }
}

/// Per-throat properties.
#[derive(Clone, Debug, Default)]
pub struct Throats {
    /// Pore ids `[p1, p2]`, p1 < p2.
    pub conns: Vec<[u32; 2]>,
    /// Centroid of the interface `[x, y, z]` (voxels).
    pub centroid: Vec<[f64; 3]>,
    /// Largest distance-map value on the interface voxels (voxels).
    pub inscribed_radius: Vec<f64>,
    /// Cross-section area: the interface's faces normal to its axis, the ones flow along the
    /// axis crosses (voxel²).
    pub area: Vec<f64>,
    /// Wetted perimeter of that section (voxels).
    pub perimeter: Vec<f64>,
    /// Second moments of area of that section about its centroid, `[I_uu, I_vv, I_uv]`
    /// (voxel⁴; [`Section::second_moments`], in-plane axes as [`in_plane`] orders them): how
    /// far the section stretches in each direction of its plane.
    pub moments: Vec<[f64; 3]>,
    /// Shape factor G = A/P².
    pub shape_factor: Vec<f64>,
    /// Axis most interface faces are normal to (the section plane's normal).
    pub axis: Vec<Axis>,
    /// Distance between the two pore centroids (voxels).
    pub direct_length: Vec<f64>,
    /// Conduit segment lengths `[pore1, throat, pore2]` (voxels) along the centroid chain
    /// pore1 → interface → pore2; the throat segment is the one-voxel layer across the interface.
    pub conduit_lengths: Vec<[f64; 3]>,
    /// Stokes conductance per unit length ∫w dA of the section (voxel⁴), see [`section`].
    pub stokes: Vec<f64>,
    /// Shape parameter ξ = θ^(1/3)/γ^(1/2) of the section, see [`section_shape`].
    pub xi: Vec<f64>,
    /// Lubrication resistance Σ Δx / S of the conduit's own voxel layers (voxel⁻³, μ = 1),
    /// a floor under the conduit's resistance, where it may cap the series model; 0 where it
    /// provably cannot (a bound shows it below the series resistance) or every layer has a
    /// wall-free piece. See [`layers`]; empty until [`add_layer_resistances`].
    pub layer_resistance: Vec<f64>,
    /// Lubrication of an open conduit, one whose sides do not narrow (voxel⁻³, μ = 1): Σ Δx / S
    /// over all its pores' layers, each capped at its pore's mean section; 0 for the others.
    /// See [`layers`]; empty until [`add_layer_resistances`].
    pub open_lubrication: Vec<f64>,
    /// The exact 3-D penalty F ≥ 1 of a hyperboloidal neck matched to the throat section's
    /// radius and its walls' curvature along the flow ([`neck`], [`wall_curvature`]), that
    /// the layers' lubrication is charged at by
    /// [`ConductanceModel::VoxelStokesLayers`](crate::conductance::ConductanceModel::VoxelStokesLayers);
    /// 1 on a conduit no cap can reach even at the largest F its section allows (it is not
    /// computed there, and nothing reads it); empty until [`add_layer_resistances`].
    pub neck_penalty: Vec<f64>,
    /// The mean 1/S (voxel⁻⁴, μ = 1) over each pore body's own voxel layers, `[pore1 side,
    /// pore2 side]`, for the conduits that narrow: the layers from the pore centroid's plane
    /// towards the interface, as far as the body reaches (min of the centroid's distance to the
    /// interface along the axis and the inscribed radius), each at its solve-free lower bound
    /// on S, layers wider than 4 × the interface left out ([`layers`]). 0 where not computed (open conduits,
    /// a body of no length); empty until [`add_layer_resistances`]. What
    /// [`ConductanceModel::VoxelStokesLayers`](crate::conductance::ConductanceModel::VoxelStokesLayers)
    /// charges the pore bodies at, instead of the throat section magnified.
    pub body_inverse_section: Vec<[f64; 2]>,
    /// The approach to the interface inside each pore, `[pore1 side, pore2 side]`: the pore
    /// region's cuts at distance k + ½ (k = 0, 1, …) from its face layer, out to the side's
    /// length ([`approach`]); empty for a network built without them (then nothing bounds
    /// the sides).
    pub approach: Vec<[Vec<approach::Cut>; 2]>,
    /// The interface as a cut, its faces and their wetted perimeter as
    /// [`approach::Cut::perimeter`] counts them: what the approach's cuts are scaled against
    /// (empty without [`Throats::approach`]).
    pub window: Vec<approach::Cut>,
}

impl Throats {
    /// Number of throats.
    pub fn len(&self) -> usize {
        self.conns.len()
    }
    /// True when there are no throats.
    pub fn is_empty(&self) -> bool {
        self.conns.is_empty()
    }
    /// Sum of the three conduit lengths (voxels).
    pub fn total_length(&self, t: usize) -> f64 {
        self.conduit_lengths[t].iter().sum()
    }
}

/// Contact of a pore with an image face: the boundary conduit from the pore centre to the face.
#[derive(Clone, Debug)]
pub struct FaceContact {
    /// Pore id.
    pub pore: u32,
    /// Face touched.
    pub face: Face,
    /// Pore voxels in the face layer (voxel²).
    pub area: f64,
    /// Wetted perimeter of the face section (voxels).
    pub perimeter: f64,
    /// Stokes conductance per unit length of the face section (voxel⁴).
    pub stokes: f64,
    /// Shape parameter ξ of the face section, see [`section_shape`].
    pub xi: f64,
    /// Distance from the pore centroid to the face plane along its normal (voxels).
    pub length: f64,
    /// Lubrication resistance of the pore's layers from its centroid to the face (voxel⁻³,
    /// μ = 1), as [`Throats::layer_resistance`]; 0 until [`add_layer_resistances`].
    pub layer_resistance: f64,
    /// As [`Throats::open_lubrication`] for this boundary conduit; 0 until
    /// [`add_layer_resistances`].
    pub open_lubrication: f64,
    /// The pore side is open (it does not narrow towards the face) and every one of its
    /// layers from the centroid to the face resists nothing (each has a wall-free piece), so
    /// its open lubrication is 0: the box cut the pore in its open middle
    /// ([`contact_conductance`](crate::conductance::contact_conductance)); false until
    /// [`add_layer_resistances`].
    pub wall_free: bool,
    /// As [`Throats::neck_penalty`] for the face section; 1 until [`add_layer_resistances`].
    pub neck_penalty: f64,
    /// As [`Throats::approach`] for the pore side, from the pore's voxels in the face layer
    /// out to [`FaceContact::length`] − ½; empty where not computed.
    pub approach: Vec<approach::Cut>,
    /// The face-layer section as a cut, as [`Throats::window`] (zero where not computed).
    pub window: approach::Cut,
}

/// The extracted pore network (voxel units; see module docs).
#[derive(Clone, Debug)]
pub struct Network {
    /// Shape of the image the network came from.
    pub dims: Dims,
    /// Pore bodies.
    pub pores: Pores,
    /// Throats between them.
    pub throats: Throats,
    /// Pore–face contacts (inlets and outlets of every axis).
    pub contacts: Vec<FaceContact>,
}

/// Builds the network of `regions` (from the watershed of `mask`), with `dt` the distance map.
pub fn extract(mask: &Grid<bool>, dt: &Grid<f32>, regions: &Regions) -> Network {
    extract_with(mask, dt, regions, &SectionWorkspaces::new())
}

/// [`extract`] with the caller's section-solve workspaces (the same network).
pub fn extract_with(mask: &Grid<bool>, dt: &Grid<f32>, regions: &Regions, ws: &SectionWorkspaces) -> Network {
    let pores = pores::measure(mask, dt, regions);
    let mut contacts = pores::face_contacts(mask, regions, &pores, ws);
    let pairs = throats::face_pairs(regions);
    let mut throats = throats::measure(mask, dt, &pairs, &pores, ws);
    let found = approach::cuts(mask, regions, &pairs, &pores, &throats, &contacts);
    throats.approach = found.throats;
    throats.window = found.throat_windows;
    for (c, (a, w)) in contacts.iter_mut().zip(found.contacts.into_iter().zip(found.contact_windows)) {
        c.approach = a;
        c.window = w;
    }
    Network { dims: mask.dims(), pores, throats, contacts }
}

/// Hydraulic conductances (voxel³, μ = 1) of the uncapped series model of every conduit of a
/// [`Network`], the input of [`add_layer_resistances`]: a floor caps a conduit only where it
/// exceeds this, so conduits it cannot cap need no layer solve. Built by
/// [`series_conductances`](crate::conductance::series_conductances).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SeriesConductances {
    /// One per throat, in [`Throats`] order.
    pub throats: Vec<f64>,
    /// One per face contact, in [`Network::contacts`] order.
    pub contacts: Vec<f64>,
}

/// The layer-resistance stage: fills [`Throats::layer_resistance`],
/// [`Throats::open_lubrication`], [`Throats::neck_penalty`] and
/// [`Throats::body_inverse_section`], and the first three of each
/// [`FaceContact`], of `net`, the network [`extract`] built from `mask` and `regions`
/// ([`layers`], [`neck`], [`wall_curvature`]). `series` are the net's series conductances
/// ([`series_conductances`](crate::conductance::series_conductances)); `solid` is
/// [`SolidDistance::of`] `mask` (the pipeline computes it beside the watershed's flood,
/// [`extract_network_and_regions`](crate::pipeline::extract_network_and_regions), which runs
/// this stage); `ws` the section solves' workspaces.
pub fn add_layer_resistances(
    net: &mut Network,
    mask: &Grid<bool>,
    regions: &Regions,
    solid: &SolidDistance,
    series: &SeriesConductances,
    ws: &SectionWorkspaces,
) {
    use wall_curvature::WallSection;
    assert_eq!(
        (series.throats.len(), series.contacts.len()),
        (net.throats.len(), net.contacts.len()),
        "one series conductance per conduit of this network"
    );
    let sections: Vec<WallSection> = (0..net.throats.len())
        .map(|t| WallSection::Interface { pores: net.throats.conns[t], axis: net.throats.axis[t].xyz_index() })
        .chain(net.contacts.iter().map(|c| WallSection::Face {
            pore: c.pore,
            axis: c.face.axis.xyz_index(),
            high: c.face.high,
        }))
        .collect();
    let stokes: Vec<f64> = net.throats.stokes.iter().copied().chain(net.contacts.iter().map(|c| c.stokes)).collect();
    let penalty_max: Vec<f64> = stokes.iter().map(|&s| neck::penalty_at(s, wall_curvature::KAPPA_MAX)).collect();
    // κ only for the conduits a cap may reach (the rest keep F = 1, which nothing reads).
    let penalty = |wanted: &[bool]| -> Vec<f64> {
        let asked: Vec<WallSection> = sections.iter().zip(wanted).filter(|(_, &w)| w).map(|(s, _)| *s).collect();
        let mut kappa = wall_curvature::wall_curvatures(mask, solid, regions, &asked).into_iter();
        stokes
            .iter()
            .zip(wanted)
            .map(|(&s, &w)| if w { neck::penalty_at(s, kappa.next().expect("one κ per section asked")) } else { 1.0 })
            .collect()
    };
    // The throats' series with their bodies charged by their layers, for the caps' decision.
    let with_bodies = |bodies: &[[f64; 2]]| crate::conductance::body_layer_series(net, bodies);
    let (layers, mut penalty) = layers::conduit_resistances(
        mask,
        regions,
        net,
        (&series.throats, &series.contacts),
        with_bodies,
        (&penalty_max, penalty),
        ws,
    );
    let nt = net.throats.len();
    let (mut floor, mut open) = (layers.floor, layers.open);
    let (contact_floor, contact_open, contact_penalty) =
        (floor.split_off(nt), open.split_off(nt), penalty.split_off(nt));
    net.throats.layer_resistance = floor;
    net.throats.open_lubrication = open.iter().map(|o| o.unwrap_or(0.0)).collect();
    net.throats.neck_penalty = penalty;
    net.throats.body_inverse_section = layers.body;
    for (c, ((r, o), f)) in
        net.contacts.iter_mut().zip(contact_floor.into_iter().zip(contact_open).zip(contact_penalty))
    {
        c.layer_resistance = r;
        c.open_lubrication = o.unwrap_or(0.0);
        c.wall_free = o == Some(0.0);
        c.neck_penalty = f;
    }
}

/// What a projected section cuts ([`project_section`]): which voxels of an in-plane neighbour
/// make a wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SectionPlane {
    /// One voxel layer (a pore's voxels in an image face layer): the neighbour's voxel at the
    /// cell's depth.
    Layer,
    /// The plane between two voxel layers, a throat's interface (the voxel pair across each of
    /// its faces, the cell's depth and the next along the axis): the plane's face at a
    /// neighbour cell is open only where both voxels across it are pore, so a neighbour solid
    /// on either side closes the plane there, a no-slip wall at the window's rim. A layer
    /// reading ([`SectionPlane::Layer`]) would leave such a rim free-slip: on Finney 40³
    /// (spheres 5 voxels in radius) 192 of 261 throat sections would conduct 1.6× (median of
    /// those; up to 3.9×) what their plane's walls allow, on Ketton 48³ 8 of 22 (1.27×), on
    /// Leopard 50³ 7 of 12 (1.09×), and every pore side magnified from the section with them
    /// (bench/archive/2026-12-24-network-interface-walls.md).
    Interface,
}

/// Section of `cells` (voxel linear indices, all at the same depth or not) projected along
/// `axis`: in-plane coordinates, deduplicated (a cell keeps its lowest voxel's depth), walls
/// where the in-plane neighbour is not a cell and is closed as `plane` says: a solid voxel
/// inside the image at the cell's depth, or also at the next depth for an interface.
pub(crate) fn project_section(mask: &Grid<bool>, axis: Axis, voxels: &[usize], plane: SectionPlane) -> Section {
    let d = mask.dims();
    let mut cells: Vec<((i32, i32), i32)> = voxels
        .iter()
        .map(|&i| {
            let (z, y, x) = d.coords(i);
            let (u, v, w) = to_plane(axis, z, y, x);
            ((u, v), w)
        })
        .collect();
    cells.sort_unstable();
    cells.dedup_by_key(|c| c.0);
    let solid = |u: i32, v: i32, w: i32| -> bool {
        let (z, y, x) = from_plane(axis, u, v, w);
        if z < 0 || y < 0 || x < 0 || z >= d.nz as i32 || y >= d.ny as i32 || x >= d.nx as i32 {
            return false;
        }
        !*mask.get(z as usize, y as usize, x as usize)
    };
    let set: std::collections::HashSet<(i32, i32)> = cells.iter().map(|c| c.0).collect();
    let walls = cells
        .iter()
        .map(|&((u, v), w)| {
            let mut f = [false; 4];
            for (e, (a, b)) in [(u - 1, v), (u + 1, v), (u, v - 1), (u, v + 1)].into_iter().enumerate() {
                f[e] = !set.contains(&(a, b))
                    && (solid(a, b, w) || (plane == SectionPlane::Interface && solid(a, b, w + 1)));
            }
            f
        })
        .collect();
    let (nu, nv) = plane_extent(d, axis);
    let mut image_sides = 0u8;
    for &((u, v), _) in &cells {
        image_sides |= (u == 0) as u8 | ((u == nu - 1) as u8) << 1 | ((v == 0) as u8) << 2 | ((v == nv - 1) as u8) << 3;
    }
    Section { cells: cells.into_iter().map(|c| c.0).collect(), walls, image_sides }
}

/// Image extent `(n_u, n_v)` of the section plane normal to `axis` (see [`to_plane`]).
fn plane_extent(d: Dims, axis: Axis) -> (i32, i32) {
    let [nz, ny, nx] = d.zyx().map(|n| n as i32);
    match axis {
        Axis::X => (nz, ny),
        Axis::Y => (nz, nx),
        Axis::Z => (ny, nx),
    }
}

/// The in-plane components `(u, v)` of a vector `[x, y, z]` for a section normal to `axis`
/// (the order of [`to_plane`]).
pub fn in_plane(axis: Axis, d: [f64; 3]) -> [f64; 2] {
    match axis {
        Axis::X => [d[2], d[1]],
        Axis::Y => [d[2], d[0]],
        Axis::Z => [d[1], d[0]],
    }
}

/// `(u, v, depth)` of voxel `(z, y, x)` for a section normal to `axis`.
fn to_plane(axis: Axis, z: usize, y: usize, x: usize) -> (i32, i32, i32) {
    let (z, y, x) = (z as i32, y as i32, x as i32);
    match axis {
        Axis::X => (z, y, x),
        Axis::Y => (z, x, y),
        Axis::Z => (y, x, z),
    }
}

/// Inverse of [`to_plane`]: `(z, y, x)`.
fn from_plane(axis: Axis, u: i32, v: i32, w: i32) -> (i32, i32, i32) {
    match axis {
        Axis::X => (u, v, w),
        Axis::Y => (u, w, v),
        Axis::Z => (w, u, v),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_interface_is_walled_where_either_layer_beside_it_is_solid() {
        // A 2 × 2 window normal to x between the layers x = 1 and x = 2, walled on both
        // layers except beside y = 0, where the layer x = 1 is open and x = 2 solid: the
        // plane between them is closed there too.
        let mask = Grid::from_fn(Dims::new(4, 4, 4).unwrap(), |z, y, x| {
            let (window, beside) = ((1..3).contains(&y) && (1..3).contains(&z), y == 0 && (1..3).contains(&z));
            match x {
                1 => window || beside,
                2 => window,
                _ => false,
            }
        });
        let d = mask.dims();
        let voxels: Vec<usize> =
            (1..3).flat_map(|z| (1..3).flat_map(move |y| [d.index(z, y, 1), d.index(z, y, 2)])).collect();
        let walls = |s: &Section| s.walls.iter().flatten().filter(|&&w| w).count();
        let layer = project_section(&mask, Axis::X, &voxels, SectionPlane::Layer);
        let plane = project_section(&mask, Axis::X, &voxels, SectionPlane::Interface);
        assert_eq!((layer.area(), plane.area()), (4.0, 4.0));
        // Read at x = 1 only, the two edges beside y = 0 are free-slip; the plane's rim is
        // the square's whole outline.
        assert_eq!((walls(&layer), walls(&plane)), (6, 8));
        assert!(plane.stokes_conductance() < layer.stokes_conductance());
    }
}

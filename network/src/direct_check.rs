//! Conduit by conduit, a network against a resolved flow field on the same image (a direct
//! Stokes solve such as `poresph-lbm`'s): how much flow each throat and each face contact
//! carries in both, and the conductance the resolved field implies, g = Q / Δp̄.
//!
//! Units: the resolved field is given per unit driving, i.e. for a mean pressure gradient of
//! 1 along the flow axis and μ = 1 (velocity in voxel², pressure in voxel), and the network's
//! pore pressures must be given in the same units (pressure in Pa for an applied drop ΔP,
//! times L/ΔP with L the image length in voxels). Conductances are then in voxel³ (μ = 1),
//! those of [`conductance`](crate::conductance).
//!
//! Definitions, as in pore-network-versus-direct-simulation studies: the flow through a throat
//! is the resolved flow from its first pore's region into its second's; a pore's pressure is
//! the mean of the resolved pressure over the pore's region. A face contact (the boundary
//! conduit from a pore to an inlet or outlet face) carries the resolved flow between the pore
//! and the region beyond the face, driven by the difference between the face's pressure (the
//! mean over the pore's voxels in the face layer) and the pore's; both are counted along the
//! mean flow (face → pore at the inlet, pore → face at the outlet). The flows between regions
//! are extracted in weak form ([`crate::weak_flux`]), which keeps every pore's balance to the
//! field's own divergence. A conduit whose resolved flow runs against its pressure
//! difference, or where either is zero, has no meaningful resolved conductance (counted as
//! such, not hidden).

use crate::conductance::{contact_conductance, throat_conductances, ConductanceModel, Transport};
use crate::extract::{FaceContact, Network};
use crate::grid::{Axis, Dims, Grid};
use crate::voxel_conduction::VoxelConduction;
use crate::watershed::Regions;
use crate::weak_flux::{pair_fluxes, PairFluxes, Region};
use serde::Serialize;
use std::collections::HashMap;

/// A resolved flow on the image's voxels (C order, x fastest), per unit driving (module docs).
pub struct ResolvedFlow<'a> {
    /// The flow between every pair of regions (pores, inlet, outlet), voxel³.
    fluxes: PairFluxes,
    /// Driving pressure per voxel, voxel; only differences matter.
    pressure: &'a [f32],
    /// Mean driving pressure per pore (index = region − 1).
    pore_pressure: Vec<f64>,
}

impl<'a> ResolvedFlow<'a> {
    /// The resolved `velocity` (voxel², zero in solid) and `pressure` fields on the image the
    /// `regions` (`pores` of them) partition, flow along `axis`; the flows between regions and
    /// the pores' mean pressures are taken once here.
    pub fn new(velocity: &[[f32; 3]], pressure: &'a [f32], regions: &Regions, pores: usize, axis: Axis) -> Self {
        Self::with_fluxes(pair_fluxes(&regions.grid, pores, velocity, axis), pressure, regions, pores)
    }

    /// A resolved flow whose flows between regions are already extracted (from particles,
    /// [`crate::point_flux`]), with its `pressure` field on the image of `regions`.
    pub fn with_fluxes(fluxes: PairFluxes, pressure: &'a [f32], regions: &Regions, pores: usize) -> Self {
        ResolvedFlow { fluxes, pressure, pore_pressure: mean_per_region(&regions.grid, pressure, pores) }
    }
}

/// A resolved field on a lattice `n` times finer than the image (`n`³ nodes per voxel, the
/// image of shape `image` refined by [`Grid::refined`]) brought back to the image's voxels:
/// the mean of each voxel's nodes, times `scale`. Per unit driving, a velocity (voxel²) takes
/// `scale` = 1/n² and a pressure (voxel) 1/n, the lattice spacing being 1/n voxel. The mean
/// over a voxel of the velocity along an axis is the flux through the voxel's layer averaged
/// over its n node planes, so each layer keeps the lattice's flux.
///
/// `fine(j)` is the value at lattice node `j` (C order over the refined shape).
pub fn coarsened<const K: usize>(image: Dims, n: usize, scale: f64, fine: impl Fn(usize) -> [f32; K]) -> Vec<[f32; K]> {
    let fine_nx = image.nx * n;
    let mut sum = vec![[0.0f64; K]; image.len()];
    for j in 0..image.len() * n * n * n {
        let v = fine(j);
        let (x, rest) = (j % fine_nx, j / fine_nx);
        let (y, z) = (rest % (image.ny * n), rest / (image.ny * n));
        let s = &mut sum[image.index(z / n, y / n, x / n)];
        for k in 0..K {
            s[k] += v[k] as f64;
        }
    }
    let w = scale / (n * n * n) as f64;
    sum.into_iter().map(|s| s.map(|c| (c * w) as f32)).collect()
}

/// The network's pressures, in the resolved flow's units (module docs).
pub struct NetworkPressures<'a> {
    /// Per pore; `None` for pores trimmed on this axis.
    pub pores: &'a [Option<f64>],
    /// At the inlet and the outlet face.
    pub faces: [f64; 2],
}

/// Which conduit a check is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Conduit {
    /// Throat `throat` between `pores[0]` and `pores[1]` (flows count from the first).
    Throat {
        /// Throat index in the network.
        throat: usize,
        /// Its two pores.
        pores: [u32; 2],
    },
    /// The contact of `pore` with the inlet (`outlet` false) or outlet face of the flow axis.
    Face {
        /// Pore index.
        pore: u32,
        /// Whether it is the outlet face.
        outlet: bool,
    },
}

/// One conduit in both models.
#[derive(Clone, Debug, Serialize)]
pub struct ConduitCheck {
    /// The conduit.
    pub conduit: Conduit,
    /// Size ratio ρ = √(A_t / A_p) of the throat (or face contact) section to the larger of
    /// its pores' mean sections (1: a uniform channel; small: a narrow throat between wide
    /// pores).
    pub size_ratio: f64,
    /// The network's conduit conductance (voxel³).
    pub network_g: f64,
    /// The network's pressure difference along the conduit.
    pub network_dp: f64,
    /// The network's flow through the conduit, g · Δp.
    pub network_q: f64,
    /// The resolved pressure difference (module docs).
    pub direct_dp: f64,
    /// The resolved flow through the conduit's interface or face section.
    pub direct_q: f64,
    /// Resolved conductance direct_q / direct_dp, when both are non-zero and of one sign.
    pub direct_g: Option<f64>,
}

impl ConduitCheck {
    fn new(conduit: Conduit, size_ratio: f64, network_g: f64, network_dp: f64, direct_q: f64, direct_dp: f64) -> Self {
        let direct_g = (direct_q * direct_dp > 0.0).then(|| direct_q / direct_dp);
        ConduitCheck {
            conduit,
            size_ratio,
            network_g,
            network_dp,
            network_q: network_g * network_dp,
            direct_dp,
            direct_q,
            direct_g,
        }
    }
}

/// Every throat of `net` with both pores kept, compared with `flow` (taken on the watershed
/// the network was extracted from, pore p = region p + 1); `model` is the network's
/// conductance model.
pub fn check_throats(
    net: &Network,
    flow: &ResolvedFlow,
    network: &NetworkPressures,
    model: &ConductanceModel,
) -> Vec<ConduitCheck> {
    let g = throat_conductances(net, model, Transport::Hydraulic);
    let f = &flow.fluxes;
    let q: Vec<f64> =
        net.throats.conns.iter().map(|&[a, b]| f.flow(Region::Pore(a + 1), Region::Pore(b + 1))).collect();
    throat_rows(net, &g, &flow.pore_pressure, &q, network)
}

/// Every face contact of `net` on `axis` whose pore is kept, compared with `flow`; `regions`
/// is the watershed the network was extracted from, the other arguments as for
/// [`check_throats`].
pub fn check_face_contacts(
    net: &Network,
    regions: &Regions,
    flow: &ResolvedFlow,
    network: &NetworkPressures,
    axis: Axis,
    model: &ConductanceModel,
) -> Vec<ConduitCheck> {
    // Σ p and the count over each pore's voxels in the inlet and the outlet layer.
    let mut face_p = vec![[(0.0f64, 0usize); 2]; net.pores.len()];
    for_face_layers(regions, axis, |i, p, side| {
        face_p[p][side].0 += flow.pressure[i] as f64;
        face_p[p][side].1 += 1;
    });
    let face = |p: usize, side: usize| face_p[p][side].0 / face_p[p][side].1.max(1) as f64;
    // Along the mean flow: inlet → pore, pore → outlet.
    let f = &flow.fluxes;
    let through: Vec<[f64; 2]> = (0..net.pores.len() as u32)
        .map(|p| [f.flow(Region::Inlet, Region::Pore(p + 1)), f.flow(Region::Pore(p + 1), Region::Outlet)])
        .collect();
    let g = |c: &FaceContact| contact_conductance(net, c, model, Transport::Hydraulic);
    contact_rows(net, axis, g, &flow.pore_pressure, &through, face, network)
}

/// The network's electrical conductances of every conduit on `conduction`'s axis, throats
/// then face contacts, against the direct voxel solve `conduction` of the same image
/// ([`voxel_conduction`](crate::voxel_conduction)): the current through each throat's
/// interface faces (unit conductance per face, exact on the voxels), through each face
/// contact's half voxel to its face, and each pore's mean potential (the voxel solve's own
/// face currents, so the face sums are exact here). `network` holds the network's own electrical solve's pore potentials for
/// the same unit drop (faces at 1 and 0), [`AxisResult::pore_potential`](crate::permeability::AxisResult::pore_potential).
pub fn check_electrical(
    net: &Network,
    regions: &Regions,
    conduction: &VoxelConduction,
    network: &NetworkPressures,
    model: &ConductanceModel,
) -> Vec<ConduitCheck> {
    let phi = &conduction.potential;
    let pores = net.pores.len();
    let mut sum = vec![(0.0f64, 0usize); pores];
    for (&r, &v) in regions.grid.as_slice().iter().zip(phi) {
        if r > 0 && v.is_finite() {
            sum[r as usize - 1].0 += v;
            sum[r as usize - 1].1 += 1;
        }
    }
    let mean: Vec<f64> = sum.iter().map(|&(s, n)| if n > 0 { s / n as f64 } else { f64::NAN }).collect();
    let g = throat_conductances(net, model, Transport::Electrical);
    let q = interface_flux(net, &regions.grid, |i, j, _| {
        let c = phi[i] - phi[j];
        if c.is_finite() {
            c
        } else {
            0.0
        }
    });
    let mut rows = throat_rows(net, &g, &mean, &q, network);
    // Each face-layer voxel's current to its face along the flow, 2 Δφ (half a voxel).
    let mut through = vec![[0.0f64; 2]; pores];
    let axis = conduction.axis;
    for_face_layers(regions, axis, |i, p, side| {
        if phi[i].is_finite() {
            through[p][side] += 2.0 * if side == 0 { 1.0 - phi[i] } else { phi[i] };
        }
    });
    let g = |c: &FaceContact| contact_conductance(net, c, model, Transport::Electrical);
    rows.extend(contact_rows(net, axis, g, &mean, &through, |_, side| (1 - side) as f64, network));
    rows
}

/// The rows of [`check_throats`]: network conductances `g`, resolved pore values `direct_p`
/// and throat flows `direct_q`.
fn throat_rows(
    net: &Network,
    g: &[f64],
    direct_p: &[f64],
    direct_q: &[f64],
    network: &NetworkPressures,
) -> Vec<ConduitCheck> {
    let t = &net.throats;
    (0..t.len())
        .filter_map(|i| {
            let [a, b] = t.conns[i];
            let (pa, pb) = (network.pores[a as usize]?, network.pores[b as usize]?);
            let ap = net.pores.mean_section(a as usize, t.axis[i]).max(net.pores.mean_section(b as usize, t.axis[i]));
            let conduit = Conduit::Throat { throat: i, pores: t.conns[i] };
            Some(ConduitCheck::new(
                conduit,
                size_ratio(t.area[i], ap),
                g[i],
                pa - pb,
                direct_q[i],
                direct_p[a as usize] - direct_p[b as usize],
            ))
        })
        .collect()
}

/// The rows of [`check_face_contacts`]: network conductance `g` per contact, resolved pore
/// values `direct_p`, flows along the mean flow `through[pore][0 inlet | 1 outlet]` and face
/// values `face(pore, side)`.
fn contact_rows(
    net: &Network,
    axis: Axis,
    g: impl Fn(&FaceContact) -> f64,
    direct_p: &[f64],
    through: &[[f64; 2]],
    face: impl Fn(usize, usize) -> f64,
    network: &NetworkPressures,
) -> Vec<ConduitCheck> {
    net.contacts
        .iter()
        .filter(|c| c.face.axis == axis)
        .filter_map(|c| {
            let (p, side) = (c.pore as usize, c.face.high as usize);
            let pn = network.pores[p]?;
            // Along the mean flow: face → pore at the inlet, pore → face at the outlet.
            let along = |face: f64, pore: f64| if c.face.high { pore - face } else { face - pore };
            let conduit = Conduit::Face { pore: c.pore, outlet: c.face.high };
            let ratio = size_ratio(c.area, net.pores.mean_section(p, axis));
            Some(ConduitCheck::new(
                conduit,
                ratio,
                g(c),
                along(network.faces[side], pn),
                through[p][side],
                along(face(p, side), direct_p[p]),
            ))
        })
        .collect()
}

/// Calls `f(voxel, pore, side)` for every pore voxel in the inlet (side 0) or outlet (1)
/// layer normal to `axis`.
fn for_face_layers(regions: &Regions, axis: Axis, mut f: impl FnMut(usize, usize, usize)) {
    let dims = regions.grid.dims();
    let (a, last) = (axis.xyz_index(), dims.extent(axis) - 1);
    for (i, &r) in regions.grid.as_slice().iter().enumerate() {
        if r == 0 {
            continue;
        }
        let (z, y, x) = dims.coords(i);
        let s = [x, y, z][a];
        if s == 0 || s == last {
            f(i, r as usize - 1, (s == last) as usize);
        }
    }
}

/// √(A / A_p), with A_p at least A.
fn size_ratio(area: f64, pore_section: f64) -> f64 {
    (area / pore_section.max(area)).sqrt()
}

/// Mean of `values` over each region's voxels (index = region − 1).
fn mean_per_region(regions: &Grid<u32>, values: &[f32], count: usize) -> Vec<f64> {
    let mut sum = vec![0.0f64; count];
    let mut n = vec![0usize; count];
    for (&r, &v) in regions.as_slice().iter().zip(values) {
        if r > 0 {
            sum[r as usize - 1] += v as f64;
            n[r as usize - 1] += 1;
        }
    }
    sum.iter().zip(&n).map(|(s, &n)| if n > 0 { s / n as f64 } else { 0.0 }).collect()
}

/// Flux through each throat's interface faces, from its first pore to its second:
/// `face(i, j, axis)` is the flux from voxel i to its neighbour j = i + 1 along `axis`.
fn interface_flux(net: &Network, regions: &Grid<u32>, face: impl Fn(usize, usize, usize) -> f64) -> Vec<f64> {
    let index: HashMap<[u32; 2], usize> =
        net.throats.conns.iter().enumerate().map(|(i, &[a, b])| ([a.min(b), a.max(b)], i)).collect();
    let dims = regions.dims();
    let r = regions.as_slice();
    let mut flux = vec![0.0f64; net.throats.len()];
    // Neighbour offsets along x, y, z (velocity components 0, 1, 2).
    let steps = [(1usize, dims.nx), (dims.nx, dims.ny), (dims.slice_len(), dims.nz)];
    for i in 0..r.len() {
        if r[i] == 0 {
            continue;
        }
        let (z, y, x) = dims.coords(i);
        let pos = [x, y, z];
        for (d, &(stride, extent)) in steps.iter().enumerate() {
            if pos[d] + 1 >= extent {
                continue;
            }
            let j = i + stride;
            if r[j] == 0 || r[j] == r[i] {
                continue;
            }
            let (a, b) = (r[i] - 1, r[j] - 1);
            let Some(&t) = index.get(&[a.min(b), a.max(b)]) else { continue };
            let q = face(i, j, d);
            // Positive from voxel i's pore to voxel j's; the throat counts from conns[t][0].
            flux[t] += if net.throats.conns[t][0] == a { q } else { -q };
        }
    }
    flux
}

/// Conduits of one size-ratio class, summarised.
#[derive(Clone, Debug, Serialize)]
pub struct SizeClass {
    /// Class bounds on ρ, [low, high).
    pub size_ratio: [f64; 2],
    /// Conduits with a resolved conductance.
    pub conduits: usize,
    /// Their share of Σ |direct_q| over all such throats.
    pub flow_share: f64,
    /// Flow-weighted geometric mean of network_g / direct_g (1 = agreement).
    pub conductance_ratio: f64,
}

/// Per class of ρ (bounds 0, 0.3, 0.5, 0.7, 0.9, 1), and for all conduits together (the last
/// entry, bounds [0, 1]); empty classes are left out.
pub fn summarise(checks: &[ConduitCheck]) -> Vec<SizeClass> {
    summarise_by(checks, |c| c.direct_g.map(|g| c.network_g / g))
}

/// As [`summarise`] for another per-conduit ratio (network over direct, `None` where it has no
/// meaning), e.g. of the flows, network_q / direct_q; the result's `conductance_ratio` is then
/// the flow-weighted geometric mean of that ratio.
pub fn summarise_by(checks: &[ConduitCheck], ratio: impl Fn(&ConduitCheck) -> Option<f64>) -> Vec<SizeClass> {
    let bounds = [0.0, 0.3, 0.5, 0.7, 0.9, 1.0 + 1e-12];
    let usable: Vec<(&ConduitCheck, f64)> =
        checks.iter().filter_map(|c| ratio(c).filter(|r| *r > 0.0 && r.is_finite()).map(|r| (c, r))).collect();
    let total: f64 = usable.iter().map(|(c, _)| c.direct_q.abs()).sum();
    let class = |lo: f64, hi: f64| {
        let members: Vec<_> = usable.iter().filter(|(c, _)| c.size_ratio >= lo && c.size_ratio < hi).collect();
        let w: f64 = members.iter().map(|(c, _)| c.direct_q.abs()).sum();
        (!members.is_empty() && w > 0.0).then(|| SizeClass {
            size_ratio: [lo, hi.min(1.0)],
            conduits: members.len(),
            flow_share: w / total,
            conductance_ratio: (members.iter().map(|(c, r)| c.direct_q.abs() * r.ln()).sum::<f64>() / w).exp(),
        })
    };
    bounds.windows(2).filter_map(|b| class(b[0], b[1])).chain(class(0.0, bounds[5])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coarsened_undoes_refined_and_scales() {
        let image = Dims::new(2, 3, 4).unwrap();
        let g = Grid::from_fn(image, |z, y, x| [(100 * z + 10 * y + x) as f32, -(x as f32)]);
        let fine = g.refined(3).unwrap();
        let back = coarsened(image, 3, 0.5, |j| fine.as_slice()[j]);
        for (b, v) in back.iter().zip(g.as_slice()) {
            assert_eq!(*b, [v[0] * 0.5, v[1] * 0.5]);
        }
        // A field that varies within a voxel is averaged over its 27 nodes.
        let ramp: Vec<[f32; 1]> = (0..fine.dims().len()).map(|j| [(j % 12 % 3) as f32]).collect();
        assert!(coarsened(image, 3, 1.0, |j| ramp[j]).iter().all(|v| v[0] == 1.0));
    }

    #[test]
    fn the_electrical_check_is_exact_on_a_channel_cut_into_pores() {
        // A 3 × 4 duct along x, 20 long, cut into two pores at x = 10: the network's conduits
        // are exact there (length over section), and so is the direct voxel solve, whose
        // potential falls linearly, 1/20 per voxel: each pore's mean sits at its centroid.
        let d = Dims::new(6, 5, 20).unwrap();
        let duct = |z: usize, y: usize| (1..5).contains(&z) && (1..4).contains(&y);
        let grid = Grid::from_fn(d, |z, y, x| if !duct(z, y) { 0 } else { 1 + (x >= 10) as u32 });
        let regions = Regions { grid, count: 2 };
        let mask = Grid::from_fn(d, |z, y, _| duct(z, y));
        let dt = crate::distance_transform::distance_transform(&mask);
        let net = crate::extract::extract(&mask, &dt, &regions);
        let params = crate::permeability::FlowParams {
            voxel_size_m: 1e-6,
            viscosity_pa_s: 1e-3,
            model: ConductanceModel::default(),
            solve: Default::default(),
        };
        let r = crate::permeability::permeability(&net, Axis::X, &params).unwrap();
        let direct = crate::voxel_conduction::solve(&mask, Axis::X).unwrap();
        let network = NetworkPressures { pores: &r.pore_potential, faces: [1.0, 0.0] };
        let rows = check_electrical(&net, &regions, &direct, &network, &params.model);
        // One throat and two face contacts: 12 / 10 between the centroids, 12 / 5 to each face.
        assert_eq!(rows.len(), 3);
        for c in &rows {
            let exact = if matches!(c.conduit, Conduit::Throat { .. }) { 1.2 } else { 2.4 };
            assert!((c.network_g / exact - 1.0).abs() < 1e-12, "{c:?}");
            assert!((c.direct_g.unwrap() / exact - 1.0).abs() < 1e-9, "{c:?}");
            assert!((c.direct_q - 0.6).abs() < 1e-9 && (c.network_q - 0.6).abs() < 1e-9, "{c:?}");
        }
        assert!((direct.formation_factor / r.formation_factor.unwrap() - 1.0).abs() < 1e-9);
    }

    fn check(size_ratio: f64, network_g: f64, direct_q: f64, direct_dp: f64) -> ConduitCheck {
        ConduitCheck::new(Conduit::Throat { throat: 0, pores: [0, 1] }, size_ratio, network_g, 1.0, direct_q, direct_dp)
    }

    #[test]
    fn classes_weight_the_log_ratio_by_resolved_flow() {
        // Class 0.3–0.5: ratios 2 (flow 3) and 1/2 (flow 1): exp((3 ln 2 − ln 2)/4) = √2.
        // Class 0.9–1 (ρ = 1 included): ratio 1. A throat with flow against its pressure
        // difference has no resolved conductance and is left out of every class.
        let checks = [
            check(0.4, 2.0, 3.0, 3.0),
            check(0.35, 0.5, 1.0, 1.0),
            check(1.0, 4.0, 4.0, 1.0),
            check(0.4, 1.0, -1.0, 1.0),
        ];
        let s = summarise(&checks);
        assert_eq!(s.len(), 3, "{s:?}");
        assert_eq!((s[0].size_ratio, s[0].conduits), ([0.3, 0.5], 2));
        assert!((s[0].conductance_ratio - 2f64.sqrt()).abs() < 1e-12);
        assert!((s[0].flow_share - 0.5).abs() < 1e-12);
        assert_eq!((s[1].size_ratio, s[1].conduits, s[1].conductance_ratio), ([0.9, 1.0], 1, 1.0));
        let all = &s[2];
        assert_eq!((all.size_ratio, all.conduits, all.flow_share), ([0.0, 1.0], 3, 1.0));
        assert!((all.conductance_ratio - (2f64.ln() * 2.0 / 8.0).exp()).abs() < 1e-12);
    }
}

//! The flow from one pore region into another, extracted from a resolved velocity field in
//! weak form (Babuška & Miller 1984, "The post-processing approach in the finite element
//! method, part 1: calculation of displacements, stresses and other higher derivatives of the
//! displacements", Int. J. Numer. Meth. Eng. 20, 1085–1109), instead of summed over the voxel
//! faces of the interface.
//!
//! Each region r (a pore, or the inlet or outlet beyond the flow axis's end faces) gets a smooth
//! indicator φ_r: at a voxel, the share of region r among the fluid voxels of the cube of
//! half-width [`MOLLIFIER_HALF_WIDTH`] around it. The φ_r are a partition of unity on the fluid
//! and its first solid layer. For a divergence-free u with u · n = 0 on the walls,
//!
//!   Q_ab = ∫ u · (φ_a ∇φ_b − φ_b ∇φ_a) dV
//!
//! is the flow from a into b through any surface separating them inside the band where both
//! φ are non-zero, and Σ_b Q_ab = −∫ u · ∇φ_a is a's net outflow. The band averages the
//! velocity over a few voxels either side of the interface, so the flux does not hinge on the
//! velocity normal to the staircase walls next to it (which a voxel-averaged field has at a
//! bend, and which a sum over the interface's faces loses). A pore's balance Σ_b Q_ab is the
//! field's divergence tested against φ_a: zero for a mass-conserving field to the quadrature
//! error of the voxel sum.
//!
//! The image is extended by the boundary condition every model of `poresph compare` shares:
//! the crop and its mirror image along the flow axis as one period, and lateral symmetry planes.
//! Beyond each end face along the flow axis the fluid belongs to the inlet or outlet region;
//! beyond a lateral face the image is mirrored with its own pores. Velocities in the mirrored
//! copies follow the mirror (the normal component reverses across a symmetry plane; across a
//! flow-axis end the field is the mirrored flow under the same driving: axial component kept,
//! lateral ones reversed).
//!
//! Units: Q in velocity units times voxel² (voxel edge 1).

use crate::grid::{Axis, Dims, Grid};
use std::collections::HashMap;

/// Half-width of the cube over which each region's indicator is averaged (voxels): 1, the
/// narrowest band that spans the interface on both sides, so a one-voxel throat between two
/// pores still has a band inside the fluid.
pub const MOLLIFIER_HALF_WIDTH: usize = 1;

/// A region of the extended image: a pore, or the fluid beyond one of the flow axis's end faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Region {
    /// Pore region id (≥ 1, the watershed's numbering).
    Pore(u32),
    /// Beyond the low end face of the flow axis.
    Inlet,
    /// Beyond the high end face.
    Outlet,
}

/// Flow between every pair of regions whose bands overlap.
#[derive(Clone, Debug, Default)]
pub struct PairFluxes {
    /// Keyed by the two region codes in increasing order; the value is the flow from the first
    /// to the second.
    flows: HashMap<[u32; 2], f64>,
    /// Code of the inlet region; the outlet is one more.
    inlet: u32,
}

impl PairFluxes {
    /// The flow from `a` into `b` (zero where their bands do not meet).
    pub fn flow(&self, a: Region, b: Region) -> f64 {
        let (ca, cb) = (self.code(a), self.code(b));
        let q = self.flows.get(&[ca.min(cb), ca.max(cb)]).copied().unwrap_or(0.0);
        if ca < cb {
            q
        } else {
            -q
        }
    }

    /// Every pair's flow, keyed by the two region codes in increasing order (pores by their
    /// id, then the inlet and the outlet), from the first to the second.
    pub fn flows(&self) -> impl Iterator<Item = (&[u32; 2], &f64)> {
        self.flows.iter()
    }

    /// Flows keyed by region-code pairs in increasing order (the first to the second), with
    /// `inlet` the inlet's code.
    pub(crate) fn from_flows(flows: HashMap<[u32; 2], f64>, inlet: u32) -> Self {
        PairFluxes { flows, inlet }
    }

    fn code(&self, r: Region) -> u32 {
        match r {
            Region::Pore(p) => p,
            Region::Inlet => self.inlet,
            Region::Outlet => self.inlet + 1,
        }
    }
}

/// The pairwise flows of `velocity` (per voxel, C order, zero in solid) between the regions of
/// `regions` (0 solid, pores numbered from 1, at most `pores` of them), flow along `axis`.
pub fn pair_fluxes(regions: &Grid<u32>, pores: usize, velocity: &[[f32; 3]], axis: Axis) -> PairFluxes {
    RegionIndicators::new(regions, pores, axis).voxel_fluxes(velocity)
}

/// Every region's smooth indicator φ_r on the extended image (module docs): the test functions
/// of the weak form, built once per partition and shared by the voxel-field estimator here and
/// the particle estimator of [`crate::point_flux`].
pub struct RegionIndicators {
    pub(crate) ext: Extended,
    /// Region code per extended voxel (0 solid; the inlet's and outlet's codes follow the
    /// pores').
    pub(crate) labels: Vec<u32>,
    pub(crate) phi: Indicators,
    /// Code of the inlet region; the outlet is one more.
    pub(crate) inlet: u32,
}

impl RegionIndicators {
    /// The indicators of the regions of `regions` (0 solid, pores numbered from 1, at most
    /// `pores` of them), flow along `axis`.
    pub fn new(regions: &Grid<u32>, pores: usize, axis: Axis) -> Self {
        let w = MOLLIFIER_HALF_WIDTH;
        let inlet = pores as u32 + 1;
        let ext = Extended::new(regions.dims(), axis, 2 * w + 2);
        let labels: Vec<u32> = (0..ext.len()).map(|e| ext.label(regions, e, inlet)).collect();
        let phi = Indicators::new(&ext, &labels, w);
        RegionIndicators { ext, labels, phi, inlet }
    }

    /// The pairwise flows of `velocity` (per voxel of the image, C order, zero in solid): the
    /// weak-form integral as a sum over voxels, ∇φ by central differences.
    pub fn voxel_fluxes(&self, velocity: &[[f32; 3]]) -> PairFluxes {
        let (ext, labels, phi) = (&self.ext, &self.labels, &self.phi);
        let w = MOLLIFIER_HALF_WIDTH;
        let strides = ext.strides();
        let mut flows: HashMap<[u32; 2], f64> = HashMap::new();
        let mut near: Vec<u32> = Vec::new();
        for e in 0..ext.len() {
            if labels[e] == 0 || !ext.summed(e, w + 1) {
                continue;
            }
            // Every region whose indicator is non-zero here or at a face neighbour.
            near.clear();
            for &(r, _) in phi.at(e) {
                near.push(r);
            }
            for s in strides {
                for &(r, _) in phi.at(e + s).iter().chain(phi.at(e - s)) {
                    if !near.contains(&r) {
                        near.push(r);
                    }
                }
            }
            if near.len() < 2 {
                continue;
            }
            near.sort_unstable();
            let u = ext.velocity(velocity, e);
            let grad = |r: u32| -> [f64; 3] {
                let mut g = [0.0; 3];
                for (d, &s) in strides.iter().enumerate() {
                    g[d] = 0.5 * (phi.value(e + s, r) - phi.value(e - s, r));
                }
                g
            };
            let dot = |g: [f64; 3]| u[0] * g[0] + u[1] * g[1] + u[2] * g[2];
            for (i, &a) in near.iter().enumerate() {
                let (pa, ga) = (phi.value(e, a), dot(grad(a)));
                for &b in &near[i + 1..] {
                    let q = pa * dot(grad(b)) - phi.value(e, b) * ga;
                    if q != 0.0 {
                        *flows.entry([a, b]).or_insert(0.0) += q;
                    }
                }
            }
        }
        PairFluxes { flows, inlet: self.inlet }
    }
}

/// The image padded by `pad` voxels on every side under the shared boundary condition.
pub(crate) struct Extended {
    pub(crate) image: Dims,
    /// Flow axis as an x, y, z index.
    pub(crate) axis: usize,
    pub(crate) pad: usize,
    /// Extended extents (x, y, z).
    pub(crate) n: [usize; 3],
}

impl Extended {
    fn new(image: Dims, axis: Axis, pad: usize) -> Self {
        let n = [image.nx + 2 * pad, image.ny + 2 * pad, image.nz + 2 * pad];
        Extended { image, axis: axis.xyz_index(), pad, n }
    }

    pub(crate) fn len(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    pub(crate) fn strides(&self) -> [usize; 3] {
        [1, self.n[0], self.n[0] * self.n[1]]
    }

    /// Extended coordinates (x, y, z) of `e`.
    pub(crate) fn coords(&self, e: usize) -> [usize; 3] {
        [e % self.n[0], (e / self.n[0]) % self.n[1], e / (self.n[0] * self.n[1])]
    }

    /// Whether `e` is inside the image laterally and at most `depth` voxels beyond the flow
    /// axis's end faces: the voxels the flux integral runs over. The lateral mirrors carry no
    /// flow across the symmetry planes (u · n = 0 there), so the integral stops at them; beyond
    /// the end faces lies the inlet's or outlet's side of a face contact's band.
    fn summed(&self, e: usize, depth: usize) -> bool {
        let c = self.coords(e);
        let m = [self.image.nx, self.image.ny, self.image.nz];
        (0..3).all(|d| {
            let reach = if d == self.axis { depth } else { 0 };
            c[d] + reach >= self.pad && c[d] < self.pad + m[d] + reach
        })
    }

    /// The image voxel `e` mirrors, and per axis whether it was reflected an odd number of
    /// times.
    fn source(&self, e: usize) -> (usize, [bool; 3]) {
        let c = self.coords(e);
        let m = [self.image.nx, self.image.ny, self.image.nz];
        let mut s = [0usize; 3];
        let mut odd = [false; 3];
        for d in 0..3 {
            // Position in the image's mirrored period of 2 m.
            let t = (c[d] as i64 - self.pad as i64).rem_euclid(2 * m[d] as i64) as usize;
            (s[d], odd[d]) = if t < m[d] { (t, false) } else { (2 * m[d] - 1 - t, true) };
        }
        (self.image.index(s[2], s[1], s[0]), odd)
    }

    /// Region code at `e`: the mirrored pore, or the inlet / outlet code for fluid beyond the
    /// flow axis's ends, 0 in solid.
    fn label(&self, regions: &Grid<u32>, e: usize, inlet: u32) -> u32 {
        let (i, _) = self.source(e);
        let r = regions.as_slice()[i];
        if r == 0 {
            return 0;
        }
        let c = self.coords(e)[self.axis];
        if c < self.pad {
            inlet
        } else if c >= self.pad + [self.image.nx, self.image.ny, self.image.nz][self.axis] {
            inlet + 1
        } else {
            r
        }
    }

    /// Velocity at `e` under the mirrors (module docs).
    fn velocity(&self, velocity: &[[f32; 3]], e: usize) -> [f64; 3] {
        let (i, odd) = self.source(e);
        let v = velocity[i];
        let mut u = [v[0] as f64, v[1] as f64, v[2] as f64];
        for (d, ud) in u.iter_mut().enumerate() {
            let lateral_mirror = d != self.axis && odd[d];
            let flow_mirror = d != self.axis && odd[self.axis];
            if lateral_mirror != flow_mirror {
                *ud = -*ud;
            }
        }
        u
    }
}

/// Each region's smooth indicator per extended voxel, stored sparsely.
pub(crate) struct Indicators {
    start: Vec<u32>,
    entries: Vec<(u32, f64)>,
}

impl Indicators {
    /// Cube averages of half-width `w`, for every voxel at least `w` inside the padding.
    fn new(ext: &Extended, labels: &[u32], w: usize) -> Self {
        let mut start = Vec::with_capacity(ext.len() + 1);
        let mut entries = Vec::new();
        let mut counts: Vec<(u32, u32)> = Vec::new();
        let iw = w as i64;
        for e in 0..ext.len() {
            start.push(entries.len() as u32);
            let c = ext.coords(e);
            if (0..3).any(|d| c[d] < w || c[d] + w >= ext.n[d]) {
                continue;
            }
            counts.clear();
            let mut fluid = 0u32;
            for dz in -iw..=iw {
                for dy in -iw..=iw {
                    for dx in -iw..=iw {
                        let x = (c[0] as i64 + dx) as usize;
                        let y = (c[1] as i64 + dy) as usize;
                        let z = (c[2] as i64 + dz) as usize;
                        let r = labels[(z * ext.n[1] + y) * ext.n[0] + x];
                        if r == 0 {
                            continue;
                        }
                        fluid += 1;
                        match counts.iter_mut().find(|(l, _)| *l == r) {
                            Some((_, k)) => *k += 1,
                            None => counts.push((r, 1)),
                        }
                    }
                }
            }
            entries.extend(counts.iter().map(|&(r, k)| (r, k as f64 / fluid as f64)));
        }
        start.push(entries.len() as u32);
        Indicators { start, entries }
    }

    pub(crate) fn at(&self, e: usize) -> &[(u32, f64)] {
        &self.entries[self.start[e] as usize..self.start[e + 1] as usize]
    }

    pub(crate) fn value(&self, e: usize, r: u32) -> f64 {
        self.at(e).iter().find(|(l, _)| *l == r).map_or(0.0, |&(_, v)| v)
    }
}

/// The test duct along x, 2 × 3 voxels, 8 long, split into pores 1 (x < 4) and 2.
#[cfg(test)]
pub(crate) fn test_duct() -> Grid<u32> {
    Grid::from_fn(Dims::new(2, 3, 8).unwrap(), |_, _, x| if x < 4 { 1 } else { 2 })
}

/// Asserts that `f` carries the test duct's section flow of 6 (a uniform velocity 1 along x)
/// from the inlet into pore 1, from 1 into 2 and from 2 into the outlet (to 1e-12), and nothing
/// from the inlet straight into pore 2.
#[cfg(test)]
pub(crate) fn assert_duct_section_flux(f: &PairFluxes) {
    let (p1, p2) = (Region::Pore(1), Region::Pore(2));
    for (q, name) in [
        (f.flow(Region::Inlet, p1), "inlet → 1"),
        (f.flow(p1, p2), "1 → 2"),
        (f.flow(p2, Region::Outlet), "2 → outlet"),
    ] {
        assert!((q - 6.0).abs() < 1e-12, "{name}: {q}");
    }
    assert_eq!(f.flow(Region::Inlet, p2), 0.0);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The test duct with a uniform velocity 1 along x: every plane carries the section's flow
    /// of 6.
    #[test]
    fn a_uniform_duct_flow_is_the_section_flux_at_every_interface() {
        let regions = test_duct();
        let velocity = vec![[1.0f32, 0.0, 0.0]; regions.dims().len()];
        let f = pair_fluxes(&regions, 2, &velocity, Axis::X);
        assert_duct_section_flux(&f);
        assert!((f.flow(Region::Pore(2), Region::Pore(1)) + 6.0).abs() < 1e-12);
    }

    /// A circulation inside a random pore space, u = ∇ × A by central differences with A zero
    /// next to the solid and the image faces, so u vanishes in the solid and its central
    /// divergence vanishes everywhere: every region's net outflow is zero to round-off, though
    /// the field crosses the interfaces both ways.
    #[test]
    fn a_discretely_divergence_free_field_balances_every_region() {
        let dims = Dims::new(10, 11, 12).unwrap();
        let mut seed = 12345u64;
        let mut rand = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) as f64 / (1u64 << 31) as f64
        };
        let solid: Vec<bool> = (0..dims.len()).map(|_| rand() < 0.15).collect();
        let regions =
            Grid::from_fn(
                dims,
                |z, y, x| if solid[dims.index(z, y, x)] { 0 } else { 1 + (x / 4 + 3 * (y / 6)) as u32 },
            );
        let inside = |z: usize, y: usize, x: usize| {
            let far = [(z, dims.nz), (y, dims.ny), (x, dims.nx)].iter().all(|&(c, n)| c >= 2 && c + 2 < n);
            far && (-1i64..=1).all(|dz| {
                (-1i64..=1).all(|dy| {
                    (-1i64..=1).all(|dx| {
                        let (zz, yy, xx) =
                            ((z as i64 + dz) as usize, (y as i64 + dy) as usize, (x as i64 + dx) as usize);
                        !solid[dims.index(zz, yy, xx)]
                    })
                })
            })
        };
        let a: Vec<[f64; 3]> = (0..dims.len())
            .map(|i| {
                let (z, y, x) = dims.coords(i);
                if inside(z, y, x) {
                    [rand() - 0.5, rand() - 0.5, rand() - 0.5]
                } else {
                    [0.0; 3]
                }
            })
            .collect();
        // Central-difference curl; A is zero within two voxels of the faces, so the
        // neighbours used here always exist where A's neighbourhood is non-zero.
        let at = |z: usize, y: usize, x: usize, d: [i64; 3], c: usize| {
            let (zz, yy, xx) = (z as i64 + d[2], y as i64 + d[1], x as i64 + d[0]);
            if zz < 0 || yy < 0 || xx < 0 || zz >= dims.nz as i64 || yy >= dims.ny as i64 || xx >= dims.nx as i64 {
                return 0.0;
            }
            a[dims.index(zz as usize, yy as usize, xx as usize)][c]
        };
        let velocity: Vec<[f32; 3]> = (0..dims.len())
            .map(|i| {
                let (z, y, x) = dims.coords(i);
                let d = |axis: usize, c: usize| {
                    let mut e = [0i64; 3];
                    e[axis] = 1;
                    let m = [-e[0], -e[1], -e[2]];
                    0.5 * (at(z, y, x, e, c) - at(z, y, x, m, c))
                };
                [d(1, 2) - d(2, 1), d(2, 0) - d(0, 2), d(0, 1) - d(1, 0)].map(|v| v as f32)
            })
            .collect();
        // The velocity is stored in f32: the central divergence of the rounded field is zero
        // to ~1e-7 of the field per voxel, summed over a few hundred band voxels.
        let f = pair_fluxes(&regions, 6, &velocity, Axis::X);
        let mut net = HashMap::<u32, f64>::new();
        let mut crossing = 0.0f64;
        for (&[a, b], &q) in &f.flows {
            *net.entry(a).or_insert(0.0) += q;
            *net.entry(b).or_insert(0.0) -= q;
            crossing += q.abs();
        }
        assert!(crossing > 0.1, "the field must cross the interfaces: {crossing}");
        for (r, q) in net {
            assert!(q.abs() < 1e-6 * crossing, "region {r}: net outflow {q} (interfaces carry {crossing})");
        }
    }
}

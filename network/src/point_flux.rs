//! The weak-form flows between regions ([`crate::weak_flux`]) of a flow carried by moving
//! points (particles) instead of a voxel field: Q_ab = Σ_i V_i v_i · (φ_a ∇φ_b − φ_b ∇φ_a)(x_i),
//! with each region's indicator φ_r interpolated trilinearly between the voxel centres.
//!
//! The trilinear interpolant of a partition of unity is one too, wherever the eight voxel
//! centres around a point all have fluid in their cube (true at any point of a fluid voxel),
//! so Σ_b Q_ab = −Σ_i V_i v_i · ∇φ_a(x_i): the rate of change of the region's φ-weighted
//! content Σ_i V_i φ_a(x_i) as the points move (φ is continuous). Summed over the steps of a
//! run, a region's net outflow is its content's change over the window divided by the window's
//! length, up to the step's first-order quadrature error: a steady flow of conserved particles
//! balances every region to that change, whatever the spacing of the points.
//!
//! The boundary condition is the one the voxel estimator applies: points near a flow-axis end
//! face also count as their mirror images beyond it (in the inlet or outlet region), with the
//! lateral velocity reversed; the lateral faces are symmetry planes that no point crosses.
//!
//! Units: positions in voxels of the image (voxel edge 1, the image from 0 to its extent),
//! Q in velocity units times the points' weight (a volume) per voxel.

use crate::weak_flux::{PairFluxes, RegionIndicators, MOLLIFIER_HALF_WIDTH};
use rayon::prelude::*;
use std::collections::HashMap;

/// How far beyond an end face a region's interpolated indicator reaches (voxels): the cube
/// half-width plus half a voxel, rounded up to whole voxels.
const GHOST_DEPTH: f64 = MOLLIFIER_HALF_WIDTH as f64 + 1.0;

/// The most regions a cell can see: its corners' cubes together cover a block of
/// (2w + 2)³ voxels.
const MAX_REGIONS: usize = (2 * MOLLIFIER_HALF_WIDTH + 2).pow(3);

/// Points taken in parallel in chunks of at least this many; the sums are added chunk by chunk
/// in order, so the result does not depend on the thread count.
const CHUNK: usize = 4096;

/// The indicators of one trilinear cell (the cube between eight voxel centres) where at least
/// two regions are non-zero.
#[derive(Clone, Copy, Debug)]
struct Cell {
    /// First region's entry in `values` (eight corners per region, regions in increasing
    /// order of code).
    region: u32,
    /// Number of regions.
    count: u32,
    /// First slot in `pair_slots`: one per pair of regions i < j, in order.
    pair: u32,
}

/// Running sums of point flows between regions.
pub struct PointFluxes {
    /// Extended extents (x, y, z) and strides.
    n: [usize; 3],
    strides: [usize; 3],
    pad: f64,
    /// Flow axis as an x, y, z index, and the image's extent along it (voxels).
    axis: usize,
    length: f64,
    /// Per extended voxel as a cell's lowest corner: index into `cells`, or `u32::MAX` where
    /// fewer than two regions are non-zero.
    cell_of: Vec<u32>,
    cells: Vec<Cell>,
    /// φ at the cell's eight corners per region (corner k: bit d of k is the step along d).
    values: Vec<f64>,
    /// Pair slot per pair of a cell's regions.
    pair_slots: Vec<u32>,
    /// Region codes (increasing) per slot.
    pairs: Vec<[u32; 2]>,
    /// Σ weight · (φ_a u·∇φ_b − φ_b u·∇φ_a) per slot.
    sums: Vec<f64>,
    inlet: u32,
}

impl PointFluxes {
    /// Empty sums over the regions of `indicators`.
    pub fn new(indicators: &RegionIndicators) -> Self {
        let ext = &indicators.ext;
        let phi = &indicators.phi;
        let n = ext.n;
        let strides = ext.strides();
        let corners: [usize; 8] = std::array::from_fn(|k| (0..3).filter(|d| k >> d & 1 == 1).map(|d| strides[d]).sum());
        let mut cell_of = vec![u32::MAX; ext.len()];
        let (mut cells, mut values, mut pair_slots) = (Vec::new(), Vec::new(), Vec::new());
        let mut slot_of: HashMap<[u32; 2], u32> = HashMap::new();
        let mut pairs = Vec::new();
        let mut near: Vec<u32> = Vec::new();
        for (e, slot) in cell_of.iter_mut().enumerate() {
            let c = ext.coords(e);
            if (0..3).any(|d| c[d] + 1 >= n[d]) {
                continue;
            }
            near.clear();
            for &o in &corners {
                for &(r, _) in phi.at(e + o) {
                    if !near.contains(&r) {
                        near.push(r);
                    }
                }
            }
            if near.len() < 2 {
                continue;
            }
            near.sort_unstable();
            *slot = cells.len() as u32;
            cells.push(Cell {
                region: (values.len() / 8) as u32,
                count: near.len() as u32,
                pair: pair_slots.len() as u32,
            });
            for &r in &near {
                values.extend(corners.iter().map(|&o| phi.value(e + o, r)));
            }
            for (i, &a) in near.iter().enumerate() {
                for &b in &near[i + 1..] {
                    let s = *slot_of.entry([a, b]).or_insert_with(|| {
                        pairs.push([a, b]);
                        pairs.len() as u32 - 1
                    });
                    pair_slots.push(s);
                }
            }
        }
        let sums = vec![0.0; pairs.len()];
        PointFluxes {
            n,
            strides,
            pad: ext.pad as f64,
            axis: ext.axis,
            length: [ext.image.nx, ext.image.ny, ext.image.nz][ext.axis] as f64,
            cell_of,
            cells,
            values,
            pair_slots,
            pairs,
            sums,
            inlet: indicators.inlet,
        }
    }

    /// Forgets every sum.
    pub fn clear(&mut self) {
        self.sums.iter_mut().for_each(|s| *s = 0.0);
    }

    /// Adds `count` points, point i at `point(i)` = (position in voxels inside the image,
    /// velocity), each of weight `weight`; points near an end face also count as their mirror
    /// images beyond it (module docs).
    pub fn add(&mut self, count: usize, weight: f64, point: impl Fn(usize) -> ([f64; 3], [f64; 3]) + Sync) {
        let chunk = CHUNK.max(count.div_ceil(64));
        let this = &*self;
        let partial: Vec<Vec<f64>> = (0..count.div_ceil(chunk))
            .into_par_iter()
            .map(|c| {
                let mut sums = vec![0.0; this.pairs.len()];
                for i in c * chunk..((c + 1) * chunk).min(count) {
                    let (x, u) = point(i);
                    this.add_with_ghosts(x, u, weight, &mut sums);
                }
                sums
            })
            .collect();
        for p in partial {
            for (s, q) in self.sums.iter_mut().zip(p) {
                *s += q;
            }
        }
    }

    /// The running sums, one per pair of regions (to pass back to [`Self::fluxes_since`]).
    pub fn sums(&self) -> &[f64] {
        &self.sums
    }

    /// The flows summed so far, times `scale`.
    pub fn fluxes(&self, scale: f64) -> PairFluxes {
        self.fluxes_since(&[], scale)
    }

    /// The flows summed since `earlier` (a copy of [`Self::sums`] taken then; empty: since the
    /// start), times `scale`.
    pub fn fluxes_since(&self, earlier: &[f64], scale: f64) -> PairFluxes {
        let before = |i: usize| earlier.get(i).copied().unwrap_or(0.0);
        let flows = self.pairs.iter().zip(&self.sums).enumerate().map(|(i, (&p, &s))| (p, (s - before(i)) * scale));
        PairFluxes::from_flows(flows.collect(), self.inlet)
    }

    fn add_with_ghosts(&self, x: [f64; 3], u: [f64; 3], weight: f64, sums: &mut [f64]) {
        self.add_point(x, u, weight, sums);
        let a = self.axis;
        let mirrored = |at: f64| {
            let (mut xg, mut ug) = (x, u);
            xg[a] = at;
            for (d, v) in ug.iter_mut().enumerate() {
                if d != a {
                    *v = -*v;
                }
            }
            (xg, ug)
        };
        if x[a] < GHOST_DEPTH {
            let (xg, ug) = mirrored(-x[a]);
            self.add_point(xg, ug, weight, sums);
        }
        if x[a] > self.length - GHOST_DEPTH {
            let (xg, ug) = mirrored(2.0 * self.length - x[a]);
            self.add_point(xg, ug, weight, sums);
        }
    }

    fn add_point(&self, x: [f64; 3], u: [f64; 3], weight: f64, sums: &mut [f64]) {
        // Cell between voxel centres (centre of voxel i at i + 1/2) and the offset in it.
        let mut e = 0usize;
        let mut t = [0.0; 3];
        for d in 0..3 {
            let s = x[d] + self.pad - 0.5;
            let i = s.floor();
            if i < 0.0 || i as usize + 1 >= self.n[d] {
                return;
            }
            t[d] = s - i;
            e += i as usize * self.strides[d];
        }
        let Some(cell) = self.cells.get(self.cell_of[e] as usize) else {
            return;
        };
        // Trilinear weights of the corners and their gradients.
        let mut w = [0.0; 8];
        let mut dw = [[0.0; 3]; 8];
        for k in 0..8 {
            let f: [f64; 3] = std::array::from_fn(|d| if k >> d & 1 == 1 { t[d] } else { 1.0 - t[d] });
            let sign: [f64; 3] = std::array::from_fn(|d| if k >> d & 1 == 1 { 1.0 } else { -1.0 });
            w[k] = f[0] * f[1] * f[2];
            dw[k] = [sign[0] * f[1] * f[2], sign[1] * f[0] * f[2], sign[2] * f[0] * f[1]];
        }
        let m = cell.count as usize;
        let mut phi = [0.0; MAX_REGIONS];
        let mut flux = [0.0; MAX_REGIONS];
        for j in 0..m {
            let v = &self.values[(cell.region as usize + j) * 8..][..8];
            let mut g = [0.0; 3];
            for k in 0..8 {
                phi[j] += w[k] * v[k];
                for d in 0..3 {
                    g[d] += dw[k][d] * v[k];
                }
            }
            flux[j] = u[0] * g[0] + u[1] * g[1] + u[2] * g[2];
        }
        let mut slot = cell.pair as usize;
        for i in 0..m {
            for j in i + 1..m {
                sums[self.pair_slots[slot] as usize] += weight * (phi[i] * flux[j] - phi[j] * flux[i]);
                slot += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Axis, Dims, Grid};
    use crate::weak_flux::{assert_duct_section_flux, test_duct};

    /// The duct of the voxel estimator's test (2 × 3 voxels, 8 long along x, pores 1 and 2
    /// split at x = 4) filled with points on a 2³ sub-lattice per voxel, weight 1/8 each,
    /// moving at 1 along x: the trilinear indicators change linearly across each band, so the
    /// lattice sums them exactly and every interface carries the section's flow of 6, the end
    /// faces through the points' mirror images.
    #[test]
    fn lattice_points_in_a_uniform_duct_carry_the_section_flux() {
        let mut points = PointFluxes::new(&RegionIndicators::new(&test_duct(), 2, Axis::X));
        let k = 2;
        let (nx, ny, nz) = (8 * k, 3 * k, 2 * k);
        let at = |i: usize| {
            let (x, y, z) = (i % nx, (i / nx) % ny, i / (nx * ny));
            let c = |j: usize| (j as f64 + 0.5) / k as f64;
            ([c(x), c(y), c(z)], [1.0, 0.0, 0.0])
        };
        points.add(nx * ny * nz, 1.0 / (k * k * k) as f64, at);
        assert_duct_section_flux(&points.fluxes(1.0));
    }

    /// Points circling through a patchwork of regions, some loops reaching within a voxel of
    /// the end faces: over whole turns each pore's net outflow is its content's change, zero
    /// up to the step's first-order error (the left sum of a piecewise-smooth integrand over
    /// n steps: relative error of order 1/n; 3e-6 of the crossing flow at 20 000 steps per
    /// turn, bound 1e-4). A point's flow that did not follow its content would leave a pore
    /// it circles out of balance by the order of that flow.
    #[test]
    fn points_on_closed_loops_balance_every_pore() {
        let dims = Dims::new(9, 10, 12).unwrap();
        let regions = Grid::from_fn(dims, |z, y, x| 1 + (x / 3 + 4 * (y / 4) + 12 * (z / 5)) as u32);
        let pores = regions.as_slice().iter().copied().max().unwrap() as usize;
        let mut points = PointFluxes::new(&RegionIndicators::new(&regions, pores, Axis::X));
        // Loops in the x–y plane: centre, radius, height z, angular speed 2π per unit time.
        let loops: Vec<([f64; 2], f64, f64)> = (0..24)
            .map(|i| {
                let f = i as f64;
                let r = 1.0 + (f * 0.37) % 2.5;
                let cx = r + 0.3 + (f * 2.71) % (12.0 - 2.0 * r - 0.6);
                let cy = r + 0.3 + (f * 1.93) % (10.0 - 2.0 * r - 0.6);
                ([cx, cy], r, 0.5 + (f * 3.17) % 8.0)
            })
            .collect();
        let steps = 20_000;
        let dt = 1.0 / steps as f64;
        for n in 0..steps {
            let w = std::f64::consts::TAU;
            let th = w * n as f64 * dt;
            points.add(loops.len(), dt, |i| {
                let ([cx, cy], r, z) = loops[i];
                ([cx + r * th.cos(), cy + r * th.sin(), z], [-w * r * th.sin(), w * r * th.cos(), 0.0])
            });
        }
        let f = points.fluxes(1.0);
        let mut net = vec![0.0f64; pores + 3];
        let mut crossing = 0.0f64;
        for (&[a, b], &q) in f.flows() {
            net[a as usize] += q;
            net[b as usize] -= q;
            crossing += q.abs();
        }
        assert!(crossing > 1.0, "the loops must cross interfaces: {crossing}");
        for (r, q) in net.iter().enumerate().take(pores + 1) {
            assert!(q.abs() < 1e-4 * crossing, "pore {r}: net outflow {q} (interfaces carry {crossing})");
        }
    }
}

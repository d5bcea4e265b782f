//! Connected-component labeling of a binary phase with 6, 18 or 26 connectivity.
//!
//! Output labels are compact `u32`: 0 = not in the phase, 1..=count = component id, numbered
//! in order of each component's first voxel in C order (so the result does not depend on the
//! thread count).
//!
//! Algorithm: slab-parallel two-pass union-find over x-runs.
//! 1. The z axis is cut into slabs, one rayon task each. A slab is scanned plane by plane, row by
//!    row, into maximal runs of phase voxels along x; each run gets a provisional label from the
//!    runs it touches in the already-scanned neighbour rows (which rows and how far the touch
//!    reaches depends on the connectivity, see [`NeighbourRow`]). Touching runs with different
//!    labels are merged in a slab-local union-find whose root is always the smallest label, so
//!    local components come out numbered in C order of their first voxel.
//! 2. The slabs are stitched: the runs of each slab's first plane are united (global union-find,
//!    root = smallest id) with the touching runs of the previous slab's last plane.
//! 3. Roots are numbered in increasing global id, which is the C order of first voxels because
//!    slabs follow z and local ids follow C order within a slab. [`label_runs`] stops here, with
//!    the runs and their final ids ([`RunLabels`]); [`label`] then writes the label volume once,
//!    run by run, in parallel per plane.
//!
//! Memory: the 4-byte label per voxel (none for [`label_runs`]), 12 bytes per run (a few MB
//! for a segmented rock; at worst, for salt-and-pepper noise, about 3 bytes per voxel) and one
//! `u32` per provisional label in the union-finds. No per-voxel graph nodes. Time: O(N) for the run scan and the write, plus a
//! near-constant union-find factor per touching run pair.

use crate::grid::{Dims, Grid};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Voxel neighbourhood: faces (6), faces + edges (18), faces + edges + corners (26).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Connectivity {
    /// Face neighbours only.
    Six,
    /// Face and edge neighbours.
    Eighteen,
    /// Face, edge and corner neighbours (default: the pore graph of the seed method).
    #[default]
    TwentySix,
}

impl Connectivity {
    /// Builds from 6, 18 or 26.
    pub fn from_count(n: u32) -> Option<Self> {
        match n {
            6 => Some(Connectivity::Six),
            18 => Some(Connectivity::Eighteen),
            26 => Some(Connectivity::TwentySix),
            _ => None,
        }
    }

    /// 6, 18 or 26.
    pub fn count(self) -> u32 {
        match self {
            Connectivity::Six => 6,
            Connectivity::Eighteen => 18,
            Connectivity::TwentySix => 26,
        }
    }

    /// Whether the offset `(dz, dy, dx)` (each in -1..=1, not all zero) is a neighbour.
    pub fn contains(self, dz: i32, dy: i32, dx: i32) -> bool {
        let manhattan = dz.abs() + dy.abs() + dx.abs();
        match self {
            Connectivity::Six => manhattan == 1,
            Connectivity::Eighteen => manhattan == 1 || manhattan == 2,
            Connectivity::TwentySix => manhattan >= 1,
        }
    }

    /// Neighbour offsets `(dz, dy, dx)` of this connectivity.
    pub fn offsets(self) -> Vec<(i32, i32, i32)> {
        let mut out = Vec::with_capacity(26);
        for dz in -1i32..=1 {
            for dy in -1i32..=1 {
                for dx in -1i32..=1 {
                    if self.contains(dz, dy, dx) {
                        out.push((dz, dy, dx));
                    }
                }
            }
        }
        out
    }

    /// The already-scanned rows a run in row `(z, y)` can touch, for a C-order scan.
    fn backward_rows(self) -> &'static [NeighbourRow] {
        const fn row(dz: i32, dy: i32, reach: u32) -> NeighbourRow {
            NeighbourRow { dz, dy, reach }
        }
        const SIX: [NeighbourRow; 2] = [row(0, -1, 0), row(-1, 0, 0)];
        const EIGHTEEN: [NeighbourRow; 4] = [row(0, -1, 1), row(-1, -1, 0), row(-1, 0, 1), row(-1, 1, 0)];
        const TWENTY_SIX: [NeighbourRow; 4] = [row(0, -1, 1), row(-1, -1, 1), row(-1, 0, 1), row(-1, 1, 1)];
        match self {
            Connectivity::Six => &SIX,
            Connectivity::Eighteen => &EIGHTEEN,
            Connectivity::TwentySix => &TWENTY_SIX,
        }
    }
}

/// Component labels of one phase. Invariant: every label in `grid` is ≤ `count`.
#[derive(Clone, Debug)]
pub struct Labels {
    /// 0 outside the phase, else the component id in 1..=count.
    pub grid: Grid<u32>,
    /// Number of components.
    pub count: u32,
}

/// Component labels of one phase as x-runs, without a voxel grid: 12 bytes per run instead of
/// 4 per voxel. Invariant: every run's id is in 1..=count; the runs of a row are disjoint and
/// in increasing x.
#[derive(Clone, Debug)]
pub struct RunLabels {
    dims: Dims,
    /// Every run of the image, row by row (`x0`, `x1` inclusive, `label` = final id).
    runs: Vec<Run>,
    /// Row `r = z · ny + y` is `runs[row_start[r]..row_start[r + 1]]`.
    row_start: Vec<usize>,
    /// Number of components.
    pub count: u32,
}

impl RunLabels {
    /// Shape of the labeled image.
    pub fn dims(&self) -> Dims {
        self.dims
    }

    /// The runs of row `r = z · ny + y` as `(x0, x1, id)`, `x0..=x1` inclusive, in increasing x.
    pub fn row(&self, r: usize) -> impl Iterator<Item = (usize, usize, u32)> + '_ {
        self.runs[self.row_start[r]..self.row_start[r + 1]]
            .iter()
            .map(|run| (run.x0 as usize, run.x1 as usize, run.label))
    }

    /// The id of voxel `i` (C order), 0 outside the phase.
    pub fn id_at(&self, i: usize) -> u32 {
        let (r, x) = (i / self.dims.nx, (i % self.dims.nx) as u32);
        let row = &self.runs[self.row_start[r]..self.row_start[r + 1]];
        let k = row.partition_point(|run| run.x1 < x);
        row.get(k).filter(|run| run.x0 <= x).map_or(0, |run| run.label)
    }

    /// Calls `f(i, id)` for every phase voxel of row `r`, `i` its C-order index, in increasing x.
    #[inline]
    pub fn for_each_voxel_of_row(&self, r: usize, mut f: impl FnMut(usize, u32)) {
        let base = r * self.dims.nx;
        for (x0, x1, id) in self.row(r) {
            for i in base + x0..=base + x1 {
                f(i, id);
            }
        }
    }

    /// The label volume (0 outside the phase).
    pub fn to_labels(&self) -> Labels {
        let d = self.dims;
        let mut labels = vec![0u32; d.len()];
        if d.nx > 0 {
            labels.par_chunks_mut(d.nx).enumerate().for_each(|(r, out)| {
                for (x0, x1, id) in self.row(r) {
                    out[x0..=x1].fill(id);
                }
            });
        }
        Labels { grid: Grid::from_vec(d, labels).expect("length matches dims"), count: self.count }
    }
}

/// A row `(z + dz, y + dy)` scanned before row `(z, y)`: a run `[x0, x1]` touches the runs of
/// that row that overlap `[x0 − reach, x1 + reach]`.
#[derive(Clone, Copy, Debug)]
struct NeighbourRow {
    dz: i32,
    dy: i32,
    reach: u32,
}

/// A maximal x-run of phase voxels `x0..=x1` with its provisional label.
#[derive(Clone, Copy, Debug)]
struct Run {
    x0: u32,
    x1: u32,
    label: u32,
}

/// The runs of a slab, row by row: row `r = z · ny + y` (z local to the slab) is
/// `runs[row_start[r]..row_start[r + 1]]`.
struct SlabRuns {
    runs: Vec<Run>,
    row_start: Vec<usize>,
}

impl SlabRuns {
    fn row(&self, r: usize) -> &[Run] {
        &self.runs[self.row_start[r]..self.row_start[r + 1]]
    }
}

/// Calls `touch(i, j)` for every run `a[i]` of one row that touches a run `b[j]` of an earlier
/// neighbour row, i.e. `b[j]` overlaps `[x0 − reach, x1 + reach]`. Linear merge of two sorted
/// run lists.
#[inline]
fn touching_runs(a: &[Run], b: &[Run], reach: u32, mut touch: impl FnMut(usize, usize)) {
    let mut p = 0;
    for (i, r) in a.iter().enumerate() {
        while p < b.len() && b[p].x1 + reach < r.x0 {
            p += 1;
        }
        for (j, q) in b[p..].iter().enumerate() {
            if q.x0 > r.x1 + reach {
                break;
            }
            touch(i, p + j);
        }
    }
}

/// Union-find over ids `1..parent.len()`, root = smallest id of the set (index 0 unused).
struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    fn new(len: usize) -> Self {
        UnionFind { parent: (0..len as u32).collect() }
    }

    /// Adds a singleton set and returns its id.
    fn push(&mut self) -> u32 {
        let id = self.parent.len() as u32;
        self.parent.push(id);
        id
    }

    #[inline]
    fn find(&mut self, mut i: u32) -> u32 {
        // Path halving.
        while self.parent[i as usize] != i {
            let grand = self.parent[self.parent[i as usize] as usize];
            self.parent[i as usize] = grand;
            i = grand;
        }
        i
    }

    /// Merges the sets of roots `a` and `b`, returns the new root (the smaller).
    #[inline]
    fn union_roots(&mut self, a: u32, b: u32) -> u32 {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        self.parent[hi as usize] = lo;
        lo
    }

    /// Numbers the sets 1, 2, ... in increasing order of their root: `out[i]` for every id.
    fn number_sets(&mut self) -> (Vec<u32>, u32) {
        let mut out = vec![0u32; self.parent.len()];
        let mut next = 0u32;
        for i in 1..self.parent.len() as u32 {
            let r = self.find(i);
            out[i as usize] = if r == i {
                next += 1;
                next
            } else {
                // r < i, already numbered.
                out[r as usize]
            };
        }
        (out, next)
    }
}

/// Result of scanning one slab: its runs and provisional label → slab-local component number.
struct SlabScan {
    runs: SlabRuns,
    local: Vec<u32>,
    components: u32,
}

/// Labels the `true` voxels of `mask`.
///
/// Exact for the given connectivity; parallel over z-slabs (rayon). Component ids are 1..=count
/// in C order of each component's first voxel, whatever the thread count.
pub fn label(mask: &Grid<bool>, connectivity: Connectivity) -> Labels {
    label_runs(mask, connectivity).to_labels()
}

/// [`label`] without the voxel grid: the same ids on the image's x-runs.
pub fn label_runs(mask: &Grid<bool>, connectivity: Connectivity) -> RunLabels {
    label_phase_runs(mask, true, connectivity)
}

/// [`label_runs`] of the voxels of `mask` equal to `phase`: `false` labels the other phase
/// (the solid of a pore mask) without a complemented copy of the mask.
pub fn label_phase_runs(mask: &Grid<bool>, phase: bool, connectivity: Connectivity) -> RunLabels {
    let dims = mask.dims();
    let (ny, plane) = (dims.ny, dims.slice_len());
    let slabs = slab_bounds(dims.nz, rayon::current_num_threads());
    let m = mask.as_slice();

    // Pass 1: each slab on its own.
    let scans: Vec<SlabScan> =
        slabs.par_iter().map(|&(z0, z1)| scan_slab(&m[z0 * plane..z1 * plane], phase, dims, connectivity)).collect();

    // Pass 2: stitch slab boundaries in a global union-find over slab-local components: runs of
    // a slab's first plane against the runs of the previous slab's last plane.
    let mut offset = Vec::with_capacity(scans.len());
    let mut total = 0u32;
    for s in &scans {
        offset.push(total);
        total += s.components;
    }
    let mut global = UnionFind::new(total as usize + 1);
    for s in 1..scans.len() {
        let (here, below) = (&scans[s], &scans[s - 1]);
        let last = (slabs[s - 1].1 - slabs[s - 1].0 - 1) * ny;
        for y in 0..ny {
            for nr in connectivity.backward_rows().iter().filter(|nr| nr.dz < 0) {
                let yy = y as i64 + nr.dy as i64;
                if yy < 0 || yy >= ny as i64 {
                    continue;
                }
                let (a, b) = (here.runs.row(y), below.runs.row(last + yy as usize));
                touching_runs(a, b, nr.reach, |i, j| {
                    let ra = global.find(offset[s] + here.local[a[i].label as usize]);
                    let rb = global.find(offset[s - 1] + below.local[b[j].label as usize]);
                    if ra != rb {
                        global.union_roots(ra, rb);
                    }
                });
            }
        }
    }

    // Pass 3: final ids, slab after slab (slabs follow z, so rows stay in C order).
    let (final_id, count) = global.number_sets();
    let mut runs = Vec::with_capacity(scans.iter().map(|s| s.runs.runs.len()).sum());
    let mut row_start = Vec::with_capacity(dims.nz * ny + 1);
    for (scan, &off) in scans.iter().zip(&offset) {
        let first = runs.len();
        row_start.extend(scan.runs.row_start[..scan.runs.row_start.len() - 1].iter().map(|&r| first + r));
        runs.extend(
            scan.runs
                .runs
                .iter()
                .map(|run| Run { label: final_id[(off + scan.local[run.label as usize]) as usize], ..*run }),
        );
    }
    row_start.push(runs.len());
    RunLabels { dims, runs, row_start, count }
}

/// Cuts `0..nz` into contiguous slabs, a few per thread so work stealing evens out a busy machine.
fn slab_bounds(nz: usize, threads: usize) -> Vec<(usize, usize)> {
    let n = (4 * threads.max(1)).min(nz).max(1);
    (0..n).map(|s| (s * nz / n, (s + 1) * nz / n)).collect()
}

/// Scans slab `mask` (whole planes of `dims`) into the runs of `phase` with provisional labels.
fn scan_slab(mask: &[bool], phase: bool, dims: Dims, connectivity: Connectivity) -> SlabScan {
    let (ny, nx) = (dims.ny, dims.nx);
    let nzs = mask.len() / dims.slice_len();
    let mut uf = UnionFind::new(1);
    let mut runs = SlabRuns { runs: Vec::new(), row_start: Vec::with_capacity(nzs * ny + 1) };
    let mut row_labels: Vec<u32> = Vec::new();
    for z in 0..nzs {
        for y in 0..ny {
            let r = z * ny + y;
            let start = runs.runs.len();
            runs.row_start.push(start);
            let row = &mask[r * nx..(r + 1) * nx];
            let mut x = 0usize;
            while let Some((x0, x1)) = next_run(row, x, phase) {
                x = x1 + 1;
                runs.runs.push(Run { x0: x0 as u32, x1: x1 as u32, label: 0 });
            }
            // Provisional labels from the touching runs of earlier rows (all complete).
            let current = &runs.runs[start..];
            row_labels.clear();
            row_labels.resize(current.len(), 0);
            for nr in connectivity.backward_rows() {
                let yy = y as i64 + nr.dy as i64;
                if yy < 0 || yy >= ny as i64 || (nr.dz < 0 && z == 0) {
                    continue;
                }
                let nb = ((z as i64 + nr.dz as i64) as usize) * ny + yy as usize;
                let earlier = &runs.runs[runs.row_start[nb]..runs.row_start[nb + 1]];
                touching_runs(current, earlier, nr.reach, |i, j| {
                    let root = uf.find(earlier[j].label);
                    let lab = row_labels[i];
                    row_labels[i] = if lab == 0 {
                        root
                    } else {
                        let lab = uf.find(lab);
                        if lab == root {
                            root
                        } else {
                            uf.union_roots(lab, root)
                        }
                    };
                });
            }
            for (run, &lab) in runs.runs[start..].iter_mut().zip(row_labels.iter()) {
                run.label = if lab == 0 { uf.push() } else { lab };
            }
        }
    }
    runs.row_start.push(runs.runs.len());
    let (local, components) = uf.number_sets();
    SlabScan { runs, local, components }
}

/// The first run of `phase` at or after `start`: `(x0, x1)` inclusive.
#[inline]
fn next_run(row: &[bool], start: usize, phase: bool) -> Option<(usize, usize)> {
    let x0 = start + first_where(&row[start.min(row.len())..], phase)?;
    let len = first_where(&row[x0..], !phase).unwrap_or(row.len() - x0);
    Some((x0, x0 + len - 1))
}

/// Index of the first element equal to `value`. Skips 8 elements at a time (one 8-byte
/// compare) over the long uniform stretches that make up most of a segmented image.
#[inline]
fn first_where(s: &[bool], value: bool) -> Option<usize> {
    let other = [!value; 8];
    let mut chunks = s.chunks_exact(8);
    let mut skipped = 0;
    for c in chunks.by_ref() {
        if c != other {
            break;
        }
        skipped += 8;
    }
    s[skipped..].iter().position(|&b| b == value).map(|i| skipped + i)
}

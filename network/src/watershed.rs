//! Pore bodies: marker-based watershed of the distance map, restricted to 26-connected pore
//! components (SNOW-like, Gostick 2017, Phys. Rev. E 96:023307).
//!
//! Input: the pore mask and its distance transform. Output: a region grid (0 = solid,
//! 1..=count = pore body).
//!
//! Steps, each a small function below:
//! 1. smooth the distance map with the Gaussian of [`crate::gaussian`] (σ = [`WatershedParams::sigma`], SNOW's 0.4);
//! 2. markers = plateaus of the smoothed map that equal its maximum over a cube of half-width
//!    [`WatershedParams::r_max`] (SNOW's 4); one marker per 26-connected plateau;
//! 3. nearby-peak trimming: a marker closer to a higher marker than that marker's distance to
//!    solid lies inside the same inscribed sphere and is dropped (SNOW's `trim_nearby_peaks`);
//!    SNOW's saddle trimming is not done (the nearby-peak rule removes most of the same peaks);
//! 4. priority flood from the markers in decreasing distance, over 26-connected pore voxels only;
//! 5. every 26-connected component the flood did not reach (it holds no marker) becomes one
//!    region, as if its deepest voxel had been a marker; region ids follow the markers' voxel
//!    order.
//!
//! Because the flood only crosses pore–pore 26-adjacency and every marker lies in one
//! component, a region never spans two components (PoreSpy's watershed does not guarantee this).
//! Step 5 needs no component labels: a flood from markers covers exactly the components that
//! hold one, so the pipeline's labels are freed before the distance transform.

use crate::gaussian::{gaussian_filter, gaussian_radius};
use crate::grid::{Dims, Grid};
use crate::huge_pages::with_huge_capacity;
use crate::labeling::{label_runs, Connectivity};
use crate::lines::for_each_zx_block;
use rayon::prelude::*;
use std::borrow::Cow;
use std::collections::VecDeque;

/// Parameters of the marker search. Defaults are SNOW's.
#[derive(Clone, Copy, Debug)]
pub struct WatershedParams {
    /// Gaussian smoothing of the distance map, in voxels (0 = none). Default 0.4.
    pub sigma: f64,
    /// Half-width (voxels) of the cubic maximum filter that finds peaks. Default 4.
    pub r_max: usize,
}

impl Default for WatershedParams {
    fn default() -> Self {
        WatershedParams { sigma: 0.4, r_max: 4 }
    }
}

/// Pore-body regions: 0 on solid, 1..=count on pore voxels.
#[derive(Clone, Debug)]
pub struct Regions {
    /// Region id per voxel.
    pub grid: Grid<u32>,
    /// Number of regions.
    pub count: u32,
}

/// Watershed regions of `mask` seeded from distance-map peaks; `dt` from
/// [`distance_transform`](crate::distance_transform::distance_transform).
pub fn watershed(mask: &Grid<bool>, dt: &Grid<f32>, params: &WatershedParams) -> Regions {
    watershed_beside(mask, dt, params, || ()).0
}

/// [`watershed`], running `beside` (work that does not need the regions, such as the solid
/// phase's distance map) on the cores its one-thread flood leaves idle; returns its result
/// too. The regions do not depend on it.
pub fn watershed_beside<R: Send>(
    mask: &Grid<bool>,
    dt: &Grid<f32>,
    params: &WatershedParams,
    beside: impl FnOnce() -> R + Send,
) -> (Regions, R) {
    let finite_dt = clamp_infinite(dt);
    let peaks = find_peaks(mask, &finite_dt, params.sigma, params.r_max);
    let mut markers = trim_nearby_peaks(mask.dims(), &peaks, &finite_dt);
    markers.sort_unstable();
    // The flood's grids are built on every core first; only its serial loop runs beside.
    let start = FloodStart::new(mask, &finite_dt, &markers);
    let (flooded, result) = rayon::join(|| start.run(), beside);
    (fill_markerless_components(flooded, mask, &finite_dt, &markers), result)
}

/// Replaces +∞ (no solid in the image) by a distance larger than any in the box; borrows `dt`
/// when it is finite everywhere (the usual case), so no copy is made.
fn clamp_infinite(dt: &Grid<f32>) -> Cow<'_, Grid<f32>> {
    if dt.as_slice().par_iter().all(|v| v.is_finite()) {
        return Cow::Borrowed(dt);
    }
    let d = dt.dims();
    let cap = (d.nx + d.ny + d.nz) as f32;
    Cow::Owned(dt.map(|&v| if v.is_finite() { v } else { cap }))
}

/// Cubic maximum filter of half-width r in place: separable 1-D maxima over 2r + 1 positions
/// ([`RunningMax`]), over whole rows of lines so that they run as vector maxima along x: the
/// rows themselves along x, a slice's rows along y, a y row's block of z lines
/// ([`for_each_zx_block`]) along z. A maximum does not depend on the order of its arguments,
/// so this is the cube maximum exactly.
fn max_filter(g: &mut Grid<f32>, r: usize) {
    let d = g.dims();
    let [_, ny, nx] = d.zyx();
    let data = g.as_mut_slice();
    data.par_chunks_mut(nx).for_each_init(RunningMax::default, |m, line| m.apply(line, 1, r));
    data.par_chunks_mut(ny * nx).for_each_init(RunningMax::default, |m, slice| m.apply(slice, nx, r));
    for_each_zx_block(data, d, RunningMax::default, |m, block| m.apply(block, nx, r));
}

/// Work buffers of [`RunningMax::apply`], reused across blocks.
#[derive(Default)]
struct RunningMax {
    spans: Vec<f32>,
    doubled: Vec<f32>,
}

impl RunningMax {
    /// Replaces position q of each of the `width` lines of `block` (row p = position p of
    /// every line, contiguous) by the maximum over positions q − r ..= q + r of its line (those
    /// inside it). By doubling: on the lines padded with r values −∞ at either end, the maxima
    /// over spans of s = 2, 4, … positions from each (while s ≤ 2r + 1), each from two of the
    /// previous spans; then a window's maximum is that of the span at its start and the span
    /// ending at its end (they overlap, which a maximum does not mind): ⌈log₂(2r + 1)⌉ vector
    /// maxima per value where one per position of the window took 2r. The values are finite or
    /// −∞, never NaN, so any maximum's rule gives the same result.
    fn apply(&mut self, block: &mut [f32], width: usize, r: usize) {
        let window = 2 * r + 1;
        let (spans, doubled) = (&mut self.spans, &mut self.doubled);
        spans.clear();
        spans.resize(r * width, f32::NEG_INFINITY);
        spans.extend_from_slice(block);
        spans.resize(block.len() + 2 * r * width, f32::NEG_INFINITY);
        let mut s = 1;
        while 2 * s <= window {
            doubled.clear();
            doubled.extend(spans.iter().zip(&spans[s * width..]).map(|(&a, &b)| larger(a, b)));
            std::mem::swap(spans, doubled);
            s *= 2;
        }
        // spans[p] is the maximum over padded positions p .. p + s, for every p ≤ n + 2r − s.
        let end = &spans[(window - s) * width..];
        for (o, (&a, &b)) in block.iter_mut().zip(spans.iter().zip(end)) {
            *o = larger(a, b);
        }
    }
}

/// The larger of two values that are never NaN: one vector maximum per lane.
#[inline]
fn larger(a: f32, b: f32) -> f32 {
    if b > a {
        b
    } else {
        a
    }
}

/// Planes of z per slab of the peak search, each smoothed and filtered with its own halo.
const PEAK_SLAB: usize = 32;

/// One voxel (the lowest index) per 26-connected plateau of pore voxels where the smoothed
/// distance map (Gaussian σ = `sigma`) is positive and equals its maximum over the cube of
/// half-width `r_max` (solid voxels count as −∞).
///
/// Slab by slab: each slab of [`PEAK_SLAB`] planes is smoothed and filtered with a halo of
/// `r_max` + the Gaussian's radius planes on either side, which is exactly what its own planes
/// read, so the result is that of filtering the whole volume (the same sums in the same order)
/// while only slab-sized filter grids exist.
fn find_peaks(mask: &Grid<bool>, dt: &Grid<f32>, sigma: f64, r_max: usize) -> Vec<usize> {
    let d = mask.dims();
    let plane = d.slice_len();
    let halo = r_max + gaussian_radius(sigma);
    let (m, dtv) = (mask.as_slice(), dt.as_slice());
    let mut peaks = vec![false; d.len()];
    peaks.par_chunks_mut(PEAK_SLAB * plane).enumerate().for_each(|(s, out)| {
        let z0 = s * PEAK_SLAB;
        let z1 = z0 + out.len() / plane;
        let (a, b) = (z0.saturating_sub(halo), (z1 + halo).min(d.nz));
        let sub = Dims::new(b - a, d.ny, d.nx).expect("a slab of a valid image");
        let sub_mask = &m[a * plane..b * plane];
        let mut smooth = Grid::from_vec(sub, dtv[a * plane..b * plane].to_vec()).expect("length matches dims");
        gaussian_filter(&mut smooth, sigma);
        smooth.as_mut_slice().iter_mut().zip(sub_mask).filter(|(_, &p)| !p).for_each(|(v, _)| *v = f32::NEG_INFINITY);
        let mut mx = smooth.clone();
        max_filter(&mut mx, r_max);
        let own = (z0 - a) * plane..(z1 - a) * plane;
        for (((o, &v), &mv), &p) in
            out.iter_mut().zip(&smooth.as_slice()[own.clone()]).zip(&mx.as_slice()[own.clone()]).zip(&sub_mask[own])
        {
            *o = p && v > 0.0 && v >= mv;
        }
    });
    let peak_mask = Grid::from_vec(d, peaks).expect("length matches dims");
    let plateaus = label_runs(&peak_mask, Connectivity::TwentySix);
    drop(peak_mask);
    // Ids follow the C order of first voxels, so the first run met of each id starts it.
    let mut first = vec![usize::MAX; plateaus.count as usize + 1];
    for r in 0..d.nz * d.ny {
        for (x0, _, l) in plateaus.row(r) {
            if first[l as usize] == usize::MAX {
                first[l as usize] = r * d.nx + x0;
            }
        }
    }
    first.into_iter().skip(1).collect()
}

/// Drops every peak that lies within the inscribed sphere (radius = distance to solid) of a
/// higher peak. Greedy from the highest peak; a cell hash keeps it O(P).
fn trim_nearby_peaks(dims: Dims, peaks: &[usize], dt: &Grid<f32>) -> Vec<usize> {
    if peaks.is_empty() {
        return Vec::new();
    }
    let dtv = dt.as_slice();
    let mut order: Vec<usize> = peaks.to_vec();
    order.sort_by(|&a, &b| dtv[b].total_cmp(&dtv[a]).then(a.cmp(&b)));
    let rmax = dtv[order[0]].max(1.0) as f64;
    let cell = rmax.ceil() as usize;
    let cz = dims.nz.div_ceil(cell);
    let cy = dims.ny.div_ceil(cell);
    let cx = dims.nx.div_ceil(cell);
    let mut buckets: Vec<Vec<usize>> = vec![Vec::new(); cz * cy * cx];
    let mut kept = Vec::new();
    for &p in &order {
        let (z, y, x) = dims.coords(p);
        let (bz, by, bx) = (z / cell, y / cell, x / cell);
        let mut inside = false;
        'search: for zz in bz.saturating_sub(1)..(bz + 2).min(cz) {
            for yy in by.saturating_sub(1)..(by + 2).min(cy) {
                for xx in bx.saturating_sub(1)..(bx + 2).min(cx) {
                    for &q in &buckets[(zz * cy + yy) * cx + xx] {
                        let (qz, qy, qx) = dims.coords(q);
                        let dz = z as f64 - qz as f64;
                        let dy = y as f64 - qy as f64;
                        let dx = x as f64 - qx as f64;
                        let r = dtv[q] as f64;
                        if dz * dz + dy * dy + dx * dx < r * r {
                            inside = true;
                            break 'search;
                        }
                    }
                }
            }
        }
        if !inside {
            buckets[(bz * cy + by) * cx + bx].push(p);
            kept.push(p);
        }
    }
    kept
}

/// `regions` flooded from `markers` (sorted voxel indices, region `k + 1` from `markers[k]`)
/// with every pore voxel the flood did not reach given a region per 26-connected component,
/// as if the component's deepest voxel (largest distance, the lowest index on ties) had been
/// a marker too: the ids are renumbered so that they follow the voxel order of all markers.
fn fill_markerless_components(mut regions: Regions, mask: &Grid<bool>, dt: &Grid<f32>, markers: &[usize]) -> Regions {
    let (m, dtv) = (mask.as_slice(), dt.as_slice());
    let unreached = |r: &[u32], i: usize| m[i] && r[i] == 0;
    if !(0..m.len()).into_par_iter().any(|i| unreached(regions.grid.as_slice(), i)) {
        return regions;
    }
    let d = mask.dims();
    let first_new = regions.count + 1;
    let grid = regions.grid.as_mut_slice();
    let mut deepest = Vec::new();
    let mut stack = Vec::new();
    for start in 0..grid.len() {
        if !unreached(grid, start) {
            continue;
        }
        let id = first_new + deepest.len() as u32;
        grid[start] = id;
        stack.push(start);
        let mut best = start;
        while let Some(i) = stack.pop() {
            if dtv[i] > dtv[best] || (dtv[i] == dtv[best] && i < best) {
                best = i;
            }
            let (z, y, x) = d.coords(i);
            for zz in z.saturating_sub(1)..(z + 2).min(d.nz) {
                for yy in y.saturating_sub(1)..(y + 2).min(d.ny) {
                    for xx in x.saturating_sub(1)..(x + 2).min(d.nx) {
                        let j = d.index(zz, yy, xx);
                        if unreached(grid, j) {
                            grid[j] = id;
                            stack.push(j);
                        }
                    }
                }
            }
        }
        deepest.push(best);
    }
    // Old id k + 1 belongs to seed k of markers ++ deepest; new ids follow the seeds' order.
    let seeds: Vec<usize> = markers.iter().chain(&deepest).copied().collect();
    let mut order: Vec<usize> = (0..seeds.len()).collect();
    order.sort_unstable_by_key(|&k| seeds[k]);
    let mut new_id = vec![0u32; seeds.len() + 1];
    for (rank, &k) in order.iter().enumerate() {
        new_id[k + 1] = rank as u32 + 1;
    }
    grid.par_iter_mut().for_each(|r| *r = new_id[*r as usize]);
    regions.count = seeds.len() as u32;
    regions
}

/// Priority flood (highest distance first, FIFO on ties) from `markers`; region ids follow
/// the markers' order.
///
/// The distance map holds square roots of integers (or the clamp value), so the squared
/// distance rounded to an integer orders voxels exactly as the distance does: a bucket queue
/// with one FIFO per squared distance gives the same order as a (distance, arrival) heap in
/// O(1) per voxel.
///
/// The flood is serial (the order is the result) and bound by memory latency: the front runs
/// through every pore at once, so each pop's 3 × 3 × 3 neighbourhood is a fresh set of cache
/// lines. Four things keep that cheap. One `u32` per voxel holds all the flood needs (see
/// [`padded_state`]): its region once labelled, else its bucket (so the distance map is not
/// read in the loop), or [`SOLID`]. Which neighbours are still to label is read from a bitset
/// of the unlabelled pore voxels instead (one bit per voxel, 2 MB at 256³, so it mostly stays
/// in the shared cache): three bits per row of the neighbourhood, nine loads per pop where the
/// state grid took 26; only a neighbour that gets labelled touches the state grid. Both are
/// padded by one solid layer, so every image voxel has all 26 neighbours at fixed offsets (no
/// border branches, no index divisions). And the entries behind the front of the current
/// bucket are prefetched in two stages, as they are popped next unless an uphill push
/// intervenes (which costs only useless prefetches): [`OPEN_LOOKAHEAD`] places behind, the
/// bitset lines of the entry's neighbourhood (the bitset outgrows a core's own cache);
/// [`LOOKAHEAD`] places behind, the state lines of the entry and of the rows of its
/// neighbourhood that still hold an unlabelled voxel, read from those bitset lines, which are
/// in cache by then. The neighbours are visited in (z, y, x) order either way, so the regions
/// are those of the plain 26-neighbour loop.
///
/// The state grid and the bitset are allocated on huge pages where the kernel grants them
/// ([`with_huge_capacity`]): the neighbourhood's three planes lie on three pages, and with
/// 4 KiB pages nearly every pop missed the TLB as well as the cache. On blobs 512³ (one
/// thread, floods of one process interleaved, load ~10) the flood took 15.5 CPU-s on huge
/// pages against 25.9 on 4 KiB ones (bench/archive/2026-12-25-network-speed-huge-pages.md).
///
/// The queues hold `u32` indices when the padded grid has at most 2³² voxels (about 1600³),
/// `usize` beyond: the front is most of the flood's memory after its state grid.
///
/// What the loop starts from is built in parallel before it ([`FloodStart::new`]): the
/// padded state grid with the markers labelled, the bitset of the still unlabelled pore
/// voxels, and the markers' padded indices and bucket keys (region `k + 1` from `seeds[k]`).
/// Only the loop itself ([`FloodStart::run`]) runs beside other work.
struct FloodStart {
    dims: Dims,
    state: Vec<u32>,
    open: Vec<u8>,
    top: u32,
    seeds: Vec<(usize, usize)>,
}

impl FloodStart {
    /// The flood's start from `markers` (sorted voxel indices) on `mask` and `dt`.
    fn new(mask: &Grid<bool>, dt: &Grid<f32>, markers: &[usize]) -> Self {
        let d = mask.dims();
        let (px, py) = (d.nx + 2, d.ny + 2);
        let (mut state, top) = padded_state(mask, dt);
        let seeds: Vec<(usize, usize)> = markers
            .iter()
            .map(|&i| {
                let (z, y, x) = d.coords(i);
                (((z + 1) * py + y + 1) * px + x + 1, bucket_key(dt.as_slice()[i]) as usize)
            })
            .collect();
        for (k, &(p, _)) in seeds.iter().enumerate() {
            state[p] = k as u32 + 1;
        }
        // One bit per padded voxel, bit `i % 8` of byte `i / 8`: set while it is an unlabelled
        // pore voxel (one spare byte at the end, so three bits can always be read from two
        // bytes).
        let mut open: Vec<u8> = with_huge_capacity(state.len().div_ceil(8) + 1);
        open.par_extend(
            state
                .par_chunks(8)
                .map(|c| c.iter().enumerate().fold(0u8, |w, (b, &s)| w | ((unlabelled_key(s).is_some() as u8) << b))),
        );
        open.push(0);
        FloodStart { dims: d, state, open, top, seeds }
    }

    /// The flood's serial loop and the unpadded regions.
    fn run(self) -> Regions {
        let d = self.dims;
        if (d.nz + 2) * (d.ny + 2) * (d.nx + 2) <= u32::MAX as usize + 1 {
            flood_with::<u32>(self)
        } else {
            flood_with::<usize>(self)
        }
    }
}

/// A padded voxel index as the flood's queues store it.
trait QueueIndex: Copy {
    fn from_index(i: usize) -> Self;
    fn index(self) -> usize;
}

impl QueueIndex for u32 {
    #[inline(always)]
    fn from_index(i: usize) -> Self {
        i as u32
    }
    #[inline(always)]
    fn index(self) -> usize {
        self as usize
    }
}

impl QueueIndex for usize {
    #[inline(always)]
    fn from_index(i: usize) -> Self {
        i
    }
    #[inline(always)]
    fn index(self) -> usize {
        self
    }
}

/// The flood in one call (for tests).
#[cfg(test)]
fn flood(mask: &Grid<bool>, dt: &Grid<f32>, markers: &[usize]) -> Regions {
    FloodStart::new(mask, dt, markers).run()
}

/// [`FloodStart::run`] with queue entries of type `I` (which must hold every padded
/// index).
fn flood_with<I: QueueIndex>(start: FloodStart) -> Regions {
    let FloodStart { dims: d, mut state, mut open, top, seeds } = start;
    let (sy, sz) = (d.nx + 2, (d.nx + 2) * (d.ny + 2));
    // One FIFO per key; popped entries free their slot, so the queues hold only the front.
    let mut buckets: Vec<VecDeque<I>> = vec![VecDeque::new(); top as usize + 1];
    let mut cur = 0usize;
    for &(p, q) in &seeds {
        buckets[q].push_back(I::from_index(p));
        cur = cur.max(q);
    }
    // Offsets of the first voxel of the neighbourhood's 9 rows (x − 1), in (z, y) order.
    let rows: [isize; 9] =
        std::array::from_fn(|k| (k as isize / 3 - 1) * sz as isize + (k as isize % 3 - 1) * sy as isize - 1);
    loop {
        let i = loop {
            match buckets[cur].pop_front() {
                Some(i) => break i.index(),
                None if cur == 0 => {
                    return Regions { grid: unpad_regions(state, d), count: seeds.len() as u32 };
                }
                None => cur -= 1,
            }
        };
        if let Some(&far) = buckets[cur].get(OPEN_LOOKAHEAD) {
            prefetch_open(&open, far.index(), sy, sz);
        }
        if let Some(&ahead) = buckets[cur].get(LOOKAHEAD) {
            let a = ahead.index();
            prefetch(&state[a]);
            for &o in &rows {
                let j0 = a.wrapping_add_signed(o);
                if open_row(&open, j0) != 0 {
                    prefetch(&state[j0 + 1]);
                }
            }
        }
        let l = state[i];
        for &o in &rows {
            let j0 = i.wrapping_add_signed(o);
            let mut bits = open_row(&open, j0);
            while bits != 0 {
                let j = j0 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                open[j >> 3] &= !(1u8 << (j & 7));
                let q = (state[j] & !UNLABELLED) as usize;
                state[j] = l;
                buckets[q].push_back(I::from_index(j));
                cur = cur.max(q);
            }
        }
    }
}

/// The flood's state grid of an image, padded by one solid layer (C order `[nz+2, ny+2,
/// nx+2]`), and the largest bucket key. One `u32` per voxel: a region id (1 ..= markers,
/// < 2³¹) once labelled; before that, for a pore voxel, [`UNLABELLED`] | its bucket key (the
/// squared distance rounded, < 2²⁶ for any image up to 2300³ or the clamp); [`SOLID`] on
/// solid voxels and the padding. Here every pore voxel is still unlabelled.
fn padded_state(mask: &Grid<bool>, dt: &Grid<f32>) -> (Vec<u32>, u32) {
    let d = mask.dims();
    let [_, ny, nx] = d.zyx();
    let (px, py) = (nx + 2, ny + 2);
    let (m, dtv) = (mask.as_slice(), dt.as_slice());
    let len = (d.nz + 2) * py * px;
    let mut state = with_huge_capacity(len);
    state.resize(len, SOLID);
    let top = state
        .par_chunks_mut(py * px)
        .enumerate()
        .map(|(z, slab)| {
            let mut top = 0u32;
            if z == 0 || z > d.nz {
                return top;
            }
            for y in 0..ny {
                let row = d.index(z - 1, y, 0);
                let out = &mut slab[(y + 1) * px + 1..(y + 1) * px + 1 + nx];
                for ((s, &p), &v) in out.iter_mut().zip(&m[row..row + nx]).zip(&dtv[row..row + nx]) {
                    if p {
                        let q = bucket_key(v);
                        top = top.max(q);
                        *s = UNLABELLED | q;
                    }
                }
            }
            top
        })
        .max()
        .unwrap_or(0);
    (state, top)
}

/// The bucket key held by an unlabelled pore voxel's state; `None` for a labelled voxel, a
/// solid one or the padding.
#[inline(always)]
fn unlabelled_key(s: u32) -> Option<u32> {
    (s != SOLID && s & UNLABELLED != 0).then_some(s & !UNLABELLED)
}

/// The region grid (0 on solid and on pore voxels no marker reached) of a padded state
/// grid, compacted in place (a voxel's padded index is never below its own).
fn unpad_regions(mut state: Vec<u32>, d: Dims) -> Grid<u32> {
    let [nz, ny, nx] = d.zyx();
    let (px, py) = (nx + 2, ny + 2);
    for z in 0..nz {
        for y in 0..ny {
            let from = ((z + 1) * py + y + 1) * px + 1;
            state.copy_within(from..from + nx, d.index(z, y, 0));
        }
    }
    state.truncate(d.len());
    // SOLID carries the UNLABELLED bit too.
    state.par_iter_mut().for_each(|s| {
        if *s & UNLABELLED != 0 {
            *s = 0;
        }
    });
    Grid::from_vec(d, state).expect("length matches dims")
}

/// Bucket of a voxel at distance `v`: v² rounded (exact for the square roots of integers the
/// distance map holds, so it orders voxels as the distance does).
#[inline(always)]
fn bucket_key(v: f32) -> u32 {
    ((v as f64) * (v as f64)).round() as u32
}

/// State of solid voxels and of the padding, never a region id or an unlabelled key (see
/// [`padded_state`]).
const SOLID: u32 = u32::MAX;

/// State flag of a pore voxel not yet labelled (its low bits hold its bucket key).
const UNLABELLED: u32 = 1 << 31;

/// How many entries behind the front of the current bucket the flood prefetches the state
/// lines of (see [`flood`]): a few pops' worth of memory latency is what needs hiding. 4, 8
/// and 16 were indistinguishable on blobs 256³ in the load noise of the shared machine
/// (bench/archive/2026-12-15-network-stage-speed.md); 8 is the one A/B-measured.
const LOOKAHEAD: usize = 8;

/// How many entries behind the front the flood prefetches the bitset lines of, so that they
/// are in cache when [`LOOKAHEAD`] reads them. On blobs 256³ (load 4–5, floods of one
/// process interleaved) the two-stage prefetch took the flood to 0.56 … 0.74 of its time with
/// 16, 24, 32 or 48; 16 was the fastest (bench/archive/2026-12-24-network-speed-flood.md).
const OPEN_LOOKAHEAD: usize = 16;

/// The bits of the open bitset for the three voxels `j0`, `j0 + 1`, `j0 + 2` (bit 0 = `j0`):
/// one 16-bit read of the two bytes that hold them.
#[inline(always)]
fn open_row(open: &[u8], j0: usize) -> u64 {
    let b = j0 >> 3;
    let two: [u8; 2] = open[b..b + 2].try_into().expect("two bytes");
    ((u16::from_le_bytes(two) >> (j0 & 7)) & 7) as u64
}

/// Prefetches the bitset lines that hold padded voxel `i`'s 3 × 3 × 3 neighbourhood: the
/// byte of the first voxel of each of its nine rows (the padding keeps them inside the
/// bitset; a row's bits spill into the next byte, and rarely the next line, at most).
#[inline(always)]
fn prefetch_open(open: &[u8], i: usize, sy: usize, sz: usize) {
    for row in [i - sz, i, i + sz] {
        for r in [row - sy, row, row + sy] {
            prefetch(&open[(r - 1) >> 3]);
        }
    }
}

/// Hint to load the cache line holding `v` (no effect on results; a no-op off x86-64).
#[inline(always)]
fn prefetch<T>(v: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch is a hint that never faults and reads nothing into the program;
    // the pointer comes from a live reference anyway.
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>((v as *const T).cast::<i8>());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = v;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::labeling::label;

    /// A pseudo-random grid of values in [0, 10) on a non-cubic box.
    fn random_grid() -> Grid<f32> {
        let mut state = 987654321u64;
        Grid::from_fn(Dims::new(7, 9, 11).unwrap(), |_, _, _| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 33) % 1000) as f32 / 100.0
        })
    }

    #[test]
    fn max_filter_equals_the_direct_cube_maximum() {
        // A tenth of the values −∞ (solid, as the peak search sets them); windows narrower
        // and wider than the box.
        let g = random_grid().map(|&v| if v < 1.0 { f32::NEG_INFINITY } else { v });
        let d = g.dims();
        for r in [0usize, 1, 2, 4, 6, 12] {
            let mut fast = g.clone();
            max_filter(&mut fast, r);
            let reach = |c: usize, n: usize| c.saturating_sub(r)..(c + r + 1).min(n);
            for i in 0..d.len() {
                let (z, y, x) = d.coords(i);
                let mut want = f32::NEG_INFINITY;
                for zz in reach(z, d.nz) {
                    for yy in reach(y, d.ny) {
                        for xx in reach(x, d.nx) {
                            want = want.max(*g.get(zz, yy, xx));
                        }
                    }
                }
                assert_eq!(fast.as_slice()[i], want, "r = {r}, voxel {i}");
            }
        }
    }

    use crate::distance_transform::distance_transform;

    fn run(mask: &Grid<bool>) -> Regions {
        let dt = distance_transform(mask);
        watershed(mask, &dt, &WatershedParams::default())
    }

    #[test]
    fn two_spheres_joined_by_a_neck_give_two_regions() {
        let d = Dims::new(12, 12, 32).unwrap();
        let m = Grid::from_fn(d, |z, y, x| {
            let (zf, yf, xf) = (z as f64 - 5.5, y as f64 - 5.5, x as f64);
            let s1 = zf * zf + yf * yf + (xf - 7.0).powi(2) < 25.0;
            let s2 = zf * zf + yf * yf + (xf - 24.0).powi(2) < 25.0;
            let neck = zf * zf + yf * yf < 2.5;
            s1 || s2 || neck
        });
        let r = run(&m);
        assert_eq!(r.count, 2);
        assert_ne!(r.grid.get(5, 5, 7), r.grid.get(5, 5, 24));
    }

    /// The flood order spelled out: a binary heap on (squared distance, earliest push first).
    fn reference_flood(mask: &Grid<bool>, dt: &Grid<f32>, markers: &[usize]) -> Vec<u32> {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let d = mask.dims();
        let key = |i: usize| ((dt.as_slice()[i] as f64).powi(2)).round() as usize;
        let mut reg = vec![0u32; d.len()];
        let mut heap = BinaryHeap::new();
        let mut seq = 0usize;
        for (k, &i) in markers.iter().enumerate() {
            reg[i] = k as u32 + 1;
            heap.push((key(i), Reverse(seq), i));
            seq += 1;
        }
        while let Some((_, _, i)) = heap.pop() {
            let (z, y, x) = d.coords(i);
            for zz in z.saturating_sub(1)..(z + 2).min(d.nz) {
                for yy in y.saturating_sub(1)..(y + 2).min(d.ny) {
                    for xx in x.saturating_sub(1)..(x + 2).min(d.nx) {
                        let j = d.index(zz, yy, xx);
                        if *mask.get(zz, yy, xx) && reg[j] == 0 {
                            reg[j] = reg[i];
                            heap.push((key(j), Reverse(seq), j));
                            seq += 1;
                        }
                    }
                }
            }
        }
        reg
    }

    /// Overlapping pseudo-random spheres in a non-cubic box: several components, pores on every
    /// face. Returns the mask and the generator, for further draws.
    fn random_spheres() -> (Grid<bool>, impl FnMut(usize) -> usize) {
        random_spheres_in(Dims::new(23, 29, 31).unwrap(), 40, (1.5, 30), 12345)
    }

    /// `count` spheres at pseudo-random centres in `d`, radii `r0 + k/10` with k < `radii.1`
    /// drawn from the stream seeded with `seed`; the mask and the generator.
    fn random_spheres_in(
        d: Dims,
        count: usize,
        radii: (f64, usize),
        seed: u64,
    ) -> (Grid<bool>, impl FnMut(usize) -> usize) {
        let mut state = seed;
        let mut rnd = move |n: usize| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 33) as usize) % n
        };
        let spheres: Vec<(f64, f64, f64, f64)> = (0..count)
            .map(|_| (rnd(d.nz) as f64, rnd(d.ny) as f64, rnd(d.nx) as f64, radii.0 + rnd(radii.1) as f64 / 10.0))
            .collect();
        let mask = Grid::from_fn(d, |z, y, x| {
            spheres
                .iter()
                .any(|&(a, b, c, r)| (z as f64 - a).powi(2) + (y as f64 - b).powi(2) + (x as f64 - c).powi(2) < r * r)
        });
        (mask, rnd)
    }

    #[test]
    fn bucket_flood_matches_the_heap_order_exactly() {
        // Markers from the watershed's own peak search, plus markers at arbitrary pore voxels
        // so that uphill floods (markers below their surroundings) occur too.
        let (mask, mut rnd) = random_spheres();
        let d = mask.dims();
        let dt = distance_transform(&mask);
        let comps = label(&mask, Connectivity::TwentySix);
        let peaks = find_peaks(&mask, &dt, 0.4, 4);
        let mut markers = trim_nearby_peaks(d, &peaks, &dt);
        let pore: Vec<usize> = (0..d.len()).filter(|&i| mask.as_slice()[i]).collect();
        markers.extend((0..15).map(|_| pore[rnd(pore.len())]));
        markers.sort_unstable();
        markers.dedup();
        assert!(comps.count > 1 && markers.len() > 20, "{} components, {} markers", comps.count, markers.len());
        let expected = reference_flood(&mask, &dt, &markers);
        assert_eq!(flood(&mask, &dt, &markers).grid.as_slice(), expected.as_slice(), "u32 queues");
        assert_eq!(
            flood_with::<usize>(FloodStart::new(&mask, &dt, &markers)).grid.as_slice(),
            expected.as_slice(),
            "usize queues"
        );
    }

    #[test]
    fn the_slab_wise_peak_search_equals_filtering_the_whole_volume() {
        // Small spheres packed densely in a box 2.3 slabs tall: plateaus lie near every slab
        // boundary, halo and image end, and a halo one plane short changes them. The reference
        // filters the whole volume at once and labels the plateaus on the voxel grid.
        let d = Dims::new(2 * PEAK_SLAB + 10, 21, 26).unwrap();
        let (mask, _) = random_spheres_in(d, 400, (1.2, 20), 99);
        let dt = distance_transform(&mask);
        for (sigma, r_max) in [(0.4, 4), (0.0, 2), (1.3, 1), (0.8, 2)] {
            let mut smooth = dt.clone();
            gaussian_filter(&mut smooth, sigma);
            let masked =
                Grid::from_fn(d, |z, y, x| if *mask.get(z, y, x) { *smooth.get(z, y, x) } else { f32::NEG_INFINITY });
            let mut mx = masked.clone();
            max_filter(&mut mx, r_max);
            let peak_mask = Grid::from_fn(d, |z, y, x| {
                *mask.get(z, y, x) && *masked.get(z, y, x) > 0.0 && masked.get(z, y, x) >= mx.get(z, y, x)
            });
            let plateaus = label(&peak_mask, Connectivity::TwentySix);
            let mut first = vec![usize::MAX; plateaus.count as usize + 1];
            for (i, &l) in plateaus.grid.as_slice().iter().enumerate().rev() {
                first[l as usize] = i;
            }
            let expected: Vec<usize> = first.into_iter().skip(1).collect();
            assert!(expected.len() > 20, "{} peaks", expected.len());
            assert_eq!(find_peaks(&mask, &dt, sigma, r_max), expected, "sigma {sigma}, r_max {r_max}");
        }
    }

    #[test]
    fn a_component_without_a_peak_is_flooded_from_its_deepest_voxel() {
        // The reference: the deepest voxel (lowest index on ties) of every 26-connected
        // component that holds no trimmed peak joins the markers before one flood.
        // Two spheres (radius 6) with specks of pore one solid voxel off their surfaces (one of
        // them two voxels long): a speck's maximum-filter window reaches deeper sphere voxels,
        // so it holds no peak.
        let d = Dims::new(16, 16, 40).unwrap();
        let specks = [(8, 8, 16), (8, 8, 24), (8, 15, 9), (15, 8, 31), (8, 1, 9)];
        let mask = Grid::from_fn(d, |z, y, x| {
            let sphere = |cx: f64| (z as f64 - 8.0).powi(2) + (y as f64 - 8.0).powi(2) + (x as f64 - cx).powi(2) < 36.0;
            sphere(9.0)
                || sphere(31.0)
                || specks.contains(&(z, y, x))
                || (y == 1 && x > 0 && specks.contains(&(z, y, x - 1)))
        });
        let dt = distance_transform(&mask);
        let comps = label(&mask, Connectivity::TwentySix);
        assert_eq!(comps.count, 2 + specks.len() as u32);
        let mut markers = trim_nearby_peaks(mask.dims(), &find_peaks(&mask, &dt, 0.4, 4), &dt);
        let (lab, dtv) = (comps.grid.as_slice(), dt.as_slice());
        let mut has = vec![false; comps.count as usize + 1];
        for &m in &markers {
            has[lab[m] as usize] = true;
        }
        let mut best: Vec<Option<usize>> = vec![None; comps.count as usize + 1];
        for (i, &l) in lab.iter().enumerate() {
            if l != 0 && !has[l as usize] && best[l as usize].is_none_or(|j| dtv[i] > dtv[j]) {
                best[l as usize] = Some(i);
            }
        }
        let missing = best.iter().flatten().count();
        markers.extend(best.into_iter().flatten());
        markers.sort_unstable();
        let expected = flood(&mask, &dt, &markers);
        let r = run(&mask);
        assert_eq!(missing, specks.len(), "every speck is a component without a peak");
        assert_eq!(r.count, expected.count);
        assert_eq!(r.grid.as_slice(), expected.grid.as_slice());
        assert!(r.grid.as_slice().iter().zip(mask.as_slice()).all(|(&l, &p)| (l != 0) == p));
    }

    #[test]
    fn regions_do_not_depend_on_the_thread_count() {
        let (mask, _) = random_spheres();
        let in_pool = |threads: usize| {
            rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| run(&mask))
        };
        let one = in_pool(1);
        let three = in_pool(3);
        assert!(one.count > 1);
        assert_eq!(one.count, three.count);
        assert_eq!(one.grid.as_slice(), three.grid.as_slice());
    }

    #[test]
    fn regions_never_span_two_components() {
        // Two slabs separated by a solid plane: each slab is its own component.
        let d = Dims::new(9, 8, 8).unwrap();
        let m = Grid::from_fn(d, |z, _, _| z != 4);
        let r = run(&m);
        let comps = label(&m, Connectivity::TwentySix);
        let mut owner = vec![0u32; r.count as usize + 1];
        for (i, &l) in r.grid.as_slice().iter().enumerate() {
            if l != 0 {
                let c = comps.grid.as_slice()[i];
                assert!(owner[l as usize] == 0 || owner[l as usize] == c);
                owner[l as usize] = c;
            }
        }
        assert!(r.grid.as_slice().iter().zip(m.as_slice()).all(|(&l, &p)| (l != 0) == p));
    }
}

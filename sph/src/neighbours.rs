//! Fixed-radius neighbour lists built from a [`CellList`], in parallel and deterministically.
//!
//! The seed's criterion: j is a neighbour of i when D_ij < scale·(h_i + h_j)/2 ([`Cutoff`]);
//! with one h this is D_ij < support radius. The lists are stored in chunks of
//! [`CHUNK`] query particles, each chunk a small CSR owned by one rayon task, so the build needs
//! no atomics and no allocation once the buffers have grown; the order of neighbours within a
//! list depends only on the cell list, never on the thread count.

use rayon::prelude::*;

use crate::cells::CellList;
use crate::space::{norm2, Space};

/// Query particles per chunk (a power of two).
pub const CHUNK: usize = 256;
const CHUNK_SHIFT: u32 = CHUNK.trailing_zeros();

/// The interaction cutoff.
#[derive(Clone, Copy, Debug)]
pub enum Cutoff<'a> {
    /// One radius r (m) for all pairs: D_ij < r.
    Uniform(f64),
    /// Per-particle lengths: D_ij < scale·(h_i + h_j)/2. The cell list must have been built
    /// with radius ≥ scale·max h.
    Variable {
        /// Support factor (support radius / h).
        scale: f64,
        /// h of each query particle (m).
        h_query: &'a [f64],
        /// h of each target particle (m).
        h_target: &'a [f64],
    },
}

#[derive(Clone, Debug, Default)]
struct Chunk {
    offsets: Vec<u32>,
    idx: Vec<u32>,
}

/// Neighbour lists of a set of query particles among a set of target particles.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    chunks: Vec<Chunk>,
    len: usize,
}

impl NeighbourList {
    /// Empty lists.
    pub fn new() -> Self {
        NeighbourList::default()
    }

    /// Finds, for every query point, the targets within the cutoff. `cells` must bucket
    /// `targets`. With `same_set` the query and target sets are the same and i is not its own
    /// neighbour.
    pub fn build<const D: usize>(
        &mut self,
        queries: &[[f64; D]],
        targets: &[[f64; D]],
        cells: &CellList<D>,
        space: &Space<D>,
        cutoff: Cutoff<'_>,
        same_set: bool,
    ) {
        let nq = queries.len();
        self.len = nq;
        let nchunks = nq.div_ceil(CHUNK);
        self.chunks.resize_with(nchunks, Chunk::default);
        let image = space.min_image();
        self.chunks.par_iter_mut().enumerate().for_each(|(c, chunk)| {
            chunk.offsets.clear();
            chunk.idx.clear();
            chunk.offsets.push(0);
            let end = ((c + 1) * CHUNK).min(nq);
            for i in c * CHUNK..end {
                let xi = &queries[i];
                cells.for_each_near(xi, |j| {
                    let j = j as usize;
                    if same_set && j == i {
                        return;
                    }
                    let r2 = norm2(&image.delta(xi, &targets[j]));
                    let rc = match cutoff {
                        Cutoff::Uniform(r) => r,
                        Cutoff::Variable { scale, h_query, h_target } => 0.5 * scale * (h_query[i] + h_target[j]),
                    };
                    if r2 < rc * rc {
                        chunk.idx.push(j as u32);
                    }
                });
                chunk.offsets.push(chunk.idx.len() as u32);
            }
        });
    }

    /// Neighbours of query particle i (indices into the target set).
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        let ch = &self.chunks[i >> CHUNK_SHIFT];
        let l = i & (CHUNK - 1);
        &ch.idx[ch.offsets[l] as usize..ch.offsets[l + 1] as usize]
    }

    /// Number of query particles.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there are no query particles.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Total number of (directed) pairs.
    pub fn pairs(&self) -> usize {
        self.chunks.iter().map(|c| c.idx.len()).sum()
    }

    /// One value per pair, `f(i, j)` for every query i and neighbour j, laid out like the lists
    /// (read back with [`NeighbourList::values_of`]); parallel over chunks, deterministic.
    pub fn pair_values(&self, f: impl Fn(usize, usize) -> f64 + Sync) -> PairValues {
        let chunks = self
            .chunks
            .par_iter()
            .enumerate()
            .map(|(c, ch)| {
                let mut v = Vec::with_capacity(ch.idx.len());
                for l in 0..ch.offsets.len().saturating_sub(1) {
                    let i = (c << CHUNK_SHIFT) + l;
                    for &j in &ch.idx[ch.offsets[l] as usize..ch.offsets[l + 1] as usize] {
                        v.push(f(i, j as usize));
                    }
                }
                v
            })
            .collect();
        PairValues { chunks }
    }

    /// The values of query particle i's pairs in `values` (built by [`NeighbourList::pair_values`]
    /// on these lists), in the order of [`NeighbourList::of`].
    #[inline(always)]
    pub fn values_of<'a>(&self, values: &'a PairValues, i: usize) -> &'a [f64] {
        let ch = &self.chunks[i >> CHUNK_SHIFT];
        let l = i & (CHUNK - 1);
        &values.chunks[i >> CHUNK_SHIFT][ch.offsets[l] as usize..ch.offsets[l + 1] as usize]
    }
}

/// One value per pair of a [`NeighbourList`], stored in its chunk layout.
#[derive(Clone, Debug, Default)]
pub struct PairValues {
    chunks: Vec<Vec<f64>>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute<const D: usize>(q: &[[f64; D]], t: &[[f64; D]], s: &Space<D>, r: f64, same: bool) -> Vec<Vec<u32>> {
        q.iter()
            .enumerate()
            .map(|(i, xi)| {
                let mut v: Vec<u32> = (0..t.len())
                    .filter(|&j| !(same && i == j) && norm2(&s.delta(xi, &t[j])) < r * r)
                    .map(|j| j as u32)
                    .collect();
                v.sort();
                v
            })
            .collect()
    }

    fn check<const D: usize>(q: &[[f64; D]], t: &[[f64; D]], s: &Space<D>, r: f64, same: bool) {
        let mut cells = CellList::new();
        cells.build(t, r, s);
        let mut nl = NeighbourList::new();
        nl.build(q, t, &cells, s, Cutoff::Uniform(r), same);
        let want = brute(q, t, s, r, same);
        for (i, w) in want.iter().enumerate() {
            let mut got = nl.of(i).to_vec();
            got.sort();
            assert_eq!(&got, w, "query {i}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn matches_brute_force_3d(pts in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64), 1..300),
                                  per in (any::<bool>(), any::<bool>(), any::<bool>()), r in 0.05..0.5f64) {
            let p: Vec<[f64; 3]> = pts.iter().map(|&(a, b, c)| [a, b, c]).collect();
            let s = Space { min: [0.0; 3], len: [1.0; 3], periodic: [per.0, per.1, per.2] };
            check(&p, &p, &s, r, true);
        }

        #[test]
        fn matches_brute_force_2d_cross_sets(a in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 1..200),
                                            b in prop::collection::vec((-0.2..1.2f64, 0.0..1.0f64), 0..200),
                                            r in 0.05..0.5f64) {
            let q: Vec<[f64; 2]> = a.iter().map(|&(x, y)| [x, y]).collect();
            let t: Vec<[f64; 2]> = b.iter().map(|&(x, y)| [x, y]).collect();
            let s = Space { min: [0.0; 2], len: [1.0; 2], periodic: [false, true] };
            check(&q, &t, &s, r, false);
        }
    }

    #[test]
    fn pair_values_follow_the_lists() {
        let p: Vec<[f64; 2]> =
            (0..700).map(|i| [((i * 37) % 700) as f64 / 700.0, ((i * 91) % 700) as f64 / 700.0]).collect();
        let s = Space { min: [0.0; 2], len: [1.0; 2], periodic: [true, true] };
        let mut cells = CellList::new();
        cells.build(&p, 0.06, &s);
        let mut nl = NeighbourList::new();
        nl.build(&p, &p, &cells, &s, Cutoff::Uniform(0.06), true);
        let v = nl.pair_values(|i, j| (1000 * i + j) as f64);
        for i in 0..p.len() {
            let want: Vec<f64> = nl.of(i).iter().map(|&j| (1000 * i + j as usize) as f64).collect();
            assert_eq!(nl.values_of(&v, i), &want[..]);
        }
    }

    #[test]
    fn variable_h_uses_the_mean_length() {
        let p = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.9]];
        let h = vec![1.0, 0.5, 2.0];
        let s = Space::open();
        let mut cells = CellList::new();
        cells.build(&p, 2.0 * 2.0, &s);
        let mut nl = NeighbourList::new();
        nl.build(&p, &p, &cells, &s, Cutoff::Variable { scale: 2.0, h_query: &h, h_target: &h }, true);
        // 0–1: D = 1 < 2·0.75 yes; 0–2: 1.9 < 2·1.5 yes; 1–2: 2.15 < 2·1.25 yes.
        assert_eq!(nl.of(0), &[1, 2]);
        let h2 = vec![0.4, 0.5, 0.5];
        nl.build(&p, &p, &cells, &s, Cutoff::Variable { scale: 2.0, h_query: &h2, h_target: &h2 }, true);
        // 0–1: 1 < 0.9 no; 0–2: 1.9 < 0.9 no.
        assert!(nl.of(0).is_empty());
    }

    #[test]
    fn morton_order_is_a_permutation_grouping_cells() {
        let p: Vec<[f64; 2]> =
            (0..400).map(|i| [((i * 37) % 400) as f64 / 400.0, ((i * 91) % 400) as f64 / 400.0]).collect();
        let s = Space { min: [0.0; 2], len: [1.0; 2], periodic: [true, true] };
        let mut cells = CellList::new();
        cells.build(&p, 0.1, &s);
        let mut ord = cells.morton_order();
        ord.sort();
        assert_eq!(ord, (0..400u32).collect::<Vec<_>>());
    }
}

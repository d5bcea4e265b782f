//! Uniform cell lists (linked cells) for the fixed-radius neighbour search.
//!
//! Input: positions and a search radius r. Output: particles bucketed by cell (a counting
//! sort, O(n + cells), no allocation once the buffers have grown), so that every neighbour
//! within r of a point lies in the 3^D cells around the point's cell. Cell edges are ≥ r. On
//! periodic axes the grid spans the domain box exactly and wraps; on open axes it spans the
//! particles' bounding box and queries from outside it (wall particles near the fluid) are
//! clipped. The Morton order of [`CellList::morton_order`] is the Z-order of the cells, i.e. a
//! linear octree.

use crate::morton;
use crate::space::Space;

/// Particles bucketed into a uniform grid of cells.
#[derive(Clone, Debug, Default)]
pub struct CellList<const D: usize> {
    origin: Vec<f64>,
    inv_size: Vec<f64>,
    n: Vec<usize>,
    stride: Vec<usize>,
    periodic: Vec<bool>,
    /// `start[c]..start[c+1]` indexes `entries` for cell c.
    start: Vec<u32>,
    /// Particle indices ordered by cell (stable within a cell).
    entries: Vec<u32>,
    /// Linear cell index of each particle.
    cell_of: Vec<u32>,
}

impl<const D: usize> CellList<D> {
    /// An empty list; call [`CellList::build`].
    pub fn new() -> Self {
        CellList::default()
    }

    /// Buckets `pos` into cells of edge ≥ `radius` (m). Positions must be finite and wrapped
    /// into the box on periodic axes; periodic box lengths must be ≥ 2·radius.
    pub fn build(&mut self, pos: &[[f64; D]], radius: f64, space: &Space<D>) {
        let np = pos.len();
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for x in pos {
            for k in 0..D {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
        self.origin.clear();
        self.inv_size.clear();
        self.n.clear();
        self.periodic.clear();
        // Cap the grid at a few cells per particle so a stray particle cannot make it explode.
        let max_cells = 4 * np + 64;
        let mut size = radius;
        loop {
            let mut total = 1usize;
            let mut n = [1usize; D];
            for k in 0..D {
                n[k] = if space.periodic[k] {
                    ((space.len[k] / radius).floor() as usize).max(1)
                } else if np == 0 {
                    1
                } else {
                    (((hi[k] - lo[k]) / size).floor() as usize).saturating_add(1)
                };
                total = total.saturating_mul(n[k]);
            }
            if total <= max_cells || (0..D).all(|k| space.periodic[k] || n[k] == 1) {
                for k in 0..D {
                    self.n.push(n[k]);
                    self.periodic.push(space.periodic[k]);
                    if space.periodic[k] {
                        self.origin.push(space.min[k]);
                        self.inv_size.push(n[k] as f64 / space.len[k]);
                    } else {
                        self.origin.push(if np == 0 { 0.0 } else { lo[k] });
                        self.inv_size.push(1.0 / size);
                    }
                }
                break;
            }
            size *= 1.5;
        }
        self.stride.clear();
        let mut s = 1;
        for k in 0..D {
            self.stride.push(s);
            s *= self.n[k];
        }
        let ncells = s;
        self.cell_of.resize(np, 0);
        for (i, x) in pos.iter().enumerate() {
            let mut lin = 0;
            for k in 0..D {
                lin += self.coord(k, x[k]) * self.stride[k];
            }
            self.cell_of[i] = lin as u32;
        }
        self.start.clear();
        self.start.resize(ncells + 1, 0);
        for &c in &self.cell_of {
            self.start[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            self.start[c + 1] += self.start[c];
        }
        self.entries.resize(np, 0);
        // Fill with a moving cursor per cell, reusing `start` shifted by one.
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.start[c as usize];
            self.entries[*slot as usize] = i as u32;
            *slot += 1;
        }
        for c in (1..=ncells).rev() {
            self.start[c] = self.start[c - 1];
        }
        self.start[0] = 0;
    }

    /// Cell coordinate along axis k of coordinate x, clamped into the grid.
    #[inline(always)]
    fn coord(&self, k: usize, x: f64) -> usize {
        let c = ((x - self.origin[k]) * self.inv_size[k]).floor();
        (c.max(0.0) as usize).min(self.n[k] - 1)
    }

    /// Calls `f(j)` for every particle j in the cells within one cell of point x (each once).
    /// All particles closer to x than the build radius are among them.
    #[inline]
    pub fn for_each_near(&self, x: &[f64; D], mut f: impl FnMut(u32)) {
        let mut cand = [[0usize; 3]; D];
        let mut cnt = [0usize; D];
        for k in 0..D {
            let n = self.n[k] as i64;
            let c = ((x[k] - self.origin[k]) * self.inv_size[k]).floor();
            let c = if c.is_finite() { c.clamp(-2.0, n as f64 + 1.0) as i64 } else { return };
            for o in [-1i64, 0, 1] {
                let mut v = c + o;
                if self.periodic[k] {
                    v = v.rem_euclid(n);
                } else if v < 0 || v >= n {
                    continue;
                }
                let v = v as usize;
                if !cand[k][..cnt[k]].contains(&v) {
                    cand[k][cnt[k]] = v;
                    cnt[k] += 1;
                }
            }
            if cnt[k] == 0 {
                return;
            }
        }
        let mut idx = [0usize; D];
        loop {
            let mut lin = 0;
            for k in 0..D {
                lin += cand[k][idx[k]] * self.stride[k];
            }
            let (a, b) = (self.start[lin] as usize, self.start[lin + 1] as usize);
            for &j in &self.entries[a..b] {
                f(j);
            }
            let mut k = 0;
            loop {
                idx[k] += 1;
                if idx[k] < cnt[k] {
                    break;
                }
                idx[k] = 0;
                k += 1;
                if k == D {
                    return;
                }
            }
        }
    }

    /// The permutation that sorts the particles of the last build by the Morton key of their
    /// cell (ties by index): `order[new] = old`.
    pub fn morton_order(&self) -> Vec<u32> {
        let mut keyed: Vec<(u64, u32)> = self
            .cell_of
            .iter()
            .enumerate()
            .map(|(i, &lin)| {
                let mut c = [0usize; D];
                let mut rest = lin as usize;
                for k in (0..D).rev() {
                    c[k] = rest / self.stride[k];
                    rest %= self.stride[k];
                }
                (morton::key(&c), i as u32)
            })
            .collect();
        keyed.sort_unstable();
        keyed.into_iter().map(|(_, i)| i).collect()
    }
}

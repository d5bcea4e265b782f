//! In-place, parallel passes over the 1-D lines of a voxel grid along one axis.
//!
//! A separable filter (Gaussian, maximum, distance transform) is a 1-D operation applied to
//! every line along x, then y, then z. [`for_each_line`] hands each line, copied into a
//! contiguous buffer, to a closure that rewrites it, and writes it back in place: no second
//! full-size grid is needed, only one line (or one y-row block of z lines) per worker. Lines
//! are independent, so the result does not depend on the thread count.

use crate::grid::Dims;
use rayon::prelude::*;

/// Calls `f(state, line)` on every line of `data` (C order `[nz, ny, nx]`) along `axis`
/// (0 = x, 1 = y, 2 = z); `line` holds the line's values in order and `f` overwrites them with
/// the result. `init` makes one scratch state per worker.
pub(crate) fn for_each_line<S, T>(
    data: &mut [T],
    dims: Dims,
    axis: usize,
    init: impl Fn() -> S + Sync + Send,
    f: impl Fn(&mut S, &mut [T]) + Sync + Send,
) where
    T: Copy + Default + Send + Sync,
{
    let [nz, ny, nx] = dims.zyx();
    assert_eq!(data.len(), dims.len(), "data length matches dims");
    match axis {
        0 => data.par_chunks_mut(nx).for_each_init(&init, |s, row| f(s, row)),
        1 => data.par_chunks_mut(nx * ny).for_each_init(
            || (init(), vec![T::default(); ny]),
            |(s, line), slab| {
                for x in 0..nx {
                    for (y, v) in line.iter_mut().enumerate() {
                        *v = slab[y * nx + x];
                    }
                    f(s, line);
                    for (y, v) in line.iter().enumerate() {
                        slab[y * nx + x] = *v;
                    }
                }
            },
        ),
        _ => {
            // Row y of every slice belongs to one task: split the borrows by (y, z).
            let mut rows: Vec<Vec<&mut [T]>> = (0..ny).map(|_| Vec::with_capacity(nz)).collect();
            for slab in data.chunks_mut(nx * ny) {
                for (y, row) in slab.chunks_mut(nx).enumerate() {
                    rows[y].push(row);
                }
            }
            rows.into_par_iter().for_each_init(
                || (init(), vec![T::default(); nz * nx]),
                |(s, block), mut zrows| {
                    // Transpose the y-row block so each z line is contiguous.
                    for (z, row) in zrows.iter().enumerate() {
                        for (x, &v) in row.iter().enumerate() {
                            block[x * nz + z] = v;
                        }
                    }
                    for line in block.chunks_mut(nz) {
                        f(s, line);
                    }
                    for (z, row) in zrows.iter_mut().enumerate() {
                        for (x, v) in row.iter_mut().enumerate() {
                            *v = block[x * nz + z];
                        }
                    }
                },
            );
        }
    }
}

/// The values of one block of lines before a pass of [`for_each_line_position`]: row `p`
/// holds position `p` of every line of the block, contiguous.
pub(crate) struct LineRows<'a> {
    values: &'a [f32],
    width: usize,
}

impl LineRows<'_> {
    /// Positions along the lines.
    pub(crate) fn len(&self) -> usize {
        self.values.len() / self.width
    }

    /// Position `p` of every line of the block.
    pub(crate) fn row(&self, p: usize) -> &[f32] {
        &self.values[p * self.width..(p + 1) * self.width]
    }
}

/// A serial pass over the lines of `data` (C order `[nz, ny, nx]`) along `axis` 1 (y) or
/// 2 (z) that works on a whole row of lines at once, so its arithmetic runs along contiguous
/// x: for each block of lines (a z-slice for y; the whole grid for z), `f(rows, q, out)`
/// overwrites `out`, position `q` of every line of the block, from `rows`, the block's
/// values before the pass. A window filter (Gaussian, running maximum) then costs a few
/// vector operations per voxel and no gather. `before` is the scratch copy of one block.
pub(crate) fn for_each_line_position(
    data: &mut [f32],
    dims: Dims,
    axis: usize,
    before: &mut Vec<f32>,
    mut f: impl FnMut(&LineRows, usize, &mut [f32]),
) {
    let [nz, ny, nx] = dims.zyx();
    assert_eq!(data.len(), dims.len(), "data length matches dims");
    let (n, width) = match axis {
        1 => (ny, nx),
        2 => (nz, ny * nx),
        _ => panic!("for_each_line_position runs along y or z, not axis {axis}"),
    };
    for block in data.chunks_mut(n * width) {
        before.clear();
        before.extend_from_slice(block);
        let rows = LineRows { values: before, width };
        for (q, out) in block.chunks_mut(width).enumerate() {
            f(&rows, q, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_line_is_visited_once_in_order() {
        // Prefix sums along each axis against a direct computation.
        let d = Dims::new(3, 4, 5).unwrap();
        for axis in 0..3 {
            let mut g: Vec<f64> = (0..d.len()).map(|i| (i % 7) as f64).collect();
            let orig = g.clone();
            for_each_line(&mut g, d, axis, || (), |_, line| {
                for k in 1..line.len() {
                    line[k] += line[k - 1];
                }
            });
            let stride = [1, d.nx, d.nx * d.ny][axis];
            let n = [d.nx, d.ny, d.nz][axis];
            for i in 0..d.len() {
                let (z, y, x) = d.coords(i);
                let k = [x, y, z][axis];
                let want: f64 = (0..=k).map(|j| orig[i - (k - j) * stride]).sum();
                assert_eq!(g[i], want, "axis {axis}, voxel {i}, line length {n}");
            }
        }
    }

    #[test]
    fn line_positions_see_the_values_before_the_pass() {
        // A backward difference along y and z: each output reads its line's previous value
        // before the pass overwrote it.
        let d = Dims::new(3, 4, 5).unwrap();
        for axis in 1..3 {
            let orig: Vec<f32> = (0..d.len()).map(|i| ((i * 7) % 11) as f32).collect();
            let mut g = orig.clone();
            let mut before = Vec::new();
            for_each_line_position(&mut g, d, axis, &mut before, |rows, q, out| {
                let back = rows.row(q.saturating_sub(1));
                for ((o, &v), &b) in out.iter_mut().zip(rows.row(q)).zip(back) {
                    *o = v - b;
                }
            });
            let stride = [1, d.nx, d.nx * d.ny][axis];
            for i in 0..d.len() {
                let (z, y, _) = d.coords(i);
                let k = [0, y, z][axis];
                let want = if k == 0 { 0.0 } else { orig[i] - orig[i - stride] };
                assert_eq!(g[i], want, "axis {axis}, voxel {i}");
            }
        }
    }
}

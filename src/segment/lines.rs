//! Applying a 1-D filter along one axis of a 3-D `f32` grid, many parallel lines at a time.
//!
//! The grid is viewed as `[outer][n][inner]` with `n` the extent along the axis. A filter sees,
//! for each position along the axis, a short block of up to [`BLOCK`] neighbouring lines, so its
//! inner loops run over contiguous memory whatever the axis. Lines along x (contiguous in
//! memory) are gathered [`ROWS`] at a time into a transposed scratch block first. Blocks are
//! independent, so they run in parallel and the result does not depend on the thread count.

use poresph_network::grid::{Axis, Grid};
use rayon::prelude::*;

/// Lines per block for the y and z axes.
const BLOCK: usize = 512;
/// Rows per gathered block for the x axis.
const ROWS: usize = 64;

/// A 1-D filter over a block of lines.
pub(crate) trait LineFilter: Sync {
    /// Filters `input` into `output`. `input[n]` (and `output[n]`) holds sample `n` along the
    /// axis of each line in the block; all have the same length, the block width.
    fn filter(&self, input: &[&[f32]], output: &mut [&mut [f32]]);
}

/// `filter` applied along `axis` of `input`, as a new grid.
pub(crate) fn along(input: &Grid<f32>, axis: Axis, filter: &impl LineFilter) -> Grid<f32> {
    let d = input.dims();
    let mut out = Grid::filled(d, 0.0f32);
    match axis {
        Axis::X => along_x(input.as_slice(), out.as_mut_slice(), d.nx, filter),
        Axis::Y => along_strided(input.as_slice(), out.as_mut_slice(), d.ny, d.nx, filter),
        Axis::Z => along_strided(input.as_slice(), out.as_mut_slice(), d.nz, d.slice_len(), filter),
    }
    out
}

/// The 1-D case: `filter` applied to one signal.
pub(crate) fn along_1d(signal: &[f32], filter: &impl LineFilter) -> Vec<f32> {
    let mut out = vec![0.0; signal.len()];
    along_strided(signal, &mut out, signal.len(), 1, filter);
    out
}

fn along_strided(input: &[f32], out: &mut [f32], n: usize, inner: usize, filter: &impl LineFilter) {
    type Task<'a> = (Vec<&'a [f32]>, Vec<&'a mut [f32]>);
    let mut tasks: Vec<Task> = Vec::new();
    for (o_in, o_out) in input.chunks(n * inner).zip(out.chunks_mut(n * inner)) {
        let base = tasks.len();
        tasks.extend((0..inner.div_ceil(BLOCK)).map(|_| (Vec::with_capacity(n), Vec::with_capacity(n))));
        for (p_in, p_out) in o_in.chunks(inner).zip(o_out.chunks_mut(inner)) {
            for (b, (b_in, b_out)) in p_in.chunks(BLOCK).zip(p_out.chunks_mut(BLOCK)).enumerate() {
                tasks[base + b].0.push(b_in);
                tasks[base + b].1.push(b_out);
            }
        }
    }
    tasks.into_par_iter().for_each(|(i, mut o)| filter.filter(&i, &mut o));
}

fn along_x(input: &[f32], out: &mut [f32], nx: usize, filter: &impl LineFilter) {
    out.par_chunks_mut(ROWS * nx).zip(input.par_chunks(ROWS * nx)).for_each(|(o, i)| {
        let rows = i.len() / nx;
        let mut t_in = vec![0.0f32; rows * nx];
        for r in 0..rows {
            for x in 0..nx {
                t_in[x * rows + r] = i[r * nx + x];
            }
        }
        let mut t_out = vec![0.0f32; rows * nx];
        {
            let ins: Vec<&[f32]> = t_in.chunks(rows).collect();
            let mut outs: Vec<&mut [f32]> = t_out.chunks_mut(rows).collect();
            filter.filter(&ins, &mut outs);
        }
        for r in 0..rows {
            for x in 0..nx {
                o[r * nx + x] = t_out[x * rows + r];
            }
        }
    });
}

//! The separable Gaussian filter of a voxel grid, one rule for every caller (the watershed's
//! smoothing of the distance map, the blob generator's filtered noise, the segmentation's
//! denoising):
//! - taps at offsets −r … r, r = ⌈4σ⌉ (at least 1), weights exp(−k²/(2σ²)) normalised to sum 1
//!   in f32, so the tails beyond 4σ (below 3.4e-4 of the centre) are dropped;
//! - edges replicated (scipy's `mode='nearest'`): the value at the face stands for the voxels
//!   beyond it, so a constant field is unchanged and no mass leaks out of the box;
//! - along x, then y, then z, each value summing its taps in order from −r.
//!
//! The passes run in place, parallel over lines (x), z-slices (y) and y-rows (z); each value
//! is the same sum in the same order whatever the thread count, so the result is
//! deterministic. Memory: one slice (y pass) or one nz × nx block (z pass) per worker.

use crate::grid::{Dims, Grid};
use crate::lines::{for_each_line_position, for_each_zx_block};
use rayon::prelude::*;

/// Half-width r (voxels) of the taps for standard deviation `sigma` (voxels): ⌈4σ⌉, at least
/// 1; 0 when `sigma` ≤ 0 (no smoothing).
pub fn gaussian_radius(sigma: f64) -> usize {
    if sigma <= 0.0 {
        0
    } else {
        (4.0 * sigma).ceil().max(1.0) as usize
    }
}

/// The normalised taps `w[0 ..= 2r]` for offsets −r … r.
pub fn gaussian_taps(sigma: f64) -> Vec<f32> {
    let r = gaussian_radius(sigma) as isize;
    let w: Vec<f32> = (-r..=r).map(|i| (-(i * i) as f64 / (2.0 * sigma * sigma)).exp()).map(|v| v as f32).collect();
    let s: f32 = w.iter().sum();
    w.iter().map(|v| v / s).collect()
}

/// Smooths `g` in place with the Gaussian of standard deviation `sigma` voxels (module docs);
/// `sigma` ≤ 0 leaves it as it is.
pub fn gaussian_filter(g: &mut Grid<f32>, sigma: f64) {
    if sigma <= 0.0 {
        return;
    }
    let w = gaussian_taps(sigma);
    let r = w.len() / 2;
    let d = g.dims();
    let data = g.as_mut_slice();
    data.par_chunks_mut(d.nx).for_each_init(Vec::new, |padded: &mut Vec<f32>, line: &mut [f32]| {
        // The line with r replicated end values on each side: the taps need no clamping.
        let (first, last) = (line[0], line[line.len() - 1]);
        padded.clear();
        padded.resize(r, first);
        padded.extend_from_slice(line);
        padded.resize(line.len() + 2 * r, last);
        // Tap by tap over the whole line (vector operations along x).
        line.fill(0.0);
        for (k, &wk) in w.iter().enumerate() {
            for (o, &v) in line.iter_mut().zip(&padded[k..]) {
                *o += wk * v;
            }
        }
    });
    // Along y and z a row of lines at a time: the same taps in the same order, with the
    // clamped position standing in for the replicated end.
    let taps = |rows: &crate::lines::LineRows, q: usize, out: &mut [f32]| {
        out.fill(0.0);
        for (k, &wk) in w.iter().enumerate() {
            let p = (q + k).saturating_sub(r).min(rows.len() - 1);
            for (o, &v) in out.iter_mut().zip(rows.row(p)) {
                *o += wk * v;
            }
        }
    };
    let slice = Dims::new(1, d.ny, d.nx).expect("a slice of a valid grid is valid");
    data.par_chunks_mut(d.slice_len()).for_each_init(Vec::new, |before, s| {
        for_each_line_position(s, slice, 1, before, taps);
    });
    let block = Dims::new(d.nz, 1, d.nx).expect("a block of a valid grid is valid");
    for_each_zx_block(data, d, Vec::new, |before, b| for_each_line_position(b, block, 2, before, taps));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_grid(d: Dims) -> Grid<f32> {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        Grid::from_fn(d, |_, _, _| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 40) as f32 / (1u64 << 24) as f32
        })
    }

    #[test]
    fn equals_the_direct_separable_sums_to_the_bit() {
        // The same taps in the same order along x, then y, then z, with clamped (edge-
        // replicated) positions.
        for (sigma, (nz, ny, nx)) in [(0.4, (7, 9, 11)), (1.3, (12, 5, 8)), (3.0, (4, 30, 3))] {
            let d = Dims::new(nz, ny, nx).unwrap();
            let g = random_grid(d);
            let w = gaussian_taps(sigma);
            let r = (w.len() / 2) as isize;
            let mut want = g.clone();
            for axis in 0..3 {
                let src = want.clone();
                let n = [d.nx, d.ny, d.nz][axis] as isize;
                for i in 0..d.len() {
                    let (z, y, x) = d.coords(i);
                    let mut acc = 0.0f32;
                    for (k, wk) in w.iter().enumerate() {
                        let mut c = [x, y, z];
                        c[axis] = (c[axis] as isize + k as isize - r).clamp(0, n - 1) as usize;
                        acc += wk * src.get(c[2], c[1], c[0]);
                    }
                    want.as_mut_slice()[i] = acc;
                }
            }
            let mut fast = g.clone();
            gaussian_filter(&mut fast, sigma);
            assert_eq!(fast.as_slice(), want.as_slice(), "σ = {sigma}");
        }
    }

    #[test]
    fn constants_stay_and_the_taps_are_the_rule() {
        let d = Dims::new(9, 10, 11).unwrap();
        let mut g = Grid::filled(d, 2.5f32);
        gaussian_filter(&mut g, 1.5);
        assert!(g.as_slice().iter().all(|&v| (v - 2.5).abs() < 1e-5));
        assert_eq!(
            [gaussian_radius(0.0), gaussian_radius(0.1), gaussian_radius(0.4), gaussian_radius(3.2)],
            [0, 1, 2, 13]
        );
        let w = gaussian_taps(1.0);
        assert_eq!(w.len(), 9);
        assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6 && w[4] > w[3] && w[3] == w[5]);
    }
}

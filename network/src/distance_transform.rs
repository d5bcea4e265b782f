//! Exact Euclidean distance transform of the pore phase (or of the solid phase,
//! [`phase_distance_transform`]).
//!
//! Input: a pore mask (`true` = pore). Output: for every pore voxel the Euclidean distance, in
//! voxels, from its centre to the centre of the nearest solid voxel (0 on solid). Voxels
//! outside the image are *not* solid: the image faces are open (a tube running out of the box
//! keeps its full radius up to the face). An image with no solid voxel gets `f32::INFINITY` on
//! every pore voxel.
//!
//! Method: Felzenszwalb & Huttenlocher (2012), "Distance transforms of sampled functions",
//! lower envelope of parabolas, applied separably along x, then y, then z on squared distances
//! (exact, O(N)). Along y and z most lines never meet the envelope: whole rows of lines are
//! first swept by vector minima over the 16 nearest positions each way, and only a line
//! whose distances are not settled by that goes through the envelope (the same exact result,
//! a few vector operations per voxel instead of a branchy scalar loop). Each pass is parallel
//! over lines with rayon; the result does not depend on the thread count. Squared distances
//! are integers ≤ nx² + ny² + nz² < 2²⁴ up to 2300³, so they are stored exactly in f32 between
//! passes (the envelope arithmetic is exact in i64, without division); the output is f32 too,
//! 4 bytes per voxel.

use crate::grid::Grid;
use crate::lines::for_each_zx_block;
use rayon::prelude::*;

/// Exact Euclidean distance (voxels) from each pore voxel to the nearest solid voxel centre.
pub fn distance_transform(mask: &Grid<bool>) -> Grid<f32> {
    phase_distance_transform(mask, true)
}

/// Exact Euclidean distance (voxels) from each voxel of the phase `phase` of `mask` (`true` =
/// pore) to the nearest voxel centre of the other phase, 0 on the other phase: the solid
/// phase's map is `phase = false`, with no complemented copy of the mask.
pub fn phase_distance_transform(mask: &Grid<bool>, phase: bool) -> Grid<f32> {
    let dims = mask.dims();
    let big = f32::INFINITY;
    let mut d2: Vec<f32> = mask.as_slice().par_iter().map(|&p| if p == phase { big } else { 0.0 }).collect();
    let [nz, ny, nx] = dims.zyx();
    // x pass: contiguous rows. On the binary input the lower envelope reduces to the squared
    // distance to the nearest solid voxel of the row, two sweeps.
    d2.par_chunks_mut(nx).for_each(nearest_in_row);
    // y pass: each slice is ny rows of nx, its columns the y lines.
    d2.par_chunks_mut(nx * ny).for_each_init(|| Scratch::new(ny, nx), |s, slice| s.transform_columns(slice, ny, nx));
    // z pass: the z lines of one y row of every slice, gathered as nz rows of nx; then the
    // square root.
    for_each_zx_block(
        &mut d2,
        dims,
        || Scratch::new(nz, nx),
        |s, block| {
            s.transform_columns(block, nz, nx);
            for v in block.iter_mut() {
                *v = v.sqrt();
            }
        },
    );
    Grid::from_vec(dims, d2).expect("length matches dims")
}

/// Offsets a column's values look along it by vector minima before [`Scratch::transform_columns`]
/// falls back to the lower envelope: a column whose squared distances all stay within
/// (`WINDOW` + 1)² after them is exact, so images whose distances stay below 17 voxels need
/// no envelope at all.
const WINDOW: usize = 16;

/// Columns [`Scratch::transform_columns`] settles at a time: 32 lanes are 8 SSE registers of
/// minima, enough independent chains to hide a minimum's latency.
const LANES: usize = 32;

/// First pass of the transform on a row of 0 (solid) and +∞ (pore): the squared distance to
/// the nearest 0 of the row, +∞ where the row has none (the envelope's result on such input).
fn nearest_in_row(row: &mut [f32]) {
    // Forward: distance to the last solid at or before q; backward: the nearer of that and
    // the first solid at or after q. Distances < 2²⁴ are exact in f32.
    let mut last: Option<usize> = None;
    for (q, v) in row.iter_mut().enumerate() {
        if *v == 0.0 {
            last = Some(q);
        } else {
            *v = last.map_or(f32::INFINITY, |p| (q - p) as f32);
        }
    }
    let mut next: Option<usize> = None;
    for (q, v) in row.iter_mut().enumerate().rev() {
        if *v == 0.0 {
            next = Some(q);
        } else {
            let d = next.map_or(*v, |p| v.min((p - q) as f32));
            *v = d * d;
        }
    }
}

/// The lesser of two squared distances (never NaN: integers or +∞): one vector minimum per
/// lane, where `f32::min`'s NaN handling costs a compare and a blend more.
#[inline]
fn nearer(a: f32, b: f32) -> f32 {
    if b < a {
        b
    } else {
        a
    }
}

/// Work arrays of the 1-D transforms, reused across lines: per parabola of the envelope
/// (left to right) its site p, f(p) + p², and the left end of its interval as a fraction
/// (numerator, denominator > 0; the first one's is −∞ and never read); the input of a block
/// of columns and which of its columns need the envelope.
struct Scratch {
    site: Vec<i64>,
    lift: Vec<i64>,
    zb: Vec<(i64, i64)>,
    before: Vec<f32>,
    unsettled: Vec<bool>,
}

impl Scratch {
    /// Scratch for lines of `n` values, blocks of `width` columns.
    fn new(n: usize, width: usize) -> Self {
        Scratch {
            site: vec![0; n],
            lift: vec![0; n],
            zb: vec![(0, 1); n],
            before: Vec::with_capacity(n * width),
            unsettled: vec![false; width],
        }
    }

    /// The 1-D squared-distance transform of each of the `width` columns of `block` (`n` rows
    /// of `width`, row-major): out[q] = min_p ((q − p)² + f[p]) down every column.
    ///
    /// First out[q] = min over |q − p| ≤ [`WINDOW`] by vector minima (the values are integers
    /// < 2²⁴, exact in f32, so is every sum and minimum), [`LANES`] columns at a time with the
    /// minima held in registers ([`Scratch::window_minima`]). A column whose results all stay
    /// ≤ (`WINDOW` + 1)² is then exact: any site farther off adds more. The others are
    /// restored and transformed by the exact lower envelope ([`Scratch::transform_strided`]).
    fn transform_columns(&mut self, block: &mut [f32], n: usize, width: usize) {
        debug_assert_eq!(block.len(), n * width);
        self.before.clear();
        self.before.extend_from_slice(block);
        let before = &self.before;
        let full = width - width % LANES;
        for (q, out) in block.chunks_mut(width).enumerate() {
            for (c, lanes) in out[..full].chunks_exact_mut(LANES).enumerate() {
                lanes.copy_from_slice(&Self::window_minima::<LANES>(before, n, width, q, c * LANES));
            }
            for (c, v) in out[full..].iter_mut().enumerate() {
                *v = Self::window_minima::<1>(before, n, width, q, full + c)[0];
            }
        }
        if n <= WINDOW + 1 {
            return; // every site was in reach
        }
        let settled = ((WINDOW + 1) * (WINDOW + 1)) as f32;
        self.unsettled.clear();
        self.unsettled.resize(width, false);
        for row in block.chunks(width) {
            for (u, &v) in self.unsettled.iter_mut().zip(row) {
                *u |= v > settled;
            }
        }
        for c in 0..width {
            if !self.unsettled[c] {
                continue;
            }
            for q in 0..n {
                block[q * width + c] = self.before[q * width + c];
            }
            self.transform_strided(block, c, width, n);
        }
    }

    /// min over |q − p| ≤ [`WINDOW`] of `before[p][c + l]` + (q − p)², for the `L` columns
    /// `c + l` of the `n` rows of `width` in `before`: the minima of row q accumulate in `L`
    /// lanes (registers, for the sizes used) over the rows in reach, so each value is read
    /// once per row in reach and written once.
    #[inline(always)]
    fn window_minima<const L: usize>(before: &[f32], n: usize, width: usize, q: usize, c: usize) -> [f32; L] {
        let row = |p: usize| -> &[f32; L] { before[p * width + c..][..L].try_into().expect("L lanes") };
        let mut acc = *row(q);
        for k in 1..=WINDOW {
            let k2 = (k * k) as f32;
            if q + k < n {
                for (a, &v) in acc.iter_mut().zip(row(q + k)) {
                    *a = nearer(*a, v + k2);
                }
            }
            if k <= q {
                for (a, &v) in acc.iter_mut().zip(row(q - k)) {
                    *a = nearer(*a, v + k2);
                }
            }
        }
        acc
    }

    /// In-place 1-D squared-distance transform of `data[start + k*stride]`, k < n:
    /// out[q] = min_p ((q − p)² + f[p]). Infinite f (no site) is skipped. The squared
    /// distances are integers, and so is every intersection's numerator and denominator:
    /// comparisons are made on exact integer cross products (< 2³⁷), with no division.
    ///
    /// A zero of f (a voxel of the other phase) stays zero, and one inside a run of zeros is
    /// no site: every q outside the run is strictly nearer to the run's end on its side. So
    /// only the ends of zero runs enter the envelope, and zeros are not rewritten; the output
    /// is the same, with most of the other phase's voxels passed over.
    fn transform_strided(&mut self, data: &mut [f32], start: usize, stride: usize, n: usize) {
        let (site, lift, zb) = (&mut self.site, &mut self.lift, &mut self.zb);
        let mut count = 0usize;
        // f at q − 1 and q + 1; beyond the line counts as zero (no q lies there).
        let mut before = 0.0;
        for q in 0..n {
            let x = data[start + q * stride];
            let after = if q + 1 < n { data[start + (q + 1) * stride] } else { 0.0 };
            let inside_zero_run = x == 0.0 && before == 0.0 && after == 0.0;
            before = x;
            if !x.is_finite() || inside_zero_run {
                continue;
            }
            let qi = q as i64;
            let g = x as i64 + qi * qi;
            // Intersection with the last parabola, popping those it hides.
            let mut s = (0, 1);
            while count > 0 {
                let k = count - 1;
                s = (g - lift[k], 2 * (qi - site[k]));
                if k == 0 || s.0 * zb[k].1 > zb[k].0 * s.1 {
                    break;
                }
                count -= 1;
            }
            site[count] = qi;
            lift[count] = g;
            zb[count] = s;
            count += 1;
        }
        if count == 0 {
            return; // no finite site on this line: leave it infinite
        }
        let mut j = 0usize;
        for q in 0..n {
            if data[start + q * stride] == 0.0 {
                continue;
            }
            let qi = q as i64;
            while j + 1 < count && zb[j + 1].0 < qi * zb[j + 1].1 {
                j += 1;
            }
            let p = site[j];
            // (q − p)² + f(p) = q² − 2qp + lift.
            data[start + q * stride] = (qi * qi - 2 * qi * p + lift[j]) as f32;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Dims;
    use proptest::prelude::*;

    fn brute(mask: &Grid<bool>) -> Vec<f32> {
        let d = mask.dims();
        let solids: Vec<(usize, usize, usize)> =
            (0..d.len()).filter(|&i| !mask.as_slice()[i]).map(|i| d.coords(i)).collect();
        (0..d.len())
            .map(|i| {
                if !mask.as_slice()[i] {
                    return 0.0;
                }
                let (z, y, x) = d.coords(i);
                solids
                    .iter()
                    .map(|&(a, b, c)| {
                        let (dz, dy, dx) = (z as f64 - a as f64, y as f64 - b as f64, x as f64 - c as f64);
                        (dz * dz + dy * dy + dx * dx).sqrt()
                    })
                    .fold(f64::INFINITY, f64::min) as f32
            })
            .collect()
    }

    #[test]
    fn single_solid_voxel_gives_euclidean_distance() {
        let d = Dims::new(5, 6, 7).unwrap();
        let m = Grid::from_fn(d, |z, y, x| !(z == 2 && y == 3 && x == 1));
        let dt = distance_transform(&m);
        assert_eq!(*dt.get(2, 3, 1), 0.0);
        let want = ((2f32).powi(2) + 3f32.powi(2) + 5f32.powi(2)).sqrt();
        assert!((dt.get(0, 0, 6) - want).abs() < 1e-6);
    }

    #[test]
    fn a_site_beyond_the_vector_window_beats_a_nearer_one() {
        // Along y from (y, x) = (17, 0), the last row: the solid voxel (0, 0), 17 away (289),
        // is nearer than (1, 7), whose row gives f = 49 sixteen rows off (305, within the
        // window's reach). Every other value of the column is within reach too, so only the
        // settling test (305 > (WINDOW + 1)²) sends it to the envelope, which finds 17.
        let d = Dims::new(1, 18, 8).unwrap();
        let m = Grid::from_fn(d, |_, y, x| !((y, x) == (0, 0) || (y, x) == (1, 7)));
        let dt = distance_transform(&m);
        assert_eq!(*dt.get(0, 17, 0), 17.0);
        assert_eq!(dt.as_slice(), brute(&m).as_slice());
    }

    #[test]
    fn the_solid_phase_map_is_the_map_of_the_complement() {
        let d = Dims::new(6, 7, 9).unwrap();
        let m = Grid::from_fn(d, |z, y, x| (z * 7 + y * 3 + x) % 5 < 2);
        assert_eq!(phase_distance_transform(&m, false).as_slice(), distance_transform(&m.map(|&p| !p)).as_slice());
    }

    #[test]
    fn all_pore_is_infinite() {
        let d = Dims::new(2, 3, 4).unwrap();
        let dt = distance_transform(&Grid::filled(d, true));
        assert!(dt.as_slice().iter().all(|v| v.is_infinite()));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]
        // Long lines with few solid voxels: distances beyond the vector minima's reach
        // ([`WINDOW`]), which the lower envelope then settles, beside columns it need not.
        #[test]
        fn long_lines_match_brute_force(axis in 0usize..3, n in 18usize..60, solid_per_mille in 2u64..60, seed in any::<u64>()) {
            let mut shape = [3usize, 4, 5];
            shape[axis] = n;
            let d = Dims::new(shape[0], shape[1], shape[2]).unwrap();
            let mut s = seed | 1;
            let m = Grid::from_fn(d, |_, _, _| { s ^= s << 13; s ^= s >> 7; s ^= s << 17; s % 1000 >= solid_per_mille });
            let got = distance_transform(&m);
            let want = brute(&m);
            for (g, w) in got.as_slice().iter().zip(&want) {
                prop_assert!((g == w) || (g - w).abs() < 1e-5, "{g} vs {w}");
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(120))]
        #[test]
        // Pore fractions 1/4 … 3/4, so lines hold long runs of either phase (the envelope
        // passes over the insides of zero runs).
        fn matches_brute_force(nz in 1usize..8, ny in 1usize..8, nx in 1usize..8, pore_quarters in 1u64..4, seed in any::<u64>()) {
            let d = Dims::new(nz, ny, nx).unwrap();
            let mut s = seed | 1;
            let m = Grid::from_fn(d, |_, _, _| { s ^= s << 13; s ^= s >> 7; s ^= s << 17; s % 4 < pore_quarters });
            let got = distance_transform(&m);
            let want = brute(&m);
            for (g, w) in got.as_slice().iter().zip(&want) {
                prop_assert!((g == w) || (g - w).abs() < 1e-5, "{g} vs {w}");
            }
        }
    }
}

//! Pore walls from the Deriche gradient: non-maximum suppression, hysteresis, wall side.
//!
//! 1. Gradient g by [`super::deriche::gradient`]; magnitude m = |g|.
//! 2. Non-maximum suppression (Canny 1986 / Deriche 1987): voxel p is an edge candidate when
//!    m(p) > m(p − o) and m(p) ≥ m(p + o), with o the 26-neighbour offset nearest to g/|g|
//!    (each component of the unit vector rounded).
//! 3. Hysteresis: candidates with m ≥ `high` seed edges, which grow 26-connected through
//!    candidates with m ≥ `low`. By default `high` is the Otsu threshold of the candidates'
//!    magnitudes (noise maxima vs. interface maxima) and `low = high / 2` (Canny's 2:1 ratio).
//! 4. Wall voxels: the interface passes at the sub-voxel position p + δ o along the gradient
//!    line, δ = (m₋ − m₊) / (2(m₋ − 2m + m₊)) ∈ [−½, ½] (parabola through m(p − o), m(p),
//!    m(p + o)). The wall voxel is the first voxel centre on the solid side of it: p itself if
//!    p is already on the solid side, else its neighbour p ± o towards the solid.

use super::deriche::{gradient, Gradient};
use super::histogram::Histogram;
use super::otsu::otsu_threshold;
use super::{as_f32, PoreIs, SegmentError};
use crate::volume::Samples;
use poresph_network::grid::{Dims, Grid};
use rayon::prelude::*;
use serde::Serialize;

/// Parameters of [`detect_walls`].
#[derive(Clone, Copy, Debug)]
pub struct EdgeParams {
    /// Deriche α per voxel (default 1.0: smoothing over ~2 voxels, below the 8–10 voxel grains of
    /// the shipped soil sample).
    pub alpha: f64,
    /// Upper hysteresis threshold on |∇I| (intensity units per voxel); `None` = automatic (Otsu).
    pub high: Option<f64>,
    /// Lower hysteresis threshold; `None` = `high / 2`.
    pub low: Option<f64>,
    /// Which phase is pore, to decide the solid side of an edge.
    pub pore_is: PoreIs,
}

impl Default for EdgeParams {
    fn default() -> Self {
        EdgeParams { alpha: 1.0, high: None, low: None, pore_is: PoreIs::Dark }
    }
}

/// The detected edges and pore walls.
#[derive(Clone, Debug)]
pub struct Walls {
    /// Edge voxels (gradient maxima kept by hysteresis).
    pub edges: Grid<bool>,
    /// Wall voxels: solid voxels on the pore–solid interface.
    pub walls: Grid<bool>,
    /// Counts and thresholds.
    pub stats: WallStats,
}

/// Sizes and thresholds of a wall detection.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct WallStats {
    /// Deriche α used (per voxel).
    pub alpha: f64,
    /// Upper hysteresis threshold (intensity units per voxel).
    pub high: f64,
    /// Lower hysteresis threshold (intensity units per voxel).
    pub low: f64,
    /// Non-maximum-suppression candidates.
    pub candidates: usize,
    /// Edge voxels after hysteresis.
    pub edge_voxels: usize,
    /// Wall voxels.
    pub wall_voxels: usize,
}

/// Detects pore walls in `samples` (see the module doc for the steps).
///
/// Memory: 5 bytes per voxel (|∇I| and the quantised gradient direction) plus three boolean
/// masks, and the gradient of one z slab at a time (see [`SLAB_BUDGET_BYTES`]).
pub fn detect_walls(samples: &Samples, params: &EdgeParams) -> Result<Walls, SegmentError> {
    let dims = samples.dims();
    let (mag, dir) = slabbed_magnitude_and_direction(samples, params.alpha, SLAB_BUDGET_BYTES)?;
    let candidate = non_maximum_suppression(dims, &mag, &dir);
    let cand_mag: Vec<f32> = mag.par_iter().zip(&candidate).filter(|(_, &c)| c).map(|(&m, _)| m).collect();
    if cand_mag.is_empty() {
        let first = samples.value_f64(0);
        if (0..dims.len()).all(|i| samples.value_f64(i) == first) {
            return Err(SegmentError::Constant { value: first });
        }
        return Err(SegmentError::NoEdges { alpha: params.alpha, width: 2.0 / params.alpha, dims });
    }
    let high = match params.high {
        Some(h) => h,
        // All candidates equally strong (an ideal step): every one is an edge.
        None => otsu_threshold(&Histogram::of_values(&cand_mag))
            .unwrap_or_else(|_| cand_mag.iter().cloned().fold(f32::INFINITY, f32::min) as f64),
    };
    let low = params.low.unwrap_or(high / 2.0);
    if !(high.is_finite() && low.is_finite() && low >= 0.0 && low <= high) {
        return Err(SegmentError::Hysteresis { low, high });
    }
    let edges = hysteresis(dims, &mag, &candidate, high, low);
    let walls = wall_side(dims, &mag, &dir, &edges, params.pore_is);
    let stats = WallStats {
        alpha: params.alpha,
        high,
        low,
        candidates: cand_mag.len(),
        edge_voxels: edges.iter().filter(|&&e| e).count(),
        wall_voxels: walls.iter().filter(|&&w| w).count(),
    };
    Ok(Walls {
        edges: Grid::from_vec(dims, edges).expect("edge mask has the volume's size"),
        walls: Grid::from_vec(dims, walls).expect("wall mask has the volume's size"),
        stats,
    })
}

/// Memory for the gradient of one z slab (four f32 copies of the slab). Volumes whose whole
/// gradient fits are done in one piece; larger ones in z slabs with a margin on both sides.
pub const SLAB_BUDGET_BYTES: usize = 512 << 20;

/// |∇I| and direction codes of the whole volume, computed slab by slab along z. Each slab is
/// padded by m = ⌈30/α⌉ slices on both sides, so the recursive filters' truncation at the slab
/// ends weighs r^m = e^(−30) ≈ 1e-13 of the signal: the result equals the one-piece gradient to
/// f32 rounding.
pub(crate) fn slabbed_magnitude_and_direction(
    samples: &Samples,
    alpha: f64,
    budget_bytes: usize,
) -> Result<(Vec<f32>, Vec<u8>), SegmentError> {
    let d = samples.dims();
    let margin = (30.0 / alpha).ceil().max(2.0) as usize;
    let fit = budget_bytes / (16 * d.slice_len()).max(1);
    if fit >= d.nz {
        return Ok(magnitude_and_direction(gradient(as_f32(samples), alpha)?));
    }
    let core = fit.saturating_sub(2 * margin).max(margin);
    let slice = d.slice_len();
    let (mut mag, mut dir) = (vec![0.0f32; d.len()], vec![13u8; d.len()]);
    for z0 in (0..d.nz).step_by(core) {
        let z1 = (z0 + core).min(d.nz);
        let (lo, hi) = (z0.saturating_sub(margin), (z1 + margin).min(d.nz));
        let (m, c) = magnitude_and_direction(gradient(slab_f32(samples, lo, hi), alpha)?);
        let (a, b) = ((z0 - lo) * slice, (z1 - lo) * slice);
        mag[z0 * slice..z1 * slice].copy_from_slice(&m[a..b]);
        dir[z0 * slice..z1 * slice].copy_from_slice(&c[a..b]);
    }
    Ok((mag, dir))
}

/// Slices `lo..hi` of `samples` as f32.
fn slab_f32(samples: &Samples, lo: usize, hi: usize) -> Grid<f32> {
    let d = samples.dims();
    let dims = Dims::new(hi - lo, d.ny, d.nx).expect("non-empty slab");
    let range = lo * d.slice_len()..hi * d.slice_len();
    let data: Vec<f32> = match samples {
        Samples::U8(g) => g.as_slice()[range].par_iter().map(|&v| v as f32).collect(),
        Samples::U16(g) => g.as_slice()[range].par_iter().map(|&v| v as f32).collect(),
        Samples::F32(g) => g.as_slice()[range].to_vec(),
    };
    Grid::from_vec(dims, data).expect("slab length")
}

/// |∇I| and the nearest 26-neighbour direction of ∇I, coded as `9(oz+1) + 3(oy+1) + (ox+1)`
/// (13 = no direction, for ∇I = 0). Consumes the gradient to free it.
fn magnitude_and_direction(g: Gradient) -> (Vec<f32>, Vec<u8>) {
    (g.gx.as_slice(), g.gy.as_slice(), g.gz.as_slice())
        .into_par_iter()
        .map(|(&x, &y, &z)| {
            let n = (x * x + y * y + z * z).sqrt();
            if n == 0.0 {
                return (0.0, 13);
            }
            let c = |v: f32| ((v / n).round() as i64 + 1) as u8;
            (n, 9 * c(z) + 3 * c(y) + c(x))
        })
        .unzip()
}

/// The offset (dz, dy, dx) of a direction code.
#[inline]
fn offset(code: u8) -> [i64; 3] {
    let c = code as i64;
    [c / 9 - 1, (c / 3) % 3 - 1, c % 3 - 1]
}

/// Linear index of (z, y, x) + `sign`·`o`, clamped to the grid (replicated border).
#[inline]
fn shifted(d: Dims, (z, y, x): (usize, usize, usize), o: [i64; 3], sign: i64) -> usize {
    let c = |v: usize, dv: i64, n: usize| (v as i64 + sign * dv).clamp(0, n as i64 - 1) as usize;
    d.index(c(z, o[0], d.nz), c(y, o[1], d.ny), c(x, o[2], d.nx))
}

fn non_maximum_suppression(d: Dims, mag: &[f32], dir: &[u8]) -> Vec<bool> {
    (0..d.len())
        .into_par_iter()
        .map(|i| {
            let m = mag[i];
            if m <= 0.0 {
                return false;
            }
            let o = offset(dir[i]);
            let p = d.coords(i);
            m > mag[shifted(d, p, o, -1)] && m >= mag[shifted(d, p, o, 1)]
        })
        .collect()
}

fn hysteresis(d: Dims, mag: &[f32], candidate: &[bool], high: f64, low: f64) -> Vec<bool> {
    let mut edge: Vec<bool> = mag.par_iter().zip(candidate).map(|(&m, &c)| c && m as f64 >= high).collect();
    let mut stack: Vec<usize> = edge.iter().enumerate().filter(|(_, &e)| e).map(|(i, _)| i).collect();
    while let Some(i) = stack.pop() {
        let (z, y, x) = d.coords(i);
        for dz in -1i64..=1 {
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let (zz, yy, xx) = (z as i64 + dz, y as i64 + dy, x as i64 + dx);
                    if zz < 0 || yy < 0 || xx < 0 || zz >= d.nz as i64 || yy >= d.ny as i64 || xx >= d.nx as i64 {
                        continue;
                    }
                    let j = d.index(zz as usize, yy as usize, xx as usize);
                    if !edge[j] && candidate[j] && mag[j] as f64 >= low {
                        edge[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
    }
    edge
}

fn wall_side(d: Dims, mag: &[f32], dir: &[u8], edges: &[bool], pore_is: PoreIs) -> Vec<bool> {
    // The gradient points towards brighter voxels; solid is bright when pores are dark.
    let towards_solid: i64 = match pore_is {
        PoreIs::Dark => 1,
        PoreIs::Bright => -1,
    };
    let mut walls = vec![false; d.len()];
    for (i, _) in edges.iter().enumerate().filter(|(_, &e)| e) {
        let o = offset(dir[i]);
        let p = d.coords(i);
        let (mm, m0, mp) = (mag[shifted(d, p, o, -1)] as f64, mag[i] as f64, mag[shifted(d, p, o, 1)] as f64);
        let curv = mm - 2.0 * m0 + mp;
        let delta = if curv < 0.0 { ((mm - mp) / (2.0 * curv)).clamp(-0.5, 0.5) } else { 0.0 };
        // Interface at p + δ·o; p lies on the solid side when the interface is behind it.
        let w = if towards_solid as f64 * delta <= 0.0 { i } else { shifted(d, p, o, towards_solid) };
        walls[w] = true;
    }
    walls
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slabs_give_the_one_piece_gradient() {
        // 60 z slices of a pseudo-random texture. At α = 3 the margin is 10 slices; a budget of
        // 12 slices gives cores of 10 (the minimum, one margin), i.e. six slabs of ≤ 30 slices.
        // (With a 1-slice margin this test fails: the comparison sees truncation.)
        let d = Dims::new(60, 9, 7).unwrap();
        let img = Samples::U8(Grid::from_fn(d, |z, y, x| ((z * 37 + y * 101 + x * 53) * 2654435761usize % 251) as u8));
        let (m1, c1) = slabbed_magnitude_and_direction(&img, 3.0, usize::MAX).unwrap();
        let (m2, c2) = slabbed_magnitude_and_direction(&img, 3.0, 12 * 16 * d.slice_len()).unwrap();
        let max = m1.iter().cloned().fold(0.0, f32::max);
        // Truncation weight e^-30 ≈ 1e-13; what remains is f32 rounding of the recursions.
        assert!(m1.iter().zip(&m2).all(|(a, b)| (a - b).abs() <= 1e-5 * max));
        assert_eq!(c1, c2);
    }
}

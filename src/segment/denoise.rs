//! Optional 3-D denoising before thresholding: median (3×3×3) or separable Gaussian.
//!
//! Both keep the element type (Gaussian results are rounded and clamped for integer data) and
//! replicate the border. Parallel over z slices / line blocks; deterministic.

use super::lines::{along, LineFilter};
use super::{as_f32, SegmentError};
use crate::volume::Samples;
use poresph_network::grid::{Axis, Grid};
use rayon::prelude::*;

/// A denoising filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Denoise {
    /// No filtering.
    None,
    /// Median of the 3×3×3 neighbourhood (edge-preserving; removes salt-and-pepper noise).
    Median,
    /// Gaussian of standard deviation `sigma` voxels, truncated at 3σ.
    Gaussian {
        /// Standard deviation in voxels (> 0).
        sigma: f64,
    },
}

/// Applies `filter` to `samples`, returning a new volume of the same type.
pub fn denoise(samples: &Samples, filter: Denoise) -> Result<Samples, SegmentError> {
    match filter {
        Denoise::None => Ok(samples.clone()),
        Denoise::Median => Ok(median3(samples)),
        Denoise::Gaussian { sigma } => gaussian(samples, sigma),
    }
}

/// 3×3×3 median filter.
pub fn median3(samples: &Samples) -> Samples {
    match samples {
        Samples::U8(g) => Samples::U8(median_grid(g)),
        Samples::U16(g) => Samples::U16(median_grid(g)),
        Samples::F32(g) => Samples::F32(median_grid(g)),
    }
}

fn median_grid<T: Copy + PartialOrd + Send + Sync + Default>(g: &Grid<T>) -> Grid<T> {
    let d = g.dims();
    let mut out = Grid::filled(d, T::default());
    out.as_mut_slice().par_chunks_mut(d.slice_len()).enumerate().for_each(|(z, slice)| {
        let mut win = [T::default(); 27];
        for y in 0..d.ny {
            for x in 0..d.nx {
                let mut k = 0;
                for zz in z.saturating_sub(1)..=(z + 1).min(d.nz - 1) {
                    for yy in y.saturating_sub(1)..=(y + 1).min(d.ny - 1) {
                        for xx in x.saturating_sub(1)..=(x + 1).min(d.nx - 1) {
                            win[k] = *g.get(zz, yy, xx);
                            k += 1;
                        }
                    }
                }
                let w = &mut win[..k];
                let mid = k / 2;
                // Volumes are NaN-free (checked on read), so partial_cmp is total here.
                w.select_nth_unstable_by(mid, |a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
                slice[y * d.nx + x] = w[mid];
            }
        }
    });
    out
}

/// Normalised Gaussian FIR taps for offsets −R..=R, R = ⌈3σ⌉.
struct GaussianTaps(Vec<f32>);

impl LineFilter for GaussianTaps {
    fn filter(&self, x: &[&[f32]], y: &mut [&mut [f32]]) {
        let n = x.len() as i64;
        let r = (self.0.len() / 2) as i64;
        for (i, out) in y.iter_mut().enumerate() {
            out.iter_mut().for_each(|v| *v = 0.0);
            for (k, &w) in self.0.iter().enumerate() {
                let src = x[(i as i64 + k as i64 - r).clamp(0, n - 1) as usize];
                out.iter_mut().zip(src.iter()).for_each(|(o, &s)| *o += w * s);
            }
        }
    }
}

/// Separable Gaussian filter of standard deviation `sigma` voxels.
pub fn gaussian(samples: &Samples, sigma: f64) -> Result<Samples, SegmentError> {
    if !(sigma.is_finite() && sigma > 0.0 && sigma <= 20.0) {
        return Err(SegmentError::Parameter(format!("Gaussian σ must be in (0, 20] voxels, got {sigma}")));
    }
    let r = (3.0 * sigma).ceil() as i64;
    let raw: Vec<f64> = (-r..=r).map(|k| (-(k * k) as f64 / (2.0 * sigma * sigma)).exp()).collect();
    let sum: f64 = raw.iter().sum();
    let taps = GaussianTaps(raw.iter().map(|w| (w / sum) as f32).collect());
    let mut f = as_f32(samples);
    for axis in [Axis::X, Axis::Y, Axis::Z] {
        f = along(&f, axis, &taps);
    }
    Ok(match samples {
        Samples::U8(_) => Samples::U8(f.map(|&v| v.round().clamp(0.0, u8::MAX as f32) as u8)),
        Samples::U16(_) => Samples::U16(f.map(|&v| v.round().clamp(0.0, u16::MAX as f32) as u16)),
        Samples::F32(_) => Samples::F32(f),
    })
}

//! Optional 3-D denoising before thresholding: median (3×3×3) or separable Gaussian.
//!
//! Both keep the element type (Gaussian results are rounded and clamped for integer data) and
//! replicate the border. Parallel over z slices / line blocks; deterministic.

use super::{as_f32, SegmentError};
use crate::range::Range;
use crate::volume::Samples;
use poresph_network::gaussian::gaussian_filter;
use poresph_network::grid::Grid;
use rayon::prelude::*;

/// Standard deviation (voxels) of the Gaussian when none is given: smooths single-voxel noise,
/// well below the 8–10 voxel grains of the shipped soil scan.
pub const DEFAULT_SIGMA: f64 = 1.0;

/// A denoising filter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Denoise {
    /// No filtering (the default).
    #[default]
    None,
    /// Median of the 3×3×3 neighbourhood (edge-preserving; removes salt-and-pepper noise).
    Median,
    /// Gaussian of standard deviation `sigma` voxels ([`poresph_network::gaussian`]: taps to
    /// ⌈4σ⌉, edges replicated).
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

/// Separable Gaussian filter of standard deviation `sigma` voxels, the rule of
/// [`poresph_network::gaussian`].
pub fn gaussian(samples: &Samples, sigma: f64) -> Result<Samples, SegmentError> {
    let range = Range::open_closed(0.0, 20.0);
    if !range.contains(sigma) {
        return Err(SegmentError::Parameter { parameter: "Gaussian σ (voxels)", value: sigma, range });
    }
    let mut f = as_f32(samples);
    gaussian_filter(&mut f, sigma);
    Ok(match samples {
        Samples::U8(_) => Samples::U8(f.map(|&v| v.round().clamp(0.0, u8::MAX as f32) as u8)),
        Samples::U16(_) => Samples::U16(f.map(|&v| v.round().clamp(0.0, u16::MAX as f32) as u16)),
        Samples::F32(_) => Samples::F32(f),
    })
}

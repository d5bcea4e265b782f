//! Segmentation of grayscale CT volumes into pore (1) and solid (0), and pore-wall detection.
//!
//! Stages, each a plain function from one value to the next:
//!
//! 1. [`denoise`]: optional 3-D median (3×3×3) or separable Gaussian filter.
//! 2. [`histogram`]: intensity histogram and summary statistics (u8/u16 exact, f32 binned).
//! 3. [`otsu`]: Otsu's (1979) automatic global threshold from the histogram.
//! 4. [`threshold`]: the binary pore mask for a threshold and pore polarity.
//! 5. [`deriche`] + [`edges`]: Deriche (1987) recursive gradient, non-maximum suppression and
//!    hysteresis, giving the pore-wall voxels (solid voxels on the pore–solid interface).
//! 6. [`agreement`]: how well two wall sets coincide (precision/recall/F1 within a tolerance).
//!
//! [`pipeline::segment`] runs 1–6 in one call; [`inspect`] summarises a volume for `poresph
//! info`; [`calibration`] maps intensity to density for the SPH particle masses.

pub mod agreement;
pub mod calibration;
pub mod denoise;
pub mod deriche;
pub mod edges;
pub mod histogram;
pub mod inspect;
mod lines;
pub mod otsu;
pub mod pipeline;
pub mod threshold;

pub use threshold::{PoreIs, Segmentation};

/// Why a segmentation step failed. Messages are complete sentences a user can act on.
#[derive(Debug, thiserror::Error)]
pub enum SegmentError {
    /// Every voxel has the same value: no threshold separates two phases.
    #[error("image is constant (every voxel = {value}): there is no pore/solid contrast to threshold")]
    Constant {
        /// The one value.
        value: f64,
    },
    /// The segmentation has no pore voxels or no solid voxels.
    #[error("segmentation at threshold {threshold} is all {phase} ({count} voxels): no pore–solid interface; check --threshold / --pore-is")]
    OnePhase {
        /// Threshold used (intensity units).
        threshold: f64,
        /// `"solid"` or `"pore"`.
        phase: &'static str,
        /// Voxel count.
        count: usize,
    },
    /// The gradient of a non-constant image has no local maximum, so no wall can be found.
    #[error(
        "the Deriche gradient (α = {alpha} per voxel, a filter about {width:.1} voxels wide) has no local maximum in this {dims} image: \
         its structure is smoothed away or lies against the faces; raise --alpha, or give a larger image"
    )]
    NoEdges {
        /// Deriche α (1/voxel).
        alpha: f64,
        /// Filter width 2/α (voxels).
        width: f64,
        /// Image shape.
        dims: poresph_network::grid::Dims,
    },
    /// A parameter is out of its valid range.
    #[error("invalid parameter: {parameter} must be {range}, got {value}")]
    Parameter {
        /// The parameter, in words ("Deriche α (1/voxel)", ...).
        parameter: &'static str,
        /// Its value.
        value: f64,
        /// Where it must lie.
        range: crate::range::Range,
    },
    /// Hysteresis thresholds out of order or not finite.
    #[error("invalid parameter: hysteresis thresholds need 0 ≤ low ≤ high, got low {low}, high {high}")]
    Hysteresis {
        /// The low threshold (gradient magnitude).
        low: f64,
        /// The high threshold.
        high: f64,
    },
}

/// The samples as `f32` (exact for u8 and u16), the working type of the filters.
pub fn as_f32(samples: &crate::volume::Samples) -> poresph_network::grid::Grid<f32> {
    use crate::volume::Samples;
    match samples {
        Samples::U8(g) => g.map(|&v| v as f32),
        Samples::U16(g) => g.map(|&v| v as f32),
        Samples::F32(g) => g.clone(),
    }
}

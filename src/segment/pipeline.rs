//! The segmentation pipeline as one call: denoise → threshold → (optional) walls + agreement.

use super::agreement::{agreement, interface, Agreement};
use super::denoise::{denoise, Denoise};
use super::edges::{detect_walls, EdgeParams, WallStats, Walls};
use super::histogram::Histogram;
use super::otsu::otsu_threshold;
use super::threshold::apply_threshold;
use super::{PoreIs, SegmentError, Segmentation};
use crate::volume::Samples;
use serde::Serialize;

/// How the threshold is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Otsu's automatic threshold of the (denoised) histogram.
    Otsu,
    /// A given threshold, in input intensity units.
    Fixed(f64),
}

/// Parameters of [`segment`].
#[derive(Clone, Copy, Debug)]
pub struct Params {
    /// Threshold choice.
    pub method: Method,
    /// Pore polarity.
    pub pore_is: PoreIs,
    /// Filter applied before thresholding (and before edge detection).
    pub denoise: Denoise,
    /// Detect Deriche walls when set (their `pore_is` is replaced by [`Params::pore_is`]).
    pub edges: Option<EdgeParams>,
    /// Tolerance of the agreement figures, voxels.
    pub tolerance_voxels: usize,
}

/// Everything [`segment`] produces.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The binary segmentation (1 = pore).
    pub segmentation: Segmentation,
    /// Deriche walls, when asked for.
    pub walls: Option<Walls>,
    /// Agreement of the walls with the threshold interface (reference), when walls were made.
    pub agreement: Option<Agreement>,
}

/// The numbers of an [`Outcome`], for reports.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Threshold in input intensity units.
    pub threshold: f64,
    /// Pore polarity.
    pub pore_is: PoreIs,
    /// Pore voxels.
    pub pore_voxels: usize,
    /// Porosity in [0, 1].
    pub porosity: f64,
    /// Solid voxels on the threshold interface (6-neighbour of a pore voxel).
    pub interface_voxels: Option<usize>,
    /// Wall detection figures.
    pub walls: Option<WallStats>,
    /// Agreement figures.
    pub agreement: Option<Agreement>,
}

impl Outcome {
    /// The report numbers.
    pub fn summary(&self) -> Summary {
        let s = &self.segmentation;
        Summary {
            threshold: s.threshold,
            pore_is: s.pore_is,
            pore_voxels: s.pore_voxels,
            porosity: s.porosity(),
            interface_voxels: self.agreement.map(|a| a.reference_voxels),
            walls: self.walls.as_ref().map(|w| w.stats),
            agreement: self.agreement,
        }
    }
}

/// Segments `samples`. Fails on a constant image (Otsu) or a one-phase result.
pub fn segment(samples: &Samples, params: &Params) -> Result<Outcome, SegmentError> {
    let filtered;
    let input = if params.denoise == Denoise::None {
        samples
    } else {
        filtered = denoise(samples, params.denoise)?;
        &filtered
    };
    let threshold = match params.method {
        Method::Otsu => otsu_threshold(&Histogram::of(input))?,
        Method::Fixed(t) if t.is_finite() => t,
        Method::Fixed(t) => return Err(SegmentError::Parameter(format!("threshold must be finite, got {t}"))),
    };
    let segmentation = apply_threshold(input, threshold, params.pore_is);
    segmentation.require_two_phases()?;
    let (walls, agree) = match params.edges {
        None => (None, None),
        Some(e) => {
            let walls = detect_walls(input, &EdgeParams { pore_is: params.pore_is, ..e })?;
            let a = agreement(&interface(&segmentation.mask), &walls.walls, params.tolerance_voxels);
            (Some(walls), Some(a))
        }
    };
    Ok(Outcome { segmentation, walls, agreement: agree })
}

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
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Method {
    /// Otsu's automatic threshold of the (denoised) histogram. The default.
    #[default]
    Otsu,
    /// A given threshold, in input intensity units.
    Fixed(f64),
}

/// Parameters of [`segment`]. [`Default`]: Otsu, pores dark, no denoising, no walls, a
/// 1-voxel agreement tolerance (the CLI's defaults are these).
#[derive(Clone, Copy, Debug)]
pub struct Params {
    /// Threshold choice (default Otsu).
    pub method: Method,
    /// Pore polarity (default dark: air-filled pores absorb least in X-ray CT).
    pub pore_is: PoreIs,
    /// Filter applied before thresholding (and before edge detection); default none.
    pub denoise: Denoise,
    /// Detect Deriche walls when set (their `pore_is` is replaced by [`Params::pore_is`]);
    /// default none.
    pub edges: Option<EdgeParams>,
    /// Tolerance of the agreement figures, voxels (Chebyshev; default 1: a wall voxel next to
    /// the interface agrees).
    pub tolerance_voxels: usize,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            method: Method::default(),
            pore_is: PoreIs::default(),
            denoise: Denoise::default(),
            edges: None,
            tolerance_voxels: 1,
        }
    }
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
        Method::Fixed(t) => {
            return Err(SegmentError::Parameter {
                parameter: "threshold",
                value: t,
                range: crate::range::Range::Finite,
            })
        }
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

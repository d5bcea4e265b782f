//! A global threshold turns intensities into the pore mask (1 = pore, 0 = solid).

use super::SegmentError;
use crate::volume::Samples;
use poresph_network::grid::Grid;
use serde::Serialize;

/// Which side of the threshold is pore.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum PoreIs {
    /// Pore = intensity ≤ threshold (air in X-ray CT absorbs least: the default).
    #[default]
    Dark,
    /// Pore = intensity > threshold.
    Bright,
}

impl PoreIs {
    /// Whether intensity `v` is pore at threshold `t`.
    #[inline]
    pub fn is_pore(self, v: f64, t: f64) -> bool {
        match self {
            PoreIs::Dark => v <= t,
            PoreIs::Bright => v > t,
        }
    }
}

/// A binary segmentation and how it was made.
#[derive(Clone, Debug)]
pub struct Segmentation {
    /// 1 = pore, 0 = solid, same shape as the input.
    pub mask: Grid<u8>,
    /// Threshold in input intensity units.
    pub threshold: f64,
    /// Polarity used.
    pub pore_is: PoreIs,
    /// Pore voxel count.
    pub pore_voxels: usize,
}

impl Segmentation {
    /// Pore fraction in [0, 1].
    pub fn porosity(&self) -> f64 {
        self.pore_voxels as f64 / self.mask.dims().len() as f64
    }

    /// Error if the mask is all pore or all solid: nothing downstream (walls, networks, flow)
    /// is defined on one phase.
    pub fn require_two_phases(&self) -> Result<(), SegmentError> {
        let n = self.mask.dims().len();
        let (phase, count) = match self.pore_voxels {
            0 => ("solid", n),
            p if p == n => ("pore", n),
            _ => return Ok(()),
        };
        Err(SegmentError::OnePhase { threshold: self.threshold, phase, count })
    }
}

/// Thresholds `samples` at `threshold` (intensity units).
pub fn apply_threshold(samples: &Samples, threshold: f64, pore_is: PoreIs) -> Segmentation {
    let mask = match samples {
        Samples::U8(g) => g.map(|&v| pore_is.is_pore(v as f64, threshold) as u8),
        Samples::U16(g) => g.map(|&v| pore_is.is_pore(v as f64, threshold) as u8),
        Samples::F32(g) => g.map(|&v| pore_is.is_pore(v as f64, threshold) as u8),
    };
    use rayon::prelude::*;
    let pore_voxels = mask.as_slice().par_iter().filter(|&&v| v == 1).count();
    Segmentation { mask, threshold, pore_is, pore_voxels }
}

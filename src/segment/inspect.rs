//! What `poresph info` reports about a volume: shape, type, voxel size, intensity statistics,
//! the Otsu threshold and, for binary images, the porosity.

use super::histogram::{Histogram, Summary};
use super::otsu::otsu_threshold;
use crate::volume::Volume;
use serde::Serialize;

/// Description of a volume. Intensities are in the file's units; lengths in metres.
#[derive(Clone, Debug, Serialize)]
pub struct VolumeInfo {
    /// File or directory read.
    pub source: String,
    /// `[nz, ny, nx]`.
    pub dims: [usize; 3],
    /// Number of voxels.
    pub voxels: usize,
    /// `uint8`, `uint16` or `float32`.
    pub dtype: &'static str,
    /// Voxel edge in metres, `None` when unknown.
    pub voxel_size_m: Option<f64>,
    /// Sample extent `[z, y, x]` in metres, when the voxel size is known.
    pub extent_m: Option<[f64; 3]>,
    /// Intensity statistics.
    pub intensity: Summary,
    /// Otsu threshold (class 0 = value ≤ it), `None` for a constant image.
    pub otsu_threshold: Option<f64>,
    /// Fraction of voxels ≤ the Otsu threshold (the porosity if pores are dark).
    pub otsu_dark_fraction: Option<f64>,
    /// Pore value of a binary image.
    pub pore_value: Option<f64>,
    /// Pore voxel count of a binary image.
    pub pore_voxels: Option<usize>,
    /// Porosity of a binary image, in [0, 1].
    pub porosity: Option<f64>,
}

/// Inspects `volume`.
pub fn inspect(volume: &Volume) -> VolumeInfo {
    let dims = volume.dims();
    let hist = Histogram::of(&volume.samples);
    let otsu = otsu_threshold(&hist).ok();
    let dark = otsu.map(|t| {
        let below: u64 = hist.counts.iter().enumerate().filter(|(i, _)| hist.upper(*i) <= t).map(|(_, &c)| c).sum();
        below as f64 / hist.total() as f64
    });
    let pore_voxels = volume.pore_mask().map(|m| m.count_true());
    VolumeInfo {
        source: volume.source.display().to_string(),
        dims: dims.zyx(),
        voxels: dims.len(),
        dtype: volume.samples.dtype_name(),
        voxel_size_m: volume.voxel_size_m,
        extent_m: volume.voxel_size_m.map(|v| dims.zyx().map(|n| n as f64 * v)),
        intensity: Summary::of(&volume.samples, &hist),
        otsu_threshold: otsu,
        otsu_dark_fraction: dark,
        pore_value: volume.pore_value,
        pore_voxels,
        porosity: pore_voxels.map(|p| p as f64 / dims.len() as f64),
    }
}

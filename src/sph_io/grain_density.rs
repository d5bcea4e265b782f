//! Grain densities from the CT grey values, for the elastic solid's particle masses: the grey
//! volume of the same scan as the segmented image, cut to the same crop, through the two-point
//! intensity → density calibration ([`crate::segment::calibration`]).
//!
//! A solid voxel darker than the pore phase (partial volume at a grain edge, noise) would get a
//! density below the pore phase's, or a negative one on the extrapolated line; the density is
//! floored at the pore phase's density, the lightest a voxel segmented as solid can stand for.

use crate::hybrid::crop::{Crop, CropError};
use crate::io::{read_volume, IoError, ReadOptions};
use crate::segment::calibration::DensityCalibration;
use poresph_network::grid::{Dims, Grid};
use std::path::{Path, PathBuf};

/// Where the grain densities come from.
#[derive(Clone, Debug, PartialEq)]
pub struct GreyDensity {
    /// The grey volume of the scan (raw + sidecar, TIFF), the same dims as the segmented image.
    pub grey: PathBuf,
    /// Its intensity → density calibration.
    pub calibration: DensityCalibration,
}

/// Why the densities could not be read.
#[derive(Debug, thiserror::Error)]
pub enum GreyDensityError {
    /// The grey volume could not be read.
    #[error(transparent)]
    Read(#[from] IoError),
    /// The crop does not fit it.
    #[error("{path}: {error}")]
    Crop {
        /// The grey volume.
        path: String,
        /// What the crop found (in the message, so not also the `source`).
        error: CropError,
    },
    /// Its shape is not the segmented image's.
    #[error("{path}: the grey volume is {grey:?} voxels (z, y, x), the segmented image {image:?}: not the same scan")]
    Dims {
        /// The grey volume.
        path: String,
        /// Its `[nz, ny, nx]` (cropped).
        grey: [usize; 3],
        /// The segmented image's (cropped).
        image: [usize; 3],
    },
}

/// The density (kg/m³) of every voxel of the (cropped) grey volume of `g`, which must have the
/// dims `image` of the cropped segmented image.
pub fn density_field(g: &GreyDensity, crop: Option<&Crop>, image: Dims) -> Result<Grid<f64>, GreyDensityError> {
    let path = || g.grey.display().to_string();
    let volume = read_volume(&g.grey, &ReadOptions::default())?;
    let n = volume.dims().len();
    let full = Grid::from_vec(volume.dims(), (0..n).map(|i| volume.samples.value_f64(i)).collect())
        .expect("as many samples as voxels");
    let grey = match crop {
        Some(c) => c.apply(&full).map_err(|error| GreyDensityError::Crop { path: path(), error })?,
        None => full,
    };
    if grey.dims() != image {
        return Err(GreyDensityError::Dims { path: path(), grey: grey.dims().zyx(), image: image.zyx() });
    }
    let c = g.calibration;
    Ok(grey.map(|&i| c.density(i).max(c.pore_density_kg_m3)))
}

/// `path` resolved against the folder of `origin` when relative (scene files).
pub fn resolve(path: &Path, origin: &Path) -> PathBuf {
    match origin.parent() {
        Some(dir) if path.is_relative() => dir.join(path),
        _ => path.to_path_buf(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::raw::write_raw_u8;
    use crate::io::sidecar::{write_sidecar, Sidecar};

    #[test]
    fn densities_follow_the_calibration_cut_to_the_crop_and_floored_at_the_pore_phase() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("grey.raw");
        // Intensity 10 x + 100 y + 20 along x, y (z = 0 and 1 alike).
        let dims = Dims::new(2, 2, 3).unwrap();
        write_raw_u8(&path, &Grid::from_fn(dims, |_, y, x| (20 + 10 * x + 100 * y) as u8)).unwrap();
        let sidecar = Sidecar { dims: Some([2, 2, 3]), dtype: Some("uint8".into()), ..Sidecar::default() };
        write_sidecar(&path, &sidecar).unwrap();
        let g = GreyDensity { grey: path, calibration: DensityCalibration::new(30.0, 1000.0, 130.0, 3000.0).unwrap() };
        let crop: Crop = "0:2,0:2,1:3".parse().unwrap();
        let f = density_field(&g, Some(&crop), Dims::new(2, 2, 2).unwrap()).unwrap();
        // x = 1, 2 → intensities 30, 40 (y = 0) and 130, 140 (y = 1): ρ = 1000 + 20 (I − 30).
        assert_eq!(f.get(1, 0, 0), &1000.0);
        assert!((f.get(0, 0, 1) - 1200.0).abs() < 1e-9 && (f.get(0, 1, 1) - 3200.0).abs() < 1e-9);
        // Uncropped, x = 0 at y = 0 is intensity 20, below the pore phase: floored at 1000.
        let full = density_field(&g, None, dims).unwrap();
        assert_eq!(full.get(0, 0, 0), &1000.0);
        let e = density_field(&g, None, Dims::new(2, 2, 2).unwrap()).unwrap_err().to_string();
        assert!(e.contains("grey.raw") && e.contains("not the same scan"), "{e}");
    }
}

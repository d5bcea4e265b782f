//! Occupancy from a segmented image: a regular grid of cubic (square in 2-D) voxels, each pore
//! or solid. Plain dims and a slice, so any image pipeline can plug in without this crate
//! knowing file formats.

use super::Occupancy;

/// Pore/solid voxels with the first axis fastest: index `x + nx (y + ny z)`.
///
/// A `poresph_network::grid::Grid` in C order `[nz, ny, nx]` has exactly this memory layout;
/// pass its dims reversed (`[nx, ny, nz]`). The box of this mask is `dims * voxel_size`.
#[derive(Clone, Debug)]
pub struct VoxelMask<const D: usize> {
    dims: [usize; D],
    voxel_size: f64,
    pore: Vec<bool>,
}

/// Why a voxel mask was rejected.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum VoxelMaskError {
    /// `pore.len()` differs from the product of the dims.
    #[error("voxel mask has {got} values but dims {dims:?} need {expected}")]
    Length {
        /// Dims as given (first axis fastest).
        dims: Vec<usize>,
        /// Values supplied.
        got: usize,
        /// Values needed.
        expected: usize,
    },
    /// The voxel size is not a finite positive length.
    #[error("voxel size must be a positive length in metres, got {0}")]
    VoxelSize(f64),
}

impl<const D: usize> VoxelMask<D> {
    /// Mask from dims (first axis fastest), voxel edge in metres and `pore[i] == true` for pore.
    pub fn new(dims: [usize; D], voxel_size: f64, pore: Vec<bool>) -> Result<Self, VoxelMaskError> {
        let expected: usize = dims.iter().product();
        if pore.len() != expected {
            return Err(VoxelMaskError::Length { dims: dims.to_vec(), got: pore.len(), expected });
        }
        if !(voxel_size.is_finite() && voxel_size > 0.0) {
            return Err(VoxelMaskError::VoxelSize(voxel_size));
        }
        Ok(VoxelMask { dims, voxel_size, pore })
    }

    /// Edge lengths of the imaged box in metres.
    pub fn extent(&self) -> [f64; D] {
        self.dims.map(|n| n as f64 * self.voxel_size)
    }

    /// Fraction of pore voxels.
    pub fn porosity(&self) -> f64 {
        self.pore.iter().filter(|&&p| p).count() as f64 / self.pore.len().max(1) as f64
    }
}

impl<const D: usize> Occupancy<D> for VoxelMask<D> {
    /// Points outside the image count as solid; voxel `i` covers `[i, i+1) * voxel_size`.
    fn is_solid(&self, p: [f64; D]) -> bool {
        let mut index = 0usize;
        for axis in (0..D).rev() {
            let v = (p[axis] / self.voxel_size).floor();
            if !(v >= 0.0 && v < self.dims[axis] as f64) {
                return true;
            }
            index = index * self.dims[axis] + v as usize;
        }
        !self.pore[index]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexing_is_first_axis_fastest() {
        // 3 x 2 image, only voxel (x=2, y=1) is pore.
        let mut pore = vec![false; 6];
        pore[2 + 3] = true;
        let m = VoxelMask::new([3, 2], 0.5, pore).unwrap();
        assert!(!m.is_solid([1.2, 0.7]));
        assert!(m.is_solid([0.7, 1.2]));
        assert!(m.is_solid([-0.1, 0.7]));
        assert_eq!(m.extent(), [1.5, 1.0]);
        assert!(VoxelMask::new([3, 2], 0.5, vec![true; 5]).is_err());
        assert!(VoxelMask::<2>::new([3, 2], f64::NAN, vec![true; 6]).is_err());
    }
}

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

/// The surface of a [`VoxelMask`] placed in a box, for Morris's no-slip mirror
/// ([`crate::wall_surface`]): a segment enters solid where it crosses into a solid voxel's face.
/// Beyond the box a periodic axis wraps, a mirror axis reflects the image, and a walled axis is
/// solid, as in [`super::PoreSpace`].
pub struct VoxelSurface<const D: usize> {
    mask: VoxelMask<D>,
    periodic: [bool; D],
    mirror: [bool; D],
}

impl<const D: usize> VoxelSurface<D> {
    /// The surface of `mask` with these periodic and mirror axes (the box is the mask's extent).
    pub fn new(mask: VoxelMask<D>, periodic: [bool; D], mirror: [bool; D]) -> Self {
        VoxelSurface { mask, periodic, mirror }
    }

    /// Whether voxel `c` (integer coordinates, any range) is solid.
    fn solid(&self, c: [i64; D]) -> bool {
        let mut index = 0usize;
        for axis in (0..D).rev() {
            let n = self.mask.dims[axis] as i64;
            let mut v = c[axis];
            if self.periodic[axis] {
                v = v.rem_euclid(n);
            } else if self.mirror[axis] {
                v = v.rem_euclid(2 * n);
                if v >= n {
                    v = 2 * n - 1 - v;
                }
            } else if v < 0 || v >= n {
                return true;
            }
            index = index * self.mask.dims[axis] + v as usize;
        }
        !self.mask.pore[index]
    }
}

impl<const D: usize> crate::wall_surface::WallSurface<D> for VoxelSurface<D> {
    /// Voxel traversal (Amanatides & Woo 1987) from `fluid` to `wall`.
    fn entry(&self, fluid: [f64; D], wall: [f64; D]) -> Option<f64> {
        let h = self.mask.voxel_size;
        let a: [f64; D] = fluid.map(|x| x / h);
        let d: [f64; D] = std::array::from_fn(|k| wall[k] / h - a[k]);
        let mut cell: [i64; D] = a.map(|x| x.floor() as i64);
        if self.solid(cell) {
            return Some(0.0);
        }
        let mut t_next = [f64::INFINITY; D];
        let mut t_step = [f64::INFINITY; D];
        let mut step = [0i64; D];
        for k in 0..D {
            if d[k] > 0.0 {
                step[k] = 1;
                t_step[k] = 1.0 / d[k];
                t_next[k] = (cell[k] as f64 + 1.0 - a[k]) / d[k];
            } else if d[k] < 0.0 {
                step[k] = -1;
                t_step[k] = -1.0 / d[k];
                t_next[k] = (a[k] - cell[k] as f64) / -d[k];
            }
        }
        loop {
            let k = (0..D).min_by(|&i, &j| t_next[i].total_cmp(&t_next[j])).expect("D > 0");
            let t = t_next[k];
            if t > 1.0 {
                return None;
            }
            cell[k] += step[k];
            if self.solid(cell) {
                return Some(t);
            }
            t_next[k] += t_step[k];
        }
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

    #[test]
    fn surface_entry_is_where_the_segment_crosses_into_solid() {
        use crate::wall_surface::WallSurface;
        // 4 x 3 image, solid row y = 0, pore above; h = 1.
        let pore: Vec<bool> = (0..12).map(|i| i / 4 > 0).collect();
        let m = VoxelMask::new([4, 3], 1.0, pore).unwrap();
        let s = VoxelSurface::new(m.clone(), [true, false], [false, false]);
        // Fluid at y = 1.25, wall particle at y = 0.25 straight below: the face y = 1 at t = 1/4.
        assert!((s.entry([1.5, 1.25], [1.5, 0.25]).unwrap() - 0.25).abs() < 1e-12);
        // Diagonal, through the periodic x face: same crossing height, t = 0.25.
        assert!((s.entry([0.25, 1.25], [-0.75, 0.25]).unwrap() - 0.25).abs() < 1e-12);
        // Fluid to fluid: no crossing. Beyond the walled top (y = 3) is solid.
        assert!(s.entry([1.5, 1.25], [2.5, 2.25]).is_none());
        assert!((s.entry([1.5, 2.75], [1.5, 3.25]).unwrap() - 0.5).abs() < 1e-12);
        // A mirror top: beyond y = 3 lies the reflection (pore), no crossing.
        let s = VoxelSurface::new(m, [true, false], [false, true]);
        assert!(s.entry([1.5, 2.75], [1.5, 3.25]).is_none());
        // The mirror bottom reflects the solid row: solid below y = 0 as well.
        assert!((s.entry([1.5, 1.25], [1.5, -0.25]).unwrap() - 0.25 / 1.5).abs() < 1e-12);
    }
}
